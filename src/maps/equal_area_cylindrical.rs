//! The equal-area cylindrical map: longitude to u, height to v.
//!
//! `u = phi / (2 pi)`, `v = (z + 1) / 2`, z up; forward `z = 2v - 1`,
//! `(x, y) = r (cos 2 pi u, sin 2 pi u)` with `r = sqrt(1 - z^2)`.
//!
//! Archimedes' hat-box theorem (On the Sphere and Cylinder, I.42-43): the lateral area of a
//! zone of the sphere equals that of the circumscribed cylinder between the same planes, so
//! the map is Lambert's cylindrical equal-area projection (1772). Area element
//! `|dF/du x dF/dv| = 2 pi * 2 = 4 pi`, constant on the whole square, so uniform (u, v) is
//! uniform on the sphere and `pdf_dir = pdf_uv / (4 pi)`.
//!
//! `r` is computed as `2 sqrt(v (1 - v))`, algebraically `sqrt(1 - z^2)`, because `1 - z*z`
//! cancels near the poles while `v` and `1 - v` are exact or nearly so there.

use super::{clamp_unit, impl_sphere_map, wrap_unit};
use crate::geometry::Vec3;
use crate::real::Real;

/// The note's map (Lambert cylindrical equal-area), `u = phi / 2 pi`, `v = (z + 1) / 2`.
#[derive(Clone, Copy, Debug, Default)]
pub struct EqualAreaCylindrical;

impl EqualAreaCylindrical {
    /// Square to sphere: `z = 2v - 1`, `phi = 2 pi u`, `r = 2 sqrt(v (1 - v))`.
    #[inline(always)]
    pub fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        let two = F::lit(2.0);
        let z = two * v - F::one();
        let r = two * (v * (F::one() - v)).max(F::zero()).sqrt();
        let (s, c) = (F::TAU() * u).sin_cos();
        [r * c, r * s, z]
    }

    /// Sphere to square: `u = atan2(y, x) / 2 pi` wrapped into [0, 1), `v = (z + 1) / 2`
    /// clamped into [0, 1). The poles (x = y = 0) get u = 0.
    #[inline(always)]
    pub fn inverse<F: Real>(omega: Vec3<F>) -> [F; 2] {
        let u = wrap_unit(omega[1].atan2(omega[0]) / F::TAU());
        let v = clamp_unit((omega[2] + F::one()) / F::lit(2.0));
        [u, v]
    }

    /// `4 pi` everywhere.
    #[inline]
    pub fn area_element(_u: f64, _v: f64) -> f64 {
        4.0 * std::f64::consts::PI
    }

    /// `(2 pi / W) (z(v1) - z(v0))`: the zone between two heights has area 2 pi times its
    /// height (hat-box theorem), and the texel is a 1/W sector of it.
    pub fn texel_solid_angle(w: usize, h: usize, _i: usize, j: usize) -> f64 {
        let z = |v: f64| 2.0 * v - 1.0;
        let (v0, v1) = (j as f64 / h as f64, (j + 1) as f64 / h as f64);
        std::f64::consts::TAU / w as f64 * (z(v1) - z(v0))
    }
}

impl_sphere_map!(
    EqualAreaCylindrical,
    "equal-area-cylindrical",
    "u = phi/2pi, v = (z+1)/2; Lambert cylindrical equal-area (Archimedes' hat-box theorem); area element 4 pi",
    equal_area = true,
    aspect = 2,
    facts = crate::maps::MapFacts {
        smoothness: crate::maps::Smoothness::Cylindrical,
        texel_ratios: &[],
    }
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::norm;

    #[test]
    fn poles_and_seam() {
        assert_eq!(EqualAreaCylindrical::forward(0.0f64, 0.0), [0.0, 0.0, -1.0]);
        let top = EqualAreaCylindrical::inverse([0.0f64, 0.0, 1.0]);
        assert!(top[1] < 1.0 && top[1] > 0.999_999);
        // Just below the seam, on the negative-y side: atan2 gives -0 or a tiny negative
        // number whose wrap rounds to exactly 1 in f32; it must come back as 0.
        let [u, _] = EqualAreaCylindrical::inverse([1.0f32, -1e-30, 0.0]);
        assert!((0.0..1.0).contains(&u), "u = {u}");
    }

    #[test]
    fn round_trip_and_unit_norm() {
        for &(u, v) in &[(0.1f64, 0.2f64), (0.9, 0.999), (0.5, 0.5), (0.0, 1e-12)] {
            let d = EqualAreaCylindrical::forward(u, v);
            assert!((norm(d) - 1.0).abs() < 1e-15);
            let [u2, v2] = EqualAreaCylindrical::inverse(d);
            assert!(
                (u2 - u).abs() < 1e-12 && (v2 - v).abs() < 1e-15,
                "{u},{v} -> {u2},{v2}"
            );
        }
    }

    #[test]
    fn texels_are_equal() {
        let a = EqualAreaCylindrical::texel_solid_angle(512, 256, 3, 0);
        let b = EqualAreaCylindrical::texel_solid_angle(512, 256, 3, 128);
        assert!((a / b - 1.0).abs() < 1e-12);
        assert!((a * 512.0 * 256.0 / (4.0 * std::f64::consts::PI) - 1.0).abs() < 1e-12);
    }
}
