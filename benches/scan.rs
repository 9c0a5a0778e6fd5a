//! Benchmark (b) of the POD issue: scans of 300,000 points, end to end from the .xyz file to
//! the row of the radii matrix (read, statistical outlier removal, surface, centre of mass
//! and principal axes, 800 ray-cast radii), grains in parallel so both cores are busy, for
//! both meshers: the α-shape (default) and radial binning. Goal: under 1 s per grain (met by
//! radial binning; the α-shape mesher costs a few seconds, see docs/benchmarks.md).
//! `cargo bench --bench scan`; GK_BENCH_SCANS (40) and GK_BENCH_POINTS (300000) change the
//! sizes. The scans are written first (not timed).

use grainkit::mesh::io::{read_cloud, write_cloud, WriteOptions};
use grainkit::pod::radii::principal_radii;
use grainkit::scan::{alpha_mesh, outliers, preprocess, radial, Mesher, ScanOptions};
use grainkit::sphere::directions::repulsion;
use grainkit::synth::{grain, SynthOptions};
use rayon::prelude::*;
use std::time::Instant;

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let n = env("GK_BENCH_SCANS", 40);
    let points = env("GK_BENCH_POINTS", 300_000);
    let dir = tempfile::tempdir().expect("temp dir");
    let o = SynthOptions {
        points,
        ..SynthOptions::ellipsoid()
    };
    let t = Instant::now();
    let files: Vec<_> = (0..n as u64)
        .into_par_iter()
        .map(|i| {
            let g = grain(2026, i, &o).expect("synth");
            let f = dir.path().join(format!("scan_{i:04}.xyz"));
            write_cloud(&f, &g.scan, &WriteOptions::default()).expect("write");
            f
        })
        .collect();
    eprintln!(
        "wrote {n} scans of {points} points in {:.1} s",
        t.elapsed().as_secs_f64()
    );
    let dirs = repulsion(800, 100);
    for so in [
        ScanOptions::standard(),
        ScanOptions::radial(Default::default()),
    ] {
        run(&files, &dirs, &so, points);
    }
}

fn run(files: &[std::path::PathBuf], dirs: &[[f64; 3]], so: &ScanOptions, points: usize) {
    let n = files.len();
    // One grain, stage by stage (all threads on it).
    let f = &files[0];
    let t = Instant::now();
    let cloud = read_cloud(f).expect("read");
    let t_read = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let split = outliers::statistical_outliers(cloud.points(), &so.outliers.unwrap()).unwrap();
    let t_sor = t.elapsed().as_secs_f64();
    let kept = split.kept_points(cloud.points());
    let t = Instant::now();
    let (mesh, what) = match &so.mesher {
        Mesher::Alpha(a) => {
            let r = alpha_mesh::reconstruct(&kept, a).unwrap();
            let what = format!("alpha-shape, α = {:.3}", r.alpha);
            (r.mesh, what)
        }
        Mesher::Radial(o) => {
            let r = radial::reconstruct(&kept, o).unwrap();
            let what = format!("radial, {} bins, {} passes", r.bins, r.iterations);
            (r.mesh, what)
        }
    };
    let t_rec = t.elapsed().as_secs_f64();
    let t = Instant::now();
    principal_radii(&mesh, dirs).unwrap();
    let t_radii = t.elapsed().as_secs_f64();
    println!(
        "one grain: read {t_read:.3} s, outliers {t_sor:.3} s, surface {t_rec:.3} s ({what}, {} faces), radii {t_radii:.3} s",
        mesh.face_count()
    );

    // All grains, in parallel.
    let t = Instant::now();
    let rows: Vec<Vec<f64>> = files
        .par_iter()
        .map(|f| {
            let p = preprocess(&read_cloud(f).expect("read"), so).expect("preprocess");
            principal_radii(&p.mesh, dirs).expect("radii").radii
        })
        .collect();
    let wall = t.elapsed().as_secs_f64();
    assert_eq!(rows.len(), n);
    println!(
        "{n} scans x {points} points -> {n} x 800 radii: {wall:.1} s wall on {} threads, \
         {:.3} s per grain",
        rayon::current_num_threads(),
        wall / n as f64
    );
}
