//! The azimuth `tt = 2 atan2(y, x) / pi` in quarter turns, in [0, 4], without libm's
//! `atan2`, to within [`QUARTER_TURNS_MAX_ABS_ERROR`]: a cell look-up (HEALPix) uses it where
//! the cell is the same everywhere within that error, and the exact `atan2` elsewhere.
//!
//! # Method and bound
//!
//! With `a = min(|x|, |y|)`, `b = max(|x|, |y|)` and `t = a / b` in [0, 1], the angle of the
//! first octant is `atan t`. For `t <= tan(pi/8)` it is taken directly; above, from
//! `atan t = pi/4 + atan u`, `u = (a - b) / (a + b)` in (-tan(pi/8), 0], so `|u| <= 0.4143`.
//! `atan u` is the Taylor series `u - u^3/3 + ... + u^13/13` (7 terms). The series alternates
//! with terms decreasing in size, so the remainder is at most the first term left out,
//! `|u|^15 / 15 <= 0.4143^15 / 15 = 1.24e-7` radians. The octant, then the quadrant, follow by
//! reflections (`pi/2 - angle`, `pi - angle`, ...) of the signs and the order of `|x|` and
//! `|y|`. Rounding adds a few ulp of `pi` (under 1e-15), so in quarter turns (times `2/pi`)
//! the error is below `1.24e-7 * 2/pi + 1e-14 < 7.9e-8`; [`QUARTER_TURNS_MAX_ABS_ERROR`]
//! states 1e-7, with room. The bound is loose on purpose: a look-up falls back to `atan2` only
//! within it of a cell edge, about one direction in `1e7 / (4 N)` for HEALPix at `N`, so a
//! shorter series costs nothing there. `tests` measures the error against libm on a dense sweep.

use super::select_f64;
use std::f64::consts::{FRAC_2_PI, FRAC_PI_4};

/// A bound on `|quarter_turns(x, y) - 2 atan2(y, x) / pi|` for finite `(x, y)` not both zero,
/// before the wrap into [0, 4) (see the module docs).
pub(crate) const QUARTER_TURNS_MAX_ABS_ERROR: f64 = 1e-7;

/// `tan(pi / 8) = sqrt 2 - 1`, the switch between the two reductions.
const TAN_PI_8: f64 = std::f64::consts::SQRT_2 - 1.0;

/// `2 atan2(y, x) / pi`, wrapped into [0, 4] (quarter turns counterclockwise from +x), to
/// within [`QUARTER_TURNS_MAX_ABS_ERROR`]; 4 itself only at the wrap, for `y < 0` so small
/// that `4 - q` rounds to 4. `(x, y)` finite and not both zero; a caller that
/// needs the exact value near a quadrant boundary (where the wrap may differ from libm's)
/// falls back to `atan2`. The reductions are selects, not branches: the octant of a random
/// direction is unpredictable.
#[inline]
pub(crate) fn quarter_turns(x: f64, y: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    // Comparisons rather than `f64::min` and `max`, whose NaN rules cost a compare and a
    // blend each in vector lanes; the inputs are finite.
    let steep = ay > ax;
    let (a, b) = (select_f64(steep, ax, ay), select_f64(steep, ay, ax));
    // The first-octant angle atan(a / b), in radians.
    let small = a <= TAN_PI_8 * b;
    let (num, den, base) = if small {
        (a, b, 0.0)
    } else {
        (a - b, a + b, FRAC_PI_4)
    };
    let q = (base + atan_series(num / den)) * FRAC_2_PI;
    // Into the first quadrant, the upper half plane, then [0, 4).
    let q = if steep { 1.0 - q } else { q };
    let q = if x < 0.0 { 2.0 - q } else { q };
    if y < 0.0 {
        4.0 - q
    } else {
        q
    }
}

/// `atan u` for `|u| <= tan(pi/8)` by its Taylor series to `u^13`, `u (c0 - c1 s + c2 s^2 -
/// ... + c6 s^6)` with `s = u^2` and `c_k = 1 / (2k + 1)`, grouped by powers of `s^2` (Estrin's
/// scheme) rather than nested (Horner's): the same terms, in a dependency chain about half as
/// long, so that a block's azimuth pass is not held up by the latency of its multiplies.
#[inline(always)]
fn atan_series(u: f64) -> f64 {
    let c = |k: i32| 1.0 / (2 * k + 1) as f64;
    let s = u * u;
    let s2 = s * s;
    let s4 = s2 * s2;
    let low = (c(0) - s * c(1)) + s2 * (c(2) - s * c(3));
    let high = (c(4) - s * c(5)) + s2 * c(6);
    u * (low + s4 * high)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::chunk_rng;
    use rand::Rng;

    fn exact(x: f64, y: f64) -> f64 {
        let t = y.atan2(x) * FRAC_2_PI;
        if t < 0.0 {
            t + 4.0
        } else {
            t
        }
    }

    #[test]
    fn quarter_turns_are_within_the_stated_bound_of_libm() {
        let mut rng = chunk_rng(11, 0, 0);
        let mut worst = 0.0f64;
        for i in 0..2_000_000u32 {
            // Every octant, uniformly in angle, and a few radii far from 1.
            let phi = rng.random::<f64>() * std::f64::consts::TAU;
            let r = [1.0, 1e-150, 1e150, 0.3][(i % 4) as usize];
            let (x, y) = (r * phi.cos(), r * phi.sin());
            let d = (quarter_turns(x, y) - exact(x, y)).abs();
            // Across the wrap at 0 / 4 the two can sit on either side.
            let d = d.min((d - 4.0).abs());
            worst = worst.max(d);
        }
        assert!(worst < QUARTER_TURNS_MAX_ABS_ERROR, "{worst:e}");
        // The series bound is 7.9e-8: the measured error is within it too (not just under
        // the stated constant's margin).
        assert!(worst < 7.9e-8, "{worst:e}");
    }

    #[test]
    fn quarter_turns_at_the_axes_and_the_diagonals() {
        for (x, y, t) in [
            (1.0, 0.0, 0.0),
            (0.0, 1.0, 1.0),
            (-1.0, 0.0, 2.0),
            (0.0, -1.0, 3.0),
            (1.0, 1.0, 0.5),
            (-1.0, 1.0, 1.5),
            (-1.0, -1.0, 2.5),
            (1.0, -1.0, 3.5),
        ] {
            assert!((quarter_turns(x, y) - t).abs() < 1e-15, "({x}, {y})");
        }
    }
}
