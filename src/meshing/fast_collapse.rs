//! Fast quadric edge collapse for closed 2-manifold meshes, in passes: the idea behind
//! meshoptimizer's `meshopt_simplify` (Kapoulkine), written here from the description, not
//! its code. Every vertex carries the sum of its faces' plane quadrics (Garland & Heckbert
//! 1997, planes weighted by the squared double area). Instead of a priority queue updated
//! after each collapse, each pass costs the edges, sorts the cheapest, and collapses them in
//! that order, each vertex at most once a pass (both endpoints of a collapse are locked for
//! the rest of it); then the faces are compacted and the next pass starts. Since an edge's
//! cost depends on its endpoints alone, the costs of the edges between untouched vertices
//! stay exact through a pass, and only the edges at a vertex the last pass touched are costed
//! again. A collapse is refused when it breaks the Dey–Edelsbrunner link condition (so the
//! output is a closed 2-manifold of the input's genus) or turns a face by 90° or more or
//! makes it degenerate.
//!
//! Where the merged vertex goes: with `optimal_placement`, at the merged quadric's minimum as
//! vcglib places it ([`Quadric::placement`]) once the mesh is within 8 times the target
//! (`OPTIMAL_WITHIN`); before that, and without `optimal_placement`, on the cheaper endpoint (no 3 × 3
//! solve: the dense stage's collapses move the surface far less than the final error, and on
//! the NIST gravel meshes the optimal placement from the start gave no lower Hausdorff
//! distance at 1.7× the time).
//!
//! Flat arrays throughout and no allocation per collapse: the adjacency is rebuilt once per
//! pass. The result is the same on any thread count (the costs are computed in parallel, the
//! collapses in one sorted order).

use super::decimate::Decimation;
use super::quadric::Quadric;
use crate::error::{GkError, Result};
use crate::kernel::vector::{cross, dot, norm, sub};
use crate::mesh::halfedge::{closed_manifold_check, VertexStar};
use crate::mesh::{bbox_diagonal, Point3, TriMesh};
use rayon::prelude::*;

/// A pass's candidates are the edges at most `PASS_SLACK` times as costly as the k-th
/// cheapest, k at most 1/`PASS_FRACTION` of the edges (on the NIST gravel meshes, 1.0 and 6
/// gave the lowest Hausdorff distance of 1.0/1.5 × 6/20).
const PASS_FRACTION: usize = 6;
const PASS_SLACK: f64 = 1.0;

/// The optimal placement starts when the mesh has at most this many times the target faces
/// (private: cbindgen would put a public float constant in the C header, which cffi cannot
/// parse).
const OPTIMAL_WITHIN: f64 = 8.0;

/// Faces around each vertex in one flat array (compressed rows).
struct VertexFaces {
    start: Vec<u32>,
    faces: Vec<u32>,
}

impl VertexFaces {
    fn new(n: usize, faces: &[[u32; 3]]) -> Self {
        let mut vf = VertexFaces {
            start: Vec::new(),
            faces: Vec::new(),
        };
        vf.rebuild(n, faces);
        vf
    }

    /// Recomputes the rows for `faces`, reusing the buffers.
    fn rebuild(&mut self, n: usize, faces: &[[u32; 3]]) {
        let start = &mut self.start;
        start.clear();
        start.resize(n + 1, 0);
        for t in faces {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        self.faces.clear();
        self.faces.resize(3 * faces.len(), 0);
        for (f, t) in faces.iter().enumerate() {
            for &v in t {
                let slot = &mut start[v as usize];
                self.faces[*slot as usize] = f as u32;
                *slot += 1;
            }
        }
        // The fill moved each row's start to the next row's: shift back.
        for i in (1..=n).rev() {
            start[i] = start[i - 1];
        }
        start[0] = 0;
    }

    fn of(&self, v: usize) -> &[u32] {
        &self.faces[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// Collapses `mesh` (a closed 2-manifold) to `target` faces (an odd target ends one below;
/// a closed mesh keeps at least 4, so a target below ends there, not reached, as the greedy
/// order does), the merged vertices placed as the module doc says. Stops above the target
/// when no collapse is allowed.
pub fn fast_collapse(mesh: &TriMesh, target: usize, optimal_placement: bool) -> Result<Decimation> {
    if !is_closed_manifold(mesh) {
        return Err(GkError::InvalidMesh(
            "the fast decimation needs a closed, consistently oriented 2-manifold (repair the \
             mesh, or use the default decimation)"
                .into(),
        ));
    }
    collapse_closed(mesh, target, optimal_placement)
}

/// Whether the passes apply: the half-edge gate the mesh checks use (cross-checked against
/// the full edge-table report in tests/validate_repair.rs).
pub(crate) fn is_closed_manifold(mesh: &TriMesh) -> bool {
    closed_manifold_check(mesh, &VertexStar::new(mesh)).is_clean()
}

/// [`fast_collapse`] on a mesh [`is_closed_manifold`] accepted.
pub(crate) fn collapse_closed(
    mesh: &TriMesh,
    target: usize,
    optimal_placement: bool,
) -> Result<Decimation> {
    let requested = target;
    let target = target.max(4);
    let mut pos: Vec<Point3> = mesh.vertices().to_vec();
    let mut faces: Vec<[u32; 3]> = mesh.faces().to_vec();
    let n = pos.len();
    let mut vf = VertexFaces::new(n, &faces);
    let mut quadric: Vec<Quadric> = (0..n)
        .into_par_iter()
        .with_min_len(4096)
        .map(|v| {
            let mut q = Quadric::default();
            for &f in vf.of(v) {
                let p = faces[f as usize].map(|w| pos[w as usize]);
                let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
                q.add(&Quadric::plane(nrm, dot(nrm, p[0])));
            }
            q
        })
        .collect();
    // Costs relative to the mesh size; a length term orders the free collapses of flat
    // regions, shortest first.
    let diag = bbox_diagonal(&pos).max(f64::MIN_POSITIVE);
    let scale = Scale {
        error: diag.powi(-6),
        length: 1e-12 * diag.powi(-2),
        area_eps: 1e-24 * diag * diag,
    };
    let mut mark = vec![0u32; n];
    let mut lock = vec![0u32; n];
    let mut stamp = 0u32;
    let mut collapses = 0usize;
    let mut refused_geometry = 0usize;
    let mut refused_topology = 0usize;
    let mut pass = 0u32;
    let mut uncapped = false;
    // Each face's three edges (e: from corner e to e + 1) with their cost, direction and
    // whether the face owns the edge (it runs from the lower vertex there). A cost depends on
    // its endpoints' quadrics and positions alone, so only the edges at a vertex a collapse
    // touched in the last pass are costed again.
    let none = (f64::MAX, 0u32, 0u32);
    let mut slots: Vec<[(f64, u32, u32); 3]> = vec![[none; 3]; faces.len()];
    // (cost bits, from, to): the bits of a non-negative float sort as the float does.
    let mut candidates: Vec<(u64, u32, u32)> = Vec::new();
    let mut costs: Vec<u64> = Vec::new();
    let mut last_optimal = false;
    while faces.len() > target {
        pass += 1;
        if pass > 1 {
            vf.rebuild(n, &faces);
        }
        let optimal = optimal_placement && faces.len() as f64 <= OPTIMAL_WITHIN * target as f64;
        let all = pass == 1 || optimal != last_optimal;
        last_optimal = optimal;
        let stale = |v: u32| all || lock[v as usize] == pass - 1;
        faces
            .par_iter()
            .zip(slots.par_iter_mut())
            .with_min_len(4096)
            .for_each(|(t, slot)| {
                for e in 0..3 {
                    let (a, b) = (t[e], t[(e + 1) % 3]);
                    if a < b && (stale(a) || stale(b)) {
                        let (cost, from, to, _) =
                            collapse_cost(&quadric, &pos, a, b, optimal, &scale);
                        slot[e] = (cost, from, to);
                    }
                }
            });
        candidates.clear();
        candidates.extend(faces.iter().zip(&slots).flat_map(|(t, slot)| {
            (0..3)
                .filter(move |&e| t[e] < t[(e + 1) % 3])
                .map(move |e| (slot[e].0.to_bits(), slot[e].1, slot[e].2))
        }));
        let edge_count = candidates.len();
        // Each collapse removes two faces. A pass collapses only edges about as cheap as the
        // k-th cheapest (k: what is still needed, at most a share of the edges), so that a
        // collapse that would have been costly is left for a pass on the updated quadrics;
        // only those are sorted.
        let needed = (faces.len() - target).div_ceil(2);
        let k = needed
            .min((edge_count / PASS_FRACTION).max(1))
            .min(candidates.len());
        let cap = {
            costs.clear();
            costs.extend(candidates.iter().map(|c| c.0));
            (f64::from_bits(*costs.select_nth_unstable(k - 1).1) * PASS_SLACK).to_bits()
        };
        // Once every edge under the cap is refused, the next pass takes every edge.
        if !uncapped {
            candidates.retain(|c| c.0 <= cap);
        }
        candidates.par_sort_unstable();
        let mut done = 0usize;
        for &(_, from, to) in &candidates {
            if done == needed {
                break;
            }
            let (a, b) = (from as usize, to as usize);
            // Only the two endpoints are locked: the costs of the edges between untouched
            // vertices are still exact, and their faces are kept current below (a collapsed
            // vertex renamed in place; the two faces on the edge left with a repeated index,
            // dead, dropped when the pass ends).
            if lock[a] == pass || lock[b] == pass {
                continue;
            }
            if !link_condition(&vf, &faces, a, b, &mut mark, &mut stamp) {
                refused_topology += 1;
                continue;
            }
            let p = if optimal {
                quadric[a].sum(&quadric[b]).placement(pos[a], pos[b])
            } else {
                pos[b]
            };
            if !keeps_orientation(&vf, &faces, &pos, a, b, p, &scale)
                || (optimal && !keeps_orientation(&vf, &faces, &pos, b, a, p, &scale))
            {
                refused_geometry += 1;
                continue;
            }
            for &f in vf.of(a) {
                for v in faces[f as usize].iter_mut() {
                    if *v == from {
                        *v = to;
                    }
                }
            }
            pos[b] = p;
            let qa = quadric[a];
            quadric[b].add(&qa);
            lock[a] = pass;
            lock[b] = pass;
            done += 1;
        }
        if done == 0 {
            if uncapped {
                break;
            }
            uncapped = true;
            continue;
        }
        uncapped = false;
        collapses += done;
        let mut live = 0;
        for f in 0..faces.len() {
            if !dead(&faces[f]) {
                faces[live] = faces[f];
                slots[live] = slots[f];
                live += 1;
            }
        }
        faces.truncate(live);
        slots.truncate(live);
        if faces.len() <= 4 {
            break;
        }
    }
    // Compact the vertices.
    let mut remap = vec![u32::MAX; n];
    let mut vertices = Vec::new();
    for t in faces.iter_mut() {
        for v in t.iter_mut() {
            let i = *v as usize;
            if remap[i] == u32::MAX {
                remap[i] = vertices.len() as u32;
                vertices.push(pos[i]);
            }
            *v = remap[i];
        }
    }
    let reached = faces.len() == requested;
    Ok(Decimation {
        mesh: TriMesh::new(vertices, faces)?,
        target_faces: requested,
        reached,
        collapses,
        topology_checked: true,
        refused_geometry,
        refused_topology,
        hausdorff_before_fit: None,
        hausdorff: None,
    })
}

/// The Dey–Edelsbrunner link condition for the edge (a, b) of a closed 2-manifold: a and b
/// share exactly the two vertices opposite the edge.
fn link_condition(
    vf: &VertexFaces,
    faces: &[[u32; 3]],
    a: usize,
    b: usize,
    mark: &mut [u32],
    stamp: &mut u32,
) -> bool {
    *stamp = stamp.wrapping_add(1);
    if *stamp == 0 {
        mark.fill(0);
        *stamp = 1;
    }
    let s = *stamp;
    for &f in vf.of(a) {
        let t = &faces[f as usize];
        if !dead(t) {
            for &w in t {
                mark[w as usize] = s;
            }
        }
    }
    let (mut shared, mut edge_faces) = (0usize, 0usize);
    for &f in vf.of(b) {
        let t = faces[f as usize];
        if dead(&t) {
            continue;
        }
        if t.contains(&(a as u32)) {
            edge_faces += 1;
        }
        for &w in &t {
            let w = w as usize;
            if w != a && w != b && mark[w] == s {
                // Counted once (0 is never a stamp).
                mark[w] = 0;
                shared += 1;
            }
        }
    }
    edge_faces == 2 && shared == 2
}

/// Whether moving `a` to `p` keeps every live face of `a` without `b` from turning by 90°
/// or more or becoming degenerate.
fn keeps_orientation(
    vf: &VertexFaces,
    faces: &[[u32; 3]],
    pos: &[Point3],
    a: usize,
    b: usize,
    p: Point3,
    scale: &Scale,
) -> bool {
    vf.of(a).iter().all(|&f| {
        let t = faces[f as usize];
        if dead(&t) || t.contains(&(b as u32)) {
            return true;
        }
        let old = t.map(|w| pos[w as usize]);
        let new = t.map(|w| if w as usize == a { p } else { pos[w as usize] });
        let n_old = cross(sub(old[1], old[0]), sub(old[2], old[0]));
        let n_new = cross(sub(new[1], new[0]), sub(new[2], new[0]));
        norm(n_new) > scale.area_eps && dot(n_old, n_new) > 0.0
    })
}

/// A face left with a repeated index by a collapse.
fn dead(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[2] == t[0]
}

/// The cost scales: quadric error and squared length over powers of the diagonal, and the
/// smallest double area a face may keep.
struct Scale {
    error: f64,
    length: f64,
    area_eps: f64,
}

/// The cost of collapsing the edge (`a`, `b`), its direction (`from` disappears into `to`)
/// and the merged vertex's position.
fn collapse_cost(
    quadric: &[Quadric],
    pos: &[Point3],
    a: u32,
    b: u32,
    optimal_placement: bool,
    scale: &Scale,
) -> (f64, u32, u32, Point3) {
    let q = quadric[a as usize].sum(&quadric[b as usize]);
    let (pa, pb) = (pos[a as usize], pos[b as usize]);
    let len = scale.length * dot(sub(pa, pb), sub(pa, pb));
    if optimal_placement {
        let p = q.placement(pa, pb);
        return (scale.error * q.eval(p) + len, a, b, p);
    }
    let (ca, cb) = (q.eval(pa), q.eval(pb));
    if cb <= ca {
        (scale.error * cb + len, a, b, pb)
    } else {
        (scale.error * ca + len, b, a, pa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mass::mass_properties;
    use crate::mesh::primitives::{cuboid, ellipsoid, icosphere, regular_tetrahedron};
    use crate::mesh::validate;

    const BALL: f64 = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;

    #[test]
    fn a_sphere_reaches_its_target_as_a_closed_genus_0_surface() {
        let s = icosphere(5, 10.0);
        for optimal in [false, true] {
            for target in [1000, 200, 100, 4] {
                let d = fast_collapse(&s, target, optimal).unwrap();
                assert_eq!(d.mesh.face_count(), target, "{target}");
                let t = validate::topology(&d.mesh);
                assert_eq!(
                    t.boundary_edges + t.non_manifold_edges + t.inconsistent_edges,
                    0
                );
                // Euler characteristic 2: genus 0.
                assert_eq!(
                    d.mesh.vertex_count() as i64 - t.edges.edges.len() as i64
                        + d.mesh.face_count() as i64,
                    2
                );
                let v = mass_properties(&d.mesh).unwrap().volume;
                assert!(v > 0.0, "{target}: {v}");
            }
        }
        // 200 faces of a sphere of radius 10 with every vertex an input vertex: on the
        // sphere, so the polyhedron is inscribed (below the ball's volume); spread over the
        // sphere, its 102 vertices keep 90 % of it (a geodesic polyhedron of that size keeps
        // 96 %). The quadric's minimum puts the last collapses' vertices outside the sphere,
        // where the tangent planes meet, so the volume lands closer to the ball's.
        let volume = |optimal| {
            mass_properties(&fast_collapse(&s, 200, optimal).unwrap().mesh)
                .unwrap()
                .volume
        };
        let (on, optimal) = (volume(false), volume(true));
        assert!(on < BALL && on > 0.9 * BALL, "{on} vs {BALL}");
        assert!(
            (optimal - BALL).abs() < 0.5 * (on - BALL).abs(),
            "{optimal} vs {on}"
        );
    }

    #[test]
    fn a_box_keeps_its_corners_and_the_result_is_the_same_on_any_thread_count() {
        // A subdivided box: its 8 corners are where three face planes meet, so the quadric
        // error keeps them, and 12 faces (two per side) are reached with the box intact.
        let mut b = cuboid(2.0, 3.0, 5.0);
        for _ in 0..4 {
            b = split(&b);
        }
        let d = fast_collapse(&b, 12, true).unwrap();
        assert_eq!(d.mesh.face_count(), 12);
        let v = mass_properties(&d.mesh).unwrap().volume;
        assert!((v - 30.0).abs() < 1e-9, "{v}");
        // Costs computed in parallel, collapses in one sorted order: the same bits.
        let e = ellipsoid(5, 3.0, 2.0, 1.0);
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| fast_collapse(&e, 300, true).unwrap().mesh)
        };
        let (one, two) = (run(1), run(2));
        assert_eq!(one.vertices(), two.vertices());
        assert_eq!(one.faces(), two.faces());
    }

    #[test]
    fn only_closed_oriented_manifolds_are_taken() {
        let refused =
            |m: &TriMesh| matches!(fast_collapse(m, 4, true), Err(GkError::InvalidMesh(_)));
        let open = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        assert!(refused(&open));
        // One face turned over: its edges run the same way as their neighbours'.
        let t = regular_tetrahedron(1.0);
        let mut faces = t.faces().to_vec();
        faces[0].swap(1, 2);
        assert!(refused(
            &TriMesh::new(t.vertices().to_vec(), faces).unwrap()
        ));
        // Two tetrahedra sharing one vertex: every edge is manifold, the vertex is not.
        // The second is the first reflected through vertex 0 (faces turned to stay outward).
        let o = t.vertices()[0];
        let mut vertices = t.vertices().to_vec();
        vertices.extend(
            t.vertices()[1..]
                .iter()
                .map(|p| [0, 1, 2].map(|k| 2.0 * o[k] - p[k])),
        );
        let mut faces = t.faces().to_vec();
        faces.extend(t.faces().iter().map(|f| {
            let g = f.map(|v| if v == 0 { 0 } else { v + 3 });
            [g[0], g[2], g[1]]
        }));
        let pinched = TriMesh::new(vertices, faces).unwrap();
        assert!(validate::topology(&pinched).non_manifold_vertices > 0);
        assert!(refused(&pinched));
        // A vertex no face uses is left out, not refused.
        let mut vertices = t.vertices().to_vec();
        vertices.push([9.0, 9.0, 9.0]);
        let spare = TriMesh::new(vertices, t.faces().to_vec()).unwrap();
        assert_eq!(
            fast_collapse(&spare, 4, true).unwrap().mesh.vertex_count(),
            4
        );
        // Below a tetrahedron: it ends at 4 faces, not reached (as the greedy order).
        let d = fast_collapse(&icosphere(2, 1.0), 3, true).unwrap();
        assert_eq!(
            (d.mesh.face_count(), d.reached, d.target_faces),
            (4, false, 3)
        );
    }

    #[test]
    fn a_degenerate_closed_mesh_ends_without_a_collapse() {
        // Every vertex at one point: each collapse would leave a zero-area face, so none is
        // done and the pass loop stops (no hang, no panic), above the target.
        let t = regular_tetrahedron(1.0);
        let mut b = t.clone();
        for _ in 0..2 {
            b = split(&b);
        }
        let flat =
            TriMesh::new(vec![[1.0, 2.0, 3.0]; b.vertex_count()], b.faces().to_vec()).unwrap();
        let d = fast_collapse(&flat, 4, true).unwrap();
        assert_eq!(d.collapses, 0);
        assert!(!d.reached && d.mesh.face_count() == b.face_count());
    }

    /// Each face split in four at its edges' midpoints (shared by both faces of an edge).
    fn split(m: &TriMesh) -> TriMesh {
        let mut vertices = m.vertices().to_vec();
        let mut mid = std::collections::HashMap::new();
        let mut faces = Vec::new();
        for t in m.faces() {
            let e = [0, 1, 2].map(|k| {
                let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                *mid.entry((a, b)).or_insert_with(|| {
                    let (p, q) = (vertices[a as usize], vertices[b as usize]);
                    vertices.push([0, 1, 2].map(|i| 0.5 * (p[i] + q[i])));
                    vertices.len() as u32 - 1
                })
            });
            faces.extend([
                [t[0], e[0], e[2]],
                [t[1], e[1], e[0]],
                [t[2], e[2], e[1]],
                [e[0], e[1], e[2]],
            ]);
        }
        TriMesh::new(vertices, faces).unwrap()
    }
}
