//! Local features of a point set (Ouhbi et al. 2017, §3.3.1, after Pauly et al. 2002): for each point,
//! the k nearest neighbours (the point itself included, as scikit-learn's KDTree query on the
//! same set returns it; k = 9 by default), the covariance C of the neighbourhood about its
//! centroid (eq. 12), its eigenvalues λ0 ≤ λ1 ≤ λ2 (eq. 13), the normal as the eigenvector of
//! λ0, oriented away from a centre (outward for grains star-shaped about it), and the surface
//! variation σ = λ0 / (λ0 + λ1 + λ2) ∈ [0, 1/3] (Pauly's definition, not 3× it).

use crate::geometry::mass::sym_eigen_ascending;
use crate::kernel::kdtree::KdTree;
use crate::kernel::vector::{dot, scale, sub};
use crate::mesh::Point3;
use rayon::prelude::*;

/// Normals, surface variation and the neighbour lists they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalFeatures {
    pub normals: Vec<Point3>,
    pub surface_variation: Vec<f64>,
    /// `neighbors[i]`: the k nearest points of i (i first).
    pub neighbors: Vec<Vec<u32>>,
}

/// Computes the local features of `points` with `k` neighbours, orienting normals away from
/// `center`. Deterministic and parallel.
pub fn local_features(points: &[Point3], k: usize, center: Point3) -> LocalFeatures {
    let tree = KdTree::new(points);
    let per: Vec<(Point3, f64, Vec<u32>)> = points
        .par_iter()
        .with_min_len(64)
        .map(|&p| {
            let nb = tree.nearest(p, k.max(1));
            let (n, s) = pca_normal(points, &nb);
            let n = if dot(n, sub(p, center)) < 0.0 {
                scale(n, -1.0)
            } else {
                n
            };
            (n, s, nb)
        })
        .collect();
    let mut out = LocalFeatures {
        normals: Vec::with_capacity(points.len()),
        surface_variation: Vec::with_capacity(points.len()),
        neighbors: Vec::with_capacity(points.len()),
    };
    for (n, s, nb) in per {
        out.normals.push(n);
        out.surface_variation.push(s);
        out.neighbors.push(nb);
    }
    out
}

/// The PCA normal (unit, unoriented) and surface variation of a neighbourhood.
pub fn pca_normal(points: &[Point3], nb: &[u32]) -> (Point3, f64) {
    let k = nb.len() as f64;
    let mut c = [0.0; 3];
    for &i in nb {
        for d in 0..3 {
            c[d] += points[i as usize][d] / k;
        }
    }
    let mut m = [[0.0; 3]; 3];
    for &i in nb {
        let q = sub(points[i as usize], c);
        for a in 0..3 {
            for b in 0..3 {
                m[a][b] += q[a] * q[b];
            }
        }
    }
    let (l, v) = sym_eigen_ascending(&m);
    let tr = l[0].max(0.0) + l[1].max(0.0) + l[2].max(0.0);
    let sigma = if tr > 0.0 { l[0].max(0.0) / tr } else { 0.0 };
    (v[0], sigma)
}
