//! The POD model file: self-describing, versioned, little-endian on every platform.
//!
//! ```text
//! magic    8 bytes  "GKPODMDL"
//! version  u32      1
//! flags    u32      0
//! n, d, r  u64 ×3   grains, directions, modes kept
//! f64 arrays, little-endian: directions (3d), weights (d), mean (d), singular values (r),
//!          modes (r × d, mode by mode), coefficients (n × r, grain by grain)
//! checksum u64      FNV-1a 64 of every preceding byte
//! ```
//! Loading checks the magic, version, that the sizes match the file length exactly, the
//! checksum and that every value is finite; each failure is a clear parse error.

use super::PodModel;
use crate::error::{GkError, Result};
use crate::mesh::io::{read_bytes, write_atomic};
use std::path::Path;

pub const MAGIC: &[u8; 8] = b"GKPODMDL";
pub const VERSION: u32 = 1;

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf29ce484222325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x100000001b3)
    })
}

/// Serialises a model.
pub fn to_bytes(m: &PodModel) -> Vec<u8> {
    let (n, d, r) = (m.grains(), m.dimension(), m.singular_values.len());
    let mut out = Vec::with_capacity(48 + 8 * (5 * d + r + r * d + n * r));
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    for x in [n, d, r] {
        out.extend_from_slice(&(x as u64).to_le_bytes());
    }
    let mut put = |v: &[f64]| {
        v.iter()
            .for_each(|x| out.extend_from_slice(&x.to_le_bytes()))
    };
    put(m.directions.as_flattened());
    put(&m.weights);
    put(&m.mean);
    put(&m.singular_values);
    for mode in &m.modes {
        put(mode);
    }
    for c in &m.coefficients {
        put(c);
    }
    let sum = fnv1a(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Parses a model; `path` names the source in errors.
pub fn from_bytes(data: &[u8], path: &Path) -> Result<PodModel> {
    let err = |m: String| GkError::parse(path, 0, m);
    if data.len() < 44 || &data[..8] != MAGIC {
        return Err(err("not a grainkit POD model (bad magic)".into()));
    }
    let u32_at = |o: usize| u32::from_le_bytes(data[o..o + 4].try_into().expect("4 bytes"));
    let u64_at = |o: usize| u64::from_le_bytes(data[o..o + 8].try_into().expect("8 bytes"));
    let version = u32_at(8);
    if version != VERSION {
        return Err(err(format!(
            "model file version {version} is not supported (this build reads {VERSION})"
        )));
    }
    let (n, d, r) = (u64_at(16), u64_at(24), u64_at(32));
    let values =
        (3 * d as u128 + 2 * d as u128 + r as u128 + r as u128 * d as u128 + n as u128 * r as u128)
            * 8;
    let expected = 40u128 + values + 8;
    if expected != data.len() as u128 {
        return Err(err(format!(
            "file has {} bytes but a model of {n} grains, {d} directions and {r} modes needs {expected} (truncated?)",
            data.len()
        )));
    }
    let body = data.len() - 8;
    if fnv1a(&data[..body]) != u64_at(body) {
        return Err(err("checksum mismatch: the model file is corrupted".into()));
    }
    let (n, d, r) = (n as usize, d as usize, r as usize);
    let mut at = 40usize;
    let mut take = |k: usize| -> Vec<f64> {
        let v = (0..k)
            .map(|i| f64::from_le_bytes(data[at + 8 * i..at + 8 * i + 8].try_into().expect("8")))
            .collect();
        at += 8 * k;
        v
    };
    let dirs = take(3 * d);
    let weights = take(d);
    let mean = take(d);
    let singular_values = take(r);
    let modes: Vec<Vec<f64>> = (0..r).map(|_| take(d)).collect();
    let coefficients: Vec<Vec<f64>> = (0..n).map(|_| take(r)).collect();
    let all_finite = dirs
        .iter()
        .chain(&weights)
        .chain(&mean)
        .chain(&singular_values)
        .all(|x| x.is_finite())
        && modes
            .iter()
            .flatten()
            .chain(coefficients.iter().flatten())
            .all(|x| x.is_finite());
    if !all_finite {
        return Err(err("model file holds non-finite values".into()));
    }
    Ok(PodModel {
        directions: dirs.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        weights,
        mean,
        singular_values,
        modes,
        coefficients,
    })
}

/// Writes a model file (temporary file, then rename).
pub fn save(path: impl AsRef<Path>, m: &PodModel) -> Result<()> {
    let bytes = to_bytes(m);
    write_atomic(path.as_ref(), |w| w.write_all(&bytes))
}

/// Reads a model file.
pub fn load(path: impl AsRef<Path>) -> Result<PodModel> {
    let path = path.as_ref();
    from_bytes(&read_bytes(path)?, path)
}
