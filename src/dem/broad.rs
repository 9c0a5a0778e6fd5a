//! Broad phase: the pairs of bodies whose bounding spheres come within an alert distance,
//! through a uniform grid of cells one sphere-pair wide, with periodic images in x and y
//! (the lateral boundaries of Ouhbi et al.'s compression test). A pair across a periodic boundary
//! carries the shift to apply to its second body (the minimum image).

use crate::error::{GkError, Result};
use nalgebra::Vector3;
use std::collections::HashMap;

/// A cell periodic in x ∈ [0, lx) and y ∈ [0, ly) (z is free).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicCell {
    pub lx: f64,
    pub ly: f64,
}

impl PeriodicCell {
    /// A cell from its periods, as chipy's `SetPeriodicCondition` takes them: both 0, no
    /// cell; both finite and > 0, the cell; anything else an error.
    pub fn from_periods(period: [f64; 2]) -> Result<Option<PeriodicCell>> {
        match period {
            [x, y] if x == 0.0 && y == 0.0 => Ok(None),
            [x, y] if x.is_finite() && y.is_finite() && x > 0.0 && y > 0.0 => {
                Ok(Some(PeriodicCell { lx: x, ly: y }))
            }
            _ => Err(GkError::InvalidArgument(format!(
                "periods {period:?} must both be 0 (no cell) or both finite and > 0"
            ))),
        }
    }
}

/// Bodies `a` < `b` whose spheres are within the alert distance when `b` is moved by `shift`
/// (a multiple of the cell's periods; zero without periodicity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    pub a: usize,
    pub b: usize,
    pub shift: Vector3<f64>,
}

/// Every pair i < j with |c_i − (c_j + shift)| ≤ r_i + r_j + alert, sorted by (a, b). With a
/// periodic cell the minimum image is used, so each period must exceed twice the largest
/// reach 2 r_max + alert (else a pair would touch through two images: an error).
pub fn candidate_pairs(
    centers: &[Vector3<f64>],
    radii: &[f64],
    cell: Option<PeriodicCell>,
    alert: f64,
) -> Result<Vec<Pair>> {
    if centers.len() != radii.len() {
        return Err(GkError::InvalidArgument(format!(
            "{} centres for {} radii",
            centers.len(),
            radii.len()
        )));
    }
    if !(alert.is_finite() && alert >= 0.0)
        || radii.iter().any(|r| !(r.is_finite() && *r >= 0.0))
        || centers.iter().flatten().any(|x| !x.is_finite())
    {
        return Err(GkError::InvalidArgument(
            "centres, radii and the alert distance must be finite (radii, alert ≥ 0)".into(),
        ));
    }
    let rmax = radii.iter().copied().fold(0.0, f64::max);
    let size = (2.0 * rmax + alert).max(f64::MIN_POSITIVE);
    if let Some(c) = cell {
        if !(c.lx > 2.0 * size && c.ly > 2.0 * size) {
            return Err(GkError::InvalidArgument(format!(
                "periodic cell {} × {} must exceed twice the largest reach {size}",
                c.lx, c.ly
            )));
        }
    }
    // Wrapped positions and their grid cells.
    let wrap = |p: Vector3<f64>| -> Vector3<f64> {
        match cell {
            Some(c) => Vector3::new(p[0].rem_euclid(c.lx), p[1].rem_euclid(c.ly), p[2]),
            None => p,
        }
    };
    let pos: Vec<Vector3<f64>> = centers.iter().map(|&p| wrap(p)).collect();
    let (nx, ny) = match cell {
        Some(c) => (
            ((c.lx / size).floor() as i64).max(1),
            ((c.ly / size).floor() as i64).max(1),
        ),
        None => (i64::MAX, i64::MAX),
    };
    let key = |p: Vector3<f64>| -> [i64; 3] {
        let k = |x: f64, n: i64| {
            let i = (x / size).floor() as i64;
            if n == i64::MAX {
                i
            } else {
                i.min(n - 1)
            }
        };
        [k(p[0], nx), k(p[1], ny), (p[2] / size).floor() as i64]
    };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (i, &p) in pos.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let mut pairs = Vec::new();
    for (i, &p) in pos.iter().enumerate() {
        let k = key(p);
        let mut seen: Vec<[i64; 3]> = Vec::with_capacity(27);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let mut n = [k[0] + dx, k[1] + dy, k[2] + dz];
                    if cell.is_some() {
                        n[0] = n[0].rem_euclid(nx);
                        n[1] = n[1].rem_euclid(ny);
                    }
                    if seen.contains(&n) {
                        continue;
                    }
                    seen.push(n);
                    for &j in grid.get(&n).map_or(&[][..], |v| v.as_slice()) {
                        if j <= i {
                            continue;
                        }
                        let mut d = [pos[j][0] - p[0], pos[j][1] - p[1], pos[j][2] - p[2]];
                        let mut image = Vector3::zeros();
                        if let Some(c) = cell {
                            let wx = d[0] - c.lx * (d[0] / c.lx).round();
                            let wy = d[1] - c.ly * (d[1] / c.ly).round();
                            (d[0], d[1]) = (wx, wy);
                            // The shift that takes b's given centre to its nearest image.
                            image = Vector3::new(
                                p[0] + wx - centers[j][0] + (centers[i][0] - p[0]),
                                p[1] + wy - centers[j][1] + (centers[i][1] - p[1]),
                                0.0,
                            );
                        }
                        let reach = radii[i] + radii[j] + alert;
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= reach * reach {
                            pairs.push(Pair {
                                a: i,
                                b: j,
                                shift: image,
                            });
                        }
                    }
                }
            }
        }
    }
    pairs.sort_by_key(|p| (p.a, p.b));
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::lcg;

    #[test]
    fn a_cell_needs_both_periods_or_neither() {
        assert_eq!(PeriodicCell::from_periods([0.0, 0.0]).unwrap(), None);
        assert_eq!(
            PeriodicCell::from_periods([0.1, 0.2]).unwrap(),
            Some(PeriodicCell { lx: 0.1, ly: 0.2 })
        );
        for bad in [
            [0.1, 0.0],
            [-0.1, 0.1],
            [f64::NAN, 0.1],
            [f64::INFINITY, 1.0],
        ] {
            assert!(PeriodicCell::from_periods(bad).is_err(), "{bad:?}");
        }
    }

    fn brute(
        c: &[Vector3<f64>],
        r: &[f64],
        cell: Option<PeriodicCell>,
        alert: f64,
    ) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..c.len() {
            for j in i + 1..c.len() {
                let mut d = [c[j][0] - c[i][0], c[j][1] - c[i][1], c[j][2] - c[i][2]];
                if let Some(p) = cell {
                    d[0] -= p.lx * (d[0] / p.lx).round();
                    d[1] -= p.ly * (d[1] / p.ly).round();
                }
                let reach = r[i] + r[j] + alert;
                if d.iter().map(|x| x * x).sum::<f64>() <= reach * reach {
                    out.push((i, j));
                }
            }
        }
        out
    }

    #[test]
    fn the_grid_finds_exactly_the_brute_force_pairs() {
        let mut st = 11u64;
        let mut next = || lcg(&mut st);
        let n = 400;
        let c: Vec<Vector3<f64>> = (0..n)
            .map(|_| Vector3::new(10.0 * next(), 10.0 * next(), 3.0 * next() - 1.0))
            .collect();
        let r: Vec<f64> = (0..n).map(|_| 0.1 + 0.3 * next()).collect();
        for cell in [None, Some(PeriodicCell { lx: 10.0, ly: 10.0 })] {
            let got = candidate_pairs(&c, &r, cell, 0.05).unwrap();
            let want = brute(&c, &r, cell, 0.05);
            assert_eq!(
                got.iter().map(|p| (p.a, p.b)).collect::<Vec<_>>(),
                want,
                "{cell:?}"
            );
            // The shift brings b within reach of a.
            for p in &got {
                let b = [
                    c[p.b][0] + p.shift[0],
                    c[p.b][1] + p.shift[1],
                    c[p.b][2] + p.shift[2],
                ];
                let d = ((b[0] - c[p.a][0]).powi(2)
                    + (b[1] - c[p.a][1]).powi(2)
                    + (b[2] - c[p.a][2]).powi(2))
                .sqrt();
                assert!(d <= r[p.a] + r[p.b] + 0.05 + 1e-9);
            }
            if cell.is_some() {
                assert!(
                    got.iter().any(|p| p.shift != Vector3::zeros()),
                    "no pair across the boundary"
                );
            }
        }
    }

    #[test]
    fn a_contact_across_the_periodic_boundary_equals_the_unwrapped_one() {
        use crate::dem::body::{axis_angle, Polyhedron, Pose};
        use crate::dem::contact::{contact, Placed};
        let cube = Polyhedron::new(&crate::mesh::primitives::cuboid(1.0, 1.0, 1.0), 1.0).unwrap();
        let q = axis_angle(Vector3::z(), 0.3);
        let pose = |x: f64| Pose {
            position: Vector3::new(x, 2.0, 0.5),
            orientation: q,
        };
        let cell = PeriodicCell { lx: 8.0, ly: 8.0 };
        // A at x = 7.6, B at x = 0.55 (an image at 8.55, 0.95 away: touching faces).
        let (xa, xb) = (7.6, 0.55);
        let centers = [pose(xa).position, pose(xb).position];
        let pairs = candidate_pairs(&centers, &[cube.radius; 2], Some(cell), 0.1).unwrap();
        assert_eq!(pairs.len(), 1);
        assert_eq!(pairs[0].shift, Vector3::new(8.0, 0.0, 0.0));
        let shifted = Pose {
            position: Vector3::new(xb + pairs[0].shift[0], 2.0, 0.5),
            orientation: q,
        };
        let across = contact(
            &Placed::new(&cube, &pose(xa)),
            &Placed::new(&cube, &shifted),
            0.1,
        )
        .unwrap();
        let here = contact(
            &Placed::new(&cube, &pose(0.0)),
            &Placed::new(&cube, &pose(xb + 8.0 - xa)),
            0.1,
        )
        .unwrap();
        assert!((across.gap - here.gap).abs() < 1e-12);
        assert_eq!(across.class, here.class);
        for (p, r) in across.points.iter().zip(&here.points) {
            assert!((p[0] - xa - r[0]).abs() < 1e-9 && (p[1] - r[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_cells_and_inputs_are_errors() {
        let c = vec![Vector3::zeros(), Vector3::x()];
        let r = vec![1.0, 1.0];
        assert!(candidate_pairs(&c, &r, Some(PeriodicCell { lx: 3.0, ly: 30.0 }), 0.0).is_err());
        assert!(candidate_pairs(&c, &[1.0], None, 0.0).is_err());
        assert!(candidate_pairs(&c, &r, None, f64::NAN).is_err());
        assert_eq!(candidate_pairs(&c, &r, None, 0.0).unwrap().len(), 1);
    }
}
