//! Descriptors of meshes and the KS comparison of two populations.

use crate::cli::*;
use crate::common::*;
use grainkit::descriptors::population::{describe_files, ks_table, DescribedFile, KsRow, SCALARS};
use grainkit::descriptors::DescribeOptions;
use grainkit::GkError;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// `grainkit describe`.
pub fn describe_command(a: DescribeArgs) -> Result<(), GkError> {
    let DescribeArgs {
        meshes,
        json: _, // JSON is the default output
        csv,
        k,
        epsilon,
        no_faces,
    } = a;
    let mut opts = DescribeOptions {
        k,
        skip_faces: no_faces,
        ..Default::default()
    };
    opts.faces.epsilon = epsilon;
    opts.check()?;
    let rows = describe_all(&meshes, &opts);
    let failed = rows.iter().filter(|r| r.error().is_some()).count();
    if csv {
        print_csv(&rows);
    } else {
        println!(
            "{}",
            serde_json::to_string_pretty(&value(&rows)).expect("json")
        );
    }
    if failed > 0 {
        return Err(GkError::InvalidArgument(format!(
            "{failed} of {} meshes could not be described",
            rows.len()
        )));
    }

    Ok(())
}

/// `grainkit compare`.
pub fn compare_command(a: CompareArgs) -> Result<(), GkError> {
    let CompareArgs { dir_a, dir_b, json } = a;
    compare_dirs(&dir_a, &dir_b, json)?;
    Ok(())
}

pub fn compare_dirs(a: &Path, b: &Path, as_json: bool) -> Result<(), GkError> {
    let opts = DescribeOptions::default();
    let ra = describe_all(&mesh_files(a)?, &opts);
    let rb = describe_all(&mesh_files(b)?, &opts);
    let out = ks_table(&ra, &rb)?;
    let v =
        json!({"a": a.display().to_string(), "b": b.display().to_string(), "ks": ks_json(&out)});
    emit(as_json, &v, || {
        println!("{:<14} {:>8} {:>10}", "descriptor", "KS D", "p-value");
        let mut sorted = out.clone();
        sorted.sort_by_key(|r| r.descriptor);
        for r in &sorted {
            println!(
                "{:<14} {:>8.4} {:>10.4}",
                r.descriptor, r.statistic, r.pvalue
            );
        }
    });
    Ok(())
}

/// [`describe_files`] with the command line's progress bar.
pub fn describe_all(files: &[PathBuf], opts: &DescribeOptions) -> Vec<DescribedFile> {
    let bar = progress(files.len(), "meshes");
    let rows = describe_files(files, opts, &|| bar.inc(1));
    bar.finish_and_clear();
    rows
}

/// A KS table as the documents write it: descriptor → {D, p, n_a, n_b}.
pub fn ks_json(rows: &[KsRow]) -> serde_json::Map<String, Value> {
    rows.iter()
        .map(|r| (r.descriptor.to_string(), value(r)))
        .collect()
}

pub fn print_csv(rows: &[DescribedFile]) {
    let mut header = vec!["file".to_string()];
    header.extend(SCALARS.iter().map(|s| s.to_string()));
    for d in ["pca", "obb", "caliper"] {
        header.extend(["L", "I", "S"].map(|x| format!("{d}_{x}")));
    }
    header.push("error".into());
    println!("{}", header.join(","));
    // The scalars as JSON writes them (2.0, not 2; nothing for a non-finite value), the
    // dimensions as Rust does.
    let number = |x: Option<f64>| {
        x.filter(|x| x.is_finite())
            .map_or(String::new(), |x| Value::from(x).to_string())
    };
    for r in rows {
        let mut cells = vec![csv_text(&r.file)];
        match r.descriptors() {
            Some(d) => {
                // JSON writes the large-face count as an integer.
                cells.extend(
                    d.scalars()
                        .iter()
                        .zip(SCALARS)
                        .map(|(&x, name)| match name {
                            "large_faces" => d.large_faces.map_or(String::new(), |n| n.to_string()),
                            _ => number(x),
                        }),
                );
                for dims in [d.dims.pca, d.dims.obb, d.dims.caliper] {
                    cells.extend(dims.map(|x| x.to_string()));
                }
            }
            None => cells.extend(std::iter::repeat_n(String::new(), SCALARS.len() + 9)),
        }
        cells.push(r.error().map_or(String::new(), csv_text));
        println!("{}", cells.join(","));
    }
}

/// A text field as RFC 4180 writes it: quoted, with its quotes doubled (a file name or an
/// error message may hold commas, quotes or line breaks).
pub fn csv_text(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}
