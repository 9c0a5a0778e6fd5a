//! Fuzz-target bodies, shared by the libFuzzer targets in `fuzz/` and the corpus replay in
//! `tests/fuzz_replay.rs`. Each takes arbitrary bytes and panics only on a real defect:
//! a reader that panics, a mesh it returns that breaks the mesh invariants or does not
//! survive a write/parse round trip, or a C entry point that reports `GK_ERR_PANIC` (the
//! panic boundary turns internal panics into that status, so the fuzzer must look for it).
//! Sizes drawn from the bytes are kept small so that every input runs in milliseconds.

use crate::ffi::cloud::gk_cloud;
use crate::ffi::dem::{gk_dem, gk_dem_options, gk_pose};
use crate::ffi::mesh::gk_mesh;
use crate::ffi::status::gk_status;
use crate::ffi::*;
use crate::mesh::io::{self, Format};
use crate::mesh::TriMesh;
use std::path::Path;
use std::ptr::{null, null_mut};

/// Reads values off the fuzzer's bytes (zeros once they run out).
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    /// Any f64 bit pattern (NaN, Inf, subnormals included) one time in eight, else a
    /// moderate value from a small grid so that geometry is sometimes well formed.
    fn f64(&mut self) -> f64 {
        let tag = self.u8();
        if tag % 8 == 0 {
            let mut b = [0u8; 8];
            b.iter_mut().for_each(|x| *x = self.u8());
            f64::from_le_bytes(b)
        } else {
            (self.u8() as i8) as f64 / 16.0 + (tag as f64) * 1e-3
        }
    }
    fn f64s(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.f64()).collect()
    }
}

fn no_panic(s: gk_status, what: &str) -> bool {
    assert_ne!(
        s,
        gk_status::GK_ERR_PANIC,
        "{what} panicked: {}",
        last_error()
    );
    s == gk_status::GK_OK
}

fn last_error() -> String {
    let p = status::gk_last_error();
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: gk_last_error returns a NUL-terminated thread-local string.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}

/// A parsed mesh keeps the invariants and survives writing and parsing back.
fn check_mesh(m: &TriMesh) {
    let n = m.vertex_count() as u32;
    assert!(m.faces().iter().flatten().all(|&i| i < n));
    let _ = crate::mesh::validate::report(m);
    let _ = crate::geometry::mass::mass_properties(m);
    for (fmt, ascii) in [
        (Format::Ply, false),
        (Format::Ply, true),
        (Format::Off, true),
    ] {
        let mut buf = Vec::new();
        match fmt {
            Format::Ply => io::ply::write(&mut buf, m.vertices(), m.faces(), ascii),
            _ => io::off::write(&mut buf, m),
        }
        .expect("write to memory");
        let back = io::parse_mesh(&buf, fmt, Path::new("roundtrip")).expect("round trip parses");
        assert_eq!(back.faces(), m.faces(), "{fmt:?} round trip faces");
        let same = back.vertices().iter().zip(m.vertices()).all(|(a, b)| {
            a.iter()
                .zip(b)
                .all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
        });
        assert!(
            same && back.vertex_count() == m.vertex_count(),
            "{fmt:?} round trip vertices"
        );
    }
}

fn reader(data: &[u8], fmt: Format) {
    let name = Path::new("fuzz");
    if let Ok(m) = io::parse_mesh(data, fmt, name) {
        check_mesh(&m);
    }
    if let Ok(c) = io::parse_cloud(data, fmt, name) {
        let _ = c.len();
    }
}

pub fn read_obj(data: &[u8]) {
    reader(data, Format::Obj)
}

pub fn read_off(data: &[u8]) {
    reader(data, Format::Off)
}

pub fn read_ply_ascii(data: &[u8]) {
    reader(data, Format::Ply)
}

/// A binary PLY body behind a header whose counts, endianness and face-list types come from
/// the first bytes (so the fuzzer works on the binary decoder, not on header syntax).
pub fn read_ply_binary(data: &[u8]) {
    let mut b = Bytes(data);
    let nv = b.u8() % 32;
    let nf = b.u8() % 32;
    let flags = b.u8();
    let enc = if flags & 1 == 0 {
        "binary_little_endian"
    } else {
        "binary_big_endian"
    };
    let coord = if flags & 2 == 0 { "float" } else { "double" };
    let count = ["uchar", "ushort", "uint", "char"][((flags >> 2) & 3) as usize];
    let index = ["int", "uint", "short", "uchar"][((flags >> 4) & 3) as usize];
    let extra = if flags & 64 != 0 {
        "property uchar red\n"
    } else {
        ""
    };
    let mut file = format!(
        "ply\nformat {enc} 1.0\nelement vertex {nv}\nproperty {coord} x\nproperty {coord} y\n\
         property {coord} z\n{extra}element face {nf}\nproperty list {count} {index} vertex_indices\n\
         end_header\n"
    )
    .into_bytes();
    file.extend_from_slice(b.0);
    reader(&file, Format::Ply);
    reader(data, Format::Ply);
}

pub fn read_stl_ascii(data: &[u8]) {
    reader(data, Format::Stl)
}

/// A binary STL: an 80-byte header, a triangle count from the first byte (sometimes wrong
/// on purpose), then the body.
pub fn read_stl_binary(data: &[u8]) {
    let mut b = Bytes(data);
    let lie = b.u8();
    let body = b.0;
    let n = if lie % 4 == 0 {
        lie as u32
    } else {
        (body.len() / 50) as u32
    };
    let mut file = vec![b' '; 80];
    file.extend_from_slice(&n.to_le_bytes());
    file.extend_from_slice(body);
    reader(&file, Format::Stl);
}

pub fn read_xyz(data: &[u8]) {
    if let Ok(c) = io::parse_cloud(data, Format::Xyz, Path::new("fuzz")) {
        let mut buf = Vec::new();
        io::xyz::write(&mut buf, c.points()).expect("write");
        let back = io::parse_cloud(&buf, Format::Xyz, Path::new("roundtrip")).expect("round trip");
        assert_eq!(back.len(), c.len());
    }
}

pub fn read_anm(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(c) = crate::sh::anm::parse(text, Path::new("fuzz")) {
        let s = crate::sh::eval::ShSurface::new(c);
        if s.degree() <= 40 {
            let _ = s.radius(0.7, 1.3);
        }
    }
}

pub fn read_pod(data: &[u8]) {
    if let Ok(m) = crate::pod::file::from_bytes(data, Path::new("fuzz")) {
        let back = crate::pod::file::from_bytes(&crate::pod::file::to_bytes(&m), Path::new("rt"))
            .expect("round trip");
        assert_eq!(back.grains(), m.grains());
        let _ = m.epsilon(m.singular_values.len() / 2);
        if m.grains() > 0 {
            let _ = m.reconstruct_grain(0, 3);
        }
    }
}

/// A mesh from arbitrary arrays through every mesh entry point of the C ABI.
pub fn ffi_mesh(data: &[u8]) {
    // SAFETY: the body passes the C ABI only pointers to live local buffers of the sizes it
    // states, and handles it made and frees once.
    unsafe { ffi_mesh_calls(data) }
}

unsafe fn ffi_mesh_calls(data: &[u8]) {
    let mut b = Bytes(data);
    let nv = (b.u8() % 24) as usize;
    let nf = (b.u8() % 40) as usize;
    let xyz = b.f64s(3 * nv);
    let tri: Vec<u32> = (0..3 * nf).map(|_| b.u32() % (nv as u32 + 2)).collect();
    let mut m: *mut gk_mesh = null_mut();
    let ok = no_panic(
        mesh::gk_mesh_from_arrays(xyz.as_ptr(), nv, tri.as_ptr(), nf, &mut m),
        "gk_mesh_from_arrays",
    );
    if !ok {
        assert!(m.is_null());
        return;
    }
    let mut cap = [0f64; 128];
    let mut count = 0usize;
    let c = (b.u8() as usize) % 130;
    no_panic(
        mesh::gk_mesh_get_vertices(m, cap.as_mut_ptr(), c.min(128), &mut count),
        "get_vertices",
    );
    let mut report = unsafe { std::mem::zeroed() };
    no_panic(mesh::gk_mesh_check(m, &mut report), "report");
    let mut mp = unsafe { std::mem::zeroed() };
    no_panic(mesh::gk_mesh_mass_properties(m, &mut mp), "mass");
    let mut d = unsafe { std::mem::zeroed() };
    let mut dopt = unsafe { std::mem::zeroed() };
    descriptors::gk_descriptor_options_default(&mut dopt);
    dopt.k = (b.u8() % 12) as usize;
    no_panic(
        descriptors::gk_mesh_descriptors(m, &dopt, &mut d),
        "descriptors",
    );
    let mut hull: *mut gk_mesh = null_mut();
    if no_panic(mesh::gk_mesh_convex_hull(m, &mut hull), "hull") {
        let mut p = null_mut();
        if no_panic(dem::gk_polyhedron_new(hull, 1000.0, &mut p), "polyhedron") {
            let pa = gk_pose {
                position: [0.0; 3],
                orientation: [1.0, 0.0, 0.0, 0.0],
            };
            let pb = gk_pose {
                position: [b.f64(), b.f64(), b.f64()],
                orientation: [b.f64(), b.f64(), b.f64(), b.f64()],
            };
            let mut k = unsafe { std::mem::zeroed() };
            no_panic(
                dem::gk_contact_polyhedra(p, &pa, p, &pb, b.f64(), &mut k),
                "contact",
            );
            let (o, n) = ([b.f64(), b.f64(), b.f64()], [b.f64(), b.f64(), b.f64()]);
            no_panic(
                dem::gk_contact_plane(&o, &n, p, &pb, b.f64(), &mut k),
                "plane",
            );
            dem::gk_polyhedron_free(p);
        }
        mesh::gk_mesh_free(hull);
    }
    let mut s: *mut gk_mesh = null_mut();
    if no_panic(
        meshing::gk_mesh_subdivide_loop_threshold(m, (b.u8() % 3) as usize, b.f64(), &mut s),
        "subdivide",
    ) {
        mesh::gk_mesh_free(s);
    }
    let mut o = unsafe { std::mem::zeroed() };
    meshing::gk_decimate_options_default(&mut o);
    o.target_faces = (b.u8() % 48) as usize;
    o.preserve_topology = b.u8() % 2 == 0;
    o.preserve_boundary = b.u8() % 2 == 0;
    o.fit_iterations = (b.u8() % 3) as usize;
    // Both collapse orders (the passes take closed meshes only and refuse the rest).
    o.order = if b.u8() % 2 == 0 {
        meshing::GK_COLLAPSE_GREEDY
    } else {
        meshing::GK_COLLAPSE_PASSES
    };
    let mut r = unsafe { std::mem::zeroed() };
    let mut dm: *mut gk_mesh = null_mut();
    if no_panic(
        meshing::gk_mesh_decimate(m, &o, null(), 0, &mut dm, &mut r),
        "decimate",
    ) {
        let mut h = unsafe { std::mem::zeroed() };
        no_panic(meshing::gk_hausdorff(dm, m, 16, 1, &mut h), "hausdorff");
        mesh::gk_mesh_free(dm);
    }
    let mut ro = unsafe { std::mem::zeroed() };
    mesh::gk_repair_options_default(&mut ro);
    ro.weld_tolerance = b.f64();
    let mut rs = unsafe { std::mem::zeroed() };
    no_panic(mesh::gk_mesh_repair(m, &ro, &mut rs), "repair");
    mesh::gk_mesh_free(m);
}

/// Points from arbitrary arrays through the cloud, Delaunay, α-shape, local-feature and KS
/// entry points.
pub fn ffi_cloud(data: &[u8]) {
    // SAFETY: the body passes the C ABI only pointers to live local buffers of the sizes it
    // states, and handles it made and frees once.
    unsafe { ffi_cloud_calls(data) }
}

unsafe fn ffi_cloud_calls(data: &[u8]) {
    let mut b = Bytes(data);
    let n = (b.u8() % 40) as usize;
    let xyz = b.f64s(3 * n);
    let mut c: *mut gk_cloud = null_mut();
    if no_panic(
        cloud::gk_cloud_from_arrays(xyz.as_ptr(), n, &mut c),
        "cloud_from_arrays",
    ) {
        let mut h: *mut gk_mesh = null_mut();
        if no_panic(cloud::gk_cloud_convex_hull(c, &mut h), "cloud hull") {
            mesh::gk_mesh_free(h);
        }
        let mut dt = null_mut();
        if no_panic(meshing::gk_delaunay_new(c, &mut dt), "delaunay") {
            let mut buf = [0u32; 64];
            let mut count = 0;
            let cap = (b.u8() % 70) as usize;
            no_panic(
                meshing::gk_delaunay_get_tetrahedra(dt, buf.as_mut_ptr(), cap.min(64), &mut count),
                "tetrahedra",
            );
            meshing::gk_delaunay_free(dt);
        }
        let mut a: *mut gk_mesh = null_mut();
        let mut used = 0.0;
        let alpha = match b.u8() % 4 {
            0 => -1.0,
            1 => 0.0,
            _ => b.f64(),
        };
        if no_panic(
            meshing::gk_alpha_shape(c, alpha, &mut a, &mut used),
            "alpha",
        ) {
            mesh::gk_mesh_free(a);
        }
        cloud::gk_cloud_free(c);
    }
    let mut opt = unsafe { std::mem::zeroed() };
    descriptors::gk_descriptor_options_default(&mut opt);
    opt.k = (b.u8() % 12) as usize;
    opt.min_points = (b.u8() % 8) as usize;
    opt.epsilon = b.f64();
    let (mut normals, mut sigma) = (vec![0.0; 3 * n], vec![0.0; n]);
    let (mut labels, mut classes) = (vec![0i32; n], vec![0u8; n]);
    let (mut lf, mut zeta) = (0usize, 0.0);
    no_panic(
        descriptors::gk_points_local_features(
            xyz.as_ptr(),
            n,
            null(),
            &opt,
            normals.as_mut_ptr(),
            sigma.as_mut_ptr(),
            labels.as_mut_ptr(),
            classes.as_mut_ptr(),
            &mut lf,
            &mut zeta,
        ),
        "local features",
    );
    let split = n.min(xyz.len()) / 2;
    let (mut st, mut p, mut exact) = (0.0, 0.0, false);
    no_panic(
        descriptors::gk_ks_2samp(
            xyz.as_ptr(),
            split,
            xyz[split..].as_ptr(),
            xyz.len() - split,
            &mut st,
            &mut p,
            &mut exact,
        ),
        "ks",
    );
}

/// A POD model from arbitrary radii and directions, its queries, and a sampler.
pub fn ffi_pod(data: &[u8]) {
    // SAFETY: the body passes the C ABI only pointers to live local buffers of the sizes it
    // states, and handles it made and frees once.
    unsafe { ffi_pod_calls(data) }
}

unsafe fn ffi_pod_calls(data: &[u8]) {
    let mut b = Bytes(data);
    let n = (b.u8() % 8) as usize;
    let d = (b.u8() % 20) as usize;
    let radii = b.f64s(n * d);
    let dirs = b.f64s(3 * d);
    let weights = if b.u8() % 2 == 0 {
        Some(b.f64s(d))
    } else {
        None
    };
    let mut m = null_mut();
    let w = weights.as_ref().map_or(null(), |w| w.as_ptr());
    if !no_panic(
        pod::gk_pod_fit(radii.as_ptr(), n, dirs.as_ptr(), w, d, &mut m),
        "pod_fit",
    ) {
        return;
    }
    let (mut g, mut dd, mut modes, mut delta) = (0, 0, 0, 0.0);
    no_panic(
        pod::gk_pod_info(m, &mut g, &mut dd, &mut modes, &mut delta),
        "info",
    );
    let mut e = 0.0;
    no_panic(pod::gk_pod_epsilon(m, b.u8() as usize, &mut e), "epsilon");
    let mut out = vec![0.0; d];
    no_panic(
        pod::gk_pod_reconstruct(m, (b.u8() % 10) as usize, b.u8() as usize, out.as_mut_ptr()),
        "reconstruct",
    );
    let mut coef = vec![0.0; modes];
    no_panic(
        pod::gk_pod_project(m, radii.as_ptr(), coef.as_mut_ptr()),
        "project",
    );
    let mut pm = null_mut();
    if no_panic(
        generate::gk_pod_mesh(m, radii.as_ptr(), &mut pm),
        "pod_mesh",
    ) {
        mesh::gk_mesh_free(pm);
    }
    let mut o = unsafe { std::mem::zeroed() };
    generate::gk_sampler_options_default(&mut o);
    o.modes = (b.u8() % 10) as usize;
    o.kernel = (b.u8() % 3) as u32;
    o.bandwidth = b.f64();
    o.min_radius_fraction = b.f64();
    o.max_attempts = (b.u8() % 20) as usize;
    let mut s = null_mut();
    if no_panic(
        generate::gk_sampler_new(m, &o, b.u32() as u64, &mut s),
        "sampler",
    ) {
        let count = (b.u8() % 4) as usize;
        let mut r = vec![0.0; count * d];
        let mut attempts = 0;
        no_panic(
            generate::gk_sampler_draw(s, b.u8() as u64, count, r.as_mut_ptr(), &mut attempts),
            "draw",
        );
        generate::gk_sampler_free(s);
    }
    pod::gk_pod_model_free(m);
}

/// A small DEM scene from arbitrary parameters, bodies, poses and walls, stepped a few times.
pub fn ffi_dem(data: &[u8]) {
    // SAFETY: the body passes the C ABI only pointers to live local buffers of the sizes it
    // states, and handles it made and frees once.
    unsafe { ffi_dem_calls(data) }
}

unsafe fn ffi_dem_calls(data: &[u8]) {
    let mut b = Bytes(data);
    let mut p: gk_dem_options = unsafe { std::mem::zeroed() };
    dem::gk_dem_options_default(&mut p);
    for v in [&mut p.dt, &mut p.alert, &mut p.friction] {
        if b.u8() % 4 == 0 {
            *v = b.f64();
        }
    }
    p.max_iterations = (b.u8() % 40) as usize;
    if b.u8() % 2 == 0 {
        p.period = [b.f64().abs() + 0.5, b.f64().abs() + 0.5];
    }
    p.gravity = [0.0, 0.0, -9.81 * (b.u8() % 2) as f64];
    let mut d: *mut gk_dem = null_mut();
    if !no_panic(dem::gk_dem_new(&p, &mut d), "dem_new") {
        return;
    }
    // Bodies: boxes with sizes from the bytes.
    let grains = (b.u8() % 5) as usize;
    for _ in 0..grains {
        let s = [
            0.05 + (b.u8() % 8) as f64 * 0.02,
            0.05 + (b.u8() % 8) as f64 * 0.02,
            0.1,
        ];
        let m = crate::mesh::primitives::cuboid(s[0], s[1], s[2]);
        let (v, f) = m.into_parts();
        let xyz: Vec<f64> = v.iter().flatten().copied().collect();
        let tri: Vec<u32> = f.iter().flatten().copied().collect();
        let mut mh = null_mut();
        mesh::gk_mesh_from_arrays(xyz.as_ptr(), v.len(), tri.as_ptr(), f.len(), &mut mh);
        let mut body = null_mut();
        if no_panic(dem::gk_polyhedron_new(mh, 2700.0, &mut body), "body") {
            let pose = gk_pose {
                position: [b.f64(), b.f64(), b.f64()],
                orientation: [1.0, b.f64() * 0.1, 0.0, 0.0],
            };
            let vel = [b.f64(), b.f64(), b.f64()];
            let mut idx = 0;
            no_panic(
                dem::gk_dem_add_grain(d, body, &pose, &vel, null(), &mut idx),
                "add_grain",
            );
            dem::gk_polyhedron_free(body);
        }
        mesh::gk_mesh_free(mh);
    }
    if b.u8() % 2 == 0 {
        let (o, n) = ([0.0, 0.0, b.f64()], [b.f64(), b.f64(), 1.0]);
        let mut idx = 0;
        no_panic(
            dem::gk_dem_add_wall(d, &o, &n, b.f64(), b.f64(), b.f64(), &mut idx),
            "add_wall",
        );
    }
    let mut st = unsafe { std::mem::zeroed() };
    no_panic(dem::gk_dem_step(d, (b.u8() % 4) as usize, &mut st), "step");
    let (mut g, mut w, mut c) = (0, 0, 0);
    no_panic(dem::gk_dem_counts(d, &mut g, &mut w, &mut c), "counts");
    let mut k = unsafe { std::mem::zeroed() };
    no_panic(
        dem::gk_dem_get_contact(d, b.u8() as usize % (c + 2), &mut k),
        "get_contact",
    );
    dem::gk_dem_free(d);
}
