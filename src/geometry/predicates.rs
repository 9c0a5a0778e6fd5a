//! Exact geometric predicates: thin wrappers over Shewchuk's adaptive-precision `orient2d` /
//! `orient3d` / `insphere` (the `robust` crate). The sign is exact for any finite f64 input;
//! the magnitude is only an approximation of the determinant.

use crate::mesh::Point3;
use robust::{Coord, Coord3D};

#[inline(always)]
fn c3(p: Point3) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Sign of the volume of tetrahedron `abcd` in the right-handed convention: positive when `d`
/// lies on the side of plane `abc` that the normal `(b-a)×(c-a)` points to ("above", i.e.
/// outside when `abc` is an outward counter-clockwise face). Exact.
#[inline]
pub fn orient3d(a: Point3, b: Point3, c: Point3, d: Point3) -> f64 {
    // Shewchuk's orient3d is positive when d is *below*; negate for the right-hand convention.
    -robust::orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Exact test: are `a`, `b`, `c` collinear (or coincident)?
pub fn collinear(a: Point3, b: Point3, c: Point3) -> bool {
    // Collinear in 3D iff all three coordinate-plane projections are collinear.
    (0..3).all(|k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = |q: Point3| Coord { x: q[i], y: q[j] };
        robust::orient2d(p(a), p(b), p(c)) == 0.0
    })
}

/// Exact insphere test: positive when `e` lies inside the sphere through `a, b, c, d`, where
/// `abcd` is positively oriented in the [`orient3d`] convention.
#[inline]
pub fn insphere(a: Point3, b: Point3, c: Point3, d: Point3, e: Point3) -> f64 {
    // robust::insphere expects orient3d(a,b,c,d) > 0 in Shewchuk's sense, the opposite of ours.
    robust::insphere(c3(a), c3(c), c3(b), c3(d), c3(e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orient3d_right_handed() {
        let (a, b, c) = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(orient3d(a, b, c, [0.0, 0.0, 1.0]) > 0.0);
        assert!(orient3d(a, b, c, [0.3, 0.3, -1e-300]) < 0.0);
        assert_eq!(orient3d(a, b, c, [5.0, -7.0, 0.0]), 0.0);
    }

    #[test]
    fn orient3d_exact_near_degenerate() {
        // One subnormal ulp above a plane far from the origin: naive f64 evaluation of the
        // determinant rounds this to 0, the adaptive predicate must not.
        let z = f64::from_bits(1);
        let (a, b, c) = ([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(orient3d(a, b, c, [1e10, 1e10, z]) > 0.0);
        assert!(orient3d(a, b, c, [1e10, 1e10, -z]) < 0.0);
        // Four points on the tilted plane x + y + z = 3 with exactly representable coordinates.
        let p = [
            [3.0, 0.0, 0.0],
            [0.0, 3.0, 0.0],
            [0.0, 0.0, 3.0],
            [0.5, 1.25, 1.25],
        ];
        assert_eq!(orient3d(p[0], p[1], p[2], p[3]), 0.0);
    }

    #[test]
    fn collinear_exact() {
        assert!(collinear([0.0; 3], [1.0, 1.0, 1.0], [3.0, 3.0, 3.0]));
        assert!(!collinear(
            [0.0; 3],
            [1.0, 1.0, 1.0],
            [3.0, 3.0, 3.0 + 1e-15]
        ));
        assert!(collinear([1.0; 3], [1.0; 3], [1.0; 3]));
    }

    #[test]
    fn insphere_sign() {
        let (a, b, c, d) = (
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        );
        assert!(orient3d(a, b, c, d) > 0.0);
        assert!(insphere(a, b, c, d, [0.25, 0.25, 0.25]) > 0.0);
        assert!(insphere(a, b, c, d, [2.0, 2.0, 2.0]) < 0.0);
        assert_eq!(insphere(a, b, c, d, [1.0, 1.0, 0.0]), 0.0);
    }
}
