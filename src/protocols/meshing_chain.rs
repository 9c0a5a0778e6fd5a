//! The meshing chain for one grain (Ouhbi et al., "3D particle shape modelling and
//! optimization through proper orthogonal decomposition", Granular Matter 2017, §3): the 3D
//! Delaunay triangulation of its points, the α-shape's closed grain boundary (the smallest α
//! that gives one closed genus-0 surface holding every point), one Loop subdivision, quadric edge collapse to each
//! target face count (topology preserved, as MeshLab's filter with that option), and the
//! convex hull of the last, the DEM polyhedron; with the symmetric Hausdorff distance of the
//! last decimation to the subdivided surface.

use crate::error::{GkError, Result};
use crate::geometry::hull::convex_hull;
use crate::mesh::{Point3, TriMesh};
use crate::meshing::alpha_shape::AlphaShape;
use crate::meshing::decimate::{decimate, DecimateOptions};
use crate::meshing::delaunay::Delaunay;
use crate::meshing::hausdorff::{hausdorff, Sampling};
use crate::meshing::subdivide::loop_subdivide;

/// The decimation targets of the paper's chain (the last is the DEM grain's 100 faces).
pub const DECIMATION_TARGETS: [usize; 3] = [1000, 200, 100];

/// Every stage of the chain for one grain.
#[derive(Clone, Debug)]
pub struct MeshingChain {
    /// The α-shape's grain boundary and the α it took.
    pub alpha: TriMesh,
    pub alpha_value: f64,
    pub subdivided: TriMesh,
    /// Each target and the mesh decimated to it, in the order given.
    pub decimated: Vec<(usize, TriMesh)>,
    pub hull: TriMesh,
    /// Symmetric Hausdorff distance of the last decimated mesh to the subdivided one,
    /// relative to the bounding-box diagonal.
    pub hausdorff_last: f64,
    /// Targets not reached exactly: (target, faces reached).
    pub missed: Vec<(usize, usize)>,
}

impl MeshingChain {
    /// The stages by name (`alpha`, `loop`, `decimated_<faces>`…, `hull`), as files are named.
    pub fn stages(&self) -> Vec<(String, &TriMesh)> {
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

/// The chain on a grain's `points` (a scan, or a generated grain's vertices), decimating to
/// each of `targets` (at least one, each ≥ 4) from the subdivided surface.
pub fn meshing_chain(points: &[Point3], targets: &[usize]) -> Result<MeshingChain> {
    if targets.is_empty() || targets.iter().any(|&f| f < 4) {
        return Err(GkError::InvalidArgument(format!(
            "the meshing chain needs decimation targets of at least 4 faces, not {targets:?}"
        )));
    }
    let dt = Delaunay::new(points)?;
    let (alpha_value, b) = AlphaShape::new(&dt).grain_boundary()?;
    let alpha = b.mesh;
    let subdivided = loop_subdivide(&alpha, 1)?;
    let mut decimated = Vec::with_capacity(targets.len());
    let mut missed = Vec::new();
    for &f in targets {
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
    Ok(MeshingChain {
        alpha,
        alpha_value,
        subdivided,
        decimated,
        hull,
        hausdorff_last: h.symmetric / h.diagonal,
        missed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::icosphere;

    #[test]
    fn a_sphere_goes_through_every_stage() {
        let ball = icosphere(3, 10.0);
        let c = meshing_chain(ball.vertices(), &[200, 100]).unwrap();
        assert_eq!(c.alpha.vertex_count(), ball.vertex_count());
        assert_eq!(c.subdivided.face_count(), 4 * c.alpha.face_count());
        assert_eq!(c.decimated[1].1.face_count(), 100);
        assert!(c.missed.is_empty());
        // The 100-face sphere is convex: its hull has its vertices; close to the surface.
        assert_eq!(c.hull.vertex_count(), c.decimated[1].1.vertex_count());
        assert!(
            c.hausdorff_last > 0.0 && c.hausdorff_last < 0.02,
            "{}",
            c.hausdorff_last
        );
        let names: Vec<String> = c.stages().into_iter().map(|(n, _)| n).collect();
        assert_eq!(
            names,
            ["alpha", "loop", "decimated_200", "decimated_100", "hull"]
        );
        assert!(meshing_chain(ball.vertices(), &[]).is_err());
        assert!(meshing_chain(ball.vertices(), &[3]).is_err());
        // Coplanar points: no tetrahedron, no α-shape.
        let flat = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ];
        assert!(meshing_chain(&flat, &[100]).is_err());
    }
}
