//! The harmonic polynomials of four directions a step in AVX2 lanes, and their streaming sums,
//! for [`super::spherical_harmonics::polynomials_of_block_into`].
//!
//! Each lane computes [`super::spherical_harmonics::polynomials`] with the same IEEE
//! operations in the same order (no fused multiply-adds: the module enables AVX2 alone), so
//! the polynomials, and every sum over them, are the same bits as the scalar loop's. What
//! changes is the layout work: the scalar loop evaluates one direction at a time, and the
//! compiler's code for it stores many of the 24 values one f64 at a time. Here four directions
//! are de-interleaved into lanes (six shuffles), evaluated in 24 vector expressions
//! ([`super::spherical_harmonics_lanes`], shared with the AVX-512 form), and
//! added, lane by lane, into the partial sums of their lanes
//! ([`super::spherical_harmonics::LaneSums`]; four directions are half of the eight lanes, so
//! successive steps take turns). Only the rows the caller stores are transposed back, four
//! harmonics at a time, into rows of one direction (eight shuffles per four harmonics).

use super::spherical_harmonics::{
    one_by_one_to_lane_zero, polynomials_of_block_one_by_one, LaneSums, COUNT,
};
use super::spherical_harmonics_lanes::{polynomial_lanes, F64Lanes};
use crate::fastmath::realign_frame;
use crate::geometry::Vec3;
use std::arch::x86_64::*;

/// Directions a step: the f64 lanes of a 256-bit register, half of the partial sums.
const STEP: usize = 4;

/// `out[i][..STORED] = polynomials(dirs[i])[..STORED]` for each `i`, and (with `SUM`) each
/// direction's polynomials added to the partial sums of its lane, as
/// [`super::spherical_harmonics::polynomials_of_block_into`] says.
///
/// # Safety
///
/// The CPU must have AVX2.
#[target_feature(enable = "avx2")]
pub(super) unsafe fn polynomials_of_block_avx2<const STORED: usize, const SUM: bool>(
    dirs: &[Vec3<f64>],
    out: &mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) {
    debug_assert!(STORED % 4 == 0 && STORED <= COUNT);
    debug_assert!(STORED == 0 || out.len() == dirs.len());
    // The 24 polynomials and the 48 half sums do not fit in 16 registers: many are spilled.
    realign_frame();
    // One by one up to the first direction of lane 0: then step i's lane j is sum lane
    // 4 (i mod 2) + j.
    let (dirs, out, first) = one_by_one_to_lane_zero::<STORED, SUM>(dirs, out, sums, first);
    // `acc[k][h]`: the partial sums 4h..4h + 4 of polynomial k.
    let mut acc = [[_mm256_setzero_pd(); 2]; COUNT];
    if SUM {
        for (a, s) in acc.iter_mut().zip(sums.iter()) {
            for (h, half) in a.iter_mut().enumerate() {
                // SAFETY: partial sums 4h..4h + 4 of eight.
                *half = unsafe { _mm256_loadu_pd(s.as_ptr().add(STEP * h)) };
            }
        }
    }
    let steps = dirs.len() / STEP;
    for i in 0..steps {
        let f = dirs[STEP * i..STEP * i + STEP].as_flattened();
        // SAFETY: `f` is twelve consecutive f64.
        let (a, b, c) = unsafe {
            (
                _mm256_loadu_pd(f.as_ptr()),
                _mm256_loadu_pd(f.as_ptr().add(4)),
                _mm256_loadu_pd(f.as_ptr().add(8)),
            )
        };
        let [x, y, z] = lanes_of_triples(a, b, c);
        let p = polynomial_lanes(x, y, z);
        for g in 0..COUNT / 4 {
            if 4 * g >= STORED {
                break;
            }
            let t = transpose(p[4 * g], p[4 * g + 1], p[4 * g + 2], p[4 * g + 3]);
            for (row, v) in out[STEP * i..STEP * i + STEP].iter_mut().zip(t) {
                // SAFETY: columns 4g..4g + 4 of a row of COUNT = 24.
                unsafe { _mm256_storeu_pd(row.as_mut_ptr().add(4 * g), v) };
            }
        }
        if SUM {
            for (a, v) in acc.iter_mut().zip(p) {
                a[i % 2] = a[i % 2].add(v);
            }
        }
    }
    if SUM {
        for (a, s) in acc.iter().zip(sums.iter_mut()) {
            for (h, half) in a.iter().enumerate() {
                // SAFETY: partial sums 4h..4h + 4 of eight.
                unsafe { _mm256_storeu_pd(s.as_mut_ptr().add(STEP * h), *half) };
            }
        }
    }
    // The one to three directions left over, after the sums are back in `sums`.
    let tail: &mut [[f64; COUNT]] = if STORED > 0 {
        &mut out[STEP * steps..]
    } else {
        &mut []
    };
    let rest = &dirs[STEP * steps..];
    polynomials_of_block_one_by_one::<STORED, SUM>(rest, tail, sums, first + STEP * steps);
}

/// `x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3` to `[x, y, z]`, four lanes each.
#[inline(always)]
unsafe fn lanes_of_triples(a: __m256d, b: __m256d, c: __m256d) -> [__m256d; 3] {
    let t0 = _mm256_permute2f128_pd(a, b, 0x30); // x0 y0 | x2 y2
    let t1 = _mm256_permute2f128_pd(a, c, 0x21); // z0 x1 | z2 x3
    let t2 = _mm256_permute2f128_pd(b, c, 0x30); // y1 z1 | y3 z3
    [
        _mm256_shuffle_pd(t0, t1, 0b1010), // x0 x1 | x2 x3
        _mm256_shuffle_pd(t0, t2, 0b0101), // y0 y1 | y2 y3
        _mm256_shuffle_pd(t1, t2, 0b1010), // z0 z1 | z2 z3
    ]
}

/// Rows `r0..r3` (one harmonic each, four directions) to four rows of one direction each
/// (four harmonics).
#[inline(always)]
unsafe fn transpose(r0: __m256d, r1: __m256d, r2: __m256d, r3: __m256d) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r0, r1); // r0[0] r1[0] | r0[2] r1[2]
    let t1 = _mm256_unpackhi_pd(r0, r1); // r0[1] r1[1] | r0[3] r1[3]
    let t2 = _mm256_unpacklo_pd(r2, r3);
    let t3 = _mm256_unpackhi_pd(r2, r3);
    [
        _mm256_permute2f128_pd(t0, t2, 0x20),
        _mm256_permute2f128_pd(t1, t3, 0x20),
        _mm256_permute2f128_pd(t0, t2, 0x31),
        _mm256_permute2f128_pd(t1, t3, 0x31),
    ]
}

impl F64Lanes for __m256d {
    #[inline(always)]
    unsafe fn splat(v: f64) -> Self {
        _mm256_set1_pd(v)
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        _mm256_mul_pd(self, b)
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        _mm256_add_pd(self, b)
    }
    #[inline(always)]
    unsafe fn sub(self, b: Self) -> Self {
        _mm256_sub_pd(self, b)
    }
}
