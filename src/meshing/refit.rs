//! Fitting a coarse mesh to the dense surface it approximates, with its connectivity fixed
//! (the distance term of Hoppe et al., "Mesh optimization", SIGGRAPH 1993): every vertex of
//! the dense mesh is projected on the coarse one and grid points of the coarse faces on the
//! dense one (closest points, barycentric weights), and the coarse vertices solve the
//! least-squares problem Σ w_s |Σ_k b_sk V_k − x_s|² + λ|V − V_prev|² (sparse normal equations
//! on the coarse mesh's edge graph, Jacobi-preconditioned conjugate gradients). The weights
//! w_s = d_s^{p−2} make the iteration an iteratively reweighted least-squares fit of the L^p
//! distance, so a large p pulls on the worst samples the way the Hausdorff distance does;
//! each sample's weight is averaged with its last one, which removes plain IRLS's period-two
//! swing and lets a few rounds converge. Projections are exact (BVH) at the start and every
//! 8 rounds, and walks over the faces from the last closest face in between (a walk stops at a
//! local minimum of the distance, which a far start may mistake for the closest point: on
//! crushed grains with sharp corners, walking the first projections too raised the worst
//! grain's error at 1000 faces from 0.94 to 1.44 of MeshLab's).
//! A step that would flip or degenerate a face is halved until it does not; the iterate with
//! the lowest sampled symmetric Hausdorff distance wins, so the result is never worse than
//! the input by that measure.

use crate::error::{GkError, Result};
use crate::geometry::bvh::{closest_on_triangle_region, Bvh, Region};
use crate::kernel::vector::{cross, dot, norm, sub};
use crate::mesh::halfedge::VertexStar;
use crate::mesh::{bbox_diagonal, Point3, TriMesh};
use rayon::prelude::*;

/// Most points sampled on the coarse faces (beyond 7 per face) for their distance to the
/// dense surface.
const BACK_BUDGET: usize = 20_000;

/// Rounds without a new best after which the fit stops.
const STALL: usize = 8;

/// How the fit runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefitOptions {
    /// Reweighting rounds (0: no fit).
    pub iterations: usize,
    /// The exponent p of the fitted L^p distance (2: least squares).
    pub power: f64,
    /// Damping λ towards the previous positions, relative to the mean sample weight per
    /// vertex (keeps vertices with few samples in place).
    pub damping: f64,
    /// The share of a sample's last weight kept in its next one (0: the plain IRLS weight
    /// d^{p−2}). Plain IRLS on an L^p with p > 2 swings with period two: the worst samples
    /// pull hard, overshoot, and let go the round after. Averaging each sample's weight over
    /// rounds damps the swing, so the fit converges in a few rounds.
    pub weight_memory: f64,
    /// At most about this many dense vertices are sampled (a fixed pseudo-random subset;
    /// `None`: all of them). The fit's cost grows with the samples, its accuracy hardly
    /// beyond a few tens per coarse vertex.
    pub forward_budget: Option<usize>,
}

impl Default for RefitOptions {
    fn default() -> Self {
        RefitOptions {
            iterations: 8,
            power: 6.0,
            damping: 0.25,
            weight_memory: 0.5,
            forward_budget: None,
        }
    }
}

/// The outcome: the best mesh and its sampled symmetric Hausdorff distance (dense vertices
/// and coarse face grids) before the fit and after it. `hausdorff_after` is exact when no
/// round improved on the input and otherwise an upper bound (the distances of walks, each
/// to some face of the mesh); it is never above `hausdorff_before`.
#[derive(Clone, Debug)]
pub struct Refit {
    pub mesh: TriMesh,
    pub hausdorff_before: f64,
    pub hausdorff_after: f64,
}

/// The dense surface prepared for fitting: its BVH (exact projections) and adjacency
/// (walks). It depends on the dense mesh alone, so it can be built while the coarse mesh is
/// being made.
pub struct Surface<'a> {
    mesh: &'a TriMesh,
    bvh: Bvh,
    adjacency: Adjacency,
}

impl<'a> Surface<'a> {
    pub fn new(mesh: &'a TriMesh) -> Self {
        Surface {
            mesh,
            bvh: Bvh::new(mesh),
            adjacency: Adjacency::new(mesh),
        }
    }
}

/// Fits `coarse`'s vertex positions to `dense` (connectivity kept; vertices with
/// `fixed[v]` do not move).
pub fn refit(
    coarse: &TriMesh,
    dense: &TriMesh,
    fixed: Option<&[bool]>,
    o: &RefitOptions,
) -> Result<Refit> {
    refit_to(coarse, &Surface::new(dense), fixed, o)
}

/// [`refit`] onto a prepared dense surface.
pub fn refit_to(
    coarse: &TriMesh,
    dense: &Surface,
    fixed: Option<&[bool]>,
    o: &RefitOptions,
) -> Result<Refit> {
    if coarse.face_count() == 0 || dense.mesh.face_count() == 0 {
        // Nothing to project onto (found by fuzzing: a decimation that removed every face).
        return Err(GkError::InvalidMesh(
            "refit needs faces on both meshes".into(),
        ));
    }
    let diag = bbox_diagonal(coarse.vertices());
    let graph = Graph::new(coarse);
    let mut current = coarse.clone();
    // The best iterate and its distance (exact at round 0, an upper bound after a walk).
    let mut best: Option<(TriMesh, f64)> = None;
    let mut before = 0.0;
    let coarse_adjacency = Adjacency::new(coarse);
    let mut hints = Hints::new(coarse, dense.mesh.vertex_count(), o.forward_budget);
    let mut stale = 0;
    let mut weights = Vec::new();
    for it in 0..=o.iterations {
        // Exact BVH projections at the start and now and then; walks from the last closest
        // faces between and at the end (the last round only picks the best iterate).
        let exact = it == 0 || (it % EXACT_EVERY == 0 && it < o.iterations);
        let proj = project(&current, &coarse_adjacency, dense, &mut hints, exact);
        // A walk ends at a local minimum, so its distances bound the exact ones from above.
        let h = proj.iter().map(|p| p.3).fold(0.0, f64::max);
        if it == 0 {
            before = h;
        }
        if best.as_ref().is_none_or(|b| h < b.1) {
            best = Some((current.clone(), h));
            stale = 0;
        } else {
            stale += 1;
        }
        if it == o.iterations || stale >= STALL {
            break;
        }
        let Some(next) = step(&current, &proj, &graph, fixed, o, diag, &mut weights) else {
            break;
        };
        current = next;
    }
    // A walk ends on some face of the mesh, so its distances bound the exact ones from
    // above: the winner's distance is at most its `h`, and a later iterate wins only below
    // the input's exact distance, so the fit is never worse than its input.
    let (mesh, after) = best.expect("iteration 0");
    Ok(Refit {
        mesh,
        hausdorff_before: before,
        hausdorff_after: after,
    })
}

/// SplitMix64's finaliser: a fixed pseudo-random choice of the sampled dense vertices.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Dense vertices per parallel task of the forward projections.
const FORWARD_CHUNK: usize = 512;

/// Rounds between exact (BVH) projections (the walks' starts are reset to the true closest
/// faces).
const EXACT_EVERY: usize = 8;

/// Each face's neighbours across its three edges (`u32::MAX` on a boundary), and every
/// vertex's star for the ring check.
struct Adjacency {
    across: Vec<[u32; 3]>,
    star: VertexStar,
}

impl Adjacency {
    fn new(m: &TriMesh) -> Self {
        let star = VertexStar::new(m);
        let across = m
            .faces()
            .iter()
            .map(|t| [0, 1, 2].map(|k| star.unique(t[(k + 1) % 3], t[k]).unwrap_or(u32::MAX)))
            .collect();
        Adjacency { across, star }
    }
}

/// The closest point to `q` found by walking over `m` from face `start`, by descent: while
/// the closest point on the current face lies on one of its edges, to the face across it if
/// that is closer; on a corner, to the closest face around the corner; inside the face it is
/// a local minimum of the distance (the surface near it is that face), and so is a point of
/// an edge whose other face is no closer.
fn walk(m: &TriMesh, adj: &Adjacency, q: Point3, start: usize) -> (f64, Point3, usize) {
    let dist = |f: usize| {
        let (c, r) = closest_on_triangle_region(q, &m.triangle(f));
        let d = sub(c, q);
        (dot(d, d), c, r)
    };
    let (mut d2, mut c, mut region) = dist(start);
    let mut f = start;
    for _ in 0..256 {
        let mut next = (f, d2, c, region);
        let mut try_face = |g: u32| {
            if g != u32::MAX && g as usize != f {
                let (dg, cg, rg) = dist(g as usize);
                if dg < next.1 {
                    next = (g as usize, dg, cg, rg);
                }
            }
        };
        match region {
            Region::Inside => break,
            Region::Edge(k) => try_face(adj.across[f][k]),
            Region::Vertex(k) => {
                for &(_, g) in adj.star.of(m.faces()[f][k]) {
                    try_face(g);
                }
            }
            Region::Degenerate => {
                for &v in &m.faces()[f] {
                    for &(_, g) in adj.star.of(v) {
                        try_face(g);
                    }
                }
            }
        }
        if next.0 == f {
            break;
        }
        (f, d2, c, region) = next;
    }
    (d2, c, f)
}

/// A coarse face, barycentric weights on it, the point it should reach, and the distance.
type Pair = (usize, [f64; 3], Point3, f64);

/// The pairs of the two one-sided distances: dense vertices with their closest coarse
/// points, and points of the coarse faces with their closest dense points. Their largest
/// distance is the symmetric Hausdorff distance so sampled.
fn project(
    m: &TriMesh,
    adjacency: &Adjacency,
    dense: &Surface,
    hints: &mut Hints,
    exact: bool,
) -> Vec<Pair> {
    let bvh = exact.then(|| Bvh::new(m));
    let samples = dense.mesh.vertices();
    // In fixed chunks (the same on any thread count), each sample's first exact search
    // starts from the last sample's face: consecutive vertices of a mesh are mostly near
    // each other, and a near start prunes the search from the first box.
    let bvh = bvh.as_ref();
    let mut proj: Vec<Pair> = hints
        .forward
        .par_chunks_mut(FORWARD_CHUNK)
        .flat_map_iter(|chunk| {
            let mut last = None;
            chunk.iter_mut().map(move |(s, hint)| {
                let x = samples[*s as usize];
                let (d2, c, f) = match bvh {
                    None => walk(m, adjacency, x, hint.unwrap_or(0)),
                    Some(b) => b.closest_face_near(x, hint.or(last)).expect("faces"),
                };
                *hint = Some(f);
                last = Some(f);
                (f, barycentric(c, m.triangle(f)), x, d2.sqrt())
            })
        })
        .collect();
    if hints.back.iter().any(|b| b.2.is_none()) {
        seed_back(&proj, &dense.adjacency.star, hints);
    }
    let back: Vec<(Point3, f64)> = hints
        .back
        .par_iter_mut()
        .with_min_len(256)
        .map(|(f, b, hint)| {
            let tri = m.triangle(*f);
            let p = [0, 1, 2].map(|k| b[0] * tri[0][k] + b[1] * tri[1][k] + b[2] * tri[2][k]);
            let (d2, y, g) = match (exact, *hint) {
                (false, Some(h)) => walk(dense.mesh, &dense.adjacency, p, h),
                _ => dense.bvh.closest_face_near(p, *hint).expect("faces"),
            };
            *hint = Some(g);
            (y, d2.sqrt())
        })
        .collect();
    let back = hints.uses.iter().map(|&(f, b, k)| {
        let (y, d) = back[k as usize];
        (f, b, y, d)
    });
    proj.extend(back);
    proj
}

/// The last closest face of every sample, to start the next search from (the coarse mesh
/// moves a little per iteration), and the fixed barycentric sample points of the coarse
/// faces.
struct Hints {
    /// The dense vertices sampled, each with its last closest coarse face.
    forward: Vec<(u32, Option<usize>)>,
    /// The distinct points of the faces' grids (a coarse vertex or a point of an edge that
    /// both faces grid alike is one point), each on one face, with its last closest face.
    back: Vec<(usize, [f64; 3], Option<usize>)>,
    /// Every face's grid points: face, weights and which of `back` it is. A point shared by
    /// k faces pulls on each of them, so it is projected once and used k times.
    uses: Vec<(usize, [f64; 3], u32)>,
    /// Each face's grid order r.
    order: Vec<u8>,
}

/// Starting faces for the back samples' first projection, which has no last closest face:
/// for a grid point, a dense face at the dense vertex whose projection on the grid point's
/// face landed in the grid cell of the point or of a neighbour (the nearest such; none
/// when no dense vertex landed there). A near start bounds the BVH search from the first
/// box on.
fn seed_back(forward: &[Pair], dense_star: &VertexStar, hints: &mut Hints) {
    // Each face's grid nodes, in one flat array: the nearest forward sample to each.
    let mut start = Vec::with_capacity(hints.order.len() + 1);
    start.push(0usize);
    for &r in &hints.order {
        let r = r as usize;
        start.push(start.last().unwrap() + (r + 1) * (r + 1));
    }
    let node = |f: usize, w: [f64; 3]| {
        let r = hints.order[f] as usize;
        let rf = r as f64;
        let mut i = (w[0] * rf).round().clamp(0.0, rf) as usize;
        let mut j = (w[1] * rf).round().clamp(0.0, rf) as usize;
        while i + j > r {
            if i > j {
                i -= 1;
            } else {
                j -= 1;
            }
        }
        (i, j)
    };
    let mut nearest = vec![(f64::INFINITY, u32::MAX); *start.last().unwrap()];
    for (s, p) in forward.iter().enumerate() {
        let (f, w) = (p.0, p.1);
        let r = hints.order[f] as usize;
        let (i, j) = node(f, w);
        let d2 = (w[0] - i as f64 / r as f64).powi(2) + (w[1] - j as f64 / r as f64).powi(2);
        let cell = &mut nearest[start[f] + i * (r + 1) + j];
        if d2 < cell.0 {
            *cell = (d2, s as u32);
        }
    }
    let first = |v: u32| dense_star.of(v).first().map(|&(_, g)| g as usize);
    let (sampled, order) = (&hints.forward, &hints.order);
    hints
        .back
        .par_iter_mut()
        .with_min_len(256)
        .filter(|b| b.2.is_none())
        .for_each(|(f, b, hint)| {
            let r = order[*f] as isize;
            let (i, j) = node(*f, *b);
            let (i, j) = (i as isize, j as isize);
            let near = [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (1, -1), (-1, 1)]
                .iter()
                .map(|&(di, dj)| (i + di, j + dj))
                .filter(|&(a, c)| a >= 0 && c >= 0 && a + c <= r)
                .map(|(a, c)| nearest[start[*f] + (a * (r + 1) + c) as usize])
                .find(|c| c.1 != u32::MAX);
            *hint = near.and_then(|(_, s)| first(sampled[s as usize].0));
        });
}

/// Where a grid point lies: on a coarse vertex, on an edge (its ends sorted, the grid order
/// and the steps from the first end), or inside its face.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum GridPoint {
    Vertex(u32),
    Edge(u32, u32, usize, usize),
    Inside,
}

fn grid_point(t: [u32; 3], steps: [usize; 3], r: usize) -> GridPoint {
    match steps.map(|s| s == 0) {
        // Two zero weights: the third corner.
        [true, true, _] => GridPoint::Vertex(t[2]),
        [true, _, true] => GridPoint::Vertex(t[1]),
        [_, true, true] => GridPoint::Vertex(t[0]),
        zeros => match zeros.iter().position(|&z| z) {
            // One zero weight: on the edge of the other two corners.
            Some(z) => {
                let (a, b) = ((z + 1) % 3, (z + 2) % 3);
                let (lo, hi) = if t[a] < t[b] { (a, b) } else { (b, a) };
                GridPoint::Edge(t[lo], t[hi], r, steps[hi])
            }
            None => GridPoint::Inside,
        },
    }
}

impl Hints {
    /// The dense vertices, or about `budget` of them (a fixed pseudo-random subset); coarse
    /// faces get barycentric grids of order r ≥ 2 with about as many points in all as there
    /// are dense samples, spread by area.
    fn new(m: &TriMesh, dense_vertices: usize, budget: Option<usize>) -> Self {
        let stride = budget.map_or(1, |b| dense_vertices.div_ceil(b.max(1)).max(1)) as u64;
        let forward: Vec<(u32, Option<usize>)> = (0..dense_vertices as u32)
            .filter(|&v| stride == 1 || mix(v as u64) % stride == 0)
            .map(|v| (v, None))
            .collect();
        let samples = forward.len();
        let areas: Vec<f64> = (0..m.face_count())
            .map(|f| {
                let t = m.triangle(f);
                norm(cross(sub(t[1], t[0]), sub(t[2], t[0])))
            })
            .collect();
        let total: f64 = areas.iter().sum::<f64>().max(f64::MIN_POSITIVE);
        let budget = samples.clamp(7 * m.face_count(), BACK_BUDGET.max(7 * m.face_count())) as f64;
        let mut back = Vec::new();
        let mut uses = Vec::new();
        let mut seen = std::collections::HashMap::new();
        let mut order = Vec::with_capacity(areas.len());
        for (f, &a) in areas.iter().enumerate() {
            let r = ((2.0 * budget * a / total).sqrt().ceil() as usize).clamp(2, 64);
            order.push(r as u8);
            for i in 0..=r {
                for j in 0..=r - i {
                    let steps = [i, j, r - i - j];
                    let b = steps.map(|s| s as f64 / r as f64);
                    let key = grid_point(m.faces()[f], steps, r);
                    let fresh = back.len() as u32;
                    let k = if key == GridPoint::Inside {
                        fresh
                    } else {
                        *seen.entry(key).or_insert(fresh)
                    };
                    if k == fresh {
                        back.push((f, b, None));
                    }
                    uses.push((f, b, k));
                }
            }
        }
        Hints {
            forward,
            back,
            uses,
            order,
        }
    }
}

/// The symmetric sparsity pattern of the coarse mesh: each vertex, then its neighbours,
/// sorted.
struct Graph {
    offsets: Vec<usize>,
    cols: Vec<u32>,
    /// Each face's 3×3 block: where entry (i, j) of its vertices lies in `cols`.
    blocks: Vec<[usize; 9]>,
}

impl Graph {
    fn new(m: &TriMesh) -> Self {
        let n = m.vertex_count();
        let mut adj: Vec<Vec<u32>> = (0..n as u32).map(|v| vec![v]).collect();
        for t in m.faces() {
            for k in 0..3 {
                adj[t[k] as usize].push(t[(k + 1) % 3]);
                adj[t[(k + 1) % 3] as usize].push(t[k]);
            }
        }
        let mut offsets = vec![0];
        let mut cols = Vec::new();
        for mut a in adj {
            a.sort_unstable();
            a.dedup();
            cols.extend(a);
            offsets.push(cols.len());
        }
        let mut g = Graph {
            offsets,
            cols,
            blocks: Vec::new(),
        };
        g.blocks = m
            .faces()
            .iter()
            .map(|t| std::array::from_fn(|e| g.index(t[e / 3] as usize, t[e % 3])))
            .collect();
        g
    }

    fn index(&self, i: usize, j: u32) -> usize {
        let row = &self.cols[self.offsets[i]..self.offsets[i + 1]];
        self.offsets[i] + row.binary_search(&j).expect("edge in the pattern")
    }
}

/// One reweighted least-squares solve; `None` when no admissible step exists.
fn step(
    m: &TriMesh,
    proj: &[Pair],
    g: &Graph,
    fixed: Option<&[bool]>,
    o: &RefitOptions,
    diag: f64,
    memory: &mut Vec<f64>,
) -> Option<TriMesh> {
    let v = m.vertices();
    let n = v.len();
    let rms = (proj.iter().map(|p| p.3 * p.3).sum::<f64>() / proj.len() as f64).sqrt();
    if rms <= 1e-15 * diag {
        return None;
    }
    let floor = 1e-3 * rms;
    // d^{p−2} for p = 6 (the default) and 4 without powf.
    let exponent = o.power - 2.0;
    let weight = |d: f64| {
        let x = d.max(floor) / rms;
        if exponent == exponent.round() && (0.0..=16.0).contains(&exponent) {
            x.powi(exponent as i32)
        } else {
            x.powf(exponent)
        }
    };
    // The pairs come in the same order every round (dense vertices, then face samples);
    // the first round starts from the least-squares weight 1.
    if memory.len() != proj.len() {
        memory.clear();
        memory.resize(proj.len(), 1.0);
    }
    let keep = o.weight_memory.clamp(0.0, 1.0);
    let mut a = vec![0.0; g.cols.len()];
    let mut rhs = vec![[0.0; 3]; n];
    let mut total = 0.0;
    for (&(f, b, x, d), last) in proj.iter().zip(memory.iter_mut()) {
        let w = keep * *last + (1.0 - keep) * weight(d);
        *last = w;
        total += w;
        let t = m.faces()[f];
        let block = &g.blocks[f];
        for i in 0..3 {
            let vi = t[i] as usize;
            for j in 0..3 {
                a[block[3 * i + j]] += w * b[i] * b[j];
            }
            for k in 0..3 {
                rhs[vi][k] += w * b[i] * x[k];
            }
        }
    }
    let lambda = o.damping * total / n as f64;
    for i in 0..n {
        let is_fixed = fixed.is_some_and(|f| f[i]);
        let l = if is_fixed {
            1e6 * lambda.max(1.0)
        } else {
            lambda
        };
        a[g.index(i, i as u32)] += l;
        for k in 0..3 {
            rhs[i][k] += l * v[i][k];
        }
    }
    let mut target = conjugate_gradient(g, &a, &rhs, v);
    if let Some(f) = fixed {
        for (i, _) in f.iter().enumerate().filter(|(_, &x)| x) {
            target[i] = v[i];
        }
    }
    // Halve the step until no face flips or degenerates.
    let mut t = 1.0;
    for _ in 0..8 {
        let moved: Vec<Point3> = v
            .iter()
            .zip(&target)
            .map(|(p, q)| [0, 1, 2].map(|k| p[k] + t * (q[k] - p[k])))
            .collect();
        if admissible(m, &moved, diag) {
            return TriMesh::new(moved, m.faces().to_vec()).ok();
        }
        t *= 0.5;
    }
    None
}

fn admissible(m: &TriMesh, moved: &[Point3], diag: f64) -> bool {
    let eps = 1e-13 * diag * diag;
    m.faces().iter().all(|t| {
        let p = t.map(|i| m.vertices()[i as usize]);
        let q = t.map(|i| moved[i as usize]);
        let n0 = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let n1 = cross(sub(q[1], q[0]), sub(q[2], q[0]));
        norm(n1) > eps && dot(n0, n1) > 0.0
    })
}

/// Barycentric coordinates of `c` (a point of the triangle) in `t`.
fn barycentric(c: Point3, t: [Point3; 3]) -> [f64; 3] {
    let (e0, e1, ep) = (sub(t[1], t[0]), sub(t[2], t[0]), sub(c, t[0]));
    let (d00, d01, d11) = (dot(e0, e0), dot(e0, e1), dot(e1, e1));
    let (d20, d21) = (dot(ep, e0), dot(ep, e1));
    let den = d00 * d11 - d01 * d01;
    if den <= 0.0 {
        return [1.0 / 3.0; 3];
    }
    let bv = (d11 * d20 - d01 * d21) / den;
    let bw = (d00 * d21 - d01 * d20) / den;
    [1.0 - bv - bw, bv, bw]
}

/// Solves A X = B (A symmetric positive definite in `g`'s pattern) for three right-hand
/// sides from the start `x0`.
fn conjugate_gradient(g: &Graph, a: &[f64], b: &[[f64; 3]], x0: &[Point3]) -> Vec<Point3> {
    let n = b.len();
    let mul = |x: &[[f64; 3]], out: &mut [[f64; 3]]| {
        for i in 0..n {
            let mut s = [0.0; 3];
            for e in g.offsets[i]..g.offsets[i + 1] {
                let j = g.cols[e] as usize;
                for k in 0..3 {
                    s[k] += a[e] * x[j][k];
                }
            }
            out[i] = s;
        }
    };
    let diag: Vec<f64> = (0..n).map(|i| a[g.index(i, i as u32)]).collect();
    let mut x = x0.to_vec();
    let mut ax = vec![[0.0; 3]; n];
    mul(&x, &mut ax);
    let mut r: Vec<[f64; 3]> = (0..n)
        .map(|i| [0, 1, 2].map(|k| b[i][k] - ax[i][k]))
        .collect();
    let mut z: Vec<[f64; 3]> = (0..n).map(|i| r[i].map(|v| v / diag[i])).collect();
    let mut p = z.clone();
    let dotk = |u: &[[f64; 3]], w: &[[f64; 3]]| {
        let mut s = [0.0; 3];
        for i in 0..n {
            for k in 0..3 {
                s[k] += u[i][k] * w[i][k];
            }
        }
        s
    };
    let mut rz = dotk(&r, &z);
    let bnorm = dotk(b, b);
    let mut ap = vec![[0.0; 3]; n];
    for _ in 0..(2 * n).clamp(50, 500) {
        let rr = dotk(&r, &r);
        if (0..3).all(|k| rr[k] <= 1e-20 * bnorm[k].max(1e-300)) {
            break;
        }
        mul(&p, &mut ap);
        let pap = dotk(&p, &ap);
        let alpha = [0, 1, 2].map(|k| if pap[k] > 0.0 { rz[k] / pap[k] } else { 0.0 });
        for i in 0..n {
            for k in 0..3 {
                x[i][k] += alpha[k] * p[i][k];
                r[i][k] -= alpha[k] * ap[i][k];
            }
            z[i] = [0, 1, 2].map(|k| r[i][k] / diag[i]);
        }
        let rz_new = dotk(&r, &z);
        let beta = [0, 1, 2].map(|k| if rz[k] > 0.0 { rz_new[k] / rz[k] } else { 0.0 });
        for i in 0..n {
            for k in 0..3 {
                p[i][k] = z[i][k] + beta[k] * p[i][k];
            }
        }
        rz = rz_new;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::{geodesic_sphere, icosahedron};

    #[test]
    fn an_inscribed_icosahedron_grows_towards_the_sphere() {
        // The unit icosahedron's vertices lie on the sphere and its faces inside: the best
        // L^p fit moves the vertices out, lowering the Hausdorff distance.
        let ico = icosahedron();
        let sphere = geodesic_sphere(24);
        let r = refit(&ico, &sphere, None, &RefitOptions::default()).unwrap();
        assert!(r.hausdorff_after < 0.8 * r.hausdorff_before, "{r:?}");
        let radius = norm(r.mesh.vertices()[0]);
        assert!(radius > 1.0, "{radius}");
        assert_eq!(r.mesh.faces(), ico.faces());
    }

    #[test]
    fn a_subset_of_the_samples_fits_too_and_always_the_same_one() {
        let ico = icosahedron();
        let sphere = geodesic_sphere(24);
        let o = RefitOptions {
            forward_budget: Some(200),
            ..Default::default()
        };
        assert!(sphere.vertex_count() > 1000);
        let r = refit(&ico, &sphere, None, &o).unwrap();
        assert!(r.hausdorff_after < 0.8 * r.hausdorff_before, "{r:?}");
        let again = refit(&ico, &sphere, None, &o).unwrap();
        assert_eq!(r.mesh.vertices(), again.mesh.vertices());
        let all = refit(&ico, &sphere, None, &RefitOptions::default()).unwrap();
        assert_ne!(r.mesh.vertices(), all.mesh.vertices());
    }

    #[test]
    fn fixed_vertices_stay() {
        let ico = icosahedron();
        let sphere = geodesic_sphere(12);
        let mut fixed = vec![false; 12];
        fixed[3] = true;
        let r = refit(&ico, &sphere, Some(&fixed), &RefitOptions::default()).unwrap();
        let d = norm(sub(r.mesh.vertices()[3], ico.vertices()[3]));
        assert!(d < 1e-9, "{d}");
    }
}
