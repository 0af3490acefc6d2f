//! Shape distortion of a map's texels: equal area is not equal shape.
//!
//! A texel of a W x H map is, to first order, the parallelogram spanned by
//! `e_u = (dF/du) / W` and `e_v = (dF/dv) / H`. Its anisotropy is the ratio of the singular
//! values of `[e_u e_v]`, `sigma_max / sigma_min` (1 for a square texel). For the cylindrical
//! map `e_u` and `e_v` are orthogonal with lengths `2 pi sin(theta) / W` and
//! `2 / (H sin(theta))`, so the texel's aspect (width over height) is
//! `(pi H / W) sin^2(theta)` (CLAIMS.md, "Shape"): texels become slivers at the poles. The
//! equal-area octahedral map (Clarberg 2008) keeps the anisotropy bounded.
//!
//! Derivatives are central differences of the f64 forward map at texel centres, step 1e-6 of
//! the texel (relative error ~1e-10, far below the figures reported).

use crate::maps::SphereMap;

/// One map's texel shapes on a W x H grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Distortion {
    /// The map's name.
    pub map: String,
    /// Grid width W.
    pub width: usize,
    /// Grid height H.
    pub height: usize,
    /// Largest `sigma_max / sigma_min` over texel centres.
    pub max_anisotropy: f64,
    /// Where the largest anisotropy is, (u, v).
    pub max_at: [f64; 2],
    /// Its polar angle theta, radians from +z.
    pub max_at_theta: f64,
    /// Median over texels.
    pub median_anisotropy: f64,
    /// Fraction of texels whose anisotropy exceeds 2.
    pub fraction_above_2: f64,
    /// Fraction of texels whose anisotropy exceeds 4.
    pub fraction_above_4: f64,
}

/// `sigma_max / sigma_min` of the 3 x 2 matrix `[a b]`.
pub fn anisotropy(a: [f64; 3], b: [f64; 3]) -> f64 {
    let dot = |p: [f64; 3], q: [f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let (g11, g12, g22) = (dot(a, a), dot(a, b), dot(b, b));
    let mean = 0.5 * (g11 + g22);
    let det = (g11 * g22 - g12 * g12).max(0.0);
    let disc = (mean * mean - det).max(0.0).sqrt();
    let (hi, lo) = (mean + disc, det / (mean + disc));
    if lo > 0.0 {
        (hi / lo).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Texel shapes of `map` on a W x H grid (every texel centre).
pub fn texel_distortion(map: &dyn SphereMap, width: usize, height: usize) -> Distortion {
    let mut all = Vec::with_capacity(width * height);
    let mut worst = (0.0f64, [0.0; 2]);
    let (hu, hv) = (1e-6 / width as f64, 1e-6 / height as f64);
    for j in 0..height {
        for i in 0..width {
            let u = (i as f64 + 0.5) / width as f64;
            let v = (j as f64 + 0.5) / height as f64;
            let d = |a: [f64; 3], b: [f64; 3], h: f64, n: usize| {
                [0, 1, 2].map(|k| (a[k] - b[k]) / (2.0 * h) / n as f64)
            };
            let eu = d(
                map.forward_f64(u + hu, v),
                map.forward_f64(u - hu, v),
                hu,
                width,
            );
            let ev = d(
                map.forward_f64(u, v + hv),
                map.forward_f64(u, v - hv),
                hv,
                height,
            );
            let a = anisotropy(eu, ev);
            if a > worst.0 {
                worst = (a, [u, v]);
            }
            all.push(a);
        }
    }
    let n = all.len() as f64;
    let above = |t: f64| all.iter().filter(|&&a| a > t).count() as f64 / n;
    let (f2, f4) = (above(2.0), above(4.0));
    all.sort_by(f64::total_cmp);
    let omega = map.forward_f64(worst.1[0], worst.1[1]);
    Distortion {
        map: map.name().to_string(),
        width,
        height,
        max_anisotropy: worst.0,
        max_at: worst.1,
        max_at_theta: omega[2].clamp(-1.0, 1.0).acos(),
        median_anisotropy: all[all.len() / 2],
        fraction_above_2: f2,
        fraction_above_4: f4,
    }
}

/// The grid hatbox reports distortion on: 512 x 256 for the 2:1 maps, 512 x 512 for the
/// octahedral one (so texel counts are comparable up to the factor of 2 in the aspect).
pub fn default_grid(map: &dyn SphereMap) -> (usize, usize) {
    (512, 512 / map.aspect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::{EqualAreaCylindrical, EqualAreaOctahedral};
    use std::f64::consts::PI;

    #[test]
    fn cylindrical_texels_match_the_closed_form_aspect() {
        let (w, h) = (64usize, 32usize);
        let d = texel_distortion(&EqualAreaCylindrical, w, h);
        // The polar row's centre has v = 0.5 / H, z = 2v - 1, sin^2 theta = 1 - z^2.
        let z = 2.0 * (0.5 / h as f64) - 1.0;
        let aspect = PI * h as f64 / w as f64 * (1.0 - z * z);
        let expected = aspect.max(1.0 / aspect);
        assert!(
            (d.max_anisotropy / expected - 1.0).abs() < 1e-6,
            "{} vs {expected}",
            d.max_anisotropy
        );
    }

    #[test]
    fn octahedral_distortion_is_bounded() {
        let d = texel_distortion(&EqualAreaOctahedral, 128, 128);
        let c = texel_distortion(&EqualAreaCylindrical, 128, 64);
        assert!(d.max_anisotropy < 4.0, "{d:?}");
        // The cylindrical polar row: sin^2 theta ~ 2 / H, so with W = 2H the anisotropy is
        // about H / pi, growing without bound with resolution.
        assert!((c.max_anisotropy / (64.0 / PI) - 1.0).abs() < 0.01, "{c:?}");
    }

    #[test]
    fn a_square_is_isotropic() {
        assert!((anisotropy([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]) - 1.0).abs() < 1e-15);
        assert!((anisotropy([2.0, 0.0, 0.0], [0.0, 0.5, 0.0]) - 4.0).abs() < 1e-12);
    }
}
