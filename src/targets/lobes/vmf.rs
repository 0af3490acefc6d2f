//! The von Mises-Fisher lobe on S^2: the sphere's analogue of a normal distribution about an
//! axis, with concentration `kappa >= 0`.
//!
//! In the versine `h = 1 - cos theta` (the stable coordinate near the mode; the solid angle
//! element is `dh dphi`):
//! - pdf `kappa e^{-kappa h} / (2 pi (1 - e^{-2 kappa}))`, the usual
//!   `kappa / (4 pi sinh kappa) e^{kappa cos theta}` rescaled by `e^{-kappa}` so that it neither
//!   overflows nor cancels (Fisher 1953; Mardia and Jupp, "Directional Statistics", 2000,
//!   sec. 9.3.2);
//! - the mass within versine `h`: `W(h) = expm1(-kappa h) / expm1(-2 kappa)`;
//! - its inverse, the stable warp: `h = -log1p(xi expm1(-2 kappa)) / kappa`. This is Jakob's
//!   numerically stable form (W. Jakob, "Numerically stable sampling of the von Mises-Fisher
//!   distribution on S^2 (and other tricks)", 2012) written for `1 - cos theta` directly, so a
//!   lobe of `kappa = 1e8` (width 1e-4 rad) keeps its relative precision in f32. The textbook
//!   `cos theta = 1 + log(xi + (1 - xi) e^{-2 kappa}) / kappa` rounds to 1 in f32 once
//!   `1 / kappa` is below the f32 spacing near 1 (6e-8), and is the `vmf-naive` sampler.
//!
//! `kappa = 0` is the uniform sphere, reached continuously: every formula keeps its limit.

use crate::error::HatboxError;
use crate::real::Real;
use std::f64::consts::PI;

/// The von Mises-Fisher lobe of concentration `kappa`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VonMisesFisher {
    kappa: f64,
    /// `-expm1(-2 kappa) = 1 - e^{-2 kappa}`, the normalization, without cancellation.
    one_minus_e2k: f64,
}

impl VonMisesFisher {
    /// The family's name in `--expect vmf:KAPPA`.
    pub const NAME: &'static str = "vmf";
    /// The largest concentration hatbox accepts: at 1e8 the lobe's width (about 1e-4 rad) is
    /// still a thousand f32 spacings of a unit vector's tangential coordinates.
    pub(crate) const KAPPA_MAX: f64 = 1e8;

    /// The lobe with concentration `kappa` in [0, 1e8]; an error naming the range otherwise.
    pub fn new(kappa: f64) -> Result<VonMisesFisher, HatboxError> {
        if !(0.0..=Self::KAPPA_MAX).contains(&kappa) {
            return Err(HatboxError::Invalid(format!(
                "vmf: kappa = {kappa:e} is outside its range [0, {:e}] (a concentration, not negative and finite)",
                Self::KAPPA_MAX
            )));
        }
        Ok(VonMisesFisher {
            kappa,
            one_minus_e2k: -(-2.0 * kappa).exp_m1(),
        })
    }

    /// The concentration `kappa`.
    pub fn kappa(&self) -> f64 {
        self.kappa
    }

    /// Density with respect to solid angle at versine `h` in [0, 2].
    pub fn pdf_versine(&self, h: f64) -> f64 {
        if !(0.0..=2.0).contains(&h) {
            return 0.0;
        }
        if self.kappa == 0.0 {
            return 0.25 / PI;
        }
        self.kappa * (-self.kappa * h).exp() / (2.0 * PI * self.one_minus_e2k)
    }

    /// The probability of `1 - cos theta <= h`.
    pub fn cdf_versine(&self, h: f64) -> f64 {
        let h = h.clamp(0.0, 2.0);
        if self.kappa == 0.0 {
            return 0.5 * h;
        }
        ((-self.kappa * h).exp_m1() / -self.one_minus_e2k).min(1.0)
    }

    /// The stable warp: the versine with mass `xi` in [0, 1) below it, evaluated in `F` from
    /// constants computed in f64.
    #[inline(always)]
    pub fn versine_of<F: Real>(&self, xi: F) -> F {
        if self.kappa == 0.0 {
            return F::lit(2.0) * xi;
        }
        let h = -(xi * F::lit(-self.one_minus_e2k)).ln_1p() / F::lit(self.kappa);
        h.max(F::zero()).min(F::lit(2.0))
    }

    /// The largest versine of the support: the whole sphere.
    pub fn support_versine(&self) -> f64 {
        2.0
    }
}
