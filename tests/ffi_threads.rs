//! The C ABI from 8 threads at once, as `tests/cpp/c_threads.c` drives it, written in Rust so
//! that ThreadSanitizer can instrument both sides (`scripts/tsan.sh` builds std and grainkit
//! with -Zsanitizer=thread and runs this test): each thread works on its own handles, and
//! all read a shared mesh and a shared sampler; every result equals the one-thread run.

use grainkit::ffi::cloud::*;
use grainkit::ffi::descriptors::*;
use grainkit::ffi::generate::*;
use grainkit::ffi::mesh::*;
use grainkit::ffi::meshing::*;
use grainkit::ffi::pod::*;
use grainkit::ffi::status::gk_status;
use std::ptr::{null, null_mut};

const THREADS: usize = 8;

fn ok(s: gk_status) {
    assert_eq!(s, gk_status::GK_OK);
}

fn sphere_points(seed: u64, scale: [f64; 3]) -> Vec<f64> {
    let mut s = seed;
    let mut u = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..300)
        .flat_map(|_| {
            let (z, phi) = (2.0 * u() - 1.0, std::f64::consts::TAU * u());
            let q = (1.0 - z * z).sqrt();
            [
                scale[0] * q * phi.cos(),
                scale[1] * q * phi.sin(),
                scale[2] * z,
            ]
        })
        .collect()
}

struct Shared {
    mesh: *mut gk_mesh,
    sampler: *mut gk_sampler,
}
// SAFETY: grainkit handles are Send and their read-only calls are thread-safe (the contract
// this test checks).
unsafe impl Sync for Shared {}

/// # Safety
/// `sh` holds live handles.
unsafe fn work(t: usize, sh: &Shared) -> Vec<u64> {
    let mut out = Vec::new();
    let xyz = sphere_points(100 + t as u64, [10.0 + t as f64, 8.0, 5.0]);
    let mut c = null_mut();
    ok(gk_cloud_from_arrays(xyz.as_ptr(), xyz.len() / 3, &mut c));
    let mut hull = null_mut();
    ok(gk_cloud_convex_hull(c, &mut hull));
    let mut d = unsafe { std::mem::zeroed() };
    ok(gk_mesh_descriptors(hull, null(), &mut d));
    out.extend([d.volume, d.sphericity, d.flatness].map(f64::to_bits));
    let mut o = unsafe { std::mem::zeroed() };
    ok(gk_decimate_options_default(&mut o));
    o.target_faces = 40;
    let (mut dec, mut r) = (null_mut(), unsafe { std::mem::zeroed() });
    ok(gk_mesh_decimate(hull, &o, null(), 0, &mut dec, &mut r));
    let mut h = unsafe { std::mem::zeroed() };
    ok(gk_hausdorff(dec, hull, 100, 7, &mut h));
    out.push(h.symmetric.to_bits());
    ok(gk_hausdorff(sh.mesh, hull, 50, 3, &mut h));
    out.push(h.symmetric.to_bits());
    let mut radii = vec![0.0; 2 * 60];
    ok(gk_sampler_draw(
        sh.sampler,
        t as u64,
        2,
        radii.as_mut_ptr(),
        null_mut(),
    ));
    out.extend(radii.iter().map(|x| x.to_bits()));
    gk_mesh_free(dec);
    gk_mesh_free(hull);
    gk_cloud_free(c);
    out
}

#[test]
fn eight_threads_on_distinct_and_shared_handles_match_one_thread() {
    // SAFETY: every pointer passed is to a live local buffer of the stated size or a handle
    // made here and freed once.
    unsafe { eight_threads() }
}

unsafe fn eight_threads() {
    let xyz = sphere_points(42, [7.0; 3]);
    let (mut c, mut mesh) = (null_mut(), null_mut());
    ok(gk_cloud_from_arrays(xyz.as_ptr(), xyz.len() / 3, &mut c));
    ok(gk_cloud_convex_hull(c, &mut mesh));
    gk_cloud_free(c);
    let (mut dirs, mut w) = (vec![0.0; 180], vec![0.0; 60]);
    ok(grainkit::ffi::scan::gk_sphere_directions(
        60,
        dirs.as_mut_ptr(),
        w.as_mut_ptr(),
    ));
    let radii: Vec<f64> = (0..4)
        .flat_map(|g| {
            (0..60).map(move |j| 5.0 + g as f64 + (1.0 + g as f64) * (j as f64 * 0.1).sin().powi(2))
        })
        .collect();
    let mut pod = null_mut();
    ok(gk_pod_fit(
        radii.as_ptr(),
        4,
        dirs.as_ptr(),
        w.as_ptr(),
        60,
        &mut pod,
    ));
    let mut sampler = null_mut();
    ok(gk_sampler_new(pod, null(), 9, &mut sampler));
    let sh = Shared { mesh, sampler };
    let seq: Vec<Vec<u64>> = (0..THREADS).map(|t| work(t, &sh)).collect();
    let par: Vec<Vec<u64>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..THREADS)
            .map(|t| {
                let sh = &sh;
                s.spawn(move || work(t, sh))
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(seq, par);
    gk_sampler_free(sampler);
    gk_pod_model_free(pod);
    gk_mesh_free(mesh);
}
