//! The batch forms of [`super::equal_area_cylindrical_fast::EqualAreaCylindricalFast`]
//! written in AVX2 and FMA intrinsics, four f64 or eight f32 directions a step, with the
//! portable bodies' results bit for bit.
//!
//! Why a hand-written form. The portable body draws a block's words into arrays, then maps
//! the block; a block's generator loop is longer than the core's reorder window, so the
//! generator's scalar chain and the map's vector arithmetic hardly overlap, and the map's
//! vector loads of words just stored cannot be forwarded from the stores. Here each step
//! draws four directions' words into registers (no memory in between) and maps them at once:
//! one step is short enough that the core runs the next step's generator beside this step's
//! map.
//!
//! Bits: each f64 lane computes the values of `direction_f64::<false>` (the exact 53-bit
//! conversion, `2 v - 1`, `2 sqrt(v (1 - v))`, the reduction to a quarter turn, the two
//! polynomials by fused multiply-adds, the quadrant), some by fewer operations that are
//! exactly equal: the scalings by powers of two folded into the conversion's fused
//! multiply-add, and the quadrant's sign moved into the radius (each rewrite is argued at
//! `directions_f64`). So the result equals the portable body and the single-sample form bit
//! for bit (tested in the sampler's module, at the edges and on random words). Each f32 lane
//! computes `direction_f32` by the same operations in the same order: the 24-bit halves
//! converted exactly, and the f32 sincos without fused operations.
//!
//! Why fewer operations in f64: on Zen 1 (AVX2 executed in 128-bit halves) the f64 step was
//! bound by its vector instructions; the rewrites, and the polynomials' coefficients read as
//! memory operands (`coefficient_lanes_f64`), took the batch from about 2.0 to about 1.5-1.9
//! times the two-uniform baseline (README, "Speed").

use crate::fastmath::{COS_F32, COS_F64, ROUND_F32, ROUND_F64, SIN_F32, SIN_F64};
use crate::geometry::Vec3;
use crate::rng::HatRng;
use rand::RngCore;
use std::arch::x86_64::*;

/// Fills `out` with the sampler's f64 directions; the tail of fewer than four goes through
/// `single`, the portable per-direction form.
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn fill_f64_avx2(
    rng: &mut HatRng,
    out: &mut [Vec3<f64>],
    single: impl Fn(u64, u64) -> Vec3<f64>,
) {
    let mut chunks = out.chunks_exact_mut(4);
    for chunk in &mut chunks {
        let w: [u64; 8] = std::array::from_fn(|_| rng.next_u64());
        let chunk: &mut [Vec3<f64>; 4] = chunk.try_into().expect("chunks of 4");
        // SAFETY: the caller's promise.
        unsafe { directions_of_words_f64(&w, chunk) };
    }
    for o in chunks.into_remainder() {
        let (a, b) = (rng.next_u64(), rng.next_u64());
        *o = single(a, b);
    }
}

/// The four directions of eight words, u and v alternating as the generator gives them.
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(super) unsafe fn directions_of_words_f64(w: &[u64; 8], out: &mut [Vec3<f64>; 4]) {
    let wu = words_in_lanes(w[0], w[2], w[4], w[6]);
    let wv = words_in_lanes(w[1], w[3], w[5], w[7]);
    let [x, y, z] = directions_f64(wu, wv);
    // Four (x, y, z) triples as twelve consecutive f64: unpack to pairs, then move halves.
    let xy_even = _mm256_unpacklo_pd(x, y); // x0 y0 | x2 y2
    let xy_odd = _mm256_unpackhi_pd(x, y); // x1 y1 | x3 y3
    let zx = _mm256_unpacklo_pd(z, xy_odd); // z0 x1 | z2 x3
    let yz = _mm256_unpackhi_pd(xy_odd, z); // y1 z1 | y3 z3
    let p = out.as_mut_ptr() as *mut f64;
    // SAFETY: `out` is four [f64; 3], twelve consecutive f64.
    unsafe {
        _mm256_storeu_pd(p, _mm256_permute2f128_pd(xy_even, zx, 0x20));
        _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd(yz, xy_even, 0x30));
        _mm256_storeu_pd(p.add(8), _mm256_permute2f128_pd(zx, yz, 0x31));
    }
}

/// `[w0, w1, w2, w3]` in the four 64-bit lanes of a vector.
///
/// Each word enters a vector register by an opaque move (`vmovq` in `asm!`), so that the
/// compiler cannot fold the lanes back into the scalars: given `_mm256_set_epi64x` of the
/// generator's words, it has at times assembled the vector through the stack, one word
/// stored and then a wider load across it, and each step then waited on a failed
/// store-to-load forwarding (the f64 fill at half speed, `cargo bench --bench sampling --
/// sphere-f64`, with the same source compiled twice).
#[inline(always)]
unsafe fn words_in_lanes(w0: u64, w1: u64, w2: u64, w3: u64) -> __m256i {
    let lo = _mm_unpacklo_epi64(word_in_register(w0), word_in_register(w1));
    let hi = _mm_unpacklo_epi64(word_in_register(w2), word_in_register(w3));
    _mm256_inserti128_si256::<1>(_mm256_castsi128_si256(lo), hi)
}

/// `w` in the low lane of a vector register, by one `vmovq` the compiler cannot see into.
#[inline(always)]
unsafe fn word_in_register(w: u64) -> __m128i {
    let x: __m128i;
    // SAFETY: a register-to-register move; no memory, stack or flags are touched.
    unsafe {
        std::arch::asm!(
            "vmovq {x}, {w}",
            x = lateout(xmm_reg) x,
            w = in(reg) w,
            options(pure, nomem, nostack, preserves_flags)
        )
    };
    x
}

/// The 53-bit integers `n = w >> 11` of four words as the float `m` with the bits
/// `2^52 | n`, and a mask that is all ones in the lanes where bit 52 of `n` is clear.
///
/// The bits `2^52 | n` are the float `2^52 + (n mod 2^52)`: that is `n` itself where bit 52
/// is set, and `n + 2^52` where it is clear. So `n s - a = m s - (a + [clear] 2^52 s)` for any
/// `s` and `a`; with `s` a power of two and `a + [clear] 2^52 s` a float, one fused
/// multiply-add rounds the exact `n s - a` once, as the portable body's exact conversion, its
/// exact scaling and its rounded subtraction do (`dispatch::int53_to_f64` is the same trick).
#[inline(always)]
unsafe fn integer_as_float_f64(w: __m256i) -> (__m256d, __m256d) {
    let n = _mm256_srli_epi64::<11>(w);
    let m = _mm256_or_si256(_mm256_set1_epi64x(0x4330_0000_0000_0000), n);
    let bit_52_clear = _mm256_sub_epi64(_mm256_srli_epi64::<52>(n), _mm256_set1_epi64x(1));
    (_mm256_castsi256_pd(m), _mm256_castsi256_pd(bit_52_clear))
}

/// Four directions from the words for u and v, as `direction_f64` lane by lane.
///
/// The portable body's values by fewer operations, each rewrite exact (so the bits are the
/// same, tested against `direction_f64` at the edges and on random words):
/// - `4u = n_u 2^-51` and `2v = n_v 2^-52` are one fused multiply-add each from
///   [`integer_as_float_f64`] (both exact, as in the portable body).
/// - `z = 2v - 1` is exact, and so is the portable `RN(RN(2 v) - 1)`.
/// - `r = sqrt(2v (2 - 2v))`: with the exact factors 4 in the product and 2 outside the root,
///   `RN(sqrt(RN(4 v (1 - v)))) = 2 RN(sqrt(RN(v (1 - v))))`, the portable `2 sqrt(v (1 - v))`
///   (no underflow: `v (1 - v)` is 0 or at least about `2^-53`).
/// - The quadrant: `(sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s)` for `q mod 4 = 0..3` is
///   `(a, b) = (s, c)` or `(c, -s)` by bit 0 of `q`, both negated by bit 1. The negation goes
///   into `r` instead, `r (-a) = (-r) a` bit for bit (the sign of a product is the exclusive or
///   of its factors' signs; the magnitude is rounded the same), which saves a sign flip a
///   result.
#[inline(always)]
unsafe fn directions_f64(wu: __m256i, wv: __m256i) -> [__m256d; 3] {
    let (mu, clear_u) = integer_as_float_f64(wu);
    let (mv, clear_v) = integer_as_float_f64(wv);
    let quarter_turns = _mm256_fmsub_pd(
        mu,
        _mm256_set1_pd(1.0 / (1u64 << 51) as f64),
        _mm256_and_pd(clear_u, _mm256_set1_pd(2.0)),
    );
    let two_v = _mm256_fmsub_pd(
        mv,
        _mm256_set1_pd(1.0 / (1u64 << 52) as f64),
        _mm256_and_pd(clear_v, _mm256_set1_pd(1.0)),
    );
    let z = _mm256_sub_pd(two_v, _mm256_set1_pd(1.0));
    let r = _mm256_sqrt_pd(_mm256_mul_pd(
        two_v,
        _mm256_sub_pd(_mm256_set1_pd(2.0), two_v),
    ));
    let (s, c, m) = sincos_kernels_f64(quarter_turns);
    // Bit 0 of `q` in the sign bit selects (c, -s); bit 1 negates.
    let q = _mm256_castpd_si256(m);
    let sign = _mm256_set1_pd(-0.0);
    let swap = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(q));
    let half_turn = _mm256_and_pd(_mm256_castsi256_pd(_mm256_slli_epi64::<62>(q)), sign);
    let sin = _mm256_blendv_pd(s, c, swap);
    let cos = _mm256_blendv_pd(c, _mm256_xor_pd(s, sign), swap);
    let r = _mm256_xor_pd(r, half_turn);
    [_mm256_mul_pd(r, cos), _mm256_mul_pd(r, sin), z]
}

/// `fastmath::sincos_quarter_turns_fused_f64` in four lanes before its quadrant step: the
/// kernels `s = sin(pi/2 t)`, `c = cos(pi/2 t)` of the reduced `t`, and `m = x + 1.5 2^52`,
/// whose low bits are `q mod 4`.
#[inline(always)]
unsafe fn sincos_kernels_f64(x: __m256d) -> (__m256d, __m256d, __m256d) {
    let round = _mm256_set1_pd(ROUND_F64);
    let m = _mm256_add_pd(x, round);
    let t = _mm256_sub_pd(x, _mm256_sub_pd(m, round));
    let zz = _mm256_mul_pd(t, t);
    let (mut p, mut c) = (coefficient_lanes_f64(12), coefficient_lanes_f64(13));
    for k in (0..6).rev() {
        p = _mm256_fmadd_pd(p, zz, coefficient_lanes_f64(2 * k));
        c = _mm256_fmadd_pd(c, zz, coefficient_lanes_f64(2 * k + 1));
    }
    (_mm256_mul_pd(t, p), c, m)
}

/// The f64 sincos coefficients, each in four lanes: `SIN_F64[k]` at `2k`, `COS_F64[k]` at
/// `2k + 1`.
#[repr(C, align(32))]
struct CoefficientLanesF64([[f64; 4]; 14]);

static COEFFICIENT_LANES_F64: CoefficientLanesF64 = {
    let mut t = [[0.0; 4]; 14];
    let mut k = 0;
    while k < 7 {
        t[2 * k] = [SIN_F64[k]; 4];
        t[2 * k + 1] = [COS_F64[k]; 4];
        k += 1;
    }
    CoefficientLanesF64(t)
};

/// Coefficient `k` of [`COEFFICIENT_LANES_F64`], read through a pointer the compiler cannot
/// see through.
///
/// Why: given the constants, the compiler makes each a broadcast from one scalar (a separate
/// `vbroadcastsd` before each of the 14 fused multiply-adds, as AVX2 has no broadcast
/// operand); read from this table, each is the fused multiply-add's own memory operand.
#[inline(always)]
unsafe fn coefficient_lanes_f64(k: usize) -> __m256d {
    let mut p: *const f64 = COEFFICIENT_LANES_F64.0.as_ptr().cast();
    // SAFETY: an empty instruction that passes the pointer through a register; no memory,
    // stack or flags are touched (the pointer is not read there, hence `nomem`).
    #[allow(clippy::pointers_in_nomem_asm_block)]
    unsafe {
        std::arch::asm!("/* {p} */", p = inout(reg) p, options(pure, nomem, nostack, preserves_flags))
    };
    // SAFETY: `p` is the table's address, unchanged, 32-byte aligned; `k < 14` is each
    // caller's constant.
    unsafe { _mm256_load_pd(p.add(4 * k)) }
}

/// Fills `out` with the sampler's f32 directions, eight a step; the tail of fewer than eight
/// goes through `single`, the portable per-direction form (from a word's two halves).
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn fill_f32_avx2(
    rng: &mut HatRng,
    out: &mut [Vec3<f32>],
    single: impl Fn(u32, u32) -> Vec3<f32>,
) {
    let mut chunks = out.chunks_exact_mut(8);
    for chunk in &mut chunks {
        let w: [u64; 8] = std::array::from_fn(|_| rng.next_u64());
        let chunk: &mut [Vec3<f32>; 8] = chunk.try_into().expect("chunks of 8");
        // SAFETY: the caller's promise.
        unsafe { directions_of_words_f32(&w, chunk) };
    }
    for o in chunks.into_remainder() {
        let w = rng.next_u64();
        *o = single((w >> 32) as u32, w as u32);
    }
}

/// The eight directions of eight words, one a direction (u from its high half, v from its low).
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(super) unsafe fn directions_of_words_f32(w: &[u64; 8], out: &mut [Vec3<f32>; 8]) {
    let a = words_in_lanes(w[0], w[1], w[2], w[3]);
    let b = words_in_lanes(w[4], w[5], w[6], w[7]);
    // Low and high halves of the words, in 128-bit lanes as (0 1 4 5 | 2 3 6 7); the
    // 64-bit permutation puts them in order 0..8.
    let (af, bf) = (_mm256_castsi256_ps(a), _mm256_castsi256_ps(b));
    let in_order =
        |v: __m256| _mm256_castpd_ps(_mm256_permute4x64_pd::<0b11_01_10_00>(_mm256_castps_pd(v)));
    let lo = _mm256_castps_si256(in_order(_mm256_shuffle_ps::<0b10_00_10_00>(af, bf)));
    let hi = _mm256_castps_si256(in_order(_mm256_shuffle_ps::<0b11_01_11_01>(af, bf)));
    let [x, y, z] = directions_f32(hi, lo);
    // Eight (x, y, z) triples as 24 consecutive f32: within each 128-bit lane the four
    // triples of that lane's directions (three vectors' worth), then whole lanes moved.
    let xy = _mm256_unpacklo_ps(x, y); // x0 y0 x1 y1 (per lane)
    let xy_hi = _mm256_unpackhi_ps(x, y); // x2 y2 x3 y3
    let zx = _mm256_shuffle_ps::<0b01_01_00_00>(z, x); // z0 z0 x1 x1
    let yz = _mm256_shuffle_ps::<0b01_01_01_01>(y, z); // y1 y1 z1 z1
    let zx3 = _mm256_shuffle_ps::<0b11_11_10_10>(z, x); // z2 z2 x3 x3
    let yz3 = _mm256_shuffle_ps::<0b11_11_11_11>(y, z); // y3 y3 z3 z3
    let o0 = _mm256_shuffle_ps::<0b10_00_01_00>(xy, zx); // x0 y0 z0 x1
    let o1 = _mm256_shuffle_ps::<0b01_00_10_00>(yz, xy_hi); // y1 z1 x2 y2
    let o2 = _mm256_shuffle_ps::<0b10_00_10_00>(zx3, yz3); // z2 x3 y3 z3
    let p = out.as_mut_ptr() as *mut f32;
    // SAFETY: `out` is eight [f32; 3], 24 consecutive f32.
    unsafe {
        _mm256_storeu_ps(p, _mm256_permute2f128_ps::<0x20>(o0, o1));
        _mm256_storeu_ps(p.add(8), _mm256_permute2f128_ps::<0x30>(o2, o0));
        _mm256_storeu_ps(p.add(16), _mm256_permute2f128_ps::<0x31>(o1, o2));
    }
}

/// Eight f32 directions from the words' high (u) and low (v) halves, as `direction_f32`.
#[inline(always)]
unsafe fn directions_f32(hi: __m256i, lo: __m256i) -> [__m256; 3] {
    let quarter_turns = _mm256_mul_ps(
        _mm256_cvtepi32_ps(_mm256_srli_epi32::<8>(hi)),
        _mm256_set1_ps(1.0 / (1u32 << 22) as f32),
    );
    let v = _mm256_mul_ps(
        _mm256_cvtepi32_ps(_mm256_srli_epi32::<8>(lo)),
        _mm256_set1_ps(1.0 / (1u32 << 24) as f32),
    );
    let one = _mm256_set1_ps(1.0);
    let two = _mm256_set1_ps(2.0);
    let z = _mm256_sub_ps(_mm256_mul_ps(two, v), one);
    let r = _mm256_mul_ps(two, _mm256_sqrt_ps(_mm256_mul_ps(v, _mm256_sub_ps(one, v))));
    let (s, c) = sincos_quarter_turns_f32(quarter_turns);
    [_mm256_mul_ps(r, c), _mm256_mul_ps(r, s), z]
}

/// `fastmath::sincos_quarter_turns_f32` in eight lanes: Horner by separate products and sums.
#[inline(always)]
unsafe fn sincos_quarter_turns_f32(x: __m256) -> (__m256, __m256) {
    let round = _mm256_set1_ps(ROUND_F32);
    let m = _mm256_add_ps(x, round);
    let t = _mm256_sub_ps(x, _mm256_sub_ps(m, round));
    let zz = _mm256_mul_ps(t, t);
    let horner = |c: &[f32]| {
        let mut p = _mm256_set1_ps(c[c.len() - 1]);
        for &ck in c[..c.len() - 1].iter().rev() {
            p = _mm256_add_ps(_mm256_set1_ps(ck), _mm256_mul_ps(zz, p));
        }
        p
    };
    let s = _mm256_add_ps(t, _mm256_mul_ps(t, horner(&SIN_F32)));
    let c = horner(&COS_F32);
    let q = _mm256_castps_si256(m);
    let one = _mm256_set1_epi32(1);
    let two = _mm256_set1_epi32(2);
    let swap = _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_and_si256(q, one));
    let (sb, cb) = (_mm256_castps_si256(s), _mm256_castps_si256(c));
    let sin_bits = _mm256_xor_si256(
        _mm256_or_si256(_mm256_andnot_si256(swap, sb), _mm256_and_si256(cb, swap)),
        _mm256_slli_epi32::<30>(_mm256_and_si256(q, two)),
    );
    let cos_bits = _mm256_xor_si256(
        _mm256_or_si256(_mm256_andnot_si256(swap, cb), _mm256_and_si256(sb, swap)),
        _mm256_slli_epi32::<30>(_mm256_and_si256(_mm256_add_epi32(q, one), two)),
    );
    (_mm256_castsi256_ps(sin_bits), _mm256_castsi256_ps(cos_bits))
}
