//! ParaView output of a DEM run: each snapshot as three VTK XML PolyData files (`.vtp`,
//! ASCII) — the grains' faces, the walls, and the contact network — and one `.pvd` collection
//! that lists them by time, so ParaView opens the run as a time series it can scrub through.
//!
//! - Grains: every face of every grain in world coordinates, with cell fields `grain` (index),
//!   `velocity` (m/s), `coordination` (force-carrying contacts of the grain, walls included)
//!   and `rattler` (1 when it carries no force: Ouhbi et al.'s x0).
//! - Walls: each plane as a quadrilateral over the periodic cell (or the grains' extent), with
//!   `wall` (index) and `force` (N, along its normal over the last step).
//! - Contacts: one line per contact from grain A's centre to grain B's (B's periodic image
//!   across the boundary), or from a grain's centre to its contact points' centroid on a wall,
//!   with `normal_force` and `tangential_force` (N: the step's impulses over dt), `class` (1
//!   simple, 2 double, 3 triple), `loaded` (1 when a point carries force: the threshold of
//!   every statistic, [`Scene::force_threshold`]) and `wall` (1 for grain–wall contacts).
//!   Coloured by `normal_force` and drawn as tubes, the loaded lines are the force chains
//!   (`scripts/paraview-force-chains.py` does that in `pvpython`).
//!
//! File format: VTK's XML formats, "VTKFile type=PolyData" with inline ASCII data arrays and
//! the "Collection" file of `.pvd` (Kitware's VTK file formats document).

use super::body::plane_basis;
use super::scene::{Entity, Scene};
use crate::error::Result;
use crate::mesh::io::write_atomic;
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One contact as the network shows it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkLine {
    pub from: Vector3<f64>,
    pub to: Vector3<f64>,
    pub normal_force: f64,
    pub tangential_force: f64,
    pub class: u8,
    pub loaded: bool,
    pub wall: bool,
    /// The contact's bodies: grain indices (`b` the grain for a grain–wall contact, `a` then
    /// the wall's index).
    pub a: usize,
    pub b: usize,
}

/// The contact network of the scene's last step, in its contact order.
pub fn contact_network(scene: &Scene) -> Vec<NetworkLine> {
    let h = scene.params.solver.dt;
    let threshold = scene.force_threshold();
    scene
        .contacts()
        .iter()
        .filter_map(|c| {
            let (n, t) = c
                .impulses
                .iter()
                .fold((0.0, Vector3::zeros()), |(n, t), imp| {
                    let rn = imp.dot(&c.normal);
                    (n + rn, t + (imp - c.normal * rn))
                });
            let class = match c.class {
                super::contact::ContactClass::Simple => 1,
                super::contact::ContactClass::Double => 2,
                super::contact::ContactClass::Triple => 3,
            };
            let loaded = c.loaded_points(threshold) > 0;
            let (from, to, wall, a, b) = match (c.a, c.b) {
                (Entity::Grain(a), Entity::Grain(b)) => (
                    scene.grains[a].pose.position,
                    (scene.grains[b].pose.position + c.shift),
                    false,
                    a,
                    b,
                ),
                (Entity::Wall(k), Entity::Grain(b)) => {
                    let m = c.points.len().max(1) as f64;
                    let centroid = c
                        .points
                        .iter()
                        .fold(Vector3::zeros(), |s, p| s + p * (1.0 / m));
                    (scene.grains[b].pose.position, centroid, true, k, b)
                }
                _ => return None,
            };
            Some(NetworkLine {
                from,
                to,
                normal_force: n / h,
                tangential_force: t.norm() / h,
                class,
                loaded,
                wall,
                a,
                b,
            })
        })
        .collect()
}

fn header(w: &mut dyn Write, points: usize, verts_lines: (&str, usize)) -> std::io::Result<()> {
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(
        w,
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
    )?;
    writeln!(w, "<PolyData>")?;
    let (kind, cells) = verts_lines;
    let n = |k: &str| if k == kind { cells } else { 0 };
    writeln!(
        w,
        "<Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">",
        n("Lines"),
        n("Polys")
    )
}

fn footer(w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "</Piece>\n</PolyData>\n</VTKFile>")
}

fn points(w: &mut dyn Write, p: &[Vector3<f64>]) -> std::io::Result<()> {
    writeln!(
        w,
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
    )?;
    for x in p {
        writeln!(w, "{} {} {}", x[0], x[1], x[2])?;
    }
    writeln!(w, "</DataArray>\n</Points>")
}

/// Cells of `kind` ("Polys" or "Lines") given by their point lists.
fn cells(w: &mut dyn Write, kind: &str, c: &[Vec<usize>]) -> std::io::Result<()> {
    writeln!(w, "<{kind}>")?;
    writeln!(
        w,
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
    )?;
    for cell in c {
        let s: Vec<String> = cell.iter().map(|i| i.to_string()).collect();
        writeln!(w, "{}", s.join(" "))?;
    }
    writeln!(w, "</DataArray>")?;
    writeln!(
        w,
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
    )?;
    let mut end = 0;
    for cell in c {
        end += cell.len();
        writeln!(w, "{end}")?;
    }
    writeln!(w, "</DataArray>\n</{kind}>")
}

/// A cell field: `components` values per cell.
fn field(
    w: &mut dyn Write,
    name: &str,
    kind: &str,
    components: usize,
    values: impl Iterator<Item = String>,
) -> std::io::Result<()> {
    writeln!(
        w,
        "<DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    )?;
    for v in values {
        writeln!(w, "{v}")?;
    }
    writeln!(w, "</DataArray>")
}

/// The grains' faces with their fields.
pub fn write_grains(scene: &Scene, w: &mut dyn Write) -> std::io::Result<()> {
    let (z, _) = super::compression::force_carrying(scene);
    let mut pts = Vec::new();
    let mut faces = Vec::new();
    let mut owner = Vec::new();
    for (i, g) in scene.grains.iter().enumerate() {
        let base = pts.len();
        pts.extend(g.body.world_vertices(&g.pose));
        for f in &g.body.faces {
            faces.push(f.iter().map(|&v| base + v as usize).collect());
            owner.push(i);
        }
    }
    header(w, pts.len(), ("Polys", faces.len()))?;
    points(w, &pts)?;
    cells(w, "Polys", &faces)?;
    writeln!(w, "<CellData Scalars=\"grain\">")?;
    field(w, "grain", "Int32", 1, owner.iter().map(|i| i.to_string()))?;
    field(
        w,
        "velocity",
        "Float64",
        3,
        owner.iter().map(|&i| {
            let v = scene.grains[i].velocity;
            format!("{} {} {}", v[0], v[1], v[2])
        }),
    )?;
    field(
        w,
        "coordination",
        "Int32",
        1,
        owner.iter().map(|&i| z[i].to_string()),
    )?;
    field(
        w,
        "rattler",
        "UInt8",
        1,
        owner.iter().map(|&i| u8::from(z[i] == 0).to_string()),
    )?;
    writeln!(w, "</CellData>")?;
    footer(w)
}

/// The walls as quadrilaterals over the cell (or the grains' extent without one).
pub fn write_walls(scene: &Scene, w: &mut dyn Write) -> std::io::Result<()> {
    let forces = scene.wall_forces();
    let reach = scene
        .grains
        .iter()
        .map(|g| g.pose.position.norm() + g.body.radius)
        .fold(0.0, f64::max);
    let mut pts = Vec::new();
    let mut quads = Vec::new();
    for wall in &scene.walls {
        let base = pts.len();
        match scene.cell {
            // The periodic cell's section at the wall's height (horizontal walls).
            Some(c) if wall.normal[0] == 0.0 && wall.normal[1] == 0.0 => {
                let z = wall.origin[2];
                pts.extend([
                    Vector3::new(0.0, 0.0, z),
                    Vector3::new(c.lx, 0.0, z),
                    Vector3::new(c.lx, c.ly, z),
                    Vector3::new(0.0, c.ly, z),
                ]);
            }
            _ => {
                let (u, v) = plane_basis(&wall.normal);
                let r = reach.max(f64::MIN_POSITIVE);
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    pts.push(wall.origin + (u * (a * r) + v * (b * r)));
                }
            }
        }
        quads.push((base..base + 4).collect());
    }
    header(w, pts.len(), ("Polys", quads.len()))?;
    points(w, &pts)?;
    cells(w, "Polys", &quads)?;
    writeln!(w, "<CellData Scalars=\"wall\">")?;
    field(
        w,
        "wall",
        "Int32",
        1,
        (0..quads.len()).map(|k| k.to_string()),
    )?;
    field(
        w,
        "force",
        "Float64",
        1,
        forces.iter().map(|f| f.to_string()),
    )?;
    writeln!(w, "</CellData>")?;
    footer(w)
}

/// The contact network as lines with their forces.
pub fn write_contacts(scene: &Scene, w: &mut dyn Write) -> std::io::Result<()> {
    let net = contact_network(scene);
    let pts: Vec<Vector3<f64>> = net.iter().flat_map(|l| [l.from, l.to]).collect();
    let lines: Vec<Vec<usize>> = (0..net.len()).map(|i| vec![2 * i, 2 * i + 1]).collect();
    header(w, pts.len(), ("Lines", lines.len()))?;
    points(w, &pts)?;
    cells(w, "Lines", &lines)?;
    writeln!(w, "<CellData Scalars=\"normal_force\">")?;
    let num = |f: fn(&NetworkLine) -> String| net.iter().map(f);
    field(
        w,
        "normal_force",
        "Float64",
        1,
        num(|l| l.normal_force.to_string()),
    )?;
    field(
        w,
        "tangential_force",
        "Float64",
        1,
        num(|l| l.tangential_force.to_string()),
    )?;
    field(w, "class", "UInt8", 1, num(|l| l.class.to_string()))?;
    field(
        w,
        "loaded",
        "UInt8",
        1,
        num(|l| u8::from(l.loaded).to_string()),
    )?;
    field(w, "wall", "UInt8", 1, num(|l| u8::from(l.wall).to_string()))?;
    writeln!(w, "</CellData>")?;
    footer(w)
}

/// A run's snapshots in a folder: `grains_<step>.vtp`, `walls_<step>.vtp`,
/// `contacts_<step>.vtp` and the collection `<name>.pvd`, rewritten (atomically) after each
/// snapshot so an interrupted run still opens.
#[derive(Clone, Debug)]
pub struct Series {
    dir: PathBuf,
    name: String,
    /// (time, step) of each snapshot written.
    snapshots: Vec<(f64, u64)>,
}

impl Series {
    pub fn new(dir: &Path, name: &str) -> Self {
        Series {
            dir: dir.to_path_buf(),
            name: name.to_string(),
            snapshots: Vec::new(),
        }
    }

    /// The folder the series is written in.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The collection file.
    pub fn pvd(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.name))
    }

    /// Write the scene's snapshot (once per step: a repeated step is skipped).
    pub fn write(&mut self, scene: &Scene) -> Result<()> {
        if self.snapshots.last().is_some_and(|s| s.1 == scene.steps) {
            return Ok(());
        }
        let s = scene.steps;
        write_atomic(&self.dir.join(format!("grains_{s:07}.vtp")), |w| {
            write_grains(scene, w)
        })?;
        write_atomic(&self.dir.join(format!("walls_{s:07}.vtp")), |w| {
            write_walls(scene, w)
        })?;
        write_atomic(&self.dir.join(format!("contacts_{s:07}.vtp")), |w| {
            write_contacts(scene, w)
        })?;
        self.snapshots.push((scene.time, s));
        let snapshots = &self.snapshots;
        write_atomic(&self.pvd(), |w| {
            writeln!(w, "<?xml version=\"1.0\"?>")?;
            writeln!(
                w,
                "<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>"
            )?;
            for (t, s) in snapshots {
                for (part, kind) in ["grains", "walls", "contacts"].iter().enumerate() {
                    writeln!(
                        w,
                        "<DataSet timestep=\"{t}\" part=\"{part}\" name=\"{kind}\" file=\"{kind}_{s:07}.vtp\"/>"
                    )?;
                }
            }
            writeln!(w, "</Collection>\n</VTKFile>")
        })
    }
}

/// The contact network of the last step as CSV (one row per contact, in the order of the
/// `.vtp` lines): the bodies, whether B touches a wall, the class, whether it carries force,
/// and the forces (N).
pub fn write_contacts_csv(scene: &Scene, w: &mut dyn Write) -> std::io::Result<()> {
    writeln!(w, "a,b,wall,class,loaded,normal_force,tangential_force")?;
    for l in contact_network(scene) {
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            l.a,
            l.b,
            u8::from(l.wall),
            l.class,
            u8::from(l.loaded),
            l.normal_force,
            l.tangential_force
        )?;
    }
    Ok(())
}
