//! The default simplification: MeshLab's quadric edge collapse ([`super::decimate`]) followed
//! by a fit of the decimated vertices to the input surface ([`super::refit`]). The greedy
//! collapse order depends on which stale costs are recomputed after each collapse, so with a
//! fit two update rules are decimated and fitted side by side (two threads) and the result
//! nearer the input in the fit's sampled symmetric Hausdorff distance is kept (the first on a
//! tie, so the answer does not depend on the thread count). `fit_iterations = 0` is
//! MeshLab's algorithm alone.

use super::decimate::{DecimateOptions, Decimation, Decimator, Pass, Update};
use super::refit::{refit, RefitOptions};
use crate::error::Result;
use crate::mesh::TriMesh;

/// Decimates `mesh` to the target of `options` (the fit included unless `fit_iterations` is 0).
pub fn decimate(mesh: &TriMesh, options: &DecimateOptions) -> Result<Decimation> {
    decimate_weighted(mesh, options, None)
}

/// [`decimate`] with a per-vertex quality for `quality_weight` (MeshLab's vertex quality:
/// higher quality → the vertex is kept longer).
pub fn decimate_weighted(
    mesh: &TriMesh,
    options: &DecimateOptions,
    vertex_quality: Option<&[f64]>,
) -> Result<Decimation> {
    let d = Decimator::new(mesh, options, vertex_quality)?;
    if options.fit_iterations == 0 {
        return Ok(d.pass(Update::StarAndLink)?.decimation);
    }
    let run = |update: Update| fitted(d.pass(update)?, mesh, options);
    let (a, b) = rayon::join(|| run(Update::StarAndLink), || run(Update::Star));
    let (a, b) = (a?, b?);
    Ok(if b.hausdorff < a.hausdorff { b } else { a })
}

/// A pass with its vertices fitted to `input` (frozen vertices stay), when it collapsed
/// anything.
fn fitted(pass: Pass, input: &TriMesh, options: &DecimateOptions) -> Result<Decimation> {
    let Pass {
        decimation: mut d,
        frozen,
    } = pass;
    if d.collapses > 0 && d.mesh.face_count() > 0 {
        let o = RefitOptions {
            iterations: options.fit_iterations,
            ..Default::default()
        };
        let fixed = options.preserve_boundary.then_some(frozen.as_slice());
        let r = refit(&d.mesh, input, fixed, &o)?;
        d.mesh = r.mesh;
        d.hausdorff_before_fit = Some(r.hausdorff_before);
        d.hausdorff = Some(r.hausdorff_after);
    }
    Ok(d)
}
