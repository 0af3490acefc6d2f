//! The HEALPix look-up by the fast azimuth, branch-free so that a block of directions goes
//! through it in vector lanes.
//!
//! [`Healpix::fast_cell`] computes the cell of a direction from the polynomial azimuth
//! [`quarter_turns`] at both ends of its error interval `tt -+ QUARTER_TURNS_MAX_ABS_ERROR`,
//! and certifies it when both ends give the same boundary lines: the line indices are
//! monotone in `tt` within a quadrant, so equal indices at both ends are equal throughout the
//! interval, and the exact azimuth (inside it) gives the same cell. Where a boundary (or the
//! wrap at `tt = 0 / 4`) may lie inside the interval, it does not certify, and
//! [`Healpix::cell`] takes the exact path with libm's `atan2`.
//!
//! Every branch of the scalar look-up is a select here: both zones are computed and one is
//! kept, and the integers are `i32` (packed conversion from f64 exists on AVX2 for 32-bit
//! integers only). The floats are the same operations in the same order as the exact path's,
//! so they round the same; the integers are the same as the exact path's `i64` ones over the
//! ranges certified here (`0 <= tt < 4`, `nside <= 2365` since `12 nside^2 <= 2^26`), where the
//! Euclidean remainders reduce to one conditional subtraction:
//!
//! - equatorial zone: `p + m = 2 N (1/2 + tt)` lies in `[N, 9 N)`, so `jp + jm` lies in
//!   `[N - 2, 9 N)`, the step `q = (jp + jm - N + shift + 1) >> 1` in `[-1, 4 N]`, and
//!   `q mod 4N` is `q + 4N` below 0, `q - 4N` from `4N` on, `q` otherwise;
//! - polar caps: the step `floor(tt ring)` lies in `[0, 4 ring]` (the product may round up
//!   to `4 ring`), and `mod 4 ring` is one conditional subtraction.

use super::{Healpix, UNSCALED_NORM2};
use crate::fastmath::{quarter_turns, QUARTER_TURNS_MAX_ABS_ERROR};
use crate::geometry::Vec3;

/// `floor(s)` for `s` in `[0, 2^31)`; any other `s` (NaN included) gives some value in
/// `[0, 2^31)` and is never certified.
#[inline(always)]
fn floor_i32(s: f64) -> i32 {
    let c = s.max(0.0).min(i32::MAX as f64);
    // SAFETY: `c` is finite and in [0, 2^31 - 1].
    unsafe { c.to_int_unchecked::<i32>() }
}

/// `if c { a } else { b }` on `i32`, by masking.
#[inline(always)]
fn select_i32(c: bool, a: i32, b: i32) -> i32 {
    let mask = -(c as i32);
    (a & mask) | (b & !mask)
}

impl Healpix {
    /// `(cell, certified)`: the cell of `omega` from the fast azimuth, and whether it is
    /// certain to be the cell of the exact azimuth (module doc). Uncertified for polar
    /// directions (`x = y = 0`) and for vectors whose squared length is outside
    /// [`UNSCALED_NORM2`] (zero and non-finite ones among them), which [`Healpix::cell`]
    /// handles exactly.
    #[inline(always)]
    pub(super) fn fast_cell(&self, omega: Vec3<f64>) -> (u32, bool) {
        // The same heights as the exact path, which takes them unscaled in this range.
        let [x, y, z] = omega;
        let rxy2 = x * x + y * y;
        let norm2 = rxy2 + z * z;
        let r = norm2.sqrt();
        let zn = z / r;
        let polar_v = rxy2 / (r * (r + z.abs()));
        let tt = quarter_turns(x, y);
        let (lo, hi) = (
            tt - QUARTER_TURNS_MAX_ABS_ERROR,
            tt + QUARTER_TURNS_MAX_ABS_ERROR,
        );
        // `&`, not `&&`: no jumps, so that the loop over a block vectorizes.
        let in_one_quadrant = UNSCALED_NORM2.contains(&norm2)
            & (rxy2 > 0.0)
            & (lo >= 0.0)
            & (hi < 4.0)
            & (floor_i32(lo) == floor_i32(hi));
        let nf = self.nside as f64;
        let n = self.nside as i32;

        // Equatorial zone: the lines N (1/2 + tt) -+ 3 N z / 4 at both ends.
        let b = nf * 0.75 * zn;
        let (a_lo, a_hi) = (nf * (0.5 + lo), nf * (0.5 + hi));
        let (p0, m0, p1, m1) = (a_lo - b, a_lo + b, a_hi - b, a_hi + b);
        let (jp, jm) = (floor_i32(p0), floor_i32(m0));
        let equatorial_certain =
            (p0 >= 0.0) & (m0 >= 0.0) & (jp == floor_i32(p1)) & (jm == floor_i32(m1));
        let ir = (n + 1 + jp - jm).clamp(1, 2 * n + 1);
        let shift = 1 - (ir & 1);
        let q = (jp + jm - n + shift + 1) >> 1;
        let q = select_i32(q < 0, q + 4 * n, select_i32(q >= 4 * n, q - 4 * n, q));
        let equatorial_cell = self.ncap as i32 + (ir - 1) * 4 * n + q;

        // Polar caps: the lines tp T and (1 - tp) T, and the step along the ring.
        let t = nf * (3.0 * polar_v).sqrt();
        let lines = |tt: f64| {
            let tp = tt - floor_i32(tt) as f64;
            let jp = floor_i32(tp * t);
            let jm = floor_i32((1.0 - tp) * t);
            let ring = (jp + jm + 1).clamp(1, n);
            (jp, jm, ring, floor_i32(tt * ring as f64))
        };
        let (jp_lo, jm_lo, ring, step) = lines(lo);
        let (jp_hi, jm_hi, _, step_hi) = lines(hi);
        let polar_certain = (jp_lo == jp_hi) & (jm_lo == jm_hi) & (step == step_hi);
        let step = select_i32(step >= 4 * ring, step - 4 * ring, step);
        let north_cell = 2 * ring * (ring - 1) + step;
        let south_cell = self.npix as i32 - (2 * ring * (ring + 1) - step);
        let polar_cell = select_i32(zn > 0.0, north_cell, south_cell);

        let equatorial = zn.abs() <= 2.0 / 3.0;
        let certified =
            in_one_quadrant & ((equatorial & equatorial_certain) | (!equatorial & polar_certain));
        let cell = select_i32(equatorial, equatorial_cell, polar_cell);
        (cell as u32, certified)
    }
}
