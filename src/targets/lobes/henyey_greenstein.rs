//! The Henyey-Greenstein phase function (Henyey and Greenstein, "Diffuse radiation in the
//! galaxy", ApJ 93, 1941), the scattering lobe of most renderers' participating media.
//!
//! With `g` in (-1, 1) the mean cosine, and `theta` measured from the axis (the direction of
//! forward scattering: `g > 0` puts the mass around the axis):
//! - pdf `(1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^{3/2})`. In the versine
//!   `h = 1 - cos theta` the bracket is `(1 - g)^2 + 2 g h`, which keeps its digits as
//!   `g -> 1` near the axis (and is written `(1 + g)^2 - 2 g (2 - h)` for `g < 0`).
//! - the mass within versine `h`: integrating `2 pi pdf dh` gives
//!   `W(h) = (1 + g) h / (s (s + 1 - g))` with `s = sqrt((1 - g)^2 + 2 g h)`, the usual
//!   `(1 - g^2) / (2 g) (1 / (1 - g) - 1 / s)` with the difference cancelled by hand, so it
//!   holds at `g = 0` (where it is `h / 2`) and for `|g| <= 1e-6`.
//! - its inverse, the stable warp: with `D = 1 + g - 2 g xi` (written `(1 - g) + 2 g (1 - xi)`
//!   for `g >= 0` and `(1 + g) - 2 g xi` for `g < 0`, sums of terms of one sign),
//!   `s = (1 - g)(1 + g) / D` and `h = xi (1 - g)(s + 1 - g) / D`. The textbook form (pbrt-v4's
//!   `SampleHenyeyGreenstein`, `cos theta = (1 + g^2 - ((1 - g^2) / (1 + g - 2 g xi))^2) / (2 g)`)
//!   divides a cancelling difference by `2 g`: it loses every digit as `g -> 0` and most of
//!   them near the axis as `|g| -> 1`; it is the `hg-naive` sampler.
//!
//! `1 - g` and `1 + g` are formed in f64 and rounded to the sampler's float type once, so an
//! f32 sampler at `g = 0.999999` samples the lobe of that `g`, not of `g` rounded to f32
//! (whose `1 - g` is 1.3% off).

use crate::error::HatboxError;
use crate::real::Real;
use std::f64::consts::PI;

/// The Henyey-Greenstein lobe with mean cosine `g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HenyeyGreenstein {
    g: f64,
    one_minus_g: f64,
    one_plus_g: f64,
}

impl HenyeyGreenstein {
    /// The family's name in `--expect hg:G`.
    pub const NAME: &'static str = "hg";

    /// The lobe with `g` in (-1, 1); an error naming the range otherwise.
    pub fn new(g: f64) -> Result<HenyeyGreenstein, HatboxError> {
        if !(g > -1.0 && g < 1.0) {
            return Err(HatboxError::Invalid(format!(
                "hg: g = {g:e} is outside its range (-1, 1) (the mean cosine; |g| = 1 is a delta)"
            )));
        }
        Ok(HenyeyGreenstein {
            g,
            one_minus_g: 1.0 - g,
            one_plus_g: 1.0 + g,
        })
    }

    /// The mean cosine `g`.
    pub fn g(&self) -> f64 {
        self.g
    }

    /// `1 + g^2 - 2 g cos theta`, as `(1 - g)^2 + 2 g h` for `g >= 0` and as
    /// `(1 + g)^2 - 2 g (2 - h)` for `g < 0`: sums of terms of one sign, so the bracket keeps
    /// its digits where the lobe's mass is (near `h = 0` for `g -> 1`, near `h = 2` for
    /// `g -> -1`).
    fn bracket(&self, h: f64) -> f64 {
        if self.g >= 0.0 {
            self.one_minus_g * self.one_minus_g + 2.0 * self.g * h
        } else {
            self.one_plus_g * self.one_plus_g - 2.0 * self.g * (2.0 - h)
        }
    }

    /// Density with respect to solid angle at versine `h` in [0, 2].
    pub fn pdf_versine(&self, h: f64) -> f64 {
        if !(0.0..=2.0).contains(&h) {
            return 0.0;
        }
        let b = self.bracket(h).max(0.0);
        self.one_minus_g * self.one_plus_g / (4.0 * PI * b * b.sqrt())
    }

    /// The probability of `1 - cos theta <= h`.
    pub fn cdf_versine(&self, h: f64) -> f64 {
        let h = h.clamp(0.0, 2.0);
        let s = self.bracket(h).max(0.0).sqrt();
        let d = s * (s + self.one_minus_g);
        if d == 0.0 {
            return 1.0;
        }
        (self.one_plus_g * h / d).min(1.0)
    }

    /// The stable warp: the versine with mass `xi` in [0, 1) below it, in `F`.
    #[inline(always)]
    pub fn versine_of<F: Real>(&self, xi: F) -> F {
        let (omg, opg, g) = (
            F::lit(self.one_minus_g),
            F::lit(self.one_plus_g),
            F::lit(self.g),
        );
        let two = F::lit(2.0);
        let d = if self.g >= 0.0 {
            omg + two * g * (F::one() - xi)
        } else {
            opg - two * g * xi
        };
        let s = omg * opg / d;
        let h = xi * omg * (s + omg) / d;
        h.max(F::zero()).min(two)
    }

    /// The largest versine of the support: the whole sphere.
    pub fn support_versine(&self) -> f64 {
        2.0
    }
}
