//! 3D Delaunay on scan-like data: synthetic scans (noise, outliers, uneven density) and a
//! scan with exact duplicates triangulate and pass the exact empty-sphere validation.

use grainkit::meshing::delaunay::Delaunay;
use grainkit::synth::{grain, SynthOptions};

#[test]
fn synthetic_scans_triangulate_and_validate() {
    let o = SynthOptions {
        points: 20_000,
        ..Default::default()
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
