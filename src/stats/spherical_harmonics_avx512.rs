//! The harmonic polynomials of eight directions a step in AVX-512 lanes, and their streaming
//! sums, for [`super::spherical_harmonics::polynomials_of_block_into`].
//!
//! The AVX2 form's method ([`super::spherical_harmonics_avx2`]) at twice the width: each lane
//! computes [`super::spherical_harmonics::polynomials`] with the same IEEE operations in the
//! same order (the module enables AVX-512 Foundation alone, and Rust never fuses a product
//! into a sum by itself), so the rows and every sum over them are the scalar loop's bits.
//! Eight directions are de-interleaved into lanes by six two-source permutes and evaluated in
//! the same 24 vector expressions ([`super::spherical_harmonics_lanes`]). Each register of a
//! polynomial then adds, lane by lane, into the eight partial sums of that polynomial
//! ([`super::spherical_harmonics::LaneSums`]: lane j sums the directions `i = j mod 8`), so
//! the sums need no transposition; only the stored rows are transposed back, eight harmonics
//! at a time (24 shuffles per eight harmonics, against 32 for the same 64 values in four-lane
//! blocks).
//!
//! The `avx512*` target features and intrinsics need Rust 1.89; older compilers build only
//! the AVX2 and baseline paths.

use super::spherical_harmonics::{
    one_by_one_to_lane_zero, polynomials_of_block_one_by_one, LaneSums, COUNT, SUM_LANES,
};
use super::spherical_harmonics_lanes::{polynomial_lanes, F64Lanes};
use crate::fastmath::realign_frame;
use crate::geometry::Vec3;
use std::arch::x86_64::*;

/// Directions a step: the f64 lanes of a 512-bit register, one a partial sum.
const STEP: usize = 8;
const _: () = assert!(STEP == SUM_LANES);

/// `out[i][..STORED] = polynomials(dirs[i])[..STORED]` for each `i`, and (with `SUM`) each
/// direction's polynomials added to the partial sums of its lane, as
/// [`super::spherical_harmonics::polynomials_of_block_into`] says.
///
/// # Safety
///
/// The CPU must have AVX-512 Foundation (`avx512f`).
#[rustversion::since(1.89)]
#[target_feature(enable = "avx512f")]
pub(super) unsafe fn polynomials_of_block_avx512<const STORED: usize, const SUM: bool>(
    dirs: &[Vec3<f64>],
    out: &mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) {
    debug_assert!(STORED % 4 == 0 && STORED <= COUNT);
    debug_assert!(STORED == 0 || out.len() == dirs.len());
    // 64-byte spill slots, one cache line each.
    realign_frame();
    // One by one up to the first direction of lane 0, so that each step's lane j is sum lane
    // j.
    let (dirs, out, first) = one_by_one_to_lane_zero::<STORED, SUM>(dirs, out, sums, first);
    // The partial sums of polynomial k in `acc[k]`, lane j the sum of lane j: the directions
    // of a step add into them lane by lane, with no transposition and no chain of additions
    // through one register.
    let mut acc = [_mm512_setzero_pd(); COUNT];
    if SUM {
        for (a, s) in acc.iter_mut().zip(sums.iter()) {
            // SAFETY: the eight partial sums of one polynomial.
            *a = unsafe { _mm512_loadu_pd(s.as_ptr()) };
        }
    }
    let steps = dirs.len() / STEP;
    for i in 0..steps {
        let f = dirs[STEP * i..STEP * i + STEP].as_flattened();
        // SAFETY: `f` is 24 consecutive f64.
        let (a, b, c) = unsafe {
            (
                _mm512_loadu_pd(f.as_ptr()),
                _mm512_loadu_pd(f.as_ptr().add(STEP)),
                _mm512_loadu_pd(f.as_ptr().add(2 * STEP)),
            )
        };
        let [x, y, z] = lanes_of_triples(a, b, c);
        let p = polynomial_lanes(x, y, z);
        for g in 0..COUNT / STEP {
            if STEP * g >= STORED {
                break;
            }
            let h = &p[STEP * g..STEP * g + STEP];
            let t = transpose([h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]]);
            for (row, v) in out[STEP * i..STEP * i + STEP].iter_mut().zip(t) {
                let at = row.as_mut_ptr().wrapping_add(STEP * g);
                if STEP * g + STEP <= STORED {
                    // SAFETY: columns 8g..8g + 8 of a row of COUNT = 24.
                    unsafe { _mm512_storeu_pd(at, v) };
                } else {
                    // STORED = 8g + 4: the group's first four columns only.
                    // SAFETY: columns 8g..8g + 4 of a row of COUNT = 24; the masked-off
                    // lanes are not written.
                    unsafe { _mm512_mask_storeu_pd(at, 0x0f, v) };
                }
            }
        }
        if SUM {
            for (a, v) in acc.iter_mut().zip(p) {
                *a = a.add(v);
            }
        }
    }
    if SUM {
        for (a, s) in acc.iter().zip(sums.iter_mut()) {
            // SAFETY: the eight partial sums of one polynomial.
            unsafe { _mm512_storeu_pd(s.as_mut_ptr(), *a) };
        }
    }
    // The one to seven directions left over, after the sums are back in `sums`.
    let tail: &mut [[f64; COUNT]] = if STORED > 0 {
        &mut out[STEP * steps..]
    } else {
        &mut []
    };
    let rest = &dirs[STEP * steps..];
    polynomials_of_block_one_by_one::<STORED, SUM>(rest, tail, sums, first + STEP * steps);
}

/// Eight triples `x0 y0 z0 x1 y1 z1 ...` in three registers to `[x, y, z]`, eight lanes
/// each: a permute of `a` and `b` gathers the five or six lanes they hold, a second one
/// takes the rest from `c` (index bit 3 picks the second source).
#[rustversion::since(1.89)]
#[inline(always)]
unsafe fn lanes_of_triples(a: __m512d, b: __m512d, c: __m512d) -> [__m512d; 3] {
    // `_mm512_set_epi64` lists lanes from 7 down to 0.
    let x_ab = _mm512_set_epi64(0, 0, 15, 12, 9, 6, 3, 0);
    let x_c = _mm512_set_epi64(13, 10, 5, 4, 3, 2, 1, 0);
    let y_ab = _mm512_set_epi64(0, 0, 0, 13, 10, 7, 4, 1);
    let y_c = _mm512_set_epi64(14, 11, 8, 4, 3, 2, 1, 0);
    let z_ab = _mm512_set_epi64(0, 0, 0, 14, 11, 8, 5, 2);
    let z_c = _mm512_set_epi64(15, 12, 9, 4, 3, 2, 1, 0);
    [
        _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, x_ab, b), x_c, c),
        _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, y_ab, b), y_c, c),
        _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, z_ab, b), z_c, c),
    ]
}

/// Rows `r[0..8]` (one harmonic each, eight directions) to eight rows of one direction each
/// (eight harmonics): pairs within 128-bit lanes, then 128-bit lanes across registers twice.
#[rustversion::since(1.89)]
#[inline(always)]
unsafe fn transpose(r: [__m512d; 8]) -> [__m512d; 8] {
    // Lane pair k of `lo[m]` is (r[2m][2k], r[2m + 1][2k]); of `hi[m]`, the odd directions.
    let lo = [
        _mm512_unpacklo_pd(r[0], r[1]),
        _mm512_unpacklo_pd(r[2], r[3]),
        _mm512_unpacklo_pd(r[4], r[5]),
        _mm512_unpacklo_pd(r[6], r[7]),
    ];
    let hi = [
        _mm512_unpackhi_pd(r[0], r[1]),
        _mm512_unpackhi_pd(r[2], r[3]),
        _mm512_unpackhi_pd(r[4], r[5]),
        _mm512_unpackhi_pd(r[6], r[7]),
    ];
    // 0x88 takes 128-bit lanes 0 and 2 of each source, 0xdd lanes 1 and 3.
    let (u0, u2) = (
        _mm512_shuffle_f64x2::<0x88>(lo[0], lo[1]), // directions 0, 4 of rows 0..4
        _mm512_shuffle_f64x2::<0xdd>(lo[0], lo[1]), // directions 2, 6
    );
    let (v0, v2) = (
        _mm512_shuffle_f64x2::<0x88>(lo[2], lo[3]), // directions 0, 4 of rows 4..8
        _mm512_shuffle_f64x2::<0xdd>(lo[2], lo[3]),
    );
    let (u1, u3) = (
        _mm512_shuffle_f64x2::<0x88>(hi[0], hi[1]), // directions 1, 5
        _mm512_shuffle_f64x2::<0xdd>(hi[0], hi[1]), // directions 3, 7
    );
    let (v1, v3) = (
        _mm512_shuffle_f64x2::<0x88>(hi[2], hi[3]),
        _mm512_shuffle_f64x2::<0xdd>(hi[2], hi[3]),
    );
    [
        _mm512_shuffle_f64x2::<0x88>(u0, v0),
        _mm512_shuffle_f64x2::<0x88>(u1, v1),
        _mm512_shuffle_f64x2::<0x88>(u2, v2),
        _mm512_shuffle_f64x2::<0x88>(u3, v3),
        _mm512_shuffle_f64x2::<0xdd>(u0, v0),
        _mm512_shuffle_f64x2::<0xdd>(u1, v1),
        _mm512_shuffle_f64x2::<0xdd>(u2, v2),
        _mm512_shuffle_f64x2::<0xdd>(u3, v3),
    ]
}

#[rustversion::since(1.89)]
impl F64Lanes for __m512d {
    #[inline(always)]
    unsafe fn splat(v: f64) -> Self {
        _mm512_set1_pd(v)
    }
    #[inline(always)]
    unsafe fn mul(self, b: Self) -> Self {
        _mm512_mul_pd(self, b)
    }
    #[inline(always)]
    unsafe fn add(self, b: Self) -> Self {
        _mm512_add_pd(self, b)
    }
    #[inline(always)]
    unsafe fn sub(self, b: Self) -> Self {
        _mm512_sub_pd(self, b)
    }
}
