//! `study::generation` on a reduced case: the comparison of a sample with
//! itself is exact, and on built-in crushed rock the study tells truncation from
//! generation: at few modes the generated grains match the scanned grains reconstructed
//! with those modes, and differ from the full scanned grains in convexity (a truncated POD
//! smooths the hollows away), which the two KS columns must show.

use grainkit::study::generation::{
    bar, compare, distinctness, study_builtin, summarize, Method, StudyOptions, DESCRIPTORS,
};
use grainkit::synth::SynthOptions;

#[test]
fn a_sample_compared_with_itself_is_identical() {
    let rows: Vec<[f64; 12]> = (0..30)
        .map(|i| std::array::from_fn(|c| (i * 7 + c * 3) as f64 % 11.0 + c as f64))
        .collect();
    let r = compare(&rows, &rows, &rows).unwrap();
    assert_eq!(r.len(), 12);
    for (c, x) in r.iter().enumerate() {
        assert_eq!(x.descriptor, DESCRIPTORS[c]);
        assert_eq!(x.d_k, 0.0);
        assert_eq!(x.p_all, 1.0);
        assert!((x.mean_ratio - 1.0).abs() < 1e-12 && (x.sd_ratio - 1.0).abs() < 1e-12);
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn the_study_separates_truncation_from_generation() {
    let o = StudyOptions {
        modes: vec![4, 100],
        methods: vec![Method::Kde, Method::Gaussian],
        generated: 120,
        directions: 400,
        plom: Default::default(),
    };
    let cells = study_builtin(&SynthOptions::default(), 60, 1, &o).unwrap();
    // k = 100 exceeds the 60 grains' modes and is skipped; two methods at k = 4.
    assert_eq!(cells.len(), 2);
    for c in &cells {
        assert_eq!((c.grains, c.modes, c.generated), (60, 4, 120));
        let row = |name: &str| c.rows.iter().find(|r| r.descriptor == name).unwrap();
        let (conv, vol) = (row("convexity"), row("volume"));
        eprintln!(
            "{:?} k=4: convexity p {:.3} (vs k) {:.2e} (vs all), volume p {:.3} / {:.3}, \
             volume sd ratio {:.2}",
            c.method, conv.p_k, conv.p_all, vol.p_k, vol.p_all, vol.sd_ratio
        );
        // Four modes smooth the crushed grains: generated grains are far more convex than
        // the scanned ones, and the KS against the scanned grains at all modes says so.
        // and against the scanned grains at k modes they agree.
        assert!(conv.p_all < 1e-6, "{}", conv.p_all);
        assert!(conv.p_k > 0.01 && (conv.mean_ratio - 1.0).abs() < 0.02);
        // Sizes are carried by the first modes: volumes match at k and at all modes.
        assert!(vol.p_k > 0.01 && vol.p_all > 0.01);
        assert!((vol.mean_ratio - 1.0).abs() < 0.1);
        // Covariance-preserving generators keep the spread of the volume.
        assert!((0.7..1.3).contains(&vol.sd_ratio), "{}", vol.sd_ratio);
    }
}

#[test]
fn distinctness_tells_copies_from_new_grains() {
    // Scanned grains on a line at 0, 1, 3, 7: nearest neighbours 1, 1, 2, 4, median 1.5.
    let scanned: Vec<Vec<f64>> = [0.0, 1.0, 3.0, 7.0].iter().map(|&x| vec![x, 0.0]).collect();
    let near = distinctness(&[vec![3.5, 0.0], vec![5.0, 0.0]], &scanned).unwrap();
    assert_eq!(near.scanned_median, 1.5);
    assert_eq!((near.generated_min, near.generated_median), (0.5, 1.25));
    // 0.5 is below half of 1.5, 2 is not.
    assert_eq!(near.copies, 0.5);
    let far = distinctness(&[vec![5.0, 3.0]], &scanned).unwrap();
    assert_eq!(far.copies, 0.0);
    assert!(distinctness(&[], &scanned).is_err());
    assert!(distinctness(&[vec![0.0, 0.0]], &scanned[..1]).is_err());
}

#[test]
fn the_bar_needs_every_descriptor_the_spreads_and_no_copies() {
    let rows: Vec<[f64; 12]> = (0..40)
        .map(|i| std::array::from_fn(|c| ((i * 13 + c * 5) % 17) as f64 + c as f64))
        .collect();
    let same = compare(&rows, &rows, &rows).unwrap();
    assert!(bar(&same, 0.0).holds);
    assert_eq!(bar(&same, 0.0).passing, 12);
    // One copy is one too many.
    assert!(!bar(&same, 0.0025).holds);
    // Convexity twice as spread: every p may pass, the spread does not.
    let wide: Vec<[f64; 12]> = rows
        .iter()
        .map(|r| {
            let mut w = *r;
            w[4] = 2.0 * (r[4] - 12.0) + 12.0;
            w
        })
        .collect();
    let b = bar(&compare(&wide, &rows, &rows).unwrap(), 0.0);
    assert!((b.convexity_sd - 2.0).abs() < 1e-12 && !b.holds);
    // Shifted large-face counts fail their KS test.
    let shifted: Vec<[f64; 12]> = rows
        .iter()
        .map(|r| {
            let mut w = *r;
            w[10] += 8.0;
            w
        })
        .collect();
    let b = bar(&compare(&shifted, &rows, &rows).unwrap(), 0.0);
    assert_eq!(b.passing, 11);
    assert!(!b.holds);
}

/// The generation bar's own case: 200 built-in crushed grains, k = 50, 400 generated, five
/// seeds. Measured (docs/generation.md): the face-preserving KDE (`kde-faces`) clears the bar: every
/// descriptor's median KS p above 0.05 against the scanned grains at k modes, the convexity
/// and large-face spreads within a factor 1.25, and no generated grain within half the
/// scanned grains' median nearest-neighbour distance of a scanned grain. Soize's KDE alone
/// keeps every global and dimensional descriptor (9 of 12) and its grains nearly distinct
/// (0.75 % copies) and blurs the faces (convexity, large faces, ζ_LF); PLoM (m = ν + 1)
/// smooths them instead and concentrates on the data (six in ten of its grains are copies).
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn the_bar_case_as_measured() {
    let s = summaries(
        200,
        1..=5,
        vec![50],
        vec![Method::Kde, Method::KdeFaces, Method::Plom],
    );
    assert_eq!(s.len(), 3);
    for x in &s {
        eprintln!(
            "{}: {}/12 p > 0.05 ({}), sd× convexity {:.2}, large faces {:.2}, copies {:.2} %, \
             nearest scanned {:.1} (scanned-scanned {:.1}): bar {}",
            x.method.name(),
            x.bar.passing,
            p_values(x),
            x.bar.convexity_sd,
            x.bar.large_faces_sd,
            100.0 * x.bar.copies,
            x.distinctness.generated_median,
            x.distinctness.scanned_median,
            if x.bar.holds { "holds" } else { "not met" }
        );
        assert_eq!(x.seeds, 5);
    }
    let (kde, faces, plom) = (&s[0], &s[1], &s[2]);
    assert_eq!((kde.method, faces.method), (Method::Kde, Method::KdeFaces));
    // The bar, for the face-preserving kernel.
    assert!(faces.bar.holds, "{:?}", faces.bar);
    assert_eq!(faces.bar.passing, 12);
    assert_eq!(faces.bar.copies, 0.0);
    // Soize's kernel alone: the global and dimensional descriptors, not the faces.
    for r in &kde.rows {
        if !["convexity", "large_faces", "zeta_lf"].contains(&r.descriptor) {
            assert!(r.p_k > 0.05, "{}: {}", r.descriptor, r.p_k);
        }
    }
    assert!(kde.bar.passing >= 9 && !kde.bar.holds);
    assert!(kde.bar.copies < 0.02, "{}", kde.bar.copies);
    let zeta = |x: &grainkit::study::generation::Summary| {
        x.rows
            .iter()
            .find(|r| r.descriptor == "zeta_lf")
            .unwrap()
            .p_k
    };
    assert!(zeta(kde) < 0.01 && zeta(faces) > 0.05);
    assert!(kde.distinctness.generated_median > 0.7 * kde.distinctness.scanned_median);
    // PLoM's samples stay nearer the data than the KDE's.
    assert!(plom.distinctness.generated_median < 0.7 * kde.distinctness.generated_median);
}

/// Ouhbi et al. (2017)'s own scale: 1000 scanned crushed-rock grains, k = 11, 25 and 50,
/// 400 generated, seeds 1–3. The default generator (Soize's kernel with faces kept as planar
/// as the scanned grains' at k modes) keeps all twelve descriptors (median p over the seeds
/// above 0.05 against the scanned grains at k modes), the spreads of convexity and of the
/// large-face count within 1.25, and makes no copy. (Before its flattening was calibrated,
/// the regions made fully planar: 11, 9 and 7 of 12; docs/generation.md.) About five minutes.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "release only: run with cargo test --release"
)]
fn a_thousand_scanned_grains_keep_every_descriptor_at_k_11_25_and_50() {
    let s = summaries(1000, 1..=3, vec![11, 25, 50], vec![Method::KdeFaces]);
    assert_eq!(s.len(), 3);
    for x in &s {
        eprintln!(
            "k = {}: {}/12 ({}), copies {:.2} %",
            x.modes,
            x.bar.passing,
            p_values(x),
            100.0 * x.bar.copies
        );
        assert_eq!((x.seeds, x.method), (3, Method::KdeFaces));
        assert!(x.bar.holds, "k = {}: {:?}", x.modes, x.bar);
        assert_eq!((x.bar.passing, x.bar.copies), (12, 0.0));
    }
}

#[test]
fn a_prepared_study_gives_each_cell_on_its_own_as_the_whole_study_gives_it() {
    use grainkit::study::generation::{model_of_meshes, study_model, GenerationStudy};
    // Sixteen ellipsoids (semi-axes 8–16 mm), as hulls of 200 points.
    let u = grainkit::sphere::directions::fibonacci(200);
    let meshes: Vec<_> = (0..16)
        .map(|i| {
            let a = [
                12.0 + (i % 4) as f64,
                9.0 + (i % 3) as f64,
                6.0 + (i % 5) as f64 * 0.5,
            ];
            let p: Vec<_> = u
                .iter()
                .map(|d| std::array::from_fn(|c| d[c] * a[c]))
                .collect();
            grainkit::geometry::hull::convex_hull(&p).unwrap().mesh
        })
        .collect();
    // 150 directions: star meshes of more than EDGE_PAIR_LIMIT hull edges, quick to box.
    let (model, q) = model_of_meshes(&meshes, 150).unwrap();
    let o = StudyOptions {
        modes: vec![3, 15, 40],
        methods: vec![Method::Kde, Method::Gaussian],
        generated: 10,
        directions: 150,
        plom: Default::default(),
    };
    let whole = study_model(&model, &q.triangles, &o, 5).unwrap();
    // k = 40 exceeds the 16 grains' modes; PLoM runs at k = 3 only (k < N − 1).
    let cells: Vec<(usize, Method)> = whole.iter().map(|c| (c.modes, c.method)).collect();
    assert_eq!(
        cells,
        [
            (3, Method::Kde),
            (3, Method::Gaussian),
            (15, Method::Kde),
            (15, Method::Gaussian)
        ]
    );
    let study = GenerationStudy::new(model, q.triangles).unwrap();
    for c in &whole {
        let one = study
            .cell(c.modes, c.method, 10, Default::default(), 5)
            .unwrap();
        // Debug text: equal cells carry the same NaN sd ratios (no large faces here).
        assert_eq!(format!("{one:?}"), format!("{c:?}"));
    }
    assert_eq!(study.scanned().len(), 16);
    for (k, m) in [(0, Method::Kde), (17, Method::Kde), (15, Method::Plom)] {
        let e = study.cell(k, m, 10, Default::default(), 5).unwrap_err();
        assert!(matches!(e, grainkit::GkError::InvalidArgument(_)), "{e}");
    }
    assert!(study
        .cell(3, Method::Kde, 1, Default::default(), 5)
        .is_err());
}

/// The study's summaries on `grains` built-in crushed grains for `seeds`, 400 generated.
fn summaries(
    grains: usize,
    seeds: std::ops::RangeInclusive<u64>,
    modes: Vec<usize>,
    methods: Vec<Method>,
) -> Vec<grainkit::study::generation::Summary> {
    let o = StudyOptions {
        modes,
        methods,
        generated: 400,
        directions: 800,
        plom: Default::default(),
    };
    let mut cells = Vec::new();
    for seed in seeds {
        for c in study_builtin(&SynthOptions::default(), grains, seed, &o).unwrap() {
            cells.push(("crushed".to_string(), seed, c));
        }
    }
    summarize(&cells)
}

/// "descriptor p, …" of a summary's medians.
fn p_values(x: &grainkit::study::generation::Summary) -> String {
    let p: Vec<String> = x
        .rows
        .iter()
        .map(|r| format!("{} {:.3}", r.descriptor, r.p_k))
        .collect();
    p.join(", ")
}
