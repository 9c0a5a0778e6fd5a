//! 3D Delaunay tetrahedralisation by incremental Bowyer–Watson insertion (Bowyer 1981, Watson
//! 1981): points are inserted in a spatially coherent random order (BRIO: multiscale
//! rounds, each sorted along a Morton curve; Amenta, Choi & Rote 2003), located by a
//! visibility walk from the last insertion, and each one's conflict zone (the tetrahedra whose
//! circumsphere contains it) is replaced by a star of new tetrahedra around it.
//!
//! The triangulation is closed by an infinite vertex: every hull facet carries an infinite
//! tetrahedron, whose "circumsphere" is the open half-space beyond the facet. Predicates are
//! exact (`orient3d`, `insphere` of [`crate::kernel::predicates`]). Cospherical and coplanar
//! configurations are resolved by symbolic perturbation: the points are ordered
//! lexicographically (x, then y, then z) and the lifted point of larger rank is perturbed more
//! (Devillers & Teillaud 2011, the scheme CGAL's `Delaunay_triangulation_3` uses), so every
//! input, grids and spheres included, gets one well-defined triangulation. A point on the
//! plane of a hull facet is in conflict with the facet's infinite tetrahedron exactly when it
//! is in conflict with the finite tetrahedron behind that facet (the sphere of that
//! tetrahedron meets the plane in the facet's circumcircle).
//!
//! Exact duplicates are merged (reported as `duplicates`); fewer than four points or all
//! points coplanar is a [`GkError::Degenerate`].

use crate::error::{GkError, Result};
use crate::kernel::predicates::{insphere, orient3d};
use crate::mesh::Point3;
use crate::random::xorshift64;

/// A vertex of the triangulation: an index into [`Delaunay::points`], or the infinite vertex.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct VertexId(pub u32);

impl VertexId {
    /// The vertex at infinity that the hull facets' tetrahedra share.
    pub const INFINITE: VertexId = VertexId(u32::MAX);

    pub fn is_infinite(self) -> bool {
        self == Self::INFINITE
    }

    /// The index into [`Delaunay::points`] (not meaningful for the infinite vertex).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A tetrahedron: an index into the slots of [`Delaunay::slots`], or no tetrahedron (a
/// neighbour not linked yet, only while a cavity is being filled).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TetId(pub u32);

impl TetId {
    pub const NONE: TetId = TetId(u32::MAX);

    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A tetrahedron: vertices positively oriented (`orient3d(v0, v1, v2, v3) > 0`, with the
/// infinite vertex standing for a point far beyond the hull facet), and `n[i]` the neighbour
/// across the facet opposite `v[i]`. Vertices and tetrahedra are two index spaces, so they
/// have two types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tet {
    pub v: [VertexId; 4],
    pub n: [TetId; 4],
}

impl Tet {
    pub fn is_infinite(&self) -> bool {
        self.v.contains(&VertexId::INFINITE)
    }

    /// The position of the infinite vertex in `v`, if any.
    pub fn infinite_slot(&self) -> Option<usize> {
        self.v.iter().position(|v| v.is_infinite())
    }
}

/// A Delaunay tetrahedralisation of a point set.
#[derive(Clone, Debug)]
pub struct Delaunay {
    points: Vec<Point3>,
    tets: Vec<Tet>,
    alive: Vec<bool>,
    /// For each input point, the vertex it became (duplicates share one).
    vertex_of_input: Vec<u32>,
    /// For each vertex, the input point it came from (its first occurrence).
    input_of_vertex: Vec<u32>,
    /// Input points that repeated an earlier one: (input index, vertex index).
    pub duplicates: Vec<(usize, u32)>,
}

/// Lexicographic order of points (the perturbation order).
fn lex_less(a: Point3, b: Point3) -> bool {
    (a[0], a[1], a[2]) < (b[0], b[1], b[2])
}

/// Perturbed insphere: is `p` strictly inside the circumsphere of the positively oriented
/// finite tetrahedron `q`? Never "on".
fn in_sphere_perturbed(q: [Point3; 4], p: Point3) -> bool {
    let s = insphere(q[0], q[1], q[2], q[3], p);
    if s != 0.0 {
        return s > 0.0;
    }
    // Five points, by decreasing perturbation order; slot 4 is p.
    let all = [q[0], q[1], q[2], q[3], p];
    let mut idx = [0usize, 1, 2, 3, 4];
    idx.sort_by(|&a, &b| {
        if lex_less(all[a], all[b]) {
            std::cmp::Ordering::Less
        } else if lex_less(all[b], all[a]) {
            std::cmp::Ordering::Greater
        } else {
            std::cmp::Ordering::Equal
        }
    });
    for &k in idx.iter().rev().take(3) {
        if k == 4 {
            return false;
        }
        let mut r = q;
        r[k] = p;
        let o = orient3d(r[0], r[1], r[2], r[3]);
        if o != 0.0 {
            return o > 0.0;
        }
    }
    false
}

/// Morton code of a point quantised on a 2^21 grid over the bounding box (x's bit first at
/// each level).
fn morton(p: Point3, lo: Point3, scale: f64) -> u64 {
    // Spread the 21 bits of x to every third bit.
    fn spread(x: u64) -> u64 {
        let mut x = x & 0x1f_ffff;
        x = (x | x << 32) & 0x1f_0000_0000_ffff;
        x = (x | x << 16) & 0x1f_0000_ff00_00ff;
        x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
        x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
        x = (x | x << 2) & 0x1249_2492_4924_9249;
        x
    }
    let q: [u64; 3] = [0, 1, 2].map(|k| (((p[k] - lo[k]) * scale) as u64).min((1 << 21) - 1));
    spread(q[0]) << 2 | spread(q[1]) << 1 | spread(q[2])
}

/// BRIO order: a deterministic shuffle split into rounds (the last 7/8 of the points, 7/8 of
/// the first eighth, …, as CGAL's multiscale sort), each sorted along the Morton curve. The
/// large last rounds keep consecutive insertions close, so walks are short: 15 % fewer
/// instructions than rounds of doubling size.
fn insertion_order(points: &[Point3], ids: &[u32]) -> Vec<u32> {
    let (lo, hi) = crate::mesh::bounding_box(points).expect("non-empty");
    let ext = (0..3)
        .map(|k| hi[k] - lo[k])
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let scale = ((1u64 << 21) - 1) as f64 / ext;
    let mut order = ids.to_vec();
    // (Morton codes are computed once below, after the shuffle.)
    // Fisher–Yates with a fixed xorshift stream: deterministic.
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    for i in (1..order.len()).rev() {
        let r = xorshift64(&mut s);
        order.swap(i, (r % (i as u64 + 1)) as usize);
    }
    let mut keyed: Vec<(u64, u32)> = order
        .iter()
        .map(|&i| (morton(points[i as usize], lo, scale), i))
        .collect();
    // Rounds as CGAL's multiscale sort: the last 7/8 of what remains is one round, the
    // first eighth is split again, down to rounds of at most 256 points.
    let mut end = keyed.len();
    while end > 0 {
        let start = if end > 256 { end / 8 } else { 0 };
        keyed[start..end].sort_unstable();
        end = start;
    }
    keyed.into_iter().map(|(_, i)| i).collect()
}

impl Delaunay {
    /// Triangulates `points` (finite coordinates).
    pub fn new(points: &[Point3]) -> Result<Delaunay> {
        crate::mesh::check_finite(points, "Delaunay: point")?;
        if points.len() > (u32::MAX - 1) as usize {
            return Err(GkError::InvalidArgument("Delaunay: too many points".into()));
        }
        // Merge exact duplicates.
        let mut by_lex: Vec<u32> = (0..points.len() as u32).collect();
        by_lex.sort_by(|&a, &b| {
            let (p, q) = (points[a as usize], points[b as usize]);
            (p[0], p[1], p[2])
                .partial_cmp(&(q[0], q[1], q[2]))
                .expect("finite")
                .then(a.cmp(&b))
        });
        let mut unique: Vec<Point3> = Vec::new();
        let mut vertex_of_input = vec![0u32; points.len()];
        let mut duplicates = Vec::new();
        let mut first_of_vertex: Vec<u32> = Vec::new();
        for &i in &by_lex {
            let p = points[i as usize];
            if unique.last() == Some(&p) {
                let v = (unique.len() - 1) as u32;
                vertex_of_input[i as usize] = v;
                duplicates.push((i as usize, v));
            } else {
                vertex_of_input[i as usize] = unique.len() as u32;
                unique.push(p);
                first_of_vertex.push(i);
            }
        }
        // Vertices numbered in input order of their first occurrence (renumbered in insertion
        // order by `build`).
        let mut perm: Vec<u32> = (0..unique.len() as u32).collect();
        perm.sort_by_key(|&v| first_of_vertex[v as usize]);
        let mut new_id = vec![0u32; unique.len()];
        for (k, &v) in perm.iter().enumerate() {
            new_id[v as usize] = k as u32;
        }
        let pts: Vec<Point3> = perm.iter().map(|&v| unique[v as usize]).collect();
        let input_of_vertex: Vec<u32> = perm.iter().map(|&v| first_of_vertex[v as usize]).collect();
        for v in &mut vertex_of_input {
            *v = new_id[*v as usize];
        }
        for d in &mut duplicates {
            d.1 = new_id[d.1 as usize];
        }
        duplicates.sort_unstable();
        if pts.len() < 4 {
            return Err(GkError::Degenerate(format!(
                "Delaunay: {} distinct points; at least 4 non-coplanar are needed",
                pts.len()
            )));
        }
        let mut dt = Delaunay {
            points: pts,
            tets: Vec::new(),
            alive: Vec::new(),
            vertex_of_input,
            input_of_vertex,
            duplicates,
        };
        dt.build()?;
        Ok(dt)
    }

    /// The distinct points (vertex i is `points()[i]`; vertices are numbered in insertion
    /// order, see [`Delaunay::input_of_vertex`]).
    pub fn points(&self) -> &[Point3] {
        &self.points
    }

    /// The vertex each input point became.
    pub fn vertex_of_input(&self) -> &[u32] {
        &self.vertex_of_input
    }

    /// The input point each vertex came from (its first occurrence).
    pub fn input_of_vertex(&self) -> &[u32] {
        &self.input_of_vertex
    }

    /// The tetrahedron slots and which are live: neighbour indices `Tet::n` index this slice.
    pub fn slots(&self) -> (&[Tet], &[bool]) {
        (&self.tets, &self.alive)
    }

    /// All live tetrahedra, infinite ones included.
    pub fn tets(&self) -> impl Iterator<Item = &Tet> {
        self.tets
            .iter()
            .zip(&self.alive)
            .filter(|(_, a)| **a)
            .map(|(t, _)| t)
    }

    /// The finite tetrahedra (positively oriented vertex quadruples).
    pub fn finite_tets(&self) -> Vec<[u32; 4]> {
        self.tets()
            .filter(|t| !t.is_infinite())
            .map(|t| t.v.map(|v| v.0))
            .collect()
    }

    fn point(&self, v: VertexId) -> Point3 {
        self.points[v.index()]
    }

    fn tet(&self, t: TetId) -> &Tet {
        &self.tets[t.index()]
    }

    fn tet_mut(&mut self, t: TetId) -> &mut Tet {
        &mut self.tets[t.index()]
    }

    /// Does `p` conflict with tetrahedron `t`?
    fn in_conflict(&self, t: TetId, p: Point3) -> bool {
        let tet = self.tet(t);
        if let Some(k) = tet.infinite_slot() {
            let mut q = [[0.0; 3]; 4];
            for i in 0..4 {
                q[i] = if i == k { p } else { self.point(tet.v[i]) };
            }
            let o = orient3d(q[0], q[1], q[2], q[3]);
            if o != 0.0 {
                return o > 0.0;
            }
            // On the hull facet's plane: as the finite tetrahedron behind the facet decides
            // (never infinite in a consistent triangulation; checked, not recursed into).
            let behind = tet.n[k];
            if self.tet(behind).is_infinite() {
                return false;
            }
            return self.in_conflict(behind, p);
        }
        let q = tet.v.map(|v| self.point(v));
        in_sphere_perturbed(q, p)
    }

    fn add_tet(&mut self, v: [VertexId; 4], free: &mut Vec<TetId>) -> TetId {
        let t = Tet {
            v,
            n: [TetId::NONE; 4],
        };
        if let Some(i) = free.pop() {
            self.tets[i.index()] = t;
            self.alive[i.index()] = true;
            i
        } else {
            self.tets.push(t);
            self.alive.push(true);
            TetId((self.tets.len() - 1) as u32)
        }
    }

    fn build(&mut self) -> Result<()> {
        let n = self.points.len() as u32;
        // A first non-degenerate tetrahedron: two distinct points, a third off their line,
        // a fourth off their plane (exact tests).
        let p0 = 0u32;
        let p1 = 1u32;
        let at = |i: u32| self.points[i as usize];
        let p2 = (2..n)
            .find(|&i| !crate::kernel::predicates::collinear(at(p0), at(p1), at(i)))
            .ok_or_else(|| GkError::Degenerate("Delaunay: all points are collinear".into()))?;
        let p3 = (2..n)
            .find(|&i| i != p2 && orient3d(at(p0), at(p1), at(p2), at(i)) != 0.0)
            .ok_or_else(|| GkError::Degenerate("Delaunay: all points are coplanar".into()))?;
        // Renumber the vertices in insertion order (the first tetrahedron, then BRIO), so
        // that consecutive insertions touch nearby memory.
        let seed = [p0, p1, p2, p3];
        let rest: Vec<u32> = (0..n).filter(|i| !seed.contains(i)).collect();
        let mut sequence = seed.to_vec();
        sequence.extend(insertion_order(&self.points, &rest));
        let mut new_id = vec![0u32; n as usize];
        for (k, &old) in sequence.iter().enumerate() {
            new_id[old as usize] = k as u32;
        }
        self.points = sequence
            .iter()
            .map(|&old| self.points[old as usize])
            .collect();
        self.input_of_vertex = sequence
            .iter()
            .map(|&old| self.input_of_vertex[old as usize])
            .collect();
        for x in &mut self.vertex_of_input {
            *x = new_id[*x as usize];
        }
        for d in &mut self.duplicates {
            d.1 = new_id[d.1 as usize];
        }
        let mut v = [0, 1, 2, 3].map(VertexId);
        if orient3d(
            self.point(v[0]),
            self.point(v[1]),
            self.point(v[2]),
            self.point(v[3]),
        ) < 0.0
        {
            v.swap(0, 1);
        }
        let mut free = Vec::new();
        let t0 = self.add_tet(v, &mut free);
        // Infinite tetrahedra: the facet opposite v[i] with v[i] replaced by the infinite
        // vertex, two finite vertices swapped: infinity lies beyond the facet, on the side
        // opposite v[i].
        for i in 0..4 {
            let mut w = v;
            w[i] = VertexId::INFINITE;
            let (a, b) = match i {
                0 => (1, 2),
                1 => (0, 2),
                _ => (0, 1),
            };
            w.swap(a, b);
            let ti = self.add_tet(w, &mut free);
            self.tet_mut(t0).n[i] = ti;
            self.tet_mut(ti).n[i] = t0;
        }
        // Link the infinite tetrahedra to one another: each pair shares the face made of
        // the infinite vertex and the two finite vertices they share.
        for a in (1..5).map(TetId) {
            for b in (1..5).map(TetId) {
                if a == b {
                    continue;
                }
                let (ta, tb) = (*self.tet(a), *self.tet(b));
                for i in 0..4 {
                    if ta.v[i] == VertexId::INFINITE {
                        continue;
                    }
                    if !tb.v.contains(&ta.v[i]) {
                        // ta.v[i] is ta's vertex absent from tb: the facet opposite it is shared.
                        self.tet_mut(a).n[i] = b;
                    }
                }
            }
        }
        let mut hint = t0;
        let mut rng = 0x2545_F491_4F6C_DD1Du64;
        let mut conflict = Vec::new();
        let mut mark: Vec<u32> = Vec::new();
        let mut gen = 0u32;
        let mut created: Vec<(TetId, [VertexId; 4])> = Vec::new();
        let mut boundary: Vec<(TetId, usize, TetId, usize)> = Vec::new();
        let mut old_v: Vec<[VertexId; 4]> = Vec::new();
        let mut edges: Vec<((VertexId, VertexId), TetId, usize)> = Vec::new();
        // (edge key, generation stamp, tet << 2 | facet) slots, cleared by bumping the stamp.
        let mut table: Vec<(u64, u32, u64)> = Vec::new();
        let mut stamp = 0u32;
        for pi in (4..n).map(VertexId) {
            let p = self.point(pi);
            let start = self.locate(p, hint, &mut rng);
            if !self.in_conflict(start, p) {
                return Err(GkError::Numerical(format!(
                    "Delaunay: point {} located in a tetrahedron it does not conflict with",
                    pi.0
                )));
            }
            // Conflict zone by breadth-first search; `mark` says, for this insertion, which
            // tetrahedra are in it (gen) and which were tested and are not (gen + 1), so no
            // neighbour is tested twice. The cavity's boundary facets are collected on the
            // way: (cavity tet, facet, outside neighbour, the neighbour's slot for that
            // facet), read before any slot is reused.
            gen = gen.wrapping_add(2);
            if gen < 2 {
                mark.iter_mut().for_each(|m| *m = 0);
                gen = 2;
            }
            if mark.len() < self.tets.len() {
                mark.resize(self.tets.len(), 0);
            }
            conflict.clear();
            boundary.clear();
            created.clear();
            conflict.push(start);
            mark[start.index()] = gen;
            let mut head = 0;
            while head < conflict.len() {
                let t = conflict[head];
                head += 1;
                for k in 0..4 {
                    let u = self.tet(t).n[k];
                    let m = mark[u.index()];
                    if m == gen {
                        continue;
                    }
                    if m != gen + 1 {
                        if self.in_conflict(u, p) {
                            mark[u.index()] = gen;
                            conflict.push(u);
                            continue;
                        }
                        mark[u.index()] = gen + 1;
                    }
                    let back = self
                        .tet(u)
                        .n
                        .iter()
                        .position(|&x| x == t)
                        .expect("adjacency is symmetric");
                    boundary.push((t, k, u, back));
                }
            }
            for &t in &conflict {
                self.alive[t.index()] = false;
            }
            free.extend(conflict.iter().copied());
            old_v.clear();
            old_v.extend(boundary.iter().map(|b| self.tet(b.0).v));
            for (&(_, k, u, back), &v0) in boundary.iter().zip(&old_v) {
                let mut w = v0;
                w[k] = pi;
                let nt = self.add_tet(w, &mut free);
                self.tet_mut(nt).n[k] = u;
                self.tet_mut(u).n[back] = nt;
                created.push((nt, w));
            }
            // Link new tetrahedra around p: two share a facet when they share p and an edge
            // of their boundary facets.
            // The two indices of {0, 1, 2, 3} other than k and j.
            const OTHER: [[[usize; 2]; 4]; 4] = [
                [[0, 0], [2, 3], [1, 3], [1, 2]],
                [[2, 3], [0, 0], [0, 3], [0, 2]],
                [[1, 3], [0, 3], [0, 0], [0, 1]],
                [[1, 2], [0, 2], [0, 1], [0, 0]],
            ];
            edges.clear();
            for (&(nt, w), &(_, kp, _, _)) in created.iter().zip(&boundary) {
                for j in 0..4 {
                    if j == kp {
                        continue;
                    }
                    // The facet opposite w[j] holds p and the two vertices other than w[j].
                    let [x, y] = OTHER[kp][j].map(|m| w[m]);
                    edges.push(((x.min(y), x.max(y)), nt, j));
                }
            }
            // Each edge appears exactly twice: pair them through a small open-addressing table.
            let cap = (edges.len() * 2).next_power_of_two().max(16);
            if table.len() < cap {
                table.resize(cap, (0, 0, 0));
            }
            let mask = cap - 1;
            stamp = stamp.wrapping_add(1);
            for &((a, b), nt, j) in &edges {
                let key = ((a.0 as u64) << 32) | b.0 as u64;
                let mut h = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40) as usize & mask;
                loop {
                    let (k, st, packed) = table[h];
                    if st != stamp {
                        table[h] = (key, stamp, ((nt.0 as u64) << 2) | j as u64);
                        break;
                    }
                    if k == key {
                        let (ot, oj) = (TetId((packed >> 2) as u32), (packed & 3) as usize);
                        self.tet_mut(nt).n[j] = ot;
                        self.tet_mut(ot).n[oj] = nt;
                        // Matched: a key no edge has, so later probes pass over the slot.
                        table[h].0 = u64::MAX;
                        break;
                    }
                    h = (h + 1) & mask;
                }
            }
            if created
                .iter()
                .any(|(t, _)| self.tet(*t).n.contains(&TetId::NONE))
            {
                return Err(GkError::Numerical(
                    "Delaunay: the conflict zone is not a ball (predicate inconsistency)".into(),
                ));
            }
            hint = created
                .iter()
                .find(|(_, w)| !w.contains(&VertexId::INFINITE))
                .map_or(created[0].0, |c| c.0);
        }
        Ok(())
    }

    /// A tetrahedron that conflicts with `p`, by a visibility walk from `hint`.
    fn locate(&self, p: Point3, hint: TetId, rng: &mut u64) -> TetId {
        let mut t = hint;
        if let Some(k) = self.tet(t).infinite_slot() {
            t = self.tet(t).n[k];
        }
        let mut prev = TetId::NONE;
        let mut steps = 0usize;
        'walk: loop {
            steps += 1;
            let tet = *self.tet(t);
            if tet.is_infinite() || steps > 4 * self.tets.len() + 16 {
                return t;
            }
            let first = (xorshift64(rng) % 4) as usize;
            let q = tet.v.map(|v| self.point(v));
            for s in 0..4 {
                let k = (first + s) % 4;
                let u = tet.n[k];
                if u == prev {
                    continue;
                }
                let mut r = q;
                r[k] = p;
                if orient3d(r[0], r[1], r[2], r[3]) < 0.0 {
                    prev = t;
                    t = u;
                    continue 'walk;
                }
            }
            return t;
        }
    }

    /// Checks the triangulation exactly: adjacency symmetric, finite tetrahedra positively
    /// oriented, every point a vertex, and the empty-circumsphere property on every interior
    /// facet (with the perturbation: the opposite vertex of each neighbour is outside) and
    /// every hull facet (no point beyond it). Local Delaunay on all facets implies global.
    pub fn validate(&self) -> Result<()> {
        let bad = |m: String| Err(GkError::Numerical(format!("Delaunay validation: {m}")));
        let mut used = vec![false; self.points.len()];
        for (ti, t) in self.tets.iter().enumerate() {
            if !self.alive[ti] {
                continue;
            }
            for k in 0..4 {
                let u = t.n[k];
                if u == TetId::NONE || !self.alive[u.index()] {
                    return bad(format!("tet {ti} has a dead or missing neighbour"));
                }
                let un = self.tet(u);
                let Some(back) = un.n.iter().position(|&x| x == TetId(ti as u32)) else {
                    return bad(format!("tet {ti} and {} are not mutual neighbours", u.0));
                };
                // The shared facet: the same three vertices.
                let mut fa: Vec<VertexId> = (0..4).filter(|&m| m != k).map(|m| t.v[m]).collect();
                let mut fb: Vec<VertexId> =
                    (0..4).filter(|&m| m != back).map(|m| un.v[m]).collect();
                fa.sort_unstable();
                fb.sort_unstable();
                if fa != fb {
                    return bad(format!("tets {ti} and {} do not share their facet", u.0));
                }
                let opposite = un.v[back];
                if opposite == VertexId::INFINITE {
                    continue;
                }
                if t.is_infinite() {
                    // Local convexity: the neighbour's apex is not beyond this hull facet.
                    let ki = t.infinite_slot().expect("infinite");
                    if ki != k {
                        let mut q = t.v.map(|v| {
                            if v == VertexId::INFINITE {
                                [0.0; 3]
                            } else {
                                self.point(v)
                            }
                        });
                        q[ki] = self.point(opposite);
                        if orient3d(q[0], q[1], q[2], q[3]) > 0.0 {
                            return bad(format!(
                                "vertex {} lies beyond hull facet {ti}",
                                opposite.0
                            ));
                        }
                    }
                    continue;
                }
                if self.in_conflict(TetId(ti as u32), self.point(opposite)) {
                    return bad(format!(
                        "vertex {} lies in the circumsphere of tet {ti}",
                        opposite.0
                    ));
                }
            }
            if t.is_infinite() {
                if t.v.iter().filter(|v| v.is_infinite()).count() != 1 {
                    return bad(format!("tet {ti} has two infinite vertices"));
                }
            } else {
                let q = t.v.map(|v| self.point(v));
                if orient3d(q[0], q[1], q[2], q[3]) <= 0.0 {
                    return bad(format!("tet {ti} is not positively oriented"));
                }
            }
            for &v in &t.v {
                if v != VertexId::INFINITE {
                    used[v.index()] = true;
                }
            }
        }
        // Hull facets: no vertex strictly beyond (convexity of the triangulated domain).
        for (ti, t) in self.tets.iter().enumerate() {
            if !self.alive[ti] || !t.is_infinite() {
                continue;
            }
            let k = t.infinite_slot().expect("infinite");
            let behind = self.tet(t.n[k]);
            let apex = behind
                .v
                .iter()
                .copied()
                .find(|v| !t.v.contains(v))
                .expect("apex");
            let mut q = t.v.map(|v| {
                if v == VertexId::INFINITE {
                    [0.0; 3]
                } else {
                    self.point(v)
                }
            });
            q[k] = self.point(apex);
            if orient3d(q[0], q[1], q[2], q[3]) >= 0.0 {
                return bad(format!("hull facet of tet {ti} is not convex"));
            }
        }
        if let Some(v) = used.iter().position(|u| !u) {
            return bad(format!("point {v} is not a vertex"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::{normalize, scale};
    use crate::random::lcg;

    /// Finite tetrahedra fill the convex hull: their volumes sum to the hull's.
    fn check_volume(dt: &Delaunay) {
        let vol: f64 = dt
            .finite_tets()
            .iter()
            .map(|t| {
                let q = t.map(|v| dt.points()[v as usize]);
                orient3d(q[0], q[1], q[2], q[3]) / 6.0
            })
            .sum();
        let hull = crate::geometry::hull::convex_hull(dt.points()).unwrap();
        let hv = crate::geometry::mass::integrate(&hull.mesh).volume;
        assert!((vol / hv - 1.0).abs() < 1e-9, "{vol} vs {hv}");
    }

    #[test]
    fn random_points() {
        let mut s = 7u64;
        let p: Vec<Point3> = (0..3000)
            .map(|_| [lcg(&mut s), lcg(&mut s), lcg(&mut s)])
            .collect();
        let dt = Delaunay::new(&p).unwrap();
        dt.validate().unwrap();
        check_volume(&dt);
        assert!(dt.duplicates.is_empty());
    }

    #[test]
    fn lattice_and_cube_corners() {
        let mut p = Vec::new();
        for i in 0..6 {
            for j in 0..6 {
                for k in 0..6 {
                    p.push([i as f64, j as f64, k as f64]);
                }
            }
        }
        let dt = Delaunay::new(&p).unwrap();
        dt.validate().unwrap();
        check_volume(&dt);
        let cube: Vec<Point3> = (0..8)
            .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
            .collect();
        let dt = Delaunay::new(&cube).unwrap();
        dt.validate().unwrap();
        check_volume(&dt);
        let n = dt.finite_tets().len();
        assert!(n == 5 || n == 6, "{n}");
    }

    #[test]
    fn cospherical_points_and_duplicates() {
        // Points on a sphere: all cospherical; with their centre and duplicates.
        let mut p: Vec<Point3> = crate::sphere::directions::fibonacci(500)
            .into_iter()
            .map(|u| scale(normalize(u), 3.0))
            .collect();
        p.extend_from_within(..10);
        let dt = Delaunay::new(&p).unwrap();
        dt.validate().unwrap();
        check_volume(&dt);
        assert_eq!(dt.duplicates.len(), 10);
        assert_eq!(dt.points().len(), 500);
        assert_eq!(dt.vertex_of_input()[503], dt.vertex_of_input()[3]);
        // An octahedron and cube corners together (many cospherical quintuples).
        let mut q: Vec<Point3> = vec![
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [0.0; 3],
        ];
        let r = 1.0 / 3f64.sqrt();
        for i in 0..8 {
            q.push([0, 1, 2].map(|k| if (i >> k) & 1 == 1 { r } else { -r }));
        }
        let dt = Delaunay::new(&q).unwrap();
        dt.validate().unwrap();
        check_volume(&dt);
    }

    #[test]
    fn degenerate_inputs_rejected() {
        let flat: Vec<Point3> = (0..20).map(|i| [i as f64, (i * i) as f64, 0.0]).collect();
        let e = Delaunay::new(&flat).unwrap_err();
        assert!(e.to_string().contains("coplanar"), "{e}");
        let line: Vec<Point3> = (0..20).map(|i| [i as f64, 2.0 * i as f64, 0.0]).collect();
        assert!(Delaunay::new(&line)
            .unwrap_err()
            .to_string()
            .contains("collinear"));
        assert!(Delaunay::new(&[[0.0; 3]; 9]).is_err());
        assert!(Delaunay::new(&[[0.0, 0.0, f64::NAN]; 9]).is_err());
    }

    #[test]
    fn morton_interleaves_bits_x_first() {
        let mut st = 3u64;
        for _ in 0..1000 {
            let p = [0, 1, 2].map(|_| lcg(&mut st));
            let q: [u64; 3] = [0, 1, 2].map(|k| ((p[k] * 2097151.0) as u64).min((1 << 21) - 1));
            let mut want = 0u64;
            for bit in (0..21).rev() {
                for k in 0..3 {
                    want = (want << 1) | ((q[k] >> bit) & 1);
                }
            }
            assert_eq!(morton(p, [0.0; 3], 2097151.0), want);
        }
    }
}
