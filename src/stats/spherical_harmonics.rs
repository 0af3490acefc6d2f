//! Real spherical harmonics of degrees 1 to 4, as polynomials in the Cartesian coordinates of a
//! unit direction (no trigonometry).
//!
//! The 24 functions are orthonormal on the unit sphere, `∫ Y_lm Y_l'm' dω = δ_ll' δ_mm'`, and
//! orthogonal to the constants. They are the real harmonics tabulated by Sloan, "Stupid
//! Spherical Harmonics (SH) Tricks", GDC 2008, appendix A2, and by Green, "Spherical Harmonic
//! Lighting: The Gritty Details", GDC 2003 (same functions; signs of some `m` differ between
//! sources, which changes nothing here since only sums of squares within a degree are used).
//!
//! Each `Y_lm = c_lm P_lm(x, y, z)` with `P_lm` a polynomial with small integer coefficients
//! (written for `x^2 + y^2 + z^2 = 1`, e.g. `3 z^2 - 1` for `3 z^2 - r^2`) and `c_lm` the
//! normalisation; `polynomials` evaluates the `P_lm` only, so that a streaming sum pays
//! for the constants once at the end (`normalization`). Ordering: degree 1 to 4, and within a
//! degree `m = -l ..= l`; the index of `(l, m)` is `l^2 - 1 + l + m` (`index`).

use crate::geometry::Vec3;
use std::f64::consts::PI;

/// Number of harmonics of degrees 1 to 4: 3 + 5 + 7 + 9.
pub(crate) const COUNT: usize = 24;

/// The index range of each degree `l = 1..=4` in the arrays of this module.
pub(crate) const DEGREE_RANGES: [std::ops::Range<usize>; 4] = [0..3, 3..8, 8..15, 15..24];

/// The array index of `Y_lm`, for `1 <= l <= 4` and `-l <= m <= l`.
#[cfg(test)]
pub const fn index(l: usize, m: isize) -> usize {
    (l * l - 1 + l).wrapping_add_signed(m)
}

/// Partial sums of each of the [`COUNT`] polynomials over a stream: `sums[k][j]` adds, in
/// stream order, the values `P_k(ω_i)` of the directions with `i = j (mod SUM_LANES)`. Eight
/// interleaved sums, not one, so that eight directions in AVX-512 lanes add into them lane by
/// lane, without transposing them into rows and without a chain of dependent additions; the
/// stream's sum is [`combined`] of them.
pub(crate) type LaneSums = [[f64; SUM_LANES]; COUNT];

/// The number of interleaved partial sums of [`LaneSums`].
pub(crate) const SUM_LANES: usize = 8;

/// The stream's sum from its [`SUM_LANES`] partial sums, in a fixed pairwise order.
#[inline]
pub(crate) fn combined(lanes: &[f64; SUM_LANES]) -> f64 {
    let [a, b, c, d, e, f, g, h] = *lanes;
    ((a + b) + (c + d)) + ((e + f) + (g + h))
}

/// The polynomials of a block of directions: the first `STORED` (0, or a multiple of 4 up to
/// [`COUNT`]) of each go to its row of `out`, `out[i][..STORED] =
/// polynomials(dirs[i])[..STORED]` (`out` as long as `dirs` unless `STORED` is 0; the rest of
/// each row is left as it was); with `SUM`, each direction's polynomials added to the partial
/// sums of its lane, `sums[k][(first + i) % SUM_LANES] += polynomials(dirs[i])[k]` for `i =
/// 0, 1, ...` (`first`, the lane of the block's first direction, is the number of directions
/// summed before it, modulo [`SUM_LANES`]). The same bits as that scalar loop, eight
/// directions a step in AVX-512 lanes where the CPU has AVX-512 (`spherical_harmonics_avx512`),
/// else four in AVX2 lanes where it has AVX2 (`spherical_harmonics_avx2`).
#[inline]
pub(crate) fn polynomials_of_block_into<const STORED: usize, const SUM: bool>(
    dirs: &[Vec3<f64>],
    out: &mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) {
    const { assert!(STORED % 4 == 0 && STORED <= COUNT) };
    assert!(
        STORED == 0 || out.len() == dirs.len(),
        "one row a direction"
    );
    #[cfg(target_arch = "x86_64")]
    if polynomials_of_block_avx512::<STORED, SUM>(dirs, out, sums, first) {
        return;
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, the one feature the function is compiled for.
        return unsafe {
            super::spherical_harmonics_avx2::polynomials_of_block_avx2::<STORED, SUM>(
                dirs, out, sums, first,
            )
        };
    }
    polynomials_of_block_one_by_one::<STORED, SUM>(dirs, out, sums, first);
}

/// [`polynomials_of_block_into`] in AVX-512 lanes if the CPU has them; false if it did not
/// run.
#[cfg(target_arch = "x86_64")]
#[rustversion::since(1.89)]
#[inline(always)]
fn polynomials_of_block_avx512<const STORED: usize, const SUM: bool>(
    dirs: &[Vec3<f64>],
    out: &mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) -> bool {
    let has = crate::fastmath::avx512_detected();
    if has {
        // SAFETY: the CPU has AVX-512 Foundation, the one feature the function is compiled
        // for.
        unsafe {
            super::spherical_harmonics_avx512::polynomials_of_block_avx512::<STORED, SUM>(
                dirs, out, sums, first,
            )
        };
    }
    has
}

#[cfg(target_arch = "x86_64")]
#[rustversion::before(1.89)]
#[inline(always)]
fn polynomials_of_block_avx512<const STORED: usize, const SUM: bool>(
    _: &[Vec3<f64>],
    _: &mut [[f64; COUNT]],
    _: &mut LaneSums,
    _: usize,
) -> bool {
    false
}

/// The directions of a block before the first one of sum lane 0, one by one, so that a vector
/// form's steps of eight (or of two times four) start at lane 0: the rest of the block, its
/// rows and the lane of its first direction. Without `SUM` the lanes do not matter, and
/// nothing is done.
#[inline(always)]
pub(super) fn one_by_one_to_lane_zero<'d, 'o, const STORED: usize, const SUM: bool>(
    dirs: &'d [Vec3<f64>],
    out: &'o mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) -> (&'d [Vec3<f64>], &'o mut [[f64; COUNT]], usize) {
    let head = if SUM {
        (SUM_LANES - first % SUM_LANES) % SUM_LANES
    } else {
        0
    }
    .min(dirs.len());
    let (head_rows, out) = if STORED > 0 {
        out.split_at_mut(head)
    } else {
        (&mut [][..], &mut [][..])
    };
    polynomials_of_block_one_by_one::<STORED, SUM>(&dirs[..head], head_rows, sums, first);
    (&dirs[head..], out, first + head)
}

/// [`polynomials_of_block_into`] one direction at a time: the definition, the baseline
/// path, and the vector paths' directions before and after their whole steps.
#[inline(always)]
pub(super) fn polynomials_of_block_one_by_one<const STORED: usize, const SUM: bool>(
    dirs: &[Vec3<f64>],
    out: &mut [[f64; COUNT]],
    sums: &mut LaneSums,
    first: usize,
) {
    for (i, &d) in dirs.iter().enumerate() {
        let p = polynomials(d);
        if SUM {
            let lane = (first + i) % SUM_LANES;
            for (s, v) in sums.iter_mut().zip(&p) {
                s[lane] += v;
            }
        }
        if STORED > 0 {
            out[i][..STORED].copy_from_slice(&p[..STORED]);
        }
    }
}

/// The unnormalised polynomials `P_lm(x, y, z)` for a unit direction, in index order.
///
/// About 30 multiplications; this is the inner loop of the Sobolev tests.
#[inline(always)]
pub(crate) fn polynomials(omega: Vec3<f64>) -> [f64; COUNT] {
    let [x, y, z] = omega;
    let (x2, y2, z2) = (x * x, y * y, z * z);
    let (xy, yz, xz) = (x * y, y * z, x * z);
    let d = x2 - y2; // x^2 - y^2
    let a = 3.0 * x2 - y2; // 3x^2 - y^2
    let b = x2 - 3.0 * y2; // x^2 - 3y^2
    let z5 = 5.0 * z2;
    let z7 = 7.0 * z2;
    [
        // l = 1
        y,
        z,
        x,
        // l = 2
        xy,
        yz,
        3.0 * z2 - 1.0,
        xz,
        d,
        // l = 3
        y * a,
        xy * z,
        y * (z5 - 1.0),
        z * (z5 - 3.0),
        x * (z5 - 1.0),
        z * d,
        x * b,
        // l = 4
        xy * d,
        yz * a,
        xy * (z7 - 1.0),
        yz * (z7 - 3.0),
        z2 * (35.0 * z2 - 30.0) + 3.0,
        xz * (z7 - 3.0),
        d * (z7 - 1.0),
        xz * b,
        x2 * b - y2 * a,
    ]
}

/// The constants `c_lm` with `Y_lm = c_lm P_lm`, in index order.
pub(crate) fn normalization() -> [f64; COUNT] {
    let c1 = (3.0 / (4.0 * PI)).sqrt();
    let c2a = 0.5 * (15.0 / PI).sqrt();
    let c20 = 0.25 * (5.0 / PI).sqrt();
    let c22 = 0.25 * (15.0 / PI).sqrt();
    let c33 = 0.25 * (35.0 / (2.0 * PI)).sqrt();
    let c32 = 0.5 * (105.0 / PI).sqrt();
    let c31 = 0.25 * (21.0 / (2.0 * PI)).sqrt();
    let c30 = 0.25 * (7.0 / PI).sqrt();
    let c32b = 0.25 * (105.0 / PI).sqrt();
    let c44 = 0.75 * (35.0 / PI).sqrt();
    let c43 = 0.75 * (35.0 / (2.0 * PI)).sqrt();
    let c42 = 0.75 * (5.0 / PI).sqrt();
    let c41 = 0.75 * (5.0 / (2.0 * PI)).sqrt();
    let c40 = (3.0 / 16.0) * (1.0 / PI).sqrt();
    let c42b = (3.0 / 8.0) * (5.0 / PI).sqrt();
    let c44b = (3.0 / 16.0) * (35.0 / PI).sqrt();
    [
        c1, c1, c1, // l = 1
        c2a, c2a, c20, c2a, c22, // l = 2
        c33, c32, c31, c30, c31, c32b, c33, // l = 3
        c44, c43, c42, c41, c40, c41, c42b, c43, c44b, // l = 4
    ]
}

/// The 24 orthonormal real harmonics `Y_lm(omega)` of degrees 1 to 4, in index order.
#[cfg(test)]
pub fn real_sh(omega: Vec3<f64>) -> [f64; COUNT] {
    let p = polynomials(omega);
    let c = normalization();
    std::array::from_fn(|i| c[i] * p[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss-Legendre nodes and weights on [-1, 1] (Newton's method on P_n).
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 0.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-16 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// A product rule exact for polynomials of degree <= 9 on the sphere: Gauss-Legendre in
    /// z with 8 nodes (exact to degree 15) times 16 equally spaced azimuths (exact for
    /// trigonometric degree < 16). Products of two harmonics of degree <= 4 have degree <= 8.
    fn sphere_rule() -> Vec<(Vec3<f64>, f64)> {
        let mut rule = Vec::new();
        for (z, w) in gauss_legendre(8) {
            let r = (1.0 - z * z).sqrt();
            for k in 0..16 {
                let phi = 2.0 * PI * (k as f64 + 0.3) / 16.0;
                rule.push(([r * phi.cos(), r * phi.sin(), z], w * 2.0 * PI / 16.0));
            }
        }
        rule
    }

    #[test]
    fn quadrature_rule_is_exact_on_known_integrals() {
        let rule = sphere_rule();
        let area: f64 = rule.iter().map(|(_, w)| w).sum();
        assert!((area - 4.0 * PI).abs() < 1e-13);
        // ∫ z^4 dω = 4 pi / 5, ∫ x^2 y^2 dω = 4 pi / 15.
        let z4: f64 = rule.iter().map(|(o, w)| w * o[2].powi(4)).sum();
        let x2y2: f64 = rule
            .iter()
            .map(|(o, w)| w * o[0] * o[0] * o[1] * o[1])
            .sum();
        assert!((z4 - 4.0 * PI / 5.0).abs() < 1e-13);
        assert!((x2y2 - 4.0 * PI / 15.0).abs() < 1e-13);
    }

    #[test]
    fn harmonics_are_orthonormal_and_have_zero_mean() {
        let rule = sphere_rule();
        let mut gram = [[0.0f64; COUNT]; COUNT];
        let mut mean = [0.0f64; COUNT];
        for (omega, w) in &rule {
            let y = real_sh(*omega);
            for i in 0..COUNT {
                mean[i] += w * y[i];
                for (g, yj) in gram[i].iter_mut().zip(&y) {
                    *g += w * y[i] * yj;
                }
            }
        }
        for i in 0..COUNT {
            assert!(mean[i].abs() < 1e-13, "Y_{i} has mean {}", mean[i]);
            for (j, g) in gram[i].iter().enumerate() {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((g - want).abs() < 1e-13, "<Y_{i}, Y_{j}> = {g}");
            }
        }
    }

    #[test]
    fn addition_theorem_holds_for_every_degree() {
        // sum_m Y_lm(ω)^2 = (2l + 1) / (4 pi) at every ω: each degree block spans all the
        // harmonics of that degree, not just an orthonormal set of the right size.
        let mut rng = crate::rng::chunk_rng(11, 0, 0);
        for _ in 0..200 {
            let u = crate::rng::uniform_f64(&mut rng);
            let v = crate::rng::uniform_f64(&mut rng);
            let z = 2.0 * v - 1.0;
            let r = (1.0 - z * z).sqrt();
            let phi = 2.0 * PI * u;
            let y = real_sh([r * phi.cos(), r * phi.sin(), z]);
            for (l, range) in DEGREE_RANGES.iter().enumerate() {
                let s: f64 = y[range.clone()].iter().map(|v| v * v).sum();
                let want = (2 * (l + 1) + 1) as f64 / (4.0 * PI);
                assert!((s - want).abs() < 1e-14, "degree {}: {s} vs {want}", l + 1);
            }
        }
    }

    #[test]
    fn index_layout() {
        assert_eq!(index(1, -1), 0);
        assert_eq!(index(1, 1), 2);
        assert_eq!(index(2, -2), 3);
        assert_eq!(index(3, 0), 11);
        assert_eq!(index(4, 4), 23);
        for (l, r) in DEGREE_RANGES.iter().enumerate() {
            let l = l + 1;
            assert_eq!(r.start, index(l, -(l as isize)));
            assert_eq!(r.end, index(l, l as isize) + 1);
        }
        // Y_10 is sqrt(3 / 4pi) z.
        let y = real_sh([0.0, 0.0, 1.0]);
        assert!((y[index(1, 0)] - (3.0 / (4.0 * PI)).sqrt()).abs() < 1e-16);
    }

    /// Each vector form the CPU can run gives the rows and sums of the one-by-one loop, bit
    /// for bit, for every stored width and block lengths around their four- and eight-lane
    /// steps: the dispatcher picks only the widest, so the narrower ones are tested here.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn every_vector_form_is_the_scalar_loop_bit_for_bit() {
        fn compare<const STORED: usize, const SUM: bool>(
            dirs: &[Vec3<f64>],
            form: &str,
            run: impl Fn(&[Vec3<f64>], &mut [[f64; COUNT]], &mut LaneSums, usize),
        ) {
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for (len, first) in (0..=20)
                .chain([63, 64, 65, dirs.len()])
                .flat_map(|len| [(len, 0), (len, 3), (len, 7)])
            {
                let block = &dirs[..len];
                let rows = if STORED > 0 { len } else { 0 };
                let (mut want, mut got) =
                    (vec![[f64::NAN; COUNT]; rows], vec![[f64::NAN; COUNT]; rows]);
                let start: LaneSums = std::array::from_fn(|k| {
                    std::array::from_fn(|j| 0.25 * k as f64 - 1.0 + 0.125 * j as f64)
                });
                let (mut want_sums, mut got_sums) = (start, start);
                polynomials_of_block_one_by_one::<STORED, SUM>(
                    block,
                    &mut want,
                    &mut want_sums,
                    first,
                );
                run(block, &mut got, &mut got_sums, first);
                let at = format!(
                    "{form}, STORED {STORED}, SUM {SUM}, {len} directions from lane {first}"
                );
                assert_eq!(
                    bits(got_sums.as_flattened()),
                    bits(want_sums.as_flattened()),
                    "sums: {at}"
                );
                for (g, w) in got.iter().zip(&want) {
                    // Columns past STORED keep their NaN in both.
                    assert_eq!(bits(g), bits(w), "rows: {at}");
                }
            }
        }
        fn every_width(dirs: &[Vec3<f64>]) {
            macro_rules! forms {
                ($stored:literal, $sum:literal) => {
                    if std::arch::is_x86_feature_detected!("avx2") {
                        compare::<$stored, $sum>(dirs, "AVX2", |d, o, s, f| unsafe {
                            // SAFETY: the CPU has AVX2.
                            super::super::spherical_harmonics_avx2::polynomials_of_block_avx2::<
                                $stored,
                                $sum,
                            >(d, o, s, f)
                        });
                    }
                    compare::<$stored, $sum>(dirs, "widest", |d, o, s, f| {
                        polynomials_of_block_into::<$stored, $sum>(d, o, s, f)
                    });
                    compare::<$stored, $sum>(dirs, "AVX-512 set aside", |d, o, s, f| {
                        crate::fastmath::without_avx512(|| {
                            polynomials_of_block_into::<$stored, $sum>(d, o, s, f)
                        })
                    });
                };
            }
            forms!(0, true);
            forms!(4, false);
            forms!(8, true);
            forms!(8, false);
            forms!(12, true);
            forms!(20, false);
            forms!(24, true);
            forms!(24, false);
        }
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            // SplitMix64 (Steele, Lea and Flood 2014), enough for test directions.
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut dirs: Vec<Vec3<f64>> = (0..300)
            .map(|_| {
                let z = 2.0 * uniform() - 1.0;
                let phi = 2.0 * PI * uniform();
                let r = (1.0 - z * z).sqrt();
                [r * phi.cos(), r * phi.sin(), z]
            })
            .collect();
        // Signed zeros and the axes early, so that the short blocks hold them too.
        let axes: [Vec3<f64>; 5] = [
            [0.0, 0.0, 1.0],
            [-0.0, 0.0, -1.0],
            [0.0, -0.0, 1.0],
            [1.0, -0.0, 0.0],
            [-0.0, -1.0, -0.0],
        ];
        for (k, a) in axes.into_iter().enumerate() {
            dirs.insert(3 * k + 1, a);
        }
        every_width(&dirs);
    }
}
