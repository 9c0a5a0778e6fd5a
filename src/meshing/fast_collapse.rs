//! Fast quadric edge collapse for closed 2-manifold meshes, in passes: the idea behind
//! meshoptimizer's `meshopt_simplify` (Kapoulkine), written here from the description, not
//! its code. Every vertex carries the sum of its faces' plane quadrics (Garland & Heckbert
//! 1997, planes weighted by the squared double area); a collapse moves one endpoint onto the
//! other (no new positions, no 3×3 solve) at the cost of the merged quadric there. Instead
//! of a priority queue updated after each collapse, each pass costs every edge once, sorts
//! them, and collapses cheapest first while no collapse touches another's neighbourhood
//! (both endpoints' one-rings are locked for the rest of the pass); then the faces are
//! compacted and the next pass starts. A collapse is refused when it breaks the
//! Dey–Edelsbrunner link condition (so the output is a closed 2-manifold of the input's
//! genus) or turns a face by 90° or more or makes it degenerate.
//!
//! Flat arrays throughout and no allocation per collapse: the adjacency is rebuilt once per
//! pass. The result is the same on any thread count (the costs are computed in parallel, the
//! collapses in one sorted order).

use super::decimate::Decimation;
use super::quadric::Quadric;
use crate::error::{GkError, Result};
use crate::kernel::vector::{cross, dot, norm, sub};
use crate::mesh::{bbox_diagonal, validate, Point3, TriMesh};
use rayon::prelude::*;

/// A pass's candidates are the edges at most `PASS_SLACK` times as costly as the k-th
/// cheapest, k at most 1/`PASS_FRACTION` of the edges (on the NIST gravel meshes, 1.0 and 6
/// gave the lowest Hausdorff distance of 1.0/1.5 × 6/20).
const PASS_FRACTION: usize = 6;
const PASS_SLACK: f64 = 1.0;

/// Faces around each vertex in one flat array (compressed rows).
struct VertexFaces {
    start: Vec<u32>,
    faces: Vec<u32>,
}

impl VertexFaces {
    fn new(n: usize, faces: &[[u32; 3]]) -> Self {
        let mut start = vec![0u32; n + 1];
        for t in faces {
            for &v in t {
                start[v as usize + 1] += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut out = vec![0u32; 3 * faces.len()];
        for (f, t) in faces.iter().enumerate() {
            for &v in t {
                out[fill[v as usize] as usize] = f as u32;
                fill[v as usize] += 1;
            }
        }
        VertexFaces { start, faces: out }
    }

    fn of(&self, v: usize) -> &[u32] {
        &self.faces[self.start[v] as usize..self.start[v + 1] as usize]
    }
}

/// Collapses `mesh` (a closed 2-manifold) to `target` faces (even, ≥ 4; an odd target ends
/// one below). Stops above the target when no collapse is allowed.
pub fn fast_collapse(mesh: &TriMesh, target: usize) -> Result<Decimation> {
    if target < 4 {
        return Err(GkError::InvalidArgument(format!(
            "a closed mesh keeps at least 4 faces (target {target})"
        )));
    }
    let t = validate::topology(mesh);
    if t.boundary_edges > 0
        || t.non_manifold_edges > 0
        || t.inconsistent_edges > 0
        || t.non_manifold_vertices > 0
    {
        return Err(GkError::InvalidMesh(
            "the fast decimation needs a closed, consistently oriented 2-manifold (repair the \
             mesh, or use the default decimation)"
                .into(),
        ));
    }
    let pos: Vec<Point3> = mesh.vertices().to_vec();
    let mut faces: Vec<[u32; 3]> = mesh.faces().to_vec();
    let n = pos.len();
    let mut quadric = vec![Quadric::default(); n];
    for t in &faces {
        let p = t.map(|v| pos[v as usize]);
        let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let q = Quadric::plane(nrm, dot(nrm, p[0]));
        for &v in t {
            quadric[v as usize].add(&q);
        }
    }
    // Costs relative to the mesh size; a length term orders the free collapses of flat
    // regions, shortest first.
    let diag = bbox_diagonal(&pos).max(f64::MIN_POSITIVE);
    let error_scale = diag.powi(-6);
    let length_scale = 1e-12 * diag.powi(-2);
    let area_eps = 1e-24 * diag * diag;
    let mut mark = vec![0u32; n];
    let mut lock = vec![0u32; n];
    let mut stamp = 0u32;
    let mut collapses = 0usize;
    let mut refused_geometry = 0usize;
    let mut refused_topology = 0usize;
    let mut pass = 0u32;
    let mut uncapped = false;
    while faces.len() > target {
        pass += 1;
        let vf = VertexFaces::new(n, &faces);
        // Every edge once, from the face where it runs from its lower vertex.
        let edges: Vec<(u32, u32)> = faces
            .iter()
            .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
            .filter(|&(a, b)| a < b)
            .collect();
        // The cheaper direction of each edge: (cost, from, to).
        let mut candidates: Vec<(f64, u32, u32)> = edges
            .par_iter()
            .with_min_len(4096)
            .map(|&(a, b)| {
                let q = quadric[a as usize].sum(&quadric[b as usize]);
                let (pa, pb) = (pos[a as usize], pos[b as usize]);
                let len = length_scale * dot(sub(pa, pb), sub(pa, pb));
                let (ca, cb) = (q.eval(pa).max(0.0), q.eval(pb).max(0.0));
                if cb <= ca {
                    (error_scale * cb + len, a, b)
                } else {
                    (error_scale * ca + len, b, a)
                }
            })
            .collect();
        // Each collapse removes two faces. A pass collapses only edges about as cheap as the
        // k-th cheapest (k: what is still needed, at most a sixth of the edges), so that a
        // collapse that would have been costly is left for a pass on the updated quadrics;
        // only those are sorted.
        let needed = (faces.len() - target).div_ceil(2);
        let k = needed
            .min((edges.len() / PASS_FRACTION).max(1))
            .min(candidates.len());
        let cap = {
            let mut costs: Vec<f64> = candidates.iter().map(|c| c.0).collect();
            *costs.select_nth_unstable_by(k - 1, f64::total_cmp).1 * PASS_SLACK
        };
        // Once every edge under the cap is refused, the next pass takes every edge.
        if !uncapped {
            candidates.retain(|c| c.0 <= cap);
        }
        candidates
            .par_sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
        let mut done = 0usize;
        for &(_, from, to) in &candidates {
            if done == needed {
                break;
            }
            let (a, b) = (from as usize, to as usize);
            if lock[a] == pass || lock[b] == pass {
                continue;
            }
            if !link_condition(&vf, &faces, a, b, &mut mark, &mut stamp) {
                refused_topology += 1;
                continue;
            }
            if !keeps_orientation(&vf, &faces, &pos, a, b, area_eps) {
                refused_geometry += 1;
                continue;
            }
            // Collapse a into b: a's faces now use b, the two faces on the edge die (marked by
            // a repeated index, dropped when the pass ends).
            for &f in vf.of(a) {
                let t = &mut faces[f as usize];
                for v in t.iter_mut() {
                    if *v == from {
                        *v = to;
                    }
                }
            }
            let qa = quadric[a];
            quadric[b].add(&qa);
            // Lock both one-rings for the rest of the pass: their adjacency is stale now.
            for &v in [a, b].iter() {
                for &f in vf.of(v) {
                    for &w in &faces[f as usize] {
                        lock[w as usize] = pass;
                    }
                }
            }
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
        faces.retain(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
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
    let reached = faces.len() == target;
    Ok(Decimation {
        mesh: TriMesh::new(vertices, faces)?,
        target_faces: target,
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
        for &w in &faces[f as usize] {
            mark[w as usize] = s;
        }
    }
    let (mut shared, mut edge_faces) = (0usize, 0usize);
    for &f in vf.of(b) {
        let t = faces[f as usize];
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

/// Whether moving a onto b keeps every face of a that survives from turning by 90° or more
/// or becoming degenerate.
fn keeps_orientation(
    vf: &VertexFaces,
    faces: &[[u32; 3]],
    pos: &[Point3],
    a: usize,
    b: usize,
    area_eps: f64,
) -> bool {
    let pb = pos[b];
    vf.of(a).iter().all(|&f| {
        let t = faces[f as usize];
        if t.contains(&(b as u32)) {
            return true;
        }
        let old = t.map(|w| pos[w as usize]);
        let new = t.map(|w| if w as usize == a { pb } else { pos[w as usize] });
        let n_old = cross(sub(old[1], old[0]), sub(old[2], old[0]));
        let n_new = cross(sub(new[1], new[0]), sub(new[2], new[0]));
        norm(n_new) > area_eps && dot(n_old, n_new) > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::mass::mass_properties;
    use crate::mesh::primitives::icosphere;

    #[test]
    fn a_sphere_reaches_its_target_as_a_closed_genus_0_surface() {
        let s = icosphere(5, 10.0);
        for target in [1000, 200, 100, 4] {
            let d = fast_collapse(&s, target).unwrap();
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
        // 200 faces of a sphere of radius 10: every vertex is an input vertex, on the sphere,
        // so the polyhedron is inscribed (below the ball's volume); spread over the sphere, its
        // 102 vertices keep 90 % of it (a geodesic polyhedron of that size keeps 96 %).
        let v = mass_properties(&fast_collapse(&s, 200).unwrap().mesh)
            .unwrap()
            .volume;
        let ball = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
        assert!(v < ball && v > 0.9 * ball, "{v} vs {ball}");
    }

    #[test]
    fn an_open_mesh_and_a_target_below_4_are_refused() {
        let open = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        assert!(matches!(
            fast_collapse(&open, 4),
            Err(GkError::InvalidMesh(_))
        ));
        assert!(matches!(
            fast_collapse(&icosphere(2, 1.0), 3),
            Err(GkError::InvalidArgument(_))
        ));
    }
}
