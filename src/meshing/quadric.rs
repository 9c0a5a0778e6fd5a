//! Garland–Heckbert error quadrics (Garland & Heckbert 1997): the squared distance to a set
//! of planes, Q(x) = xᵀA x + 2 bᵀx + c with A symmetric 3 × 3, stored as 10 numbers, and the
//! point that minimises it, regularised about a reference point so that directions in which A
//! is (nearly) singular keep the reference coordinate: flat and ridge regions give a point on
//! the edge instead of a far-away spike.

use crate::mesh::Point3;

/// μ/trace A of the regularised solve.
const REGULARISATION: f64 = 1e-6;
/// det A / Π‖columns‖ above which A is solved exactly (1 for an orthogonal A).
const WELL_CONDITIONED: f64 = 1e-3;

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

    /// The minimiser of Q near `reference`: A⁻¹(−b) when A is well conditioned, else
    /// x = r + (A + μI)⁻¹(−b − A r) with μ = 10⁻⁶ trace A, so directions in which A is
    /// (nearly) flat keep the reference coordinate, as a truncated eigen-solve (Lindstrom
    /// 2000) would, at the price of a 3 × 3 solve.
    pub fn minimum_near(&self, reference: Point3) -> Point3 {
        let mut m = self.matrix();
        let r = reference;
        // Residual g = −(A r + b): the descent direction at the reference.
        let g = [
            -(m[0][0] * r[0] + m[0][1] * r[1] + m[0][2] * r[2] + self.b[0]),
            -(m[1][0] * r[0] + m[1][1] * r[1] + m[1][2] * r[2] + self.b[1]),
            -(m[2][0] * r[0] + m[2][1] * r[1] + m[2][2] * r[2] + self.b[2]),
        ];
        if let Some(x) = solve(&m, g, WELL_CONDITIONED) {
            return [r[0] + x[0], r[1] + x[1], r[2] + x[2]];
        }
        let mu = REGULARISATION * (m[0][0] + m[1][1] + m[2][2]);
        if mu.is_nan() || mu <= 0.0 || !mu.is_finite() {
            return r;
        }
        for (i, row) in m.iter_mut().enumerate() {
            row[i] += mu;
        }
        match solve(&m, g, 0.0) {
            Some(x) => [r[0] + x[0], r[1] + x[1], r[2] + x[2]],
            None => r,
        }
    }
}

/// A⁻¹ g by Cramer's rule (A symmetric positive semi-definite), `None` unless det A exceeds
/// `conditioning` times the product of A's column norms.
fn solve(m: &[[f64; 3]; 3], g: Point3, conditioning: f64) -> Option<Point3> {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    let col = |j: usize| (m[0][j] * m[0][j] + m[1][j] * m[1][j] + m[2][j] * m[2][j]).sqrt();
    if det.is_nan() || det <= conditioning * col(0) * col(1) * col(2) || !det.is_finite() {
        return None;
    }
    let inv = [
        [
            c00,
            m[0][2] * m[2][1] - m[0][1] * m[2][2],
            m[0][1] * m[1][2] - m[0][2] * m[1][1],
        ],
        [
            c01,
            m[0][0] * m[2][2] - m[0][2] * m[2][0],
            m[0][2] * m[1][0] - m[0][0] * m[1][2],
        ],
        [
            c02,
            m[0][1] * m[2][0] - m[0][0] * m[2][1],
            m[0][0] * m[1][1] - m[0][1] * m[1][0],
        ],
    ];
    let mut x = [0.0; 3];
    for i in 0..3 {
        x[i] = (inv[i][0] * g[0] + inv[i][1] * g[1] + inv[i][2] * g[2]) / det;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Point3, b: Point3, tol: f64) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
    }

    /// |x − want| ≤ bias·|reference − want| (to 1 %), and x strictly between.
    fn within_bias(x: Point3, reference: Point3, want: Point3, bias: f64) {
        let d = |a: Point3, b: Point3| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
        let (err, span) = (d(x, want), d(reference, want));
        assert!(
            err <= 1.01 * bias * span && err > 0.5 * bias * span,
            "{x:?}: {err}"
        );
    }

    #[test]
    fn three_planes_meet_at_their_corner() {
        let mut q = Quadric::plane([1.0, 0.0, 0.0], 2.0);
        q.add(&Quadric::plane([0.0, 2.0, 0.0], -6.0)); // y = −3
        q.add(&Quadric::plane([0.0, 0.0, 1.0], 0.5));
        let x = q.minimum_near([10.0, 10.0, 10.0]);
        assert!(close(x, [2.0, -3.0, 0.5], 1e-12), "{x:?}");
        assert!(q.eval(x) < 1e-20);
        // Squared distance, weighted by |n|².
        assert!((q.eval([3.0, -3.0, 0.5]) - 1.0).abs() < 1e-12);
        assert!((q.eval([2.0, -2.0, 0.5]) - 4.0).abs() < 1e-12);
    }

    #[test]
    fn a_single_plane_projects_the_reference() {
        let n = [1.0, 1.0, 0.0];
        let q = Quadric::plane(n, 1.0).scaled(3.0);
        let x = q.minimum_near([5.0, 0.0, 7.0]);
        // Foot of the perpendicular from (5, 0, 7) on x + y = 1: (3, −2, 7), short of it by
        // the regularisation's μ/(λ + μ) of the way (λ = 6, μ = 10⁻⁶ trace = 6·10⁻⁶).
        within_bias(x, [5.0, 0.0, 7.0], [3.0, -2.0, 7.0], 6e-6 / 6.0);
    }

    #[test]
    fn two_planes_give_the_point_of_their_line_nearest_the_reference() {
        let mut q = Quadric::plane([1.0, 0.0, 0.0], 1.0);
        q.add(&Quadric::plane([0.0, 1.0, 0.0], 2.0));
        let x = q.minimum_near([0.0, 0.0, 4.0]);
        // λ = 1 on both constrained axes, μ = 2·10⁻⁶.
        within_bias(x, [0.0, 0.0, 4.0], [1.0, 2.0, 4.0], 2e-6);
    }

    #[test]
    fn the_zero_quadric_keeps_the_reference() {
        let q = Quadric::default();
        assert_eq!(q.minimum_near([1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
        assert_eq!(q.eval([1.0, 2.0, 3.0]), 0.0);
    }
}
