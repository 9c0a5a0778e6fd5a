//! `cargo bench --bench foundation`: timings of the foundation's hot paths on large inputs
//! (the side-by-side comparison with CGAL is tests/cpp/bench_cgal.cpp).

use grainkit::geometry::mass::{from_moments, integrate};
use grainkit::mesh::halfedge::{closed_manifold_check, components, VertexStar};
use grainkit::mesh::validate::require_closed_oriented;
use grainkit::TriMesh;
use std::time::Instant;

fn torus(n: u32, k: u32) -> TriMesh {
    let mut v = Vec::new();
    for i in 0..n {
        for j in 0..k {
            let (u, w) = (
                std::f64::consts::TAU * i as f64 / n as f64,
                std::f64::consts::TAU * j as f64 / k as f64,
            );
            v.push([
                (3.0 + w.cos()) * u.cos(),
                (3.0 + w.cos()) * u.sin(),
                w.sin(),
            ]);
        }
    }
    let id = |i: u32, j: u32| (i % n) * k + (j % k);
    let mut f = Vec::new();
    for i in 0..n {
        for j in 0..k {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(v, f).unwrap()
}

fn time<T>(what: &str, mut f: impl FnMut() -> T) -> T {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..5 {
        let t = Instant::now();
        out = Some(f());
        best = best.min(t.elapsed().as_secs_f64());
    }
    println!("{what:<44} {:>9.2} ms", best * 1e3);
    out.unwrap()
}

fn main() {
    let m = torus(1000, 500);
    println!(
        "torus: {} faces, {} threads",
        m.face_count(),
        rayon::current_num_threads()
    );
    let star = time("VertexStar::new", || VertexStar::new(&m));
    time("closed_manifold_check", || closed_manifold_check(&m, &star));
    time("components", || components(&m, &star));
    time("require_closed_oriented (all of the above)", || {
        require_closed_oriented(&m).unwrap()
    });
    let mo = time("integrate (volume, area, moments)", || integrate(&m));
    time("from_moments (eigen + sign pass)", || from_moments(&m, &mo));
    time("mass_properties (checked, total)", || {
        grainkit::mass_properties(&m).unwrap()
    });
}
