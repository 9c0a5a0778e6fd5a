//! The `grainkit` command line: mesh inspection, conversion, repair and convex hulls.
//! Exit codes: 0 success, 1 a failure of the requested work (one-line error on stderr),
//! 2 a usage error (from clap).

use clap::{Parser, Subcommand};
use grainkit::geometry::mass::mass_properties;
use grainkit::mesh::io::{read_cloud, read_mesh, write_mesh, Format, WriteOptions};
use grainkit::mesh::primitives;
use grainkit::mesh::repair::{repair, RepairOptions};
use grainkit::mesh::validate::report;
use grainkit::{convex_hull, GkError, TriMesh};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "grainkit",
    version,
    about = "Grains from 3D scans to DEM-ready polyhedra"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a mesh and print its topology and mass properties.
    Info {
        /// Mesh file (.obj .ply .off .stl).
        mesh: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Convex hull of a mesh's vertices or of a point cloud (.xyz).
    Hull {
        input: PathBuf,
        #[arg(long, short)]
        out: PathBuf,
        /// Write PLY/STL as ASCII.
        #[arg(long)]
        ascii: bool,
    },
    /// Convert between mesh formats (by extension).
    Convert {
        input: PathBuf,
        output: PathBuf,
        /// Write PLY/STL as ASCII.
        #[arg(long)]
        ascii: bool,
    },
    /// Weld, drop degenerate and duplicate faces, orient consistently and outward.
    Repair {
        input: PathBuf,
        #[arg(long, short)]
        out: PathBuf,
        /// Weld tolerance relative to the bounding-box diagonal (0: exact duplicates only).
        #[arg(long, default_value_t = grainkit::mesh::weld::DEFAULT_WELD_TOLERANCE)]
        weld_tolerance: f64,
        /// Print the repair summary as JSON.
        #[arg(long)]
        json: bool,
        /// Write PLY/STL as ASCII.
        #[arg(long)]
        ascii: bool,
    },
    /// Spherical-harmonic grains: meshes from anm files, fits of meshes.
    #[command(subcommand)]
    Sh(ShCommand),
    /// Run the chain that exists so far on built-in shapes and a built-in NIST particle, and
    /// check it against analytic and NIST values.
    Demo {
        /// Directory for the meshes written on the way.
        #[arg(long, short, default_value = "grainkit-demo")]
        out: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
enum ShCommand {
    /// Mesh an anm file: dense (--resolution K: 20·K² triangles) or seed 001's parametric
    /// grid (--method grid|equal-arc --divisions N: 2N(N−1) faces, 2N² as the paper counts).
    Mesh {
        anm: PathBuf,
        #[arg(long, short)]
        out: PathBuf,
        #[arg(long, conflicts_with_all = ["method", "divisions"])]
        resolution: Option<usize>,
        #[arg(long, value_enum, requires = "divisions")]
        method: Option<MethodArg>,
        #[arg(long, requires = "method")]
        divisions: Option<usize>,
        #[arg(long)]
        json: bool,
    },
    /// Fit SH coefficients up to a degree to a closed mesh, about its centroid.
    Fit {
        mesh: PathBuf,
        #[arg(long)]
        degree: usize,
        #[arg(long, short)]
        out: PathBuf,
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum MethodArg {
    /// Method 2: uniform θ–φ grid.
    Grid,
    /// Method 3: θ per meridian for equal chords (Algorithm 1).
    EqualArc,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("grainkit: error: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(cmd: Command) -> Result<(), GkError> {
    match cmd {
        Command::Info { mesh, json } => {
            let m = read_mesh(&mesh)?;
            let v = info_json(&m);
            if json {
                println!("{}", serde_json::to_string_pretty(&v).expect("json"));
            } else {
                print_text(&mesh, &v);
            }
        }
        Command::Hull { input, out, ascii } => {
            let points = match Format::from_path(&input)? {
                Format::Xyz => read_cloud(&input)?.into_points(),
                _ => read_mesh(&input)?.into_parts().0,
            };
            let h = convex_hull(&points)?;
            write_mesh(&out, &h.mesh, &WriteOptions { ascii })?;
            eprintln!(
                "hull of {} points: {} vertices, {} faces -> {}",
                points.len(),
                h.mesh.vertex_count(),
                h.mesh.face_count(),
                out.display()
            );
        }
        Command::Convert {
            input,
            output,
            ascii,
        } => {
            let m = read_mesh(&input)?;
            write_mesh(&output, &m, &WriteOptions { ascii })?;
        }
        Command::Repair {
            input,
            out,
            weld_tolerance,
            json,
            ascii,
        } => {
            if !weld_tolerance.is_finite() {
                return Err(GkError::InvalidArgument(
                    "weld tolerance must be finite".into(),
                ));
            }
            let m = read_mesh(&input)?;
            let opts = RepairOptions {
                weld_tolerance,
                ..Default::default()
            };
            let (fixed, s) = repair(&m, &opts);
            write_mesh(&out, &fixed, &WriteOptions { ascii })?;
            let r = report(&fixed);
            let v = json!({
                "welded_vertices": s.welded_vertices,
                "dropped_repeated_index_faces": s.dropped_repeated_index_faces,
                "dropped_zero_area_faces": s.dropped_zero_area_faces,
                "dropped_duplicate_faces": s.dropped_duplicate_faces,
                "removed_unreferenced_vertices": s.removed_unreferenced_vertices,
                "reoriented_faces": s.reoriented_faces,
                "flipped_components": s.flipped_components,
                "non_orientable": s.non_orientable,
                "closed_oriented_manifold": r.is_closed_oriented_manifold(),
            });
            if json {
                println!("{}", serde_json::to_string_pretty(&v).expect("json"));
            } else {
                print_text(&out, &v);
            }
        }
        Command::Demo { out, json } => demo(&out, json)?,
        Command::Sh(cmd) => sh(cmd)?,
    }
    Ok(())
}

fn sh(cmd: ShCommand) -> Result<(), GkError> {
    use grainkit::sh::{anm, eval::ShSurface, fit, mesh::dense_mesh, parametric};
    match cmd {
        ShCommand::Mesh {
            anm: file,
            out,
            resolution,
            method,
            divisions,
            json,
        } => {
            let s = ShSurface::new(anm::read(&file)?);
            let (m, paper) = match (resolution, method, divisions) {
                (Some(k), None, None) => (dense_mesh(&s, k)?, None),
                (None, Some(method), Some(n)) => {
                    let method = match method {
                        MethodArg::Grid => parametric::ParametricMethod::Grid,
                        MethodArg::EqualArc => parametric::ParametricMethod::EqualArc,
                    };
                    let pm = parametric::parametric_mesh(&s, method, n)?;
                    let paper = pm.paper_face_count();
                    (pm.mesh, Some((paper, pm.objective)))
                }
                _ => {
                    return Err(GkError::InvalidArgument(
                        "give --resolution K, or --method and --divisions".into(),
                    ))
                }
            };
            write_mesh(&out, &m, &WriteOptions::default())?;
            let mp = mass_properties(&m)?;
            let mut v = json!({"faces": m.face_count(), "vertices": m.vertex_count(),
                                "volume": mp.volume, "area": mp.area, "degree": s.degree()});
            if let Some((paper, obj)) = paper {
                v["paper_face_count"] = json!(paper);
                v["chord_objective"] = json!(obj);
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&v).expect("json"));
            } else {
                print_text(&out, &v);
            }
        }
        ShCommand::Fit {
            mesh,
            degree,
            out,
            json,
        } => {
            let m = read_mesh(&mesh)?;
            let c = mass_properties(&m)?.centroid;
            let (tp, r, w) = fit::samples_from_mesh(&m, c);
            let f = fit::fit(&tp, &r, Some(&w), degree)?;
            anm::write(&out, &f.coefficients)?;
            let v = json!({"degree": degree, "samples": r.len(), "centroid": c,
                            "relative_squared_error": f.relative_squared_error, "rms_error": f.rms_error});
            if json {
                println!("{}", serde_json::to_string_pretty(&v).expect("json"));
            } else {
                print_text(&out, &v);
            }
        }
    }
    Ok(())
}

/// The `info` document: report and mass properties (null with `mass_error` when the mesh is
/// not a closed oriented manifold).
fn info_json(m: &TriMesh) -> Value {
    let r = report(m);
    let mut v = json!({
        "vertices": r.vertices,
        "faces": r.faces,
        "edges": r.edges,
        "closed": r.closed,
        "manifold": r.manifold,
        "oriented": r.oriented,
        "orientable": r.orientable,
        "components": r.components,
        "euler_characteristic": r.euler_characteristic,
        "genus": r.genus,
        "boundary_edges": r.boundary_edges,
        "non_manifold_edges": r.non_manifold_edges,
        "non_manifold_vertices": r.non_manifold_vertices,
        "inconsistent_edges": r.inconsistent_edges,
        "duplicate_vertices": r.duplicate_vertices,
        "unreferenced_vertices": r.unreferenced_vertices,
        "repeated_index_faces": r.repeated_index_faces,
        "zero_area_faces": r.zero_area_faces,
        "duplicate_faces": r.duplicate_faces,
        "inverted_components": r.inverted_components,
    });
    let obj = v.as_object_mut().expect("object");
    match mass_properties(m) {
        Ok(mp) => {
            obj.insert("volume".into(), json!(mp.volume));
            obj.insert("area".into(), json!(mp.area));
            obj.insert("centroid".into(), json!(mp.centroid));
            obj.insert("inertia".into(), json!(mp.inertia));
            obj.insert("principal_moments".into(), json!(mp.principal_moments));
            obj.insert("principal_axes".into(), json!(mp.principal_axes));
        }
        Err(e) => {
            for k in [
                "volume",
                "area",
                "centroid",
                "inertia",
                "principal_moments",
                "principal_axes",
            ] {
                obj.insert(k.into(), Value::Null);
            }
            obj.insert("mass_error".into(), json!(e.to_string()));
        }
    }
    v
}

fn print_text(path: &Path, v: &Value) {
    println!("{}", path.display());
    for (k, val) in v.as_object().expect("object") {
        println!("  {k:<30} {val}");
    }
}

/// NIST particle IN-coarse-anm-00005 (MIT licence, see tests/data/nist-anm/LICENSE).
const NIST_00005: &str = include_str!("../../tests/data/nist-anm/IN-coarse-anm-00005.dat");

/// Built-in shapes through read/write, repair, mass properties and hull, each compared with
/// its analytic value.
fn demo(out: &Path, json: bool) -> Result<(), GkError> {
    use std::f64::consts::PI;
    std::fs::create_dir_all(out).map_err(|e| GkError::Io {
        path: out.to_path_buf(),
        source: e,
    })?;
    let mut rows = Vec::new();
    let mut check = |name: &str, got: f64, want: f64| {
        rows.push(json!({"quantity": name, "grainkit": got, "reference": want,
                          "relative_error": ((got - want) / want).abs()}));
    };
    // 1. An ellipsoid with the seed paper's mean dimensions (L, I, S = 29.6, 25.7, 21.6 mm),
    //    written as STL (corners unshared), read back and repaired.
    let (a, b, c) = (29.6 / 2.0, 25.7 / 2.0, 21.6 / 2.0);
    let ell = primitives::ellipsoid(6, a, b, c);
    let stl = out.join("ellipsoid.stl");
    write_mesh(&stl, &ell, &WriteOptions { ascii: false })?;
    let (fixed, _) = repair(&read_mesh(&stl)?, &RepairOptions::default());
    let ply = out.join("ellipsoid.ply");
    write_mesh(&ply, &fixed, &WriteOptions::default())?;
    let mp = mass_properties(&read_mesh(&ply)?)?;
    check(
        "ellipsoid volume (mm^3)",
        mp.volume,
        4.0 / 3.0 * PI * a * b * c,
    );
    check(
        "ellipsoid area (mm^2)",
        mp.area,
        primitives::ellipsoid_area(a, b, c),
    );
    // 2. The convex hull of a jittered cube lattice with duplicates is the cube.
    let mut pts = Vec::new();
    for i in 0..=10 {
        for j in 0..=10 {
            for k in 0..=10 {
                let p = [i as f64, j as f64, k as f64];
                pts.push(p);
                pts.push(p);
            }
        }
    }
    let h = convex_hull(&pts)?;
    write_mesh(
        out.join("lattice_hull.off"),
        &h.mesh,
        &WriteOptions::default(),
    )?;
    check("lattice hull vertices", h.mesh.vertex_count() as f64, 8.0);
    check(
        "lattice hull volume",
        mass_properties(&h.mesh)?.volume,
        1000.0,
    );
    // 3. An inward-facing sphere is flipped by repair.
    let s = primitives::icosphere(5, 10.0).flipped();
    let (s2, summary) = repair(&s, &RepairOptions::default());
    check("flipped components", summary.flipped_components as f64, 1.0);
    check(
        "sphere volume",
        mass_properties(&s2)?.volume,
        4.0 / 3.0 * PI * 1000.0,
    );
    // 4. A real gravel particle (NIST IN-coarse 00005, built in): its spherical-harmonic
    //    series meshed densely and by seed 001's two parametric methods.
    use grainkit::sh::{anm, eval::ShSurface, mesh::dense_mesh, parametric};
    let particle = anm::parse(NIST_00005, Path::new("IN-coarse-anm-00005.dat"))?;
    let surface = ShSurface::new(particle);
    let dense = dense_mesh(&surface, 60)?;
    write_mesh(
        out.join("nist_00005_dense.ply"),
        &dense,
        &WriteOptions::default(),
    )?;
    let v_dense = mass_properties(&dense)?.volume;
    check("NIST 00005 volume (mm^3)", v_dense, 1173.0);
    for (name, method) in [
        ("grid", parametric::ParametricMethod::Grid),
        ("equal-arc", parametric::ParametricMethod::EqualArc),
    ] {
        let pm = parametric::parametric_mesh(&surface, method, 10)?;
        write_mesh(
            out.join(format!("nist_00005_{name}_200.ply")),
            &pm.mesh,
            &WriteOptions::default(),
        )?;
        check(
            &format!("00005 {name} N=10 volume / dense"),
            mass_properties(&pm.mesh)?.volume / v_dense,
            1.0,
        );
    }
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!(rows)).expect("json")
        );
    } else {
        println!(
            "{:<36} {:>18} {:>18} {:>10}",
            "quantity", "grainkit", "reference", "rel.err"
        );
        for r in &rows {
            println!(
                "{:<36} {:>18.9} {:>18.9} {:>10.2e}",
                r["quantity"].as_str().unwrap_or(""),
                r["grainkit"].as_f64().unwrap_or(f64::NAN),
                r["reference"].as_f64().unwrap_or(f64::NAN),
                r["relative_error"].as_f64().unwrap_or(f64::NAN)
            );
        }
        println!("meshes written to {}", out.display());
    }
    Ok(())
}
