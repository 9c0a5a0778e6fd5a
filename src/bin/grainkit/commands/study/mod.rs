//! `grainkit study`: the simplification comparison's study and the generation study, on
//! built-in grains and the 16 NIST particles bundled from tests/data (MIT licence there).

mod generation;
mod simplification;

use crate::cli::*;
use generation::{generation, GenerationArgs};
use grainkit::GkError;
use simplification::{simplification, Args};

macro_rules! nist {
    ($($id:literal),*) => {
        &[$((concat!("IN-coarse-anm-", $id),
             include_str!(concat!("../../../../../tests/data/nist-anm/IN-coarse-anm-", $id, ".dat")))),*]
    };
}

/// The NIST IN-coarse particles shipped in tests/data/nist-anm (MIT licence there).
pub(crate) const NIST: &[(&str, &str)] = nist!(
    "00005", "00013", "00025", "00032", "00049", "00057", "00066", "00072", "00079", "00086",
    "00094", "00099", "00106", "00117", "00130", "00137"
);

/// `grainkit study simplification`.
pub fn simplification_command(a: StudySimplificationArgs) -> Result<(), GkError> {
    let StudySimplificationArgs {
        anm_dir,
        resolution,
        faces,
        meshlab,
        json,
    } = a;
    simplification(Args {
        anm_dir,
        resolution,
        faces,
        meshlab,
        json,
    })?;
    Ok(())
}

/// `grainkit study generation`.
pub fn generation_command(a: StudyGenerationArgs) -> Result<(), GkError> {
    let StudyGenerationArgs {
        sizes,
        modes,
        seeds,
        generated,
        directions,
        plom_basis,
        methods,
        no_nist,
        nist_only,
        json,
    } = a;
    use grainkit::study::generation::Method;
    generation(GenerationArgs {
        sizes: if nist_only { Vec::new() } else { sizes },
        modes,
        seeds,
        generated,
        directions,
        plom_basis,
        methods: methods
            .into_iter()
            .map(|m| match m {
                KernelArg::Soize => Method::Kde,
                KernelArg::KdeFaces => Method::KdeFaces,
                KernelArg::Gaussian => Method::Gaussian,
                KernelArg::Plom => Method::Plom,
            })
            .collect(),
        nist: !no_nist,
        json,
    })?;
    Ok(())
}
