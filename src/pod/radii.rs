//! Radii of a grain along directions of its principal frame: rays from the centroid (the
//! centre of mass of the closed surface) along R ᵀu, R the principal axes (rows), cast against
//! the mesh with a BVH. A ray with several hits means the grain is not star-shaped there: the
//! outermost hit is kept and the ray counted.

use crate::error::{GkError, Result};
use crate::geometry::bvh::Bvh;
use crate::geometry::mass::mass_properties;
use crate::mesh::{bbox_diagonal, Point3, TriMesh};
use rayon::prelude::*;

/// Radii of one grain and how well the rays behaved.
#[derive(Clone, Debug, PartialEq)]
pub struct RadialSample {
    pub radii: Vec<f64>,
    /// Rays with more than one distinct hit (non-star-shaped directions).
    pub multi_hit_rays: usize,
    pub centroid: Point3,
    /// Principal axes (rows) of the frame the directions are expressed in.
    pub frame: [Point3; 3],
}

/// Radii along `directions` (unit vectors of the principal frame) of a closed mesh, about its
/// centroid and in its principal frame (docs/design.md §2 sign convention).
pub fn principal_radii(mesh: &TriMesh, directions: &[Point3]) -> Result<RadialSample> {
    let mp = mass_properties(mesh)?;
    radii_along(mesh, mp.centroid, mp.principal_axes, directions)
}

/// The directions a radius is taken along: at most [`crate::limits::MAX_DIRECTIONS`], each a
/// finite unit vector (to 1e-6): a ray of another length would scale its radius.
pub fn check_directions(directions: &[Point3]) -> Result<()> {
    if directions.len() > crate::limits::MAX_DIRECTIONS {
        return Err(GkError::InvalidArgument(format!(
            "{} directions exceed grainkit's limit of {}",
            directions.len(),
            crate::limits::MAX_DIRECTIONS
        )));
    }
    if let Some((i, u)) = directions.iter().enumerate().find(|(_, u)| {
        let l = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        l.is_nan() || (l - 1.0).abs() >= 1e-6
    }) {
        return Err(GkError::InvalidArgument(format!(
            "directions must be finite unit vectors: direction {i} is {u:?}"
        )));
    }
    Ok(())
}

/// Radii along `directions` given in the frame `frame` (rows: its axes in world coordinates)
/// about `center`.
pub fn radii_along(
    mesh: &TriMesh,
    center: Point3,
    frame: [Point3; 3],
    directions: &[Point3],
) -> Result<RadialSample> {
    check_directions(directions)?;
    let bvh = Bvh::new(mesh);
    let merge = 1e-9 * bbox_diagonal(mesh.vertices()).max(f64::MIN_POSITIVE);
    let per: Vec<Option<(f64, bool)>> = directions
        .par_iter()
        .with_min_len(64)
        .map(|u| {
            let w = [0, 1, 2].map(|k| frame[0][k] * u[0] + frame[1][k] * u[1] + frame[2][k] * u[2]);
            let hits = bvh.ray_hits(center, w, merge);
            hits.last().map(|&t| (t, hits.len() > 1))
        })
        .collect();
    if let Some(i) = per.iter().position(|x| x.is_none()) {
        return Err(GkError::Numerical(format!(
            "the ray along direction {i} from {center:?} hits nothing: is the centre inside the mesh?"
        )));
    }
    let radii = per.iter().map(|x| x.expect("checked").0).collect();
    let multi_hit_rays = per.iter().filter(|x| x.expect("checked").1).count();
    Ok(RadialSample {
        radii,
        multi_hit_rays,
        centroid: center,
        frame,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::cuboid;

    #[test]
    fn directions_must_be_unit_vectors() {
        let cube = cuboid(2.0, 2.0, 2.0);
        let r = principal_radii(&cube, &[[0.0, 0.0, 1.0]]).unwrap();
        assert!((r.radii[0] - 1.0).abs() < 1e-9, "{:?}", r.radii);
        for bad in [[0.0, 0.0, 2.0], [f64::NAN, 0.0, 1.0], [0.0; 3]] {
            let e = principal_radii(&cube, &[[1.0, 0.0, 0.0], bad]).unwrap_err();
            assert!(
                matches!(e, GkError::InvalidArgument(ref m) if m.contains("direction 1")),
                "{e}"
            );
        }
    }
}
