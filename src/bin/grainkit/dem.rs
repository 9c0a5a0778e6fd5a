//! `grainkit dem compress` and `grainkit export lmgc90`: seed 000's compression test on a
//! directory of grain meshes, and its LMGC90 deck.

use grainkit::dem::body::Polyhedron;
use grainkit::dem::compression::{self, deposit, prepare_grain, CompressionOptions, Sample};
use grainkit::mesh::io::{read_mesh, write_atomic};
use grainkit::{GkError, TriMesh};
use rayon::prelude::*;
use serde_json::json;
use std::path::{Path, PathBuf};

/// What both commands share: which grains, how they are made DEM-ready.
pub struct Grains {
    pub dir: PathBuf,
    pub count: usize,
    pub faces: usize,
    /// Metres per mesh unit (1e-3: meshes in mm).
    pub unit: f64,
    pub density: f64,
}

/// The first `count` meshes of the directory (cycled when there are fewer), hulled,
/// decimated to `faces` and convexified, in metres.
pub fn load(g: &Grains, files: &[PathBuf]) -> Result<Vec<Polyhedron>, GkError> {
    if files.is_empty() {
        return Err(GkError::InvalidArgument(format!(
            "{}: no grain meshes",
            g.dir.display()
        )));
    }
    if g.count == 0 || !(g.unit.is_finite() && g.unit > 0.0) {
        return Err(GkError::InvalidArgument(
            "--count must be ≥ 1 and --unit > 0".into(),
        ));
    }
    let bar = indicatif::ProgressBar::new(g.count as u64);
    bar.set_message("preparing grains");
    let out = (0..g.count)
        .into_par_iter()
        .map(|i| -> Result<Polyhedron, GkError> {
            let path = &files[i % files.len()];
            let m = read_mesh(path)?;
            let (v, f) = prepare_grain(&m, g.faces)?.into_parts();
            let v = v.iter().map(|p| p.map(|x| x * g.unit)).collect();
            let b = Polyhedron::new(&TriMesh::new(v, f)?, g.density)
                .map_err(|e| GkError::InvalidMesh(format!("{}: {e}", path.display())));
            bar.inc(1);
            b
        })
        .collect();
    bar.finish_and_clear();
    out
}

pub struct CompressArgs {
    pub grains: Grains,
    pub options: CompressionOptions,
    pub out: PathBuf,
    pub vtk_every: u64,
    pub csv_every: u64,
    pub json: bool,
}

/// Maps an I/O failure on `path` to [`GkError::Io`].
pub fn io(path: &Path) -> impl Fn(std::io::Error) -> GkError + '_ {
    move |e| GkError::Io {
        path: path.to_path_buf(),
        source: e,
    }
}

pub fn compress(a: CompressArgs, files: &[PathBuf]) -> Result<(), GkError> {
    let bodies = load(&a.grains, files)?;
    let o = a.options;
    let mut scene = deposit(bodies, &o)?;
    std::fs::create_dir_all(&a.out).map_err(io(&a.out))?;
    let start = std::time::Instant::now();
    let bar = indicatif::ProgressBar::new((o.max_time / o.dt).ceil() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {msg}")
            .expect("template"),
    );
    let mut rows = vec![Sample::CSV_HEADER.to_string()];
    let mut iterations = 0usize;
    let mut points = 0usize;
    let vtk = |scene: &grainkit::dem::scene::Scene| {
        let p = a.out.join(format!("grains_{:07}.vtk", scene.steps));
        write_atomic(&p, |w| compression::write_vtk(scene, w))
    };
    vtk(&scene)?;
    let r = compression::run(&mut scene, &o, a.csv_every, |s, x| {
        iterations += x.iterations;
        points += x.points;
        if s.steps % a.csv_every.max(1) == 0 {
            rows.push(x.csv_row());
        }
        if a.vtk_every > 0 && s.steps % a.vtk_every == 0 {
            vtk(s)?;
        }
        bar.set_position(s.steps);
        bar.set_message(format!(
            "ρ {:.3} K {:.1e}",
            x.solid_fraction, x.kinetic_ratio
        ));
        Ok(())
    })?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if let Some(last) = r.samples.last() {
        if rows
            .last()
            .map(|l| !l.starts_with(&format!("{},", last.step)))
            .unwrap_or(true)
        {
            rows.push(last.csv_row());
        }
    }
    vtk(&scene)?;
    let csv = a.out.join("timeseries.csv");
    write_atomic(&csv, |w| {
        for l in &rows {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })?;
    let p = &r.packing;
    let steps = r.steps.max(1) as f64;
    let v = json!({
        "grains": r.grains,
        "faces": a.grains.faces,
        "friction": o.friction,
        "force": o.force,
        "section": o.section,
        "dt": o.dt,
        "equilibrium": r.equilibrium,
        "time": r.time,
        "steps": r.steps,
        "solid_fraction": p.solid_fraction,
        "z1": p.z[0], "z2": p.z[1], "z3": p.z[2],
        "z_loaded": p.z_loaded,
        "rattler_fraction": p.rattler_fraction,
        "connectivity": p.connectivity,
        "wall_forces": r.wall_forces,
        "mean_diameter": r.mean_diameter,
        "benchmark": {
            "wall_seconds": wall,
            "steps_per_second": steps / wall,
            "contact_points_per_step": points as f64 / steps,
            "nlgs_iterations_per_step": iterations as f64 / steps,
        },
        "timeseries": csv.display().to_string(),
    });
    let text = serde_json::to_string_pretty(&v).expect("json");
    write_atomic(&a.out.join("result.json"), |w| writeln!(w, "{text}"))?;
    if a.json {
        println!("{text}");
    } else {
        println!(
            "{} grains, μ = {}: {} at t = {:.3} s ({} steps, {:.0} s wall)\n\
             ρ = {:.3}  z1 = {:.3}  z2 = {:.3}  z3 = {:.3}  x0 = {:.1} %",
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
            100.0 * p.rattler_fraction
        );
    }
    Ok(())
}

/// The initial compression sample as an LMGC90 DATBOX (and gen_sample.py beside it).
pub fn export_lmgc90(
    g: Grains,
    options: CompressionOptions,
    out: &Path,
    files: &[PathBuf],
) -> Result<(), GkError> {
    let density = g.density;
    let bodies = load(&g, files)?;
    let scene = deposit(bodies, &options)?;
    grainkit::dem::lmgc90::write_datbox(&scene, density, out)?;
    eprintln!(
        "{} grains + 2 walls -> {} (and gen_sample.py)",
        scene.grains.len(),
        out.display()
    );
    Ok(())
}
