//! Mesh and point-cloud files: OBJ, PLY (ASCII, binary little- and big-endian), OFF, STL
//! (ASCII and binary) and XYZ. The format follows the file extension. Readers check sizes
//! against the file length before allocating and report the line of a malformed record;
//! writers write a temporary file beside the target and rename it, so a crash never leaves a
//! truncated output.

pub mod obj;
pub mod off;
pub mod ply;
pub mod stl;
pub mod xyz;

use super::{PointCloud, TriMesh};
use crate::error::{GkError, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A supported file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Obj,
    Ply,
    Off,
    Stl,
    Xyz,
}

impl Format {
    /// The format named by a path's extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        match ext.as_str() {
            "obj" => Ok(Format::Obj),
            "ply" => Ok(Format::Ply),
            "off" => Ok(Format::Off),
            "stl" => Ok(Format::Stl),
            "xyz" | "txt" | "pts" => Ok(Format::Xyz),
            _ => Err(GkError::Unsupported(format!(
                "{}: unknown file extension '{ext}' (expected obj, ply, off, stl or xyz)",
                path.display()
            ))),
        }
    }
}

/// Writer options.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WriteOptions {
    /// PLY and STL: write ASCII instead of binary. Binary STL stores f32 coordinates.
    pub ascii: bool,
}

/// Reads a triangle mesh; polygons are fan-triangulated and STL corners are welded exactly.
pub fn read_mesh(path: impl AsRef<Path>) -> Result<TriMesh> {
    let path = path.as_ref();
    match Format::from_path(path)? {
        Format::Obj => obj::read(path),
        Format::Ply => ply::read(path).map(|(m, _)| m),
        Format::Off => off::read(path),
        Format::Stl => stl::read(path),
        Format::Xyz => Err(GkError::Unsupported(format!(
            "{}: an XYZ file holds points, not a mesh (read it as a point cloud)",
            path.display()
        ))),
    }
}

/// Parses a mesh file's bytes held in memory (`name` only labels errors), as [`read_mesh`]
/// reads the file.
pub fn parse_mesh(data: &[u8], format: Format, name: &Path) -> Result<TriMesh> {
    match format {
        Format::Obj => obj::parse(data, name),
        Format::Ply => ply::parse(data, name).map(|(m, _)| m),
        Format::Off => off::parse(data, name),
        Format::Stl => stl::parse(data, name),
        Format::Xyz => Err(GkError::Unsupported(format!(
            "{}: an XYZ file holds points, not a mesh (read it as a point cloud)",
            name.display()
        ))),
    }
}

/// Parses a point-cloud file's bytes held in memory, as [`read_cloud`] reads the file.
pub fn parse_cloud(data: &[u8], format: Format, name: &Path) -> Result<PointCloud> {
    match format {
        Format::Xyz => xyz::parse(data, name),
        Format::Ply => ply::parse(data, name).map(|(_, cloud)| cloud),
        Format::Obj => obj::parse_vertices(data, name),
        _ => PointCloud::new(parse_mesh(data, format, name)?.into_parts().0),
    }
}

/// Reads a point cloud: the points of an XYZ file, or the vertices of any mesh file.
pub fn read_cloud(path: impl AsRef<Path>) -> Result<PointCloud> {
    let path = path.as_ref();
    match Format::from_path(path)? {
        Format::Xyz => xyz::read(path),
        Format::Ply => ply::read(path).map(|(_, cloud)| cloud),
        Format::Obj => obj::read_vertices(path),
        _ => PointCloud::new(read_mesh(path)?.into_parts().0),
    }
}

/// Writes a mesh in the format of the path's extension (XYZ writes the vertices only).
pub fn write_mesh(path: impl AsRef<Path>, mesh: &TriMesh, options: &WriteOptions) -> Result<()> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    write_atomic(path, |w| match format {
        Format::Obj => obj::write(w, mesh),
        Format::Ply => ply::write(w, mesh.vertices(), mesh.faces(), options.ascii),
        Format::Off => off::write(w, mesh),
        Format::Stl => stl::write(w, mesh, options.ascii),
        Format::Xyz => xyz::write(w, mesh.vertices()),
    })
}

/// Writes a point cloud: XYZ, PLY (vertices only), OBJ or OFF (vertices, no faces).
pub fn write_cloud(
    path: impl AsRef<Path>,
    cloud: &PointCloud,
    options: &WriteOptions,
) -> Result<()> {
    let path = path.as_ref();
    let format = Format::from_path(path)?;
    let as_mesh = || TriMesh::new(cloud.points().to_vec(), Vec::new());
    match format {
        Format::Xyz => write_atomic(path, |w| xyz::write(w, cloud.points())),
        Format::Ply => write_atomic(path, |w| ply::write(w, cloud.points(), &[], options.ascii)),
        Format::Obj | Format::Off => write_mesh(path, &as_mesh()?, options),
        Format::Stl => Err(GkError::Unsupported(format!(
            "{}: STL cannot hold a point cloud",
            path.display()
        ))),
    }
}

/// Runs `body` on a buffered writer over a temporary file in the target's directory, then
/// flushes, syncs and renames it over `path`. On any failure the temporary file is removed and
/// an existing `path` is left untouched.
pub fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| GkError::InvalidArgument(format!("{}: not a file path", path.display())))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let result = (|| -> std::io::Result<()> {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
        body(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        // Data (and the size needed to read it) on disk before the rename makes it visible.
        file.sync_data()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        GkError::io(path, e)
    })
}

/// Reads a whole file, mapping failures to [`GkError::Io`].
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| GkError::io(path, e))
}

/// Reads a whole text file; invalid UTF-8 is a parse error.
pub(crate) fn read_text(path: &Path) -> Result<String> {
    String::from_utf8(read_bytes(path)?)
        .map_err(|e| GkError::parse(path, 0, format!("not a UTF-8 text file ({e})")))
}

/// The bytes of a text file as text; invalid UTF-8 is a parse error naming `path`.
pub(crate) fn as_text<'a>(data: &'a [u8], path: &Path) -> Result<&'a str> {
    std::str::from_utf8(data)
        .map_err(|e| GkError::parse(path, 0, format!("not a UTF-8 text file ({e})")))
}

/// Formats an f64 so that it parses back to the same value (shortest round-trip digits),
/// in exponent form only for very small or large magnitudes.
pub(crate) fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// Parses one number token, naming the line on failure.
pub(crate) fn parse_num<T: std::str::FromStr>(
    path: &Path,
    line: usize,
    tok: Option<&str>,
    what: &str,
) -> Result<T> {
    let tok = tok.ok_or_else(|| GkError::parse(path, line, format!("missing {what}")))?;
    tok.parse::<T>()
        .map_err(|_| GkError::parse(path, line, format!("invalid {what} '{tok}'")))
}

/// Parses a coordinate and rejects NaN and infinities.
pub(crate) fn parse_coord(path: &Path, line: usize, tok: Option<&str>) -> Result<f64> {
    let x: f64 = parse_num(path, line, tok, "coordinate")?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(GkError::parse(
            path,
            line,
            format!("non-finite coordinate {x}"),
        ))
    }
}

/// Converts a mesh-construction error into a parse error of the file.
pub(crate) fn in_file<T>(path: &Path, r: Result<T>) -> Result<T> {
    r.map_err(|e| match e {
        GkError::InvalidArgument(m) => GkError::parse(path, 0, m),
        other => other,
    })
}

/// Fan-triangulates a polygon into `out`.
pub(crate) fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}
