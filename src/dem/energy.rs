//! The energy audit of a DEM run: NSCD with Signorini and Coulomb (IQS_CLB) only
//! dissipates, so the kinetic energy of the grains and the moving walls may never exceed its
//! initial value plus the work done on the system by external forces — gravity on the grains
//! and the forces that push walls — accumulated step by step from the displacements
//! (W += Σ m g·Δx + Σ F Δs). [`Audit::record`] after each step tracks the largest excess
//! K − (K₀ + W) and fails, naming the step, when it passes the tolerance
//! (`tolerance` × (K₀ + max W) + an absolute floor for round-off): the default 1e-6 covers the
//! θ-scheme's rotation update, which is not exactly energy-consistent for spinning bodies.

use super::scene::{Scene, WallMotion};
use crate::error::{GkError, Result};
use nalgebra::Vector3;

/// Kinetic energy of the grains and of the walls that move.
pub fn kinetic_energy(scene: &Scene) -> f64 {
    scene.kinetic_energy()
        + scene
            .walls
            .iter()
            .map(|w| match w.motion {
                WallMotion::Pushed { mass, .. } => 0.5 * mass * w.velocity * w.velocity,
                WallMotion::Fixed => 0.0,
            })
            .sum::<f64>()
}

/// A running audit.
#[derive(Clone, Debug)]
pub struct Audit {
    pub initial: f64,
    /// Work of the external forces so far.
    pub work: f64,
    /// Largest work so far (the scale of the tolerance).
    pub max_work: f64,
    /// Largest K − (K₀ + W) seen, and at which step.
    pub max_excess: f64,
    pub worst_step: u64,
    pub tolerance: f64,
    positions: Vec<Vector3<f64>>,
    walls: Vec<f64>,
}

impl Audit {
    /// Start an audit of `scene` in its current state.
    pub fn new(scene: &Scene) -> Self {
        Audit {
            initial: kinetic_energy(scene),
            work: 0.0,
            max_work: 0.0,
            max_excess: f64::NEG_INFINITY,
            worst_step: 0,
            tolerance: 1e-6,
            positions: positions(scene),
            walls: scene
                .walls
                .iter()
                .map(|w| w.origin.dot(&w.normal))
                .collect(),
        }
    }

    /// Account for the step just taken; an error when the kinetic energy exceeds the bound.
    pub fn record(&mut self, scene: &Scene) -> Result<f64> {
        let g = scene.params.gravity;
        let now = positions(scene);
        let cell = scene.cell;
        for (i, gr) in scene.grains.iter().enumerate() {
            if gr.fixed {
                continue;
            }
            let mut d = now[i] - self.positions[i];
            // Positions wrap in a periodic cell: the displacement is the minimum image.
            if let Some(c) = cell {
                d[0] -= c.lx * (d[0] / c.lx).round();
                d[1] -= c.ly * (d[1] / c.ly).round();
            }
            self.work += gr.body.mass * g.dot(&d);
        }
        for (k, w) in scene.walls.iter().enumerate() {
            let s = w.origin.dot(&w.normal);
            if let WallMotion::Pushed { force, .. } = w.motion {
                self.work += force * (s - self.walls[k]);
            }
            self.walls[k] = s;
        }
        self.positions = now;
        self.max_work = self.max_work.max(self.work);
        let k = kinetic_energy(scene);
        let excess = k - (self.initial + self.work);
        if excess > self.max_excess {
            self.max_excess = excess;
            self.worst_step = scene.steps;
        }
        let allowed = self.tolerance * (self.initial + self.max_work) + 1e-14;
        if excess > allowed {
            return Err(GkError::Numerical(format!(
                "energy audit: at step {} (t = {:.4} s) the kinetic energy {k:.6e} J exceeds the \
                 initial {:.6e} J plus the external work {:.6e} J by {excess:.3e} J",
                scene.steps, scene.time, self.initial, self.work
            )));
        }
        Ok(excess)
    }
}

fn positions(scene: &Scene) -> Vec<Vector3<f64>> {
    scene.grains.iter().map(|g| g.pose.position).collect()
}
