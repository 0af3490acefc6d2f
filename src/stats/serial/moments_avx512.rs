//! [`SerialMoments::push_block`] in one pass, in AVX-512 registers.
//!
//! The 64 running sums of the lag-1 products are eight vectors of eight lanes, one a row.
//! AVX-512 has 32 vector registers, so all of them stay in registers through a block, and a
//! direction is one load, eight broadcasts of the pair's first member (the row before), eight
//! multiplications and eight additions. Each lane computes the scalar `s += f[a] * f[b]` (a
//! rounded product, then a rounded sum; the module enables AVX-512 Foundation alone and Rust
//! never fuses the two), and each sum adds its terms in stream order, so the sums are
//! [`SerialMoments::push_polynomials`]'s bits.
//!
//! The `avx512*` target features and intrinsics need Rust 1.89; older compilers build the
//! two-pass form only.

use super::{features, SerialMoments, DIM};
use crate::fastmath::realign_frame;
use crate::stats::spherical_harmonics::COUNT;
use std::arch::x86_64::*;

/// [`SerialMoments::push_block`] of `block` into `m`.
///
/// # Safety
///
/// The CPU must have AVX-512 Foundation (`avx512f`).
#[rustversion::since(1.89)]
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn push_block_avx512(m: &mut SerialMoments, block: &[[f64; COUNT]]) {
    let (Some(head), Some(last)) = (block.first(), block.last()) else {
        return;
    };
    realign_frame();
    // SAFETY (every load and store below): each pointer is to eight consecutive f64, a
    // feature row or one of the sums' rows.
    let load = |x: &[f64; DIM]| unsafe { _mm512_loadu_pd(x.as_ptr()) };
    let mut cross = m.cross.map(|row| load(&row));
    let mut add_pair = |prev: &[f64; DIM], f: &[f64; DIM]| {
        let fv = load(f);
        for (c, &pa) in cross.iter_mut().zip(prev) {
            *c = _mm512_add_pd(*c, _mm512_mul_pd(_mm512_set1_pd(pa), fv));
        }
    };
    if let Some(prev) = &m.previous {
        add_pair(prev, features(head));
    }
    for pair in block.windows(2) {
        add_pair(features(&pair[0]), features(&pair[1]));
    }
    let store = |x: &mut [f64; DIM], v: __m512d| unsafe { _mm512_storeu_pd(x.as_mut_ptr(), v) };
    for (row, c) in m.cross.iter_mut().zip(cross) {
        store(row, c);
    }
    m.end_block(head, last, block.len());
}

#[rustversion::before(1.89)]
pub(super) unsafe fn push_block_avx512(_: &mut SerialMoments, _: &[[f64; COUNT]]) {
    unreachable!("avx512_detected is false before Rust 1.89")
}
