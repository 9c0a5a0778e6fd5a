//! Mesh repair: weld duplicate vertices, drop faces with repeated indices or zero area, drop
//! repeated faces, remove unreferenced vertices, orient every component consistently and flip
//! wholly inverted closed components. Each step is counted in a [`RepairResult`]; what cannot
//! be repaired (holes, non-manifold edges, non-orientable components) is left and reported.

use super::topology::{consistent_orientation, EdgeTable};
use super::validate::{component_volumes, topology};
use super::weld::{weld_map, DEFAULT_WELD_TOLERANCE};
use super::TriMesh;
use crate::kernel::predicates::collinear;

/// Which repairs to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepairOptions {
    /// Weld tolerance relative to the bounding-box diagonal (0: exact duplicates only; a
    /// negative value disables welding).
    pub weld_tolerance: f64,
    pub drop_degenerate: bool,
    pub drop_duplicate_faces: bool,
    pub remove_unreferenced: bool,
    /// Make each orientable component consistent and flip closed components of negative volume.
    pub orient: bool,
}

impl RepairOptions {
    /// Rejects a NaN weld tolerance (neither a tolerance nor "no welding").
    pub fn check(&self) -> crate::error::Result<()> {
        if self.weld_tolerance.is_nan() {
            return Err(crate::error::GkError::InvalidArgument(
                "weld_tolerance is NaN".into(),
            ));
        }
        Ok(())
    }
}

impl Default for RepairOptions {
    fn default() -> Self {
        RepairOptions {
            weld_tolerance: DEFAULT_WELD_TOLERANCE,
            drop_degenerate: true,
            drop_duplicate_faces: true,
            remove_unreferenced: true,
            orient: true,
        }
    }
}

/// What [`repair`] changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RepairResult {
    pub welded_vertices: usize,
    pub dropped_repeated_index_faces: usize,
    pub dropped_zero_area_faces: usize,
    pub dropped_duplicate_faces: usize,
    pub removed_unreferenced_vertices: usize,
    /// Faces reversed to make their component consistently oriented.
    pub reoriented_faces: usize,
    /// Closed components reversed because their volume was negative.
    pub flipped_components: usize,
    /// True when some component could not be oriented (non-orientable).
    pub non_orientable: bool,
}

impl RepairResult {
    /// True when nothing was changed.
    pub fn is_noop(&self) -> bool {
        self.welded_vertices
            + self.dropped_repeated_index_faces
            + self.dropped_zero_area_faces
            + self.dropped_duplicate_faces
            + self.removed_unreferenced_vertices
            + self.reoriented_faces
            + self.flipped_components
            == 0
    }
}

/// Repairs `mesh` as `options` say and returns the new mesh with a summary of the changes.
pub fn repair(mesh: &TriMesh, options: &RepairOptions) -> (TriMesh, RepairResult) {
    let mut s = RepairResult::default();
    let (mut vertices, mut faces) = mesh.clone().into_parts();

    if options.weld_tolerance >= 0.0 {
        let map = weld_map(&vertices, options.weld_tolerance);
        s.welded_vertices = map
            .iter()
            .enumerate()
            .filter(|&(i, &m)| m as usize != i)
            .count();
        for t in faces.iter_mut() {
            *t = t.map(|v| map[v as usize]);
        }
    }
    if options.drop_degenerate {
        let before = faces.len();
        faces.retain(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0]);
        s.dropped_repeated_index_faces = before - faces.len();
        let before = faces.len();
        faces.retain(|t| {
            !collinear(
                vertices[t[0] as usize],
                vertices[t[1] as usize],
                vertices[t[2] as usize],
            )
        });
        s.dropped_zero_area_faces = before - faces.len();
    }
    if options.drop_duplicate_faces {
        let mut seen = std::collections::HashSet::with_capacity(faces.len());
        let before = faces.len();
        faces.retain(|t| {
            let mut k = *t;
            k.sort_unstable();
            seen.insert(k)
        });
        s.dropped_duplicate_faces = before - faces.len();
    }
    if options.remove_unreferenced {
        // Compact in vertex order, so a mesh without unreferenced vertices is unchanged.
        let mut used = vec![false; vertices.len()];
        for t in &faces {
            for &v in t {
                used[v as usize] = true;
            }
        }
        let mut new_index = vec![u32::MAX; vertices.len()];
        let mut kept = Vec::with_capacity(vertices.len());
        for (i, p) in vertices.iter().enumerate() {
            if used[i] {
                new_index[i] = kept.len() as u32;
                kept.push(*p);
            }
        }
        for t in faces.iter_mut() {
            *t = t.map(|v| new_index[v as usize]);
        }
        s.removed_unreferenced_vertices = vertices.len() - kept.len();
        vertices = kept;
    }
    let mut out = TriMesh::new(vertices, faces).expect("repair keeps indices in range");
    if options.orient {
        let edges = EdgeTable::new(&out);
        match consistent_orientation(&out, &edges) {
            Some(flip) => {
                s.reoriented_faces = flip.iter().filter(|&&f| f).count();
                out = apply_flips(out, &flip);
            }
            None => s.non_orientable = true,
        }
        let topo = topology(&out);
        if !s.non_orientable && topo.non_manifold_edges == 0 && topo.inconsistent_edges == 0 {
            // Flip closed components of negative volume. A component is closed when none of
            // its edges is a boundary edge.
            let mut open = vec![false; topo.components];
            for e in 0..topo.edges.len() {
                let u = topo.edges.uses_of(e);
                if u.len() == 1 {
                    open[topo.component_of_face[u[0].face as usize] as usize] = true;
                }
            }
            let vols = component_volumes(&out, &topo.component_of_face, topo.components);
            let inverted: Vec<bool> = (0..topo.components)
                .map(|c| !open[c] && vols[c] < 0.0)
                .collect();
            s.flipped_components = inverted.iter().filter(|&&b| b).count();
            if s.flipped_components > 0 {
                let flip: Vec<bool> = topo
                    .component_of_face
                    .iter()
                    .map(|&c| inverted[c as usize])
                    .collect();
                out = apply_flips(out, &flip);
            }
        }
    }
    (out, s)
}

fn apply_flips(mesh: TriMesh, flip: &[bool]) -> TriMesh {
    let (v, mut f) = mesh.into_parts();
    for (t, &fl) in f.iter_mut().zip(flip) {
        if fl {
            t.swap(1, 2);
        }
    }
    TriMesh::new(v, f).expect("flipping keeps indices")
}
