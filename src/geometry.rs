//! Vectors on the sphere: the few operations every layer needs, in one place.
//!
//! Directions are plain `[F; 3]` arrays (x, y, z) with z up, so that sample buffers are flat
//! and can be written to or read from files and other languages without conversion.

use crate::real::Real;

/// A vector or direction: `[x, y, z]`, z up.
pub type Vec3<F> = [F; 3];

/// The dot product `a . b`.
#[inline(always)]
pub fn dot<F: Real>(a: Vec3<F>, b: Vec3<F>) -> F {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(crate) fn cross<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The Euclidean length `|a| = sqrt(a . a)`.
#[inline(always)]
pub fn norm<F: Real>(a: Vec3<F>) -> F {
    dot(a, a).sqrt()
}

/// `s a`.
#[inline(always)]
pub fn scale<F: Real>(a: Vec3<F>, s: F) -> Vec3<F> {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub(crate) fn sub<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a + b`.
#[inline(always)]
pub fn add<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a / |a|`; the zero vector stays zero (callers that can produce it must guard).
#[inline(always)]
pub fn normalize<F: Real>(a: Vec3<F>) -> Vec3<F> {
    let n = norm(a);
    if n > F::zero() {
        scale(a, F::one() / n)
    } else {
        a
    }
}

/// Widens a direction to f64, exactly.
#[inline(always)]
pub fn to_f64<F: Real>(a: Vec3<F>) -> Vec3<f64> {
    [a[0].as_f64(), a[1].as_f64(), a[2].as_f64()]
}

/// Angle between two unit vectors, `2 asin(|a - b| / 2)`.
///
/// Unlike `acos(a . b)` this is accurate for tiny angles, where `a . b` rounds to 1
/// (Kahan, "Mindless", 2006, sec. 12).
pub fn angle_between(a: Vec3<f64>, b: Vec3<f64>) -> f64 {
    let d = norm(sub(a, b));
    2.0 * (0.5 * d).min(1.0).asin()
}

/// `1 - cos(theta)` between a unit direction and a unit axis, as `|omega - axis|^2 / 2`.
///
/// Stable near the axis, where `1 - dot` cancels: the precision checks and the cap target use
/// it to get the polar coordinate of a direction in the cap's own frame.
pub fn versine_to_axis(omega: Vec3<f64>, axis: Vec3<f64>) -> f64 {
    let d = sub(omega, axis);
    0.5 * dot(d, d)
}

/// An orthonormal frame `(t, b, n)` with `n = axis` (unit), right-handed: t x b = n.
///
/// Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin, "Building an Orthonormal Basis,
/// Revisited", JCGT 6(1), 2017: branch-free except for the sign, continuous away from z = -1.
pub fn frame_from_axis(n: Vec3<f64>) -> [Vec3<f64>; 3] {
    let sign = 1.0f64.copysign(n[2]);
    let a = -1.0 / (sign + n[2]);
    let b = n[0] * n[1] * a;
    let t = [1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]];
    let bb = [b, sign + n[1] * n[1] * a, -n[1]];
    [t, bb, n]
}

/// Expresses `v` in the frame `f` (returns the coordinates along t, b, n).
#[inline]
pub(crate) fn to_frame(f: &[Vec3<f64>; 3], v: Vec3<f64>) -> Vec3<f64> {
    [dot(f[0], v), dot(f[1], v), dot(f[2], v)]
}

/// Maps local coordinates `(x, y, z)` in frame `f` back to world space.
#[inline]
pub fn from_frame<F: Real>(f: &[Vec3<F>; 3], v: Vec3<F>) -> Vec3<F> {
    add(add(scale(f[0], v[0]), scale(f[1], v[1])), scale(f[2], v[2]))
}

/// A 3x3 rotation matrix, rows first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rotation(pub [[f64; 3]; 3]);

impl Rotation {
    /// The rotation taking `v` to `R v`.
    #[inline]
    pub fn apply(&self, v: Vec3<f64>) -> Vec3<f64> {
        let m = &self.0;
        [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
    }

    /// The inverse (transpose).
    #[cfg(test)]
    pub fn transpose(&self) -> Rotation {
        let m = &self.0;
        Rotation([
            [m[0][0], m[1][0], m[2][0]],
            [m[0][1], m[1][1], m[2][1]],
            [m[0][2], m[1][2], m[2][2]],
        ])
    }

    /// A uniformly distributed rotation from three uniforms in [0, 1).
    ///
    /// Shoemake, "Uniform random rotations", Graphics Gems III, 1992: a uniform unit quaternion
    /// from three uniforms, converted to a matrix.
    pub fn from_uniforms(u1: f64, u2: f64, u3: f64) -> Rotation {
        let tau = std::f64::consts::TAU;
        let (s1, s2) = ((1.0 - u1).sqrt(), u1.sqrt());
        let (w, x) = (s1 * (tau * u2).sin(), s1 * (tau * u2).cos());
        let (y, z) = (s2 * (tau * u3).sin(), s2 * (tau * u3).cos());
        Rotation([
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for n in [
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
            normalize([1.0, 2.0, -3.0]),
            normalize([-0.3, 0.1, 0.01]),
        ] {
            let f = frame_from_axis(n);
            for i in 0..3 {
                assert!((dot(f[i], f[i]) - 1.0).abs() < 1e-14);
                for j in 0..i {
                    assert!(dot(f[i], f[j]).abs() < 1e-14);
                }
            }
            let c = cross(f[0], f[1]);
            assert!(norm(sub(c, n)) < 1e-14, "t x b != n for {n:?}");
        }
    }

    #[test]
    fn rotation_is_orthogonal_with_det_one() {
        let r = Rotation::from_uniforms(0.3, 0.7, 0.1);
        let m = r.0;
        let det = dot(m[0], cross(m[1], m[2]));
        assert!((det - 1.0).abs() < 1e-14);
        let v = normalize([0.2, -0.5, 0.8]);
        let back = r.transpose().apply(r.apply(v));
        assert!(norm(sub(back, v)) < 1e-15);
    }

    #[test]
    fn small_angles_are_accurate() {
        let a = [0.0, 0.0, 1.0];
        let t: f64 = 1e-9;
        let b = [t.sin(), 0.0, t.cos()];
        assert!((angle_between(a, b) - t).abs() < 1e-22);
        assert!((versine_to_axis(b, a) - (1.0 - t.cos()).max(t * t / 2.0)).abs() < 1e-30);
    }
}
