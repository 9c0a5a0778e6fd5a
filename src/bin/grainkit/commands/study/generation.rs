//! `grainkit study generation`: the study of the generators.

use crate::common::{value, with_fields};
use grainkit::mesh::TriMesh;
use grainkit::sh::{anm, eval::ShSurface, mesh::dense_mesh};
use grainkit::GkError;
use serde_json::json;
use std::path::Path;

use super::NIST;

pub struct GenerationArgs {
    pub sizes: Vec<usize>,
    pub modes: Vec<usize>,
    pub seeds: Vec<u64>,
    pub generated: usize,
    pub directions: usize,
    pub plom_basis: Option<usize>,
    pub methods: Vec<grainkit::study::generation::Method>,
    pub nist: bool,
    pub json: bool,
}

/// `grainkit study generation`: every cell, then the medians over seeds.
pub fn generation(a: GenerationArgs) -> Result<(), GkError> {
    use grainkit::study::generation::{study_builtin, study_meshes, Cell, StudyOptions};
    if a.sizes.iter().any(|&n| n < 3)
        || a.seeds.is_empty()
        || a.modes.is_empty()
        || a.methods.is_empty()
        || (a.sizes.is_empty() && !a.nist)
    {
        return Err(GkError::InvalidArgument(
            "study generation: sizes of at least 3 grains, one seed and one k at least".into(),
        ));
    }
    let mut o = StudyOptions {
        modes: a.modes.clone(),
        methods: a.methods.clone(),
        generated: a.generated,
        directions: a.directions,
        plom: grainkit::generate::plom::PlomOptions {
            basis: a.plom_basis,
            ..Default::default()
        },
    };
    let synth = grainkit::synth::SynthOptions::default();
    let mut cells: Vec<(String, u64, Cell)> = Vec::new();
    for &n in &a.sizes {
        for &seed in &a.seeds {
            eprintln!("built-in crushed rock: {n} grains, seed {seed}");
            for c in study_builtin(&synth, n, seed, &o)? {
                cells.push(("crushed".into(), seed, c));
            }
        }
    }
    if a.nist {
        eprintln!("NIST: 16 particles");
        let meshes: Vec<TriMesh> = NIST
            .iter()
            .map(|(name, text)| {
                let c = anm::parse(text, Path::new(name))?;
                dense_mesh(&ShSurface::new(c), 40)
            })
            .collect::<Result<_, GkError>>()?;
        // k < n: 16 grains carry at most 15 modes.
        o.modes = a
            .modes
            .iter()
            .map(|&k| k.min(15))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        for &seed in &a.seeds {
            for c in study_meshes(&meshes, &o, seed)? {
                cells.push(("nist".into(), seed, c));
            }
        }
    }
    let summary = grainkit::study::generation::summarize(&cells);
    if a.json {
        let all: Vec<serde_json::Value> = cells
            .iter()
            .map(|(pop, seed, c)| with_fields(c, json!({"population": pop, "seed": seed})))
            .collect();
        let medians = value(&summary);
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({"cells": all, "medians": medians})).expect("JSON")
        );
    } else {
        for s in &summary {
            let rows: Vec<String> = s
                .rows
                .iter()
                .map(|d| {
                    format!(
                        "{} p={:.3}/{:.3} sd×{:.2}",
                        d.descriptor, d.p_k, d.p_all, d.sd_ratio
                    )
                })
                .collect();
            println!(
                "{} n={} k={} {} ({} seeds): {}; nearest scanned {:.1} (scanned-scanned {:.1}), \
                 copies {:.1} %; bar: {}/12 p>0.05, sd× convexity {:.2} large faces {:.2}: {}",
                s.population,
                s.grains,
                s.modes,
                s.method.name(),
                s.seeds,
                rows.join(", "),
                s.distinctness.generated_median,
                s.distinctness.scanned_median,
                100.0 * s.bar.copies,
                s.bar.passing,
                s.bar.convexity_sd,
                s.bar.large_faces_sd,
                if s.bar.holds { "holds" } else { "not met" }
            );
        }
    }
    Ok(())
}
