//! What pbrt-v4's lights, materials and media need sampled, at the scene's parameters.
//!
//! - `LightSource "infinite"` with `"string filename"`: the image, in pbrt-v4's equal-area
//!   octahedral square (`ImageInfiniteLight`, src/pbrt/lights.cpp); `"spot"`: the cone of
//!   `coneangle` degrees (default 30; `SpotLight::Create`).
//! - Materials `conductor`, `dielectric`, `coateddiffuse` (`roughness`, or `uroughness` /
//!   `vroughness`, default 0) and `coatedconductor` (`interface.` and `conductor.` prefixed):
//!   GGX at alpha = sqrt(roughness) unless `"bool remaproughness" false` — pbrt-v4's
//!   `TrowbridgeReitzDistribution::RoughnessToAlpha` is the square root (src/pbrt/util/
//!   scattering.h); an alpha below 1e-3 is sampled as a perfect specular
//!   (`EffectivelySmooth`), so it is not a GGX lobe. `diffuse`, `diffusetransmission` and
//!   `coateddiffuse`'s base: the cosine hemisphere. `mix`: the needs of its two materials.
//! - Media (`MakeNamedMedium`, any type) with `"float g"` (default 0): Henyey-Greenstein.

use super::pbrt_params::Params;
use super::{Need, NeedKind, NotTested, SceneFacts, Source};
use crate::error::HatboxError;
use std::collections::BTreeMap;
use std::path::Path;

/// pbrt-v4's material types (src/pbrt/materials.cpp, `Material::Create`).
pub const MATERIALS: [&str; 12] = [
    "coateddiffuse",
    "coatedconductor",
    "conductor",
    "dielectric",
    "diffuse",
    "diffusetransmission",
    "hair",
    "interface",
    "measured",
    "mix",
    "subsurface",
    "thindielectric",
];

/// pbrt-v4's light types (src/pbrt/lights.cpp, `Light::Create`).
pub const LIGHTS: [&str; 6] = [
    "distant",
    "goniometric",
    "infinite",
    "point",
    "projection",
    "spot",
];

/// The smallest GGX alpha pbrt-v4 samples as a lobe (`EffectivelySmooth`: below it, specular).
pub const SMOOTH_ALPHA: f64 = 1e-3;

/// What one material (or medium) needs, recorded once a shape uses it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialNeeds {
    /// Needs, each citing the parameter or directive that makes it.
    pub needs: Vec<Need>,
    /// Parts not tested.
    pub skips: Vec<NotTested>,
}

impl MaterialNeeds {
    /// Adds these needs and skips to the scene's.
    pub fn record(&self, facts: &mut SceneFacts) {
        facts.needs.extend(self.needs.iter().cloned());
        facts.not_tested.extend(self.skips.iter().cloned());
    }

    fn need(&mut self, kind: NeedKind, at: &Source) {
        self.needs.push(Need {
            kind,
            source: at.clone(),
        });
    }

    fn skip(&mut self, construct: String, reason: impl Into<String>, at: &Source) {
        self.skips.push(NotTested {
            construct,
            reason: reason.into(),
            source: at.clone(),
        });
    }
}

/// The needs of a material of type `ty` (declared at `at`) with parameters `p`; `named` holds
/// the materials made so far, for `mix`.
pub fn material_needs(
    ty: &str,
    p: &Params,
    at: &Source,
    named: &BTreeMap<String, MaterialNeeds>,
) -> Result<MaterialNeeds, HatboxError> {
    let mut m = MaterialNeeds::default();
    match ty {
        "diffuse" | "diffusetransmission" => m.need(NeedKind::Diffuse, at),
        "conductor" | "dielectric" => ggx(&mut m, ty, p, "", at)?,
        "coateddiffuse" => {
            ggx(&mut m, ty, p, "", at)?;
            m.need(NeedKind::Diffuse, at);
        }
        "coatedconductor" => {
            ggx(&mut m, ty, p, "interface.", at)?;
            ggx(&mut m, ty, p, "conductor.", at)?;
        }
        "mix" => {
            let names: Vec<String> = p
                .get("materials")
                .map(|q| {
                    q.values
                        .iter()
                        .filter_map(|v| match v {
                            super::pbrt_params::Value::Str(s) => Some(s.clone()),
                            _ => None,
                        })
                        .collect()
                })
                .unwrap_or_default();
            for n in &names {
                let inner = named.get(n).ok_or_else(|| {
                    at.error(format!(
                        "mix: no material named \"{n}\" is made before this"
                    ))
                })?;
                m.needs.extend(inner.needs.iter().cloned());
                m.skips.extend(inner.skips.iter().cloned());
            }
        }
        "thindielectric" => m.skip(
            format!("Material \"{ty}\""),
            "a thin dielectric is specular: it samples no lobe",
            at,
        ),
        "hair" | "measured" | "subsurface" | "interface" => m.skip(
            format!("Material \"{ty}\""),
            "hatbox has no sampler of this material's lobes",
            at,
        ),
        _ => {
            return Err(at.error(format!(
                "unknown material type '{ty}'{}; valid: {}",
                hint(ty, &MATERIALS),
                MATERIALS.join(", ")
            )))
        }
    }
    Ok(m)
}

/// The GGX need of `prefix`roughness (or its u/v pair).
fn ggx(
    m: &mut MaterialNeeds,
    ty: &str,
    p: &Params,
    prefix: &str,
    at: &Source,
) -> Result<(), HatboxError> {
    let name = |n: &str| format!("{prefix}{n}");
    let construct = format!("Material \"{ty}\" {prefix}roughness");
    for n in ["roughness", "uroughness", "vroughness"] {
        if let Some(q) = p.get(&name(n)) {
            if q.ty == "texture" {
                m.skip(
                    construct.clone(),
                    "the roughness is a texture: the planner tests numbers only",
                    &q.source,
                );
                return Ok(());
            }
        }
    }
    let rough = p.float(&name("roughness"))?;
    let u = p.float(&name("uroughness"))?.or_else(|| rough.clone());
    let v = p.float(&name("vroughness"))?.or_else(|| rough.clone());
    let cite = u
        .as_ref()
        .or(v.as_ref())
        .map_or_else(|| at.clone(), |(_, s)| s.clone());
    let (ru, rv) = (u.map_or(0.0, |x| x.0), v.map_or(0.0, |x| x.0));
    let remap = p.bool("remaproughness")?.unwrap_or(true);
    let alpha = |r: f64| if remap { r.max(0.0).sqrt() } else { r };
    let (au, av) = (alpha(ru), alpha(rv));
    if au != av {
        m.skip(
            construct,
            format!("anisotropic GGX (alpha_x = {au}, alpha_y = {av}): hatbox's GGX samplers are isotropic"),
            &cite,
        );
    } else if au < SMOOTH_ALPHA {
        m.skip(
            construct,
            format!("alpha = {au} < {SMOOTH_ALPHA}: pbrt-v4 samples it as a perfect specular, not a GGX lobe"),
            &cite,
        );
    } else if au > 100.0 {
        m.skip(
            construct,
            format!("alpha = {au} > 100, beyond the GGX samplers' range"),
            &cite,
        );
    } else {
        m.need(NeedKind::Ggx { alpha: au }, &cite);
    }
    Ok(())
}

/// The needs of a `MakeNamedMedium` at `at`: Henyey-Greenstein at its `g` (default 0).
pub fn medium_needs(p: &Params, at: &Source) -> Result<MaterialNeeds, HatboxError> {
    let mut m = MaterialNeeds::default();
    let (g, cite) = p.float("g")?.unwrap_or((0.0, at.clone()));
    if g.abs() < 1.0 {
        m.need(NeedKind::HenyeyGreenstein { g }, &cite);
    } else {
        m.skip(
            "MakeNamedMedium g".into(),
            format!("g = {g} is outside (-1, 1)"),
            &cite,
        );
    }
    Ok(m)
}

/// Records the needs of `LightSource "ty"` (its type at `at`) in `facts`; `file` is the file it
/// is in, against whose directory an image name resolves.
pub fn light_needs(
    ty: &str,
    p: &Params,
    at: &Source,
    file: &Path,
    facts: &mut SceneFacts,
) -> Result<(), HatboxError> {
    let construct = format!("LightSource \"{ty}\"");
    match ty {
        "infinite" => match p.string("filename")? {
            Some((name, s)) if p.get("portal").is_none() => facts.need(
                NeedKind::Envmap {
                    image: super::pbrt::resolve(file, &name),
                    layout: super::ImageLayout::EqualAreaOctahedral,
                },
                &s,
            ),
            Some((_, s)) => facts.skip(
                construct,
                "a portal infinite light samples through its portal's window, which is not tested",
                &s,
            ),
            None => facts.skip(
                construct,
                "no image: a uniform infinite light samples the whole sphere uniformly, which is not tested here",
                at,
            ),
        },
        "spot" => {
            let (deg, s) = p.float("coneangle")?.unwrap_or((30.0, at.clone()));
            let theta_max = deg.to_radians();
            if theta_max > 0.0 && theta_max <= std::f64::consts::PI {
                facts.need(NeedKind::Spot { theta_max }, &s);
            } else {
                facts.skip(construct, format!("coneangle {deg} is not in (0, 180] degrees"), &s);
            }
        }
        "point" | "distant" | "goniometric" | "projection" => facts.skip(
            construct,
            "a delta light: sampling it draws no direction from a distribution",
            at,
        ),
        _ => {
            return Err(at.error(format!(
                "unknown light type '{ty}'{}; valid: {}",
                hint(ty, &LIGHTS),
                LIGHTS.join(", ")
            )))
        }
    }
    Ok(())
}

fn hint(given: &str, valid: &[&str]) -> String {
    crate::error::nearest_name(given, valid)
        .map(|n| format!(" (did you mean '{n}'?)"))
        .unwrap_or_default()
}
