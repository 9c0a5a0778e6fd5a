//! The pipeline run's warnings, printed and kept in summary.json.

use super::*;

/// The run's warnings, one sentence each: inputs left out, decimations that missed their
/// target, a deposition that did not settle, a compression that ended at its time limit.
pub(super) fn run_warnings(
    skipped: usize,
    inputs: usize,
    chains: &[MeshingChain],
    deposition: Option<&grainkit::dem::deposition::Deposit>,
    r: &compression::CompressionResult,
    force: f64,
) -> Vec<String> {
    let mut w = Vec::new();
    if skipped > 0 {
        w.push(format!(
            "{skipped} of {inputs} input grains were left out (reasons in summary.json, skipped)"
        ));
    }
    let missed: Vec<String> = chains
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            c.missed
                .iter()
                .map(move |(t, got)| format!("grain {i}: {got} faces for {t}"))
        })
        .collect();
    if !missed.is_empty() {
        w.push(format!(
            "decimation missed its target on {} meshes ({})",
            missed.len(),
            missed.join("; ")
        ));
    }
    if let Some(u) = deposition.and_then(|d| d.unsettled_warning()) {
        w.push(format!("DEM: {u}"));
    }
    if !r.equilibrium {
        let last = r.samples.last();
        w.push(format!(
            "DEM: no equilibrium by the time limit t = {:.3} s ({} steps): kinetic energy ratio \
             {:.2e}, wall forces {:.1} and {:.1} N against {:.1} N; its ρ, z and x0 are not \
             seed 000's quasi-static values",
            r.time,
            r.steps,
            last.map_or(f64::NAN, |s| s.kinetic_ratio),
            r.wall_forces[0],
            r.wall_forces[1],
            force
        ));
    }
    w
}
