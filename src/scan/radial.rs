//! Surface reconstruction of a star-shaped grain's scan by radial binning, the documented
//! stand-in until the α-shape mesher lands: around a centre c, every point falls into the bin
//! of the nearest vertex of a geodesic sphere (by direction from c); each bin's radius is the
//! median of its points' distances to c (robust to noise and to surviving outliers); empty
//! bins take the mean of their filled neighbours, then a 1-ring median filter removes isolated
//! spikes. The vertices c + r_i u_i on the geodesic triangulation form a closed, outward,
//! star-shaped mesh. The centre starts at the bounding-box centre of the points and is moved
//! to the centre of mass of the reconstructed surface until it settles (the point average is
//! biased: scanners sample the faces they see more densely).
//!
//! Assumes the grain is star-shaped about its centre of mass (true of ballast grains, as the
//! POD's radial description itself assumes, Ouhbi et al. 2017, §2); a deep concavity seen from the
//! centre behind another surface is averaged, not resolved.

use super::coverage::{coverage, rings, Coverage};
use crate::error::{GkError, Result};
use crate::geometry::mass::mass_properties;
use crate::kernel::kdtree::KdTree;
use crate::kernel::vector::{add, norm, scale, sub};
use crate::mesh::primitives::geodesic_sphere;
use crate::mesh::{bounding_box, Point3, TriMesh};
use rayon::prelude::*;

/// Binning parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialOptions {
    /// Target mean number of points per bin; sets the geodesic frequency k (10k² + 2 bins).
    pub points_per_bin: f64,
    /// Bounds on the geodesic frequency.
    pub min_frequency: usize,
    pub max_frequency: usize,
    /// Centre updates (centre of mass of the reconstruction) at most.
    pub max_iterations: usize,
    /// Apply the 1-ring median filter.
    pub median_filter: bool,
    /// Coverage check: on a coarser sphere of about this many points per bin, the largest
    /// connected set of unseen bins allowed, as a fraction of its bins; a larger hole means a
    /// partial scan (an unseen side), rejected rather than filled.
    pub coverage_points_per_bin: f64,
    pub max_hole_fraction: f64,
}

impl Default for RadialOptions {
    fn default() -> Self {
        RadialOptions {
            points_per_bin: 4.0,
            min_frequency: 4,
            max_frequency: 64,
            max_iterations: 4,
            median_filter: true,
            coverage_points_per_bin: 16.0,
            max_hole_fraction: 0.02,
        }
    }
}

/// A reconstructed surface and how it was obtained.
#[derive(Clone, Debug)]
pub struct RadialReconstruction {
    pub mesh: TriMesh,
    /// The final binning centre (the reconstruction's centre of mass to within the last shift).
    pub centre: Point3,
    /// Geodesic frequency and bin count (= mesh vertices).
    pub frequency: usize,
    pub bins: usize,
    /// Bins no point fell into in the last pass (filled from their neighbours).
    pub empty_bins: usize,
    /// Bins of the coarser coverage sphere, and the largest connected set of unseen ones.
    pub coverage_bins: usize,
    pub largest_hole: usize,
    /// Binning passes made, and the distance from the final centre to the final surface's
    /// centre of mass (mm).
    pub iterations: usize,
    pub last_shift: f64,
}

/// The geodesic frequency for `n` points.
pub fn frequency_for(n: usize, o: &RadialOptions) -> usize {
    let bins = n as f64 / o.points_per_bin.max(1e-9);
    let k = ((bins - 2.0).max(0.0) / 10.0).sqrt().round() as usize;
    k.clamp(
        o.min_frequency.max(1),
        o.max_frequency.max(o.min_frequency.max(1)),
    )
}

/// Reconstructs the closed surface of a star-shaped grain from its (outlier-free) scan points.
pub fn reconstruct(points: &[Point3], o: &RadialOptions) -> Result<RadialReconstruction> {
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !positive(o.points_per_bin)
        || !positive(o.coverage_points_per_bin)
        || o.max_frequency > 1000
        || o.max_hole_fraction.is_nan()
    {
        return Err(GkError::InvalidArgument(
            "radial binning: points per bin must be positive, frequency at most 1000, hole \
             fraction a number"
                .into(),
        ));
    }
    if points.len() < 100 {
        return Err(GkError::InvalidArgument(format!(
            "surface reconstruction needs at least 100 points (got {})",
            points.len()
        )));
    }
    let (lo, hi) = bounding_box(points).expect("non-empty");
    let diag = norm(sub(hi, lo));
    if diag <= 0.0 || diag.is_nan() {
        return Err(GkError::Degenerate("all scan points coincide".into()));
    }
    let frequency = frequency_for(points.len(), o);
    let (dirs, faces) = geodesic_sphere(frequency).into_parts();
    let ring = rings(dirs.len(), &faces);
    let tree = KdTree::new(&dirs);
    let mut centre = scale(add(lo, hi), 0.5);
    let mut iterations = 0;
    loop {
        iterations += 1;
        let (radii, counts) = bin_radii(points, centre, &dirs, &tree, &ring, o);
        let verts: Vec<Point3> = dirs
            .iter()
            .zip(&radii)
            .map(|(&u, &r)| add(centre, scale(u, r)))
            .collect();
        let mesh = TriMesh::new(verts, faces.clone())?;
        let com = mass_properties(&mesh)?.centroid;
        let shift = norm(sub(com, centre));
        if shift > 1e-4 * diag && iterations < o.max_iterations.max(1) {
            centre = com;
            continue;
        }
        let cov = coverage_of_bins(&dirs, &counts, points.len(), o);
        cov.check(o.max_hole_fraction)?;
        return Ok(RadialReconstruction {
            mesh,
            centre,
            frequency,
            bins: dirs.len(),
            empty_bins: counts.iter().filter(|&&c| c == 0).count(),
            coverage_bins: cov.bins,
            largest_hole: cov.largest_hole,
            iterations,
            last_shift: shift,
        });
    }
}

/// The largest unseen region, counted in the bins of a coarser geodesic sphere (about
/// `coverage_points_per_bin` points each): a coarse bin is seen when a fine bin that maps to
/// it holds a point.
fn coverage_of_bins(fine: &[Point3], counts: &[usize], n: usize, o: &RadialOptions) -> Coverage {
    let co = RadialOptions {
        points_per_bin: o.coverage_points_per_bin,
        ..*o
    };
    let seen = fine
        .iter()
        .zip(counts)
        .filter(|(_, &c)| c > 0)
        .map(|(u, _)| *u);
    coverage(seen, frequency_for(n, &co))
}

fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    let (_, &mut hi, _) = v.select_nth_unstable_by(n / 2, f64::total_cmp);
    if n % 2 == 1 {
        hi
    } else {
        let lo = v[..n / 2].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lo + hi)
    }
}

/// Per-bin median radii about `c`, empty bins filled, optionally median-filtered; with the
/// points per bin.
fn bin_radii(
    points: &[Point3],
    c: Point3,
    dirs: &[Point3],
    tree: &KdTree,
    ring: &[Vec<u32>],
    o: &RadialOptions,
) -> (Vec<f64>, Vec<usize>) {
    let assigned: Vec<Option<(u32, f64)>> = points
        .par_iter()
        .with_min_len(4096)
        .map_init(Vec::new, |best, &p| {
            let v = sub(p, c);
            let r = norm(v);
            if r <= 0.0 || r.is_nan() {
                return None;
            }
            tree.nearest_into(scale(v, 1.0 / r), 1, best);
            Some((best[0].1, r))
        })
        .collect();
    // Counting sort of the radii by bin.
    let nb = dirs.len();
    let mut start = vec![0usize; nb + 1];
    for (b, _) in assigned.iter().flatten() {
        start[*b as usize + 1] += 1;
    }
    for i in 0..nb {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0.0; start[nb]];
    for &(b, r) in assigned.iter().flatten() {
        sorted[fill[b as usize]] = r;
        fill[b as usize] += 1;
    }
    let mut radii: Vec<Option<f64>> = (0..nb)
        .map(|b| {
            let s = &mut sorted[start[b]..start[b + 1]];
            (!s.is_empty()).then(|| median(s))
        })
        .collect();
    let counts: Vec<usize> = (0..nb).map(|b| start[b + 1] - start[b]).collect();
    if counts.iter().all(|&c| c == 0) {
        return (vec![0.0; nb], counts);
    }
    // Fill empty bins front by front from the values of the previous front (order-free).
    while radii.iter().any(|r| r.is_none()) {
        let next: Vec<Option<f64>> = (0..nb)
            .map(|i| {
                radii[i].or_else(|| {
                    let known: Vec<f64> =
                        ring[i].iter().filter_map(|&j| radii[j as usize]).collect();
                    (!known.is_empty()).then(|| known.iter().sum::<f64>() / known.len() as f64)
                })
            })
            .collect();
        radii = next;
    }
    let radii: Vec<f64> = radii.into_iter().map(|r| r.expect("filled")).collect();
    if !o.median_filter {
        return (radii, counts);
    }
    let filtered = (0..nb)
        .map(|i| {
            let mut w: Vec<f64> = ring[i].iter().map(|&j| radii[j as usize]).collect();
            w.push(radii[i]);
            median(&mut w)
        })
        .collect();
    (filtered, counts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::vector::normalize;

    fn sphere_points(n: usize, r: f64, c: Point3) -> Vec<Point3> {
        crate::sphere::directions::fibonacci(n)
            .into_iter()
            .map(|u| add(c, scale(normalize(u), r)))
            .collect()
    }

    #[test]
    fn sphere_recovered() {
        let c = [3.0, -2.0, 50.0];
        let p = sphere_points(20_000, 10.0, c);
        let rec = reconstruct(&p, &RadialOptions::default()).unwrap();
        let mp = mass_properties(&rec.mesh).unwrap();
        // The inscribed polyhedron of a sphere with ~2500 vertices: volume within 0.5 %.
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
        assert!(
            (mp.volume / exact - 1.0).abs() < 5e-3,
            "{}",
            mp.volume / exact
        );
        assert!(norm(sub(mp.centroid, c)) < 1e-3);
    }

    #[test]
    fn denser_half_does_not_move_the_centre() {
        // Three times as many points on the upper half: the point average moves up by
        // about r/4, the surface's centre of mass does not.
        let c = [0.0; 3];
        let p: Vec<Point3> = sphere_points(30_000, 10.0, c)
            .into_iter()
            .enumerate()
            .filter(|(i, q)| q[2] > 0.0 || i % 3 == 0)
            .map(|(_, q)| q)
            .collect();
        let avg = scale(
            p.iter().fold([0.0; 3], |a, &q| add(a, q)),
            1.0 / p.len() as f64,
        );
        assert!(avg[2] > 2.0, "{avg:?}");
        let rec = reconstruct(&p, &RadialOptions::default()).unwrap();
        let com = mass_properties(&rec.mesh).unwrap().centroid;
        assert!(norm(com) < 0.02, "{com:?}");
    }

    #[test]
    fn partial_and_degenerate_scans_rejected() {
        let half: Vec<Point3> = sphere_points(5000, 10.0, [0.0; 3])
            .into_iter()
            .filter(|q| q[2] > 3.0)
            .collect();
        let e = reconstruct(&half, &RadialOptions::default()).unwrap_err();
        assert!(e.to_string().contains("partial"), "{e}");
        assert!(reconstruct(&[[1.0, 2.0, 3.0]; 500], &RadialOptions::default()).is_err());
        assert!(reconstruct(&half[..50], &RadialOptions::default()).is_err());
    }

    #[test]
    fn holes_up_to_the_allowed_fraction_are_filled() {
        // A sphere with a polar cap of about 5 % of the directions unseen.
        let p: Vec<Point3> = sphere_points(20_000, 10.0, [0.0; 3])
            .into_iter()
            .filter(|q| q[2] < 9.0)
            .collect();
        let e = reconstruct(&p, &RadialOptions::default()).unwrap_err();
        assert!(e.to_string().contains("hole of"), "{e}");
        let o = RadialOptions {
            max_hole_fraction: 0.1,
            ..Default::default()
        };
        let rec = reconstruct(&p, &o).unwrap();
        assert!(
            rec.largest_hole * 40 > rec.coverage_bins,
            "{} of {}",
            rec.largest_hole,
            rec.coverage_bins
        );
        assert!(rec.empty_bins > 200);
        // The cap is filled flat-ish from its rim: volume a little below the sphere's.
        let v = mass_properties(&rec.mesh).unwrap().volume;
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 1000.0;
        assert!(v < exact && v > 0.97 * exact, "{}", v / exact);
    }

    #[test]
    fn frequency_follows_point_count() {
        let o = RadialOptions::default();
        assert_eq!(frequency_for(10, &o), 4);
        assert_eq!(frequency_for(20_000, &o), 22);
        assert_eq!(frequency_for(100_000, &o), 50);
        assert_eq!(frequency_for(300_000, &o), 64);
        assert_eq!(frequency_for(10_000_000, &o), 64);
    }
}
