//! Mesh validation: everything a consumer needs to know before trusting a mesh, gathered in a
//! [`MeshCheck`], and the [`require_closed_oriented`] gate of every computation that needs a
//! closed, outward-oriented 2-manifold (mass properties, descriptors, DEM bodies).

use super::halfedge::{closed_manifold_check, components, VertexStar};
use super::topology::{
    consistent_orientation, face_components, non_manifold_vertex_count, EdgeTable,
};
use super::weld::{weld_map, DEFAULT_WELD_TOLERANCE};
use super::TriMesh;
use crate::error::{GkError, Result};
use crate::kernel::predicates::collinear;
use crate::kernel::vector::{cross, dot};

/// What [`report`] finds in a mesh. Counts are of faces, edges or vertices as named.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MeshCheck {
    pub vertices: usize,
    pub faces: usize,
    /// Undirected edges of the faces that have three distinct indices.
    pub edges: usize,
    /// Vertices used by no face.
    pub unreferenced_vertices: usize,
    /// Vertices within the weld tolerance of a lower-indexed vertex.
    pub duplicate_vertices: usize,
    /// Faces with a repeated vertex index.
    pub repeated_index_faces: usize,
    /// Faces with three distinct indices but (exactly) collinear corners: zero area.
    pub zero_area_faces: usize,
    /// Faces using the same three vertices as a lower-indexed face (either orientation).
    pub duplicate_faces: usize,
    /// Edges used by exactly one face.
    pub boundary_edges: usize,
    /// Edges used by more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose faces do not form one umbrella.
    pub non_manifold_vertices: usize,
    /// Manifold edges whose two faces traverse them in the same direction.
    pub inconsistent_edges: usize,
    /// Face components connected through edges.
    pub components: usize,
    /// V − E + F over referenced vertices.
    pub euler_characteristic: i64,
    /// No boundary and no non-manifold edge.
    pub closed: bool,
    /// Every edge has at most two faces, every vertex one umbrella, no repeated indices.
    pub manifold: bool,
    /// Manifold and every manifold edge is traversed once in each direction.
    pub oriented: bool,
    /// A consistent orientation exists (false for a Möbius band).
    pub orientable: bool,
    /// Total genus Σ g_i of a closed orientable manifold, from χ = 2C − 2g.
    pub genus: Option<u64>,
    /// Σ of signed tetrahedron volumes from the origin (the volume when closed and oriented;
    /// not serialized: the mass properties carry the volume).
    #[cfg_attr(feature = "serde", serde(skip))]
    pub signed_volume: f64,
    /// Components with negative signed volume (meaningful when closed and oriented).
    pub inverted_components: usize,
}

impl MeshCheck {
    /// True when the mesh is a closed, consistently and outwardly oriented 2-manifold.
    pub fn is_closed_oriented_manifold(&self) -> bool {
        self.closed && self.manifold && self.oriented && self.inverted_components == 0
    }
}

/// The facts about a mesh that [`require_closed_oriented`] needs, computed without the
/// geometric (weld, zero-area) passes.
pub(crate) struct Topology {
    pub edges: EdgeTable,
    pub repeated_index_faces: usize,
    pub boundary_edges: usize,
    pub non_manifold_edges: usize,
    pub non_manifold_vertices: usize,
    pub inconsistent_edges: usize,
    pub component_of_face: Vec<u32>,
    pub components: usize,
}

pub(crate) fn topology(mesh: &TriMesh) -> Topology {
    let edges = EdgeTable::new(mesh);
    let repeated_index_faces = mesh
        .faces()
        .iter()
        .filter(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
        .count();
    let (mut boundary, mut nonman, mut inconsistent) = (0, 0, 0);
    for e in 0..edges.len() {
        let u = edges.uses_of(e);
        match u.len() {
            1 => boundary += 1,
            2 => {
                if u[0].forward == u[1].forward {
                    inconsistent += 1
                }
            }
            _ => nonman += 1,
        }
    }
    let non_manifold_vertices = non_manifold_vertex_count(mesh, &edges);
    let (component_of_face, components) = face_components(mesh, &edges);
    Topology {
        edges,
        repeated_index_faces,
        boundary_edges: boundary,
        non_manifold_edges: nonman,
        non_manifold_vertices,
        inconsistent_edges: inconsistent,
        component_of_face,
        components,
    }
}

/// Signed volume of each component (tetrahedra from the origin, referenced to the first
/// vertex of the mesh to limit cancellation).
pub(crate) fn component_volumes(mesh: &TriMesh, component_of_face: &[u32], n: usize) -> Vec<f64> {
    let mut vol = vec![0.0; n];
    let o = mesh.vertices().first().copied().unwrap_or([0.0; 3]);
    for (f, &c) in component_of_face.iter().enumerate() {
        let [a, b, cc] = mesh.triangle(f);
        let (a, b, cc) = (
            crate::kernel::vector::sub(a, o),
            crate::kernel::vector::sub(b, o),
            crate::kernel::vector::sub(cc, o),
        );
        vol[c as usize] += dot(a, cross(b, cc)) / 6.0;
    }
    vol
}

/// Full validation of a mesh with the default relative weld tolerance.
pub fn report(mesh: &TriMesh) -> MeshCheck {
    report_with_tolerance(mesh, DEFAULT_WELD_TOLERANCE)
}

/// Full validation; `weld_tolerance` is relative to the bounding-box diagonal.
pub fn report_with_tolerance(mesh: &TriMesh, weld_tolerance: f64) -> MeshCheck {
    let topo = topology(mesh);
    let nv = mesh.vertex_count();
    let mut referenced = vec![false; nv];
    for t in mesh.faces() {
        for &v in t {
            referenced[v as usize] = true;
        }
    }
    let referenced_count = referenced.iter().filter(|&&r| r).count();
    let map = weld_map(mesh.vertices(), weld_tolerance);
    let duplicate_vertices = map
        .iter()
        .enumerate()
        .filter(|&(i, &m)| m as usize != i)
        .count();
    let zero_area_faces = mesh
        .faces()
        .iter()
        .enumerate()
        .filter(|(f, t)| {
            t[0] != t[1] && t[1] != t[2] && t[2] != t[0] && {
                let [a, b, c] = mesh.triangle(*f);
                collinear(a, b, c)
            }
        })
        .count();
    let mut keys: Vec<[u32; 3]> = mesh
        .faces()
        .iter()
        .map(|t| {
            let mut k = *t;
            k.sort_unstable();
            k
        })
        .collect();
    keys.sort_unstable();
    let duplicate_faces = keys.windows(2).filter(|w| w[0] == w[1]).count();

    let closed = mesh.face_count() > 0 && topo.boundary_edges == 0 && topo.non_manifold_edges == 0;
    let manifold = topo.non_manifold_edges == 0
        && topo.non_manifold_vertices == 0
        && topo.repeated_index_faces == 0;
    let oriented = manifold && topo.inconsistent_edges == 0;
    let orientable = consistent_orientation(mesh, &topo.edges).is_some();
    let chi = referenced_count as i64 - topo.edges.len() as i64 + mesh.face_count() as i64;
    let genus = (closed && manifold && orientable && (2 * topo.components as i64 - chi) >= 0)
        .then(|| ((2 * topo.components as i64 - chi) / 2) as u64);
    let vols = component_volumes(mesh, &topo.component_of_face, topo.components);
    MeshCheck {
        vertices: nv,
        faces: mesh.face_count(),
        edges: topo.edges.len(),
        unreferenced_vertices: nv - referenced_count,
        duplicate_vertices,
        repeated_index_faces: topo.repeated_index_faces,
        zero_area_faces,
        duplicate_faces,
        boundary_edges: topo.boundary_edges,
        non_manifold_edges: topo.non_manifold_edges,
        non_manifold_vertices: topo.non_manifold_vertices,
        inconsistent_edges: topo.inconsistent_edges,
        components: topo.components,
        euler_characteristic: chi,
        closed,
        manifold,
        oriented,
        orientable,
        genus,
        signed_volume: vols.iter().sum(),
        inverted_components: vols.iter().filter(|&&v| v < 0.0).count(),
    }
}

/// Checks that `mesh` is a non-empty, closed, consistently oriented 2-manifold whose every
/// component has positive volume; otherwise a [`GkError::InvalidMesh`] that says what is
/// wrong and suggests `repair`. Nothing is modified.
pub fn require_closed_oriented(mesh: &TriMesh) -> Result<()> {
    if mesh.face_count() == 0 {
        return Err(GkError::InvalidMesh("mesh has no faces".into()));
    }
    let star = VertexStar::new(mesh);
    let t = closed_manifold_check(mesh, &star);
    let mut problems = Vec::new();
    if t.repeated_index_faces > 0 {
        problems.push(format!(
            "{} faces with a repeated vertex index",
            t.repeated_index_faces
        ));
    }
    if t.boundary_edges > 0 {
        problems.push(format!("not closed ({} boundary edges)", t.boundary_edges));
    }
    if t.non_manifold_edges > 0 {
        problems.push(format!("{} non-manifold edges", t.non_manifold_edges));
    }
    if t.inconsistent_edges > 0 {
        problems.push(format!(
            "inconsistent orientation ({} edges)",
            t.inconsistent_edges
        ));
    }
    if t.non_manifold_vertices > 0 {
        problems.push(format!("{} non-manifold vertices", t.non_manifold_vertices));
    }
    if problems.is_empty() {
        let (labels, n) = components(mesh, &star);
        let vols = component_volumes(mesh, &labels, n);
        let inverted = vols.iter().filter(|&&v| v <= 0.0).count();
        if inverted > 0 {
            problems.push(format!(
                "{inverted} of {n} components have non-positive volume (inward-facing)"
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(GkError::InvalidMesh(format!(
            "a closed, outward-oriented 2-manifold is required: {}; see `repair`",
            problems.join(", ")
        )))
    }
}
