//! LMGC90 input decks (docs/design.md §5): the DATBOX folder that LMGC90's `ReadDatbox`
//! reads, as plain data ([`Deck`]), written and read in LMGC90's fixed-column layout.
//!
//! - [`format`](mod@format): the fixed-column fields (`1PE14.7` reals, keyed values at fixed columns);
//! - [`write`](mod@write): a deck to `BODIES.DAT`, `DOF.INI`, `DRV_DOF.DAT`, `BULK_BEHAV.DAT`,
//!   `TACT_BEHAV.DAT`, `Vloc_Rloc.INI` and `POSTPRO.DAT`, the layout of LMGC90's own
//!   pre-processor (`pylmgc90.pre.writeDatbox`) field for field;
//! - [`read`]: a DATBOX back to a deck, reading each field at the columns LMGC90 reads it;
//! - [`convert`]: a compression scene to a deck (walls as `PLANx` plates, the upper plate's mass
//!   the one `dem compress` uses) and a deck to a scene (`grainkit dem run`);
//! - [`scripts`]: the chipy `command.py` (Ouhbi et al.'s compression with the settings of
//!   `dem compress`) and `gen_sample.py` (pylmgc90.pre: the same DATBOX from LMGC90's own
//!   pre-processor).
//!
//! Conventions, as LMGC90 reads them (`mod_RBDY3::read_bodies`, `read_in_dof`): a body's node
//! (`coo1..3`) is its centre of inertia; a POLYR's vertices are in the body's principal frame,
//! `I1..I3` its principal moments per unit density (m⁵) and `avrd` the radius of the sphere of
//! its volume (LMGC90 takes the volume as 4π avrd³/3 and the mass as `Umas` times it); DOF.INI's
//! `X` is the displacement from the node, `V` the velocity (translation, then rotation in the
//! world frame) and `a`, `b`, `g` the body frame's axes in world coordinates (the columns of
//! the rotation from body to world). A `PLANx` is a box of half-sizes `axe1..3` whose faces
//! normal to its third axis are the contact planes.

pub mod convert;
pub mod format;
pub mod read;
pub mod scripts;
pub mod write;

use crate::error::Result;
use crate::mesh::io::write_atomic;
use crate::mesh::Point3;
use std::path::Path;

/// Write a compression scene's deck into `datbox` and `command.py` (with `settings`) and
/// `gen_sample.py` beside it; the deck.
pub fn export_compression(
    scene: &crate::dem::scene::Scene,
    settings: &scripts::CommandOptions,
    datbox: &Path,
) -> Result<Deck> {
    let deck = convert::compression_deck(scene)?;
    write::write_datbox(&deck, datbox)?;
    let parent = datbox.parent().unwrap_or(Path::new("."));
    write_atomic(&parent.join("command.py"), |w| {
        scripts::write_command(w, &deck, settings)
    })?;
    write_atomic(&parent.join("gen_sample.py"), |w| {
        scripts::write_gen_sample(w, &deck)
    })?;
    Ok(deck)
}

/// A DATBOX's content.
#[derive(Clone, Debug, PartialEq)]
pub struct Deck {
    pub bodies: Vec<DeckBody>,
    /// Bulk laws (`RIGID` with its density `Umas`).
    pub materials: Vec<Material>,
    /// Contact laws (`IQS_CLB` with its friction).
    pub laws: Vec<ContactLaw>,
    /// Which contactors meet under which law, within which alert distance.
    pub see: Vec<SeeTable>,
    pub gravity: Point3,
}

/// An RBDY3 body with one contactor.
#[derive(Clone, Debug, PartialEq)]
pub struct DeckBody {
    /// The bulk law nickname (5 characters).
    pub material: String,
    /// Radius of the sphere of the body's volume.
    pub avrd: f64,
    /// Principal moments of inertia per unit density.
    pub inertia: [f64; 3],
    /// Reference position of the centre of inertia (BODIES.DAT).
    pub node: Point3,
    /// Displacement from `node` and velocity (DOF.INI): translations then rotations.
    pub displacement: [f64; 6],
    pub velocity: [f64; 6],
    /// The body frame's axes in world coordinates (`a`, `b`, `g`): columns of the rotation.
    pub frame: [Point3; 3],
    pub contactor: Contactor,
    pub driven: Vec<DrivenDof>,
}

impl DeckBody {
    /// Where the centre of inertia is now: node + displacement.
    pub fn position(&self) -> Point3 {
        [
            self.node[0] + self.displacement[0],
            self.node[1] + self.displacement[1],
            self.node[2] + self.displacement[2],
        ]
    }

    /// A local vector in world coordinates.
    pub fn to_world(&self, v: Point3) -> Point3 {
        let f = &self.frame;
        [0, 1, 2].map(|k| f[0][k] * v[0] + f[1][k] * v[1] + f[2][k] * v[2])
    }

    pub fn color(&self) -> &str {
        match &self.contactor {
            Contactor::Polyr { color, .. } | Contactor::Planx { color, .. } => color,
        }
    }
}

/// A body's contactor.
#[derive(Clone, Debug, PartialEq)]
pub enum Contactor {
    /// A convex polyhedron: vertices in the body frame, 1-based triangles.
    Polyr {
        color: String,
        vertices: Vec<Point3>,
        faces: Vec<[usize; 3]>,
    },
    /// A box of half-sizes `axes`, contact on its faces normal to the third axis.
    Planx { color: String, axes: Point3 },
}

/// Whether a driven dof imposes a velocity or a force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DrivenKind {
    Velocity,
    Force,
}

/// One driven degree of freedom (1–3 translations, 4–6 rotations, world axes), LMGC90's
/// [ct + amp cos(omega t + phi)] × min(1, rampi + ramp t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivenDof {
    pub kind: DrivenKind,
    pub dof: usize,
    pub ct: f64,
    pub amp: f64,
    pub omega: f64,
    pub phi: f64,
    pub rampi: f64,
    pub ramp: f64,
}

impl DrivenDof {
    /// A constant value.
    pub fn constant(kind: DrivenKind, dof: usize, value: f64) -> Self {
        DrivenDof {
            kind,
            dof,
            ct: value,
            amp: 0.0,
            omega: 0.0,
            phi: 0.0,
            rampi: 1.0,
            ramp: 0.0,
        }
    }

    /// The imposed value at time `t`.
    pub fn value(&self, t: f64) -> f64 {
        (self.ct + self.amp * (self.omega * t + self.phi).cos())
            * (self.rampi + self.ramp * t).min(1.0)
    }

    /// Whether the value never changes.
    pub fn is_constant(&self) -> bool {
        (self.amp == 0.0 || self.omega == 0.0) && self.ramp == 0.0 && self.rampi >= 1.0
    }
}

/// A bulk law: `RIGID` and its density.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub density: f64,
}

/// A contact law: its nickname, LMGC90 law name (`IQS_CLB`, `IQS_CLB_g0`, …) and friction.
#[derive(Clone, Debug, PartialEq)]
pub struct ContactLaw {
    pub name: String,
    pub law: String,
    pub friction: f64,
}

/// A visibility rule: candidate (body type, contactor type, colour), the law, antagonist, and
/// the alert distance.
#[derive(Clone, Debug, PartialEq)]
pub struct SeeTable {
    pub candidate: [String; 3],
    pub law: String,
    pub antagonist: [String; 3],
    pub alert: f64,
}

impl Deck {
    pub fn law(&self, name: &str) -> Option<&ContactLaw> {
        self.laws.iter().find(|l| l.name == name)
    }

    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }
}
