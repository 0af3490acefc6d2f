//! sincos_2pi against a reference that avoids the rounding of `2 pi u`, on > 1e7 points each.
//!
//! Reference: `2 pi u = a + b` with `a = fl(TAU u)` and `b = (TAU_HI u - a) + TAU_LO u` (the
//! first part exact by FMA; `|2 pi u - a - b| < 1e-30`), then
//! `sin(2 pi u) = sin a + b cos a`, `cos(2 pi u) = cos a - b sin a` up to `b^2 < 1e-30`,
//! kept as unevaluated pairs. Its error is then libm's: glibc documents `sin` and `cos` in
//! double to within 1 ulp (glibc manual, "Known Maximum Errors in Math Functions"), which is
//! at most `2^-53` absolute for values of magnitude below 1, so the f64 test allows
//! `REF_ALLOWANCE = 2^-53 + 1e-30` on top of the proven bound. For f32 the reference's
//! relative error (< 2^-52) is far below an f32 ulp; the proof's margin (`rho < 2 uu` with
//! rho <= 1.32 uu) also covers a reference rounded the other way at a tie.

use super::*;
use crate::rng::{chunk_rng, uniform_f64};
use rand::RngCore;

const TAU_HI: f64 = std::f64::consts::TAU;
/// `2 pi - TAU_HI`, rounded.
const TAU_LO: f64 = 2.449_293_598_294_706_4e-16;
const REF_ALLOWANCE: f64 = 1.110_223_024_625_156_5e-16 + 1e-30;

/// `((sin_hi, sin_lo), (cos_hi, cos_lo))` of `2 pi u`.
fn reference(u: f64) -> ((f64, f64), (f64, f64)) {
    let a = TAU_HI * u;
    let b = TAU_HI.mul_add(u, -a) + TAU_LO * u;
    let (s, c) = a.sin_cos();
    ((s, b * c), (c, -b * s))
}

/// Position of an f32 on the ordered grid of floats (+0 and -0 both 0), so that the
/// difference of two positions counts the floats between them.
fn grid_index(x: f32) -> i64 {
    let b = x.to_bits();
    if b >> 31 == 1 {
        -((b & 0x7fff_ffff) as i64)
    } else {
        b as i64
    }
}

/// Floats between the f32 result and the correctly rounded reference.
fn ulp_steps(got: f32, reference: (f64, f64)) -> u64 {
    let r = (reference.0 + reference.1) as f32;
    (grid_index(got) - grid_index(r)).unsigned_abs()
}

#[derive(Default)]
struct F32Errors {
    max_steps: u64,
    at: f32,
    off_by_one: u64,
    max_pythagoras: f64,
    n: u64,
}

impl F32Errors {
    fn add(&mut self, u: f32) {
        let (s, c) = sincos_2pi_f32(u);
        let (rs, rc) = reference(u as f64);
        let steps = ulp_steps(s, rs).max(ulp_steps(c, rc));
        if steps > self.max_steps {
            self.max_steps = steps;
            self.at = u;
        }
        self.off_by_one += (steps > 0) as u64;
        let (s, c) = (s as f64, c as f64);
        self.max_pythagoras = self.max_pythagoras.max((s * s + c * c - 1.0).abs());
        self.n += 1;
    }
}

/// The largest errors seen of one f64 kernel (`sincos_2pi_f64` or `sincos_2pi_fused_f64`).
struct F64Errors {
    kernel: fn(f64) -> (f64, f64),
    max_abs: f64,
    at: f64,
    max_pythagoras: f64,
    n: u64,
}

impl F64Errors {
    fn of(kernel: fn(f64) -> (f64, f64)) -> Self {
        F64Errors {
            kernel,
            max_abs: 0.0,
            at: 0.0,
            max_pythagoras: 0.0,
            n: 0,
        }
    }

    fn add(&mut self, u: f64) {
        let (s, c) = (self.kernel)(u);
        let (rs, rc) = reference(u);
        let e = ((s - rs.0) - rs.1).abs().max(((c - rc.0) - rc.1).abs());
        if e > self.max_abs {
            self.max_abs = e;
            self.at = u;
        }
        self.max_pythagoras = self.max_pythagoras.max((s * s + c * c - 1.0).abs());
        self.n += 1;
    }
}

/// The positive floats just below and above `x > 0` (`next_down`/`next_up` need Rust 1.86).
fn neighbours_f32(x: f32) -> [f32; 2] {
    [
        f32::from_bits(x.to_bits() - 1),
        f32::from_bits(x.to_bits() + 1),
    ]
}

fn neighbours_f64(x: f64) -> [f64; 2] {
    [
        f64::from_bits(x.to_bits() - 1),
        f64::from_bits(x.to_bits() + 1),
    ]
}

/// 0, the smallest subnormal, the smallest normal, and k/8 and its neighbours up to 1 - ulp.
fn edges_f32() -> Vec<f32> {
    let mut v = vec![
        0.0,
        f32::from_bits(1),
        f32::MIN_POSITIVE,
        neighbours_f32(1.0)[0],
    ];
    for k in 1..8 {
        let x = k as f32 / 8.0;
        v.push(x);
        v.extend(neighbours_f32(x));
    }
    v
}

fn edges_f64() -> Vec<f64> {
    let mut v = vec![
        0.0,
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        neighbours_f64(1.0)[0],
    ];
    for k in 1..8 {
        let x = k as f64 / 8.0;
        v.push(x);
        v.extend(neighbours_f64(x));
    }
    v
}

#[test]
fn coefficients_are_the_scripts_bit_patterns() {
    use super::coefficients::{COS_F32, COS_F64, SIN_F32, SIN_F64};
    // tools/sincos_remez.out
    assert_eq!(
        SIN_F32.map(f32::to_bits),
        [0x3f121fb5, 0xbf255dce, 0x3da32a23, 0xbb95e516]
    );
    assert_eq!(
        COS_F32.map(f32::to_bits),
        [0x3f800000, 0xbf9de9e6, 0x3e81e0d8, 0xbcaad95b, 0x3a6a7bf7]
    );
    assert_eq!(
        SIN_F64.map(f64::to_bits),
        [
            0x3ff921fb54442d18,
            0xbfe4abbce625be06,
            0x3fb466bc67754a63,
            0xbf732d2ccdf7c450,
            0x3f250782cec0b2a6,
            0xbece2fe094cfec5d,
            0x3e6e33135a4bb10c
        ]
    );
    assert_eq!(
        COS_F64.map(f64::to_bits),
        [
            0x3ff0000000000000,
            0xbff3bd3cc9be459d,
            0x3fd03c1f081b0df1,
            0xbf955d3c7dc398e3,
            0x3f4e1f4fb7f92933,
            0xbefa6c9c801fee88,
            0x3e9f3dc1933ee33b
        ]
    );
}

#[test]
fn quadrant_points_are_exact() {
    let cases = [
        (0.0, (0.0, 1.0)),
        (0.25, (1.0, 0.0)),
        (0.5, (0.0, -1.0)),
        (0.75, (-1.0, 0.0)),
    ];
    for (u, (s, c)) in cases {
        assert_eq!(sincos_2pi_f32(u as f32), (s as f32, c as f32), "u = {u}");
        assert_eq!(sincos_2pi_f64(u), (s, c), "u = {u}");
        assert_eq!(sincos_2pi_fused_f64(u), (s, c), "u = {u}");
    }
}

#[test]
fn f32_within_two_ulp_of_correct_rounding() {
    let mut e = F32Errors::default();
    // Every input the f32 samplers can produce: k 2^-24, k < 2^24 (rng::f32_from_bits).
    for k in 0..1u32 << 24 {
        e.add(k as f32 / (1u32 << 24) as f32);
    }
    // Random bit patterns below 1.0: every binade down to the subnormals.
    let mut rng = chunk_rng(5, 32, 0);
    for _ in 0..2_000_000 {
        e.add(f32::from_bits(rng.next_u32() % 0x3f80_0000));
    }
    for u in edges_f32() {
        e.add(u);
    }
    println!(
        "f32: {} points, max {} ulp at u = {:e}, {} not correctly rounded, max |s^2+c^2-1| = {:e}",
        e.n, e.max_steps, e.at, e.off_by_one, e.max_pythagoras
    );
    assert!(e.n >= 10_000_000);
    assert!(
        e.max_steps <= SINCOS_2PI_F32_MAX_ULP as u64,
        "u = {:e}",
        e.at
    );
    // s = S (1 + a), |a| <= uu (1 + rho) + rho < 2.32 uu with rho <= 1.32 uu (module docs),
    // the same for c; so |s^2 + c^2 - 1| <= 2 * 2.32 uu + (2.32 uu)^2, plus 2^-52 for the sum.
    let uu = 2f64.powi(-24);
    assert!(e.max_pythagoras <= 4.65 * uu + 2f64.powi(-52));
}

/// Every kind of input: uniforms as the samplers make them, random bit patterns down to the
/// subnormals, a regular sweep, 100 000 consecutive floats on each side of every k/8, edges.
fn f64_errors(kernel: fn(f64) -> (f64, f64)) -> F64Errors {
    let mut e = F64Errors::of(kernel);
    let mut rng = chunk_rng(5, 64, 0);
    for _ in 0..5_000_000 {
        e.add(uniform_f64(&mut rng));
    }
    for _ in 0..2_000_000 {
        e.add(f64::from_bits(rng.next_u64() % 0x3ff0_0000_0000_0000));
    }
    for k in 0..1u64 << 21 {
        e.add(k as f64 / (1u64 << 21) as f64);
    }
    for k in 0..=8u32 {
        let x = (k as f64 / 8.0).to_bits();
        for d in 1..=100_000u64 {
            if k > 0 {
                e.add(f64::from_bits(x - d));
            }
            if k < 8 {
                e.add(f64::from_bits(x + d));
            }
        }
    }
    for u in edges_f64() {
        e.add(u);
    }
    e
}

/// The checks of one f64 kernel against its proven bound `b`.
fn assert_f64_within(name: &str, e: &F64Errors, b: f64) {
    println!(
        "{name}: {} points, max abs error {:e} at u = {:e}, max |s^2+c^2-1| = {:e}",
        e.n, e.max_abs, e.at, e.max_pythagoras
    );
    assert!(e.n >= 10_000_000);
    assert!(e.max_abs <= b + REF_ALLOWANCE, "{name}: u = {:e}", e.at);
    // |s - S|, |c - C| <= B: |s^2 + c^2 - 1| <= 2 B (|S| + |C|) + 2 B^2 <= 2 sqrt(2) B + 2 B^2,
    // plus the f64 evaluation of s s + c c - 1 (two roundings of size <= 1: 2 * 2^-53).
    assert!(e.max_pythagoras <= 2.0 * 2f64.sqrt() * b + 2.0 * b * b + 2f64.powi(-52));
}

#[test]
fn f64_within_proven_bound() {
    const { assert!(SINCOS_2PI_F64_MAX_ABS_ERROR + REF_ALLOWANCE < 1e-15) };
    let e = f64_errors(sincos_2pi_f64);
    assert_f64_within("f64", &e, SINCOS_2PI_F64_MAX_ABS_ERROR);
}

#[test]
fn fused_f64_within_proven_bound() {
    const { assert!(SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR < SINCOS_2PI_F64_MAX_ABS_ERROR) };
    // The kernel goes in as a function pointer, so it runs as compiled for the crate's target
    // (on x86-64 without the `fma` feature: the C library's `fma`); that its fused operations
    // are the exactly rounded ones is `fused_kernel_rounds_like_an_exact_fma`. The allowance
    // for the libm reference (1 ulp of sin, 1.1e-16) is larger than the gap between this bound
    // and the plain kernel's, so this test checks the bound, not that the kernel is fused.
    let e = f64_errors(sincos_2pi_fused_f64);
    assert_f64_within("fused f64", &e, SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR);
}

/// `(m, e)` with `x = m 2^e` exactly, for finite `x` (`m` signed, subnormals included).
fn integer_and_exponent(x: f64) -> (num_bigint::BigInt, i64) {
    let bits = x.to_bits();
    let field = ((bits >> 52) & 0x7ff) as i64;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if field == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, field - 1075)
    };
    let m = num_bigint::BigInt::from(m);
    (if x.is_sign_negative() { -m } else { m }, e)
}

/// `RN(a b + c)`, rounded once to nearest with ties to even, from the exact value as a big
/// integer times a power of two: an `fma` that shares no code with the C library's or the
/// CPU's. For finite operands whose result is finite and not an exact zero (the kernel's: its
/// coefficients are nonzero and far from one another's negatives).
fn exact_fma(a: f64, b: f64, c: f64) -> f64 {
    use num_bigint::{BigInt, Sign};
    let ((ma, ea), (mb, eb), (mc, ec)) = (
        integer_and_exponent(a),
        integer_and_exponent(b),
        integer_and_exponent(c),
    );
    let e0 = (ea + eb).min(ec);
    let sum: BigInt = ((ma * mb) << (ea + eb - e0) as usize) + (mc << (ec - e0) as usize);
    let (sign, magnitude) = sum.into_parts();
    assert!(sign != Sign::NoSign, "an exact zero: {a} {b} {c}");
    // The result's last bit: 53 bits below the top, but not below the subnormals' 2^-1074.
    let lsb = (e0 + magnitude.bits() as i64 - 53).max(-1074);
    let mut q = magnitude.clone();
    if lsb > e0 {
        let shift = (lsb - e0) as usize;
        q = &magnitude >> shift;
        let rest = &magnitude - (&q << shift);
        let half = num_bigint::BigUint::from(1u8) << (shift - 1);
        if rest > half || (rest == half && q.bit(0)) {
            q += 1u8;
        }
    } else {
        q <<= (e0 - lsb) as usize;
    }
    assert!(
        q.bits() <= 54 && lsb + 53 <= 1023,
        "out of range: {a} {b} {c}"
    );
    // q <= 2^53 and the power of two are exact, so is their product: the value is an f64.
    let q = q.iter_u64_digits().next().unwrap_or(0) as f64;
    let power = if lsb >= -1022 {
        f64::from_bits(((lsb + 1023) as u64) << 52)
    } else {
        f64::from_bits(1u64 << (lsb + 1074))
    };
    let magnitude = q * power;
    if sign == Sign::Minus {
        -magnitude
    } else {
        magnitude
    }
}

#[test]
fn exact_fma_rounds_as_the_definition_says() {
    // Cases whose rounding is known: exact, a tie to even either way, just off a tie.
    let eps = f64::EPSILON;
    assert_eq!(exact_fma(3.0, 5.0, 1.0), 16.0);
    assert_eq!(exact_fma(1.0 + eps, 1.0 - eps, f64::from_bits(1)), 1.0);
    assert_eq!(exact_fma(1.0, 1.0, eps / 2.0), 1.0); // tie, to the even 1.0
    assert_eq!(exact_fma(1.0 + eps, 1.0, eps / 2.0), 1.0 + 2.0 * eps); // tie, to even
    assert_eq!(exact_fma(1.0, 1.0, eps / 2.0 + eps * eps), 1.0 + eps); // past the tie
    assert_eq!(exact_fma(1.0 + eps, 1.0 + eps, -1.0), 2.0 * eps + eps * eps);
    assert_eq!(exact_fma(-2.0, 3.0, 1.0), -5.0);
    assert_eq!(exact_fma(1e-300, 1e-20, 5e-324), 1e-300f64 * 1e-20 + 5e-324);
}

#[test]
fn fused_kernel_rounds_like_an_exact_fma() {
    // The kernel as the samplers run it (`mul_add`: here the C library's `fma`, or the
    // instruction inside `with_fused_multiply_add`) against the same kernel with every fused
    // step computed exactly and rounded once, bit for bit.
    let mut rng = chunk_rng(5, 65, 0);
    let mut us: Vec<f64> = (0..100_000).map(|_| uniform_f64(&mut rng)).collect();
    us.extend(edges_f64());
    for &u in &us {
        let want = super::sincos_2pi::sincos_quarter_turns_by_f64(4.0 * u, exact_fma);
        let got = sincos_2pi_fused_f64(u);
        assert_eq!(
            (got.0.to_bits(), got.1.to_bits()),
            (want.0.to_bits(), want.1.to_bits()),
            "u = {u:e}"
        );
    }
    let fused: Vec<(f64, f64)> = crate::fastmath::with_fused_multiply_add(|| {
        us.iter().map(|&u| sincos_2pi_fused_f64(u)).collect()
    });
    let plain: Vec<(f64, f64)> = us.iter().map(|&u| sincos_2pi_fused_f64(u)).collect();
    assert_eq!(fused, plain);
}

#[test]
fn periodic_outside_the_unit_interval() {
    let mut rng = chunk_rng(5, 99, 0);
    let mut e64 = F64Errors::of(sincos_2pi_f64);
    let mut fused64 = F64Errors::of(sincos_2pi_fused_f64);
    let mut e32 = F32Errors::default();
    for _ in 0..100_000 {
        let u = 8.0 * uniform_f64(&mut rng) - 4.0;
        e64.add(u);
        fused64.add(u);
        e32.add(u as f32);
    }
    assert!(e64.max_abs <= SINCOS_2PI_F64_MAX_ABS_ERROR + REF_ALLOWANCE);
    assert!(fused64.max_abs <= SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR + REF_ALLOWANCE);
    assert!(e32.max_steps <= SINCOS_2PI_F32_MAX_ULP as u64);
    let (s, c) = sincos_2pi_f64(-0.25);
    assert_eq!((s, c), (-1.0, 0.0));
}

#[test]
fn non_finite_inputs_give_nan() {
    for u in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sincos_2pi_f64(u);
        assert!(s.is_nan() && c.is_nan(), "u = {u}");
        let (s, c) = sincos_2pi_fused_f64(u);
        assert!(s.is_nan() && c.is_nan(), "u = {u}");
        let (s, c) = sincos_2pi_f32(u as f32);
        assert!(s.is_nan() && c.is_nan(), "u = {u}");
    }
}

/// Every f32 in [0, 1) (1.07e9 values): `cargo test --release -- --ignored exhaustive`.
#[test]
#[ignore = "exhaustive, about a minute on 2 cores"]
fn exhaustive_f32() {
    use rayon::prelude::*;
    let top = 0x3f80_0000u32;
    let chunk = 1u32 << 22;
    let results: Vec<(u64, u32, u64)> = (0..top.div_ceil(chunk))
        .into_par_iter()
        .map(|i| {
            let mut e = F32Errors::default();
            for b in i * chunk..((i + 1) * chunk).min(top) {
                e.add(f32::from_bits(b));
            }
            (e.max_steps, e.at.to_bits(), e.off_by_one)
        })
        .collect();
    let max = results.iter().map(|r| r.0).max().unwrap();
    let wrong: u64 = results.iter().map(|r| r.2).sum();
    let at = results
        .iter()
        .find(|r| r.0 == max)
        .map(|r| f32::from_bits(r.1));
    println!("exhaustive f32: max {max} ulp (at {at:?}), {wrong} of {top} not correctly rounded");
    assert!(max <= SINCOS_2PI_F32_MAX_ULP as u64);
}
