//! Atomic outputs: the CLI is killed (SIGKILL) at increasing delays while it writes a large
//! mesh. Whatever the moment, the target name holds either nothing or the whole mesh, never
//! a truncated file (the writer fills `.NAME.tmp-PID-N` beside it and renames it at the end;
//! a killed run can leave that temporary file behind, never a partial NAME).

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

fn grainkit() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grainkit"))
}

fn temp_files(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains(".tmp-")
        })
        .count()
}

#[test]
fn a_killed_writer_never_leaves_a_truncated_file() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("big.ply");
    let anm =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/nist-anm/IN-coarse-anm-00005.dat");
    let st = grainkit()
        .args(["sh", "mesh"])
        .arg(&anm)
        .args(["--resolution", "120", "--out"])
        .arg(&src)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let faces = grainkit::mesh::io::read_mesh(&src).unwrap().face_count();
    assert_eq!(faces, 20 * 120 * 120);
    let out_dir = dir.path().join("out");
    std::fs::create_dir(&out_dir).unwrap();
    // One full run times the conversion; then kills land at 12 points across that time.
    let t0 = Instant::now();
    let full = grainkit()
        .arg("convert")
        .arg(&src)
        .arg(out_dir.join("full.obj"))
        .output()
        .unwrap();
    assert!(full.status.success());
    let total = t0.elapsed();
    let (mut killed_mid_write, mut completed) = (0, 0);
    let runs = 12;
    for k in 1..=runs {
        let delay = total.mul_f64(k as f64 / (runs + 1) as f64);
        let dst = out_dir.join(format!("copy_{k}.obj"));
        let mut child = grainkit()
            .arg("convert")
            .arg(&src)
            .arg(&dst)
            .spawn()
            .unwrap();
        let start = Instant::now();
        let mut writing = false;
        let mut exited = false;
        while start.elapsed() < delay {
            if child.try_wait().unwrap().is_some() {
                exited = true;
                break;
            }
            writing |= temp_files(&out_dir) > 0;
            std::thread::sleep(Duration::from_millis(1));
        }
        if !exited {
            writing |= temp_files(&out_dir) > 0;
            let _ = child.kill();
        }
        let status = child.wait().unwrap();
        if dst.exists() {
            // Present means complete: it parses to the whole mesh.
            let m = grainkit::mesh::io::read_mesh(&dst)
                .unwrap_or_else(|e| panic!("kill {k}: {} is truncated: {e}", dst.display()));
            assert_eq!(
                m.face_count(),
                faces,
                "kill {k}: partial mesh under the target name"
            );
            completed += 1;
        } else {
            assert!(!status.success(), "kill {k}: success without the file");
            if writing {
                killed_mid_write += 1;
            }
        }
        // Clear the temporary files of killed runs.
        for e in std::fs::read_dir(&out_dir).unwrap() {
            let p = e.unwrap().path();
            if p.to_string_lossy().contains(".tmp-") {
                std::fs::remove_file(p).unwrap();
            }
        }
    }
    eprintln!(
        "{runs} kills over {total:?}: {killed_mid_write} while writing, {completed} after the rename"
    );
    assert!(killed_mid_write >= 1, "no kill landed during the write");
}
