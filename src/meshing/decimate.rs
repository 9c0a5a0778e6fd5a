//! Quadric edge-collapse decimation (Garland & Heckbert 1997) with MeshLab's options
//! (vcglib's `TriEdgeCollapseQuadric`, docs/design.md §4), plus guarantees MeshLab does not give.
//! [`Decimator`] is the algorithm alone; [`decimate`] (from [`super::simplify`]) is the
//! default path, which adds the fit to the input surface.
//!
//! Every vertex carries the sum of the plane quadrics of its faces (the plane of a face
//! weighted by its squared double area, as vcglib's `UseArea`), of planes orthogonal to the
//! face through its boundary edges (weight ½ × `boundary_weight`) and, with `planar_quadric`,
//! through all its edges (weight `planar_weight`). An edge collapse costs the quadric error
//! of the merged vertex at its placement, scaled to be independent of the mesh size
//! (10⁸/diag⁶, floored at 10⁻¹⁵ and then multiplied by the edge length so flat regions
//! collapse short edges first), divided by the worst resulting triangle quality
//! |e₁ × e₂|/max edge² clamped at `quality_threshold`, and with `preserve_normal` by
//! (1 + min(cos Δn, cos π/4))/2 over the surviving faces. Cheapest collapse first. The merged
//! vertex goes where vcglib puts it ([`Quadric::placement`]): the quadric's minimum, or when
//! the quadric is singular (flat and ridge regions) the best of the edge's midpoint and ends.
//!
//! Beyond MeshLab:
//! - a collapse that flips a face (its normal turns by 90° or more) or makes one degenerate is
//!   never done (MeshLab only penalises it with `preserve_normal`);
//! - on a closed 2-manifold input the Dey–Edelsbrunner link condition is always enforced (and
//!   on any input with `preserve_topology`), so the output is a closed 2-manifold of the same
//!   genus; a closed genus-0 mesh reaches any even target down to 4 faces;
//! - priorities are re-evaluated when popped (lazy update), so every collapse is taken at its
//!   current cost, and when the queue runs dry before the target all edges are queued again.

use super::quadric::Quadric;
use super::refit::RefitOptions;
use crate::error::{GkError, Result};
use crate::kernel::vector::{cross, dot, norm, normalize, scale, sub};
use crate::mesh::topology::EdgeTable;
use crate::mesh::{bbox_diagonal, validate, Point3, TriMesh};
use rayon::prelude::*;
use std::collections::BinaryHeap;

/// MeshLab's `meshing_decimation_quadric_edge_collapse` parameters and grainkit's; `Default`
/// is MeshLab's defaults with no target (set `target_faces` or `target_fraction`), the fit,
/// and the collapse order chosen for the input ([`CollapseOrder::Auto`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DecimateOptions {
    /// Faces to reach (`targetfacenum`); used when `target_fraction` is 0.
    pub target_faces: usize,
    /// Fraction of the input's faces to keep (`targetperc`, in (0, 1]); overrides
    /// `target_faces` when positive.
    pub target_fraction: f64,
    /// `qualitythr`: collapses whose worst triangle quality is below this are penalised
    /// (0 turns the quality penalty off).
    pub quality_threshold: f64,
    /// `preserveboundary`: vertices on boundary edges never move.
    pub preserve_boundary: bool,
    /// `boundaryweight`: multiplies the boundary-edge quadrics (base weight ½).
    pub boundary_weight: f64,
    /// `preservenormal`: penalise collapses that turn a face normal by more than π/4.
    pub preserve_normal: bool,
    /// `preservetopology`: enforce the link condition on every input (always enforced on
    /// closed 2-manifolds).
    pub preserve_topology: bool,
    /// `optimalplacement`: put the merged vertex at the quadric's minimum (else at the
    /// cheaper endpoint).
    pub optimal_placement: bool,
    /// `planarquadric`: add edge-orthogonal planes on every edge (keeps planar regions well
    /// shaped).
    pub planar_quadric: bool,
    /// `planarweight`.
    pub planar_weight: f64,
    /// `qualityweight`: scale each vertex quadric by 1 + 99·q² with q the per-vertex quality
    /// mapped to [0, 1] (needs per-vertex quality, see [`decimate_weighted`]).
    pub quality_weight: bool,
    /// grainkit's addition: rounds of fitting the decimated vertices to the input surface
    /// ([`super::refit`]: connectivity kept, never worse in the sampled symmetric Hausdorff
    /// distance; 8 by default). 0 with the greedy order gives MeshLab's algorithm alone.
    pub fit_iterations: usize,
    /// How collapses are ordered: MeshLab's one at a time, cheapest first, or in passes
    /// ([`super::fast_collapse`], closed 2-manifolds only; of the MeshLab options above only
    /// the target and `optimal_placement` are used), or (the default) in passes where they
    /// apply.
    pub order: CollapseOrder,
}

/// The order of the edge collapses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum CollapseOrder {
    /// `Passes` on a closed 2-manifold when no option only `Greedy` honours is set
    /// (`preserve_normal`, `planar_quadric`, `quality_weight`, a `quality_threshold` other
    /// than 0.3), else `Greedy`: the default.
    #[default]
    Auto,
    /// One collapse at a time from a priority queue, costs updated around each (MeshLab's
    /// algorithm, with its options).
    Greedy,
    /// Edges costed a pass at a time, sorted, and collapsed cheapest first, each vertex at
    /// most once a pass ([`super::fast_collapse`]): meshoptimizer's approach.
    Passes,
}

impl Default for DecimateOptions {
    fn default() -> Self {
        DecimateOptions {
            target_faces: 0,
            target_fraction: 0.0,
            quality_threshold: 0.3,
            preserve_boundary: false,
            boundary_weight: 1.0,
            preserve_normal: false,
            preserve_topology: false,
            optimal_placement: true,
            planar_quadric: false,
            planar_weight: 0.001,
            quality_weight: false,
            fit_iterations: RefitOptions::default().iterations,
            order: CollapseOrder::Auto,
        }
    }
}

impl DecimateOptions {
    /// MeshLab's defaults with a face target.
    pub fn to_faces(target_faces: usize) -> Self {
        DecimateOptions {
            target_faces,
            ..Default::default()
        }
    }

    /// The quality preset with a face target: MeshLab's greedy order on any input, then the
    /// fit on every input vertex (the lowest error, at about MeshLab's time).
    pub fn quality(target_faces: usize) -> Self {
        DecimateOptions {
            target_faces,
            order: CollapseOrder::Greedy,
            ..Default::default()
        }
    }

    /// The fast preset with a face target: collapses in passes, no fit (closed
    /// 2-manifolds).
    pub fn fast(target_faces: usize) -> Self {
        DecimateOptions {
            target_faces,
            order: CollapseOrder::Passes,
            fit_iterations: 0,
            ..Default::default()
        }
    }
}

/// The decimated mesh and what happened.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Decimation {
    /// The mesh (not serialized: write it as a file).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub mesh: TriMesh,
    /// The face count aimed at.
    #[cfg_attr(feature = "serde", serde(rename = "target"))]
    pub target_faces: usize,
    /// Whether the output has exactly `target_faces` faces. A closed mesh loses two faces
    /// per collapse, so an odd target ends one below it; a target below what the topology
    /// and the no-flip rule allow ends above it.
    pub reached: bool,
    pub collapses: usize,
    /// Whether the link condition was enforced.
    pub topology_checked: bool,
    /// Collapses refused because they would flip or degenerate a face (counted when popped).
    pub refused_geometry: usize,
    /// Collapses refused by the link condition.
    pub refused_topology: usize,
    /// With `fit_iterations`: the fit's sampled symmetric Hausdorff distance to the input
    /// before the fit, and after it (at most: see [`super::refit::Refit`]).
    pub hausdorff_before_fit: Option<f64>,
    pub hausdorff: Option<f64>,
}

pub use super::simplify::{decimate, decimate_weighted};

/// A decimator prepared for one mesh and one set of options: the options and the mesh
/// checked, the quadrics and the first queue built once for every pass.
#[derive(Clone)]
pub struct Decimator {
    start: State,
    target: usize,
    topology: bool,
}

/// One greedy pass: the decimation (no fit) and which of its vertices were frozen
/// (`preserve_boundary`).
#[derive(Clone, Debug)]
pub struct Pass {
    pub decimation: Decimation,
    pub frozen: Vec<bool>,
}

impl Decimator {
    /// Checks `options` and `mesh` (no repeated vertex in a face; `vertex_quality`, one
    /// finite value per vertex, needed by and only read with `quality_weight`) and builds the
    /// quadrics and the queue.
    pub fn new(
        mesh: &TriMesh,
        options: &DecimateOptions,
        vertex_quality: Option<&[f64]>,
    ) -> Result<Decimator> {
        let target = target_faces(mesh, options)?;
        check_options(options)?;
        if let Some(q) = vertex_quality {
            if q.len() != mesh.vertex_count() {
                return Err(GkError::InvalidArgument(format!(
                    "{} vertex qualities for {} vertices",
                    q.len(),
                    mesh.vertex_count()
                )));
            }
            if q.iter().any(|x| !x.is_finite()) {
                return Err(GkError::InvalidArgument(
                    "vertex qualities must be finite".into(),
                ));
            }
        } else if options.quality_weight {
            return Err(GkError::InvalidArgument(
                "quality_weight needs a per-vertex quality".into(),
            ));
        }
        if let Some(f) = mesh
            .faces()
            .iter()
            .position(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
        {
            return Err(GkError::InvalidMesh(format!(
                "face {f} repeats a vertex: repair the mesh before decimating"
            )));
        }
        let t = validate::topology(mesh);
        let closed_manifold = t.boundary_edges == 0
            && t.non_manifold_edges == 0
            && t.inconsistent_edges == 0
            && t.non_manifold_vertices == 0;
        let topology = options.preserve_topology || closed_manifold;
        Ok(Decimator {
            start: State::new(mesh, &t.edges, options, topology, vertex_quality),
            target,
            topology,
        })
    }

    /// The face count aimed at.
    pub fn target(&self) -> usize {
        self.target
    }

    /// Collapses edges cheapest first down to the target, recomputing the costs `update`
    /// names after each collapse: MeshLab's algorithm under [`Update::StarAndLink`].
    pub fn pass(&self, update: Update) -> Result<Pass> {
        self.clone().into_pass(update)
    }

    /// [`Decimator::pass`] without keeping the decimator (no copy of its state).
    pub fn into_pass(self, update: Update) -> Result<Pass> {
        let mut s = self.start;
        s.update = update;
        s.run(self.target);
        let reached = s.alive_faces == self.target;
        let (collapses, refused_geometry, refused_topology) =
            (s.collapses, s.refused_geometry, s.refused_topology);
        let (mesh, frozen) = s.into_mesh()?;
        Ok(Pass {
            decimation: Decimation {
                target_faces: self.target,
                reached,
                collapses,
                topology_checked: self.topology,
                refused_geometry,
                refused_topology,
                hausdorff_before_fit: None,
                hausdorff: None,
                mesh,
            },
            frozen,
        })
    }
}

/// Which queued collapses are recomputed after a collapse into vertex v.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Update {
    /// The edges of v and the edges opposite v in its faces (vcglib's rule).
    StarAndLink,
    /// The edges of v only; other stale costs are caught when popped.
    Star,
}

/// The face count `o` aims at on `mesh` (its target, or its fraction of the faces).
pub(crate) fn target_faces(mesh: &TriMesh, o: &DecimateOptions) -> Result<usize> {
    let f = mesh.face_count();
    if f == 0 {
        return Err(GkError::InvalidMesh("the mesh has no faces".into()));
    }
    if o.target_fraction != 0.0 {
        if !(o.target_fraction > 0.0 && o.target_fraction <= 1.0) {
            return Err(GkError::InvalidArgument(format!(
                "target fraction {} must be in (0, 1]",
                o.target_fraction
            )));
        }
        return Ok((f as f64 * o.target_fraction) as usize);
    }
    if o.target_faces == 0 {
        return Err(GkError::InvalidArgument(
            "set a target face count or a target fraction".into(),
        ));
    }
    Ok(o.target_faces)
}

fn check_options(o: &DecimateOptions) -> Result<()> {
    let finite_nonneg = |name: &str, v: f64| {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(GkError::InvalidArgument(format!(
                "{name} = {v} must be finite and ≥ 0"
            )))
        }
    };
    finite_nonneg("quality threshold", o.quality_threshold)?;
    finite_nonneg("boundary weight", o.boundary_weight)?;
    finite_nonneg("planar weight", o.planar_weight)
}

/// vcglib's `QuadricEpsilon`.
const QUADRIC_EPSILON: f64 = 1e-15;
/// cos(π/4): MeshLab's normal threshold with `preservenormal`.
const NORMAL_COSINE: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A queued collapse; valid while both endpoints keep the versions it was computed with.
#[derive(Clone, Copy, Debug)]
struct Entry {
    a: u32,
    b: u32,
    va: u32,
    vb: u32,
}

/// The heap key of entry `i` with cost `cost`: the cost's f32 bits (monotone for the
/// non-negative costs) above the entry index (ties: queued first, popped first), reversed so
/// `BinaryHeap` pops the cheapest. A compact key keeps the heap fast.
fn key(cost: f64, i: usize) -> std::cmp::Reverse<u64> {
    let c = if cost.is_nan() {
        f32::INFINITY
    } else {
        cost as f32
    };
    std::cmp::Reverse(((c.max(0.0).to_bits() as u64) << 32) | i as u64)
}

fn key_cost(k: u64) -> f32 {
    f32::from_bits((k >> 32) as u32)
}

#[derive(Clone)]
struct State {
    pos: Vec<Point3>,
    faces: Vec<[u32; 3]>,
    face_alive: Vec<bool>,
    /// Faces around each vertex.
    vf: Vec<Vec<u32>>,
    quadric: Vec<Quadric>,
    version: Vec<u32>,
    alive: Vec<bool>,
    frozen: Vec<bool>,
    boundary: Vec<bool>,
    heap: BinaryHeap<std::cmp::Reverse<u64>>,
    entries: Vec<Entry>,
    mark: Vec<u32>,
    stamp: u32,
    alive_faces: usize,
    // Parameters.
    scale: f64,
    area_eps: f64,
    quality_threshold: f64,
    normal_check: bool,
    optimal: bool,
    topology: bool,
    update: Update,
    // Statistics.
    collapses: usize,
    refused_geometry: usize,
    refused_topology: usize,
}

impl State {
    fn new(
        mesh: &TriMesh,
        edges: &EdgeTable,
        o: &DecimateOptions,
        topology: bool,
        quality: Option<&[f64]>,
    ) -> Self {
        let n = mesh.vertex_count();
        let pos = mesh.vertices().to_vec();
        let faces = mesh.faces().to_vec();
        let mut vf = vec![Vec::new(); n];
        for (f, t) in faces.iter().enumerate() {
            for &v in t {
                vf[v as usize].push(f as u32);
            }
        }
        let mut boundary = vec![false; n];
        // border[f][j]: edge (t[j], t[j+1]) of face f has no other face.
        let mut border = vec![[false; 3]; faces.len()];
        for (e, &(lo, hi)) in edges.edges.iter().enumerate() {
            if let [u] = edges.uses_of(e) {
                boundary[lo as usize] = true;
                boundary[hi as usize] = true;
                let t = faces[u.face as usize];
                let j = (0..3)
                    .find(|&j| t[j].min(t[(j + 1) % 3]) == lo && t[j].max(t[(j + 1) % 3]) == hi)
                    .expect("edge of its face");
                border[u.face as usize][j] = true;
            }
        }
        let frozen = if o.preserve_boundary {
            boundary.clone()
        } else {
            vec![false; n]
        };
        let diag = bbox_diagonal(&pos);
        let mut quadric = vec![Quadric::default(); n];
        let bw = 0.5 * o.boundary_weight;
        for (t, border) in faces.iter().zip(&border) {
            let p = t.map(|v| pos[v as usize]);
            let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let q = Quadric::plane(nrm, dot(nrm, p[0]));
            for &v in t {
                quadric[v as usize].add(&q);
            }
            for j in 0..3 {
                let (u, w) = (t[j], t[(j + 1) % 3]);
                if !border[j] && !o.planar_quadric {
                    continue;
                }
                let weight = if border[j] { bw } else { o.planar_weight };
                let dir = scale(cross(nrm, normalize(sub(p[(j + 1) % 3], p[j]))), weight);
                let bq = Quadric::plane(dir, dot(dir, p[j]));
                quadric[u as usize].add(&bq);
                quadric[w as usize].add(&bq);
            }
        }
        if let (true, Some(q)) = (o.quality_weight, quality) {
            let (lo, hi) = q
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            if hi > lo {
                for (qv, &x) in quadric.iter_mut().zip(q) {
                    let t = (x - lo) / (hi - lo);
                    *qv = qv.scaled(1.0 + t * t * 99.0);
                }
            }
        }
        let alive_faces = faces.len();
        let mut s = State {
            face_alive: vec![true; faces.len()],
            pos,
            faces,
            vf,
            quadric,
            version: vec![0; n],
            alive: vec![true; n],
            frozen,
            boundary,
            heap: BinaryHeap::new(),
            entries: Vec::new(),
            mark: vec![0; n],
            stamp: 0,
            alive_faces,
            scale: if diag > 0.0 { 1e8 / diag.powi(6) } else { 1.0 },
            area_eps: 1e-13 * diag * diag,
            quality_threshold: o.quality_threshold,
            normal_check: o.preserve_normal,
            optimal: o.optimal_placement,
            topology,
            update: Update::StarAndLink,
            collapses: 0,
            refused_geometry: 0,
            refused_topology: 0,
        };
        s.queue_all();
        s
    }

    fn run(&mut self, target: usize) {
        let mut progress = false;
        while self.alive_faces > target {
            let Some(std::cmp::Reverse(k)) = self.heap.pop() else {
                if !progress {
                    break;
                }
                progress = false;
                self.queue_all();
                continue;
            };
            let e = self.entries[(k & 0xffff_ffff) as usize];
            let (a, b) = (e.a as usize, e.b as usize);
            if !self.alive[a]
                || !self.alive[b]
                || self.version[a] != e.va
                || self.version[b] != e.vb
            {
                continue;
            }
            let Some((cost, p)) = self.evaluate(a, b) else {
                self.refused_geometry += 1;
                continue;
            };
            let c32 = cost as f32;
            if c32 > key_cost(k) && self.heap.peek().is_some_and(|top| key_cost(top.0) < c32) {
                self.heap.push(key(cost, (k & 0xffff_ffff) as usize));
                continue;
            }
            if self.topology && !self.link_condition(a, b) {
                self.refused_topology += 1;
                continue;
            }
            self.collapse(a, b, p);
            self.collapses += 1;
            progress = true;
        }
    }

    fn next_stamp(&mut self) -> u32 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
        self.stamp
    }

    /// Queues every edge, each once from its lower vertex, in vertex order; the costs are
    /// computed in parallel and pushed in that order, so the queue is the same on any
    /// thread count.
    fn queue_all(&mut self) {
        let mut pairs = Vec::new();
        for a in 0..self.pos.len() {
            if !self.alive[a] {
                continue;
            }
            let st = self.next_stamp();
            for i in 0..self.vf[a].len() {
                let t = self.faces[self.vf[a][i] as usize];
                for &w in &t {
                    let w = w as usize;
                    if w > a && self.mark[w] != st {
                        self.mark[w] = st;
                        pairs.push((a, w));
                    }
                }
            }
        }
        let costs: Vec<Option<f64>> = pairs
            .par_iter()
            .with_min_len(4096)
            .map(|&(a, b)| self.evaluate(a, b).map(|(cost, _)| cost))
            .collect();
        let mut keys = Vec::with_capacity(pairs.len());
        for (&(a, b), cost) in pairs.iter().zip(costs) {
            if let Some(cost) = cost {
                self.entries.push(Entry {
                    a: a as u32,
                    b: b as u32,
                    va: self.version[a],
                    vb: self.version[b],
                });
                keys.push(key(cost, self.entries.len() - 1));
            }
        }
        // Keys are distinct (the entry index is in their low bits): the pops do not depend
        // on how the heap was built.
        self.heap = BinaryHeap::from(keys);
    }

    fn push(&mut self, a: usize, b: usize) {
        if let Some((cost, _)) = self.evaluate(a, b) {
            self.entries.push(Entry {
                a: a as u32,
                b: b as u32,
                va: self.version[a],
                vb: self.version[b],
            });
            self.heap.push(key(cost, self.entries.len() - 1));
        }
    }

    /// The cost and placement of collapsing edge (a, b); `None` when it would move a frozen
    /// vertex or flip or degenerate a face.
    fn evaluate(&self, a: usize, b: usize) -> Option<(f64, Point3)> {
        if self.frozen[a] || self.frozen[b] {
            return None;
        }
        let q = self.quadric[a].sum(&self.quadric[b]);
        if self.optimal {
            let p = q.placement(self.pos[a], self.pos[b]);
            return self.cost(a, b, p, &q).map(|c| (c, p));
        }
        let ca = self.cost(a, b, self.pos[a], &q);
        let cb = self.cost(a, b, self.pos[b], &q);
        match (ca, cb) {
            (Some(x), Some(y)) if y < x => Some((y, self.pos[b])),
            (Some(x), _) => Some((x, self.pos[a])),
            (_, y) => y.map(|y| (y, self.pos[b])),
        }
    }

    fn cost(&self, a: usize, b: usize, p: Point3, q: &Quadric) -> Option<f64> {
        if !p.iter().all(|c| c.is_finite()) {
            return None;
        }
        let mut min_quality = f64::INFINITY;
        let mut min_cos = f64::INFINITY;
        for (v, other) in [(a, b), (b, a)] {
            for &f in &self.vf[v] {
                let t = self.faces[f as usize];
                if t.contains(&(other as u32)) {
                    continue;
                }
                let old = t.map(|w| self.pos[w as usize]);
                let new = t.map(|w| {
                    if w as usize == v {
                        p
                    } else {
                        self.pos[w as usize]
                    }
                });
                let n_old = cross(sub(old[1], old[0]), sub(old[2], old[0]));
                let n_new = cross(sub(new[1], new[0]), sub(new[2], new[0]));
                let (l_old, l_new) = (norm(n_old), norm(n_new));
                if l_old > self.area_eps {
                    if l_new <= self.area_eps {
                        return None;
                    }
                    let c = dot(n_old, n_new) / (l_old * l_new);
                    if c <= 0.0 {
                        return None;
                    }
                    min_cos = min_cos.min(c);
                }
                min_quality = min_quality.min(triangle_quality(new, l_new));
            }
        }
        let mut err = (self.scale * q.eval(p)).max(QUADRIC_EPSILON);
        if err <= QUADRIC_EPSILON {
            err *= norm(sub(self.pos[a], self.pos[b]));
        }
        let mut denom = 1.0;
        if self.quality_threshold > 0.0 && min_quality.is_finite() {
            denom *= min_quality.min(self.quality_threshold);
        }
        if self.normal_check && min_cos.is_finite() {
            denom *= (min_cos.min(NORMAL_COSINE) + 1.0) / 2.0;
        }
        if denom <= 0.0 {
            return Some(f64::MAX);
        }
        Some(err / denom)
    }

    /// Faces containing both a and b, with their third vertices.
    fn edge_faces(&self, a: usize, b: usize, opposite: &mut Vec<u32>) {
        opposite.clear();
        for &f in &self.vf[a] {
            let t = self.faces[f as usize];
            if t.contains(&(b as u32)) {
                opposite.extend(
                    t.iter()
                        .copied()
                        .filter(|&w| w as usize != a && w as usize != b),
                );
            }
        }
    }

    fn is_boundary_edge(&self, u: usize, w: usize) -> bool {
        self.vf[u]
            .iter()
            .filter(|&&f| self.faces[f as usize].contains(&(w as u32)))
            .count()
            == 1
    }

    /// Dey–Edelsbrunner: Lk(a) ∩ Lk(b) = Lk(ab), with boundaries closed by a virtual vertex
    /// joined to every boundary vertex.
    fn link_condition(&mut self, a: usize, b: usize) -> bool {
        let mut opposite = Vec::with_capacity(2);
        self.edge_faces(a, b, &mut opposite);
        if opposite.is_empty() || opposite.len() > 2 {
            return false;
        }
        let interior_edge = opposite.len() == 2;
        // The virtual vertex is a common neighbour; it is in Lk(ab) only for a boundary edge.
        if interior_edge && self.boundary[a] && self.boundary[b] {
            return false;
        }
        // Vertices: the common neighbours must be exactly the opposite vertices.
        let st = self.next_stamp();
        for &f in &self.vf[a] {
            for &w in &self.faces[f as usize] {
                self.mark[w as usize] = st;
            }
        }
        let st_b = self.next_stamp();
        for &f in &self.vf[b] {
            for &w in &self.faces[f as usize] {
                let w = w as usize;
                if w == a || w == b || self.mark[w] == st_b {
                    continue;
                }
                if self.mark[w] == st && !opposite.contains(&(w as u32)) {
                    return false;
                }
                self.mark[w] = st_b;
            }
        }
        // Edges: no edge (c, d) of Lk(a) may be in Lk(b) (faces acd and bcd).
        for &fa in &self.vf[a] {
            let ta = self.faces[fa as usize];
            if ta.contains(&(b as u32)) {
                continue;
            }
            let ea = other_two(ta, a as u32);
            for &fb in &self.vf[b] {
                let tb = self.faces[fb as usize];
                if !tb.contains(&(a as u32)) && tb.contains(&ea[0]) && tb.contains(&ea[1]) {
                    return false;
                }
            }
        }
        // Edges to the virtual vertex: a common neighbour c with ac and bc both on the
        // boundary.
        for &c in &opposite {
            let c = c as usize;
            if self.boundary[c] && self.is_boundary_edge(a, c) && self.is_boundary_edge(b, c) {
                return false;
            }
        }
        true
    }

    /// Collapses b into a at p and queues the edges whose cost changed.
    fn collapse(&mut self, a: usize, b: usize, p: Point3) {
        let qb = self.quadric[b];
        self.quadric[a].add(&qb);
        self.pos[a] = p;
        let fb = std::mem::take(&mut self.vf[b]);
        for f in fb {
            let t = self.faces[f as usize];
            if t.contains(&(a as u32)) {
                self.face_alive[f as usize] = false;
                self.alive_faces -= 1;
                for &w in &t {
                    let w = w as usize;
                    if w != b {
                        self.vf[w].retain(|&g| g != f);
                    }
                }
            } else {
                let t = t.map(|w| if w as usize == b { a as u32 } else { w });
                self.faces[f as usize] = t;
                self.vf[a].push(f);
            }
        }
        self.alive[b] = false;
        self.boundary[a] |= self.boundary[b];
        self.version[a] = self.version[a].wrapping_add(1);
        // The star of a and the link edges around it.
        let st = self.next_stamp();
        self.mark[a] = st;
        for i in 0..self.vf[a].len() {
            let t = self.faces[self.vf[a][i] as usize];
            let others = other_two(t, a as u32).map(|w| w as usize);
            for &w in &others {
                if self.mark[w] != st {
                    self.mark[w] = st;
                    self.push(a, w);
                }
            }
            if self.update == Update::StarAndLink {
                self.push(others[0], others[1]);
            }
        }
    }

    /// The compacted mesh and which of its vertices were frozen.
    fn into_mesh(self) -> Result<(TriMesh, Vec<bool>)> {
        let mut remap = vec![u32::MAX; self.pos.len()];
        let mut vertices = Vec::new();
        let mut frozen = Vec::new();
        let mut faces = Vec::with_capacity(self.alive_faces);
        for (f, t) in self.faces.iter().enumerate() {
            if !self.face_alive[f] {
                continue;
            }
            faces.push(t.map(|v| {
                let v = v as usize;
                if remap[v] == u32::MAX {
                    remap[v] = vertices.len() as u32;
                    vertices.push(self.pos[v]);
                    frozen.push(self.frozen[v]);
                }
                remap[v]
            }));
        }
        Ok((TriMesh::new(vertices, faces)?, frozen))
    }
}

/// The corners of `t` other than `v`, in face order.
fn other_two(t: [u32; 3], v: u32) -> [u32; 2] {
    if t[0] == v {
        [t[1], t[2]]
    } else if t[1] == v {
        [t[0], t[2]]
    } else {
        [t[0], t[1]]
    }
}

/// vcglib's triangle quality: twice the area over the longest squared edge (equilateral
/// √3/2), from the cross-product length `double_area`.
fn triangle_quality(p: [Point3; 3], double_area: f64) -> f64 {
    let e = [sub(p[1], p[0]), sub(p[2], p[1]), sub(p[0], p[2])];
    let m = e.iter().map(|x| dot(*x, *x)).fold(0.0, f64::max);
    if m > 0.0 {
        double_area / m
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::add;
    use crate::mesh::primitives::{cuboid, geodesic_sphere, icosphere};

    fn closed_genus(m: &TriMesh) -> Option<u64> {
        let r = crate::mesh::validate::report(m);
        assert!(r.is_closed_oriented_manifold(), "{r:?}");
        assert_eq!(r.zero_area_faces, 0);
        r.genus
    }

    #[test]
    fn a_sphere_reaches_every_even_target_and_stays_a_sphere() {
        let m = icosphere(3, 1.0);
        for target in [1000, 200, 98, 18, 8, 4] {
            let d = decimate(&m, &DecimateOptions::to_faces(target)).unwrap();
            assert_eq!(d.mesh.face_count(), target, "target {target}");
            assert!(d.reached && d.topology_checked);
            assert_eq!(closed_genus(&d.mesh), Some(0));
        }
    }

    #[test]
    fn an_odd_target_on_a_closed_mesh_ends_one_below() {
        let m = icosphere(2, 1.0);
        let d = decimate(&m, &DecimateOptions::to_faces(99)).unwrap();
        assert_eq!(d.mesh.face_count(), 98);
        assert!(!d.reached);
    }

    #[test]
    fn flat_faces_of_a_box_collapse_without_error() {
        // A finely triangulated box decimates to its 12 corner faces with zero error: the
        // optimal placement keeps every corner.
        let fine = refine(&cuboid(2.0, 1.0, 0.5), 3);
        let d = decimate(&fine, &DecimateOptions::to_faces(12)).unwrap();
        assert_eq!(d.mesh.face_count(), 12);
        let mp = crate::geometry::mass::mass_properties(&d.mesh).unwrap();
        assert!((mp.volume - 1.0).abs() < 1e-9, "{}", mp.volume);
    }

    /// Midpoint 1→4 refinement (positions stay on the faces).
    fn refine(m: &TriMesh, k: usize) -> TriMesh {
        let mut m = m.clone();
        for _ in 0..k {
            let mut v = m.vertices().to_vec();
            let mut mid = std::collections::HashMap::new();
            let mut faces = Vec::new();
            let mut get = |a: u32, b: u32, v: &mut Vec<Point3>| {
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    v.push(scale(add(v[a as usize], v[b as usize]), 0.5));
                    (v.len() - 1) as u32
                })
            };
            for t in m.faces() {
                let ab = get(t[0], t[1], &mut v);
                let bc = get(t[1], t[2], &mut v);
                let ca = get(t[2], t[0], &mut v);
                faces.extend([[t[0], ab, ca], [t[1], bc, ab], [t[2], ca, bc], [ab, bc, ca]]);
            }
            m = TriMesh::new(v, faces).unwrap();
        }
        m
    }

    #[test]
    fn a_torus_keeps_its_genus() {
        let (nu, nv) = (48, 24);
        let mut v = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                let (u, w) = (
                    i as f64 / nu as f64 * std::f64::consts::TAU,
                    j as f64 / nv as f64 * std::f64::consts::TAU,
                );
                let r = 1.0 + 0.35 * w.cos();
                v.push([r * u.cos(), r * u.sin(), 0.35 * w.sin()]);
            }
        }
        let id = |i: usize, j: usize| ((i % nu) * nv + j % nv) as u32;
        let mut f = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let m = TriMesh::new(v, f).unwrap();
        assert_eq!(closed_genus(&m), Some(1));
        let d = decimate(&m, &DecimateOptions::to_faces(40)).unwrap();
        assert_eq!(closed_genus(&d.mesh), Some(1));
        assert!(d.mesh.face_count() <= 60, "{}", d.mesh.face_count());
    }

    #[test]
    fn preserve_boundary_keeps_the_boundary_vertices() {
        // A hemisphere: half the geodesic sphere's faces.
        let s = geodesic_sphere(8);
        let (v, f) = s.into_parts();
        let f: Vec<[u32; 3]> = f
            .into_iter()
            .filter(|t| t.iter().map(|&i| v[i as usize][2]).sum::<f64>() > 0.0)
            .collect();
        let m = TriMesh::new(v, f).unwrap();
        let edges = EdgeTable::new(&m);
        let border: Vec<Point3> = edges
            .edges
            .iter()
            .enumerate()
            .filter(|(e, _)| edges.uses_of(*e).len() == 1)
            .flat_map(|(_, &(a, b))| [m.vertices()[a as usize], m.vertices()[b as usize]])
            .collect();
        let o = DecimateOptions {
            target_faces: 100,
            preserve_boundary: true,
            ..Default::default()
        };
        let d = decimate(&m, &o).unwrap();
        for p in &border {
            assert!(d.mesh.vertices().contains(p), "boundary vertex {p:?} moved");
        }
        assert!(d.mesh.face_count() >= 100);
    }

    #[test]
    fn bad_options_are_errors() {
        let m = icosphere(1, 1.0);
        assert!(decimate(&m, &DecimateOptions::default()).is_err());
        let o = DecimateOptions {
            target_fraction: 1.5,
            ..Default::default()
        };
        assert!(decimate(&m, &o).is_err());
        let o = DecimateOptions {
            target_faces: 10,
            quality_threshold: f64::NAN,
            ..Default::default()
        };
        assert!(decimate(&m, &o).is_err());
        let o = DecimateOptions {
            target_faces: 10,
            quality_weight: true,
            ..Default::default()
        };
        assert!(decimate(&m, &o).is_err());
        assert!(decimate_weighted(&m, &o, Some(&[1.0])).is_err());
    }
}
