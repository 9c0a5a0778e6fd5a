//! `grainkit dem compress` and `grainkit export lmgc90`: Ouhbi et al.'s compression test on a
//! directory of grain meshes, and its LMGC90 deck.

use crate::cli::*;
use crate::common::*;
use grainkit::dem::body::Polyhedron;
use grainkit::dem::compression::{self, CompressionOptions, Sample};
use grainkit::dem::scene::Scene;
use grainkit::mesh::io::{read_mesh, write_atomic};
use grainkit::protocols::{self, CompressionSetup, GrainPreparation, Observer};
use grainkit::GkError;
use rayon::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// What both commands share: which grains, how they are made DEM-ready.
pub struct Grains {
    pub dir: PathBuf,
    pub count: usize,
    pub preparation: GrainPreparation,
    /// The cell's side and force when given (else sized to the grains: `compression::sized`).
    pub section: Option<f64>,
    pub force: Option<f64>,
}

/// The first `count` meshes of the directory (cycled if fewer) as DEM bodies
/// (`protocols::prepare_grains`), read in parallel.
pub fn load(g: &Grains, files: &[PathBuf]) -> Result<Vec<Polyhedron>, GkError> {
    if files.is_empty() {
        return Err(GkError::InvalidArgument(format!(
            "{}: no grain meshes",
            g.dir.display()
        )));
    }
    let used = &files[..files.len().min(g.count.max(1))];
    let meshes = used
        .par_iter()
        .map(read_mesh)
        .collect::<Result<Vec<_>, _>>()?;
    let bar = progress(used.len(), "grains");
    bar.set_message("preparing");
    let name = |i: usize| used[i].display().to_string();
    let prepared =
        protocols::prepare_grains(&meshes, g.count, &g.preparation, &name, &|| bar.inc(1));
    bar.finish_and_clear();
    prepared
}

pub struct CompressArgs {
    pub grains: Grains,
    pub options: CompressionOptions,
    pub out: PathBuf,
    pub vtk_every: u64,
    pub csv_every: u64,
    pub json: bool,
}

/// `dem compress`'s observer: the progress bar, the time-series rows and the snapshots.
struct Files {
    bar: indicatif::ProgressBar,
    rows: Vec<String>,
    series: grainkit::dem::paraview::Series,
    csv_every: u64,
    vtk_every: u64,
}

impl Observer for Files {
    fn initial(
        &mut self,
        scene: &Scene,
        o: &CompressionOptions,
        cell: &compression::Cell,
    ) -> grainkit::Result<()> {
        if cell.fewer_layers() {
            eprintln!("grainkit: warning: {}", cell.periodic_minimum_warning());
        }
        self.bar = progress((o.max_time / o.dt).ceil() as usize, "steps");
        self.series.write(scene)
    }

    fn step(&mut self, s: &Scene, x: &Sample) -> grainkit::Result<()> {
        if s.steps % self.csv_every.max(1) == 0 {
            self.rows.push(x.csv_row());
        }
        if self.vtk_every > 0 && s.steps % self.vtk_every == 0 {
            self.series.write(s)?;
        }
        self.bar.set_position(s.steps);
        self.bar.set_message(format!(
            "ρ {:.3} K {:.1e}",
            x.solid_fraction, x.kinetic_ratio
        ));
        Ok(())
    }
}

pub fn compress(a: CompressArgs, files: &[PathBuf]) -> Result<(), GkError> {
    let clock = std::time::Instant::now();
    let bodies = load(&a.grains, files)?;
    let preparation_seconds = clock.elapsed().as_secs_f64();
    create_dir(&a.out)?;
    let mut files = Files {
        bar: indicatif::ProgressBar::hidden(),
        rows: vec![Sample::CSV_HEADER.to_string()],
        series: grainkit::dem::paraview::Series::new(&a.out, "grains"),
        csv_every: a.csv_every,
        vtk_every: a.vtk_every,
    };
    let setup = CompressionSetup {
        options: a.options,
        section: a.grains.section,
        force: a.grains.force,
        sample_every: a.csv_every,
    };
    let t = protocols::compression_test(bodies, &setup, &mut files)?;
    files.bar.finish_and_clear();
    if let Some(w) = t.deposition.as_ref().and_then(|d| d.unsettled_warning()) {
        eprintln!("grainkit: warning: {w}");
    }
    let (o, cell, r, scene) = (&t.options, &t.cell, &t.result, &t.scene);
    let mut rows = files.rows;
    let mut series = files.series;
    if let Some(last) = r.samples.last() {
        if rows
            .last()
            .map(|l| !l.starts_with(&format!("{},", last.step)))
            .unwrap_or(true)
        {
            rows.push(last.csv_row());
        }
    }
    series.write(scene)?;
    write_atomic(&a.out.join("contacts.csv"), |w| {
        grainkit::dem::paraview::write_contacts_csv(scene, w)
    })?;
    let csv = a.out.join("timeseries.csv");
    write_atomic(&csv, |w| {
        for l in &rows {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })?;
    let (wall, points, iterations) = (t.compression_seconds, t.contact_points, t.nlgs_iterations);
    let deposition_seconds = t.deposition_seconds;
    let deposition = t.deposition.as_ref();
    let p = &r.packing;
    let steps = r.steps.max(1) as f64;
    let v = with_fields(
        &r,
        json!({
            "faces": a.grains.preparation.faces,
            "friction": o.friction,
            "force": o.force,
            "section": o.section,
            "cell": cell,
            "dt": o.dt,
            "benchmark": {
                "preparation_seconds": preparation_seconds,
                "wall_seconds": wall,
                "steps_per_second": steps / wall,
                "seconds_per_step": wall / steps,
                "contact_points_per_step": points as f64 / steps,
                "nlgs_iterations_per_step": iterations as f64 / steps,
            },
            "timeseries": csv.display().to_string(),
            "paraview": series.pvd().display().to_string(),
            "deposition": deposition.map(|d| {
                let steps = d.steps.max(1) as f64;
                with_fields(&d, json!({
                    "wall_seconds": deposition_seconds,
                    "contact_points_per_step": d.contact_points as f64 / steps,
                    "nlgs_iterations_per_step": d.nlgs_iterations as f64 / steps,
                }))
            }),
        }),
    );
    let text = serde_json::to_string_pretty(&v).expect("json");
    write_atomic(&a.out.join("result.json"), |w| writeln!(w, "{text}"))?;
    if a.json {
        println!("{text}");
    } else {
        println!(
            "{} grains, μ = {}: {} at t = {:.3} s ({} steps, {:.0} s wall)\n\
             ρ = {:.3}  z1 = {:.3}  z2 = {:.3}  z3 = {:.3}  x0 = {:.1} %\n\
             as LMGC90's PRPRx classes them: z1 = {:.3}  z2 = {:.3}  z3 = {:.3}; \
             grains with < 2 contacts: {:.1} %",
            r.grains,
            o.friction,
            if r.equilibrium {
                "equilibrium"
            } else {
                "time limit"
            },
            r.time,
            r.steps,
            wall,
            p.solid_fraction,
            p.z[0],
            p.z[1],
            p.z[2],
            100.0 * p.rattler_fraction,
            p.z_lmgc90[0],
            p.z_lmgc90[1],
            p.z_lmgc90[2],
            100.0 * p.rattler_fraction_below_two
        );
    }
    Ok(())
}

/// The initial compression sample as an LMGC90 DATBOX, with command.py and gen_sample.py
/// beside it.
pub fn export_lmgc90(
    g: Grains,
    options: CompressionOptions,
    out: &Path,
    files: &[PathBuf],
) -> Result<(), GkError> {
    let bodies = load(&g, files)?;
    let setup = CompressionSetup {
        options,
        section: g.section,
        force: g.force,
        sample_every: 1,
    };
    let (_, cell, scene) = protocols::lmgc90_deck(bodies, &setup, out)?;
    if cell.fewer_layers() {
        eprintln!("grainkit: warning: {}", cell.periodic_minimum_warning());
    }
    eprintln!(
        "{} grains + 2 plates -> {} (and command.py, gen_sample.py beside it)",
        scene.grains.len(),
        out.display()
    );
    Ok(())
}

/// `grainkit dem compress`.
pub fn compress_command(a: DemCompressArgs) -> Result<(), GkError> {
    let DemCompressArgs {
        grains,
        out,
        dt,
        max_time,
        kinetic_threshold,
        compression_time,
        tolerance,
        iterations,
        vtk_every,
        csv_every,
        points,
        json,
    } = a;
    let files = mesh_files(&grains.grains_dir)?;
    let (g, mut o) = grains.split();
    o.points = points.rule();
    o.dt = dt;
    o.max_time = max_time;
    o.kinetic_threshold = kinetic_threshold;
    o.compression_time = compression_time;
    o.tolerance = tolerance;
    o.max_iterations = iterations;
    compress(
        CompressArgs {
            grains: g,
            options: o,
            out,
            vtk_every,
            csv_every,
            json,
        },
        &files,
    )?;

    Ok(())
}

/// `grainkit export lmgc90`.
pub fn export_command(a: ExportLmgc90Args) -> Result<(), GkError> {
    let ExportLmgc90Args { grains, out } = a;
    let files = mesh_files(&grains.grains_dir)?;
    let (g, o) = grains.split();
    export_lmgc90(g, o, &out, &files)?;

    Ok(())
}
