//! Documented size limits. Inputs beyond them get `GkError::InvalidArgument` (or a parse
//! error naming the claim, for a file header) before anything is allocated, instead of an
//! allocation failure or an out-of-memory kill. They sit far above real grains (a 300,000-
//! point scan, a 162,000-face SH mesh) and below what a 64 GiB machine can hold.

use crate::error::{GkError, Result};

/// Vertices of a mesh and points of a cloud (4.8 GB of coordinates).
pub const MAX_VERTICES: usize = 200_000_000;
/// Faces of a mesh, read or produced (subdivision included).
pub const MAX_FACES: usize = 200_000_000;
/// Isotropic directions of a POD model or a radii query.
pub const MAX_DIRECTIONS: usize = 100_000;
/// Grains a population (scanned or generated) may hold in one run.
pub const MAX_GRAINS: usize = 100_000;
/// Largest coordinate magnitude of a vertex or point: the exact insphere predicate takes
/// fifth powers of coordinate differences and volumes third powers, which overflow f64 near
/// 1e61 and 1e102; 1e50 leaves the predicates exact and every derived quantity finite.
pub const MAX_COORDINATE: f64 = 1e50;
/// Smallest non-zero coordinate magnitude: below it products of coordinate differences in
/// the exact predicates underflow, the predicates lose exactness and the triangulations built
/// on them lose consistency (found by fuzzing: offsets of 1e-275 sent the Delaunay insertion
/// into unbounded recursion).
pub const MIN_COORDINATE: f64 = 1e-50;
/// Elements of any one array passed to the C ABI (2³¹, 16 GiB of doubles): a length above
/// it is refused before the pointer is read.
pub const MAX_ARRAY_ELEMENTS: usize = 2_147_483_648;

/// `Err` naming `what` when `n` exceeds `max`.
pub fn check(what: &str, n: usize, max: usize) -> Result<()> {
    if n > max {
        Err(GkError::InvalidArgument(format!(
            "{n} {what} exceed grainkit's limit of {max}"
        )))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_name_the_quantity_and_the_limit() {
        assert!(check("vertices", MAX_VERTICES, MAX_VERTICES).is_ok());
        let e = check("vertices", MAX_VERTICES + 1, MAX_VERTICES).unwrap_err();
        assert!(e
            .to_string()
            .contains("200000001 vertices exceed grainkit's limit of 200000000"));
    }
}
