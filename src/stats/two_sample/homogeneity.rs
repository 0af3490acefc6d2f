//! Pearson's chi-square test of homogeneity: do two samples, binned on one partition, come
//! from the same cell probabilities?
//!
//! With `a_c` and `b_c` the counts of cell `c` in samples of sizes `n_a` and `n_b`
//! (`N = n_a + n_b`, unequal sizes allowed) and `P_c = (a_c + b_c) / N` the pooled frequency,
//! the expected counts under "same distribution" are `n_a P_c` and `n_b P_c`, and
//!
//! `X^2 = sum_c [ (a_c - n_a P_c)^2 / (n_a P_c) + (b_c - n_b P_c)^2 / (n_b P_c) ]`,
//!
//! the r x 2 contingency statistic, asymptotically chi-square with `cells - 1` degrees of
//! freedom (Pearson 1900; Cochran, "Some methods for strengthening the common chi-square
//! tests", Biometrics 10(4), 1954; Agresti, *Categorical Data Analysis*, 2nd ed., sec. 3.2).
//!
//! Sparse cells are pooled first, by [`pool_by_expected`] on the pooled frequencies `P_c` at
//! the smaller sample size, so that every group expects at least `min_expected` in *each*
//! sample. The pooling is a function of the pooled sample alone. That keeps the level: given
//! the pooled multiset of `N` directions, under the null every assignment of the labels A/B
//! is equally likely (the labels are exchangeable), and a grouping computed from the pooled
//! multiset is the same for every such assignment, so it is a fixed partition under the
//! conditional (permutation) null, and the conditional law of `X^2` is the one of a fixed
//! table with fixed margins, whose limit is chi-square. The same argument covers any partition
//! fitted to the pooled sample without its labels (rings of equal pooled count about an axis,
//! say); what it forbids is using the labels (fitting cells to A alone).

use crate::error::HatboxError;
use crate::stats::chi_square::{
    chi_square_limit_stat, pool_by_expected, Pooling, DEFAULT_MIN_EXPECTED, MIN_GROUPS,
};
use crate::stats::TestOutcome;
use serde_json::json;

/// The test's name before a partition is prefixed (`cube-16-chi2`).
pub const NAME: &str = "chi2";

/// Pearson's chi-square test of homogeneity of two samples' cell counts on one partition,
/// pooling cells to [`DEFAULT_MIN_EXPECTED`] in the smaller sample (see the module docs).
///
/// Skipped when either sample is empty or when pooling leaves fewer than
/// `min(MIN_GROUPS, non-empty cells)` groups (at least 2). An error when the two count
/// vectors differ in length. Metrics: `cells`, `cells_with_data`, `groups`, `n_a`, `n_b`,
/// `smallest_group_expected`, `max_abs_residual` and `max_residual_group` (the largest
/// `|a_g - n_a P_g| / sqrt(n_a P_g)` of sample A over groups, and its group), `log10_p` where
/// the p-value underflows.
pub fn chi_square_homogeneity(
    counts_a: &[u64],
    counts_b: &[u64],
) -> Result<TestOutcome, HatboxError> {
    if counts_a.len() != counts_b.len() {
        return Err(HatboxError::Invalid(format!(
            "two-sample chi-square: {} cells in sample A but {} in sample B; expected one partition",
            counts_a.len(),
            counts_b.len()
        )));
    }
    let n_a: u64 = counts_a.iter().sum();
    let n_b: u64 = counts_b.iter().sum();
    if n_a == 0 || n_b == 0 {
        return Ok(TestOutcome::skipped(
            NAME,
            format!("n_a = {n_a}, n_b = {n_b}: both samples need directions"),
        ));
    }
    let total = (n_a + n_b) as f64;
    let pooled: Vec<f64> = counts_a
        .iter()
        .zip(counts_b)
        .map(|(&a, &b)| (a + b) as f64 / total)
        .collect();
    let pooling = pool_by_expected(&pooled, n_a.min(n_b), DEFAULT_MIN_EXPECTED);
    let in_data = pooling.cells_in_support();
    let needed = MIN_GROUPS.min(in_data).max(2);
    if pooling.groups() < needed {
        return Ok(TestOutcome::skipped(
            NAME,
            format!(
                "n_a = {n_a}, n_b = {n_b} pool the {in_data} cells holding directions into {} \
                 group(s) expecting >= {DEFAULT_MIN_EXPECTED} in each sample; the chi-square \
                 approximation needs at least {needed}",
                pooling.groups()
            ),
        ));
    }
    let ga = pooling.group_counts(counts_a).counts;
    let gb = pooling.group_counts(counts_b).counts;
    let (statistic, largest) = homogeneity_statistic(&ga, &gb, &pooling.group_prob, n_a, n_b);
    let dof = (pooling.groups() - 1) as f64;
    let mut t = chi_square_limit_stat(NAME, statistic, dof);
    let m = &mut t.metrics;
    m.insert("cells".into(), json!(pooling.cells()));
    m.insert("cells_with_data".into(), json!(in_data));
    m.insert("groups".into(), json!(pooling.groups()));
    m.insert("n_a".into(), json!(n_a));
    m.insert("n_b".into(), json!(n_b));
    m.insert(
        "smallest_group_expected".into(),
        json!(smallest_expected(&pooling, n_a.min(n_b))),
    );
    m.insert("max_abs_residual".into(), json!(largest.0));
    m.insert("max_residual_group".into(), json!(largest.1));
    Ok(TestOutcome::Ran(t))
}

/// `X^2` over groups with pooled frequencies `prob`, and the largest |Pearson residual| of
/// sample A with its group.
fn homogeneity_statistic(
    ga: &[u64],
    gb: &[u64],
    prob: &[f64],
    n_a: u64,
    n_b: u64,
) -> (f64, (f64, usize)) {
    let (na, nb) = (n_a as f64, n_b as f64);
    let mut x2 = 0.0;
    let mut largest = (0.0f64, 0usize);
    for (g, ((&a, &b), &p)) in ga.iter().zip(gb).zip(prob).enumerate() {
        let (ea, eb) = (na * p, nb * p);
        let (ra, rb) = ((a as f64 - ea) / ea.sqrt(), (b as f64 - eb) / eb.sqrt());
        x2 += ra * ra + rb * rb;
        if ra.abs() > largest.0 {
            largest = (ra.abs(), g);
        }
    }
    (x2, largest)
}

fn smallest_expected(pooling: &Pooling, n: u64) -> f64 {
    let e = pooling.smallest_group_expected();
    if e.is_finite() {
        e
    } else {
        n as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computed_table() {
        // Two cells: A = (30, 70), B = (60, 140): proportional, X^2 = 0 on 1 dof; but
        // below MIN_GROUPS groups are fine when only 2 cells hold data.
        let t = chi_square_homogeneity(&[30, 70], &[60, 140]).unwrap();
        let s = t.ran().unwrap();
        assert!(s.statistic.abs() < 1e-12);
        assert_eq!(s.dof, Some(1.0));
        // A = (10, 20), B = (20, 10): P = (1/2, 1/2), E_a = (15, 15), E_b = (15, 15),
        // X^2 = 4 * 25 / 15 = 6.667, p = P(chi2(1) > 6.667) = 0.009823.
        let t = chi_square_homogeneity(&[10, 20], &[20, 10]).unwrap();
        let s = t.ran().unwrap();
        assert!(
            (s.statistic - 100.0 / 15.0).abs() < 1e-12,
            "{}",
            s.statistic
        );
        assert!((s.p_value.value - 0.009823).abs() < 1e-5, "{}", s.p_value);
    }

    #[test]
    fn sparse_cells_are_pooled_and_empty_ones_drop_out() {
        // 40 cells, most nearly empty: pooled until each group expects 5 in the smaller
        // sample; cells empty in both samples join no group.
        let mut a = vec![2u64; 40];
        let mut b = vec![6u64; 40];
        a[0] = 0;
        b[0] = 0;
        let t = chi_square_homogeneity(&a, &b).unwrap();
        let s = t.ran().unwrap();
        let groups = s.metrics["groups"].as_u64().unwrap();
        assert_eq!(s.metrics["cells_with_data"], json!(39));
        assert!((2..39).contains(&groups), "{groups}");
        assert_eq!(s.dof, Some(groups as f64 - 1.0));
        assert!(s.metrics["smallest_group_expected"].as_f64().unwrap() >= 5.0);
    }

    #[test]
    fn refuses_mismatched_partitions_and_skips_empty_samples() {
        assert!(chi_square_homogeneity(&[1, 2], &[1, 2, 3]).is_err());
        let t = chi_square_homogeneity(&[0, 0], &[5, 5]).unwrap();
        assert!(matches!(t, TestOutcome::Skipped(_)));
    }
}
