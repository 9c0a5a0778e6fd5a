//! Quadrature on a direction set: the spherical Delaunay triangulation (the convex hull of the
//! unit vectors, outward) and the spherical Voronoi area of each direction as its weight. The
//! Voronoi cell of a direction is bounded by the circumcentres of its Delaunay triangles
//! (taken on the sphere); its area is the sum of the solid angles of the spherical triangles
//! (direction, c_k, c_{k+1}) around it (Van Oosterom & Strackee), so the weights tile the
//! sphere: they sum to 4π up to rounding.

use crate::error::{GkError, Result};
use crate::geometry::hull::convex_hull;
use crate::kernel::vector::{cross, normalize, solid_angle, sub};
use crate::mesh::halfedge::VertexStar;
use crate::mesh::{Point3, TriMesh};

/// Directions with their triangulation and Voronoi weights.
#[derive(Clone, Debug)]
pub struct Quadrature {
    pub directions: Vec<Point3>,
    pub weights: Vec<f64>,
    /// Outward triangles over `directions` (indices into it).
    pub triangles: Vec<[u32; 3]>,
}

/// Equal weights 4π/n on `n` directions (n ≥ 1): the quadrature of a set that is uniform
/// on the sphere, when its Voronoi weights are not wanted.
pub fn uniform_weights(n: usize) -> Result<Vec<f64>> {
    if n == 0 {
        return Err(GkError::InvalidArgument(
            "uniform weights need at least one direction".into(),
        ));
    }
    Ok(vec![4.0 * std::f64::consts::PI / n as f64; n])
}

/// `n` isotropic directions (Riesz repulsion from the Fibonacci lattice, 100 steps) with
/// their Voronoi quadrature: the directions of the POD's radii (Ouhbi et al. 2017, §2:
/// d ≈ 800). `n` must be in 4..=[`MAX_DIRECTIONS`](crate::limits::MAX_DIRECTIONS), checked
/// before anything is allocated.
pub fn isotropic(n: usize) -> Result<Quadrature> {
    if !(4..=crate::limits::MAX_DIRECTIONS).contains(&n) {
        return Err(GkError::InvalidArgument(format!(
            "direction count must be in 4..={}, not {n}",
            crate::limits::MAX_DIRECTIONS
        )));
    }
    voronoi_quadrature(&super::directions::repulsion(n, 100))
}

/// The triangulation and Voronoi weights of unit `directions` (every direction must be a
/// vertex of their hull, as for any set of distinct unit vectors not all in a hemisphere).
pub fn voronoi_quadrature(directions: &[Point3]) -> Result<Quadrature> {
    let dirs: Vec<Point3> = directions.iter().map(|&u| normalize(u)).collect();
    let hull = convex_hull(&dirs)?;
    if hull.input_indices.len() != dirs.len() {
        return Err(GkError::Degenerate(format!(
            "{} of {} directions are not extreme (duplicates?)",
            dirs.len() - hull.input_indices.len(),
            dirs.len()
        )));
    }
    // Hull vertices are the input points in ascending order, so indices coincide.
    let tri = hull.mesh.faces().to_vec();
    let mesh = TriMesh::new(dirs.clone(), tri.clone())?;
    let centres: Vec<Point3> = tri
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| dirs[i as usize]);
            // The circumcentre on the sphere is along the triangle's outward normal.
            normalize(cross(sub(b, a), sub(c, a)))
        })
        .collect();
    let star = VertexStar::new(&mesh);
    let mut weights = vec![0.0; dirs.len()];
    for (v, w) in weights.iter_mut().enumerate() {
        // Walk the faces around v in order (v → b in face f, then the face of v → c, ...).
        let out = star.of(v as u32);
        let Some(&(_, f0)) = out.first() else {
            continue;
        };
        let mut ring = vec![f0];
        let mut f = f0;
        for _ in 0..out.len() {
            let t = tri[f as usize];
            let k = t.iter().position(|&x| x == v as u32).expect("corner");
            f = star.unique(v as u32, t[(k + 2) % 3]).expect("closed hull");
            if f == f0 {
                break;
            }
            ring.push(f);
        }
        let u = dirs[v];
        *w = (0..ring.len())
            .map(|i| {
                solid_angle(
                    u,
                    centres[ring[i] as usize],
                    centres[ring[(i + 1) % ring.len()] as usize],
                )
            })
            .sum::<f64>()
            .abs();
    }
    debug_assert!(weights.iter().all(|w| w.is_finite()));
    Ok(Quadrature {
        directions: dirs,
        weights,
        triangles: tri,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_weights_tile_the_sphere() {
        let w = uniform_weights(800).unwrap();
        assert_eq!(w.len(), 800);
        assert!((w.iter().sum::<f64>() - 4.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!(uniform_weights(0).is_err());
    }
}
