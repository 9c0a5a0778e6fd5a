//! How grainkit's step cost grows with the number of grains: Ouhbi et al.'s
//! compression test (`dem compress`'s defaults: μ = 0.3, dt = 2e-4 s, 100-face grains) at
//! n = 100, 300, 1000, 3000 grains in the cell sized to them (`compression::sized`: Ouhbi et al.
//! (2017)'s 2.15 grains per D² and 5.56 kPa), timed over the first `GK_BENCH_TIME` seconds
//! (0.3) of the compression on one thread, the grains' preparation and initial state
//! excluded. The grains are 100 built-in crushed grains (`synth --seed 1`), cycled. Prints µs
//! per grain-step, contact points and NLGS sweeps per step, and where the time goes
//! (`Scene::timing`).
//!
//! Run: `cargo bench --bench dem_growth` (GK_BENCH_GRAINS="100 300 1000 3000",
//! GK_BENCH_TIME=0.3, GK_BENCH_START=deposit|lattice: Ouhbi et al.'s deposited spheres, the
//! default, or the dilute lattice, whose first 0.3 s hold few contacts).

use grainkit::dem::body::Polyhedron;
use grainkit::dem::compression::{
    dem_body, deposit, prepare_grain, sized, CompressionOptions, InitialState,
};
use grainkit::synth::{population, SynthOptions};
use rayon::prelude::*;
use std::time::Instant;

fn main() {
    let sizes: Vec<usize> = std::env::var("GK_BENCH_GRAINS")
        .unwrap_or_else(|_| "100 300 1000 3000".into())
        .split_whitespace()
        .map(|s| s.parse().expect("GK_BENCH_GRAINS: grain counts"))
        .collect();
    let time: f64 = std::env::var("GK_BENCH_TIME")
        .map(|s| s.parse().expect("GK_BENCH_TIME: seconds"))
        .unwrap_or(0.3);
    let initial = match std::env::var("GK_BENCH_START").as_deref() {
        Ok("lattice") => InitialState::Lattice,
        _ => InitialState::DepositedSpheres,
    };
    let so = SynthOptions::default();
    let clock = Instant::now();
    let shapes: Vec<Polyhedron> = population(100, 1, &so)
        .expect("synth")
        .par_iter()
        .map(|g| {
            let m = prepare_grain(&g.mesh, 100).expect("prepare");
            dem_body(&m, 1e-3, 2700.0).expect("body")
        })
        .collect();
    println!(
        "grainkit's compression step against the grain count: 100 crushed grains cycled, \
         {initial:?} start, the first {time} s of the compression, one thread ({:.1} s to \
         make the grains)",
        clock.elapsed().as_secs_f64()
    );
    println!(
        "| grains | cell side (m) | steps | µs per grain-step | points/step | sweeps/step | \
         detection | assembly | solver | update | initial state s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("thread pool");
    for &n in &sizes {
        let bodies: Vec<Polyhedron> = (0..n).map(|i| shapes[i % shapes.len()].clone()).collect();
        let base = CompressionOptions {
            initial,
            ..Default::default()
        };
        let (o, cell) = sized(base, &bodies, None, None).expect("cell");
        let made = Instant::now();
        let mut scene = deposit(bodies, &o).expect("initial state");
        let made = made.elapsed().as_secs_f64();
        let steps = (time / o.dt).round() as usize;
        let (mut points, mut sweeps) = (0usize, 0usize);
        pool.install(|| {
            for _ in 0..steps {
                let r = scene.step().expect("step");
                points += r.points;
                sweeps += r.nlgs.iterations;
            }
        });
        let t = scene.timing;
        let share = |x: f64| format!("{:.0} %", 100.0 * x / t.total());
        println!(
            "| {n} | {:.3} | {steps} | {:.1} | {:.0} | {:.1} | {} | {} | {} | {} | {made:.0} |",
            cell.side,
            1e6 * t.total() / (n * steps) as f64,
            points as f64 / steps as f64,
            sweeps as f64 / steps as f64,
            share(t.detection),
            share(t.assembly),
            share(t.solver),
            share(t.update),
        );
    }
}
