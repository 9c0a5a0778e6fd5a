//! The default simplification: MeshLab's quadric edge collapse ([`super::decimate`]) followed
//! by a fit of the decimated vertices to the input surface ([`super::refit`]). The input's
//! fitting structures (its BVH and adjacency) are built on a second thread while the greedy
//! collapses run; the fit itself is parallel over samples and gives the same bits on any
//! thread count. `fit_iterations = 0` is MeshLab's algorithm alone.

use super::decimate::{
    target_faces, CollapseOrder, DecimateOptions, Decimation, Decimator, Update,
};
use super::fast_collapse::fast_collapse;
use super::refit::{refit_to, RefitOptions, Surface};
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
    if options.order == CollapseOrder::Passes {
        return fast_path(mesh, options);
    }
    let pass = || Decimator::new(mesh, options, vertex_quality)?.into_pass(Update::StarAndLink);
    if options.fit_iterations == 0 {
        return Ok(pass()?.decimation);
    }
    let (pass, surface) = rayon::join(pass, || Surface::new(mesh));
    let pass = pass?;
    let fixed = options.preserve_boundary.then_some(pass.frozen.as_slice());
    fit(pass.decimation, &surface, fixed, options)
}

/// The decimated mesh fitted to the input `surface` (`fit_iterations` rounds), with the
/// fit's distances recorded.
fn fit(
    mut d: Decimation,
    surface: &Surface,
    fixed: Option<&[bool]>,
    options: &DecimateOptions,
) -> Result<Decimation> {
    if d.collapses > 0 && d.mesh.face_count() > 0 {
        let o = RefitOptions {
            iterations: options.fit_iterations,
            ..Default::default()
        };
        let r = refit_to(&d.mesh, surface, fixed, &o)?;
        d.mesh = r.mesh;
        d.hausdorff_before_fit = Some(r.hausdorff_before);
        d.hausdorff = Some(r.hausdorff_after);
    }
    Ok(d)
}

/// The collapses in passes, then the fit when asked for.
fn fast_path(mesh: &TriMesh, options: &DecimateOptions) -> Result<Decimation> {
    let d = fast_collapse(
        mesh,
        target_faces(mesh, options)?,
        options.optimal_placement,
    )?;
    if options.fit_iterations == 0 {
        return Ok(d);
    }
    fit(d, &Surface::new(mesh), None, options)
}
