//! One cell of Ouhbi et al. (2017)'s Table 3 end to end, as a user waits for it: 300 grains
//! generated from the POD of the built-in crushed rock (`synth --grains 300 --seed 1
//! --resolution 12`, the POD on 800 directions, 300 grains at N = 11 modes by the
//! face-keeping KDE, seed 7: the full-size decks of docs/dem.md), each made a 100-face DEM
//! polyhedron, then the compression test (`protocols::compression_test`: the cell sized to
//! the grains, the circumscribed spheres deposited, the upper plate pushed to equilibrium at
//! the default loading time) for each friction and thread count. Prints the wall time of the
//! deposition and of the compression, the steps, contact points and NLGS iterations per step,
//! where the compression's time goes (detection, assembly, solve, update) and ρ.
//!
//! Run: `cargo bench --bench table3_cell` (GK_BENCH_FRICTIONS="0 0.3 0.8",
//! GK_BENCH_THREADS="1 2", GK_BENCH_GRAINS=300; GK_BENCH_DEPOSITION_ONLY=1 stops after the
//! deposition).

use grainkit::protocols::{compression_test, CompressionSetup, Observer};
use grainkit::synth::{population, SynthOptions};
use grainkit::{
    principal_radii, voronoi_quadrature, CompressionOptions, GenerateOptions, Generator,
    GrainPreparation, PodModel,
};
use rayon::prelude::*;
use std::time::Instant;

fn list<T: std::str::FromStr>(name: &str, default: &str) -> Vec<T> {
    std::env::var(name)
        .unwrap_or_else(|_| default.into())
        .split_whitespace()
        .map(|s| s.parse().unwrap_or_else(|_| panic!("{name}: {s}")))
        .collect()
}

/// Sums the compression's step timings as the steps go.
#[derive(Default)]
struct Phases {
    detection: f64,
    assembly: f64,
    solver: f64,
    update: f64,
    last: grainkit::dem::scene::StepTiming,
}

impl Observer for Phases {
    fn initial(
        &mut self,
        scene: &grainkit::Scene,
        _: &CompressionOptions,
        _: &grainkit::dem::compression::Cell,
    ) -> grainkit::Result<()> {
        // The scene's timings so far are the deposition's.
        self.last = scene.timing;
        Ok(())
    }

    fn step(
        &mut self,
        scene: &grainkit::Scene,
        _: &grainkit::dem::compression::Sample,
    ) -> grainkit::Result<()> {
        let t = scene.timing;
        self.detection += t.detection - self.last.detection;
        self.assembly += t.assembly - self.last.assembly;
        self.solver += t.solver - self.last.solver;
        self.update += t.update - self.last.update;
        self.last = t;
        Ok(())
    }
}

fn main() {
    let frictions: Vec<f64> = list("GK_BENCH_FRICTIONS", "0 0.3 0.8");
    let threads: Vec<usize> = list("GK_BENCH_THREADS", "1 2");
    let n: usize = list("GK_BENCH_GRAINS", "300")[0];
    let clock = Instant::now();
    let synth = SynthOptions {
        resolution: 12,
        ..Default::default()
    };
    let scanned = population(n, 1, &synth).expect("synth");
    let q = voronoi_quadrature(&grainkit::repulsion(800, 100)).expect("directions");
    let radii: Vec<Vec<f64>> = scanned
        .par_iter()
        .map(|g| {
            principal_radii(&g.mesh, &q.directions)
                .expect("radii")
                .radii
        })
        .collect();
    let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone()).expect("POD");
    let g = Generator::new(
        &model,
        &GenerateOptions {
            modes: 11,
            kernel: grainkit::generate::kde::Kernel::SoizeFaces,
            ..Default::default()
        },
    )
    .expect("generator");
    let meshes: Vec<grainkit::TriMesh> = (0..n as u64)
        .into_par_iter()
        .map(|i| {
            model
                .mesh(&g.draw(7, i).expect("draw").radii, &q.triangles)
                .expect("mesh")
        })
        .collect();
    let bodies = grainkit::prepare_grains(
        &meshes,
        n,
        &GrainPreparation::default(),
        &|i| format!("grain {i}"),
        &|| {},
    )
    .expect("DEM grains");
    println!(
        "Table 3 cell end to end: {n} grains (N = 11), 100 faces, the default loading; grains \
         made in {:.1} s",
        clock.elapsed().as_secs_f64()
    );
    println!(
        "| μ | threads | deposition s | dep. steps | dep. NLGS it/step | compression s | steps | points/step | NLGS it/step | \
         detection | assembly | solve | update | ρ | equilibrium t (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for &mu in &frictions {
        for &t in &threads {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .expect("thread pool");
            let setup = CompressionSetup {
                options: CompressionOptions {
                    friction: mu,
                    ..Default::default()
                },
                sample_every: 100,
                ..Default::default()
            };
            if std::env::var_os("GK_BENCH_DEPOSITION_ONLY").is_some() {
                let d = pool
                    .install(|| grainkit::protocols::deposit(bodies.clone(), &setup))
                    .expect("deposition");
                let dep = d.deposit.expect("a deposition");
                println!(
                    "| {mu} | {t} | {:.1} | {} | {:.0} | (deposition only; {:.0} points/step) |",
                    d.seconds,
                    dep.steps,
                    dep.nlgs_iterations as f64 / dep.steps.max(1) as f64,
                    dep.contact_points as f64 / dep.steps.max(1) as f64,
                );
                continue;
            }
            let mut phases = Phases::default();
            let r = pool
                .install(|| compression_test(bodies.clone(), &setup, &mut phases))
                .expect("compression test");
            let steps = r.result.steps.max(1) as f64;
            let total = phases.detection + phases.assembly + phases.solver + phases.update;
            let share = |x: f64| format!("{:.0} %", 100.0 * x / total.max(f64::MIN_POSITIVE));
            println!(
                "| {mu} | {t} | {:.1} | {} | {:.0} | {:.1} | {} | {:.0} | {:.0} | {} | {} | {} | {} | {:.3} | {} |",
                r.deposition_seconds,
                r.deposition.as_ref().map_or(0, |d| d.steps),
                r.deposition.as_ref().map_or(0.0, |d| {
                    d.nlgs_iterations as f64 / d.steps.max(1) as f64
                }),
                r.compression_seconds,
                r.result.steps,
                r.contact_points as f64 / steps,
                r.nlgs_iterations as f64 / steps,
                share(phases.detection),
                share(phases.assembly),
                share(phases.solver),
                share(phases.update),
                r.result.packing.solid_fraction,
                if r.result.equilibrium {
                    format!("{:.3}", r.result.time)
                } else {
                    format!("none by {:.1}", r.result.time)
                },
            );
        }
    }
}
