//! `mutant:vmf-naive-f32`: the textbook von Mises-Fisher formula evaluated in f32 at a narrow
//! lobe (default `kappa = 1e6`), the bug of a renderer that ships the formula of its f64
//! prototype in f32.
//!
//! The bug: `cos theta = 1 + ln(xi + (1 - xi) e^{-2 kappa}) / kappa` (the `vmf-naive` sampler)
//! in f32. `cos theta` lands on the floats just under 1, spaced `2^-24 = 6e-8`, while the
//! lobe's versines are of order `1 / kappa = 1e-6`: the polar angle takes a few hundred
//! values, and every sample with `-ln(xi) < 2^-25 kappa` (3% of them at `kappa = 1e6`) is the
//! axis itself. Because the bug *is* the f32 rounding, `sample_f64` (and `warp_f64`) run the
//! f32 computation and widen the result; both draw f32 uniforms.
//!
//! True density: none once `kappa > 1e4`: all the mass is on the rings of the few versines
//! `1 - c` with `c` an f32 (and a point mass on the axis), which is what `pdf` says (`None`).
//! For `kappa <= 1e4` the rings are spaced less than 1/1600 of the lobe's mean versine
//! `1 / kappa` and the samples approximate, at f32 resolution, the vMF lobe, whose pdf `pdf`
//! returns. It claims the vMF lobe of `kappa`. Takes `kappa` in [0, 1e8] and an axis.

use super::f32_computed::f32_computed_sampler;
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::samplers::lobes::VmfNaive;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{SamplerInfo, SamplerParams};

pub(crate) struct VmfNaiveF32 {
    naive: VmfNaive,
    /// The f32 rings resolve the lobe (`kappa <= 1e4`): the vMF pdf stands for the samples.
    resolved: bool,
    info: SamplerInfo,
}

impl VmfNaiveF32 {
    pub const NAME: &'static str = "mutant:vmf-naive-f32";
    pub(crate) const DEFAULT_KAPPA: f64 = 1e6;
    /// Above this concentration the f32 rings of `cos theta` are too coarse for a density.
    pub(crate) const RESOLVED_KAPPA_MAX: f64 = 1e4;

    pub fn new(params: &SamplerParams) -> Result<VmfNaiveF32, HatboxError> {
        let naive = VmfNaive::named(Self::NAME, params, Some(Self::DEFAULT_KAPPA))?;
        let kappa = naive.core().parameter();
        let resolved = kappa <= Self::RESOLVED_KAPPA_MAX;
        let mut info = TwoUniformWarp::info(&naive).clone();
        info.true_density = Some(if resolved {
            format!("the vMF lobe of kappa {kappa:e} at f32 resolution of cos theta (2^-24)")
        } else {
            format!("none: cos theta on the f32 grid under 1 (spacing 6e-8, versines of order 1/kappa = {:e}): rings, and a point mass on the axis", 1.0 / kappa)
        });
        info.defect = Some("textbook vMF cos = 1 + ln(xi + (1-xi) e^{-2 kappa}) / kappa in f32: cos rounds to the floats under 1 and a narrow lobe collapses onto a few rings and its axis");
        Ok(VmfNaiveF32 {
            naive,
            resolved,
            info,
        })
    }

    #[inline(always)]
    fn warp32(&self, u0: f32, u1: f32) -> Vec3<f32> {
        self.naive.warp(u0, u1)
    }

    /// The vMF pdf while the f32 rings resolve the lobe, else `None`.
    fn true_pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        self.resolved.then(|| self.naive.core().target.pdf(omega))
    }
}

f32_computed_sampler!(VmfNaiveF32);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::to_f64;
    use crate::geometry::versine_to_axis;
    use crate::samplers::Sampler;
    use crate::targets::Z_AXIS;

    #[test]
    fn f64_is_the_f32_computation_and_collapses() {
        let s = VmfNaiveF32::new(&SamplerParams::default()).unwrap();
        assert_eq!(s.info().claims.name(), "vmf:1000000");
        assert!(s.pdf(Z_AXIS).is_none());
        let mut a = crate::rng::chunk_rng(1, 2, 3);
        let mut b = a.clone();
        let mut distinct = std::collections::BTreeSet::new();
        let mut on_axis = 0;
        for _ in 0..20_000 {
            let x = s.sample_f64(&mut a);
            assert_eq!(x, to_f64(s.sample_f32(&mut b)));
            // cos theta is the z component: it takes a few hundred f32 values.
            distinct.insert(x[2].to_bits());
            on_axis += usize::from(versine_to_axis(x, Z_AXIS) == 0.0);
        }
        assert!(
            distinct.len() < 400,
            "{} distinct cos theta",
            distinct.len()
        );
        assert!(on_axis > 300, "{on_axis} on the axis");
        let small = VmfNaiveF32::new(&SamplerParams {
            kappa: Some(10.0),
            ..SamplerParams::default()
        })
        .unwrap();
        assert!(small.pdf(Z_AXIS).unwrap() > 0.0);
    }
}
