//! Outgoing half-edges of every vertex in compressed-row form, and the linear-time checks
//! built on it: classification of every edge (boundary, non-manifold, inconsistently
//! oriented) by looking the opposite half-edge up in its target's short list, and the umbrella
//! walk around each vertex. This is the fast gate in front of every computation that needs a
//! closed oriented 2-manifold; [`super::topology::EdgeTable`] serves the full report.

use super::topology::UnionFind;
use super::TriMesh;
use rayon::prelude::*;

/// For each vertex `a`, the half-edges `a → b` of the faces, as `(b, face)`.
pub struct VertexStar {
    offsets: Vec<u32>,
    out: Vec<(u32, u32)>,
}

impl VertexStar {
    /// Builds the star of every vertex from the faces with three distinct indices.
    pub fn new(mesh: &TriMesh) -> Self {
        let nv = mesh.vertex_count();
        let valid = |t: &[u32; 3]| t[0] != t[1] && t[1] != t[2] && t[2] != t[0];
        let mut offsets = vec![0u32; nv + 1];
        for t in mesh.faces().iter().filter(|t| valid(t)) {
            for &v in t {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 0..nv {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut out = vec![(0u32, 0u32); offsets[nv] as usize];
        for (f, t) in mesh.faces().iter().enumerate() {
            if !valid(t) {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                out[fill[a as usize] as usize] = (b, f as u32);
                fill[a as usize] += 1;
            }
        }
        VertexStar { offsets, out }
    }

    /// The half-edges leaving `a`.
    #[inline]
    pub fn of(&self, a: u32) -> &[(u32, u32)] {
        &self.out[self.offsets[a as usize] as usize..self.offsets[a as usize + 1] as usize]
    }

    /// The face of the unique half-edge `a → b`, if there is exactly one.
    #[inline]
    pub fn unique(&self, a: u32, b: u32) -> Option<u32> {
        let mut found = None;
        for &(t, f) in self.of(a) {
            if t == b {
                if found.is_some() {
                    return None;
                }
                found = Some(f);
            }
        }
        found
    }
}

/// Edge and vertex defects found by [`closed_manifold_check`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Defects {
    pub repeated_index_faces: usize,
    pub boundary_edges: usize,
    pub non_manifold_edges: usize,
    pub inconsistent_edges: usize,
    pub non_manifold_vertices: usize,
}

impl Defects {
    pub fn is_clean(&self) -> bool {
        *self == Defects::default()
    }
}

/// Classifies every undirected edge once (at its use by the lowest-indexed face) and, when
/// the edges are clean, walks the umbrella of every vertex. Parallel, deterministic.
pub fn closed_manifold_check(mesh: &TriMesh, star: &VertexStar) -> Defects {
    let faces = mesh.faces();
    let repeated_index_faces = faces
        .iter()
        .filter(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
        .count();
    let (boundary, nonman, inconsistent) = faces
        .par_iter()
        .enumerate()
        .with_min_len(4096)
        .map(|(f, t)| {
            let mut c = (0usize, 0usize, 0usize);
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return c;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let (mut same, mut opposite, mut min_face) = (0, 0, u32::MAX);
                for &(x, g) in star.of(a) {
                    if x == b {
                        same += 1;
                        min_face = min_face.min(g);
                    }
                }
                for &(x, g) in star.of(b) {
                    if x == a {
                        opposite += 1;
                        min_face = min_face.min(g);
                    }
                }
                // A triangle uses each of its edges once, so the lowest face is one use.
                if min_face != f as u32 {
                    continue; // counted at another use of this edge
                }
                match same + opposite {
                    1 => c.0 += 1,
                    2 if same == 2 || opposite == 2 => c.2 += 1,
                    2 => {}
                    _ => c.1 += 1,
                }
            }
            c
        })
        .reduce(|| (0, 0, 0), |x, y| (x.0 + y.0, x.1 + y.1, x.2 + y.2));
    let mut d = Defects {
        repeated_index_faces,
        boundary_edges: boundary,
        non_manifold_edges: nonman,
        inconsistent_edges: inconsistent,
        non_manifold_vertices: 0,
    };
    if d.is_clean() {
        d.non_manifold_vertices = (0..mesh.vertex_count() as u32)
            .into_par_iter()
            .with_min_len(4096)
            .filter(|&v| !single_umbrella(mesh, star, v))
            .count();
    }
    d
}

/// True when the faces around `v` form one fan (requires clean, consistently oriented edges,
/// so the walk from face to face around `v` is a permutation of its faces).
fn single_umbrella(mesh: &TriMesh, star: &VertexStar, v: u32) -> bool {
    let out = star.of(v);
    let Some(&(_, f0)) = out.first() else {
        return true; // unreferenced
    };
    let (mut f, mut steps) = (f0, 0);
    loop {
        // In face f = (v, b, c) the half-edge c → v arrives at v; its opposite v → c lies in
        // the next face of the fan.
        let t = mesh.faces()[f as usize];
        let k = t.iter().position(|&x| x == v).expect("v is a corner of f");
        match star.unique(v, t[(k + 2) % 3]) {
            Some(g) => f = g,
            None => return false,
        }
        steps += 1;
        if f == f0 || steps > out.len() {
            return steps == out.len();
        }
    }
}

/// Face components through shared edges (labels numbered in order of first face).
pub fn components(mesh: &TriMesh, star: &VertexStar) -> (Vec<u32>, usize) {
    let mut uf = UnionFind::new(mesh.face_count());
    for (f, t) in mesh.faces().iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if a == b {
                continue;
            }
            // Same-direction uses are found from either side; opposite uses only from the
            // side a < b, which halves the work on a clean mesh.
            for &(x, g) in star.of(a) {
                if x == b && g != f as u32 {
                    uf.union(f as u32, g);
                }
            }
            if a < b {
                for &(x, g) in star.of(b) {
                    if x == a {
                        uf.union(f as u32, g);
                    }
                }
            }
        }
    }
    uf.labels()
}
