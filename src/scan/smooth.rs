//! Point-set denoising by projection onto local planes (the first-order moving-least-squares
//! projection of Alexa et al. 2003, with Pauly's PCA plane of Ouhbi et al. 2017, §3.3.1): every point
//! moves along the normal of the best-fit plane of its k nearest neighbours onto that plane.
//! Scanner noise lies mostly along the surface normal, so the projection removes most of it
//! and keeps the sampling along the surface; meshing the projected points gives a surface
//! that neither bulges out through the outermost noisy points nor shrinks. On a surface of
//! curvature radius R the plane through a neighbourhood of radius h lies about h²/(4R)
//! inside it (0.01 mm for a 25 mm grain at 20,000 points and k = 10).
//!
//! Every point is projected against the unmoved neighbours (one Jacobi step), so the result
//! depends neither on the order of the points nor on the number of threads.

use crate::descriptors::local::pca_normal;
use crate::kernel::kdtree::KdTree;
use crate::kernel::vector::{add, dot, scale, sub};
use crate::mesh::Point3;
use rayon::prelude::*;

/// Each point projected onto the PCA plane of its `k` nearest neighbours (itself included).
/// `k` < 3 returns the points unchanged.
pub fn project_to_local_planes(points: &[Point3], k: usize) -> Vec<Point3> {
    if k < 3 || points.len() < k {
        return points.to_vec();
    }
    let tree = KdTree::new(points);
    points
        .par_iter()
        .with_min_len(1024)
        .map_init(Vec::new, |best, &q| {
            tree.nearest_into(q, k, best);
            let nb: Vec<u32> = best.iter().map(|b| b.1).collect();
            let (n, _) = pca_normal(points, &nb);
            let c = nb.iter().fold([0.0; 3], |s, &i| add(s, points[i as usize]));
            let c = scale(c, 1.0 / nb.len() as f64);
            sub(q, scale(n, dot(sub(q, c), n)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::norm;
    use crate::random::lcg;

    #[test]
    fn noise_off_a_plane_and_a_sphere_is_removed() {
        let mut s = 4u64;
        // A noisy plane z = 0 (σ ≈ 0.03, spacing 0.1): projection cuts the rms height by
        // about √k (2.9× here) and leaves x, y within the noise.
        let p: Vec<Point3> = (0..10_000)
            .map(|i| {
                let g = (lcg(&mut s) + lcg(&mut s) + lcg(&mut s) - 1.5) * 0.06;
                [(i % 100) as f64 * 0.1, (i / 100) as f64 * 0.1, g]
            })
            .collect();
        let q = project_to_local_planes(&p, 10);
        let rms =
            |v: &[Point3]| (v.iter().map(|a| a[2] * a[2]).sum::<f64>() / v.len() as f64).sqrt();
        assert!(rms(&q) < rms(&p) / 2.5, "{} -> {}", rms(&p), rms(&q));
        assert!(p.iter().zip(&q).all(|(a, b)| (a[0] - b[0]).abs() < 0.05));
        // A noisy sphere of radius 10: the mean radius stays within 0.02 of 10.
        let sp: Vec<Point3> = crate::sphere::directions::fibonacci(20_000)
            .into_iter()
            .map(|u| scale(u, 10.0 + (lcg(&mut s) - 0.5) * 0.1))
            .collect();
        let q = project_to_local_planes(&sp, 10);
        let spread = |v: &[Point3]| {
            let r: Vec<f64> = v.iter().map(|&a| norm(a)).collect();
            let m = r.iter().sum::<f64>() / r.len() as f64;
            (
                m,
                (r.iter().map(|x| (x - m).powi(2)).sum::<f64>() / r.len() as f64).sqrt(),
            )
        };
        let ((m0, s0), (m1, s1)) = (spread(&sp), spread(&q));
        assert!(
            (m1 - 10.0).abs() < 0.02 && (m0 - 10.0).abs() < 0.02,
            "{m0} {m1}"
        );
        assert!(s1 < s0 / 2.0, "{s0} -> {s1}");
        assert_eq!(project_to_local_planes(&sp[..2], 10), sp[..2].to_vec());
    }
}
