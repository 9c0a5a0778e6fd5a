//! Ouhbi et al. (2017)'s compression test from grain meshes to its packing statistics (Ouhbi et al.,
//! "3D particle shape modelling and optimization through proper orthogonal decomposition",
//! Granular Matter 2017, §4): each grain's convex hull decimated to a face count and made
//! convex again, in metres ([`prepare_grains`]); the periodic cell sized to the grains; the
//! circumscribed spheres deposited and replaced by the grains; the upper plate pushed by F0
//! until equilibrium, under the energy audit ([`compression_test`]). An [`Observer`] sees the
//! initial state and every step (progress, time series, snapshots) and stops the run by
//! returning an error ([`GkError::Cancelled`] for a user's cancel).

use crate::dem::body::Polyhedron;
use crate::dem::compression::{self, Cell, CompressionOptions, CompressionResult, Sample};
use crate::dem::deposition::Deposit;
use crate::dem::lmgc90::Deck;
use crate::dem::scene::Scene;
use crate::error::{GkError, Result};
use crate::mesh::TriMesh;
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;

/// How a grain mesh becomes a DEM body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrainPreparation {
    /// Faces after decimation of the convex hull (Ouhbi et al. 2017: 100), which is then made convex
    /// again; a hull with fewer faces is kept as it is.
    pub faces: usize,
    /// Metres per mesh unit (1e-3: meshes in millimetres).
    pub unit: f64,
    /// Grain density (kg/m³).
    pub density: f64,
}

impl Default for GrainPreparation {
    fn default() -> Self {
        GrainPreparation {
            faces: 100,
            unit: 1e-3,
            density: CompressionOptions::default().density,
        }
    }
}

/// One grain mesh as a DEM body: hull, decimation to `p.faces`, hull again, scaled to metres.
pub fn prepare_grain(mesh: &TriMesh, p: &GrainPreparation) -> Result<Polyhedron> {
    if p.faces < 4 {
        return Err(GkError::InvalidArgument(format!(
            "a grain needs at least 4 faces (got {})",
            p.faces
        )));
    }
    compression::dem_body(
        &compression::prepare_grain(mesh, p.faces)?,
        p.unit,
        p.density,
    )
}

/// The first `count` of `meshes` as DEM bodies, cycled when there are fewer: each mesh is
/// prepared once, in parallel, and copied where the cycle repeats it. `done` is called after
/// each mesh (from the worker threads). A failing mesh is named by `name(index)` (a file, or
/// "grain mesh i").
pub fn prepare_grains(
    meshes: &[TriMesh],
    count: usize,
    p: &GrainPreparation,
    name: &(dyn Fn(usize) -> String + Sync),
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Polyhedron>> {
    if meshes.is_empty() || count == 0 {
        return Err(GkError::InvalidArgument(format!(
            "no grains to prepare ({} meshes, count {count})",
            meshes.len()
        )));
    }
    let used = &meshes[..meshes.len().min(count)];
    let prepared = used
        .par_iter()
        .enumerate()
        .map(|(i, m)| {
            let b = prepare_grain(m, p).map_err(|e| match e {
                GkError::InvalidArgument(m) => GkError::InvalidArgument(m),
                e => GkError::InvalidMesh(format!("{}: {e}", name(i))),
            });
            done();
            b
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((0..count)
        .map(|i| prepared[i % prepared.len()].clone())
        .collect())
}

/// The test's settings: the compression options, and the cell when it is not sized to the
/// grains (`section`: the side in m; `force`: the upper plate's force in N, else Ouhbi et al.'s
/// stress on the section).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CompressionSetup {
    pub options: CompressionOptions,
    pub section: Option<f64>,
    pub force: Option<f64>,
    /// A time-series row is kept in the result every this many steps (0 or 1: every step).
    pub sample_every: u64,
}

/// What the test gives: the options as run (the cell's section and force set), the cell,
/// the deposition's report, the compression's result, the final scene and the timings.
#[derive(Clone, Debug)]
pub struct CompressionTest {
    pub options: CompressionOptions,
    pub cell: Cell,
    pub deposition: Option<Deposit>,
    pub result: CompressionResult,
    pub scene: Scene,
    /// Wall seconds of the initial state (deposition) and of the compression.
    pub deposition_seconds: f64,
    pub compression_seconds: f64,
    /// Contact points and NLGS iterations summed over the compression's steps.
    pub contact_points: usize,
    pub nlgs_iterations: usize,
}

/// Watches a [`compression_test`]. An error from either method ends the test with it.
pub trait Observer {
    /// The initial state, before the first step (the options with the cell's section and
    /// force set).
    fn initial(
        &mut self,
        _scene: &Scene,
        _options: &CompressionOptions,
        _cell: &Cell,
    ) -> Result<()> {
        Ok(())
    }
    /// After every step.
    fn step(&mut self, _scene: &Scene, _sample: &Sample) -> Result<()> {
        Ok(())
    }
}

/// Watches nothing.
impl Observer for () {}

/// The cell for `bodies` and the deposited initial state.
fn initial_state(
    bodies: Vec<Polyhedron>,
    setup: &CompressionSetup,
) -> Result<(CompressionOptions, Cell, Scene, Option<Deposit>)> {
    if bodies.is_empty() {
        return Err(GkError::InvalidArgument("no grains to compress".into()));
    }
    let (options, cell) = compression::sized(setup.options, &bodies, setup.section, setup.force)?;
    let (scene, deposition) = compression::initial_state(bodies, &options)?;
    Ok((options, cell, scene, deposition))
}

/// The test's initial state alone: the cell, and the grains deposited (or on the lattice)
/// between the bottom and the upper plate, ready to compress.
#[derive(Clone, Debug)]
pub struct Deposition {
    /// The options with the cell's section and force set.
    pub options: CompressionOptions,
    pub cell: Cell,
    /// The scene: grains, the fixed bottom plate, the upper plate pushed by the force (its
    /// mass M = F T²/2H0), the periodic cell.
    pub scene: Scene,
    /// The deposition's report (`None` for the lattice).
    pub deposit: Option<Deposit>,
    pub seconds: f64,
}

/// The cell for `bodies` and the initial state [`compression_test`] compresses (the paper's
/// circumscribed spheres deposited under gravity, each replaced by its grain).
pub fn deposit(bodies: Vec<Polyhedron>, setup: &CompressionSetup) -> Result<Deposition> {
    let clock = Instant::now();
    let (options, cell, scene, deposit) = initial_state(bodies, setup)?;
    Ok(Deposition {
        options,
        cell,
        scene,
        deposit,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// Ouhbi et al. (2017)'s compression test of `bodies` (SI units; [`prepare_grains`] makes them from
/// meshes): the cell, the initial state, then the compression to equilibrium or
/// `max_time`, each step shown to `observer`.
pub fn compression_test(
    bodies: Vec<Polyhedron>,
    setup: &CompressionSetup,
    observer: &mut dyn Observer,
) -> Result<CompressionTest> {
    let Deposition {
        options,
        cell,
        mut scene,
        deposit: deposition,
        seconds: deposition_seconds,
    } = deposit(bodies, setup)?;
    observer.initial(&scene, &options, &cell)?;
    let clock = Instant::now();
    let (mut points, mut iterations) = (0, 0);
    let result = compression::run(&mut scene, &options, setup.sample_every, |s, x| {
        points += x.points;
        iterations += x.iterations;
        observer.step(s, x)
    })?;
    Ok(CompressionTest {
        options,
        cell,
        deposition,
        result,
        scene,
        deposition_seconds,
        compression_seconds: clock.elapsed().as_secs_f64(),
        contact_points: points,
        nlgs_iterations: iterations,
    })
}

/// The test's initial state for `bodies` written as an LMGC90 deck: the DATBOX folder
/// `datbox`, with `command.py` (the same compression in LMGC90) and `gen_sample.py` beside
/// it. Returns the deck, the cell and the initial scene.
pub fn lmgc90_deck(
    bodies: Vec<Polyhedron>,
    setup: &CompressionSetup,
    datbox: &Path,
) -> Result<(Deck, Cell, Scene)> {
    let (options, cell, scene, _) = initial_state(bodies, setup)?;
    let settings = compression::command_settings(&scene, &options);
    let deck = crate::dem::lmgc90::export_compression(&scene, &settings, datbox)?;
    Ok((deck, cell, scene))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::primitives::cuboid;

    #[test]
    fn grains_are_cycled_and_bad_meshes_named() {
        let cube = cuboid(10.0, 12.0, 14.0);
        let p = GrainPreparation::default();
        let g = prepare_grains(
            std::slice::from_ref(&cube),
            3,
            &p,
            &|i| format!("grain mesh {i}"),
            &|| {},
        )
        .unwrap();
        assert_eq!(g.len(), 3);
        // 10 × 12 × 14 mm at 2700 kg/m³.
        assert!((g[2].mass - 1.68e-6 * 2700.0).abs() < 1e-9, "{}", g[2].mass);
        let flat = TriMesh::new(
            vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
            vec![[0, 1, 2]],
        )
        .unwrap();
        let e = prepare_grains(
            &[cube.clone(), flat],
            2,
            &p,
            &|i| format!("grain mesh {i}"),
            &|| {},
        )
        .unwrap_err();
        assert!(e.to_string().contains("grain mesh 1"), "{e}");
        assert!(prepare_grains(&[], 2, &p, &|i| format!("grain mesh {i}"), &|| {}).is_err());
        let few = GrainPreparation { faces: 3, ..p };
        assert!(matches!(
            prepare_grains(&[cube], 1, &few, &|i| format!("grain mesh {i}"), &|| {}),
            Err(GkError::InvalidArgument(_))
        ));
    }

    struct StopAt(u64);
    impl Observer for StopAt {
        fn step(&mut self, scene: &Scene, _: &Sample) -> Result<()> {
            if scene.steps >= self.0 {
                return Err(GkError::Cancelled(format!(
                    "stopped at step {}",
                    scene.steps
                )));
            }
            Ok(())
        }
    }

    #[test]
    fn an_observer_stops_the_test() {
        let g = prepare_grains(
            &[cuboid(10.0, 12.0, 14.0)],
            4,
            &Default::default(),
            &|i| i.to_string(),
            &|| {},
        )
        .unwrap();
        let e = compression_test(g, &CompressionSetup::default(), &mut StopAt(5)).unwrap_err();
        assert!(
            matches!(e, GkError::Cancelled(ref m) if m.contains("step 5")),
            "{e}"
        );
    }
}
