//! `mutant:ggx-alpha-squared`: GGX normals sampled with `alpha^2` where `alpha` is meant
//! (default `alpha = 0.3`).
//!
//! The bug: the roughness/alpha mix-up. Renderers expose a perceptual `roughness` and square
//! it (or, as pbrt-v4's `RoughnessToAlpha`, take its square root) to get `alpha`; squaring a
//! value that already is `alpha` samples `tan^2 theta = alpha^4 xi / (1 - xi)`, the GGX lobe
//! of roughness `alpha^2`: far narrower than claimed (0.09 for 0.3). It runs the stable `ggx`
//! warp for `alpha^2`, whose pdf `pdf` returns, while it claims GGX of `alpha`. Takes `alpha`
//! in [1e-3, 10] (so that `alpha^2` is in GGX's range [1e-6, 100]) and an axis.

use crate::error::HatboxError;
use crate::samplers::lobes::{self, LobeWarp};
use crate::samplers::{Param, SamplerParams};
use crate::targets::{Lobe, Target};

pub(crate) struct GgxAlphaSquared(LobeWarp);

impl GgxAlphaSquared {
    pub const NAME: &'static str = "mutant:ggx-alpha-squared";
    pub(crate) const DEFAULT_ALPHA: f64 = 0.3;

    pub fn new(params: &SamplerParams) -> Result<GgxAlphaSquared, HatboxError> {
        let claims = lobes::claimed(Self::NAME, params, Param::Alpha, Some(Self::DEFAULT_ALPHA))?;
        let Target::Lobe { axis, lobe } = claims else {
            unreachable!("claimed makes a lobe")
        };
        let a = lobe.parameter();
        let sampled_lobe = Lobe::new("ggx", a * a).map_err(|_| {
            HatboxError::Invalid(format!(
                "sampler '{}': alpha {a:e} must lie in [1e-3, 10] so that alpha^2 is a GGX roughness in [1e-6, 100]",
                Self::NAME
            ))
        })?;
        let sampled = Target::Lobe {
            axis,
            lobe: sampled_lobe,
        };
        let mut info = lobes::info(Self::NAME, claims);
        info.true_density = Some(format!(
            "GGX normals of alpha^2 = {:e}: narrower than claimed",
            a * a
        ));
        info.defect = Some("GGX sampled with alpha^2 where alpha is meant (the roughness/alpha mix-up): the lobe comes out far narrower");
        Ok(GgxAlphaSquared(LobeWarp::new(info, sampled)?))
    }
}

lobes::lobe_warp_wrapper!(GgxAlphaSquared);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::warp::TwoUniformWarp;

    #[test]
    fn samples_alpha_squared() {
        let s = GgxAlphaSquared::new(&SamplerParams::default()).unwrap();
        assert_eq!(TwoUniformWarp::info(&s).claims.name(), "ggx:0.3");
        let narrow = Lobe::new("ggx", 0.09).unwrap();
        let h = crate::geometry::versine_to_axis(s.warp(0.5f64, 0.2), crate::targets::Z_AXIS);
        assert!((h / narrow.versine_of(0.5f64) - 1.0).abs() < 1e-12);
        assert!(GgxAlphaSquared::new(&SamplerParams {
            alpha: Some(1e-4),
            ..SamplerParams::default()
        })
        .is_err());
    }
}
