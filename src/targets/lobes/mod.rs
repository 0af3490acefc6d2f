//! Lobes: the axis-symmetric densities of renderers' samplers beyond the four fixed targets,
//! each with its pdf, the mass below a versine (the polar CDF) and that CDF's stable inverse.
//!
//! Every lobe is written in the versine `h = 1 - cos theta` about its axis: the solid angle
//! element is `dh dphi`, and `h` keeps its relative precision near the mode, where narrow
//! lobes live (`|omega - axis|^2 / 2`, see [`crate::geometry::versine_to_axis`]).
//!
//! The pdf is the claim a check tests against: cell probabilities are integrals of the pdf by
//! cubature (`crate::stats::density_cells`), never values of the CDF. The CDF and its inverse
//! fit the cells to the lobe, make the probability integral transform of the PIT tests, and are
//! the samplers' warps; tests check them against the cubature of the pdf.

mod henyey_greenstein;
mod phong;
mod trowbridge_reitz;
mod vmf;

pub use henyey_greenstein::HenyeyGreenstein;
pub use phong::Phong;
pub use trowbridge_reitz::TrowbridgeReitz;
pub use vmf::VonMisesFisher;

use crate::error::HatboxError;
use crate::real::Real;

/// An axis-symmetric lobe about +z in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lobe {
    /// von Mises-Fisher, `--expect vmf:KAPPA`.
    VonMisesFisher(VonMisesFisher),
    /// Henyey-Greenstein, `--expect hg:G`.
    HenyeyGreenstein(HenyeyGreenstein),
    /// Trowbridge-Reitz (GGX) normals, `D(h) cos theta_h`, `--expect ggx:ALPHA`.
    TrowbridgeReitz(TrowbridgeReitz),
    /// Normalized Phong, `--expect phong:EXPONENT`.
    Phong(Phong),
}

/// The `--expect` forms of the lobes, for help and error messages.
pub(crate) const LOBE_FORMS: [&str; 4] = ["vmf:KAPPA", "hg:G", "ggx:ALPHA", "phong:EXPONENT"];

macro_rules! each_lobe {
    ($self:expr, $l:ident => $body:expr) => {
        match $self {
            Lobe::VonMisesFisher($l) => $body,
            Lobe::HenyeyGreenstein($l) => $body,
            Lobe::TrowbridgeReitz($l) => $body,
            Lobe::Phong($l) => $body,
        }
    };
}

impl Lobe {
    /// Parses `vmf:KAPPA`, `hg:G`, `ggx:ALPHA` or `phong:EXPONENT`; `None` when `s` names no
    /// lobe family, an error naming the parameter and its range when the value is bad.
    pub fn parse(s: &str) -> Option<Result<Lobe, HatboxError>> {
        let (family, value) = s.split_once(':')?;
        let param = match family {
            VonMisesFisher::NAME => "kappa",
            HenyeyGreenstein::NAME => "g",
            TrowbridgeReitz::NAME => "alpha",
            Phong::NAME => "exponent",
            _ => return None,
        };
        let x: f64 = match value.trim().parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => {
                return Some(Err(HatboxError::Invalid(format!(
                    "{family}: {param} = '{value}' is not a finite number (as in {s_form})",
                    s_form = LOBE_FORMS
                        .iter()
                        .find(|f| f.starts_with(family))
                        .copied()
                        .unwrap_or(s)
                ))))
            }
        };
        Some(Lobe::new(family, x))
    }

    /// The lobe of family `family` (`vmf`, `hg`, `ggx`, `phong`) at parameter `x`.
    pub fn new(family: &str, x: f64) -> Result<Lobe, HatboxError> {
        Ok(match family {
            VonMisesFisher::NAME => Lobe::VonMisesFisher(VonMisesFisher::new(x)?),
            HenyeyGreenstein::NAME => Lobe::HenyeyGreenstein(HenyeyGreenstein::new(x)?),
            TrowbridgeReitz::NAME => Lobe::TrowbridgeReitz(TrowbridgeReitz::new(x)?),
            Phong::NAME => Lobe::Phong(Phong::new(x)?),
            _ => {
                return Err(HatboxError::unknown_name(
                    "lobe family",
                    family,
                    &["vmf", "hg", "ggx", "phong"],
                ))
            }
        })
    }

    /// The family's name: `vmf`, `hg`, `ggx` or `phong`.
    pub fn family(&self) -> &'static str {
        match self {
            Lobe::VonMisesFisher(_) => VonMisesFisher::NAME,
            Lobe::HenyeyGreenstein(_) => HenyeyGreenstein::NAME,
            Lobe::TrowbridgeReitz(_) => TrowbridgeReitz::NAME,
            Lobe::Phong(_) => Phong::NAME,
        }
    }

    /// The family's one parameter (kappa, g, alpha or the exponent).
    pub fn parameter(&self) -> f64 {
        match self {
            Lobe::VonMisesFisher(l) => l.kappa(),
            Lobe::HenyeyGreenstein(l) => l.g(),
            Lobe::TrowbridgeReitz(l) => l.alpha(),
            Lobe::Phong(l) => l.exponent(),
        }
    }

    /// `vmf:10000`, as `--expect` spells it.
    pub fn name(&self) -> String {
        format!("{}:{}", self.family(), self.parameter())
    }

    /// Density with respect to solid angle at versine `h`.
    pub fn pdf_versine(&self, h: f64) -> f64 {
        each_lobe!(self, l => l.pdf_versine(h))
    }

    /// The probability of `1 - cos theta <= h`.
    pub fn cdf_versine(&self, h: f64) -> f64 {
        each_lobe!(self, l => l.cdf_versine(h))
    }

    /// The stable inverse of [`Lobe::cdf_versine`], evaluated in `F`.
    pub fn versine_of<F: Real>(&self, xi: F) -> F {
        each_lobe!(self, l => l.versine_of(xi))
    }

    /// `1 - cos theta_max` of the support: 2 for the whole sphere, 1 for the hemisphere.
    pub fn support_versine(&self) -> f64 {
        each_lobe!(self, l => l.support_versine())
    }

    /// The same density about the antipodal axis when that is where its mass is:
    /// `(true, hg:-g)` for Henyey-Greenstein with `g < 0`, `(false, self)` otherwise. Near
    /// `h = 2` a versine has the absolute resolution of f64 at 2 (4e-16), which a backward
    /// lobe of `g = -0.999999` (width 1e-12 in `2 - h`) cannot spare; about the antipode its
    /// mass is near `h = 0`, where `h` keeps relative precision.
    pub fn canonical(&self) -> (bool, Lobe) {
        match self {
            Lobe::HenyeyGreenstein(l) if l.g() < 0.0 => (
                true,
                Lobe::HenyeyGreenstein(HenyeyGreenstein::new(-l.g()).expect("-g is in range")),
            ),
            _ => (false, *self),
        }
    }

    /// The versine holding half the lobe's mass: its scale.
    pub(crate) fn median_versine(&self) -> f64 {
        self.versine_of(0.5f64)
    }
}

#[cfg(test)]
mod tests;
