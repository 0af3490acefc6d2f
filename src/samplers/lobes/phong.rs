//! `phong` and `phong-naive`: the normalized power-cosine lobe of exponent `n` about an
//! axis, pdf `(n + 1) / (2 pi) cos^n theta` on the hemisphere (Lafortune and Willems, "Using
//! the modified Phong reflectance model for physically based rendering", 1994; the sampling
//! as in Walter, "Notes on the Ward BRDF" / Walter et al. 2007)
//! ([`crate::targets::lobes::Phong`]).
//!
//! - `phong`: the inverse of the mass within versine `h`, `W = 1 - (1 - h)^{n + 1}`, as
//!   `h = -expm1(log1p(-xi) / (n + 1))`; then `cos = 1 - h`, `sin = sqrt(h (2 - h))`,
//!   `phi = 2 pi u1`: at `n = 1e6` the f32 form keeps the relative precision of `h`.
//! - `phong-naive`: the textbook `cos theta = xi^{1 / (n + 1)}` (`xi` and `1 - xi` have the
//!   same law), `sin = sqrt(max(0, 1 - cos^2))`. In f32 `cos theta` lands on the floats just
//!   under 1, spaced `2^-24`: at `n = 1e6` (`h` about `1e-6`) the polar angle has a few
//!   hundred values and every sample with `-ln(xi) < 2^-25 (n + 1)` is the axis.
//!
//! Both take the exponent in [0, 1e8] (required) and any nonzero axis.

use super::{direction, naive_sin, stable_sampler, LobeWarp, NaiveCore};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};

/// The stable Phong sampler, in the versine.
pub(crate) struct PhongStable(LobeWarp);

stable_sampler!(PhongStable, "phong", Param::Exponent);

/// The textbook Phong sampler, `cos theta = xi^{1 / (n + 1)}`.
pub(crate) struct PhongNaive {
    core: NaiveCore,
    /// `1 / (n + 1)`, in f64.
    inv_n1: f64,
}

impl PhongNaive {
    pub const NAME: &'static str = "phong-naive";

    pub fn new(params: &SamplerParams) -> Result<PhongNaive, HatboxError> {
        let core = NaiveCore::new(Self::NAME, params, Param::Exponent)?;
        let inv_n1 = 1.0 / (core.parameter() + 1.0);
        Ok(PhongNaive { core, inv_n1 })
    }
}

impl TwoUniformWarp for PhongNaive {
    fn info(&self) -> &SamplerInfo {
        &self.core.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let cos = u0.powf(F::lit(self.inv_n1));
        direction(&self.core.frame, cos, naive_sin(cos), u1)
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        Some(self.core.target.pdf(omega))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::lobes::testing::{max_rel_versine_error, unit_and_in_support};

    fn p(n: f64) -> SamplerParams {
        SamplerParams {
            exponent: Some(n),
            axis: [0.48, -0.6, 0.64],
            ..SamplerParams::default()
        }
    }

    #[test]
    fn exponent_is_required_and_checked() {
        let e = PhongStable::new(&SamplerParams::default())
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("needs exponent") && e.contains("[0, 1e8]"),
            "{e}"
        );
        assert!(PhongNaive::new(&p(-1.0)).is_err());
        let e = PhongNaive::new(&p(5.0).with(Param::Alpha, 0.1))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("takes no alpha"), "{e}");
    }

    #[test]
    fn outputs_are_unit_and_in_support() {
        for n in [0.0, 1.0, 20.0, 1e6, 1e8] {
            unit_and_in_support(&PhongStable::new(&p(n)).unwrap());
            unit_and_in_support(&PhongNaive::new(&p(n)).unwrap());
        }
    }

    #[test]
    fn stable_f32_keeps_h_where_naive_f32_loses_it() {
        let q = SamplerParams {
            exponent: Some(1e6),
            ..SamplerParams::default()
        };
        let stable = PhongStable::new(&q).unwrap();
        let naive = PhongNaive::new(&q).unwrap();
        let e = max_rel_versine_error(&stable, &stable);
        assert!(e < 1e-5, "stable f32 relative error of h {e}");
        assert!(max_rel_versine_error(&naive, &naive) >= 0.99);
        // At the median, h = ln 2 / (n + 1) = 6.9e-7 is about 12 f32 spacings under 1: the
        // naive form keeps one digit of it, the stable one all of them.
        let h = |o: Vec3<f32>| {
            crate::geometry::versine_to_axis(crate::geometry::to_f64(o), crate::targets::Z_AXIS)
        };
        let exact = 2f64.ln() / (1e6 + 1.0);
        assert!((h(stable.warp(0.5f32, 0.3)) / exact - 1.0).abs() < 1e-5);
        let naive_err = (h(naive.warp(0.5f32, 0.3)) / exact - 1.0).abs();
        assert!(naive_err > 1e-3, "{naive_err}");
    }
}
