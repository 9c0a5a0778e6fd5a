//! The scripts `grainkit export lmgc90` writes, run in a real LMGC90 (pylmgc90 built from
//! LMGC90's source; docs/dem.md says how): `gen_sample.py` rebuilds the DATBOX with LMGC90's
//! pre-processor, and its files must equal grainkit's; `command.py` compresses the exported
//! deck to equilibrium, and its result must agree with `grainkit dem compress` on the same
//! deck.
//!
//! They run when `GRAINKIT_PYLMGC90` names the folder holding the `pylmgc90` package
//! (`GRAINKIT_PYTHON`: the Python it was built for, `python3` by default); otherwise each
//! test prints `SKIPPED: LMGC90 tests (set GRAINKIT_PYLMGC90)` and passes. They are
//! `#[ignore]`d in the plain `cargo test` (minutes each in a debug build); the test command
//! runs them in release with `--ignored`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn pylmgc90() -> Option<PathBuf> {
    match std::env::var_os("GRAINKIT_PYLMGC90") {
        Some(d) if !d.is_empty() => Some(PathBuf::from(d)),
        _ => {
            println!("SKIPPED: LMGC90 tests (set GRAINKIT_PYLMGC90)");
            None
        }
    }
}

fn grainkit(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_grainkit"))
        .args(args)
        .output()
        .expect("run grainkit");
    assert!(
        out.status.success(),
        "grainkit {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Run a script of the deck folder in LMGC90's Python, as a user would: from that folder.
fn python(lmgc90: &Path, dir: &Path, args: &[&str]) -> String {
    let exe = std::env::var("GRAINKIT_PYTHON").unwrap_or_else(|_| "python3".into());
    let out = Command::new(exe)
        .args(args)
        .current_dir(dir)
        .env("PYTHONPATH", lmgc90)
        .output()
        .expect("run python");
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "python {args:?} in {dir:?}:\n{text}");
    text
}

/// `grainkit synth --grains n --seed s`, exported as a deck and compressed by grainkit: the
/// deck folder and `dem compress --json`'s result.
fn deck(root: &Path, n: usize, seed: u64, friction: f64) -> (PathBuf, Value) {
    let grains = root.join("grains");
    let deck = root.join("deck");
    let (n, seed, mu) = (n.to_string(), seed.to_string(), friction.to_string());
    let g = grains.to_str().unwrap();
    grainkit(&["synth", "--grains", &n, "--seed", &seed, "--out", g]);
    let datbox = deck.join("DATBOX");
    let common = ["--count", &n, "--friction", &mu];
    let mut export = vec!["export", "lmgc90", g, "--out", datbox.to_str().unwrap()];
    export.extend(common);
    grainkit(&export);
    let out = root.join("grainkit");
    let mut compress = vec![
        "dem",
        "compress",
        g,
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    compress.extend(common);
    compress.extend(["--vtk-every", "0"]);
    let r: Value = serde_json::from_str(&grainkit(&compress)).unwrap();
    (deck, r)
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The reals of a DATBOX file, in order (`coo1=-8.0E-03` gives -8.0E-03).
fn reals(text: &str) -> Vec<f64> {
    text.replace('=', " ")
        .split_whitespace()
        .filter_map(|w| w.parse::<f64>().ok())
        .collect()
}

#[test]
#[ignore = "runs LMGC90: GRAINKIT_PYLMGC90=DIR cargo test --release --test lmgc90_pylmgc90 -- --ignored"]
fn gen_sample_rebuilds_the_exported_datbox_in_lmgc90s_pre_processor() {
    let Some(lmgc90) = pylmgc90() else { return };
    let root = tempfile::tempdir().unwrap();
    let (deck, _) = deck(root.path(), 12, 3, 0.3);
    python(&lmgc90, &deck, &["gen_sample.py", "PRE"]);
    let (ours, pre) = (deck.join("DATBOX"), deck.join("PRE"));
    for f in [
        "DRV_DOF.DAT",
        "TACT_BEHAV.DAT",
        "POSTPRO.DAT",
        "Vloc_Rloc.INI",
    ] {
        let a = std::fs::read_to_string(ours.join(f)).unwrap();
        let b = std::fs::read_to_string(pre.join(f)).unwrap();
        assert_eq!(a, b, "{f} differs from LMGC90's pre-processor's");
    }
    // BODIES.DAT and DOF.INI: the same numbers up to the sign of a principal axis (each
    // pre-processor picks its own eigenvector signs) and the last digit.
    for f in ["BODIES.DAT", "DOF.INI"] {
        let a = reals(&std::fs::read_to_string(ours.join(f)).unwrap());
        let b = reals(&std::fs::read_to_string(pre.join(f)).unwrap());
        assert_eq!(
            a.len(),
            b.len(),
            "{f}: {} numbers against {}",
            a.len(),
            b.len()
        );
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x.abs() - y.abs()).abs() / x.abs().max(1e-3))
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{f}: relative difference up to {worst:e}");
    }
    // BULK_BEHAV.DAT: the same laws, in the pre-processor's order.
    let lines = |d: &Path| {
        let t = std::fs::read_to_string(d.join("BULK_BEHAV.DAT")).unwrap();
        let mut v: Vec<String> = t.lines().map(str::to_string).collect();
        v.sort();
        v
    };
    assert_eq!(lines(&ours), lines(&pre), "BULK_BEHAV.DAT's laws differ");
    assert_eq!(files(&ours), files(&pre), "the DATBOX files differ");
}

#[test]
#[ignore = "runs LMGC90: GRAINKIT_PYLMGC90=DIR cargo test --release --test lmgc90_pylmgc90 -- --ignored"]
fn command_py_compresses_the_exported_deck_to_equilibrium_as_grainkit_does() {
    let Some(lmgc90) = pylmgc90() else { return };
    let root = tempfile::tempdir().unwrap();
    let (deck, ours) = deck(root.path(), 40, 3, 0.3);
    python(&lmgc90, &deck, &["command.py", "--threads", "1", "--quiet"]);
    let text = std::fs::read_to_string(deck.join("lmgc90_result.json")).unwrap();
    let theirs: Value = serde_json::from_str(&text).unwrap();
    println!("LMGC90: {theirs}\ngrainkit: {ours}");
    // The keys of `dem compress --json` that a compression result has in both codes.
    for k in [
        "grains",
        "equilibrium",
        "time",
        "steps",
        "solid_fraction",
        "z1",
        "z2",
        "z3",
        "z_lmgc90",
        "z_loaded",
        "rattler_fraction",
        "rattler_fraction_below_two",
        "connectivity",
        "window",
        "wall_forces",
        "mean_diameter",
    ] {
        assert!(theirs.get(k).is_some(), "lmgc90_result.json lacks {k}");
        assert!(ours.get(k).is_some(), "dem compress --json lacks {k}");
    }
    for k in [
        "seconds_per_step",
        "contact_points_per_step",
        "nlgs_iterations_per_step",
    ] {
        assert!(theirs["benchmark"][k].as_f64().unwrap() > 0.0, "{k}");
        assert!(ours["benchmark"][k].as_f64().unwrap() > 0.0, "{k}");
    }
    assert_eq!(
        theirs["equilibrium"], true,
        "LMGC90 did not reach equilibrium"
    );
    assert_eq!(ours["equilibrium"], true);
    let f0 = theirs["force"].as_f64().unwrap();
    for f in theirs["wall_forces"].as_array().unwrap() {
        let f = f.as_f64().unwrap();
        assert!(
            (f - f0).abs() < 0.02 * f0,
            "LMGC90's wall force {f} against F0 {f0}"
        );
    }
    // One deck is one chaotic trajectory in each code: at 30 grains one trajectory's ρ
    // scatters with σ ≈ 0.014 (the loading-rate test's 16 deposits), so two independent
    // ones differ by σ ≈ 0.02: 0.05 is 2.5 σ. x0 within 6 of the 40 grains.
    let rho = |v: &Value| v["solid_fraction"].as_f64().unwrap();
    // x0 with the contacts' loads averaged over the equilibrium window: at one step the
    // chatter of resting contacts decides it (LMGC90's last step can leave half the grains
    // unloaded).
    let x0 = |v: &Value| v["window"]["rattler_fraction"].as_f64().unwrap();
    assert!(
        (rho(&theirs) - rho(&ours)).abs() < 0.05,
        "ρ {} (LMGC90) against {} (grainkit)",
        rho(&theirs),
        rho(&ours)
    );
    assert!(
        (x0(&theirs) - x0(&ours)).abs() < 0.15,
        "x0 {} (LMGC90) against {} (grainkit)",
        x0(&theirs),
        x0(&ours)
    );
    let series = std::fs::read_to_string(deck.join("lmgc90_timeseries.csv")).unwrap();
    assert!(series.lines().count() > 10 && series.starts_with("step,time,solid_fraction"));
}
