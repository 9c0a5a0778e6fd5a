//! The command line's types (clap): every command, its arguments and their help.

use clap::{Parser, Subcommand};
use grainkit::dem::compression::CompressionOptions;
use grainkit::dem::contact::PointRule;
use grainkit::dem::lmgc90::convert::RunOptions;
use grainkit::descriptors::DescribeOptions;
use grainkit::generate::GenerateOptions;
use grainkit::meshing::decimate::DecimateOptions;
use grainkit::protocols::GrainPreparation;
use grainkit::scan::{alpha_mesh::AlphaOptions, outliers::OutlierOptions, radial::RadialOptions};
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum SynthModel {
    /// Crushed-rock fragments (grainkit::synth::crushed).
    Crushed,
    /// Cut ellipsoids (the built-in population before crushed rock).
    Ellipsoid,
}

#[derive(Parser)]
#[command(
    name = "grainkit",
    version,
    about = "Grains from 3D scans to DEM-ready polyhedra"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum StudyCommand {
    /// The simplification comparison: dense SH meshes of the NIST particles simplified by quadric edge collapse
    /// (grainkit's, and MeshLab's with --meshlab) and by SH methods 2 and 3, compared on
    /// volume, area, sphericity, convexity, A/C, B/C and Hausdorff distance.
    Simplification(StudySimplificationArgs),
    /// Ouhbi et al. (2017)'s Table 2 extended to generation: KS D and p of the twelve descriptors of
    /// generated grains against the scanned grains at k modes and at all modes, with the
    /// ratios of means and standard deviations, for each k, population size, seed and
    /// generator (KDE, KDE with faces kept planar, Gaussian, PLoM), on built-in crushed-rock grains and the 16 NIST
    /// particles.
    Generation(StudyGenerationArgs),
}

#[derive(Subcommand)]
pub enum Command {
    /// Validate a mesh and print its topology and mass properties.
    Info(InfoArgs),
    /// Convex hull of a mesh's vertices or of a point cloud (.xyz).
    Hull(HullArgs),
    /// Loop subdivision (MeshLab's masks): each round splits every face into four.
    Subdivide(SubdivideArgs),
    /// Quadric edge-collapse decimation with MeshLab's options and defaults; a closed
    /// manifold stays a closed manifold of the same genus and no face ever flips.
    Decimate(DecimateArgs),
    /// Hausdorff distance between two meshes (MeshLab's sampling: every vertex, plus
    /// optional area-uniform face samples), both ways and symmetric.
    Hausdorff(HausdorffArgs),
    /// Convert between mesh formats (by extension).
    Convert(ConvertArgs),
    /// Weld, drop degenerate and duplicate faces, orient consistently and outward.
    Repair(RepairArgs),
    /// Shape descriptors of closed meshes (one JSON object or CSV row per mesh), in parallel.
    Describe(DescribeArgs),
    /// Compare the descriptor distributions of two directories of meshes (two-sample KS).
    Compare(CompareArgs),
    /// Write a synthetic population of grains: scans (.xyz) and meshes (.ply). The crushed-rock
    /// model (default): fragments cut by random fracture planes, with blunted edges, lobes and
    /// hollows; the ellipsoid model: cut ellipsoids, nearly convex.
    Synth(SynthArgs),
    /// New grains from a POD model (Ouhbi et al. 2017, §3): Soize's kernel density estimate of the
    /// coefficients, keeping the scanned grains' flat faces by default (or the plain kernel, the
    /// Gaussian baseline, PLoM), written as star-shaped meshes or point clouds.
    Generate(GenerateArgs),
    /// Regularized α-shape of a point cloud (CGAL's Alpha_shape_3 semantics; α is a squared
    /// radius): its boundary as a mesh.
    Alpha(AlphaArgs),
    /// Scan preprocessing: outlier removal, surface reconstruction, principal frame.
    #[command(subcommand)]
    Scan(ScanCommand),
    /// POD shape models (Ouhbi et al. 2017, §2): fit from grain meshes or scans, inspect, reconstruct.
    #[command(subcommand)]
    Pod(PodCommand),
    /// Spherical-harmonic grains: meshes from anm files, fits of meshes.
    #[command(subcommand)]
    Sh(ShCommand),
    /// Reproductions of the two papers' studies: the simplification comparison's study and
    /// the generation study (Ouhbi et al.'s Table 2 for every generator and descriptor).
    #[command(subcommand)]
    Study(StudyCommand),
    /// Discrete-element runs (Ouhbi et al. 2017, §4): the 1D compression test.
    #[command(subcommand)]
    Dem(DemCommand),
    /// Input decks for other codes.
    #[command(subcommand)]
    Export(ExportCommand),
    /// Ouhbi et al. (2017)'s whole chain on built-in synthetic scans (or --input): surfaces, POD,
    /// generation, descriptors and KS, meshing (α-shape, Loop, decimation to 100 faces, hull),
    /// a DEM compression and an LMGC90 deck; writes DIR/report.html with the papers' plots
    /// and DIR/summary.json.
    Pipeline(crate::commands::pipeline::Args),
    /// Built-in shapes checked against analytic values: formats, repair, mass, hulls, SH.
    Demo(DemoArgs),
}

/// Which grains and how they become DEM bodies.
#[derive(clap::Args)]
pub struct GrainArgs {
    /// Directory of grain meshes (the first --count, cycled if fewer).
    pub grains_dir: PathBuf,
    #[arg(long, default_value_t = 300)]
    pub count: usize,
    /// Faces after decimation of each grain's convex hull (then convexified again).
    #[arg(long, default_value_t = GrainPreparation::default().faces)]
    pub faces: usize,
    /// Metres per mesh unit (1e-3: meshes in mm).
    #[arg(long, default_value_t = GrainPreparation::default().unit)]
    pub unit: f64,
    /// Grain density (kg/m³).
    #[arg(long, default_value_t = GrainPreparation::default().density)]
    pub density: f64,
    /// Grain–grain friction coefficient (walls are frictionless).
    #[arg(long, default_value_t = CompressionOptions::default().friction)]
    pub friction: f64,
    /// Force on the upper wall (N) [default: Ouhbi et al.'s stress, 500 N over 0.3 × 0.3 m, on
    /// the section].
    #[arg(long)]
    pub force: Option<f64>,
    /// Cell section side (m), periodic in x and y [default: sized to the grains: Ouhbi et al.'s
    /// 2.15 grains per D² of section, D their mean volume-equivalent diameter; at least the
    /// smallest periodic cell the largest grain allows].
    #[arg(long)]
    pub section: Option<f64>,
    /// Orientation seed of the initial state (and its deposition's jitter).
    #[arg(long, default_value_t = CompressionOptions::default().seed)]
    pub seed: u64,
    /// Initial state: Ouhbi et al.'s circumscribed spheres deposited under gravity, each replaced
    /// by its grain at a random orientation (spheres), or a dilute square lattice (lattice).
    #[arg(long, value_enum, default_value_t = InitialChoice::Spheres)]
    pub initial: InitialChoice,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum InitialChoice {
    Spheres,
    Lattice,
}

impl GrainArgs {
    pub fn split(
        &self,
    ) -> (
        crate::commands::dem::Grains,
        grainkit::dem::compression::CompressionOptions,
    ) {
        (
            crate::commands::dem::Grains {
                dir: self.grains_dir.clone(),
                count: self.count,
                preparation: GrainPreparation {
                    faces: self.faces,
                    unit: self.unit,
                    density: self.density,
                },
                section: self.section,
                force: self.force,
            },
            grainkit::dem::compression::CompressionOptions {
                friction: self.friction,
                density: self.density,
                seed: self.seed,
                initial: match self.initial {
                    InitialChoice::Spheres => {
                        grainkit::dem::compression::InitialState::DepositedSpheres
                    }
                    InitialChoice::Lattice => grainkit::dem::compression::InitialState::Lattice,
                },
                ..Default::default()
            },
        )
    }
}

#[derive(Subcommand)]
pub enum DemCommand {
    /// Run an LMGC90 deck (a DATBOX folder: RBDY3 bodies with POLYR or PLANx contactors,
    /// driven dofs, IQS_CLB laws and see tables) in grainkit's NSCD solver, under an energy
    /// audit; prints the plates' centres, contact points and timings.
    Run(DeckRunArgs),
    /// Ouhbi et al. (2017)'s compression: the grains' circumscribed spheres deposited under gravity (or a
    /// lattice, --initial), each replaced by its grain, then the upper wall pushed by --force
    /// without gravity until the kinetic energy ratio and the wall forces settle. Writes
    /// timeseries.csv, result.json, contacts.csv (the last step's contact network) and
    /// grains.pvd (ParaView: grains, walls and contact network over time) into --out.
    Compress(DemCompressArgs),
}

/// Which vertices make up a contact's touching features.
#[derive(clap::Args, Clone, Copy)]
pub struct PointArgs {
    /// grainkit: vertices within 1e-3 of the bounding radius of each support plane; lmgc90:
    /// LMGC90's PRPRx Cundall rule (within ν·ℓ of the common plane, ν = --cundall-neighbor).
    #[arg(long, value_enum, default_value_t = PointChoice::Grainkit)]
    pub contact_points: PointChoice,
    /// ν of `--contact-points lmgc90` (PRPRx_SetCundallNeighbor; LMGC90's default 0.1).
    #[arg(long, default_value_t = PointRule::LMGC90.parameter())]
    pub cundall_neighbor: f64,
}

#[derive(clap::ValueEnum, Clone, Copy, PartialEq, Eq)]
pub enum PointChoice {
    Grainkit,
    Lmgc90,
}

impl PointArgs {
    pub fn rule(self) -> grainkit::dem::contact::PointRule {
        use grainkit::dem::contact::PointRule;
        match self.contact_points {
            PointChoice::Grainkit => PointRule::GRAINKIT,
            PointChoice::Lmgc90 => PointRule::Cundall {
                neighbor: self.cundall_neighbor,
            },
        }
    }
}

/// How `dem run` integrates a deck (LMGC90 takes these from its computation script).
#[derive(clap::Args)]
pub struct DeckRunArgs {
    /// The DATBOX folder (BODIES.DAT, BULK_BEHAV.DAT, TACT_BEHAV.DAT, DOF.INI, DRV_DOF.DAT).
    pub datbox: PathBuf,
    /// Start from this DOF file instead of DATBOX/DOF.INI: the state an LMGC90 run reached
    /// (its OUTBOX/DOF.LAST, written by command.py, or a DOF.OUT.n).
    #[arg(long)]
    pub dof: Option<PathBuf>,
    /// Steps to run.
    #[arg(long, default_value_t = 2000)]
    pub steps: u64,
    /// Time step (s) and θ of the Moreau–Jean scheme.
    #[arg(long, default_value_t = RunOptions::default().solver.dt)]
    pub dt: f64,
    #[arg(long, default_value_t = RunOptions::default().solver.theta)]
    pub theta: f64,
    /// NLGS tolerance and iteration cap.
    #[arg(long, default_value_t = RunOptions::default().solver.tolerance)]
    pub tolerance: f64,
    #[arg(long, default_value_t = RunOptions::default().solver.max_iterations)]
    pub iterations: usize,
    /// Gravity "gx,gy,gz" (m/s²) instead of the deck's (BULK_BEHAV.DAT).
    #[arg(long, value_parser = parse_vec3)]
    pub gravity: Option<[f64; 3]>,
    /// Periodic cell "lx,ly" (m), as chipy's SetPeriodicCondition.
    #[arg(long, value_parser = parse_vec2)]
    pub periodic: Option<[f64; 2]>,
    #[command(flatten)]
    pub points: PointArgs,
    /// Write run.json and timeseries.csv here.
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

pub fn parse_floats(s: &str, n: usize) -> Result<Vec<f64>, String> {
    let v: Result<Vec<f64>, _> = s.split(',').map(|x| x.trim().parse::<f64>()).collect();
    match v {
        Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(format!(
            "expected {n} comma-separated finite numbers, got {s:?}"
        )),
    }
}

pub fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    parse_floats(s, 3).map(|v| [v[0], v[1], v[2]])
}

pub fn parse_vec2(s: &str) -> Result<[f64; 2], String> {
    parse_floats(s, 2).map(|v| [v[0], v[1]])
}

#[derive(Subcommand)]
pub enum ExportCommand {
    /// The initial compression sample as an LMGC90 DATBOX folder (BODIES.DAT, DOF.INI,
    /// DRV_DOF.DAT, TACT_BEHAV.DAT, BULK_BEHAV.DAT, MODELS.DAT) and gen_sample.py (pylmgc90)
    /// beside it.
    Lmgc90(ExportLmgc90Args),
}

#[derive(Subcommand)]
pub enum ShCommand {
    /// Mesh an anm file: dense (--resolution K: 20·K² triangles) or the simplification comparison's parametric
    /// grid (--method grid|equal-arc --divisions N: 2N(N−1) faces, 2N² as the paper counts).
    Mesh {
        anm: PathBuf,
        #[arg(long, short)]
        out: PathBuf,
        #[arg(long, conflicts_with_all = ["method", "divisions"])]
        resolution: Option<usize>,
        #[arg(long, value_enum, requires = "divisions")]
        method: Option<MethodArg>,
        #[arg(long, requires = "method")]
        divisions: Option<usize>,
        #[arg(long)]
        json: bool,
    },
    /// Fit SH coefficients up to a degree to a closed mesh, about its centroid.
    Fit {
        mesh: PathBuf,
        #[arg(long)]
        degree: usize,
        #[arg(long, short)]
        out: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

/// How point-cloud scans become closed surfaces.
#[derive(clap::Args, Clone)]
pub struct ScanArgs {
    /// Neighbours of the statistical outlier rule (k-NN mean distance).
    #[arg(long, default_value_t = OutlierOptions::default().neighbours)]
    pub outlier_neighbours: usize,
    /// Points whose mean neighbour distance exceeds μ + RATIO·σ are outliers.
    #[arg(long, default_value_t = OutlierOptions::default().std_ratio)]
    pub outlier_std_ratio: f64,
    /// Skip outlier removal.
    #[arg(long)]
    pub no_outlier_removal: bool,
    /// Surface mesher: the grain-aware α-shape of the denoised points, or radial binning
    /// (star-shaped grains only; faster, at a fixed resolution).
    #[arg(long, value_enum, default_value_t = MesherArg::Alpha)]
    pub mesher: MesherArg,
    /// α-shape mesher: neighbours of the local-plane projection that denoises the points
    /// (0: none).
    #[arg(long, default_value_t = AlphaOptions::default().smoothing_neighbours)]
    pub smoothing_neighbours: usize,
    /// Radial mesher: target points per bin (sets the reconstruction's resolution).
    #[arg(long, default_value_t = RadialOptions::default().points_per_bin)]
    pub points_per_bin: f64,
    /// Largest unseen region (connected empty bins) to fill, as a fraction of the bins; a
    /// larger one rejects the scan as partial.
    #[arg(long, default_value_t = AlphaOptions::default().max_hole_fraction)]
    pub max_hole_fraction: f64,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MesherArg {
    Alpha,
    Radial,
}

impl ScanArgs {
    pub fn options(&self) -> grainkit::scan::ScanOptions {
        use grainkit::scan::{AlphaOptions, Mesher, OutlierOptions, RadialOptions, ScanOptions};
        ScanOptions {
            outliers: (!self.no_outlier_removal).then_some(OutlierOptions {
                neighbours: self.outlier_neighbours,
                std_ratio: self.outlier_std_ratio,
            }),
            mesher: match self.mesher {
                MesherArg::Alpha => Mesher::Alpha(AlphaOptions {
                    smoothing_neighbours: self.smoothing_neighbours,
                    max_hole_fraction: self.max_hole_fraction,
                    ..Default::default()
                }),
                MesherArg::Radial => Mesher::Radial(RadialOptions {
                    points_per_bin: self.points_per_bin,
                    max_hole_fraction: self.max_hole_fraction,
                    ..Default::default()
                }),
            },
        }
    }
}

#[derive(Subcommand)]
pub enum ScanCommand {
    /// Clean point-cloud scans and reconstruct each grain's closed surface, centred on its
    /// centre of mass and turned to its principal axes (one mesh per scan in OUT).
    Clean {
        #[arg(required = true)]
        scans: Vec<PathBuf>,
        #[arg(long, short)]
        out: PathBuf,
        /// Mesh format of the outputs.
        #[arg(long, default_value = "ply")]
        format: String,
        /// Keep the scan's pose instead of moving to the principal frame.
        #[arg(long)]
        keep_pose: bool,
        #[command(flatten)]
        scan: ScanArgs,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub enum PodCommand {
    /// Fit a model to grains: closed meshes or point-cloud scans (.xyz, or PLY without faces;
    /// cleaned and reconstructed as `scan clean` does), files or directories. Each grain is
    /// centred on its centre of mass, turned to its principal axes and sampled by rays on d
    /// directions.
    Fit {
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Number of isotropic directions (Riesz repulsion).
        #[arg(long, default_value_t = 800)]
        directions: usize,
        /// Take the scans (.xyz) of directories instead of their meshes.
        #[arg(long)]
        scans: bool,
        #[command(flatten)]
        scan: ScanArgs,
        #[arg(long, short)]
        out: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Print a model's sizes, singular values, ε(k) and δ1.
    Info {
        model: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Write every training grain reconstructed with K modes as a star-shaped mesh.
    Reconstruct {
        model: PathBuf,
        #[arg(long)]
        modes: usize,
        #[arg(long, short)]
        out: PathBuf,
        /// Mesh format of the outputs.
        #[arg(long, default_value = "ply")]
        format: String,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum KernelArg {
    /// Soize's covariance-preserving kernel density estimate.
    #[value(name = "kde", alias = "soize")]
    Soize,
    /// The multivariate Gaussian with the data's mean and covariance.
    Gaussian,
    /// Soize's kernel restricted to the data's manifold (PLoM, Soize & Ghanem 2016).
    Plom,
    /// Soize's kernel with each draw's parent's planar regions made as planar as the scanned
    /// grains' faces are at k modes, projected back onto the k modes, copies of a training
    /// grain drawn again: keeps the flat faces of crushed rock (the default generator).
    #[value(name = "kde-faces")]
    KdeFaces,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum MethodArg {
    /// Method 2: uniform θ–φ grid.
    Grid,
    /// Method 3: θ per meridian for equal chords (Algorithm 1).
    EqualArc,
}

#[derive(clap::Args)]
pub struct InfoArgs {
    /// Mesh file (.obj .ply .off .stl).
    pub mesh: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct HullArgs {
    pub input: PathBuf,
    #[arg(long, short)]
    pub out: PathBuf,
    /// Write PLY/STL as ASCII.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(clap::Args)]
pub struct SubdivideArgs {
    pub input: PathBuf,
    #[arg(long, default_value_t = 1)]
    pub iterations: usize,
    /// Split only edges longer than this (absolute length; 0: every edge, uniform Loop).
    #[arg(long, default_value_t = 0.0)]
    pub threshold: f64,
    #[arg(long, short)]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

/// `grainkit decimate --preset`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    Default,
    Quality,
    Fast,
}

#[derive(clap::Args)]
pub struct DecimateArgs {
    pub input: PathBuf,
    /// Faces to reach (closed meshes: an even number is reached exactly).
    #[arg(long, required_unless_present = "fraction")]
    pub faces: Option<usize>,
    /// Fraction of the faces to keep, in (0, 1] (instead of --faces).
    #[arg(long, conflicts_with = "faces")]
    pub fraction: Option<f64>,
    /// Enforce the link condition on open meshes too (always on for closed manifolds).
    #[arg(long)]
    pub preserve_topology: bool,
    /// Never move boundary vertices.
    #[arg(long)]
    pub preserve_boundary: bool,
    #[arg(long, default_value_t = DecimateOptions::default().boundary_weight)]
    pub boundary_weight: f64,
    /// Penalise collapses that turn a face normal by more than 45°.
    #[arg(long)]
    pub preserve_normal: bool,
    /// Keep the cheaper endpoint instead of the quadric's minimum.
    #[arg(long)]
    pub no_optimal_placement: bool,
    /// Penalise collapses whose worst triangle quality is below Q (0 disables).
    #[arg(long, default_value_t = DecimateOptions::default().quality_threshold)]
    pub quality_threshold: f64,
    /// Add edge-orthogonal planes on every edge (keeps flat regions well shaped).
    #[arg(long)]
    pub planar_quadric: bool,
    #[arg(long, default_value_t = DecimateOptions::default().planar_weight)]
    pub planar_weight: f64,
    /// Rounds of fitting the result to the input surface (0: none) [default: the preset's,
    /// `DecimateOptions::default()` or `DecimateOptions::fast()`].
    #[arg(long)]
    pub fit_iterations: Option<usize>,
    /// default: collapses in passes on closed 2-manifolds (MeshLab's greedy order on other
    /// meshes, or when --preserve-normal, --planar-quadric or --quality-threshold is set),
    /// then the fit; quality: MeshLab's greedy order with its options on any mesh, then the
    /// fit on every input vertex (the lowest error, about MeshLab's time); fast: collapses in
    /// passes, no fit (closed meshes; meshoptimizer's approach; of the MeshLab options only
    /// --no-optimal-placement is used).
    #[arg(long, value_enum, default_value = "default")]
    pub preset: Preset,
    #[arg(long, short)]
    pub out: PathBuf,
    /// Print the result as JSON. With the fit on, `hausdorff` is the fit's sampled
    /// symmetric distance to the input after it, an upper bound (`grainkit hausdorff`
    /// measures it), and `hausdorff_before_fit` the same before the fit.
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct HausdorffArgs {
    pub a: PathBuf,
    pub b: PathBuf,
    /// Random points on the faces of each mesh, besides its vertices.
    #[arg(long, default_value_t = 0)]
    pub face_samples: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct ConvertArgs {
    pub input: PathBuf,
    pub output: PathBuf,
    /// Write PLY/STL as ASCII.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(clap::Args)]
pub struct RepairArgs {
    pub input: PathBuf,
    #[arg(long, short)]
    pub out: PathBuf,
    /// Weld tolerance relative to the bounding-box diagonal (0: exact duplicates only).
    #[arg(long, default_value_t = grainkit::mesh::weld::DEFAULT_WELD_TOLERANCE)]
    pub weld_tolerance: f64,
    /// Print the repair summary as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write PLY/STL as ASCII.
    #[arg(long)]
    pub ascii: bool,
}

#[derive(clap::Args)]
pub struct DescribeArgs {
    /// Mesh files.
    #[arg(required = true)]
    pub meshes: Vec<PathBuf>,
    /// JSON output (the default).
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    #[arg(long)]
    pub csv: bool,
    /// Neighbours for normals and surface variation (the point included).
    #[arg(long, default_value_t = DescribeOptions::default().k)]
    pub k: usize,
    /// DBSCAN threshold on normal differences.
    #[arg(long, default_value_t = DescribeOptions::default().faces.epsilon)]
    pub epsilon: f64,
    /// Skip local features and faces.
    #[arg(long)]
    pub no_faces: bool,
}

#[derive(clap::Args)]
pub struct CompareArgs {
    pub dir_a: PathBuf,
    pub dir_b: PathBuf,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct SynthArgs {
    #[arg(long, default_value_t = 100)]
    pub grains: usize,
    /// Grain model.
    #[arg(long, value_enum, default_value_t = SynthModel::Crushed)]
    pub model: SynthModel,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Scan points per grain.
    #[arg(long, default_value_t = 20000)]
    pub points: usize,
    /// Geodesic frequency of the meshes (20·k² triangles).
    #[arg(long, default_value_t = 24)]
    pub resolution: usize,
    /// Relative standard deviation of the grains' L, I, S.
    #[arg(long, default_value_t = grainkit::synth::SynthOptions::default().spread)]
    pub spread: f64,
    #[arg(long, short)]
    pub out: PathBuf,
}

#[derive(clap::Args)]
pub struct GenerateArgs {
    pub model: PathBuf,
    #[arg(long, default_value_t = 1000)]
    pub count: usize,
    /// Retained modes k.
    #[arg(long, default_value_t = GenerateOptions::default().modes)]
    pub modes: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, short)]
    pub out: PathBuf,
    /// Output format: a mesh (ply, obj, stl, off) or a point cloud (xyz).
    #[arg(long, default_value = "ply")]
    pub format: String,
    /// The generator (`--kernel` is an alias; `soize` of `kde`).
    #[arg(long, alias = "kernel", value_enum, default_value = "kde-faces")]
    pub method: KernelArg,
    /// Multiplier of Silverman's width, `loo` for the leave-one-out likelihood choice, or
    /// `auto`: the kernel's own, 1 (the paper's).
    #[arg(long, default_value = "auto")]
    pub bandwidth: String,
    /// Reject grains with a radius at or below this fraction of the mean radius.
    #[arg(long, default_value_t = GenerateOptions::default().min_radius_fraction)]
    pub min_radius_fraction: f64,
    /// PLoM: diffusion-maps vectors kept (default k + 1; the grain count lifts the
    /// restriction to the manifold).
    #[arg(long)]
    pub plom_basis: Option<usize>,
    /// Also write radii.csv (one grain per row, d columns).
    #[arg(long)]
    pub radii: bool,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct AlphaArgs {
    pub points: PathBuf,
    /// The squared radius α.
    #[arg(long, conflicts_with_all = ["optimal", "grain"], required_unless_present_any = ["optimal", "grain"])]
    pub alpha: Option<f64>,
    /// The smallest α with every point on the solid and one component
    /// (find_optimal_alpha(1)); on a scan this is a thin shell.
    #[arg(long, conflicts_with = "grain")]
    pub optimal: bool,
    /// For a grain's scan: statistical outlier removal, enclosed voids filled, and the
    /// smallest α giving one closed, manifold, genus-0 surface.
    #[arg(long)]
    pub grain: bool,
    #[arg(long, short)]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct DemoArgs {
    /// Directory for the meshes written on the way.
    #[arg(long, short, default_value = "grainkit-demo")]
    pub out: PathBuf,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct DemCompressArgs {
    #[command(flatten)]
    pub grains: GrainArgs,
    #[arg(long, short)]
    pub out: PathBuf,
    /// Time step (s).
    #[arg(long, default_value_t = CompressionOptions::default().dt)]
    pub dt: f64,
    /// Simulated time limit (s).
    #[arg(long, default_value_t = CompressionOptions::default().max_time)]
    pub max_time: f64,
    /// Equilibrium when K = E_c/(σD³) falls below this (and the walls carry the force).
    #[arg(long, default_value_t = CompressionOptions::default().kinetic_threshold)]
    pub kinetic_threshold: f64,
    /// Time over which the upper wall alone would travel the initial height (sets its
    /// mass M = F T²/2H0; the default is in the rate-independent regime).
    #[arg(long, default_value_t = CompressionOptions::default().compression_time)]
    pub compression_time: f64,
    /// NLGS tolerance and iteration cap (LMGC90's reference: 1.666e-5, 400).
    #[arg(long, default_value_t = CompressionOptions::default().tolerance)]
    pub tolerance: f64,
    #[arg(long, default_value_t = CompressionOptions::default().max_iterations)]
    pub iterations: usize,
    /// Write a ParaView snapshot (grains, walls, contacts .vtp in grains.pvd) every N steps
    /// (0: first and last only).
    #[arg(long, default_value_t = 500)]
    pub vtk_every: u64,
    /// Time-series row every N steps.
    #[arg(long, default_value_t = 10)]
    pub csv_every: u64,
    #[command(flatten)]
    pub points: PointArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct ExportLmgc90Args {
    #[command(flatten)]
    pub grains: GrainArgs,
    #[arg(long, short)]
    pub out: PathBuf,
}

#[derive(clap::Args)]
pub struct StudySimplificationArgs {
    /// Directory of anm files (default: the 16 built-in NIST particles).
    #[arg(long)]
    pub anm_dir: Option<PathBuf>,
    /// Dense mesh resolution K (20·K² faces).
    #[arg(long, default_value_t = 32)]
    pub resolution: usize,
    /// Face counts as the paper counts them.
    #[arg(long, value_delimiter = ',', default_values_t = vec![18, 98, 200])]
    pub faces: Vec<usize>,
    /// Also run MeshLab's quadric edge collapse through python3 + pymeshlab.
    #[arg(long)]
    pub meshlab: bool,
    #[arg(long)]
    pub json: bool,
}

#[derive(clap::Args)]
pub struct StudyGenerationArgs {
    /// Numbers n of scanned built-in grains.
    #[arg(long, value_delimiter = ',', default_values_t = vec![100, 300, 1000])]
    pub sizes: Vec<usize>,
    /// Retained modes k.
    #[arg(long, value_delimiter = ',', default_values_t = vec![11, 25, 50, 100])]
    pub modes: Vec<usize>,
    /// Population seeds (each also seeds its generated grains).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1, 2, 3])]
    pub seeds: Vec<u64>,
    /// Generated grains per cell.
    #[arg(long, default_value_t = 400)]
    pub generated: usize,
    #[arg(long, default_value_t = 800)]
    pub directions: usize,
    /// PLoM's diffusion-maps vectors (default k + 1).
    #[arg(long)]
    pub plom_basis: Option<usize>,
    /// Generators compared.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = vec![KernelArg::Soize, KernelArg::KdeFaces, KernelArg::Gaussian, KernelArg::Plom])]
    pub methods: Vec<KernelArg>,
    /// Skip the NIST particles.
    #[arg(long)]
    pub no_nist: bool,
    /// Only the NIST particles.
    #[arg(long, conflicts_with = "no_nist")]
    pub nist_only: bool,
    #[arg(long)]
    pub json: bool,
}
