//! Loop subdivision (Loop 1987, the masks of docs/design.md §5): every face splits into four; an
//! edge's new vertex is 3/8 (a + b) + 1/8 (c + d) (c, d opposite it), or (a + b)/2 on a
//! boundary; an old interior vertex of valence k moves to (1 − kβ) v + β Σ neighbours with
//! β = (5/8 − (3/8 + cos(2π/k)/4)²)/k, an old boundary vertex to 3/4 v + 1/8 (n₁ + n₂) over
//! its two boundary neighbours (a vertex with more boundary edges stays put). These are
//! MeshLab's (vcglib's `LoopWeight`) masks, so `meshing_surface_subdivision_loop(threshold=0)`
//! gives the same positions.
//!
//! Vertex order: the old vertices keep their indices, then one vertex per edge in the order
//! of the sorted edge keys. Needs every edge on one or two faces.

use crate::error::{GkError, Result};
use crate::kernel::vector::{add, norm, scale, sub};
use crate::mesh::topology::EdgeTable;
use crate::mesh::{Point3, TriMesh};

use crate::limits::MAX_FACES;

/// `iterations` rounds of Loop subdivision (0 returns the mesh unchanged).
pub fn loop_subdivide(mesh: &TriMesh, iterations: usize) -> Result<TriMesh> {
    loop_subdivide_threshold(mesh, iterations, 0.0)
}

/// Loop subdivision that splits only edges longer than `threshold` (MeshLab's "edge
/// threshold", an absolute length; 0 splits every edge). Every old vertex still moves by the
/// even mask; a face with one split edge becomes two triangles, with two becomes three (the
/// quad left beside the split corner is cut along its shorter diagonal).
pub fn loop_subdivide_threshold(
    mesh: &TriMesh,
    iterations: usize,
    threshold: f64,
) -> Result<TriMesh> {
    if threshold.is_nan() || threshold < 0.0 || threshold.is_infinite() {
        return Err(GkError::InvalidArgument(format!(
            "Loop edge threshold {threshold} must be finite and ≥ 0"
        )));
    }
    let grows = (0..iterations).try_fold(mesh.face_count(), |f, _| f.checked_mul(4));
    if grows.is_none_or(|f| f > MAX_FACES) {
        return Err(GkError::InvalidArgument(format!(
            "{iterations} Loop subdivisions of {} faces exceed {MAX_FACES} faces",
            mesh.face_count()
        )));
    }
    let mut m = mesh.clone();
    for _ in 0..iterations {
        m = step(&m, threshold)?;
    }
    Ok(m)
}

/// Loop's β for an interior vertex of valence k.
pub fn loop_beta(k: usize) -> f64 {
    let k = k as f64;
    let c = 3.0 / 8.0 + (2.0 * std::f64::consts::PI / k).cos() / 4.0;
    (5.0 / 8.0 - c * c) / k
}

fn step(mesh: &TriMesh, threshold: f64) -> Result<TriMesh> {
    if mesh.is_empty() {
        return Err(GkError::InvalidMesh(
            "Loop subdivision of an empty mesh".into(),
        ));
    }
    let f = mesh.faces();
    if f.iter()
        .any(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
    {
        return Err(GkError::InvalidMesh(
            "Loop subdivision: a face repeats a vertex (repair the mesh first)".into(),
        ));
    }
    let v = mesh.vertices();
    let et = EdgeTable::new(mesh);
    let third = |face: u32, a: u32, b: u32| {
        let t = f[face as usize];
        t.into_iter()
            .find(|&x| x != a && x != b)
            .expect("a triangle")
    };
    let nv = v.len();
    let mut out: Vec<Point3> = Vec::with_capacity(nv + et.len());
    out.extend_from_slice(v);
    // Even-vertex sums: all neighbours, and boundary neighbours.
    let mut ring_sum = vec![[0.0; 3]; nv];
    let mut valence = vec![0usize; nv];
    let mut bnd_sum = vec![[0.0; 3]; nv];
    let mut bnd_count = vec![0usize; nv];
    // face_edge[3f + j]: the edge of face f from corner j to j + 1.
    let mut face_edge = vec![u32::MAX; 3 * f.len()];
    for (e, &(a, b)) in et.edges.iter().enumerate() {
        let uses = et.uses_of(e);
        let (pa, pb) = (v[a as usize], v[b as usize]);
        let odd = match uses {
            [_] => {
                for (x, y) in [(a, pb), (b, pa)] {
                    bnd_sum[x as usize] = add(bnd_sum[x as usize], y);
                    bnd_count[x as usize] += 1;
                }
                scale(add(pa, pb), 0.5)
            }
            [u, w] => {
                let (c, d) = (third(u.face, a, b), third(w.face, a, b));
                add(
                    scale(add(pa, pb), 3.0 / 8.0),
                    scale(add(v[c as usize], v[d as usize]), 1.0 / 8.0),
                )
            }
            _ => {
                return Err(GkError::InvalidMesh(format!(
                    "Loop subdivision: edge ({a}, {b}) is on {} faces (non-manifold)",
                    uses.len()
                )))
            }
        };
        let split = threshold <= 0.0 || norm(sub(pa, pb)) > threshold;
        let new = if split {
            out.push(odd);
            (out.len() - 1) as u32
        } else {
            u32::MAX
        };
        for (x, y) in [(a, pb), (b, pa)] {
            ring_sum[x as usize] = add(ring_sum[x as usize], y);
            valence[x as usize] += 1;
        }
        for u in uses {
            let t = f[u.face as usize];
            let j = (0..3)
                .find(|&j| {
                    let (p, q) = (t[j], t[(j + 1) % 3]);
                    (p.min(q), p.max(q)) == (a, b)
                })
                .expect("the face has the edge");
            face_edge[3 * u.face as usize + j] = new;
        }
    }
    for i in 0..nv {
        out[i] = match (bnd_count[i], valence[i]) {
            (_, 0) => v[i],
            (0, k) => {
                let b = loop_beta(k);
                add(scale(v[i], 1.0 - k as f64 * b), scale(ring_sum[i], b))
            }
            (2, _) => add(scale(v[i], 0.75), scale(bnd_sum[i], 1.0 / 8.0)),
            // A corner where several boundaries meet keeps its place.
            _ => v[i],
        };
    }
    let mut faces = Vec::with_capacity(4 * f.len());
    for (i, t) in f.iter().enumerate() {
        // m[j] on the edge t[j]–t[j+1] (u32::MAX: not split).
        let m = [0, 1, 2].map(|j| face_edge[3 * i + j]);
        let split: Vec<usize> = (0..3).filter(|&j| m[j] != u32::MAX).collect();
        match split.len() {
            3 => {
                faces.push([t[0], m[0], m[2]]);
                faces.push([t[1], m[1], m[0]]);
                faces.push([t[2], m[2], m[1]]);
                faces.push([m[0], m[1], m[2]]);
            }
            0 => faces.push(*t),
            1 => {
                let j = split[0];
                let (a, b, c) = (t[j], t[(j + 1) % 3], t[(j + 2) % 3]);
                faces.push([a, m[j], c]);
                faces.push([m[j], b, c]);
            }
            _ => {
                // Edges j and j+1 split, edge j+2 (c–a) not.
                let j = if m[2] == u32::MAX {
                    0
                } else if m[0] == u32::MAX {
                    1
                } else {
                    2
                };
                let (a, b, c) = (t[j], t[(j + 1) % 3], t[(j + 2) % 3]);
                let (mab, mbc) = (m[j], m[(j + 1) % 3]);
                faces.push([mab, b, mbc]);
                let p = |x: u32| {
                    if (x as usize) < nv {
                        v[x as usize]
                    } else {
                        out[x as usize]
                    }
                };
                if norm(sub(p(a), p(mbc))) <= norm(sub(p(mab), p(c))) {
                    faces.push([a, mab, mbc]);
                    faces.push([a, mbc, c]);
                } else {
                    faces.push([a, mab, c]);
                    faces.push([mab, mbc, c]);
                }
            }
        }
    }
    TriMesh::new(out, faces)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::geodesic_sphere;
    use crate::mesh::validate::report;

    #[test]
    fn beta_matches_loops_table() {
        // k = 3: 3/16; k = 6 (regular): 1/16.
        assert!((loop_beta(3) - 3.0 / 16.0).abs() < 1e-15);
        assert!((loop_beta(6) - 1.0 / 16.0).abs() < 1e-15);
    }

    #[test]
    fn faces_quadruple_and_topology_is_kept() {
        let ico = geodesic_sphere(1);
        let s = loop_subdivide(&ico, 3).unwrap();
        assert_eq!(s.face_count(), 20 * 64);
        assert_eq!(s.vertex_count(), 10 * 64 + 2);
        let r = report(&s);
        assert!(r.is_closed_oriented_manifold() && r.genus == Some(0));
        assert_eq!(loop_subdivide(&ico, 0).unwrap(), ico);
        assert!(loop_subdivide(&ico, 40).is_err());
    }

    /// The old vertices converge to Loop's limit positions (1 − kχ) v + χ Σ n with
    /// χ = 1 / (3/(8β) + k), at the rate of the subdominant eigenvalue 3/8 + cos(2π/k)/4.
    #[test]
    fn vertices_converge_to_the_limit_surface() {
        let ico = geodesic_sphere(1);
        // Perturb the icosahedron so no symmetry hides an error.
        let v: Vec<Point3> = ico
            .vertices()
            .iter()
            .enumerate()
            .map(|(i, p)| scale(*p, 1.0 + 0.1 * ((i * 7) % 5) as f64))
            .collect();
        let m = TriMesh::new(v.clone(), ico.faces().to_vec()).unwrap();
        let et = EdgeTable::new(&m);
        let mut sum = vec![[0.0; 3]; v.len()];
        let mut k = vec![0usize; v.len()];
        for &(a, b) in &et.edges {
            sum[a as usize] = add(sum[a as usize], v[b as usize]);
            sum[b as usize] = add(sum[b as usize], v[a as usize]);
            k[a as usize] += 1;
            k[b as usize] += 1;
        }
        let limit: Vec<Point3> = (0..v.len())
            .map(|i| {
                let chi = 1.0 / (3.0 / (8.0 * loop_beta(k[i])) + k[i] as f64);
                add(scale(v[i], 1.0 - k[i] as f64 * chi), scale(sum[i], chi))
            })
            .collect();
        let err = |m: &TriMesh| {
            (0..v.len())
                .map(|i| {
                    crate::kernel::vector::norm(crate::kernel::vector::sub(
                        m.vertices()[i],
                        limit[i],
                    ))
                })
                .fold(0.0, f64::max)
        };
        let mut s = m.clone();
        let mut errs = Vec::new();
        for _ in 0..6 {
            s = step(&s, 0.0).unwrap();
            errs.push(err(&s));
        }
        let rate = 3.0 / 8.0 + (2.0 * std::f64::consts::PI / 5.0).cos() / 4.0;
        for w in errs.windows(2) {
            assert!(w[1] < (rate + 0.05) * w[0], "{errs:?}");
        }
        assert!(errs[5] < 0.01, "{errs:?}");
    }

    #[test]
    fn boundaries_follow_the_curve_rule_and_bad_meshes_are_errors() {
        // A single triangle: its corners have two boundary neighbours each.
        let t = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let s = loop_subdivide(&t, 1).unwrap();
        assert_eq!(s.face_count(), 4);
        let p = s.vertices();
        assert_eq!(p[0], [0.125, 0.125, 0.0]);
        assert!(p[3..].contains(&[0.5, 0.0, 0.0]));
        // Three faces on one edge.
        let nm = TriMesh::new(
            vec![
                [0.0; 3],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, -1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
        )
        .unwrap();
        assert!(loop_subdivide(&nm, 1)
            .unwrap_err()
            .to_string()
            .contains("non-manifold"));
    }
}
