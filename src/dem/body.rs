//! Rigid convex polyhedra for DEM: a validated convex, closed, outward mesh expressed in its
//! principal frame (centroid at the origin, axes along the principal axes of inertia, as
//! LMGC90's POLYR bodies are), with mass and principal inertia for a given density; and poses
//! (position + unit quaternion) that place it in the world.

use crate::error::{GkError, Result};
use crate::geometry::hull::convex_hull;
use crate::geometry::mass::{integrate, mass_properties};
use crate::mesh::validate::require_closed_oriented;
use crate::mesh::TriMesh;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Relative volume defect (1 − V/V_hull) above which a mesh is not convex.
pub const CONVEXITY_TOLERANCE: f64 = 1e-9;

/// A rigid convex polyhedron in its principal frame.
#[derive(Clone, Debug)]
pub struct Polyhedron {
    /// Vertices in the body frame (centroid at the origin, principal axes).
    pub vertices: Vec<Vector3<f64>>,
    pub faces: Vec<[u32; 3]>,
    pub volume: f64,
    pub mass: f64,
    /// Principal moments of inertia (ascending) about the body axes.
    pub inertia: Vector3<f64>,
    /// Radius of the sphere about the centroid that holds every vertex.
    pub radius: f64,
    /// Distinct outward face normals (unit, body frame): the separating-axis candidates.
    pub normals: Vec<Vector3<f64>>,
    /// The edges between faces that are not coplanar, with their two outward face normals
    /// (body frame): the edge–edge separating-axis candidates (Gauss-map arcs).
    pub edges: Vec<Edge>,
    /// Where the body frame sits in the input mesh's frame (its centroid and axes): the pose
    /// that puts the body back where the mesh was.
    pub initial_pose: Pose,
}

impl Polyhedron {
    /// A body from a closed, outward, convex mesh (checked: its volume must equal its hull's
    /// to 1e-9) with mass density `density` > 0.
    pub fn new(mesh: &TriMesh, density: f64) -> Result<Self> {
        if !(density.is_finite() && density > 0.0) {
            return Err(GkError::InvalidArgument(format!(
                "density {density} must be finite and > 0"
            )));
        }
        require_closed_oriented(mesh)?;
        let mp = mass_properties(mesh)?;
        if mp.volume <= 0.0 {
            return Err(GkError::InvalidMesh(format!(
                "volume {} ≤ 0: the mesh is inside out",
                mp.volume
            )));
        }
        let hull = convex_hull(mesh.vertices())?;
        let v_hull = integrate(&hull.mesh).volume;
        if 1.0 - mp.volume / v_hull > CONVEXITY_TOLERANCE {
            return Err(GkError::InvalidMesh(format!(
                "not convex: volume {} against its hull's {v_hull} (convexify it first)",
                mp.volume
            )));
        }
        let axes = mp.principal_axes.map(Vector3::from);
        let centroid = Vector3::from(mp.centroid);
        let vertices: Vec<Vector3<f64>> = mesh
            .vertices()
            .iter()
            .map(|&p| {
                let d = Vector3::from(p) - centroid;
                Vector3::new(axes[0].dot(&d), axes[1].dot(&d), axes[2].dot(&d))
            })
            .collect();
        let radius = vertices.iter().map(|p| p.norm()).fold(0.0, f64::max);
        let (normals, edges) = directions(&vertices, mesh.faces());
        Ok(Polyhedron {
            normals,
            edges,
            vertices,
            faces: mesh.faces().to_vec(),
            volume: mp.volume,
            mass: density * mp.volume,
            inertia: Vector3::from(mp.principal_moments.map(|m| density * m)),
            radius,
            initial_pose: Pose {
                position: centroid,
                orientation: from_rotation_rows(&mp.principal_axes).conjugate(),
            },
        })
    }

    /// The vertices placed by `pose`.
    pub fn world_vertices(&self, pose: &Pose) -> Vec<Vector3<f64>> {
        self.vertices.iter().map(|p| pose.apply(p)).collect()
    }
}

/// An edge of a convex polyhedron: its end vertices and the outward normals of its two faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    pub ends: [u32; 2],
    pub normals: [Vector3<f64>; 2],
}

/// `v / |v|` as `v · (1/|v|)`, or `v` unchanged when it is zero (the rounding the DEM has
/// always used; nalgebra's `normalize` divides).
pub fn unit(v: &Vector3<f64>) -> Vector3<f64> {
    let n = v.norm();
    if n > 0.0 {
        v * (1.0 / n)
    } else {
        *v
    }
}

/// An orthonormal pair spanning the plane normal to the unit vector `n` (u × v = n): the
/// kernel's [`crate::kernel::vector::plane_basis`] on nalgebra vectors.
pub fn plane_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (u, v) = crate::kernel::vector::plane_basis((*n).into());
    (u.into(), v.into())
}

/// 1 − cos of the angle under which two directions count as the same.
const PARALLEL: f64 = 1e-12;

/// The distinct unit face normals of a mesh, and its edges between non-coplanar faces.
fn directions(v: &[Vector3<f64>], faces: &[[u32; 3]]) -> (Vec<Vector3<f64>>, Vec<Edge>) {
    let mut normals: Vec<Vector3<f64>> = Vec::new();
    let mut face_normal = Vec::with_capacity(faces.len());
    for t in faces {
        let p = t.map(|i| v[i as usize]);
        let n = (p[1] - p[0]).cross(&(p[2] - p[0]));
        let n = if n.norm() > 0.0 {
            unit(&n)
        } else {
            Vector3::zeros()
        };
        if n.norm() > 0.0 && !normals.iter().any(|m| m.dot(&n) > 1.0 - PARALLEL) {
            normals.push(n);
        }
        face_normal.push(n);
    }
    // Each undirected edge meets two faces (the mesh is closed and manifold).
    let mut half: std::collections::HashMap<(u32, u32), usize> = Default::default();
    let mut edges = Vec::new();
    for (f, t) in faces.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if let Some(g) = half.remove(&(b, a)) {
                let (n0, n1) = (face_normal[g], face_normal[f]);
                if n0.dot(&n1) < 1.0 - PARALLEL && (v[a as usize] - v[b as usize]).norm() > 0.0 {
                    edges.push(Edge {
                        ends: [a, b],
                        normals: [n0, n1],
                    });
                }
            } else {
                half.insert((a, b), f);
            }
        }
    }
    (normals, edges)
}

/// q / |q|, the sum of squares taken in the order w, i, j, k.
///
/// This and the other rotation helpers below keep the arithmetic the DEM has always used, so
/// trajectories stay bit-identical: nalgebra's own `renormalize`, `from_axis_angle`,
/// `from_rotation_matrix` and `q * v` compute the same values with other roundings.
pub fn normalized(q: &Quaternion<f64>) -> UnitQuaternion<f64> {
    let n = (q.w * q.w + q.i * q.i + q.j * q.j + q.k * q.k).sqrt();
    UnitQuaternion::new_unchecked(Quaternion::new(q.w / n, q.i / n, q.j / n, q.k / n))
}

/// Rotation by `angle` (radians) about `axis` (any length; the identity for a zero axis).
pub fn axis_angle(axis: Vector3<f64>, angle: f64) -> UnitQuaternion<f64> {
    let n = axis.norm();
    let (s, c) = (0.5 * angle).sin_cos();
    let a = if n > 0.0 {
        axis * (s / n)
    } else {
        Vector3::zeros()
    };
    UnitQuaternion::new_unchecked(Quaternion::new(c, a.x, a.y, a.z))
}

/// The rotation whose matrix has these rows (a proper rotation, rows orthonormal).
pub fn from_rotation_rows(r: &[[f64; 3]; 3]) -> UnitQuaternion<f64> {
    // Shepperd's method on the largest diagonal combination.
    let t = r[0][0] + r[1][1] + r[2][2];
    let [w, x, y, z] = if t > 0.0 {
        let s = 0.5 / (t + 1.0).sqrt();
        [
            0.25 / s,
            (r[2][1] - r[1][2]) * s,
            (r[0][2] - r[2][0]) * s,
            (r[1][0] - r[0][1]) * s,
        ]
    } else if r[0][0] > r[1][1] && r[0][0] > r[2][2] {
        let s = 2.0 * (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt();
        [
            (r[2][1] - r[1][2]) / s,
            0.25 * s,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
        ]
    } else if r[1][1] > r[2][2] {
        let s = 2.0 * (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt();
        [
            (r[0][2] - r[2][0]) / s,
            (r[0][1] + r[1][0]) / s,
            0.25 * s,
            (r[1][2] + r[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt();
        [
            (r[1][0] - r[0][1]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            0.25 * s,
        ]
    };
    normalized(&Quaternion::new(w, x, y, z))
}

/// R(q) p, as p + w t + u × t with u = (x, y, z) and t = 2 u × p.
pub fn rotate(q: &UnitQuaternion<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    let u = q.imag();
    let t = u.cross(p) * 2.0;
    (p + t * q.w) + u.cross(&t)
}

/// Where a body is: x_world = position + R(orientation) x_body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        position: Vector3::new(0.0, 0.0, 0.0),
        orientation: UnitQuaternion::new_unchecked(Quaternion::new(1.0, 0.0, 0.0, 0.0)),
    };

    /// A pose from a position and a quaternion (w, x, y, z) of any non-zero length
    /// (normalised): an error for a non-finite value or a quaternion of length ≤ 1e-12.
    pub fn try_new(position: [f64; 3], quaternion: [f64; 4]) -> Result<Pose> {
        let q = quaternion;
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if !position.iter().chain(q.iter()).all(|x| x.is_finite()) || n.is_nan() || n <= 1e-12 {
            return Err(GkError::InvalidArgument(format!(
                "a pose needs a finite position and a non-zero finite quaternion, not \
                 {position:?}, {quaternion:?}"
            )));
        }
        Ok(Pose {
            position: position.into(),
            orientation: normalized(&Quaternion::new(q[0], q[1], q[2], q[3])),
        })
    }

    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.position + rotate(&self.orientation, p)
    }

    /// `other` after this pose: (self ∘ other)(p) = self(other(p)).
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose {
            position: self.apply(&other.position),
            orientation: normalized(
                &(self.orientation.quaternion() * other.orientation.quaternion()),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::scale;
    use crate::mesh::primitives::{cuboid, icosphere};

    #[test]
    fn a_pose_needs_a_finite_position_and_a_non_zero_quaternion() {
        let p = Pose::try_new([1.0, 2.0, 3.0], [2.0, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(p.orientation.quaternion().w, 1.0);
        assert_eq!(p.position, Vector3::new(1.0, 2.0, 3.0));
        for (x, q) in [
            ([0.0; 3], [0.0; 4]),
            ([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
            ([0.0; 3], [1.0, f64::INFINITY, 0.0, 0.0]),
        ] {
            assert!(Pose::try_new(x, q).is_err(), "{x:?} {q:?}");
        }
    }

    #[test]
    fn a_box_has_its_analytic_mass_and_inertia() {
        let (a, b, c) = (2.0, 1.0, 0.5);
        let m = cuboid(a, b, c);
        let p = Polyhedron::new(&m, 2500.0).unwrap();
        let mass = 2500.0 * a * b * c;
        assert!((p.mass - mass).abs() < 1e-9 * mass);
        // Ascending: about the longest axis the smallest moment, m(b² + c²)/12.
        let want = [
            mass * (b * b + c * c) / 12.0,
            mass * (a * a + c * c) / 12.0,
            mass * (a * a + b * b) / 12.0,
        ];
        for k in 0..3 {
            assert!(
                (p.inertia[k] - want[k]).abs() < 1e-9 * want[k],
                "{:?}",
                p.inertia
            );
        }
        let r = (a * a + b * b + c * c).sqrt() / 2.0;
        assert!((p.radius - r).abs() < 1e-12);
        // The initial pose puts the body back on the input mesh.
        for (q, w) in p.world_vertices(&p.initial_pose).iter().zip(m.vertices()) {
            assert!((q - Vector3::from(*w)).norm() < 1e-12);
        }
    }

    #[test]
    fn non_convex_and_bad_inputs_are_refused() {
        let mut m = icosphere(2, 1.0);
        let (mut v, f) = m.clone().into_parts();
        v[0] = scale(v[0], 0.5); // a dent
        m = TriMesh::new(v, f).unwrap();
        let e = Polyhedron::new(&m, 1.0).unwrap_err().to_string();
        assert!(e.contains("not convex"), "{e}");
        assert!(Polyhedron::new(&cuboid(1.0, 1.0, 1.0), 0.0).is_err());
        assert!(Polyhedron::new(&cuboid(1.0, 1.0, 1.0).flipped(), 1.0).is_err());
    }

    #[test]
    fn quaternions_rotate_and_compose() {
        let q = axis_angle(Vector3::z(), std::f64::consts::FRAC_PI_2);
        let p = rotate(&q, &Vector3::x());
        assert!((p - Vector3::y()).norm() < 1e-15);
        let r = axis_angle(Vector3::new(1.0, 2.0, 3.0), 0.7);
        let rows = {
            let c = |e: Vector3<f64>| rotate(&r, &e);
            let (x, y, z) = (c(Vector3::x()), c(Vector3::y()), c(Vector3::z()));
            [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]
        };
        let back = from_rotation_rows(&rows);
        let w = Vector3::new(0.3, -0.2, 0.9);
        assert!((rotate(&back, &w) - rotate(&r, &w)).norm() < 1e-14);
        // The same rotation as nalgebra's own (to round-off).
        assert!((r * w - rotate(&r, &w)).norm() < 1e-15);
        let nq = UnitQuaternion::from_axis_angle(
            &nalgebra::Unit::new_normalize(Vector3::new(1.0, 2.0, 3.0)),
            0.7,
        );
        assert!(r.angle_to(&nq) < 1e-7, "{}", r.angle_to(&nq));
        let a = Pose {
            position: Vector3::new(1.0, 2.0, 3.0),
            orientation: q,
        };
        let b = Pose {
            position: Vector3::new(-1.0, 0.5, 0.0),
            orientation: r,
        };
        let ab = a.compose(&b);
        assert!((ab.apply(&w) - a.apply(&b.apply(&w))).norm() < 1e-14);
        assert_eq!(Pose::IDENTITY.apply(&w), w);
    }
}
