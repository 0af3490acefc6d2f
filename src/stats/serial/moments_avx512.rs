//! [`SerialMoments::push_block`] in one pass, in AVX-512 registers.
//!
//! The 124 running sums are nineteen vectors of eight lanes: the feature sums over the
//! directions and over the pairs' first and second members, and each row of the square and of
//! the lag-1 products. AVX-512 has 32 vector registers, so all of them stay in registers
//! through a block, and a direction is one load, eight broadcasts of its features (the pair's
//! other eight come from the row before), 16 multiplications and 19 additions. Each lane
//! computes the scalar `s += f[a] * f[b]` (a rounded product, then a rounded sum; the module
//! enables AVX-512 Foundation alone and Rust never fuses the two), and each sum adds its terms
//! in stream order, so the sums are [`SerialMoments::push_polynomials`]'s bits.
//!
//! The `avx512*` target features and intrinsics need Rust 1.89; older compilers build the
//! five-pass form only.

use super::{features, SerialMoments, DIM};
use crate::fastmath::realign_frame;
use crate::stats::spherical_harmonics::COUNT;
use std::arch::x86_64::*;

/// [`SerialMoments::push_block`] of `block` into `m`, the square summed in whole rows and only
/// its columns `b >= a` kept: below the diagonal it stays 0.
///
/// # Safety
///
/// The CPU must have AVX-512 Foundation (`avx512f`).
#[rustversion::since(1.89)]
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn push_block_avx512(m: &mut SerialMoments, block: &[[f64; COUNT]]) {
    let Some(last) = block.last() else {
        return;
    };
    realign_frame();
    // SAFETY (every load and store below): each pointer is to eight consecutive f64, a
    // feature row or one of the sums' rows.
    let load = |x: &[f64; DIM]| unsafe { _mm512_loadu_pd(x.as_ptr()) };
    let (mut sum, mut first, mut second) = (load(&m.sum), load(&m.sum_first), load(&m.sum_second));
    let mut square = m.square.map(|row| load(&row));
    let mut cross = m.cross.map(|row| load(&row));
    let f0 = features(&block[0]);
    let mut fv = load(f0);
    sum = _mm512_add_pd(sum, fv);
    for (s, &fa) in square.iter_mut().zip(f0) {
        *s = _mm512_add_pd(*s, _mm512_mul_pd(_mm512_set1_pd(fa), fv));
    }
    if let Some(prev) = &m.previous {
        first = _mm512_add_pd(first, load(prev));
        second = _mm512_add_pd(second, fv);
        for (c, &pa) in cross.iter_mut().zip(prev) {
            *c = _mm512_add_pd(*c, _mm512_mul_pd(_mm512_set1_pd(pa), fv));
        }
    }
    for pair in block.windows(2) {
        let (prev, f) = (features(&pair[0]), features(&pair[1]));
        let pv = fv;
        fv = load(f);
        sum = _mm512_add_pd(sum, fv);
        first = _mm512_add_pd(first, pv);
        second = _mm512_add_pd(second, fv);
        for a in 0..DIM {
            square[a] = _mm512_add_pd(square[a], _mm512_mul_pd(_mm512_set1_pd(f[a]), fv));
            cross[a] = _mm512_add_pd(cross[a], _mm512_mul_pd(_mm512_set1_pd(prev[a]), fv));
        }
    }
    let store = |x: &mut [f64; DIM], v: __m512d| unsafe { _mm512_storeu_pd(x.as_mut_ptr(), v) };
    store(&mut m.sum, sum);
    store(&mut m.sum_first, first);
    store(&mut m.sum_second, second);
    for (a, (kept, summed)) in m.square.iter_mut().zip(square).enumerate() {
        let mut row = [0.0; DIM];
        store(&mut row, summed);
        kept[a..].copy_from_slice(&row[a..]);
    }
    for (row, c) in m.cross.iter_mut().zip(cross) {
        store(row, c);
    }
    m.n += block.len() as u64;
    m.pairs += block.len() as u64 - 1 + m.previous.is_some() as u64;
    m.previous = Some(*features(last));
}

#[rustversion::before(1.89)]
pub(super) unsafe fn push_block_avx512(_: &mut SerialMoments, _: &[[f64; COUNT]]) {
    unreachable!("avx512_detected is false before Rust 1.89")
}
