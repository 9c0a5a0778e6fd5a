//! Built-in grains and scans (`synth`) and scan cleaning (`scan`).

use crate::cli::*;
use crate::common::*;
use grainkit::mesh::io::{read_cloud, read_mesh, write_mesh, Format, WriteOptions};
use grainkit::{GkError, TriMesh};
use serde_json::{json, Value};
use std::path::Path;

/// `grainkit synth`.
pub fn synth(a: SynthArgs) -> Result<(), GkError> {
    let SynthArgs {
        grains,
        model,
        seed,
        points,
        resolution,
        spread,
        out,
    } = a;
    use rayon::prelude::*;
    let o = grainkit::synth::SynthOptions {
        points,
        resolution,
        spread,
        ..match model {
            SynthModel::Crushed => grainkit::synth::SynthOptions::crushed(),
            SynthModel::Ellipsoid => grainkit::synth::SynthOptions::ellipsoid(),
        }
    };
    create_dir(&out)?;
    let bar = progress(grains, "grains");
    (0..grains as u64)
        .into_par_iter()
        .try_for_each(|i| -> Result<(), GkError> {
            let g = grainkit::synth::grain(seed, i, &o)?;
            grainkit::mesh::io::write_cloud(
                out.join(format!("grain_{i:05}.xyz")),
                &g.scan,
                &WriteOptions::default(),
            )?;
            write_mesh(
                out.join(format!("grain_{i:05}.ply")),
                &g.mesh,
                &WriteOptions::default(),
            )?;
            bar.inc(1);
            Ok(())
        })?;
    bar.finish_and_clear();
    eprintln!(
        "{grains} synthetic grains (seed {seed}) -> {}",
        out.display()
    );

    Ok(())
}

pub fn run(cmd: ScanCommand) -> Result<(), GkError> {
    use rayon::prelude::*;
    match cmd {
        ScanCommand::Clean {
            scans,
            out,
            format,
            keep_pose,
            scan,
            json,
        } => {
            let mut files = Vec::new();
            for p in &scans {
                if p.is_dir() {
                    files.extend(scan_files(p)?);
                } else {
                    files.push(p.clone());
                }
            }
            create_dir(&out)?;
            let so = scan.options();
            let bar = progress(files.len(), "scans");
            let rows: Vec<Result<Value, GkError>> = files
                .par_iter()
                .map(|f| {
                    let r = (|| {
                        let p = grainkit::scan::preprocess(&read_cloud(f)?, &so)?;
                        let mesh = if keep_pose {
                            p.mesh.clone()
                        } else {
                            grainkit::scan::align::to_frame(
                                &p.mesh,
                                p.mass.centroid,
                                &p.mass.principal_axes,
                            )?
                        };
                        let stem = f.file_stem().map_or("scan".into(), |s| s.to_string_lossy());
                        let dest = out.join(format!("{stem}.{format}"));
                        write_mesh(&dest, &mesh, &WriteOptions::default())?;
                        let rec = &p.reconstruction;
                        let cov = rec.coverage();
                        let radial = rec.radial().map(|r| json!({"bins": r.bins,
                            "empty_bins": r.empty_bins, "iterations": r.iterations}));
                        Ok(json!({"scan": f.display().to_string(), "mesh": dest.display().to_string(),
                            "points": p.points_in, "outliers_removed": p.outliers_removed,
                            "mesher": if radial.is_some() { "radial" } else { "alpha" },
                            "alpha": rec.alpha(), "radial": radial,
                            "vertices": p.mesh.vertex_count(), "faces": p.mesh.face_count(),
                            "coverage_bins": cov.bins, "largest_hole": cov.largest_hole,
                            "volume": p.mass.volume, "area": p.mass.area,
                            "centre_of_mass": p.mass.centroid, "principal_axes": p.mass.principal_axes}))
                    })()
                    .map_err(|e: GkError| GkError::InvalidArgument(format!("{}: {e}", f.display())));
                    bar.inc(1);
                    r
                })
                .collect();
            bar.finish_and_clear();
            let rows: Vec<Value> = rows.into_iter().collect::<Result<_, _>>()?;
            emit(json, &Value::from(rows.clone()), || {
                for r in &rows {
                    println!(
                        "{} -> {}: {} points, {} outliers removed, volume {:.4}",
                        r["scan"].as_str().unwrap_or(""),
                        r["mesh"].as_str().unwrap_or(""),
                        r["points"],
                        r["outliers_removed"],
                        r["volume"].as_f64().unwrap_or(f64::NAN)
                    );
                }
            });
        }
    }
    Ok(())
}

/// The closed surface of a grain file: a mesh as read, a scan preprocessed, or a
/// spherical-harmonic grain meshed densely ([`ANM_RESOLUTION`]).
pub fn grain_surface(path: &Path, o: &grainkit::scan::ScanOptions) -> Result<TriMesh, GkError> {
    if crate::common::is_anm(path) {
        let s = grainkit::sh::eval::ShSurface::new(grainkit::sh::anm::read(path)?);
        return grainkit::sh::mesh::dense_mesh(&s, ANM_RESOLUTION);
    }
    if is_cloud_file(path)? {
        Ok(grainkit::scan::preprocess(&read_cloud(path)?, o)?.mesh)
    } else {
        read_mesh(path)
    }
}

/// The dense SH mesh of an `.anm` grain: K = 40, 20·K² = 32,000 triangles. On the 16 NIST
/// particles volume, area, convexity and sphericity are within 0.4 % of K = 90's (162,000
/// triangles); the large-face count depends on the mesh density at any K.
pub const ANM_RESOLUTION: usize = 40;

/// Is this file a point cloud (XYZ, or a PLY without faces)?
pub fn is_cloud_file(path: &Path) -> Result<bool, GkError> {
    Ok(match Format::from_path(path)? {
        Format::Xyz => true,
        Format::Ply => grainkit::mesh::io::ply::face_count(path)? == 0,
        _ => false,
    })
}
