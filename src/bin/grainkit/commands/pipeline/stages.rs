//! The pipeline's command-line side: the inputs read from files (or the built-in scans
//! written), the observer that prints the stages and drives the progress bars, and the files
//! written from the library's [`Pipeline`].

use super::*;
use grainkit::dem::scene::Scene;
use grainkit::protocols::pipeline::{GrainInput, Pipeline, PipelineObserver, Stage};
use grainkit::protocols::Observer;

/// The inputs: where they came from, each grain (a file read, or a built-in scan), and
/// the files that could not be read (with their reasons).
pub(super) struct Inputs {
    pub(super) dir: PathBuf,
    pub(super) files: Vec<PathBuf>,
    pub(super) grains: Vec<GrainInput>,
    pub(super) unreadable: Vec<Value>,
}

/// One input file as the pipeline takes it: a spherical-harmonic grain's dense mesh, a
/// scan's points, or a closed mesh.
fn read_input(path: &Path) -> Result<GrainInput, GkError> {
    use crate::commands::scan::{is_cloud_file, ANM_RESOLUTION};
    if crate::common::is_anm(path) {
        let s = grainkit::sh::eval::ShSurface::new(grainkit::sh::anm::read(path)?);
        return Ok(GrainInput::Surface(grainkit::sh::mesh::dense_mesh(
            &s,
            ANM_RESOLUTION,
        )?));
    }
    Ok(if is_cloud_file(path)? {
        GrainInput::Scan(grainkit::mesh::io::read_cloud(path)?)
    } else {
        GrainInput::Surface(grainkit::mesh::io::read_mesh(path)?)
    })
}

/// The built-in synthetic scans (written to `out/scans`) or the user's files.
pub(super) fn inputs(a: &Args, out: &Path) -> Result<Inputs, GkError> {
    match &a.input {
        Some(dir) => {
            // Scans when there are any (a `grainkit synth` folder holds both), else
            // spherical-harmonic grains (NIST .anm), else meshes.
            let mut files = crate::common::scan_files(dir)
                .or_else(|_| crate::common::anm_files(dir))
                .or_else(|_| mesh_files(dir))?;
            files.truncate(a.grains);
            let read: Vec<Result<GrainInput, GkError>> =
                files.par_iter().map(|f| read_input(f)).collect();
            let (mut kept, mut grains, mut unreadable) = (Vec::new(), Vec::new(), Vec::new());
            for (f, r) in files.into_iter().zip(read) {
                match r {
                    Ok(g) => {
                        kept.push(f);
                        grains.push(g);
                    }
                    Err(e) => {
                        eprintln!("grainkit: warning: skipped {}: {e}", f.display());
                        unreadable
                            .push(json!({"file": f.display().to_string(), "error": e.to_string()}));
                    }
                }
            }
            Ok(Inputs {
                dir: dir.clone(),
                files: kept,
                grains,
                unreadable,
            })
        }
        None => {
            let dir = mkdir(&out.join("scans"))?;
            let syn = grainkit::synth::SynthOptions::default();
            let b = bar(a.grains, "synthetic scans");
            let grains = (0..a.grains)
                .into_par_iter()
                .map(|i| -> Result<GrainInput, GkError> {
                    let g = grainkit::synth::grain(a.seed, i as u64, &syn)?;
                    write_cloud(
                        grain_path(&dir, i, "xyz"),
                        &g.scan,
                        &WriteOptions::default(),
                    )?;
                    b.inc(1);
                    Ok(GrainInput::Scan(g.scan))
                })
                .collect::<Result<Vec<_>, _>>()?;
            b.finish_and_clear();
            Ok(Inputs {
                files: (0..a.grains).map(|i| grain_path(&dir, i, "xyz")).collect(),
                dir,
                grains,
                unreadable: Vec::new(),
            })
        }
    }
}

/// Prints each stage as it starts, a progress bar for its grains and for the DEM's steps,
/// and the DEM's first ParaView snapshot.
pub(super) struct Progress {
    pub(super) bar: indicatif::ProgressBar,
    pub(super) series: grainkit::dem::paraview::Series,
    /// Stages the command runs in all (the library's and the report).
    pub(super) total: usize,
}

impl Observer for Progress {
    fn initial(
        &mut self,
        scene: &Scene,
        o: &CompressionOptions,
        _: &compression::Cell,
    ) -> grainkit::Result<()> {
        self.bar.reset();
        self.bar.set_length((o.max_time / o.dt).ceil() as u64);
        self.bar.set_prefix("DEM steps");
        self.series.write(scene)
    }

    fn step(&mut self, s: &Scene, _: &Sample) -> grainkit::Result<()> {
        self.bar.set_position(s.steps);
        Ok(())
    }
}

impl PipelineObserver for Progress {
    fn stage(&mut self, stage: Stage, items: usize) -> grainkit::Result<()> {
        self.bar.finish_and_clear();
        eprintln!(
            "[{}/{}] {}",
            stage.index() + 1,
            self.total,
            stage.describe()
        );
        self.bar.reset();
        self.bar.set_length(items as u64);
        self.bar.set_prefix("grains");
        Ok(())
    }
}

/// Every mesh of `meshes` as `dir/grain_XXXXX.ply`, in parallel.
fn write_all(dir: &Path, meshes: &[&TriMesh]) -> Result<(), GkError> {
    meshes
        .par_iter()
        .enumerate()
        .try_for_each(|(i, m)| write_mesh(grain_path(dir, i, "ply"), m, &WriteOptions::default()))
}

/// The run's files: the surfaces, the model, the star meshes (all modes, k modes,
/// generated), grain 0's meshing stages and the DEM grains, the DEM's last snapshot and
/// time series, and the LMGC90 deck of the DEM's initial state.
pub(super) fn write_files(
    p: &Pipeline,
    series: &mut grainkit::dem::paraview::Series,
    out: &Path,
) -> Result<(), GkError> {
    write_all(
        &mkdir(&out.join("clean"))?,
        &p.surfaces.iter().map(|s| &s.mesh).collect::<Vec<_>>(),
    )?;
    file::save(out.join("model.gkpod"), &p.model)?;
    write_all(
        &mkdir(&out.join("scanned_star"))?,
        &p.scanned.iter().collect::<Vec<_>>(),
    )?;
    write_all(
        &mkdir(&out.join("scanned_k"))?,
        &p.scanned_k.iter().collect::<Vec<_>>(),
    )?;
    write_all(
        &mkdir(&out.join("generated"))?,
        &p.generated.iter().collect::<Vec<_>>(),
    )?;
    let mesh_dir = mkdir(&out.join("meshing"))?;
    for (name, m) in p.chains[0].stages() {
        write_mesh(
            mesh_dir.join(format!("grain_00000_{name}.ply")),
            m,
            &WriteOptions::default(),
        )?;
    }
    write_all(
        &mkdir(&out.join("dem_grains"))?,
        &p.chains.iter().map(|c| &c.hull).collect::<Vec<_>>(),
    )?;
    series.write(&p.compression.scene)?;
    write_atomic(&out.join("dem").join("timeseries.csv"), |w| {
        writeln!(w, "{}", Sample::CSV_HEADER)?;
        for s in &p.compression.result.samples {
            writeln!(w, "{}", s.csv_row())?;
        }
        Ok(())
    })?;
    p.write_lmgc90(&mkdir(&out.join("lmgc90"))?.join("DATBOX"))?;
    Ok(())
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
