//! The equal-area octahedral map (Clarberg 2008), as pbrt-v4 stores environment maps.
//!
//! Clarberg, "Fast Equal-Area Mapping of the (Hemi)Sphere using SIMD", Journal of Graphics
//! Tools 13(3), 2008; pbrt-v4 `EqualAreaSquareToSphere` / `EqualAreaSphereToSquare`.
//!
//! With `a = 2u - 1`, `b = 2v - 1`, the distance from the square's centre in the L1 norm,
//! `r = 1 - |1 - (|a| + |b|)|`, sets the polar angle by `1 - |z| = r^2` (an equal-area
//! concentric map of each octant), and the position along the L1 circle sets the azimuth
//! within the quadrant, `phi = (pi / 4) ((|b| - |a|) / r + 1)`. The northern hemisphere is the
//! inner diamond, the southern the four folded corners. Every step is equal-area, so the area
//! element is the constant `4 pi` and texels of a W x H grid all subtend `4 pi / (W H)`;
//! unlike the cylindrical map, texel shape stays bounded near the poles.

use super::{clamp_unit, impl_sphere_map};
use crate::geometry::Vec3;
use crate::real::Real;

/// Clarberg's equal-area octahedral map of the sphere onto [0,1)^2.
#[derive(Clone, Copy, Debug, Default)]
pub struct EqualAreaOctahedral;

/// The square point (a, b) = (2u - 1, 2v - 1) and its L1 distance from the equator's diamond,
/// `signed_distance = 1 - (|a| + |b|)` (negative on the folded corners) and `d = |signed_distance|`,
/// so that `r = 1 - d`.
struct Folded<F> {
    a: F,
    b: F,
    signed_distance: F,
    d: F,
}

impl<F: Real> Folded<F> {
    /// The folding of (u, v), the steps `forward` and `height` share.
    #[inline(always)]
    fn of(u: F, v: F) -> Folded<F> {
        let one = F::one();
        let two = F::lit(2.0);
        let a = two * u - one;
        let b = two * v - one;
        let signed_distance = one - (a.abs() + b.abs());
        Folded {
            a,
            b,
            signed_distance,
            d: signed_distance.abs(),
        }
    }

    /// `z = sign(signed_distance) (1 - r^2)`, with `1 - r^2` written as `d (2 - d)`, which does
    /// not cancel near the equator (r -> 1).
    #[inline(always)]
    fn height(&self) -> F {
        (self.d * (F::lit(2.0) - self.d)).copysign(self.signed_distance)
    }
}

impl EqualAreaOctahedral {
    /// The direction of (u, v): `1 - |z| = r^2`, `phi = (pi / 4) ((|b| - |a|) / r + 1)` in the
    /// quadrant of (a, b) = (2u - 1, 2v - 1), z negative on the folded corners (pbrt-v4
    /// `EqualAreaSquareToSphere`).
    #[inline(always)]
    pub fn forward<F: Real>(u: F, v: F) -> Vec3<F> {
        let one = F::one();
        let two = F::lit(2.0);
        let f = Folded::of(u, v);
        let (ap, bp) = (f.a.abs(), f.b.abs());
        let r = one - f.d;
        let phi = if r == F::zero() {
            F::FRAC_PI_4()
        } else {
            ((bp - ap) / r + one) * F::FRAC_PI_4()
        };
        let (s, c) = phi.sin_cos();
        let rho = r * (two - r * r).max(F::zero()).sqrt();
        [c.copysign(f.a) * rho, s.copysign(f.b) * rho, f.height()]
    }

    /// The height z of (u, v), `forward(u, v)[2]` to the bit without the azimuth's sine
    /// and cosine: what an integrand of the height alone needs.
    #[inline(always)]
    pub fn height<F: Real>(u: F, v: F) -> F {
        Folded::of(u, v).height()
    }

    /// The inverse: `r = sqrt(1 - |z|)`, evaluated as `sqrt((x^2 + y^2) / (1 + |z|))` so that
    /// it keeps its digits near the poles; `phi` from `atan(min/max)` within the octant.
    #[inline(always)]
    pub fn inverse<F: Real>(omega: Vec3<F>) -> [F; 2] {
        let one = F::one();
        let (x, y, z) = (omega[0].abs(), omega[1].abs(), omega[2].abs());
        let r = ((x * x + y * y) / (one + z)).sqrt().min(one);
        let big = x.max(y);
        let small = x.min(y);
        let ratio = if big == F::zero() {
            F::zero()
        } else {
            small / big
        };
        let mut phi = ratio.atan() * F::FRAC_2_PI();
        if x < y {
            phi = one - phi;
        }
        let mut v = phi * r;
        let mut u = r - v;
        if omega[2] < F::zero() {
            std::mem::swap(&mut u, &mut v);
            u = one - u;
            v = one - v;
        }
        let u = u.copysign(omega[0]);
        let v = v.copysign(omega[1]);
        let half = F::lit(0.5);
        [clamp_unit((u + one) * half), clamp_unit((v + one) * half)]
    }

    /// `4 pi` everywhere (Clarberg 2008, sec. 3: each step preserves area).
    #[inline]
    pub fn area_element(_u: f64, _v: f64) -> f64 {
        4.0 * std::f64::consts::PI
    }

    /// `4 pi / (W H)`: the map is equal-area, so the solid angle of any region is 4 pi times
    /// its area in the square. (The area-element check measures that this holds.)
    pub fn texel_solid_angle(w: usize, h: usize, _i: usize, _j: usize) -> f64 {
        4.0 * std::f64::consts::PI / (w as f64 * h as f64)
    }
}

impl_sphere_map!(
    EqualAreaOctahedral,
    "equal-area-octahedral",
    "Clarberg 2008 equal-area octahedral map (pbrt-v4's environment maps); area element 4 pi, bounded distortion",
    equal_area = true,
    aspect = 1,
    facts = crate::maps::MapFacts {
        smoothness: crate::maps::Smoothness::Octahedral,
        texel_ratios: &[],
    }
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_between, norm};

    #[test]
    fn centre_is_north_pole_and_corners_south() {
        let n = EqualAreaOctahedral::forward(0.5f64, 0.5);
        assert!(angle_between(n, [0.0, 0.0, 1.0]) < 1e-15);
        let s = EqualAreaOctahedral::forward(0.0f64, 0.0);
        assert!(angle_between(s, [0.0, 0.0, -1.0]) < 1e-15);
    }

    #[test]
    fn round_trip_in_every_octant() {
        for &(u, v) in &[
            (0.1f64, 0.2f64),
            (0.6, 0.7),
            (0.3, 0.8),
            (0.2, 0.1),
            (0.9, 0.2),
            (0.95, 0.9),
            (0.05, 0.6),
            (0.51, 0.49),
        ] {
            let d = EqualAreaOctahedral::forward(u, v);
            assert!((norm(d) - 1.0).abs() < 1e-15);
            let [u2, v2] = EqualAreaOctahedral::inverse(d);
            assert!(
                (u2 - u).abs() < 1e-13 && (v2 - v).abs() < 1e-13,
                "{u},{v} -> {u2},{v2}"
            );
        }
    }
}
