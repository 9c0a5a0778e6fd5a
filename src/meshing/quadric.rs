//! Garland–Heckbert error quadrics (Garland & Heckbert 1997): the squared distance to a set
//! of planes, Q(x) = xᵀA x + 2 bᵀx + c with A symmetric 3 × 3, stored as 10 numbers, and the
//! point that minimises it as vcglib places a collapse (MeshLab's quadric edge collapse):
//! A x = −b by Gaussian elimination with partial pivoting, singular when a pivot falls below
//! 10⁻³ of A's largest diagonal entry, and then the best of the edge's midpoint and its two
//! ends (flat and ridge regions keep a point of the edge instead of a far-away spike).

use crate::mesh::Point3;

/// A pivot below this fraction of A's largest diagonal entry makes A singular (vcglib's
/// `Gauss33`).
const PIVOT: f64 = 1e-3;

/// An error quadric. `Default` is the zero quadric.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quadric {
    /// a00 a01 a02 a11 a12 a22.
    pub a: [f64; 6],
    pub b: [f64; 3],
    pub c: f64,
}

impl Quadric {
    /// The squared distance to the plane n·x = d, scaled by |n|² (an unnormalised `n`
    /// weights the plane).
    pub fn plane(n: Point3, d: f64) -> Self {
        Quadric {
            a: [
                n[0] * n[0],
                n[0] * n[1],
                n[0] * n[2],
                n[1] * n[1],
                n[1] * n[2],
                n[2] * n[2],
            ],
            b: [-d * n[0], -d * n[1], -d * n[2]],
            c: d * d,
        }
    }

    pub fn add(&mut self, o: &Quadric) {
        for i in 0..6 {
            self.a[i] += o.a[i];
        }
        for i in 0..3 {
            self.b[i] += o.b[i];
        }
        self.c += o.c;
    }

    pub fn sum(&self, o: &Quadric) -> Quadric {
        let mut q = *self;
        q.add(o);
        q
    }

    pub fn scaled(&self, s: f64) -> Quadric {
        Quadric {
            a: self.a.map(|v| v * s),
            b: self.b.map(|v| v * s),
            c: self.c * s,
        }
    }

    fn matrix(&self) -> [[f64; 3]; 3] {
        let a = &self.a;
        [[a[0], a[1], a[2]], [a[1], a[3], a[4]], [a[2], a[4], a[5]]]
    }

    /// Q(x).
    pub fn eval(&self, x: Point3) -> f64 {
        let a = &self.a;
        let ax = [
            a[0] * x[0] + a[1] * x[1] + a[2] * x[2],
            a[1] * x[0] + a[3] * x[1] + a[4] * x[2],
            a[2] * x[0] + a[4] * x[1] + a[5] * x[2],
        ];
        let xax = ax[0] * x[0] + ax[1] * x[1] + ax[2] * x[2];
        let bx = self.b[0] * x[0] + self.b[1] * x[1] + self.b[2] * x[2];
        (xax + 2.0 * bx + self.c).max(0.0)
    }

    /// The minimiser of Q, A⁻¹(−b), or `None` when A is singular (a pivot below 10⁻³ of its
    /// largest diagonal entry).
    pub fn minimum(&self) -> Option<Point3> {
        let a = self.matrix();
        let mut m = [
            [a[0][0], a[0][1], a[0][2], -self.b[0]],
            [a[1][0], a[1][1], a[1][2], -self.b[1]],
            [a[2][0], a[2][1], a[2][2], -self.b[2]],
        ];
        let eps = PIVOT * a[0][0].abs().max(a[1][1].abs()).max(a[2][2].abs());
        if !eps.is_finite() {
            return None;
        }
        for i in 0..3 {
            let p = (i..3)
                .max_by(|&x, &y| m[x][i].abs().total_cmp(&m[y][i].abs()))
                .unwrap_or(i);
            // Also catches eps = 0 (the zero quadric) and NaN pivots.
            if !(m[p][i].abs() >= eps && m[p][i] != 0.0) {
                return None;
            }
            m.swap(i, p);
            for k in i + 1..3 {
                let f = m[k][i] / m[i][i];
                for j in i..4 {
                    m[k][j] -= f * m[i][j];
                }
            }
        }
        let mut x = [0.0; 3];
        for i in (0..3).rev() {
            let t: f64 = (i + 1..3).map(|j| m[i][j] * x[j]).sum();
            x[i] = (m[i][3] - t) / m[i][i];
        }
        x.iter().all(|c| c.is_finite()).then_some(x)
    }

    /// Where a collapse of the edge (`a`, `b`) puts its vertex: [`Quadric::minimum`], or when
    /// A is singular the best of the midpoint, `a` and `b` (the midpoint unless an end is
    /// strictly better).
    pub fn placement(&self, a: Point3, b: Point3) -> Point3 {
        if let Some(x) = self.minimum() {
            return x;
        }
        let mid = [
            0.5 * (a[0] + b[0]),
            0.5 * (a[1] + b[1]),
            0.5 * (a[2] + b[2]),
        ];
        let (qm, qa, qb) = (self.eval(mid), self.eval(a), self.eval(b));
        if qb < qm && qb < qa {
            b
        } else if qa < qm {
            a
        } else {
            mid
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Point3, b: Point3, tol: f64) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
    }

    #[test]
    fn three_planes_meet_at_their_corner() {
        let mut q = Quadric::plane([1.0, 0.0, 0.0], 2.0);
        q.add(&Quadric::plane([0.0, 2.0, 0.0], -6.0)); // y = −3
        q.add(&Quadric::plane([0.0, 0.0, 1.0], 0.5));
        let x = q.minimum().unwrap();
        assert!(close(x, [2.0, -3.0, 0.5], 1e-12), "{x:?}");
        assert_eq!(q.placement([9.0; 3], [7.0; 3]), x);
        assert!(q.eval(x) < 1e-20);
        // Squared distance, weighted by |n|².
        assert!((q.eval([3.0, -3.0, 0.5]) - 1.0).abs() < 1e-12);
        assert!((q.eval([2.0, -2.0, 0.5]) - 4.0).abs() < 1e-12);
        // A corner of tilted planes needs the row swaps: (1, 1, 0)·x = 2, (0, 1, 1)·x = 3,
        // (1, 0, 1)·x = 1 meet at (0, 2, 1).
        let mut q = Quadric::plane([0.0, 1.0, 1.0], 3.0);
        q.add(&Quadric::plane([1.0, 1.0, 0.0], 2.0));
        q.add(&Quadric::plane([1.0, 0.0, 1.0], 1.0));
        assert!(close(q.minimum().unwrap(), [0.0, 2.0, 1.0], 1e-12));
    }

    #[test]
    fn a_flat_or_ridge_quadric_places_on_the_edge() {
        // One plane x + y = 1 (rank 1) and two planes x = 1, y = 2 (rank 2): singular, so the
        // vertex goes to the midpoint, or to an end when it is strictly closer to the planes.
        let q = Quadric::plane([1.0, 1.0, 0.0], 1.0).scaled(3.0);
        assert_eq!(q.minimum(), None);
        assert_eq!(
            q.placement([0.0, 1.0, 0.0], [1.0, 0.0, 4.0]),
            [0.5, 0.5, 2.0]
        );
        assert_eq!(
            q.placement([0.0, 1.0, 0.0], [5.0, 0.0, 0.0]),
            [0.0, 1.0, 0.0]
        );
        assert_eq!(
            q.placement([5.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            [0.0, 1.0, 0.0]
        );
        let mut q = Quadric::plane([1.0, 0.0, 0.0], 1.0);
        q.add(&Quadric::plane([0.0, 1.0, 0.0], 2.0));
        assert_eq!(q.minimum(), None);
        assert_eq!(
            q.placement([1.0, 2.0, 0.0], [1.0, 2.0, 4.0]),
            [1.0, 2.0, 2.0]
        );
        // A nearly flat pair (normals 10⁻⁴ apart) is singular too: no spike along the ridge.
        let mut q = Quadric::plane([0.0, 0.0, 1.0], 0.0);
        q.add(&Quadric::plane([1e-4, 0.0, 1.0], 0.0));
        assert_eq!(q.minimum(), None);
    }

    #[test]
    fn the_zero_quadric_keeps_the_midpoint() {
        let q = Quadric::default();
        assert_eq!(q.minimum(), None);
        assert_eq!(
            q.placement([1.0, 2.0, 3.0], [3.0, 2.0, 1.0]),
            [2.0, 2.0, 2.0]
        );
        assert_eq!(q.eval([1.0, 2.0, 3.0]), 0.0);
    }
}
