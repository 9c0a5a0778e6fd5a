//! Exact mass properties of a closed, outward-oriented triangle mesh (unit density): volume,
//! surface area, centroid, inertia tensor about the centroid, principal moments and axes.
//!
//! The solid is decomposed into signed tetrahedra (r, a, b, c) from a reference point r, and
//! each tetrahedron's moments are integrated in closed form: for a linear form s = u·x,
//! ∫_T s^k dV = k! 3! V / (k+3)! · h_k(s_0..s_3), h_k the complete homogeneous symmetric
//! polynomial (so the second moments are V/20 (Σ v_i v_iᵀ + (Σ v_i)(Σ v_i)ᵀ), Tonon 2004).
//! Sums run over fixed-size chunks in parallel and are added in chunk order, so results do not
//! depend on the number of threads.
//!
//! Principal frame (docs/design.md §2): moments ascending, so axis 0 is the direction of largest
//! extent; the signs of axes 0 and 1 make the third central moment ∫ (u·(x − c))³ dV positive
//! (for a shape symmetric along an axis, the largest component of the axis is made positive
//! instead) and axis 2 = axis 0 × axis 1, so the frame is a proper rotation.

use crate::error::Result;
use crate::kernel::vector::{add, cross, dot, norm, scale, sub};
use crate::mesh::validate::require_closed_oriented;
use crate::mesh::{Point3, TriMesh};
use rayon::prelude::*;

const CHUNK: usize = 8192;

/// Mass properties of a closed mesh at unit density.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MassProperties {
    pub volume: f64,
    pub area: f64,
    pub centroid: Point3,
    /// Inertia tensor about the centroid: I = tr(C)·Id − C, C = ∫ (x−c)(x−c)ᵀ dV.
    pub inertia: [[f64; 3]; 3],
    /// Principal moments of inertia, ascending.
    pub principal_moments: [f64; 3],
    /// `principal_axes[i]` is the unit axis of `principal_moments[i]`; the rows form a proper
    /// rotation matrix (world → principal frame).
    pub principal_axes: [[f64; 3]; 3],
}

/// Raw integrals relative to a reference point: volume, first moments and second moments.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    pub reference: Point3,
    pub volume: f64,
    pub area: f64,
    /// ∫ (x − r) dV
    pub first: Point3,
    /// ∫ (x − r)(x − r)ᵀ dV, upper triangle [xx, yy, zz, xy, yz, zx]
    pub second: [f64; 6],
}

impl Moments {
    fn merge(mut self, o: &Moments) -> Moments {
        self.volume += o.volume;
        self.area += o.area;
        self.first = add(self.first, o.first);
        for k in 0..6 {
            self.second[k] += o.second[k];
        }
        self
    }
}

/// Integrates the moments of the solid bounded by `mesh` without checking that it is closed
/// and oriented (the caller's responsibility: use [`mass_properties`] otherwise).
pub fn integrate(mesh: &TriMesh) -> Moments {
    let v = mesh.vertices();
    let reference = reference_point(v);
    let chunk_sum = |faces: &[[u32; 3]]| {
        let mut m = Moments::default();
        for t in faces {
            let a = sub(v[t[0] as usize], reference);
            let b = sub(v[t[1] as usize], reference);
            let c = sub(v[t[2] as usize], reference);
            let d6 = dot(a, cross(b, c)); // 6 × signed tetrahedron volume
            let s = add(add(a, b), c);
            m.volume += d6;
            m.first = add(m.first, scale(s, d6));
            let w = d6;
            m.second[0] += w * (a[0] * a[0] + b[0] * b[0] + c[0] * c[0] + s[0] * s[0]);
            m.second[1] += w * (a[1] * a[1] + b[1] * b[1] + c[1] * c[1] + s[1] * s[1]);
            m.second[2] += w * (a[2] * a[2] + b[2] * b[2] + c[2] * c[2] + s[2] * s[2]);
            m.second[3] += w * (a[0] * a[1] + b[0] * b[1] + c[0] * c[1] + s[0] * s[1]);
            m.second[4] += w * (a[1] * a[2] + b[1] * b[2] + c[1] * c[2] + s[1] * s[2]);
            m.second[5] += w * (a[2] * a[0] + b[2] * b[0] + c[2] * c[0] + s[2] * s[0]);
            m.area += norm(cross(sub(b, a), sub(c, a)));
        }
        m
    };
    let parts: Vec<Moments> = mesh.faces().par_chunks(CHUNK).map(chunk_sum).collect();
    let mut m = parts.iter().fold(Moments::default(), |acc, p| acc.merge(p));
    m.reference = reference;
    // Scale the accumulated sums: V = Σd6/6, ∫x = Σ d6 s / 24, ∫xxᵀ = Σ d6 (...) / 120.
    m.volume /= 6.0;
    m.first = scale(m.first, 1.0 / 24.0);
    for k in 0..6 {
        m.second[k] /= 120.0;
    }
    m.area /= 2.0;
    m
}

/// The reference point of the decomposition: the bounding-box centre, so that the sums do not
/// cancel catastrophically for meshes far from the origin.
fn reference_point(v: &[Point3]) -> Point3 {
    crate::mesh::bounding_box(v).map_or([0.0; 3], |(lo, hi)| scale(add(lo, hi), 0.5))
}

/// Mass properties of a closed, outward-oriented 2-manifold (checked: an open, non-manifold,
/// inconsistently oriented or inverted mesh is an [`crate::GkError::InvalidMesh`]).
pub fn mass_properties(mesh: &TriMesh) -> Result<MassProperties> {
    require_closed_oriented(mesh)?;
    Ok(from_moments(mesh, &integrate(mesh)))
}

/// Completes [`Moments`] into centroid, inertia and principal frame. `mesh` is needed again
/// only for the third moments that fix the axis signs.
pub fn from_moments(mesh: &TriMesh, m: &Moments) -> MassProperties {
    let vol = m.volume;
    let cr = scale(m.first, 1.0 / vol); // centroid relative to the reference
    let centroid = add(m.reference, cr);
    let s = m.second;
    // Central second moments C = ∫xxᵀ − V c cᵀ.
    let cxx = s[0] - vol * cr[0] * cr[0];
    let cyy = s[1] - vol * cr[1] * cr[1];
    let czz = s[2] - vol * cr[2] * cr[2];
    let cxy = s[3] - vol * cr[0] * cr[1];
    let cyz = s[4] - vol * cr[1] * cr[2];
    let czx = s[5] - vol * cr[2] * cr[0];
    let tr = cxx + cyy + czz;
    let inertia = [
        [tr - cxx, -cxy, -czx],
        [-cxy, tr - cyy, -cyz],
        [-czx, -cyz, tr - czz],
    ];
    let (principal_moments, mut axes) = sym_eigen_ascending(&inertia);
    // Signs: positive skewness along axes 0 and 1, then a right-handed axis 2.
    let skew = third_moments(mesh, centroid, &axes[..2]);
    let scale_len = (tr / vol).max(0.0).sqrt(); // radius of gyration
    for k in 0..2 {
        let symmetric = skew[k].abs() <= 1e-9 * vol * scale_len.powi(3);
        let negative = if symmetric {
            let big = (0..3)
                .max_by(|&i, &j| axes[k][i].abs().total_cmp(&axes[k][j].abs()))
                .unwrap();
            axes[k][big] < 0.0
        } else {
            skew[k] < 0.0
        };
        if negative {
            axes[k] = scale(axes[k], -1.0);
        }
    }
    axes[2] = cross(axes[0], axes[1]);
    MassProperties {
        volume: vol,
        area: m.area,
        centroid,
        inertia,
        principal_moments,
        principal_axes: axes,
    }
}

/// ∫ (u·(x − c))³ dV for each axis u, by the tetrahedron formula V/20 · h_3.
fn third_moments(mesh: &TriMesh, c: Point3, axes: &[[f64; 3]]) -> Vec<f64> {
    let v = mesh.vertices();
    let n = axes.len();
    let parts: Vec<Vec<f64>> = mesh
        .faces()
        .par_chunks(CHUNK)
        .map(|faces| {
            let mut acc = vec![0.0; n];
            for t in faces {
                let p = [0, 1, 2].map(|k| sub(v[t[k] as usize], c));
                let d6 = dot(p[0], cross(p[1], p[2]));
                for (k, u) in axes.iter().enumerate() {
                    // Tetrahedron (c, p0, p1, p2): s_0 = 0.
                    let s = [dot(*u, p[0]), dot(*u, p[1]), dot(*u, p[2])];
                    let p1 = s[0] + s[1] + s[2];
                    let p2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
                    let p3 = s[0] * s[0] * s[0] + s[1] * s[1] * s[1] + s[2] * s[2] * s[2];
                    let h3 = (p1 * p1 * p1 + 3.0 * p1 * p2 + 2.0 * p3) / 6.0;
                    acc[k] += d6 * h3;
                }
            }
            acc
        })
        .collect();
    let mut out = vec![0.0; n];
    for p in &parts {
        for k in 0..n {
            out[k] += p[k];
        }
    }
    // V/20 with V = d6/6.
    out.iter().map(|x| x / 120.0).collect()
}

/// Eigen-decomposition of a symmetric 3×3 matrix: eigenvalues ascending and unit eigenvectors
/// (as rows).
pub fn sym_eigen_ascending(m: &[[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mat = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    let eig = nalgebra::SymmetricEigen::new(mat);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let values = idx.map(|i| eig.eigenvalues[i]);
    let vectors = idx.map(|i| {
        let c = eig.eigenvectors.column(i);
        [c[0], c[1], c[2]]
    });
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::*;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    fn translated(m: &TriMesh, d: Point3) -> TriMesh {
        let (v, f) = m.clone().into_parts();
        TriMesh::new(v.into_iter().map(|p| add(p, d)).collect(), f).unwrap()
    }

    #[test]
    fn unit_cube_mass() {
        let mp = mass_properties(&crate::mesh::primitives::unit_cube()).unwrap();
        assert_relative_eq!(mp.volume, 1.0, epsilon = 1e-15);
        assert_relative_eq!(mp.area, 6.0, epsilon = 1e-15);
        for k in 0..3 {
            assert_relative_eq!(mp.centroid[k], 0.5, epsilon = 1e-15);
            for j in 0..3 {
                let want = if j == k { 1.0 / 6.0 } else { 0.0 };
                assert_relative_eq!(mp.inertia[k][j], want, epsilon = 1e-15);
            }
        }
    }

    #[test]
    fn box_far_from_origin() {
        let (a, b, c) = (3.0, 2.0, 0.5);
        let m = translated(&cuboid(a, b, c), [1e6, -2e6, 3e5]);
        let mp = mass_properties(&m).unwrap();
        let v = a * b * c;
        assert_relative_eq!(mp.volume, v, max_relative = 1e-12);
        assert_relative_eq!(mp.area, 2.0 * (a * b + b * c + c * a), max_relative = 1e-12);
        let want = [
            v * (b * b + c * c) / 12.0,
            v * (a * a + c * c) / 12.0,
            v * (a * a + b * b) / 12.0,
        ];
        for k in 0..3 {
            assert_relative_eq!(mp.inertia[k][k], want[k], max_relative = 1e-9);
        }
        // Ascending moments: smallest about x (the longest side).
        assert_relative_eq!(mp.principal_moments[0], want[0], max_relative = 1e-9);
        assert_relative_eq!(mp.principal_axes[0][0].abs(), 1.0, max_relative = 1e-9);
        assert_relative_eq!(mp.principal_axes[2][2].abs(), 1.0, max_relative = 1e-9);
    }

    #[test]
    fn regular_tetrahedron_mass() {
        let e: f64 = 2.0;
        let mp = mass_properties(&regular_tetrahedron(e)).unwrap();
        let v = e.powi(3) / (6.0 * 2f64.sqrt());
        assert_relative_eq!(mp.volume, v, max_relative = 1e-14);
        assert_relative_eq!(mp.area, 3f64.sqrt() * e * e, max_relative = 1e-14);
        // Isotropic inertia: I = m e² / 20 about any axis through the centroid.
        for k in 0..3 {
            assert_relative_eq!(
                mp.principal_moments[k],
                v * e * e / 20.0,
                max_relative = 1e-12
            );
            assert!(mp.centroid[k].abs() < 1e-15);
        }
    }

    #[test]
    fn sphere_converges() {
        let mut last_err = f64::INFINITY;
        for levels in 2..=6 {
            let mp = mass_properties(&icosphere(levels, 2.0)).unwrap();
            let err_v = (mp.volume / (4.0 / 3.0 * PI * 8.0) - 1.0).abs();
            let err_a = (mp.area / (4.0 * PI * 4.0) - 1.0).abs();
            let err_i = (mp.principal_moments[2] / (0.4 * 4.0 / 3.0 * PI * 32.0) - 1.0).abs();
            assert!(
                err_v < last_err / 3.0,
                "volume error must fall ~4× per level"
            );
            assert!(err_a < 4.0 * err_v && err_i < 4.0 * err_v);
            last_err = err_v;
        }
        assert!(last_err < 2e-4);
    }

    #[test]
    fn ellipsoid_converges() {
        let (a, b, c) = (3.0, 2.0, 1.0);
        let mp = mass_properties(&ellipsoid(7, a, b, c)).unwrap();
        let v = 4.0 / 3.0 * PI * a * b * c;
        assert_relative_eq!(mp.volume, v, max_relative = 1e-4);
        assert_relative_eq!(mp.area, ellipsoid_area(a, b, c), max_relative = 1e-4);
        let want = [
            v * (b * b + c * c) / 5.0,
            v * (a * a + c * c) / 5.0,
            v * (a * a + b * b) / 5.0,
        ];
        for k in 0..3 {
            assert_relative_eq!(mp.principal_moments[k], want[k], max_relative = 2e-4);
            assert_relative_eq!(mp.principal_axes[k][k].abs(), 1.0, max_relative = 1e-9);
        }
    }

    #[test]
    fn frame_sign_convention_is_pose_invariant() {
        // A skewed solid (an irregular tetrahedron), rotated arbitrarily. Its principal
        // axes, mapped back by the rotation, must be the same signed axes.
        let v = vec![
            [0.0, 0.0, 0.0],
            [4.0, 0.0, 0.0],
            [0.0, 2.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        let base = TriMesh::new(v, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap();
        let mp0 = mass_properties(&base).unwrap();
        let r = rotation([0.3, -1.1, 0.7]);
        let (v, f) = base.clone().into_parts();
        let rot = TriMesh::new(v.iter().map(|&p| mat_vec(&r, p)).collect(), f).unwrap();
        let mp1 = mass_properties(&rot).unwrap();
        for k in 0..3 {
            let mapped = mat_vec(&r, mp0.principal_axes[k]);
            for j in 0..3 {
                assert_relative_eq!(mapped[j], mp1.principal_axes[k][j], epsilon = 1e-9);
            }
        }
        let ax = mp1.principal_axes;
        assert_relative_eq!(dot(cross(ax[0], ax[1]), ax[2]), 1.0, epsilon = 1e-12);
    }

    fn rotation(w: Point3) -> [[f64; 3]; 3] {
        let r = nalgebra::Rotation3::new(nalgebra::Vector3::new(w[0], w[1], w[2]));
        let m = r.matrix();
        [
            [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
            [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
            [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
        ]
    }

    fn mat_vec(m: &[[f64; 3]; 3], p: Point3) -> Point3 {
        [dot(m[0], p), dot(m[1], p), dot(m[2], p)]
    }

    #[test]
    fn open_mesh_is_rejected() {
        let (v, mut f) = unit_cube().into_parts();
        f.pop();
        let err = mass_properties(&TriMesh::new(v, f).unwrap()).unwrap_err();
        assert!(
            err.to_string().contains("not closed (3 boundary edges)"),
            "{err}"
        );
        let err = mass_properties(&unit_cube().flipped()).unwrap_err();
        assert!(err.to_string().contains("non-positive volume"), "{err}");
    }
}
