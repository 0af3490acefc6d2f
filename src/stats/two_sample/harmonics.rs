//! A binning-free two-sample test: Hotelling's `T^2` on the mean real spherical harmonics of
//! degrees 1 to 4, with the pooled covariance.
//!
//! With `f(ω)` the vector of the `k` harmonics of the degrees tested
//! ([`crate::stats::spherical_harmonics`]; `k = 2l + 1` for one degree `l`, 24 for degrees 1 to
//! 4), `d = mean_A f - mean_B f` and `S` the pooled within-sample covariance of `f`,
//!
//! `T^2 = (n_a n_b / N) d^T S^-1 d`.
//!
//! Under "A and B draw the same distribution", whatever that distribution is, `d` has mean 0
//! and covariance `Σ (1/n_a + 1/n_b)` with `Σ` the common covariance of `f`, which `S`
//! estimates; the harmonics are bounded, so by the central limit theorem `T^2 -> chi2(k)`
//! (Hotelling, "The generalization of Student's ratio", Ann. Math. Statist. 2(3), 1931;
//! Anderson, *An Introduction to Multivariate Statistical Analysis*, 3rd ed., sec. 5.3). The
//! p-value is taken from the finite-sample form `F = (N - k - 1) / (k (N - 2)) T^2 ~
//! F(k, N - k - 1)`, exact for normal features and asymptotically the same law; where it
//! underflows, `log10_p` comes from the chi-square limit.
//!
//! Why the pooled covariance and not the one-sample Sobolev scaling `4 pi / n`: that scaling is
//! the covariance of the harmonics under the *uniform* law only. Two samplers of a lobe share a
//! law far from uniform; whitening by the covariance both samples estimate makes the test valid
//! for any common law, and equal to the two-sample Sobolev statistic of degrees `1..l` when
//! the common law is uniform (the Sobolev test of Giné 1975 with the two-sample means, as in
//! Jupp 2008). `T^2` does not change under any invertible linear map of the features, so it is
//! invariant under rotations of the data (each degree's harmonics span a rotation-invariant
//! space) and the unnormalised polynomials serve as features.
//!
//! A law so concentrated that some combination of the harmonics is (numerically) constant,
//! a narrow lobe, makes `S` singular: the test is skipped with that reason, as the serial
//! tests are ([`crate::stats::serial`]), never run on a noise-dominated inverse.

use crate::stats::chi_square::{chi_square_limit_stat, ln_chi_square_sf};
use crate::stats::serial::{add_product, cholesky, forward_substitute, lanes, Lanes};
use crate::stats::spherical_harmonics::{self as sh, COUNT, DEGREE_RANGES};
use crate::stats::{PValue, TestOutcome};
use serde_json::json;
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// Test names, degree 1 to 4, then all four together.
pub const NAMES: [&str; 5] = [
    "harmonics-1",
    "harmonics-2",
    "harmonics-3",
    "harmonics-4",
    "harmonics-1..4",
];

/// The feature index ranges of the five tests of [`NAMES`].
const BLOCKS: [std::ops::Range<usize>; 5] = [
    DEGREE_RANGES[0].start..DEGREE_RANGES[0].end,
    DEGREE_RANGES[1].start..DEGREE_RANGES[1].end,
    DEGREE_RANGES[2].start..DEGREE_RANGES[2].end,
    DEGREE_RANGES[3].start..DEGREE_RANGES[3].end,
    0..COUNT,
];

/// Fewest directions in each sample for the limit law to be trusted (the one-sample Sobolev
/// tests' bound, [`crate::stats::sobolev::MIN_SAMPLES`]).
pub const MIN_SAMPLES: u64 = crate::stats::sobolev::MIN_SAMPLES;

/// Streaming first and second moments of the 24 harmonic polynomials of one sample.
///
/// Sums are taken about a shift, the first direction's features, so that a concentrated law
/// (whose features are nearly constant) does not lose its covariance to cancellation in
/// `E[f f^T] - E[f] E[f]^T`. `products` holds only `a <= b`.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicMoments {
    n: u64,
    shift: Option<[f64; COUNT]>,
    sum: [f64; COUNT],
    products: Box<[[f64; COUNT]; COUNT]>,
}

impl Default for HarmonicMoments {
    fn default() -> Self {
        HarmonicMoments {
            n: 0,
            shift: None,
            sum: [0.0; COUNT],
            products: Box::new([[0.0; COUNT]; COUNT]),
        }
    }
}

impl HarmonicMoments {
    /// Empty sums.
    pub fn new() -> HarmonicMoments {
        HarmonicMoments::default()
    }

    /// Directions seen.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// Adds one unit direction.
    #[inline]
    pub fn push(&mut self, omega: crate::geometry::Vec3<f64>) {
        let p = sh::polynomials(omega);
        let shift = *self.shift.get_or_insert(p);
        let f: [f64; COUNT] = std::array::from_fn(|i| p[i] - shift[i]);
        self.n += 1;
        for a in 0..COUNT {
            self.sum[a] += f[a];
            let row = &mut self.products[a];
            for b in a..COUNT {
                row[b] += f[a] * f[b];
            }
        }
    }

    /// [`HarmonicMoments::push`] for each of a block of consecutive directions, in order,
    /// given their [`sh::polynomials`]: the same sums, bit for bit. Each sum still adds its
    /// terms in stream order; the block goes through passes, the feature sums and then a few
    /// rows of the products at a time, each holding its sums in vector registers through the
    /// whole block, as [`crate::stats::serial::SerialMoments::push_block`] does (one direction
    /// at a time loads and stores all 324 sums, each a chain of additions through memory).
    #[inline(always)]
    pub(crate) fn push_block(&mut self, block: &[[f64; COUNT]]) {
        const ROWS: usize = 128;
        let Some(first) = block.first() else {
            return;
        };
        let shift = *self.shift.get_or_insert(*first);
        let mut features = [[0.0; COUNT]; ROWS];
        for rows in block.chunks(ROWS) {
            let f = &mut features[..rows.len()];
            for (f, p) in f.iter_mut().zip(rows) {
                *f = std::array::from_fn(|i| p[i] - shift[i]);
            }
            self.push_sums(f);
            // Row `a` needs the columns `b >= a`: from 4 floor(a / 4), in `V` vectors. At most
            // 12 vectors of sums a pass.
            self.push_rows::<0, 2, 6>(f);
            self.push_rows::<2, 2, 6>(f);
            self.push_rows::<4, 2, 5>(f);
            self.push_rows::<6, 2, 5>(f);
            self.push_rows::<8, 2, 4>(f);
            self.push_rows::<10, 2, 4>(f);
            self.push_rows::<12, 4, 3>(f);
            self.push_rows::<16, 4, 2>(f);
            self.push_rows::<20, 4, 1>(f);
        }
        self.n += block.len() as u64;
    }

    /// The feature sums over `features` (about the shift).
    #[inline(always)]
    fn push_sums(&mut self, features: &[[f64; COUNT]]) {
        let mut sum: [Lanes; COUNT / 4] = std::array::from_fn(|v| lanes(&self.sum, 4 * v));
        for f in features {
            for (v, s) in sum.iter_mut().enumerate() {
                for (t, &x) in s.iter_mut().zip(&lanes(f, 4 * v)) {
                    *t += x;
                }
            }
        }
        for (v, s) in sum.iter().enumerate() {
            self.sum[4 * v..4 * v + 4].copy_from_slice(s);
        }
    }

    /// Rows `A .. A + R` of the products over `features`, in the `V` four-lane vectors from
    /// column `4 (6 - V)`, which hold the rows' columns `b >= a`. Whole vectors are summed and
    /// only the columns `b >= a` are kept: below the diagonal the products stay 0.
    #[inline(always)]
    fn push_rows<const A: usize, const R: usize, const V: usize>(
        &mut self,
        features: &[[f64; COUNT]],
    ) {
        let c = COUNT - 4 * V;
        debug_assert!(c <= A && A + R <= COUNT);
        let mut rows: [[Lanes; V]; R] = std::array::from_fn(|r| {
            std::array::from_fn(|v| lanes(&self.products[A + r], c + 4 * v))
        });
        for f in features {
            let columns: [Lanes; V] = std::array::from_fn(|v| lanes(f, c + 4 * v));
            for (r, row) in rows.iter_mut().enumerate() {
                for (s, x) in row.iter_mut().zip(&columns) {
                    add_product(s, f[A + r], x);
                }
            }
        }
        for (r, row) in rows.iter().enumerate() {
            let out = &mut self.products[A + r];
            for (j, s) in row.iter().flatten().enumerate() {
                if c + j >= A + r {
                    out[c + j] = *s;
                }
            }
        }
    }

    /// Adds the sums of another stretch of directions, re-expressed about this one's shift:
    /// with `delta = s_other - s_self`, features about `s_self` are `f' = f + delta`, so
    /// `sum f' = sum f + n delta` and `sum f'_a f'_b = sum f_a f_b + delta_a sum f_b +
    /// sum f_a delta_b + n delta_a delta_b`. For a concentrated law `delta` is small, so this
    /// keeps the cancellation-free covariance of [`HarmonicMoments::push`]. Merge in a fixed
    /// order for bit-identical sums.
    pub fn merge(&mut self, other: &HarmonicMoments) {
        let Some(theirs) = other.shift else {
            return;
        };
        let ours = *self.shift.get_or_insert(theirs);
        let delta: [f64; COUNT] = std::array::from_fn(|i| theirs[i] - ours[i]);
        let m = other.n as f64;
        for a in 0..COUNT {
            self.sum[a] += other.sum[a] + m * delta[a];
            for b in a..COUNT {
                self.products[a][b] += other.products[a][b]
                    + delta[a] * other.sum[b]
                    + other.sum[a] * delta[b]
                    + m * delta[a] * delta[b];
            }
        }
        self.n += other.n;
    }

    /// The mean features (unshifted).
    fn mean(&self) -> [f64; COUNT] {
        let n = self.n as f64;
        let s = self.shift.unwrap_or([0.0; COUNT]);
        std::array::from_fn(|i| s[i] + self.sum[i] / n)
    }

    /// `sum_i (f_i - mean)(f_i - mean)^T` for `a <= b` (the shift cancels).
    fn centred_products(&self, a: usize, b: usize) -> f64 {
        let n = self.n as f64;
        self.products[a][b] - self.sum[a] * self.sum[b] / n
    }

    /// `sum_i f_i(a)^2` about the shift, the scale a singular pivot is judged against.
    fn raw_square(&self, a: usize) -> f64 {
        self.products[a][a]
    }
}

/// The five two-sample harmonic tests of [`NAMES`] for samples `a` and `b`; each is skipped
/// when either sample has fewer than [`MIN_SAMPLES`] directions or when the pooled covariance
/// of its features is singular (module docs). Metrics: `n_a`, `n_b`, `features`, `log10_p`
/// where the p-value underflows.
pub fn hotelling_harmonics(a: &HarmonicMoments, b: &HarmonicMoments) -> Vec<TestOutcome> {
    if a.n < MIN_SAMPLES || b.n < MIN_SAMPLES {
        let reason = format!(
            "n_a = {}, n_b = {}; the limit law of the two-sample harmonic tests needs at least \
             {MIN_SAMPLES} directions in each sample",
            a.n, b.n
        );
        return NAMES
            .iter()
            .map(|n| TestOutcome::skipped(*n, reason.clone()))
            .collect();
    }
    let (ma, mb) = (a.mean(), b.mean());
    let d: [f64; COUNT] = std::array::from_fn(|i| ma[i] - mb[i]);
    let total = (a.n + b.n) as f64;
    let pooled_cov = |i: usize, j: usize| {
        let (i, j) = (i.min(j), i.max(j));
        (a.centred_products(i, j) + b.centred_products(i, j)) / (total - 2.0)
    };
    let raw = |i: usize| (a.raw_square(i) + b.raw_square(i)) / total;
    BLOCKS
        .iter()
        .zip(NAMES)
        .map(|(block, name)| {
            let idx: Vec<usize> = block.clone().collect();
            let s: Vec<Vec<f64>> = idx
                .iter()
                .map(|&i| idx.iter().map(|&j| pooled_cov(i, j)).collect())
                .collect();
            let scale: Vec<f64> = idx.iter().map(|&i| raw(i)).collect();
            let dv: Vec<f64> = idx.iter().map(|&i| d[i]).collect();
            match cholesky(&s, &scale) {
                None => TestOutcome::skipped(
                    name,
                    "the directions are too concentrated (a narrow lobe, a curve or a few \
                     points): the pooled covariance of the harmonics is singular",
                ),
                Some(l) => {
                    let z = forward_substitute(&l, &dv);
                    let q: f64 = z.iter().map(|v| v * v).sum();
                    let t2 = a.n as f64 * b.n as f64 / total * q;
                    TestOutcome::Ran(hotelling_stat(name, t2, idx.len(), a.n, b.n))
                }
            }
        })
        .collect()
}

/// `T^2` on `k` features as a test: the F form's p-value (module docs).
fn hotelling_stat(name: &str, t2: f64, k: usize, n_a: u64, n_b: u64) -> crate::stats::TestStat {
    let total = (n_a + n_b) as f64;
    let kf = k as f64;
    let df2 = total - kf - 1.0;
    let f = df2 / (kf * (total - 2.0)) * t2;
    let sf = FisherSnedecor::new(kf, df2)
        .map(|dist| dist.sf(f))
        .unwrap_or(f64::NAN);
    let mut t = chi_square_limit_stat(name, t2, kf);
    t.p_value = PValue::from_sf(sf);
    t.metrics.remove("log10_p");
    if t.p_value.is_upper_bound {
        let l = ln_chi_square_sf(t2, kf) / std::f64::consts::LN_10;
        if l.is_finite() {
            t.metrics.insert("log10_p".into(), json!(l));
        }
    }
    t.metrics.insert("n_a".into(), json!(n_a));
    t.metrics.insert("n_b".into(), json!(n_b));
    t.metrics.insert("features".into(), json!(k));
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{normalize, Vec3};
    use crate::rng::{chunk_rng, uniform_f64};

    fn uniform(rng: &mut crate::rng::HatRng) -> Vec3<f64> {
        let z = 2.0 * uniform_f64(rng) - 1.0;
        let r = (1.0 - z * z).sqrt();
        let phi = std::f64::consts::TAU * uniform_f64(rng);
        [r * phi.cos(), r * phi.sin(), z]
    }

    fn moments(dirs: impl Iterator<Item = Vec3<f64>>) -> HarmonicMoments {
        let mut m = HarmonicMoments::new();
        dirs.for_each(|d| m.push(d));
        m
    }

    /// The block form keeps every sum in stream order: the same bits as one direction at a
    /// time, for blocks shorter and longer than its inner rows, after single pushes, and for a
    /// concentrated law whose sums about the shift are small.
    #[test]
    fn push_block_is_push_one_at_a_time_bit_for_bit() {
        let mut rng = chunk_rng(23, 0, 0);
        let spread: Vec<Vec3<f64>> = (0..1200).map(|_| uniform(&mut rng)).collect();
        let narrow: Vec<Vec3<f64>> = (0..700)
            .map(|_| {
                let u = uniform(&mut rng);
                normalize([1e-3 * u[0], 1e-3 * u[1], 1.0])
            })
            .collect();
        for (dirs, what) in [(&spread, "spread"), (&narrow, "narrow")] {
            let polys: Vec<[f64; COUNT]> = dirs.iter().map(|&d| sh::polynomials(d)).collect();
            let one = moments(dirs.iter().copied());
            for (size, avx512) in [1, 5, 127, 128, 129, 300, 1200]
                .into_iter()
                .flat_map(|size| [(size, true), (size, false)])
            {
                let mut blocks = HarmonicMoments::new();
                // The first three one at a time, so that the shift comes from `push`.
                dirs[..3].iter().for_each(|&d| blocks.push(d));
                for block in polys[3..].chunks(size) {
                    // As the engine calls it: compiled for the widest vectors the CPU has,
                    // or for AVX2 with AVX-512 set aside.
                    let mut push = || {
                        crate::fastmath::with_widest_vectors(
                            #[inline(always)]
                            || blocks.push_block(block),
                        )
                    };
                    if avx512 {
                        push()
                    } else {
                        crate::fastmath::without_avx512(push)
                    }
                }
                blocks.push_block(&[]);
                assert!(
                    blocks == one,
                    "{what}, blocks of {size}, AVX-512 allowed: {avx512}"
                );
            }
            let mut from_empty = HarmonicMoments::new();
            from_empty.push_block(&polys);
            assert!(from_empty == one, "{what}, one block from empty");
        }
    }

    #[test]
    fn merged_stretches_give_the_statistics_of_one_stream() {
        // A concentrated law (all directions near +z): the merge must re-centre the sums.
        let mut rng = chunk_rng(22, 0, 0);
        let near_z = |rng: &mut crate::rng::HatRng| {
            normalize(crate::geometry::add(
                crate::geometry::scale(uniform(rng), 0.3),
                [0.0, 0.0, 1.0],
            ))
        };
        let a: Vec<Vec3<f64>> = (0..3000).map(|_| near_z(&mut rng)).collect();
        let b: Vec<Vec3<f64>> = (0..2000).map(|_| near_z(&mut rng)).collect();
        let whole = moments(a.iter().copied());
        let mut merged = HarmonicMoments::new();
        for part in a.chunks(700) {
            merged.merge(&moments(part.iter().copied()));
        }
        merged.merge(&HarmonicMoments::new());
        assert_eq!(merged.n(), whole.n());
        let other = moments(b.iter().copied());
        let stats = |m: &HarmonicMoments| -> Vec<f64> {
            hotelling_harmonics(m, &other)
                .iter()
                .map(|t| t.ran().map_or(f64::NAN, |t| t.statistic))
                .collect()
        };
        let (got, want) = (stats(&merged), stats(&whole));
        // A cap this narrow makes the high degrees' covariance singular (skipped, NaN here):
        // the same tests must run, with the same statistics.
        assert!(
            want.iter().filter(|x| x.is_finite()).count() >= 1,
            "{want:?}"
        );
        for (x, y) in got.iter().zip(&want) {
            assert_eq!(x.is_finite(), y.is_finite(), "{got:?} vs {want:?}");
            if y.is_finite() {
                assert!((x - y).abs() <= 1e-6 * y.abs().max(1.0), "{x} vs {y}");
            }
        }
    }

    #[test]
    fn degree_one_equals_the_two_sample_formula() {
        // For degree 1 the features are the coordinates: T^2 is the textbook two-sample
        // Hotelling statistic, computed here directly.
        let mut rng = chunk_rng(21, 0, 0);
        let a: Vec<Vec3<f64>> = (0..400).map(|_| uniform(&mut rng)).collect();
        let b: Vec<Vec3<f64>> = (0..700)
            .map(|_| normalize(crate::geometry::add(uniform(&mut rng), [0.0, 0.0, 0.5])))
            .collect();
        let t = hotelling_harmonics(&moments(a.iter().copied()), &moments(b.iter().copied()));
        let got = t[0].ran().unwrap().statistic;
        let mean = |v: &[Vec3<f64>]| -> [f64; 3] {
            std::array::from_fn(|i| v.iter().map(|d| d[i]).sum::<f64>() / v.len() as f64)
        };
        let (ma, mb) = (mean(&a), mean(&b));
        let mut s = [[0.0; 3]; 3];
        for (v, m) in [(&a, ma), (&b, mb)] {
            for d in v.iter() {
                for i in 0..3 {
                    for j in 0..3 {
                        s[i][j] += (d[i] - m[i]) * (d[j] - m[j]) / 1098.0;
                    }
                }
            }
        }
        // Solve s x = (ma - mb) by Cramer's rule (3 x 3). Features are ordered y, z, x.
        let dv = [ma[1] - mb[1], ma[2] - mb[2], ma[0] - mb[0]];
        let perm = [1, 2, 0];
        let m: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| s[perm[i]][perm[j]]));
        let det = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d0 = det(&m);
        let x: Vec<f64> = (0..3)
            .map(|c| {
                let mut mc = m;
                (0..3).for_each(|r| mc[r][c] = dv[r]);
                det(&mc) / d0
            })
            .collect();
        let want = 400.0 * 700.0 / 1100.0 * (0..3).map(|i| dv[i] * x[i]).sum::<f64>();
        assert!((got / want - 1.0).abs() < 1e-9, "{got} vs {want}");
        assert!(t[0].p_value().unwrap().value < 1e-6);
    }

    #[test]
    fn same_law_far_from_uniform_is_not_rejected_and_a_shift_is() {
        // Both samples from one tilted law (not uniform): the pooled covariance keeps the
        // level; a small extra tilt in B is seen.
        let tilt = |rng: &mut crate::rng::HatRng, s: f64| {
            normalize(crate::geometry::add(uniform(rng), [0.0, 0.0, s]))
        };
        let mut rng = chunk_rng(22, 0, 0);
        let a = moments((0..20_000).map(|_| tilt(&mut rng, 0.8)));
        let b = moments((0..30_000).map(|_| tilt(&mut rng, 0.8)));
        let c = moments((0..30_000).map(|_| tilt(&mut rng, 0.9)));
        for t in hotelling_harmonics(&a, &b) {
            assert!(t.p_value().unwrap().value > 1e-4, "{t:?}");
        }
        let t = hotelling_harmonics(&a, &c);
        assert!(t[4].p_value().unwrap().value < 1e-6, "{:?}", t[4]);
    }

    #[test]
    fn too_few_or_concentrated_directions_are_skipped() {
        let a = moments((0..50).map(|_| [0.0, 0.0, 1.0]));
        assert!(hotelling_harmonics(&a, &a)
            .iter()
            .all(|t| matches!(t, TestOutcome::Skipped(_))));
        let p = moments((0..500).map(|_| [0.0, 0.0, 1.0]));
        let out = hotelling_harmonics(&p, &p);
        assert!(out
            .iter()
            .all(|t| matches!(t, TestOutcome::Skipped(s) if s.reason.contains("singular"))));
    }
}
