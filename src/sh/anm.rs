//! NIST `anm` files: one line `n m Re(a_nm) Im(a_nm)` per coefficient, every |m| ≤ n for
//! n = 0..N (NIST writes m from n down to −n). The reader checks completeness, duplicates and
//! the conjugate symmetry a(n, −m) = (−1)^m conj(a(n, m)) of a real surface, naming the file
//! and line of the first violation; the writer emits the same layout.

use super::legendre::{tri_index, tri_len};
use super::{Complex, ShCoefficients};
use crate::error::{GkError, Result};
use crate::mesh::io::{parse_num, read_text, write_atomic};
use std::io::Write;
use std::path::Path;

/// Reads an `anm` file.
pub fn read(path: impl AsRef<Path>) -> Result<ShCoefficients> {
    let path = path.as_ref();
    parse(&read_text(path)?, path)
}

/// Parses `anm` text; `path` names the source in error messages.
pub fn parse(text: &str, path: &Path) -> Result<ShCoefficients> {
    let mut entries: Vec<(usize, i64, Complex<f64>, usize)> = Vec::new(); // n, m, a, line
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let t: Vec<&str> = l.split_whitespace().collect();
        if t.len() != 4 {
            return Err(GkError::parse(
                path,
                ln,
                format!("expected 'n m Re Im', found {} fields", t.len()),
            ));
        }
        let n: usize = parse_num(path, ln, Some(t[0]), "degree n")?;
        let m: i64 = parse_num(path, ln, Some(t[1]), "order m")?;
        let re: f64 = parse_num(path, ln, Some(t[2]), "real part")?;
        let im: f64 = parse_num(path, ln, Some(t[3]), "imaginary part")?;
        if !re.is_finite() || !im.is_finite() {
            return Err(GkError::parse(path, ln, "non-finite coefficient"));
        }
        if n > 1000 {
            return Err(GkError::parse(
                path,
                ln,
                format!("degree {n} is absurd (max 1000)"),
            ));
        }
        if m.unsigned_abs() as usize > n {
            return Err(GkError::parse(
                path,
                ln,
                format!("|m| = {} exceeds n = {n}", m.abs()),
            ));
        }
        entries.push((n, m, Complex::new(re, im), ln));
    }
    let degree = entries
        .iter()
        .map(|e| e.0)
        .max()
        .ok_or_else(|| GkError::parse(path, 0, "no coefficients"))?;
    // Full table over m = −n..n: slot (n, m) at n² + n + m.
    let mut slot: Vec<Option<(Complex<f64>, usize)>> = vec![None; (degree + 1) * (degree + 1)];
    for &(n, m, a, ln) in &entries {
        let k = (n * n + n) as i64 + m;
        if let Some((_, first)) = slot[k as usize] {
            return Err(GkError::parse(
                path,
                ln,
                format!("a({n},{m}) appears twice (first on line {first})"),
            ));
        }
        slot[k as usize] = Some((a, ln));
    }
    for n in 0..=degree {
        for m in -(n as i64)..=(n as i64) {
            if slot[((n * n + n) as i64 + m) as usize].is_none() {
                return Err(GkError::parse(
                    path,
                    0,
                    format!("degree {n} is incomplete: a({n},{m}) is missing (degree {degree} needs every |m| ≤ n)"),
                ));
            }
        }
    }
    let get = |n: usize, m: i64| slot[((n * n + n) as i64 + m) as usize].expect("checked complete");
    let mut a = vec![Complex::new(0.0, 0.0); tri_len(degree)];
    for n in 0..=degree {
        for m in 0..=n as i64 {
            let (pos, _) = get(n, m);
            let (neg, ln) = get(n, -m);
            let want = if m % 2 == 0 { pos.conj() } else { -pos.conj() };
            let tol = 1e-9 * (1.0 + pos.norm());
            if (neg - want).norm() > tol {
                return Err(GkError::parse(
                    path,
                    ln,
                    format!(
                        "a({n},{}) = {} {:+}i breaks the symmetry a(n,−m) = (−1)^m conj(a(n,m)) (expected {} {:+}i)",
                        -m, neg.re, neg.im, want.re, want.im
                    ),
                ));
            }
            a[tri_index(n, m as usize)] = pos;
        }
    }
    ShCoefficients::new(degree, a).map_err(|e| GkError::parse(path, 0, e.to_string()))
}

/// Writes an `anm` file (m from n down to −n, NIST's order), through a temporary file.
pub fn write(path: impl AsRef<Path>, coeffs: &ShCoefficients) -> Result<()> {
    write_atomic(path.as_ref(), |w: &mut dyn Write| {
        for n in 0..=coeffs.degree() {
            for m in (-(n as i64)..=n as i64).rev() {
                let a = coeffs.get(n, m);
                writeln!(w, "{n:4} {m:3} {:24.16e} {:24.16e}", a.re, a.im)?;
            }
        }
        Ok(())
    })
}
