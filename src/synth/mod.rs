//! Synthetic grains and their scans, deterministic from a seed — the built-in data of the main
//! job and of tests. Two grain models ([`GrainModel`]): [`crushed`], fragments of crushed rock
//! (cells of a random plane arrangement with blunted edges and hollows; the default, with
//! descriptors in the range of real crushed aggregate), and the ellipsoid model: an ellipsoid (Ouhbi et al.'s mean L, I, S = 29.6, 25.7,
//! 21.6 mm with a relative spread) cut by 10–30 random planes (flat faces, sharp edges), with a
//! few shallow concavities and a smooth roughness field; its radius along each direction of a
//! geodesic sphere gives a closed, outward, star-shaped mesh. A scan samples the surface
//! by area, denser on the faces that look up at the scanner, adds anisotropic noise (larger along the scanner's z) and a few outliers,
//! and puts the grain in a random pose. Every grain has its own ChaCha8 stream derived from
//! (seed, index), so populations do not depend on the thread count.

pub mod crushed;

use crate::error::{GkError, Result};
use crate::kernel::vector::{dot, norm, normalize, scale};
use crate::mesh::primitives::geodesic_sphere;
use crate::mesh::{Point3, PointCloud, TriMesh};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// The shape model of a synthetic grain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GrainModel {
    /// A cut ellipsoid: 10–30 shallow planes, nearly convex and round (convexity 0.99,
    /// sphericity 0.94): the built-in population before crushed rock.
    Ellipsoid,
    /// A crushed-rock fragment ([`crushed`]).
    Crushed(crushed::CrushedOptions),
}

/// What the generator makes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SynthOptions {
    pub model: GrainModel,
    /// Target mean L, I, S of the population (mm).
    pub mean_dims: [f64; 3],
    /// Relative standard deviation of each semi-axis.
    pub spread: f64,
    /// Cutting planes per grain, inclusive range (the crushed model adds six across its axes).
    pub planes: (usize, usize),
    /// Concavities per grain, inclusive range, and their relative depth.
    pub concavities: (usize, usize),
    pub concavity_depth: f64,
    /// Relative amplitude of the smooth roughness field.
    pub roughness: f64,
    /// Geodesic frequency of the grain mesh (20·k² triangles).
    pub resolution: usize,
    /// Scan points per grain (before outliers), noise sd along x, y, z (mm) and outlier share.
    pub points: usize,
    pub noise: [f64; 3],
    pub outliers: f64,
    /// Scanner-like density: a face with unit normal n is sampled in proportion to its area ×
    /// (1 + c·n_z), so faces seen from +z are denser (c = 0: area-uniform; c < 1).
    pub density_contrast: f64,
}

impl Default for SynthOptions {
    /// Crushed rock ([`SynthOptions::crushed`]).
    fn default() -> Self {
        Self::crushed()
    }
}

impl SynthOptions {
    /// Crushed-rock fragments cut from parent blocks of L, I, S = 32, 23, 12.5 mm (relative
    /// spread 0.13), each cell with 6 + 6–14 fracture planes, 1–3 lobes, 2–5 hollows of
    /// relative depth up to 0.35 and 1.2 % roughness. Measured on 200 grains (seed 1, the
    /// default resolution): OBB L, I, S = 28.6, 21.5, 14.3 mm, convexity 0.879 ± 0.036,
    /// sphericity 0.791, flatness 0.677, elongation 0.761, 10.5 large faces per grain.
    pub fn crushed() -> Self {
        SynthOptions {
            model: GrainModel::Crushed(crushed::CrushedOptions::default()),
            mean_dims: [32.0, 23.0, 12.5],
            planes: (6, 14),
            concavities: (2, 5),
            concavity_depth: 0.35,
            roughness: 0.012,
            ..Self::ellipsoid()
        }
    }

    /// The ellipsoid model: Ouhbi et al.'s mean L, I, S = 29.6, 25.7, 21.6 mm.
    pub fn ellipsoid() -> Self {
        SynthOptions {
            model: GrainModel::Ellipsoid,
            mean_dims: [29.6, 25.7, 21.6],
            spread: 0.13,
            planes: (10, 30),
            concavities: (0, 3),
            concavity_depth: 0.04,
            roughness: 0.004,
            resolution: 24,
            points: 20_000,
            noise: [0.02, 0.02, 0.05],
            outliers: 0.002,
            density_contrast: 0.6,
        }
    }
}

/// One synthetic grain: its mesh and scan in the same random pose.
#[derive(Clone, Debug)]
pub struct SynthGrain {
    pub mesh: TriMesh,
    pub scan: PointCloud,
    /// The parent ellipsoid's (crushed: block's) full axes before cutting (mm).
    pub ellipsoid_dims: [f64; 3],
    pub planes: usize,
}

pub(crate) fn unit(rng: &mut ChaCha8Rng) -> Point3 {
    loop {
        let v: Point3 = [
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        ];
        if norm(v) > 1e-9 {
            return normalize(v);
        }
    }
}

pub use crate::random::stream;

/// Grain `index` of the population `seed`.
pub fn grain(seed: u64, index: u64, o: &SynthOptions) -> Result<SynthGrain> {
    if o.resolution == 0
        || o.resolution > 500
        || o.points > 50_000_000
        || o.planes.0 > o.planes.1
        || o.concavities.0 > o.concavities.1
        || !(0.0..1.0).contains(&o.density_contrast)
        || matches!(o.model, GrainModel::Crushed(c) if !c.is_valid())
    {
        return Err(GkError::InvalidArgument(
            "synthetic grain options out of range".into(),
        ));
    }
    let mut rng = stream(seed, index);
    let (dirs, faces) = geodesic_sphere(o.resolution).into_parts();
    let (local, dims, m): (Vec<Point3>, [f64; 3], usize) = match o.model {
        GrainModel::Ellipsoid => ellipsoid_grain(o, &dirs, &mut rng),
        GrainModel::Crushed(c) => {
            // The axis planes cut at 0.88-0.98 of the block: scale it up to keep the dims.
            let axes = semi_axes(o, 1.0 / 0.93, &mut rng);
            let (r, m) = crushed::radius_function(o, &c, axes, &mut rng);
            let local = dirs.iter().map(|&u| scale(u, r(u))).collect();
            (local, axes.map(|x| 2.0 * x), m)
        }
    };
    // Random pose: a uniform rotation (unit quaternion) and a translation of up to 100 mm.
    let q = {
        let v = [
            rng.sample::<f64, _>(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        ];
        let n = (v.iter().map(|x| x * x).sum::<f64>()).sqrt();
        nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            v[0] / n,
            v[1] / n,
            v[2] / n,
            v[3] / n,
        ))
    };
    let shift: Point3 = [0, 1, 2].map(|_| rng.gen_range(-100.0..100.0));
    let pose = |p: Point3| {
        let r = q * nalgebra::Vector3::new(p[0], p[1], p[2]);
        [r[0] + shift[0], r[1] + shift[1], r[2] + shift[2]]
    };
    let mesh = TriMesh::new(local.iter().map(|&p| pose(p)).collect(), faces)?;
    let scan = sample_scan(&mesh, o, &mut rng)?;
    Ok(SynthGrain {
        mesh,
        scan,
        ellipsoid_dims: dims,
        planes: m,
    })
}

/// Semi-axes a ≥ b ≥ c drawn about `mean_dims` × `enlarge` / 2.
fn semi_axes(o: &SynthOptions, enlarge: f64, rng: &mut ChaCha8Rng) -> [f64; 3] {
    let mut axes: [f64; 3] = o.mean_dims.map(|d| {
        let z: f64 = rng.sample(StandardNormal);
        0.5 * enlarge * d * (1.0 + o.spread * z).max(0.5)
    });
    axes.sort_by(|a, b| b.total_cmp(a));
    axes
}

/// The smooth roughness field: 16 random plane waves on the sphere.
pub(crate) fn roughness_waves(rng: &mut ChaCha8Rng) -> Vec<(Point3, f64, f64)> {
    (0..16)
        .map(|_| {
            (
                scale(unit(rng), rng.gen_range(4.0..9.0)),
                rng.gen_range(0.0..std::f64::consts::TAU),
                rng.gen_range(0.5..1.0),
            )
        })
        .collect()
}

/// The roughness field along `u` (unit variance scale).
pub(crate) fn roughness_at(waves: &[(Point3, f64, f64)], u: Point3) -> f64 {
    waves
        .iter()
        .map(|&(kv, ph, amp)| amp * (dot(kv, u) + ph).cos())
        .sum::<f64>()
        / (waves.len() as f64).sqrt()
}

/// The ellipsoid model's local vertices along `dirs`, full axes and plane count.
fn ellipsoid_grain(
    o: &SynthOptions,
    dirs: &[Point3],
    rng: &mut ChaCha8Rng,
) -> (Vec<Point3>, [f64; 3], usize) {
    // Plane cuts remove about 10 % of each extent: scale the ellipsoid up to keep the mean dims.
    let [a, b, c] = semi_axes(o, 1.1, rng);
    let support = |n: Point3| ((a * n[0]).powi(2) + (b * n[1]).powi(2) + (c * n[2]).powi(2)).sqrt();
    let m = rng.gen_range(o.planes.0..=o.planes.1);
    let planes: Vec<(Point3, f64)> = (0..m)
        .map(|_| {
            let n = unit(rng);
            (n, support(n) * rng.gen_range(0.72..0.96))
        })
        .collect();
    let k = rng.gen_range(o.concavities.0..=o.concavities.1);
    let dents: Vec<(Point3, f64, f64)> = (0..k)
        .map(|_| {
            (
                unit(rng),
                o.concavity_depth * rng.gen_range(0.5..1.0),
                rng.gen_range(0.2..0.4),
            )
        })
        .collect();
    let waves = roughness_waves(rng);
    let radius = |u: Point3| {
        let mut r = 1.0 / ((u[0] / a).powi(2) + (u[1] / b).powi(2) + (u[2] / c).powi(2)).sqrt();
        for &(n, d) in &planes {
            let un = dot(u, n);
            if un > 0.0 {
                r = r.min(d / un);
            }
        }
        for &(n, depth, w) in &dents {
            let ang = dot(u, n).clamp(-1.0, 1.0).acos();
            r *= 1.0 - depth * (-(ang * ang) / (2.0 * w * w)).exp();
        }
        r * (1.0 + o.roughness * roughness_at(&waves, u))
    };
    let local = dirs.iter().map(|&u| scale(u, radius(u))).collect();
    (local, [2.0 * a, 2.0 * b, 2.0 * c], m)
}

/// Surface points (density by area and [`SynthOptions::density_contrast`]) with anisotropic
/// noise, plus outliers in the enlarged bounding box.
fn sample_scan(mesh: &TriMesh, o: &SynthOptions, rng: &mut ChaCha8Rng) -> Result<PointCloud> {
    let areas: Vec<f64> = (0..mesh.face_count())
        .map(|f| {
            let [a, b, c] = mesh.triangle(f);
            let n = crate::kernel::vector::triangle_normal(a, b, c);
            let area2 = norm(n);
            if area2 > 0.0 {
                0.5 * area2 * (1.0 + o.density_contrast * n[2] / area2)
            } else {
                0.0
            }
        })
        .collect();
    let mut cdf = Vec::with_capacity(areas.len());
    let mut acc = 0.0;
    for a in &areas {
        acc += a;
        cdf.push(acc);
    }
    let mut pts = Vec::with_capacity(o.points + (o.points as f64 * o.outliers) as usize + 1);
    for _ in 0..o.points {
        let x = rng.gen_range(0.0..acc);
        let f = cdf.partition_point(|&c| c < x).min(areas.len() - 1);
        let [a, b, c] = mesh.triangle(f);
        let (mut s, mut t): (f64, f64) = (rng.gen(), rng.gen());
        if s + t > 1.0 {
            (s, t) = (1.0 - s, 1.0 - t);
        }
        let p = [0, 1, 2].map(|k| {
            a[k] + s * (b[k] - a[k])
                + t * (c[k] - a[k])
                + o.noise[k] * rng.sample::<f64, _>(StandardNormal)
        });
        pts.push(p);
    }
    let (lo, hi) = mesh.bounding_box().expect("non-empty mesh");
    let n_out = (o.points as f64 * o.outliers).round() as usize;
    for _ in 0..n_out {
        pts.push([0, 1, 2].map(|k| {
            let pad = 0.2 * (hi[k] - lo[k]);
            rng.gen_range(lo[k] - pad..hi[k] + pad)
        }));
    }
    PointCloud::new(pts)
}

/// Grains 0..n of the population `seed`, in parallel (each from its own stream).
pub fn population(n: usize, seed: u64, o: &SynthOptions) -> Result<Vec<SynthGrain>> {
    (0..n as u64)
        .into_par_iter()
        .map(|i| grain(seed, i, o))
        .collect()
}
