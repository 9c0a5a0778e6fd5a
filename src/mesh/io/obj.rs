//! Wavefront OBJ: read with `tobj` (faces fan-triangulated, points and lines ignored), written
//! as `v`/`f` records with round-trip precision. tobj re-indexes each object's vertices in
//! order of first use, so unreferenced vertices are not kept; vertices shared between objects
//! (`o`/`g`) are re-joined by exact welding.

use super::{as_text, fan, fmt_f64, in_file, parse_coord, read_bytes};
use crate::error::{GkError, Result};
use crate::mesh::weld::exact_duplicate_map;
use crate::mesh::{PointCloud, TriMesh};
use std::io::Write;
use std::path::Path;

pub fn read(path: &Path) -> Result<TriMesh> {
    parse(&read_bytes(path)?, path)
}

/// An OBJ file's bytes (`path` labels errors); material libraries are not loaded.
pub fn parse(data: &[u8], path: &Path) -> Result<TriMesh> {
    let opts = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = data;
    let (models, _materials) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| GkError::parse(path, 0, format!("malformed OBJ: {e}")))?;
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for m in &models {
        let base = vertices.len() as u32;
        let mesh = &m.mesh;
        vertices.extend(mesh.positions.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        let mut start = 0usize;
        // With triangulate = false, face_arities gives polygon sizes (empty: all triangles).
        let arities: Vec<usize> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.iter().map(|&a| a as usize).collect()
        };
        let mut poly = Vec::new();
        for a in arities {
            if a < 3 {
                return Err(GkError::parse(path, 0, format!("face with {a} vertices")));
            }
            poly.clear();
            poly.extend(mesh.indices[start..start + a].iter().map(|&i| i + base));
            fan(&poly, &mut faces);
            start += a;
        }
    }
    if models.len() > 1 {
        let map = exact_duplicate_map(&vertices);
        for f in faces.iter_mut() {
            *f = f.map(|v| map[v as usize]);
        }
        let (mesh, _) = crate::mesh::repair::repair(
            &in_file(path, TriMesh::new(vertices, faces))?,
            &crate::mesh::repair::RepairOptions {
                weld_tolerance: -1.0,
                drop_degenerate: false,
                drop_duplicate_faces: false,
                remove_unreferenced: true,
                orient: false,
            },
        );
        return Ok(mesh);
    }
    in_file(path, TriMesh::new(vertices, faces))
}

/// Reads every `v` record of an OBJ file (in file order) as a point cloud.
pub fn read_vertices(path: &Path) -> Result<PointCloud> {
    parse_vertices(&read_bytes(path)?, path)
}

/// Every `v` record of an OBJ file's bytes as a point cloud.
pub fn parse_vertices(data: &[u8], path: &Path) -> Result<PointCloud> {
    let text = as_text(data, path)?;
    let mut pts = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let mut t = line.split_whitespace();
        if t.next() == Some("v") {
            let p = [
                parse_coord(path, i + 1, t.next())?,
                parse_coord(path, i + 1, t.next())?,
                parse_coord(path, i + 1, t.next())?,
            ];
            pts.push(p);
        }
    }
    PointCloud::new(pts)
}

pub fn write(w: &mut dyn Write, mesh: &TriMesh) -> std::io::Result<()> {
    writeln!(w, "# written by grainkit {}", env!("CARGO_PKG_VERSION"))?;
    for v in mesh.vertices() {
        writeln!(w, "v {} {} {}", fmt_f64(v[0]), fmt_f64(v[1]), fmt_f64(v[2]))?;
    }
    for f in mesh.faces() {
        writeln!(w, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
    }
    Ok(())
}
