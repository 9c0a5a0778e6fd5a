//! The default simplification: quadric edge collapse, in passes on closed 2-manifolds
//! ([`super::fast_collapse`]) and in MeshLab's greedy order otherwise ([`super::decimate`]),
//! followed by a fit of the decimated vertices to the input surface ([`super::refit`]; after
//! the passes on a fixed pseudo-random subset of the input's vertices, 40 per output vertex
//! within 4,000–20,000). The input's fitting structures (its BVH and adjacency) are built on
//! a second thread while the collapses run; the fit itself is parallel over samples and gives
//! the same bits on any thread count. `fit_iterations = 0` with the greedy order is MeshLab's
//! algorithm alone.

use super::decimate::{
    target_faces, CollapseOrder, DecimateOptions, Decimation, Decimator, Update,
};
use super::fast_collapse::{collapse_closed, fast_collapse, is_closed_manifold};
use super::refit::{refit_to, RefitOptions, Surface};
use crate::error::Result;
use crate::mesh::TriMesh;

/// After the passes, the fit samples this many input vertices per output vertex, within
/// `FIT_SAMPLES` (on the NIST gravel meshes fewer raised the worst grain's error at 1000
/// faces; more cost time for no lower error).
const SAMPLES_PER_VERTEX: usize = 40;
const FIT_SAMPLES: (usize, usize) = (4_000, 20_000);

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
    let passes = match options.order {
        CollapseOrder::Passes => true,
        CollapseOrder::Greedy => false,
        CollapseOrder::Auto => passes_apply(mesh, options, vertex_quality),
    };
    if passes {
        // Auto checked closedness already; the passes order checks it here.
        let checked = options.order == CollapseOrder::Auto;
        return fast_path(mesh, options, checked);
    }
    let pass = || Decimator::new(mesh, options, vertex_quality)?.into_pass(Update::StarAndLink);
    if options.fit_iterations == 0 {
        return Ok(pass()?.decimation);
    }
    let (pass, surface) = rayon::join(pass, || Surface::new(mesh));
    let pass = pass?;
    let fixed = options.preserve_boundary.then_some(pass.frozen.as_slice());
    fit(pass.decimation, &surface, fixed, options, None)
}

/// Whether the default order takes the passes: a closed 2-manifold, and no option set that
/// only the greedy order honours.
fn passes_apply(mesh: &TriMesh, o: &DecimateOptions, vertex_quality: Option<&[f64]>) -> bool {
    vertex_quality.is_none()
        && !o.preserve_normal
        && !o.planar_quadric
        && !o.quality_weight
        && o.quality_threshold == DecimateOptions::default().quality_threshold
        && is_closed_manifold(mesh)
}

/// The decimated mesh fitted to the input `surface` (`fit_iterations` rounds), with the
/// fit's distances recorded.
fn fit(
    mut d: Decimation,
    surface: &Surface,
    fixed: Option<&[bool]>,
    options: &DecimateOptions,
    forward_budget: Option<usize>,
) -> Result<Decimation> {
    if d.collapses > 0 && d.mesh.face_count() > 0 {
        let o = RefitOptions {
            iterations: options.fit_iterations,
            forward_budget,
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
fn fast_path(mesh: &TriMesh, options: &DecimateOptions, checked: bool) -> Result<Decimation> {
    let target = target_faces(mesh, options)?;
    let collapse = || match checked {
        true => collapse_closed(mesh, target, options.optimal_placement),
        false => fast_collapse(mesh, target, options.optimal_placement),
    };
    if options.fit_iterations == 0 {
        return collapse();
    }
    let (d, surface) = rayon::join(collapse, || Surface::new(mesh));
    let d = d?;
    let budget = (SAMPLES_PER_VERTEX * d.mesh.vertex_count()).clamp(FIT_SAMPLES.0, FIT_SAMPLES.1);
    fit(d, &surface, None, options, Some(budget))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::icosphere;

    #[test]
    fn the_default_takes_the_passes_on_closed_meshes_and_the_greedy_order_elsewhere() {
        let s = icosphere(4, 1.0);
        let with = |order| {
            let o = DecimateOptions {
                order,
                ..DecimateOptions::to_faces(200)
            };
            decimate(&s, &o).unwrap().mesh
        };
        let auto = with(CollapseOrder::Auto);
        assert_eq!(auto.vertices(), with(CollapseOrder::Passes).vertices());
        assert_ne!(auto.vertices(), with(CollapseOrder::Greedy).vertices());
        // An option only the greedy order honours, or an open mesh: the greedy order.
        let o = DecimateOptions {
            preserve_normal: true,
            ..DecimateOptions::to_faces(200)
        };
        let greedy = DecimateOptions {
            order: CollapseOrder::Greedy,
            ..o
        };
        assert_eq!(
            decimate(&s, &o).unwrap().mesh.vertices(),
            decimate(&s, &greedy).unwrap().mesh.vertices()
        );
        let (v, mut f) = s.into_parts();
        f.pop();
        let open = TriMesh::new(v, f).unwrap();
        let o = DecimateOptions::to_faces(200);
        let greedy = DecimateOptions::quality(200);
        assert_eq!(
            decimate(&open, &o).unwrap().mesh.vertices(),
            decimate(&open, &greedy).unwrap().mesh.vertices()
        );
    }
}
