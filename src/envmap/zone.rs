//! Closed forms on zone sectors `phi in [phi0, phi1]`, `z in [z0, z1]`.
//!
//! The solid-angle element is `dOmega = dphi dz` (Archimedes), so overlaps of zone sectors are
//! rectangles in (phi, z), and for a normal `n` whose clipped cosine `max(0, n . omega)`
//! separates in (phi, z), the integral over a sector has a closed form:
//! - `n = (0, 0, +-1)`: `n . omega = +-z`, so `(phi1 - phi0) int max(0, +-z) dz`;
//! - `n = (cos a, sin a, 0)`: `n . omega = sqrt(1 - z^2) cos(phi - a)`, whose sign is that of
//!   the cosine alone, so the integral is
//!   `[A(z)]_{z0}^{z1} [G(phi - a)]_{phi0}^{phi1}` with `A(z) = (z sqrt(1 - z^2) + asin z) / 2`
//!   and `G` the antiderivative of `max(0, cos t)`.
//!
//! Tilted normals do not separate; there the functions return `None` rather than a number.

use super::map::EnvMap;
use super::parametrization::ZoneSector;
use crate::geometry::Vec3;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Length of `[a0, a1] intersect [b0, b1]` (0 when disjoint).
#[inline]
pub fn overlap(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[1].min(b[1]) - a[0].max(b[0])).max(0.0)
}

/// Solid angle of the intersection of two zone sectors whose phi ranges lie in [0, 2 pi].
#[inline]
pub(crate) fn sector_overlap(a: &ZoneSector, b: &ZoneSector) -> f64 {
    overlap(a.phi, b.phi) * overlap(a.z, b.z)
}

/// The normals for which [`clipped_cosine`] has a closed form: `+-z` and horizontal ones.
pub(crate) fn is_separable_normal(n: Vec3<f64>) -> bool {
    n[2] == 0.0 || (n[0] == 0.0 && n[1] == 0.0)
}

/// `int_sector max(0, n . omega) dOmega` for a unit `n` that is `+-z` or horizontal.
pub(crate) fn clipped_cosine(s: &ZoneSector, n: Vec3<f64>) -> Option<f64> {
    let dphi = s.phi[1] - s.phi[0];
    let [z0, z1] = s.z;
    if n[0] == 0.0 && n[1] == 0.0 {
        let c = if n[2] > 0.0 {
            0.5 * (z1.max(0.0).powi(2) - z0.max(0.0).powi(2))
        } else {
            0.5 * (z0.min(0.0).powi(2) - z1.min(0.0).powi(2))
        };
        Some(dphi * c)
    } else if n[2] == 0.0 {
        let a = n[1].atan2(n[0]);
        let zpart = zone_weight(z1) - zone_weight(z0);
        let phipart =
            positive_cosine_integral(s.phi[1] - a) - positive_cosine_integral(s.phi[0] - a);
        Some(zpart * phipart)
    } else {
        None
    }
}

/// `A(z) = (z sqrt(1 - z^2) + asin z) / 2`, the antiderivative of `sqrt(1 - z^2)`.
fn zone_weight(z: f64) -> f64 {
    let z = z.clamp(-1.0, 1.0);
    0.5 * (z * ((1.0 - z) * (1.0 + z)).sqrt() + z.asin())
}

/// `G(t) = int_{-pi/2}^{t} max(0, cos s) ds`, continued periodically (2 per period).
fn positive_cosine_integral(t: f64) -> f64 {
    let m = ((t + FRAC_PI_2) / TAU).floor();
    let r = t - TAU * m;
    let within = if r <= FRAC_PI_2 { r.sin() + 1.0 } else { 2.0 };
    2.0 * m + within
}

/// The exact irradiance of a map with zone-sector texels (lat-long, cylindrical) looked up
/// piecewise-constantly: `sum_ij Y_ij int_texel max(0, n . omega) dOmega`, for `n = +-z` or
/// horizontal. `None` for the octahedral map or a tilted normal.
pub fn map_irradiance(map: &EnvMap, n: Vec3<f64>) -> Option<f64> {
    let p = map.parametrization();
    if !p.has_zone_sector_texels() || !is_separable_normal(n) {
        return None;
    }
    let (w, h) = (map.width(), map.height());
    let mut e = 0.0;
    for j in 0..h {
        let mut row = 0.0;
        for i in 0..w {
            let y = map.luminance(i, j);
            if y != 0.0 {
                let s = p.zone_sector(w, h, i, j)?;
                row += y * clipped_cosine(&s, n)?;
            }
        }
        e += row;
    }
    Some(e)
}

/// The full sphere as one sector.
pub(crate) const SPHERE: ZoneSector = ZoneSector {
    phi: [0.0, TAU],
    z: [-1.0, 1.0],
};

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn clipped_cosine_of_sphere_is_pi() {
        for n in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0],
            [0.6, -0.8, 0.0],
        ] {
            let e = clipped_cosine(&SPHERE, n).unwrap();
            assert!((e - PI).abs() < 1e-14, "{n:?}: {e}");
        }
        assert!(clipped_cosine(&SPHERE, [0.6, 0.0, 0.8]).is_none());
        // A polar cap of half-angle t about z, seen from x: t - sin t cos t.
        let t: f64 = 0.3;
        let cap = ZoneSector {
            phi: [0.0, TAU],
            z: [t.cos(), 1.0],
        };
        let e = clipped_cosine(&cap, [1.0, 0.0, 0.0]).unwrap();
        assert!((e - (t - t.sin() * t.cos())).abs() < 1e-15);
    }
}
