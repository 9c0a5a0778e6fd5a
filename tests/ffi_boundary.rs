//! The C boundary's discipline: pointers from C are dereferenced only by the
//! `unsafe fn` helpers of `src/ffi/args.rs` and `src/ffi/boundary.rs`; no other file of the
//! FFI opens an `unsafe` block or touches a raw pointer itself.

use std::path::Path;

const RAW: [&str; 10] = [
    "unsafe {",
    "from_raw_parts",
    "copy_nonoverlapping",
    ".add(",
    "Box::from_raw",
    "CStr::from_ptr",
    ".as_ref()",
    ".as_mut()",
    "ptr::read",
    "ptr::write",
];

#[test]
fn only_the_helpers_touch_pointers() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/ffi");
    let mut found = Vec::new();
    let mut files = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        if !name.ends_with(".rs") || name == "args.rs" || name == "boundary.rs" {
            continue;
        }
        files += 1;
        for (i, line) in std::fs::read_to_string(&p).unwrap().lines().enumerate() {
            for r in RAW {
                if line.contains(r) {
                    found.push(format!("src/ffi/{name}:{}: {}", i + 1, line.trim()));
                }
            }
        }
    }
    assert!(files >= 10, "{files} FFI files");
    assert!(
        found.is_empty(),
        "raw pointer use outside the helpers:\n{}",
        found.join("\n")
    );
}
