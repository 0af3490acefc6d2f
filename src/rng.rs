//! Random numbers: one generator, one way of making floats in [0, 1), one way of seeding.
//!
//! # Floats in [0, 1)
//!
//! An f64 uniform takes the top 53 bits of a 64-bit output and scales by 2^-53; an f32 uniform
//! takes the top 24 bits of a 32-bit word and scales by 2^-24. Every value is a multiple of
//! the scale, the largest is `1 - 2^-53` (resp. `1 - 2^-24`), so 1.0 never comes out. (The
//! common `x as f32 / 2^32` rounds values near 2^32 up to exactly 1.0 in f32: CLAIMS.md,
//! precision notes; the tests below show both facts.)
//!
//! # Seeding
//!
//! Work is cut into chunks; chunk `k` of check `s` under run seed `seed` gets its own
//! generator, seeded by SplitMix64 from `(seed, s, k)`. Results therefore do not depend on
//! how many threads ran the chunks, only on the chunk size, which is fixed.

use rand::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator every sampler draws from: xoshiro256++ (Blackman and Vigna, "Scrambled
/// linear pseudorandom number generators", ACM TOMS 47(4), 2021).
pub type HatRng = Xoshiro256PlusPlus;

const F64_SCALE: f64 = 1.0 / (1u64 << 53) as f64;
const F32_SCALE: f32 = 1.0 / (1u32 << 24) as f32;

/// A uniform f64 in [0, 1): top 53 bits times 2^-53.
#[inline(always)]
pub fn uniform_f64(rng: &mut HatRng) -> f64 {
    (rng.next_u64() >> 11) as f64 * F64_SCALE
}

/// A uniform f32 in [0, 1): top 24 bits of a 32-bit word times 2^-24.
#[inline(always)]
pub fn uniform_f32(rng: &mut HatRng) -> f32 {
    f32_from_bits(rng.next_u32())
}

/// Two independent uniform f32 in [0, 1) from one 64-bit output (its high and low halves).
#[inline(always)]
pub fn uniform_pair_f32(rng: &mut HatRng) -> (f32, f32) {
    let x = rng.next_u64();
    (f32_from_bits((x >> 32) as u32), f32_from_bits(x as u32))
}

/// The f32 uniform made from a 32-bit word: its top 24 bits times 2^-24.
#[inline(always)]
pub(crate) fn f32_from_bits(bits: u32) -> f32 {
    (bits >> 8) as f32 * F32_SCALE
}

/// The f64 uniform made from a 64-bit word: its top 53 bits times 2^-53.
#[inline(always)]
pub fn f64_from_bits(bits: u64) -> f64 {
    (bits >> 11) as f64 * F64_SCALE
}

/// SplitMix64's output function (Steele, Lea, Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014), used to mix seeds.
#[inline]
pub(crate) fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A stable 64-bit hash of a string (FNV-1a), so a check's stream does not depend on its
/// position in a suite, only on its id.
pub fn stream_id(name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The generator for chunk `chunk` of stream `stream` under run seed `seed`.
pub fn chunk_rng(seed: u64, stream: u64, chunk: u64) -> HatRng {
    let s = splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ chunk);
    HatRng::seed_from_u64(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_inputs_stay_below_one() {
        assert!(f32_from_bits(u32::MAX) < 1.0);
        assert_eq!(f32_from_bits(u32::MAX), 1.0 - f32::EPSILON / 2.0);
        assert!(f64_from_bits(u64::MAX) < 1.0);
        assert_eq!(f64_from_bits(u64::MAX), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(f32_from_bits(0), 0.0);
        // The naive conversion this module avoids does reach 1.0:
        assert_eq!(u32::MAX as f32 / 4294967296.0f32, 1.0);
    }

    #[test]
    fn streams_are_distinct_and_reproducible() {
        let a = chunk_rng(1, stream_id("x"), 0).next_u64();
        let b = chunk_rng(1, stream_id("x"), 1).next_u64();
        let c = chunk_rng(1, stream_id("y"), 0).next_u64();
        let d = chunk_rng(2, stream_id("x"), 0).next_u64();
        assert_eq!(a, chunk_rng(1, stream_id("x"), 0).next_u64());
        assert!(a != b && a != c && a != d && b != c);
    }

    #[test]
    fn uniform_means_are_one_half() {
        let mut rng = chunk_rng(7, 0, 0);
        let n = 100_000;
        let (mut s32, mut s64) = (0.0f64, 0.0f64);
        for _ in 0..n {
            s32 += uniform_f32(&mut rng) as f64;
            s64 += uniform_f64(&mut rng);
        }
        // Standard error of the mean of U(0,1) is 1/sqrt(12 n) = 9.1e-4; 5 sigma.
        assert!((s32 / n as f64 - 0.5).abs() < 4.6e-3);
        assert!((s64 / n as f64 - 0.5).abs() < 4.6e-3);
    }
}
