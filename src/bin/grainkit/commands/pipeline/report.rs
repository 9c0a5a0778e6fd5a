//! The pipeline's report.html: one function per section (this file: the POD and generation
//! sections and the file list; `report_dem.rs`: faces, meshing and DEM).

use super::report_dem::{dem_section, faces_section, meshing_section};
use super::*;

/// One descriptor's values for the scanned (all modes, k modes) and generated grains.
pub(super) fn descriptor_sets(d: &ReportData, key: &str) -> Vec<(&'static str, Vec<f64>)> {
    vec![
        ("scanned", column(d.rows_s, key)),
        ("scanned, k modes", column(d.rows_k, key)),
        ("generated", column(d.rows_g, key)),
    ]
}

pub(super) use grainkit::descriptors::population::column;

pub(super) fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

pub(super) struct ReportData<'a> {
    pub(super) a: &'a Args,
    pub(super) n: usize,
    /// Grains generated (`--generate`, else n).
    pub(super) generated: usize,
    pub(super) k: usize,
    pub(super) model: &'a PodModel,
    pub(super) triangles: &'a [[u32; 3]],
    pub(super) surfaces: &'a [Surface],
    /// Inputs left out (their reasons are in summary.json).
    pub(super) skipped: usize,
    /// Descriptors of the scanned grains with all modes, with k modes, and of the generated.
    pub(super) rows_s: &'a [DescribedFile],
    pub(super) rows_k: &'a [DescribedFile],
    pub(super) rows_g: &'a [DescribedFile],
    /// KS generated vs scanned with k modes (the population the kernel estimate models), and
    /// vs all modes (truncation included).
    pub(super) ks: &'a [KsRow],
    pub(super) ks_all: &'a [KsRow],
    /// The study's four generators on this model and k.
    pub(super) generators: &'a [Summary],
    pub(super) chains: &'a [MeshingChain],
    pub(super) samples: &'a [Sample],
    pub(super) result: &'a compression::CompressionResult,
    pub(super) options: &'a CompressionOptions,
    /// The run's warnings (stages that did not converge, inputs left out).
    pub(super) warnings: &'a [String],
}

/// Meshes side by side in one SVG (each `size` px square).
pub(super) fn side_by_side(views: &[String], size: f64) -> String {
    let w = size * views.len() as f64;
    let mut s = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {size}" width="{w}" height="{size}" role="img">"#
    );
    for (i, v) in views.iter().enumerate() {
        s.push_str(&v.replacen("<svg ", &format!(r#"<svg x="{}" "#, i as f64 * size), 1));
    }
    s.push_str("</svg>");
    s
}

pub(super) fn fig(id: &str, caption: String, svg: String) -> Figure {
    Figure {
        id: id.to_string(),
        caption,
        svg,
    }
}

/// Descriptors whose PDFs the report draws (Ouhbi et al. 2017, Table 2 / Fig. 13).
pub(super) const PDFS: [(&str, &str); 8] = [
    ("volume", "volume (mm³)"),
    ("area", "area (mm²)"),
    ("mean_radius", "mean radius (mm)"),
    ("sphericity", "sphericity"),
    ("convexity", "convexity"),
    ("flatness", "flatness S/I"),
    ("elongation", "elongation I/L"),
    ("aspect_ratio", "aspect ratio"),
];

/// Histogram PDFs of several populations over one common range.
pub(super) fn pdf_chart(
    title: &str,
    label: &str,
    sets: &[(&str, Vec<f64>)],
    bins: usize,
) -> String {
    let (lo, hi) = sets
        .iter()
        .flat_map(|s| s.1.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
            (l.min(x), h.max(x))
        });
    let range = if hi > lo { Some((lo, hi)) } else { None };
    let mut c = Chart::new(title, label, "PDF");
    for (name, v) in sets {
        let (e, d) = density_histogram(v, bins, range);
        c = c.with(Series::histogram(name, &e, &d));
    }
    c.to_svg()
}

pub(super) fn ks_text(ks: &[KsRow], key: &str) -> String {
    ks.iter()
        .find(|r| r.descriptor == key)
        .map_or("KS: not computed".into(), |r| {
            format!("KS D = {:.3}, p = {:.3}", r.statistic, r.pvalue)
        })
}

pub(super) fn document(d: &ReportData) -> Result<Document, GkError> {
    let (n, k, model) = (d.n, d.k, d.model);
    let bins = ((n as f64).sqrt().round() as usize).clamp(5, 30);
    let mut sections = Vec::new();
    sections.push(pod_section(d)?);
    sections.push(generation_section(d, bins)?);
    sections.push(faces_section(d, bins)?);
    sections.push(meshing_section(d)?);
    sections.push(dem_section(d)?);
    sections.push(files_section());
    Ok(Document {
        title: "grainkit pipeline report".into(),
        warnings: d.warnings.to_vec(),
        intro: vec![format!(
            "Ouhbi et al. (2017)'s chain run end to end by grainkit {} (seed {}): {} grains, {} \
             directions, {} modes, {} DEM grains.",
            env!("CARGO_PKG_VERSION"),
            d.a.seed,
            n,
            model.dimension(),
            k,
            d.chains.len()
        )],
        sections,
    })
}

/// The report's pod section.
pub(super) fn pod_section(d: &ReportData) -> Result<Section, GkError> {
    let n = d.n;
    let model = d.model;
    let eps: Vec<[f64; 2]> = (0..=model.singular_values.len())
        .map(|j| [j as f64, model.epsilon(j)])
        .collect();
    let mut pod = Section {
        id: "pod".into(),
        title: "Scans → POD shape model".into(),
        paragraphs: vec![format!(
            "{n} grains from {}{}: outliers removed, closed surface by the grain α-shape, centred \
             on the centre of mass of the surface and aligned with its principal axes of \
             inertia; radii along {} isotropic directions (Riesz repulsion, Voronoi weights). \
             δ1 = {:.4}; ε ≤ 10 % with {} modes, 5 % with {}, 1 % with {}.",
            if d.a.input.is_some() {
                "the input directory"
            } else {
                "built-in synthetic ballast scans"
            },
            if d.skipped > 0 {
                format!(" ({} inputs left out, see summary.json)", d.skipped)
            } else {
                String::new()
            },
            model.dimension(),
            model.delta1(),
            model.modes_for_error(0.1),
            model.modes_for_error(0.05),
            model.modes_for_error(0.01)
        )],
        ..Default::default()
    };
    pod.figures.push(fig(
        "fig-epsilon",
        "Truncation error ε(k) of the POD (Ouhbi et al. 2017, Fig. 5).".into(),
        Chart::new("POD truncation error", "modes k", "ε(k)")
            .log_y()
            .with(Series::new("ε(k)", eps, SeriesKind::Line))
            .to_svg(),
    ));
    let sv: Vec<[f64; 2]> = model
        .singular_values
        .iter()
        .enumerate()
        .map(|(j, &s)| [(j + 1) as f64, s])
        .collect();
    pod.figures.push(fig(
        "fig-singular",
        "Singular values σ_k.".into(),
        Chart::new("Singular values", "k", "σ_k")
            .log_y()
            .with(Series::new("σ_k", sv, SeriesKind::Markers))
            .to_svg(),
    ));
    let view = View {
        size: 150.0,
        edges: false,
        ..Default::default()
    };
    let mean_mesh = model.mesh(&model.mean, d.triangles)?;
    pod.figures.push(fig(
        "fig-mean",
        "The mean grain r̄ (all grains in their principal frames).".into(),
        mesh_svg(&mean_mesh, "mean grain", &view),
    ));
    for l in 0..3.min(model.modes.len()) {
        let sd = (model.coefficients.iter().map(|c| c[l] * c[l]).sum::<f64>() / n as f64).sqrt();
        let mut views = Vec::new();
        for s in [-2.0, 2.0] {
            let r: Vec<f64> = model
                .mean
                .iter()
                .zip(&model.modes[l])
                .map(|(m, v)| (m + s * sd * v).max(1e-3 * m))
                .collect();
            views.push(mesh_svg(
                &model.mesh(&r, d.triangles)?,
                &format!("mode {} {}2σ", l + 1, if s < 0.0 { "−" } else { "+" }),
                &view,
            ));
        }
        pod.figures.push(fig(
            &format!("fig-mode{}", l + 1),
            format!(
                "Mode {}: r̄ − 2σ·φ{} (left) and r̄ + 2σ·φ{} (right), σ = {:.3} mm the \
                 coefficients' RMS (Ouhbi et al. 2017, Fig. 8).",
                l + 1,
                l + 1,
                l + 1,
                sd
            ),
            side_by_side(&views, 150.0),
        ));
    }
    pod.figures.push(fig(
        "fig-scan",
        "Grain 0's reconstructed surface (α-shape of the cleaned scan), principal frame.".into(),
        mesh_svg(&d.surfaces[0].mesh, "grain 0 surface", &view),
    ));
    Ok(pod)
}

/// The report's generation and descriptors section.
pub(super) fn generation_section(d: &ReportData, bins: usize) -> Result<Section, GkError> {
    let n = d.generated;
    let k = d.k;
    let model = d.model;
    let mut gen = Section {
        id: "generation".into(),
        title: "Generation and descriptors".into(),
        paragraphs: vec![format!(
            "{n} new grains drawn from the kernel density estimate of the first {k} POD \
             coefficients (Soize's kernel, which keeps the data's covariance, at 1.7 times \
             Silverman's width; each draw's parent's planar regions made planar again and the \
             grain projected back onto the {k} modes, so flat faces survive; ε({k}) = {:.3}), \
             compared with the scanned grains reconstructed with {k} modes (the population the \
             estimate models) and with all modes (truncation included), all as star-shaped \
             meshes over the same directions. Two-sample Kolmogorov–Smirnov statistics \
             (Ouhbi et al. 2017, Table 2).",
            model.epsilon(k)
        )],
        ..Default::default()
    };
    let mut rows = Vec::new();
    let f = |x: Option<f64>| format!("{:.3}", x.unwrap_or(f64::NAN));
    // Descriptors in alphabetical order, as the table always listed them.
    let mut ks = d.ks.to_vec();
    ks.sort_by_key(|r| r.descriptor);
    for v in &ks {
        let key = v.descriptor;
        let all = d.ks_all.iter().find(|r| r.descriptor == key);
        rows.push(vec![
            key.to_string(),
            format!("{:.4}", mean(&column(d.rows_s, key))),
            format!("{:.4}", mean(&column(d.rows_k, key))),
            format!("{:.4}", mean(&column(d.rows_g, key))),
            f(Some(v.statistic)),
            f(Some(v.pvalue)),
            f(all.map(|r| r.statistic)),
            f(all.map(|r| r.pvalue)),
        ]);
    }
    gen.tables.push(Table {
        caption: format!(
            "Descriptor means and two-sample KS tests of the generated grains against the \
             scanned ones with {k} modes and with all modes"
        ),
        header: [
            "descriptor",
            "mean scanned",
            &format!("mean scanned, {k} modes"),
            "mean generated",
            &format!("KS D vs {k} modes"),
            "p",
            "KS D vs all modes",
            "p",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    let sets = |key: &str| descriptor_sets(d, key);
    for (key, label) in PDFS {
        gen.figures.push(fig(
            &format!("fig-pdf-{key}"),
            format!(
                "PDF of {label} (Ouhbi et al. 2017, Figs. 10 and 13): scanned (all modes, and {k} \
                 modes) and generated; against \
                 {k} modes {}; against all modes {}.",
                ks_text(d.ks, key),
                ks_text(d.ks_all, key)
            ),
            pdf_chart(label, label, &sets(key), bins),
        ));
    }
    gen.tables.push(generators_table(d.generators, k, n));
    Ok(gen)
}

/// The report's files section.
pub(super) fn files_section() -> Section {
    Section {
        id: "files".into(),
        title: "Files".into(),
        tables: vec![Table {
            caption: "Written next to this report".into(),
            header: vec!["path".into(), "contents".into()],
            rows: [
                (
                    "scans/",
                    "the built-in synthetic scans (.xyz), when no --input",
                ),
                ("clean/", "closed surfaces in their principal frames (.ply)"),
                (
                    "model.gkpod",
                    "the POD model (grainkit pod info model.gkpod)",
                ),
                (
                    "scanned_star/",
                    "scanned grains reconstructed with all modes",
                ),
                (
                    "scanned_k/",
                    "scanned grains reconstructed with the generation's k modes",
                ),
                ("generated/", "generated grains (.ply)"),
                ("meshing/", "generated grain 0 at every meshing stage"),
                ("dem_grains/", "the DEM polyhedra (convex hulls, mm)"),
                ("dem/", "timeseries.csv and grains.pvd (ParaView: grains, walls and the contact network over time)"),
                (
                    "lmgc90/",
                    "DATBOX, command.py (chipy) and gen_sample.py for LMGC90",
                ),
                ("summary.json", "every number of this report"),
            ]
            .iter()
            .map(|(a, b)| vec![a.to_string(), b.to_string()])
            .collect(),
        }],
        ..Default::default()
    }
}
