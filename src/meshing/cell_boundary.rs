//! The boundary of a set of Delaunay tetrahedra as a closed, outward, manifold triangle mesh.
//!
//! Where the set's cells meet only along an edge or at a vertex, its raw boundary is not a
//! manifold: an edge lies on 4, 6, … facets, or a vertex has several umbrellas. α-shapes
//! produce both at any α below the one that fills the grain. The surface is resolved as the
//! boundary of the solid with those contacts cut apart, the way a solid modeller separates
//! two cubes that share an edge:
//! 1. around each boundary edge, a facet's twin is the first boundary facet met by turning
//!    about the edge through interior cells, so the two facets of one interior wedge are glued;
//! 2. each vertex gets one copy per umbrella of facets so glued;
//! 3. where two distinct resolved edges still join the same two vertex copies (a solid that
//!    wraps around an edge to touch itself), every such edge after the first is split at its
//!    midpoint.
//!
//! Geometry is unchanged: copies coincide with their vertex, midpoints lie on their edge, and
//! the mesh encloses exactly the union of the cells (its volume is their total volume).

use super::delaunay::{Delaunay, Tet};
use crate::error::{GkError, Result};
use crate::kernel::vector::{add, scale};
use crate::mesh::topology::UnionFind;
use crate::mesh::{Point3, TriMesh};
use rayon::prelude::*;
use std::collections::{HashMap, HashSet};

/// Outward facet opposite vertex k of a positively oriented tetrahedron.
const FACE: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// A resolved boundary.
#[derive(Clone, Debug)]
pub struct CellBoundary {
    /// The closed, outward, manifold surface (vertices: Delaunay order, copies after their
    /// original, then midpoints).
    pub mesh: TriMesh,
    /// Extra vertex copies made at non-manifold vertices and edges.
    pub split_vertices: usize,
    /// Edges split at their midpoint (step 3).
    pub split_edges: usize,
    /// Edge-connected components of the surface, and its Euler characteristic V − E + F
    /// (2 per sphere; a single genus-0 surface has components 1 and χ 2).
    pub components: usize,
    pub euler_characteristic: i64,
}

/// Boundary facets between the cells marked `inside` and the others, as (cell, k): the facet
/// opposite the cell's vertex k. Dead and infinite slots must not be marked.
fn facet_slots(tets: &[Tet], inside: &[bool]) -> Vec<(u32, u8)> {
    let mut out = Vec::new();
    for (i, t) in tets.iter().enumerate() {
        if inside[i] {
            for k in 0..4 {
                if !inside[t.n[k].index()] {
                    out.push((i as u32, k as u8));
                }
            }
        }
    }
    out
}

fn triple(t: &Tet, k: u8) -> [u32; 3] {
    FACE[k as usize].map(|j| t.v[j].0)
}

/// Outward boundary facets (Delaunay vertex triples) of the cells marked `inside`.
pub fn boundary_facets(dt: &Delaunay, inside: &[bool]) -> Vec<[u32; 3]> {
    let (tets, _) = dt.slots();
    facet_slots(tets, inside)
        .into_iter()
        .map(|(c, k)| triple(&tets[c as usize], k))
        .collect()
}

/// Position of vertex `v` in tetrahedron `t`.
fn pos(t: &Tet, v: u32) -> usize {
    t.v.iter()
        .position(|&x| x.0 == v)
        .expect("vertex of the cell")
}

/// The boundary facet glued to facet (cell, k) across its edge a–b: turn about a–b through
/// interior cells, starting across the cell's other facet on a–b (the one opposite `c`, the
/// facet's third vertex), until the next cell is not interior.
fn twin_slot(tets: &[Tet], inside: &[bool], cell: u32, a: u32, b: u32, c: u32) -> (u32, u8) {
    let (mut cur, mut o) = (cell, c);
    // A ring has fewer cells than the triangulation; the bound only guards corrupt input.
    for _ in 0..tets.len() {
        let t = &tets[cur as usize];
        let po = pos(t, o);
        let next = t.n[po].0;
        if !inside[next as usize] {
            return (cur, po as u8);
        }
        // The shared facet is {a, b, w}; in `next` the facet on a–b after it is opposite w.
        let w =
            t.v.into_iter()
                .map(|x| x.0)
                .find(|&x| x != a && x != b && x != o)
                .unwrap();
        cur = next;
        o = w;
    }
    unreachable!("the ring of an edge closes")
}

/// A cell set's boundary facets glued through interior wedges (steps 1–2): the facets
/// (Delaunay vertex triples), each half-edge's twin facet, and the corner classes (corners
/// glued across an edge share a vertex copy; one class per copy).
struct Glued {
    faces: Vec<[u32; 3]>,
    /// twin[3f + j]: the facet glued to facet f across its edge j (corners j → j+1).
    twin: Vec<u32>,
    corners: UnionFind,
}

fn glue(dt: &Delaunay, inside: &[bool]) -> Result<Glued> {
    let (tets, alive) = dt.slots();
    if inside.len() != tets.len() {
        return Err(GkError::InvalidArgument(format!(
            "{} flags for {} cells",
            inside.len(),
            tets.len()
        )));
    }
    if inside
        .iter()
        .zip(tets.iter().zip(alive))
        .any(|(&i, (t, &a))| i && (!a || t.is_infinite()))
    {
        return Err(GkError::InvalidArgument(
            "only live finite cells can be inside".into(),
        ));
    }
    let slots = facet_slots(tets, inside);
    if slots.is_empty() {
        return Err(GkError::Degenerate("no interior cell".into()));
    }
    let faces: Vec<[u32; 3]> = slots
        .iter()
        .map(|&(c, k)| triple(&tets[c as usize], k))
        .collect();
    // Facet index of each (cell, k) slot.
    let mut slot_id = vec![u32::MAX; 4 * tets.len()];
    for (f, &(c, k)) in slots.iter().enumerate() {
        slot_id[4 * c as usize + k as usize] = f as u32;
    }
    let twin: Vec<u32> = (0..3 * slots.len())
        .into_par_iter()
        .with_min_len(4096)
        .map(|h| {
            let (f, j) = (h / 3, h % 3);
            let t = faces[f];
            let (c, k) = twin_slot(
                tets,
                inside,
                slots[f].0,
                t[j],
                t[(j + 1) % 3],
                t[(j + 2) % 3],
            );
            slot_id[4 * c as usize + k as usize]
        })
        .collect();
    let corner =
        |f: u32, v: u32| 3 * f + faces[f as usize].iter().position(|&x| x == v).unwrap() as u32;
    let mut corners = UnionFind::new(3 * slots.len());
    for (h, &g) in twin.iter().enumerate() {
        let (f, j) = (h as u32 / 3, h % 3);
        let t = faces[f as usize];
        for v in [t[j], t[(j + 1) % 3]] {
            corners.union(corner(f, v), corner(g, v));
        }
    }
    Ok(Glued {
        faces,
        twin,
        corners,
    })
}

impl Glued {
    /// Edge-connected components of the glued facets.
    fn components(&self) -> usize {
        let mut uf = UnionFind::new(self.faces.len());
        for (h, &g) in self.twin.iter().enumerate() {
            uf.union(h as u32 / 3, g);
        }
        uf.labels().1
    }

    /// Distinct Delaunay vertices used.
    fn distinct_vertices(&self, n: usize) -> usize {
        let mut used = vec![false; n];
        for &v in self.faces.iter().flatten() {
            used[v as usize] = true;
        }
        used.into_iter().filter(|&u| u).count()
    }
}

/// The topology of a cell set's resolved boundary, without building it (the grain-α search
/// asks this of many α).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryTopology {
    pub faces: usize,
    /// Vertices of the resolved surface before midpoint splits (one per umbrella).
    pub vertex_copies: usize,
    /// Copies beyond one per Delaunay vertex, and glued edges that would be split at their
    /// midpoint (see [`CellBoundary`]).
    pub split_vertices: usize,
    pub split_edges: usize,
    pub components: usize,
    pub euler_characteristic: i64,
}

impl BoundaryTopology {
    /// One closed surface of genus 0 that needs no cut: a sphere, embedded.
    pub fn is_embedded_sphere(&self) -> bool {
        self.split_vertices == 0
            && self.split_edges == 0
            && self.components == 1
            && self.euler_characteristic == 2
    }
}

/// [`BoundaryTopology`] of the cells marked `inside` (as for [`cell_boundary`]).
pub fn boundary_topology(dt: &Delaunay, inside: &[bool]) -> Result<BoundaryTopology> {
    let mut g = glue(dt, inside)?;
    let n = 3 * g.faces.len() as u32;
    let root: Vec<u32> = (0..n).map(|h| g.corners.find(h)).collect();
    let mut roots = root.clone();
    roots.sort_unstable();
    roots.dedup();
    let copies = roots.len();
    // One key per glued pair: the half-edge whose tail copy is the smaller.
    let mut edges: Vec<u64> = (0..n as usize)
        .filter_map(|h| {
            let (a, b) = (root[h], root[h - h % 3 + (h % 3 + 1) % 3]);
            (a < b).then_some((a as u64) << 32 | b as u64)
        })
        .collect();
    edges.sort_unstable();
    let repeats = edges.windows(2).filter(|w| w[0] == w[1]).count();
    let f = g.faces.len();
    Ok(BoundaryTopology {
        faces: f,
        vertex_copies: copies,
        split_vertices: copies - g.distinct_vertices(dt.points().len()),
        split_edges: repeats,
        components: g.components(),
        euler_characteristic: copies as i64 - f as i64 / 2,
    })
}

/// The resolved boundary of the cells marked `inside` (length: [`Delaunay::slots`]; dead and
/// infinite slots must be false). An empty set is an error.
pub fn cell_boundary(dt: &Delaunay, inside: &[bool]) -> Result<CellBoundary> {
    let mut g = glue(dt, inside)?;
    let components = g.components();
    let n = 3 * g.faces.len() as u32;
    // Copies numbered by (Delaunay vertex, umbrella), so the order does not depend on facets.
    let mut keys: Vec<(u32, u32)> = (0..n)
        .map(|h| (g.faces[h as usize / 3][h as usize % 3], g.corners.find(h)))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    let p = dt.points();
    let verts: Vec<Point3> = keys.iter().map(|&(v, _)| p[v as usize]).collect();
    let split_vertices = keys.len() - g.distinct_vertices(p.len());
    let resolved: Vec<[u32; 3]> = (0..g.faces.len() as u32)
        .map(|f| {
            [0, 1, 2].map(|j| {
                let k = (g.faces[f as usize][j], g.corners.find(3 * f + j as u32));
                keys.binary_search(&k).unwrap() as u32
            })
        })
        .collect();
    let (mesh, split_edges) = split_multi_edges(verts, resolved, &g.twin)?;
    // Closed: every edge has two faces, E = 3F/2.
    let euler_characteristic = mesh.vertex_count() as i64 - mesh.face_count() as i64 / 2;
    Ok(CellBoundary {
        mesh,
        split_vertices,
        split_edges,
        components,
        euler_characteristic,
    })
}

/// Step 3: split at its midpoint every glued edge pair after the first that joins the same
/// two vertex copies.
fn split_multi_edges(
    mut verts: Vec<Point3>,
    faces: Vec<[u32; 3]>,
    twin: &[u32],
) -> Result<(TriMesh, usize)> {
    let key = |f: &[u32; 3], j: usize| {
        let (a, b) = (f[j], f[(j + 1) % 3]);
        (a.min(b), a.max(b))
    };
    // One representative half-edge (the one with a < b) per glued pair.
    let mut seen: HashSet<(u32, u32)> = HashSet::new();
    let mut mid_of_half: HashMap<usize, u32> = HashMap::new();
    for (f, t) in faces.iter().enumerate() {
        for j in 0..3 {
            if t[j] > t[(j + 1) % 3] {
                continue;
            }
            let h = 3 * f + j;
            let e = key(t, j);
            if !seen.insert(e) {
                let g = twin[h] as usize;
                let jg = (0..3).find(|&k| key(&faces[g], k) == e && faces[g][k] == t[(j + 1) % 3]);
                let jg = jg.ok_or_else(|| GkError::Degenerate("unglued boundary edge".into()))?;
                let m = verts.len() as u32;
                verts.push(scale(
                    add(verts[t[j] as usize], verts[t[(j + 1) % 3] as usize]),
                    0.5,
                ));
                mid_of_half.insert(h, m);
                mid_of_half.insert(3 * g + jg, m);
            }
        }
    }
    let split = mid_of_half.len() / 2;
    if split == 0 {
        return Ok((TriMesh::new(verts, faces)?, 0));
    }
    let mut out = Vec::with_capacity(faces.len() + 2 * split);
    for (f, t) in faces.iter().enumerate() {
        let mids: Vec<(usize, u32)> = (0..3)
            .filter_map(|j| mid_of_half.get(&(3 * f + j)).map(|&m| (j, m)))
            .collect();
        match mids.as_slice() {
            [] => out.push(*t),
            // One split edge j: two triangles from the opposite corner.
            &[(j, m)] => {
                let (a, b, c) = (t[j], t[(j + 1) % 3], t[(j + 2) % 3]);
                out.push([a, m, c]);
                out.push([m, b, c]);
            }
            // Several: fan from the face centroid around the polygon with midpoints inserted.
            _ => {
                let c = verts.len() as u32;
                let g = t.iter().fold([0.0; 3], |s, &v| add(s, verts[v as usize]));
                verts.push(scale(g, 1.0 / 3.0));
                let mut ring = Vec::new();
                for j in 0..3 {
                    ring.push(t[j]);
                    if let Some(&(_, m)) = mids.iter().find(|x| x.0 == j) {
                        ring.push(m);
                    }
                }
                for k in 0..ring.len() {
                    out.push([ring[k], ring[(k + 1) % ring.len()], c]);
                }
            }
        }
    }
    Ok((TriMesh::new(verts, out)?, split))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mass::integrate;
    use crate::kernel::vector::{cross, dot, sub};
    use crate::mesh::validate::report;

    fn cell_volume(dt: &Delaunay, t: &Tet) -> f64 {
        let p = t.v.map(|v| dt.points()[v.index()]);
        let (u, v, w) = (sub(p[1], p[0]), sub(p[2], p[0]), sub(p[3], p[0]));
        dot(u, cross(v, w)) / 6.0
    }

    fn centroid_inside(dt: &Delaunay, boxes: &[[f64; 6]]) -> Vec<bool> {
        let (tets, alive) = dt.slots();
        tets.iter()
            .zip(alive)
            .map(|(t, &a)| {
                if !a || t.is_infinite() {
                    return false;
                }
                let c =
                    t.v.iter()
                        .fold([0.0; 3], |s, &v| add(s, dt.points()[v.index()]));
                let c = scale(c, 0.25);
                boxes
                    .iter()
                    .any(|b| (0..3).all(|k| c[k] > b[k] && c[k] < b[k + 3]))
            })
            .collect()
    }

    fn cube_points(o: [f64; 3]) -> Vec<Point3> {
        (0..8)
            .map(|i| [0, 1, 2].map(|k| o[k] + ((i >> k) & 1) as f64))
            .collect()
    }

    /// Two unit cubes that touch along an edge (or at a vertex) become two closed cubes.
    #[test]
    fn cubes_touching_along_an_edge_or_at_a_vertex_are_cut_apart() {
        for (second, shared) in [([1.0, 1.0, 0.0], 2), ([1.0, 1.0, 1.0], 1)] {
            let mut p = cube_points([0.0; 3]);
            p.extend(cube_points(second));
            let dt = Delaunay::new(&p).unwrap();
            assert_eq!(dt.duplicates.len(), shared);
            let b2 = [
                second[0],
                second[1],
                second[2],
                second[0] + 1.0,
                second[1] + 1.0,
                second[2] + 1.0,
            ];
            let inside = centroid_inside(&dt, &[[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], b2]);
            let raw = boundary_facets(&dt, &inside);
            assert_eq!(raw.len(), 24);
            let raw_mesh = TriMesh::new(dt.points().to_vec(), raw).unwrap();
            assert!(!report(&raw_mesh).manifold);
            let b = cell_boundary(&dt, &inside).unwrap();
            assert_eq!(b.split_vertices, shared);
            assert_eq!(b.split_edges, 0);
            let r = report(&b.mesh);
            assert!(r.is_closed_oriented_manifold(), "{r:?}");
            assert_eq!(r.components, 2);
            assert_eq!(r.genus, Some(0));
            assert_eq!((b.components, b.euler_characteristic), (2, 4));
            assert!((integrate(&b.mesh).volume - 2.0).abs() < 1e-12);
        }
    }

    /// Random subsets of a random triangulation's cells (far wilder than any α-shape): the
    /// resolved boundary is always a closed oriented manifold enclosing the cells' volume.
    #[test]
    fn random_cell_sets_resolve_to_closed_manifolds_of_their_volume() {
        let mut s = 11u64;
        let mut r = move || crate::random::lcg(&mut s);
        let p: Vec<Point3> = (0..400).map(|_| [r(), r(), r()]).collect();
        let dt = Delaunay::new(&p).unwrap();
        let (tets, alive) = dt.slots();
        let (mut split_v, mut split_e) = (0, 0);
        for fraction in [0.1, 0.3, 0.5, 0.7] {
            let inside: Vec<bool> = tets
                .iter()
                .zip(alive)
                .map(|(t, &a)| a && !t.is_infinite() && r() < fraction)
                .collect();
            let volume: f64 = tets
                .iter()
                .zip(&inside)
                .filter(|(_, &i)| i)
                .map(|(t, _)| cell_volume(&dt, t))
                .sum();
            let b = cell_boundary(&dt, &inside).unwrap();
            let rep = report(&b.mesh);
            assert!(rep.is_closed_oriented_manifold(), "{fraction}: {rep:?}");
            assert_eq!(rep.non_manifold_vertices, 0);
            assert_eq!(b.components, rep.components);
            assert_eq!(b.euler_characteristic, rep.euler_characteristic);
            let t = boundary_topology(&dt, &inside).unwrap();
            assert_eq!(
                (
                    t.split_vertices,
                    t.split_edges,
                    t.components,
                    t.euler_characteristic
                ),
                (
                    b.split_vertices,
                    b.split_edges,
                    b.components,
                    b.euler_characteristic
                )
            );
            assert!(!t.is_embedded_sphere());
            let v = integrate(&b.mesh).volume;
            assert!((v - volume).abs() < 1e-9 * volume, "{v} vs {volume}");
            assert!(b.mesh.face_count() >= boundary_facets(&dt, &inside).len());
            split_v += b.split_vertices;
            split_e += b.split_edges;
        }
        // The sets are non-manifold in many places (3310 vertex copies, 101 edges wrapped
        // round on this seed), so every step of the resolution ran.
        assert!(split_v > 100 && split_e > 10, "{split_v} {split_e}");
    }

    #[test]
    fn bad_flags_are_errors() {
        let dt = Delaunay::new(&cube_points([0.0; 3])).unwrap();
        let n = dt.slots().0.len();
        assert!(cell_boundary(&dt, &vec![false; n]).is_err());
        assert!(cell_boundary(&dt, &vec![false; n + 1]).is_err());
        let infinite = dt
            .slots()
            .0
            .iter()
            .map(|t| t.is_infinite())
            .collect::<Vec<_>>();
        assert!(cell_boundary(&dt, &infinite).is_err());
    }
}
