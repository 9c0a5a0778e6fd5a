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
    pub settings: grainkit::dem::lmgc90::convert::RunSettings,
    pub out: Option<PathBuf>,
    pub json: bool,
}

/// Run an LMGC90 deck in grainkit's solver under the energy audit.
pub fn run_deck(a: DeckRun) -> Result<(), GkError> {
    use grainkit::dem::lmgc90::convert::{scene_from_deck, Placement};
    let mut deck = grainkit::dem::lmgc90::read::read_datbox(&a.datbox)?;
    if let Some(dof) = &a.dof {
        grainkit::dem::lmgc90::read::read_dof_into(&mut deck, dof)?;
    }
    let mut d = scene_from_deck(&deck, &a.settings)?;
    // The packing statistics of a compression deck (a bottom and an upper plate), the
    // contacts' loads averaged over the last 0.02 s as `dem compress` reports them.
    let window = (grainkit::dem::compression::FORCE_WINDOW / a.settings.solver.dt).ceil();
    let mut loads = grainkit::dem::contact_loads::LoadWindow::new(window.max(1.0) as usize);
    let plates = d.scene.walls.len() == 2;
    let mut audit = grainkit::dem::energy::Audit::new(&d.scene);
    let bar = progress(a.steps as usize, "steps");
    let mut rows = vec![
        "step,time,kinetic_energy,work,grain_grain_points,grain_wall_points,nlgs_iterations"
            .to_string(),
    ];
    let (mut points, mut iterations) = (0usize, 0usize);
    let start = std::time::Instant::now();
    for _ in 0..a.steps {
        let r = d.scene.step()?;
        audit.record(&d.scene)?;
        if plates {
            loads.push(&d.scene);
        }
        points += r.points;
        iterations += r.nlgs.iterations;
        if d.scene.steps % 10 == 0 {
            rows.push(format!(
                "{},{:.6},{:.6e},{:.6e},{},{},{}",
                d.scene.steps,
                d.scene.time,
                grainkit::dem::energy::kinetic_energy(&d.scene),
                audit.work,
                d.scene.contact_points().0,
                d.scene.contact_points().1,
                r.nlgs.iterations
            ));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let steps = a.steps.max(1) as f64;
    // Each deck body's centre now (plates: behind their contact plane by the half-thickness).
    let centres: Vec<[f64; 3]> = d
        .placement
        .iter()
        .map(|p| match *p {
            Placement::Grain(i) => d.scene.grains[i].pose.position.into(),
            Placement::Wall(k) => {
                let w = &d.scene.walls[k];
                let t = d.plate_offsets[k];
                [0, 1, 2].map(|j| w.origin[j] - w.normal[j] * t)
            }
        })
        .collect();
    let plates = plates && d.scene.steps > 0;
    let packing = plates.then(|| grainkit::dem::compression::packing(&d.scene));
    let window = plates.then(|| {
        grainkit::dem::compression::packing_of(&d.scene, &loads.loads(), Default::default())
    });
    let v = json!({
        "datbox": a.datbox.display().to_string(),
        "bodies": deck.bodies.len(),
        "grains": d.scene.grains.len(),
        "walls": d.scene.walls.len(),
        "steps": d.scene.steps,
        "time": d.scene.time,
        "centres": centres,
        "grain_grain_points": d.scene.contact_points().0,
        "grain_wall_points": d.scene.contact_points().1,
        "kinetic_energy": grainkit::dem::energy::kinetic_energy(&d.scene),
        "external_work": audit.work,
        "energy_excess_max": audit.max_excess,
        "packing": packing,
        "window": window,
        "benchmark": {
            "seconds_per_step": wall / steps,
            "contact_points_per_step": points as f64 / steps,
            "nlgs_iterations_per_step": iterations as f64 / steps,
        },
    });
    let text = serde_json::to_string_pretty(&v).expect("json");
    if let Some(out) = &a.out {
        create_dir(out)?;
        write_atomic(&out.join("run.json"), |w| writeln!(w, "{text}"))?;
        write_atomic(&out.join("timeseries.csv"), |w| {
            for l in &rows {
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
            wall,
            d.scene.contact_points().0,
            d.scene.contact_points().1
        );
        if let (Some(p), Some(w)) = (&packing, &window) {
            println!(
                "solid fraction {:.4}; x0 {:.3} at the last step, {:.3} with the loads over the \
                 last 0.02 s",
                p.solid_fraction, p.rattler_fraction, w.rattler_fraction
            );
        }
        for (i, c) in centres.iter().enumerate() {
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
        settings: grainkit::dem::lmgc90::convert::RunSettings {
            solver: grainkit::dem::solver::NlgsParams {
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
