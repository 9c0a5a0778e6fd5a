//! The import direction: `src/lib.rs`'s module map gives each top-level module a
//! layer, and a module may name (`crate::x`) only modules of lower layers. Every top-level
//! module must be in the map exactly once.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The top-level modules: `src/<name>.rs` and `src/<name>/`, less the crate root and the
/// binary.
fn modules(src: &Path) -> Vec<String> {
    let mut m: Vec<String> = std::fs::read_dir(src)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter_map(|p| {
            let name = p.file_stem()?.to_str()?.to_string();
            let ok = if p.is_dir() {
                name != "bin"
            } else {
                p.extension().is_some_and(|x| x == "rs") && name != "lib"
            };
            ok.then_some(name)
        })
        .collect();
    m.sort();
    m
}

/// Layer of each module named (in backticks) in lib.rs's "N. ..." doc items.
fn layers(lib: &str, known: &[String]) -> BTreeMap<String, usize> {
    let mut map = BTreeMap::new();
    // An item is "N. text" with its continuation lines indented below it.
    let mut current: Option<usize> = None;
    for line in lib.lines() {
        let Some(rest) = line.strip_prefix("//! ") else {
            current = None;
            continue;
        };
        let text = match rest
            .split_once(". ")
            .and_then(|(n, t)| Some((n.parse().ok()?, t)))
        {
            Some((n, t)) => {
                current = Some(n);
                t
            }
            None if rest.starts_with("   ") => rest,
            None => {
                current = None;
                continue;
            }
        };
        let Some(layer) = current else { continue };
        for piece in text.split('`').skip(1).step_by(2) {
            if known.iter().any(|k| k == piece) {
                let before = map.insert(piece.to_string(), layer);
                assert!(
                    before.is_none_or(|b| b == layer),
                    "{piece} is listed in two layers of lib.rs's module map"
                );
            }
        }
    }
    map
}

/// The `crate::x` names in `text` (x a top-level module).
fn uses<'a>(text: &'a str, known: &'a [String]) -> impl Iterator<Item = &'a str> + 'a {
    text.match_indices("crate::").filter_map(move |(i, _)| {
        let rest = &text[i + 7..];
        let end = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let name = &rest[..end];
        known.iter().any(|k| k == name).then_some(name)
    })
}

#[test]
fn every_module_uses_only_lower_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let known = modules(&src);
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    let layer = layers(&lib, &known);
    for m in &known {
        assert!(
            layer.contains_key(m),
            "{m} is missing from lib.rs's module map"
        );
    }
    let mut wrong = Vec::new();
    for m in &known {
        let mut files = Vec::new();
        let dir = src.join(m);
        if dir.is_dir() {
            rust_files(&dir, &mut files);
        } else {
            files.push(src.join(format!("{m}.rs")));
        }
        for f in files {
            let text = std::fs::read_to_string(&f).unwrap();
            for u in uses(&text, &known) {
                if u != m && layer[u] >= layer[m] {
                    wrong.push(format!(
                        "{} (layer {}) uses crate::{u} (layer {})",
                        f.strip_prefix(&src).unwrap().display(),
                        layer[m],
                        layer[u]
                    ));
                }
            }
        }
    }
    wrong.sort();
    wrong.dedup();
    assert!(
        wrong.is_empty(),
        "imports run back up:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn the_check_sees_an_upward_import() {
    let known: Vec<String> = ["kernel", "mesh"].map(String::from).to_vec();
    let lib = "//! 0. [`kernel`]: points,\n//!    vectors.\n//! 1. the\n//!    [`mesh`].\n";
    let layer = layers(lib, &known);
    assert_eq!((layer["kernel"], layer["mesh"]), (0, 1));
    let found: Vec<&str> = uses("use crate::mesh::TriMesh; crate::kernel::x", &known).collect();
    assert_eq!(found, ["mesh", "kernel"]);
}
