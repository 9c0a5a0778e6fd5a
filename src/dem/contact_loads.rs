//! Which contacts carry force, over the last steps rather than the last one.
//!
//! Under Moreau–Jean time stepping (θ = 0.5, NLGS stopped at its iteration cap) a resting
//! contact can chatter: its gap opens by a rounding's worth in one step, which then carries
//! nothing, and the next step carries the load of both. A packing whose walls carry F0 on
//! average can so have a last step in which most contacts are unloaded; counted on that step
//! alone, most grains look like rattlers. LMGC90 shows the same (its exported `command.py`
//! counts contacts the same way). A contact here carries force when its largest point
//! impulse, averaged over the window's steps, passes the threshold; its classes are the most
//! points it had in one step of the window.

use super::scene::{ClassCounts, Entity, Scene};
use std::collections::{HashMap, VecDeque};

/// One contact's load: a pair, its largest point's normal impulse (mean over the steps it is
/// taken over), its detected class (0 simple, 1 double, 2 triple), the points LMGC90's
/// PRPRx rule gives it and how many of its points carry force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLoad {
    pub a: Entity,
    pub b: Entity,
    pub impulse: f64,
    pub class: usize,
    pub lmgc90_points: usize,
    pub loaded_points: usize,
}

/// The contacts of the scene's last step.
pub fn step_loads(scene: &Scene) -> Vec<ContactLoad> {
    let mut v = Vec::new();
    fill(scene, &mut v);
    v
}

/// [`step_loads`] into `out`, replacing what it held.
fn fill(scene: &Scene, out: &mut Vec<ContactLoad>) {
    let threshold = scene.force_threshold();
    out.clear();
    out.extend(scene.contacts().iter().map(|c| ContactLoad {
        a: c.a,
        b: c.b,
        impulse: c.normal_impulses().fold(0.0, f64::max),
        class: c.class as usize,
        lmgc90_points: c.lmgc90_points,
        loaded_points: c.loaded_points(threshold),
    }));
}

/// The contacts of `loads` that carry force (a load above `threshold`) counted by class:
/// all of them, or only those between two grains.
pub fn class_counts(loads: &[ContactLoad], threshold: f64, grains_only: bool) -> ClassCounts {
    let mut n = ClassCounts::default();
    for c in loads {
        let between_grains = matches!((c.a, c.b), (Entity::Grain(_), Entity::Grain(_)));
        if c.impulse <= threshold || (grains_only && !between_grains) {
            continue;
        }
        n.detected[c.class.min(2)] += 1;
        n.lmgc90[c.lmgc90_points.clamp(1, 3) - 1] += 1;
        n.loaded_points[c.loaded_points.clamp(1, 3) - 1] += 1;
    }
    n
}

/// The contacts of the last `len` steps.
#[derive(Clone, Debug, Default)]
pub struct LoadWindow {
    steps: VecDeque<Vec<ContactLoad>>,
    len: usize,
}

impl LoadWindow {
    /// A window of `len` steps (at least one).
    pub fn new(len: usize) -> Self {
        LoadWindow {
            steps: VecDeque::new(),
            len: len.max(1),
        }
    }

    /// Record the scene's last step.
    pub fn push(&mut self, scene: &Scene) {
        // The step leaving the window lends its allocation to the new one.
        let mut v = if self.steps.len() == self.len {
            self.steps.pop_front().unwrap_or_default()
        } else {
            Vec::new()
        };
        fill(scene, &mut v);
        self.push_loads(v);
    }

    fn push_loads(&mut self, loads: Vec<ContactLoad>) {
        if self.steps.len() == self.len {
            self.steps.pop_front();
        }
        self.steps.push_back(loads);
    }

    /// Each pair of the window once: its largest point impulse averaged over the window's
    /// steps (a step without the pair counts as zero), the most points of each kind it had
    /// in one step; in the order of first appearance.
    pub fn loads(&self) -> Vec<ContactLoad> {
        let n = self.steps.len().max(1) as f64;
        let mut at: HashMap<(Entity, Entity), usize> = HashMap::new();
        let mut out: Vec<ContactLoad> = Vec::new();
        for step in &self.steps {
            for c in step {
                match at.get(&(c.a, c.b)) {
                    Some(&i) => {
                        let o = &mut out[i];
                        o.impulse += c.impulse / n;
                        o.class = o.class.max(c.class);
                        o.lmgc90_points = o.lmgc90_points.max(c.lmgc90_points);
                        o.loaded_points = o.loaded_points.max(c.loaded_points);
                    }
                    None => {
                        at.insert((c.a, c.b), out.len());
                        out.push(ContactLoad {
                            impulse: c.impulse / n,
                            ..*c
                        });
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(b: usize, impulse: f64, class: usize) -> ContactLoad {
        ContactLoad {
            a: Entity::Grain(0),
            b: Entity::Grain(b),
            impulse,
            class,
            lmgc90_points: class + 1,
            loaded_points: usize::from(impulse > 0.0),
        }
    }

    #[test]
    fn a_chattering_contact_is_loaded_on_average() {
        let mut w = LoadWindow::new(3);
        for step in [
            vec![load(1, 9.0, 0)],
            vec![load(1, 0.0, 2), load(2, 1.0, 0)],
            vec![load(1, 3.0, 1)],
            vec![load(1, 0.0, 0)],
        ] {
            w.push_loads(step);
        }
        // The first step has left the window: pair 1 averages (0 + 3 + 0) / 3 with its most
        // points (class 2), pair 2 carries 1/3 over the window.
        let l = w.loads();
        assert_eq!(l.len(), 2);
        assert_eq!(l[0].b, Entity::Grain(1));
        assert!((l[0].impulse - 1.0).abs() < 1e-12 && l[0].class == 2);
        assert_eq!((l[0].lmgc90_points, l[0].loaded_points), (3, 1));
        assert!((l[1].impulse - 1.0 / 3.0).abs() < 1e-12);
    }
}
