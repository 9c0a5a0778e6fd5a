//! Edge topology of a triangle soup: undirected edges with the faces that use them, built by
//! sorting (no hash maps on the hot path), face connected components and vertex umbrellas.

use super::TriMesh;

/// One use of an undirected edge by a face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdgeUse {
    pub face: u32,
    /// True when the face traverses the edge from its smaller to its larger vertex index.
    pub forward: bool,
}

/// Every undirected edge `(lo, hi)` of the mesh with its uses, grouped and sorted by edge.
#[derive(Clone, Debug)]
pub struct EdgeTable {
    /// Sorted edge keys `(lo, hi)`, `lo < hi`.
    pub edges: Vec<(u32, u32)>,
    /// `uses[offsets[e]..offsets[e + 1]]` are the uses of edge `e`.
    pub offsets: Vec<u32>,
    pub uses: Vec<EdgeUse>,
}

impl EdgeTable {
    /// Builds the table from all faces whose three indices are distinct (faces with repeated
    /// indices have no well-defined edges and are skipped; validation counts them).
    pub fn new(mesh: &TriMesh) -> Self {
        let mut all: Vec<(u64, EdgeUse)> = Vec::with_capacity(mesh.face_count() * 3);
        for (f, t) in mesh.faces().iter().enumerate() {
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let key = ((a.min(b) as u64) << 32) | a.max(b) as u64;
                all.push((
                    key,
                    EdgeUse {
                        face: f as u32,
                        forward: a < b,
                    },
                ));
            }
        }
        all.sort_unstable_by_key(|&(k, u)| (k, u.face, u.forward));
        let mut edges = Vec::with_capacity(all.len() / 2 + 1);
        let mut offsets = Vec::with_capacity(all.len() / 2 + 2);
        let mut uses = Vec::with_capacity(all.len());
        for (i, &(k, u)) in all.iter().enumerate() {
            if i == 0 || all[i - 1].0 != k {
                edges.push(((k >> 32) as u32, k as u32));
                offsets.push(uses.len() as u32);
            }
            uses.push(u);
        }
        offsets.push(uses.len() as u32);
        EdgeTable {
            edges,
            offsets,
            uses,
        }
    }

    pub fn len(&self) -> usize {
        self.edges.len()
    }

    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// The faces using edge `e`.
    pub fn uses_of(&self, e: usize) -> &[EdgeUse] {
        &self.uses[self.offsets[e] as usize..self.offsets[e + 1] as usize]
    }
}

/// A disjoint-set forest with path halving and union by index (deterministic roots).
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
        }
    }

    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let p = self.parent[x as usize];
            self.parent[x as usize] = self.parent[p as usize];
            x = self.parent[x as usize];
        }
        x
    }

    /// A label per element, numbering the sets 0, 1, … in order of their first element, and
    /// the number of sets.
    pub fn labels(&mut self) -> (Vec<u32>, usize) {
        let n = self.parent.len();
        let mut label = vec![u32::MAX; n];
        let mut root_label = vec![u32::MAX; n];
        let mut count = 0u32;
        for (x, l) in label.iter_mut().enumerate() {
            let r = self.find(x as u32) as usize;
            if root_label[r] == u32::MAX {
                root_label[r] = count;
                count += 1;
            }
            *l = root_label[r];
        }
        (label, count as usize)
    }

    /// Joins the sets of `a` and `b`; the smaller root index becomes the root.
    pub fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.parent[hi as usize] = lo;
        }
    }
}

/// Connected components of faces joined through shared edges: a component label per face
/// (0-based, numbered in order of first face) and the number of components. Faces with
/// repeated indices form components of their own.
pub fn face_components(mesh: &TriMesh, edges: &EdgeTable) -> (Vec<u32>, usize) {
    let mut uf = UnionFind::new(mesh.face_count());
    for e in 0..edges.len() {
        let u = edges.uses_of(e);
        for w in u.windows(2) {
            uf.union(w[0].face, w[1].face);
        }
    }
    uf.labels()
}

/// The number of vertices whose incident faces do not form a single umbrella (one fan joined
/// through manifold edges): pinch vertices and vertices on non-manifold edges.
pub fn non_manifold_vertex_count(mesh: &TriMesh, edges: &EdgeTable) -> usize {
    let faces = mesh.faces();
    let corner = |f: u32, v: u32| -> u32 {
        let t = faces[f as usize];
        let k = t.iter().position(|&x| x == v).expect("vertex of face");
        3 * f + k as u32
    };
    let mut uf = UnionFind::new(faces.len() * 3);
    for e in 0..edges.len() {
        let u = edges.uses_of(e);
        if u.len() == 2 {
            let (a, b) = edges.edges[e];
            uf.union(corner(u[0].face, a), corner(u[1].face, a));
            uf.union(corner(u[0].face, b), corner(u[1].face, b));
        }
    }
    // Count distinct corner roots per vertex.
    let mut first_root = vec![u32::MAX; mesh.vertex_count()];
    let mut bad = vec![false; mesh.vertex_count()];
    for (f, t) in faces.iter().enumerate() {
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            continue;
        }
        for (k, &v) in t.iter().enumerate() {
            let r = uf.find(3 * f as u32 + k as u32);
            let slot = &mut first_root[v as usize];
            if *slot == u32::MAX {
                *slot = r;
            } else if *slot != r {
                bad[v as usize] = true;
            }
        }
    }
    bad.iter().filter(|&&b| b).count()
}

/// A consistent orientation of every face, if one exists: `Some(flip)` where `flip[f]` says
/// whether face `f` must be reversed so that every manifold edge is used once in each
/// direction (the lowest-indexed face of each component keeps its orientation); `None` when a
/// component is non-orientable (a Möbius band, say). Non-manifold edges are ignored.
pub fn consistent_orientation(mesh: &TriMesh, edges: &EdgeTable) -> Option<Vec<bool>> {
    let nf = mesh.face_count();
    // Face adjacency through manifold edges: (neighbour, same_direction).
    let mut adj_off = vec![0u32; nf + 1];
    for e in 0..edges.len() {
        let u = edges.uses_of(e);
        if u.len() == 2 {
            adj_off[u[0].face as usize + 1] += 1;
            adj_off[u[1].face as usize + 1] += 1;
        }
    }
    for f in 0..nf {
        adj_off[f + 1] += adj_off[f];
    }
    let mut fill = adj_off.clone();
    let mut adj = vec![(0u32, false); adj_off[nf] as usize];
    for e in 0..edges.len() {
        let u = edges.uses_of(e);
        if u.len() == 2 {
            let same = u[0].forward == u[1].forward;
            for (a, b) in [(u[0].face, u[1].face), (u[1].face, u[0].face)] {
                adj[fill[a as usize] as usize] = (b, same);
                fill[a as usize] += 1;
            }
        }
    }
    let mut flip = vec![false; nf];
    let mut seen = vec![false; nf];
    let mut stack = Vec::new();
    for start in 0..nf {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        stack.push(start as u32);
        while let Some(f) = stack.pop() {
            let f = f as usize;
            for &(g, same) in &adj[adj_off[f] as usize..adj_off[f + 1] as usize] {
                // A shared edge used in the same direction needs exactly one of the two flipped.
                let want = flip[f] ^ same;
                if seen[g as usize] {
                    if flip[g as usize] != want {
                        return None;
                    }
                } else {
                    seen[g as usize] = true;
                    flip[g as usize] = want;
                    stack.push(g);
                }
            }
        }
    }
    Some(flip)
}
