//! LMGC90 input decks (DESIGN.md §5): a DATBOX folder for a compression sample — BODIES.DAT
//! (RBDY3 grains with POLYR contactors, the walls as RBDY3 with a flat POLYR box each),
//! DOF.INI (initial velocities), DRV_DOF.DAT (bottom wall fixed, top wall free along z under
//! the force), TACT_BEHAV.DAT (IQS_CLB laws: grain–grain friction, frictionless walls, and
//! the visibility table), BULK_BEHAV.DAT (densities), MODELS.DAT (rigid bodies need none) —
//! and an equivalent pylmgc90 pre-processing script. Vertices are written in each body's
//! principal frame with the node at its centroid, so LMGC90's own mass properties (which
//! assume a convex, outward POLYR) match ours; only validated convex bodies are exported.
//! [`read_bodies`] parses BODIES.DAT back.

use super::scene::{Scene, WallMotion};
use crate::error::{GkError, Result};
use crate::mesh::io::write_atomic;
use crate::mesh::Point3;
use std::io::Write;
use std::path::Path;

/// A body as BODIES.DAT holds it.
#[derive(Clone, Debug, PartialEq)]
pub struct DatBody {
    pub behaviour: String,
    pub color: String,
    /// Node coordinates (coo1..coo3) and the POLYR vertices relative to it.
    pub node: Point3,
    pub vertices: Vec<Point3>,
    /// 1-based triangles.
    pub faces: Vec<[usize; 3]>,
}

/// Wall thickness relative to the mean grain radius.
const WALL_THICKNESS: f64 = 0.5;

fn num(x: f64) -> String {
    format!("{x:14.7E}")
}

/// The vertices of the scene's grains in world axes about their centroid.
fn grain_bodies(scene: &Scene) -> Vec<DatBody> {
    scene
        .grains
        .iter()
        .map(|g| {
            let rot = g.pose.orientation;
            DatBody {
                behaviour: "PLEXx".into(),
                color: "BLEUx".into(),
                node: g.pose.position,
                vertices: g.body.vertices.iter().map(|&v| rot.rotate(v)).collect(),
                faces: g
                    .body
                    .faces
                    .iter()
                    .map(|f| f.map(|i| i as usize + 1))
                    .collect(),
            }
        })
        .collect()
}

/// A flat box under (or over) a wall plane, as wide as the cell.
fn wall_body(origin: Point3, up: bool, lx: f64, ly: f64, t: f64) -> DatBody {
    let (z0, z1) = if up { (-t, 0.0) } else { (0.0, t) };
    let c = [0.5 * lx, 0.5 * ly, origin[2] + 0.5 * (z0 + z1)];
    let (hx, hy, hz) = (0.5 * lx, 0.5 * ly, 0.5 * t);
    let vertices = vec![
        [-hx, -hy, -hz],
        [hx, -hy, -hz],
        [hx, hy, -hz],
        [-hx, hy, -hz],
        [-hx, -hy, hz],
        [hx, -hy, hz],
        [hx, hy, hz],
        [-hx, hy, hz],
    ];
    let faces = vec![
        [1, 3, 2],
        [1, 4, 3],
        [5, 6, 7],
        [5, 7, 8],
        [1, 2, 6],
        [1, 6, 5],
        [2, 3, 7],
        [2, 7, 6],
        [3, 4, 8],
        [3, 8, 7],
        [4, 1, 5],
        [4, 5, 8],
    ];
    DatBody {
        behaviour: "TDURx".into(),
        color: "WALLx".into(),
        node: c,
        vertices,
        faces,
    }
}

fn write_bodies(w: &mut dyn Write, bodies: &[DatBody]) -> std::io::Result<()> {
    writeln!(w, "! File BODIES (grainkit)\n")?;
    for (i, b) in bodies.iter().enumerate() {
        writeln!(w, "$bdyty")?;
        writeln!(w, " RBDY3 {:>6}", i + 1)?;
        writeln!(w, "$blmty")?;
        writeln!(w, " PLAIN {:>6}  behav  {}", 1, b.behaviour)?;
        writeln!(w, "$nodty")?;
        writeln!(
            w,
            " NO6xx {:>6}  coo1={}  coo2={}  coo3={}",
            1,
            num(b.node[0]),
            num(b.node[1]),
            num(b.node[2])
        )?;
        writeln!(
            w,
            "                       coo4={}  coo5={}  coo6={}",
            num(0.0),
            num(0.0),
            num(0.0)
        )?;
        writeln!(w, "$tacty")?;
        writeln!(
            w,
            " POLYR {:>6}  color  {}  nb_vertex={:>7}  nb_faces={:>7}",
            1,
            b.color,
            b.vertices.len(),
            b.faces.len()
        )?;
        for v in &b.vertices {
            writeln!(
                w,
                "                       coo1={}  coo2={}  coo3={}",
                num(v[0]),
                num(v[1]),
                num(v[2])
            )?;
        }
        for f in &b.faces {
            writeln!(
                w,
                "                       ver1={:>7}  ver2={:>7}  ver3={:>7}",
                f[0], f[1], f[2]
            )?;
        }
        writeln!(w, "$$$$$$")?;
    }
    Ok(())
}

/// Write a DATBOX folder for the scene of a compression test (grains, then the bottom and
/// top walls), with `density` for BULK_BEHAV.DAT, and `gen_sample.py` (pylmgc90) beside it.
pub fn write_datbox(scene: &Scene, density: f64, dir: &Path) -> Result<()> {
    let cell = scene.cell.ok_or_else(|| {
        GkError::InvalidArgument(
            "LMGC90 export needs the periodic cell of a compression scene".into(),
        )
    })?;
    if scene.walls.len() != 2 {
        return Err(GkError::InvalidArgument(format!(
            "LMGC90 export expects a bottom and a top wall, found {} walls",
            scene.walls.len()
        )));
    }
    let force = match scene.walls[1].motion {
        WallMotion::Pushed { force, .. } => force,
        WallMotion::Fixed => 0.0,
    };
    let rmean =
        scene.grains.iter().map(|g| g.body.radius).sum::<f64>() / scene.grains.len().max(1) as f64;
    let t = WALL_THICKNESS * rmean;
    let mut bodies = grain_bodies(scene);
    bodies.push(wall_body(scene.walls[0].origin, true, cell.lx, cell.ly, t));
    bodies.push(wall_body(scene.walls[1].origin, false, cell.lx, cell.ly, t));
    std::fs::create_dir_all(dir).map_err(|e| GkError::io(dir, e))?;
    let n = bodies.len();
    let (bottom, top) = (n - 1, n);
    write_atomic(&dir.join("BODIES.DAT"), |w| write_bodies(w, &bodies))?;
    write_atomic(&dir.join("DOF.INI"), |w| {
        writeln!(
            w,
            "! File DOF\n\n$steps      0                time= {}\n",
            num(0.0)
        )?;
        writeln!(
            w,
            "!-----------------------------------------------------------------------"
        )?;
        for i in 0..bodies.len() {
            let v = if i < scene.grains.len() {
                scene.grains[i].velocity
            } else {
                [0.0; 3]
            };
            writeln!(w, "$bdyty\n RBDY3 {:>6}\n$nodty", i + 1)?;
            writeln!(
                w,
                " NO6xx {:>6}  X(1)={}  X(2)={}  X(3)={}",
                1,
                num(0.0),
                num(0.0),
                num(0.0)
            )?;
            writeln!(
                w,
                "                       V(1)={}  V(2)={}  V(3)={}",
                num(v[0]),
                num(v[1]),
                num(v[2])
            )?;
            writeln!(
                w,
                "                       V(4)={}  V(5)={}  V(6)={}",
                num(0.0),
                num(0.0),
                num(0.0)
            )?;
            writeln!(w, "$$$$$$")?;
        }
        Ok(())
    })?;
    write_atomic(&dir.join("DRV_DOF.DAT"), |w| {
        // One driven dof: a constant (ct) with no oscillation (amp, omg, phi = 0).
        let driven = |w: &mut dyn Write, kind: &str, dof: usize, ct: f64| {
            let z = num(0.0);
            writeln!(
                w,
                " {kind} {dof:>6}  ct =  {}  amp=  {z}  omg=  {z}  phi=  {z}",
                num(ct)
            )
        };
        writeln!(w, "! File DRV_DOF\n")?;
        for (body, free) in [(bottom, None), (top, Some(3))] {
            writeln!(
                w,
                "$bdyty\n RBDY3 {body:>6}\n$nodty\n NO6xx {:>6}\n$dofty",
                1
            )?;
            for dof in (1..=6).filter(|&d| Some(d) != free) {
                driven(w, "vlocy", dof, 0.0)?;
            }
            if let Some(dof) = free {
                driven(w, "force", dof, -force)?;
            }
            writeln!(w, "$$$$$$")?;
        }
        Ok(())
    })?;
    let mu = scene.params.friction;
    write_atomic(&dir.join("TACT_BEHAV.DAT"), |w| {
        writeln!(w, "! File TACT_BEHAV\n")?;
        writeln!(
            w,
            "$behav  lawty\n iqsc0  IQS_CLB                fric={}",
            num(mu)
        )?;
        writeln!(
            w,
            "$behav  lawty\n iqsw0  IQS_CLB                fric={}",
            num(scene.walls[0].friction)
        )?;
        writeln!(w, "$$$$$$\n\n$seety")?;
        writeln!(
            w,
            " RBDY3  POLYR  BLEUx  iqsc0  RBDY3  POLYR  BLEUx  {}",
            num(scene.params.alert)
        )?;
        writeln!(w, "$seety")?;
        writeln!(
            w,
            " RBDY3  POLYR  BLEUx  iqsw0  RBDY3  POLYR  WALLx  {}",
            num(scene.params.alert)
        )?;
        writeln!(w, "$$$$$$")?;
        Ok(())
    })?;
    write_atomic(&dir.join("BULK_BEHAV.DAT"), |w| {
        writeln!(
            w,
            "! File BULK_BEHAV\n\n$gravy\n                   grv1={}  grv2={}  grv3={}",
            num(0.0),
            num(0.0),
            num(0.0)
        )?;
        writeln!(
            w,
            "$behav  lawty\n PLEXx  RIGID            Rho..={}",
            num(density)
        )?;
        writeln!(
            w,
            "$behav  lawty\n TDURx  RIGID            Rho..={}",
            num(density)
        )?;
        writeln!(w, "$$$$$$")?;
        Ok(())
    })?;
    write_atomic(&dir.join("MODELS.DAT"), |w| {
        writeln!(
            w,
            "! File MODELS\n! rigid bodies (RBDY3) need no model\n$$$$$$"
        )
    })?;
    write_atomic(
        &dir.parent().unwrap_or(Path::new(".")).join("gen_sample.py"),
        |w| write_pylmgc90(w, scene, &bodies, density, force, mu, cell.lx, cell.ly),
    )?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn write_pylmgc90(
    w: &mut dyn Write,
    scene: &Scene,
    bodies: &[DatBody],
    density: f64,
    force: f64,
    mu: f64,
    lx: f64,
    ly: f64,
) -> std::io::Result<()> {
    let ng = scene.grains.len();
    writeln!(
        w,
        "# pylmgc90 pre-processing equivalent to the DATBOX folder written beside it"
    )?;
    writeln!(
        w,
        "# (grainkit export lmgc90): {ng} grains, 2 walls, periodic {lx} x {ly} m."
    )?;
    writeln!(w, "import numpy as np\nfrom pylmgc90 import pre\n")?;
    writeln!(
        w,
        "dim = 3\nbodies = pre.avatars()\nmat = pre.materials()\nmod = pre.models()"
    )?;
    writeln!(w, "svs = pre.see_tables()\ntacts = pre.tact_behavs()\n")?;
    writeln!(
        w,
        "plex = pre.material(name='PLEXx', materialType='RIGID', density={density})"
    )?;
    writeln!(
        w,
        "tdur = pre.material(name='TDURx', materialType='RIGID', density={density})"
    )?;
    writeln!(w, "mat.addMaterial(plex, tdur)")?;
    writeln!(
        w,
        "rigid = pre.model(name='rigid', physics='MECAx', element='Rxx3D', dimension=dim)"
    )?;
    writeln!(w, "mod.addModel(rigid)\n")?;
    writeln!(w, "def polyr(center, vertices, faces, material, color):")?;
    writeln!(w, "    v = np.array(vertices) + np.array(center)")?;
    writeln!(
        w,
        "    return pre.rigidPolyhedron(model=rigid, material=material, center=np.array(center),"
    )?;
    writeln!(
        w,
        "                               generation_type='full', vertices=v,"
    )?;
    writeln!(
        w,
        "                               faces=np.array(faces), color=color)\n"
    )?;
    for (i, b) in bodies.iter().enumerate() {
        let (m, c) = if i < ng {
            ("plex", "BLEUx")
        } else {
            ("tdur", "WALLx")
        };
        let v: Vec<String> = b
            .vertices
            .iter()
            .map(|p| format!("[{:e},{:e},{:e}]", p[0], p[1], p[2]))
            .collect();
        let f: Vec<String> = b
            .faces
            .iter()
            .map(|t| format!("[{},{},{}]", t[0], t[1], t[2]))
            .collect();
        writeln!(
            w,
            "b = polyr([{:e},{:e},{:e}], [{}], [{}], {m}, '{c}')",
            b.node[0],
            b.node[1],
            b.node[2],
            v.join(","),
            f.join(",")
        )?;
        if i == ng {
            writeln!(
                w,
                "b.imposeDrivenDof(component=[1, 2, 3, 4, 5, 6], dofty='vlocy')"
            )?;
        } else if i == ng + 1 {
            writeln!(
                w,
                "b.imposeDrivenDof(component=[1, 2, 4, 5, 6], dofty='vlocy')"
            )?;
            writeln!(
                w,
                "b.imposeDrivenDof(component=3, dofty='force', ct={:e}, rampi=1.0)",
                -force
            )?;
        }
        writeln!(w, "bodies.addAvatar(b)")?;
    }
    writeln!(
        w,
        "\nlaw_g = pre.tact_behav(name='iqsc0', law='IQS_CLB', fric={mu})"
    )?;
    writeln!(
        w,
        "law_w = pre.tact_behav(name='iqsw0', law='IQS_CLB', fric={})",
        scene.walls[0].friction
    )?;
    writeln!(w, "tacts += law_g\ntacts += law_w")?;
    let alert = scene.params.alert;
    writeln!(w, "svs += pre.see_table(CorpsCandidat='RBDY3', candidat='POLYR', colorCandidat='BLEUx', behav=law_g,")?;
    writeln!(w, "                     CorpsAntagoniste='RBDY3', antagoniste='POLYR', colorAntagoniste='BLEUx', alert={alert:e})")?;
    writeln!(w, "svs += pre.see_table(CorpsCandidat='RBDY3', candidat='POLYR', colorCandidat='BLEUx', behav=law_w,")?;
    writeln!(w, "                     CorpsAntagoniste='RBDY3', antagoniste='POLYR', colorAntagoniste='WALLx', alert={alert:e})")?;
    writeln!(w, "post = pre.postpro_commands()")?;
    writeln!(
        w,
        "pre.writeDatbox(dim, mat, mod, bodies, tacts, svs, post=post, gravy=[0., 0., 0.])"
    )?;
    writeln!(
        w,
        "# Run with periodic x, y: chipy.SetPeriodicCondition(xperiod={lx}, yperiod={ly})"
    )?;
    Ok(())
}

/// Parse BODIES.DAT back: each RBDY3 block's behaviour, node, POLYR colour, vertices and
/// faces. Malformed blocks are errors that name the line.
pub fn read_bodies(text: &str) -> Result<Vec<DatBody>> {
    let mut out = Vec::new();
    let mut cur: Option<DatBody> = None;
    let bad =
        |n: usize, why: &str| GkError::InvalidArgument(format!("BODIES.DAT line {}: {why}", n + 1));
    let field = |line: &str, key: &str| -> Option<f64> {
        let i = line.find(key)? + key.len();
        line[i..].split_whitespace().next()?.parse().ok()
    };
    let mut want = (0usize, 0usize);
    for (n, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with("RBDY3") {
            cur = Some(DatBody {
                behaviour: String::new(),
                color: String::new(),
                node: [0.0; 3],
                vertices: Vec::new(),
                faces: Vec::new(),
            });
        } else if t.starts_with("PLAIN") {
            let b = cur.as_mut().ok_or_else(|| bad(n, "PLAIN outside a body"))?;
            b.behaviour = t
                .split_whitespace()
                .nth(3)
                .ok_or_else(|| bad(n, "no behaviour"))?
                .into();
        } else if t.starts_with("NO6xx") {
            let b = cur.as_mut().ok_or_else(|| bad(n, "node outside a body"))?;
            for (k, key) in ["coo1=", "coo2=", "coo3="].iter().enumerate() {
                b.node[k] = field(t, key).ok_or_else(|| bad(n, "bad node coordinates"))?;
            }
        } else if t.starts_with("POLYR") {
            let b = cur.as_mut().ok_or_else(|| bad(n, "POLYR outside a body"))?;
            b.color = t
                .split_whitespace()
                .nth(3)
                .ok_or_else(|| bad(n, "no colour"))?
                .into();
            want = (
                field(t, "nb_vertex=").ok_or_else(|| bad(n, "no nb_vertex"))? as usize,
                field(t, "nb_faces=").ok_or_else(|| bad(n, "no nb_faces"))? as usize,
            );
        } else if t.starts_with("coo1=") && cur.as_ref().is_some_and(|b| !b.color.is_empty()) {
            let b = cur.as_mut().unwrap();
            let mut p = [0.0; 3];
            for (k, key) in ["coo1=", "coo2=", "coo3="].iter().enumerate() {
                p[k] = field(t, key).ok_or_else(|| bad(n, "bad vertex"))?;
            }
            b.vertices.push(p);
        } else if t.starts_with("ver1=") {
            let b = cur.as_mut().ok_or_else(|| bad(n, "face outside a body"))?;
            let mut f = [0usize; 3];
            for (k, key) in ["ver1=", "ver2=", "ver3="].iter().enumerate() {
                let v = field(t, key).ok_or_else(|| bad(n, "bad face"))?;
                if v < 1.0 || v as usize > want.0 {
                    return Err(bad(n, "vertex index out of range"));
                }
                f[k] = v as usize;
            }
            b.faces.push(f);
        } else if t.starts_with("$$$$$$") {
            if let Some(b) = cur.take() {
                if b.vertices.len() != want.0 || b.faces.len() != want.1 {
                    return Err(bad(
                        n,
                        "vertex or face count differs from nb_vertex / nb_faces",
                    ));
                }
                out.push(b);
            }
        }
    }
    if cur.is_some() {
        return Err(GkError::InvalidArgument(
            "BODIES.DAT ends inside a body (no $$$$$$)".into(),
        ));
    }
    Ok(out)
}
