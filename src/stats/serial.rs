//! Serial tests: does each direction depend on the one before it?
//!
//! Every other test of the family looks at one direction at a time, so it sees only the
//! marginal distribution of the stream. A sampler whose every output is exactly uniform but
//! whose successive outputs are dependent passes them all. Real bugs of that shape: a buffer of
//! uniforms read with stride 1 instead of 2, so that sample `i` reuses a uniform of sample
//! `i - 1` (`mutant:overlapping-uniforms`); a Markov-chain sampler used as if its outputs were
//! independent; antithetic pairs `omega, -omega` left in a stream meant to be independent; a
//! file written in sorted order. For a renderer these are not harmless: dependent directions in
//! one pixel's estimator break its variance estimate and show up as structured noise.
//!
//! The two tests below test that the stream is independent and identically distributed, not
//! that its law is uniform: their null is "iid, whatever the law", so a rejection says
//! "successive directions are dependent" (or "the law drifts along the stream", which breaks
//! the same assumption), and the other tests say whether the law is right. They run on the
//! directions in stream order, in the family's uniform space (the directions themselves for the
//! uniform sphere, their probability integral transform otherwise,
//! [`crate::targets::Target::to_uniform`]), where a correct sampler's law is uniform.
//!
//! The chi-square limits are asymptotic, and the sizes below ([`MIN_PAIRS`], the pair table's
//! pooling) were calibrated on laws near the uniform one. For an iid law far from uniform,
//! concentrated in a small spike with a thin spread elsewhere, the whitened harmonic features
//! are heavy-tailed and the moment tests converge slowly, so they can reject more often than
//! their level up to about 1e5 pairs. Such a stream is rejected by the one-at-a-time tests
//! too, so the verdict stands; only the attribution (dependence) can then be wrong.
//!
//! - `serial-sh-1` and `serial-sh-1..2`: the lag-1 multivariate portmanteau statistic of the
//!   real spherical harmonics of degree 1 (`k = 3` features) and of degrees 1 and 2 (`k = 8`),
//!   [`super::spherical_harmonics`]. With `f_i` the features of `ω_i`, `μ` their mean, `C0` their
//!   covariance over all `n` directions and `C1 = (1 / n_p) sum_i (f_i - μ)(f_{i+1} - μ)^T` over
//!   the `n_p` successive pairs,
//!
//!   `Q = n_p tr(C1^T C0^-1 C1 C0^-1) -> chi2(k^2)`
//!
//!   for independent, identically distributed directions (Hosking, "The multivariate portmanteau
//!   statistic", J. Amer. Statist. Assoc. 75(371), 1980, at lag 1; Chitturi 1974). The pairs
//!   overlap, and may: `Z_i = (f_i - μ) ⊗ (f_{i+1} - μ)` has covariance `C0 ⊗ C0`, and
//!   neighbouring terms are uncorrelated because each factor has mean 0, so the `Z_i` are
//!   1-dependent and uncorrelated, and the central limit theorem for m-dependent sequences
//!   (Hoeffding and Robbins, Duke Math. J. 15, 1948) gives the limit. `Q` does not change under
//!   any invertible linear map of the features, so the unnormalised harmonic polynomials serve.
//!   Degree 1 is the spherical lag-1 serial correlation (it sees `E[ω_i ω_{i+1}^T] != 0`: Markov
//!   chains, antithetic pairs); degree 2 adds axial dependence (`ω_{i+1}` near `±ω_i`).
//! - `serial-cube-M-chi2`: Pearson's chi-square test of independence (Pearson 1904; degrees of
//!   freedom `(r - 1)(c - 1)`, Fisher, J. Roy. Statist. Soc. 85(1), 1922) on the contingency
//!   table of the non-overlapping pairs `(ω_{2j}, ω_{2j+1})` binned on `cube:M` x `cube:M`
//!   (`36 M^4` pair cells): expected counts `row_a col_b / n_p`. It is the independence form of
//!   Knuth's serial test (*TAOCP* vol. 2, 3rd ed., sec. 3.3.2 B), which uses `n_p p_a p_b` and so
//!   rejects for a wrong marginal too. Non-overlapping, because the counts of overlapping pairs
//!   are not multinomial. It sees dependence that is not smooth, at the scale of a cell.
//!
//! Pairs never straddle the engine's chunks: a chunk starts with a fresh [`SerialMoments`] and
//! an empty pending cell, so the pairing, and so the result, is the same for any thread count.
//! That loses one pair in `2^16`.

use super::chi_square::{chi_square_limit_stat, pool_by_expected, Pooling};
use super::sobolev::SobolevAccumulator;
use super::spherical_harmonics::{self as sh};
use super::TestOutcome;
use crate::geometry::Vec3;
#[cfg(test)]
use feature_sums::square_coefficients;
use feature_sums::FeatureSums;
use serde_json::json;

/// The harmonics of degrees 1 and 2: the first 8 of [`sh::polynomials`].
const DIM: usize = 8;
/// The number of leading harmonic polynomials of a row that [`SerialMoments::push_block`]
/// reads.
pub(crate) const FEATURES: usize = DIM;
/// Of which the first 3 have degree 1.
const DIM_1: usize = 3;

/// The names of the two moment tests.
pub const NAMES: [&str; 2] = ["serial-sh-1", "serial-sh-1..2"];

/// Below this many successive pairs the chi-square limit of the moment tests is not trusted.
/// Simulated rejection rates over nominal, `serial-sh-1` and `serial-sh-1..2` at alpha =
/// 0.01 / 0.001 (4e4 repeats of Gaussian-made uniform directions, binomial noise about 5% at
/// 0.01 and 16% at 0.001): at 250 pairs 0.99 / 1.05 and 0.95 / 0.97; at 1000 pairs 0.93 / 0.65
/// and 0.93 / 0.95; at 16000 pairs (2e4 repeats) 1.10 / 1.05 and 1.09 / 1.05.
/// `tests/stats_calibration.rs` checks calibration at this count and at 20000 pairs.
pub const MIN_PAIRS: u64 = 250;

/// A pivot of `C0`'s Cholesky factor below this fraction of its feature's raw second moment
/// means the features are (numerically) linearly dependent: the directions lie on a curve or a
/// few points.
const SINGULAR: f64 = 1e-10;

/// Running sums for the moment tests over one stretch of consecutive directions: the lag-1
/// products of the features (for `C1`) and the features of the stretches' ends.
///
/// The rest of what `μ`, `C0` and `C1` need comes from the sums of the harmonic polynomials
/// of the same directions, which the Sobolev tests keep too ([`SobolevAccumulator`]):
///
/// - `sum_i f_i` is the sum of the first [`DIM`] polynomials;
/// - the first members of the pairs of a stretch `f_0 .. f_{m-1}` sum to `sum_i f_i - f_{m-1}`,
///   the second members to `sum_i f_i - f_0`, so only each stretch's ends are kept;
/// - `sum_i f_a(ω_i) f_b(ω_i)`: on the unit sphere a product of harmonics of degrees `l` and
///   `l'` is a combination of harmonics of degrees `|l - l'| ..= l + l'` (the Clebsch-Gordan
///   series; for real harmonics, e.g. Homeier and Steinborn, J. Mol. Struct. THEOCHEM 368,
///   1996), so with degrees 1 and 2 every product is a constant plus a combination of the
///   polynomials of degrees 1 to 4, and its sum is `n c_ab + sum_k c_abk S_k`
///   ([`feature_sums::square_coefficients`]).
///
/// So a direction costs the 64 lag-1 products only, not the 124 running sums that summing the
/// square and the feature sums too would take. The derived square is at least as accurate:
/// its terms `S_k` are sums of mean-zero values for the uniform law, where the direct sums add
/// positive terms into partial sums that grow with `n`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SerialMoments {
    /// The features of this stretch's first and last directions.
    first: Option<[f64; DIM]>,
    previous: Option<[f64; DIM]>,
    n: u64,
    pairs: u64,
    /// The features of the first and of the last directions of the stretches merged in.
    merged_firsts: [f64; DIM],
    merged_lasts: [f64; DIM],
    cross: [[f64; DIM]; DIM],
}

/// Four neighbouring sums (or features), which the block passes add as one vector.
pub(crate) type Lanes = [f64; 4];

/// `x[at..at + 4]`.
#[inline(always)]
pub(crate) fn lanes<const N: usize>(x: &[f64; N], at: usize) -> Lanes {
    std::array::from_fn(|k| x[at + k])
}

/// `sum += s x`, lane by lane: a product and a sum, each rounded, as the scalar `+= s * x`.
#[inline(always)]
pub(crate) fn add_product(sum: &mut Lanes, s: f64, x: &Lanes) {
    for (t, &xk) in sum.iter_mut().zip(x) {
        *t += s * xk;
    }
}

/// The serial features of a direction: its first [`DIM`] harmonic polynomials.
#[inline(always)]
fn features(p: &[f64; sh::COUNT]) -> &[f64; DIM] {
    p[..DIM].try_into().expect("DIM <= COUNT")
}

impl SerialMoments {
    /// No directions seen yet.
    pub fn new() -> SerialMoments {
        SerialMoments::default()
    }

    /// The next direction of the stretch (unit length, in the uniform space). The same
    /// direction must also go to the [`SobolevAccumulator`] that [`SerialMoments::finish`] is
    /// given.
    #[inline]
    pub fn push(&mut self, omega: Vec3<f64>) {
        self.push_polynomials(&sh::polynomials(omega));
    }

    /// [`SerialMoments::push`] for a direction whose [`sh::polynomials`] the caller has.
    #[inline]
    pub(crate) fn push_polynomials(&mut self, p: &[f64; sh::COUNT]) {
        let f = *features(p);
        self.n += 1;
        if let Some(prev) = self.previous {
            for (row, &pa) in self.cross.iter_mut().zip(&prev) {
                for (c, &fb) in row.iter_mut().zip(&f) {
                    *c += pa * fb;
                }
            }
            self.pairs += 1;
        }
        self.first.get_or_insert(f);
        self.previous = Some(f);
    }

    /// [`SerialMoments::push_polynomials`] for each of a block of consecutive directions, in
    /// order, with the same sums bit for bit; only the first [`FEATURES`] entries of each row
    /// are read. Each sum still adds its terms in stream order; only the order in which
    /// different sums are worked on changes. With AVX2 or less the block goes through two
    /// passes ([`SerialMoments::push_block_in_passes`]), four rows of the products each. A
    /// pass holds its sums in vector registers through the whole block, where one direction
    /// at a time loads and stores all 64 of them: every sum is a chain of dependent
    /// additions, and a chain through memory waits for store-to-load forwarding at each step,
    /// a chain in a register only for the addition. Four rows a pass are eight of AVX2's 16
    /// registers, and enough chains that the core's adders, not an addition's latency, set
    /// the pace.
    ///
    /// With AVX-512's 32 registers of eight lanes, all 64 sums are eight registers, so the
    /// block goes through in one pass ([`SerialMoments::push_block_in_one_pass`]).
    #[inline(always)]
    pub(crate) fn push_block(&mut self, block: &[[f64; sh::COUNT]]) {
        if !self.push_block_in_one_pass(block) {
            self.push_block_in_passes(block);
        }
    }

    /// [`SerialMoments::push_block`] in two passes, four rows of products each.
    #[inline(always)]
    pub(crate) fn push_block_in_passes(&mut self, block: &[[f64; sh::COUNT]]) {
        let (Some(head), Some(last)) = (block.first(), block.last()) else {
            return;
        };
        let first_pair = self.previous;
        self.push_rows::<0>(first_pair.as_ref(), block);
        self.push_rows::<4>(first_pair.as_ref(), block);
        self.end_block(head, last, block.len());
    }

    /// The counts and the stretch's ends after a block of `len` directions from `head` to
    /// `last` whose products have been added.
    #[inline(always)]
    fn end_block(&mut self, head: &[f64; sh::COUNT], last: &[f64; sh::COUNT], len: usize) {
        self.n += len as u64;
        self.pairs += len as u64 - 1 + self.previous.is_some() as u64;
        self.first.get_or_insert(*features(head));
        self.previous = Some(*features(last));
    }

    /// [`SerialMoments::push_block`] in one pass, in AVX-512 registers, if the CPU has them;
    /// false if it did not run.
    #[inline(always)]
    pub(crate) fn push_block_in_one_pass(&mut self, block: &[[f64; sh::COUNT]]) -> bool {
        #[cfg(target_arch = "x86_64")]
        if crate::fastmath::avx512_detected() {
            // SAFETY: the CPU has AVX-512 Foundation, the one feature it is compiled for.
            unsafe { moments_avx512::push_block_avx512(self, block) };
            return true;
        }
        let _ = block;
        false
    }

    /// Rows `A .. A + 4` of the lag-1 products over `block`, the pair opened by `previous`
    /// first.
    #[inline(always)]
    fn push_rows<const A: usize>(
        &mut self,
        previous: Option<&[f64; DIM]>,
        block: &[[f64; sh::COUNT]],
    ) {
        const R: usize = 4;
        debug_assert!(A + R <= DIM);
        let mut cross: [[Lanes; 2]; R] =
            std::array::from_fn(|r| [lanes(&self.cross[A + r], 0), lanes(&self.cross[A + r], 4)]);
        let mut add = |prev: &[f64; DIM], f: &[f64; DIM]| {
            let fv = [lanes(f, 0), lanes(f, 4)];
            for (r, row) in cross.iter_mut().enumerate() {
                for (s, x) in row.iter_mut().zip(&fv) {
                    add_product(s, prev[A + r], x);
                }
            }
        };
        if let Some(prev) = previous {
            add(prev, features(&block[0]));
        }
        for pair in block.windows(2) {
            add(features(&pair[0]), features(&pair[1]));
        }
        for (r, row) in cross.iter().enumerate() {
            for (j, x) in row.iter().flatten().enumerate() {
                self.cross[A + r][j] = *x;
            }
        }
    }

    /// Adds the directions and pairs of another stretch (no pair is formed across the join).
    /// Merge in a fixed order for bit-identical sums.
    pub(crate) fn merge(&mut self, other: &SerialMoments) {
        fn add<const K: usize>(a: &mut [f64; K], b: &[f64; K]) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
        self.n += other.n;
        self.pairs += other.pairs;
        add(&mut self.merged_firsts, &other.merged_firsts);
        add(&mut self.merged_lasts, &other.merged_lasts);
        if let (Some(first), Some(last)) = (&other.first, &other.previous) {
            add(&mut self.merged_firsts, first);
            add(&mut self.merged_lasts, last);
        }
        for (a, b) in self.cross.iter_mut().zip(&other.cross) {
            add(a, b);
        }
    }

    /// Successive pairs seen.
    pub fn pairs(&self) -> u64 {
        self.pairs
    }

    /// `(C0, C1)` over the first `k` features.
    fn moments(&self, k: usize, sums: &FeatureSums) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = sums.n;
        let np = self.pairs as f64;
        let mu: Vec<f64> = (0..k).map(|a| sums.sum[a] / n).collect();
        let c0 = (0..k)
            .map(|a| {
                (0..k)
                    .map(|b| sums.square[a][b] / n - mu[a] * mu[b])
                    .collect()
            })
            .collect();
        // sum_i (f_i - μ)(f_{i+1} - μ)^T = cross - first μ^T - μ second^T + n_p μ μ^T.
        let c1 = (0..k)
            .map(|a| {
                (0..k)
                    .map(|b| {
                        (self.cross[a][b] - sums.sum_first[a] * mu[b] - mu[a] * sums.sum_second[b])
                            / np
                            + mu[a] * mu[b]
                    })
                    .collect()
            })
            .collect();
        (c0, c1)
    }

    /// The portmanteau statistic over the first `k` features, or `None` when `C0` is singular.
    fn portmanteau(&self, k: usize, sums: &FeatureSums) -> Option<f64> {
        let (c0, c1) = self.moments(k, sums);
        // Pivots are judged against the raw second moments: a constant feature has a variance
        // that is pure cancellation noise, tiny against its raw moment but not against itself.
        let raw: Vec<f64> = (0..k).map(|a| sums.square[a][a] / sums.n).collect();
        let l = cholesky(&c0, &raw)?;
        // Q / n_p = tr(C1^T C0^-1 C1 C0^-1) = |L^-1 C1 L^-T|_F^2 with C0 = L L^T.
        let x: Vec<Vec<f64>> = (0..k)
            .map(|j| forward_substitute(&l, &(0..k).map(|i| c1[i][j]).collect::<Vec<_>>()))
            .collect(); // x[j] = L^-1 (column j of C1), i.e. the columns of L^-1 C1
        let total: f64 = (0..k)
            .map(|i| {
                // Row i of L^-1 C1, solved against L from the right: (L^-1 C1 L^-T) row i.
                let row: Vec<f64> = x.iter().map(|col| col[i]).collect();
                forward_substitute(&l, &row)
                    .iter()
                    .map(|v| v * v)
                    .sum::<f64>()
            })
            .sum();
        Some(self.pairs as f64 * total)
    }

    /// The lag-1 correlation of successive directions, `tr C1 / tr C0` over the degree-1
    /// features (`ω` itself, centred by its mean): the figure to read when `serial-sh-1`
    /// rejects; near 0 for iid directions of any law, -1 for `ω, -ω, ...`, near 1 for a slow
    /// random walk.
    fn successive_correlation(&self, sums: &FeatureSums) -> f64 {
        if self.pairs == 0 || self.n == 0 {
            return 0.0;
        }
        let (c0, c1) = self.moments(DIM_1, sums);
        let t0: f64 = (0..DIM_1).map(|a| c0[a][a]).sum();
        let t1: f64 = (0..DIM_1).map(|a| c1[a][a]).sum();
        if t0 > 0.0 {
            t1 / t0
        } else {
            0.0
        }
    }

    /// The two tests, from these lag-1 sums and `harmonics`, the harmonic sums of the same
    /// directions; both skipped below [`MIN_PAIRS`] pairs, when the directions are too
    /// degenerate for the features' covariance to be inverted, or when `harmonics` is not of
    /// the same number of directions.
    ///
    /// Metrics: `pairs`; `successive_correlation` on `serial-sh-1`; `log10_p` where the p-value
    /// underflows.
    pub fn finish(&self, harmonics: &SobolevAccumulator) -> Vec<TestOutcome> {
        let skipped = |reason: String| {
            NAMES
                .iter()
                .map(|n| TestOutcome::skipped(*n, reason.clone()))
                .collect()
        };
        if harmonics.n() != self.n {
            return skipped(format!(
                "the harmonic sums are of {} directions and the lag-1 sums of {}: they must be                  of the same directions",
                harmonics.n(),
                self.n
            ));
        }
        let finite = harmonics
            .polynomial_sums()
            .into_iter()
            .chain(self.cross.iter().flatten().copied())
            .all(f64::is_finite);
        if !finite {
            return skipped("non-finite directions were pushed".into());
        }
        if self.pairs < MIN_PAIRS {
            return skipped(format!(
                "{} successive pairs; the chi-square limit of the serial moment tests needs at                  least {MIN_PAIRS}",
                self.pairs
            ));
        }
        let sums = self.feature_sums(harmonics);
        [DIM_1, DIM]
            .into_iter()
            .zip(NAMES)
            .map(|(k, name)| match self.portmanteau(k, &sums) {
                None => TestOutcome::skipped(
                    name,
                    "the directions are degenerate (on a curve or a few points): the harmonic                      features' covariance is singular",
                ),
                Some(q) => {
                    let mut s = chi_square_limit_stat(name, q, (k * k) as f64);
                    s.metrics.insert("pairs".into(), json!(self.pairs));
                    if k == DIM_1 {
                        s.metrics.insert(
                            "successive_correlation".into(),
                            json!(self.successive_correlation(&sums)),
                        );
                    }
                    TestOutcome::Ran(s)
                }
            })
            .collect()
    }
}

/// The lower Cholesky factor of a symmetric positive definite matrix, or `None` when a pivot
/// falls below [`SINGULAR`] times `scale` of its row (or is not finite).
pub(crate) fn cholesky(a: &[Vec<f64>], scale: &[f64]) -> Option<Vec<Vec<f64>>> {
    let k = a.len();
    let mut l = vec![vec![0.0; k]; k];
    for i in 0..k {
        for j in 0..=i {
            let s: f64 = (0..j).map(|m| l[i][m] * l[j][m]).sum();
            if i == j {
                let d = a[i][i] - s;
                // Written to be false for NaN too.
                let positive = d > SINGULAR * scale[i].abs();
                if !positive || !d.is_finite() {
                    return None;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    Some(l)
}

/// `L^-1 b` for lower-triangular `L`.
pub(crate) fn forward_substitute(l: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; b.len()];
    for i in 0..b.len() {
        let s: f64 = (0..i).map(|m| l[i][m] * x[m]).sum();
        x[i] = (b[i] - s) / l[i][i];
    }
    x
}

/// Pearson's chi-square test of independence on the `k x k` table of pair counts (cell
/// `a * k + b` counts pairs whose first member is in cell `a` and second in `b`).
///
/// Expected counts come from the table's margins. Rows and columns are cells of one partition;
/// neighbouring cells with small margins are pooled first ([`pool_by_expected`] on the margin
/// frequencies, to `sqrt(5 n_p)` pairs a group), so that every cell of the pooled table
/// expects about 5 pairs (the bound holds for the margins' means; with their fluctuations the
/// smallest expected count can fall to 2 or 3, which the calibration tests cover); with uniform
/// directions and the family's sizing few or no cells are pooled. Empty rows and columns drop
/// out of the degrees of freedom, `(r - 1)(c - 1)`. Skipped when fewer than two rows or columns
/// remain, or when `counts` is not a `k x k` table. Metrics: `pairs`, `rows`, `columns`,
/// `smallest_expected`, `max_abs_residual`, `max_residual_cell` (an index into the pooled
/// table, row-major).
pub fn independence_chi_square(name: &str, counts: &[u64], k: usize) -> TestOutcome {
    if k.checked_mul(k) != Some(counts.len()) {
        return TestOutcome::skipped(
            name,
            format!("{} counts do not make a {k} x {k} table", counts.len()),
        );
    }
    let np: u64 = counts.iter().sum();
    if np == 0 {
        return TestOutcome::skipped(name, "no pairs");
    }
    let (row, col) = margins(counts, k);
    // Pool sparse categories, the same grouping for both members of a pair (they are cells of
    // one partition): with f_g the mean of a group's row and column frequencies, every pair
    // cell expects about n_p f_g f_h, so groups with n_p f_g >= sqrt(5 n_p) make every cell
    // expect 5 or more. The grouping depends on the margins only, which the test conditions on.
    let freq: Vec<f64> = (0..k)
        .map(|a| (row[a] + col[a]) as f64 / (2.0 * np as f64))
        .collect();
    let pooling = pool_by_expected(&freq, np, (5.0 * np as f64).sqrt());
    let groups = pooling.groups();
    let mut table = vec![0u64; groups * groups];
    for a in 0..k {
        let ga = pooling.group_of_cell[a];
        for b in 0..k {
            let gb = pooling.group_of_cell[b];
            if ga != Pooling::OUTSIDE_SUPPORT && gb != Pooling::OUTSIDE_SUPPORT {
                table[ga as usize * groups + gb as usize] += counts[a * k + b];
            }
        }
    }
    let (rsum, csum) = margins(&table, groups);
    let r = rsum.iter().filter(|&&x| x > 0).count();
    let c = csum.iter().filter(|&&x| x > 0).count();
    if r < 2 || c < 2 {
        return TestOutcome::skipped(
            name,
            format!("the pairs fill {r} row(s) and {c} column(s); independence needs two of each"),
        );
    }
    let n = np as f64;
    let (mut x2, mut smallest, mut worst, mut worst_cell) = (0.0, f64::INFINITY, 0.0, 0usize);
    for i in 0..groups {
        for j in 0..groups {
            let e = rsum[i] as f64 * csum[j] as f64 / n;
            if e > 0.0 {
                let d = table[i * groups + j] as f64 - e;
                x2 += d * d / e;
                smallest = f64::min(smallest, e);
                let res = d.abs() / e.sqrt();
                if res > worst {
                    worst = res;
                    worst_cell = i * groups + j;
                }
            }
        }
    }
    let mut s = chi_square_limit_stat(name, x2, ((r - 1) * (c - 1)) as f64);
    for (key, v) in [
        ("pairs", json!(np)),
        ("rows", json!(r)),
        ("columns", json!(c)),
        ("smallest_expected", json!(smallest)),
        ("max_abs_residual", json!(worst)),
        ("max_residual_cell", json!(worst_cell)),
    ] {
        s.metrics.insert(key.into(), v);
    }
    TestOutcome::Ran(s)
}

/// Row and column sums of a square `k x k` table stored row-major.
fn margins(table: &[u64], k: usize) -> (Vec<u64>, Vec<u64>) {
    let mut row = vec![0u64; k];
    let mut col = vec![0u64; k];
    for (i, r) in table.chunks_exact(k).enumerate() {
        for (j, &c) in r.iter().enumerate() {
            row[i] += c;
            col[j] += c;
        }
    }
    (row, col)
}

/// The cube size `M` of the default pair partition for `n` directions: the largest of
/// 1, 2, 4 whose `36 M^4` pair cells expect about 40 pairs or more from `n / 2` pairs.
pub fn default_pair_cube(n: u64) -> u32 {
    let pairs = n as f64 / 2.0;
    [4u32, 2]
        .into_iter()
        .find(|&m| pairs / (36.0 * f64::from(m).powi(4)) >= 40.0)
        .unwrap_or(1)
}

mod feature_sums;
#[cfg(target_arch = "x86_64")]
mod moments_avx512;
#[cfg(test)]
mod tests;
