//! The directions GGX reflects: `wi = reflect(wo, h) = 2 (wo . h) h - wo` with `h` a visible
//! normal of `wo` ([`super::ggx_visible_normals`]), the sampling of every rough conductor in
//! pbrt-v4 and Mitsuba 3.
//!
//! The map `h -> wi` has the Jacobian `|d wi / d h| = 4 |wo . h|` (Walter, Marschner, Li and
//! Torrance, "Microfacet models for refraction through rough surfaces", EGSR 2007, eq. 14), so
//!
//! `p(wi) = D_wo(h) / (4 |wo . h|) = G1(wo) D(h) / (4 cos theta_o)`,  `h = normalize(wo + wi)`,
//!
//! on the cap `wi_z > -cos theta_o` where `h` is above the surface. A reflected direction's pdf
//! without the `1 / (4 |wo . h|)` is a common bug; `hatbox check` finds it in an N x 4 file
//! against this target, or against the reported pdfs alone (`--expect reported`).

use super::lobes::TrowbridgeReitz;
use super::{Density, Target, Z_AXIS};
use crate::error::HatboxError;
use crate::geometry::{normalize, Vec3};
use crate::stats::partitions::versine_about_z;

/// The density of the directions GGX of roughness `alpha` reflects from `wo` at polar angle
/// `theta_o` (radians, in [0, pi/2)) in the xz-plane, normal +z.
pub fn ggx_reflected(alpha: f64, theta_o: f64) -> Result<Target, HatboxError> {
    let tr = TrowbridgeReitz::new(alpha)?;
    if !(0.0..std::f64::consts::FRAC_PI_2).contains(&theta_o) {
        return Err(HatboxError::Invalid(format!(
            "ggx-reflected: theta_o = {theta_o:e} is outside its range [0, pi/2) (radians from the normal)"
        )));
    }
    let (s, c) = theta_o.sin_cos();
    let wo: Vec3<f64> = [s, 0.0, c];
    let tan2 = (s / c) * (s / c);
    let g1 = 2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt());
    let pdf = move |wi: Vec3<f64>| {
        let sum = [wo[0] + wi[0], wo[1] + wi[1], wo[2] + wi[2]];
        if sum[2] <= 0.0 {
            return 0.0;
        }
        let h = normalize(sum);
        g1 * tr.distribution_versine(versine_about_z(h)) / (4.0 * c)
    };
    let density =
        Density::new(format!("ggx-reflected:{alpha}:{theta_o}"), pdf).support_versine(1.0 + c);
    Ok(Target::density(Z_AXIS, density))
}
