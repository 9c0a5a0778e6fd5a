//! Face-preserving kernel density sampling (grainkit's addition to Ouhbi et al. 2017, §3). Soize's
//! kernel draws a grain as a shrunk training grain j plus Gaussian noise in all k whitened
//! directions; on crushed rock that noise bends the flat faces, so the generated grains have
//! fewer large faces and a smaller ζ_LF than the scanned ones, and no bandwidth fixes it (a
//! narrow kernel copies the training grains, a wide one blurs more). Here the draw is made
//! the same way, and then the planar regions of its parent j are made as planar as the
//! scanned grains' faces are at k modes:
//! 1. each training grain's faces are found as the descriptors find them
//!    ([`crate::descriptors::faces`]: DBSCAN on k-NN normals of its surface points over the
//!    d directions), and every cluster of at least [`MIN_REGION`] directions is a region;
//! 2. over each region of the parent, the drawn grain's surface points are moved towards the
//!    plane that fits them best (least squares, along the rays), keeping a share of their
//!    distance from it ([`flatten`]; a point the plane would move by more than a fifth of its
//!    radius stays);
//! 3. the grain is projected back onto the k modes, so a generated grain is represented
//!    exactly as the scanned grains at k modes are (truncation is not what is compared).
//!
//! The share kept is calibrated once per generator ([`crate::generate::Generator::face_keep`]):
//! the one at which the draws have, on average, as much of their surface on large faces as the
//! training grains at k modes. It depends on k: at a few modes the projection undoes any
//! flattening and the plain kernel's faces are already the scanned grains' (share 1); with
//! many modes the share falls towards 0 (`grainkit generate --json` reports it as
//! `face_keep`). Making the regions fully planar at every k (the first version) made the
//! faces flatter than the scanned grains' at k modes and the grains thinner (S/I, S/L 2 % low):
//! with 1000 training grains the KS test saw it (7 of 12 descriptors at k = 50,
//! docs/generation.md).
//!
//! The plane is fitted to the drawn points, so a face keeps the draw's position and tilt (the
//! grain stays as new as the draw); only noise across the face goes.

use crate::descriptors::faces::{detect_faces, FaceAnalysis, FaceOptions};
use crate::descriptors::local::local_features;
use crate::kernel::vector::dot;
use crate::mesh::Point3;
use crate::pod::PodModel;
use rayon::prelude::*;

/// The smallest cluster of directions that is kept planar.
pub const MIN_REGION: usize = 10;

/// Neighbours of the local features (as [`crate::descriptors::DescribeOptions`]'s default).
const NEIGHBOURS: usize = 9;

/// A point keeps its radius when the fitted plane is farther than this fraction of it.
const MAX_MOVE: f64 = 0.2;

/// The face analysis of the star surface `radii` over `directions`, as the descriptors make it.
fn analyse(directions: &[Point3], radii: &[f64]) -> FaceAnalysis {
    let points: Vec<Point3> = directions
        .iter()
        .zip(radii)
        .map(|(u, &r)| u.map(|x| x * r))
        .collect();
    let features = local_features(&points, NEIGHBOURS, [0.0; 3]);
    detect_faces(&features, &FaceOptions::default())
}

/// The planar regions (direction indices) of the star surface `radii` over `directions`.
pub fn planar_regions(directions: &[Point3], radii: &[f64]) -> Vec<Vec<u32>> {
    let faces = analyse(directions, radii);
    let mut regions = vec![Vec::new(); faces.clusters];
    for (i, &l) in faces.labels.iter().enumerate() {
        if l >= 0 {
            regions[l as usize].push(i as u32);
        }
    }
    regions.retain(|r| r.len() >= MIN_REGION);
    regions
}

/// ζ_LF of the star surface `radii` over `directions`: the share of its points on large
/// faces, as the descriptors measure it.
pub fn large_face_share(directions: &[Point3], radii: &[f64]) -> f64 {
    analyse(directions, radii).zeta_lf
}

/// The planar regions of every training grain of `model` (its own radii, all modes).
pub fn training_regions(model: &PodModel) -> Vec<Vec<Vec<u32>>> {
    let all = model.singular_values.len();
    (0..model.grains())
        .into_par_iter()
        .map(|i| planar_regions(&model.directions, &model.reconstruct_grain(i, all)))
        .collect()
}

/// Moves the surface points of `radii` over each region towards their least-squares plane,
/// along the rays, keeping the fraction `keep` of each point's distance from it (0: onto
/// the plane; 1: unchanged). A point whose ray meets the plane more than a fifth of its
/// radius away, or not at all, keeps its radius.
pub fn flatten(directions: &[Point3], radii: &mut [f64], regions: &[Vec<u32>], keep: f64) {
    for region in regions {
        let points: Vec<Point3> = region
            .iter()
            .map(|&l| directions[l as usize].map(|x| x * radii[l as usize]))
            .collect();
        let Some((normal, offset)) = plane_fit(&points) else {
            continue;
        };
        for &l in region {
            let l = l as usize;
            let c = dot(normal, directions[l]);
            if c.abs() < 1e-3 {
                continue;
            }
            let t = offset / c;
            if t > 0.0 && (t / radii[l] - 1.0).abs() < MAX_MOVE {
                radii[l] = t + keep * (radii[l] - t);
            }
        }
    }
}

/// The least-squares plane n·x = h of `points` (n the covariance's smallest eigenvector),
/// None for fewer than three points.
fn plane_fit(points: &[Point3]) -> Option<(Point3, f64)> {
    if points.len() < 3 {
        return None;
    }
    let m = points.len() as f64;
    let c = [0, 1, 2].map(|k| points.iter().map(|p| p[k]).sum::<f64>() / m);
    let mut cov = nalgebra::Matrix3::<f64>::zeros();
    for p in points {
        let d = nalgebra::Vector3::new(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
        cov += d * d.transpose();
    }
    let e = nalgebra::SymmetricEigen::new(cov);
    let i = e.eigenvalues.imin();
    let n = [0, 1, 2].map(|k| e.eigenvectors[(k, i)]);
    Some((n, dot(n, c)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `n` directions in a cap about +z (a Fibonacci spiral out to tan θ = `width`).
    fn cap(n: usize, width: f64) -> Vec<Point3> {
        (0..n)
            .map(|i| {
                let (a, r) = (
                    i as f64 * 2.399963,
                    width * ((i as f64 + 0.5) / n as f64).sqrt(),
                );
                crate::kernel::vector::normalize([r * a.cos(), r * a.sin(), 1.0])
            })
            .collect()
    }

    #[test]
    fn a_noisy_plane_is_made_flat_and_keeps_its_place() {
        // Directions in a cap about +z; a plane z = 2 seen along them, with noise.
        let dirs = cap(200, 0.3);
        let mut s = 5u64;
        let mut radii: Vec<f64> = dirs
            .iter()
            .map(|u| 2.0 / u[2] * (1.0 + 0.02 * (crate::random::lcg(&mut s) - 0.5)))
            .collect();
        let all: Vec<u32> = (0..200).collect();
        let noisy_spread = spread(&dirs, &radii);
        flatten(&dirs, &mut radii, &[all], 0.0);
        // Every point on one plane (to rounding), near z = 2 (tilted at most by the noise).
        let points: Vec<Point3> = dirs
            .iter()
            .zip(&radii)
            .map(|(u, &r)| u.map(|x| x * r))
            .collect();
        let (n, h) = plane_fit(&points).unwrap();
        for p in &points {
            assert!((dot(n, *p) - h).abs() < 1e-12, "{}", dot(n, *p) - h);
            assert!((p[2] - 2.0).abs() < 0.01, "{}", p[2]);
        }
        assert!(
            noisy_spread > 0.01 && n[2].abs() > 0.999,
            "{noisy_spread} {n:?}"
        );
    }

    /// Max − min of the heights z of the surface points.
    fn spread(dirs: &[Point3], radii: &[f64]) -> f64 {
        let z = dirs.iter().zip(radii).map(|(u, r)| r * u[2]);
        z.clone().fold(f64::MIN, f64::max) - z.fold(f64::MAX, f64::min)
    }

    #[test]
    fn a_point_far_off_the_plane_keeps_its_radius() {
        // 60 points on the plane z = 1 and one 50 % beyond it along its ray.
        let dirs = cap(61, 0.4);
        let mut radii: Vec<f64> = dirs.iter().map(|u| 1.0 / u[2]).collect();
        radii[30] *= 1.5;
        let far = radii[30];
        flatten(&dirs, &mut radii, &[(0..61).collect()], 0.0);
        assert_eq!(radii[30], far);
        // The others are moved onto one plane (tilted a little by the outlier's pull).
        let others: Vec<Point3> = (0..61)
            .filter(|&i| i != 30)
            .map(|i| dirs[i].map(|x| x * radii[i]))
            .collect();
        let (n, h) = plane_fit(&others).unwrap();
        assert!(others.iter().all(|p| (dot(n, *p) - h).abs() < 1e-12));
        assert!(others.iter().all(|p| (p[2] - 1.0).abs() < 0.05));
    }

    #[test]
    fn tiny_regions_and_exact_planes_are_left_alone() {
        let dirs: Vec<Point3> = vec![
            [0.0, 0.0, 1.0],
            [0.1, 0.0, 1.0],
            [0.0, 0.1, 1.0],
            [0.1, 0.1, 1.0],
        ]
        .into_iter()
        .map(crate::kernel::vector::normalize)
        .collect();
        let mut r = vec![1.0, 1.1, 0.9, 3.0];
        let before = r.clone();
        // Two points make no plane.
        flatten(&dirs, &mut r, &[vec![0, 1]], 0.0);
        assert_eq!(r, before);
        // A plane fitted to three points through them moves none of them.
        flatten(&dirs, &mut r, &[vec![0, 1, 2]], 0.0);
        for (a, b) in r.iter().zip(&before) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
