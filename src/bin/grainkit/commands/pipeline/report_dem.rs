//! The report's faces, meshing and DEM sections.

use super::report::*;
use super::*;

/// The report's meshing section.
pub(super) fn meshing_section(d: &ReportData) -> Result<Section, GkError> {
    let c0 = &d.chains[0];
    let mut meshing = Section {
        id: "meshing".into(),
        title: "Meshing: α-shape → Loop → quadric decimation → convex hull".into(),
        paragraphs: vec![format!(
            "Each generated grain's points meshed by the grain α-shape, refined by one Loop \
             subdivision, decimated by quadric edge collapse (MeshLab's options, preserve \
             topology) and convexified for the DEM. Over {} grains the 100-face mesh lies \
             within {:.2} % of the bounding-box diagonal of the subdivided one on average \
             (symmetric Hausdorff).",
            d.chains.len(),
            100.0
                * mean(
                    &d.chains
                        .iter()
                        .map(|c| c.hausdorff_last)
                        .collect::<Vec<_>>()
                )
        )],
        ..Default::default()
    };
    let mut rows = Vec::new();
    let base = grainkit::geometry::mass::mass_properties(&c0.subdivided)?.volume;
    for (name, m) in c0.stages() {
        let mp = grainkit::geometry::mass::mass_properties(m)?;
        rows.push(vec![
            name,
            m.face_count().to_string(),
            format!("{:.2}", mp.volume),
            format!("{:.2}", mp.area),
            format!("{:+.2} %", 100.0 * (mp.volume / base - 1.0)),
        ]);
    }
    meshing.tables.push(Table {
        caption: "Generated grain 0 along the chain".into(),
        header: [
            "stage",
            "faces",
            "volume (mm³)",
            "area (mm²)",
            "volume vs Loop",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    let v = View {
        size: 190.0,
        ..Default::default()
    };
    for (name, m) in c0.stages() {
        meshing.figures.push(fig(
            &format!("fig-mesh-{name}"),
            format!(
                "Generated grain 0, {name}: {} faces (Ouhbi et al. 2017, Figs. 22–23).",
                m.face_count()
            ),
            mesh_svg(
                m,
                &format!("{name} ({} faces)", m.face_count()),
                &View {
                    edges: m.face_count() <= 4000,
                    ..v
                },
            ),
        ));
    }
    Ok(meshing)
}

/// The report's dem section.
pub(super) fn dem_section(d: &ReportData) -> Result<Section, GkError> {
    let r = d.result;
    let o = d.options;
    let p = &r.packing;
    let t = |f: fn(&Sample) -> f64| -> Vec<[f64; 2]> {
        d.samples.iter().map(|s| [s.time, f(s)]).collect()
    };
    let mut dem = Section {
        id: "dem".into(),
        title: "DEM: 1D compression (Ouhbi et al. 2017, §4)".into(),
        paragraphs: vec![format!(
            "{} grains (the convex hulls above, in metres): their circumscribed spheres deposited \
             under gravity, each replaced by its grain at a random orientation, in a periodic \
             {:.3} × {:.3} m cell between two frictionless walls; the upper wall pushed by {:.1} N \
             (the cell sized to the grains: Ouhbi et al.'s grains per D² of section and its stress, \
             500 N per 30 × 30 cm); non-smooth contact dynamics (Moreau–Jean θ = 0.5, \
             NLGS), grain friction μ = {}, dt = {} s. {} at t = {:.3} s after {} steps.",
            r.grains,
            o.section[0],
            o.section[1],
            o.force,
            o.friction,
            o.dt,
            if r.equilibrium {
                "Equilibrium"
            } else {
                "Stopped at the time limit"
            },
            r.time,
            r.steps
        )],
        ..Default::default()
    };
    dem.tables.push(Table {
        caption:
            "Final state (Ouhbi et al. 2017, Table 3; its row: 300 grains from 11 modes, μ = 0.3)"
                .into(),
        header: ["run", "grains", "μ", "ρ", "z1", "z2", "z3", "x0"]
            .map(String::from)
            .to_vec(),
        rows: vec![
            vec![
                if r.equilibrium {
                    "this run".into()
                } else {
                    "this run (NOT at equilibrium: time limit)".into()
                },
                r.grains.to_string(),
                o.friction.to_string(),
                format!("{:.3}", p.solid_fraction),
                format!("{:.2}", p.z[0]),
                format!("{:.2}", p.z[1]),
                format!("{:.2}", p.z[2]),
                format!("{:.1} %", 100.0 * p.rattler_fraction),
            ],
            [
                "Ouhbi et al. (2017), Table 3",
                "300",
                "0.3",
                "0.594",
                "2.89",
                "1.44",
                "0.28",
                "7.3 %",
            ]
            .map(String::from)
            .to_vec(),
        ],
    });
    dem.figures.push(fig(
        "fig-dem-rho",
        "Solid fraction ρ(t) (Ouhbi et al. 2017, Fig. 26).".into(),
        Chart::new("Solid fraction", "t (s)", "ρ")
            .with(Series::new("ρ", t(|s| s.solid_fraction), SeriesKind::Line))
            .to_svg(),
    ));
    dem.figures.push(fig(
        "fig-dem-z",
        "Coordination numbers z1 (simple), z2 (double), z3 (triple) contacts per grain (Ouhbi et al. 2017, Figs. 27–29).".into(),
        Chart::new("Coordination", "t (s)", "z")
            .with(Series::new("z1", t(|s| s.z[0]), SeriesKind::Line))
            .with(Series::new("z2", t(|s| s.z[1]), SeriesKind::Line))
            .with(Series::new("z3", t(|s| s.z[2]), SeriesKind::Line))
            .to_svg(),
    ));
    dem.figures.push(fig(
        "fig-dem-k",
        "Kinetic energy ratio K = E_c/(σD³), the equilibrium criterion.".into(),
        Chart::new("Kinetic energy", "t (s)", "K")
            .log_y()
            .with(Series::new("K", t(|s| s.kinetic_ratio), SeriesKind::Line))
            .to_svg(),
    ));
    let (peak_time, peak) = d
        .samples
        .iter()
        .map(|s| (s.time, s.top_force.max(s.bottom_force)))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    dem.figures.push(fig(
        "fig-dem-forces",
        format!(
            "Forces on the walls; the applied force is {:.1} N. The peak, {:.0} N at t = {:.3} s, \
             is the upper wall being stopped: until the grains jam it is pushed by the applied \
             force alone and gains a momentum of up to F0·t = {:.1} N·s, which the packing \
             takes up within a few steps of {} s. The next figure shows the forces converging.",
            o.force,
            peak,
            peak_time,
            o.force * peak_time,
            o.dt
        ),
        Chart::new("Wall forces", "t (s)", "force (N)")
            .with(Series::new(
                "bottom",
                t(|s| s.bottom_force),
                SeriesKind::Line,
            ))
            .with(Series::new("top", t(|s| s.top_force), SeriesKind::Line))
            .to_svg(),
    ));
    let settled = windowed_forces(d.samples, peak_time, o.force);
    dem.figures.push(fig(
        "fig-dem-forces-settled",
        format!(
            "Wall forces over F0 after the peak, averaged over the last {} s (the equilibrium \
             test's window): both walls converge to the applied force (Ouhbi et al. 2017, §4: the \
             bottom wall carries F0 at equilibrium); the run stops when both are within {} % \
             of it and K is below its threshold.",
            compression::FORCE_WINDOW,
            100.0 * o.force_tolerance
        ),
        Chart::new("Wall forces / F0, settling", "t (s)", "force / F0")
            .with(Series::new("bottom", settled[0].clone(), SeriesKind::Line))
            .with(Series::new("top", settled[1].clone(), SeriesKind::Line))
            .to_svg(),
    ));
    let conn: Vec<[f64; 2]> = p
        .connectivity
        .iter()
        .enumerate()
        .map(|(z, &f)| [z as f64, f])
        .collect();
    let edges: Vec<f64> = (0..=conn.len()).map(|z| z as f64 - 0.5).collect();
    let fractions: Vec<f64> = conn.iter().map(|c| c[1]).collect();
    dem.figures.push(fig(
        "fig-dem-connectivity",
        "Connectivity: fraction of grains with exactly Z force-carrying neighbours at the \
         end (Ouhbi et al. 2017, Fig. 30)."
            .into(),
        Chart::new("Connectivity", "Z", "fraction of grains")
            .with(Series::histogram("P(Z)", &edges, &fractions))
            .to_svg(),
    ));
    Ok(dem)
}

/// The report's faces section.
pub(super) fn faces_section(d: &ReportData, bins: usize) -> Result<Section, GkError> {
    let k = d.k;
    let mut faces = Section {
        id: "faces".into(),
        title: "Large faces (DBSCAN on normals)".into(),
        paragraphs: vec![
            "Large flat faces per grain and ζ_LF, the fraction of the surface they cover \
             (Ouhbi et al. 2017, Figs. 18–19), found by DBSCAN on the k-NN normals and surface variation."
                .into(),
        ],
        ..Default::default()
    };
    let sets = |key: &str| descriptor_sets(d, key);
    let lf = sets("large_faces");
    let top = lf
        .iter()
        .flat_map(|s| s.1.iter())
        .fold(0.0f64, |m, &x| m.max(x));
    let mut chart = Chart::new("Large faces per grain", "large faces", "fraction of grains");
    for (name, v) in &lf {
        // Unit bins centred on the counts: densities are fractions of grains.
        let (e, dens) = density_histogram(v, top as usize + 1, Some((-0.5, top + 0.5)));
        chart = chart.with(Series::histogram(name, &e, &dens));
    }
    faces.figures.push(fig(
        "fig-large-faces",
        format!(
            "Large faces per grain (mean {:.2} scanned, {:.2} with {k} modes, {:.2} \
             generated); against {k} modes {}.",
            mean(&lf[0].1),
            mean(&lf[1].1),
            mean(&lf[2].1),
            ks_text(d.ks, "large_faces")
        ),
        chart.to_svg(),
    ));
    faces.figures.push(fig(
        "fig-zeta",
        format!(
            "PDF of ζ_LF; against {k} modes {}.",
            ks_text(d.ks, "zeta_lf")
        ),
        pdf_chart(
            "ζ_LF",
            "ζ_LF (area fraction of large faces)",
            &sets("zeta_lf"),
            bins,
        ),
    ));
    Ok(faces)
}

/// The bottom and top wall forces over `force`, each averaged over the preceding
/// [`compression::FORCE_WINDOW`] as the equilibrium test averages them, from `from` on.
fn windowed_forces(samples: &[Sample], from: f64, force: f64) -> [Vec<[f64; 2]>; 2] {
    let mut out = [Vec::new(), Vec::new()];
    let mut start = 0;
    for (i, s) in samples.iter().enumerate() {
        while samples[start].time < s.time - compression::FORCE_WINDOW {
            start += 1;
        }
        if s.time < from {
            continue;
        }
        let w = &samples[start..=i];
        let n = w.len() as f64;
        out[0].push([
            s.time,
            w.iter().map(|x| x.bottom_force).sum::<f64>() / n / force,
        ]);
        out[1].push([
            s.time,
            w.iter().map(|x| x.top_force).sum::<f64>() / n / force,
        ]);
    }
    out
}
