//! The parameters a sampler may take, and the one a catalog entry takes with its listing
//! value.

use super::*;

/// Parameters a sampler may take: the cone samplers need `theta_max` (radians), the lobe
/// samplers their lobe's parameter (`kappa`, `g`, `alpha` or `exponent`), the samplers of
/// GGX visible normals `alpha` and the incident angle `theta_i`, and every
/// axis-symmetric sampler an `axis` (unit, default z). A sampler refuses a parameter it does
/// not take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerParams {
    /// Cone half-angle, radians, in [[`THETA_MAX_MIN`], pi].
    pub theta_max: Option<f64>,
    /// von Mises-Fisher concentration, in [0, 1e8].
    pub kappa: Option<f64>,
    /// Henyey-Greenstein mean cosine, in (-1, 1).
    pub g: Option<f64>,
    /// GGX (Trowbridge-Reitz) roughness alpha, in [1e-6, 100].
    pub alpha: Option<f64>,
    /// Phong exponent, in [0, 1e8].
    pub exponent: Option<f64>,
    /// Polar angle of the incident direction of GGX visible normals, radians, in [0, pi/2).
    pub theta_i: Option<f64>,
    /// The axis of an axis-symmetric sampler (unit; default z).
    pub axis: Vec3<f64>,
}

impl Default for SamplerParams {
    fn default() -> Self {
        SamplerParams {
            theta_max: None,
            kappa: None,
            g: None,
            alpha: None,
            exponent: None,
            theta_i: None,
            axis: crate::targets::Z_AXIS,
        }
    }
}

impl SamplerParams {
    /// The value given for `param`, if any.
    pub fn get(&self, param: Param) -> Option<f64> {
        match param {
            Param::ThetaMax => self.theta_max,
            Param::Kappa => self.kappa,
            Param::G => self.g,
            Param::Alpha => self.alpha,
            Param::Exponent => self.exponent,
            Param::ThetaI => self.theta_i,
        }
    }

    /// Sets (or clears) the value of `param`.
    pub fn set(&mut self, param: Param, value: Option<f64>) {
        let slot = match param {
            Param::ThetaMax => &mut self.theta_max,
            Param::Kappa => &mut self.kappa,
            Param::G => &mut self.g,
            Param::Alpha => &mut self.alpha,
            Param::Exponent => &mut self.exponent,
            Param::ThetaI => &mut self.theta_i,
        };
        *slot = value;
    }

    /// These parameters with `param` set to `value`.
    pub fn with(mut self, param: Param, value: f64) -> SamplerParams {
        self.set(param, Some(value));
        self
    }

    /// The scalar parameters given, in [`Param::ALL`] order.
    pub fn given(&self) -> impl Iterator<Item = (Param, f64)> + '_ {
        Param::ALL
            .into_iter()
            .filter_map(|p| self.get(p).map(|v| (p, v)))
    }
}

/// The scalar parameters a sampler may take (besides its axis); each sampler takes at most
/// one, except the samplers of GGX visible normals, which take `alpha` and `theta_i`
/// ([`EntryParam::second`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Param {
    /// Cone half-angle, radians, in [[`THETA_MAX_MIN`], pi].
    ThetaMax,
    /// von Mises-Fisher concentration.
    Kappa,
    /// Henyey-Greenstein mean cosine.
    G,
    /// GGX roughness.
    Alpha,
    /// Phong exponent.
    Exponent,
    /// Incident polar angle of GGX visible normals, radians, in [0, pi/2).
    ThetaI,
}

impl Param {
    /// Every parameter, in declaration order.
    pub const ALL: [Param; 6] = [
        Param::ThetaMax,
        Param::Kappa,
        Param::G,
        Param::Alpha,
        Param::Exponent,
        Param::ThetaI,
    ];

    /// The key, as `SamplerParams` and a suite's `params` table spell it.
    pub fn name(self) -> &'static str {
        match self {
            Param::ThetaMax => "theta_max",
            Param::Kappa => "kappa",
            Param::G => "g",
            Param::Alpha => "alpha",
            Param::Exponent => "exponent",
            Param::ThetaI => "theta_i",
        }
    }

    /// What it is and its range, for messages.
    pub fn range(self) -> &'static str {
        match self {
            Param::ThetaMax => "radians, in [1e-8, pi]",
            Param::Kappa => "the vMF concentration, in [0, 1e8]",
            Param::G => "the HG mean cosine, in (-1, 1)",
            Param::Alpha => "the GGX roughness, in [1e-6, 100]",
            Param::Exponent => "the Phong exponent, in [0, 1e8]",
            Param::ThetaI => {
                "the incident polar angle of GGX visible normals, radians, in [0, pi/2)"
            }
        }
    }

    /// The lobe family the parameter belongs to (`None` for `theta_max` and `theta_i`).
    pub(crate) fn lobe_family(self) -> Option<&'static str> {
        match self {
            Param::ThetaMax | Param::ThetaI => None,
            Param::Kappa => Some("vmf"),
            Param::G => Some("hg"),
            Param::Alpha => Some("ggx"),
            Param::Exponent => Some("phong"),
        }
    }

    /// Checks a value of the parameter against its range (the one its sampler's constructor
    /// applies; a mutant may narrow it): an error naming the parameter and the range.
    pub fn validate(self, value: f64) -> Result<f64, HatboxError> {
        match (self, self.lobe_family()) {
            (Param::ThetaI, _) => {
                if (0.0..std::f64::consts::FRAC_PI_2).contains(&value) {
                    Ok(value)
                } else {
                    Err(HatboxError::Invalid(format!(
                        "theta_i is in radians and must lie in [0, pi/2), got {value:e}"
                    )))
                }
            }
            (_, Some(family)) => crate::targets::Lobe::new(family, value).map(|_| value),
            (_, None) => {
                if (THETA_MAX_MIN..=std::f64::consts::PI).contains(&value) {
                    Ok(value)
                } else {
                    Err(HatboxError::Invalid(format!(
                        "theta_max is in radians and must lie in [{THETA_MAX_MIN:e}, pi], got {value:e}"
                    )))
                }
            }
        }
    }
}

/// The scalar parameter a catalog entry takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EntryParam {
    /// The parameter.
    pub param: Param,
    /// It must be given (the correct cone and lobe samplers); otherwise the sampler has a
    /// default of its own (the mutants), which is `default`.
    pub needs: bool,
    /// The value the catalog lists, sweeps, times and pins the entry at: for a needed
    /// parameter a listing default, for an optional one the sampler's own default.
    pub default: f64,
    /// A second parameter it takes beside `param`, needed or defaulted as `param` is, with
    /// its value as `default` is (the samplers of GGX visible normals: `theta_i` beside
    /// `alpha`); `None` for every other entry.
    pub second: Option<(Param, f64)>,
}

impl EntryParam {
    /// `param` and the second parameter if any, each with its listing value.
    pub fn all(&self) -> impl Iterator<Item = (Param, f64)> {
        std::iter::once((self.param, self.default)).chain(self.second)
    }
}
