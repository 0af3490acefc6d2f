//! `mutant:ggx-visible-no-g1`: claims the GGX normals visible from `wi` (default
//! `alpha = 0.3`, `theta_i = 1.0`) but samples the plain GGX normals `D(h) cos theta_h`.
//!
//! The bug: a renderer switching to visible-normal sampling keeps its old normal sampler
//! (Walter et al. 2007) and only changes the pdf it reports. The visible normals are
//! `G1(wi) max(0, wi . h) D(h) / cos theta_i` (Heitz 2018, eq. 1): the weight
//! `G1(wi) max(0, wi . h) / cos theta_i` relative to `D(h)`, the visibility (and projected-area
//! Jacobian) of each normal as seen from `wi`, is forgotten, and `D cos theta_h` is sampled
//! instead. The samples lean toward the normal rather than toward `wi`, and include normals
//! facing away from `wi` (`wi . h < 0`) that the target never produces. At `theta_i = 0` the
//! two distributions coincide and there is no defect to find. It runs the stable `ggx` warp
//! about +z, whose pdf (the `ggx` lobe's) `pdf` returns. Takes `alpha` in [1e-6, 100] and
//! `theta_i` in [0, pi/2) and no axis.

use crate::error::HatboxError;
use crate::samplers::lobes::{self, LobeWarp, Visible};
use crate::samplers::SamplerParams;
use crate::targets::{Lobe, Target, Z_AXIS};

pub(crate) struct GgxVisibleNoG1(LobeWarp);

impl GgxVisibleNoG1 {
    pub const NAME: &'static str = "mutant:ggx-visible-no-g1";
    pub(crate) const DEFAULT_ALPHA: f64 = 0.3;
    pub(crate) const DEFAULT_THETA_I: f64 = 1.0;

    pub fn new(params: &SamplerParams) -> Result<GgxVisibleNoG1, HatboxError> {
        let v = Visible::of(
            Self::NAME,
            params,
            Some((Self::DEFAULT_ALPHA, Self::DEFAULT_THETA_I)),
        )?;
        let sampled = Target::Lobe {
            axis: Z_AXIS,
            lobe: Lobe::new("ggx", v.alpha)?,
        };
        let mut info = lobes::info(Self::NAME, v.target);
        info.true_density = Some(format!(
            "GGX normals D cos theta_h of alpha {:e} (ggx:{}), not those visible from theta_i = {:e}",
            v.alpha, v.alpha, v.theta_i
        ));
        info.defect = Some("sampling D cos instead of the visible normals: the Jacobian/visibility weight G1(wi) max(0, wi.h) / cos theta_i forgotten");
        Ok(GgxVisibleNoG1(LobeWarp::new(info, sampled)?))
    }
}

lobes::lobe_warp_wrapper!(GgxVisibleNoG1);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::warp::TwoUniformWarp;
    use crate::samplers::Sampler;

    #[test]
    fn samples_the_ggx_lobe_while_claiming_visible_normals() {
        let s = GgxVisibleNoG1::new(&SamplerParams::default()).unwrap();
        assert_eq!(Sampler::info(&s).claims.name(), "ggx-visible:0.3:1");
        let lobe = Lobe::new("ggx", 0.3).unwrap();
        let h = crate::geometry::versine_to_axis(s.warp(0.5f64, 0.2), Z_AXIS);
        assert!((h / lobe.versine_of(0.5f64) - 1.0).abs() < 1e-12);
        // A normal facing away from wi: the target gives it no mass, the sampler does.
        let away = crate::geometry::normalize([-1.0, 0.0, 0.6]);
        assert_eq!(Sampler::info(&s).claims.pdf(away), 0.0);
        assert!(Sampler::pdf(&s, away).unwrap() > 0.0);
        assert!(GgxVisibleNoG1::new(&SamplerParams {
            theta_i: Some(2.0),
            ..SamplerParams::default()
        })
        .is_err());
    }
}
