//! `grainkit pipeline`: Ouhbi et al.'s whole chain on built-in synthetic scans (or the user's),
//! scans → surfaces → POD → generation → descriptors and KS → meshing (α-shape → Loop →
//! quadric decimation → hull) → DEM compression → LMGC90 deck, and a self-contained
//! `report.html` with the papers' plots.

use crate::commands::describe::ks_json;
use crate::common::{mesh_files, progress as bar};
use crate::report::mesh_view::{mesh_svg, View};
use crate::report::svg::{Chart, Series, SeriesKind};
use crate::report::{Document, Figure, Section, Table};
use grainkit::dem::compression::{self, CompressionOptions, Sample};
use grainkit::descriptors::population::{DescribedFile, KsRow};
use grainkit::descriptors::stats::density_histogram;
use grainkit::mesh::io::{write_atomic, write_cloud, write_mesh, WriteOptions};
use grainkit::pod::{file, PodModel};
use grainkit::protocols::pipeline::{pipeline, PipelineOptions, Stage, Surface};
use grainkit::protocols::MeshingChain;
use grainkit::study::generation::Summary;
use grainkit::{GkError, TriMesh};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;

mod report;
mod report_dem;
mod stages;
use report::{column, document, mean, ReportData};
use stages::*;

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
    #[arg(long, default_value_t = PipelineOptions::default().seed)]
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
    /// Isotropic directions of the radii (Ouhbi et al. 2017: d ≈ 800).
    #[arg(long, default_value_t = PipelineOptions::default().directions)]
    pub directions: usize,
    /// Generate from the fewest modes with ε(k) at most this.
    #[arg(long, default_value_t = PipelineOptions::default().error_level)]
    pub error_level: f64,
    /// Generated grains meshed for and compressed in the DEM [default: 40; 64 for --example
    /// nist-gravel, enough for Ouhbi et al.'s grains per D² in the smallest periodic cell].
    #[arg(long)]
    pub dem_grains: Option<usize>,
    /// Grain–grain friction coefficient of the compression.
    #[arg(long, default_value_t = PipelineOptions::default().compression.friction)]
    pub friction: f64,
    /// Simulated time limit of the compression (s).
    #[arg(long, default_value_t = PipelineOptions::default().compression.max_time)]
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

/// Grain i's files in a directory.
fn grain_path(dir: &Path, i: usize, ext: &str) -> PathBuf {
    dir.join(format!("grain_{i:05}.{ext}"))
}

pub fn run(mut a: Args) -> Result<(), GkError> {
    if a.grains < 3 || a.grains > grainkit::limits::MAX_GRAINS {
        return Err(GkError::InvalidArgument(format!(
            "--grains must be in 3..={}",
            grainkit::limits::MAX_GRAINS
        )));
    }
    let out = mkdir(&a.out)?;
    if let Some(e) = a.example {
        a.input = Some(example_input(e, &out)?);
        a.dem_grains = a.dem_grains.or(Some(64));
    }
    let defaults = PipelineOptions::default();
    let o = PipelineOptions {
        directions: a.directions,
        error_level: a.error_level,
        generated: a.generate,
        dem_grains: a.dem_grains.unwrap_or(defaults.dem_grains),
        seed: a.seed,
        compression: CompressionOptions {
            friction: a.friction,
            max_time: a.max_time,
            ..defaults.compression
        },
        ..defaults
    };
    o.check()?;
    let start = Instant::now();
    let input = inputs(&a, &out)?;
    let mut progress = Progress {
        bar: bar(0, "grains"),
        series: grainkit::dem::paraview::Series::new(&mkdir(&out.join("dem"))?, "grains"),
        total: Stage::ALL.len() + 1,
    };
    let ticks = progress.bar.clone();
    let p = pipeline(&input.grains, &o, &mut progress, &|| ticks.inc(1)).inspect_err(|_| {
        eprintln!(
            "grainkit: inputs: {} (grain i of the message is its i-th file in name order)",
            input.dir.display()
        )
    })?;
    progress.bar.finish_and_clear();
    write_files(&p, &mut progress.series, &out)?;
    // Inputs left out: those that could not be read, and those the library left out.
    let mut skipped = input.unreadable.clone();
    skipped.extend(
        p.skipped
            .iter()
            .map(|(i, e)| json!({"file": input.files[*i].display().to_string(), "error": e})),
    );
    let warnings = p.warnings.clone();
    for w in &warnings {
        eprintln!("grainkit: warning: {w}");
    }
    if !input.unreadable.is_empty() {
        eprintln!(
            "grainkit: warning: {} input files could not be read (summary.json, skipped)",
            input.unreadable.len()
        );
    }

    // The report.
    eprintln!("[{}/{}] report", progress.total, progress.total);
    let report_clock = Instant::now();
    let n = p.surfaces.len();
    let n_gen = p.generated.len();
    let k = p.modes;
    let (model, t) = (&p.model, &p.compression);
    let r = &t.result;
    let pk = &r.packing;
    let (rows_s, rows_k, rows_g) = (
        &p.described_scanned,
        &p.described_scanned_k,
        &p.described_generated,
    );
    let chain_error: Vec<f64> = p.chains.iter().map(|c| c.hausdorff_last).collect();
    // The compression's result as `dem compress` writes it, with the run's settings.
    let dem = crate::common::with_fields(
        r,
        json!({"friction": t.options.friction, "force": t.options.force,
               "section": t.options.section, "cell": t.cell,
               "seconds": t.compression_seconds}),
    );
    let faces_mean = |rows: &[DescribedFile]| mean(&column(rows, "large_faces"));
    let mut summary = json!({
        "out": out.display().to_string(),
        "grains": n,
        "generated": n_gen,
        "input": input.dir.display().to_string(),
        "skipped": skipped,
        "seed": a.seed,
        "directions": model.dimension(),
        "delta1": model.delta1(),
        "modes": k,
        "error_level": a.error_level,
        "epsilon_k": model.epsilon(k),
        "modes_for_error": {"0.1": model.modes_for_error(0.1), "0.05": model.modes_for_error(0.05),
                             "0.01": model.modes_for_error(0.01)},
        "generation": {"multiplier": p.multiplier},
        "ks": Value::Object(ks_json(&p.ks)),
        "ks_all_modes": Value::Object(ks_json(&p.ks_all_modes)),
        "generators": p.generators.iter().map(|g| json!({
            "method": g.method.name(),
            "p_k": g.rows.iter().map(|r| (r.descriptor.to_string(), json!(r.p_k))).collect::<serde_json::Map<_, _>>(),
            "passing": g.bar.passing, "copies": g.bar.copies,
            "nearest_scanned_median": g.distinctness.generated_median,
            "scanned_nearest_median": g.distinctness.scanned_median})).collect::<Vec<_>>(),
        "large_faces_mean": {"scanned": faces_mean(rows_s), "scanned_k": faces_mean(rows_k),
                             "generated": faces_mean(rows_g)},
        "meshing": {"grains": p.chains.len(), "faces": p.chains[0].stages().iter().map(|(n, m)| json!({"stage": n, "faces": m.face_count()})).collect::<Vec<_>>(),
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
        model,
        triangles: &p.quadrature.triangles,
        surfaces: &p.surfaces,
        skipped: skipped.len(),
        rows_s,
        rows_k,
        rows_g,
        ks: &p.ks,
        ks_all: &p.ks_all_modes,
        generators: &p.generators,
        chains: &p.chains,
        samples: &r.samples,
        result: r,
        options: &t.options,
        warnings: &warnings,
    })?;
    write_atomic(&report, |w| w.write_all(doc.to_html().as_bytes()))?;
    summary["figures"] = json!(doc.figure_count());
    summary["report"] = json!(report.display().to_string());
    let mut stages: Vec<Value> = p
        .stage_seconds
        .iter()
        .map(|(s, t)| json!({"stage": s.describe(), "seconds": t}))
        .collect();
    stages.push(json!({"stage": "report", "seconds": report_clock.elapsed().as_secs_f64()}));
    summary["stages"] = json!(stages);
    summary["seconds"] = json!(start.elapsed().as_secs_f64());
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
            pk.solid_fraction,
            pk.z[0],
            if r.equilibrium {
                "equilibrium"
            } else {
                "time limit"
            },
            r.time,
            report.display(),
            start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
