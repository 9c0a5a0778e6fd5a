//! The pipeline's stage helpers: the DEM options at reduced size, the generators compared,
//! the meshing chain of one grain.

use super::*;
use grainkit::dem::scene::Scene;
use grainkit::protocols::{self, CompressionSetup, GrainPreparation, Observer};

/// Stage 1's results: where the inputs came from, the directions' quadrature, each usable
/// grain's surface (principal frame) and radii, and the inputs left out with their reasons.
pub(super) struct Surfaces {
    pub(super) scans_dir: PathBuf,
    pub(super) q: grainkit::sphere::quadrature::Quadrature,
    pub(super) surfaces: Vec<(TriMesh, Vec<f64>)>,
    pub(super) skipped: Vec<Value>,
}

/// Stage 1: scans (built-in, or the user's scans or meshes) → closed surfaces in their
/// principal frames and their radii; a bad input is reported and left out.
pub(super) fn scanned_surfaces(a: &Args, out: &Path) -> Result<Surfaces, GkError> {
    let clean = mkdir(&out.join("clean"))?;
    let so = grainkit::scan::ScanOptions::default();
    let (sources, scans_dir): (Vec<PathBuf>, PathBuf) = match &a.input {
        Some(dir) => {
            // Scans when there are any (a `grainkit synth` folder holds both), else
            // spherical-harmonic grains (NIST .anm), else meshes.
            let mut v = crate::common::scan_files(dir)
                .or_else(|_| crate::common::anm_files(dir))
                .or_else(|_| mesh_files(dir))?;
            v.truncate(a.grains);
            (v, dir.clone())
        }
        None => {
            let dir = mkdir(&out.join("scans"))?;
            let syn = grainkit::synth::SynthOptions::default();
            let b = bar(a.grains, "synthetic scans");
            (0..a.grains)
                .into_par_iter()
                .try_for_each(|i| -> Result<(), GkError> {
                    let g = grainkit::synth::grain(a.seed, i as u64, &syn)?;
                    write_cloud(
                        grain_path(&dir, i, "xyz"),
                        &g.scan,
                        &WriteOptions::default(),
                    )?;
                    b.inc(1);
                    Ok(())
                })?;
            b.finish_and_clear();
            (
                (0..a.grains).map(|i| grain_path(&dir, i, "xyz")).collect(),
                dir,
            )
        }
    };
    let q = voronoi_quadrature(&repulsion(a.directions, 100))?;
    let b = bar(sources.len(), "surfaces");
    let results: Vec<Result<(TriMesh, Vec<f64>), GkError>> = sources
        .par_iter()
        .enumerate()
        .map(|(i, f)| {
            let r = (|| {
                let m = grain_surface(f, &so)?;
                let mp = mass_properties(&m)?;
                let m = grainkit::scan::align::to_frame(&m, mp.centroid, &mp.principal_axes)?;
                write_mesh(grain_path(&clean, i, "ply"), &m, &WriteOptions::default())?;
                let radii = principal_radii(&m, &q.directions)?.radii;
                Ok((m, radii))
            })();
            b.inc(1);
            r
        })
        .collect();
    b.finish_and_clear();
    // A bad scan (partial, not a single grain, malformed) is reported and left out; the
    // run goes on while the POD has grains enough.
    let mut surfaces = Vec::with_capacity(results.len());
    let mut skipped = Vec::new();
    for (f, r) in sources.iter().zip(results) {
        match r {
            Ok(s) => surfaces.push(s),
            Err(e) => {
                eprintln!("grainkit: warning: skipped {}: {e}", f.display());
                skipped.push(json!({"file": f.display().to_string(), "error": e.to_string()}));
            }
        }
    }
    if surfaces.len() < 3 {
        return Err(GkError::InvalidArgument(format!(
            "{}: {} of {} grains usable; the POD needs at least 3",
            scans_dir.display(),
            surfaces.len(),
            sources.len()
        )));
    }
    Ok(Surfaces {
        scans_dir,
        q,
        surfaces,
        skipped,
    })
}

/// Stage 5: each generated grain through the meshing chain; grain 0's stages and every DEM
/// hull written. A grain the chain fails on (no α gives one closed genus-0 surface, say) is
/// left out and returned with its error; fewer than two meshed grains is an error.
pub(super) fn meshing_stage(
    generated: &[TriMesh],
    out: &Path,
) -> Result<(Vec<MeshingChain>, Vec<String>), GkError> {
    let mesh_dir = mkdir(&out.join("meshing"))?;
    let b = bar(generated.len(), "meshes");
    let results: Vec<Result<MeshingChain, GkError>> = generated
        .par_iter()
        .map(|m| {
            let c = meshing_chain(m.vertices(), &DECIMATION_TARGETS);
            b.inc(1);
            c
        })
        .collect();
    b.finish_and_clear();
    let mut chains = Vec::with_capacity(results.len());
    let mut failed = Vec::new();
    for (i, r) in results.into_iter().enumerate() {
        match r {
            Ok(c) => chains.push(c),
            Err(e) => failed.push(format!("generated grain {i}: {e}")),
        }
    }
    if chains.len() < 2 {
        return Err(GkError::Degenerate(format!(
            "the meshing chain failed on {} of {} generated grains ({})",
            failed.len(),
            generated.len(),
            failed.join("; ")
        )));
    }
    let shown = &chains[0];
    for (name, m) in shown.stages() {
        write_mesh(
            mesh_dir.join(format!("grain_00000_{name}.ply")),
            m,
            &WriteOptions::default(),
        )?;
    }
    let dem_meshes = mkdir(&out.join("dem_grains"))?;
    for (i, c) in chains.iter().enumerate() {
        write_mesh(
            grain_path(&dem_meshes, i, "ply"),
            &c.hull,
            &WriteOptions::default(),
        )?;
    }
    Ok((chains, failed))
}

/// Stage 6's results: the compression's options and result, and its wall time.
pub(super) struct Dem {
    pub(super) options: CompressionOptions,
    pub(super) result: compression::CompressionResult,
    pub(super) seconds: f64,
    pub(super) deposition: Option<grainkit::dem::deposition::Deposit>,
    pub(super) cell: compression::Cell,
}

/// Stage 6's observer: the deck of the initial state, the snapshots and the progress bar.
struct Stage6 {
    deck: PathBuf,
    series: grainkit::dem::paraview::Series,
    bar: indicatif::ProgressBar,
}

impl Observer for Stage6 {
    fn initial(
        &mut self,
        scene: &Scene,
        o: &CompressionOptions,
        _: &compression::Cell,
    ) -> grainkit::Result<()> {
        let settings = compression::command_settings(scene, o);
        grainkit::dem::lmgc90::export_compression(scene, &settings, &self.deck.join("DATBOX"))?;
        self.bar = bar((o.max_time / o.dt).ceil() as usize, "DEM steps");
        self.series.write(scene)
    }

    fn step(&mut self, s: &Scene, _: &Sample) -> grainkit::Result<()> {
        self.bar.set_position(s.steps);
        Ok(())
    }
}

/// Stage 6: the meshed grains' hulls (mm) as DEM bodies, deposited, exported as an LMGC90
/// deck and compressed; VTK snapshots and the time series written.
pub(super) fn dem_stage(
    chains: &[MeshingChain],
    friction: f64,
    max_time: f64,
    out: &Path,
) -> Result<Dem, GkError> {
    let grain = GrainPreparation::default();
    let bodies: Vec<Polyhedron> = chains
        .iter()
        .map(|c| compression::dem_body(&c.hull, grain.unit, grain.density))
        .collect::<Result<_, _>>()?;
    let setup = CompressionSetup {
        options: CompressionOptions {
            friction,
            max_time,
            ..Default::default()
        },
        section: None,
        force: None,
        sample_every: 10,
    };
    let dem_dir = mkdir(&out.join("dem"))?;
    let mut stage = Stage6 {
        deck: mkdir(&out.join("lmgc90"))?,
        series: grainkit::dem::paraview::Series::new(&dem_dir, "grains"),
        bar: indicatif::ProgressBar::hidden(),
    };
    let t = protocols::compression_test(bodies, &setup, &mut stage)?;
    stage.bar.finish_and_clear();
    stage.series.write(&t.scene)?;
    write_atomic(&dem_dir.join("timeseries.csv"), |w| {
        writeln!(w, "{}", Sample::CSV_HEADER)?;
        for s in &t.result.samples {
            writeln!(w, "{}", s.csv_row())?;
        }
        Ok(())
    })?;
    Ok(Dem {
        options: t.options,
        result: t.result,
        seconds: t.compression_seconds,
        deposition: t.deposition,
        cell: t.cell,
    })
}

/// Issue 20's study on the pipeline's model: `n` grains from each generator (KDE, KDE with
/// faces, Gaussian, PLoM) at k modes, compared with the scanned grains at all modes and at k
/// modes, whose descriptors stage 4 has computed (`described`).
pub(super) fn generators_compared(
    model: &PodModel,
    triangles: &[[u32; 3]],
    described: (&[DescribedFile], &[DescribedFile]),
    k: usize,
    n: usize,
    seed: u64,
) -> Result<Vec<Summary>, GkError> {
    use grainkit::study::generation::{descriptor_row, study_at, summarize, Method, StudyOptions};
    let rows = |d: &[DescribedFile]| -> Result<Vec<[f64; 12]>, GkError> {
        d.iter()
            .map(|r| {
                r.descriptors().map(descriptor_row).ok_or_else(|| {
                    GkError::Numerical(format!(
                        "{}: {}",
                        r.file,
                        r.error().unwrap_or("not described")
                    ))
                })
            })
            .collect()
    };
    let o = StudyOptions {
        modes: vec![k],
        methods: vec![
            Method::Kde,
            Method::KdeFaces,
            Method::Gaussian,
            Method::Plom,
        ],
        generated: n.max(2),
        directions: model.dimension(),
        plom: Default::default(),
    };
    let cells = study_at(
        model,
        triangles,
        &rows(described.0)?,
        &rows(described.1)?,
        k,
        &o,
        seed,
    )?;
    Ok(summarize(
        &cells
            .into_iter()
            .map(|c| ("pipeline".to_string(), seed, c))
            .collect::<Vec<_>>(),
    ))
}

/// KS p of every descriptor for each generator, and the issue-20 bar's other terms.
pub(super) fn generators_table(g: &[Summary], k: usize, n: usize) -> Table {
    let mut rows: Vec<Vec<String>> = grainkit::study::generation::DESCRIPTORS
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let mut r = vec![name.to_string()];
            r.extend(g.iter().map(|s| format!("{:.3}", s.rows[i].p_k)));
            r
        })
        .collect();
    let line = |label: &str, f: &dyn Fn(&Summary) -> String| {
        let mut r = vec![label.to_string()];
        r.extend(g.iter().map(f));
        r
    };
    rows.push(line("descriptors with p > 0.05", &|s| {
        format!("{} / 12", s.bar.passing)
    }));
    rows.push(line("sd ratio, convexity", &|s| {
        format!("{:.2}", s.bar.convexity_sd)
    }));
    rows.push(line("sd ratio, large faces", &|s| {
        format!("{:.2}", s.bar.large_faces_sd)
    }));
    rows.push(line(
        "copies (nearer than ½ the scanned NN distance)",
        &|s| format!("{:.1} %", 100.0 * s.bar.copies),
    ));
    let mut header = vec!["KS p vs scanned at k modes".to_string()];
    header.extend(g.iter().map(|s| s.method.name().to_string()));
    Table {
        caption: format!(
            "The four generators on this model ({n} grains each, k = {k}, one seed;              `grainkit study generation` runs the full study): two-sample KS p of each              descriptor against the scanned grains at {k} modes, the spreads of convexity and              of the large-face count (generated / scanned), and the share of generated              grains nearer a scanned grain (POD coefficients) than half the scanned grains'              median nearest-neighbour distance"
        ),
        header,
        rows,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grain_the_meshing_chain_fails_on_is_left_out_and_named() {
        let dir = tempfile::tempdir().unwrap();
        let ball = grainkit::mesh::primitives::icosphere(3, 10.0);
        // Coplanar points: no tetrahedron, so no α-shape.
        let flat = TriMesh::new(
            vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
            ],
            vec![[0, 1, 2], [1, 3, 2]],
        )
        .unwrap();
        let (chains, failed) =
            meshing_stage(&[ball.clone(), flat.clone(), ball.clone()], dir.path()).unwrap();
        assert_eq!(chains.len(), 2);
        assert_eq!(failed.len(), 1);
        assert!(failed[0].starts_with("generated grain 1: "), "{failed:?}");
        // Fewer than two meshed grains: an error that says why.
        let Err(e) = meshing_stage(&[ball, flat], dir.path()) else {
            panic!("one meshed grain is not a DEM sample");
        };
        assert!(e.to_string().contains("failed on 1 of 2"), "{e}");
    }
}
