//! Mesh commands: info, hull, convert, repair.

use crate::cli::*;
use crate::common::*;
use grainkit::geometry::mass::mass_properties;
use grainkit::mesh::io::{read_cloud, read_mesh, write_mesh, Format, WriteOptions};
use grainkit::mesh::repair::{repair, RepairOptions};
use grainkit::mesh::validate::report;
use grainkit::{convex_hull, GkError, TriMesh};
use serde_json::{json, Value};

/// `grainkit info`.
pub fn info(a: InfoArgs) -> Result<(), GkError> {
    let InfoArgs { mesh, json } = a;
    let m = read_mesh(&mesh)?;
    let v = info_json(&m);
    emit(json, &v, || print_text(&mesh, &v));

    Ok(())
}

/// `grainkit hull`.
pub fn hull(a: HullArgs) -> Result<(), GkError> {
    let HullArgs { input, out, ascii } = a;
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

    Ok(())
}

/// `grainkit convert`.
pub fn convert(a: ConvertArgs) -> Result<(), GkError> {
    let ConvertArgs {
        input,
        output,
        ascii,
    } = a;
    let m = read_mesh(&input)?;
    write_mesh(&output, &m, &WriteOptions { ascii })?;

    Ok(())
}

/// `grainkit repair`.
pub fn repair_command(a: RepairArgs) -> Result<(), GkError> {
    let RepairArgs {
        input,
        out,
        weld_tolerance,
        json,
        ascii,
    } = a;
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
    let v = with_fields(
        &s,
        json!({"closed_oriented_manifold": report(&fixed).is_closed_oriented_manifold()}),
    );
    emit(json, &v, || print_text(&out, &v));

    Ok(())
}

/// The `info` document: report and mass properties (null with `mass_error` when the mesh is
/// not a closed oriented manifold).
pub fn info_json(m: &TriMesh) -> Value {
    let mut v = value(&report(m));
    let obj = v.as_object_mut().expect("object");
    match mass_properties(m) {
        Ok(mp) => {
            if let Value::Object(mass) = value(&mp) {
                obj.extend(mass);
            }
        }
        Err(e) => {
            // The same keys as a success, null.
            if let Value::Object(mass) = value(&grainkit::geometry::mass::MassProperties::default())
            {
                obj.extend(mass.into_iter().map(|(k, _)| (k, Value::Null)));
            }
            obj.insert("mass_error".into(), json!(e.to_string()));
        }
    }
    v
}
