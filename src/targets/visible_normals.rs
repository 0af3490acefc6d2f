//! GGX visible normals: the distribution of the microfacet normals a ray from `wi` sees
//! (Heitz, "Sampling the GGX distribution of visible normals", JCGT 7(4), 2018, eq. 1; Heitz,
//! "Understanding the masking-shadowing function in microfacet-based BRDFs", JCGT 3(2), 2014):
//!
//! `D_wi(h) = G1(wi) max(0, wi . h) D(h) / cos theta_i`, on the hemisphere about the normal,
//! with `D` the Trowbridge-Reitz distribution ([`TrowbridgeReitz::distribution_versine`]) and
//! Smith's masking `G1(wi) = 2 / (1 + sqrt(1 + alpha^2 tan^2 theta_i))`. It integrates to 1
//! exactly because Smith's `G1` is the normalization of the projected area (Heitz 2014, eq. 9),
//! which the check measures as the pdf's integral.
//!
//! It is not symmetric about the normal (its mass leans toward `wi`), so it is a [`Density`]
//! given by its pdf: tested on fitted rings about the normal and lat-long cells by 2-D
//! cubature, without a probability integral transform.

use super::lobes::TrowbridgeReitz;
use super::{Density, Target, Z_AXIS};
use crate::error::HatboxError;
use crate::geometry::{dot, Vec3};
use crate::stats::partitions::versine_about_z;

/// The density of GGX visible normals for roughness `alpha` and the incident direction at
/// polar angle `theta_i` (radians, in [0, pi/2)) in the xz-plane, normal +z.
pub fn ggx_visible_normals(alpha: f64, theta_i: f64) -> Result<Target, HatboxError> {
    let tr = TrowbridgeReitz::new(alpha)?;
    if !(0.0..std::f64::consts::FRAC_PI_2).contains(&theta_i) {
        return Err(HatboxError::Invalid(format!(
            "ggx-visible: theta_i = {theta_i:e} is outside its range [0, pi/2) (radians from the normal)"
        )));
    }
    let (s, c) = theta_i.sin_cos();
    let wi: Vec3<f64> = [s, 0.0, c];
    let tan2 = (s / c) * (s / c);
    let g1 = 2.0 / (1.0 + (1.0 + alpha * alpha * tan2).sqrt());
    let name = format!("ggx-visible:{alpha}:{theta_i}");
    let pdf = move |h: Vec3<f64>| {
        if h[2] <= 0.0 {
            return 0.0;
        }
        g1 * dot(wi, h).max(0.0) * tr.distribution_versine(versine_about_z(h)) / c
    };
    // wi . h = 0 is the circle cos(phi) = -cot(theta_i) cot(theta) of the hemisphere, met from
    // theta = pi/2 - theta_i (versine 1 - sin theta_i) to the horizon: there the pdf has a kink.
    let azimuths = move |h: f64| -> Vec<f64> {
        let (ct, st) = (1.0 - h, (h * (2.0 - h)).max(0.0).sqrt());
        if s == 0.0 || st == 0.0 {
            return Vec::new();
        }
        let x = -c * ct / (s * st);
        if x.abs() > 1.0 {
            return Vec::new();
        }
        let phi = x.acos();
        vec![phi, std::f64::consts::TAU - phi]
    };
    let density = Density::new(name, pdf)
        .support_versine(1.0)
        .versine_breaks(if s > 0.0 { vec![1.0 - s] } else { Vec::new() })
        .azimuth_breaks(azimuths);
    Ok(Target::density(Z_AXIS, density))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_normals_integrate_to_one_for_every_incidence() {
        for (alpha, theta) in [(0.3, 0.0), (0.3, 1.2), (0.05, 0.7), (1.0, 1.5)] {
            let Target::Density { density, .. } = ggx_visible_normals(alpha, theta).unwrap() else {
                unreachable!()
            };
            let (i, _) =
                crate::stats::density_cells::density_integral_and_rings(&density, 2).unwrap();
            assert!(
                (i.value - 1.0).abs() < 1e-9,
                "alpha {alpha}, theta {theta}: {i:?}"
            );
        }
        assert!(ggx_visible_normals(0.3, 1.6).is_err());
        assert!(ggx_visible_normals(0.0, 0.5).is_err());
    }
}
