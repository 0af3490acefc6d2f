//! The equal-area cylindrical map with a polynomial sincos, and batch forms that vectorize.
//!
//! Same map as [`crate::maps::EqualAreaCylindrical`] (Lambert's cylindrical equal-area,
//! Archimedes' hat-box theorem): `z = 2v - 1`, `r = 2 sqrt(v (1 - v))` (= `sqrt(1 - z^2)`
//! without its cancellation at the poles), `(x, y) = r (cos 2 pi u, sin 2 pi u)`, area element
//! `4 pi`, so for uniform (u, v) the pdf is `1 / (4 pi)` on the whole sphere. The only change
//! is `(sin, cos)(2 pi u)` by [`crate::fastmath::sincos_2pi_fused_f64`] / `sincos_2pi_f32`
//! (at most 1.91e-16 absolute, resp. 2 ulp, proven there) instead of the library `sin_cos` of
//! `TAU * u`.
//!
//! Uniforms: two per sample, u first, then v; in f64 each from one 64-bit output
//! ([`crate::rng::f64_from_bits`]), in f32 both from one output, u from its high half and v
//! from its low half ([`crate::rng::uniform_pair_f32`]). The batch forms draw exactly the same
//! outputs in the same order, so `fill_*` equals repeated `sample_*` bit for bit.
//!
//! # Batch form
//!
//! The generator is sequential, the map is not. The portable batch body (the baseline and
//! AVX-512 variants) first draws a block of `BLOCK_F64` (16) samples' raw words into arrays (a
//! scalar loop), then maps the block in a separate loop with no branches and no calls, which
//! the compiler vectorizes (checked in the assembly: packed `vmulpd`/`vaddpd`/`vsqrtpd` on zmm
//! registers, `vcvtqq2pd` for the uniforms, no calls). The AVX2 variant is written by hand
//! (below). On x86-64 the batch forms are compiled for AVX-512, AVX2 with FMA and the
//! baseline and chosen at run time (`samplers::dispatch`). Every variant computes the
//! same IEEE operations with the same roundings, so the results do not depend on the CPU:
//! Rust never contracts `a * b + c` by itself, and the f64 sincos's explicit fused
//! multiply-adds round once wherever they run (one instruction with FMA; the C library's
//! `fma` in the baseline variant, and in the single-sample forms on a CPU without FMA).
//!
//! The AVX2 variants of the batch forms are written in intrinsics
//! (`equal_area_cylindrical_fast_avx2`): four f64 or eight f32 directions a step, their words
//! drawn into registers, so that the generator of one step overlaps the map of the one before
//! (a block of the portable body is too long for that). Same operations, same bits (tested).
//!
//! The f64 sincos is the fused one because its Horner chains are the bulk of the map's
//! floating-point work: twelve fused operations a direction instead of twelve products and
//! twelve sums. On this project's AVX2 machine that takes the batch from 1.9x to 1.7x the
//! two-uniform baseline (README, "Speed").

use super::dispatch::{dispatched, int53_to_f64};
use crate::fastmath::{
    sincos_quarter_turns_f32, sincos_quarter_turns_fused_f64, with_fused_multiply_add,
};
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::samplers::{Sampler, SamplerInfo, Uniforms};
use crate::targets::Target;
use rand::RngCore;

/// Samples per block of the portable f64 batch body: 8 and 16 were the fastest of 4 to 64
/// (before the AVX2 variant was written by hand, measured with it on AVX2).
pub(crate) const BLOCK_F64: usize = 16;
/// Samples per block of the portable f32 batch body: four 16-lane vectors, the fastest size.
pub(crate) const BLOCK_F32: usize = 64;

/// The note's map with the polynomial sincos; registry name `equal-area-cylindrical-fast`.
#[derive(Clone, Debug)]
pub struct EqualAreaCylindricalFast {
    info: SamplerInfo,
}

impl EqualAreaCylindricalFast {
    /// The registry name.
    pub const NAME: &'static str = "equal-area-cylindrical-fast";

    /// The sampler; it takes no parameters.
    pub fn new() -> Self {
        EqualAreaCylindricalFast {
            info: SamplerInfo {
                name: Self::NAME.to_string(),
                claims: Target::UniformSphere,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Fixed(2),
                map: Some("equal-area-cylindrical"),
            },
        }
    }
}

impl Default for EqualAreaCylindricalFast {
    fn default() -> Self {
        Self::new()
    }
}

/// One f64 direction from the two words for u and v. The uniforms are those of
/// [`crate::rng::f64_from_bits`], `(w >> 11) 2^-53`; the sincos takes `4u = (w >> 11) 2^-51`
/// (the same exact value, one multiplication fewer). `r = 2 sqrt(v (1 - v))` needs no clamp:
/// for v in [0, 1) both factors are >= 0 and rounding keeps the sign.
#[inline(always)]
fn direction_f64<const NATIVE: bool>(wu: u64, wv: u64) -> Vec3<f64> {
    const TWO_M51: f64 = 1.0 / (1u64 << 51) as f64;
    const TWO_M53: f64 = 1.0 / (1u64 << 53) as f64;
    let quarter_turns = int53_to_f64::<NATIVE>(wu >> 11) * TWO_M51;
    let v = int53_to_f64::<NATIVE>(wv >> 11) * TWO_M53;
    map_f64(quarter_turns, v)
}

/// The map from `4u` (quarter turns) and `v`, in f64.
#[inline(always)]
fn map_f64(quarter_turns: f64, v: f64) -> Vec3<f64> {
    let z = 2.0 * v - 1.0;
    let r = 2.0 * (v * (1.0 - v)).sqrt();
    let (s, c) = sincos_quarter_turns_fused_f64(quarter_turns);
    [r * c, r * s, z]
}

/// One f32 direction from the two halves of one word: u from the high half, v from the low
/// half, each the [`crate::rng::f32_from_bits`] uniform `(bits >> 8) 2^-24`
/// (`4u = (bits >> 8) 2^-22`).
#[inline(always)]
fn direction_f32(hi: u32, lo: u32) -> Vec3<f32> {
    const TWO_M22: f32 = 1.0 / (1u32 << 22) as f32;
    const TWO_M24: f32 = 1.0 / (1u32 << 24) as f32;
    let quarter_turns = (hi >> 8) as f32 * TWO_M22;
    let v = (lo >> 8) as f32 * TWO_M24;
    map_f32(quarter_turns, v)
}

/// The map from `4u` (quarter turns) and `v`, in f32.
#[inline(always)]
fn map_f32(quarter_turns: f32, v: f32) -> Vec3<f32> {
    let z = 2.0 * v - 1.0;
    let r = 2.0 * (v * (1.0 - v)).sqrt();
    let (s, c) = sincos_quarter_turns_f32(quarter_turns);
    [r * c, r * s, z]
}

/// The batch form in f64: per block, draw the raw words (the generator's serial chain), then
/// map them in a loop with no branches and no calls, which the compiler vectorizes. The tail
/// (fewer than a block) goes sample by sample through the same operations.
#[inline(always)]
fn fill_f64_body<const NATIVE: bool>(rng: &mut HatRng, out: &mut [Vec3<f64>]) {
    let (mut wu, mut wv) = ([0u64; BLOCK_F64], [0u64; BLOCK_F64]);
    let mut chunks = out.chunks_exact_mut(BLOCK_F64);
    for chunk in &mut chunks {
        for (a, b) in wu.iter_mut().zip(wv.iter_mut()) {
            *a = rng.next_u64();
            *b = rng.next_u64();
        }
        for (o, (&a, &b)) in chunk.iter_mut().zip(wu.iter().zip(&wv)) {
            *o = direction_f64::<NATIVE>(a, b);
        }
    }
    for o in chunks.into_remainder() {
        let (a, b) = (rng.next_u64(), rng.next_u64());
        *o = direction_f64::<NATIVE>(a, b);
    }
}

/// The batch form in f32, as [`fill_f64_body`], one 64-bit word per sample, split into its
/// halves in the generator loop (so the arithmetic runs on 32-bit lanes only).
#[inline(always)]
fn fill_f32_body(rng: &mut HatRng, out: &mut [Vec3<f32>]) {
    let (mut hi, mut lo) = ([0u32; BLOCK_F32], [0u32; BLOCK_F32]);
    let mut chunks = out.chunks_exact_mut(BLOCK_F32);
    for chunk in &mut chunks {
        for (h, l) in hi.iter_mut().zip(lo.iter_mut()) {
            let w = rng.next_u64();
            (*h, *l) = ((w >> 32) as u32, w as u32);
        }
        for (o, (&h, &l)) in chunk.iter_mut().zip(hi.iter().zip(&lo)) {
            *o = direction_f32(h, l);
        }
    }
    for o in chunks.into_remainder() {
        let w = rng.next_u64();
        *o = direction_f32((w >> 32) as u32, w as u32);
    }
}

/// The AVX2 variant's f64 body: four directions a step in registers
/// (`equal_area_cylindrical_fast_avx2`), the same bits as [`fill_f64_body`].
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn fill_f64_avx2_body(rng: &mut HatRng, out: &mut [Vec3<f64>]) {
    // SAFETY: the caller's promise.
    unsafe {
        super::equal_area_cylindrical_fast_avx2::fill_f64_avx2(rng, out, direction_f64::<false>)
    }
}

dispatched!(
    fill_f64_dispatched,
    Vec3<f64>,
    fill_f64_body::<true>,
    fill_f64_avx2_body,
    fill_f64_body::<false>
);
/// The AVX2 variant's f32 body: eight directions a step in registers, the same bits as
/// [`fill_f32_body`].
///
/// # Safety
///
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn fill_f32_avx2_body(rng: &mut HatRng, out: &mut [Vec3<f32>]) {
    // SAFETY: the caller's promise.
    unsafe { super::equal_area_cylindrical_fast_avx2::fill_f32_avx2(rng, out, direction_f32) }
}

dispatched!(
    fill_f32_dispatched,
    Vec3<f32>,
    fill_f32_body,
    fill_f32_avx2_body,
    fill_f32_body
);

impl Sampler for EqualAreaCylindricalFast {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }

    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        let (wu, wv) = (rng.next_u64(), rng.next_u64());
        with_fused_multiply_add(|| direction_f64::<false>(wu, wv))
    }

    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        let w = rng.next_u64();
        direction_f32((w >> 32) as u32, w as u32)
    }

    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        Some(0.25 * std::f64::consts::FRAC_1_PI)
    }

    fn fill_f64(&self, rng: &mut HatRng, out: &mut [Vec3<f64>]) {
        fill_f64_dispatched(rng, out)
    }

    fn fill_f32(&self, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
        fill_f32_dispatched(rng, out)
    }

    fn warp_arity(&self) -> usize {
        2
    }

    /// The map at given `(u, v)` by the operations `sample_f64` uses (`4u` is exact), so for
    /// the rng's uniforms it equals `sample_f64` bit for bit.
    fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
        match *u {
            [a, b] => Some(with_fused_multiply_add(|| map_f64(4.0 * a, b))),
            _ => None,
        }
    }

    fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
        match *u {
            [a, b] => Some(map_f32(4.0 * a, b)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::norm;
    use crate::maps::EqualAreaCylindrical;
    use crate::rng::{chunk_rng, f32_from_bits, f64_from_bits};

    #[test]
    fn both_integer_conversions_are_exact() {
        let mut rng = chunk_rng(3, 0, 0);
        let edges = [
            0,
            1,
            (1 << 32) - 1,
            1 << 32,
            (1 << 52) - 1,
            1 << 52,
            (1 << 52) + 1,
            (1 << 53) - 1,
            0x1234_5678_9abc,
        ];
        for n in edges
            .into_iter()
            .chain((0..1_000_000).map(|_| rng.next_u64() >> 11))
        {
            assert_eq!(int53_to_f64::<false>(n), n as f64, "{n:#x}");
            assert_eq!(int53_to_f64::<true>(n), n as f64, "{n:#x}");
        }
    }

    #[test]
    fn batch_equals_single_samples() {
        // Lengths around both block sizes: full blocks and tails. The dispatched fill runs the
        // best variant for this CPU; the baseline body (the conversion without packed 64-bit
        // instructions) is checked as well.
        let s = EqualAreaCylindricalFast::new();
        crate::samplers::assert_batch_equals_single(
            &s,
            9,
            &[0, 1, 15, 16, 17, 63, 64, 65, 5 * 64 + 17],
            fill_f64_body::<false>,
        );
    }

    /// Whether this CPU can run the AVX2 bodies; says so when a test cannot run.
    #[cfg(target_arch = "x86_64")]
    fn cpu_runs_avx2_bodies(test: &str) -> bool {
        let runs = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
        if !runs {
            eprintln!("{test}: not run, the CPU lacks AVX2 or FMA");
        }
        runs
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_bodies_equal_the_portable_bodies() {
        // The dispatcher runs the AVX2 bodies only where AVX-512 is missing; test them
        // directly wherever the CPU can run them, by bit patterns (so that the sign of a zero
        // counts).
        if !cpu_runs_avx2_bodies("avx2_bodies_equal_the_portable_bodies") {
            return;
        }
        for n in [0, 1, 3, 4, 5, 7, 8, 9, 15, 16, 17, 64, 8 * 257 + 5] {
            let mut a = chunk_rng(17, n as u64, 0);
            let mut b = a.clone();
            let mut simd = vec![[0.0f64; 3]; n];
            // SAFETY: the CPU has AVX2 and FMA (checked above).
            unsafe { fill_f64_avx2_body(&mut a, &mut simd) };
            let mut portable = vec![[0.0f64; 3]; n];
            fill_f64_body::<false>(&mut b, &mut portable);
            let bits64 =
                |v: &[Vec3<f64>]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits64(&simd), bits64(&portable), "f64, n = {n}");
            let mut simd = vec![[0.0f32; 3]; n];
            // SAFETY: as above.
            unsafe { fill_f32_avx2_body(&mut a, &mut simd) };
            let mut portable = vec![[0.0f32; 3]; n];
            fill_f32_body(&mut b, &mut portable);
            let bits32 =
                |v: &[Vec3<f32>]| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits32(&simd), bits32(&portable), "f32, n = {n}");
            assert_eq!(a.next_u64(), b.next_u64(), "n = {n}: same generator state");
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn avx2_steps_equal_the_portable_map_at_the_edges() {
        use crate::samplers::equal_area_cylindrical_fast_avx2::{
            directions_of_words_f32, directions_of_words_f64,
        };
        if !cpu_runs_avx2_bodies("avx2_steps_equal_the_portable_map_at_the_edges") {
            return;
        }
        // u words: the quadrant points (t = 0), the ties t = +-1/2 between quadrants and
        // their neighbours, the largest word, junk in the bits below the uniform's; v words:
        // v = 0, the smallest v, v = 1/2 (bit 52 of the 53-bit integer set) and just below,
        // the largest v.
        let mut us: Vec<u64> = (0..4u64).map(|k| k << 62).collect();
        for k in 0..4u64 {
            let tie = ((1u64 << 50) + (k << 51)) << 11;
            us.extend([tie, tie.wrapping_sub(1 << 11), tie.wrapping_add(1 << 11)]);
        }
        us.extend([u64::MAX, 0x7ff, (1 << 62) | 0x7ff]);
        let vs = [0, 1 << 11, 1 << 63, (1 << 63) - (1 << 11), u64::MAX, 0x7ff];
        let pairs: Vec<(u64, u64)> = us
            .iter()
            .flat_map(|&u| vs.iter().map(move |&v| (u, v)))
            .collect();
        let bits64 = |d: Vec3<f64>| d.map(f64::to_bits);
        for four in pairs.chunks(4).filter(|c| c.len() == 4) {
            let w: [u64; 8] = std::array::from_fn(|i| [four[i / 2].0, four[i / 2].1][i % 2]);
            let mut simd = [[0.0f64; 3]; 4];
            // SAFETY: the CPU has AVX2 and FMA (checked above).
            unsafe { directions_of_words_f64(&w, &mut simd) };
            for (d, &(u, v)) in simd.iter().zip(four) {
                assert_eq!(
                    bits64(*d),
                    bits64(direction_f64::<false>(u, v)),
                    "{u:#x} {v:#x}"
                );
            }
        }
        // f32: the same points in the high (u) and low (v) halves.
        let hs: Vec<u32> = (0..4u32)
            .map(|k| k << 30)
            .chain((0..4u32).flat_map(|k| {
                let tie = ((1u32 << 21) + (k << 22)) << 8;
                [tie, tie.wrapping_sub(1 << 8), tie.wrapping_add(1 << 8)]
            }))
            .chain([u32::MAX, 0xff])
            .collect();
        let ls = [0, 1 << 8, 1 << 31, (1 << 31) - (1 << 8), u32::MAX, 0xff];
        let words: Vec<u64> = hs
            .iter()
            .flat_map(|&h| ls.iter().map(move |&l| (h as u64) << 32 | l as u64))
            .collect();
        let bits32 = |d: Vec3<f32>| d.map(f32::to_bits);
        for eight in words.chunks(8).filter(|c| c.len() == 8) {
            let w: [u64; 8] = eight.try_into().unwrap();
            let mut simd = [[0.0f32; 3]; 8];
            // SAFETY: as above.
            unsafe { directions_of_words_f32(&w, &mut simd) };
            for (d, &w) in simd.iter().zip(eight) {
                let want = direction_f32((w >> 32) as u32, w as u32);
                assert_eq!(bits32(*d), bits32(want), "{w:#x}");
            }
        }
    }

    #[test]
    fn agrees_with_the_library_map_on_the_same_uniforms() {
        // The same words through the map with libm sin_cos of TAU u: the uniforms are the rng
        // makers' (z equal exactly), and x, y differ by the two sincos errors, at most
        // 1.91e-16 (ours) + 1 ulp (libm) + |d sin/du| * |TAU u - 2 pi u| <= 2 pi * 4.4e-16,
        // times r <= 1, plus the product's rounding: 4e-15 covers it.
        let mut rng = chunk_rng(11, 0, 0);
        for _ in 0..200_000 {
            let (wu, wv) = (rng.next_u64(), rng.next_u64());
            let a = direction_f64::<true>(wu, wv);
            let b = EqualAreaCylindrical::forward(f64_from_bits(wu), f64_from_bits(wv));
            assert_eq!(a[2], b[2]);
            for k in 0..2 {
                assert!(
                    (a[k] - b[k]).abs() < 4e-15,
                    "{wu:#x} {wv:#x}: {a:?} vs {b:?}"
                );
            }
            assert!((norm(a) - 1.0).abs() < 1e-15);
            // f32: u from the high half, v from the low half; per component 2 ulp (ours)
            // + libm's f32 sincos error and TAU u rounding (~1e-7 each), times r <= 1.
            let w = rng.next_u64();
            let a32 = direction_f32((w >> 32) as u32, w as u32);
            let (u, v) = (f32_from_bits((w >> 32) as u32), f32_from_bits(w as u32));
            let b32 = EqualAreaCylindrical::forward(u, v);
            assert_eq!(a32[2], b32[2]);
            for k in 0..2 {
                assert!((a32[k] - b32[k]).abs() < 1e-6, "{w:#x}: {a32:?} vs {b32:?}");
            }
        }
    }

    #[test]
    fn warp_equals_sampling_on_the_rng_uniforms() {
        let s = EqualAreaCylindricalFast::new();
        let mut rng = chunk_rng(13, 0, 0);
        for _ in 0..10_000 {
            let (wu, wv) = (rng.next_u64(), rng.next_u64());
            let want = direction_f64::<true>(wu, wv);
            let got = s.warp_f64(&[f64_from_bits(wu), f64_from_bits(wv)]);
            assert_eq!(got, Some(want));
            let w = rng.next_u64();
            let (hi, lo) = ((w >> 32) as u32, w as u32);
            let got = s.warp_f32(&[f32_from_bits(hi), f32_from_bits(lo)]);
            assert_eq!(got, Some(direction_f32(hi, lo)));
        }
        assert_eq!(s.warp_f64(&[0.5]), None);
    }

    #[test]
    fn info_and_pdf() {
        let s = EqualAreaCylindricalFast::new();
        assert_eq!(s.info().name, "equal-area-cylindrical-fast");
        assert_eq!(s.info().map, Some("equal-area-cylindrical"));
        assert_eq!(s.info().uniforms, Uniforms::Fixed(2));
        let p = s.pdf([0.0, 0.0, 1.0]).unwrap();
        assert!((p * 4.0 * std::f64::consts::PI - 1.0).abs() < 1e-15);
    }
}
