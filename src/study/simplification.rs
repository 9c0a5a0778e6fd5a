//! The simplification comparison's simplification study: a dense mesh of each spherical-harmonic grain is reduced
//! to a few faces (18, 98, 200 as the paper counts them) by quadric edge collapse and by the
//! two SH parametric methods (method 2, the θ–φ grid; method 3, equal chords per meridian),
//! and each simplified grain's volume, area, sphericity, convexity and OBB ratios A/C, B/C
//! are compared with the dense grain's (ratios simplified/dense), with the symmetric
//! Hausdorff distance relative to the bounding-box diagonal. Other simplifiers (MeshLab run
//! by the caller) plug in as [`Simplifier::External`].

use crate::descriptors::{describe, DescribeOptions, Descriptors};
use crate::error::Result;
use crate::mesh::TriMesh;
use crate::meshing::decimate::{decimate, DecimateOptions};
use crate::meshing::hausdorff::{hausdorff, Sampling};
use crate::sh::eval::ShSurface;
use crate::sh::parametric::{parametric_mesh, ParametricMethod};
use rayon::prelude::*;

/// How a grain is simplified.
#[derive(Clone, Debug, PartialEq)]
pub enum Simplifier {
    /// grainkit's quadric edge collapse with these options (target set per face count).
    Decimate(DecimateOptions),
    /// The simplification comparison's method 2 or 3 with N = √(faces/2) divisions.
    Parametric(ParametricMethod),
    /// Meshes made elsewhere, looked up by (grain, faces).
    External,
}

/// One simplification method under a name.
#[derive(Clone, Debug)]
pub struct Method {
    pub name: String,
    pub simplifier: Simplifier,
}

/// A simplified grain compared with its dense mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub grain: String,
    pub method: String,
    /// The face count as the paper counts it (18, 98, 200).
    pub faces: usize,
    /// The faces of the mesh (parametric meshes drop their 2N zero-area pole faces).
    pub mesh_faces: usize,
    /// Simplified / dense.
    pub volume: f64,
    pub area: f64,
    pub sphericity: f64,
    pub convexity: f64,
    pub obb_ac: f64,
    pub obb_bc: f64,
    /// Symmetric Hausdorff distance / dense bounding-box diagonal.
    pub hausdorff: f64,
}

impl Row {
    /// The ratios (volume, area, sphericity, convexity, A/C, B/C).
    pub fn ratios(&self) -> [f64; 6] {
        [
            self.volume,
            self.area,
            self.sphericity,
            self.convexity,
            self.obb_ac,
            self.obb_bc,
        ]
    }

    /// Mean |ratio − 1| over the six descriptors.
    pub fn descriptor_error(&self) -> f64 {
        self.ratios().iter().map(|r| (r - 1.0).abs()).sum::<f64>() / 6.0
    }
}

/// Mean over the grains of one method at one face count.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub method: String,
    pub faces: usize,
    pub grains: usize,
    /// Mean |ratio − 1| of volume, area, sphericity, convexity, A/C, B/C.
    pub mean_abs_error: [f64; 6],
    /// Mean of [`Row::descriptor_error`].
    pub descriptor_error: f64,
    pub mean_hausdorff: f64,
}

/// A grain of the study: its name, SH surface and dense mesh.
pub struct Grain {
    pub name: String,
    pub surface: ShSurface,
    pub dense: TriMesh,
}

/// Face samples per mesh for the Hausdorff distances (plus every vertex).
const FACE_SAMPLES: usize = 20_000;

/// Runs every method on every grain at every face count. `external(grain, faces)` supplies
/// the meshes of [`Simplifier::External`] methods (None: that row is skipped).
pub fn run(
    grains: &[Grain],
    methods: &[Method],
    faces: &[usize],
    external: &(dyn Fn(&str, &str, usize) -> Option<TriMesh> + Sync),
) -> Result<Vec<Row>> {
    let opts = DescribeOptions {
        skip_faces: true,
        ..Default::default()
    };
    let jobs: Vec<(usize, usize, usize)> = (0..grains.len())
        .flat_map(|g| (0..methods.len()).flat_map(move |m| faces.iter().map(move |&f| (g, m, f))))
        .collect();
    let dense: Vec<Descriptors> = grains
        .par_iter()
        .map(|g| describe(&g.dense, &opts))
        .collect::<Result<_>>()?;
    let rows: Vec<Option<Row>> = jobs
        .par_iter()
        .map(|&(g, m, f)| {
            let grain = &grains[g];
            let method = &methods[m];
            let mesh = match &method.simplifier {
                Simplifier::Decimate(o) => {
                    let o = DecimateOptions {
                        target_faces: f,
                        ..*o
                    };
                    decimate(&grain.dense, &o)?.mesh
                }
                Simplifier::Parametric(pm) => {
                    let n = ((f / 2) as f64).sqrt().round() as usize;
                    parametric_mesh(&grain.surface, *pm, n)?.mesh
                }
                Simplifier::External => match external(&grain.name, &method.name, f) {
                    Some(m) => m,
                    None => return Ok(None),
                },
            };
            let d = describe(&mesh, &opts)?;
            let r = &dense[g];
            let s = Sampling {
                vertices: true,
                face_samples: FACE_SAMPLES,
                seed: 1,
            };
            let h = hausdorff(&mesh, &grain.dense, &s)?;
            Ok(Some(Row {
                grain: grain.name.clone(),
                method: method.name.clone(),
                faces: f,
                mesh_faces: mesh.face_count(),
                volume: d.volume / r.volume,
                area: d.area / r.area,
                sphericity: d.sphericity / r.sphericity,
                convexity: d.convexity / r.convexity,
                obb_ac: d.obb_ac / r.obb_ac,
                obb_bc: d.obb_bc / r.obb_bc,
                hausdorff: h.symmetric / h.diagonal,
            }))
        })
        .collect::<Result<_>>()?;
    Ok(rows.into_iter().flatten().collect())
}

/// Means per (method, faces), in the order the methods and face counts first appear.
pub fn summarize(rows: &[Row]) -> Vec<Summary> {
    let mut keys: Vec<(String, usize)> = Vec::new();
    for r in rows {
        let k = (r.method.clone(), r.faces);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(method, faces)| {
            let sel: Vec<&Row> = rows
                .iter()
                .filter(|r| r.method == method && r.faces == faces)
                .collect();
            let n = sel.len() as f64;
            let mut mean_abs_error = [0.0; 6];
            for r in &sel {
                for (m, x) in mean_abs_error.iter_mut().zip(r.ratios()) {
                    *m += (x - 1.0).abs() / n;
                }
            }
            Summary {
                grains: sel.len(),
                descriptor_error: sel.iter().map(|r| r.descriptor_error()).sum::<f64>() / n,
                mean_hausdorff: sel.iter().map(|r| r.hausdorff).sum::<f64>() / n,
                method,
                faces,
                mean_abs_error,
            }
        })
        .collect()
}

/// The method with the lowest mean descriptor error at each face count.
pub fn best_by_faces(summaries: &[Summary]) -> Vec<(usize, String)> {
    let mut faces: Vec<usize> = summaries.iter().map(|s| s.faces).collect();
    faces.sort_unstable();
    faces.dedup();
    faces
        .into_iter()
        .filter_map(|f| {
            summaries
                .iter()
                .filter(|s| s.faces == f)
                .min_by(|a, b| a.descriptor_error.total_cmp(&b.descriptor_error))
                .map(|s| (f, s.method.clone()))
        })
        .collect()
}

/// The methods of the simplification comparison as grainkit runs them: quadric edge collapse (with and without
/// grainkit's fit) and SH methods 2 and 3.
pub fn standard_methods() -> Vec<Method> {
    vec![
        Method {
            name: "grainkit-qec".into(),
            simplifier: Simplifier::Decimate(DecimateOptions::default()),
        },
        Method {
            name: "grainkit-qec-nofit".into(),
            simplifier: Simplifier::Decimate(DecimateOptions {
                fit_iterations: 0,
                ..DecimateOptions::quality(0)
            }),
        },
        Method {
            name: "sh-method2-grid".into(),
            simplifier: Simplifier::Parametric(ParametricMethod::Grid),
        },
        Method {
            name: "sh-method3-equal-arc".into(),
            simplifier: Simplifier::Parametric(ParametricMethod::EqualArc),
        },
    ]
}
