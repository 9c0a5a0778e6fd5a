//! Narrow-phase contact between two convex polyhedra (and a polyhedron and a plane), as
//! LMGC90's PRPRx detection classifies it.
//!
//! The normal and gap come from the separating-axis test: over the face normals of both
//! bodies and the cross products of their edge directions, the axis d (from A to B) that
//! maximises sep(d) = min_B d·x − max_A d·x. Face axes win ties against edge axes, so resting
//! faces give face normals. Only edge pairs that span a face of the Minkowski difference are
//! tried (Gregorius, GDC 2013), and an axis is skipped when the bound
//! sep(d) ≤ d·(c_B − c_A) − ρ_A − ρ_B (ρ the radius of a ball about each centre inside the
//! body) puts it below the best separation found: the same answer, bit for bit, with 8 % of
//! the edge pairs of random touching hulls tested.
//!
//! With gap = sep(d) below the alert distance, the touching features are the vertices within
//! a tolerance of each support plane (a vertex, an edge or a face);
//! their convex outlines, projected on the plane ⊥ d, are intersected (polygon clipping,
//! segment–polygon and segment–segment cases), and each intersection vertex becomes a contact
//! point halfway between the two support planes. One point is a *simple* contact (vertex–face,
//! edge–edge), two a *double* (edge–face), three or more a *triple* (face–face); points beyond
//! four are reduced to the four spanning the largest area.
//!
//! Which vertices make up a touching feature is a [`PointRule`]: grainkit's own (a small
//! tolerance relative to the bounding radius), or LMGC90's PRPRx Cundall rule, read from
//! LMGC90's `mod_PRPRx.f90` (`compute_cundall_common_plane`): the common plane is the
//! separating plane of largest gap (Cundall's iteration; for convex bodies the
//! separating-axis optimum above), centred halfway between the two closest vertices, and the
//! vertices kept are those within max(0, g/2) + ν·ℓ of it, with ν `PRPRx_SetCundallNeighbor`
//! (0.1 unless set) and ℓ the smaller distance from a body's centre to its closest vertex.
//! Measured from each body's support plane that is ν·ℓ + max(0, −g/2): with ν = 0.1 a
//! vertex 0.6 mm off the support plane of a grain of 12 mm diameter (ℓ ≈ 6 mm) still counts,
//! so LMGC90's default classes nearly every nearly-flat contact as triple; ν = 1e-4 comes
//! close to grainkit's rule.

use super::body::{plane_basis, rotate, unit, Polyhedron, Pose};
use crate::error::{GkError, Result};
use crate::kernel::polygon::{convex_outline, cross2, dedup_within, distance, intersect_outlines};
use nalgebra::Vector3;

/// LMGC90's PRPRx contact classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactClass {
    /// One point: vertex–face or edge–edge.
    Simple,
    /// Two points: edge–face.
    Double,
    /// Three or more points: face–face.
    Triple,
}

impl ContactClass {
    /// The class of a contact with `n` ≥ 1 points.
    pub fn of_points(n: usize) -> Self {
        match n {
            0 | 1 => ContactClass::Simple,
            2 => ContactClass::Double,
            _ => ContactClass::Triple,
        }
    }
}

/// A contact between A and B.
#[derive(Clone, Debug, PartialEq)]
pub struct Contact {
    /// Distance between the support planes along `normal`: > 0 apart, < 0 interpenetrating.
    pub gap: f64,
    /// Unit normal from A to B.
    pub normal: Vector3<f64>,
    /// 1–4 contact points, halfway between the two surfaces (more after
    /// [`with_near_points`]).
    pub points: Vec<Vector3<f64>>,
    /// The gap at each point: B's surface minus A's along `normal` there (equal to `gap` for
    /// parallel features; they differ when a feature tolerance takes in tilted ones).
    pub gaps: Vec<f64>,
    pub class: ContactClass,
}

/// An edge placed in the world: a point on it, its unit direction, and its faces' normals
/// with their cross product (the Gauss-map arc).
#[derive(Clone, Copy, Debug)]
pub struct PlacedEdge {
    pub point: Vector3<f64>,
    pub dir: Vector3<f64>,
    pub normals: [Vector3<f64>; 2],
    arc: Vector3<f64>,
    /// The arc's bounding cap: its unit midpoint and the cosine and sine of its half-angle
    /// (every outward normal of the edge is within that angle of `mid`).
    mid: Vector3<f64>,
    cos_half: f64,
    sin_half: f64,
}

/// A convex polyhedron placed in the world, with what the separating-axis test needs.
#[derive(Clone, Debug)]
pub struct Placed {
    pub vertices: Vec<Vector3<f64>>,
    /// Distinct outward face normals (unit) and their planes' offsets (n·x ≤ offset inside).
    pub normals: Vec<Vector3<f64>>,
    pub offsets: Vec<f64>,
    /// Edges between non-coplanar faces.
    pub edges: Vec<PlacedEdge>,
    pub center: Vector3<f64>,
    pub radius: f64,
    /// The distance from the centre to the nearest face plane: the ball of that radius
    /// about the centre lies inside the body (0 if the centre is not inside).
    pub inner: f64,
}

impl Placed {
    /// The body's vertices, face normals and edges (precomputed in the body frame) moved by
    /// `pose`.
    pub fn new(body: &Polyhedron, pose: &Pose) -> Self {
        let r = |d: Vector3<f64>| rotate(&pose.orientation, &d);
        let vertices = body.world_vertices(pose);
        let edges = body
            .edges
            .iter()
            .map(|e| {
                let (p, q) = (vertices[e.ends[0] as usize], vertices[e.ends[1] as usize]);
                let normals = e.normals.map(r);
                let mid = unit(&(normals[0] + normals[1]));
                let cos_half = mid.dot(&normals[0]).min(1.0);
                PlacedEdge {
                    point: p,
                    dir: unit(&(q - p)),
                    normals,
                    arc: normals[1].cross(&normals[0]),
                    mid,
                    cos_half,
                    sin_half: (1.0 - cos_half * cos_half).max(0.0).sqrt(),
                }
            })
            .collect();
        let normals: Vec<Vector3<f64>> = body.normals.iter().map(|&n| r(n)).collect();
        let offsets: Vec<f64> = normals.iter().map(|&n| support_max(&vertices, n)).collect();
        let inner = normals
            .iter()
            .zip(&offsets)
            .map(|(n, o)| o - n.dot(&pose.position))
            .fold(f64::INFINITY, f64::min)
            .max(0.0);
        Placed {
            vertices,
            normals,
            offsets,
            edges,
            center: pose.position,
            radius: body.radius,
            inner: if inner.is_finite() { inner } else { 0.0 },
        }
    }

    /// The same body translated by `t` (a periodic image).
    pub fn translated(&self, t: Vector3<f64>) -> Self {
        let mut p = self.clone();
        for v in &mut p.vertices {
            *v += t;
        }
        for e in &mut p.edges {
            e.point += t;
        }
        for (c, n) in p.offsets.iter_mut().zip(&p.normals) {
            *c += n.dot(&t);
        }
        p.center += t;
        p
    }
}

fn support_max(v: &[Vector3<f64>], d: Vector3<f64>) -> f64 {
    v.iter()
        .map(|&p| p.dot(&d))
        .fold(f64::NEG_INFINITY, f64::max)
}

fn support_min(v: &[Vector3<f64>], d: Vector3<f64>) -> f64 {
    v.iter().map(|&p| p.dot(&d)).fold(f64::INFINITY, f64::min)
}

/// How the touching features of a contact are chosen (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointRule {
    /// grainkit: vertices within this fraction of the larger bounding radius of each support
    /// plane.
    Tolerance(f64),
    /// LMGC90's PRPRx Cundall detection with `PRPRx_SetCundallNeighbor(neighbor)`: vertices
    /// within neighbor·ℓ + max(0, −g/2) of each support plane, ℓ the smaller distance from a
    /// body's centre to its support vertex.
    Cundall { neighbor: f64 },
}

impl Default for PointRule {
    /// [`PointRule::GRAINKIT`].
    fn default() -> Self {
        PointRule::GRAINKIT
    }
}

impl PointRule {
    /// grainkit's default: vertices within 1e-3 of the larger bounding radius.
    pub const GRAINKIT: PointRule = PointRule::Tolerance(1e-3);

    /// LMGC90's default (`cundall_neighbor = 0.1`), what the exported `command.py` runs.
    pub const LMGC90: PointRule = PointRule::Cundall { neighbor: 0.1 };

    /// The rule's one parameter: the relative tolerance, or Cundall's ν.
    pub fn parameter(&self) -> f64 {
        match *self {
            PointRule::Tolerance(t) => t,
            PointRule::Cundall { neighbor } => neighbor,
        }
    }

    /// Whether the rule's parameter is usable (finite, ≥ 0).
    pub fn is_valid(&self) -> bool {
        let x = self.parameter();
        x.is_finite() && x >= 0.0
    }

    /// The absolute feature tolerance for A and B, whose separating axis is `d` (A to B)
    /// with gap `gap`.
    pub fn tolerance(&self, a: &Placed, b: &Placed, d: Vector3<f64>, gap: f64) -> f64 {
        match *self {
            PointRule::Tolerance(t) => t * a.radius.max(b.radius),
            PointRule::Cundall { neighbor } => {
                let ell = support_distance(a, d).min(support_distance(b, -d));
                neighbor * ell + (-0.5 * gap).max(0.0)
            }
        }
    }

    /// The absolute feature tolerance for B against a plane of unit normal `n` (towards B),
    /// at gap `gap`; under the Cundall rule ℓ is B's alone (a plane has no centre).
    pub fn plane_tolerance(&self, b: &Placed, n: Vector3<f64>, gap: f64) -> f64 {
        match *self {
            PointRule::Tolerance(t) => t * b.radius,
            PointRule::Cundall { neighbor } => {
                neighbor * support_distance(b, -n) + (-0.5 * gap).max(0.0)
            }
        }
    }
}

/// The contact `c` between A and B with every vertex of either body whose own gap along the
/// contact normal is within `alert` as a point of its own (beyond the touching features; the
/// class stays the features'), so the solver holds the next vertex before it crosses rather
/// than one step late — a single-point contact whose normal wobbles step to step otherwise
/// lets neighbouring vertices sink in.
pub fn with_near_points(mut c: Contact, a: &Placed, b: &Placed, alert: f64) -> Contact {
    let d = c.normal;
    let (ha, hb) = (support_max(&a.vertices, d), support_min(&b.vertices, d));
    let merge = 1e-6 * a.radius.max(b.radius);
    let mut add = |q: Vector3<f64>, za: f64, zb: f64| {
        if !(za.is_finite() && zb.is_finite()) || zb - za > alert {
            return;
        }
        let p = q + d * (0.5 * (za + zb));
        if c.points.iter().any(|&x| {
            let r = x - p;
            (r - d * r.dot(&d)).norm() < merge
        }) {
            return;
        }
        c.points.push(p);
        c.gaps.push(zb - za);
    };
    // Only where the line along d through the vertex crosses the other body.
    let (slopes_a, slopes_b) = (a.slopes(d), b.slopes(d));
    for &v in &b.vertices {
        let h = v.dot(&d);
        if h > hb + alert {
            continue;
        }
        let q = v - d * h;
        let (entry, exit) = a.span(&slopes_a, q);
        if entry <= exit {
            add(q, exit, h);
        }
    }
    for &w in &a.vertices {
        let h = w.dot(&d);
        if h < ha - alert {
            continue;
        }
        let q = w - d * h;
        let (entry, exit) = b.span(&slopes_b, q);
        if entry <= exit {
            add(q, h, entry);
        }
    }
    c
}

/// The distance from a body's centre to its vertex farthest along `d` (its support vertex).
fn support_distance(p: &Placed, d: Vector3<f64>) -> f64 {
    p.vertices
        .iter()
        .copied()
        .max_by(|x, y| x.dot(&d).total_cmp(&y.dot(&d)))
        .map_or(0.0, |v| (v - p.center).norm())
}

/// The points of the contact between A and B along axis `d` (gap `gap`) under `rule`: what
/// [`contact_by`] would find with that separating axis.
pub fn points_by(a: &Placed, b: &Placed, d: Vector3<f64>, gap: f64, rule: PointRule) -> usize {
    let tol = rule.tolerance(a, b, d, gap);
    touching_points(
        &a.vertices,
        &b.vertices,
        d,
        tol,
        |q| a.exit(q, d),
        |q| b.entry(q, d),
    )
    .0
    .len()
}

/// Relative feature tolerance of [`contact`] and [`contact_plane`]: vertices within
/// 1e-7 × the larger bounding radius of a support plane belong to the touching feature.
pub const FEATURE_TOLERANCE: f64 = 1e-7;

/// Whether the Gauss-map arcs of edge A (face normals a, b) and of edge B (face normals of
/// the Minkowski difference c = −n₀, d = −n₁) cross, i.e. the pair spans a face of A ⊖ B and
/// its axis must be tested (Gregorius, "The separating axis test between convex polyhedra",
/// GDC 2013); the others cannot give the largest separation.
fn minkowski_face(ea: &PlacedEdge, eb: &PlacedEdge) -> bool {
    let [a, b] = ea.normals;
    let (c, d) = (-eb.normals[0], -eb.normals[1]);
    let cba = c.dot(&ea.arc);
    let dba = d.dot(&ea.arc);
    if cba * dba >= 0.0 {
        return false;
    }
    // B's arc negated: d × c = n₁ × n₀ = eb.arc.
    let adc = a.dot(&eb.arc);
    let bdc = b.dot(&eb.arc);
    adc * bdc < 0.0 && cba * bdc > 0.0
}

/// The contact between A and B when their gap is at most `alert`, else `None`; touching
/// features within [`FEATURE_TOLERANCE`] of the support planes.
pub fn contact(a: &Placed, b: &Placed, alert: f64) -> Option<Contact> {
    contact_with(a, b, alert, FEATURE_TOLERANCE * a.radius.max(b.radius))
}

/// [`contact`] of inputs from outside (a file, another language): an error for an alert
/// distance that is negative or not finite.
pub fn try_contact(a: &Placed, b: &Placed, alert: f64) -> Result<Option<Contact>> {
    check_alert(alert)?;
    Ok(contact(a, b, alert))
}

/// [`contact_plane`] of inputs from outside: an error for a bad alert distance, a
/// non-finite origin or a normal that is zero or not finite (any other length is
/// normalised).
pub fn try_contact_plane(
    origin: [f64; 3],
    normal: [f64; 3],
    b: &Placed,
    alert: f64,
) -> Result<Option<Contact>> {
    check_alert(alert)?;
    let n = Vector3::from(normal);
    let len = n.norm();
    if !origin.iter().chain(normal.iter()).all(|x| x.is_finite()) || len.is_nan() || len <= 0.0 {
        return Err(GkError::InvalidArgument(format!(
            "a plane needs a finite origin and a non-zero finite normal, not {origin:?}, \
             {normal:?}"
        )));
    }
    Ok(contact_plane(origin.into(), n, b, alert))
}

fn check_alert(alert: f64) -> Result<()> {
    if alert.is_finite() && alert >= 0.0 {
        Ok(())
    } else {
        Err(GkError::InvalidArgument(format!(
            "alert distance {alert} must be finite and ≥ 0"
        )))
    }
}

/// [`contact`] with an absolute feature tolerance: vertices within `feature_tol` of a support
/// plane make up the touching feature (each contact point then carries its own gap).
pub fn contact_with(a: &Placed, b: &Placed, alert: f64, feature_tol: f64) -> Option<Contact> {
    let (gap, d) = separating_axis(a, b, alert)?;
    Some(contact_on_axis(a, b, gap, d, feature_tol))
}

/// [`contact`] with the touching features chosen by `rule`.
pub fn contact_by(a: &Placed, b: &Placed, alert: f64, rule: PointRule) -> Option<Contact> {
    let (gap, d) = separating_axis(a, b, alert)?;
    Some(contact_on_axis(a, b, gap, d, rule.tolerance(a, b, d, gap)))
}

fn contact_on_axis(a: &Placed, b: &Placed, gap: f64, d: Vector3<f64>, feature_tol: f64) -> Contact {
    let (points, gaps) = touching_points(
        &a.vertices,
        &b.vertices,
        d,
        feature_tol,
        |q| a.exit(q, d),
        |q| b.entry(q, d),
    );
    let class = ContactClass::of_points(points.len());
    Contact {
        gap,
        normal: d,
        points,
        gaps,
        class,
    }
}

/// A candidate axis of the separating-axis test, by what it is made of: a face normal of A,
/// one of B (negated), or the cross product of an edge of A and an edge of B.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    FaceA(u32),
    FaceB(u32),
    Edges(u32, u32),
}

/// [`contact_by`] that first tries `hint`, the axis that separated the pair last time (the
/// bodies have moved little since): if it still separates them by more than `alert` the
/// pair is apart without the full test, which would have found that axis too. Returns the
/// contact, or the axis that separates the pair (`None` when their bounding spheres do).
pub fn contact_by_hinted(
    a: &Placed,
    b: &Placed,
    alert: f64,
    rule: PointRule,
    hint: Option<Axis>,
) -> std::result::Result<Contact, Option<Axis>> {
    if spheres_apart(a, b, alert) {
        return Err(None);
    }
    if let Some(axis) = hint {
        if separation(a, b, axis).is_some_and(|sep| sep > alert) {
            return Err(Some(axis));
        }
    }
    let (gap, d) = full_test(a, b, alert)?;
    Ok(contact_on_axis(a, b, gap, d, rule.tolerance(a, b, d, gap)))
}

fn spheres_apart(a: &Placed, b: &Placed, alert: f64) -> bool {
    (b.center - a.center).norm() - a.radius - b.radius > alert
}

/// The separation of A and B along a candidate axis, computed as the full test computes it;
/// `None` for an edge pair the full test skips (not a face of the Minkowski difference, or
/// parallel edges).
fn separation(a: &Placed, b: &Placed, axis: Axis) -> Option<f64> {
    let along = |n: Vector3<f64>| support_min(&b.vertices, n) - support_max(&a.vertices, n);
    match axis {
        Axis::FaceA(k) => a.normals.get(k as usize).map(|&n| along(n)),
        Axis::FaceB(k) => b.normals.get(k as usize).map(|&m| along(-m)),
        Axis::Edges(i, j) => {
            let (ea, eb) = (a.edges.get(i as usize)?, b.edges.get(j as usize)?);
            edge_axis(a, ea, eb).map(|d| d.dot(&(eb.point - ea.point)))
        }
    }
}

/// The unit axis of an edge pair, outward from A, when the full test uses the pair.
fn edge_axis(a: &Placed, ea: &PlacedEdge, eb: &PlacedEdge) -> Option<Vector3<f64>> {
    if !minkowski_face(ea, eb) {
        return None;
    }
    let c = ea.dir.cross(&eb.dir);
    let len = c.norm();
    if len < 1e-9 {
        return None;
    }
    let d = c * (1.0 / len);
    // Outward from A (its centroid is inside it).
    Some(if d.dot(&(ea.point - a.center)) < 0.0 {
        -d
    } else {
        d
    })
}

/// The separating axis test: the gap and the unit axis (A to B) of largest separation, or
/// `None` when some axis separates the bodies by more than `alert`.
fn separating_axis(a: &Placed, b: &Placed, alert: f64) -> Option<(f64, Vector3<f64>)> {
    if spheres_apart(a, b, alert) {
        return None;
    }
    full_test(a, b, alert).ok()
}

/// [`separating_axis`] past the bounding spheres; `Err` names the axis that separates the
/// bodies by more than `alert` (`None`: no finite separation at all).
fn full_test(
    a: &Placed,
    b: &Placed,
    alert: f64,
) -> std::result::Result<(f64, Vector3<f64>), Option<Axis>> {
    let tie = 1e-9 * a.radius.max(b.radius);
    // Any axis's separation bounds the distance from below: one above `alert` ends the test.
    let mut best: (f64, Vector3<f64>) = (f64::NEG_INFINITY, Vector3::z());
    // And every axis's separation is bounded above: the balls of radius `inner` about the
    // centres lie inside the bodies, so sep(d) ≤ d·w − ρ_A − ρ_B. An axis whose bound (with
    // a rounding margin) is below the best separation so far cannot win or end the test, and
    // is skipped: the result is the one of testing every axis.
    let w = b.center - a.center;
    let slack = a.inner + b.inner - tie;
    for (k, &n) in a.normals.iter().enumerate() {
        if n.dot(&w) - slack < best.0 {
            continue;
        }
        let sep = support_min(&b.vertices, n) - a.offsets[k];
        if sep > alert {
            return Err(Some(Axis::FaceA(k as u32)));
        }
        if sep > best.0 {
            best = (sep, n);
        }
    }
    for (k, &m) in b.normals.iter().enumerate() {
        let n = -m;
        if n.dot(&w) - slack < best.0 {
            continue;
        }
        let sep = support_min(&b.vertices, n) - support_max(&a.vertices, n);
        if sep > alert {
            return Err(Some(Axis::FaceB(k as u32)));
        }
        if sep > best.0 {
            best = (sep, n);
        }
    }
    // An edge pair's axis lies on both edges' Gauss arcs (A's, and B's negated): an edge
    // whose whole arc is too far from w's direction for d·w − slack to reach the best face
    // separation takes no part.
    let (ea_near, eb_near) = near_edges(a, b, w, slack, best.0);
    for &i in &ea_near {
        let ea = &a.edges[i as usize];
        for &j in &eb_near {
            let eb = &b.edges[j as usize];
            let Some(d) = edge_axis(a, ea, eb) else {
                continue;
            };
            let sep = d.dot(&(eb.point - ea.point));
            if sep > alert {
                return Err(Some(Axis::Edges(i, j)));
            }
            // Face axes win ties: resting faces give face normals.
            if sep > best.0 + tie {
                best = (sep, d);
            }
        }
    }
    let (gap, d) = best;
    if gap.is_finite() {
        Ok((gap, d))
    } else {
        Err(None)
    }
}

/// The edges of A and of B (indices, in order) whose Gauss arcs come near enough to the
/// direction of `w` (A's centre to B's; B's arcs negated) for an axis d on them to have
/// d·w − `slack` ≥ `floor`: the others cannot carry an axis that separates by `floor`.
fn near_edges(
    a: &Placed,
    b: &Placed,
    w: Vector3<f64>,
    slack: f64,
    floor: f64,
) -> (Vec<u32>, Vec<u32>) {
    let len = w.norm();
    let all = |p: &Placed| (0..p.edges.len() as u32).collect::<Vec<u32>>();
    if !(floor.is_finite() && len > 0.0) {
        return (all(a), all(b));
    }
    // The least cosine between d and w's direction that can still reach the floor, less a
    // margin for the rounding of the caps and of the edge axes.
    let least = (floor + slack) / len - 1e-9;
    if least <= -1.0 {
        return (all(a), all(b));
    }
    let u = w * (1.0 / len);
    // The largest cosine between `dir` and a point of the edge's arc, bounded above.
    let reach = |e: &PlacedEdge, dir: Vector3<f64>| {
        let c = e.mid.dot(&dir);
        if c >= e.cos_half {
            return true;
        }
        let s = (1.0 - c * c).max(0.0).sqrt();
        c * e.cos_half + s * e.sin_half >= least
    };
    let pick = |p: &Placed, dir: Vector3<f64>| {
        (0..p.edges.len() as u32)
            .filter(|&i| reach(&p.edges[i as usize], dir))
            .collect::<Vec<u32>>()
    };
    (pick(a, u), pick(b, -u))
}

/// The contact of body B with the half-space below the plane through `origin` with unit
/// normal `normal` (pointing into the free side, towards B).
pub fn contact_plane(
    origin: Vector3<f64>,
    normal: Vector3<f64>,
    b: &Placed,
    alert: f64,
) -> Option<Contact> {
    contact_plane_with(origin, normal, b, alert, FEATURE_TOLERANCE * b.radius)
}

/// [`contact_plane`] with an absolute feature tolerance.
pub fn contact_plane_with(
    origin: Vector3<f64>,
    normal: Vector3<f64>,
    b: &Placed,
    alert: f64,
    feature_tol: f64,
) -> Option<Contact> {
    plane_contact(origin, normal, b, alert, |_| feature_tol)
}

/// [`contact_plane`] with the touching feature chosen by `rule`.
pub fn contact_plane_by(
    origin: Vector3<f64>,
    normal: Vector3<f64>,
    b: &Placed,
    alert: f64,
    rule: PointRule,
) -> Option<Contact> {
    let n = unit(&normal);
    plane_contact(origin, n, b, alert, |gap| rule.plane_tolerance(b, n, gap))
}

fn plane_contact(
    origin: Vector3<f64>,
    normal: Vector3<f64>,
    b: &Placed,
    alert: f64,
    feature_tol: impl Fn(f64) -> f64,
) -> Option<Contact> {
    let n = unit(&normal);
    let h = origin.dot(&n);
    let gap = support_min(&b.vertices, n) - h;
    if gap > alert {
        return None;
    }
    let feature_tol = feature_tol(gap);
    // The plane as a large square feature centred under B.
    let (u, v) = plane_basis(&n);
    let c = b.center - (n * (b.center.dot(&n) - h));
    let r = 4.0 * b.radius + 1.0;
    let square: Vec<Vector3<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .iter()
        .map(|&(s, t)| c + (u * (s * r) + v * (t * r)))
        .collect();
    let (points, gaps) = touching_points(
        &square,
        &b.vertices,
        n,
        feature_tol,
        |_| h,
        |q| b.entry(q, n),
    );
    let class = ContactClass::of_points(points.len());
    Some(Contact {
        gap,
        normal: n,
        points,
        gaps,
        class,
    })
}

impl Placed {
    /// Where the line q + t d leaves the body (its upper surface along d): the least t over
    /// the faces facing d. Exact for a convex body, whatever the feature tolerance.
    fn exit(&self, q: Vector3<f64>, d: Vector3<f64>) -> f64 {
        let mut t = f64::INFINITY;
        for (n, c) in self.normals.iter().zip(&self.offsets) {
            let nd = n.dot(&d);
            if nd > 1e-12 {
                t = t.min((c - n.dot(&q)) / nd);
            }
        }
        t
    }

    /// Where the line q + t d enters the body (its lower surface along d).
    fn entry(&self, q: Vector3<f64>, d: Vector3<f64>) -> f64 {
        let mut t = f64::NEG_INFINITY;
        for (n, c) in self.normals.iter().zip(&self.offsets) {
            let nd = n.dot(&d);
            if nd < -1e-12 {
                t = t.max((c - n.dot(&q)) / nd);
            }
        }
        t
    }

    /// Each face's n·d, for [`Placed::span`] along d.
    fn slopes(&self, d: Vector3<f64>) -> Vec<f64> {
        self.normals.iter().map(|n| n.dot(&d)).collect()
    }

    /// [`Placed::entry`] and [`Placed::exit`] of the line q + t d at once, `slopes` from
    /// [`Placed::slopes`] of d (the same values: each face's n·d is computed once per d).
    fn span(&self, slopes: &[f64], q: Vector3<f64>) -> (f64, f64) {
        let (mut entry, mut exit) = (f64::NEG_INFINITY, f64::INFINITY);
        for ((n, c), &nd) in self.normals.iter().zip(&self.offsets).zip(slopes) {
            if nd > 1e-12 {
                exit = exit.min((c - n.dot(&q)) / nd);
            } else if nd < -1e-12 {
                entry = entry.max((c - n.dot(&q)) / nd);
            }
        }
        (entry, exit)
    }
}

/// The contact points between A's support feature (vertices within `tol` of max d·x) and
/// B's (within `tol` of min d·x), each halfway between the two surfaces, with its gap: the
/// distance along d between A's upper surface (`top_a`: the height t where q + t d leaves
/// A) and B's lower one (`bottom_b`) over the point.
fn touching_points(
    a: &[Vector3<f64>],
    b: &[Vector3<f64>],
    d: Vector3<f64>,
    tol: f64,
    top_a: impl Fn(Vector3<f64>) -> f64,
    bottom_b: impl Fn(Vector3<f64>) -> f64,
) -> (Vec<Vector3<f64>>, Vec<f64>) {
    let (ha, hb) = (support_max(a, d), support_min(b, d));
    let (u, v) = plane_basis(&d);
    let to2 = |p: Vector3<f64>| [p.dot(&u), p.dot(&v)];
    let fa: Vec<[f64; 2]> = a
        .iter()
        .filter(|&&p| p.dot(&d) >= ha - tol)
        .map(|&p| to2(p))
        .collect();
    let fb: Vec<[f64; 2]> = b
        .iter()
        .filter(|&&p| p.dot(&d) <= hb + tol)
        .map(|&p| to2(p))
        .collect();
    // Outlines merge and clip within a tolerance relative to their size, so a large feature
    // tolerance does not merge distinct corners.
    let eps = tol.min(1e-7 * outline_size(&fa).max(outline_size(&fb)));
    let pa = convex_outline(fa, eps);
    let pb = convex_outline(fb, eps);
    let mut pts = intersect_outlines(&pa, &pb, eps);
    if pts.is_empty() {
        // Numerically touching outlines: take B's feature centroid.
        let n = pb.len() as f64;
        pts.push([
            pb.iter().map(|p| p[0]).sum::<f64>() / n,
            pb.iter().map(|p| p[1]).sum::<f64>() / n,
        ]);
    }
    let pts = reduce_to_four(dedup_within(pts, eps));
    let mut points = Vec::with_capacity(pts.len());
    let mut gaps = Vec::with_capacity(pts.len());
    for p in pts {
        let q = u * p[0] + v * p[1];
        // The surfaces over q (clamped to the support planes where q sits on an outline's
        // edge and the line only grazes a body).
        let za = top_a(q).clamp(ha - tol, ha);
        let zb = bottom_b(q).clamp(hb, hb + tol);
        points.push(q + d * (0.5 * (za + zb)));
        gaps.push(zb - za);
    }
    (points, gaps)
}

/// The largest extent of a feature's outline in the plane.
fn outline_size(f: &[[f64; 2]]) -> f64 {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in f {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.0)
}

/// At most four points: the two farthest apart, then the farthest from their line on each
/// side.
fn reduce_to_four(p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    if p.len() <= 4 {
        return p;
    }
    let mut i = 0;
    let mut j = 0;
    let mut far = -1.0;
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let d = distance(p[a], p[b]);
            if d > far {
                (far, i, j) = (d, a, b);
            }
        }
    }
    let side = |k: usize| cross2(p[i], p[j], p[k]);
    let left = (0..p.len())
        .max_by(|&a, &b| side(a).total_cmp(&side(b)))
        .unwrap();
    let right = (0..p.len())
        .min_by(|&a, &b| side(a).total_cmp(&side(b)))
        .unwrap();
    vec![p[i], p[left], p[j], p[right]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::body::axis_angle;
    use crate::mesh::primitives::cuboid;
    use nalgebra::UnitQuaternion;
    use std::f64::consts::{FRAC_PI_4, PI};

    fn cube() -> Polyhedron {
        Polyhedron::new(&cuboid(1.0, 1.0, 1.0), 1.0).unwrap()
    }

    #[test]
    fn the_last_separating_axis_as_a_hint_changes_no_answer() {
        // A turned cube against a cube, B moved along a line through touching, apart and
        // overlapping: with the axis found at the previous position as its hint, every
        // answer is the unhinted one (the same contact, bit for bit, or apart).
        let body = cube();
        let a = Placed::new(&body, &at([0.0; 3], UnitQuaternion::identity()));
        let turn = axis_angle(Vector3::new(1.0, 2.0, 0.5), 0.7);
        let mut hint = None;
        let (mut apart, mut hinted) = (0, 0);
        for k in 0..400 {
            let x = 0.9 + 0.002 * k as f64;
            let b = Placed::new(&body, &at([x, 0.3, 0.1 * (k as f64 * 0.05).sin()], turn));
            let plain = contact_by(&a, &b, 0.05, PointRule::Tolerance(1e-6));
            let with = contact_by_hinted(&a, &b, 0.05, PointRule::Tolerance(1e-6), hint);
            assert_eq!(plain, with.clone().ok(), "x = {x}");
            if let Err(axis) = with {
                apart += 1;
                hinted += usize::from(hint.is_some() && axis == hint);
                hint = axis;
            }
        }
        assert!(
            apart > 100 && hinted > 50,
            "apart {apart}, ended by the hint {hinted}"
        );
    }

    fn at(p: impl Into<Vector3<f64>>, q: UnitQuaternion<f64>) -> Pose {
        Pose {
            position: p.into(),
            orientation: q,
        }
    }

    fn close(a: Vector3<f64>, b: impl Into<Vector3<f64>>) -> bool {
        (a - b.into()).norm() < 1e-9
    }

    const G: f64 = 0.01;

    /// A unit cube tilted by α about y (its bottom face rises sin α across), its lowest edge at
    /// `gap` above the top face of a cube of side 4: the Cundall rule keeps the whole bottom
    /// face when ν·ℓ + max(0, −g/2) ≥ sin α, ℓ = √3/2 the small cube's centre-to-vertex distance
    /// (the smaller of the two bodies'), else only the edge.
    fn tilted_on_big(gap: f64, sin_alpha: f64) -> (Placed, Placed) {
        let big = Polyhedron::new(&cuboid(4.0, 4.0, 4.0), 1.0).unwrap();
        let a = Placed::new(&big, &Pose::IDENTITY);
        let alpha = sin_alpha.asin();
        let z = 2.0 + gap + 0.5 * (alpha.cos() + alpha.sin());
        let b = Placed::new(
            &cube(),
            &at(
                [0.0, 0.0, z],
                axis_angle(Vector3::new(0.0, 1.0, 0.0), alpha),
            ),
        );
        (a, b)
    }

    #[test]
    fn the_cundall_rule_keeps_vertices_within_nu_l_of_the_common_plane() {
        let ell = 3f64.sqrt() / 2.0;
        let tilt = 0.04;
        let (a, b) = tilted_on_big(1e-3, tilt);
        let points = |rule| contact_by(&a, &b, 0.01, rule).unwrap().points.len();
        let nu_c = tilt / ell;
        // ℓ is the smaller body's (the big cube's is 2√3: ν·2√3 > sin α for both ν).
        assert_eq!(
            points(PointRule::Cundall {
                neighbor: 0.97 * nu_c
            }),
            2
        );
        assert_eq!(
            points(PointRule::Cundall {
                neighbor: 1.03 * nu_c
            }),
            4
        );
        // LMGC90's default ν = 0.1 takes the tilted face in; grainkit's 1e-3 does not.
        assert_eq!(points(PointRule::LMGC90), 4);
        assert_eq!(points(PointRule::Tolerance(1e-3)), 2);
        assert_eq!(points_by(&a, &b, Vector3::z(), 1e-3, PointRule::LMGC90), 4);
        // Overlapping, the band widens by half the overlap (LMGC90 centres it on the common
        // plane halfway between the two bodies).
        let (a, b) = tilted_on_big(-0.02, tilt);
        let k = contact_by(&a, &b, 0.01, PointRule::Cundall { neighbor: 0.0 }).unwrap();
        assert!((k.gap + 0.02).abs() < 1e-9, "{k:?}");
        assert_eq!(k.points.len(), 2);
        let (a, b) = tilted_on_big(-0.1, tilt);
        let k = contact_by(&a, &b, 0.01, PointRule::Cundall { neighbor: 0.0 }).unwrap();
        assert_eq!(k.points.len(), 4);
        assert!(PointRule::LMGC90.is_valid() && !PointRule::Tolerance(f64::NAN).is_valid());
    }

    #[test]
    fn face_on_face_is_triple_with_the_overlap_corners() {
        let c = cube();
        let a = Placed::new(&c, &Pose::IDENTITY);
        let b = Placed::new(&c, &at([0.3, 0.0, 1.0 + G], UnitQuaternion::identity()));
        let k = contact(&a, &b, 0.1).unwrap();
        assert!((k.gap - G).abs() < 1e-12, "{k:?}");
        assert!(close(k.normal, [0.0, 0.0, 1.0]));
        assert_eq!(k.class, ContactClass::Triple);
        assert_eq!(k.points.len(), 4);
        for p in &k.points {
            assert!((p[2] - (0.5 + G / 2.0)).abs() < 1e-12);
            assert!(p[0] > -0.2 - 1e-9 && p[0] < 0.5 + 1e-9, "{k:?}");
        }
        let xs: f64 = k.points.iter().map(|p| p[0]).sum::<f64>() / 4.0;
        assert!((xs - 0.15).abs() < 1e-9);
        // Far apart: none.
        let far = Placed::new(&c, &at([0.0, 0.0, 1.5], UnitQuaternion::identity()));
        assert!(contact(&a, &far, 0.1).is_none());
    }

    #[test]
    fn edge_on_face_is_double() {
        let c = cube();
        let a = Placed::new(&c, &Pose::IDENTITY);
        // Rotated 45° about x: its lowest edge runs along x, √2/2 below its centre.
        let q = axis_angle(Vector3::new(1.0, 0.0, 0.0), FRAC_PI_4);
        let b = Placed::new(&c, &at([0.0, 0.0, 0.5 + 0.5_f64.sqrt() + G], q));
        let k = contact(&a, &b, 0.1).unwrap();
        assert!((k.gap - G).abs() < 1e-12, "{k:?}");
        assert!(close(k.normal, [0.0, 0.0, 1.0]));
        assert_eq!(k.class, ContactClass::Double);
        let mut xs: Vec<f64> = k.points.iter().map(|p| p[0]).collect();
        xs.sort_by(f64::total_cmp);
        assert!(
            (xs[0] + 0.5).abs() < 1e-9 && (xs[1] - 0.5).abs() < 1e-9,
            "{xs:?}"
        );
    }

    #[test]
    fn vertex_on_face_is_simple() {
        let c = cube();
        let a = Placed::new(&c, &Pose::IDENTITY);
        // A body diagonal along z: rotate (1, 1, 1) onto (0, 0, 1).
        let axis = Vector3::new(1.0, 1.0, 1.0).cross(&Vector3::z());
        let angle = (1.0 / 3.0_f64.sqrt()).acos();
        let q = axis_angle(axis, angle);
        let half_diag = 3.0_f64.sqrt() / 2.0;
        let b = Placed::new(&c, &at([0.1, -0.2, 0.5 + half_diag + G], q));
        let k = contact(&a, &b, 0.1).unwrap();
        assert!((k.gap - G).abs() < 1e-9, "{k:?}");
        assert!(close(k.normal, [0.0, 0.0, 1.0]));
        assert_eq!(k.class, ContactClass::Simple);
        assert!(close(k.points[0], [0.1, -0.2, 0.5 + G / 2.0]));
    }

    #[test]
    fn crossed_edges_are_simple_with_the_edge_axis() {
        let c = cube();
        let s = 0.5_f64.sqrt();
        // A's top edge along x, B's bottom edge along y.
        let qa = axis_angle(Vector3::new(1.0, 0.0, 0.0), FRAC_PI_4);
        let qb = axis_angle(Vector3::new(0.0, 1.0, 0.0), FRAC_PI_4);
        let a = Placed::new(&c, &at([0.0, 0.0, 0.0], qa));
        let b = Placed::new(&c, &at([0.0, 0.0, 2.0 * s + G], qb));
        let k = contact(&a, &b, 0.1).unwrap();
        assert!((k.gap - G).abs() < 1e-12, "{k:?}");
        assert!(close(k.normal, [0.0, 0.0, 1.0]));
        assert_eq!(k.class, ContactClass::Simple);
        assert!(close(k.points[0], [0.0, 0.0, s + G / 2.0]));
    }

    #[test]
    fn contacts_move_with_rigid_motions_and_report_penetration() {
        let c = cube();
        let q = axis_angle(Vector3::new(1.0, 0.0, 0.0), FRAC_PI_4);
        let pa = Pose::IDENTITY;
        let pb = at([0.0, 0.0, 0.5 + 0.5_f64.sqrt() - 0.02], q);
        let k = contact(&Placed::new(&c, &pa), &Placed::new(&c, &pb), 0.1).unwrap();
        assert!((k.gap + 0.02).abs() < 1e-12);
        let m = at(
            [3.0, -1.0, 7.0],
            axis_angle(Vector3::new(0.3, -0.5, 0.8), 0.3 * PI),
        );
        let k2 = contact(
            &Placed::new(&c, &m.compose(&pa)),
            &Placed::new(&c, &m.compose(&pb)),
            0.1,
        )
        .unwrap();
        assert!((k2.gap - k.gap).abs() < 1e-12);
        assert_eq!(k2.class, k.class);
        assert!(close(k2.normal, rotate(&m.orientation, &k.normal)));
        for (p, q) in k.points.iter().zip(&k2.points) {
            let moved = m.apply(p);
            assert!(k2.points.iter().any(|r| close(*r, moved)) || close(*q, moved));
        }
    }

    #[test]
    fn a_cube_on_a_plane_by_face_edge_and_vertex() {
        let c = cube();
        let up = Vector3::z();
        let flat = Placed::new(&c, &at([0.0, 0.0, 0.5 + G], UnitQuaternion::identity()));
        let k = contact_plane(Vector3::zeros(), up, &flat, 0.1).unwrap();
        assert_eq!((k.class, k.points.len()), (ContactClass::Triple, 4));
        assert!((k.gap - G).abs() < 1e-12);
        let q = axis_angle(Vector3::new(1.0, 0.0, 0.0), FRAC_PI_4);
        let edge = Placed::new(&c, &at([0.0, 0.0, 0.5_f64.sqrt() + G], q));
        let k = contact_plane(Vector3::zeros(), up, &edge, 0.1).unwrap();
        assert_eq!(k.class, ContactClass::Double);
        assert!((k.gap - G).abs() < 1e-12);
        let axis = Vector3::new(1.0, 1.0, 1.0).cross(&Vector3::z());
        let qv = axis_angle(axis, (1.0 / 3.0_f64.sqrt()).acos());
        let vertex = Placed::new(&c, &at([0.0, 0.0, 3.0_f64.sqrt() / 2.0 + G], qv));
        let k = contact_plane(Vector3::zeros(), up, &vertex, 0.1).unwrap();
        assert_eq!(k.class, ContactClass::Simple);
        assert!(contact_plane(Vector3::zeros(), up, &vertex, 0.001).is_none());
    }

    /// The largest separation over every face normal and every edge-direction cross product
    /// (no Gauss-map pruning): the truth the pruned test must reproduce.
    fn brute_force_separation(a: &Placed, b: &Placed) -> f64 {
        let sep = |d: Vector3<f64>| support_min(&b.vertices, d) - support_max(&a.vertices, d);
        let mut best = f64::NEG_INFINITY;
        for &n in &a.normals {
            best = best.max(sep(n));
        }
        for &n in &b.normals {
            best = best.max(sep(-n));
        }
        for ea in &a.edges {
            for eb in &b.edges {
                let c = ea.dir.cross(&eb.dir);
                if c.norm() > 1e-9 {
                    let d = unit(&c);
                    best = best.max(sep(d)).max(sep(-d));
                }
            }
        }
        best
    }

    fn random_body(seed: u64) -> Polyhedron {
        use rand::Rng;
        let mut rng = crate::random::stream(seed, 0);
        let pts: Vec<[f64; 3]> = (0..40)
            .map(|_| {
                let d = unit(&Vector3::new(
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                    rng.gen_range(-1.0..1.0),
                ));
                (d * rng.gen_range(0.8..1.0)).into()
            })
            .collect();
        let hull = crate::geometry::hull::convex_hull(&pts).unwrap();
        Polyhedron::new(&hull.mesh, 1.0).unwrap()
    }

    /// [`full_test`] without its upper bound, the reference it is checked against: every face
    /// axis and every Minkowski-face edge pair, in the same order.
    fn full_test_every_axis(
        a: &Placed,
        b: &Placed,
        alert: f64,
    ) -> std::result::Result<(f64, Vector3<f64>), Option<Axis>> {
        let tie = 1e-9 * a.radius.max(b.radius);
        let mut best: (f64, Vector3<f64>) = (f64::NEG_INFINITY, Vector3::z());
        let sep = |n: Vector3<f64>| support_min(&b.vertices, n) - support_max(&a.vertices, n);
        for (k, &n) in a.normals.iter().enumerate() {
            let s = sep(n);
            if s > alert {
                return Err(Some(Axis::FaceA(k as u32)));
            }
            if s > best.0 {
                best = (s, n);
            }
        }
        for (k, &m) in b.normals.iter().enumerate() {
            let s = sep(-m);
            if s > alert {
                return Err(Some(Axis::FaceB(k as u32)));
            }
            if s > best.0 {
                best = (s, -m);
            }
        }
        for (i, ea) in a.edges.iter().enumerate() {
            for (j, eb) in b.edges.iter().enumerate() {
                let Some(d) = edge_axis(a, ea, eb) else {
                    continue;
                };
                let s = d.dot(&(eb.point - ea.point));
                if s > alert {
                    return Err(Some(Axis::Edges(i as u32, j as u32)));
                }
                if s > best.0 + tie {
                    best = (s, d);
                }
            }
        }
        if best.0.is_finite() {
            Ok(best)
        } else {
            Err(None)
        }
    }

    #[test]
    fn the_separation_bound_skips_only_axes_that_cannot_matter() {
        // Random hulls, a flat slab (its centre 0.05 from a face: a small inner ball) and a
        // cube, in random poses from deep overlap to apart, with alerts from 0 to 1: the
        // bounded test returns what testing every axis returns, bit for bit (the gap, the
        // axis, or the axis that ended it), while skipping most edges.
        use rand::Rng;
        let mut rng = crate::random::stream(7, 3);
        let slab = Polyhedron::new(&cuboid(1.5, 1.0, 0.1), 1.0).unwrap();
        let bodies: Vec<Polyhedron> = (0..12).map(random_body).chain([slab, cube()]).collect();
        let (mut contacts, mut kept, mut all) = (0, 0, 0);
        for trial in 0..3000 {
            let (ba, bb) = (
                &bodies[rng.gen_range(0..bodies.len())],
                &bodies[rng.gen_range(0..bodies.len())],
            );
            let mut q = || {
                axis_angle(
                    Vector3::new(
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                        rng.gen_range(-1.0..1.0),
                    ),
                    rng.gen_range(0.0..PI),
                )
            };
            let (qa, qb) = (q(), q());
            let a = Placed::new(ba, &at([0.1, -0.2, 0.3], qa));
            let dir = unit(&Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            ));
            let b = Placed::new(bb, &at(dir * rng.gen_range(0.3..2.6), qb));
            let alert = [0.0, 1e-3, 0.05, 1.0][trial % 4];
            let bounded = full_test(&a, &b, alert);
            assert_eq!(
                bounded.map(|(g, d)| (g.to_bits(), d.map(f64::to_bits))),
                full_test_every_axis(&a, &b, alert)
                    .map(|(g, d)| (g.to_bits(), d.map(f64::to_bits))),
                "trial {trial}"
            );
            if let Ok((gap, _)) = bounded {
                contacts += 1;
                let w = b.center - a.center;
                let (ea, eb) = near_edges(&a, &b, w, a.inner + b.inner, gap);
                kept += ea.len() * eb.len();
                all += a.edges.len() * b.edges.len();
            }
        }
        assert!(contacts > 500, "{contacts} contacts");
        // The bound leaves a minority of the edge pairs to test.
        assert!(kept * 3 < all, "{kept} of {all} edge pairs kept");
    }

    #[test]
    fn pruned_separating_axes_give_the_brute_force_gap() {
        use rand::Rng;
        let mut rng = crate::random::stream(99, 1);
        let (mut edge_axes, mut overlapping) = (0, 0);
        for trial in 0..200 {
            let (ba, bb) = (random_body(2 * trial), random_body(2 * trial + 1));
            let q = |rng: &mut rand_chacha::ChaCha8Rng| {
                axis_angle(
                    Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), 0.5),
                    rng.gen_range(0.0..PI),
                )
            };
            let a = Placed::new(&ba, &at([0.0; 3], q(&mut rng)));
            let dir = unit(&Vector3::new(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                0.3,
            ));
            let b = Placed::new(&bb, &at(dir * rng.gen_range(1.2..1.9), q(&mut rng)));
            let truth = brute_force_separation(&a, &b);
            let k = contact(&a, &b, 10.0).unwrap();
            if truth < 0.0 {
                // Overlapping: the deepest axis is a face normal or a Minkowski-face edge
                // pair, so pruning loses nothing.
                assert!(
                    (k.gap - truth).abs() < 1e-12,
                    "trial {trial}: {} vs {truth}",
                    k.gap
                );
                overlapping += 1;
            } else {
                // Apart: every axis bounds the distance from below; pruned ones too.
                assert!(k.gap <= truth + 1e-12);
                continue;
            }
            let on_face = a.normals.iter().any(|&n| n.dot(&k.normal) > 1.0 - 1e-12)
                || b.normals.iter().any(|&n| n.dot(&k.normal) < -1.0 + 1e-12);
            edge_axes += usize::from(!on_face);
            // Early exits never hide a contact within the alert distance.
            assert!(contact(&a, &b, truth + 1e-9).is_some());
            assert!(contact(&a, &b, truth - 1e-6).is_none());
        }
        // Random convex pairs come apart along edge–edge axes a good share of the time.
        assert!(
            overlapping > 100 && edge_axes > 20,
            "{overlapping} {edge_axes}"
        );
    }

    #[test]
    fn a_tilted_face_gets_one_gap_per_point_with_a_feature_tolerance() {
        let c = cube();
        let a = Placed::new(&c, &Pose::IDENTITY);
        // Tilted about y: B's bottom face rises across its width; the tolerance takes the
        // whole face into the feature (1e-4 rad: 1e-4 rise; 0.1 rad: 0.1 rise).
        for (t, tol) in [(1e-4_f64, 1e-3), (0.1, 0.2)] {
            let q = axis_angle(Vector3::new(0.0, 1.0, 0.0), t);
            let b = Placed::new(&c, &at([0.0, 0.0, 1.0 + G], q));
            let exact = contact(&a, &b, 0.1).unwrap();
            assert_eq!(exact.class, ContactClass::Double, "{exact:?}");
            let k = contact_with(&a, &b, 0.1, tol).unwrap();
            assert_eq!(k.class, ContactClass::Triple, "{k:?}");
            assert_eq!(k.points.len(), 4);
            let lo = k.gaps.iter().copied().fold(f64::INFINITY, f64::min);
            assert!((lo - k.gap).abs() < 1e-12, "{k:?}");
            for (p, g) in k.points.iter().zip(&k.gaps) {
                // B's bottom face: −sin t·x − cos t·(z − z_c) = 1/2; A's top face z = 1/2.
                let below = 1.0 + G - (0.5 + p[0] * t.sin()) / t.cos();
                assert!((g - (below - 0.5)).abs() < 1e-12, "{p:?} {g}");
                // Each point is halfway between the surfaces.
                assert!((p[2] - 0.5 * (0.5 + below)).abs() < 1e-12);
            }
        }
    }
}
