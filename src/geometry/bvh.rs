//! A bounding-volume hierarchy over the triangles of a mesh (axis-aligned boxes, median split
//! on the longest axis, 4 triangles per leaf) and ray queries that report every hit
//! (Möller–Trumbore), which radial sampling needs: the outermost hit along a ray from the
//! centroid, and whether there was more than one (the grain is not star-shaped there); and
//! closest-point queries (branch and bound on box distance; Ericson's closest point on a
//! triangle, *Real-Time Collision Detection* §5.1.5), which the Hausdorff distance needs.

use crate::kernel::vector::{add, cross, dot, scale, sub};
use crate::mesh::{Point3, TriMesh};

const LEAF: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: Point3,
    hi: Point3,
    /// Leaf: first triangle and count; inner: left child index (right = left + 1) and 0.
    start: u32,
    count: u32,
}

pub struct Bvh {
    nodes: Vec<Node>,
    tris: Vec<[Point3; 3]>,
    /// The mesh face of each triangle.
    faces: Vec<u32>,
    /// The triangle of each mesh face.
    slot: Vec<u32>,
    /// Each triangle's unit normal n, offset o = n·a and slack s: every point p of the
    /// triangle has |n·p − o| ≤ s (s is the vertices' own deviation, the rounding of n, which
    /// a sliver makes large), so |n·q − o| − s bounds the distance from q to the triangle
    /// from below and rejects most leaf triangles before the closest-point test.
    planes: Vec<[f64; 5]>,
}

impl Bvh {
    pub fn new(mesh: &TriMesh) -> Self {
        let mut items: Vec<([Point3; 3], u32)> = (0..mesh.face_count())
            .map(|f| (mesh.triangle(f), f as u32))
            .collect();
        let mut nodes = vec![Node {
            lo: [0.0; 3],
            hi: [0.0; 3],
            start: 0,
            count: 0,
        }];
        let n = items.len();
        build(&mut nodes, 0, &mut items, 0, n);
        let (tris, faces): (Vec<_>, Vec<u32>) = items.into_iter().unzip();
        let mut slot = vec![0; faces.len()];
        for (i, &f) in faces.iter().enumerate() {
            slot[f as usize] = i as u32;
        }
        let planes = tris
            .iter()
            .map(|t| {
                let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
                let l = dot(n, n).sqrt();
                if l > 0.0 && l.is_finite() {
                    let n = scale(n, 1.0 / l);
                    let o = dot(n, t[0]);
                    let size = t.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
                    let slack =
                        t.iter().map(|v| (dot(n, *v) - o).abs()).fold(0.0, f64::max) + 1e-12 * size;
                    [n[0], n[1], n[2], o, slack]
                } else {
                    // A degenerate triangle has no plane: never rejected.
                    [0.0, 0.0, 0.0, 0.0, f64::INFINITY]
                }
            })
            .collect();
        Bvh {
            nodes,
            tris,
            faces,
            slot,
            planes,
        }
    }

    /// Distances t > 0 of every intersection of the ray o + t·u with the triangles, sorted.
    /// Hits closer than `merge` to each other (a ray through a shared edge or vertex) count once.
    pub fn ray_hits(&self, o: Point3, u: Point3, merge: f64) -> Vec<f64> {
        let inv = [1.0 / u[0], 1.0 / u[1], 1.0 / u[2]];
        let mut hits = Vec::new();
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let nd = self.nodes[i];
            if !slab(nd.lo, nd.hi, o, inv) {
                continue;
            }
            if nd.count > 0 {
                for t in &self.tris[nd.start as usize..(nd.start + nd.count) as usize] {
                    if let Some(d) = intersect(o, u, t) {
                        hits.push(d);
                    }
                }
            } else {
                stack.push(nd.start as usize);
                stack.push(nd.start as usize + 1);
            }
        }
        hits.sort_by(f64::total_cmp);
        hits.dedup_by(|a, b| (*a - *b).abs() <= merge);
        hits
    }
}

impl Bvh {
    /// The closest point of the surface to `q` and its squared distance (None: no triangles).
    pub fn closest_point(&self, q: Point3) -> Option<(f64, Point3)> {
        self.closest_face(q).map(|(d2, c, _)| (d2, c))
    }

    /// [`Bvh::closest_point`] with the mesh face it lies on.
    pub fn closest_face(&self, q: Point3) -> Option<(f64, Point3, usize)> {
        self.closest_face_near(q, None)
    }

    /// [`Bvh::closest_face`] starting from mesh face `hint` (a likely answer, e.g. the last
    /// one of a point that moved a little): its distance prunes the search from the start.
    pub fn closest_face_near(
        &self,
        q: Point3,
        hint: Option<usize>,
    ) -> Option<(f64, Point3, usize)> {
        if self.tris.is_empty() {
            return None;
        }
        let mut best = (f64::INFINITY, [0.0; 3], 0usize);
        if let Some(f) = hint.filter(|&f| f < self.slot.len()) {
            let c = closest_on_triangle(q, &self.tris[self.slot[f] as usize]);
            let d = sub(c, q);
            best = (dot(d, d), c, f);
        }
        // Nearer child pushed last, with its box distance (computed once). Each level pops
        // one node and pushes at most two, so the stack holds at most depth + 1 ≤ 65 nodes
        // (median splits: depth ≤ log2 of the count).
        let mut stack = [(0usize, 0.0f64); 72];
        stack[0].1 = box_distance2(self.nodes[0].lo, self.nodes[0].hi, q);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (i, d2) = stack[top];
            if d2 >= best.0 {
                continue;
            }
            let nd = self.nodes[i];
            if nd.count > 0 {
                let range = nd.start as usize..(nd.start + nd.count) as usize;
                for ((t, &f), pl) in self.tris[range.clone()]
                    .iter()
                    .zip(&self.faces[range.clone()])
                    .zip(&self.planes[range])
                {
                    // The plane's distance bounds the triangle's from below.
                    let h = (pl[0] * q[0] + pl[1] * q[1] + pl[2] * q[2] - pl[3]).abs() - pl[4];
                    if h > 0.0 && h * h >= best.0 {
                        continue;
                    }
                    let c = closest_on_triangle(q, t);
                    let d = sub(c, q);
                    let d2 = dot(d, d);
                    if d2 < best.0 {
                        best = (d2, c, f as usize);
                    }
                }
            } else {
                let (l, r) = (nd.start as usize, nd.start as usize + 1);
                let (dl, dr) = (
                    box_distance2(self.nodes[l].lo, self.nodes[l].hi, q),
                    box_distance2(self.nodes[r].lo, self.nodes[r].hi, q),
                );
                let (far, near) = if dl < dr {
                    ((r, dr), (l, dl))
                } else {
                    ((l, dl), (r, dr))
                };
                if far.1 < best.0 {
                    stack[top] = far;
                    top += 1;
                }
                if near.1 < best.0 {
                    stack[top] = near;
                    top += 1;
                }
            }
        }
        Some(best)
    }
}

/// Squared distance from `q` to the box [lo, hi] (0 inside).
#[inline]
fn box_distance2(lo: Point3, hi: Point3, q: Point3) -> f64 {
    (0..3)
        .map(|k| {
            let d = (lo[k] - q[k]).max(0.0).max(q[k] - hi[k]);
            d * d
        })
        .sum()
}

/// The point of triangle t closest to p (Ericson's Voronoi-region walk).
pub fn closest_on_triangle(p: Point3, t: &[Point3; 3]) -> Point3 {
    closest_on_triangle_region(p, t).0
}

/// Where on a triangle its closest point to a query lies (corners and edges numbered as
/// the triangle's: edge k runs from corner k to corner k + 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    Vertex(usize),
    Edge(usize),
    Inside,
    /// A zero-area triangle (the closest point of its edges).
    Degenerate,
}

/// [`closest_on_triangle`] with the region the point lies in (Ericson, "Real-Time
/// Collision Detection", §5.1.5: the Voronoi regions of the corners, edges and face).
#[inline]
pub fn closest_on_triangle_region(p: Point3, t: &[Point3; 3]) -> (Point3, Region) {
    let [a, b, c] = *t;
    let (ab, ac, ap) = (sub(b, a), sub(c, a), sub(p, a));
    let (d1, d2) = (dot(ab, ap), dot(ac, ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Region::Vertex(0));
    }
    let bp = sub(p, b);
    let (d3, d4) = (dot(ab, bp), dot(ac, bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Region::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (add(a, scale(ab, v)), Region::Edge(0));
    }
    let cp = sub(p, c);
    let (d5, d6) = (dot(ab, cp), dot(ac, cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Region::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (add(a, scale(ac, w)), Region::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (add(b, scale(sub(c, b), w)), Region::Edge(1));
    }
    let denom = va + vb + vc;
    if denom == 0.0 || !denom.is_finite() {
        // A degenerate (zero-area) triangle: the closest point of its three edges.
        let on_segment = |u: Point3, v: Point3| {
            let e = sub(v, u);
            let l = dot(e, e);
            let s = if l > 0.0 {
                (dot(sub(p, u), e) / l).clamp(0.0, 1.0)
            } else {
                0.0
            };
            add(u, scale(e, s))
        };
        let d2 = |x: Point3| dot(sub(x, p), sub(x, p));
        let c = [on_segment(a, b), on_segment(b, c), on_segment(c, a)]
            .into_iter()
            .min_by(|x, y| d2(*x).total_cmp(&d2(*y)))
            .expect("three edges");
        return (c, Region::Degenerate);
    }
    let (v, w) = (vb / denom, vc / denom);
    (add(a, add(scale(ab, v), scale(ac, w))), Region::Inside)
}

fn bounds(tris: &[([Point3; 3], u32)]) -> (Point3, Point3) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (t, _) in tris {
        for p in t {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    (lo, hi)
}

fn build(
    nodes: &mut Vec<Node>,
    at: usize,
    tris: &mut [([Point3; 3], u32)],
    start: usize,
    end: usize,
) {
    let (lo, hi) = bounds(&tris[start..end]);
    nodes[at].lo = lo;
    nodes[at].hi = hi;
    if end - start <= LEAF {
        nodes[at].start = start as u32;
        nodes[at].count = (end - start) as u32;
        return;
    }
    let ax = (0..3)
        .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
        .unwrap();
    let mid = (start + end) / 2;
    let key = |(t, _): &([Point3; 3], u32)| t[0][ax] + t[1][ax] + t[2][ax];
    tris[start..end].select_nth_unstable_by(mid - start, |a, b| key(a).total_cmp(&key(b)));
    let left = nodes.len();
    nodes.push(Node {
        lo: [0.0; 3],
        hi: [0.0; 3],
        start: 0,
        count: 0,
    });
    nodes.push(Node {
        lo: [0.0; 3],
        hi: [0.0; 3],
        start: 0,
        count: 0,
    });
    nodes[at].start = left as u32;
    nodes[at].count = 0;
    build(nodes, left, tris, start, mid);
    build(nodes, left + 1, tris, mid, end);
}

#[inline]
fn slab(lo: Point3, hi: Point3, o: Point3, inv: Point3) -> bool {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        let (a, b) = ((lo[k] - o[k]) * inv[k], (hi[k] - o[k]) * inv[k]);
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        // NaN (0 · ∞ on a box face) must not reject the box.
        if a > t0 {
            t0 = a;
        }
        if b < t1 {
            t1 = b;
        }
    }
    t0 <= t1 * (1.0 + 1e-12) + 1e-300
}

/// Möller–Trumbore, with edges included (a ray through an edge hits both neighbours; the
/// caller merges equal distances).
#[inline]
fn intersect(o: Point3, u: Point3, t: &[Point3; 3]) -> Option<f64> {
    let e1 = sub(t[1], t[0]);
    let e2 = sub(t[2], t[0]);
    let p = cross(u, e2);
    let det = dot(e1, p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = sub(o, t[0]);
    let a = dot(s, p) * inv;
    let eps = 1e-12;
    if !(-eps..=1.0 + eps).contains(&a) {
        return None;
    }
    let q = cross(s, e1);
    let b = dot(u, q) * inv;
    if b < -eps || a + b > 1.0 + eps {
        return None;
    }
    let d = dot(e2, q) * inv;
    (d > 0.0).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::norm;
    use crate::mesh::primitives::{icosphere, unit_cube};

    #[test]
    fn closest_points_on_slivers_are_exact() {
        // Needles whose computed normals are rounding noise: the plane bound must still
        // never reject the closest triangle (brute force is the truth).
        let mut state = 3u64;
        let mut u = || crate::random::lcg(&mut state);
        let mut v = Vec::new();
        let mut f = Vec::new();
        for i in 0..200u32 {
            let a = [u(), u(), u()];
            let d = [u() - 0.5, u() - 0.5, u() - 0.5];
            let t = 1e-15 * (u() - 0.5);
            let b = [a[0] + d[0], a[1] + d[1], a[2] + d[2]];
            let c = [
                a[0] + 0.5 * d[0] + t,
                a[1] + 0.5 * d[1] - t,
                a[2] + 0.5 * d[2],
            ];
            v.extend([a, b, c]);
            f.push([3 * i, 3 * i + 1, 3 * i + 2]);
        }
        let m = TriMesh::new(v, f).unwrap();
        let bvh = Bvh::new(&m);
        for _ in 0..2000 {
            let q = [1.4 * u() - 0.2, 1.4 * u() - 0.2, 1.4 * u() - 0.2];
            let truth = (0..m.face_count())
                .map(|f| {
                    let d = sub(closest_on_triangle(q, &m.triangle(f)), q);
                    dot(d, d)
                })
                .fold(f64::INFINITY, f64::min);
            let (d2, _, _) = bvh.closest_face(q).unwrap();
            assert!(
                (d2.sqrt() - truth.sqrt()).abs() <= 1e-12,
                "{q:?}: {d2} vs {truth}"
            );
        }
    }

    #[test]
    fn the_region_names_the_corner_edge_or_inside() {
        // The triangle (0,0,0), (1,0,0), (0,1,0) and points above its Voronoi regions.
        let t = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let cases = [
            ([-1.0, -1.0, 0.5], Region::Vertex(0), [0.0, 0.0, 0.0]),
            ([2.0, -0.1, 0.5], Region::Vertex(1), [1.0, 0.0, 0.0]),
            ([-0.1, 2.0, -0.5], Region::Vertex(2), [0.0, 1.0, 0.0]),
            ([0.5, -1.0, 0.3], Region::Edge(0), [0.5, 0.0, 0.0]),
            ([1.0, 1.0, 0.0], Region::Edge(1), [0.5, 0.5, 0.0]),
            ([-2.0, 0.25, 1.0], Region::Edge(2), [0.0, 0.25, 0.0]),
            ([0.2, 0.3, -4.0], Region::Inside, [0.2, 0.3, 0.0]),
        ];
        for (q, region, c) in cases {
            let (p, r) = closest_on_triangle_region(q, &t);
            assert_eq!(r, region, "{q:?}");
            assert!(norm(sub(p, c)) < 1e-15, "{q:?}: {p:?}");
        }
    }

    #[test]
    fn rays_from_the_centre_hit_once() {
        let s = icosphere(3, 2.0);
        let b = Bvh::new(&s);
        // A golden-angle spiral of directions (sphere::directions stands above this layer).
        for i in 0..500 {
            let z = 1.0 - (2 * i + 1) as f64 / 500.0;
            let (r, phi) = ((1.0 - z * z).sqrt(), i as f64 * 2.399_963_229_728_653);
            let u = [r * phi.cos(), r * phi.sin(), z];
            let h = b.ray_hits([0.0; 3], u, 1e-9);
            assert_eq!(h.len(), 1, "{u:?}: {h:?}");
            assert!(h[0] <= 2.0 + 1e-12 && h[0] > 1.9);
        }
        // Through the cube's edges and corners: one hit after merging.
        let c = Bvh::new(&unit_cube());
        for u in [
            [1.0, 1.0, 0.0],
            [1.0, 1.0, 1.0],
            [1.0, 0.0, 0.0],
            [-1.0, 0.3, 0.2],
        ] {
            let n = crate::kernel::vector::normalize(u);
            let h = c.ray_hits([0.5; 3], n, 1e-9);
            assert_eq!(h.len(), 1, "{u:?}: {h:?}");
        }
    }
}
