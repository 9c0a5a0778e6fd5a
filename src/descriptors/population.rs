//! Descriptors of a population of mesh files, and the two-sample Kolmogorov–Smirnov
//! comparison of two populations on every scalar descriptor ([`SCALARS`]): what
//! `grainkit describe`, `grainkit compare` and the pipeline's descriptor stage compute.

use super::stats::ks_2samp;
use super::{describe, DescribeOptions, Descriptors};
use crate::error::{GkError, Result};
use crate::mesh::io::read_mesh;
use crate::mesh::TriMesh;
use rayon::prelude::*;
use std::path::PathBuf;

/// The scalar descriptors compared between populations, in the order of
/// [`Descriptors::scalars`].
pub const SCALARS: [&str; 12] = [
    "volume",
    "area",
    "mean_radius",
    "sphericity",
    "convexity",
    "flatness",
    "elongation",
    "aspect_ratio",
    "obb_ac",
    "obb_bc",
    "large_faces",
    "zeta_lf",
];

impl Descriptors {
    /// The [`SCALARS`] of this grain (the face descriptors None when they were skipped).
    pub fn scalars(&self) -> [Option<f64>; 12] {
        [
            Some(self.volume),
            Some(self.area),
            Some(self.mean_radius),
            Some(self.sphericity),
            Some(self.convexity),
            Some(self.flatness),
            Some(self.elongation),
            Some(self.aspect_ratio),
            Some(self.obb_ac),
            Some(self.obb_bc),
            self.large_faces.map(|n| n as f64),
            self.zeta_lf,
        ]
    }

    /// The scalar descriptor `name` of [`SCALARS`] (None for another name or a skipped one).
    pub fn scalar(&self, name: &str) -> Option<f64> {
        SCALARS
            .iter()
            .position(|s| *s == name)
            .and_then(|i| self.scalars()[i])
    }
}

/// What describing one file gave: its descriptors, or why it could not be described.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DescribedFile {
    pub file: String,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub outcome: Outcome,
}

/// A file's descriptors or its error (serialized as the descriptors' fields or `error`).
// One per file, a few thousand at most: boxing the large variant would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize), serde(untagged))]
pub enum Outcome {
    Described(Descriptors),
    Failed { error: String },
}

impl DescribedFile {
    pub fn descriptors(&self) -> Option<&Descriptors> {
        match &self.outcome {
            Outcome::Described(d) => Some(d),
            Outcome::Failed { .. } => None,
        }
    }

    pub fn error(&self) -> Option<&str> {
        match &self.outcome {
            Outcome::Failed { error } => Some(error),
            Outcome::Described(_) => None,
        }
    }
}

/// Reads and describes every file in parallel, in input order; `done` is called once per
/// file as it finishes (a progress bar). A file that cannot be read or described gets its
/// error, the others are unaffected.
pub fn describe_files(
    files: &[PathBuf],
    options: &DescribeOptions,
    done: &(dyn Fn() + Sync),
) -> Vec<DescribedFile> {
    files
        .par_iter()
        .map(|f| {
            let r = read_mesh(f).and_then(|m| describe(&m, options));
            done();
            DescribedFile {
                file: f.display().to_string(),
                outcome: match r {
                    Ok(d) => Outcome::Described(d),
                    Err(e) => Outcome::Failed {
                        error: e.to_string(),
                    },
                },
            }
        })
        .collect()
}

/// Describes every mesh in parallel, in input order; `done` is called once per mesh. The
/// first mesh that cannot be described is an error naming it (`name(i)`).
pub fn describe_meshes(
    meshes: &[TriMesh],
    options: &DescribeOptions,
    name: &(dyn Fn(usize) -> String + Sync),
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Descriptors>> {
    options.check()?;
    meshes
        .par_iter()
        .enumerate()
        .map(|(i, m)| {
            let d = describe(m, options).map_err(|e| match e {
                GkError::InvalidMesh(m) => GkError::InvalidMesh(format!("{}: {m}", name(i))),
                GkError::Degenerate(m) => GkError::Degenerate(format!("{}: {m}", name(i))),
                e => e,
            });
            done();
            d
        })
        .collect()
}

/// [`ks_table`] of two populations of meshes: each described ([`describe_meshes`], meshes
/// named `a[i]` and `b[i]`), then every scalar descriptor both have compared.
pub fn compare_meshes(
    a: &[TriMesh],
    b: &[TriMesh],
    options: &DescribeOptions,
) -> Result<Vec<KsRow>> {
    let rows = |meshes: &[TriMesh], side: &'static str| -> Result<Vec<DescribedFile>> {
        Ok(
            describe_meshes(meshes, options, &|i| format!("{side}[{i}]"), &|| {})?
                .into_iter()
                .enumerate()
                .map(|(i, d)| DescribedFile {
                    file: format!("{side}[{i}]"),
                    outcome: Outcome::Described(d),
                })
                .collect(),
        )
    };
    ks_table(&rows(a, "a")?, &rows(b, "b")?)
}

/// The values of the scalar descriptor `name` over the described files (failed files and
/// skipped descriptors left out).
pub fn column(rows: &[DescribedFile], name: &str) -> Vec<f64> {
    rows.iter()
        .filter_map(|r| r.descriptors().and_then(|d| d.scalar(name)))
        .collect()
}

/// The two-sample KS test of one descriptor between two populations.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct KsRow {
    #[cfg_attr(feature = "serde", serde(skip))]
    pub descriptor: &'static str,
    #[cfg_attr(feature = "serde", serde(rename = "D"))]
    pub statistic: f64,
    #[cfg_attr(feature = "serde", serde(rename = "p"))]
    pub pvalue: f64,
    /// The values compared on each side.
    pub n_a: usize,
    pub n_b: usize,
}

/// The KS test of every scalar descriptor that both populations have, in [`SCALARS`] order.
pub fn ks_table(a: &[DescribedFile], b: &[DescribedFile]) -> Result<Vec<KsRow>> {
    let mut out = Vec::new();
    for name in SCALARS {
        let (x, y) = (column(a, name), column(b, name));
        if x.is_empty() || y.is_empty() {
            continue;
        }
        let r = ks_2samp(&x, &y)?;
        out.push(KsRow {
            descriptor: name,
            statistic: r.statistic,
            pvalue: r.pvalue,
            n_a: x.len(),
            n_b: y.len(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::cuboid;

    #[test]
    fn separated_populations_differ_and_a_bad_mesh_is_named() {
        let boxes = |s: f64| -> Vec<TriMesh> {
            (0..6)
                .map(|i| cuboid(s + i as f64, 1.0 + 0.1 * i as f64, 0.7))
                .collect()
        };
        let fast = DescribeOptions {
            skip_faces: true,
            ..Default::default()
        };
        let (small, large) = (boxes(1.0), boxes(20.0));
        let rows = compare_meshes(&small, &large, &fast).unwrap();
        let volume = rows.iter().find(|r| r.descriptor == "volume").unwrap();
        // Every small box is smaller than every large one: D = 1, and the exact two-sided
        // p-value of a complete separation of 6 and 6 values is 2 / C(12, 6).
        assert_eq!((volume.statistic, volume.n_a, volume.n_b), (1.0, 6, 6));
        assert!(
            (volume.pvalue - 2.0 / 924.0).abs() < 1e-12,
            "{}",
            volume.pvalue
        );
        let same = compare_meshes(&small, &small, &fast).unwrap();
        assert!(same.iter().all(|r| r.statistic == 0.0 && r.pvalue == 1.0));
        // No faces skipped-out descriptors without values: large_faces is left out.
        assert!(rows.iter().all(|r| r.descriptor != "large_faces"));
        let open = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let mut bad = small.clone();
        bad[3] = open;
        let e = compare_meshes(&small, &bad, &fast).unwrap_err();
        assert!(e.to_string().contains("b[3]"), "{e}");
        let k = DescribeOptions { k: 2, ..fast };
        assert!(matches!(
            compare_meshes(&small, &large, &k),
            Err(GkError::InvalidArgument(_))
        ));
    }
}
