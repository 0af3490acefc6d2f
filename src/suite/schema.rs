//! The suite file as written: serde types for the TOML, every table `deny_unknown_fields`,
//! every name kept with its byte span so a later error can give its line and column.
//! [`super::parse`] turns these into the validated [`super::Suite`]. suites/README.md
//! documents every key.

use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use toml::Spanned;

/// The top level of a suite file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSuite {
    pub name: Spanned<String>,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub seed: Option<Spanned<u64>>,
    #[serde(default)]
    pub alpha: Option<Spanned<f64>>,
    #[serde(default, rename = "check")]
    pub checks: Vec<RawCheck>,
    #[serde(default, rename = "claim")]
    pub claims: Vec<RawClaim>,
}

/// One `[[check]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCheck {
    pub kind: Spanned<String>,
    #[serde(default)]
    pub id: Option<Spanned<String>>,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub samplers: Vec<Spanned<String>>,
    #[serde(default)]
    pub maps: Vec<Spanned<String>>,
    #[serde(default)]
    pub scenes: Vec<Spanned<String>>,
    #[serde(default)]
    pub precision: Vec<Spanned<String>>,
    #[serde(default)]
    pub tests: Vec<Spanned<String>>,
    #[serde(default)]
    pub samples: Option<Spanned<Budget>>,
    #[serde(default)]
    pub params: Option<RawParams>,
    #[serde(default)]
    pub expect: Option<Spanned<String>>,
    /// envmap only: the W x H of every map the check builds (`"256x128"`).
    #[serde(default)]
    pub size: Option<Spanned<String>>,
    /// envmap only: how the texel table is sampled, `binary-search` or `alias`.
    #[serde(default)]
    pub method: Option<Spanned<String>>,
    /// compare only: sampler A, `NAME` or `NAME@f32` / `NAME@f64`.
    #[serde(default)]
    pub a: Option<Spanned<String>>,
    /// compare only: sampler B.
    #[serde(default)]
    pub b: Option<Spanned<String>>,
}

/// The `params` table of a check.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawParams {
    /// Cone half-angle, radians.
    #[serde(default)]
    pub theta_max: Option<Spanned<f64>>,
    /// von Mises-Fisher concentration of the `vmf` samplers, in [0, 1e8].
    #[serde(default)]
    pub kappa: Option<Spanned<f64>>,
    /// Henyey-Greenstein mean cosine of the `hg` samplers, in (-1, 1).
    #[serde(default)]
    pub g: Option<Spanned<f64>>,
    /// GGX roughness of the `ggx` samplers, in [1e-6, 100].
    #[serde(default)]
    pub alpha: Option<Spanned<f64>>,
    /// Phong exponent of the `phong` samplers, in [0, 1e8].
    #[serde(default)]
    pub exponent: Option<Spanned<f64>>,
    /// Incident polar angle of the `ggx-visible` samplers, radians, in [0, pi/2).
    #[serde(default)]
    pub theta_i: Option<Spanned<f64>>,
    /// Axis of axis-symmetric samplers and targets, `[x, y, z]`, normalized on reading.
    #[serde(default)]
    pub axis: Option<Spanned<Vec<f64>>>,
}

impl RawParams {
    /// The scalar parameters given, in [`Param::ALL`](crate::samplers::Param::ALL) order.
    pub fn scalars(&self) -> Vec<(crate::samplers::Param, &Spanned<f64>)> {
        use crate::samplers::Param;
        [
            (Param::ThetaMax, &self.theta_max),
            (Param::Kappa, &self.kappa),
            (Param::G, &self.g),
            (Param::Alpha, &self.alpha),
            (Param::Exponent, &self.exponent),
            (Param::ThetaI, &self.theta_i),
        ]
        .into_iter()
        .filter_map(|(p, v)| v.as_ref().map(|v| (p, v)))
        .collect()
    }

    /// The span of the first key given (a scalar parameter, else the axis).
    pub fn first_span(&self) -> Option<std::ops::Range<usize>> {
        self.scalars()
            .first()
            .map(|(_, v)| v.span())
            .or_else(|| self.axis.as_ref().map(|a| a.span()))
    }
}

/// One `[[claim]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawClaim {
    pub id: Spanned<String>,
    #[serde(default)]
    pub text: String,
    #[serde(default)]
    pub evidence: Vec<Spanned<String>>,
}

/// A sample budget: a positive whole number, written as an integer (`10_000_000`) or as a
/// float that is exactly a whole number (`1e7`). Anything else is an error at its span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget(pub u64);

/// Largest budget: 2^53, so a float budget converts exactly.
pub const MAX_BUDGET: u64 = 1 << 53;

impl<'de> Deserialize<'de> for Budget {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Budget, D::Error> {
        struct BudgetVisitor;
        impl Visitor<'_> for BudgetVisitor {
            type Value = Budget;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a positive whole number of samples (e.g. 10_000_000 or 1e7)")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Budget, E> {
                if v <= 0 {
                    return Err(E::custom(format!(
                        "samples must be a positive whole number, got {v}"
                    )));
                }
                self.visit_u64(v as u64)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Budget, E> {
                if v == 0 || v > MAX_BUDGET {
                    return Err(E::custom(format!(
                        "samples must be from 1 to 2^53 = {MAX_BUDGET}, got {v}"
                    )));
                }
                Ok(Budget(v))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Budget, E> {
                if !(v.is_finite() && v.fract() == 0.0) {
                    return Err(E::custom(format!(
                        "samples must be a whole number, got {v}"
                    )));
                }
                if v <= 0.0 || v > MAX_BUDGET as f64 {
                    return Err(E::custom(format!(
                        "samples must be from 1 to 2^53 = {MAX_BUDGET}, got {v}"
                    )));
                }
                Ok(Budget(v as u64))
            }
        }
        d.deserialize_any(BudgetVisitor)
    }
}
