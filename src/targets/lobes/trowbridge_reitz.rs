//! Trowbridge-Reitz (GGX) microfacet normals: the distribution of the half vector `h` of a
//! rough surface with roughness `alpha`, sampled in proportion to `D(h) cos theta_h` (Walter,
//! Marschner, Li and Torrance, "Microfacet models for refraction through rough surfaces",
//! EGSR 2007, eqs. 33 and 35-36; Trowbridge and Reitz 1975).
//!
//! `D(theta) = alpha^2 / (pi cos^4 theta (alpha^2 + tan^2 theta)^2)`, and `D cos theta` is a
//! density of normals in the hemisphere about the axis. In the versine `h = 1 - cos theta`
//! (`h <= 1`), with `sin^2 theta = h (2 - h)`:
//! - pdf `alpha^2 (1 - h) / (pi (h (2 - h) + alpha^2 (1 - h)^2)^2)`, whose denominator is
//!   `cos^4 theta (alpha^2 + tan^2 theta)^2` with no `1 - cos^2` to cancel, so `alpha = 1e-4`
//!   (a lobe of width 1e-4 rad) keeps its digits;
//! - the mass within versine `h`: `W = tan^2 / (alpha^2 + tan^2)`, i.e.
//!   `h (2 - h) / (h (2 - h) + alpha^2 (1 - h)^2)`;
//! - its inverse, the stable warp: `t^2 = alpha^2 xi / (1 - xi)` (Walter et al.'s
//!   `theta = atan(alpha sqrt(xi / (1 - xi)))`) and `h = t^2 / (1 + t^2 + sqrt(1 + t^2))`, the
//!   versine of that angle without `1 - cos`. The textbook `cos(atan(...))` rounds to 1 in f32
//!   for `alpha` below about 3e-4, and is the `ggx-naive` sampler.

use crate::error::HatboxError;
use crate::real::Real;
use std::f64::consts::PI;

/// The density `D(h) cos theta_h` of Trowbridge-Reitz normals of roughness `alpha`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    alpha: f64,
}

impl TrowbridgeReitz {
    /// The family's name in `--expect ggx:ALPHA`.
    pub const NAME: &'static str = "ggx";
    /// The roughness range hatbox accepts: from a near-mirror to far past any physical value.
    pub(crate) const ALPHA_RANGE: (f64, f64) = (1e-6, 1e2);

    /// The lobe with `alpha` in [1e-6, 100]; an error naming the range otherwise.
    pub fn new(alpha: f64) -> Result<TrowbridgeReitz, HatboxError> {
        let (lo, hi) = Self::ALPHA_RANGE;
        if !(lo..=hi).contains(&alpha) {
            return Err(HatboxError::Invalid(format!(
                "ggx: alpha = {alpha:e} is outside its range [{lo:e}, {hi:e}] (the roughness, positive)"
            )));
        }
        Ok(TrowbridgeReitz { alpha })
    }

    /// The roughness `alpha`.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `D(theta)`, the microfacet distribution itself (not a density of directions: it
    /// integrates to 1 only against `cos theta`), at versine `h <= 1`.
    pub(crate) fn distribution_versine(&self, h: f64) -> f64 {
        if !(0.0..=1.0).contains(&h) {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        let c = 1.0 - h;
        let q = h * (2.0 - h) + a2 * c * c;
        a2 / (PI * q * q)
    }

    /// Density `D cos theta` with respect to solid angle at versine `h` (0 past the horizon).
    pub fn pdf_versine(&self, h: f64) -> f64 {
        self.distribution_versine(h) * (1.0 - h)
    }

    /// The probability of `1 - cos theta <= h`.
    pub fn cdf_versine(&self, h: f64) -> f64 {
        if h >= 1.0 {
            return 1.0;
        }
        let h = h.max(0.0);
        let s2 = h * (2.0 - h);
        let c = 1.0 - h;
        s2 / (s2 + self.alpha * self.alpha * c * c)
    }

    /// The stable warp: the versine with mass `xi` in [0, 1) below it, in `F`.
    #[inline(always)]
    pub fn versine_of<F: Real>(&self, xi: F) -> F {
        let a = F::lit(self.alpha);
        let t2 = a * a * xi / (F::one() - xi);
        let r = (F::one() + t2).sqrt();
        let h = t2 / (F::one() + t2 + r);
        if h.is_nan() {
            // xi rounds to 1 only through a caller's bad input; the horizon is the limit.
            return F::one();
        }
        h.max(F::zero()).min(F::one())
    }

    /// The largest versine of the support: the hemisphere.
    pub fn support_versine(&self) -> f64 {
        1.0
    }
}
