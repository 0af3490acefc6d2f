//! `mutant:hg-flipped-g`: Henyey-Greenstein sampled with the sign of `g` flipped (default
//! `g = 0.7`).
//!
//! The bug: the two conventions for the direction HG is measured from (pbrt-v4's `wo` points
//! away from the scattering event, so its `SampleHenyeyGreenstein` carries a `-1 / (2 g)`
//! where the textbook has `1 / (2 g)`), mixed: a forward-scattering medium scatters backward.
//! It runs the stable `hg` warp for `-g`, so its samples follow HG of `-g` about the axis,
//! whose pdf `pdf` returns, while it claims HG of `g`. Takes `g` in (-1, 1) and an axis.

use crate::error::HatboxError;
use crate::samplers::lobes::{self, LobeWarp};
use crate::samplers::{Param, SamplerParams};
use crate::targets::{Lobe, Target};

pub(crate) struct HgFlippedG(LobeWarp);

impl HgFlippedG {
    pub const NAME: &'static str = "mutant:hg-flipped-g";
    pub(crate) const DEFAULT_G: f64 = 0.7;

    pub fn new(params: &SamplerParams) -> Result<HgFlippedG, HatboxError> {
        let claims = lobes::claimed(Self::NAME, params, Param::G, Some(Self::DEFAULT_G))?;
        let Target::Lobe { axis, lobe } = claims else {
            unreachable!("claimed makes a lobe")
        };
        let g = lobe.parameter();
        let sampled = Target::Lobe {
            axis,
            lobe: Lobe::new("hg", -g)?,
        };
        let mut info = lobes::info(Self::NAME, claims);
        info.true_density = Some(format!(
            "Henyey-Greenstein of g = {:e} (the sign flipped) about the axis",
            -g
        ));
        info.defect = Some("HG sampled with -g (the wo/wi sign convention mixed up): forward scattering comes out backward");
        Ok(HgFlippedG(LobeWarp::new(info, sampled)?))
    }
}

lobes::lobe_warp_wrapper!(HgFlippedG);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::warp::TwoUniformWarp;
    use crate::targets::Z_AXIS;

    #[test]
    fn claims_g_and_samples_minus_g() {
        let s = HgFlippedG::new(&SamplerParams::default()).unwrap();
        assert_eq!(TwoUniformWarp::info(&s).claims.name(), "hg:0.7");
        // The median sample is in the backward hemisphere.
        assert!(s.warp(0.5f64, 0.1)[2] < 0.0);
        let p = TwoUniformWarp::pdf(&s, [0.0, 0.0, -1.0]).unwrap();
        let expect = (1.0 - 0.49) / (4.0 * std::f64::consts::PI * 0.3f64.powi(3));
        assert!((p / expect - 1.0).abs() < 1e-12, "{p} {expect}");
        assert!(TwoUniformWarp::pdf(&s, Z_AXIS).unwrap() < p);
    }
}
