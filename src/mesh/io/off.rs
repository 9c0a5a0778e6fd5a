//! Object File Format (OFF, also the COFF/NOFF/CNOFF variants): counts, vertex lines (extra
//! per-vertex values ignored), polygon lines `n i1 … in [colour]` (fan-triangulated).

use super::{as_text, fan, fmt_f64, in_file, parse_coord, parse_num, read_bytes};
use crate::error::{GkError, Result};
use crate::mesh::TriMesh;
use std::io::Write;
use std::path::Path;

pub fn read(path: &Path) -> Result<TriMesh> {
    parse(&read_bytes(path)?, path)
}

/// An OFF file's bytes (`path` labels errors).
pub fn parse(data: &[u8], path: &Path) -> Result<TriMesh> {
    let text = as_text(data, path)?;
    // Lines without comments or blanks, with their 1-based numbers.
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (ln, first) = lines
        .next()
        .ok_or_else(|| GkError::parse(path, 1, "empty file"))?;
    let mut toks = first.split_whitespace();
    let magic = toks.next().unwrap_or("");
    if !magic.ends_with("OFF") || magic.len() > 5 {
        return Err(GkError::parse(
            path,
            ln,
            format!("not an OFF file (header '{magic}')"),
        ));
    }
    // The counts may follow the keyword on the same line.
    let rest: Vec<&str> = toks.collect();
    let (ln, counts): (usize, Vec<&str>) = if rest.is_empty() {
        let (l, s) = lines
            .next()
            .ok_or_else(|| GkError::parse(path, ln, "missing vertex/face counts"))?;
        (l, s.split_whitespace().collect())
    } else {
        (ln, rest)
    };
    let nv: usize = parse_num(path, ln, counts.first().copied(), "vertex count")?;
    let nf: usize = parse_num(path, ln, counts.get(1).copied(), "face count")?;
    if nv > crate::limits::MAX_VERTICES || nf > crate::limits::MAX_FACES {
        return Err(GkError::parse(
            path,
            ln,
            format!(
                "header claims {nv} vertices and {nf} faces, beyond grainkit's limits of {} and {}",
                crate::limits::MAX_VERTICES,
                crate::limits::MAX_FACES
            ),
        ));
    }
    let available = text.lines().count();
    if nv.saturating_add(nf) > available {
        return Err(GkError::parse(
            path,
            ln,
            format!(
                "header claims {nv} vertices and {nf} faces but the file has {available} lines"
            ),
        ));
    }
    let mut vertices = Vec::with_capacity(nv);
    for _ in 0..nv {
        let (ln, l) = lines
            .next()
            .ok_or_else(|| GkError::parse(path, 0, "file ends inside the vertex list"))?;
        let mut t = l.split_whitespace();
        vertices.push([
            parse_coord(path, ln, t.next())?,
            parse_coord(path, ln, t.next())?,
            parse_coord(path, ln, t.next())?,
        ]);
    }
    let mut faces = Vec::with_capacity(nf);
    let mut poly = Vec::new();
    for _ in 0..nf {
        let (ln, l) = lines
            .next()
            .ok_or_else(|| GkError::parse(path, 0, "file ends inside the face list"))?;
        let mut t = l.split_whitespace();
        let n: usize = parse_num(path, ln, t.next(), "polygon size")?;
        if n < 3 {
            return Err(GkError::parse(path, ln, format!("face with {n} vertices")));
        }
        poly.clear();
        for _ in 0..n {
            let i: u64 = parse_num(path, ln, t.next(), "vertex index")?;
            if i >= nv as u64 {
                return Err(GkError::parse(
                    path,
                    ln,
                    format!("vertex index {i} out of range (file has {nv} vertices)"),
                ));
            }
            poly.push(i as u32);
        }
        fan(&poly, &mut faces);
    }
    in_file(path, TriMesh::new(vertices, faces))
}

pub fn write(w: &mut dyn Write, mesh: &TriMesh) -> std::io::Result<()> {
    writeln!(
        w,
        "OFF\n# written by grainkit {}",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(w, "{} {} 0", mesh.vertex_count(), mesh.face_count())?;
    for v in mesh.vertices() {
        writeln!(w, "{} {} {}", fmt_f64(v[0]), fmt_f64(v[1]), fmt_f64(v[2]))?;
    }
    for f in mesh.faces() {
        writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
    }
    Ok(())
}
