//! One generated grain through seed 000's meshing chain: α-shape → Loop subdivision →
//! quadric decimation to each target → convex hull, with the Hausdorff error at 100 faces.

use super::*;

/// One generated grain through seed 000's meshing chain.
pub(super) struct Chain {
    pub(super) alpha: TriMesh,
    pub(super) subdivided: TriMesh,
    pub(super) decimated: Vec<(usize, TriMesh)>,
    pub(super) hull: TriMesh,
    /// Symmetric Hausdorff distance of the 100-face mesh to the subdivided one, relative to
    /// the bounding-box diagonal.
    pub(super) hausdorff_100: f64,
    /// Decimation targets not reached exactly: (target, faces reached).
    pub(super) missed: Vec<(usize, usize)>,
}

impl Chain {
    pub(super) fn stages(&self) -> Vec<(String, &TriMesh)> {
        let mut v = vec![
            ("alpha".to_string(), &self.alpha),
            ("loop".to_string(), &self.subdivided),
        ];
        for (f, m) in &self.decimated {
            v.push((format!("decimated_{f}"), m));
        }
        v.push(("hull".to_string(), &self.hull));
        v
    }
}

pub(super) const DECIMATION_TARGETS: [usize; 3] = [1000, 200, 100];

pub(super) fn mesh_chain(generated: &TriMesh) -> Result<Chain, GkError> {
    let dt = Delaunay::new(generated.vertices())?;
    let (_, b) = AlphaShape::new(&dt).grain_boundary()?;
    let alpha = b.mesh;
    let subdivided = loop_subdivide(&alpha, 1)?;
    let mut decimated = Vec::new();
    let mut missed = Vec::new();
    for &f in &DECIMATION_TARGETS {
        let d = decimate(
            &subdivided,
            &DecimateOptions {
                target_faces: f,
                preserve_topology: true,
                ..Default::default()
            },
        )?;
        if !d.reached {
            missed.push((f, d.mesh.face_count()));
        }
        decimated.push((f, d.mesh));
    }
    let last = &decimated[decimated.len() - 1].1;
    let hull = convex_hull(last.vertices())?.mesh;
    let h = hausdorff(last, &subdivided, &Sampling::default())?;
    Ok(Chain {
        alpha,
        subdivided,
        decimated,
        hull,
        hausdorff_100: h.symmetric / h.diagonal,
        missed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grain_the_meshing_chain_fails_on_is_left_out_and_named() {
        let dir = tempfile::tempdir().unwrap();
        let ball = grainkit::mesh::primitives::icosphere(3, 10.0);
        // Coplanar points: no tetrahedron, so no α-shape.
        let flat = TriMesh::new(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
            ],
            vec![[0, 1, 2], [1, 3, 2]],
        )
        .unwrap();
        let (chains, failed) =
            meshing_stage(&[ball.clone(), flat.clone(), ball.clone()], dir.path()).unwrap();
        assert_eq!(chains.len(), 2);
        assert_eq!(failed.len(), 1);
        assert!(failed[0].starts_with("generated grain 1: "), "{failed:?}");
        // Fewer than two meshed grains: an error that says why.
        let Err(e) = meshing_stage(&[ball, flat], dir.path()) else {
            panic!("one meshed grain is not a DEM sample");
        };
        assert!(e.to_string().contains("failed on 1 of 2"), "{e}");
    }
}
