//! `grainkit dem run`: an LMGC90 deck (DATBOX) run in grainkit's solver under the energy
//! audit, with its time series and final state.

use crate::cli::*;
use crate::common::*;
use grainkit::mesh::io::write_atomic;
use grainkit::GkError;
use serde_json::json;
use std::path::PathBuf;

/// `dem run`'s inputs.
pub struct DeckRun {
    pub datbox: PathBuf,
    pub dof: Option<PathBuf>,
    pub steps: u64,
    pub settings: grainkit::dem::lmgc90::convert::RunOptions,
    pub out: Option<PathBuf>,
    pub json: bool,
}

/// The time series `dem run` writes: a row every 10 steps.
struct Series {
    rows: Vec<String>,
    bar: indicatif::ProgressBar,
}

impl grainkit::protocols::DeckObserver for Series {
    fn step(
        &mut self,
        _: &grainkit::dem::scene::Scene,
        s: &grainkit::protocols::DeckSample,
    ) -> grainkit::Result<()> {
        if s.step % 10 == 0 {
            self.rows.push(format!(
                "{},{:.6},{:.6e},{:.6e},{},{},{}",
                s.step,
                s.time,
                s.kinetic_energy,
                s.work,
                s.grain_grain_points,
                s.grain_wall_points,
                s.nlgs_iterations
            ));
        }
        self.bar.inc(1);
        Ok(())
    }
}

/// Run an LMGC90 deck in grainkit's solver under the energy audit.
pub fn run_deck(a: DeckRun) -> Result<(), GkError> {
    use grainkit::dem::lmgc90::convert::Placement;
    let deck = grainkit::protocols::read_deck(&a.datbox, a.dof.as_deref())?;
    let mut series = Series {
        rows: vec![
            "step,time,kinetic_energy,work,grain_grain_points,grain_wall_points,nlgs_iterations"
                .to_string(),
        ],
        bar: progress(a.steps as usize, "steps"),
    };
    let r = grainkit::protocols::run_deck(&deck, &a.settings, a.steps, &mut series)?;
    series.bar.finish_and_clear();
    let d = &r.scene;
    let steps = a.steps.max(1) as f64;
    let v = json!({
        "datbox": a.datbox.display().to_string(),
        "bodies": deck.bodies.len(),
        "grains": d.scene.grains.len(),
        "walls": d.scene.walls.len(),
        "steps": d.scene.steps,
        "time": d.scene.time,
        "centres": r.centres,
        "grain_grain_points": d.scene.contact_points().0,
        "grain_wall_points": d.scene.contact_points().1,
        "kinetic_energy": r.kinetic_energy,
        "external_work": r.external_work,
        "energy_excess_max": r.energy_excess,
        "packing": r.packing,
        "window": r.window,
        "benchmark": {
            "seconds_per_step": r.seconds / steps,
            "contact_points_per_step": r.contact_points as f64 / steps,
            "nlgs_iterations_per_step": r.nlgs_iterations as f64 / steps,
        },
    });
    let text = serde_json::to_string_pretty(&v).expect("json");
    if let Some(out) = &a.out {
        create_dir(out)?;
        write_atomic(&out.join("run.json"), |w| writeln!(w, "{text}"))?;
        write_atomic(&out.join("timeseries.csv"), |w| {
            for l in &series.rows {
                writeln!(w, "{l}")?;
            }
            Ok(())
        })?;
    }
    if a.json {
        println!("{text}");
    } else {
        println!(
            "{} bodies ({} grains, {} walls), {} steps to t = {:.4} s in {:.2} s: \
             {} grain-grain and {} grain-wall contact points",
            deck.bodies.len(),
            d.scene.grains.len(),
            d.scene.walls.len(),
            d.scene.steps,
            d.scene.time,
            r.seconds,
            d.scene.contact_points().0,
            d.scene.contact_points().1
        );
        if let (Some(p), Some(w)) = (&r.packing, &r.window) {
            println!(
                "solid fraction {:.4}; x0 {:.3} at the last step, {:.3} with the loads over the \
                 last 0.02 s",
                p.solid_fraction, p.rattler_fraction, w.rattler_fraction
            );
        }
        for (i, c) in r.centres.iter().enumerate() {
            if matches!(d.placement[i], Placement::Wall(_)) {
                println!(
                    "body {}: plate centre at ({:.6}, {:.6}, {:.6})",
                    i + 1,
                    c[0],
                    c[1],
                    c[2]
                );
            }
        }
    }
    Ok(())
}

/// `grainkit dem run`.
pub fn run_command(a: DeckRunArgs) -> Result<(), GkError> {
    run_deck(DeckRun {
        datbox: a.datbox,
        dof: a.dof,
        steps: a.steps,
        settings: grainkit::dem::lmgc90::convert::RunOptions {
            solver: grainkit::dem::solver::NlgsOptions {
                dt: a.dt,
                theta: a.theta,
                tolerance: a.tolerance,
                max_iterations: a.iterations,
                max_correction: 0.0,
                velocity_recovery: false,
            },
            points: a.points.rule(),
            gravity: a.gravity,
            cell: a
                .periodic
                .map(|p| grainkit::dem::broad::PeriodicCell { lx: p[0], ly: p[1] }),
        },
        out: a.out,
        json: a.json,
    })
}
