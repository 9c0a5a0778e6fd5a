//! The crate root is the front door: the whole chain (scans → surfaces → POD → generation →
//! descriptors and KS → meshing → DEM and its LMGC90 deck, and the same as one pipeline
//! call) written with the root's names alone, so that moving a file inside the crate cannot
//! break a user who follows the documentation (the built-in grains come from `synth`). Each step also checks its result against an
//! independent value: the POD's reconstruction with every mode, the decimation's face count,
//! the hull's volume bounds, the KS test's D on identical populations.

use grainkit::{
    convex_hull, decimate, describe, ks_table, loop_subdivide, mass_properties, pipeline,
    prepare_grain, preprocess, principal_radii, read_mesh, repulsion, voronoi_quadrature,
    AlphaShape, CompressionOptions, CompressionSetup, DecimateOptions, Delaunay, DescribeOptions,
    GenerateOptions, Generator, GrainInput, GrainPreparation, PipelineOptions, PodModel,
    ScanOptions, SynthOptions,
};
use std::path::Path;

fn frozen(i: usize) -> grainkit::TriMesh {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/frozen_grains");
    read_mesh(dir.join(format!("compression_30_{i:03}.ply"))).unwrap()
}

#[test]
fn the_chain_runs_on_the_roots_names_alone() {
    // Scans → surfaces → radii → POD.
    let synth = SynthOptions {
        points: 6_000,
        ..Default::default()
    };
    let q = voronoi_quadrature(&repulsion(150, 50)).unwrap();
    let mut radii = Vec::new();
    for i in 0..5 {
        let g = grainkit::synth::grain(2, i, &synth).unwrap();
        let surface = preprocess(&g.scan, &ScanOptions::default()).unwrap().mesh;
        let mp = mass_properties(&surface).unwrap();
        assert!(mp.volume > 0.0);
        radii.push(principal_radii(&surface, &q.directions).unwrap().radii);
    }
    let model = PodModel::fit(&radii, q.directions.clone(), q.weights.clone()).unwrap();
    // With every mode the model gives each grain back.
    let back = model.reconstruct_grain(3, 5);
    let err = back
        .iter()
        .zip(&radii[3])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        err < 1e-9 * radii[3].iter().cloned().fold(0.0, f64::max),
        "{err}"
    );

    // Generation, descriptors, KS.
    let g = Generator::new(
        &model,
        &GenerateOptions {
            modes: 2,
            ..Default::default()
        },
    )
    .unwrap();
    let grain = model
        .mesh(&g.draw(1, 0).unwrap().radii, &q.triangles)
        .unwrap();
    let d = describe(&grain, &DescribeOptions::default()).unwrap();
    assert!(d.volume > 0.0);
    let rows = |m: &[grainkit::TriMesh]| {
        grainkit::describe_meshes(m, &DescribeOptions::default(), &|i| i.to_string(), &|| {})
            .unwrap()
            .into_iter()
            .enumerate()
            .map(|(i, d)| grainkit::DescribedFile {
                file: i.to_string(),
                outcome: grainkit::Outcome::Described(d),
            })
            .collect::<Vec<_>>()
    };
    let same = rows(&[frozen(0), frozen(1), frozen(2)]);
    for r in ks_table(&same, &same).unwrap() {
        assert_eq!(r.statistic, 0.0, "{}", r.descriptor);
    }

    // Meshing: Delaunay → α-shape → Loop → decimation → hull.
    let dt = Delaunay::new(grain.vertices()).unwrap();
    let (_, boundary) = AlphaShape::new(&dt).grain_boundary().unwrap();
    let fine = loop_subdivide(&boundary.mesh, 1).unwrap();
    let coarse = decimate(&fine, &DecimateOptions::to_faces(60)).unwrap();
    assert_eq!(coarse.mesh.face_count(), 60);
    let hull = convex_hull(coarse.mesh.vertices()).unwrap().mesh;
    let (v_hull, v_fine) = (
        mass_properties(&hull).unwrap().volume,
        mass_properties(&fine).unwrap().volume,
    );
    assert!(
        v_hull > 0.9 * v_fine && v_hull < 1.2 * v_fine,
        "{v_hull} {v_fine}"
    );

    // DEM: a grain prepared and the compression test's LMGC90 deck.
    let body = prepare_grain(&frozen(0), &GrainPreparation::default()).unwrap();
    assert!(body.mass > 0.0);
    let bodies = (0..4).map(|i| prepare_grain(&frozen(i), &GrainPreparation::default()));
    let setup = CompressionSetup {
        options: CompressionOptions::default(),
        ..Default::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let (deck, _, scene) = grainkit::lmgc90_deck(
        bodies.collect::<grainkit::Result<_>>().unwrap(),
        &setup,
        &dir.path().join("DATBOX"),
    )
    .unwrap();
    assert_eq!(scene.grains.len(), 4);
    // The four grains and the two plates.
    assert_eq!(deck.bodies.len(), 6);
    assert!(dir.path().join("DATBOX/BODIES.DAT").is_file());
}

#[test]
fn the_pipeline_runs_on_the_roots_names_alone() {
    let inputs: Vec<GrainInput> = (0..6).map(|i| GrainInput::Surface(frozen(i))).collect();
    let o = PipelineOptions {
        directions: 150,
        dem_grains: 4,
        compare_generators: false,
        compression: CompressionOptions {
            max_time: 0.01,
            ..PipelineOptions::default().compression
        },
        ..Default::default()
    };
    let p = pipeline(&inputs, &o, &mut (), &|| {}).unwrap();
    assert_eq!(p.surfaces.len(), 6);
    assert_eq!(p.generated.len(), 6);
    assert!(p.modes >= 1 && p.model.epsilon(p.modes) <= 0.05);
    assert_eq!(p.compression.result.grains, p.chains.len());
}
