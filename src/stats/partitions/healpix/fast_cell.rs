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
//! ranges certified here (`0 <= tt < 4`, `nside <= 2364` since `12 nside^2 <= 2^26`), where the
//! Euclidean remainders reduce to one conditional subtraction:
//!
//! - equatorial zone: `p + m = 2 N (1/2 + tt)` lies in `[N, 9 N)`, so `jp + jm` lies in
//!   `[N - 2, 9 N)`, the step `q = (jp + jm - N + shift + 1) >> 1` in `[-1, 4 N]`, and
//!   `q mod 4N` is `q + 4N` below 0, `q - 4N` from `4N` on, `q` otherwise;
//! - polar caps: the step `floor(tt ring)` lies in `[0, 4 ring]` (the product may round up
//!   to `4 ring`), and `mod 4 ring` is one conditional subtraction.

use super::{Healpix, UNSCALED_NORM2};
use crate::fastmath::{quarter_turns, select_f64, QUARTER_TURNS_MAX_ABS_ERROR};
use crate::geometry::Vec3;

/// `s` truncated toward zero, which is its floor for `s >= 0`. Only for the bounded values of
/// [`Healpix::fast_cell_of_keys`] (`|s| < 2^31`): a single packed truncation in a vectorized
/// loop, without the clamps a conversion of arbitrary floats needs.
#[inline(always)]
fn truncate_bounded(s: f64) -> i32 {
    debug_assert!(s.abs() < 2147483648.0, "{s}");
    // SAFETY: the caller's values are finite and below 2^31 in magnitude (see its comment).
    unsafe { s.to_int_unchecked::<i32>() }
}

/// `if c { a } else { b }` on `i32`, by masking.
#[inline(always)]
fn select_i32(c: bool, a: i32, b: i32) -> i32 {
    let mask = -(c as i32);
    (a & mask) | (b & !mask)
}

/// What the fast look-up needs of a direction before its integer work: the normalized
/// height, the polar scale `T = N sqrt(3 (1 - |zn|))`, the fast azimuth, and whether the
/// direction is one the fast path may certify at all (its squared length in
/// [`UNSCALED_NORM2`], off the polar axis).
#[derive(Clone, Copy, Debug)]
pub(super) struct FastKeys {
    pub zn: f64,
    pub t: f64,
    pub tt: f64,
    pub usable: bool,
}

impl Healpix {
    /// `(cell, certified)`: the cell of `omega` from the fast azimuth, and whether it is
    /// certain to be the cell of the exact azimuth (module doc). Uncertified for polar
    /// directions (`x = y = 0`) and for vectors whose squared length is outside
    /// [`UNSCALED_NORM2`] (zero and non-finite ones among them), which [`Healpix::cell`]
    /// handles exactly.
    #[inline(always)]
    pub(super) fn fast_cell(&self, omega: Vec3<f64>) -> (u32, bool) {
        let mut keys = self.heights(omega);
        keys.tt = quarter_turns(omega[0], omega[1]);
        self.fast_cell_of_keys(keys)
    }

    /// The heights of [`FastKeys`] (the azimuth is left at 0): the same operations as the
    /// exact path, which takes the coordinates unscaled in this range.
    #[inline(always)]
    pub(super) fn heights(&self, omega: Vec3<f64>) -> FastKeys {
        let [x, y, z] = omega;
        let rxy2 = x * x + y * y;
        let norm2 = rxy2 + z * z;
        let r = norm2.sqrt();
        let polar_v = rxy2 / (r * (r + z.abs()));
        FastKeys {
            zn: z / r,
            t: self.nside as f64 * (3.0 * polar_v).sqrt(),
            tt: 0.0,
            // `&`, not `&&`: no jumps, so that the loop over a block vectorizes.
            usable: UNSCALED_NORM2.contains(&norm2) & (rxy2 > 0.0),
        }
    }

    /// The cell from a direction's [`FastKeys`], and whether it is certified: the line
    /// indices at both ends of the azimuth's error interval.
    #[inline(always)]
    pub(super) fn fast_cell_of_keys(&self, keys: FastKeys) -> (u32, bool) {
        // The keys of a lane the fast path cannot certify are zeros, so that every value
        // converted below is bounded: `|zn| <= 1 + eps`, `0 <= t <= 1.8 N`, `0 <= tt <= 4`,
        // hence every line argument is below `6 N < 2^14` in magnitude. Where a lane is
        // certified, every argument of the zone whose cell it keeps is also `>= 0`, so
        // truncation is the floor there: in a cap because `lo >= 0` and `t >= 0`; in the
        // equatorial zone by the checks `p0 >= 0` and `m0 >= 0`, and for the upper ends by
        // monotonicity. (The other zone's arguments may be negative; its cell is dropped.)
        let FastKeys { zn, t, tt, usable } = keys;
        let (zn, t, tt) = (
            select_f64(usable, zn, 0.0),
            select_f64(usable, t, 0.0),
            select_f64(usable, tt, 0.0),
        );
        let (lo, hi) = (
            tt - QUARTER_TURNS_MAX_ABS_ERROR,
            tt + QUARTER_TURNS_MAX_ABS_ERROR,
        );
        let in_one_quadrant =
            usable & (lo >= 0.0) & (hi < 4.0) & (truncate_bounded(lo) == truncate_bounded(hi));
        let nf = self.nside as f64;
        let n = self.nside as i32;

        // Equatorial zone: the lines N (1/2 + tt) -+ 3 N z / 4 at both ends.
        let b = nf * 0.75 * zn;
        let (a_lo, a_hi) = (nf * (0.5 + lo), nf * (0.5 + hi));
        let (p0, m0, p1, m1) = (a_lo - b, a_lo + b, a_hi - b, a_hi + b);
        let (jp, jm) = (truncate_bounded(p0), truncate_bounded(m0));
        let equatorial_certain =
            (p0 >= 0.0) & (m0 >= 0.0) & (jp == truncate_bounded(p1)) & (jm == truncate_bounded(m1));
        let ir = (n + 1 + jp - jm).clamp(1, 2 * n + 1);
        let shift = 1 - (ir & 1);
        let q = (jp + jm - n + shift + 1) >> 1;
        let q = select_i32(q < 0, q + 4 * n, select_i32(q >= 4 * n, q - 4 * n, q));
        let equatorial_cell = self.ncap as i32 + (ir - 1) * 4 * n + q;

        // Polar caps: the lines tp T and (1 - tp) T, and the step along the ring. Where the
        // lane is certified, both ends lie in one quadrant (`floor(lo) = floor(hi)`) and on
        // the same two lines, so the quadrant and the ring found at `lo` are those of `hi`
        // too, and the exact path's operations at `hi` are these with them.
        let quadrant = truncate_bounded(lo) as f64;
        let lines = |tt: f64| {
            let tp = tt - quadrant;
            (truncate_bounded(tp * t), truncate_bounded((1.0 - tp) * t))
        };
        let ((jp_lo, jm_lo), (jp_hi, jm_hi)) = (lines(lo), lines(hi));
        let ring = (jp_lo + jm_lo + 1).clamp(1, n);
        let ring_f = ring as f64;
        let (step, step_hi) = (truncate_bounded(lo * ring_f), truncate_bounded(hi * ring_f));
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
