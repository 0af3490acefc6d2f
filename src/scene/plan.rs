//! The scene planner: a scene's needs ([`super::SceneFacts`]) become the checks of the
//! samplers they use, one check per distinct need, each citing every place that needs it.
//!
//! - An environment image: an `envmap` check of the image itself (scene `file:PATH`) in its
//!   layout; a missing or unreadable image is listed as not tested, naming the file.
//! - A sphere light of radius r: the cone it subtends from the nearest viewpoint (the camera
//!   or another shape's centre) at distance d, `theta_max = asin(r / d)` — the smallest cone
//!   the scene asks for, the stiff case of cone sampling (pbrt-v4 book, section 6.2.4,
//!   *Sampling spheres*: points outside the sphere sample its cone of directions uniformly).
//!   The cone sampler `cone-versine` in f32 and f64, by the scale-free tests (Sobolev, serial,
//!   KS, AD), since binned tests lose resolution in a tiny cone.
//! - A spot light: the cone at its half-angle, likewise.
//! - GGX at alpha: the `ggx` normals and the `ggx-visible` normals seen from
//!   [`VISIBLE_THETA_I`], f32 and f64, by the density family.
//! - Diffuse: `cosine-hemisphere`, f32 and f64.
//! - Henyey-Greenstein at g: `hg`, f32 and f64.

use super::{ImageLayout, NeedKind, NotTested, SceneFacts, Source};
use crate::envmap::Parametrization;
use crate::suite::Kind;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The incident angle (radians) from which the visible GGX normals are tested: a grazing
/// view, where the visible-normal distribution differs most from `D cos` (a scene file names
/// no viewing angle; ci.toml tests the same angle).
pub const VISIBLE_THETA_I: f64 = 1.2;

/// The smallest cone half-angle the cone samplers take (suites/README.md, `theta_max`).
pub const MIN_THETA_MAX: f64 = 1e-8;

/// One planned check.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneCheck {
    /// The suite kind.
    pub kind: Kind,
    /// What it tests: `envmap`, `cone`, `ggx`, `ggx-visible`, `cosine-hemisphere`, `hg`.
    pub family: String,
    /// The samplers (empty for an envmap check).
    pub samplers: Vec<String>,
    /// Sampler parameters by name (`theta_max`, `alpha`, `theta_i`, `g`), or for an envmap
    /// check none.
    pub params: BTreeMap<&'static str, f64>,
    /// An envmap check's image and the map it is in.
    pub image: Option<(PathBuf, Parametrization)>,
    /// Every construct that needs it, in file order.
    pub sources: Vec<Source>,
    /// How the parameters follow from the scene, one line.
    pub why: String,
}

impl SceneCheck {
    /// The float types it runs in: f64 only for environment maps (the envmap kind's), else
    /// both.
    pub fn precision(&self) -> &'static [&'static str] {
        match self.kind {
            Kind::Envmap => &["f64"],
            _ => &["f32", "f64"],
        }
    }

    /// The tests it runs, when not the kind's defaults.
    pub fn tests(&self) -> Option<&'static [&'static str]> {
        (self.family == "cone").then_some(&["sobolev", "serial", "ks", "ad"][..])
    }
}

/// A scene's plan: its checks and what it does not test.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScenePlan {
    /// The scene file.
    pub file: PathBuf,
    /// The checks, in the order their first need appears.
    pub checks: Vec<SceneCheck>,
    /// Constructs not tested, with the reason, in file order.
    pub not_tested: Vec<NotTested>,
}

/// Plans the checks `facts` need. An environment image is opened here, so that a missing or
/// unreadable one is listed as not tested instead of failing the run.
pub fn plan(facts: &SceneFacts) -> ScenePlan {
    let mut out = ScenePlan {
        file: facts.file.clone(),
        not_tested: facts.not_tested.clone(),
        ..ScenePlan::default()
    };
    for (i, need) in facts.needs.iter().enumerate() {
        let at = &need.source;
        let checks = match &need.kind {
            NeedKind::Envmap { image, layout } => envmap_check(image, *layout, at, &mut out),
            NeedKind::SphereLight { center, radius } => {
                sphere_cone(facts, i, *center, *radius, at, &mut out)
            }
            NeedKind::Spot { theta_max } => cone(*theta_max, format!("spot light, cone angle {:.6} rad", theta_max), at, &mut out),
            NeedKind::Ggx { alpha } => vec![
                sampler_check(Kind::Density, "ggx", "ggx", &[("alpha", *alpha)], format!("GGX normals at alpha = {alpha}")),
                sampler_check(
                    Kind::Density,
                    "ggx-visible",
                    "ggx-visible",
                    &[("alpha", *alpha), ("theta_i", VISIBLE_THETA_I)],
                    format!("GGX normals visible from theta_i = {VISIBLE_THETA_I} rad at alpha = {alpha}"),
                ),
            ],
            NeedKind::Diffuse => vec![sampler_check(
                Kind::Uniformity,
                "cosine-hemisphere",
                "cosine-hemisphere",
                &[],
                "a diffuse surface: cosine-weighted hemisphere".into(),
            )],
            NeedKind::HenyeyGreenstein { g } => vec![sampler_check(
                Kind::Density,
                "hg",
                "hg",
                &[("g", *g)],
                format!("a medium's Henyey-Greenstein phase function at g = {g}"),
            )],
        };
        for c in checks {
            merge(&mut out.checks, c, at);
        }
    }
    out.not_tested.sort_by(|a, b| a.source.cmp(&b.source));
    out
}

/// Adds `c` (needed at `at`), or `at` to the identical check already planned.
fn merge(checks: &mut Vec<SceneCheck>, c: SceneCheck, at: &Source) {
    let same = |o: &SceneCheck| {
        o.kind == c.kind
            && o.family == c.family
            && o.samplers == c.samplers
            && o.image == c.image
            && o.params.len() == c.params.len()
            && o.params
                .iter()
                .zip(&c.params)
                .all(|((ka, a), (kb, b))| ka == kb && a.to_bits() == b.to_bits())
    };
    match checks.iter_mut().find(|o| same(o)) {
        Some(o) => {
            if !o.sources.contains(at) {
                o.sources.push(at.clone());
            }
        }
        None => {
            let mut c = c;
            c.sources = vec![at.clone()];
            checks.push(c);
        }
    }
}

fn sampler_check(
    kind: Kind,
    family: &str,
    sampler: &str,
    params: &[(&'static str, f64)],
    why: String,
) -> SceneCheck {
    SceneCheck {
        kind,
        family: family.into(),
        samplers: vec![sampler.into()],
        params: params.iter().copied().collect(),
        image: None,
        sources: Vec::new(),
        why,
    }
}

fn envmap_check(
    image: &std::path::Path,
    layout: ImageLayout,
    at: &Source,
    out: &mut ScenePlan,
) -> Vec<SceneCheck> {
    let param = match layout {
        ImageLayout::EqualAreaOctahedral => Parametrization::EqualAreaOctahedral,
        ImageLayout::LatLong => Parametrization::LatLong,
    };
    let construct = format!("environment image {}", image.display());
    if !image.is_file() {
        out.not_tested.push(NotTested {
            construct,
            reason: format!("image missing: {} is not a file", image.display()),
            source: at.clone(),
        });
        return Vec::new();
    }
    let loaded = crate::envmap::io::load(image, Some(param)).and_then(|m| {
        m.validate()?;
        Ok(m)
    });
    match loaded {
        Ok(m) if m.total_power() > 0.0 => vec![SceneCheck {
            kind: Kind::Envmap,
            family: "envmap".into(),
            samplers: Vec::new(),
            params: BTreeMap::new(),
            image: Some((image.to_path_buf(), param)),
            sources: Vec::new(),
            why: format!(
                "the scene's own {}x{} image in the {} map",
                m.width(),
                m.height(),
                param.name()
            ),
        }],
        Ok(_) => {
            out.not_tested.push(NotTested {
                construct,
                reason: "the image is black everywhere: there is nothing to importance-sample"
                    .into(),
                source: at.clone(),
            });
            Vec::new()
        }
        Err(e) => {
            out.not_tested.push(NotTested {
                construct,
                reason: format!("image unreadable: {e}"),
                source: at.clone(),
            });
            Vec::new()
        }
    }
}

/// The cone a sphere light (need `index`) subtends from its nearest viewpoint.
fn sphere_cone(
    facts: &SceneFacts,
    index: usize,
    center: [f64; 3],
    radius: f64,
    at: &Source,
    out: &mut ScenePlan,
) -> Vec<SceneCheck> {
    let nearest = facts
        .viewpoints
        .iter()
        .filter(|v| v.light != Some(index))
        .map(|v| (super::transform::distance(v.point, center), v))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let construct = format!("sphere area light of radius {radius}");
    let Some((d, v)) = nearest else {
        out.not_tested.push(NotTested {
            construct,
            reason: "no camera or other shape to measure the subtended cone from".into(),
            source: at.clone(),
        });
        return Vec::new();
    };
    if d <= radius {
        out.not_tested.push(NotTested {
            construct,
            reason: format!(
                "the {} at {} is inside the sphere (distance {d} <= radius): it sees the whole sphere, not a cone",
                v.what,
                v.source.cite()
            ),
            source: at.clone(),
        });
        return Vec::new();
    }
    let theta_max = (radius / d).asin();
    let why = format!(
        "sphere light: theta_max = asin(r / d) = asin({radius} / {d:.6}) = {theta_max:.6e} rad, nearest viewpoint the {} at {}",
        v.what,
        v.source.cite()
    );
    cone(theta_max, why, at, out)
}

fn cone(theta_max: f64, why: String, at: &Source, out: &mut ScenePlan) -> Vec<SceneCheck> {
    if theta_max < MIN_THETA_MAX {
        out.not_tested.push(NotTested {
            construct: "cone".into(),
            reason: format!(
                "{why}: below {MIN_THETA_MAX} rad, the smallest cone the cone samplers take"
            ),
            source: at.clone(),
        });
        return Vec::new();
    }
    vec![sampler_check(
        Kind::Uniformity,
        "cone",
        "cone-versine",
        &[("theta_max", theta_max)],
        why,
    )]
}
