//! `gk_delaunay` (3D Delaunay tetrahedralisations), `gk_alpha_shape`, Loop subdivision, quadric
//! decimation and Hausdorff distances across the C boundary.

use super::args::{copy_out, deref, optional_slice_mut, put, put_optional, slice};
use super::boundary::{boundary, free_handle, new_handle, store_handle};
use super::cloud::gk_cloud;
use super::mesh::{gk_mesh, out_mesh};
use super::status::{gk_status, invalid, FfiError};
use crate::error::GkError;
use crate::mesh::TriMesh;
use crate::meshing::alpha_shape::{AlphaChoice, AlphaShape};
use crate::meshing::decimate::{CollapseOrder, DecimateOptions};
use crate::meshing::delaunay::Delaunay;

/// Opaque Delaunay tetrahedralisation of a point cloud.
#[allow(non_camel_case_types)]
pub struct gk_delaunay {
    inner: Delaunay,
    /// Finite tetrahedra as input point indices, 4 per tetrahedron.
    tets: Vec<u32>,
}

/// Triangulates the cloud's points (exact predicates, symbolic perturbation for cospherical
/// and coplanar subsets; exact duplicates merged). All points coplanar or collinear, or
/// fewer than 4 distinct, is `GK_ERR_DEGENERATE`. Free with `gk_delaunay_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_delaunay_new(
    cloud: *const gk_cloud,
    out: *mut *mut gk_delaunay,
) -> gk_status {
    new_handle(out, || {
        let dt = Delaunay::new(deref(cloud, "cloud")?.inner.points())?;
        let map = dt.input_of_vertex();
        let tets = dt
            .finite_tets()
            .iter()
            .flat_map(|t| t.map(|v| map[v as usize]))
            .collect();
        Ok(gk_delaunay { inner: dt, tets })
    })
}

/// Releases a triangulation. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_delaunay_free(dt: *mut gk_delaunay) {
    free_handle(dt)
}

/// Counts: distinct vertices, finite tetrahedra, and input points merged as duplicates. Any
/// pointer may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_delaunay_counts(
    dt: *const gk_delaunay,
    vertices: *mut usize,
    tetrahedra: *mut usize,
    duplicates: *mut usize,
) -> gk_status {
    boundary(|| {
        let d = deref(dt, "dt")?;
        for (p, v, n) in [
            (vertices, d.inner.points().len(), "vertices"),
            (tetrahedra, d.tets.len() / 4, "tetrahedra"),
            (duplicates, d.inner.duplicates.len(), "duplicates"),
        ] {
            if !p.is_null() {
                put(p, v, n)?;
            }
        }
        Ok(())
    })
}

/// Two-call copy of the finite tetrahedra: 4 input point indices each (a duplicate's first
/// occurrence), positively oriented (the fourth point on the side the normal of the first
/// three, counter-clockwise, points to). `count` receives the number of indices (4 × tets).
#[no_mangle]
pub unsafe extern "C" fn gk_delaunay_get_tetrahedra(
    dt: *const gk_delaunay,
    indices: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| copy_out(&deref(dt, "dt")?.tets, indices, capacity, count))
}

/// The boundary of the regularized α-shape of the cloud (CGAL's `Alpha_shape_3` REGULARIZED
/// semantics: cells with squared circumradius ≤ α are interior, the boundary is the facets
/// between interior and other cells, oriented outward). `alpha` > 0 is the squared radius
/// to use; `alpha` = 0 asks for the optimal α for one solid component (CGAL's
/// `find_optimal_alpha(1)`; a thin shell on a surface scan); `alpha` < 0 asks for the
/// grain-aware α: enclosed voids filled, the smallest α giving one closed, manifold, genus-0
/// surface (remove outliers first). The α used goes to `alpha_used` (may be NULL). The mesh
/// holds the boundary's points only and is always closed, outward and manifold: where solid
/// parts touch only along an edge or at a vertex, that vertex gets one copy per sheet (and an
/// edge two solid parts wrap round is split at its midpoint), so for `alpha` ≥ 0 it can have
/// several components and coincident vertices.
#[no_mangle]
pub unsafe extern "C" fn gk_alpha_shape(
    cloud: *const gk_cloud,
    alpha: f64,
    out: *mut *mut gk_mesh,
    alpha_used: *mut f64,
) -> gk_status {
    alpha_mesh(cloud, alpha, out, alpha_used, |shape, choice| {
        let (a, b) = shape.boundary_for(choice)?;
        Ok((a, b.mesh))
    })
}

/// Triangulates the cloud, lets `make` build the mesh for the signed `alpha`'s choice (the
/// library's [`AlphaChoice::from_signed`]), reports the α used.
unsafe fn alpha_mesh(
    cloud: *const gk_cloud,
    alpha: f64,
    out: *mut *mut gk_mesh,
    alpha_used: *mut f64,
    make: impl FnOnce(&AlphaShape, AlphaChoice) -> crate::error::Result<(f64, TriMesh)>,
) -> gk_status {
    out_mesh(out, || {
        let choice = AlphaChoice::from_signed(alpha)?;
        let dt = Delaunay::new(deref(cloud, "cloud")?.inner.points())?;
        let (a, mesh) = make(&AlphaShape::new(&dt), choice)?;
        if !alpha_used.is_null() {
            put(alpha_used, a, "alpha_used")?;
        }
        Ok(mesh)
    })
}

/// The raw boundary facets of the regularized α-shape, exactly CGAL's
/// `get_alpha_shape_facets(REGULAR)`: `alpha` > 0 is the squared radius, `alpha` = 0 the
/// optimal α for one component (goes to `alpha_used`, may be NULL). Unlike `gk_alpha_shape`
/// the mesh is not resolved: it is non-manifold wherever solid parts touch along an edge or
/// at a vertex. For comparison with CGAL and for users who resolve it themselves.
#[no_mangle]
pub unsafe extern "C" fn gk_alpha_shape_regular_facets(
    cloud: *const gk_cloud,
    alpha: f64,
    out: *mut *mut gk_mesh,
    alpha_used: *mut f64,
) -> gk_status {
    alpha_mesh(cloud, alpha, out, alpha_used, |shape, choice| {
        let a = match choice {
            AlphaChoice::Fixed(a) => a,
            AlphaChoice::Optimal => shape.optimal_alpha(1)?,
            AlphaChoice::Grain => {
                return Err(GkError::InvalidArgument(
                    "alpha must be ≥ 0 (0: optimal)".into(),
                ))
            }
        };
        let f = shape.boundary_facets(a);
        if f.is_empty() {
            return Err(GkError::Degenerate(format!(
                "the α-shape at α = {a} has no interior cell"
            )));
        }
        Ok((a, TriMesh::new(shape.points().to_vec(), f)?))
    })
}

/// Loop subdivision of a mesh, `iterations` rounds (MeshLab's masks: its
/// `meshing_surface_subdivision_loop` with threshold 0 gives the same positions), as a new
/// mesh in `*out` (free with `gk_mesh_free`): 4^iterations times the faces, the old vertices
/// first with their indices, then one per edge. An edge on more than two faces, a face that
/// repeats a vertex, or more than 200,000,000 resulting faces is an error.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_subdivide_loop(
    mesh: *const gk_mesh,
    iterations: usize,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        Ok(crate::meshing::subdivide::loop_subdivide(
            &deref(mesh, "mesh")?.inner,
            iterations,
        )?)
    })
}

/// Loop subdivision that splits only edges longer than `threshold` (an absolute length, as
/// MeshLab's edge threshold; 0 splits every edge, as `gk_mesh_subdivide_loop`). Every old
/// vertex still moves by the even mask. Same output rules and errors as
/// `gk_mesh_subdivide_loop`; a negative or non-finite threshold is an error.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_subdivide_loop_threshold(
    mesh: *const gk_mesh,
    iterations: usize,
    threshold: f64,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        Ok(crate::meshing::subdivide::loop_subdivide_threshold(
            &deref(mesh, "mesh")?.inner,
            iterations,
            threshold,
        )?)
    })
}

/// Distances from one mesh's samples to the other's surface (see `gk_hausdorff`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_hausdorff_side {
    pub samples: usize,
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    pub rms: f64,
}

/// What `gk_hausdorff` measures.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_hausdorff_result {
    pub a_to_b: gk_hausdorff_side,
    pub b_to_a: gk_hausdorff_side,
    /// The symmetric Hausdorff distance, max(a_to_b.max, b_to_a.max).
    pub symmetric: f64,
    /// Bounding-box diagonal of `b`.
    pub diagonal: f64,
}

impl From<crate::meshing::hausdorff::OneSided> for gk_hausdorff_side {
    fn from(o: crate::meshing::hausdorff::OneSided) -> Self {
        gk_hausdorff_side {
            samples: o.samples,
            min: o.min,
            max: o.max,
            mean: o.mean,
            rms: o.rms,
        }
    }
}

/// Hausdorff distance between two meshes by sampling, as MeshLab's
/// `get_hausdorff_distance`: every vertex, plus `face_samples` area-uniform random points
/// (from `seed`) on the faces, of each mesh measured to the other's surface. With
/// `face_samples` = 0 the distances are exact and equal MeshLab's vertex sampling.
#[no_mangle]
pub unsafe extern "C" fn gk_hausdorff(
    a: *const gk_mesh,
    b: *const gk_mesh,
    face_samples: usize,
    seed: u64,
    out: *mut gk_hausdorff_result,
) -> gk_status {
    boundary(|| {
        use crate::meshing::hausdorff::{hausdorff, Sampling};
        let s = Sampling {
            vertices: true,
            face_samples,
            seed,
        };
        let h = hausdorff(&deref(a, "a")?.inner, &deref(b, "b")?.inner, &s)?;
        put(
            out,
            gk_hausdorff_result {
                a_to_b: h.a_to_b.into(),
                b_to_a: h.b_to_a.into(),
                symmetric: h.symmetric,
                diagonal: h.diagonal,
            },
            "out",
        )
    })
}

/// Options of `gk_mesh_decimate`: MeshLab's `meshing_decimation_quadric_edge_collapse`
/// parameters plus grainkit's fit. Fill with `gk_decimate_options_default` (MeshLab's
/// defaults, no target) and set `target_faces` or `target_fraction`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_decimate_options {
    /// Faces to reach (`targetfacenum`; a closed mesh reaches an even target exactly).
    pub target_faces: usize,
    /// Fraction of the faces to keep, in (0, 1] (`targetperc`); overrides `target_faces`
    /// when positive.
    pub target_fraction: f64,
    /// `qualitythr` (0.3): collapses whose worst triangle quality is below it are
    /// penalised; 0 turns the penalty off.
    pub quality_threshold: f64,
    /// `preserveboundary` (false): boundary vertices never move.
    pub preserve_boundary: bool,
    /// `boundaryweight` (1).
    pub boundary_weight: f64,
    /// `preservenormal` (false): penalise normal turns beyond 45°.
    pub preserve_normal: bool,
    /// `preservetopology` (false): the link condition on every input (always enforced on
    /// closed 2-manifolds).
    pub preserve_topology: bool,
    /// `optimalplacement` (true).
    pub optimal_placement: bool,
    /// `planarquadric` (false).
    pub planar_quadric: bool,
    /// `planarweight` (0.001).
    pub planar_weight: f64,
    /// `qualityweight` (false): needs `vertex_quality` in `gk_mesh_decimate`.
    pub quality_weight: bool,
    /// Rounds fitting the result to the input surface (8; 0 with `GK_COLLAPSE_GREEDY`:
    /// MeshLab's algorithm alone).
    pub fit_iterations: usize,
    /// `GK_COLLAPSE_AUTO` (the default: passes on closed 2-manifolds unless an option only
    /// the greedy order honours is set), `GK_COLLAPSE_GREEDY` (MeshLab's order, with the
    /// options above; the quality preset) or `GK_COLLAPSE_PASSES` (closed 2-manifolds, only
    /// the target, `optimal_placement` and the fit are used; the fast preset).
    pub order: u32,
}

/// `gk_decimate_options.order`: one collapse at a time, cheapest first (MeshLab's).
pub const GK_COLLAPSE_GREEDY: u32 = 0;
/// `gk_decimate_options.order`: collapses in passes, each vertex at most once a pass
/// (meshoptimizer's approach; `gk_decimate_options_fast` fills the preset).
pub const GK_COLLAPSE_PASSES: u32 = 1;
/// `gk_decimate_options.order`: passes on a closed 2-manifold when no option only the
/// greedy order honours is set (`preserve_normal`, `planar_quadric`, `quality_weight`, a
/// `quality_threshold` other than 0.3), else greedy (the default).
pub const GK_COLLAPSE_AUTO: u32 = 2;

/// What `gk_mesh_decimate` did.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_decimate_result {
    pub target_faces: usize,
    pub faces: usize,
    /// `faces == target_faces`. A closed mesh loses faces in pairs, so an odd target ends one
    /// below; a target below what the topology and the no-flip rule allow ends above.
    pub reached: bool,
    pub collapses: usize,
    /// Whether the link condition was enforced.
    pub topology_checked: bool,
    /// The fit's sampled symmetric Hausdorff distance to the input before the fit, and after
    /// it as an upper bound (its walks' distances; never above the first). NaN without a fit.
    pub hausdorff_before_fit: f64,
    pub hausdorff: f64,
}

/// `$to { … }` with every field but `order` copied from `$o`, and `order` given.
macro_rules! decimate_fields {
    ($to:ident, $o:expr, $order:expr) => {
        $to {
            target_faces: $o.target_faces,
            target_fraction: $o.target_fraction,
            quality_threshold: $o.quality_threshold,
            preserve_boundary: $o.preserve_boundary,
            boundary_weight: $o.boundary_weight,
            preserve_normal: $o.preserve_normal,
            preserve_topology: $o.preserve_topology,
            optimal_placement: $o.optimal_placement,
            planar_quadric: $o.planar_quadric,
            planar_weight: $o.planar_weight,
            quality_weight: $o.quality_weight,
            fit_iterations: $o.fit_iterations,
            order: $order,
        }
    };
}

impl From<DecimateOptions> for gk_decimate_options {
    fn from(o: DecimateOptions) -> Self {
        let order = match o.order {
            CollapseOrder::Greedy => GK_COLLAPSE_GREEDY,
            CollapseOrder::Passes => GK_COLLAPSE_PASSES,
            CollapseOrder::Auto => GK_COLLAPSE_AUTO,
        };
        decimate_fields!(gk_decimate_options, o, order)
    }
}

impl TryFrom<gk_decimate_options> for DecimateOptions {
    type Error = FfiError;
    fn try_from(o: gk_decimate_options) -> Result<Self, FfiError> {
        let order = match o.order {
            GK_COLLAPSE_GREEDY => CollapseOrder::Greedy,
            GK_COLLAPSE_PASSES => CollapseOrder::Passes,
            GK_COLLAPSE_AUTO => CollapseOrder::Auto,
            k => return Err(invalid(format!("order {k} is not a GK_COLLAPSE_ value"))),
        };
        Ok(decimate_fields!(DecimateOptions, o, order))
    }
}

/// Fills `*out` with the default (no target yet): MeshLab's option defaults, the collapses
/// in passes on closed 2-manifolds (MeshLab's greedy order otherwise), and grainkit's fit.
#[no_mangle]
pub unsafe extern "C" fn gk_decimate_options_default(out: *mut gk_decimate_options) -> gk_status {
    boundary(|| {
        put(
            out,
            gk_decimate_options::from(DecimateOptions::default()),
            "out",
        )
    })
}

/// Fills `*out` with the quality preset (no target yet): MeshLab's defaults and greedy
/// order on any input, then the fit on every input vertex (the lowest error, at about
/// MeshLab's time).
#[no_mangle]
pub unsafe extern "C" fn gk_decimate_options_quality(out: *mut gk_decimate_options) -> gk_status {
    boundary(|| {
        put(
            out,
            gk_decimate_options::from(DecimateOptions::quality(0)),
            "out",
        )
    })
}

/// Fills `*out` with the fast preset (no target yet): collapses in passes, no fit; for
/// closed 2-manifolds, at about twice meshoptimizer's time with a lower mean error on
/// most inputs.
#[no_mangle]
pub unsafe extern "C" fn gk_decimate_options_fast(out: *mut gk_decimate_options) -> gk_status {
    boundary(|| {
        put(
            out,
            gk_decimate_options::from(DecimateOptions::fast(0)),
            "out",
        )
    })
}

/// Quadric edge-collapse decimation (Garland–Heckbert with MeshLab's options) into a new
/// mesh in `*out` (free with `gk_mesh_free`). A closed 2-manifold stays a closed 2-manifold
/// of the same genus; no collapse flips or degenerates a face. `vertex_quality` (NULL unless
/// `quality_weight`) holds `quality_len` = vertex-count values. `result` may be NULL.
/// Errors: no target, a target fraction outside (0, 1], negative or non-finite weights, a
/// face repeating a vertex.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_decimate(
    mesh: *const gk_mesh,
    options: *const gk_decimate_options,
    vertex_quality: *const f64,
    quality_len: usize,
    out: *mut *mut gk_mesh,
    result: *mut gk_decimate_result,
) -> gk_status {
    out_mesh(out, || {
        let m = &deref(mesh, "mesh")?.inner;
        let o = DecimateOptions::try_from(*deref(options, "options")?)?;
        let q = if vertex_quality.is_null() {
            if quality_len != 0 {
                return Err(invalid("vertex_quality is NULL but quality_len is not 0"));
            }
            None
        } else {
            Some(super::args::slice(
                vertex_quality,
                quality_len,
                "vertex_quality",
            )?)
        };
        let d = crate::meshing::decimate::decimate_weighted(m, &o, q)?;
        if !result.is_null() {
            put(
                result,
                gk_decimate_result {
                    target_faces: d.target_faces,
                    faces: d.mesh.face_count(),
                    reached: d.reached,
                    collapses: d.collapses,
                    topology_checked: d.topology_checked,
                    hausdorff_before_fit: d.hausdorff_before_fit.unwrap_or(f64::NAN),
                    hausdorff: d.hausdorff.unwrap_or(f64::NAN),
                },
                "result",
            )?;
        }
        Ok(d.mesh)
    })
}

/// What `gk_meshing_chain` reports besides its meshes.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_meshing_chain_result {
    /// The α of the grain boundary (the smallest giving one closed genus-0 surface).
    pub alpha: f64,
    /// Symmetric Hausdorff distance of the last decimated mesh to the subdivided one,
    /// relative to the bounding-box diagonal.
    pub hausdorff: f64,
    /// Targets reached exactly (of `n_targets`).
    pub reached: usize,
}

/// The meshing chain of Ouhbi et al. (2017, §3) on the cloud's points (a scan, or a generated grain's
/// vertices): Delaunay → the α-shape's closed grain boundary → one Loop subdivision →
/// quadric decimation (topology preserved) to each of the `n_targets` face counts in
/// `targets` (each ≥ 4) → the convex hull of the last, the DEM polyhedron. Each mesh output
/// may be NULL (not wanted) and otherwise receives a new `gk_mesh` (free with
/// `gk_mesh_free`): `alpha`, `subdivided`, `decimated` (an array of `n_targets` slots, in
/// the order of `targets`) and `hull`; `*report` (may be NULL) the α, the Hausdorff error
/// and the targets reached. On failure every output is NULL.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // one call for the whole chain, every output optional
pub unsafe extern "C" fn gk_meshing_chain(
    cloud: *const gk_cloud,
    targets: *const usize,
    n_targets: usize,
    alpha: *mut *mut gk_mesh,
    subdivided: *mut *mut gk_mesh,
    decimated: *mut *mut gk_mesh,
    hull: *mut *mut gk_mesh,
    report: *mut gk_meshing_chain_result,
) -> gk_status {
    for out in [alpha, subdivided, hull] {
        put_optional(out, std::ptr::null_mut());
    }
    let slots = optional_slice_mut(decimated, n_targets, "decimated")
        .ok()
        .flatten();
    if let Some(s) = slots {
        s.fill(std::ptr::null_mut());
    }
    boundary(|| {
        let t = slice(targets, n_targets, "targets")?;
        let c = crate::protocols::meshing_chain(deref(cloud, "cloud")?.inner.points(), t)?;
        if !report.is_null() {
            let r = gk_meshing_chain_result {
                alpha: c.alpha_value,
                hausdorff: c.hausdorff_last,
                reached: n_targets - c.missed.len(),
            };
            put(report, r, "report")?;
        }
        for (out, m) in [(alpha, c.alpha), (subdivided, c.subdivided), (hull, c.hull)] {
            if !out.is_null() {
                store_handle(out, gk_mesh { inner: m })?;
            }
        }
        if let Some(s) = optional_slice_mut(decimated, n_targets, "decimated")? {
            for (slot, (_, m)) in s.iter_mut().zip(c.decimated) {
                store_handle(slot, gk_mesh { inner: m })?;
            }
        }
        Ok(())
    })
}
