//! `gk_sampler`: new grains from a POD model across the C boundary (Ouhbi et al. 2017, §3).

use super::args::{deref, optional, put, slice, slice_mut};
use super::boundary::{boundary, free_handle, new_handle};
use super::mesh::{gk_mesh, out_mesh};
use super::pod::gk_pod_model;
use super::status::{gk_status, invalid};
use crate::generate::{kde::Kernel, Bandwidth, GenerateOptions, Generator};

/// `gk_sampler_options.kernel`: Soize's covariance-preserving kernel density estimate.
pub const GK_KERNEL_SOIZE: u32 = 0;
/// `gk_sampler_options.kernel`: the multivariate Gaussian baseline.
pub const GK_KERNEL_GAUSSIAN: u32 = 1;
/// `gk_sampler_options.kernel`: Soize's kernel restricted to the data's manifold by
/// probabilistic learning on manifolds (PLoM; Soize & Ghanem 2016), with PLoM's defaults
/// (f0 1.5, Δr = 2πŝ/20, 300 Störmer–Verlet steps per chain). A chain draws N grains at once
/// (N the model's grains): grain i is column i mod N of chain i / N.
pub const GK_KERNEL_PLOM: u32 = 2;
/// `gk_sampler_options.kernel` (the default): Soize's kernel with each draw's parent's planar
/// regions made as planar as the scanned grains' faces are at k modes and the grain projected
/// back onto the k modes; a draw nearer a training grain than half the training grains'
/// median nearest-neighbour distance is drawn again. Keeps the flat faces of crushed rock.
/// Setting the sampler up finds the training grains' faces and calibrates the flattening on
/// one draw per training grain (256 to 1024 draws).
pub const GK_KERNEL_SOIZE_FACES: u32 = 3;
/// `gk_sampler_options.bandwidth`: the kernel's own multiplier (1, the paper's, for every
/// kernel).
pub const GK_BANDWIDTH_KERNEL_DEFAULT: i32 = -1;

/// Sampler options (`gk_sampler_options_default` fills the defaults).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gk_sampler_options {
    /// k, the retained modes (1..=the model's modes).
    pub modes: usize,
    /// `GK_KERNEL_SOIZE`, `GK_KERNEL_GAUSSIAN`, `GK_KERNEL_PLOM` or `GK_KERNEL_SOIZE_FACES`.
    pub kernel: u32,
    /// Multiplier of Silverman's width (> 0), 0 to choose it by leave-one-out likelihood, or
    /// `GK_BANDWIDTH_KERNEL_DEFAULT` for the kernel's own.
    pub bandwidth: f64,
    /// Draws with a radius at or below this fraction of the mean grain's mean radius are
    /// rejected and drawn again (0: radii must be positive).
    pub min_radius_fraction: f64,
    /// Draws per grain before `GK_ERR_NUMERICAL`.
    pub max_attempts: usize,
}

/// Opaque sampler: holds what it needs from the model (the model may be freed after
/// `gk_sampler_new`) and the seed of its population.
#[allow(non_camel_case_types)]
pub struct gk_sampler {
    inner: Generator,
    seed: u64,
    dimension: usize,
}

/// Fills `*out` with the defaults: 100 modes, the face-preserving kernel
/// (`GK_KERNEL_SOIZE_FACES`), the kernel's own bandwidth
/// multiplier, positive radii, 1000 draws per grain.
#[no_mangle]
pub unsafe extern "C" fn gk_sampler_options_default(out: *mut gk_sampler_options) -> gk_status {
    boundary(|| {
        let o = GenerateOptions::default();
        put(
            out,
            gk_sampler_options {
                modes: o.modes,
                kernel: GK_KERNEL_SOIZE_FACES,
                bandwidth: GK_BANDWIDTH_KERNEL_DEFAULT.into(),
                min_radius_fraction: o.min_radius_fraction,
                max_attempts: o.max_attempts,
            },
            "out",
        )
    })
}

/// A sampler of population `seed` for `model`. `options` may be NULL (defaults, with the
/// modes capped at the model's).
#[no_mangle]
pub unsafe extern "C" fn gk_sampler_new(
    model: *const gk_pod_model,
    options: *const gk_sampler_options,
    seed: u64,
    out: *mut *mut gk_sampler,
) -> gk_status {
    new_handle(out, || {
        let m = &deref(model, "model")?.inner;
        let o = match optional(options) {
            None => GenerateOptions {
                modes: GenerateOptions::default()
                    .modes
                    .min(m.singular_values.len()),
                ..Default::default()
            },
            Some(o) => GenerateOptions {
                modes: o.modes,
                kernel: match o.kernel {
                    GK_KERNEL_SOIZE => Kernel::Soize,
                    GK_KERNEL_GAUSSIAN => Kernel::Gaussian,
                    GK_KERNEL_PLOM => Kernel::Plom,
                    GK_KERNEL_SOIZE_FACES => Kernel::SoizeFaces,
                    k => return Err(invalid(format!("unknown kernel {k}"))),
                },
                bandwidth: if o.bandwidth == f64::from(GK_BANDWIDTH_KERNEL_DEFAULT) {
                    Bandwidth::KernelDefault
                } else if o.bandwidth == 0.0 {
                    Bandwidth::LeaveOneOut
                } else {
                    Bandwidth::Fixed(o.bandwidth)
                },
                min_radius_fraction: o.min_radius_fraction,
                max_attempts: o.max_attempts,
                ..Default::default()
            },
        };
        Ok(gk_sampler {
            inner: Generator::new(m, &o)?,
            seed,
            dimension: m.dimension(),
        })
    })
}

/// Releases a sampler. NULL is ignored.
#[no_mangle]
pub unsafe extern "C" fn gk_sampler_free(sampler: *mut gk_sampler) {
    free_handle(sampler)
}

/// Grains `first` .. `first + count` of the sampler's population into `radii` (count × d
/// doubles, row-major, d = the model's directions). Grain i is the same whichever range
/// contains it and however many threads run. `attempts` (may be NULL) receives the total
/// number of draws, so the rejection rate is 1 − count / attempts.
#[no_mangle]
pub unsafe extern "C" fn gk_sampler_draw(
    sampler: *const gk_sampler,
    first: u64,
    count: usize,
    radii: *mut f64,
    attempts: *mut usize,
) -> gk_status {
    boundary(|| {
        let s = deref(sampler, "sampler")?;
        let total = count
            .checked_mul(s.dimension)
            .ok_or_else(|| invalid("count × directions overflows"))?;
        if first.checked_add(count as u64).is_none() {
            return Err(invalid("first + count overflows"));
        }
        let out = slice_mut(radii, total, "radii")?;
        let grains = s.inner.draw_many(s.seed, first, count)?;
        for (row, g) in out.chunks_exact_mut(s.dimension.max(1)).zip(&grains) {
            row.copy_from_slice(&g.radii);
        }
        if !attempts.is_null() {
            put(
                attempts,
                grains.iter().map(|g| g.attempts).sum(),
                "attempts",
            )?;
        }
        Ok(())
    })
}

/// The sampler's whitened dimension ν, bandwidth multiplier and Soize widths s and ŝ. Any
/// pointer may be NULL.
#[no_mangle]
pub unsafe extern "C" fn gk_sampler_info(
    sampler: *const gk_sampler,
    modes: *mut usize,
    multiplier: *mut f64,
    s: *mut f64,
    s_hat: *mut f64,
) -> gk_status {
    boundary(|| {
        let g = &deref(sampler, "sampler")?.inner;
        let w = g.widths();
        for (p, v, n) in [
            (multiplier, g.multiplier(), "multiplier"),
            (s, w.s, "s"),
            (s_hat, w.s_hat, "s_hat"),
        ] {
            if !p.is_null() {
                put(p, v, n)?;
            }
        }
        if !modes.is_null() {
            put(modes, g.modes(), "modes")?;
        }
        Ok(())
    })
}

/// The star-shaped mesh of d radii along the model's directions, over their spherical
/// Delaunay triangulation (closed, outward; radii must be positive). Free with `gk_mesh_free`.
#[no_mangle]
pub unsafe extern "C" fn gk_pod_mesh(
    model: *const gk_pod_model,
    radii: *const f64,
    out: *mut *mut gk_mesh,
) -> gk_status {
    out_mesh(out, || {
        let h = deref(model, "model")?;
        let r = slice(radii, h.inner.dimension(), "radii")?;
        Ok(h.inner.mesh(r, h.triangles()?)?)
    })
}
