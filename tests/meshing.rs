//! 3D Delaunay on scan-like data: synthetic scans (noise, outliers, uneven density) and a
//! scan with exact duplicates triangulate and pass the exact empty-sphere validation.

use grainkit::meshing::delaunay::Delaunay;
use grainkit::synth::{grain, SynthOptions};

#[test]
fn synthetic_scans_triangulate_and_validate() {
    let o = SynthOptions {
        points: 20_000,
        ..SynthOptions::ellipsoid()
    };
    for i in 0..2 {
        let g = grain(3, i, &o).unwrap();
        let mut pts = g.scan.points().to_vec();
        pts.extend_from_slice(&g.scan.points()[..50]);
        let dt = Delaunay::new(&pts).unwrap();
        dt.validate().unwrap();
        assert_eq!(dt.duplicates.len(), 50);
        assert_eq!(dt.points().len(), g.scan.len());
        // Every vertex knows its input point and back.
        for (v, &i) in dt.input_of_vertex().iter().enumerate() {
            assert_eq!(dt.vertex_of_input()[i as usize] as usize, v);
        }
    }
}

/// Grain 0 of the synthetic population `seed`, scanned with `points` points.
fn synthetic_grain(seed: u64, points: usize) -> grainkit::synth::SynthGrain {
    let o = SynthOptions {
        points,
        ..SynthOptions::ellipsoid()
    };
    grain(seed, 0, &o).unwrap()
}

#[test]
fn grain_alpha_turns_a_scan_into_the_grain() {
    use grainkit::meshing::alpha_shape::AlphaShape;
    let g = synthetic_grain(1, 20_000);
    let split =
        grainkit::scan::outliers::statistical_outliers(g.scan.points(), &Default::default())
            .unwrap();
    let dt = Delaunay::new(&split.kept_points(g.scan.points())).unwrap();
    let shape = AlphaShape::new(&dt);
    // CGAL's optimal α gives a thin shell on a surface scan; the grain α gives the grain.
    let opt = shape.optimal_alpha(1).unwrap();
    let shell = grainkit::geometry::mass::integrate(&shape.boundary_mesh(opt).unwrap()).volume;
    let truth = grainkit::mass_properties(&g.mesh).unwrap().volume;
    assert!(shell < 0.5 * truth, "{shell} vs {truth}");
    // The grain α counts the Gabriel facets of the surface, so it may lie below the
    // optimal α (which needs cells at every point); what matters is the volume.
    let (a, mesh) = shape.grain_alpha().unwrap();
    assert!(a > 0.0 && a.is_finite());
    eprintln!("grain α {a}, optimal α {opt}");
    let r = grainkit::report(&mesh);
    assert!(r.closed && r.manifold && r.genus == Some(0));
    let v = grainkit::mass_properties(&mesh).unwrap().volume;
    eprintln!("volume {v} vs {truth}");
    assert!((v / truth - 1.0).abs() < 0.03, "{v} vs {truth}");
}

/// At a user's α below the grain's, a scan's α-shape is a tangle of sheets touching along
/// edges and at vertices; the boundary mesh cuts them apart into a closed, oriented manifold
/// that encloses exactly the interior cells.
#[test]
fn user_alpha_boundaries_are_closed_manifolds_of_the_interior_volume() {
    use grainkit::kernel::vector::{cross, dot, sub};
    use grainkit::meshing::alpha_shape::AlphaShape;
    let g = synthetic_grain(2, 5_000);
    let dt = Delaunay::new(g.scan.points()).unwrap();
    let shape = AlphaShape::new(&dt);
    let (tets, _) = dt.slots();
    let spectrum = shape.spectrum();
    let opt = shape.optimal_alpha(1).unwrap();
    for a in [spectrum[spectrum.len() / 2], opt] {
        let inside = shape.interior(a);
        let cells: f64 = tets
            .iter()
            .zip(&inside)
            .filter(|(_, &i)| i)
            .map(|(t, _)| {
                let p = t.v.map(|v| dt.points()[v.index()]);
                dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0]))) / 6.0
            })
            .sum();
        let raw = grainkit::TriMesh::new(dt.points().to_vec(), shape.boundary_facets(a)).unwrap();
        assert!(
            !grainkit::report(&raw).manifold,
            "α {a} was already manifold"
        );
        let b = shape.boundary(a).unwrap();
        assert!(b.split_vertices > 0);
        let r = grainkit::report(&b.mesh);
        assert!(r.is_closed_oriented_manifold(), "α {a}: {r:?}");
        let v = grainkit::geometry::mass::integrate(&b.mesh).volume;
        assert!((v / cells - 1.0).abs() < 1e-9, "{v} vs {cells}");
    }
}
