//! Rigid convex polyhedra and their contact detection across the C boundary
//! (`gk_polyhedron`, `gk_contact_polyhedra`, `gk_contact_plane`): usable by other DEM codes
//! on their own; and `gk_dem`, a whole NSCD scene (grains, walls, periodic cell) to build,
//! step and query.

use super::args::{deref, deref_mut, optional, path, put};
use super::boundary::{boundary, free_handle, new_handle};
use super::mesh::gk_mesh;
use super::status::{gk_status, invalid, FfiError};
use crate::dem::body::{Polyhedron, Pose};
use crate::dem::broad::PeriodicCell;
use crate::dem::contact::{try_contact, try_contact_plane, Contact, ContactClass, Placed};
use crate::dem::scene::{Entity, Grain, Scene, SceneOptions, Wall, WallMotion};
use crate::dem::solver::NlgsOptions;
use std::ffi::c_char;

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
    /// The gap at each point (equal to `gap` for parallel touching features).
    pub gaps: [f64; 4],
}

impl From<Option<Contact>> for gk_contact {
    fn from(c: Option<Contact>) -> Self {
        let Some(c) = c else {
            return gk_contact::default();
        };
        let mut out = gk_contact {
            contact_class: class_code(c.class),
            gap: c.gap,
            normal: c.normal.into(),
            point_count: c.points.len(),
            points: [0.0; 12],
            gaps: [0.0; 4],
        };
        for (i, p) in c.points.iter().enumerate() {
            out.points[3 * i..3 * i + 3].copy_from_slice(p.as_slice());
            out.gaps[i] = c.gaps[i];
        }
        out
    }
}

fn class_code(c: ContactClass) -> u32 {
    match c {
        ContactClass::Simple => GK_CONTACT_SIMPLE,
        ContactClass::Double => GK_CONTACT_DOUBLE,
        ContactClass::Triple => GK_CONTACT_TRIPLE,
    }
}

unsafe fn pose(p: *const gk_pose, name: &'static str) -> Result<Pose, FfiError> {
    let p = deref(p, name)?;
    Pose::try_new(p.position, p.orientation).map_err(|e| match e {
        crate::GkError::InvalidArgument(m) => invalid(format!("{name}: {m}")),
        e => e.into(),
    })
}

/// A rigid body from a closed, outward, convex mesh (checked) with mass density
/// `density` > 0, in its principal frame. Free with `gk_polyhedron_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_polyhedron_new(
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
pub unsafe extern "C" fn gk_polyhedron_free(p: *mut gk_polyhedron) {
    free_handle(p)
}

/// Volume, mass, principal inertia, radius and initial pose of a polyhedron.
#[no_mangle]
pub unsafe extern "C" fn gk_polyhedron_get_info(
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
                inertia: b.inertia.into(),
                radius: b.radius,
                initial_position: b.initial_pose.position.into(),
                initial_orientation: [q.w, q.i, q.j, q.k],
            },
            "out",
        )
    })
}

/// The contact between polyhedra `a` at `pose_a` and `b` at `pose_b` when their gap is at
/// most `alert` (else `contact_class` = `GK_CONTACT_NONE`): separating-axis normal and gap,
/// 1–4 contact points and LMGC90's class.
#[no_mangle]
pub unsafe extern "C" fn gk_contact_polyhedra(
    a: *const gk_polyhedron,
    pose_a: *const gk_pose,
    b: *const gk_polyhedron,
    pose_b: *const gk_pose,
    alert: f64,
    out: *mut gk_contact,
) -> gk_status {
    boundary(|| {
        let pa = Placed::new(&deref(a, "a")?.inner, &pose(pose_a, "pose_a")?);
        let pb = Placed::new(&deref(b, "b")?.inner, &pose(pose_b, "pose_b")?);
        put(out, try_contact(&pa, &pb, alert)?.into(), "out")
    })
}

/// The contact between the plane through `origin` with normal `normal` (towards the body;
/// any non-zero length) and polyhedron `b` at `pose_b`, as `gk_contact_polyhedra`.
#[no_mangle]
pub unsafe extern "C" fn gk_contact_plane(
    origin: *const [f64; 3],
    normal: *const [f64; 3],
    b: *const gk_polyhedron,
    pose_b: *const gk_pose,
    alert: f64,
    out: *mut gk_contact,
) -> gk_status {
    boundary(|| {
        let o = *deref(origin, "origin")?;
        let n = *deref(normal, "normal")?;
        let pb = Placed::new(&deref(b, "b")?.inner, &pose(pose_b, "pose_b")?);
        put(out, try_contact_plane(o, n, &pb, alert)?.into(), "out")
    })
}

/// Settings of a `gk_dem` scene (SI units or any consistent set). `gk_dem_options_default`
/// fills LMGC90's reference values.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_dem_options {
    /// Time step, θ of the Moreau–Jean scheme (0.5), NLGS tolerance and iteration cap.
    pub dt: f64,
    pub theta: f64,
    pub tolerance: f64,
    pub max_iterations: usize,
    /// Largest overlap recovered per step (0: kept from growing only, as IQS_CLB).
    pub max_correction: f64,
    /// Contacts are detected up to this gap (widened to the fastest body's travel).
    pub alert: f64,
    /// Vertices within this fraction of the bounding radius of a support plane form the
    /// touching feature.
    pub feature_tolerance: f64,
    /// Grain–grain friction coefficient.
    pub friction: f64,
    pub gravity: [f64; 3],
    /// Periods in x and y; both 0: not periodic.
    pub period: [f64; 2],
}

impl From<&gk_dem_options> for SceneOptions {
    fn from(p: &gk_dem_options) -> Self {
        SceneOptions {
            solver: NlgsOptions {
                dt: p.dt,
                theta: p.theta,
                tolerance: p.tolerance,
                max_iterations: p.max_iterations,
                max_correction: p.max_correction,
                velocity_recovery: false,
            },
            alert: p.alert,
            points: crate::dem::contact::PointRule::Tolerance(p.feature_tolerance),
            friction: p.friction,
            gravity: p.gravity.into(),
        }
    }
}

/// A DEM scene (opaque; `gk_dem_free`). Calls on one scene are not to be made from two
/// threads at once; distinct scenes are independent.
#[allow(non_camel_case_types)]
pub struct gk_dem {
    pub(crate) inner: Scene,
    /// The ParaView series `gk_dem_write_paraview` adds to (its folder and snapshots).
    pub(crate) series: Option<crate::dem::paraview::Series>,
}

/// What the last `gk_dem_step` did and where the scene stands.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_dem_step_result {
    pub time: f64,
    pub steps: u64,
    pub kinetic_energy: f64,
    /// Contacts (body pairs) and contact points of the last step.
    pub contacts: usize,
    pub points: usize,
    /// Contacts whose points carry force (a normal impulse above `force_threshold`), by the
    /// class of their detected points: simple, double, triple.
    pub active: [usize; 3],
    /// The same contacts by the class LMGC90's default PRPRx detection gives them.
    pub active_lmgc90: [usize; 3],
    /// The normal impulse above which a point carries force: 1e-9 (the Rust crate's
    /// `FORCE_THRESHOLD`) times the scene's impulse scale (pushing wall forces × dt, else the
    /// free grains' weight × dt, else the largest impulse of the step).
    pub force_threshold: f64,
    /// NLGS iterations, residual and convergence of the last step.
    pub iterations: usize,
    pub residual: f64,
    pub converged: bool,
}

/// A contact of the last step (its first four points: those of the touching features, which set its class; the other vertices within the alert distance follow in the scene). Bodies are numbered grains first (0 … grains − 1), then walls
/// (grains + wall index); `b` is always a grain. `impulses` are the normal impulses of the
/// step at each point (divide by dt for forces).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gk_dem_contact {
    pub a: usize,
    pub b: usize,
    pub contact_class: u32,
    pub normal: [f64; 3],
    pub point_count: usize,
    pub points: [f64; 12],
    pub gaps: [f64; 4],
    pub impulses: [f64; 4],
}

/// LMGC90's reference settings: dt = 2e-3, θ = 0.5, tolerance 1.666e-5, 400 iterations, no
/// overlap recovery, alert 1e-3, feature tolerance 1e-3, no friction, no gravity, no cell.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_options_default(out: *mut gk_dem_options) -> gk_status {
    boundary(|| {
        let p = SceneOptions::lmgc90_reference();
        let crate::dem::contact::PointRule::Tolerance(feature_tolerance) = p.points else {
            return Err(invalid("the reference settings have no feature tolerance"));
        };
        put(
            out,
            gk_dem_options {
                dt: p.solver.dt,
                theta: p.solver.theta,
                tolerance: p.solver.tolerance,
                max_iterations: p.solver.max_iterations,
                max_correction: p.solver.max_correction,
                alert: p.alert,
                feature_tolerance,
                friction: p.friction,
                gravity: p.gravity.into(),
                period: [0.0; 2],
            },
            "out",
        )
    })
}

/// An empty scene with `params` (checked). Free with `gk_dem_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_new(
    params: *const gk_dem_options,
    out: *mut *mut gk_dem,
) -> gk_status {
    new_handle(out, || {
        let p = deref(params, "params")?;
        let cell = PeriodicCell::from_periods(p.period)?;
        Ok(gk_dem {
            inner: Scene::new(Vec::new(), Vec::new(), cell, p.into())?,
            series: None,
        })
    })
}

/// Releases a scene (NULL is ignored).
#[no_mangle]
pub unsafe extern "C" fn gk_dem_free(d: *mut gk_dem) {
    free_handle(d)
}

unsafe fn vec3(p: *const [f64; 3], name: &'static str) -> Result<[f64; 3], FfiError> {
    Ok(optional(p).copied().unwrap_or([0.0; 3])).and_then(|v| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(v)
        } else {
            Err(invalid(format!("{name} must be finite")))
        }
    })
}

/// Adds a grain: a copy of `body` at `pose` with `velocity` and angular velocity `spin`
/// (world frame; NULL: zero). Its index goes to `*index` (may be NULL).
#[no_mangle]
pub unsafe extern "C" fn gk_dem_add_grain(
    d: *mut gk_dem,
    body: *const gk_polyhedron,
    pose_body: *const gk_pose,
    velocity: *const [f64; 3],
    spin: *const [f64; 3],
    index: *mut usize,
) -> gk_status {
    boundary(|| {
        let scene = &mut deref_mut(d, "dem")?.inner;
        let g = Grain {
            body: deref(body, "body")?.inner.clone(),
            pose: pose(pose_body, "pose")?,
            velocity: vec3(velocity, "velocity")?.into(),
            spin: vec3(spin, "spin")?.into(),
            fixed: false,
        };
        let i = scene.add_grain(g)?;
        if !index.is_null() {
            put(index, i, "index")?;
        }
        Ok(())
    })
}

/// Adds a plane wall through `origin` with `normal` towards the grains. `mass` = 0: fixed;
/// `mass` > 0: it moves along its normal under `force` (> 0 pushes towards the grains).
/// `friction`: grain–wall Coulomb coefficient. Its index (among walls) goes to `*index`.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_add_wall(
    d: *mut gk_dem,
    origin: *const [f64; 3],
    normal: *const [f64; 3],
    mass: f64,
    force: f64,
    friction: f64,
    index: *mut usize,
) -> gk_status {
    boundary(|| {
        let scene = &mut deref_mut(d, "dem")?.inner;
        let motion = if mass == 0.0 {
            WallMotion::Fixed
        } else {
            WallMotion::Pushed { mass, force }
        };
        let k = scene.add_wall(Wall {
            origin: (*deref(origin, "origin")?).into(),
            normal: (*deref(normal, "normal")?).into(),
            motion,
            velocity: 0.0,
            friction,
        })?;
        if !index.is_null() {
            put(index, k, "index")?;
        }
        Ok(())
    })
}

fn stats(scene: &Scene, last: &crate::dem::scene::StepResult) -> gk_dem_step_result {
    let classes = scene.class_counts(false);
    gk_dem_step_result {
        time: scene.time,
        steps: scene.steps,
        kinetic_energy: scene.kinetic_energy(),
        contacts: scene.contacts().len(),
        points: last.points,
        active: classes.detected,
        active_lmgc90: classes.lmgc90,
        force_threshold: scene.force_threshold(),
        iterations: last.nlgs.iterations,
        residual: last.nlgs.residual,
        converged: last.nlgs.converged,
    }
}

/// Advances `steps` time steps; `*out` (may be NULL) gets the statistics after the last.
/// On an error (e.g. a periodic cell too small for the grains) the scene keeps the state of
/// the last completed step.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_step(
    d: *mut gk_dem,
    steps: usize,
    out: *mut gk_dem_step_result,
) -> gk_status {
    boundary(|| {
        let scene = &mut deref_mut(d, "dem")?.inner;
        let mut last = crate::dem::scene::StepResult::default();
        for _ in 0..steps {
            // A failed step leaves the scene unchanged.
            last = scene.step()?;
        }
        if !out.is_null() {
            put(out, stats(scene, &last), "out")?;
        }
        Ok(())
    })
}

/// Writes the scene as it stands as a snapshot of a ParaView time series in the existing
/// folder `dir`: `grains_<step>.vtp` (grain id, velocity, coordination, rattler),
/// `walls_<step>.vtp` (force), `contacts_<step>.vtp` (the contact network as lines between
/// grain centres with normal and tangential force and class) and the collection
/// `grains.pvd`, rewritten each time (time value per snapshot), as `grainkit dem compress`
/// writes them. Calls with the same folder add snapshots to its series (a step already
/// written is skipped); another folder starts a new series. Files are written atomically.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_write_paraview(d: *mut gk_dem, dir: *const c_char) -> gk_status {
    boundary(|| {
        let dir = path(dir, "dir")?;
        let d = deref_mut(d, "dem")?;
        if !dir.is_dir() {
            return Err(invalid(format!("{}: not a folder", dir.display())));
        }
        let series = match &mut d.series {
            Some(s) if s.dir() == dir => s,
            other => other.insert(crate::dem::paraview::Series::new(&dir, "grains")),
        };
        Ok(series.write(&d.inner)?)
    })
}

/// Numbers of grains, walls and contacts (of the last step); any pointer may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_counts(
    d: *const gk_dem,
    grains: *mut usize,
    walls: *mut usize,
    contacts: *mut usize,
) -> gk_status {
    boundary(|| {
        let s = &deref(d, "dem")?.inner;
        for (p, v) in [
            (grains, s.grains.len()),
            (walls, s.walls.len()),
            (contacts, s.contacts().len()),
        ] {
            if !p.is_null() {
                put(p, v, "count")?;
            }
        }
        Ok(())
    })
}

/// The pose, velocity and spin of grain `i` (any output may be NULL).
#[no_mangle]
pub unsafe extern "C" fn gk_dem_grain_state(
    d: *const gk_dem,
    i: usize,
    pose_out: *mut gk_pose,
    velocity: *mut [f64; 3],
    spin: *mut [f64; 3],
) -> gk_status {
    boundary(|| {
        let s = &deref(d, "dem")?.inner;
        let g = s
            .grains
            .get(i)
            .ok_or_else(|| invalid(format!("grain {i} of {}", s.grains.len())))?;
        let q = g.pose.orientation;
        if !pose_out.is_null() {
            put(
                pose_out,
                gk_pose {
                    position: g.pose.position.into(),
                    orientation: [q.w, q.i, q.j, q.k],
                },
                "pose",
            )?;
        }
        if !velocity.is_null() {
            put(velocity, g.velocity.into(), "velocity")?;
        }
        if !spin.is_null() {
            put(spin, g.spin.into(), "spin")?;
        }
        Ok(())
    })
}

/// Wall `k`'s origin, velocity along its normal and the force the grains put on it over the
/// last step (along its normal, > 0 when pushed); any output may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_wall_state(
    d: *const gk_dem,
    k: usize,
    origin: *mut [f64; 3],
    velocity: *mut f64,
    force: *mut f64,
) -> gk_status {
    boundary(|| {
        let s = &deref(d, "dem")?.inner;
        let w = s
            .walls
            .get(k)
            .ok_or_else(|| invalid(format!("wall {k} of {}", s.walls.len())))?;
        if !origin.is_null() {
            put(origin, w.origin.into(), "origin")?;
        }
        if !velocity.is_null() {
            put(velocity, w.velocity, "velocity")?;
        }
        if !force.is_null() {
            put(force, s.wall_forces()[k], "force")?;
        }
        Ok(())
    })
}

/// Contact `i` of the last step (0 ≤ i < the count from `gk_dem_counts`).
#[no_mangle]
pub unsafe extern "C" fn gk_dem_get_contact(
    d: *const gk_dem,
    i: usize,
    out: *mut gk_dem_contact,
) -> gk_status {
    boundary(|| {
        let s = &deref(d, "dem")?.inner;
        let c = s
            .contacts()
            .get(i)
            .ok_or_else(|| invalid(format!("contact {i} of {}", s.contacts().len())))?;
        let n = s.grains.len();
        let id = |e: Entity| match e {
            Entity::Grain(g) => g,
            Entity::Wall(k) => n + k,
        };
        let mut o = gk_dem_contact {
            a: id(c.a),
            b: id(c.b),
            contact_class: class_code(c.class),
            normal: c.normal.into(),
            point_count: c.points.len().min(4),
            ..Default::default()
        };
        for (k, ((p, g), r)) in c
            .points
            .iter()
            .zip(&c.gaps)
            .zip(c.normal_impulses())
            .take(4)
            .enumerate()
        {
            o.points[3 * k..3 * k + 3].copy_from_slice(p.as_slice());
            o.gaps[k] = *g;
            o.impulses[k] = r;
        }
        put(out, o, "out")
    })
}

/// The packing statistics (Ouhbi et al. 2017, §4) of the scene by its last step's contact loads (solid
/// fraction between the plates, z1–z3 by three point rules, x0): for grains between a bottom
/// plate (wall 0, normal up) and an upper plate above it (wall 1, normal down), as
/// `gk_compression_deposit` and `gk_lmgc90_read` of a compression deck make them; an error
/// for any other scene.
#[no_mangle]
pub unsafe extern "C" fn gk_dem_packing(
    d: *const gk_dem,
    out: *mut super::protocols::gk_packing,
) -> gk_status {
    boundary(|| {
        let s = &deref(d, "dem")?.inner;
        let p = crate::dem::compression::try_packing(s)?;
        put(out, (&p).into(), "out")
    })
}
