//! The most extreme single cell: a scan test for local defects.
//!
//! Pearson's chi-square spreads its power over every cell. A defect confined to a few of many
//! cells moves it little: a hole of 1e-4 of the sphere (a cap of 0.02 rad) in 2^22 directions
//! (`tests/held_out_defects.rs`) leaves `cube-64-chi2` at 24696 on 24575 degrees of freedom
//! (p = 0.29), and no chi-square test of the family sees it. Such holes and spikes are real
//! bugs (a guard that redraws or clamps near a fold, a seam, a pole). The emptied cell itself
//! is glaring: a residual of -12.6, and the scan test's p = 4e-57.
//!
//! The test: for each cell of positive probability, the exact two-sided binomial tail of its
//! count, `p_c = min(1, 2 min(P(X <= o), P(X >= o)))` with `X ~ Binomial(n, p)`; the family's
//! p-value is Bonferroni's `min(1, K min_c p_c)` over the `K` cells. Both steps are valid at
//! every `n` (the doubled tail of a discrete law is conservative, and the union bound needs no
//! independence between cells), so the test never rejects more often than its level; it is
//! conservative, most so when cells expect few counts. A count in a cell of probability 0 is
//! outside the target's support and gives the bound `< 1e-300`.
//!
//! Only the cells most extreme by their standardised residual `(O - E) / sqrt(E)` have their
//! exact tails evaluated (`CANDIDATES` on each side): the smallest exact tail is among them
//! unless the expected counts differ by orders of magnitude between cells.

use super::chi_square::pearson_residuals;
use super::{PValue, TestOutcome, TestStat};
use serde_json::{json, Map};
use statrs::distribution::{Binomial, DiscreteCDF};

/// Cells on each side (deficit, excess) whose exact tail is evaluated.
pub(crate) const CANDIDATES: usize = 16;

/// The scan test of `counts` against cell probabilities `probs` (same length, summing to 1).
///
/// The statistic is the largest `|O - E| / sqrt(E)`; metrics: `cells` (K), `cell` (the index
/// of the most extreme cell), `observed`, `expected`, `cell_p` (its two-sided tail), and
/// `outside_support` when counts fall in cells of probability 0. Skipped without counts or
/// when the lengths differ.
pub(crate) fn max_cell_deviation(name: &str, counts: &[u64], probs: &[f64]) -> TestOutcome {
    if counts.len() != probs.len() {
        return TestOutcome::skipped(
            name,
            format!("{} counts for {} cells", counts.len(), probs.len()),
        );
    }
    let n: u64 = counts.iter().sum();
    if n == 0 {
        return TestOutcome::skipped(name, "no directions");
    }
    let nf = n as f64;
    let outside: u64 = counts
        .iter()
        .zip(probs)
        // NaN probabilities count as outside the support too.
        .filter(|(_, &p)| p.is_nan() || p <= 0.0)
        .map(|(&c, _)| c)
        .sum();
    let residuals = pearson_residuals(counts, probs);
    let mut cells: Vec<(usize, f64)> = (0..probs.len())
        .filter(|&i| probs[i] > 0.0)
        .map(|i| (i, residuals[i]))
        .collect();
    let k = cells.len();
    let mut metrics = Map::new();
    metrics.insert("cells".into(), json!(k));
    if outside > 0 {
        metrics.insert("outside_support".into(), json!(outside));
        return TestOutcome::Ran(TestStat {
            name: name.to_string(),
            statistic: f64::INFINITY,
            dof: None,
            p_value: PValue::from_sf(0.0),
            metrics,
        });
    }
    let statistic = cells.iter().map(|c| c.1.abs()).fold(0.0, f64::max);
    // The most negative and the most positive residuals.
    cells.sort_by(|a, b| a.1.total_cmp(&b.1));
    let low = cells.iter().take(CANDIDATES);
    let high = cells.iter().rev().take(CANDIDATES);
    let mut best: Option<(usize, f64)> = None; // (cell, two-sided tail)
    for &(cell, _) in low.chain(high) {
        let Ok(b) = Binomial::new(probs[cell].min(1.0), n) else {
            continue;
        };
        let o = counts[cell];
        let below = b.cdf(o);
        let above = if o == 0 { 1.0 } else { b.sf(o - 1) };
        let tail = (2.0 * below.min(above)).min(1.0);
        if best.is_none_or(|(_, t)| tail < t) {
            best = Some((cell, tail));
        }
    }
    let Some((cell, tail)) = best else {
        return TestOutcome::skipped(name, "no cell of positive probability");
    };
    let e = nf * probs[cell];
    metrics.insert("cell".into(), json!(cell));
    metrics.insert("observed".into(), json!(counts[cell]));
    metrics.insert("expected".into(), json!(e));
    metrics.insert("cell_p".into(), json!(tail));
    TestOutcome::Ran(TestStat {
        name: name.to_string(),
        statistic,
        dof: None,
        p_value: PValue::from_sf((k as f64 * tail).min(1.0)),
        metrics,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{chunk_rng, uniform_f64};

    fn multinomial_uniform(k: usize, n: u64, seed: u64) -> Vec<u64> {
        let mut rng = chunk_rng(seed, k as u64, 0);
        let mut c = vec![0u64; k];
        for _ in 0..n {
            c[((uniform_f64(&mut rng) * k as f64) as usize).min(k - 1)] += 1;
        }
        c
    }

    fn p_of(t: TestOutcome) -> f64 {
        match t {
            TestOutcome::Ran(s) => s.p_value.value,
            TestOutcome::Skipped(s) => panic!("{s}"),
        }
    }

    #[test]
    fn one_empty_cell_among_many_is_found() {
        let k = 4096;
        let mut c = multinomial_uniform(k, 400_000, 1);
        let probs = vec![1.0 / k as f64; k];
        assert!(p_of(max_cell_deviation("t", &c, &probs)) > 1e-3);
        c[1234] = 0; // about 98 expected
        let TestOutcome::Ran(s) = max_cell_deviation("t", &c, &probs) else {
            panic!()
        };
        assert!(s.p_value.value < 1e-30, "{s:?}");
        assert_eq!(s.metrics["cell"], 1234);
    }

    #[test]
    fn the_level_holds_under_the_null() {
        // 400 multinomial tables: no more rejections at 0.05 than Binomial(400, 0.05) exceeds
        // with probability 0.001 (the test is conservative, so usually far fewer).
        let k = 512;
        let probs = vec![1.0 / k as f64; k];
        let rejected = (0..400)
            .filter(|&r| {
                let c = multinomial_uniform(k, 20_000, 100 + r);
                p_of(max_cell_deviation("t", &c, &probs)) < 0.05
            })
            .count() as u64;
        let b = Binomial::new(0.05, 400).unwrap();
        let hi = (0..=400).find(|&x| b.cdf(x) >= 0.999).unwrap();
        assert!(rejected <= hi, "{rejected} > {hi}");
    }

    #[test]
    fn counts_outside_the_support_are_decisive_and_bad_lengths_skip() {
        let TestOutcome::Ran(s) = max_cell_deviation("t", &[5, 1], &[1.0, 0.0]) else {
            panic!()
        };
        assert!(s.p_value.is_upper_bound);
        assert!(matches!(
            max_cell_deviation("t", &[1, 2, 3], &[0.5, 0.5]),
            TestOutcome::Skipped(_)
        ));
        assert!(matches!(
            max_cell_deviation("t", &[0, 0], &[0.5, 0.5]),
            TestOutcome::Skipped(_)
        ));
    }
}
