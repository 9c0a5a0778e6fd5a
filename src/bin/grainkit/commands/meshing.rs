//! Meshing commands: Loop subdivision, quadric decimation, Hausdorff distance, α-shapes.

use crate::cli::*;
use crate::common::*;
use grainkit::mesh::io::{read_cloud, read_mesh, write_mesh, WriteOptions};
use grainkit::mesh::validate::report;
use grainkit::GkError;
use serde_json::json;

/// `grainkit subdivide`.
pub fn subdivide(a: SubdivideArgs) -> Result<(), GkError> {
    let SubdivideArgs {
        input,
        iterations,
        threshold,
        out,
        json,
    } = a;
    let m = read_mesh(&input)?;
    let s = grainkit::meshing::subdivide::loop_subdivide_threshold(&m, iterations, threshold)?;
    write_mesh(&out, &s, &WriteOptions::default())?;
    let v = json!({"input": input.display().to_string(), "iterations": iterations,
        "faces_in": m.face_count(), "faces": s.face_count(), "vertices": s.vertex_count(),
        "out": out.display().to_string()});
    emit(json, &v, || print_text(&out, &v));

    Ok(())
}

/// `grainkit decimate`.
pub fn decimate(a: DecimateArgs) -> Result<(), GkError> {
    let DecimateArgs {
        input,
        faces,
        fraction,
        preserve_topology,
        preserve_boundary,
        boundary_weight,
        preserve_normal,
        no_optimal_placement,
        quality_threshold,
        planar_quadric,
        planar_weight,
        fit_iterations,
        preset,
        out,
        json,
    } = a;
    use grainkit::meshing::decimate::{decimate, DecimateOptions};
    let m = read_mesh(&input)?;
    let o = DecimateOptions {
        target_faces: faces.unwrap_or(0),
        target_fraction: fraction.unwrap_or(0.0),
        quality_threshold,
        preserve_boundary,
        boundary_weight,
        preserve_normal,
        preserve_topology,
        optimal_placement: !no_optimal_placement,
        planar_quadric,
        planar_weight,
        quality_weight: false,
        ..match preset {
            crate::cli::Preset::Default => DecimateOptions::default(),
            crate::cli::Preset::Quality => DecimateOptions::quality(0),
            crate::cli::Preset::Fast => DecimateOptions::fast(0),
        }
    };
    let o = DecimateOptions {
        fit_iterations: fit_iterations.unwrap_or(o.fit_iterations),
        ..o
    };
    let t = std::time::Instant::now();
    let d = decimate(&m, &o)?;
    let seconds = t.elapsed().as_secs_f64();
    write_mesh(&out, &d.mesh, &WriteOptions::default())?;
    if !d.reached {
        eprintln!(
            "grainkit: warning: stopped at {} faces, target {} ({})",
            d.mesh.face_count(),
            d.target_faces,
            if d.mesh.face_count() < d.target_faces {
                "a closed mesh loses faces in pairs"
            } else {
                "no further collapse keeps the surface valid"
            }
        );
    }
    let v = with_fields(
        &d,
        json!({"input": input.display().to_string(), "faces_in": m.face_count(),
            "faces": d.mesh.face_count(), "vertices": d.mesh.vertex_count(),
            "seconds": seconds, "out": out.display().to_string()}),
    );
    emit(json, &v, || print_text(&out, &v));

    Ok(())
}

/// `grainkit hausdorff`.
pub fn hausdorff(a: HausdorffArgs) -> Result<(), GkError> {
    let HausdorffArgs {
        a,
        b,
        face_samples,
        seed,
        json,
    } = a;
    use grainkit::meshing::hausdorff::{hausdorff, OneSided, Sampling};
    let (ma, mb) = (read_mesh(&a)?, read_mesh(&b)?);
    let s = Sampling {
        vertices: true,
        face_samples,
        seed,
    };
    let h = hausdorff(&ma, &mb, &s)?;
    let side = |o: &OneSided| {
        json!({"samples": o.samples, "min": o.min, "max": o.max,
        "mean": o.mean, "rms": o.rms})
    };
    let v = json!({"a": a.display().to_string(), "b": b.display().to_string(),
        "a_to_b": side(&h.a_to_b), "b_to_a": side(&h.b_to_a), "symmetric": h.symmetric,
        "diagonal": h.diagonal, "symmetric_relative": h.symmetric / h.diagonal});
    emit(json, &v, || {
        println!(
            "Hausdorff {:.6} ({:.4} % of the diagonal); A→B max {:.6} mean {:.6} rms {:.6}; \
             B→A max {:.6} mean {:.6} rms {:.6}",
            h.symmetric,
            100.0 * h.symmetric / h.diagonal,
            h.a_to_b.max,
            h.a_to_b.mean,
            h.a_to_b.rms,
            h.b_to_a.max,
            h.b_to_a.mean,
            h.b_to_a.rms
        );
    });

    Ok(())
}

/// `grainkit alpha`.
pub fn alpha(a: AlphaArgs) -> Result<(), GkError> {
    let AlphaArgs {
        points,
        alpha,
        optimal,
        grain,
        out,
        json,
    } = a;
    use grainkit::meshing::{alpha_shape::AlphaShape, delaunay::Delaunay};
    let cloud = read_cloud(&points)?;
    let (pts, removed) = if grain {
        let split =
            grainkit::scan::outliers::statistical_outliers(cloud.points(), &Default::default())?;
        (split.kept_points(cloud.points()), split.removed())
    } else {
        (cloud.points().to_vec(), 0)
    };
    let dt = Delaunay::new(&pts)?;
    let shape = AlphaShape::new(&dt);
    use grainkit::meshing::alpha_shape::AlphaChoice;
    let (a, b) = shape.boundary_for(match alpha {
        Some(a) => AlphaChoice::Fixed(a),
        None if optimal => AlphaChoice::Optimal,
        // clap requires one of --alpha, --optimal and --grain.
        None => AlphaChoice::Grain,
    })?;
    let mesh = b.mesh;
    write_mesh(&out, &mesh, &WriteOptions::default())?;
    let r = report(&mesh);
    let v = json!({"alpha": a, "alpha_solid": shape.alpha_solid(), "outliers_removed": removed,
        "components": shape.solid_components(a), "points": cloud.len(),
        "duplicates": dt.duplicates.len(), "vertices": mesh.vertex_count(),
        "faces": mesh.face_count(), "closed": r.closed, "manifold": r.manifold,
        "surface_components": r.components, "genus": r.genus,
        "split_vertices": b.split_vertices, "split_edges": b.split_edges,
        "out": out.display().to_string()});
    emit(json, &v, || print_text(&out, &v));

    Ok(())
}
