//! `grainkit pipeline`: seed 000's whole chain on built-in synthetic scans (or the user's),
//! scans → surfaces → POD → generation → descriptors and KS → meshing (α-shape → Loop →
//! quadric decimation → hull) → DEM compression → LMGC90 deck, and a self-contained
//! `report.html` with the papers' plots.

use crate::commands::describe::{describe_all, ks_json};
use crate::commands::scan::grain_surface;
use crate::common::{mesh_files, progress as bar};
use crate::report::mesh_view::{mesh_svg, View};
use crate::report::svg::{Chart, Series, SeriesKind};
use crate::report::{Document, Figure, Section, Table};
use grainkit::dem::body::Polyhedron;
use grainkit::dem::compression::{self, CompressionOptions, Sample};
use grainkit::descriptors::population::{ks_table, DescribedFile, KsRow};
use grainkit::descriptors::stats::density_histogram;
use grainkit::descriptors::DescribeOptions;
use grainkit::generate::{GenerateOptions, Generator};
use grainkit::geometry::mass::mass_properties;
use grainkit::mesh::io::{write_atomic, write_cloud, write_mesh, WriteOptions};
use grainkit::pod::{file, radii::principal_radii, PodModel};
use grainkit::protocols::meshing_chain::{meshing_chain, MeshingChain, DECIMATION_TARGETS};
use grainkit::sphere::{directions::repulsion, quadrature::voronoi_quadrature};
use grainkit::study::generation::Summary;
use grainkit::{GkError, TriMesh};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

mod report;
mod report_dem;
mod stages;
mod warnings;
use report::{column, document, mean, ReportData};
use stages::*;
use warnings::run_warnings;

/// `grainkit pipeline`'s options.
#[derive(clap::Args)]
pub struct Args {
    /// Directory for everything the run writes (created; report.html, summary.json, ...).
    #[arg(long, short, default_value = "grainkit-pipeline")]
    pub out: PathBuf,
    /// Grains to scan (built-in) or to take from --input (as many are generated unless
    /// --generate says otherwise, and at least the DEM's grains).
    #[arg(long, default_value_t = 100)]
    pub grains: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory of the user's scans (.xyz), spherical-harmonic grains (NIST .anm, or .dat
    /// named *anm*; meshed with 20·40² triangles) or closed grain meshes instead of the
    /// built-in synthetic scans.
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// A built-in real example instead of --input: nist-gravel, the 16 NIST gravel particles
    /// bundled with grainkit (tests/data/nist-anm, MIT licence).
    #[arg(long, value_enum, conflicts_with = "input")]
    pub example: Option<Example>,
    /// Grains generated [default: as many as scanned, and at least the DEM's grains].
    #[arg(long)]
    pub generate: Option<usize>,
    /// Isotropic directions of the radii (seed 000: d ≈ 800).
    #[arg(long, default_value_t = 800)]
    pub directions: usize,
    /// Generate from the fewest modes with ε(k) at most this.
    #[arg(long, default_value_t = 0.05)]
    pub error_level: f64,
    /// Generated grains meshed for and compressed in the DEM [default: 40; 64 for --example
    /// nist-gravel, enough for seed 000's grains per D² in the smallest periodic cell].
    #[arg(long)]
    pub dem_grains: Option<usize>,
    /// Grain–grain friction coefficient of the compression.
    #[arg(long, default_value_t = grainkit::dem::compression::CompressionOptions::default().friction)]
    pub friction: f64,
    /// Simulated time limit of the compression (s).
    #[arg(long, default_value_t = 3.0)]
    pub max_time: f64,
    #[arg(long)]
    pub json: bool,
}

use crate::common::create_dir as mkdir;

/// The built-in examples of real grains.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Example {
    /// NIST's 16 IN-coarse gravel particles (spherical-harmonic .anm files).
    NistGravel,
}

/// Writes the example's files into `out/input` (with their licence) and returns that folder.
fn example_input(e: Example, out: &Path) -> Result<PathBuf, GkError> {
    let dir = mkdir(&out.join("input"))?;
    match e {
        Example::NistGravel => {
            for (name, text) in crate::commands::study::NIST {
                write_atomic(&dir.join(format!("{name}.dat")), |w| {
                    w.write_all(text.as_bytes())
                })?;
            }
            write_atomic(&dir.join("LICENSE"), |w| {
                w.write_all(include_str!("../../../../../tests/data/nist-anm/LICENSE").as_bytes())
            })?;
        }
    }
    Ok(dir)
}

struct Stages {
    start: Instant,
    last: Instant,
    times: Vec<(String, f64)>,
    total: usize,
}

impl Stages {
    fn begin(&mut self, name: &str) {
        eprintln!("[{}/{}] {name}", self.times.len() + 1, self.total);
        self.last = Instant::now();
        self.times.push((name.to_string(), 0.0));
    }
    fn end(&mut self) {
        if let Some(t) = self.times.last_mut() {
            t.1 = self.last.elapsed().as_secs_f64();
        }
    }
}

/// Grain i's files in a directory.
fn grain_path(dir: &Path, i: usize, ext: &str) -> PathBuf {
    dir.join(format!("grain_{i:05}.{ext}"))
}

pub fn run(mut a: Args) -> Result<(), GkError> {
    if a.grains < 3 || a.grains > 100_000 {
        return Err(GkError::InvalidArgument(
            "--grains must be in 3..=100000".into(),
        ));
    }
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if a.dem_grains.is_some_and(|g| g < 2)
        || !positive(a.max_time)
        || !(a.friction.is_finite() && a.friction >= 0.0)
    {
        return Err(GkError::InvalidArgument(
            "--dem-grains must be ≥ 2, --max-time > 0 and --friction ≥ 0".into(),
        ));
    }
    if !positive(a.error_level) || a.error_level >= 1.0 {
        return Err(GkError::InvalidArgument(
            "--error-level must be in (0, 1)".into(),
        ));
    }
    if a.generate.is_some_and(|g| !(2..=100_000).contains(&g)) {
        return Err(GkError::InvalidArgument(
            "--generate must be in 2..=100000".into(),
        ));
    }
    let out = mkdir(&a.out)?;
    if let Some(e) = a.example {
        a.input = Some(example_input(e, &out)?);
        a.dem_grains = a.dem_grains.or(Some(64));
    }
    let dem_grains = a.dem_grains.unwrap_or(40);
    let mut st = Stages {
        start: Instant::now(),
        last: Instant::now(),
        times: Vec::new(),
        total: 8,
    };

    // 1. Scans → closed surfaces in their principal frames.
    st.begin("scans → surfaces (outliers, α-shape, centre of mass, principal axes)");
    let Surfaces {
        scans_dir,
        q,
        surfaces,
        skipped,
    } = scanned_surfaces(&a, &out)?;
    st.end();

    // 2. POD.
    st.begin("POD shape model (SVD of the radii)");
    let n = surfaces.len();
    let n_gen = a.generate.unwrap_or(n.max(dem_grains));
    let radii: Vec<Vec<f64>> = surfaces.iter().map(|s| s.1.clone()).collect();
    let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone())?;
    file::save(out.join("model.gkpod"), &model)?;
    let k = model.modes_for_error(a.error_level).clamp(1, n - 1);
    let scanned_dir = mkdir(&out.join("scanned_star"))?;
    let truncated_dir = mkdir(&out.join("scanned_k"))?;
    for (dir, modes) in [(&scanned_dir, n), (&truncated_dir, k)] {
        crate::commands::pod::write_reconstructed(&model, modes, &q.triangles, dir, "ply")?;
    }
    st.end();

    // 3. Generation.
    st.begin("generation (covariance-preserving kernel density estimate, faces kept planar)");
    let gen_dir = mkdir(&out.join("generated"))?;
    let g = Generator::new(
        &model,
        &GenerateOptions {
            modes: k,
            kernel: grainkit::generate::kde::Kernel::SoizeFaces,
            ..Default::default()
        },
    )?;
    let generated: Vec<TriMesh> = crate::commands::generate::write_drawn(
        &g,
        &model,
        &q.triangles,
        a.seed,
        n_gen,
        &gen_dir,
        "ply",
        |_, mesh| mesh,
    )?;
    st.end();

    // 4. Descriptors and KS.
    st.begin("descriptors and Kolmogorov–Smirnov comparison");
    let dopts = DescribeOptions::default();
    let rows_s = describe_all(&mesh_files(&scanned_dir)?, &dopts);
    let rows_k = describe_all(&mesh_files(&truncated_dir)?, &dopts);
    let rows_g = describe_all(&mesh_files(&gen_dir)?, &dopts);
    let ks = ks_table(&rows_k, &rows_g)?;
    let ks_all = ks_table(&rows_s, &rows_g)?;
    st.end();

    // 4b. The four generators side by side (issue 20's study on this model and k).
    st.begin("generators compared (KDE, KDE with faces, Gaussian, PLoM)");
    let generators = generators_compared(&model, &q.triangles, (&rows_s, &rows_k), k, n, a.seed)?;
    st.end();

    // 5. Meshing chain on the generated point clouds.
    st.begin("meshing: α-shape → Loop → decimation to 100 faces → convex hull");
    let m_grains = dem_grains.min(n_gen);
    let (chains, unmeshed) = meshing_stage(&generated[..m_grains], &out)?;
    let shown = &chains[0];
    let chain_error: Vec<f64> = chains.iter().map(|c| c.hausdorff_last).collect();
    st.end();

    // 6. DEM compression and the LMGC90 deck.
    st.begin("DEM compression (NSCD, periodic cell) and LMGC90 export");
    let Dem {
        options: o,
        result: r,
        seconds: dem_seconds,
        deposition,
        cell,
    } = dem_stage(&chains, a.friction, a.max_time, &out)?;
    let samples = &r.samples;
    st.end();

    // What did not converge or was left out: at the top of the report, in summary.json and
    // on stderr.
    let mut warnings = run_warnings(
        skipped.len(),
        n + skipped.len(),
        &chains,
        deposition.as_ref(),
        &r,
        o.force,
    );
    if !unmeshed.is_empty() {
        warnings.push(format!(
            "meshing: {} of {m_grains} generated grains left out of the DEM ({})",
            unmeshed.len(),
            unmeshed.join("; ")
        ));
    }
    if cell.fewer_layers() {
        warnings.push(crate::commands::dem::periodic_minimum_warning(&cell));
    }
    for w in &warnings {
        eprintln!("grainkit: warning: {w}");
    }

    // 7. Report.
    st.begin("report");
    let p = &r.packing;
    // The compression's result as `dem compress` writes it, with the run's settings.
    let dem = crate::common::with_fields(
        &r,
        json!({"friction": o.friction, "force": o.force, "section": o.section,
               "cell": cell, "seconds": dem_seconds}),
    );
    let faces_mean = |rows: &[DescribedFile]| mean(&column(rows, "large_faces"));
    let mut summary = json!({
        "out": out.display().to_string(),
        "grains": n,
        "generated": n_gen,
        "input": scans_dir.display().to_string(),
        "skipped": skipped,
        "seed": a.seed,
        "directions": model.dimension(),
        "delta1": model.delta1(),
        "modes": k,
        "error_level": a.error_level,
        "epsilon_k": model.epsilon(k),
        "modes_for_error": {"0.1": model.modes_for_error(0.1), "0.05": model.modes_for_error(0.05),
                             "0.01": model.modes_for_error(0.01)},
        "generation": {"multiplier": g.multiplier()},
        "ks": Value::Object(ks_json(&ks)),
        "ks_all_modes": Value::Object(ks_json(&ks_all)),
        "generators": generators.iter().map(|g| json!({
            "method": g.method.name(),
            "p_k": g.rows.iter().map(|r| (r.descriptor.to_string(), json!(r.p_k))).collect::<serde_json::Map<_, _>>(),
            "passing": g.bar.passing, "copies": g.bar.copies,
            "nearest_scanned_median": g.distinctness.generated_median,
            "scanned_nearest_median": g.distinctness.scanned_median})).collect::<Vec<_>>(),
        "large_faces_mean": {"scanned": faces_mean(&rows_s), "scanned_k": faces_mean(&rows_k),
                             "generated": faces_mean(&rows_g)},
        "meshing": {"grains": chains.len(), "faces": shown.stages().iter().map(|(n, m)| json!({"stage": n, "faces": m.face_count()})).collect::<Vec<_>>(),
                    "hausdorff_last_mean": mean(&chain_error)},
        "dem": dem,
        "warnings": warnings,
    });
    let report = out.join("report.html");
    let doc = document(&ReportData {
        a: &a,
        n,
        generated: n_gen,
        k,
        model: &model,
        triangles: &q.triangles,
        surfaces: &surfaces,
        skipped: skipped.len(),
        rows_s: &rows_s,
        rows_k: &rows_k,
        rows_g: &rows_g,
        ks: &ks,
        ks_all: &ks_all,
        generators: &generators,
        chains: &chains,
        samples,
        result: &r,
        options: &o,
        warnings: &warnings,
    })?;
    write_atomic(&report, |w| w.write_all(doc.to_html().as_bytes()))?;
    st.end();
    summary["figures"] = json!(doc.figure_count());
    summary["report"] = json!(report.display().to_string());
    summary["stages"] = json!(st
        .times
        .iter()
        .map(|(n, t)| json!({"stage": n, "seconds": t}))
        .collect::<Vec<_>>());
    summary["seconds"] = json!(st.start.elapsed().as_secs_f64());
    let text = serde_json::to_string_pretty(&summary).expect("json");
    write_atomic(&out.join("summary.json"), |w| writeln!(w, "{text}"))?;
    if a.json {
        println!("{text}");
    } else {
        println!(
            "{n} grains → POD (δ1 {:.3}, k = {k} for ε ≤ {}) → {n_gen} generated → {} DEM \
             grains: ρ = {:.3}, z1 = {:.2} ({}, t = {:.2} s)\nreport: {} ({:.0} s)",
            model.delta1(),
            a.error_level,
            r.grains,
            p.solid_fraction,
            p.z[0],
            if r.equilibrium {
                "equilibrium"
            } else {
                "time limit"
            },
            r.time,
            report.display(),
            st.start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
