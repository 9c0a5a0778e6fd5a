//! Generation validated as Ouhbi et al. 2017, §3 validates it: generated coefficients keep the data's
//! mean and covariance; generated grains have the scanned population's descriptor
//! distributions (two-sample KS on volume, area, mean radius, flatness, elongation, aspect
//! ratio; large faces and ζ_LF reported); the kernel estimate beats the Gaussian baseline on
//! a population of two grain families.

use grainkit::descriptors::{describe, stats::ks_2samp, DescribeOptions};
use grainkit::generate::{kde::Kernel, rejection_rate, Bandwidth, GenerateOptions, Generator};
use grainkit::pod::{radii::principal_radii, PodModel};
use grainkit::sphere::{
    directions::repulsion, quadrature::voronoi_quadrature, quadrature::Quadrature,
};
use grainkit::synth::{grain, SynthOptions};
use rayon::prelude::*;

const NAMES: [&str; 8] = [
    "volume",
    "area",
    "mean_radius",
    "flatness",
    "elongation",
    "aspect_ratio",
    "large_faces",
    "zeta_lf",
];

/// A population's POD model on 800 directions; `two_families` alternates elongated-flat
/// and compact grains.
fn model(n: usize, two_families: bool) -> (PodModel, Quadrature) {
    let q = voronoi_quadrature(&repulsion(800, 100)).unwrap();
    let radii: Vec<Vec<f64>> = (0..n as u64)
        .into_par_iter()
        .map(|i| {
            let mut o = SynthOptions {
                points: 0,
                resolution: 16,
                ..SynthOptions::ellipsoid()
            };
            if two_families {
                o.mean_dims = if i % 2 == 0 {
                    [40.0, 22.0, 15.0]
                } else {
                    [26.0, 24.0, 22.0]
                };
                o.spread = 0.06;
            }
            let g = grain(1, i, &o).unwrap();
            principal_radii(&g.mesh, &q.directions).unwrap().radii
        })
        .collect();
    (
        PodModel::fit(&radii, q.directions.clone(), q.weights.clone()).unwrap(),
        q,
    )
}

fn descriptors(m: &PodModel, q: &Quadrature, radii: &[Vec<f64>], faces: bool) -> Vec<[f64; 8]> {
    let o = DescribeOptions {
        skip_faces: !faces,
        ..Default::default()
    };
    radii
        .par_iter()
        .map(|r| {
            let d = describe(&m.mesh(r, &q.triangles).unwrap(), &o).unwrap();
            [
                d.volume,
                d.area,
                d.mean_radius,
                d.flatness,
                d.elongation,
                d.aspect_ratio,
                d.large_faces.unwrap_or(0) as f64,
                d.zeta_lf.unwrap_or(0.0),
            ]
        })
        .collect()
}

/// KS p-values (and the two means) of each descriptor column.
fn ks(a: &[[f64; 8]], b: &[[f64; 8]], columns: usize) -> Vec<(f64, f64, f64)> {
    (0..columns)
        .map(|c| {
            let x: Vec<f64> = a.iter().map(|r| r[c]).collect();
            let y: Vec<f64> = b.iter().map(|r| r[c]).collect();
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            (ks_2samp(&x, &y).unwrap().pvalue, mean(&x), mean(&y))
        })
        .collect()
}

/// Prints a KS table and appends it to target/tmp/generate_validation.txt, which
/// tests/run-all.sh shows (cargo test hides a passing test's output).
fn print(label: &str, r: &[(f64, f64, f64)]) {
    use std::io::Write;
    let cells: Vec<String> = r
        .iter()
        .zip(NAMES)
        .map(|((p, a, b), n)| format!("{n} p={p:.3} ({a:.3} vs {b:.3})"))
        .collect();
    let line = format!("{label}: {}", cells.join(", "));
    println!("{line}");
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("generate_validation.txt");
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
    {
        let _ = writeln!(f, "{line}");
    }
}

fn radii_of(g: &Generator, seed: u64, n: usize) -> Vec<Vec<f64>> {
    g.draw_many(seed, 0, n)
        .unwrap()
        .into_iter()
        .map(|x| x.radii)
        .collect()
}

/// Soize's formulation (Perrin, Soize & Ouhbi 2018; Ouhbi et al. 2017, §3) whitens the POD
/// coefficients by the retained singular values, η_l = c_l √(N − 1) / σ_l; the generator's
/// general whitening (the covariance's eigen-decomposition) must reduce to exactly that on
/// POD coefficients, whose covariance is diagonal.
#[test]
fn whitening_of_pod_coefficients_is_soize_scaling_by_singular_values() {
    let (m, _) = model(60, false);
    let k = 10;
    let n = m.grains() as f64;
    let coefs: Vec<Vec<f64>> = m.coefficients.iter().map(|c| c[..k].to_vec()).collect();
    let w = grainkit::generate::whiten::Whitening::fit(&coefs).unwrap();
    assert_eq!(w.dim(), k);
    for l in 0..k {
        let want = m.singular_values[l].powi(2) / (n - 1.0);
        assert!((w.eigenvalues[l] - want).abs() < 1e-9 * want, "{l}");
        assert!(
            (w.vectors[l][l] - 1.0).abs() < 1e-9,
            "{l}: {:?}",
            w.vectors[l]
        );
    }
    for c in &coefs {
        let eta = w.apply(c);
        for l in 0..k {
            let soize = c[l] * (n - 1.0).sqrt() / m.singular_values[l];
            assert!((eta[l] - soize).abs() < 1e-8 * (1.0 + soize.abs()), "{l}");
        }
    }
}

#[test]
fn generated_coefficients_keep_mean_and_covariance() {
    let (m, _) = model(120, false);
    let k = 8;
    let n = m.grains() as f64;
    // The training coefficients have mean 0 and covariance diag(σ²/(n−1)) (POD).
    let var: Vec<f64> = m.singular_values[..k]
        .iter()
        .map(|s| s * s / (n - 1.0))
        .collect();
    for kernel in [Kernel::Soize, Kernel::Gaussian] {
        let g = Generator::new(
            &m,
            &GenerateOptions {
                modes: k,
                kernel,
                ..Default::default()
            },
        )
        .unwrap();
        let draws = g.draw_many(5, 0, 20_000).unwrap();
        assert_eq!(rejection_rate(&draws), 0.0);
        let big_m = draws.len() as f64;
        for a in 0..k {
            let mean = draws.iter().map(|d| d.coefficients[a]).sum::<f64>() / big_m;
            assert!(
                mean.abs() < 5.0 * (var[a] / big_m).sqrt(),
                "{kernel:?} mean {a}: {mean}"
            );
            for b in a..k {
                let c = draws
                    .iter()
                    .map(|d| d.coefficients[a] * d.coefficients[b])
                    .sum::<f64>()
                    / big_m;
                let want = if a == b { var[a] } else { 0.0 };
                // Sampling sd of a covariance entry: √((C_aa C_bb + C_ab²)/M), Gaussian-ish.
                let sd = ((var[a] * var[b] + want * want) / big_m).sqrt();
                assert!(
                    (c - want).abs() < 5.0 * sd,
                    "{kernel:?} cov {a},{b}: {c} vs {want}"
                );
            }
        }
        // The radii are the model's reconstruction from the coefficients.
        let r = m.reconstruct(&draws[3].coefficients, k);
        for (x, y) in r.iter().zip(&draws[3].radii) {
            assert!((x - y).abs() < 1e-9);
        }
    }
}

#[test]
fn deterministic_thread_independent_and_constrained() {
    let (m, q) = model(60, false);
    let g = Generator::new(
        &m,
        &GenerateOptions {
            modes: 20,
            ..Default::default()
        },
    )
    .unwrap();
    let two = g.draw_many(3, 0, 40).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| g.draw_many(3, 0, 40).unwrap());
    assert_eq!(one, two);
    assert_eq!(g.draw(3, 17).unwrap(), two[17]);
    assert_eq!(g.draw_many(3, 10, 5).unwrap()[2], two[12]);
    assert_ne!(g.draw(4, 17).unwrap(), two[17]);
    // Every generated grain is a closed, outward, star-shaped mesh.
    for d in &two[..5] {
        let mesh = m.mesh(&d.radii, &q.triangles).unwrap();
        assert!(grainkit::mass_properties(&mesh).unwrap().volume > 0.0);
    }
    // A floor near the mean radius rejects many draws, and what comes out respects it.
    let mean_r = m.mean.iter().sum::<f64>() / m.dimension() as f64;
    let strict = Generator::new(
        &m,
        &GenerateOptions {
            modes: 20,
            min_radius_fraction: 0.7,
            ..Default::default()
        },
    )
    .unwrap();
    let kept = strict.draw_many(3, 0, 40).unwrap();
    let rate = rejection_rate(&kept);
    println!("rejection rate with a 0.7 floor: {rate:.3}");
    assert!(rate > 0.05, "{rate}");
    assert!(kept.iter().flatten_radii().all(|r| r > 0.7 * mean_r));
    let impossible = Generator::new(
        &m,
        &GenerateOptions {
            modes: 20,
            min_radius_fraction: 0.99,
            max_attempts: 20,
            ..Default::default()
        },
    )
    .unwrap();
    let e = impossible.draw(3, 0).unwrap_err();
    assert!(e.to_string().contains("no draw in 20"), "{e}");
    for bad in [
        GenerateOptions {
            modes: 0,
            ..Default::default()
        },
        GenerateOptions {
            modes: 61,
            ..Default::default()
        },
        GenerateOptions {
            bandwidth: Bandwidth::Fixed(-1.0),
            ..Default::default()
        },
        GenerateOptions {
            min_radius_fraction: 1.5,
            ..Default::default()
        },
    ] {
        assert!(Generator::new(&m, &bad).is_err(), "{bad:?}");
    }
}

trait FlattenRadii<'a> {
    fn flatten_radii(self) -> Box<dyn Iterator<Item = f64> + 'a>;
}

impl<'a, I: Iterator<Item = &'a grainkit::generate::GeneratedGrain> + 'a> FlattenRadii<'a> for I {
    fn flatten_radii(self) -> Box<dyn Iterator<Item = f64> + 'a> {
        Box::new(self.flat_map(|g| g.radii.iter().copied()))
    }
}

#[test]
fn generated_population_has_the_scanned_descriptors() {
    let (m, q) = model(500, false);
    let data: Vec<Vec<f64>> = (0..m.grains())
        .map(|i| m.reconstruct_grain(i, m.grains()))
        .collect();
    let base = descriptors(&m, &q, &data, true);
    let mut results = Vec::new();
    for (label, kernel) in [("KDE", Kernel::Soize), ("Gaussian", Kernel::Gaussian)] {
        let g = Generator::new(
            &m,
            &GenerateOptions {
                modes: 100,
                kernel,
                ..Default::default()
            },
        )
        .unwrap();
        let gen = descriptors(&m, &q, &radii_of(&g, 11, 1000), true);
        let r = ks(&base, &gen, 8);
        print(
            &format!("500 synthetic grains vs 1000 generated, k = 100, {label}"),
            &r,
        );
        results.push(r);
    }
    // The six descriptors of Ouhbi et al. (2017): no detectable difference for the KDE.
    for (c, (p, _, _)) in results[0][..6].iter().enumerate() {
        assert!(*p > 0.05, "{}: p = {p}", NAMES[c]);
    }
    // Large faces: both lose some to the truncation at 100 modes; the KDE keeps more.
    let lf = |r: &[(f64, f64, f64)]| (r[6].1 - r[6].2).abs();
    assert!(lf(&results[0]) < lf(&results[1]), "{results:?}");
}

#[test]
fn kde_beats_the_gaussian_on_two_grain_families() {
    let (m, q) = model(400, true);
    let data: Vec<Vec<f64>> = (0..m.grains())
        .map(|i| m.reconstruct_grain(i, m.grains()))
        .collect();
    let base = descriptors(&m, &q, &data, false);
    let run = |kernel, bandwidth| {
        let g = Generator::new(
            &m,
            &GenerateOptions {
                modes: 100,
                kernel,
                bandwidth,
                ..Default::default()
            },
        )
        .unwrap();
        ks(
            &base,
            &descriptors(&m, &q, &radii_of(&g, 12, 800), false),
            6,
        )
    };
    let kde = run(Kernel::Soize, Bandwidth::Fixed(0.3));
    let gauss = run(Kernel::Gaussian, Bandwidth::Fixed(1.0));
    print("two families, KDE (multiplier 0.3)", &kde);
    print("two families, Gaussian", &gauss);
    // The Gaussian mixes the families into intermediate shapes: elongation and aspect ratio
    // show it; the kernel estimate keeps them apart.
    for c in [4, 5] {
        assert!(
            gauss[c].0 < 0.01,
            "{}: Gaussian p = {}",
            NAMES[c],
            gauss[c].0
        );
        assert!(kde[c].0 > 0.05, "{}: KDE p = {}", NAMES[c], kde[c].0);
    }
}

/// `Kernel::SoizeFaces`: draws are grains of the k-mode model (their radii are
/// their coefficients' reconstruction), the same whatever the thread count, and they keep the
/// flat faces of crushed rock that Soize's kernel alone blurs (its own study, at full size, is
/// `the_bar_case_as_measured` in tests/study_generation.rs).
#[test]
fn kde_faces_draws_are_k_mode_grains_that_keep_faces() {
    use grainkit::study::generation::{describe_radii, model_of_meshes};
    let o = SynthOptions {
        points: 0,
        ..SynthOptions::default()
    };
    let meshes: Vec<_> = grainkit::synth::population(60, 4, &o)
        .unwrap()
        .into_iter()
        .map(|g| g.mesh)
        .collect();
    let (m, q) = model_of_meshes(&meshes, 400).unwrap();
    let k = 20;
    let gen = |kernel| generator(&m, k, kernel, Bandwidth::KernelDefault);
    let (faces, plain) = (gen(Kernel::SoizeFaces), gen(Kernel::Soize));
    assert_eq!(faces.multiplier(), 1.0);
    assert_eq!(plain.multiplier(), 1.0);
    // The plain kernel blurs these faces (below), so the calibration flattens: keep < 1.
    let keep = faces.face_keep().unwrap();
    assert!(keep < 1.0 && plain.face_keep().is_none(), "{keep}");
    let two = faces.draw_many(7, 0, 60).unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| faces.draw_many(7, 0, 60).unwrap());
    assert_eq!(one, two);
    assert_eq!(faces.draw(7, 33).unwrap(), two[33]);
    for g in &two {
        assert_eq!(g.coefficients.len(), k);
        let r = m.reconstruct(&g.coefficients, k);
        let err = r
            .iter()
            .zip(&g.radii)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "{err}");
    }
    let zeta = |radii: Vec<Vec<f64>>| {
        let rows = describe_radii(&m, &q.triangles, &radii).unwrap();
        rows.iter().map(|r| r[11]).sum::<f64>() / rows.len() as f64
    };
    let scanned = zeta((0..60).map(|i| m.reconstruct_grain(i, k)).collect());
    let with_faces = zeta(two.into_iter().map(|g| g.radii).collect());
    let blurred = zeta(
        plain
            .draw_many(7, 0, 60)
            .unwrap()
            .into_iter()
            .map(|g| g.radii)
            .collect(),
    );
    println!("ζ_LF at k = {k}: scanned {scanned:.3}, kde {blurred:.3}, kde-faces {with_faces:.3}");
    assert!((with_faces / scanned - 1.0).abs() < (blurred / scanned - 1.0).abs());
}

/// The face-preserving kernel draws again any grain nearer a training grain than half the
/// training grains' median nearest-neighbour distance (what the generation study counts as
/// a copy), where Soize's kernel as narrow makes many.
#[test]
fn kde_faces_draws_no_copies() {
    use grainkit::study::generation::distinctness;
    let (m, _) = model(60, false);
    let k = 20;
    let gen = |kernel| generator(&m, k, kernel, Bandwidth::Fixed(0.3));
    let own: Vec<Vec<f64>> = m.coefficients.iter().map(|c| c[..k].to_vec()).collect();
    let copies = |g: &Generator| {
        let drawn: Vec<Vec<f64>> = g
            .draw_many(5, 0, 200)
            .unwrap()
            .into_iter()
            .map(|x| x.coefficients)
            .collect();
        distinctness(&drawn, &own).unwrap().copies
    };
    let (faces, plain) = (gen(Kernel::SoizeFaces), gen(Kernel::Soize));
    let (with_faces, soize) = (copies(&faces), copies(&plain));
    println!("copies at multiplier 0.3: kde {soize:.3}, kde-faces {with_faces:.3}");
    assert!(soize > 0.1, "{soize}");
    assert_eq!(with_faces, 0.0);
}

fn generator(m: &PodModel, modes: usize, kernel: Kernel, bandwidth: Bandwidth) -> Generator {
    Generator::new(
        m,
        &GenerateOptions {
            modes,
            kernel,
            bandwidth,
            ..Default::default()
        },
    )
    .unwrap()
}
