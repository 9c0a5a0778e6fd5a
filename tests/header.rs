//! `include/grainkit.h` must be what cbindgen generates from the current sources.
//! Regenerate with `GK_BLESS=1 cargo test --test header`.

use std::path::Path;

#[test]
fn header_is_up_to_date() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(root.join("cbindgen.toml")).expect("cbindgen.toml");
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(root)
        .with_config(config)
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut generated);
    let generated = String::from_utf8(generated).expect("utf-8");
    let path = root.join("include/grainkit.h");
    if std::env::var_os("GK_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("write header");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/grainkit.h is stale: regenerate it with `GK_BLESS=1 cargo test --test header`"
    );
}

#[test]
fn every_function_is_documented() {
    let header =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/grainkit.h"))
            .unwrap();
    let lines: Vec<&str> = header.lines().collect();
    for (i, l) in lines.iter().enumerate() {
        if l.contains(" gk_") && l.contains('(') && !l.trim_start().starts_with('*') {
            let prev = lines[..i]
                .iter()
                .rev()
                .find(|p| !p.trim().is_empty())
                .unwrap();
            assert!(
                prev.trim_end().ends_with("*/"),
                "undocumented declaration: {l}"
            );
        }
    }
}
