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
                let limit = crate::limits::MAX_VERTICES.max(crate::limits::MAX_FACES);
                if count > limit {
                    return Err(err(
                        line_no,
                        format!("element '{name}' claims {count} records, beyond grainkit's limit of {limit}"),
                    ));
                }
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

/// A source of property values, one record at a time: whitespace-separated tokens of an ASCII
/// line, or the bytes of a binary body.
trait Values {
    /// Checks that `el.count` records can fit in what remains (before anything is allocated).
    fn check_count(&self, el: &Element) -> Result<()>;
    /// Moves to the next record.
    fn start_record(&mut self, el: &Element) -> Result<()>;
    /// The next value, of type `s`, called `what` in messages.
    fn value(&mut self, s: Scalar, what: &str) -> Result<f64>;
    /// An error located at record `rec` of element `el`.
    fn error(&self, el: &Element, rec: usize, msg: String) -> GkError;
}

struct AsciiValues<'a, I: Iterator<Item = (usize, &'a str)>> {
    path: &'a Path,
    lines: I,
    remaining_lines: usize,
    line: usize,
    tokens: std::str::SplitWhitespace<'a>,
}

impl<'a, I: Iterator<Item = (usize, &'a str)>> Values for AsciiValues<'a, I> {
    fn check_count(&self, el: &Element) -> Result<()> {
        if el.count > self.remaining_lines {
            return Err(GkError::parse(
                self.path,
                0,
                format!(
                    "element '{}' claims {} records but the file has {} lines",
                    el.name, el.count, self.remaining_lines
                ),
            ));
        }
        Ok(())
    }

    fn start_record(&mut self, el: &Element) -> Result<()> {
        let (ln, line) = self.lines.next().ok_or_else(|| {
            GkError::parse(
                self.path,
                0,
                format!("file ends inside element '{}'", el.name),
            )
        })?;
        self.line = ln;
        self.tokens = line.split_whitespace();
        Ok(())
    }

    fn value(&mut self, _: Scalar, what: &str) -> Result<f64> {
        let t = self
            .tokens
            .next()
            .ok_or_else(|| GkError::parse(self.path, self.line, format!("missing {what}")))?;
        t.parse::<f64>()
            .map_err(|_| GkError::parse(self.path, self.line, format!("invalid {what} '{t}'")))
    }

    fn error(&self, _: &Element, _: usize, msg: String) -> GkError {
        GkError::parse(self.path, self.line, msg)
    }
}

/// Byte cursor over a binary body.
struct BinaryValues<'a> {
    data: &'a [u8],
    pos: usize,
    big: bool,
    path: &'a Path,
}

impl BinaryValues<'_> {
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
}

impl Values for BinaryValues<'_> {
    fn check_count(&self, el: &Element) -> Result<()> {
        let need = el.count.saturating_mul(min_size(el));
        let left = self.data.len() - self.pos;
        if need > left {
            return Err(GkError::parse(
                self.path,
                0,
                format!(
                    "element '{}' claims {} records ({need} bytes at least) but {left} bytes remain",
                    el.name, el.count
                ),
            ));
        }
        Ok(())
    }

    fn start_record(&mut self, _: &Element) -> Result<()> {
        Ok(())
    }

    fn value(&mut self, s: Scalar, _: &str) -> Result<f64> {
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

    fn error(&self, el: &Element, rec: usize, msg: String) -> GkError {
        GkError::parse(self.path, 0, format!("{} {rec}: {msg}", el.name))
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

/// Reads every element: `x y z` of `vertex` records, fan-triangulated `face` lists; all other
/// elements and properties are read past.
fn read_elements(
    path: &Path,
    elements: &[Element],
    src: &mut impl Values,
) -> Result<(Vec<Point3>, Vec<[u32; 3]>)> {
    let nv = elements
        .iter()
        .find(|e| e.name == "vertex")
        .map_or(0, |e| e.count);
    let mut vertices: Vec<Point3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut poly: Vec<u32> = Vec::new();
    for el in elements {
        src.check_count(el)?;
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
            src.start_record(el)?;
            let mut xyz = [0.0f64; 3];
            for (pi, p) in el.props.iter().enumerate() {
                match p {
                    Property::Scalar(s, name) => {
                        let x = src.value(*s, name)?;
                        if let Some(k) = vl
                            .as_ref()
                            .and_then(|v| v.xyz.iter().position(|&i| i == pi))
                        {
                            xyz[k] = x;
                        }
                    }
                    Property::List(c, i, name) => {
                        let n = src.value(*c, &format!("{name} count"))?;
                        if n < 0.0 || n.fract() != 0.0 {
                            return Err(src.error(el, rec, format!("invalid list length {n}")));
                        }
                        let is_face = fl == Some(pi);
                        poly.clear();
                        for _ in 0..n as usize {
                            let x = src.value(*i, name)?;
                            if is_face {
                                if x < 0.0 || x.fract() != 0.0 || x >= nv as f64 {
                                    return Err(src.error(
                                        el,
                                        rec,
                                        format!(
                                            "face index {x} out of range (file has {nv} vertices)"
                                        ),
                                    ));
                                }
                                poly.push(x as u32);
                            }
                        }
                        if is_face {
                            if poly.len() < 3 {
                                return Err(src.error(
                                    el,
                                    rec,
                                    format!("face with {} vertices", poly.len()),
                                ));
                            }
                            fan(&poly, &mut faces);
                        }
                    }
                }
            }
            if vl.is_some() {
                if xyz.iter().any(|c| !c.is_finite()) {
                    return Err(src.error(el, rec, "non-finite coordinate".into()));
                }
                vertices.push(xyz);
            }
        }
    }
    Ok((vertices, faces))
}

/// Reads a PLY file: the triangle mesh (fan-triangulated faces; no faces gives an empty face
/// list) and, separately, the vertices as a point cloud.
pub fn read(path: &Path) -> Result<(TriMesh, PointCloud)> {
    parse(&read_bytes(path)?, path)
}

/// A PLY file's bytes (`path` labels errors), as [`read`].
pub fn parse(data: &[u8], path: &Path) -> Result<(TriMesh, PointCloud)> {
    let header = parse_header(path, data)?;
    let body = &data[header.body..];
    let (vertices, faces) = match header.encoding {
        Encoding::Ascii => {
            let text = std::str::from_utf8(body)
                .map_err(|_| GkError::parse(path, 0, "ASCII PLY body is not text"))?;
            let lines = text
                .lines()
                .enumerate()
                .map(|(i, l)| (i + 1 + header.lines, l))
                .filter(|(_, l)| !l.trim().is_empty());
            let mut src = AsciiValues {
                path,
                lines,
                remaining_lines: text.lines().count(),
                line: header.lines,
                tokens: "".split_whitespace(),
            };
            read_elements(path, &header.elements, &mut src)?
        }
        Encoding::BinaryLe | Encoding::BinaryBe => {
            let mut src = BinaryValues {
                data: body,
                pos: 0,
                big: header.encoding == Encoding::BinaryBe,
                path,
            };
            read_elements(path, &header.elements, &mut src)?
        }
    };
    let cloud = PointCloud::new(vertices.clone())?;
    let mesh = in_file(path, TriMesh::new(vertices, faces))?;
    Ok((mesh, cloud))
}

/// The number of faces a PLY file declares (0 for a point cloud), from its header only.
pub fn face_count(path: &Path) -> Result<usize> {
    use std::io::Read;
    let f = std::fs::File::open(path).map_err(|e| GkError::io(path, e))?;
    let mut head = Vec::new();
    // A header longer than 1 MiB is reported as one without 'end_header'.
    f.take(1 << 20)
        .read_to_end(&mut head)
        .map_err(|e| GkError::io(path, e))?;
    let h = parse_header(path, &head)?;
    Ok(h.elements
        .iter()
        .filter(|e| e.name == "face")
        .map(|e| e.count)
        .sum())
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
