//! Faces and edges of a grain (Ouhbi et al. 2017, §3.3.2): DBSCAN (Ester et al. 1996) over the k-NN
//! graph, where two neighbouring points are linked when their normals satisfy
//! ‖n_i − n_j‖ ≤ ε (eq. 16, ε = 0.116 by default). A point with at least `min_points` linked
//! points (itself included) is a core point; clusters grow from core points through links.
//! Points are then classified: large faces (clusters of more than `large_face_points`
//! points), small faces (other clusters), edges (unclustered points with surface variation
//! above `edge_sigma`) and the rest.

use super::local::LocalFeatures;
use crate::kernel::vector::{norm, sub};

/// Parameters of the face detection (defaults: Ouhbi et al.'s values; min_points as
/// scikit-learn's DBSCAN default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceOptions {
    pub epsilon: f64,
    pub min_points: usize,
    pub large_face_points: usize,
    pub edge_sigma: f64,
}

impl Default for FaceOptions {
    fn default() -> Self {
        FaceOptions {
            epsilon: 0.116,
            min_points: 5,
            large_face_points: 50,
            edge_sigma: 0.05,
        }
    }
}

/// The class of each point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum PointClass {
    LargeFace = 0,
    SmallFace = 1,
    Edge = 2,
    Rest = 3,
}

/// Clusters and classes of the points, and per-grain summaries.
#[derive(Clone, Debug, PartialEq)]
pub struct FaceAnalysis {
    /// Cluster label per point (−1: unclustered), clusters numbered by first point.
    pub labels: Vec<i32>,
    pub classes: Vec<PointClass>,
    pub clusters: usize,
    pub large_faces: usize,
    /// ζ_LF: fraction of the points in large faces.
    pub zeta_lf: f64,
    /// Surface variation of the points on large faces and on edges (for their distributions).
    pub sigma_faces: Vec<f64>,
    pub sigma_edges: Vec<f64>,
}

/// Runs DBSCAN on the linked k-NN graph and classifies the points.
pub fn detect_faces(features: &LocalFeatures, opts: &FaceOptions) -> FaceAnalysis {
    let n = features.normals.len();
    // Symmetrised k-NN graph restricted to links with close normals.
    let mut links: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (i, nb) in features.neighbors.iter().enumerate() {
        for &j in nb {
            let j = j as usize;
            if j != i && norm(sub(features.normals[i], features.normals[j])) <= opts.epsilon {
                links[i].push(j as u32);
                links[j].push(i as u32);
            }
        }
    }
    for l in links.iter_mut() {
        l.sort_unstable();
        l.dedup();
    }
    let core: Vec<bool> = links
        .iter()
        .map(|l| l.len() + 1 >= opts.min_points)
        .collect();
    let mut labels = vec![-1i32; n];
    let mut clusters = 0i32;
    let mut stack = Vec::new();
    for s in 0..n {
        if labels[s] >= 0 || !core[s] {
            continue;
        }
        labels[s] = clusters;
        stack.push(s);
        while let Some(i) = stack.pop() {
            if !core[i] {
                continue; // border points join but do not expand
            }
            for &j in &links[i] {
                let j = j as usize;
                if labels[j] < 0 {
                    labels[j] = clusters;
                    stack.push(j);
                }
            }
        }
        clusters += 1;
    }
    let mut sizes = vec![0usize; clusters as usize];
    for &l in &labels {
        if l >= 0 {
            sizes[l as usize] += 1;
        }
    }
    let classes: Vec<PointClass> = (0..n)
        .map(|i| match labels[i] {
            l if l >= 0 && sizes[l as usize] > opts.large_face_points => PointClass::LargeFace,
            l if l >= 0 => PointClass::SmallFace,
            _ if features.surface_variation[i] > opts.edge_sigma => PointClass::Edge,
            _ => PointClass::Rest,
        })
        .collect();
    let in_large = classes
        .iter()
        .filter(|&&c| c == PointClass::LargeFace)
        .count();
    let pick = |c: PointClass| {
        (0..n)
            .filter(|&i| classes[i] == c)
            .map(|i| features.surface_variation[i])
            .collect()
    };
    FaceAnalysis {
        large_faces: sizes
            .iter()
            .filter(|&&s| s > opts.large_face_points)
            .count(),
        zeta_lf: if n > 0 {
            in_large as f64 / n as f64
        } else {
            0.0
        },
        sigma_faces: pick(PointClass::LargeFace),
        sigma_edges: pick(PointClass::Edge),
        labels,
        classes,
        clusters: clusters as usize,
    }
}

/// ε selection in the spirit of Ouhbi et al.'s HDBSCAN step: run the detection for every ε of
/// `candidates` (ascending) and return the ε at the middle of the longest run of consecutive
/// candidates giving the same number of large faces (the most stable cluster set), with that
/// count. Ties go to the run with more large faces, then to the smaller ε.
pub fn select_epsilon(
    features: &LocalFeatures,
    candidates: &[f64],
    opts: &FaceOptions,
) -> Option<(f64, usize)> {
    let counts: Vec<usize> = candidates
        .iter()
        .map(|&e| {
            detect_faces(
                features,
                &FaceOptions {
                    epsilon: e,
                    ..*opts
                },
            )
            .large_faces
        })
        .collect();
    let mut best: Option<(usize, usize, usize)> = None; // (run length, count, start)
    let mut start = 0;
    for i in 1..=counts.len() {
        if i == counts.len() || counts[i] != counts[start] {
            let cand = (i - start, counts[start], start);
            let better = match best {
                None => true,
                Some((len, c, _)) => cand.0 > len || (cand.0 == len && cand.1 > c),
            };
            if better {
                best = Some(cand);
            }
            start = i;
        }
    }
    best.map(|(len, c, s)| (candidates[s + (len - 1) / 2], c))
}
