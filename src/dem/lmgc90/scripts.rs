//! The Python scripts beside an exported DATBOX:
//! - `command.py` (pylmgc90.chipy): Ouhbi et al.'s compression of the deck with `dem compress`'s
//!   settings — θ, dt, NLGS tolerance and iteration cap, PRPRx detection, the periodic cell,
//!   and the stopping rule (K = E_c/(σD³) below a threshold and both walls carrying F0 to a
//!   tolerance, averaged over a window) — printing and writing ρ, z1–z3 and x0 as grainkit
//!   does (`lmgc90_result.json`);
//! - `gen_sample.py` (pylmgc90.pre): the same DATBOX from LMGC90's own pre-processor.
//!
//! Both are run in a real LMGC90 by `tests/lmgc90_pylmgc90.rs` when `GRAINKIT_PYLMGC90` names
//! a pylmgc90 build (docs/dem.md says how to build one).

use super::convert::GRAIN_MATERIAL;
use super::{Contactor, Deck, DrivenKind};
use std::io::Write;

/// What `command.py` needs beyond the deck.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandOptions {
    pub dt: f64,
    pub theta: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    pub section: [f64; 2],
    pub force: f64,
    pub max_time: f64,
    pub kinetic_threshold: f64,
    pub force_tolerance: f64,
    /// The window of the wall-force average (s).
    pub force_window: f64,
    /// The mean volume-equivalent diameter D of the grains.
    pub mean_diameter: f64,
    /// A contact carries force when a point's normal impulse exceeds this fraction of F0·dt.
    pub force_threshold: f64,
    /// ν of `PRPRx_SetCundallNeighbor` (LMGC90's default 0.1): the contact points LMGC90
    /// detects, and so its z1–z3 (grainkit reports the same rule as `z_lmgc90`).
    pub cundall_neighbor: f64,
}

/// The body of `command.py`: the chipy loop, the statistics and the result files. The
/// settings it reads (`DT`, `F0`, …) are written above it by [`write_command`].
const COMMAND_BODY: &str = include_str!("command.py");

/// `command.py` for `deck` (grains first, then the bottom and the upper plate): the deck's
/// settings as Python constants, then the chipy loop (`command.py` in this module's folder).
pub fn write_command(w: &mut dyn Write, deck: &Deck, s: &CommandOptions) -> std::io::Result<()> {
    let n = deck.bodies.len();
    let grains = n.saturating_sub(2);
    let iter_check = 50.min(s.max_iterations.max(1));
    let blocks = s.max_iterations.div_ceil(iter_check).max(1);
    writeln!(
        w,
        r#""""The compression test of the DATBOX beside this script, in LMGC90 (pylmgc90.chipy),
with the settings of `grainkit dem compress` (written by `grainkit export lmgc90`).

Run: python3 command.py [--threads N]  (pylmgc90 importable). Writes lmgc90_result.json,
with the keys of `grainkit dem compress --json`, and lmgc90_timeseries.csv."""
# The settings of grainkit's run of this deck.
DT, THETA = {dt:e}, {theta:e}
TOL, ITER_CHECK, ITER_BLOCKS = {tol:e}, {iter_check}, {blocks}  # at most {cap} NLGS iterations
LX, LY = {lx:e}, {ly:e}  # periodic cell (m)
F0 = {force:e}  # force on the upper plate (N)
MAX_TIME, K_MAX, F_TOL, WINDOW = {max_time:e}, {k:e}, {ftol:e}, {window:e}
D = {d:e}  # mean volume-equivalent diameter (m)
THRESHOLD = {threshold:e}  # a point carries force above THRESHOLD * F0
CUNDALL_NEIGHBOR = {neighbor:e}  # PRPRx_SetCundallNeighbor's nu
SIZE_FACTOR = {size_factor}  # PRPRx_LowSizeArrayPolyr
GRAINS = {grains}
RHO = {rho:e}  # grain density (kg/m3)
BOTTOM, TOP = {grains} + 1, {grains} + 2  # RBDY3 numbers of the plates
PLATE_OFFSETS = {plate_offsets:e}  # the plates' half-thicknesses (m)"#,
        dt = s.dt,
        theta = s.theta,
        tol = s.tolerance,
        cap = iter_check * blocks,
        lx = s.section[0],
        ly = s.section[1],
        force = s.force,
        max_time = s.max_time,
        k = s.kinetic_threshold,
        ftol = s.force_tolerance,
        window = s.force_window,
        d = s.mean_diameter,
        threshold = s.force_threshold,
        neighbor = s.cundall_neighbor,
        size_factor = size_factor(deck),
        plate_offsets = plate_offsets(deck),
        rho = deck.material(GRAIN_MATERIAL).map_or(0.0, |m| m.density),
    )?;
    w.write_all(COMMAND_BODY.as_bytes())
}

/// `PRPRx_LowSizeArrayPolyr`'s factor: PRPRx holds this many contact points per rough pair.
/// LMGC90's default, 4, overflows on grains resting face to face (a pair then has as many
/// points as the face has vertices); the largest vertex count of a grain bounds that, and
/// never less than the default.
fn size_factor(deck: &Deck) -> usize {
    deck.bodies
        .iter()
        .filter_map(|b| match &b.contactor {
            Contactor::Polyr { vertices, .. } => Some(vertices.len()),
            Contactor::Planx { .. } => None,
        })
        .max()
        .unwrap_or(0)
        .max(4)
}

/// The sum of the plates' half-thicknesses: their centres' distance minus the height between
/// the wall planes.
fn plate_offsets(deck: &Deck) -> f64 {
    deck.bodies
        .iter()
        .filter_map(|b| match &b.contactor {
            Contactor::Planx { axes, .. } => Some(axes[2]),
            Contactor::Polyr { .. } => None,
        })
        .sum()
}

/// `gen_sample.py`: the deck's bodies, laws and see tables through pylmgc90's pre-processor.
pub fn write_gen_sample(w: &mut dyn Write, deck: &Deck) -> std::io::Result<()> {
    writeln!(
        w,
        "\"\"\"The DATBOX beside this script, rebuilt with LMGC90's pre-processor (written by \
         grainkit export lmgc90).\nRun: python3 gen_sample.py [FOLDER]  (pylmgc90 importable; \
         writes FOLDER, ./DATBOX by default).\"\"\"\nimport sys\nimport numpy as np\n\
         from pylmgc90 import pre\n"
    )?;
    writeln!(
        w,
        "bodies, mats, mods = pre.avatars(), pre.materials(), pre.models()\n\
         svs, tacts = pre.see_tables(), pre.tact_behavs()\n\
         rigid = pre.model(name='rigid', physics='MECAx', element='Rxx3D', dimension=3)\n\
         mods.addModel(rigid)"
    )?;
    for m in &deck.materials {
        writeln!(
            w,
            "m_{0} = pre.material(name='{0}', materialType='RIGID', density={1:e}); mats.addMaterial(m_{0})",
            m.name, m.density
        )?;
    }
    writeln!(
        w,
        "\n# A POLYR in the body frame, placed by its centre and frame (columns a, b, g)."
    )?;
    writeln!(
        w,
        "def polyr(center, frame, vertices, faces, material, color):\n    \
         world = np.array(vertices) @ np.array(frame).T + np.array(center)\n    \
         return pre.rigidPolyhedron(model=rigid, material=material, center=np.array(center), \
         color=color,\n                               generation_type='full', \
         vertices=world, faces=np.array(faces))\n"
    )?;
    for b in &deck.bodies {
        let f = |p: [f64; 3]| format!("[{:e}, {:e}, {:e}]", p[0], p[1], p[2]);
        match &b.contactor {
            Contactor::Polyr {
                color,
                vertices,
                faces,
            } => {
                let v: Vec<String> = vertices.iter().map(|p| f(*p)).collect();
                let t: Vec<String> = faces
                    .iter()
                    .map(|t| format!("[{},{},{}]", t[0], t[1], t[2]))
                    .collect();
                // The frame as rows of the rotation: world = local · Fᵀ with F's columns a, b, g.
                let rows = [0, 1, 2].map(|r| [b.frame[0][r], b.frame[1][r], b.frame[2][r]]);
                writeln!(
                    w,
                    "b = polyr({}, [{}, {}, {}], [{}], [{}], m_{}, '{color}')",
                    f(b.position()),
                    f(rows[0]),
                    f(rows[1]),
                    f(rows[2]),
                    v.join(", "),
                    t.join(", "),
                    b.material
                )?;
            }
            Contactor::Planx { color, axes } => {
                writeln!(
                    w,
                    "b = pre.rigidPlan(axe1={:e}, axe2={:e}, axe3={:e}, center={}, model=rigid, \
                     material=m_{}, color='{color}')",
                    axes[0],
                    axes[1],
                    axes[2],
                    f(b.position()),
                    b.material
                )?;
            }
        }
        let vel: Vec<String> = b
            .driven
            .iter()
            .filter(|d| d.kind == DrivenKind::Velocity)
            .map(|d| d.dof.to_string())
            .collect();
        if !vel.is_empty() {
            writeln!(
                w,
                "b.imposeDrivenDof(component=[{}], dofty='vlocy')",
                vel.join(", ")
            )?;
        }
        for d in b.driven.iter().filter(|d| d.kind == DrivenKind::Force) {
            writeln!(
                w,
                "b.imposeDrivenDof(component={}, dofty='force', ct={:e})",
                d.dof, d.ct
            )?;
        }
        writeln!(w, "bodies += b")?;
    }
    for l in &deck.laws {
        writeln!(
            w,
            "tacts += pre.tact_behav(name='{}', law='{}', fric={:e})",
            l.name, l.law, l.friction
        )?;
    }
    for s in &deck.see {
        writeln!(
            w,
            "svs += pre.see_table(CorpsCandidat='{}', candidat='{}', colorCandidat='{}', behav='{}',\n\
             \x20                    CorpsAntagoniste='{}', antagoniste='{}', colorAntagoniste='{}', alert={:e})",
            s.candidate[0], s.candidate[1], s.candidate[2], s.law,
            s.antagonist[0], s.antagonist[1], s.antagonist[2], s.alert
        )?;
    }
    let g = deck.gravity;
    writeln!(
        w,
        "pre.writeDatbox(3, mats, mods, bodies, tacts, svs, gravy=[{:e}, {:e}, {:e}],\n\
         \x20               datbox_path=sys.argv[1] if len(sys.argv) > 1 else 'DATBOX')",
        g[0], g[1], g[2]
    )?;
    Ok(())
}
