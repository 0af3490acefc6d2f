//! `ggx` and `ggx-naive`: Trowbridge-Reitz (GGX) microfacet normals of roughness `alpha`
//! about an axis, sampled in proportion to `D(theta) cos theta` with
//! `D = alpha^2 / (pi cos^4 theta (alpha^2 + tan^2 theta)^2)` (Walter, Marschner, Li and
//! Torrance, "Microfacet models for refraction through rough surfaces", EGSR 2007, eqs. 33
//! and 35-36); pdf `D cos theta` on the hemisphere ([`crate::targets::lobes::TrowbridgeReitz`]).
//!
//! - `ggx`: `t^2 = alpha^2 xi / (1 - xi)` (Walter et al.'s `theta = atan(alpha sqrt(xi /
//!   (1 - xi)))`), then the versine of that angle without `1 - cos`,
//!   `h = t^2 / (1 + t^2 + sqrt(1 + t^2))`, `cos = 1 - h`, `sin = sqrt(h (2 - h))`,
//!   `phi = 2 pi u1`: at `alpha = 1e-4` the f32 form keeps the relative precision of `h`.
//! - `ggx-naive`: the same `tan^2 theta`, then `cos theta = 1 / sqrt(1 + tan^2)`,
//!   `sin = sqrt(max(0, 1 - cos^2))`, the form of pbrt-v3's `TrowbridgeReitzSample` and of
//!   most renderers before it. In f32 `cos theta` rounds to 1 once `tan^2 < 2^-24`, so for
//!   `alpha` below about 3e-4 most samples are the axis itself.
//!
//! Both take `alpha` in [1e-6, 100] (required) and any nonzero axis. (pbrt-v4 maps a
//! material's `roughness` to `alpha` by a square root unless `remaproughness` is false; these
//! samplers take `alpha` itself.)

use super::{direction, naive_sin, stable_sampler, LobeWarp, NaiveCore};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};

/// The stable GGX normal sampler, in the versine.
pub(crate) struct GgxStable(LobeWarp);

stable_sampler!(GgxStable, "ggx", Param::Alpha);

/// The textbook GGX normal sampler, `cos theta = 1 / sqrt(1 + alpha^2 xi / (1 - xi))`.
pub(crate) struct GgxNaive {
    core: NaiveCore,
    alpha: f64,
}

impl GgxNaive {
    pub const NAME: &'static str = "ggx-naive";

    pub fn new(params: &SamplerParams) -> Result<GgxNaive, HatboxError> {
        let core = NaiveCore::new(Self::NAME, params, Param::Alpha)?;
        let alpha = core.parameter();
        Ok(GgxNaive { core, alpha })
    }
}

impl TwoUniformWarp for GgxNaive {
    fn info(&self) -> &SamplerInfo {
        &self.core.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let a = F::lit(self.alpha);
        let tan2 = a * a * u0 / (F::one() - u0);
        let cos = F::one() / (F::one() + tan2).sqrt();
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

    fn p(alpha: f64) -> SamplerParams {
        SamplerParams {
            alpha: Some(alpha),
            axis: [0.48, -0.6, 0.64],
            ..SamplerParams::default()
        }
    }

    #[test]
    fn alpha_is_required_and_checked() {
        let e = GgxStable::new(&SamplerParams::default())
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains("needs alpha") && e.contains("[1e-6, 100]"),
            "{e}"
        );
        assert!(GgxNaive::new(&p(0.0)).is_err());
        assert!(GgxNaive::new(&p(101.0)).is_err());
        let e = GgxStable::new(&p(0.5).with(Param::Kappa, 1.0))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("takes no kappa"), "{e}");
    }

    #[test]
    fn outputs_are_unit_and_in_support() {
        for alpha in [1e-6, 1e-4, 0.3, 1.0, 100.0] {
            unit_and_in_support(&GgxStable::new(&p(alpha)).unwrap());
            unit_and_in_support(&GgxNaive::new(&p(alpha)).unwrap());
        }
    }

    #[test]
    fn stable_f32_keeps_h_where_naive_f32_collapses() {
        let q = SamplerParams {
            alpha: Some(1e-4),
            ..SamplerParams::default()
        };
        let stable = GgxStable::new(&q).unwrap();
        let naive = GgxNaive::new(&q).unwrap();
        let e = max_rel_versine_error(&stable, &stable);
        assert!(e < 1e-5, "stable f32 relative error of h {e}");
        assert!(max_rel_versine_error(&naive, &naive) >= 0.99);
        // The median: tan^2 = 1e-8, h = 5e-9, rounds onto the axis.
        assert_eq!(naive.warp(0.5f32, 0.4), [0.0, 0.0, 1.0]);
        let b = stable.warp(0.5f32, 0.4);
        let h =
            crate::geometry::versine_to_axis(crate::geometry::to_f64(b), crate::targets::Z_AXIS);
        assert!((h / 5e-9 - 1.0).abs() < 1e-5, "{h}");
    }
}
