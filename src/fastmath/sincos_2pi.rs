//! `(sin 2 pi u, cos 2 pi u)` for u in [0, 1), by an exact quadrant reduction and two short
//! polynomials, branch-free so that loops over slices vectorize.
//!
//! # Method
//!
//! 1. Reduction, exact. `x = 4u` (a scaling by a power of two: exact). `q = round(x)` by the
//!    round-to-integer trick `m = x + M`, `q = m - M` with `M = 1.5 * 2^23` (f32) or
//!    `1.5 * 2^52` (f64): for `|x| < 2^22` (resp. `2^51`), `m` lies in [2^23, 2^24) (resp.
//!    [2^52, 2^53)) where the floats are the integers, so `m` is `M + x` rounded to the
//!    nearest integer (ties to even) and `m - M` is exact (Sterbenz). `t = x - q` is exact too
//!    (Sterbenz: `x` in [q - 1/2, q + 1/2] is within a factor 2 of `q` for `q >= 1`, and
//!    `t = x` for `q = 0`). So `t` in [-1/2, 1/2] and `2 pi u = (pi/2) q + (pi/2) t` exactly.
//!    The low bits of `m`'s representation are `q mod 4` (its significand holds `q + 2^22`,
//!    resp. `q + 2^51`, and `2^22`, `2^51` are multiples of 4), which picks the quadrant.
//! 2. Kernels, with `z = t * t`: `sin(pi/2 t) ~ t P(z)` in f64 and `t + t K(z)` in f32 (the
//!    last operation adds the exact `t`), `cos(pi/2 t) ~ Q(z)` (Horner; the coefficients are
//!    in `coefficients.rs`, fitted by `tools/sincos_remez.py`).
//! 3. Quadrant, exact: `(sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s)` for `q mod 4 =
//!    0, 1, 2, 3`, by masks and sign-bit flips on the bit patterns (no branches).
//!
//! # Error bounds (proved by `tools/sincos_remez.py`; output in `tools/sincos_remez.out`)
//!
//! Notation: `uu` is the unit roundoff (`2^-24` in f32, `2^-53` in f64); every operation is
//! rounded to nearest, without FMA unless said. The polynomial error is bounded rigorously
//! on 8192 cells of z in [0, 1/4] (the function replaced by its Taylor polynomial of degree
//! 24 in z, remainder bounded by the first omitted term of the alternating series; on a cell
//! the difference polynomial `D` is bounded by `|D(z_i)| + h |D'(z_i)| + h^2/2 max|D''|`).
//! The rounding error of Horner's rule is bounded by the running bound `E_n = 0`,
//! `M_k = z ((|q_k+1| + E_k+1)(2 uu + uu^2) + E_k+1)`, `E_k = M_k (1 + uu) + uu |q_k|` (with
//! fused multiply-adds the product is not rounded: `uu` in place of `2 uu + uu^2`) on the
//! same cells (`q_k` the exact partial Horner sums; the `uu z` error of `z = fl(t t)` is
//! included). Reduction and quadrant steps add no error. Underflow (for tiny t) adds absolute
//! errors below `2^-150` to quantities of size >= 0.7, and the final product's rounding in
//! the subnormal range is covered by the argument below.
//!
//! - **f32**: the value before the last rounding (`w = t + fl(t K^)` for sin, `w = 1 + m`
//!   for cos) has relative error `rho <= 1.076 uu` (sin, of which 0.170 uu is the
//!   polynomial; the plain form `t P` would have 1.810 uu) and `rho <= 1.312 uu` (cos). Since
//!   `rho < 2 uu`, `w` and the exact
//!   `y` are less than 2 float spacings apart (also across a power of two: `y` near `2^e`
//!   means `|w - y| <= rho |y| < 2 uu 2^e` = 2 spacings of the lower binade); rounding to
//!   nearest is monotone, so `fl(w)` is **at most 2 floats (2 ulp) from the correctly rounded
//!   `RN(y)`** ([`SINCOS_2PI_F32_MAX_ULP`]), and within `0.5 + 1.32` ulp of `y` itself.
//! - **f64**: absolute error `<= 1.861e-16` (sin), `<= 2.234e-16` (cos, of which 6.1e-17 is
//!   the polynomial), so **at most 2.25e-16** ([`SINCOS_2PI_F64_MAX_ABS_ERROR`]).
//! - **f64, Horner by fused multiply-adds** ([`sincos_2pi_fused_f64`]; the same coefficients,
//!   each step `fl(c_k + z q_k+1)` rounded once, so the running bound loses its product
//!   term): `<= 1.772e-16` (sin), `<= 1.901e-16` (cos), so **at most 1.91e-16**
//!   ([`SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR`]).
//!
//! At the quadrant points `u = k/4` (t = 0) the results are exact: 0 and +-1 (a zero may be
//! -0.0, which compares equal to 0.0).
//!
//! # Outside [0, 1)
//!
//! The reduction is exact and periodic for `|u| < 2^20` (f32) and `|u| < 2^49` (f64), so
//! there the functions return `(sin 2 pi u, cos 2 pi u)` of the (exact) float `u` with the
//! same bounds, negative `u` included. For larger `|u|` the result is not meaningful (the
//! round-to-integer trick does not round there); NaN and infinities give NaN.

use super::coefficients::{COS_F32, COS_F64, SIN_F32, SIN_F64};

/// The proven bound of [`sincos_2pi_f32`]: each output is at most this many floats away from
/// the correctly rounded `sin 2 pi u` (resp. `cos`), for `u` in [0, 1).
pub const SINCOS_2PI_F32_MAX_ULP: u32 = 2;

/// The proven bound of [`sincos_2pi_f64`]: absolute error of each output for `u` in [0, 1).
pub const SINCOS_2PI_F64_MAX_ABS_ERROR: f64 = 2.25e-16;

/// The proven bound of [`sincos_2pi_fused_f64`]: absolute error of each output for `u` in
/// [0, 1).
pub const SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR: f64 = 1.91e-16;

/// `1.5 * 2^23`: adding it rounds an f32 of magnitude below `2^22` to an integer.
pub(crate) const ROUND_F32: f32 = 12_582_912.0;
/// `1.5 * 2^52`: adding it rounds an f64 of magnitude below `2^51` to an integer.
pub(crate) const ROUND_F64: f64 = 6_755_399_441_055_744.0;

/// `(sin 2 pi u, cos 2 pi u)` in f32; at most 2 ulp from the correctly rounded values on
/// [0, 1) (module docs: method, proof, behaviour outside [0, 1)).
#[inline(always)]
pub fn sincos_2pi_f32(u: f32) -> (f32, f32) {
    sincos_quarter_turns_f32(4.0 * u)
}

/// `(sin pi/2 x, cos pi/2 x)` in f32, `x` in quarter turns: `sincos_2pi_f32(u)` is this at the
/// (exact) `x = 4u`, with the same bounds for x in [0, 4). For callers that can fold the
/// factor 4 into a scaling they do anyway (as the samplers fold it into `2^-24`).
#[inline(always)]
pub(crate) fn sincos_quarter_turns_f32(x: f32) -> (f32, f32) {
    let m = x + ROUND_F32;
    let t = x - (m - ROUND_F32);
    let z = t * t;
    // t + t K rather than t P: the last operation adds the exact t to a correction a third
    // its size, so the correction's rounding errors count a third (1.08 uu instead of 1.81).
    let s = t + t * (SIN_F32[0] + z * (SIN_F32[1] + z * (SIN_F32[2] + z * SIN_F32[3])));
    let c = COS_F32[0] + z * (COS_F32[1] + z * (COS_F32[2] + z * (COS_F32[3] + z * COS_F32[4])));
    let q = m.to_bits();
    let swap = (q & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = ((sb & !swap) | (cb & swap)) ^ ((q & 2) << 30);
    let cos_bits = ((cb & !swap) | (sb & swap)) ^ ((q.wrapping_add(1) & 2) << 30);
    (f32::from_bits(sin_bits), f32::from_bits(cos_bits))
}

/// `(sin 2 pi u, cos 2 pi u)` in f64; absolute error at most 2.25e-16 on [0, 1) (module docs:
/// method, proof, behaviour outside [0, 1)).
#[inline(always)]
pub fn sincos_2pi_f64(u: f64) -> (f64, f64) {
    sincos_quarter_turns_f64(4.0 * u)
}

/// `(sin pi/2 x, cos pi/2 x)` in f64, `x` in quarter turns: `sincos_2pi_f64(u)` is this at the
/// (exact) `x = 4u`, with the same bounds for x in [0, 4).
#[inline(always)]
fn sincos_quarter_turns_f64(x: f64) -> (f64, f64) {
    let (t, m) = reduce_quarter_turns_f64(x);
    let z = t * t;
    let p = SIN_F64[0]
        + z * (SIN_F64[1]
            + z * (SIN_F64[2]
                + z * (SIN_F64[3] + z * (SIN_F64[4] + z * (SIN_F64[5] + z * SIN_F64[6])))));
    let c = COS_F64[0]
        + z * (COS_F64[1]
            + z * (COS_F64[2]
                + z * (COS_F64[3] + z * (COS_F64[4] + z * (COS_F64[5] + z * COS_F64[6])))));
    place_in_quadrant_f64(m, t * p, c)
}

/// `(sin 2 pi u, cos 2 pi u)` in f64 as [`sincos_2pi_f64`], with each Horner step one fused
/// multiply-add (module docs: absolute error at most 1.91e-16 on [0, 1)). Fast where `mul_add`
/// compiles to one instruction: in code inlined into a function compiled with the `fma` target
/// feature on x86-64 (`fastmath::with_fused_multiply_add`), and on aarch64. Elsewhere
/// `mul_add` calls the C library's `fma`, which IEEE 754 and C99 require to round once,
/// correctly, as the instruction does: the same bits, more slowly (glibc's is; a test checks
/// the platform's against an exact reference). Some C libraries' software `fma` has been
/// reported wrong on CPUs without FMA (the Microsoft CRT's); there the bits could differ.
#[inline(always)]
pub fn sincos_2pi_fused_f64(u: f64) -> (f64, f64) {
    sincos_quarter_turns_fused_f64(4.0 * u)
}

/// [`sincos_2pi_fused_f64`] in quarter turns, as [`sincos_quarter_turns_f64`].
#[inline(always)]
pub(crate) fn sincos_quarter_turns_fused_f64(x: f64) -> (f64, f64) {
    sincos_quarter_turns_by_f64(x, f64::mul_add)
}

/// The fused kernel with the fused multiply-add `fma(a, b, c) = RN(a b + c)` given, so that a
/// test can run it with an exact reference in place of `mul_add`.
#[inline(always)]
pub(super) fn sincos_quarter_turns_by_f64(
    x: f64,
    fma: impl Fn(f64, f64, f64) -> f64,
) -> (f64, f64) {
    let (t, m) = reduce_quarter_turns_f64(x);
    let z = t * t;
    let (mut p, mut c) = (SIN_F64[6], COS_F64[6]);
    for k in (0..6).rev() {
        p = fma(p, z, SIN_F64[k]);
        c = fma(c, z, COS_F64[k]);
    }
    place_in_quadrant_f64(m, t * p, c)
}

/// Step 1 (exact): `t = x - round(x)` in [-1/2, 1/2], and `m = x + M` whose low
/// significand bits are `round(x) mod 4`.
#[inline(always)]
fn reduce_quarter_turns_f64(x: f64) -> (f64, f64) {
    let m = x + ROUND_F64;
    (x - (m - ROUND_F64), m)
}

/// Step 3 (exact): the kernels' `(s, c)` at `t` moved to the quadrant `q mod 4` held in `m`.
#[inline(always)]
fn place_in_quadrant_f64(m: f64, s: f64, c: f64) -> (f64, f64) {
    let q = m.to_bits();
    let swap = (q & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = ((sb & !swap) | (cb & swap)) ^ ((q & 2) << 62);
    let cos_bits = ((cb & !swap) | (sb & swap)) ^ ((q.wrapping_add(1) & 2) << 62);
    (f64::from_bits(sin_bits), f64::from_bits(cos_bits))
}
