//! The registry: every sampler hatbox knows, each a name, one line, the parameter it takes,
//! its facts and its constructor; and the lookups by name.

use super::*;

/// A registry entry: a name, one line of description, and a constructor.
pub struct SamplerEntry {
    /// The registry name (`"cone-versine"`, `"mutant:pole-bias"` ...).
    pub name: &'static str,
    /// One line for `hatbox list`: the method and its source.
    pub summary: &'static str,
    /// The scalar parameter it takes, if any; a sampler refuses every other one.
    pub param: Option<EntryParam>,
    /// What the checks and claims need to know of it beyond its pdf.
    pub facts: SamplerFacts,
    /// Builds the sampler from its parameters; refuses a parameter it does not take.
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
pub(crate) const LISTING_KAPPA: f64 = 30.0;
pub(crate) const LISTING_G: f64 = 0.9;
pub(crate) const LISTING_ALPHA: f64 = 0.3;
pub(crate) const LISTING_EXPONENT: f64 = 20.0;
/// The incident angle the catalog lists, sweeps, times and pins the samplers of GGX visible
/// normals at (with [`LISTING_ALPHA`]), radians.
pub(crate) const LISTING_THETA_I: f64 = 1.0;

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

/// The precision role of a sampler that loses digits in f32 near one edge of its inputs
/// without collapsing onto an axis: measured and shown, not gated, with no collapse angle.
const SHOWN_WITHOUT_COLLAPSE: SamplerFacts = SamplerFacts {
    equal_area: false,
    rejection: None,
    paired_streams: false,
    sweep: SweepRole::Shown {
        f32_collapse_below: 0.0,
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

/// Every sampler hatbox knows, correct ones first, then the known defects; `hatbox list`
/// shows them in this order.
pub fn catalog() -> Vec<SamplerEntry> {
    [
        uniform_sphere(),
        caps_and_hemispheres(),
        scattering_lobes(),
        microfacet_and_phong_lobes(),
        map_and_cube_defects(),
        parameter_defects(),
        output_and_stream_defects(),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// The correct samplers of the uniform sphere: through the equal-area maps, by rejection,
/// by normalized Gaussians, and a peer from rand_distr.
fn uniform_sphere() -> Vec<SamplerEntry> {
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
    ]
}

/// The correct samplers of a cap, a hemisphere and the cosine-weighted hemisphere.
fn caps_and_hemispheres() -> Vec<SamplerEntry> {
    vec![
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
    ]
}

/// The von Mises-Fisher and Henyey-Greenstein lobes, each in a stable form and the textbook
/// (naive) one.
fn scattering_lobes() -> Vec<SamplerEntry> {
    vec![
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
    ]
}

/// The GGX lobes (normals in a stable and the textbook form, visible normals, reflected
/// directions) and the Phong lobe in a stable and the textbook form.
fn microfacet_and_phong_lobes() -> Vec<SamplerEntry> {
    vec![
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
            GgxReflected::NAME,
            "the direction GGX reflects: wi = 2 (wo . h) h - wo for h visible from wo at theta_i; pdf D_wo(h) / (4 |wo . h|)",
            Param::Alpha,
            LISTING_ALPHA,
            |p| boxed(GgxReflected::new(p)),
        ).and(Param::ThetaI, LISTING_THETA_I)
        // Shown, not gated: at the far edge of the visible cap (u0 -> 1, u1 = 1/2) the point
        // c + wi_s tends to 0 and the normal h is ill-defined; the f32 reflection doubles the
        // normal's angle error there, and `hatbox precision` finds 5 of its 121 chosen inputs
        // over the bound (up to 9e-2 rad at u0 = 1 - 2^-23). It never collapses onto an axis.
        .with(SHOWN_WITHOUT_COLLAPSE),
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
        .with(SHOWN_WITHOUT_COLLAPSE),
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
    ]
}

/// Known defects of the uniform sphere through a map or a cube: the wrong map, the missing
/// rejection, a lost hemisphere or wedge, a bias toward a pole.
fn map_and_cube_defects() -> Vec<SamplerEntry> {
    use mutants::*;
    vec![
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
    ]
}

/// Known defects of a cap or a lobe, each taking its parameter with a default at which the
/// defect shows: the wrong variable, the wrong precision, the wrong parameter.
fn parameter_defects() -> Vec<SamplerEntry> {
    use mutants::*;
    vec![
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
    ]
}

/// Known defects of the outputs and of the stream: non-unit vectors, uniforms shared or
/// reused between coordinates and samples.
fn output_and_stream_defects() -> Vec<SamplerEntry> {
    use mutants::*;
    vec![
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
