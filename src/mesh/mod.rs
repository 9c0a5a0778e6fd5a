//! Triangle meshes and point clouds: the data every other layer works on.
//!
//! A [`TriMesh`] holds f64 vertex positions and u32 triangles; a closed mesh is oriented
//! counter-clockwise seen from outside (outward normals, positive signed volume). Construction
//! checks only what every consumer relies on (finite coordinates, indices in range); the
//! topological properties (closed, manifold, oriented) are measured by [`validate`] and
//! established, where possible, by [`repair`].

pub mod halfedge;
pub mod io;
pub mod primitives;
pub mod repair;
pub mod topology;
pub mod validate;
pub mod weld;

use crate::error::{GkError, Result};

/// A point in 3D.
pub type Point3 = [f64; 3];

/// A triangle mesh: vertices and counter-clockwise (outward) triangles indexing them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point3>,
    faces: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Builds a mesh, rejecting non-finite coordinates, out-of-range face indices and more
    /// than `u32::MAX` vertices. Faces with repeated indices are kept (a [`validate`] report
    /// counts them) so that readers never lose data silently.
    pub fn new(vertices: Vec<Point3>, faces: Vec<[u32; 3]>) -> Result<Self> {
        check_finite(&vertices, "vertex")?;
        crate::limits::check("vertices", vertices.len(), crate::limits::MAX_VERTICES)?;
        crate::limits::check("faces", faces.len(), crate::limits::MAX_FACES)?;
        let n = vertices.len() as u32;
        if let Some((i, f)) = faces
            .iter()
            .enumerate()
            .find(|(_, f)| f.iter().any(|&v| v >= n))
        {
            return Err(GkError::InvalidArgument(format!(
                "face {i} = {f:?} refers to a vertex out of range (mesh has {n} vertices)"
            )));
        }
        Ok(TriMesh { vertices, faces })
    }

    /// Builds a mesh from flat arrays: `xyz` holds 3 coordinates per vertex, `tri` 3 indices
    /// per face (the layout of the C ABI).
    pub fn from_flat(xyz: &[f64], tri: &[u32]) -> Result<Self> {
        if xyz.len() % 3 != 0 || tri.len() % 3 != 0 {
            return Err(GkError::InvalidArgument(format!(
                "flat arrays must hold multiples of 3 values (got {} coordinates, {} indices)",
                xyz.len(),
                tri.len()
            )));
        }
        let v = xyz.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let f = tri.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        TriMesh::new(v, f)
    }

    pub fn vertices(&self) -> &[Point3] {
        &self.vertices
    }

    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    pub fn vertex_count(&self) -> usize {
        self.vertices.len()
    }

    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Takes the mesh apart into its vertex and face arrays.
    pub fn into_parts(self) -> (Vec<Point3>, Vec<[u32; 3]>) {
        (self.vertices, self.faces)
    }

    /// The three corner positions of face `f`.
    #[inline]
    pub fn triangle(&self, f: usize) -> [Point3; 3] {
        let [a, b, c] = self.faces[f];
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Axis-aligned bounding box `(min, max)`; `None` for a mesh without vertices.
    pub fn bounding_box(&self) -> Option<(Point3, Point3)> {
        bounding_box(&self.vertices)
    }

    /// The same mesh with every face reversed (inward becomes outward).
    pub fn flipped(&self) -> TriMesh {
        TriMesh {
            vertices: self.vertices.clone(),
            faces: self.faces.iter().map(|&[a, b, c]| [a, c, b]).collect(),
        }
    }
}

/// An unstructured set of points, e.g. a scan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PointCloud {
    points: Vec<Point3>,
}

impl PointCloud {
    /// Builds a cloud, rejecting non-finite coordinates.
    pub fn new(points: Vec<Point3>) -> Result<Self> {
        check_finite(&points, "point")?;
        crate::limits::check("points", points.len(), crate::limits::MAX_VERTICES)?;
        Ok(PointCloud { points })
    }

    /// Builds a cloud from 3 coordinates per point.
    pub fn from_flat(xyz: &[f64]) -> Result<Self> {
        if xyz.len() % 3 != 0 {
            return Err(GkError::InvalidArgument(format!(
                "flat point array must hold a multiple of 3 values (got {})",
                xyz.len()
            )));
        }
        PointCloud::new(xyz.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
    }

    pub fn points(&self) -> &[Point3] {
        &self.points
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    pub fn into_points(self) -> Vec<Point3> {
        self.points
    }

    pub fn bounding_box(&self) -> Option<(Point3, Point3)> {
        bounding_box(&self.points)
    }
}

/// Every coordinate finite and within [`crate::limits::MAX_COORDINATE`].
pub(crate) fn check_finite(points: &[Point3], what: &str) -> Result<()> {
    match points.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
        Some(i) => Err(GkError::InvalidArgument(format!(
            "{what} {i} has a non-finite coordinate {:?}",
            points[i]
        ))),
        None => {
            let (min, max) = (crate::limits::MIN_COORDINATE, crate::limits::MAX_COORDINATE);
            let outside = |c: f64| c.abs() > max || (c != 0.0 && c.abs() < min);
            match points.iter().position(|p| p.iter().any(|&c| outside(c))) {
                Some(i) => Err(GkError::InvalidArgument(format!(
                    "{what} {i} = {:?} is outside grainkit's coordinate range (0 or {min:e} to \
                     {max:e} in magnitude; beyond it volumes and exact predicates over- or \
                     underflow)",
                    points[i]
                ))),
                None => Ok(()),
            }
        }
    }
}

/// Axis-aligned bounding box of a point set.
pub fn bounding_box(points: &[Point3]) -> Option<(Point3, Point3)> {
    let first = *points.first()?;
    Some(points.iter().fold((first, first), |(mut lo, mut hi), p| {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
        (lo, hi)
    }))
}

/// Length of the bounding-box diagonal (0 for fewer than two distinct points).
pub fn bbox_diagonal(points: &[Point3]) -> f64 {
    bounding_box(points).map_or(0.0, |(lo, hi)| {
        ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt()
    })
}
