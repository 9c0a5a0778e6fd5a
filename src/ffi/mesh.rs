//! `gk_mesh`: triangle meshes across the C boundary (files, flat arrays, validation report,
//! repair, mass properties, convex hull).

use super::args::{copy_out, deref, deref_mut, optional, path, put, slice};
use super::boundary::{boundary, free_handle, new_handle};
use super::status::{gk_status, invalid, FfiError};
use crate::geometry::hull::convex_hull;
use crate::geometry::mass::mass_properties;
use crate::mesh::io::{read_mesh, write_mesh, WriteOptions};
use crate::mesh::repair::{repair, RepairOptions};
use crate::mesh::validate::report;
use crate::mesh::TriMesh;
use std::ffi::c_char;

/// Opaque triangle mesh: f64 vertices, uint32 counter-clockwise (outward) triangles.
#[allow(non_camel_case_types)]
pub struct gk_mesh {
    pub(crate) inner: TriMesh,
}

/// `gk_mesh_write` flag: write PLY and STL as ASCII instead of binary.
pub const GK_WRITE_ASCII: u32 = 1;

/// What `gk_mesh_check` finds (see the Rust `MeshCheck` for definitions).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_mesh_check_result {
    pub vertices: usize,
    pub faces: usize,
    pub edges: usize,
    pub unreferenced_vertices: usize,
    pub duplicate_vertices: usize,
    pub repeated_index_faces: usize,
    pub zero_area_faces: usize,
    pub duplicate_faces: usize,
    pub boundary_edges: usize,
    pub non_manifold_edges: usize,
    pub non_manifold_vertices: usize,
    pub inconsistent_edges: usize,
    pub components: usize,
    pub euler_characteristic: i64,
    /// Total genus, or -1 when the mesh is not a closed orientable manifold.
    pub genus: i64,
    pub closed: bool,
    pub manifold: bool,
    pub oriented: bool,
    pub orientable: bool,
    pub signed_volume: f64,
    pub inverted_components: usize,
}

/// Options of `gk_mesh_repair`; fill with `gk_repair_options_default` first.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_repair_options {
    /// Weld tolerance relative to the bounding-box diagonal (0: exact duplicates; < 0: off).
    pub weld_tolerance: f64,
    pub drop_degenerate: bool,
    pub drop_duplicate_faces: bool,
    pub remove_unreferenced: bool,
    pub orient: bool,
}

/// What `gk_mesh_repair` changed.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_repair_result {
    pub welded_vertices: usize,
    pub dropped_repeated_index_faces: usize,
    pub dropped_zero_area_faces: usize,
    pub dropped_duplicate_faces: usize,
    pub removed_unreferenced_vertices: usize,
    pub reoriented_faces: usize,
    pub flipped_components: usize,
    pub non_orientable: bool,
}

/// Mass properties at unit density (multiply volume-based quantities by your density).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_mass_properties {
    pub volume: f64,
    pub area: f64,
    pub centroid: [f64; 3],
    /// Inertia tensor about the centroid, row-major 3×3.
    pub inertia: [f64; 9],
    /// Principal moments, ascending.
    pub principal_moments: [f64; 3],
    /// Row i is the unit axis of `principal_moments[i]`; the rows form a rotation matrix.
    pub principal_axes: [f64; 9],
}

impl From<&RepairOptions> for gk_repair_options {
    fn from(o: &RepairOptions) -> Self {
        gk_repair_options {
            weld_tolerance: o.weld_tolerance,
            drop_degenerate: o.drop_degenerate,
            drop_duplicate_faces: o.drop_duplicate_faces,
            remove_unreferenced: o.remove_unreferenced,
            orient: o.orient,
        }
    }
}

/// Stores a new mesh handle in `*out` (NULL on failure).
pub(crate) unsafe fn out_mesh(
    out: *mut *mut gk_mesh,
    f: impl FnOnce() -> Result<TriMesh, FfiError>,
) -> gk_status {
    new_handle(out, || Ok(gk_mesh { inner: f()? }))
}

/// Reads a mesh file (format from the extension: .obj .ply .off .stl). On success `*out`
/// holds a new handle to free with `gk_mesh_free`; on failure it is set to NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_read(file: *const c_char, out: *mut *mut gk_mesh) -> gk_status {
    out_mesh(out, || Ok(read_mesh(path(file, "path")?)?))
}

/// Writes a mesh (format from the extension: .obj .ply .off .stl .xyz) through a temporary
/// file renamed into place. `flags`: 0 or `GK_WRITE_ASCII`.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_write(
    mesh: *const gk_mesh,
    file: *const c_char,
    flags: u32,
) -> gk_status {
    boundary(|| {
        let m = deref(mesh, "mesh")?;
        if flags & !GK_WRITE_ASCII != 0 {
            return Err(invalid(format!("unknown write flags {flags:#x}")));
        }
        let opts = WriteOptions {
            ascii: flags & GK_WRITE_ASCII != 0,
        };
        Ok(write_mesh(path(file, "path")?, &m.inner, &opts)?)
    })
}

/// Creates a mesh by copying `n_vertices` xyz triples from `xyz` and `n_faces` index triples
/// from `triangles` (both may be NULL when their count is 0). Rejects non-finite coordinates
/// and out-of-range indices. The caller keeps ownership of both arrays.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_from_arrays(
    xyz: *const f64,
    n_vertices: usize,
    triangles: *const u32,
    n_faces: usize,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        let v = slice(
            xyz,
            n_vertices
                .checked_mul(3)
                .ok_or_else(|| invalid("n_vertices overflows"))?,
            "xyz",
        )?;
        let f = slice(
            triangles,
            n_faces
                .checked_mul(3)
                .ok_or_else(|| invalid("n_faces overflows"))?,
            "triangles",
        )?;
        Ok(TriMesh::from_flat(v, f)?)
    })
}

/// Releases a mesh. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_free(mesh: *mut gk_mesh) {
    free_handle(mesh)
}

/// Stores the vertex count in `*count`.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_vertex_count(
    mesh: *const gk_mesh,
    count: *mut usize,
) -> gk_status {
    boundary(|| put(count, deref(mesh, "mesh")?.inner.vertex_count(), "count"))
}

/// Stores the face count in `*count`.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_face_count(mesh: *const gk_mesh, count: *mut usize) -> gk_status {
    boundary(|| put(count, deref(mesh, "mesh")?.inner.face_count(), "count"))
}

/// Two-call copy of the vertex coordinates (x0 y0 z0 x1 …): `*count` receives 3 × vertices;
/// pass `xyz` = NULL to learn it, then a buffer of `capacity` ≥ `*count` doubles. A smaller
/// capacity returns `GK_ERR_BUFFER_TOO_SMALL` and copies nothing.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_get_vertices(
    mesh: *const gk_mesh,
    xyz: *mut f64,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let m = deref(mesh, "mesh")?;
        copy_out(m.inner.vertices().as_flattened(), xyz, capacity, count)
    })
}

/// Two-call copy of the triangle indices (3 per face, 0-based): as `gk_mesh_get_vertices`.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_get_faces(
    mesh: *const gk_mesh,
    triangles: *mut u32,
    capacity: usize,
    count: *mut usize,
) -> gk_status {
    boundary(|| {
        let m = deref(mesh, "mesh")?;
        copy_out(m.inner.faces().as_flattened(), triangles, capacity, count)
    })
}

/// Validates the mesh (default weld tolerance 1e-9 of the bounding-box diagonal) and fills
/// `*out`. Never modifies the mesh.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_check(
    mesh: *const gk_mesh,
    out: *mut gk_mesh_check_result,
) -> gk_status {
    boundary(|| {
        let r = report(&deref(mesh, "mesh")?.inner);
        put(
            out,
            gk_mesh_check_result {
                vertices: r.vertices,
                faces: r.faces,
                edges: r.edges,
                unreferenced_vertices: r.unreferenced_vertices,
                duplicate_vertices: r.duplicate_vertices,
                repeated_index_faces: r.repeated_index_faces,
                zero_area_faces: r.zero_area_faces,
                duplicate_faces: r.duplicate_faces,
                boundary_edges: r.boundary_edges,
                non_manifold_edges: r.non_manifold_edges,
                non_manifold_vertices: r.non_manifold_vertices,
                inconsistent_edges: r.inconsistent_edges,
                components: r.components,
                euler_characteristic: r.euler_characteristic,
                genus: r.genus.map_or(-1, |g| g as i64),
                closed: r.closed,
                manifold: r.manifold,
                oriented: r.oriented,
                orientable: r.orientable,
                signed_volume: r.signed_volume,
                inverted_components: r.inverted_components,
            },
            "out",
        )
    })
}

/// Fills `*out` with the default repair options (weld 1e-9, drop degenerate and duplicate
/// faces, remove unreferenced vertices, orient).
#[no_mangle]
pub unsafe extern "C" fn gk_repair_options_default(out: *mut gk_repair_options) -> gk_status {
    boundary(|| put(out, (&RepairOptions::default()).into(), "out"))
}

/// Repairs the mesh in place. `options` may be NULL (defaults); `summary` may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_repair(
    mesh: *mut gk_mesh,
    options: *const gk_repair_options,
    summary: *mut gk_repair_result,
) -> gk_status {
    boundary(|| {
        let m = deref_mut(mesh, "mesh")?;
        let opts = match optional(options) {
            None => RepairOptions::default(),
            Some(o) => RepairOptions {
                weld_tolerance: o.weld_tolerance,
                drop_degenerate: o.drop_degenerate,
                drop_duplicate_faces: o.drop_duplicate_faces,
                remove_unreferenced: o.remove_unreferenced,
                orient: o.orient,
            },
        };
        opts.check()?;
        let (fixed, s) = repair(&m.inner, &opts);
        m.inner = fixed;
        if !summary.is_null() {
            put(
                summary,
                gk_repair_result {
                    welded_vertices: s.welded_vertices,
                    dropped_repeated_index_faces: s.dropped_repeated_index_faces,
                    dropped_zero_area_faces: s.dropped_zero_area_faces,
                    dropped_duplicate_faces: s.dropped_duplicate_faces,
                    removed_unreferenced_vertices: s.removed_unreferenced_vertices,
                    reoriented_faces: s.reoriented_faces,
                    flipped_components: s.flipped_components,
                    non_orientable: s.non_orientable,
                },
                "summary",
            )?;
        }
        Ok(())
    })
}

/// Volume, area, centroid, inertia and principal frame of a closed, outward-oriented
/// 2-manifold; `GK_ERR_INVALID_MESH` (with the reason) otherwise.
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_mass_properties(
    mesh: *const gk_mesh,
    out: *mut gk_mass_properties,
) -> gk_status {
    boundary(|| {
        let mp = mass_properties(&deref(mesh, "mesh")?.inner)?;
        put(
            out,
            gk_mass_properties {
                volume: mp.volume,
                area: mp.area,
                centroid: mp.centroid,
                inertia: *mp.inertia.as_flattened().first_chunk().expect("9"),
                principal_moments: mp.principal_moments,
                principal_axes: *mp.principal_axes.as_flattened().first_chunk().expect("9"),
            },
            "out",
        )
    })
}

/// Convex hull of the mesh's vertices as a new mesh in `*out` (free with `gk_mesh_free`).
#[no_mangle]
pub unsafe extern "C" fn gk_mesh_convex_hull(
    mesh: *const gk_mesh,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        Ok(convex_hull(deref(mesh, "mesh")?.inner.vertices())?.mesh)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn handles_are_send_and_sync() {
        assert_send_sync::<super::super::sh::gk_sh>();
        assert_send_sync::<super::super::pod::gk_pod_model>();
        assert_send_sync::<super::super::study::gk_generation_study>();
        assert_send_sync::<gk_mesh>();
        assert_send_sync::<super::super::cloud::gk_cloud>();
    }
}
