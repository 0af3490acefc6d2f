//! The latitude-longitude (equirectangular) map, `theta = pi v`, `phi = 2 pi u`.
//!
//! Forward `(sin theta cos phi, sin theta sin phi, cos theta)`; v = 0 is the north pole
//! (z = 1), as in most environment-map files. Not equal-area: its area element is
//! `|dF/du x dF/dv| = (2 pi)(pi) sin theta = 2 pi^2 sin(pi v)`, so uniform (u, v) has density
//! `1 / (2 pi^2 sin theta)` on the sphere and piles up at the poles (CLAIMS.md, C4). The
//! texel solid angle is `(2 pi / W)(cos theta_j - cos theta_{j+1})`.

use super::{clamp_unit, impl_sphere_map, wrap_unit};
use crate::geometry::Vec3;
use crate::real::Real;

/// The equirectangular map, `theta = pi v`, `phi = 2 pi u`.
#[derive(Clone, Copy, Debug, Default)]
pub struct LatLong;

impl LatLong {
    /// `(sin theta cos phi, sin theta sin phi, cos theta)` with `theta = pi v`, `phi = 2 pi u`.
    #[inline(always)]
    pub fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        let (st, ct) = (F::PI() * v).sin_cos();
        let (sp, cp) = (F::TAU() * u).sin_cos();
        [st * cp, st * sp, ct]
    }

    /// `theta = atan2(sqrt(x^2 + y^2), z)` (accurate at both poles, unlike `acos z`),
    /// `v = theta / pi` clamped into [0, 1); `u` as for the cylindrical map.
    #[inline(always)]
    pub fn inverse<F: Real>(omega: Vec3<F>) -> [F; 2] {
        let rho = omega[0].hypot(omega[1]);
        let theta = rho.atan2(omega[2]);
        let u = wrap_unit(omega[1].atan2(omega[0]) / F::TAU());
        [u, clamp_unit(theta / F::PI())]
    }

    /// `2 pi^2 sin(pi v)`.
    #[inline]
    pub fn area_element(_u: f64, v: f64) -> f64 {
        use std::f64::consts::PI;
        2.0 * PI * PI * (PI * v).sin()
    }

    /// `(2 pi / W)(cos theta_0 - cos theta_1)`, evaluated as
    /// `2 sin((theta_0 + theta_1) / 2) sin((theta_1 - theta_0) / 2)` so that the thin polar
    /// rows do not cancel.
    pub fn texel_solid_angle(w: usize, h: usize, _i: usize, j: usize) -> f64 {
        use std::f64::consts::{PI, TAU};
        let t0 = PI * j as f64 / h as f64;
        let t1 = PI * (j + 1) as f64 / h as f64;
        TAU / w as f64 * 2.0 * (0.5 * (t0 + t1)).sin() * (0.5 * (t1 - t0)).sin()
    }
}

impl_sphere_map!(
    LatLong,
    "lat-long",
    "theta = pi v, phi = 2 pi u (equirectangular); area element 2 pi^2 sin(theta), not equal-area",
    equal_area = false,
    aspect = 2,
    facts = crate::maps::MapFacts {
        smoothness: crate::maps::Smoothness::Entire,
        texel_ratios: &LatLong::TEXEL_RATIOS,
    }
);

impl LatLong {
    /// CLAIMS.md C2: the largest over the smallest texel solid angle, 163 at 512x256 and 1304
    /// at 4096x2048, quoted to 1e-3 relative. The exact values are
    /// `sin(pi (H/2 - 1/2) / H) / sin(pi / (2H))` by the product formula for a row's solid
    /// angle, `(2 pi / W) (cos theta_j - cos theta_{j+1})`.
    pub(crate) const TEXEL_RATIOS: [crate::maps::TexelRatio; 2] = [
        crate::maps::TexelRatio {
            grid: [512, 256],
            ratio: 162.97,
        },
        crate::maps::TexelRatio {
            grid: [4096, 2048],
            ratio: 1303.8,
        },
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texel_ratio_matches_claims() {
        let ratio = |w: usize, h: usize| {
            let a: Vec<f64> = (0..h)
                .map(|j| LatLong::texel_solid_angle(w, h, 0, j))
                .collect();
            let max = a.iter().cloned().fold(0.0, f64::max);
            let min = a.iter().cloned().fold(f64::INFINITY, f64::min);
            max / min
        };
        // CLAIMS.md, C2: 163 at 512x256, 1304 at 4096x2048 (see `TEXEL_RATIOS`).
        assert!((ratio(512, 256) / 162.97 - 1.0).abs() < 1e-3);
        assert!((ratio(4096, 2048) / 1303.8 - 1.0).abs() < 1e-3);
        for t in LatLong::TEXEL_RATIOS {
            assert!((ratio(t.grid[0], t.grid[1]) / t.ratio - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn round_trip() {
        for &(u, v) in &[(0.1f64, 0.2f64), (0.75, 0.999), (0.5, 0.5), (0.25, 1e-9)] {
            let [u2, v2] = LatLong::inverse(LatLong::forward(u, v));
            assert!(
                (u2 - u).abs() < 1e-9 && (v2 - v).abs() < 1e-15,
                "{u},{v} -> {u2},{v2}"
            );
        }
    }
}
