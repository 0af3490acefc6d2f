//! `vmf` and `vmf-naive`: the von Mises-Fisher lobe of concentration `kappa` about an axis,
//! pdf `kappa / (4 pi sinh kappa) e^{kappa cos theta}` (Fisher 1953), in the versine
//! `h = 1 - cos theta`: `kappa e^{-kappa h} / (2 pi (1 - e^{-2 kappa}))`
//! ([`crate::targets::lobes::VonMisesFisher`]).
//!
//! - `vmf`: `h = -log1p(xi expm1(-2 kappa)) / kappa`, the inverse of the mass within versine
//!   `h`, `W(h) = expm1(-kappa h) / expm1(-2 kappa)`; then `cos theta = 1 - h`,
//!   `sin theta = sqrt(h (2 - h))`, `phi = 2 pi u1`. This is the numerically stable form of
//!   W. Jakob, "Numerically stable sampling of the von Mises-Fisher distribution on S^2 (and
//!   other tricks)" (2012), written for `1 - cos theta` directly: at `kappa = 1e8` (a lobe
//!   1e-4 rad wide) the f32 form keeps the relative precision of `h`.
//! - `vmf-naive`: the textbook `w = cos theta = 1 + ln(xi + (1 - xi) e^{-2 kappa}) / kappa`
//!   (the form Jakob 2012 starts from), `sin theta = sqrt(max(0, 1 - w^2))`; `kappa = 0` is the
//!   uniform sphere, `w = 1 - 2 xi`. In f32 `w` rounds to 1 once `ln(xi) / kappa` is below
//!   the spacing of floats under 1 (`2^-24`), so at `kappa = 1e8` nearly every sample is the
//!   axis, and at `kappa = 1e4` the polar angle keeps only a few digits.
//!
//! Both take `kappa` in [0, 1e8] (required) and any nonzero axis.

use super::{direction, naive_sin, stable_sampler, LobeWarp, NaiveCore};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};

/// The stable vMF sampler (Jakob 2012), in the versine.
pub(crate) struct VmfStable(LobeWarp);

stable_sampler!(VmfStable, "vmf", Param::Kappa);

/// The textbook vMF sampler, `cos theta = 1 + ln(xi + (1 - xi) e^{-2 kappa}) / kappa`.
pub(crate) struct VmfNaive {
    core: NaiveCore,
    kappa: f64,
    /// `e^{-2 kappa}`, in f64 (rounded to the sampler's type where used).
    e2k: f64,
}

impl VmfNaive {
    pub const NAME: &'static str = "vmf-naive";

    pub fn new(params: &SamplerParams) -> Result<VmfNaive, HatboxError> {
        Self::named(Self::NAME, params, None)
    }

    /// The same sampler under another name and with a default `kappa` (for the f32 mutant).
    pub(crate) fn named(
        name: &str,
        params: &SamplerParams,
        default: Option<f64>,
    ) -> Result<VmfNaive, HatboxError> {
        let target = super::claimed(name, params, Param::Kappa, default)?;
        let core = NaiveCore::of(name, target);
        let kappa = core.parameter();
        Ok(VmfNaive {
            core,
            kappa,
            e2k: (-2.0 * kappa).exp(),
        })
    }

    /// `cos theta` by the textbook formula, in `F`.
    #[inline(always)]
    pub(crate) fn cos<F: Real>(&self, xi: F) -> F {
        let k = F::lit(self.kappa);
        if k == F::zero() {
            // kappa = 0, or below the smallest subnormal of F: the uniform sphere, the limit.
            return F::one() - F::lit(2.0) * xi;
        }
        let e = F::lit(self.e2k);
        F::one() + (xi + (F::one() - xi) * e).ln() / k
    }

    pub(crate) fn core(&self) -> &NaiveCore {
        &self.core
    }
}

impl TwoUniformWarp for VmfNaive {
    fn info(&self) -> &SamplerInfo {
        &self.core.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        // ln of xi + (1 - xi) e^{-2 kappa} in [e^{-2 kappa}, 1] is in [-2 kappa, 0]: w is in
        // [-1, 1] up to rounding, which the clamp keeps from making a non-unit vector.
        let w = self.cos(u0).max(-F::one()).min(F::one());
        direction(&self.core.frame, w, naive_sin(w), u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.core.target.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::lobes::testing::{max_rel_versine_error, unit_and_in_support};
    use crate::samplers::Sampler;

    fn p(kappa: f64) -> SamplerParams {
        SamplerParams {
            kappa: Some(kappa),
            axis: [0.48, -0.6, 0.64],
            ..SamplerParams::default()
        }
    }

    #[test]
    fn kappa_is_required_and_checked() {
        let e = VmfStable::new(&SamplerParams::default())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("needs kappa") && e.contains("[0, 1e8]"), "{e}");
        assert!(VmfNaive::new(&p(-1.0)).is_err());
        assert!(VmfNaive::new(&p(2e8)).is_err());
        let e = VmfStable::new(&p(1.0).with(Param::G, 0.5))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("takes no g"), "{e}");
        assert!(VmfStable::new(&p(0.0)).is_ok());
        // A kappa below f32's smallest subnormal is the uniform limit, not a division by 0.
        let tiny = VmfNaive::new(&p(1e-50)).unwrap();
        let o = tiny.warp(0.25f32, 0.1);
        assert!((crate::geometry::norm(o) - 1.0).abs() < 1e-6, "{o:?}");
    }

    #[test]
    fn outputs_are_unit_and_in_support() {
        for kappa in [0.0, 1.0, 1e4, 1e8] {
            unit_and_in_support(&VmfStable::new(&p(kappa)).unwrap());
            unit_and_in_support(&VmfNaive::new(&p(kappa)).unwrap());
        }
    }

    #[test]
    fn stable_f32_keeps_h_where_naive_f32_collapses() {
        let q = SamplerParams {
            kappa: Some(1e8),
            ..SamplerParams::default()
        };
        let stable = VmfStable::new(&q).unwrap();
        let naive = VmfNaive::new(&q).unwrap();
        let e = max_rel_versine_error(&stable, &stable);
        assert!(e < 1e-5, "stable f32 relative error of h {e}");
        assert!(max_rel_versine_error(&naive, &naive) >= 0.99);
        // The median sample: h = ln 2 / kappa = 6.9e-9 is below the f32 spacing under 1.
        let h = crate::geometry::versine_to_axis(
            crate::geometry::to_f64(naive.warp(0.5f32, 0.2)),
            crate::targets::Z_AXIS,
        );
        assert_eq!(h, 0.0);
        // f64 naive still holds there.
        let h64 = crate::geometry::versine_to_axis(naive.warp(0.5f64, 0.2), crate::targets::Z_AXIS);
        assert!((h64 / (2f64.ln() / 1e8) - 1.0).abs() < 1e-6, "{h64}");
        assert!(Sampler::pdf(&naive, crate::targets::Z_AXIS).unwrap() > 0.0);
    }
}
