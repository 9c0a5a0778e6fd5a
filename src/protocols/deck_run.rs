//! An LMGC90 deck (a DATBOX folder, and optionally the state an LMGC90 run reached) run in
//! grainkit's NSCD solver (Jean, "The non-smooth contact dynamics method", CMAME 1999; the
//! Moreau–Jean scheme and NLGS as LMGC90 runs them) under the energy audit: [`read_deck`],
//! then [`run_deck`] for a number of steps, each shown to a [`DeckObserver`]. A deck with a
//! bottom and an upper plate (a compression deck) also gets the packing statistics of Ouhbi et al. (2017, §4),
//! from the last step's contact loads and from the loads over the last 0.02 s.

use crate::dem::compression::{self, Packing, FORCE_WINDOW};
use crate::dem::contact_loads::LoadWindow;
use crate::dem::energy::{kinetic_energy, Audit};
use crate::dem::lmgc90::convert::{scene_from_deck, DeckScene, Placement, RunOptions};
use crate::dem::lmgc90::read::{read_datbox, read_dof_into};
use crate::dem::lmgc90::Deck;
use crate::dem::scene::{Scene, StepResult};
use crate::error::{GkError, Result};
use crate::mesh::Point3;
use std::path::Path;
use std::time::Instant;

/// The deck in the DATBOX folder `datbox`, its state replaced by the DOF file `dof` when
/// given (LMGC90's `OUTBOX/DOF.LAST` or a `DOF.OUT.n`: to continue the state an LMGC90 run
/// reached).
pub fn read_deck(datbox: &Path, dof: Option<&Path>) -> Result<Deck> {
    let mut deck = read_datbox(datbox)?;
    if let Some(dof) = dof {
        read_dof_into(&mut deck, dof)?;
    }
    Ok(deck)
}

/// One step of a deck run, as the observer sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeckSample {
    pub step: u64,
    pub time: f64,
    /// Kinetic energy (J) and the work of the external forces since the start (J).
    pub kinetic_energy: f64,
    pub work: f64,
    /// Contact points of the step, grain–grain and grain–wall.
    pub grain_grain_points: usize,
    pub grain_wall_points: usize,
    pub nlgs_iterations: usize,
}

/// Watches a [`run_deck`]; an error ends the run with it ([`GkError::Cancelled`] for a
/// user's cancel).
pub trait DeckObserver {
    fn step(&mut self, _scene: &Scene, _sample: &DeckSample) -> Result<()> {
        Ok(())
    }
}

/// Watches nothing.
impl DeckObserver for () {}

/// What a deck run gives: the scene as it ended (with where each deck body went), the deck
/// bodies' centres, the energy audit, the packing of a compression deck and the timings.
#[derive(Clone, Debug)]
pub struct DeckRun {
    pub scene: DeckScene,
    /// Each deck body's centre, in the deck's order (a plate's behind its contact plane by
    /// its half-thickness, as LMGC90 places the node).
    pub centres: Vec<Point3>,
    pub kinetic_energy: f64,
    /// The external forces' work (J) and the largest excess of kinetic energy over its
    /// initial value plus that work (J; ≤ 0 up to round-off).
    pub external_work: f64,
    pub energy_excess: f64,
    /// For a compression deck (grains between a bottom plate and an upper one) run at least
    /// one step: the packing by the last step's loads, and by the loads averaged over the
    /// last 0.02 s.
    pub packing: Option<Packing>,
    pub window: Option<Packing>,
    pub seconds: f64,
    /// Contact points and NLGS iterations summed over the steps.
    pub contact_points: usize,
    pub nlgs_iterations: usize,
}

/// Runs `deck` for `steps` steps with `settings` under the energy audit (an error when the
/// kinetic energy grows beyond the work done), each step shown to `observer`.
pub fn run_deck(
    deck: &Deck,
    settings: &RunOptions,
    steps: u64,
    observer: &mut dyn DeckObserver,
) -> Result<DeckRun> {
    if !(settings.solver.dt.is_finite() && settings.solver.dt > 0.0) {
        return Err(GkError::InvalidArgument(format!(
            "time step {} must be finite and > 0",
            settings.solver.dt
        )));
    }
    let mut d = scene_from_deck(deck, settings)?;
    let plates = d.scene.walls.len() == 2;
    let window = (FORCE_WINDOW / settings.solver.dt).ceil().max(1.0) as usize;
    let mut loads = LoadWindow::new(window);
    let mut audit = Audit::new(&d.scene);
    let (mut points, mut iterations) = (0, 0);
    let clock = Instant::now();
    for _ in 0..steps {
        let r: StepResult = d.scene.step()?;
        // The audit has just summed the kinetic energy: K = excess + K0 + W.
        let kinetic = audit.record(&d.scene)? + audit.initial + audit.work;
        if plates {
            loads.push(&d.scene);
        }
        points += r.points;
        iterations += r.nlgs.iterations;
        let (gg, gw) = d.scene.contact_points();
        observer.step(
            &d.scene,
            &DeckSample {
                step: d.scene.steps,
                time: d.scene.time,
                kinetic_energy: kinetic,
                work: audit.work,
                grain_grain_points: gg,
                grain_wall_points: gw,
                nlgs_iterations: r.nlgs.iterations,
            },
        )?;
    }
    let seconds = clock.elapsed().as_secs_f64();
    let centres = d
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
    // A compression deck: grains between a bottom plate and an upper one above it.
    let packing = (plates && d.scene.steps > 0)
        .then(|| compression::try_packing(&d.scene).ok())
        .flatten();
    let window = packing
        .as_ref()
        .map(|_| compression::packing_of(&d.scene, &loads.loads(), Default::default()));
    Ok(DeckRun {
        kinetic_energy: kinetic_energy(&d.scene),
        external_work: audit.work,
        energy_excess: if steps == 0 { 0.0 } else { audit.max_excess },
        scene: d,
        centres,
        packing,
        window,
        seconds,
        contact_points: points,
        nlgs_iterations: iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn golden() -> Deck {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lmgc90-datbox/DATBOX");
        read_deck(&dir, None).unwrap()
    }

    struct StopAt(u64, Vec<DeckSample>);
    impl DeckObserver for StopAt {
        fn step(&mut self, _: &Scene, s: &DeckSample) -> Result<()> {
            self.1.push(*s);
            if s.step >= self.0 {
                return Err(GkError::Cancelled(format!("stopped at step {}", s.step)));
            }
            Ok(())
        }
    }

    #[test]
    fn the_observer_sees_every_step_and_can_stop_the_run() {
        let deck = golden();
        let mut stop = StopAt(3, Vec::new());
        let e = run_deck(&deck, &RunOptions::default(), 10, &mut stop).unwrap_err();
        assert!(matches!(e, GkError::Cancelled(_)), "{e}");
        assert_eq!(stop.1.iter().map(|s| s.step).collect::<Vec<_>>(), [1, 2, 3]);
        let r = run_deck(&deck, &RunOptions::default(), 2, &mut ()).unwrap();
        assert_eq!(r.scene.scene.steps, 2);
        assert_eq!(r.centres.len(), deck.bodies.len());
        let bad = RunOptions {
            solver: crate::dem::solver::NlgsOptions {
                dt: 0.0,
                ..RunOptions::default().solver
            },
            ..RunOptions::default()
        };
        assert!(run_deck(&deck, &bad, 1, &mut ()).is_err());
    }
}
