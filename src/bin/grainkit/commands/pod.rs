//! `pod`: fit, inspect, reconstruct and project POD shape models.

use crate::cli::*;
use crate::commands::scan::grain_surface;
use crate::common::*;
use grainkit::mesh::io::{write_mesh, WriteOptions};
use grainkit::GkError;
use serde_json::json;

pub fn run(cmd: PodCommand) -> Result<(), GkError> {
    use grainkit::pod::{file, radii::principal_radii, PodModel};
    use rayon::prelude::*;
    match cmd {
        PodCommand::Fit {
            inputs,
            directions,
            scans,
            scan,
            out,
            json,
        } => {
            if !(4..=100_000).contains(&directions) {
                return Err(GkError::InvalidArgument(
                    "--directions must be in 4..=100000".into(),
                ));
            }
            let mut files = Vec::new();
            for p in &inputs {
                if p.is_dir() {
                    files.extend(if scans {
                        scan_files(p)?
                    } else {
                        mesh_files(p)?
                    });
                } else {
                    files.push(p.clone());
                }
            }
            let so = scan.options();
            let q = grainkit::sphere::quadrature::isotropic(directions)?;
            let bar = progress(files.len(), "grains");
            let samples: Vec<Result<(Vec<f64>, usize), GkError>> = files
                .par_iter()
                .map(|f| {
                    let r = grain_surface(f, &so)
                        .and_then(|m| principal_radii(&m, &q.directions))
                        .map(|s| (s.radii, s.multi_hit_rays))
                        .map_err(|e| GkError::InvalidArgument(format!("{}: {e}", f.display())));
                    bar.inc(1);
                    r
                })
                .collect();
            bar.finish_and_clear();
            let mut radii = Vec::with_capacity(files.len());
            let mut multi = 0;
            for s in samples {
                let (r, m) = s?;
                radii.push(r);
                multi += m;
            }
            let model = PodModel::fit(&radii, q.directions, q.weights)?;
            file::save(&out, &model)?;
            let v = json!({"grains": model.grains(), "directions": model.dimension(),
                            "multi_hit_rays": multi, "delta1": model.delta1(),
                            "modes_for_10_percent": model.modes_for_error(0.1)});
            emit(json, &v, || print_text(&out, &v));
        }
        PodCommand::Info { model, json } => {
            let m = file::load(&model)?;
            let eps: Vec<f64> = (0..=m.singular_values.len())
                .map(|k| m.epsilon(k))
                .collect();
            let v = json!({"grains": m.grains(), "directions": m.dimension(),
                            "singular_values": m.singular_values, "epsilon": eps, "delta1": m.delta1(),
                            "modes_for_error": {"0.2": m.modes_for_error(0.2), "0.1": m.modes_for_error(0.1),
                                                 "0.05": m.modes_for_error(0.05), "0.01": m.modes_for_error(0.01)}});
            emit(json, &v, || {
                println!(
                    "{}: {} grains, {} directions, δ1 = {:.4}",
                    model.display(),
                    m.grains(),
                    m.dimension(),
                    m.delta1()
                );
                for k in [1, 2, 5, 10, 20, 50, 100] {
                    if k <= m.singular_values.len() {
                        println!("  ε({k:>3}) = {:.4}", m.epsilon(k));
                    }
                }
            });
        }
        PodCommand::Reconstruct {
            model,
            modes,
            out,
            format,
        } => {
            let m = file::load(&model)?;
            let triangles = m.star_triangles()?;
            create_dir(&out)?;
            write_reconstructed(&m, modes, &triangles, &out, &format)?;
            eprintln!(
                "{} grains with {modes} modes -> {}",
                m.grains(),
                out.display()
            );
        }
    }
    Ok(())
}

/// The model's training grains reconstructed with `modes` modes, meshed over `triangles` and
/// written as `out/grain_{i:05}.<ext>`, in parallel: `pod reconstruct` and the pipeline's POD
/// stage.
pub fn write_reconstructed(
    model: &grainkit::pod::PodModel,
    modes: usize,
    triangles: &[[u32; 3]],
    out: &std::path::Path,
    ext: &str,
) -> Result<(), GkError> {
    use rayon::prelude::*;
    (0..model.grains()).into_par_iter().try_for_each(|i| {
        let mesh = model.mesh(&model.reconstruct_grain(i, modes), triangles)?;
        write_mesh(
            out.join(format!("grain_{i:05}.{ext}")),
            &mesh,
            &WriteOptions::default(),
        )
    })
}
