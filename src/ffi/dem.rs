//! Rigid convex polyhedra and their contact detection across the C boundary
//! (`gk_polyhedron`, `gk_contact_polyhedra`, `gk_contact_plane`): usable by other DEM codes
//! on their own.

use super::mesh::gk_mesh;
use super::panic::{boundary, deref, free_handle, new_handle, put};
use super::status::{gk_status, invalid, FfiError};
use crate::dem::body::{Polyhedron, Pose, Quaternion};
use crate::dem::contact::{contact, contact_plane, Contact, ContactClass, Placed};

/// No contact within the alert distance.
pub const GK_CONTACT_NONE: u32 = 0;
/// One contact point (vertex–face, edge–edge): LMGC90's simple contact.
pub const GK_CONTACT_SIMPLE: u32 = 1;
/// Two points (edge–face): a double contact.
pub const GK_CONTACT_DOUBLE: u32 = 2;
/// Three or four points (face–face): a triple contact.
pub const GK_CONTACT_TRIPLE: u32 = 3;

/// A rigid convex polyhedron in its principal frame (opaque; `gk_polyhedron_free`).
#[allow(non_camel_case_types)]
pub struct gk_polyhedron {
    pub(crate) inner: Polyhedron,
}

/// Where a body is: x_world = position + R(orientation) x_body, orientation a unit
/// quaternion (w, x, y, z) (normalised on use).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_pose {
    pub position: [f64; 3],
    pub orientation: [f64; 4],
}

/// Mass properties of a `gk_polyhedron`, and the pose that puts its body frame back on the
/// mesh it was made from.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_polyhedron_info {
    pub volume: f64,
    pub mass: f64,
    /// Principal moments of inertia (ascending) about the body axes.
    pub inertia: [f64; 3],
    /// Bounding-sphere radius about the centroid.
    pub radius: f64,
    pub initial_position: [f64; 3],
    pub initial_orientation: [f64; 4],
}

/// A contact: `contact_class` is `GK_CONTACT_NONE` (the rest unset) or the class of its
/// `point_count` (1–4) points, stored as xyz triples in `points`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_contact {
    pub contact_class: u32,
    /// Distance between the two support planes along `normal` (< 0: interpenetration).
    pub gap: f64,
    /// Unit normal from the first body (or the plane) to the second.
    pub normal: [f64; 3],
    pub point_count: usize,
    pub points: [f64; 12],
}

impl From<Option<Contact>> for gk_contact {
    fn from(c: Option<Contact>) -> Self {
        let Some(c) = c else {
            return gk_contact::default();
        };
        let mut out = gk_contact {
            contact_class: match c.class {
                ContactClass::Simple => GK_CONTACT_SIMPLE,
                ContactClass::Double => GK_CONTACT_DOUBLE,
                ContactClass::Triple => GK_CONTACT_TRIPLE,
            },
            gap: c.gap,
            normal: c.normal,
            point_count: c.points.len(),
            points: [0.0; 12],
        };
        for (i, p) in c.points.iter().enumerate() {
            out.points[3 * i..3 * i + 3].copy_from_slice(p);
        }
        out
    }
}

fn pose(p: *const gk_pose, name: &'static str) -> Result<Pose, FfiError> {
    let p = deref(p, name)?;
    let q = p.orientation;
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    if !p.position.iter().chain(q.iter()).all(|x| x.is_finite()) || n.is_nan() || n <= 1e-12 {
        return Err(invalid(format!(
            "{name}: a finite position and a non-zero finite quaternion are needed"
        )));
    }
    Ok(Pose {
        position: p.position,
        orientation: Quaternion {
            w: q[0],
            x: q[1],
            y: q[2],
            z: q[3],
        }
        .normalized(),
    })
}

fn alert_ok(alert: f64) -> Result<(), FfiError> {
    if alert.is_finite() && alert >= 0.0 {
        Ok(())
    } else {
        Err(invalid(format!(
            "alert distance {alert} must be finite and ≥ 0"
        )))
    }
}

/// A rigid body from a closed, outward, convex mesh (checked) with mass density
/// `density` > 0, in its principal frame. Free with `gk_polyhedron_free`.
#[no_mangle]
pub extern "C" fn gk_polyhedron_new(
    mesh: *const gk_mesh,
    density: f64,
    out: *mut *mut gk_polyhedron,
) -> gk_status {
    new_handle(out, || {
        Ok(gk_polyhedron {
            inner: Polyhedron::new(&deref(mesh, "mesh")?.inner, density)?,
        })
    })
}

/// Releases a polyhedron (NULL is ignored).
#[no_mangle]
pub extern "C" fn gk_polyhedron_free(p: *mut gk_polyhedron) {
    free_handle(p)
}

/// Volume, mass, principal inertia, radius and initial pose of a polyhedron.
#[no_mangle]
pub extern "C" fn gk_polyhedron_get_info(
    p: *const gk_polyhedron,
    out: *mut gk_polyhedron_info,
) -> gk_status {
    boundary(|| {
        let b = &deref(p, "polyhedron")?.inner;
        let q = b.initial_pose.orientation;
        put(
            out,
            gk_polyhedron_info {
                volume: b.volume,
                mass: b.mass,
                inertia: b.inertia,
                radius: b.radius,
                initial_position: b.initial_pose.position,
                initial_orientation: [q.w, q.x, q.y, q.z],
            },
            "out",
        )
    })
}

/// The contact between polyhedra `a` at `pose_a` and `b` at `pose_b` when their gap is at
/// most `alert` (else `contact_class` = `GK_CONTACT_NONE`): separating-axis normal and gap,
/// 1–4 contact points and LMGC90's class.
#[no_mangle]
pub extern "C" fn gk_contact_polyhedra(
    a: *const gk_polyhedron,
    pose_a: *const gk_pose,
    b: *const gk_polyhedron,
    pose_b: *const gk_pose,
    alert: f64,
    out: *mut gk_contact,
) -> gk_status {
    boundary(|| {
        alert_ok(alert)?;
        let pa = Placed::new(&deref(a, "a")?.inner, &pose(pose_a, "pose_a")?);
        let pb = Placed::new(&deref(b, "b")?.inner, &pose(pose_b, "pose_b")?);
        put(out, contact(&pa, &pb, alert).into(), "out")
    })
}

/// The contact between the plane through `origin` with normal `normal` (towards the body;
/// any non-zero length) and polyhedron `b` at `pose_b`, as `gk_contact_polyhedra`.
#[no_mangle]
pub extern "C" fn gk_contact_plane(
    origin: *const [f64; 3],
    normal: *const [f64; 3],
    b: *const gk_polyhedron,
    pose_b: *const gk_pose,
    alert: f64,
    out: *mut gk_contact,
) -> gk_status {
    boundary(|| {
        alert_ok(alert)?;
        let o = *deref(origin, "origin")?;
        let n = *deref(normal, "normal")?;
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !o.iter().chain(n.iter()).all(|x| x.is_finite()) || len.is_nan() || len <= 0.0 {
            return Err(invalid("origin and a non-zero normal must be finite"));
        }
        let pb = Placed::new(&deref(b, "b")?.inner, &pose(pose_b, "pose_b")?);
        put(out, contact_plane(o, n, &pb, alert).into(), "out")
    })
}
