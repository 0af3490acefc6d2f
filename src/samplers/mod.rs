//! Direction samplers: each makes directions from uniforms and states the density it really
//! has, which for the known-defect samplers (`mutant:*`) differs from the one it claims.
//!
//! Every sampler exists in f32 and f64 (`sample_f32`, `sample_f64`, same formula, evaluated in
//! that type) and draws from [`HatRng`] through the uniform makers of [`crate::rng`].
//!
//! Most samplers are one formula of a few uniforms; they also expose that formula as
//! `warp_f64` / `warp_f32`, so that the precision sweep can feed it chosen inputs (0, the
//! smallest float, 1 - ulp, ...) and compare the f32 result with the f64 one for the very same
//! uniforms.

mod axis;
mod cone;
mod cosine_hemisphere;
mod cube_rejection;
mod dispatch;
mod facts;
mod gaussian;
mod hemisphere;
mod lobes;
mod marsaglia;
pub mod mutants;
mod rand_distr_unit_sphere;
mod rejection_blocks;
mod through_map;
mod warp;

pub use axis::THETA_MAX_MIN;
pub use cone::{ConeNaive, ConeVersine};
pub use cosine_hemisphere::CosineHemisphere;
pub use cube_rejection::CubeRejection;
pub use facts::{Rejection, SamplerFacts, SweepRole, TrialDomain};
pub use gaussian::Gaussian;
pub use hemisphere::Hemisphere;
pub use lobes::{
    GgxNaive, GgxStable, GgxVisible, GgxVisibleHeitz, HgNaive, HgStable, PhongNaive, PhongStable,
    VmfNaive, VmfStable, NAIVE_F32_COLLAPSE_BELOW,
};
pub use marsaglia::Marsaglia;
pub use rand_distr_unit_sphere::RandDistrUnitSphere;
pub use through_map::ThroughMap;

pub mod equal_area_cylindrical_fast;

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::targets::Target;

/// How many uniforms one sample consumes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "lowercase")]
pub enum Uniforms {
    /// Always this many.
    Fixed(u32),
    /// On average this many (rejection samplers and other variable-cost methods).
    Expected(f64),
}

/// What a sampler is, for reports and `hatbox list`.
#[derive(Clone, Debug)]
pub struct SamplerInfo {
    /// Registry name, e.g. `"cone-versine"` or `"mutant:pole-bias"`.
    pub name: String,
    /// The distribution it claims to sample: what a check expects of it.
    pub claims: Target,
    /// The density it really has, in words, where that differs from `claims`.
    pub true_density: Option<String>,
    /// For a known defect: the real bug it models.
    pub defect: Option<&'static str>,
    pub uniforms: Uniforms,
    /// For a sampler that pushes uniform (u, v) through a square-to-sphere map: the map's
    /// registry name (its pdf must then be `1 / area_element`).
    pub map: Option<&'static str>,
}

/// A direction sampler in both float types, with its true density.
pub trait Sampler: Send + Sync {
    fn info(&self) -> &SamplerInfo;
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64>;
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32>;
    /// The density the sampler really has, with respect to solid angle, at a unit direction;
    /// `None` when it has none (all mass on a curve or a point, as for `mutant:shared-uniform`).
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64>;
    /// Fills `out` with samples; samplers with a faster batch form override it.
    fn fill_f64(&self, rng: &mut HatRng, out: &mut [Vec3<f64>]) {
        for o in out {
            *o = self.sample_f64(rng);
        }
    }
    fn fill_f32(&self, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
        for o in out {
            *o = self.sample_f32(rng);
        }
    }
    /// How many uniforms one attempt of [`Sampler::warp_f64`] takes; 0 for a sampler whose
    /// randomness comes from a library distribution and so has no deterministic form.
    fn warp_arity(&self) -> usize {
        0
    }
    /// The deterministic core: the direction one attempt makes from `warp_arity()` given
    /// uniforms in [0, 1), by the same formula `sample_f64` uses. `None` when the attempt is
    /// rejected (rejection samplers), when `u` has the wrong length, or when the sampler has no
    /// such form.
    fn warp_f64(&self, _u: &[f64]) -> Option<Vec3<f64>> {
        None
    }
    /// For a rejection sampler ([`SamplerFacts::acceptance`]): draws one sample in
    /// `precision`, by the same loop as `sample_f64` / `sample_f32`, and returns the trials it
    /// took (>= 1); `None` for a sampler that does not reject.
    fn sample_trials(&self, _precision: crate::real::Precision, _rng: &mut HatRng) -> Option<u32> {
        None
    }
    /// [`Sampler::warp_f64`] evaluated in f32, by the formula `sample_f32` uses.
    fn warp_f32(&self, _u: &[f32]) -> Option<Vec3<f32>> {
        None
    }
}

/// Parameters a sampler may take: the cone samplers need `theta_max` (radians), the lobe
/// samplers their lobe's parameter (`kappa`, `g`, `alpha` or `exponent`), the samplers of
/// GGX visible normals `alpha` and the incident angle `theta_i`, and every
/// axis-symmetric sampler an `axis` (unit, default z). A sampler refuses a parameter it does
/// not take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerParams {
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
    pub fn lobe_family(self) -> Option<&'static str> {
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

/// A registry entry: a name, one line of description, and a constructor.
pub struct SamplerEntry {
    pub name: &'static str,
    pub summary: &'static str,
    /// The scalar parameter it takes, if any; a sampler refuses every other one.
    pub param: Option<EntryParam>,
    /// What the checks and claims need to know of it beyond its pdf.
    pub facts: SamplerFacts,
    pub build: fn(&SamplerParams) -> Result<Box<dyn Sampler>, HatboxError>,
}

impl SamplerEntry {
    fn with(mut self, facts: SamplerFacts) -> SamplerEntry {
        self.facts = facts;
        self
    }

    /// The entry taking, beside its parameter, `second` at `value` (needed or defaulted as
    /// its first parameter is).
    fn and(mut self, second: Param, value: f64) -> SamplerEntry {
        if let Some(p) = self.param.as_mut() {
            p.second = Some((second, value));
        }
        self
    }

    /// The (first) parameter it needs (an error to leave out), if any.
    pub fn needs(&self) -> Option<Param> {
        self.param.filter(|p| p.needs).map(|p| p.param)
    }

    /// Every parameter it needs: none, one, or for GGX visible normals two.
    pub fn needs_all(&self) -> Vec<Param> {
        self.param
            .filter(|p| p.needs)
            .map_or_else(Vec::new, |p| p.all().map(|(q, _)| q).collect())
    }

    /// The (first) parameter it takes, needed or with a default, if any.
    pub fn takes(&self) -> Option<Param> {
        self.param.map(|p| p.param)
    }

    /// Whether it takes `param` (first or second).
    pub fn takes_param(&self, param: Param) -> bool {
        self.param.is_some_and(|p| p.all().any(|(q, _)| q == param))
    }

    /// The parameters the catalog builds it with to list, sweep, time and pin it: a needed
    /// parameter at the entry's listing default, an optional one left to the sampler's own
    /// default, the axis z.
    pub fn listing_params(&self) -> SamplerParams {
        let mut p = SamplerParams::default();
        if let Some(e) = self.param.filter(|e| e.needs) {
            for (q, v) in e.all() {
                p.set(q, Some(v));
            }
        }
        p
    }

    /// The value of its (first) parameter it is listed at (needed or default), with the
    /// parameter.
    pub fn listing_value(&self) -> Option<(Param, f64)> {
        self.param.map(|e| (e.param, e.default))
    }
}

fn boxed<S: Sampler + 'static>(r: Result<S, HatboxError>) -> Result<Box<dyn Sampler>, HatboxError> {
    r.map(|s| Box::new(s) as Box<dyn Sampler>)
}

/// An entry for a sampler that takes no parameters.
fn plain(
    name: &'static str,
    summary: &'static str,
    build: fn(&SamplerParams) -> Result<Box<dyn Sampler>, HatboxError>,
) -> SamplerEntry {
    SamplerEntry {
        name,
        summary,
        param: None,
        facts: SamplerFacts::default(),
        build,
    }
}

/// An entry for a sampler that needs `param`, listed at `default`.
fn needing(
    name: &'static str,
    summary: &'static str,
    param: Param,
    default: f64,
    build: fn(&SamplerParams) -> Result<Box<dyn Sampler>, HatboxError>,
) -> SamplerEntry {
    SamplerEntry {
        param: Some(EntryParam {
            param,
            needs: true,
            default,
            second: None,
        }),
        ..plain(name, summary, build)
    }
}

/// An entry for a sampler that takes `param` with its own `default` (a mutant).
fn defaulting(
    name: &'static str,
    summary: &'static str,
    param: Param,
    default: f64,
    build: fn(&SamplerParams) -> Result<Box<dyn Sampler>, HatboxError>,
) -> SamplerEntry {
    SamplerEntry {
        param: Some(EntryParam {
            param,
            needs: false,
            default,
            second: None,
        }),
        ..plain(name, summary, build)
    }
}

/// The `theta_max` the catalog lists, sweeps and pins the cone samplers at, radians.
pub const LISTING_THETA_MAX: f64 = 0.5;
/// The lobe parameters the catalog lists, sweeps, times and pins the lobe samplers at:
/// moderate lobes (median polar angle 0.15 to 0.3 rad), which every stable form and, at the
/// budgets of `tests/power.rs`, every naive one samples right in f32 too (narrower ones put
/// a visible point mass on the axis in f32: `vmf-naive` at `kappa = 1e3` fails
/// `pit:lat-long-128x64-max` at 2^20 samples). The unit tests and `tests/lobe_histograms.rs`
/// take the extremes.
pub const LISTING_KAPPA: f64 = 30.0;
pub const LISTING_G: f64 = 0.9;
pub const LISTING_ALPHA: f64 = 0.3;
pub const LISTING_EXPONENT: f64 = 20.0;
/// The incident angle the catalog lists, sweeps, times and pins the samplers of GGX visible
/// normals at (with [`LISTING_ALPHA`]), radians.
pub const LISTING_THETA_I: f64 = 1.0;

/// The precision role of a naive lobe form: measured and shown, not gated (its f32 form
/// collapses below [`NAIVE_F32_COLLAPSE_BELOW`] rad of median polar angle).
const NAIVE_LOBE: SamplerFacts = SamplerFacts {
    equal_area: false,
    rejection: None,
    paired_streams: false,
    sweep: SweepRole::Shown {
        f32_collapse_below: NAIVE_F32_COLLAPSE_BELOW,
    },
    cone_table: false,
};

const EQUAL_AREA: SamplerFacts = SamplerFacts {
    equal_area: true,
    rejection: None,
    paired_streams: false,
    sweep: SweepRole::Gated,
    cone_table: false,
};

/// Every sampler hatbox knows, correct ones first, then the known defects.
pub fn catalog() -> Vec<SamplerEntry> {
    use mutants::*;
    vec![
        plain(
            "equal-area-cylindrical",
            "uniform (u,v) through the equal-area cylindrical map (the note's sampler); pdf 1/(4 pi)",
            |p| {
                axis::no_params("equal-area-cylindrical", p)?;
                boxed(Ok(ThroughMap::equal_area_cylindrical()))
            },
        ).with(EQUAL_AREA),
        plain(
            equal_area_cylindrical_fast::EqualAreaCylindricalFast::NAME,
            "the equal-area cylindrical map with a polynomial sincos and vectorized batch forms; pdf 1/(4 pi)",
            |p| {
                axis::no_params(
                    equal_area_cylindrical_fast::EqualAreaCylindricalFast::NAME,
                    p,
                )?;
                boxed(Ok(equal_area_cylindrical_fast::EqualAreaCylindricalFast::new()))
            },
        ).with(EQUAL_AREA),
        plain(
            "equal-area-octahedral",
            "uniform (u,v) through Clarberg's equal-area octahedral map (pbrt-v4); pdf 1/(4 pi)",
            |p| {
                axis::no_params("equal-area-octahedral", p)?;
                boxed(Ok(ThroughMap::equal_area_octahedral()))
            },
        ).with(EQUAL_AREA),
        plain(
            "cube-rejection",
            "point in [-1,1]^3 kept inside the unit ball, normalized; 6/pi trials, 18/pi uniforms",
            |p| boxed(CubeRejection::new(p)),
        ).with(SamplerFacts {
            rejection: Some(Rejection {
                trials_in: TrialDomain::Cube,
                acceptance: CubeRejection::ACCEPTANCE,
            }),
            ..SamplerFacts::default()
        }),
        plain(
            "marsaglia",
            "Marsaglia 1972: a point in the unit disk lifted to the sphere; 8/pi uniforms",
            |p| boxed(Marsaglia::new(p)),
        ).with(SamplerFacts {
            rejection: Some(Rejection {
                trials_in: TrialDomain::Square,
                acceptance: Marsaglia::ACCEPTANCE,
            }),
            ..SamplerFacts::default()
        }),
        plain(
            "gaussian",
            "three standard normals (rand_distr ziggurat), normalized (Muller 1959)",
            |p| boxed(Gaussian::new(p)),
        ).with(SamplerFacts {
            paired_streams: true,
            ..SamplerFacts::default()
        }),
        plain(
            "rand-distr-unit-sphere",
            "rand_distr::UnitSphere (Marsaglia 1972), a peer",
            |p| boxed(RandDistrUnitSphere::new(p)),
        ),
        needing(
            "cone-naive",
            "uniform cap, cos theta = (1-u) + u cos theta_max (pbrt's form; collapses in f32 below 2.4e-4 rad)",
            Param::ThetaMax,
            LISTING_THETA_MAX,
            |p| boxed(ConeNaive::new(p)),
        ).with(SamplerFacts {
            sweep: SweepRole::Shown {
                f32_collapse_below: ConeNaive::F32_COLLAPSE_BELOW,
            },
            cone_table: true,
            ..SamplerFacts::default()
        }),
        needing(
            "cone-versine",
            "uniform cap, h = u 2 sin^2(theta_max/2), cos = 1-h, sin = sqrt(h(2-h)) (stable)",
            Param::ThetaMax,
            LISTING_THETA_MAX,
            |p| boxed(ConeVersine::new(p)),
        ).with(SamplerFacts {
            cone_table: true,
            ..SamplerFacts::default()
        }),
        plain(
            "hemisphere",
            "uniform hemisphere about the axis, cos theta = 1 - u; pdf 1/(2 pi)",
            |p| boxed(Hemisphere::new(p)),
        ),
        plain(
            "cosine-hemisphere",
            "cosine-weighted hemisphere, Malley's method on the Shirley-Chiu concentric disk",
            |p| boxed(CosineHemisphere::new(p)),
        ),
        needing(
            VmfStable::NAME,
            "von Mises-Fisher lobe, h = -log1p(xi expm1(-2 kappa)) / kappa (Jakob 2012, stable)",
            Param::Kappa,
            LISTING_KAPPA,
            |p| boxed(VmfStable::new(p)),
        ),
        needing(
            VmfNaive::NAME,
            "von Mises-Fisher lobe, cos = 1 + ln(xi + (1-xi) e^{-2 kappa}) / kappa (textbook; collapses in f32 for kappa above ~1e7)",
            Param::Kappa,
            LISTING_KAPPA,
            |p| boxed(VmfNaive::new(p)),
        ).with(NAIVE_LOBE),
        needing(
            HgStable::NAME,
            "Henyey-Greenstein lobe, stable inverse in the versine; g < 0 drawn about the antipode",
            Param::G,
            LISTING_G,
            |p| boxed(HgStable::new(p)),
        ),
        needing(
            HgNaive::NAME,
            "Henyey-Greenstein lobe, cos = (1 + g^2 - ((1-g^2)/(1+g-2g xi))^2) / (2g) (textbook; cancels in f32 as g -> 0 and |g| -> 1)",
            Param::G,
            LISTING_G,
            |p| boxed(HgNaive::new(p)),
        ).with(NAIVE_LOBE),
        needing(
            GgxStable::NAME,
            "GGX normals D cos, tan^2 = alpha^2 xi/(1-xi), h = t^2/(1+t^2+sqrt(1+t^2)) (Walter 2007, stable)",
            Param::Alpha,
            LISTING_ALPHA,
            |p| boxed(GgxStable::new(p)),
        ),
        needing(
            GgxNaive::NAME,
            "GGX normals D cos, cos = 1/sqrt(1 + alpha^2 xi/(1-xi)) (textbook; collapses in f32 below alpha ~3e-4)",
            Param::Alpha,
            LISTING_ALPHA,
            |p| boxed(GgxNaive::new(p)),
        ).with(NAIVE_LOBE),
        needing(
            GgxVisible::NAME,
            "GGX normals visible from wi at theta_i: c uniform on the cap z > -wi_s.z, h = unstretch(c + wi_s) (Dupuy and Benyoub 2023)",
            Param::Alpha,
            LISTING_ALPHA,
            |p| boxed(GgxVisible::new(p)),
        ).and(Param::ThetaI, LISTING_THETA_I),
        needing(
            GgxVisibleHeitz::NAME,
            "GGX normals visible from wi at theta_i: disk warp in a basis about the stretched wi, unstretched (Heitz 2018)",
            Param::Alpha,
            LISTING_ALPHA,
            |p| boxed(GgxVisibleHeitz::new(p)),
        ).and(Param::ThetaI, LISTING_THETA_I)
        // Shown, not gated: its f32 lift sqrt(1 - t1^2 - t2^2) cancels at the disk's rim
        // (u0 -> 1), where `hatbox precision` finds angle errors over the bound (1.9e-5 rad
        // at u0 = 0.99987); it never collapses onto the axis, hence no collapse angle.
        .with(SamplerFacts {
            sweep: SweepRole::Shown {
                f32_collapse_below: 0.0,
            },
            ..SamplerFacts::default()
        }),
        needing(
            PhongStable::NAME,
            "Phong lobe (n+1)/(2 pi) cos^n, h = -expm1(log1p(-xi)/(n+1)) (stable)",
            Param::Exponent,
            LISTING_EXPONENT,
            |p| boxed(PhongStable::new(p)),
        ),
        needing(
            PhongNaive::NAME,
            "Phong lobe (n+1)/(2 pi) cos^n, cos = xi^{1/(n+1)} (textbook; collapses in f32 for n above ~1e7)",
            Param::Exponent,
            LISTING_EXPONENT,
            |p| boxed(PhongNaive::new(p)),
        ).with(NAIVE_LOBE),
        plain(
            "lat-long-naive",
            "defect: uniform (u,v) through lat-long (theta = pi v); pdf 1/(2 pi^2 sin theta)",
            |p| {
                axis::no_params("lat-long-naive", p)?;
                boxed(Ok(ThroughMap::lat_long_naive()))
            },
        ),
        plain(
            "mutant:cube-no-rejection",
            "defect: cube point normalized without the rejection step; pdf 1/(24 max|w_i|^3)",
            |p| boxed(CubeNoRejection::new(p)),
        ),
        plain(
            "mutant:hemisphere-only",
            "defect: z = v instead of 2v - 1; only the upper hemisphere",
            |p| boxed(HemisphereOnly::new(p)),
        ),
        plain(
            "mutant:phi-short",
            "defect: phi range short by 1%; a 3.6-degree wedge is empty",
            |p| boxed(PhiShort::new(p)),
        ),
        plain(
            "mutant:pole-bias",
            "defect: v' = v^1.01 through the cylindrical map; slight south-pole bias",
            |p| boxed(PoleBias::new(p)),
        ),
        defaulting(
            ConeThetaUniform::NAME,
            "defect: cone with theta uniform instead of cos theta (default theta_max 0.5)",
            Param::ThetaMax,
            ConeThetaUniform::DEFAULT_THETA_MAX,
            |p| boxed(ConeThetaUniform::new(p)),
        ),
        defaulting(
            ConeNaiveF32::NAME,
            "defect: the naive cone formula in f32 (default theta_max 1e-4: collapses onto the axis)",
            Param::ThetaMax,
            ConeNaiveF32::DEFAULT_THETA_MAX,
            |p| boxed(ConeNaiveF32::new(p)),
        ),
        defaulting(
            VmfNaiveF32::NAME,
            "defect: the textbook vMF formula in f32 (default kappa 1e6: a few rings and the axis)",
            Param::Kappa,
            VmfNaiveF32::DEFAULT_KAPPA,
            |p| boxed(VmfNaiveF32::new(p)),
        ),
        defaulting(
            HgFlippedG::NAME,
            "defect: Henyey-Greenstein sampled with -g (default g 0.7: scatters backward)",
            Param::G,
            HgFlippedG::DEFAULT_G,
            |p| boxed(HgFlippedG::new(p)),
        ),
        defaulting(
            PhongOffByOne::NAME,
            "defect: Phong inverse with 1/n for 1/(n+1), samples exponent n-1 (default n 20)",
            Param::Exponent,
            PhongOffByOne::DEFAULT_EXPONENT,
            |p| boxed(PhongOffByOne::new(p)),
        ),
        defaulting(
            GgxAlphaSquared::NAME,
            "defect: GGX sampled with alpha^2 for alpha, the roughness mix-up (default alpha 0.3)",
            Param::Alpha,
            GgxAlphaSquared::DEFAULT_ALPHA,
            |p| boxed(GgxAlphaSquared::new(p)),
        ),
        defaulting(
            GgxVisibleNoG1::NAME,
            "defect: claims GGX visible normals, samples D cos (the visibility weight forgotten; default alpha 0.3, theta_i 1)",
            Param::Alpha,
            GgxVisibleNoG1::DEFAULT_ALPHA,
            |p| boxed(GgxVisibleNoG1::new(p)),
        ).and(Param::ThetaI, GgxVisibleNoG1::DEFAULT_THETA_I),
        plain(
            "mutant:non-unit",
            "defect: r = 1 - z^2 with the sqrt forgotten; non-unit outputs",
            |p| boxed(NonUnit::new(p)),
        ),
        plain(
            "mutant:shared-uniform",
            "defect: one uniform for both coordinates; samples on a spiral",
            |p| boxed(SharedUniform::new(p)),
        ),
        plain(
            OverlappingUniforms::NAME,
            "defect: uniforms read with stride 1; successive samples share one (only serial tests see it)",
            |p| boxed(OverlappingUniforms::new(p)),
        ),
    ]
}

/// For the batch samplers' tests: `fill_f64` and `fill_f32` give, for every length in
/// `lengths`, exactly the samples of repeated `sample_f64` and `sample_f32` calls and leave the
/// generator in the same state; and `baseline` (the portable body, beside the dispatched one)
/// fills the same f64 directions.
#[cfg(test)]
pub(crate) fn assert_batch_equals_single(
    s: &dyn Sampler,
    seed: u64,
    lengths: &[usize],
    baseline: impl Fn(&mut HatRng, &mut [Vec3<f64>]),
) {
    use rand::RngCore;
    for &n in lengths {
        let mut a = crate::rng::chunk_rng(seed, n as u64, 0);
        let mut b = a.clone();
        let mut c = a.clone();
        let mut out64 = vec![[0.0f64; 3]; n];
        s.fill_f64(&mut a, &mut out64);
        let mut base64 = vec![[0.0f64; 3]; n];
        baseline(&mut c, &mut base64);
        assert_eq!(out64, base64, "n = {n}: baseline body");
        let mut out32 = vec![[0.0f32; 3]; n];
        s.fill_f32(&mut a, &mut out32);
        for o in &out64 {
            assert_eq!(*o, s.sample_f64(&mut b), "n = {n}");
        }
        for o in &out32 {
            assert_eq!(*o, s.sample_f32(&mut b), "n = {n}");
        }
        assert_eq!(a.next_u64(), b.next_u64(), "n = {n}: same generator state");
    }
}

/// The catalog entry of `name`, if there is one.
pub fn entry(name: &str) -> Option<SamplerEntry> {
    catalog().into_iter().find(|e| e.name == name)
}

/// The facts of the sampler `name`; the defaults (no role) for a name not in the catalog.
pub fn facts(name: &str) -> SamplerFacts {
    entry(name).map_or_else(SamplerFacts::default, |e| e.facts)
}

/// The names of [`catalog`].
pub fn names() -> Vec<&'static str> {
    catalog().iter().map(|e| e.name).collect()
}

/// Builds a sampler by name; an unknown name is an error naming the nearest valid one.
pub fn build(name: &str, params: &SamplerParams) -> Result<Box<dyn Sampler>, HatboxError> {
    let cat = catalog();
    match cat.iter().find(|e| e.name == name) {
        Some(e) => (e.build)(params),
        None => Err(HatboxError::unknown_name("sampler", name, &names())),
    }
}
