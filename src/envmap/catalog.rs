//! Names for `hatbox list` and suite files: the procedural scenes and the envmap samplers.

use super::parametrization::Parametrization;
use super::samplers::EnvSamplerKind;
use super::scenes::{LitTexelAt, Scene};
use crate::error::HatboxError;

/// Every scene by name, with one line saying what it is and what is known about it.
pub const SCENES: [(&str, &str); 10] = [
    ("constant", "L = 1; power 4 pi, irradiance pi at every normal"),
    ("gradient-sky", "L = 1 + 0.5 z; power 4 pi, E(n) = pi + (pi/3) n_z at every normal"),
    ("sun-and-sky", "gradient sky and a 0.53-degree sun at 1e6 times the sky's radiance; power and E(n) in closed form where the disk is off n's horizon"),
    ("lit-texel-seam", "one texel of radiance 1 just after the seam phi = 0, mid height; power = its solid angle"),
    ("lit-texel-pole", "one texel of radiance 1 in the first (polar) row; octahedral: the south-pole corner texel"),
    ("lit-texel-middle", "one texel of radiance 1 mid-map"),
    ("seam-cosine", "L = 1 + cos(phi), brightest across the seam; power 4 pi, E(+-z) = pi, horizontal E = pi + (pi^2/4) cos a"),
    ("polar-rows", "top and bottom rows of a 64-row lat-long grid at 4 and 0.25, the rest 1; closed forms at +-z and horizontal normals"),
    ("checkerboard", "8 x 4 cells in (phi, theta) of 1 and 0.1; closed forms at +-z and horizontal normals"),
    ("stiff-checkerboard", "the checkerboard with cells of 1 and 1e-12: texel values across a 1e12 range"),
];

/// The scene named `name`; lit-texel scenes are placed on the W x H grid of `param`.
pub(crate) fn scene_by_name(
    name: &str,
    param: Parametrization,
    w: usize,
    h: usize,
) -> Result<Scene, HatboxError> {
    Ok(match name {
        "constant" => Scene::Constant { radiance: 1.0 },
        "gradient-sky" => Scene::gradient_sky(),
        "sun-and-sky" => Scene::sun_and_sky(),
        "lit-texel-seam" => Scene::lit_texel(param, w, h, LitTexelAt::Seam),
        "lit-texel-pole" => Scene::lit_texel(param, w, h, LitTexelAt::PoleRow),
        "lit-texel-middle" => Scene::lit_texel(param, w, h, LitTexelAt::Middle),
        "seam-cosine" => Scene::SeamCosine,
        "polar-rows" => Scene::polar_rows(),
        "checkerboard" => Scene::checkerboard(),
        "stiff-checkerboard" => Scene::Checkerboard {
            cells_phi: 8,
            cells_theta: 4,
            bright: 1.0,
            dark: 1e-12,
        },
        _ => {
            let names: Vec<&str> = SCENES.iter().map(|s| s.0).collect();
            return Err(HatboxError::unknown_name("scene", name, &names));
        }
    })
}

/// Every envmap sampler: name, the map it needs, its defect if any, its warp cost.
pub fn samplers() -> Vec<(
    &'static str,
    Option<&'static str>,
    Option<&'static str>,
    &'static str,
)> {
    EnvSamplerKind::ALL
        .iter()
        .map(|k| {
            (
                k.name(),
                k.parametrization().map(|p| p.name()),
                k.defect(),
                k.warp_ops(),
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_scene_builds_and_typos_are_caught() {
        for (name, _) in SCENES {
            let s = scene_by_name(name, Parametrization::LatLong, 8, 4).unwrap();
            assert!(
                s.integral(super::super::scenes::Integral::TotalPower)
                    .unwrap()
                    > 0.0
            );
        }
        let e = scene_by_name("sun-and-skye", Parametrization::LatLong, 8, 4).unwrap_err();
        assert!(e.to_string().contains("sun-and-sky"));
    }
}
