//! Results do not depend on the number of threads: the CLI's parallel stages (scan
//! preprocessing, POD radii, generation, descriptors, decimation, DEM) run with
//! RAYON_NUM_THREADS=1 and =2 and their output files and JSON compare bit for bit (timing
//! fields aside).

use std::path::Path;
use std::process::Command;

fn grainkit(threads: usize, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_grainkit"))
        .env("RAYON_NUM_THREADS", threads.to_string())
        .args(args)
        .output()
        .expect("run grainkit");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// JSON without the fields that measure time, the run's directory replaced by DIR.
fn untimed(text: &str, dir: &Path) -> serde_json::Value {
    let text = text.replace(&*dir.to_string_lossy(), "DIR");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                for k in ["seconds", "benchmark", "wall_seconds"] {
                    m.remove(k);
                }
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    strip(&mut v);
    v
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn run_all(threads: usize, dir: &Path) -> Vec<serde_json::Value> {
    let d = |n: &str| dir.join(n).to_string_lossy().into_owned();
    let mut json = Vec::new();
    grainkit(
        threads,
        &[
            "synth",
            "--grains",
            "6",
            "--seed",
            "5",
            "--points",
            "4000",
            "--resolution",
            "10",
            "--out",
            &d("pop"),
        ],
    );
    json.push(untimed(
        &grainkit(
            threads,
            &["scan", "clean", &d("pop"), "--out", &d("clean"), "--json"],
        ),
        dir,
    ));
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "pod",
                "fit",
                &d("pop"),
                "--directions",
                "200",
                "--out",
                &d("m.gkpod"),
                "--json",
            ],
        ),
        dir,
    ));
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "generate",
                &d("m.gkpod"),
                "--count",
                "8",
                "--modes",
                "4",
                "--seed",
                "3",
                "--out",
                &d("gen"),
                "--radii",
                "--json",
            ],
        ),
        dir,
    ));
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "describe",
                &d("gen/grain_00000.ply"),
                &d("gen/grain_00001.ply"),
                &d("clean/grain_00002.ply"),
                "--json",
            ],
        ),
        dir,
    ));
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "decimate",
                &d("clean/grain_00001.ply"),
                "--faces",
                "100",
                "--out",
                &d("dec.ply"),
                "--json",
            ],
        ),
        dir,
    ));
    // A 20,480-face mesh: the queue's first costs and the fit's projections are split
    // over threads (the small grain above stays under their chunk sizes).
    grainkit(
        threads,
        &[
            "sh",
            "mesh",
            "tests/data/nist-anm/IN-coarse-anm-00005.dat",
            "--resolution",
            "32",
            "--out",
            &d("sh.ply"),
        ],
    );
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "decimate",
                &d("sh.ply"),
                "--faces",
                "1000",
                "--preserve-topology",
                "--out",
                &d("sh_dec.ply"),
                "--json",
            ],
        ),
        dir,
    ));
    json.push(untimed(
        &grainkit(
            threads,
            &[
                "dem",
                "compress",
                &d("gen"),
                "--count",
                "6",
                "--faces",
                "40",
                "--max-time",
                "0.5",
                "--compression-time",
                "0.2",
                "--section",
                "0.09",
                "--force",
                "45",
                "--csv-every",
                "5",
                "--vtk-every",
                "0",
                "--out",
                &d("dem"),
                "--json",
            ],
        ),
        dir,
    ));
    // The LMGC90 deck: the same parallel grain preparation, written as DATBOX files.
    grainkit(
        threads,
        &[
            "export",
            "lmgc90",
            &d("gen"),
            "--count",
            "8",
            "--faces",
            "40",
            "--section",
            "0.09",
            "--out",
            &d("lmgc90"),
        ],
    );
    let dem = &json[json.len() - 1];
    assert!(
        dem["wall_forces"][0].as_f64().unwrap() > 0.0,
        "the grains reach the walls"
    );
    json
}

#[test]
fn one_and_two_threads_give_identical_results() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let ja = run_all(1, a.path());
    let jb = run_all(2, b.path());
    assert_eq!(ja, jb, "JSON outputs differ between 1 and 2 threads");
    for sub in ["clean", "gen", "dem", "lmgc90"] {
        let (fa, fb) = (files(&a.path().join(sub)), files(&b.path().join(sub)));
        assert!(!fa.is_empty(), "{sub}: no files");
        let names: Vec<_> = fa.iter().map(|f| &f.0).collect();
        assert_eq!(names, fb.iter().map(|f| &f.0).collect::<Vec<_>>(), "{sub}");
        for (x, y) in fa.iter().zip(&fb) {
            if x.0 == "result.json" {
                continue; // compared above without its timings
            }
            assert!(x.1 == y.1, "{sub}/{} differs between 1 and 2 threads", x.0);
        }
    }
    for f in ["m.gkpod", "dec.ply"] {
        assert!(
            std::fs::read(a.path().join(f)).unwrap() == std::fs::read(b.path().join(f)).unwrap(),
            "{f} differs"
        );
    }
}
