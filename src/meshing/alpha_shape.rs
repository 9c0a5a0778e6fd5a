//! α-shapes of point sets with CGAL's `Alpha_shape_3` semantics in REGULARIZED mode
//! (Edelsbrunner & Mücke 1994): on the Delaunay tetrahedralisation, a cell's α is its
//! squared circumradius; at a given α the cells with α_cell ≤ α are interior and the shape is
//! their union (its pure 3D part); the boundary is the set of facets between an interior and
//! a non-interior cell. `alpha_solid` is the smallest α at which every point is a vertex of an
//! interior cell; the optimal α for n components is the smallest cell α ≥ `alpha_solid` at
//! which the interior cells form at most n facet-connected components (CGAL's
//! `find_optimal_alpha(n)`, by a union-find sweep over the cells in α order). The boundary
//! mesh cuts apart the places where interior cells touch only along an edge or at a vertex
//! ([`super::cell_boundary`]), so it is always a closed manifold; the raw REGULAR facets stay
//! available for comparison with CGAL.
//!
//! For scans of grains (surface samples only) [`AlphaShape::grain_alpha`] fills enclosed
//! voids and picks the smallest α whose solid is one closed, manifold, genus-0 surface. The
//! void is the part of space the outside cannot reach without crossing a simplex of the
//! α-complex: a facet is in the complex at α when its smallest circumsphere is empty and of
//! squared radius ≤ α (Gabriel), or when a cell it bounds is (Edelsbrunner & Mücke 1994,
//! §2). Counting facets, not only cells, matters on flat faces: a planar patch of samples has
//! small Gabriel triangles but only flat tetrahedra of huge circumradius, so a cell-only
//! rule needs an α of the face's own size to close it, and that α also fills the hollows.

use super::cell_boundary::{boundary_facets, boundary_topology, cell_boundary, CellBoundary};
use super::delaunay::Delaunay;
use crate::error::{GkError, Result};
use crate::kernel::vector::{cross, dot, norm, scale, sub};
use crate::mesh::topology::UnionFind;
use crate::mesh::Point3;

/// The α values of a triangulation's finite cells.
#[derive(Clone, Debug)]
pub struct AlphaShape<'a> {
    dt: &'a Delaunay,
    /// Squared circumradius per tetrahedron slot (infinite or dead: +∞).
    alpha: Vec<f64>,
}

/// Rungs of 2^(1/4) the grain-α search may span (2^1024: every normal f64 ratio).
const MAX_RUNGS: i32 = 4096;

/// How the α of a boundary is chosen: one rule for the C ABI (its signed `alpha`) and the
/// command line (`--alpha`, `--optimal`, `--grain`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaChoice {
    /// This squared radius (positive, finite).
    Fixed(f64),
    /// The smallest α with every point on the solid and one component (CGAL's
    /// `find_optimal_alpha(1)`; on a surface scan a thin shell).
    Optimal,
    /// The grain-aware α ([`AlphaShape::grain_alpha`]): voids filled, one closed genus-0
    /// surface.
    Grain,
}

impl AlphaChoice {
    /// The C convention: α > 0 that squared radius, 0 the optimal α, < 0 the grain-aware α;
    /// NaN is an error.
    pub fn from_signed(alpha: f64) -> Result<AlphaChoice> {
        if alpha.is_nan() {
            Err(GkError::InvalidArgument("alpha is NaN".into()))
        } else if alpha > 0.0 {
            Ok(AlphaChoice::Fixed(alpha))
        } else if alpha == 0.0 {
            Ok(AlphaChoice::Optimal)
        } else {
            Ok(AlphaChoice::Grain)
        }
    }
}

/// Squared circumradius of tetrahedron abcd.
pub fn squared_circumradius(a: Point3, b: Point3, c: Point3, d: Point3) -> f64 {
    let (u, v, w) = (sub(b, a), sub(c, a), sub(d, a));
    let det = 2.0 * dot(u, cross(v, w));
    let (uu, vv, ww) = (dot(u, u), dot(v, v), dot(w, w));
    let (vw, wu, uv) = (cross(v, w), cross(w, u), cross(u, v));
    let o = [0, 1, 2].map(|k| (uu * vw[k] + vv * wu[k] + ww * uv[k]) / det);
    let r = norm(o);
    r * r
}

/// Centre and squared radius of the smallest sphere through a, b and c (their circumcircle);
/// a radius of +∞ for collinear points.
pub fn circumcircle(a: Point3, b: Point3, c: Point3) -> (Point3, f64) {
    let (u, v) = (sub(b, a), sub(c, a));
    let n = cross(u, v);
    let nn = dot(n, n);
    if nn == 0.0 {
        return (a, f64::INFINITY);
    }
    let w = sub(scale(v, dot(u, u)), scale(u, dot(v, v)));
    let o = scale(cross(w, n), 0.5 / nn);
    let r2 = dot(o, o);
    if !r2.is_finite() {
        return (a, f64::INFINITY);
    }
    ([a[0] + o[0], a[1] + o[1], a[2] + o[2]], r2)
}

impl<'a> AlphaShape<'a> {
    pub fn new(dt: &'a Delaunay) -> AlphaShape<'a> {
        let (tets, alive) = dt.slots();
        let p = dt.points();
        let alpha = tets
            .iter()
            .zip(alive)
            .map(|(t, &a)| {
                if !a || t.is_infinite() {
                    f64::INFINITY
                } else {
                    let q = t.v.map(|v| p[v.index()]);
                    let r2 = squared_circumradius(q[0], q[1], q[2], q[3]);
                    // A sliver so flat that its radius overflows is still a finite cell.
                    if r2.is_finite() {
                        r2
                    } else {
                        f64::MAX
                    }
                }
            })
            .collect();
        AlphaShape { dt, alpha }
    }

    /// The triangulation's points (the vertices of [`AlphaShape::boundary_facets`]).
    pub fn points(&self) -> &[Point3] {
        self.dt.points()
    }

    /// The distinct cell α values, ascending (the spectrum of the regularized shape).
    pub fn spectrum(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self
            .alpha
            .iter()
            .copied()
            .filter(|a| a.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }

    /// The smallest α at which every point lies on an interior cell.
    pub fn alpha_solid(&self) -> f64 {
        let mut best = vec![f64::INFINITY; self.dt.points().len()];
        let (tets, _) = self.dt.slots();
        for (t, &a) in tets.iter().zip(&self.alpha) {
            if a.is_finite() {
                for &v in &t.v {
                    best[v.index()] = best[v.index()].min(a);
                }
            }
        }
        best.into_iter().fold(0.0, f64::max)
    }

    /// Facet-connected components of the interior cells at `alpha`.
    pub fn solid_components(&self, alpha: f64) -> usize {
        let (tets, _) = self.dt.slots();
        let mut uf = UnionFind::new(tets.len());
        for (i, t) in tets.iter().enumerate() {
            if self.alpha[i] <= alpha {
                for &u in &t.n {
                    if u.index() < i && self.alpha[u.index()] <= alpha {
                        uf.union(i as u32, u.0);
                    }
                }
            }
        }
        let mut roots: Vec<u32> = (0..tets.len())
            .filter(|&i| self.alpha[i] <= alpha)
            .map(|i| uf.find(i as u32))
            .collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }

    /// The smallest cell α ≥ `alpha_solid` at which the interior has at most `components`
    /// facet-connected components.
    pub fn optimal_alpha(&self, components: usize) -> Result<f64> {
        if components == 0 {
            return Err(GkError::InvalidArgument(
                "optimal α needs at least one component".into(),
            ));
        }
        let solid = self.alpha_solid();
        let (tets, _) = self.dt.slots();
        let mut order: Vec<usize> = (0..tets.len())
            .filter(|&i| self.alpha[i].is_finite())
            .collect();
        order.sort_by(|&a, &b| self.alpha[a].total_cmp(&self.alpha[b]).then(a.cmp(&b)));
        let mut uf = UnionFind::new(tets.len());
        let mut added = vec![false; tets.len()];
        let mut count = 0usize;
        let mut k = 0;
        while k < order.len() {
            // All cells with this α enter together.
            let a = self.alpha[order[k]];
            while k < order.len() && self.alpha[order[k]] == a {
                let i = order[k];
                added[i] = true;
                count += 1;
                for &u in &tets[i].n {
                    if added[u.index()] && uf.find(i as u32) != uf.find(u.0) {
                        uf.union(i as u32, u.0);
                        count -= 1;
                    }
                }
                k += 1;
            }
            if a >= solid && count <= components {
                return Ok(a);
            }
        }
        Err(GkError::Degenerate("no α gives that few components".into()))
    }

    /// The cells interior at `alpha` (finite cells with α_cell ≤ α).
    pub fn interior(&self, alpha: f64) -> Vec<bool> {
        self.alpha
            .iter()
            .map(|&a| a.is_finite() && a <= alpha)
            .collect()
    }

    /// The boundary at `alpha` as a closed, outward, manifold mesh, with the non-manifold
    /// edges and vertices of the raw boundary cut apart (see [`cell_boundary`]). No interior
    /// cell is an error.
    pub fn boundary(&self, alpha: f64) -> Result<CellBoundary> {
        cell_boundary(self.dt, &self.interior(alpha)).map_err(|e| match e {
            GkError::Degenerate(_) => {
                GkError::Degenerate(format!("the α-shape at α = {alpha} has no interior cell"))
            }
            e => e,
        })
    }

    /// The boundary for a choice of α, and the α used.
    pub fn boundary_for(&self, choice: AlphaChoice) -> Result<(f64, CellBoundary)> {
        match choice {
            AlphaChoice::Fixed(a) if a > 0.0 => Ok((a, self.boundary(a)?)),
            AlphaChoice::Fixed(a) => Err(GkError::InvalidArgument(format!(
                "α must be a positive squared radius (got {a})"
            ))),
            AlphaChoice::Optimal => {
                let a = self.optimal_alpha(1)?;
                Ok((a, self.boundary(a)?))
            }
            AlphaChoice::Grain => self.grain_boundary(),
        }
    }

    /// [`AlphaShape::boundary`]'s mesh.
    pub fn boundary_mesh(&self, alpha: f64) -> Result<crate::mesh::TriMesh> {
        Ok(self.boundary(alpha)?.mesh)
    }

    /// The raw boundary facets at `alpha` (CGAL's REGULAR facets), as Delaunay vertex
    /// triples oriented outward (away from the interior cell).
    pub fn boundary_facets(&self, alpha: f64) -> Vec<[u32; 3]> {
        boundary_facets(self.dt, &self.interior(alpha))
    }

    /// The interior at `alpha` with its enclosed voids filled: a finite cell is inside unless
    /// it can be reached from the infinite cells through non-interior cells. A scan samples
    /// only a grain's surface, so the cells inside it are large and stay out of the α-shape
    /// at any α that keeps the surface's detail; filling them gives the grain, not a shell.
    pub fn filled_interior(&self, alpha: f64) -> Vec<bool> {
        self.unreached(|_, _, u| self.alpha[u] > alpha)
    }

    /// The finite cells the infinite ones cannot reach by steps from a cell `i` through its
    /// facet `j` to the neighbour `u` that `passable(i, j, u)` allows.
    fn unreached(&self, passable: impl Fn(usize, usize, usize) -> bool) -> Vec<bool> {
        let (tets, alive) = self.dt.slots();
        let mut outside = vec![false; tets.len()];
        let mut stack: Vec<usize> = (0..tets.len())
            .filter(|&i| alive[i] && tets[i].is_infinite())
            .collect();
        for &i in &stack {
            outside[i] = true;
        }
        while let Some(i) = stack.pop() {
            for (j, &u) in tets[i].n.iter().enumerate() {
                let u = u.index();
                if !outside[u] && passable(i, j, u) {
                    outside[u] = true;
                    stack.push(u);
                }
            }
        }
        (0..tets.len())
            .map(|i| alive[i] && !tets[i].is_infinite() && !outside[i])
            .collect()
    }

    /// The α at which each facet enters the α-complex, per tetrahedron slot and facet
    /// (opposite `v[i]`): the facet's squared circumradius when its smallest circumsphere
    /// holds neither opposite vertex (Gabriel), else the smaller α of its two cells; +∞ for
    /// facets through the infinite vertex. Both sides of a facet get the same number (the
    /// computation sees the same points in the same order).
    pub fn facet_alpha(&self) -> Vec<[f64; 4]> {
        let (tets, alive) = self.dt.slots();
        let p = self.dt.points();
        let mut out = vec![[f64::INFINITY; 4]; tets.len()];
        for (ti, t) in tets.iter().enumerate() {
            if !alive[ti] {
                continue;
            }
            for j in 0..4 {
                let mut f = [t.v[(j + 1) % 4], t.v[(j + 2) % 4], t.v[(j + 3) % 4]];
                if f.iter().any(|v| v.is_infinite()) {
                    continue;
                }
                f.sort_unstable_by_key(|v| v.0);
                let u = t.n[j].index();
                let back = tets[u].n.iter().position(|n| n.index() == ti);
                let mut opposite = [t.v[j], back.map_or(t.v[j], |k| tets[u].v[k])];
                opposite.sort_unstable_by_key(|v| v.0);
                let (cc, r2) = circumcircle(p[f[0].index()], p[f[1].index()], p[f[2].index()]);
                let gabriel = r2.is_finite()
                    && opposite.iter().all(|v| {
                        v.is_infinite() || {
                            let d = sub(p[v.index()], cc);
                            dot(d, d) >= r2
                        }
                    });
                out[ti][j] = if gabriel {
                    r2
                } else {
                    self.alpha[ti].min(self.alpha[u])
                };
            }
        }
        out
    }

    /// The solid at `alpha` with its voids filled, by facets: a finite cell is inside unless
    /// it can be reached from the infinite cells without crossing a facet of the α-complex
    /// (`facets` from [`AlphaShape::facet_alpha`]). Every interior cell is inside (its facets
    /// are in the complex), and so is every cell a closed sheet of small facets encloses.
    pub fn wrapped_interior(&self, facets: &[[f64; 4]], alpha: f64) -> Vec<bool> {
        self.unreached(|i, j, _| facets[i][j] > alpha)
    }

    /// The smallest α at which every point is a vertex of a facet of the α-complex.
    pub fn alpha_surface(&self, facets: &[[f64; 4]]) -> f64 {
        let mut best = vec![f64::INFINITY; self.dt.points().len()];
        let (tets, _) = self.dt.slots();
        for (t, fa) in tets.iter().zip(facets) {
            for j in 0..4 {
                if fa[j].is_finite() {
                    for k in 1..4 {
                        let v = t.v[(j + k) % 4];
                        best[v.index()] = best[v.index()].min(fa[j]);
                    }
                }
            }
        }
        best.into_iter().fold(0.0, f64::max)
    }

    /// The grain-aware α: the smallest α on a geometric ladder from
    /// [`AlphaShape::alpha_surface`] (steps of 2^¼) whose solid, its voids filled by facets
    /// ([`AlphaShape::wrapped_interior`]), holds every point (on its surface or inside) and is
    /// bounded by one closed, manifold, genus-0 surface; the smallest
    /// such α keeps the most detail, i.e. the least shape error against the points (Ouhbi et al.
    /// (2017)'s criterion). The ladder is searched by doubling, then bisection, which finds the
    /// smallest such α when the property, once reached, holds for larger α (the usual case;
    /// the α returned always has it). Returns α and the surface.
    pub fn grain_alpha(&self) -> Result<(f64, crate::mesh::TriMesh)> {
        self.grain_boundary().map(|(a, b)| (a, b.mesh))
    }

    /// [`AlphaShape::grain_alpha`] with the surface's [`CellBoundary`] facts.
    pub fn grain_boundary(&self) -> Result<(f64, CellBoundary)> {
        let spectrum = self.spectrum();
        // Near-flat tetrahedra of near-duplicate points can have infinite circumradii.
        let top = spectrum
            .iter()
            .rev()
            .copied()
            .find(|a| a.is_finite())
            .unwrap_or(0.0);
        let facets = self.facet_alpha();
        let mut base = self.alpha_surface(&facets);
        if base <= 0.0 {
            base = spectrum.iter().copied().find(|&a| a > 0.0).unwrap_or(0.0);
        }
        let fail = || GkError::Degenerate("no α gives a single closed genus-0 surface".into());
        if base <= 0.0 || !base.is_finite() {
            return Err(fail());
        }
        let step = 2f64.powf(0.25);
        // Rungs up to 1.2× the largest α; a range beyond 2^(MAX_RUNGS/4) (subnormal radii
        // next to normal ones) is refused rather than searched.
        let rungs = ((1.2 * top / base).ln() / step.ln()).floor().max(0.0);
        if !rungs.is_finite() || rungs > MAX_RUNGS as f64 {
            return Err(GkError::Degenerate(format!(
                "α spectrum from {base:e} to {top:e} is too wide for the grain-α search \
                 (near-duplicate points?)"
            )));
        }
        let last = rungs as i32;
        let at = |k: i32| base * step.powi(k);
        // Every vertex of the triangulation is on the solid or inside it: a solid that leaves
        // points out (one small tetrahedron of a hollow shell of surface points is a closed
        // sphere too) has lost them.
        let (tets, alive) = self.dt.slots();
        let vertices = |keep: &dyn Fn(usize) -> bool| {
            let mut seen = vec![false; self.dt.points().len()];
            for (i, t) in tets.iter().enumerate() {
                if alive[i] && !t.is_infinite() && keep(i) {
                    for v in t.v {
                        seen[v.index()] = true;
                    }
                }
            }
            seen
        };
        let used = vertices(&|_| true);
        let sphere = |k: i32| -> Result<bool> {
            let inside = self.wrapped_interior(&facets, at(k));
            if !inside.iter().any(|&i| i) {
                return Ok(false);
            }
            let covered = vertices(&|i| inside[i]);
            if used.iter().zip(&covered).any(|(&u, &c)| u && !c) {
                return Ok(false);
            }
            Ok(boundary_topology(self.dt, &inside)?.is_embedded_sphere())
        };
        // Doubling: the largest failing rung `lo` and the first good one `hi`.
        let (mut lo, mut k) = (-1, 0);
        let mut hi = loop {
            if sphere(k)? {
                break k;
            }
            if k >= last {
                return Err(fail());
            }
            lo = k;
            k = k.saturating_mul(2).max(1).min(last);
        };
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if sphere(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok((
            at(hi),
            cell_boundary(self.dt, &self.wrapped_interior(&facets, at(hi)))?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grain_alpha_of_a_shell_of_surface_points_keeps_every_point() {
        // 600 points on an ellipsoid (semi-axes 3, 2, 1.5), none inside: a single small
        // tetrahedron is also one closed genus-0 surface, but it leaves 596 points out. The
        // grain surface passes through every point: a sphere's triangulation, 2n − 4 faces.
        let n = 600;
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
                let r = (1.0 - z * z).sqrt();
                let t = golden * i as f64;
                [3.0 * r * t.cos(), 2.0 * r * t.sin(), 1.5 * z]
            })
            .collect();
        let dt = Delaunay::new(&pts).unwrap();
        let (_, b) = AlphaShape::new(&dt).grain_boundary().unwrap();
        assert_eq!(b.mesh.vertex_count(), n);
        assert_eq!(b.mesh.face_count(), 2 * n - 4);
    }

    #[test]
    fn circumradius_of_a_regular_tetrahedron() {
        // Edge √8: circumradius √3 (vertices of a cube of side 2 alternate corners).
        let r2 = squared_circumradius(
            [1.0, 1.0, 1.0],
            [1.0, -1.0, -1.0],
            [-1.0, 1.0, -1.0],
            [-1.0, -1.0, 1.0],
        );
        assert!((r2 - 3.0).abs() < 1e-12);
    }

    #[test]
    fn circumcircle_of_a_right_triangle_is_on_its_hypotenuse() {
        // Thales: the centre is the hypotenuse's midpoint, the radius half its length.
        let (c, r2) = circumcircle([1.0, 0.0, 2.0], [4.0, 0.0, 2.0], [1.0, 4.0, 2.0]);
        assert!((c[0] - 2.5).abs() < 1e-12 && (c[1] - 2.0).abs() < 1e-12 && c[2] == 2.0);
        assert!((r2 - 6.25).abs() < 1e-12);
        assert_eq!(circumcircle([0.0; 3], [1.0; 3], [2.0; 3]).1, f64::INFINITY);
    }

    #[test]
    fn ball_samples_become_one_closed_solid() {
        // Points filling a ball: at the optimal α one component, every point used, and the
        // boundary is closed (every edge on exactly two boundary facets).
        let mut s = 3u64;
        let mut r = || crate::random::lcg(&mut s) * 2.0 - 1.0;
        let mut p = Vec::new();
        while p.len() < 2000 {
            let q = [r(), r(), r()];
            if dot(q, q) < 1.0 {
                p.push(q);
            }
        }
        let dt = Delaunay::new(&p).unwrap();
        let a = AlphaShape::new(&dt);
        let opt = a.optimal_alpha(1).unwrap();
        assert!(opt >= a.alpha_solid());
        assert_eq!(a.solid_components(opt), 1);
        let f = a.boundary_facets(opt);
        let mut edges = std::collections::HashMap::new();
        for t in &f {
            for k in 0..3 {
                let (x, y) = (t[k], t[(k + 1) % 3]);
                *edges.entry((x.min(y), x.max(y))).or_insert(0) += 1;
            }
        }
        assert!(edges.values().all(|&c| c % 2 == 0));
        // Filling changes nothing for a ball filled with points at a large α; the grain α
        // gives one closed genus-0 surface.
        let (ga, gm) = a.grain_alpha().unwrap();
        assert!(ga >= a.alpha_solid());
        let r = crate::mesh::validate::report(&gm);
        assert!(r.closed && r.manifold && r.genus == Some(0));
        // With α = ∞ the shape is the convex hull.
        let all = a.boundary_facets(f64::MAX);
        let hull = crate::geometry::hull::convex_hull(dt.points()).unwrap();
        assert_eq!(all.len(), hull.mesh.face_count());
        assert_eq!(a.solid_components(f64::MAX), 1);
        assert!(a.spectrum().windows(2).all(|w| w[0] < w[1]));
    }
}
