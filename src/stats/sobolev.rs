//! Sobolev tests of uniformity on the sphere, degrees 1 to 4, by streaming sums of real
//! spherical harmonics (no binning, O(24) work a sample, O(1) memory).
//!
//! For directions `ω_1..ω_n` and a degree `l`,
//!
//! `S_l = (4 pi / n) sum_{m=-l..l} (sum_i Y_lm(ω_i))^2`,
//!
//! with `Y_lm` orthonormal on the sphere ([`super::spherical_harmonics`]). Under uniformity
//! each `sum_i Y_lm(ω_i)` has mean 0 and variance `n / (4 pi)`, and the 24 sums are
//! uncorrelated, so by the central limit theorem `S_l -> chi2(2l + 1)` and the `S_l` are
//! asymptotically independent; their sum over `l = 1..4` tends to `chi2(24)`. These are the
//! Sobolev tests of Giné, "Invariant tests for uniformity on compact Riemannian manifolds
//! based on Sobolev norms", Ann. Statist. 3(6), 1975, with weights on single degrees (Prentice,
//! "On invariant tests of uniformity for directions and orientations", Ann. Statist. 6(1),
//! 1978; Jupp, "Data-driven Sobolev tests of uniformity on compact Riemannian manifolds",
//! Ann. Statist. 36(3), 2008). `S_1 = 3 n |mean ω|^2` is Rayleigh's test and `S_2` Bingham's;
//! `S_l` is invariant under rotations of the data.
//!
//! Degree `l` sees departures whose density has a degree-`l` component. The cube-normalised
//! sampler without its rejection step has the symmetry of the cube, whose lowest
//! non-constant invariant harmonic has degree 4: it is invisible to `S_1..S_3` and seen by
//! `S_4` (tested below).
//!
//! # Accuracy at large n
//!
//! `push` adds 24 polynomial values (each `|P_lm| <= 35`) into f64 sums. Naive summation of
//! `k` terms has error at most about `k eps sum |terms|`, and typically `sqrt(k) eps` times
//! the partial sums. Callers that run `1e9` samples push into one accumulator per chunk (say
//! `2^20` samples) and [`SobolevAccumulator::merge`] the chunks in a fixed order: the error on
//! each sum is then bounded by about `(chunk + chunks) eps max|P| n`, under `1e-4` absolute
//! against a null standard deviation `sqrt(n / 4pi) ~ 9e3` at `n = 1e9`, i.e. a relative
//! error below `1e-8` in `S_l`. Merging in a fixed order makes the result bit-identical for
//! any number of threads.

use super::chi_square::chi_square_limit_stat;
use super::spherical_harmonics::{self as sh, COUNT, DEGREE_RANGES};
use super::{TestOutcome, TestStat};
use crate::geometry::Vec3;
use serde_json::json;
use std::f64::consts::PI;

/// The test names, degree 1 to 4, then the sum.
pub const NAMES: [&str; 5] = [
    "sobolev-1",
    "sobolev-2",
    "sobolev-3",
    "sobolev-4",
    "sobolev-1..4",
];

/// Below this many samples the chi-square approximation is not trusted and the tests are
/// skipped. Simulated rejection rates (2e5 repeats each) at alpha = 0.01 and 0.001: at
/// n = 100 every statistic rejects 0.8 to 1.03 times the nominal rate (the single degrees err
/// on the conservative side); at n = 50 the sum rejects 1.24 times too often at 0.001, at
/// n = 20 1.5 times. `tests/stats_calibration.rs` checks calibration at n = 100.
pub const MIN_SAMPLES: u64 = 100;

/// Running sums of the 24 harmonic polynomials over the directions seen, each as eight
/// interleaved partial sums ([`sh::LaneSums`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SobolevAccumulator {
    n: u64,
    sums: sh::LaneSums,
}

impl SobolevAccumulator {
    /// No directions seen yet.
    pub fn new() -> SobolevAccumulator {
        SobolevAccumulator::default()
    }

    /// Adds one unit direction (the caller's vector checks enforce unit length; a norm off by
    /// `e` perturbs each term by about `4 e` relative). About 30 multiplications and 24
    /// additions.
    #[inline(always)]
    pub fn push(&mut self, omega: Vec3<f64>) {
        self.push_polynomials(&sh::polynomials(omega));
    }

    /// [`SobolevAccumulator::push`] for a direction whose [`sh::polynomials`] the caller has
    /// (the family shares them with the serial tests).
    #[inline(always)]
    pub(crate) fn push_polynomials(&mut self, p: &[f64; COUNT]) {
        let lane = (self.n % sh::SUM_LANES as u64) as usize;
        for (s, v) in self.sums.iter_mut().zip(p) {
            s[lane] += v;
        }
        self.n += 1;
    }

    /// [`SobolevAccumulator::push`] for each of a block of directions, in order, with the same
    /// sums bit for bit. The first `STORED` polynomials of each direction also go to its row of
    /// `polys` (the family shares the low degrees with the serial tests); with `STORED = 0`
    /// nothing is stored and `polys` may be empty. The sums stay in registers through the
    /// block ([`sh::polynomials_of_block_into`]).
    #[inline]
    pub(crate) fn push_block<const STORED: usize>(
        &mut self,
        dirs: &[Vec3<f64>],
        polys: &mut [[f64; COUNT]],
    ) {
        let first = (self.n % sh::SUM_LANES as u64) as usize;
        sh::polynomials_of_block_into::<STORED, true>(dirs, polys, &mut self.sums, first);
        self.n += dirs.len() as u64;
    }

    /// Adds many unit directions: the same sums as pushing them one by one, bit for bit, in
    /// vector lanes where the CPU has them.
    pub fn push_all(&mut self, omegas: &[Vec3<f64>]) {
        self.push_block::<0>(omegas, &mut []);
    }

    /// Adds another accumulator's directions. Merge chunks in a fixed order for
    /// bit-identical results.
    pub fn merge(&mut self, other: &SobolevAccumulator) {
        for (s, v) in self.sums.iter_mut().zip(&other.sums) {
            for (a, b) in s.iter_mut().zip(v) {
                *a += b;
            }
        }
        self.n += other.n;
    }

    /// Directions seen so far.
    pub fn n(&self) -> u64 {
        self.n
    }

    /// `sum_i P_lm(ω_i)`, the unnormalised sums, in the index order of
    /// [`super::spherical_harmonics`] (the serial tests derive their moments from them).
    pub(crate) fn polynomial_sums(&self) -> [f64; COUNT] {
        self.sums.map(|lanes| sh::combined(&lanes))
    }

    /// `sum_i Y_lm(ω_i)`, normalised, in the index order of [`super::spherical_harmonics`].
    pub(crate) fn harmonic_sums(&self) -> [f64; COUNT] {
        let c = sh::normalization();
        let s = self.polynomial_sums();
        std::array::from_fn(|i| c[i] * s[i])
    }

    /// `S_1 .. S_4` (see the module documentation); zeros when empty.
    pub fn statistics(&self) -> [f64; 4] {
        if self.n == 0 {
            return [0.0; 4];
        }
        let y = self.harmonic_sums();
        let scale = 4.0 * PI / self.n as f64;
        std::array::from_fn(|l| {
            scale
                * y[DEGREE_RANGES[l].clone()]
                    .iter()
                    .map(|v| v * v)
                    .sum::<f64>()
        })
    }

    /// The five tests `sobolev-1` (Rayleigh, chi2(3)), `sobolev-2` (Bingham, chi2(5)),
    /// `sobolev-3` (chi2(7)), `sobolev-4` (chi2(9)) and `sobolev-1..4` (their sum, chi2(24)),
    /// or all five skipped below [`MIN_SAMPLES`] directions.
    ///
    /// Metrics: `n`; `mean_resultant_length` (`|mean ω|`) on `sobolev-1`; `log10_p` where the
    /// p-value underflows.
    pub fn finish(&self) -> Vec<TestOutcome> {
        if self.n < MIN_SAMPLES {
            let reason = format!(
                "n = {} directions; the chi-square approximation of the Sobolev statistics \
                 needs at least {MIN_SAMPLES}",
                self.n
            );
            return NAMES
                .iter()
                .map(|name| TestOutcome::skipped(*name, reason.clone()))
                .collect();
        }
        let s = self.statistics();
        let total: f64 = s.iter().sum();
        let mut out = Vec::with_capacity(5);
        for (l, &stat) in s.iter().enumerate() {
            let mut t = chi_square_stat(NAMES[l], stat, (2 * l + 3) as f64, self.n);
            if l == 0 {
                let r = (stat / (3.0 * self.n as f64)).sqrt();
                t.metrics.insert("mean_resultant_length".into(), json!(r));
            }
            out.push(TestOutcome::Ran(t));
        }
        out.push(TestOutcome::Ran(chi_square_stat(
            NAMES[4],
            total,
            COUNT as f64,
            self.n,
        )));
        out
    }
}

fn chi_square_stat(name: &str, statistic: f64, dof: f64, n: u64) -> TestStat {
    let mut t = chi_square_limit_stat(name, statistic, dof);
    t.metrics.insert("n".into(), json!(n));
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::normalize;
    use crate::rng::{chunk_rng, uniform_f64, HatRng};
    use rand::Rng;
    use rand_distr::StandardNormal;

    fn gaussian_direction(rng: &mut HatRng) -> Vec3<f64> {
        normalize([
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        ])
    }

    fn stats(o: &[TestOutcome]) -> Vec<TestStat> {
        o.iter().map(|t| t.ran().expect("ran").clone()).collect()
    }

    /// The block form, storing all the rows, the first eight columns or nothing, gives the
    /// sums of `push` one at a time and the rows of `polynomials`, bit for bit, for blocks of
    /// every length around the four- and eight-direction steps, blocks that start in any of
    /// the eight sum lanes among them (the vector path the CPU has, the scalar loop
    /// otherwise).
    #[test]
    fn push_block_is_push_one_at_a_time_bit_for_bit() {
        let mut rng = chunk_rng(8, 0, 0);
        let mut dirs: Vec<Vec3<f64>> = (0..700).map(|_| gaussian_direction(&mut rng)).collect();
        // Signed zeros and the axes, where a product's sign is all there is to get right.
        dirs.extend([
            [0.0, 0.0, 1.0],
            [-0.0, 0.0, -1.0],
            [0.0, -0.0, 1.0],
            [1.0, -0.0, 0.0],
            [-0.0, -1.0, -0.0],
        ]);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let mut one = SobolevAccumulator::new();
        for &d in &dirs {
            one.push(d);
        }
        for block_len in [1, 2, 3, 4, 5, 7, 8, 9, 128, 705] {
            let (mut rows, mut sums_only) = (SobolevAccumulator::new(), SobolevAccumulator::new());
            let mut polys = vec![[f64::NAN; COUNT]; block_len];
            let mut low = vec![[f64::NAN; COUNT]; block_len];
            let mut low_sums = SobolevAccumulator::new();
            for block in dirs.chunks(block_len) {
                let out = &mut polys[..block.len()];
                rows.push_block::<COUNT>(block, out);
                for (row, &d) in out.iter().zip(block) {
                    assert_eq!(bits(row), bits(&sh::polynomials(d)), "{d:?}");
                }
                sums_only.push_block::<0>(block, &mut []);
                // Only the first eight columns are written; the rest keep what they held.
                let out = &mut low[..block.len()];
                low_sums.push_block::<8>(block, out);
                for (row, &d) in out.iter().zip(block) {
                    assert_eq!(bits(&row[..8]), bits(&sh::polynomials(d)[..8]), "{d:?}");
                    assert!(row[8..].iter().all(|x| x.is_nan()));
                }
            }
            assert_eq!(
                bits(low_sums.sums.as_flattened()),
                bits(one.sums.as_flattened()),
                "blocks of {block_len}"
            );
            assert_eq!(
                bits(rows.sums.as_flattened()),
                bits(one.sums.as_flattened()),
                "blocks of {block_len}"
            );
            assert_eq!(
                bits(sums_only.sums.as_flattened()),
                bits(one.sums.as_flattened()),
                "blocks of {block_len}"
            );
            assert_eq!((rows.n, sums_only.n), (one.n, one.n));
        }
    }

    #[test]
    fn rayleigh_and_bingham_match_their_closed_forms() {
        // S_1 = 3 n |mean ω|^2; S_2 = (15 n / 2) (tr(T^2) - 1/3), T = mean ω ω^T.
        let mut rng = chunk_rng(3, 0, 0);
        let mut acc = SobolevAccumulator::new();
        let mut mean = [0.0; 3];
        let mut t = [[0.0; 3]; 3];
        let n = 500;
        for _ in 0..n {
            let o = gaussian_direction(&mut rng);
            let o = normalize([o[0] + 0.3, o[1], o[2]]); // some structure
            acc.push(o);
            for i in 0..3 {
                mean[i] += o[i] / n as f64;
                for j in 0..3 {
                    t[i][j] += o[i] * o[j] / n as f64;
                }
            }
        }
        let s = acc.statistics();
        let rayleigh = 3.0 * n as f64 * crate::geometry::dot(mean, mean);
        let tr_t2: f64 = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .map(|(i, j)| t[i][j] * t[j][i])
            .sum();
        let bingham = 7.5 * n as f64 * (tr_t2 - 1.0 / 3.0);
        assert!((s[0] / rayleigh - 1.0).abs() < 1e-12, "{} {rayleigh}", s[0]);
        assert!((s[1] / bingham - 1.0).abs() < 1e-12, "{} {bingham}", s[1]);
    }

    #[test]
    fn merge_equals_one_pass_and_is_rotation_invariant() {
        let mut rng = chunk_rng(4, 0, 0);
        let dirs: Vec<Vec3<f64>> = (0..3000).map(|_| gaussian_direction(&mut rng)).collect();
        let mut one = SobolevAccumulator::new();
        dirs.iter().for_each(|&d| one.push(d));
        let mut batched = SobolevAccumulator::new();
        batched.push_all(&dirs[..2999]); // a remainder of 3 after the lanes of 4
        batched.push(dirs[2999]);
        assert_eq!(batched.n(), 3000);
        for (a, b) in one.statistics().iter().zip(batched.statistics()) {
            assert!((a - b).abs() < 1e-9 * a.max(1.0));
        }
        let mut merged = SobolevAccumulator::new();
        for chunk in dirs.chunks(700) {
            let mut a = SobolevAccumulator::new();
            chunk.iter().for_each(|&d| a.push(d));
            merged.merge(&a);
        }
        assert_eq!(merged.n(), 3000);
        for (a, b) in one.statistics().iter().zip(merged.statistics()) {
            assert!((a - b).abs() < 1e-9 * a.max(1.0));
        }
        let rot = crate::geometry::Rotation::from_uniforms(0.3, 0.6, 0.9);
        let mut rotated = SobolevAccumulator::new();
        dirs.iter().for_each(|&d| rotated.push(rot.apply(d)));
        for (a, b) in one.statistics().iter().zip(rotated.statistics()) {
            assert!((a - b).abs() < 1e-9 * a.max(1.0), "{a} vs {b}");
        }
    }

    #[test]
    fn streaming_sum_is_accurate_at_a_million() {
        // Against Neumaier-compensated sums of the same values.
        let mut rng = chunk_rng(5, 0, 0);
        let mut acc = SobolevAccumulator::new();
        let mut sum = [0.0f64; COUNT];
        let mut comp = [0.0f64; COUNT];
        for _ in 0..1_000_000 {
            let o = gaussian_direction(&mut rng);
            acc.push(o);
            for (i, v) in sh::polynomials(o).into_iter().enumerate() {
                let t = sum[i] + v;
                comp[i] += if sum[i].abs() >= v.abs() {
                    (sum[i] - t) + v
                } else {
                    (v - t) + sum[i]
                };
                sum[i] = t;
            }
        }
        let got = acc.polynomial_sums();
        for i in 0..COUNT {
            let exact = sum[i] + comp[i];
            // Null standard deviation of a sum is about sqrt(n) = 1e3; demand 1e-9 of it.
            assert!((got[i] - exact).abs() < 1e-6, "{i}: {} vs {exact}", got[i]);
        }
    }

    #[test]
    fn few_samples_are_skipped() {
        let mut acc = SobolevAccumulator::new();
        acc.push([0.0, 0.0, 1.0]);
        let out = acc.finish();
        assert_eq!(out.len(), 5);
        for (o, name) in out.iter().zip(NAMES) {
            assert_eq!(o.name(), name);
            assert!(matches!(o, TestOutcome::Skipped(s) if s.reason.contains("n = 1 ")));
        }
    }

    #[test]
    fn all_on_one_point_underflows_to_the_bound_with_log_p() {
        let mut acc = SobolevAccumulator::new();
        for _ in 0..100_000 {
            acc.push([0.0, 0.0, 1.0]);
        }
        for t in stats(&acc.finish()) {
            if t.name == "sobolev-3" || t.name == "sobolev-1" {
                assert!(t.p_value.is_upper_bound, "{}", t.name);
                assert!(t.metrics["log10_p"].as_f64().unwrap() < -300.0);
            }
        }
    }

    #[test]
    fn cube_without_rejection_is_seen_at_degree_four() {
        // Points uniform in the cube [-1,1]^3, normalised, no rejection: cubic symmetry.
        let mut rng = chunk_rng(6, 0, 0);
        let mut acc = SobolevAccumulator::new();
        for _ in 0..100_000 {
            let c = [
                2.0 * uniform_f64(&mut rng) - 1.0,
                2.0 * uniform_f64(&mut rng) - 1.0,
                2.0 * uniform_f64(&mut rng) - 1.0,
            ];
            acc.push(normalize(c));
        }
        let t = stats(&acc.finish());
        assert!(t[3].p_value.value < 1e-10, "sobolev-4 p = {}", t[3].p_value);
        assert!(
            t[4].p_value.value < 1e-10,
            "sobolev-1..4 p = {}",
            t[4].p_value
        );
        // Degrees 1-3: the population values of the harmonic means are exactly 0, so
        // S_l / n tends to 0 instead of growing; at n = 1e5 a real degree-l component of
        // the density would give S_l / n of order 1.
        for (l, s) in t.iter().take(3).enumerate() {
            assert!(s.statistic / 1e5 < 1e-2, "S_{} = {}", l + 1, s.statistic);
        }
    }
}
