//! `hg` and `hg-naive`: the Henyey-Greenstein phase function (Henyey and Greenstein,
//! "Diffuse radiation in the galaxy", ApJ 93, 1941) of mean cosine `g` about an axis, pdf
//! `(1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^{3/2})`
//! ([`crate::targets::lobes::HenyeyGreenstein`]); `g > 0` puts the mass around the axis.
//!
//! - `hg`: the stable inverse of the mass within versine `h`: with
//!   `D = (1 - g) + 2 g (1 - xi)`, `s = (1 - g)(1 + g) / D`, `h = xi (1 - g)(s + 1 - g) / D`
//!   (sums of terms of one sign, `1 - g` and `1 + g` formed in f64); then `cos = 1 - h`,
//!   `sin = sqrt(h (2 - h))`, `phi = 2 pi u1`. A backward lobe (`g < 0`) is drawn as the
//!   forward lobe of `-g` about the antipodal axis, where its mass is near `h = 0`
//!   ([`crate::targets::Lobe::canonical`]). It holds at `g = 0` and for every `|g| < 1`.
//! - `hg-naive`: the textbook inversion, as pbrt-v4's `SampleHenyeyGreenstein`
//!   (`src/pbrt/util/sampling.h`) has it without its `|g| < 1e-3` branch:
//!   `cos theta = (1 + g^2 - ((1 - g^2) / (1 + g - 2 g xi))^2) / (2 g)`,
//!   `sin = sqrt(max(0, 1 - cos^2))`, about the axis as given for either sign of `g`. The
//!   difference divided by `2 g` cancels: in f32 it is noise at `|g| <= 1e-6`, and as
//!   `|g| -> 1` the lobe's width (`h` of order `(1 - g)^2`) is far below the f32 spacing of
//!   `cos theta` near 1. Only `g = 0` exactly (in the sampler's type), where the formula is
//!   0/0, is taken as its limit, the uniform sphere; `cos` is clamped into [-1, 1] so that a
//!   cancelled value still makes a unit vector.
//!
//! Both take `g` in (-1, 1) (required) and any nonzero axis.

use super::{direction, naive_sin, stable_sampler, LobeWarp, NaiveCore};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::samplers::warp::TwoUniformWarp;
use crate::samplers::{Param, SamplerInfo, SamplerParams};

/// The stable Henyey-Greenstein sampler, in the versine about the axis of its mass.
pub(crate) struct HgStable(LobeWarp);

stable_sampler!(HgStable, "hg", Param::G);

/// The textbook Henyey-Greenstein inversion (Henyey-Greenstein 1941; pbrt-v4).
pub(crate) struct HgNaive {
    core: NaiveCore,
    g: f64,
}

impl HgNaive {
    pub const NAME: &'static str = "hg-naive";

    pub fn new(params: &SamplerParams) -> Result<HgNaive, HatboxError> {
        let core = NaiveCore::new(Self::NAME, params, Param::G)?;
        let g = core.parameter();
        Ok(HgNaive { core, g })
    }
}

impl TwoUniformWarp for HgNaive {
    fn info(&self) -> &SamplerInfo {
        &self.core.info
    }
    #[inline(always)]
    fn warp<F: Real>(&self, u0: F, u1: F) -> Vec3<F> {
        let g = F::lit(self.g);
        let one = F::one();
        let two = F::lit(2.0);
        let cos = if g == F::zero() {
            one - two * u0
        } else {
            let q = (one - g * g) / (one + g - two * g * u0);
            (one + g * g - q * q) / (two * g)
        };
        let cos = cos.max(-one).min(one);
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

    fn p(g: f64) -> SamplerParams {
        SamplerParams {
            g: Some(g),
            axis: [0.48, -0.6, 0.64],
            ..SamplerParams::default()
        }
    }

    fn z(g: f64) -> SamplerParams {
        SamplerParams {
            g: Some(g),
            ..SamplerParams::default()
        }
    }

    #[test]
    fn g_is_required_and_checked() {
        let e = HgStable::new(&SamplerParams::default())
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("needs g") && e.contains("(-1, 1)"), "{e}");
        assert!(HgNaive::new(&p(1.0)).is_err());
        assert!(HgNaive::new(&p(-1.0)).is_err());
        let e = HgNaive::new(&p(0.5).with(Param::ThetaMax, 0.5))
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("takes no theta_max"), "{e}");
    }

    #[test]
    fn outputs_are_unit_and_in_support() {
        for g in [-0.999999, -0.5, 0.0, 1e-7, 0.7, 0.999999] {
            unit_and_in_support(&HgStable::new(&p(g)).unwrap());
            unit_and_in_support(&HgNaive::new(&p(g)).unwrap());
        }
    }

    #[test]
    fn a_backward_lobe_is_claimed_as_given_and_drawn_about_the_antipode() {
        let s = HgStable::new(&z(-0.9)).unwrap();
        let crate::targets::Target::Lobe { axis, lobe } = TwoUniformWarp::info(&s).claims else {
            panic!("not a lobe")
        };
        assert_eq!((axis, lobe.parameter()), (crate::targets::Z_AXIS, -0.9));
        // Most of the mass is near -z.
        assert!(s.warp(0.5f64, 0.3)[2] < -0.9);
    }

    #[test]
    fn stable_f32_keeps_h_where_naive_f32_loses_it() {
        for g in [0.999999, 1e-7, -0.999999] {
            let stable = HgStable::new(&z(g)).unwrap();
            let naive = HgNaive::new(&z(g)).unwrap();
            let e = max_rel_versine_error(&stable, &stable);
            assert!(e < 1e-5, "g = {g}: stable f32 relative error of h {e}");
            let e = max_rel_versine_error(&naive, &naive);
            assert!(e > 0.5, "g = {g}: naive f32 relative error of h only {e}");
        }
        // Near the axis at g = 0.999999 the naive f32 versine rounds to 0.
        let naive = HgNaive::new(&z(0.999999)).unwrap();
        assert_eq!(naive.warp(0.5f32, 0.1), [0.0, 0.0, 1.0]);
        // f64 naive at g = 1e-7: the cancellation costs about 7 of its 16 digits, not all.
        let stable = HgStable::new(&z(1e-7)).unwrap();
        let naive = HgNaive::new(&z(1e-7)).unwrap();
        let a = naive.warp(0.3f64, 0.1);
        let b = stable.warp(0.3f64, 0.1);
        assert!((a[2] - b[2]).abs() < 1e-7, "{a:?} {b:?}");
    }
}
