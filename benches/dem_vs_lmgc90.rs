//! grainkit's NSCD against LMGC90, per time step: the same pour run in both codes,
//! side by side in one run — n grainkit grains (50 shapes cycled, 30 faces each) dropped from
//! a lattice into a box of fixed blocks (tests/common/lmgc90_scenes.rs, the scene of the pile
//! cross-check), with dt = 1 ms, θ = 0.5, IQS_CLB with μ = 0.3, a 5 mm alert and gravity in
//! both. LMGC90 is the `compas_lmgc90` wheel (its Fortran core, non-periodic, POLYR bodies,
//! the triangle-intersection detection), timed around its own `compute_one_step` only, with
//! its NLGS sweeps counted by benches/lmgc90_nlgs_count.c.
//!
//! Equal settings: both stop NLGS at a tolerance of 1.666e-5 without relaxation (LMGC90's
//! relax 1; the wheel ships 1.666e-4 and 0.1, set_nlgs in tests/python/compas_lmgc90_scene.py
//! replaces them). What stays different: LMGC90 checks convergence every 50 sweeps (its
//! `QM/16` norm) where grainkit checks after every sweep (Σ‖ΔR‖/Σ‖R‖ over contacts), and
//! each code's own contact points (LMGC90 keeps at most 8 a pair).
//!
//! Run: `cargo bench --bench dem_vs_lmgc90` (GK_BENCH_GRAINS="50 200 1000",
//! GK_BENCH_STEPS=500). grainkit runs on one thread and on two, LMGC90 on one
//! (OMP_NUM_THREADS=1). Needs python3 with compas_lmgc90 and a C compiler.

#[path = "../tests/common/lmgc90_scenes.rs"]
mod scenes;

use scenes::{grainkit_scene, lmgc90_with, pile_of, GRAIN_ALERT};
use serde_json::json;
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

/// One code's run: per-step seconds, contact points and NLGS sweeps.
struct Run {
    seconds: Vec<f64>,
    points: Vec<usize>,
    sweeps: Vec<usize>,
    /// grainkit's split of the time (detection, assembly, solver, update).
    phases: Option<[f64; 4]>,
    /// grainkit's final state (positions and orientations), hashed bit for bit: equal across
    /// thread counts.
    state: Option<u64>,
}

impl Run {
    /// Mean seconds per step, points per step, sweeps per step and seconds per point-sweep
    /// over the steps `from..`.
    fn summary(&self, from: usize) -> (f64, f64, f64, f64) {
        let n = (self.seconds.len() - from) as f64;
        let t: f64 = self.seconds[from..].iter().sum();
        let p: usize = self.points[from..].iter().sum();
        let s: usize = self.sweeps[from..].iter().sum();
        let ps: usize = self.points[from..]
            .iter()
            .zip(&self.sweeps[from..])
            .map(|(p, s)| p * s)
            .sum();
        (t / n, p as f64 / n, s as f64 / n, t / ps.max(1) as f64)
    }
}

fn grainkit(blocks: &[scenes::Block], steps: usize, threads: usize) -> Run {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        let mut s = grainkit_scene(blocks, None, 0.3, GRAIN_ALERT);
        let mut run = Run {
            seconds: Vec::with_capacity(steps),
            points: Vec::with_capacity(steps),
            sweeps: Vec::with_capacity(steps),
            phases: None,
            state: None,
        };
        for _ in 0..steps {
            let clock = Instant::now();
            let r = s.step().expect("step");
            run.seconds.push(clock.elapsed().as_secs_f64());
            run.points.push(r.points);
            run.sweeps.push(r.nlgs.iterations);
        }
        let t = s.timing;
        run.phases = Some([t.detection, t.assembly, t.solver, t.update].map(|x| x / t.total()));
        run.state = Some(state_hash(&s));
        run
    })
}

fn lmgc90(blocks: &[scenes::Block], steps: usize, counter: &str) -> Run {
    let r = lmgc90_with(
        blocks,
        None,
        steps,
        0.3,
        GRAIN_ALERT,
        "wti",
        json!({"profile": true, "nlgs": {"tolerance": 1.666e-5, "relax": 1.0}}),
        &[
            ("LD_PRELOAD", counter),
            ("GK_NLGS_COUNTER", counter),
            ("OMP_NUM_THREADS", "1"),
        ],
    );
    let list = |k: &str| -> Vec<f64> {
        r["profile"][k]
            .as_array()
            .unwrap_or_else(|| panic!("LMGC90's profile has no {k}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    Run {
        seconds: list("step_seconds"),
        points: list("contacts").iter().map(|&x| x as usize).collect(),
        sweeps: list("sweeps").iter().map(|&x| x as usize).collect(),
        phases: None,
        state: None,
    }
}

/// FNV-1a over the bits of every grain's position and orientation.
fn state_hash(s: &grainkit::dem::scene::Scene) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for g in &s.grains {
        let q = g.pose.orientation;
        for x in g.pose.position.iter().chain(&[q.w, q.i, q.j, q.k]) {
            for b in x.to_bits().to_le_bytes() {
                h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
    }
    h
}

/// The sweep counter, compiled next to the build outputs.
fn counter() -> String {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = root.join("target/lmgc90_nlgs_count.so");
    let ok = Command::new("cc")
        .args(["-O2", "-shared", "-fPIC", "-o"])
        .arg(&out)
        .arg(root.join("benches/lmgc90_nlgs_count.c"))
        .arg("-ldl")
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    assert!(ok, "cc could not build the NLGS sweep counter");
    out.to_string_lossy().into_owned()
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| {
            c.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores")
}

fn main() {
    let sizes: Vec<u64> = std::env::var("GK_BENCH_GRAINS")
        .unwrap_or_else(|_| "50 200 1000".into())
        .split_whitespace()
        .map(|s| s.parse().expect("GK_BENCH_GRAINS: grain counts"))
        .collect();
    let steps: usize = std::env::var("GK_BENCH_STEPS")
        .map(|s| s.parse().expect("GK_BENCH_STEPS: a step count"))
        .unwrap_or(500);
    let counter = counter();
    println!(
        "grainkit vs LMGC90 (compas_lmgc90), a pour of n grains into a box, {steps} steps of \
         1 ms; {}",
        machine()
    );
    println!("phase: all steps, then the last fifth (the settled pile)");
    println!(
        "| n | code | threads | ms/step | points/step | sweeps/step | µs per point-sweep | \
         ms/step, last fifth | points | sweeps | LMGC90 ÷ grainkit per step |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for &n in &sizes {
        let m = (1..).find(|m| m * m * m >= n).unwrap();
        let blocks = pile_of(n, m, 50);
        let l = lmgc90(&blocks, steps, &counter);
        let runs = [
            ("LMGC90", 1, l),
            ("grainkit", 1, grainkit(&blocks, steps, 1)),
            ("grainkit", 2, grainkit(&blocks, steps, 2)),
        ];
        let late = steps - steps / 5;
        let lmgc = runs[0].2.summary(0).0;
        for (code, threads, r) in &runs {
            let (t, p, s, per) = r.summary(0);
            let (tl, pl, sl, _) = r.summary(late);
            println!(
                "| {n} | {code} | {threads} | {:.2} | {p:.0} | {s:.1} | {:.3} | {:.2} | {pl:.0} | \
                 {sl:.1} | {:.2} |",
                t * 1e3,
                per * 1e6,
                tl * 1e3,
                lmgc / t
            );
        }
        for (_, threads, r) in &runs[1..] {
            if let (Some(f), Some(h)) = (r.phases, r.state) {
                println!(
                    "  grainkit, {threads} thread(s), n = {n}: detection {:.0} %, assembly {:.0} %, \
                     solver {:.0} %, update {:.0} %; final state {h:016x}",
                    f[0] * 100.0,
                    f[1] * 100.0,
                    f[2] * 100.0,
                    f[3] * 100.0
                );
            }
        }
    }
}
