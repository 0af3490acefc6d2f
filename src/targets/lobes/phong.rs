//! The normalized power-cosine (Phong) lobe: pdf `(n + 1) / (2 pi) cos^n theta` on the
//! hemisphere about the axis, exponent `n >= 0` (Lafortune and Willems, "Using the modified
//! Phong reflectance model for physically based rendering", 1994; Walter 2007 for the
//! sampling).
//!
//! In the versine `h = 1 - cos theta` (`h <= 1`):
//! - pdf `(n + 1) / (2 pi) (1 - h)^n`;
//! - the mass within versine `h`: `W(h) = 1 - (1 - h)^{n + 1} = -expm1((n + 1) log1p(-h))`;
//! - its inverse, the stable warp: `h = -expm1(log1p(-xi) / (n + 1))`. The textbook
//!   `cos theta = xi^{1 / (n + 1)}` rounds to 1 in f32 once the lobe's width `1 / sqrt(n)` is
//!   below about 2.4e-4 rad (`n` above about 1.7e7, and loses digits long before); it is the
//!   `phong-naive` sampler.

use crate::error::HatboxError;
use crate::real::Real;
use std::f64::consts::PI;

/// The power-cosine lobe of exponent `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phong {
    exponent: f64,
}

impl Phong {
    /// The family's name in `--expect phong:EXPONENT`.
    pub const NAME: &'static str = "phong";
    /// The largest exponent hatbox accepts (a lobe about 1.4e-4 rad wide).
    pub(crate) const EXPONENT_MAX: f64 = 1e8;

    /// The lobe with exponent in [0, 1e8]; an error naming the range otherwise.
    pub fn new(exponent: f64) -> Result<Phong, HatboxError> {
        if !(0.0..=Self::EXPONENT_MAX).contains(&exponent) {
            return Err(HatboxError::Invalid(format!(
                "phong: exponent = {exponent:e} is outside its range [0, {:e}]",
                Self::EXPONENT_MAX
            )));
        }
        Ok(Phong { exponent })
    }

    /// The exponent `n` of `(n + 1) / (2 pi) cos^n theta`.
    pub fn exponent(&self) -> f64 {
        self.exponent
    }

    /// Density with respect to solid angle at versine `h` (0 past the horizon).
    pub fn pdf_versine(&self, h: f64) -> f64 {
        if !(0.0..=1.0).contains(&h) {
            return 0.0;
        }
        let n = self.exponent;
        if n == 0.0 {
            return 0.5 / PI;
        }
        (n + 1.0) / (2.0 * PI) * (n * (-h).ln_1p()).exp()
    }

    /// The probability of `1 - cos theta <= h`.
    pub fn cdf_versine(&self, h: f64) -> f64 {
        if h >= 1.0 {
            return 1.0;
        }
        let h = h.max(0.0);
        -((self.exponent + 1.0) * (-h).ln_1p()).exp_m1()
    }

    /// The stable warp: the versine with mass `xi` in [0, 1) below it, in `F`.
    #[inline(always)]
    pub fn versine_of<F: Real>(&self, xi: F) -> F {
        let h = -((-xi).ln_1p() / F::lit(self.exponent + 1.0)).exp_m1();
        h.max(F::zero()).min(F::one())
    }

    /// The largest versine of the support: the hemisphere.
    pub fn support_versine(&self) -> f64 {
        1.0
    }
}
