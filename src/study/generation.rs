//! Ouhbi et al. (2017)'s Table 2 extended to generation and to every descriptor: for a population of
//! scanned grains (their radii along d isotropic directions and the POD fitted to them), k
//! retained modes and a generator, the twelve shape descriptors of generated grains are
//! compared by two-sample Kolmogorov–Smirnov tests with those of the scanned grains
//! reconstructed with the same k modes (so truncation is not what is tested) and with the
//! scanned grains themselves (all modes), with the ratios of the means and standard
//! deviations (generated / scanned at k). Generators: Soize's KDE, the face-preserving KDE
//! ([`crate::generate::faces`]), the Gaussian baseline and
//! PLoM ([`crate::generate::plom`], which needs k < N − 1). Every grain, scanned or generated, is described as
//! the same kind of mesh: its radii over the directions' spherical triangulation.

use crate::descriptors::stats::ks_2samp;
use crate::descriptors::{describe, DescribeOptions, Descriptors};
use crate::error::{GkError, Result};
use crate::generate::kde::Kernel;
use crate::generate::{distance, median, Bandwidth, GenerateOptions, Generator};
use crate::pod::PodModel;
use rayon::prelude::*;

/// The twelve descriptors compared, in the order of [`descriptor_row`].
pub use crate::descriptors::population::SCALARS as DESCRIPTORS;

/// The twelve descriptors of one grain.
pub fn descriptor_row(d: &Descriptors) -> [f64; 12] {
    d.scalars().map(|x| x.unwrap_or(0.0))
}

/// A generator of the study: Soize's KDE, the face-preserving KDE, the Gaussian baseline or
/// PLoM.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum Method {
    Kde,
    Gaussian,
    Plom,
    /// Soize's KDE with the parent's faces kept planar ([`crate::generate::faces`]).
    KdeFaces,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Kde => "kde",
            Method::Gaussian => "gaussian",
            Method::Plom => "plom",
            Method::KdeFaces => "kde-faces",
        }
    }
}

/// One descriptor's comparison.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Comparison {
    pub descriptor: &'static str,
    /// KS D and p, generated vs scanned at k modes.
    #[cfg_attr(feature = "serde", serde(rename = "D_k"))]
    pub d_k: f64,
    pub p_k: f64,
    /// KS D and p, generated vs scanned (all modes).
    #[cfg_attr(feature = "serde", serde(rename = "D_all"))]
    pub d_all: f64,
    pub p_all: f64,
    /// Generated / scanned-at-k means and standard deviations.
    pub mean_ratio: f64,
    pub sd_ratio: f64,
}

/// One cell of the study: a population, k and a method.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Cell {
    pub grains: usize,
    pub modes: usize,
    pub method: Method,
    pub generated: usize,
    #[cfg_attr(feature = "serde", serde(rename = "descriptors"))]
    pub rows: Vec<Comparison>,
    pub distinctness: Distinctness,
}

/// How far generated grains lie from the scanned ones, as Euclidean distances between
/// their k POD coefficients (the quadrature-weighted L² distance between their radius
/// functions, mm): a generator that copies its training grains has generated-to-scanned
/// nearest neighbours much closer than the scanned grains are to one another.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Distinctness {
    /// The median over scanned grains of the distance to the nearest other scanned grain.
    pub scanned_median: f64,
    /// The smallest and the median over generated grains of the distance to the nearest
    /// scanned grain.
    pub generated_min: f64,
    pub generated_median: f64,
    /// The share of generated grains nearer a scanned grain than half `scanned_median`.
    pub copies: f64,
}

/// The nearest-neighbour distances of `generated` to `scanned` against those of `scanned`
/// among themselves (at least two scanned grains, one generated).
pub fn distinctness(generated: &[Vec<f64>], scanned: &[Vec<f64>]) -> Result<Distinctness> {
    if scanned.len() < 2 || generated.is_empty() {
        return Err(GkError::InvalidArgument(
            "distinctness needs two scanned grains and one generated".into(),
        ));
    }
    let nearest = |x: &[f64], skip: Option<usize>| {
        scanned
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != skip)
            .map(|(_, s)| distance(x, s))
            .fold(f64::INFINITY, f64::min)
    };
    let own: Vec<f64> = (0..scanned.len())
        .into_par_iter()
        .map(|i| nearest(&scanned[i], Some(i)))
        .collect();
    let new: Vec<f64> = generated.par_iter().map(|g| nearest(g, None)).collect();
    let scanned_median = median(own);
    let copies =
        new.iter().filter(|&&d| d < 0.5 * scanned_median).count() as f64 / new.len() as f64;
    Ok(Distinctness {
        scanned_median,
        generated_min: new.iter().copied().fold(f64::INFINITY, f64::min),
        generated_median: median(new),
        copies,
    })
}

/// The twelve descriptors of the star meshes of `radii` (rows in input order).
pub fn describe_radii(
    model: &PodModel,
    triangles: &[[u32; 3]],
    radii: &[Vec<f64>],
) -> Result<Vec<[f64; 12]>> {
    let o = DescribeOptions::default();
    radii
        .par_iter()
        .map(|r| Ok(descriptor_row(&describe(&model.mesh(r, triangles)?, &o)?)))
        .collect()
}

fn column(rows: &[[f64; 12]], c: usize) -> Vec<f64> {
    rows.iter().map(|r| r[c]).collect()
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

/// Compares generated descriptor rows with the scanned ones at k modes and at all modes.
pub fn compare(
    generated: &[[f64; 12]],
    at_k: &[[f64; 12]],
    all: &[[f64; 12]],
) -> Result<Vec<Comparison>> {
    (0..12)
        .map(|c| {
            let (g, k, a) = (column(generated, c), column(at_k, c), column(all, c));
            let (rk, ra) = (ks_2samp(&g, &k)?, ks_2samp(&g, &a)?);
            let ((mg, sg), (mk, sk)) = (mean_sd(&g), mean_sd(&k));
            Ok(Comparison {
                descriptor: DESCRIPTORS[c],
                d_k: rk.statistic,
                p_k: rk.pvalue,
                d_all: ra.statistic,
                p_all: ra.pvalue,
                mean_ratio: mg / mk,
                sd_ratio: if sk > 0.0 { sg / sk } else { f64::NAN },
            })
        })
        .collect()
}

/// What the study runs on each population.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyOptions {
    /// The k to study (those above a model's modes are skipped).
    pub modes: Vec<usize>,
    pub methods: Vec<Method>,
    /// Generated grains per cell.
    pub generated: usize,
    /// d, the directions of the radii.
    pub directions: usize,
    /// PLoM's parameters.
    pub plom: crate::generate::plom::PlomOptions,
}

/// One cell: `generated` grains drawn by `method` with `seed` at k modes, compared with the
/// scanned grains' rows at all modes (`scanned`) and at k modes (`at_k`, training grain
/// order). `None` where the method cannot run at this k (PLoM needs k < N − 1).
#[allow(clippy::too_many_arguments)] // a population, its two row sets and one cell's choices
fn cell_at(
    model: &PodModel,
    triangles: &[[u32; 3]],
    (scanned, at_k): (&[[f64; 12]], &[[f64; 12]]),
    k: usize,
    method: Method,
    generated: usize,
    plom: crate::generate::plom::PlomOptions,
    seed: u64,
) -> Result<Option<Cell>> {
    let n = model.grains();
    if generated < 2 || at_k.len() != n || scanned.len() != n {
        return Err(GkError::InvalidArgument(format!(
            "the generation study needs at least 2 generated grains and one row per training \
             grain ({n}; got {} and {})",
            scanned.len(),
            at_k.len()
        )));
    }
    if method == Method::Plom && k + 2 > n {
        return Ok(None);
    }
    let g = Generator::new(
        model,
        &GenerateOptions {
            modes: k,
            kernel: match method {
                Method::Kde => Kernel::Soize,
                Method::Gaussian => Kernel::Gaussian,
                Method::Plom => Kernel::Plom,
                Method::KdeFaces => Kernel::SoizeFaces,
            },
            bandwidth: Bandwidth::KernelDefault,
            plom,
            ..Default::default()
        },
    )?;
    let own: Vec<Vec<f64>> = model.coefficients.iter().map(|c| c[..k].to_vec()).collect();
    let drawn = g.draw_many(seed, 0, generated)?;
    let coefficients: Vec<Vec<f64>> = drawn.iter().map(|x| x.coefficients.clone()).collect();
    let radii: Vec<Vec<f64>> = drawn.into_iter().map(|x| x.radii).collect();
    let rows = describe_radii(model, triangles, &radii)?;
    Ok(Some(Cell {
        grains: n,
        modes: k,
        method,
        generated,
        rows: compare(&rows, at_k, scanned)?,
        distinctness: distinctness(&coefficients, &own)?,
    }))
}

/// The cells of one k: each method of `o` against the scanned grains' rows at all modes
/// (`scanned`) and at k modes (`at_k`, training grain order).
pub fn study_at(
    model: &PodModel,
    triangles: &[[u32; 3]],
    scanned: &[[f64; 12]],
    at_k: &[[f64; 12]],
    k: usize,
    o: &StudyOptions,
    seed: u64,
) -> Result<Vec<Cell>> {
    let mut cells = Vec::new();
    for &method in &o.methods {
        let c = cell_at(
            model,
            triangles,
            (scanned, at_k),
            k,
            method,
            o.generated,
            o.plom,
            seed,
        )?;
        cells.extend(c);
    }
    Ok(cells)
}

/// A population ready for the study: its POD model, the directions' spherical
/// triangulation, and its grains' descriptor rows at all modes (described once, on
/// construction); the rows at k modes are described the first time a cell asks for that k.
/// Cells are independent calls, so a caller (the C ABI, Python) runs the seeds, k and
/// methods it wants, in any order, and gets the same cell for the same arguments.
#[derive(Debug)]
pub struct GenerationStudy {
    model: PodModel,
    triangles: Vec<[u32; 3]>,
    scanned: Vec<[f64; 12]>,
    at_k: Vec<std::sync::OnceLock<Vec<[f64; 12]>>>,
}

impl GenerationStudy {
    /// Describes the training grains of `model` as star meshes over `triangles` (the
    /// triangulation of the model's directions).
    pub fn new(model: PodModel, triangles: Vec<[u32; 3]>) -> Result<Self> {
        let modes = model.singular_values.len();
        let own: Vec<Vec<f64>> = (0..model.grains())
            .map(|i| model.reconstruct_grain(i, modes))
            .collect();
        let scanned = describe_radii(&model, &triangles, &own)?;
        Ok(GenerationStudy {
            at_k: (0..=modes).map(|_| std::sync::OnceLock::new()).collect(),
            model,
            triangles,
            scanned,
        })
    }

    pub fn model(&self) -> &PodModel {
        &self.model
    }

    /// The training grains' descriptor rows with every mode.
    pub fn scanned(&self) -> &[[f64; 12]] {
        &self.scanned
    }

    /// The training grains' descriptor rows reconstructed with k modes (1 ≤ k ≤ the model's
    /// modes).
    pub fn at_modes(&self, k: usize) -> Result<&[[f64; 12]]> {
        let slot = self.at_k.get(k).filter(|_| k > 0).ok_or_else(|| {
            GkError::InvalidArgument(format!(
                "k = {k} modes: the model has 1..={}",
                self.at_k.len() - 1
            ))
        })?;
        if let Some(rows) = slot.get() {
            return Ok(rows);
        }
        let rec: Vec<Vec<f64>> = (0..self.model.grains())
            .map(|i| self.model.reconstruct_grain(i, k))
            .collect();
        let rows = describe_radii(&self.model, &self.triangles, &rec)?;
        // Two threads may describe the same k; both results are equal, the first is kept.
        Ok(slot.get_or_init(|| rows))
    }

    /// One cell: `generated` grains (≥ 2) drawn by `method` with `seed` at k modes, against
    /// the training grains at k modes and at all modes. PLoM needs k < N − 1.
    pub fn cell(
        &self,
        k: usize,
        method: Method,
        generated: usize,
        plom: crate::generate::plom::PlomOptions,
        seed: u64,
    ) -> Result<Cell> {
        let at_k = self.at_modes(k)?;
        cell_at(
            &self.model,
            &self.triangles,
            (&self.scanned, at_k),
            k,
            method,
            generated,
            plom,
            seed,
        )?
        .ok_or_else(|| {
            GkError::InvalidArgument(format!(
                "PLoM needs k < N − 1 (k = {k}, N = {})",
                self.model.grains()
            ))
        })
    }

    /// The cells of `o` for one seed: each k (those above the model's modes skipped) and
    /// method (PLoM skipped where k ≥ N − 1).
    pub fn cells(&self, o: &StudyOptions, seed: u64) -> Result<Vec<Cell>> {
        let mut cells = Vec::new();
        for &k in &o.modes {
            if k == 0 || k >= self.at_k.len() {
                continue;
            }
            let at_k = self.at_modes(k)?;
            cells.extend(study_at(
                &self.model,
                &self.triangles,
                &self.scanned,
                at_k,
                k,
                o,
                seed,
            )?);
        }
        Ok(cells)
    }
}

/// The POD model of `meshes` (each centred on its centre of mass and turned to its principal
/// axes, sampled along `directions` isotropic directions) and the directions' quadrature.
pub fn model_of_meshes(
    meshes: &[crate::mesh::TriMesh],
    directions: usize,
) -> Result<(PodModel, crate::sphere::quadrature::Quadrature)> {
    let q = crate::sphere::quadrature::voronoi_quadrature(&crate::sphere::directions::repulsion(
        directions, 100,
    ))?;
    let radii: Vec<Vec<f64>> = meshes
        .par_iter()
        .map(|m| Ok(crate::pod::radii::principal_radii(m, &q.directions)?.radii))
        .collect::<Result<_>>()?;
    let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone())?;
    Ok((model, q))
}

/// The study on `n` built-in grains (`synth` population `seed`, meshes only): the model,
/// the scanned grains' rows and the cells of `o`.
pub fn study_builtin(
    synth: &crate::synth::SynthOptions,
    n: usize,
    seed: u64,
    o: &StudyOptions,
) -> Result<Vec<Cell>> {
    let meshes_only = crate::synth::SynthOptions {
        points: 0,
        ..*synth
    };
    let meshes: Vec<crate::mesh::TriMesh> = crate::synth::population(n, seed, &meshes_only)?
        .into_iter()
        .map(|g| g.mesh)
        .collect();
    study_meshes(&meshes, o, seed)
}

/// The study on the grains `meshes`.
pub fn study_meshes(
    meshes: &[crate::mesh::TriMesh],
    o: &StudyOptions,
    seed: u64,
) -> Result<Vec<Cell>> {
    let (model, q) = model_of_meshes(meshes, o.directions)?;
    GenerationStudy::new(model, q.triangles)?.cells(o, seed)
}

/// The study on a fitted model (its training grains the scanned ones, described as star
/// meshes over `triangles` like the generated grains).
pub fn study_model(
    model: &PodModel,
    triangles: &[[u32; 3]],
    o: &StudyOptions,
    seed: u64,
) -> Result<Vec<Cell>> {
    GenerationStudy::new(model.clone(), triangles.to_vec())?.cells(o, seed)
}

/// The bar a generator must clear on a group of cells (one population, n, k and method,
/// several seeds): every descriptor's median KS p against the scanned grains at k above
/// 0.05, the median standard-deviation ratios of convexity and of the large-face
/// count within a factor 1.25, and no copies (every generated grain at least
/// half the scanned grains' median nearest-neighbour distance from every scanned grain, in
/// every seed). This is the verdict on one group.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Bar {
    /// Descriptors whose median p_k exceeds 0.05.
    pub passing: usize,
    /// The median sd ratios of convexity and of the large-face count.
    pub convexity_sd: f64,
    pub large_faces_sd: f64,
    /// The largest share of copies over the seeds.
    pub copies: f64,
    pub holds: bool,
}

/// The bar's thresholds (private: cbindgen would export public constants to the C header).
const P_MIN: f64 = 0.05;
const SD_FACTOR: f64 = 1.25;

/// The medians over seeds of one (population, n, k, method) group of cells.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    pub population: String,
    pub grains: usize,
    pub modes: usize,
    pub method: Method,
    pub seeds: usize,
    /// Per descriptor, the medians of each statistic.
    #[cfg_attr(feature = "serde", serde(rename = "descriptors"))]
    pub rows: Vec<Comparison>,
    /// Medians of the distances; `copies` is the largest share over the seeds.
    pub distinctness: Distinctness,
    pub bar: Bar,
}

/// Groups `cells` (population name, seed, cell) by population, n, k and method, in order of
/// first appearance, and summarises each group.
pub fn summarize(cells: &[(String, u64, Cell)]) -> Vec<Summary> {
    let mut keys: Vec<(&str, usize, usize, Method)> = Vec::new();
    for (p, _, c) in cells {
        let key = (p.as_str(), c.grains, c.modes, c.method);
        if !keys.contains(&key) {
            keys.push(key);
        }
    }
    keys.into_iter()
        .map(|(pop, n, k, method)| {
            let group: Vec<&Cell> = cells
                .iter()
                .filter(|(p, _, c)| p == pop && c.grains == n && c.modes == k && c.method == method)
                .map(|(_, _, c)| c)
                .collect();
            let m = |f: &dyn Fn(&Cell) -> f64| median(group.iter().map(|c| f(c)).collect());
            let rows: Vec<Comparison> = (0..DESCRIPTORS.len())
                .map(|d| Comparison {
                    descriptor: DESCRIPTORS[d],
                    d_k: m(&|c| c.rows[d].d_k),
                    p_k: m(&|c| c.rows[d].p_k),
                    d_all: m(&|c| c.rows[d].d_all),
                    p_all: m(&|c| c.rows[d].p_all),
                    mean_ratio: m(&|c| c.rows[d].mean_ratio),
                    sd_ratio: m(&|c| c.rows[d].sd_ratio),
                })
                .collect();
            let distinctness = Distinctness {
                scanned_median: m(&|c| c.distinctness.scanned_median),
                generated_min: m(&|c| c.distinctness.generated_min),
                generated_median: m(&|c| c.distinctness.generated_median),
                copies: group
                    .iter()
                    .map(|c| c.distinctness.copies)
                    .fold(0.0, f64::max),
            };
            let bar = bar(&rows, distinctness.copies);
            Summary {
                population: pop.to_string(),
                grains: n,
                modes: k,
                method,
                seeds: group.len(),
                rows,
                distinctness,
                bar,
            }
        })
        .collect()
}

/// The bar on median rows and the largest share of copies.
pub fn bar(rows: &[Comparison], copies: f64) -> Bar {
    let sd = |name: &str| {
        rows.iter()
            .find(|r| r.descriptor == name)
            .map_or(f64::NAN, |r| r.sd_ratio)
    };
    let within = |x: f64| x.is_finite() && (1.0 / SD_FACTOR..=SD_FACTOR).contains(&x);
    let passing = rows.iter().filter(|r| r.p_k > P_MIN).count();
    let (convexity_sd, large_faces_sd) = (sd("convexity"), sd("large_faces"));
    Bar {
        passing,
        convexity_sd,
        large_faces_sd,
        copies,
        holds: passing == rows.len()
            && within(convexity_sd)
            && within(large_faces_sd)
            && copies == 0.0,
    }
}
