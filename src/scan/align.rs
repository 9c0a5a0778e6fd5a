//! A grain moved to its principal frame: centre of mass at the origin and the principal axes
//! of inertia as x, y, z (ascending moments, so x is the long axis; signs by docs/design.md §2:
//! positive third moment along x and y, z = x × y). The centre of mass and the inertia come
//! from the closed surface (divergence theorem, [`crate::geometry::mass`]), never from a point
//! average.

use crate::error::Result;
use crate::geometry::mass::{mass_properties, MassProperties};
use crate::kernel::vector::{dot, sub};
use crate::mesh::{Point3, TriMesh};

/// x' = R (x − c) for every vertex, R the principal axes (rows).
pub fn to_frame(mesh: &TriMesh, centre: Point3, axes: &[Point3; 3]) -> Result<TriMesh> {
    let v = mesh
        .vertices()
        .iter()
        .map(|&p| {
            let d = sub(p, centre);
            [dot(axes[0], d), dot(axes[1], d), dot(axes[2], d)]
        })
        .collect();
    TriMesh::new(v, mesh.faces().to_vec())
}

/// The mesh in its principal frame, with the mass properties (in the input's frame) used.
pub fn to_principal_frame(mesh: &TriMesh) -> Result<(TriMesh, MassProperties)> {
    let mp = mass_properties(mesh)?;
    Ok((to_frame(mesh, mp.centroid, &mp.principal_axes)?, mp))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::cuboid;

    #[test]
    fn rotated_box_lands_on_the_axes() {
        // A 6 × 4 × 2 box rotated by 30° about z and moved: back to the axes, long side on x.
        let b = cuboid(6.0, 4.0, 2.0);
        let (s, c) = (0.5f64, 3f64.sqrt() / 2.0);
        let moved = TriMesh::new(
            b.vertices()
                .iter()
                .map(|p| [p[0] - 3.0, p[1] - 2.0, p[2] - 1.0])
                .map(|p| {
                    [
                        c * p[0] - s * p[1] + 10.0,
                        s * p[0] + c * p[1] - 4.0,
                        p[2] + 7.0,
                    ]
                })
                .collect(),
            b.faces().to_vec(),
        )
        .unwrap();
        let (a, mp) = to_principal_frame(&moved).unwrap();
        assert!((mp.centroid[0] - 10.0).abs() < 1e-12);
        let (lo, hi) = a.bounding_box().unwrap();
        for (k, half) in [3.0, 2.0, 1.0].into_iter().enumerate() {
            assert!(
                (hi[k] - half).abs() < 1e-9 && (lo[k] + half).abs() < 1e-9,
                "{lo:?} {hi:?}"
            );
        }
        let m = mass_properties(&a).unwrap();
        assert!(m.centroid.iter().all(|x| x.abs() < 1e-12));
        assert!(m.inertia[0][1].abs() < 1e-9 && m.inertia[1][2].abs() < 1e-9);
    }
}
