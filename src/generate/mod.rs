//! New grains from a POD model (Ouhbi et al. 2017, §3): the k retained coefficients of the training
//! grains are whitened ([`whiten`]), new whitened coefficients are drawn from Soize's
//! covariance-preserving kernel density estimate or from the Gaussian baseline ([`kde`]), or
//! by PLoM ([`plom`]), and mapped back to radii r = r̄ + Σ_l c_l S_l; with
//! [`Kernel::SoizeFaces`] the parent's planar regions are then made planar again and the
//! grain projected back onto the k modes ([`faces`]).
//!
//! Physical constraint: a draw is kept only if every radius exceeds `min_radius_fraction` of
//! the mean grain's mean radius (and is positive); otherwise the grain's stream draws again.
//! Positive radii over the directions' spherical Delaunay triangulation always give a
//! star-shaped, non-self-intersecting mesh: each triangle r_a u_a, r_b u_b, r_c u_c lies inside
//! the cone of its spherical triangle, cones meet only on shared edges, and
//! det[r_a u_a, r_b u_b, r_c u_c] = r_a r_b r_c det[u_a, u_b, u_c] > 0 keeps it outward.
//!
//! Grain i of seed s always comes from the stream (s, i) ([`crate::random::stream`]): a
//! population does not depend on the thread count or on which range is drawn.

pub mod faces;
pub mod kde;
pub mod plom;
pub mod whiten;

use crate::error::{GkError, Result};
use crate::pod::PodModel;
use crate::random::stream;
use kde::{Kernel, KernelWidths};
use rayon::prelude::*;
use whiten::Whitening;

/// How the kernel's bandwidth multiplier is set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bandwidth {
    /// The kernel's own default ([`Kernel::default_multiplier`]: 1, the paper's choice).
    KernelDefault,
    /// A fixed multiplier of Silverman's width (1 is the paper's choice).
    Fixed(f64),
    /// The multiplier of [`kde::MULTIPLIER_GRID`] with the best leave-one-out likelihood.
    LeaveOneOut,
}

/// What [`Generator::new`] builds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenerateOptions {
    /// k, the retained modes (at most the model's).
    pub modes: usize,
    pub kernel: Kernel,
    pub bandwidth: Bandwidth,
    /// Reject a draw with a radius at or below this fraction of the mean grain's mean radius.
    pub min_radius_fraction: f64,
    /// Draws per grain before giving up.
    pub max_attempts: usize,
    /// PLoM's parameters (used with [`Kernel::Plom`]).
    pub plom: plom::PlomOptions,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            modes: 100,
            kernel: Kernel::SoizeFaces,
            bandwidth: Bandwidth::KernelDefault,
            min_radius_fraction: 0.0,
            max_attempts: 1000,
            plom: plom::PlomOptions::default(),
        }
    }
}

/// One generated grain.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedGrain {
    /// d radii along the model's directions.
    pub radii: Vec<f64>,
    /// The k POD coefficients of the grain.
    pub coefficients: Vec<f64>,
    /// Draws it took (1 when the first was accepted).
    pub attempts: usize,
}

/// A sampler of new grains for one model.
#[derive(Clone, Debug)]
pub struct Generator {
    modes: usize,
    kernel: Kernel,
    widths: KernelWidths,
    multiplier: f64,
    whitening: Whitening,
    eta: Vec<Vec<f64>>,
    /// r̄ + Σ_l m_l S_l, and for each whitened direction q the radii it moves: Σ_l (Φ Λ^½)_lq S_l.
    base: Vec<f64>,
    map: Vec<Vec<f64>>,
    /// Radii must exceed this (mm).
    min_radius: f64,
    max_attempts: usize,
    /// The manifold sampler under [`Kernel::Plom`].
    plom: Option<plom::Plom>,
    /// What [`Kernel::SoizeFaces`] needs.
    faces: Option<Faces>,
}

/// The training grains' planar regions, the k-mode model to project onto, the share of each
/// point's distance from its region's plane that a draw keeps, and what makes a draw new.
#[derive(Clone, Debug)]
struct Faces {
    regions: Vec<Vec<Vec<u32>>>,
    model: PodModel,
    keep: f64,
    /// The training grains' k coefficients, and half their median nearest-neighbour
    /// distance: a draw nearer than that to a training grain is a copy and is drawn again.
    training: Vec<Vec<f64>>,
    novelty: f64,
}

/// Kernel draws the face-preserving kernel's strength is calibrated on (one per training
/// grain, at least the first and at most the second), from their own stream (so the generator
/// does not depend on the seed a population is drawn with).
const CALIBRATION_DRAWS: (usize, usize) = (256, 1024);
const CALIBRATION_SEED: u64 = 0x6661_6365_735f_6b65;
/// Regula falsi steps on the kept share between 0 and 1.
const CALIBRATION_STEPS: usize = 3;

impl Generator {
    /// Whitens the model's training coefficients and sets the kernel up.
    pub fn new(model: &PodModel, o: &GenerateOptions) -> Result<Generator> {
        let available = model.singular_values.len();
        if o.modes == 0 || o.modes > available {
            return Err(GkError::InvalidArgument(format!(
                "modes must be in 1..={available} for this model (got {})",
                o.modes
            )));
        }
        if !(o.min_radius_fraction.is_finite() && (0.0..1.0).contains(&o.min_radius_fraction)) {
            return Err(GkError::InvalidArgument(format!(
                "min radius fraction must be in [0, 1) (got {})",
                o.min_radius_fraction
            )));
        }
        if o.max_attempts == 0 {
            return Err(GkError::InvalidArgument(
                "max attempts must be at least 1".into(),
            ));
        }
        let k = o.modes;
        let coefs: Vec<Vec<f64>> = model.coefficients.iter().map(|c| c[..k].to_vec()).collect();
        let whitening = Whitening::fit(&coefs)?;
        let eta: Vec<Vec<f64>> = coefs.iter().map(|c| whitening.apply(c)).collect();
        let (n, nu) = (eta.len(), whitening.dim());
        let multiplier = match o.bandwidth {
            Bandwidth::KernelDefault => o.kernel.default_multiplier(),
            Bandwidth::Fixed(m) if m.is_finite() && m > 0.0 => m,
            Bandwidth::Fixed(m) => {
                return Err(GkError::InvalidArgument(format!(
                    "bandwidth multiplier must be positive (got {m})"
                )))
            }
            Bandwidth::LeaveOneOut => kde::choose_multiplier(&eta, &kde::MULTIPLIER_GRID)?.0,
        };
        let d = model.dimension();
        let mut base = model.mean.clone();
        for (l, m) in whitening.mean.iter().enumerate() {
            for (x, s) in base.iter_mut().zip(&model.modes[l]) {
                *x += m * s;
            }
        }
        let map: Vec<Vec<f64>> = whitening
            .vectors
            .iter()
            .zip(&whitening.eigenvalues)
            .map(|(v, lam)| {
                let mut w = vec![0.0; d];
                for (l, a) in v.iter().enumerate() {
                    let f = a * lam.sqrt();
                    for (x, s) in w.iter_mut().zip(&model.modes[l]) {
                        *x += f * s;
                    }
                }
                w
            })
            .collect();
        let mean_radius = model.mean.iter().sum::<f64>() / d as f64;
        let plom = match o.kernel {
            Kernel::Plom => Some(plom::Plom::new(&eta, &o.plom)?),
            _ => None,
        };
        let faces = (o.kernel == Kernel::SoizeFaces).then(|| Faces {
            regions: faces::training_regions(model),
            model: model.truncated(k),
            keep: 0.0,
            novelty: 0.5 * median_nearest_distance(&coefs),
            training: coefs.clone(),
        });
        let mut g = Generator {
            modes: k,
            kernel: o.kernel,
            widths: kde::widths(n, nu, multiplier),
            multiplier,
            whitening,
            eta,
            base,
            map,
            min_radius: o.min_radius_fraction * mean_radius,
            max_attempts: o.max_attempts,
            plom,
            faces,
        };
        if let Some(keep) = g.faces.is_some().then(|| g.calibrated_keep()) {
            g.faces.as_mut().expect("faces").keep = keep;
        }
        Ok(g)
    }

    /// Under [`Kernel::SoizeFaces`], the share of a point's distance from its parent region's
    /// plane that a draw keeps (0: the regions made planar; 1: the plain kernel), None under
    /// the other kernels.
    pub fn face_keep(&self) -> Option<f64> {
        self.faces.as_ref().map(|f| f.keep)
    }

    /// The kept share at which the kernel's draws have, on average, as much of their surface
    /// on large faces (ζ_LF) as the training grains at k modes, solved for on a fixed set of
    /// draws (ζ_LF falls as the share kept grows): 1 if the plain kernel already has as
    /// much; if even planar regions have less, 0 where the flattening makes up at least half
    /// of the plain kernel's shortfall and 1 where it does not.
    fn calibrated_keep(&self) -> f64 {
        let f = self.faces.as_ref().expect("the face-preserving kernel");
        let dirs = &f.model.directions;
        let training: Vec<f64> = (0..f.model.grains())
            .into_par_iter()
            .map(|i| faces::large_face_share(dirs, &f.model.reconstruct_grain(i, self.modes)))
            .collect();
        let target = training.iter().sum::<f64>() / training.len() as f64;
        // Every training grain a parent in turn: the parents' own spread does not add to the
        // calibration's noise.
        let n = self.eta.len();
        let draws: Vec<(usize, Vec<f64>)> = (0..n.clamp(CALIBRATION_DRAWS.0, CALIBRATION_DRAWS.1))
            .filter_map(|i| {
                let j = i % n;
                let eta = kde::sample_from(
                    &self.eta[j],
                    &self.widths,
                    &mut stream(CALIBRATION_SEED, i as u64),
                );
                self.admissible(&self.unchecked_radii(&eta))
                    .then_some((j, eta))
            })
            .collect();
        if draws.is_empty() {
            return 0.0;
        }
        let share = |keep: f64| {
            let each: Vec<f64> = draws
                .par_iter()
                .map(|(j, eta)| faces::large_face_share(dirs, &self.flattened(f, *j, eta, keep)))
                .collect();
            each.iter().sum::<f64>() / each.len() as f64
        };
        let (plain, planar) = (share(1.0), share(0.0));
        if plain >= target {
            return 1.0;
        }
        if planar <= target {
            // No share kept reaches the target: flatten only where the flattening is what the
            // plain kernel misses (it makes up at least half the shortfall); at a few modes
            // the projection undoes it and it would only thin the grains.
            return if planar - plain >= 0.5 * (target - plain) {
                0.0
            } else {
                1.0
            };
        }
        // Regula falsi (Illinois) on share(keep) − target, positive at 0 and negative at 1.
        let (mut a, mut fa, mut b, mut fb) = (0.0, planar - target, 1.0, plain - target);
        let mut side = 0;
        for _ in 0..CALIBRATION_STEPS {
            let c = b - fb * (b - a) / (fb - fa);
            let fc = share(c) - target;
            if fc > 0.0 {
                (a, fa) = (c, fc);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                (b, fb) = (c, fc);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        b - fb * (b - a) / (fb - fa)
    }

    pub fn modes(&self) -> usize {
        self.modes
    }

    /// The bandwidth multiplier in use (the chosen one under leave-one-out).
    pub fn multiplier(&self) -> f64 {
        self.multiplier
    }

    pub fn widths(&self) -> KernelWidths {
        self.widths
    }

    /// The grain of whitened coefficients `eta` drawn at `attempt`, or None if a radius is
    /// too small.
    fn accept(&self, eta: &[f64], attempt: usize) -> Option<GeneratedGrain> {
        self.radii(eta).map(|radii| GeneratedGrain {
            radii,
            coefficients: self.whitening.restore(eta),
            attempts: attempt,
        })
    }

    /// The radii of whitened coefficients `eta`, or None if a radius is too small.
    fn radii(&self, eta: &[f64]) -> Option<Vec<f64>> {
        let r = self.unchecked_radii(eta);
        self.admissible(&r).then_some(r)
    }

    /// r = r̄ + Σ_l c_l S_l for whitened coefficients `eta`.
    fn unchecked_radii(&self, eta: &[f64]) -> Vec<f64> {
        let mut r = self.base.clone();
        for (e, w) in eta.iter().zip(&self.map) {
            for (x, m) in r.iter_mut().zip(w) {
                *x += e * m;
            }
        }
        r
    }

    /// Every radius positive and above the floor.
    fn admissible(&self, r: &[f64]) -> bool {
        r.iter().all(|&x| x > self.min_radius && x > 0.0)
    }

    /// PLoM: grain `index` is column index mod N of chain index / N; a rejected grain takes
    /// the same column of the chain's next attempt (each (chain, attempt) its own stream).
    fn plom_stream(seed: u64, chain: u64, attempt: usize) -> rand_chacha::ChaCha8Rng {
        stream(seed, (attempt as u64 - 1) << 40 | chain)
    }

    fn plom_grain(
        &self,
        p: &plom::Plom,
        seed: u64,
        index: u64,
        first: Option<&[Vec<f64>]>,
    ) -> Result<GeneratedGrain> {
        let n = p.samples_per_chain() as u64;
        let (chain, col) = (index / n, (index % n) as usize);
        for attempt in 1..=self.max_attempts {
            let eta = match (attempt, first) {
                (1, Some(c)) => c[col].clone(),
                _ => p.chain(&mut Self::plom_stream(seed, chain, attempt))[col].clone(),
            };
            if let Some(g) = self.accept(&eta, attempt) {
                return Ok(g);
            }
        }
        Err(self.no_draw(index))
    }

    fn no_draw(&self, index: u64) -> GkError {
        match &self.faces {
            Some(f) => GkError::Numerical(format!(
                "grain {index}: no draw in {} had all radii above {:.4} and was at least {:.4} \
                 from every training grain; widen the bandwidth or lower the number of modes",
                self.max_attempts, self.min_radius, f.novelty
            )),
            None => GkError::Numerical(format!(
                "grain {index}: no draw in {} had all radii above {:.4}; lower the bandwidth \
                 or the number of modes",
                self.max_attempts, self.min_radius
            )),
        }
    }

    /// The grain of whitened coefficients `eta` drawn from training grain `parent`'s kernel,
    /// its parent's planar regions made planar and projected onto the k modes, or None if a
    /// radius is too small.
    fn faceted(
        &self,
        f: &Faces,
        parent: usize,
        eta: &[f64],
        attempt: usize,
    ) -> Option<GeneratedGrain> {
        let (coefficients, radii) = self.flattened_grain(f, parent, eta, f.keep);
        let new = f
            .training
            .iter()
            .all(|t| distance(t, &coefficients) >= f.novelty);
        (new && self.admissible(&radii)).then_some(GeneratedGrain {
            radii,
            coefficients,
            attempts: attempt,
        })
    }

    /// The k coefficients and the radii of the draw `eta` of parent `parent`, its parent's
    /// regions flattened keeping the share `keep`, projected onto the k modes.
    fn flattened_grain(
        &self,
        f: &Faces,
        parent: usize,
        eta: &[f64],
        keep: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let mut r = self.unchecked_radii(eta);
        faces::flatten(&f.model.directions, &mut r, &f.regions[parent], keep);
        let coefficients = f.model.project(&r).expect("d radii");
        let radii = f.model.reconstruct(&coefficients, self.modes);
        (coefficients, radii)
    }

    fn flattened(&self, f: &Faces, parent: usize, eta: &[f64], keep: f64) -> Vec<f64> {
        self.flattened_grain(f, parent, eta, keep).1
    }

    /// Grain `index` of population `seed` (at most `max_attempts` draws).
    pub fn draw(&self, seed: u64, index: u64) -> Result<GeneratedGrain> {
        if let Some(p) = &self.plom {
            return self.plom_grain(p, seed, index, None);
        }
        let mut rng = stream(seed, index);
        if let Some(f) = &self.faces {
            for attempt in 1..=self.max_attempts {
                let (parent, eta) =
                    kde::sample_with_parent(&self.eta, self.kernel, &self.widths, &mut rng);
                let parent = parent.expect("a kernel draw has a parent");
                if let Some(g) = self.faceted(f, parent, &eta, attempt) {
                    return Ok(g);
                }
            }
            return Err(self.no_draw(index));
        }
        for attempt in 1..=self.max_attempts {
            let eta = kde::sample(&self.eta, self.kernel, &self.widths, &mut rng);
            if let Some(g) = self.accept(&eta, attempt) {
                return Ok(g);
            }
        }
        Err(self.no_draw(index))
    }

    /// Grains first..first+count of population `seed`, in parallel.
    pub fn draw_many(&self, seed: u64, first: u64, count: usize) -> Result<Vec<GeneratedGrain>> {
        if let Some(p) = &self.plom {
            if count == 0 {
                return Ok(Vec::new());
            }
            let n = p.samples_per_chain() as u64;
            let chains: Vec<u64> = (first / n..=(first + count as u64 - 1) / n).collect();
            let drawn: Vec<Vec<Vec<f64>>> = chains
                .par_iter()
                .map(|&c| p.chain(&mut Self::plom_stream(seed, c, 1)))
                .collect();
            return (first..first + count as u64)
                .into_par_iter()
                .map(|i| {
                    let c = &drawn[(i / n - chains[0]) as usize];
                    self.plom_grain(p, seed, i, Some(c))
                })
                .collect();
        }
        (first..first + count as u64)
            .into_par_iter()
            .map(|i| self.draw(seed, i))
            .collect()
    }
}

/// The Euclidean distance of two coefficient vectors.
pub(crate) fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The median over `points` of the distance to the nearest other point (0 for fewer than 2).
fn median_nearest_distance(points: &[Vec<f64>]) -> f64 {
    if points.len() < 2 {
        return 0.0;
    }
    let nearest: Vec<f64> = (0..points.len())
        .into_par_iter()
        .map(|i| {
            points
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| distance(&points[i], q))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    median(nearest)
}

/// The median of `v` (the mean of the middle two for an even count; `v` not empty).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Share of draws rejected over a set of grains: (attempts − grains) / attempts.
pub fn rejection_rate(grains: &[GeneratedGrain]) -> f64 {
    let attempts: usize = grains.iter().map(|g| g.attempts).sum();
    if attempts == 0 {
        0.0
    } else {
        (attempts - grains.len()) as f64 / attempts as f64
    }
}
