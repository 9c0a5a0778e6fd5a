//! LMGC90 decks against a DATBOX that LMGC90's own pre-processor wrote
//! (tests/data/lmgc90-datbox: pylmgc90.pre.writeDatbox on make_golden.py) and against what
//! LMGC90 computed on it (run_golden.out).

use grainkit::dem::lmgc90::convert::{scene_from_deck, Placement, RunOptions};
use grainkit::dem::lmgc90::format::{parse_real, real, Exp};
use grainkit::dem::lmgc90::read::read_datbox;
use grainkit::dem::lmgc90::write::{write_datbox, FILES};
use grainkit::dem::lmgc90::{
    ContactLaw, Contactor, Deck, DeckBody, DrivenDof, DrivenKind, Material, SeeTable,
};
use grainkit::dem::solver::NlgsOptions;
use grainkit::mesh::TriMesh;
use std::path::{Path, PathBuf};

fn reference() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lmgc90-datbox/DATBOX")
}

/// Split a line into its fixed text and its numbers (a run of digits with an optional sign,
/// point and exponent), keeping where each starts: the layout is the text and the positions.
fn fields(line: &str) -> (String, Vec<(usize, f64)>) {
    let re_num = |s: &str| -> Option<usize> {
        // The longest prefix of s that parses as a Fortran real or an integer.
        let b = s.as_bytes();
        let mut end = 0;
        for k in 1..=s.len().min(16) {
            let t = &s[..k];
            if (b[0] as char == '-' || b[0].is_ascii_digit()) && parse_real(t).is_some() {
                end = k;
            }
        }
        (end > 0).then_some(end)
    };
    let mut text = String::new();
    let mut nums = Vec::new();
    let mut i = 0;
    while i < line.len() {
        let rest = &line[i..];
        let prev_alnum = i > 0 && line.as_bytes()[i - 1].is_ascii_alphanumeric();
        match (!prev_alnum).then(|| re_num(rest)).flatten() {
            Some(n) => {
                // A number is placed by where it ends (fields are right-aligned); the space that
                // stands for a plus sign after a key belongs to it.
                if text.ends_with("= ") {
                    text.pop();
                }
                nums.push((i + n, parse_real(&rest[..n]).unwrap()));
                text.push('#');
                i += n;
            }
            _ => {
                let c = rest.chars().next().unwrap();
                text.push(c);
                i += c.len_utf8();
            }
        }
    }
    (text, nums)
}

/// Every line of `ours` has the same fixed text, number positions and (to `tol` relative, 1e-12
/// absolute) numbers as `theirs`.
fn same_layout(file: &str, ours: &str, theirs: &str, tol: f64) {
    let (a, b): (Vec<&str>, Vec<&str>) = (ours.lines().collect(), theirs.lines().collect());
    assert_eq!(a.len(), b.len(), "{file}: line count\n{ours}");
    for (n, (x, y)) in a.iter().zip(&b).enumerate() {
        let ((tx, nx), (ty, ny)) = (fields(x), fields(y));
        assert_eq!(tx, ty, "{file}:{}: text\n ours {x:?}\n lmgc {y:?}", n + 1);
        assert_eq!(nx.len(), ny.len(), "{file}:{}", n + 1);
        for ((px, vx), (py, vy)) in nx.iter().zip(&ny) {
            assert_eq!(
                px,
                py,
                "{file}:{}: a number one column off\n{x}\n{y}",
                n + 1
            );
            assert!(
                (vx - vy).abs() <= tol * vy.abs() + 1e-12,
                "{file}:{}: {vx} vs {vy}",
                n + 1
            );
        }
    }
    assert_eq!(
        ours.ends_with('\n'),
        theirs.ends_with('\n'),
        "{file}: final newline"
    );
}

#[test]
fn the_reference_datbox_reads_back_and_writes_out_byte_for_byte() {
    let deck = read_datbox(&reference()).unwrap();
    assert_eq!(deck.bodies.len(), 4);
    assert_eq!(deck.materials.len(), 2);
    assert_eq!(deck.laws.len(), 2);
    assert_eq!(deck.see.len(), 2);
    let dir = tempfile::tempdir().unwrap();
    write_datbox(&deck, dir.path()).unwrap();
    for f in FILES {
        let ours = std::fs::read_to_string(dir.path().join(f)).unwrap();
        let theirs = std::fs::read_to_string(reference().join(f)).unwrap();
        assert_eq!(ours, theirs, "{f} differs from LMGC90's");
    }
}

/// make_golden.py's deck, built as grainkit builds one: masses and inertia from the meshes.
fn golden_deck() -> Deck {
    let h = 0.01;
    let cube_v: Vec<[f64; 3]> = (0..8)
        .map(|i| {
            let s = |b: usize| if i >> (2 - b) & 1 == 1 { h } else { -h };
            [s(0), s(1), s(2)]
        })
        .collect();
    let cube_f = vec![
        [1, 2, 4],
        [1, 4, 3],
        [5, 7, 8],
        [5, 8, 6],
        [1, 5, 6],
        [1, 6, 2],
        [3, 4, 8],
        [3, 8, 7],
        [1, 3, 7],
        [1, 7, 5],
        [2, 6, 8],
        [2, 8, 4],
    ];
    let tet_v = vec![
        [0.012, 0.0, -0.006],
        [-0.006, 0.0104, -0.006],
        [-0.006, -0.0104, -0.006],
        [0.0, 0.0, 0.012],
    ];
    let tet_f = vec![[1, 3, 2], [1, 2, 4], [2, 3, 4], [3, 1, 4]];
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let polyr = |center: [f64; 3], v: Vec<[f64; 3]>, f: Vec<[usize; 3]>| {
        let faces: Vec<[u32; 3]> = f.iter().map(|t| t.map(|i| i as u32 - 1)).collect();
        let mp =
            grainkit::geometry::mass::mass_properties(&TriMesh::new(v.clone(), faces).unwrap())
                .unwrap();
        let c = mp.centroid;
        // Inertia about the centroid per unit density: these shapes' tensors are diagonal.
        let axis_moment = |k: usize| {
            mp.principal_axes
                .iter()
                .zip(mp.principal_moments)
                .map(|(a, m)| a[k] * a[k] * m)
                .sum::<f64>()
        };
        DeckBody {
            material: "STONE".into(),
            avrd: (0.75 * mp.volume / std::f64::consts::PI).cbrt(),
            inertia: [axis_moment(0), axis_moment(1), axis_moment(2)],
            node: [0, 1, 2].map(|k| center[k] + c[k]),
            displacement: [0.0; 6],
            velocity: [0.0; 6],
            frame: identity,
            contactor: Contactor::Polyr {
                color: "BLUEx".into(),
                vertices: v.iter().map(|p| [0, 1, 2].map(|k| p[k] - c[k])).collect(),
                faces: f,
            },
            driven: Vec::new(),
        }
    };
    let plan = |z: f64, driven: Vec<DrivenDof>| {
        let (a, b, c) = (0.1_f64, 0.1_f64, 0.005_f64);
        let v = 8.0 * a * b * c;
        DeckBody {
            material: "WALLx".into(),
            avrd: (0.75 * v / std::f64::consts::PI).cbrt(),
            inertia: [
                v * (b * b + c * c) / 3.0,
                v * (a * a + c * c) / 3.0,
                v * (a * a + b * b) / 3.0,
            ],
            node: [0.05, 0.05, z],
            displacement: [0.0; 6],
            velocity: [0.0; 6],
            frame: identity,
            contactor: Contactor::Planx {
                color: "WALLx".into(),
                axes: [a, b, c],
            },
            driven,
        }
    };
    let held = |free: Option<usize>| -> Vec<DrivenDof> {
        (1..=6)
            .filter(|d| Some(*d) != free)
            .map(|d| DrivenDof::constant(DrivenKind::Velocity, d, 0.0))
            .chain(free.map(|d| DrivenDof::constant(DrivenKind::Force, d, -500.0)))
            .collect()
    };
    let see = |law: &str, an: &str, ancol: &str| SeeTable {
        candidate: ["RBDY3".into(), "POLYR".into(), "BLUEx".into()],
        law: law.into(),
        antagonist: ["RBDY3".into(), an.into(), ancol.into()],
        alert: 1e-3,
    };
    Deck {
        bodies: vec![
            polyr([0.03, 0.03, 0.012], cube_v, cube_f),
            polyr([0.07, 0.05, 0.015], tet_v, tet_f),
            plan(-0.005, held(None)),
            plan(0.04, held(Some(3))),
        ],
        materials: vec![
            Material {
                name: "STONE".into(),
                density: 2700.0,
            },
            Material {
                name: "WALLx".into(),
                density: 7800.0,
            },
        ],
        laws: vec![
            ContactLaw {
                name: "iqsg0".into(),
                law: "IQS_CLB".into(),
                friction: 0.3,
            },
            ContactLaw {
                name: "iqsw0".into(),
                law: "IQS_CLB".into(),
                friction: 0.0,
            },
        ],
        see: vec![
            see("iqsg0", "POLYR", "BLUEx"),
            see("iqsw0", "PLANx", "WALLx"),
        ],
        gravity: [0.0; 3],
    }
}

#[test]
fn the_writer_lays_out_every_file_as_lmgc90s_preprocessor_field_by_field() {
    let dir = tempfile::tempdir().unwrap();
    write_datbox(&golden_deck(), dir.path()).unwrap();
    for f in FILES {
        let ours = std::fs::read_to_string(dir.path().join(f)).unwrap();
        let theirs = std::fs::read_to_string(reference().join(f)).unwrap();
        // Values computed here from the meshes agree with LMGC90's to its 8 digits.
        same_layout(f, &ours, &theirs, 2e-7);
    }
}

#[test]
fn a_field_one_column_off_is_an_error_naming_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    for f in FILES {
        std::fs::copy(reference().join(f), dir.path().join(f)).unwrap();
    }
    let bodies = std::fs::read_to_string(reference().join("BODIES.DAT")).unwrap();
    // The first node line shifted right by one column.
    let shifted = bodies.replacen(" NO6xx      1 ", " NO6xx       1 ", 1);
    std::fs::write(dir.path().join("BODIES.DAT"), shifted).unwrap();
    let e = read_datbox(dir.path()).unwrap_err().to_string();
    assert!(e.contains("BODIES.DAT") && e.contains(":7"), "{e}");
    std::fs::copy(
        reference().join("BODIES.DAT"),
        dir.path().join("BODIES.DAT"),
    )
    .unwrap();
    let tact = std::fs::read_to_string(reference().join("TACT_BEHAV.DAT")).unwrap();
    // The old writer's law line: fric= inside the law name's columns.
    std::fs::write(
        dir.path().join("TACT_BEHAV.DAT"),
        tact.replace(
            " iqsg0  IQS_CLB                         fric=",
            " iqsg0  IQS_CLB                fric=         ",
        ),
    )
    .unwrap();
    assert!(read_datbox(dir.path()).is_err());
    assert_eq!(real(-5e2, Exp::Lower), "-5.0000000e+02");
}

#[test]
fn the_reference_deck_runs_to_the_state_lmgc90_reached() {
    // run_golden.py: dt 1e-4, θ 0.5, 2000 steps; LMGC90 printed the upper plate's centre at
    // z = 0.024999940684864146 from step 500 on, 0 PRPRx and 11 PRPLx contacts: LMGC90 counts
    // each contact point within the alert distance, loaded or not (cube–floor 4, cube–plate 4,
    // tetrahedron–floor 3).
    let deck = read_datbox(&reference()).unwrap();
    // The library's default run is run_golden.py's.
    let settings = RunOptions::default();
    let s = settings.solver;
    assert_eq!(
        (s.dt, s.theta, s.tolerance, s.max_iterations),
        (1e-4, 0.5, 1.666e-5, 1000)
    );
    let mut d = scene_from_deck(&deck, &settings).unwrap();
    assert_eq!(
        d.placement,
        vec![
            Placement::Grain(0),
            Placement::Grain(1),
            Placement::Wall(0),
            Placement::Wall(1)
        ]
    );
    let top_centre = |d: &grainkit::dem::lmgc90::convert::DeckScene| {
        let w = &d.scene.walls[1];
        w.origin[2] - w.normal[2] * d.plate_offsets[1]
    };
    assert!((top_centre(&d) - 0.04).abs() < 1e-12);
    let mut energy = grainkit::dem::energy::Audit::new(&d.scene);
    for step in 1..=2000 {
        d.scene.step().unwrap();
        energy.record(&d.scene).unwrap();
        if step % 500 == 0 {
            let z = top_centre(&d);
            let (grain_grain, grain_wall) = d.scene.contact_points();
            assert!((z - 0.025).abs() < 1e-5, "step {step}: top at {z}");
            assert_eq!(grain_wall, 11, "step {step}: grain-wall points");
            assert_eq!(grain_grain, 0, "step {step}: grain-grain points");
        }
    }
}

#[test]
fn a_deck_grainkit_cannot_represent_is_refused_not_approximated() {
    let deck = read_datbox(&reference()).unwrap();
    let settings = RunOptions {
        solver: NlgsOptions::default(),
        points: grainkit::dem::contact::PointRule::Tolerance(1e-3),
        gravity: None,
        cell: None,
    };
    // Two grain colours under laws of different friction: a scene has one grain friction.
    let mut two = deck.clone();
    two.laws.push(ContactLaw {
        name: "iqsg1".into(),
        law: "IQS_CLB".into(),
        friction: 0.5,
    });
    let mut s = two.see[0].clone();
    s.law = "iqsg1".into();
    s.antagonist[2] = "REDxx".into();
    two.see.push(s);
    let e = scene_from_deck(&two, &settings).unwrap_err().to_string();
    assert!(e.contains("friction 0.3 and 0.5"), "{e}");
    // A POLYR driven at a velocity other than rest.
    let mut moving = deck.clone();
    moving.bodies[0].driven = vec![DrivenDof::constant(DrivenKind::Velocity, 3, -0.1)];
    assert!(scene_from_deck(&moving, &settings).is_err());
    // The upper plate driven by a force along x, not its normal.
    let mut sideways = deck;
    for d in &mut sideways.bodies[3].driven {
        d.kind = if d.dof == 1 {
            DrivenKind::Force
        } else {
            DrivenKind::Velocity
        };
    }
    assert!(scene_from_deck(&sideways, &settings).is_err());
}

fn restart() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/lmgc90-restart")
}

/// One interaction of LMGC90's Vloc_Rloc.LAST, per body pair: its smallest point gapTT,
/// its largest point normal force (rln/H, N) and the normal of its first point (from the
/// antagonist to the candidate).
struct Lmgc90Pair {
    candidate: usize,
    antagonist: usize,
    gap: f64,
    rln: f64,
    normal: nalgebra::Vector3<f64>,
}

/// The interactions of kind `kind` (PRPLx: grain–plate, PRPRx: grain–grain), points of one
/// body pair merged.
fn lmgc90_pairs(text: &str, kind: &str) -> Vec<Lmgc90Pair> {
    let mut out: Vec<Lmgc90Pair> = Vec::new();
    for block in text.split("$icdan").skip(1) {
        let lines: Vec<&str> = block.lines().collect();
        if !lines[0].trim_start().starts_with(kind) {
            continue;
        }
        let f: Vec<&str> = lines[2].split_whitespace().collect();
        let (candidate, antagonist) = (f[1].parse().unwrap(), f[7].parse().unwrap());
        let value = |key: &str| {
            block
                .lines()
                .find_map(|l| l.split(key).nth(1))
                .and_then(|g| parse_real(g.split_whitespace().next().unwrap()))
                .unwrap_or_else(|| panic!("{key} in {kind} {candidate}–{antagonist}"))
        };
        let (gap, rln) = (value("gapTT"), value("rln/H"));
        match out
            .iter_mut()
            .find(|e| e.candidate == candidate && e.antagonist == antagonist)
        {
            Some(e) => {
                e.gap = e.gap.min(gap);
                e.rln = e.rln.max(rln);
            }
            None => out.push(Lmgc90Pair {
                candidate,
                antagonist,
                gap,
                rln,
                normal: nalgebra::Vector3::new(value("n(1)="), value("n(2)="), value("n(3)=")),
            }),
        }
    }
    out
}

/// grainkit's contact of grains `i` and `j` of a periodic scene (cell side `l`): the
/// nearest of j's images, by the exact separating-axis gap; `None` beyond `alert`.
fn periodic_contact(
    d: &grainkit::dem::lmgc90::convert::DeckScene,
    i: usize,
    j: usize,
    l: f64,
    alert: f64,
) -> Option<grainkit::dem::contact::Contact> {
    let (ga, gb) = (&d.scene.grains[i], &d.scene.grains[j]);
    let pa = grainkit::dem::contact::Placed::new(&ga.body, &ga.pose);
    (-1..=1)
        .flat_map(|x| (-1..=1).map(move |y| (x, y)))
        .filter_map(|(x, y)| {
            let mut pose = gb.pose;
            pose.position += nalgebra::Vector3::new(x as f64 * l, y as f64 * l, 0.0);
            let pb = grainkit::dem::contact::Placed::new(&gb.body, &pose);
            grainkit::dem::contact::contact(&pa, &pb, alert)
        })
        .min_by(|x, y| x.gap.total_cmp(&y.gap))
}

/// LMGC90's record of the state it reached (DOF.LAST: displacements, velocities and the
/// rotated frames, none of which a fresh deck's DOF.INI exercises) read into the deck: every
/// grain–plate gap LMGC90 wrote in Vloc_Rloc.LAST is the distance of the grain's extreme
/// vertex to the plate in grainkit's scene of that state. From that state grainkit's solver
/// finds LMGC90's loose grains: x0 over the next 0.02 s is LMGC90's (0.275), far from the
/// 0.025 of grainkit's own run of the deck, so the codes differ in the state they reach,
/// not in how they count rattlers.
#[test]
fn lmgc90s_final_state_reads_back_with_its_plate_gaps() {
    let dir = restart();
    let mut deck = read_datbox(&dir.join("DATBOX")).unwrap();
    grainkit::dem::lmgc90::read::read_dof_into(&mut deck, &dir.join("OUTBOX/DOF.LAST")).unwrap();
    assert!(deck.bodies[0].frame[0][0] < 0.8, "grain 1 turned by LMGC90");
    let l = 0.11700158136861565;
    let settings = RunOptions {
        solver: NlgsOptions {
            dt: 2e-4,
            tolerance: 1.666e-5,
            max_iterations: 400,
            ..NlgsOptions::default()
        },
        points: grainkit::dem::contact::PointRule::LMGC90,
        gravity: Some([0.0; 3]),
        cell: Some(grainkit::dem::broad::PeriodicCell { lx: l, ly: l }),
    };
    let mut d = scene_from_deck(&deck, &settings).unwrap();
    let text = std::fs::read_to_string(dir.join("OUTBOX/Vloc_Rloc.LAST")).unwrap();
    let gaps = lmgc90_pairs(&text, "PRPLx");
    assert!(gaps.len() >= 30, "{} grain–plate contacts", gaps.len());
    let mut worst = 0.0f64;
    for e in &gaps {
        let (grain, plate, lmgc90) = (e.candidate, e.antagonist, e.gap);
        let Placement::Grain(i) = d.placement[grain - 1] else {
            panic!("body {grain} is a grain")
        };
        let Placement::Wall(k) = d.placement[plate - 1] else {
            panic!("body {plate} is a plate")
        };
        let (g, w) = (&d.scene.grains[i], &d.scene.walls[k]);
        let ours = g
            .body
            .vertices
            .iter()
            .map(|v| {
                // The gapTT LMGC90 stores is θ dt ahead of the step's end, which DOF.LAST
                // holds: at X_end + θ dt V_end (θ = 1/2).
                let x = g.pose.apply(v);
                let r = x - g.pose.position;
                let ahead = 0.5 * 2e-4 * (g.velocity + g.spin.cross(&r));
                (x + ahead - w.origin).dot(&w.normal)
            })
            .fold(f64::INFINITY, f64::min);
        worst = worst.max((ours - lmgc90).abs());
    }
    // DOF.LAST and Vloc_Rloc.LAST print 7 and 8 significant digits (~1e-9 m on positions
    // and gaps here); the grains are 20 mm across.
    assert!(
        worst < 2e-8,
        "largest grain–plate gap difference {worst:e} m"
    );
    println!(
        "{} grain–plate gaps of LMGC90: largest difference {worst:.1e} m",
        gaps.len()
    );
    // Grain pairs: grainkit's exact separating-axis gap of the nearest periodic image
    // against the gap of LMGC90's PRPRx (its Cundall common plane).
    let mut diffs = Vec::new();
    for e in lmgc90_pairs(&text, "PRPRx") {
        let (Placement::Grain(i), Placement::Grain(j)) =
            (d.placement[e.candidate - 1], d.placement[e.antagonist - 1])
        else {
            panic!("bodies {} and {} are grains", e.candidate, e.antagonist)
        };
        let (ours, lmgc90) = (
            periodic_contact(&d, i, j, l, 5e-3).map_or(f64::INFINITY, |c| c.gap),
            e.gap,
        );
        diffs.push((ours - lmgc90).abs());
    }
    diffs.sort_by(f64::total_cmp);
    let median = diffs[diffs.len() / 2];
    let far = diffs.iter().filter(|&&x| x > 1e-4).count();
    println!(
        "{} grain pairs: median gap difference {median:.1e} m; {far} differ by more than \
         0.1 mm (largest {:.2e} m)",
        diffs.len(),
        diffs.last().unwrap()
    );
    assert!(
        median < 2e-5,
        "median grain–grain gap difference {median:e}"
    );
    let mut loads = grainkit::dem::contact_loads::LoadWindow::new(100);
    for _ in 0..100 {
        d.scene.step().unwrap();
        loads.push(&d.scene);
    }
    let window =
        grainkit::dem::compression::packing_of(&d.scene, &loads.loads(), Default::default());
    assert!(
        (0.2..0.6).contains(&window.rattler_fraction),
        "x0 over the window {}",
        window.rattler_fraction
    );
}

/// The grain pairs that carry a force in an LMGC90 run's final state, against grainkit's
/// exact separating-axis gap of the same two grains in the same state: how many LMGC90 holds
/// apart (it loads them while they are separated) and how many it lets overlap. Run on a
/// deck that `command.py` has run: `GRAINKIT_LMGC90_STATE=DECK cargo test --release --test
/// lmgc90 -- --ignored --nocapture holds_apart` (DECK holds DATBOX, OUTBOX/DOF.LAST,
/// OUTBOX/Vloc_Rloc.LAST and command.py, whose LX is the periodic cell's side).
#[test]
#[ignore]
fn the_pairs_lmgc90_holds_apart_in_its_final_state() {
    let Ok(dir) = std::env::var("GRAINKIT_LMGC90_STATE") else {
        println!("SKIPPED: set GRAINKIT_LMGC90_STATE to a deck that LMGC90 ran");
        return;
    };
    let dir = PathBuf::from(dir);
    let command = std::fs::read_to_string(dir.join("command.py")).unwrap();
    let l: f64 = command
        .lines()
        .find_map(|c| c.strip_prefix("LX, LY = "))
        .and_then(|c| c.split(',').next())
        .and_then(|c| c.trim().parse().ok())
        .expect("LX in command.py");
    let mut deck = read_datbox(&dir.join("DATBOX")).unwrap();
    grainkit::dem::lmgc90::read::read_dof_into(&mut deck, &dir.join("OUTBOX/DOF.LAST")).unwrap();
    let settings = RunOptions {
        solver: NlgsOptions::default(),
        points: grainkit::dem::contact::PointRule::GRAINKIT,
        gravity: Some([0.0; 3]),
        cell: Some(grainkit::dem::broad::PeriodicCell { lx: l, ly: l }),
    };
    let d = scene_from_deck(&deck, &settings).unwrap();
    let text = std::fs::read_to_string(dir.join("OUTBOX/Vloc_Rloc.LAST")).unwrap();
    let diameter = {
        let v: f64 =
            d.scene.grains.iter().map(|g| g.body.volume).sum::<f64>() / d.scene.grains.len() as f64;
        (6.0 * v / std::f64::consts::PI).cbrt()
    };
    let (mut loaded, mut apart, mut overlap, mut angles) = (0, Vec::new(), Vec::new(), Vec::new());
    for e in lmgc90_pairs(&text, "PRPRx") {
        if e.rln <= 0.0 {
            continue;
        }
        let (Placement::Grain(i), Placement::Grain(j)) =
            (d.placement[e.candidate - 1], d.placement[e.antagonist - 1])
        else {
            panic!("bodies {} and {} are grains", e.candidate, e.antagonist)
        };
        let Some(c) = periodic_contact(&d, i, j, l, 0.2 * diameter) else {
            panic!(
                "grains {} and {}, loaded by LMGC90, are more than 0.2 D apart",
                e.candidate, e.antagonist
            )
        };
        let exact = c.gap;
        // LMGC90's normal points from the antagonist to the candidate, grainkit's from A to B.
        angles.push(
            c.normal
                .dot(&-e.normal)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
        );
        loaded += 1;
        if exact > 0.0 {
            apart.push(exact / diameter);
        } else {
            overlap.push(-exact / diameter);
        }
    }
    assert!(loaded > 0, "no loaded grain pair in {}", dir.display());
    let mut gaps: Vec<f64> = apart.iter().chain(&overlap).copied().collect();
    gaps.sort_by(f64::total_cmp);
    let describe = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let over = |t: f64| v.iter().filter(|&&x| x > t).count();
        format!(
            "{} (median {:.2e} D, {} beyond 0.5 % of D, {} beyond 2 %, largest {:.3} D)",
            v.len(),
            v.get(v.len() / 2).copied().unwrap_or(0.0),
            over(0.005),
            over(0.02),
            v.last().copied().unwrap_or(0.0)
        )
    };
    angles.sort_by(f64::total_cmp);
    let beyond = |t: f64| angles.iter().filter(|&&x| x > t).count();
    println!(
        "{loaded} grain pairs carry a force in LMGC90's state (D = {:.2} mm): apart in grainkit's \
         exact geometry {}; overlapping {}; the angle between LMGC90's common-plane normal and \
         grainkit's: median {:.2}°, {} beyond 5°, {} beyond 20°, largest {:.1}°",
        diameter * 1e3,
        describe(&mut apart),
        describe(&mut overlap),
        angles[angles.len() / 2],
        beyond(5.0),
        beyond(20.0),
        angles.last().unwrap()
    );
    // What the comparison rests on: the state is read as LMGC90 left it, so the pairs it
    // loads touch in exact geometry (measured: a median 6e-5 D on the full-size decks) and
    // most normals agree (median 0.04°); a frame or a periodic shift read wrong moves both.
    let median_gap = gaps[gaps.len() / 2];
    assert!(
        median_gap < 1e-3,
        "loaded pairs a median {median_gap:e} D from touching"
    );
    let median_angle = angles[angles.len() / 2];
    assert!(median_angle < 1.0, "normals a median {median_angle}° apart");
}
