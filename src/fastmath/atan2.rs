//! `atan2(y, x)` to within 2 ulp, branch-free and with the same bits on every CPU: the
//! azimuth of every direction the marginal tests read (`Target::own_coordinates`), where
//! libm's `atan2`, with its data-dependent branches and a call a direction, cost a tenth of
//! `hatbox check`.
//!
//! # Method
//!
//! With `a = min(|x|, |y|)` and `b = max(|x|, |y|)`, the first-octant angle is `atan(a / b)`,
//! `a / b` in [0, 1]. It is reduced as in fdlibm's `s_atan.c` (Sun Microsystems, 1993; the
//! same method and constants are in FreeBSD's msun and in musl): below 7/16 `atan t` is taken
//! directly; on [7/16, 11/16) as `atan(1/2) + atan((2a - b) / (2b + a))`; on [11/16, 1] as
//! `atan(1) + atan((a - b) / (a + b))`. The reduced argument is within 7/16 of 0 each time,
//! where `atan u = u - u^3 P(u^2)`, with fdlibm's degree-10 minimax `P` (its `aT`
//! coefficients), and the table values `atan(1/2)`, `atan(1)` are each split into a double
//! and a correction (`atanhi`, `atanlo`). Both reduced arguments are computed from `a` and `b`
//! rather than from the rounded `a / b`: `2a - b` and `a - b` are exact there (Sterbenz), so
//! only one division rounds. Reflections then give the angle in the upper half plane as
//! `c + s angle`, with `c` one of 0, pi/2 and pi (split into a double and a correction) and
//! `s = ±1`, and the sign of `y` gives the lower half.
//!
//! Every operation is a plain IEEE-754 `+ - * /` (no fused multiply-add, which Rust never
//! introduces on its own), so the result is the same bits for the baseline, AVX2 and AVX-512
//! builds and for any vector width. `tests` bounds the error against libm at 2 ulp of the
//! result on a sweep of 1.2e6 arguments, unit directions and ratios across the exponent
//! range; measured, the worst is 1 ulp and 94% of the results are libm's to the bit.
//!
//! Signed zeros and the axes follow IEEE 754 (and libm): `atan2(±0, +x) = ±0`,
//! `atan2(±0, -x) = ±pi`, `atan2(±y, ±0) = ±pi/2` for y > 0, `atan2(±0, +0) = ±0` and
//! `atan2(±0, -0) = ±pi`. Inputs are finite and below 2^1022 in size (the callers' unit
//! directions are); elsewhere the value is unspecified (NaN for NaN).

use super::select_f64;

/// fdlibm's `atanhi`/`atanlo`: `atan(1/2)` and `atan(1)` as a double and a correction.
const ATAN_HALF_HI: f64 = 4.636_476_090_008_061e-1;
const ATAN_HALF_LO: f64 = 2.269_877_745_296_168_7e-17;
const ATAN_ONE_HI: f64 = std::f64::consts::FRAC_PI_4;
const ATAN_ONE_LO: f64 = 3.061_616_997_868_383e-17;

/// `pi / 2` and `pi` as a double and a correction (`pi/2 - PI_2_HI` and `pi - PI_HI`,
/// rounded).
const PI_2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_HI: f64 = std::f64::consts::PI;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// fdlibm's `aT[0..=10]`: `atan u = u - u (s1 + s2)` with `z = u^2`, `w = z^2`,
/// `s1 = z (aT0 + w (aT2 + w (aT4 + ...)))`, `s2 = w (aT1 + w (aT3 + ...))`, for |u| <= 7/16.
const AT: [f64; 11] = [
    3.333_333_333_333_293e-1,
    -1.999_999_999_987_648_3e-1,
    1.428_571_427_250_346_6e-1,
    -1.111_111_040_546_235_6e-1,
    9.090_887_133_436_507e-2,
    -7.691_876_205_044_83e-2,
    6.661_073_137_387_531e-2,
    -5.833_570_133_790_573_5e-2,
    4.976_877_994_615_932_4e-2,
    -3.653_157_274_421_691_6e-2,
    1.628_582_011_536_578_2e-2,
];

/// `u (s1 + s2)` of the module docs: `u - atan u` for |u| <= 7/16.
#[inline(always)]
fn atan_correction(u: f64) -> f64 {
    let z = u * u;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    u * (s1 + s2)
}

/// The `c` of `c + s octant` (hi, lo): 0 for the first octant, pi/2 past the diagonal on
/// either side of the y axis, pi in the left half plane below the diagonal.
#[inline(always)]
fn reflection_base(steep: bool, left: bool) -> (f64, f64) {
    let hi = select_f64(steep, PI_2_HI, select_f64(left, PI_HI, 0.0));
    let lo = select_f64(steep, PI_2_LO, select_f64(left, PI_LO, 0.0));
    (hi, lo)
}

/// `atan2(y, x)` in `[-pi, pi]`, for finite `x` and `y` (see the module docs for the method,
/// the error and the signed zeros).
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let (a, b) = (ax.min(ay), ax.max(ay));
    // The reduced argument and its base angle (hi, lo), by selects: the range of a random
    // direction's ratio is unpredictable. Both coordinates zero is the angle 0 of the first
    // octant (before the reflections).
    let nonzero = b > 0.0;
    let upper = nonzero & (a >= 0.6875 * b);
    let middle = nonzero & !upper & (a >= 0.4375 * b);
    let num = select_f64(upper, a - b, select_f64(middle, 2.0 * a - b, a));
    let den = select_f64(upper, a + b, select_f64(middle, 2.0 * b + a, b));
    let u = select_f64(nonzero, num / den, 0.0);
    let (base_hi, base_lo) = (
        select_f64(upper, ATAN_ONE_HI, select_f64(middle, ATAN_HALF_HI, 0.0)),
        select_f64(upper, ATAN_ONE_LO, select_f64(middle, ATAN_HALF_LO, 0.0)),
    );
    // atan(a / b) = base + u - u (s1 + s2), the small terms summed first.
    let octant = base_hi + (u - (atan_correction(u) - base_lo));
    // Reflections past the diagonal and into the left half plane: the angle in the upper
    // half plane is `c + s octant`, with `c` one of 0, pi/2, pi and `s = ±1`, the correction
    // of `c` added to the small term first. The left half plane includes x = -0 (so that
    // atan2(±0, -0) = ±pi).
    let (steep, left) = (ay > ax, x.is_sign_negative());
    let (c_hi, c_lo) = reflection_base(steep, left);
    let s_octant = select_f64(steep != left, -octant, octant);
    let half = c_hi + (s_octant + c_lo);
    // The sign of y, also for y = ±0.
    f64::from_bits(half.to_bits() | (y.to_bits() & (1 << 63)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// `|got - want|` in ulp of `want`.
    fn ulps(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        let ulp = (want.abs().next_up() - want.abs()).max(f64::from_bits(1));
        (got - want).abs() / ulp
    }

    #[test]
    fn is_within_two_ulp_of_libm_and_mostly_equal() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(2007);
        let (mut worst, mut equal, mut n) = (0.0f64, 0u64, 0u64);
        let mut check = |y: f64, x: f64| {
            let (got, want) = (atan2(y, x), y.atan2(x));
            let e = ulps(got, want);
            assert!(
                e <= 2.0,
                "atan2({y:e}, {x:e}) = {got:e}, libm {want:e}: {e} ulp"
            );
            worst = worst.max(e);
            equal += (e == 0.0) as u64;
            n += 1;
        };
        // Unit directions at every angle, and the reduction's range ends.
        for _ in 0..1_000_000 {
            let phi = (rng.random::<f64>() - 0.5) * std::f64::consts::TAU;
            check(phi.sin(), phi.cos());
        }
        for t in [7.0 / 16.0, 11.0 / 16.0, 1.0, 0.5, 1.5] {
            for k in -40..=40 {
                let a = t + k as f64 * f64::EPSILON;
                for (y, x) in [(a, 1.0), (1.0, a), (-a, -1.0), (1.0, -a)] {
                    check(y, x);
                }
            }
        }
        // Ratios across the exponent range.
        for _ in 0..200_000 {
            let y = (rng.random::<f64>() - 0.5) * 2f64.powi(rng.random_range(-600..600));
            let x = (rng.random::<f64>() - 0.5) * 2f64.powi(rng.random_range(-600..600));
            check(y, x);
        }
        let equal = equal as f64 / n as f64;
        assert!(equal > 0.8, "libm's value in {equal} of the cases");
        eprintln!("worst {worst} ulp; libm's value in {equal:.4} of {n}");
    }

    #[test]
    fn signed_zeros_and_axes_follow_ieee() {
        let pi = std::f64::consts::PI;
        let pi_2 = std::f64::consts::FRAC_PI_2;
        for (y, x, want) in [
            (0.0, 1.0, 0.0),
            (-0.0, 1.0, -0.0),
            (0.0, -1.0, pi),
            (-0.0, -1.0, -pi),
            (0.0, 0.0, 0.0),
            (-0.0, 0.0, -0.0),
            (0.0, -0.0, pi),
            (-0.0, -0.0, -pi),
            (1.0, 0.0, pi_2),
            (1.0, -0.0, pi_2),
            (-1.0, 0.0, -pi_2),
            (1.0, 1.0, std::f64::consts::FRAC_PI_4),
            (1e-300, 1.0, 1e-300),
            (5e-324, 1.0, 5e-324),
        ] {
            let got = atan2(y, x);
            assert_eq!(got.to_bits(), want.to_bits(), "atan2({y}, {x}) = {got}");
            assert_eq!(got.to_bits(), y.atan2(x).to_bits(), "libm atan2({y}, {x})");
        }
    }
}
