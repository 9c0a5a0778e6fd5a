//! Grain dimensions L ≥ I ≥ S by three named methods, and the ratios built on them.
//!
//! - `pca`: extents of the vertices along the principal axes of inertia.
//! - `obb`: the minimum-volume oriented bounding box over candidate axes — the convex hull's
//!   facet normals (trimesh's candidates), the normals of hull edge pairs (for hulls of up to
//!   [`EDGE_PAIR_LIMIT`] edges) and the principal axes — each solved exactly in its plane by
//!   rotating calipers on the projection.
//! - `caliper`: S is the minimum caliper width of the hull (over hull-face normals and, for
//!   hulls of up to [`EDGE_PAIR_LIMIT`] edges, the normals of all edge pairs, which makes it
//!   exact); L and I are the sides of the minimum-area rectangle enclosing the projection on
//!   the plane normal to that direction.

use crate::error::Result;
use crate::geometry::hull::convex_hull;
use crate::geometry::mass::MassProperties;
use crate::kernel::polygon::{convex_hull_2d, min_area_rectangle, Point2};
use crate::kernel::vector::{cross, dot, norm, normalize, plane_basis, scale};
use crate::mesh::{Point3, TriMesh};
use rayon::prelude::*;

/// Hulls with at most this many edges get the exact edge–edge caliper search (O(E²·V)).
pub const EDGE_PAIR_LIMIT: usize = 300;

/// An oriented box: unit axes (rows, right-handed) and extents along them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBox {
    pub center: Point3,
    pub axes: [Point3; 3],
    pub extents: [f64; 3],
}

impl OrientedBox {
    pub fn volume(&self) -> f64 {
        self.extents.iter().product()
    }
}

/// The three dimensions sorted L ≥ I ≥ S.
pub fn sorted_desc(mut d: [f64; 3]) -> [f64; 3] {
    d.sort_by(|a, b| b.total_cmp(a));
    d
}

/// Extent of `points` along the unit direction `n`: (min, max).
fn span(points: &[Point3], n: Point3) -> (f64, f64) {
    points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &p| {
            let d = dot(n, p);
            (lo.min(d), hi.max(d))
        })
}

/// The box with one axis `n` and the minimum-area rectangle of the projection on its plane.
fn box_along(points: &[Point3], n: Point3) -> OrientedBox {
    let (u, v) = plane_basis(n);
    let proj: Vec<Point2> = points.iter().map(|&p| [dot(u, p), dot(v, p)]).collect();
    let r = min_area_rectangle(&convex_hull_2d(&proj));
    let a = normalize([
        u[0] * r.axis[0] + v[0] * r.axis[1],
        u[1] * r.axis[0] + v[1] * r.axis[1],
        u[2] * r.axis[0] + v[2] * r.axis[1],
    ]);
    let b = cross(n, a);
    let (lo, hi) = span(points, n);
    let c2 = [
        u[0] * r.center[0] + v[0] * r.center[1],
        u[1] * r.center[0] + v[1] * r.center[1],
        u[2] * r.center[0] + v[2] * r.center[1],
    ];
    let center = [0, 1, 2].map(|k| c2[k] + n[k] * (lo + hi) / 2.0);
    OrientedBox {
        center,
        axes: [a, b, n],
        extents: [r.width, r.height, hi - lo],
    }
}

/// Unit normals of the hull's distinct facet planes (nearly parallel ones merged).
fn facet_normals(hull: &TriMesh) -> Vec<Point3> {
    let mut normals: Vec<Point3> = (0..hull.face_count())
        .map(|f| {
            let [a, b, c] = hull.triangle(f);
            normalize(crate::kernel::vector::triangle_normal(a, b, c))
        })
        .collect();
    normals.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    normals.dedup_by(|a, b| dot(*a, *b) > 1.0 - 1e-12);
    normals
}

/// Candidate box axes: the hull's facet normals and, for hulls of at most
/// [`EDGE_PAIR_LIMIT`] edges, the normals of every pair of hull edges (a minimal box either
/// has a face flush with a hull face or faces containing hull edges, O'Rourke 1985; the
/// edge-pair normals cover e.g. the cube around a regular tetrahedron).
fn candidate_axes(hull: &TriMesh) -> Vec<Point3> {
    let mut cands = facet_normals(hull);
    let edges = unique_edges(hull);
    if edges.len() <= EDGE_PAIR_LIMIT {
        for i in 0..edges.len() {
            for j in i + 1..edges.len() {
                let n = cross(edges[i], edges[j]);
                if norm(n) > 1e-9 {
                    let n = normalize(n);
                    // One sign per axis, for the dedup below.
                    let k = (0..3)
                        .max_by(|&a, &b| n[a].abs().total_cmp(&n[b].abs()))
                        .unwrap();
                    cands.push(if n[k] < 0.0 { scale(n, -1.0) } else { n });
                }
            }
        }
    }
    cands.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    cands.dedup_by(|a, b| dot(*a, *b) > 1.0 - 1e-12);
    cands
}

/// Extents along the principal axes of inertia, sorted L ≥ I ≥ S.
pub fn pca_dims(mesh: &TriMesh, mp: &MassProperties) -> [f64; 3] {
    sorted_desc(mp.principal_axes.map(|ax| {
        let (lo, hi) = span(mesh.vertices(), ax);
        hi - lo
    }))
}

/// The box of every candidate axis (in parallel; one pass serves both the OBB and the
/// caliper dimensions, since each box also gives the hull's width along its axis).
fn candidate_boxes(hull: &TriMesh, pca_axes: Option<[Point3; 3]>) -> Vec<OrientedBox> {
    let hv = hull.vertices();
    let mut cands = candidate_axes(hull);
    if let Some(ax) = pca_axes {
        cands.extend(ax);
    }
    cands.par_iter().map(|&n| box_along(hv, n)).collect()
}

fn min_volume(boxes: &[OrientedBox]) -> OrientedBox {
    *boxes
        .iter()
        .min_by(|a, b| a.volume().total_cmp(&b.volume()))
        .expect("a hull has faces")
}

/// [L, I, S] and the axis of S from the box of minimum width along its axis.
fn min_width(boxes: &[OrientedBox]) -> ([f64; 3], Point3) {
    let b = boxes
        .iter()
        .min_by(|a, b| a.extents[2].total_cmp(&b.extents[2]))
        .expect("a hull has faces");
    let (l, i) = (
        b.extents[0].max(b.extents[1]),
        b.extents[0].min(b.extents[1]),
    );
    ([l, i, b.extents[2]], b.axes[2])
}

/// The minimum-volume oriented bounding box over the candidate axes (plus `pca_axes`).
pub fn min_volume_obb(hull: &TriMesh, pca_axes: Option<[Point3; 3]>) -> OrientedBox {
    min_volume(&candidate_boxes(hull, pca_axes))
}

/// The caliper dimensions: S the minimum width, then L ≥ I of the minimum-area rectangle of
/// the projection normal to it. Also returns the direction of S.
pub fn caliper_dims(hull: &TriMesh) -> ([f64; 3], Point3) {
    min_width(&candidate_boxes(hull, None))
}

/// Unit directions of the hull's undirected edges.
fn unique_edges(hull: &TriMesh) -> Vec<Point3> {
    let mut e: Vec<(u32, u32)> = hull
        .faces()
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    e.sort_unstable();
    e.dedup();
    let v = hull.vertices();
    e.iter()
        .map(|&(a, b)| {
            let d = crate::kernel::vector::sub(v[b as usize], v[a as usize]);
            scale(d, 1.0 / norm(d))
        })
        .collect()
}

/// L, I, S by all three methods.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Dimensions {
    pub pca: [f64; 3],
    pub obb: [f64; 3],
    pub caliper: [f64; 3],
    /// The box itself (not serialized: its dimensions are `obb`).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub obb_box: OrientedBox,
}

/// Computes every dimension of a closed mesh (mass properties given, hull computed here).
pub fn dimensions(mesh: &TriMesh, mp: &MassProperties) -> Result<(Dimensions, TriMesh)> {
    let hull = convex_hull(mesh.vertices())?.mesh;
    let boxes = candidate_boxes(&hull, Some(mp.principal_axes));
    let obb_box = min_volume(&boxes);
    let (caliper, _) = min_width(&boxes);
    Ok((
        Dimensions {
            pca: pca_dims(mesh, mp),
            obb: sorted_desc(obb_box.extents),
            caliper,
            obb_box,
        },
        hull,
    ))
}
