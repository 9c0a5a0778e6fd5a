//! Stanford PLY: ASCII, binary little-endian and binary big-endian. The reader takes `x y z`
//! of the `vertex` element (any scalar type) and the `vertex_indices` / `vertex_index` list of
//! the `face` element (polygons fan-triangulated); every other element and property is
//! skipped. The writer stores double coordinates and `uchar`/`int` face lists.

use super::{fan, fmt_f64, in_file, read_bytes};
use crate::error::{GkError, Result};
use crate::mesh::{Point3, PointCloud, TriMesh};
use std::io::Write;
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(s: &str) -> Option<Scalar> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar(Scalar, String),
    List(Scalar, Scalar, String),
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    props: Vec<Property>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding {
    Ascii,
    BinaryLe,
    BinaryBe,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the body.
    body: usize,
    /// Number of header lines (for ASCII line numbers).
    lines: usize,
}

fn parse_header(path: &Path, data: &[u8]) -> Result<Header> {
    let err = |line: usize, m: String| GkError::parse(path, line, m);
    if !data.starts_with(b"ply") {
        return Err(err(1, "not a PLY file (missing 'ply' magic)".into()));
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    let mut pos = 0usize;
    let mut line_no = 0usize;
    loop {
        let end = data[pos..]
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| err(line_no + 1, "header has no 'end_header'".into()))?;
        let line = std::str::from_utf8(&data[pos..pos + end])
            .map_err(|_| err(line_no + 1, "header is not text".into()))?
            .trim_end_matches('\r')
            .trim();
        pos += end + 1;
        line_no += 1;
        let mut t = line.split_whitespace();
        match t.next() {
            Some("ply") | Some("comment") | Some("obj_info") | None => {}
            Some("format") => {
                encoding = Some(match t.next() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::BinaryLe,
                    Some("binary_big_endian") => Encoding::BinaryBe,
                    other => return Err(err(line_no, format!("unknown PLY format {other:?}"))),
                })
            }
            Some("element") => {
                let name = t
                    .next()
                    .ok_or_else(|| err(line_no, "element without a name".into()))?;
                let count = t
                    .next()
                    .and_then(|c| c.parse::<usize>().ok())
                    .ok_or_else(|| err(line_no, format!("element '{name}' has no valid count")))?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            Some("property") => {
                let el = elements
                    .last_mut()
                    .ok_or_else(|| err(line_no, "property before any element".into()))?;
                let ty = t.next().unwrap_or("");
                let prop = if ty == "list" {
                    let c = t.next().and_then(Scalar::parse);
                    let i = t.next().and_then(Scalar::parse);
                    let name = t.next();
                    match (c, i, name) {
                        (Some(c), Some(i), Some(n)) if !matches!(c, Scalar::F32 | Scalar::F64) => {
                            Property::List(c, i, n.to_string())
                        }
                        _ => return Err(err(line_no, format!("malformed list property '{line}'"))),
                    }
                } else {
                    match (Scalar::parse(ty), t.next()) {
                        (Some(s), Some(n)) => Property::Scalar(s, n.to_string()),
                        _ => return Err(err(line_no, format!("malformed property '{line}'"))),
                    }
                };
                el.props.push(prop);
            }
            Some("end_header") => break,
            Some(other) => return Err(err(line_no, format!("unknown header keyword '{other}'"))),
        }
    }
    let encoding = encoding.ok_or_else(|| err(line_no, "header has no 'format' line".into()))?;
    Ok(Header {
        encoding,
        elements,
        body: pos,
        lines: line_no,
    })
}

/// Where the reader finds what it needs in an element.
struct VertexLayout {
    xyz: [usize; 3],
}

fn vertex_layout(path: &Path, el: &Element) -> Result<VertexLayout> {
    let find = |n: &str| {
        el.props
            .iter()
            .position(|p| matches!(p, Property::Scalar(_, name) if name == n))
    };
    match (find("x"), find("y"), find("z")) {
        (Some(x), Some(y), Some(z)) => Ok(VertexLayout { xyz: [x, y, z] }),
        _ => Err(GkError::parse(
            path,
            0,
            "vertex element lacks scalar x, y and z properties",
        )),
    }
}

fn face_list_index(el: &Element) -> Option<usize> {
    el.props.iter().position(
        |p| matches!(p, Property::List(_, _, n) if n == "vertex_indices" || n == "vertex_index"),
    )
}

/// Byte cursor over a binary body.
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
    big: bool,
    path: &'a Path,
}

impl Cursor<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N]> {
        let b = self.data.get(self.pos..self.pos + N).ok_or_else(|| {
            GkError::parse(self.path, 0, format!("file truncated at byte {}", self.pos))
        })?;
        self.pos += N;
        let mut a: [u8; N] = b.try_into().expect("slice of N bytes");
        if self.big {
            a.reverse();
        }
        Ok(a)
    }

    fn read(&mut self, s: Scalar) -> Result<f64> {
        Ok(match s {
            Scalar::I8 => i8::from_le_bytes(self.take()?) as f64,
            Scalar::U8 => u8::from_le_bytes(self.take()?) as f64,
            Scalar::I16 => i16::from_le_bytes(self.take()?) as f64,
            Scalar::U16 => u16::from_le_bytes(self.take()?) as f64,
            Scalar::I32 => i32::from_le_bytes(self.take()?) as f64,
            Scalar::U32 => u32::from_le_bytes(self.take()?) as f64,
            Scalar::F32 => f32::from_le_bytes(self.take()?) as f64,
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }
}

/// Minimum bytes per element instance (lists count as empty), to bound counts before allocating.
fn min_size(el: &Element) -> usize {
    el.props
        .iter()
        .map(|p| match p {
            Property::Scalar(s, _) => s.size(),
            Property::List(c, _, _) => c.size(),
        })
        .sum()
}

fn index_of(path: &Path, line: usize, v: f64, nv: usize) -> Result<u32> {
    if v < 0.0 || v.fract() != 0.0 || v >= nv as f64 {
        return Err(GkError::parse(
            path,
            line,
            format!("face index {v} out of range (file has {nv} vertices)"),
        ));
    }
    Ok(v as u32)
}

/// Reads a PLY file: the triangle mesh (fan-triangulated faces; no faces gives an empty face
/// list) and, separately, the vertices as a point cloud.
pub fn read(path: &Path) -> Result<(TriMesh, PointCloud)> {
    let data = read_bytes(path)?;
    let header = parse_header(path, &data)?;
    let nv = header
        .elements
        .iter()
        .find(|e| e.name == "vertex")
        .map_or(0, |e| e.count);
    let mut vertices: Vec<Point3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut poly: Vec<u32> = Vec::new();
    let body = &data[header.body..];
    match header.encoding {
        Encoding::Ascii => {
            let text = std::str::from_utf8(body)
                .map_err(|_| GkError::parse(path, 0, "ASCII PLY body is not text"))?;
            let mut lines = text
                .lines()
                .enumerate()
                .map(|(i, l)| (i + 1 + header.lines, l))
                .filter(|(_, l)| !l.trim().is_empty());
            let remaining = text.lines().count();
            for el in &header.elements {
                if el.count > remaining {
                    return Err(GkError::parse(
                        path,
                        0,
                        format!(
                            "element '{}' claims {} records but the file has {remaining} lines",
                            el.name, el.count
                        ),
                    ));
                }
                let vl = (el.name == "vertex")
                    .then(|| vertex_layout(path, el))
                    .transpose()?;
                let fl = if el.name == "face" {
                    face_list_index(el)
                } else {
                    None
                };
                if vl.is_some() {
                    vertices.reserve(el.count);
                }
                for _ in 0..el.count {
                    let (ln, line) = lines.next().ok_or_else(|| {
                        GkError::parse(path, 0, format!("file ends inside element '{}'", el.name))
                    })?;
                    let mut toks = line.split_whitespace();
                    let mut vals = [0.0f64; 3];
                    for (pi, p) in el.props.iter().enumerate() {
                        let mut num = |what: &str| -> Result<f64> {
                            let t = toks.next().ok_or_else(|| {
                                GkError::parse(path, ln, format!("missing {what}"))
                            })?;
                            t.parse::<f64>().map_err(|_| {
                                GkError::parse(path, ln, format!("invalid {what} '{t}'"))
                            })
                        };
                        match p {
                            Property::Scalar(_, name) => {
                                let x = num(name)?;
                                if let Some(vl) = &vl {
                                    if let Some(k) = vl.xyz.iter().position(|&i| i == pi) {
                                        vals[k] = x;
                                    }
                                }
                            }
                            Property::List(_, _, name) => {
                                let n = num(&format!("{name} count"))?;
                                if !(0.0..=1e6).contains(&n) || n.fract() != 0.0 {
                                    return Err(GkError::parse(
                                        path,
                                        ln,
                                        format!("invalid list length {n}"),
                                    ));
                                }
                                poly.clear();
                                for _ in 0..n as usize {
                                    let x = num(name)?;
                                    if fl == Some(pi) {
                                        poly.push(index_of(path, ln, x, nv)?);
                                    }
                                }
                                if fl == Some(pi) {
                                    if poly.len() < 3 {
                                        return Err(GkError::parse(
                                            path,
                                            ln,
                                            format!("face with {} vertices", poly.len()),
                                        ));
                                    }
                                    fan(&poly, &mut faces);
                                }
                            }
                        }
                    }
                    if vl.is_some() {
                        if vals.iter().any(|c| !c.is_finite()) {
                            return Err(GkError::parse(path, ln, "non-finite coordinate"));
                        }
                        vertices.push(vals);
                    }
                }
            }
        }
        Encoding::BinaryLe | Encoding::BinaryBe => {
            let mut cur = Cursor {
                data: body,
                pos: 0,
                big: header.encoding == Encoding::BinaryBe,
                path,
            };
            for el in &header.elements {
                let need = el.count.saturating_mul(min_size(el));
                if need > body.len() - cur.pos {
                    return Err(GkError::parse(
                        path,
                        0,
                        format!(
                            "element '{}' claims {} records ({need} bytes at least) but {} bytes remain",
                            el.name,
                            el.count,
                            body.len() - cur.pos
                        ),
                    ));
                }
                let vl = (el.name == "vertex")
                    .then(|| vertex_layout(path, el))
                    .transpose()?;
                let fl = if el.name == "face" {
                    face_list_index(el)
                } else {
                    None
                };
                if vl.is_some() {
                    vertices.reserve(el.count);
                }
                for rec in 0..el.count {
                    let mut vals = [0.0f64; 3];
                    for (pi, p) in el.props.iter().enumerate() {
                        match p {
                            Property::Scalar(s, _) => {
                                let x = cur.read(*s)?;
                                if let Some(vl) = &vl {
                                    if let Some(k) = vl.xyz.iter().position(|&i| i == pi) {
                                        vals[k] = x;
                                    }
                                }
                            }
                            Property::List(c, i, _) => {
                                let n = cur.read(*c)?;
                                if n < 0.0 {
                                    return Err(GkError::parse(
                                        path,
                                        0,
                                        format!("{} {rec}: negative list length", el.name),
                                    ));
                                }
                                poly.clear();
                                for _ in 0..n as usize {
                                    let x = cur.read(*i)?;
                                    if fl == Some(pi) {
                                        poly.push(index_of(path, 0, x, nv)?);
                                    }
                                }
                                if fl == Some(pi) {
                                    if poly.len() < 3 {
                                        return Err(GkError::parse(
                                            path,
                                            0,
                                            format!("face {rec} has {} vertices", poly.len()),
                                        ));
                                    }
                                    fan(&poly, &mut faces);
                                }
                            }
                        }
                    }
                    if vl.is_some() {
                        if vals.iter().any(|c| !c.is_finite()) {
                            return Err(GkError::parse(
                                path,
                                0,
                                format!("vertex {rec} has a non-finite coordinate"),
                            ));
                        }
                        vertices.push(vals);
                    }
                }
            }
        }
    }
    let cloud = PointCloud::new(vertices.clone())?;
    let mesh = in_file(path, TriMesh::new(vertices, faces))?;
    Ok((mesh, cloud))
}

/// Writes vertices (double) and triangles; binary little-endian unless `ascii`.
pub fn write(w: &mut dyn Write, v: &[Point3], f: &[[u32; 3]], ascii: bool) -> std::io::Result<()> {
    let fmt = if ascii {
        "ascii"
    } else {
        "binary_little_endian"
    };
    write!(
        w,
        "ply\nformat {fmt} 1.0\ncomment written by grainkit {}\nelement vertex {}\n\
         property double x\nproperty double y\nproperty double z\n",
        env!("CARGO_PKG_VERSION"),
        v.len()
    )?;
    if !f.is_empty() {
        write!(
            w,
            "element face {}\nproperty list uchar int vertex_indices\n",
            f.len()
        )?;
    }
    writeln!(w, "end_header")?;
    if ascii {
        for p in v {
            writeln!(w, "{} {} {}", fmt_f64(p[0]), fmt_f64(p[1]), fmt_f64(p[2]))?;
        }
        for t in f {
            writeln!(w, "3 {} {} {}", t[0], t[1], t[2])?;
        }
    } else {
        for p in v {
            for c in p {
                w.write_all(&c.to_le_bytes())?;
            }
        }
        for t in f {
            w.write_all(&[3u8])?;
            for &i in t {
                w.write_all(&(i as i32).to_le_bytes())?;
            }
        }
    }
    Ok(())
}
