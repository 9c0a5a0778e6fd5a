//! `demo`: one NIST particle through the chain.

use crate::cli::*;
use crate::common::create_dir;
use grainkit::geometry::mass::mass_properties;
use grainkit::mesh::io::{read_mesh, write_mesh, WriteOptions};
use grainkit::mesh::primitives;
use grainkit::mesh::repair::{repair, RepairOptions};
use grainkit::{convex_hull, GkError};
use serde_json::json;
use std::path::Path;

/// `grainkit demo`.
pub fn demo_command(a: DemoArgs) -> Result<(), GkError> {
    let DemoArgs { out, json } = a;
    run_demo(&out, json)?;
    Ok(())
}

/// NIST particle IN-coarse-anm-00005 (MIT licence, see tests/data/nist-anm/LICENSE).
pub const NIST_00005: &str =
    include_str!("../../../../tests/data/nist-anm/IN-coarse-anm-00005.dat");

/// Built-in shapes through read/write, repair, mass properties and hull, each compared with
/// its analytic value.
pub fn run_demo(out: &Path, json: bool) -> Result<(), GkError> {
    use std::f64::consts::PI;
    create_dir(out)?;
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
    //    series meshed densely and by the simplification comparison's two parametric methods.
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
