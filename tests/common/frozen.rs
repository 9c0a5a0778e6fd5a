// Prepared DEM grains frozen in tests/data/frozen_grains/ (included with `include!` by the
// DEM tests that sit at their noise level).

/// The meshes `make` prepares, as frozen in tests/data/frozen_grains/`set`_NNN.ply (binary
/// PLY, exact doubles). The DEM tests whose criteria sit at their noise level (a grain that
/// slips or not moves ρ by 0.01, a pile's floor load by a few per cent) read the grains their
/// figures were measured on, so they move with the DEM and not with the decimation. Every
/// call checks each frozen grain against today's preparation of the same input (within 3 %
/// in volume); `GK_BLESS=1` rewrites the set from today's preparation.
fn frozen_grains(
    set: &str,
    make: impl FnOnce() -> Vec<grainkit::mesh::TriMesh>,
) -> Vec<grainkit::mesh::TriMesh> {
    use grainkit::mesh::io::{read_mesh, write_mesh, WriteOptions};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/frozen_grains");
    let now = make();
    let path = |i: usize| dir.join(format!("{set}_{i:03}.ply"));
    if std::env::var_os("GK_BLESS").is_some() {
        std::fs::create_dir_all(&dir).unwrap();
        for (i, m) in now.iter().enumerate() {
            write_mesh(path(i), m, &WriteOptions::default()).unwrap();
        }
    }
    let volume = |m: &grainkit::mesh::TriMesh| {
        grainkit::geometry::mass::mass_properties(m)
            .unwrap()
            .volume
    };
    now.iter()
        .enumerate()
        .map(|(i, m)| {
            let f = read_mesh(path(i))
                .unwrap_or_else(|e| panic!("{set} grain {i}: {e} (GK_BLESS=1 writes it)"));
            let (a, b) = (volume(&f), volume(m));
            assert!(
                (a / b - 1.0).abs() < 0.03,
                "{set} grain {i}: frozen volume {a}, {} faces; today's preparation {b}, {} faces",
                f.face_count(),
                m.face_count()
            );
            f
        })
        .collect()
}
