//! What the commands share: progress bars, file listings, text output.

use grainkit::mesh::io::Format;
use grainkit::GkError;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Creates a directory and its parents (an existing one is fine), as an IO error naming it.
pub fn create_dir(p: &Path) -> Result<PathBuf, GkError> {
    std::fs::create_dir_all(p).map_err(|e| GkError::Io {
        path: p.to_path_buf(),
        source: e,
    })?;
    Ok(p.to_path_buf())
}

/// The JSON of a library result (its keys sorted, as every document of the CLI has them).
pub fn value<T: serde::Serialize>(x: &T) -> Value {
    serde_json::to_value(x).expect("JSON of a result type")
}

/// The JSON object of a library result with the command's own fields (input, output,
/// timings) added.
pub fn with_fields<T: serde::Serialize>(x: &T, fields: Value) -> Value {
    let mut v = value(x);
    if let (Some(o), Value::Object(extra)) = (v.as_object_mut(), fields) {
        o.extend(extra);
    }
    v
}

/// The one output rule of the commands: `v` as pretty JSON under `--json`, else `text()`.
pub fn emit(json: bool, v: &Value, text: impl FnOnce()) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(v).expect("JSON of a Value")
        );
    } else {
        text();
    }
}

/// The one progress bar of the command line: `n` items of `what`, the running message
/// after them (hidden when stderr is not a terminal).
pub fn progress(n: usize, what: &str) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new(n as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} {prefix} {msg} {elapsed_precise}",
        )
        .expect("template"),
    );
    b.set_prefix(what.to_string());
    b
}

/// The files of a directory whose format `want` accepts, sorted; none is an error.
pub fn dir_files(
    dir: &Path,
    want: impl Fn(Format) -> bool,
    what: &str,
) -> Result<Vec<PathBuf>, GkError> {
    dir_files_where(
        dir,
        |p| matches!(Format::from_path(p), Ok(f) if want(f)),
        what,
    )
}

/// The files of a directory that `want` accepts, sorted; none is an error.
pub fn dir_files_where(
    dir: &Path,
    want: impl Fn(&Path) -> bool,
    what: &str,
) -> Result<Vec<PathBuf>, GkError> {
    let rd = std::fs::read_dir(dir).map_err(|e| GkError::Io {
        path: dir.to_path_buf(),
        source: e,
    })?;
    let mut v: Vec<PathBuf> = rd
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| want(p))
        .collect();
    v.sort();
    if v.is_empty() {
        return Err(GkError::InvalidArgument(format!(
            "{}: no {what}",
            dir.display()
        )));
    }
    Ok(v)
}

pub fn mesh_files(dir: &Path) -> Result<Vec<PathBuf>, GkError> {
    dir_files(dir, |f| f != Format::Xyz, "mesh files")
}

/// Is this a spherical-harmonic grain file: `.anm`, or a `.dat` named as NIST's are
/// (`IN-coarse-anm-00005.dat`)?
pub fn is_anm(path: &Path) -> bool {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    name.ends_with(".anm") || (name.ends_with(".dat") && name.contains("anm"))
}

/// The spherical-harmonic grain files of a directory ([`is_anm`]), sorted.
pub fn anm_files(dir: &Path) -> Result<Vec<PathBuf>, GkError> {
    dir_files_where(dir, |p| p.is_file() && is_anm(p), ".anm files")
}

/// The .xyz scans of a directory, sorted.
pub fn scan_files(dir: &Path) -> Result<Vec<PathBuf>, GkError> {
    dir_files(dir, |f| f == Format::Xyz, ".xyz scans")
}

pub fn print_text(path: &Path, v: &Value) {
    println!("{}", path.display());
    for (k, val) in v.as_object().expect("object") {
        println!("  {k:<30} {val}");
    }
}
