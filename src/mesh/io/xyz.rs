//! XYZ point clouds: one point per line, `x y z` then any extra columns (normals, colours,
//! intensities) which are ignored; separators are whitespace or commas; `#` starts a comment.

use super::{as_text, fmt_f64, parse_coord, read_bytes};
use crate::error::Result;
use crate::mesh::{Point3, PointCloud};
use std::io::Write;
use std::path::Path;

pub fn read(path: &Path) -> Result<PointCloud> {
    parse(&read_bytes(path)?, path)
}

/// An XYZ file's bytes (`path` labels errors).
pub fn parse(data: &[u8], path: &Path) -> Result<PointCloud> {
    let text = as_text(data, path)?;
    let mut pts = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let mut t = l
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty());
        pts.push([
            parse_coord(path, i + 1, t.next())?,
            parse_coord(path, i + 1, t.next())?,
            parse_coord(path, i + 1, t.next())?,
        ]);
    }
    PointCloud::new(pts)
}

pub fn write(w: &mut dyn Write, points: &[Point3]) -> std::io::Result<()> {
    for p in points {
        writeln!(w, "{} {} {}", fmt_f64(p[0]), fmt_f64(p[1]), fmt_f64(p[2]))?;
    }
    Ok(())
}
