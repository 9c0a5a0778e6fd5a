//! `generate`: new grains from a POD model.

use crate::cli::*;
use crate::common::*;
use grainkit::mesh::io::{write_mesh, Format, WriteOptions};
use grainkit::GkError;
use serde_json::json;
use std::path::Path;

/// `grainkit generate`.
pub fn generate_command(a: GenerateArgs) -> Result<(), GkError> {
    let GenerateArgs {
        model,
        count,
        modes,
        seed,
        out,
        format,
        method,
        bandwidth,
        min_radius_fraction,
        plom_basis,
        radii,
        json,
    } = a;
    write_generated(
        &model,
        count,
        seed,
        &out,
        &format,
        radii,
        json,
        &grainkit::generate::GenerateOptions {
            modes,
            kernel: match method {
                KernelArg::Soize => grainkit::generate::kde::Kernel::Soize,
                KernelArg::Gaussian => grainkit::generate::kde::Kernel::Gaussian,
                KernelArg::Plom => grainkit::generate::kde::Kernel::Plom,
                KernelArg::KdeFaces => grainkit::generate::kde::Kernel::SoizeFaces,
            },
            bandwidth: match bandwidth.as_str() {
                "auto" => grainkit::generate::Bandwidth::KernelDefault,
                "loo" => grainkit::generate::Bandwidth::LeaveOneOut,
                b => grainkit::generate::Bandwidth::Fixed(b.parse().map_err(|_| {
                    GkError::InvalidArgument(format!(
                        "--bandwidth must be a number or `loo` (got {b})"
                    ))
                })?),
            },
            min_radius_fraction,
            plom: grainkit::generate::plom::PlomOptions {
                basis: plom_basis,
                ..Default::default()
            },
            ..Default::default()
        },
    )?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
pub fn write_generated(
    model: &Path,
    count: usize,
    seed: u64,
    out: &Path,
    format: &str,
    write_radii: bool,
    as_json: bool,
    o: &grainkit::generate::GenerateOptions,
) -> Result<(), GkError> {
    use grainkit::generate::{rejection_rate, Generator};
    // The format checked before any work.
    Format::from_path(Path::new(&format!("x.{format}")))?;
    if count > 10_000_000 {
        return Err(GkError::InvalidArgument(
            "--count is at most 10,000,000".into(),
        ));
    }
    let t = std::time::Instant::now();
    let m = grainkit::pod::file::load(model)?;
    let g = Generator::new(&m, o)?;
    let tri = m.star_triangles()?;
    create_dir(out)?;
    let grains = write_drawn(&g, &m, &tri, seed, count, out, format, |gr, _| gr)?;
    if write_radii {
        grainkit::mesh::io::write_atomic(&out.join("radii.csv"), |w| {
            for gr in &grains {
                let row: Vec<String> = gr.radii.iter().map(|r| format!("{r}")).collect();
                writeln!(w, "{}", row.join(","))?;
            }
            Ok(())
        })?;
    }
    let w = g.widths();
    let v = json!({"grains": count, "modes": g.modes(), "seed": seed, "multiplier": g.multiplier(),
                    "s": w.s, "s_hat": w.s_hat, "face_keep": g.face_keep(),
                    "rejection_rate": rejection_rate(&grains),
                    "out": out.display().to_string(), "seconds": t.elapsed().as_secs_f64()});
    emit(as_json, &v, || print_text(out, &v));
    Ok(())
}

/// Grains 0..`count` of `g` (random stream `seed`) meshed over the model's `triangles` and
/// written as `out/grain_{i:05}.<fmt>` (the vertices alone for `.xyz`), in parallel with a
/// progress bar; `keep` chooses what each grain gives back, in order. `generate` and the
/// pipeline's generation stage.
#[allow(clippy::too_many_arguments)]
pub fn write_drawn<T: Send>(
    g: &grainkit::generate::Generator,
    model: &grainkit::pod::PodModel,
    triangles: &[[u32; 3]],
    seed: u64,
    count: usize,
    out: &Path,
    ext: &str,
    keep: impl Fn(grainkit::generate::GeneratedGrain, grainkit::TriMesh) -> T + Sync,
) -> Result<Vec<T>, GkError> {
    use rayon::prelude::*;
    let fmt = Format::from_path(Path::new(&format!("x.{ext}")))?;
    let bar = progress(count, "generated grains");
    let kept = (0..count as u64)
        .into_par_iter()
        .map(|i| {
            let gr = g.draw(seed, i)?;
            let mesh = model.mesh(&gr.radii, triangles)?;
            let path = out.join(format!("grain_{i:05}.{ext}"));
            if fmt == Format::Xyz {
                grainkit::mesh::io::write_cloud(
                    &path,
                    &grainkit::PointCloud::new(mesh.vertices().to_vec())?,
                    &WriteOptions::default(),
                )?;
            } else {
                write_mesh(&path, &mesh, &WriteOptions::default())?;
            }
            bar.inc(1);
            Ok(keep(gr, mesh))
        })
        .collect::<Result<_, GkError>>()?;
    bar.finish_and_clear();
    Ok(kept)
}
