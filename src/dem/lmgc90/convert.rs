//! Scenes and decks, both ways.
//!
//! [`compression_deck`]: a compression scene (grains, a fixed bottom wall, an upper wall pushed
//! by F0, the periodic cell) as LMGC90 bodies: each grain an RBDY3 with its POLYR in the
//! principal frame and its pose in DOF.INI; each wall a `PLANx` plate as wide as twice the cell
//! (so every periodic image of a grain sees it), its contact face on the wall plane; the bottom
//! plate with its six dofs held at zero velocity, the upper one held in x, y and the rotations,
//! with −F0 along z and the mass `dem compress` gives it (its own bulk law, `Umas` = M / V).
//!
//! [`scene_from_deck`]: a deck as a scene for `grainkit dem run`: POLYR bodies without driven
//! dofs are grains, POLYR bodies with all six dofs held at zero velocity are fixed blocks, and a
//! `PLANx` is a wall on the side of its plate where the grains are, fixed when all its dofs are
//! held, or on rails along its normal when the normal dof is driven by a constant force and the
//! others are held. Grain–grain friction comes from the POLYR–POLYR laws, the wall friction
//! from the POLYR–PLANx laws (each must be one friction), the alert from the largest
//! POLYR–POLYR alert.

use super::{ContactLaw, Contactor, Deck, DeckBody, DrivenDof, DrivenKind, Material, SeeTable};
use crate::dem::body::{from_rotation_rows, normalized, rotate, Polyhedron, Pose};
use crate::dem::broad::PeriodicCell;
use crate::dem::contact::PointRule;
use crate::dem::scene::{Grain, Scene, SceneOptions, Wall, WallMotion};
use crate::dem::solver::NlgsOptions;
use crate::error::{GkError, Result};
use crate::kernel::vector::{dot, sub};
use crate::mesh::{Point3, TriMesh};
use nalgebra::{UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// Names of the compression deck's laws, materials and colours.
pub const GRAIN_MATERIAL: &str = "STONE";
pub const WALL_MATERIAL: &str = "WALLx";
pub const PLATE_MATERIAL: &str = "PLATE";
pub const GRAIN_COLOR: &str = "BLUEx";
pub const WALL_COLOR: &str = "WALLx";
pub const GRAIN_LAW: &str = "iqsg0";
pub const WALL_LAW: &str = "iqsw0";

/// Plate half-thickness relative to the mean grain radius.
const PLATE_HALF_THICKNESS: f64 = 0.25;

/// Density of the fixed bottom plate (its mass plays no part).
const WALL_DENSITY: f64 = 7800.0;

/// The radius of the sphere of volume `v`.
fn avrd(v: f64) -> f64 {
    (0.75 * v / PI).cbrt()
}

/// The rotation's columns (body axes in world coordinates).
fn frame_of(q: UnitQuaternion<f64>) -> [Point3; 3] {
    [Vector3::x(), Vector3::y(), Vector3::z()].map(|e| rotate(&q, &e).into())
}

const IDENTITY: [Point3; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A grain as an RBDY3/POLYR body.
fn grain_body(g: &Grain) -> DeckBody {
    let b = &g.body;
    let density = b.mass / b.volume;
    let q = g.pose.orientation;
    // LMGC90's V(4..6) is the spin in the body frame.
    let w = rotate(&q.conjugate(), &g.spin);
    DeckBody {
        material: GRAIN_MATERIAL.into(),
        avrd: avrd(b.volume),
        inertia: b.inertia.map(|i| i / density).into(),
        node: g.pose.position.into(),
        displacement: [0.0; 6],
        velocity: [
            g.velocity[0],
            g.velocity[1],
            g.velocity[2],
            w[0],
            w[1],
            w[2],
        ],
        frame: frame_of(q),
        contactor: Contactor::Polyr {
            color: GRAIN_COLOR.into(),
            vertices: b.vertices.iter().map(|&v| v.into()).collect(),
            faces: b.faces.iter().map(|f| f.map(|i| i as usize + 1)).collect(),
        },
        driven: if g.fixed { held(None) } else { Vec::new() },
    }
}

/// Six dofs held at zero velocity, but for `free` (driven by the force instead).
fn held(free: Option<(usize, f64)>) -> Vec<DrivenDof> {
    (1..=6)
        .map(|d| match free {
            Some((k, f)) if k == d => DrivenDof::constant(DrivenKind::Force, d, f),
            _ => DrivenDof::constant(DrivenKind::Velocity, d, 0.0),
        })
        .collect()
}

/// A plate whose face normal to z is the wall plane.
fn plate(material: &str, center: Point3, axes: Point3, driven: Vec<DrivenDof>) -> DeckBody {
    let v = 8.0 * axes[0] * axes[1] * axes[2];
    let sq = axes.map(|a| a * a);
    DeckBody {
        material: material.into(),
        avrd: avrd(v),
        inertia: [
            v * (sq[1] + sq[2]) / 3.0,
            v * (sq[0] + sq[2]) / 3.0,
            v * (sq[0] + sq[1]) / 3.0,
        ],
        node: center,
        displacement: [0.0; 6],
        velocity: [0.0; 6],
        frame: IDENTITY,
        contactor: Contactor::Planx {
            color: WALL_COLOR.into(),
            axes,
        },
        driven,
    }
}

/// The deck of a compression scene (see the module's documentation).
pub fn compression_deck(scene: &Scene) -> Result<Deck> {
    let cell = scene.cell.ok_or_else(|| {
        GkError::InvalidArgument(
            "LMGC90 export needs the periodic cell of a compression scene".into(),
        )
    })?;
    let (force, mass) = match (scene.walls.len(), scene.walls.get(1).map(|w| w.motion)) {
        (2, Some(WallMotion::Pushed { force, mass })) => (force, mass),
        _ => {
            return Err(GkError::InvalidArgument(
                "LMGC90 export expects a fixed bottom wall and an upper wall pushed by a force"
                    .into(),
            ))
        }
    };
    let (bottom, top) = (&scene.walls[0], &scene.walls[1]);
    if !(bottom.normal[2] > 0.999_999 && top.normal[2] < -0.999_999) {
        return Err(GkError::InvalidArgument(
            "LMGC90 export expects horizontal walls (bottom normal +z, top normal -z)".into(),
        ));
    }
    let n = scene.grains.len().max(1) as f64;
    let rmean = scene
        .grains
        .iter()
        .map(|g| avrd(g.body.volume))
        .sum::<f64>()
        / n;
    let t = PLATE_HALF_THICKNESS * rmean;
    let axes = [cell.lx, cell.ly, t];
    let center = |z: f64| [0.5 * cell.lx, 0.5 * cell.ly, z];
    let plate_volume = 8.0 * axes[0] * axes[1] * axes[2];
    let grain_density = scene
        .grains
        .first()
        .map(|g| g.body.mass / g.body.volume)
        .unwrap_or(2700.0);
    let mut bodies: Vec<DeckBody> = scene.grains.iter().map(grain_body).collect();
    bodies.push(plate(
        WALL_MATERIAL,
        center(bottom.origin[2] - t),
        axes,
        held(None),
    ));
    bodies.push(plate(
        PLATE_MATERIAL,
        center(top.origin[2] + t),
        axes,
        held(Some((3, -force))),
    ));
    let alert = scene.params.alert;
    Ok(Deck {
        bodies,
        materials: vec![
            Material {
                name: GRAIN_MATERIAL.into(),
                density: grain_density,
            },
            Material {
                name: WALL_MATERIAL.into(),
                density: WALL_DENSITY,
            },
            Material {
                name: PLATE_MATERIAL.into(),
                density: mass / plate_volume,
            },
        ],
        laws: vec![
            ContactLaw {
                name: GRAIN_LAW.into(),
                law: "IQS_CLB".into(),
                friction: scene.params.friction,
            },
            ContactLaw {
                name: WALL_LAW.into(),
                law: "IQS_CLB".into(),
                friction: bottom.friction,
            },
        ],
        see: vec![
            SeeTable {
                candidate: ["RBDY3".into(), "POLYR".into(), GRAIN_COLOR.into()],
                law: GRAIN_LAW.into(),
                antagonist: ["RBDY3".into(), "POLYR".into(), GRAIN_COLOR.into()],
                alert,
            },
            SeeTable {
                candidate: ["RBDY3".into(), "POLYR".into(), GRAIN_COLOR.into()],
                law: WALL_LAW.into(),
                antagonist: ["RBDY3".into(), "PLANx".into(), WALL_COLOR.into()],
                alert,
            },
        ],
        gravity: scene.params.gravity.into(),
    })
}

/// Where a deck's body went in a scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    Grain(usize),
    Wall(usize),
}

/// A scene from a deck, and where each deck body went.
#[derive(Clone, Debug)]
pub struct DeckScene {
    pub scene: Scene,
    pub placement: Vec<Placement>,
    /// Per wall: the deck body's half-thickness behind the wall plane.
    pub plate_offsets: Vec<f64>,
}

/// How to run a deck that the deck itself does not say (LMGC90 takes these from the
/// computation script).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunOptions {
    pub solver: NlgsOptions,
    /// Which vertices make up a contact (LMGC90's choice is the script's detection).
    pub points: PointRule,
    /// Replaces the deck's gravity when set.
    pub gravity: Option<Point3>,
    pub cell: Option<PeriodicCell>,
}

impl Default for RunOptions {
    /// LMGC90's reference run of a deck: dt = 1e-4 s, θ = 0.5, NLGS to 1.666e-5 in at most
    /// 1000 iterations, grainkit's contact points, the deck's gravity, no periodic cell.
    fn default() -> Self {
        RunOptions {
            solver: NlgsOptions {
                dt: 1e-4,
                theta: 0.5,
                tolerance: 1.666e-5,
                max_iterations: 1000,
                max_correction: 0.0,
                velocity_recovery: false,
            },
            points: PointRule::default(),
            gravity: None,
            cell: None,
        }
    }
}

fn unsupported<T>(m: String) -> Result<T> {
    Err(GkError::Unsupported(format!("LMGC90 deck: {m}")))
}

/// The rotation rows of a deck frame (its columns are the body axes).
fn rows_of(f: &[Point3; 3]) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|r| [f[0][r], f[1][r], f[2][r]])
}

/// The scene of a deck (see the module's documentation).
pub fn scene_from_deck(deck: &Deck, s: &RunOptions) -> Result<DeckScene> {
    let density = |b: &DeckBody| -> Result<f64> {
        deck.material(&b.material)
            .map(|m| m.density)
            .ok_or_else(|| GkError::InvalidArgument(format!("unknown material {}", b.material)))
    };
    let mut grains = Vec::new();
    let mut placement = Vec::new();
    let mut planes = Vec::new();
    for (i, b) in deck.bodies.iter().enumerate() {
        let holds_all = b.driven.len() == 6
            && b.driven
                .iter()
                .all(|d| d.kind == DrivenKind::Velocity && d.is_constant() && d.value(0.0) == 0.0);
        match &b.contactor {
            Contactor::Polyr {
                vertices, faces, ..
            } => {
                if !b.driven.is_empty() && !holds_all {
                    return unsupported(format!(
                        "body {}: a POLYR with driven dofs other than all six held",
                        i + 1
                    ));
                }
                let f: Vec<[u32; 3]> = faces.iter().map(|t| t.map(|v| v as u32 - 1)).collect();
                let mesh = TriMesh::new(vertices.clone(), f)?;
                let body = Polyhedron::new(&mesh, density(b)?)
                    .map_err(|e| GkError::InvalidMesh(format!("body {}: {e}", i + 1)))?;
                let deck_pose = Pose {
                    position: b.position().into(),
                    orientation: normalized(&from_rotation_rows(&rows_of(&b.frame))),
                };
                let pose = deck_pose.compose(&body.initial_pose);
                let v = &b.velocity;
                let spin = b.to_world([v[3], v[4], v[5]]);
                let mut g = Grain::at_rest(body, pose);
                if holds_all {
                    g.fixed = true;
                } else {
                    g.velocity = Vector3::new(v[0], v[1], v[2]);
                    g.spin = spin.into();
                }
                placement.push(Placement::Grain(grains.len()));
                grains.push(g);
            }
            Contactor::Planx { axes, .. } => {
                placement.push(Placement::Wall(planes.len()));
                planes.push((i, *axes, holds_all));
            }
        }
    }
    let grain_law = contact_rule(deck, "POLYR", "POLYR")?;
    let wall_law = contact_rule(deck, "POLYR", "PLANx")?;
    let alert = grain_law.or(wall_law).map_or(0.0, |(alert, _)| alert);
    let centroid = {
        let n = grains.iter().filter(|g: &&Grain| !g.fixed).count().max(1) as f64;
        let mut c = [0.0; 3];
        for g in grains.iter().filter(|g| !g.fixed) {
            for k in 0..3 {
                c[k] += g.pose.position[k] / n;
            }
        }
        c
    };
    let mut walls = Vec::new();
    let mut plate_offsets = Vec::new();
    for (i, axes, holds_all) in planes {
        let b = &deck.bodies[i];
        let g = b.frame[2];
        let c = b.position();
        // The face on the grains' side is the wall plane.
        let side = if dot(sub(centroid, c), g) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let normal = g.map(|x| side * x);
        let origin = [0, 1, 2].map(|k| c[k] + axes[2] * normal[k]);
        let motion = if holds_all {
            WallMotion::Fixed
        } else {
            pushed_motion(deck, b, i, normal)?
        };
        walls.push(Wall {
            origin: origin.into(),
            normal: normal.into(),
            motion,
            velocity: dot(normal, [b.velocity[0], b.velocity[1], b.velocity[2]]),
            friction: wall_law.map_or(0.0, |(_, f)| f),
        });
        plate_offsets.push(axes[2]);
    }
    let params = SceneOptions {
        solver: s.solver,
        alert,
        points: s.points,
        friction: grain_law.map_or(0.0, |(_, f)| f),
        gravity: s.gravity.unwrap_or(deck.gravity).into(),
    };
    Ok(DeckScene {
        scene: Scene::new(grains, walls, s.cell, params)?,
        placement,
        plate_offsets,
    })
}

/// The alert distance (the largest) and friction of the see tables between two contactor
/// types, either way round; an error when they name laws of different friction (a scene has
/// one grain–grain and one grain–wall friction).
fn contact_rule(deck: &Deck, a: &str, b: &str) -> Result<Option<(f64, f64)>> {
    let mut rule: Option<(f64, f64)> = None;
    for t in &deck.see {
        let (c, n) = (t.candidate[1].as_str(), t.antagonist[1].as_str());
        if !((c, n) == (a, b) || (c, n) == (b, a)) {
            continue;
        }
        let law = deck.law(&t.law).ok_or_else(|| {
            GkError::InvalidArgument(format!("see table names an unknown law {}", t.law))
        })?;
        rule = match rule {
            Some((_, f)) if f != law.friction => {
                return unsupported(format!(
                    "{a}–{b} contacts under laws of friction {f} and {}",
                    law.friction
                ))
            }
            Some((alert, f)) => Some((alert.max(t.alert), f)),
            None => Some((t.alert, law.friction)),
        };
    }
    Ok(rule)
}

/// A plate held but for its normal dof, driven there by a constant force: a wall on rails.
fn pushed_motion(deck: &Deck, b: &DeckBody, i: usize, normal: Point3) -> Result<WallMotion> {
    let axis = (0..3).find(|&k| normal[k].abs() > 0.999_999);
    let Some(k) = axis else {
        return unsupported(format!(
            "body {}: a driven PLANx must be normal to a world axis",
            i + 1
        ));
    };
    let force = b
        .driven
        .iter()
        .find(|d| d.dof == k + 1 && d.kind == DrivenKind::Force && d.is_constant());
    let others_held = (1..=6).filter(|&d| d != k + 1).all(|d| {
        b.driven.iter().any(|x| {
            x.dof == d && x.kind == DrivenKind::Velocity && x.is_constant() && x.value(0.0) == 0.0
        })
    });
    match force {
        Some(f) if others_held => {
            let m = deck.material(&b.material).map(|m| m.density).unwrap_or(0.0) * 4.0 / 3.0
                * PI
                * b.avrd.powi(3);
            Ok(WallMotion::Pushed {
                mass: m,
                force: f.value(0.0) * normal[k],
            })
        }
        _ => unsupported(format!(
            "body {}: a PLANx is read as fixed (six dofs held at zero velocity) or pushed \
             (a constant force on its normal dof, the five others held)",
            i + 1
        )),
    }
}
