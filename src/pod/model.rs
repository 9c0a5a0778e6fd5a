//! Fit, truncation, reconstruction and projection of the POD model (see the module above).

use crate::error::{GkError, Result};
use crate::kernel::vector::scale;
use crate::mesh::{Point3, TriMesh};

/// A fitted POD model. Modes are sorted by decreasing singular value; each mode's largest
/// component is positive (a deterministic sign, the coefficients follow it).
#[derive(Clone, Debug, PartialEq)]
pub struct PodModel {
    /// Directions (unit vectors of the grains' principal frames) and their quadrature weights.
    pub directions: Vec<Point3>,
    pub weights: Vec<f64>,
    /// The mean grain r̄ (d radii).
    pub mean: Vec<f64>,
    /// σ_1 ≥ σ_2 ≥ … (min(n, d) values).
    pub singular_values: Vec<f64>,
    /// `modes[l]` = column l of V (d values, unit norm).
    pub modes: Vec<Vec<f64>>,
    /// `coefficients[i]` = row i of UΣ: grain i = r̄ + Σ_l `coefficients[i][l] · modes[l]`.
    pub coefficients: Vec<Vec<f64>>,
}

impl PodModel {
    /// Fits the model to `radii` (n grains × d directions).
    pub fn fit(radii: &[Vec<f64>], directions: Vec<Point3>, weights: Vec<f64>) -> Result<PodModel> {
        let n = radii.len();
        let d = directions.len();
        if n < 2 {
            return Err(GkError::InvalidArgument(format!(
                "a POD model needs at least 2 grains, got {n}"
            )));
        }
        if d == 0 || weights.len() != d {
            return Err(GkError::InvalidArgument(format!(
                "{d} directions and {} weights",
                weights.len()
            )));
        }
        if let Some(i) = radii.iter().position(|r| r.len() != d) {
            return Err(GkError::InvalidArgument(format!(
                "grain {i} has {} radii, expected {d}",
                radii[i].len()
            )));
        }
        if radii.iter().flatten().any(|x| !x.is_finite() || *x <= 0.0) {
            return Err(GkError::InvalidArgument(
                "radii must be finite and positive".into(),
            ));
        }
        let mean: Vec<f64> = (0..d)
            .map(|j| radii.iter().map(|r| r[j]).sum::<f64>() / n as f64)
            .collect();
        // Thin SVD by faer (sequential, so results do not depend on the thread count); its
        // singular values come sorted in non-increasing order.
        let a = faer::Mat::<f64>::from_fn(n, d, |i, j| radii[i][j] - mean[j]);
        let svd = a
            .thin_svd()
            .map_err(|e| GkError::Numerical(format!("POD: the SVD did not converge ({e:?})")))?;
        let (u, v, s) = (svd.U(), svd.V(), svd.S().column_vector());
        let r = n.min(d);
        let mut singular_values = Vec::with_capacity(r);
        let mut modes = Vec::with_capacity(r);
        let mut cols: Vec<Vec<f64>> = Vec::with_capacity(r); // columns of UΣ
        for l in 0..r {
            let sl = s[l];
            let mut vl: Vec<f64> = (0..d).map(|j| v[(j, l)]).collect();
            let mut c: Vec<f64> = (0..n).map(|i| u[(i, l)] * sl).collect();
            let big = (0..d)
                .max_by(|&x, &y| vl[x].abs().total_cmp(&vl[y].abs()))
                .unwrap_or(0);
            if vl[big] < 0.0 {
                vl.iter_mut().for_each(|x| *x = -*x);
                c.iter_mut().for_each(|x| *x = -*x);
            }
            singular_values.push(sl);
            modes.push(vl);
            cols.push(c);
        }
        let coefficients = (0..n)
            .map(|i| cols.iter().map(|c| c[i]).collect())
            .collect();
        Ok(PodModel {
            directions,
            weights,
            mean,
            singular_values,
            modes,
            coefficients,
        })
    }

    pub fn grains(&self) -> usize {
        self.coefficients.len()
    }

    pub fn dimension(&self) -> usize {
        self.directions.len()
    }

    /// ε(k) = Σ_{l>k} σ_l² / Σ_l σ_l² (Ouhbi et al. 2017, eq. 10); 0 when every grain is the mean.
    pub fn epsilon(&self, k: usize) -> f64 {
        let total: f64 = self.singular_values.iter().map(|s| s * s).sum();
        if total == 0.0 {
            return 0.0;
        }
        self.singular_values
            .iter()
            .skip(k)
            .map(|s| s * s)
            .sum::<f64>()
            / total
    }

    /// The information content E(k) = 1 − ε(k).
    pub fn information(&self, k: usize) -> f64 {
        1.0 - self.epsilon(k)
    }

    /// δ1 = ‖A‖_F / (√n ‖r̄‖): the population's relative deviation from the mean grain.
    pub fn delta1(&self) -> f64 {
        let a2: f64 = self.singular_values.iter().map(|s| s * s).sum();
        let m2: f64 = self.mean.iter().map(|x| x * x).sum();
        (a2 / (self.grains() as f64 * m2)).sqrt()
    }

    /// The smallest k with ε(k) ≤ `level` (Ouhbi et al.'s Table 1).
    pub fn modes_for_error(&self, level: f64) -> usize {
        (0..=self.singular_values.len())
            .find(|&k| self.epsilon(k) <= level)
            .unwrap_or(self.singular_values.len())
    }

    /// r̄ + Σ_{l<k} c_l · mode_l.
    pub fn reconstruct(&self, coefficients: &[f64], k: usize) -> Vec<f64> {
        let mut r = self.mean.clone();
        for (l, &c) in coefficients
            .iter()
            .enumerate()
            .take(k.min(self.modes.len()))
        {
            for (x, m) in r.iter_mut().zip(&self.modes[l]) {
                *x += c * m;
            }
        }
        r
    }

    /// The model with its first `k` modes only (project and reconstruct in that space).
    pub fn truncated(&self, k: usize) -> PodModel {
        let k = k.min(self.modes.len());
        PodModel {
            directions: self.directions.clone(),
            weights: self.weights.clone(),
            mean: self.mean.clone(),
            singular_values: self.singular_values[..k].to_vec(),
            modes: self.modes[..k].to_vec(),
            coefficients: self.coefficients.iter().map(|c| c[..k].to_vec()).collect(),
        }
    }

    /// Training grain `i` reconstructed with `k` modes (`i` below [`PodModel::grains`]).
    pub fn reconstruct_grain(&self, i: usize, k: usize) -> Vec<f64> {
        self.reconstruct(&self.coefficients[i], k)
    }

    /// [`PodModel::reconstruct_grain`], with a grain out of range an error.
    pub fn try_reconstruct_grain(&self, i: usize, k: usize) -> Result<Vec<f64>> {
        let c = self.coefficients.get(i).ok_or_else(|| {
            GkError::InvalidArgument(format!("grain {i} out of range ({} grains)", self.grains()))
        })?;
        Ok(self.reconstruct(c, k))
    }

    /// Coefficients of a new grain: c = Vᵀ(r − r̄).
    pub fn project(&self, radii: &[f64]) -> Result<Vec<f64>> {
        if radii.len() != self.dimension() {
            return Err(GkError::InvalidArgument(format!(
                "{} radii for a model of {} directions",
                radii.len(),
                self.dimension()
            )));
        }
        Ok(self
            .modes
            .iter()
            .map(|m| {
                m.iter()
                    .zip(radii)
                    .zip(&self.mean)
                    .map(|((v, r), rb)| v * (r - rb))
                    .sum()
            })
            .collect())
    }

    /// The connectivity of the model's star meshes: the spherical Delaunay triangulation of
    /// its directions (their convex hull), the `triangles` of [`PodModel::mesh`]. Computed
    /// anew on each call; a caller that meshes many grains keeps it.
    pub fn star_triangles(&self) -> Result<Vec<[u32; 3]>> {
        Ok(crate::sphere::quadrature::voronoi_quadrature(&self.directions)?.triangles)
    }

    /// The star-shaped mesh r_j·u_j over the directions' triangulation `triangles`.
    pub fn mesh(&self, radii: &[f64], triangles: &[[u32; 3]]) -> Result<TriMesh> {
        if let Some(j) = radii.iter().position(|&r| r.is_nan() || r <= 0.0) {
            return Err(GkError::Degenerate(format!(
                "radius {j} = {} is not positive",
                radii[j]
            )));
        }
        let v = self
            .directions
            .iter()
            .zip(radii)
            .map(|(&u, &r)| scale(u, r))
            .collect();
        TriMesh::new(v, triangles.to_vec())
    }
}
