//! Replays every fuzz corpus (`fuzz/corpus/<target>/`, seeds and what libFuzzer kept) and
//! every crash found (`fuzz/regressions/<target>/`, fixed since) through the same target
//! bodies the fuzzers run (`grainkit::fuzzing`), so a regression fails the normal test
//! command without a fuzzer.

use grainkit::fuzzing;
use std::path::Path;

type Target = fn(&[u8]);

const TARGETS: [(&str, Target); 13] = [
    ("read_obj", fuzzing::read_obj),
    ("read_off", fuzzing::read_off),
    ("read_ply_ascii", fuzzing::read_ply_ascii),
    ("read_ply_binary", fuzzing::read_ply_binary),
    ("read_stl_ascii", fuzzing::read_stl_ascii),
    ("read_stl_binary", fuzzing::read_stl_binary),
    ("read_xyz", fuzzing::read_xyz),
    ("read_anm", fuzzing::read_anm),
    ("read_pod", fuzzing::read_pod),
    ("ffi_mesh", fuzzing::ffi_mesh),
    ("ffi_cloud", fuzzing::ffi_cloud),
    ("ffi_pod", fuzzing::ffi_pod),
    ("ffi_dem", fuzzing::ffi_dem),
];

fn replay(dir: &Path, f: Target) -> usize {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut files: Vec<_> = rd.map(|e| e.unwrap().path()).collect();
    files.sort();
    for p in &files {
        // A fuzzer running beside this test may drop corpus files meanwhile.
        let Ok(data) = std::fs::read(p) else {
            continue;
        };
        let r = std::panic::catch_unwind(|| f(&data));
        assert!(r.is_ok(), "{} fails", p.display());
    }
    files.len()
}

#[test]
fn every_corpus_and_regression_input_runs_clean() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
    let mut total = 0;
    for (name, f) in TARGETS {
        let n = replay(&root.join("corpus").join(name), f);
        assert!(n > 0, "no corpus for {name}");
        total += n + replay(&root.join("regressions").join(name), f);
    }
    eprintln!("replayed {total} inputs");
}
