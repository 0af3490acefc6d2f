//! Pearson's chi-square test and the G-test (likelihood ratio) of cell counts against exact
//! cell probabilities, with pooling of sparse cells.
//!
//! With `O_g` the observed and `E_g = n p_g` the expected count of group `g` (after pooling):
//!
//! - Pearson (1900): `X^2 = sum_g (O_g - E_g)^2 / E_g`;
//! - G-test (Wilks 1938; Sokal and Rohlf, *Biometry*, sec. 17.1): `G = 2 sum_g O_g ln(O_g / E_g)`,
//!   with Williams' (1976) correction (see [`g_test`]);
//!
//! both asymptotically chi-square with `groups - 1` degrees of freedom under the null. The
//! usual condition for the approximation, every expected count at least 5 (Cochran, "Some
//! methods for strengthening the common chi-square tests", Biometrics 10(4), 1954), is met by
//! pooling ([`pool_by_expected`]). p-values are survival functions (`statrs` `sf`).
//!
//! Measured calibration (2e4 repeats of uniform directions on a 16 x 16 lat-long partition,
//! rejection rate over nominal at alpha = 0.01 / 0.001; the second figure carries +-22%
//! binomial noise): with every group near 5 expected (n = 400, about 75 groups) Pearson
//! 1.16 / 1.2 and G 1.24 / 1.4; with 12 or more expected a cell (n = 3000) Pearson 1.0 / 1.2
//! and G 1.1 / 1.0. Both pass the 1000-repeat calibration test (`tests/stats_calibration.rs`);
//! at small n Pearson is the better gate.
//!
//! Observations in a cell of probability 0 are outside the target's support: no sampling
//! fluctuation explains them, so the p-value is reported as the bound `< 1e-300`
//! (`PValue::from_sf(0.0)`), the count goes in the metrics, and the statistic is that of the
//! observations inside the support.

use super::{PValue, TestOutcome, TestStat};
use crate::error::HatboxError;
use serde_json::{json, Map, Value};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Cochran's rule: pool until every group expects at least this many observations.
pub const DEFAULT_MIN_EXPECTED: f64 = 5.0;

/// The fewest groups a pooled test may keep: a test is skipped when pooling leaves fewer than
/// `min(MIN_GROUPS, cells of positive probability)` groups. A partition with few cells runs
/// unpooled; one whose cells had to be merged into a handful of groups is too coarse for its
/// name (a "cube-64" test with 4 groups is not a cube-64 test) and too weak to report.
pub(crate) const MIN_GROUPS: usize = 10;

/// Tolerance on `sum p_i = 1`: probabilities are normalised by their sum, but a sum further
/// from 1 than this means the caller passed the wrong vector.
const PROB_SUM_TOLERANCE: f64 = 1e-6;

/// Cells grouped so that every group has expected count `n p >= min_expected`.
#[derive(Clone, Debug, PartialEq)]
pub struct Pooling {
    /// The group of each cell, or [`Pooling::OUTSIDE_SUPPORT`] for cells of probability 0.
    pub(crate) group_of_cell: Vec<u32>,
    /// The probability of each group (the sum of its cells').
    pub(crate) group_prob: Vec<f64>,
    /// The sample size the pooling was made for.
    pub n: u64,
    pub(crate) min_expected: f64,
}

/// Counts gathered into the groups of a [`Pooling`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GroupCounts {
    pub counts: Vec<u64>,
    /// Observations in cells of probability 0.
    pub(crate) outside_support: u64,
    /// The first such cell, if any.
    pub(crate) first_outside_cell: Option<usize>,
}

impl Pooling {
    /// Marks a cell of probability 0: it belongs to no group.
    pub(crate) const OUTSIDE_SUPPORT: u32 = u32::MAX;

    /// The number of groups, the chi-square's `k` (its degrees of freedom are `k - 1`).
    pub fn groups(&self) -> usize {
        self.group_prob.len()
    }

    /// The number of cells pooled, those outside the support included.
    pub fn cells(&self) -> usize {
        self.group_of_cell.len()
    }

    pub(crate) fn cells_in_support(&self) -> usize {
        self.group_of_cell
            .iter()
            .filter(|&&g| g != Self::OUTSIDE_SUPPORT)
            .count()
    }

    /// The smallest expected count of any group (infinite when there are no groups).
    pub(crate) fn smallest_group_expected(&self) -> f64 {
        let n = self.n as f64;
        self.group_prob
            .iter()
            .map(|&p| n * p)
            .fold(f64::INFINITY, f64::min)
    }

    /// Sums per-cell counts into groups. `counts.len()` must equal [`Pooling::cells`];
    /// extra or missing cells are the caller's bug and are ignored (zip).
    pub(crate) fn group_counts(&self, counts: &[u64]) -> GroupCounts {
        let mut out = GroupCounts {
            counts: vec![0; self.groups()],
            outside_support: 0,
            first_outside_cell: None,
        };
        for (cell, (&g, &c)) in self.group_of_cell.iter().zip(counts).enumerate() {
            if g == Self::OUTSIDE_SUPPORT {
                if c > 0 {
                    out.outside_support += c;
                    out.first_outside_cell.get_or_insert(cell);
                }
            } else {
                out.counts[g as usize] += c;
            }
        }
        out
    }
}

/// Groups cells so that every group's expected count `n p` is at least `min_expected`
/// (use [`DEFAULT_MIN_EXPECTED`]).
///
/// Cells are taken in index order and added to the open group until it reaches
/// `min_expected`; then a new group opens. A cell that alone expects enough stays alone when it
/// opens a group. The leftover open group at the end, short of `min_expected`, is merged into
/// the last closed group, never dropped (Mitsuba's `chi2.py` drops it, which removes
/// probability mass from the test). Cells of probability 0 join no group.
///
/// Why index order, not sorted by expected count: every partition numbers its cells so that
/// consecutive indices are neighbours (texel rows of a cube face, HEALPix rings, lat-long
/// rows), so a pooled group is a small connected region, a local defect (a pole bias, a seam)
/// stays local instead of being averaged with cells from elsewhere on the sphere, and residual
/// maps stay readable. Either way the grouping is a function of the expected counts alone
/// (`n` and `probs`), never of the observed counts, so the statistic keeps its chi-square
/// null distribution.
pub fn pool_by_expected(probs: &[f64], n: u64, min_expected: f64) -> Pooling {
    let nf = n as f64;
    let mut group_of_cell = Vec::with_capacity(probs.len());
    let mut group_prob: Vec<f64> = Vec::new();
    let mut open_prob = 0.0;
    let mut open_cells: Vec<usize> = Vec::new();
    for (cell, &p) in probs.iter().enumerate() {
        if p.is_nan() || p <= 0.0 {
            group_of_cell.push(Pooling::OUTSIDE_SUPPORT);
            continue;
        }
        group_of_cell.push(group_prob.len() as u32);
        open_cells.push(cell);
        open_prob += p;
        // A NaN or non-positive threshold closes every group at once (no pooling) instead
        // of pooling everything.
        if min_expected.is_nan() || nf * open_prob >= min_expected {
            group_prob.push(open_prob);
            open_prob = 0.0;
            open_cells.clear();
        }
    }
    if !open_cells.is_empty() {
        if let Some(last_index) = group_prob.len().checked_sub(1) {
            group_prob[last_index] += open_prob;
            let last_index = last_index as u32;
            for &cell in &open_cells {
                group_of_cell[cell] = last_index;
            }
        } else {
            // Everything together expects less than `min_expected`: one short group, which
            // the tests below refuse to run on.
            group_prob.push(open_prob);
        }
    }
    Pooling {
        group_of_cell,
        group_prob,
        n,
        min_expected,
    }
}

/// Pearson's `(O - E) / sqrt(E)` for every cell, unpooled (for residual maps).
/// Cells of probability 0 give 0 when empty and `+inf` when they hold observations.
pub(crate) fn pearson_residuals(counts: &[u64], probs: &[f64]) -> Vec<f64> {
    let n: u64 = counts.iter().fold(0u64, |a, &c| a.saturating_add(c));
    let nf = n as f64;
    counts
        .iter()
        .zip(probs)
        .map(|(&o, &p)| {
            let e = nf * p;
            if e > 0.0 {
                (o as f64 - e) / e.sqrt()
            } else if o == 0 {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

/// Pearson's chi-square test of `counts` (one per cell) against the cell probabilities
/// `probs`, pooling cells to `min_expected` ([`pool_by_expected`]).
///
/// Returns [`TestOutcome::Skipped`] when there are no samples or when pooling leaves fewer
/// than `min(MIN_GROUPS, cells of positive probability)` groups (see `MIN_GROUPS`), unless
/// observations fall outside the support, which is decisive at any sample size. Errors when
/// the vectors differ in length, a probability is negative or not finite, or they do not sum
/// to 1 within 1e-6.
///
/// Metrics: `cells`, `cells_in_support`, `groups`, `min_expected`,
/// `smallest_group_expected`, `max_abs_residual` and `max_residual_cell` (the largest
/// `|O - E| / sqrt(E)` over unpooled cells of positive probability, and its index),
/// `outside_support` and `first_outside_support_cell` when data leave the support, and
/// `log10_p` when the p-value is below the representable range.
pub fn pearson_chi_square(
    counts: &[u64],
    probs: &[f64],
    min_expected: f64,
) -> Result<TestOutcome, HatboxError> {
    counts_test(Kind::Pearson, counts, probs, min_expected)
}

/// The G-test (likelihood-ratio chi-square), `G = 2 sum O ln(O / E)` over pooled groups,
/// divided by Williams' correction `q = 1 + (sum_g 1/p_g - 1) / (6 n (groups - 1))`
/// (Williams, "Improved likelihood ratio tests for complete contingency tables", Biometrika
/// 63(1), 1976; Sokal and Rohlf, *Biometry*, sec. 17.2), which is `E[G] / dof` to order
/// `1/n`. Without it, at 5 expected a group the uncorrected `G` runs about 3% above its
/// chi-square null and the p-values are visibly too small (`tests/stats_calibration.rs`
/// fails on them); Pearson's `X^2` has `E[X^2] = dof` exactly and needs nothing.
/// Otherwise exactly as [`pearson_chi_square`]; the metrics add `williams_q` and
/// `g_uncorrected`.
pub fn g_test(
    counts: &[u64],
    probs: &[f64],
    min_expected: f64,
) -> Result<TestOutcome, HatboxError> {
    counts_test(Kind::G, counts, probs, min_expected)
}

#[derive(Clone, Copy)]
enum Kind {
    Pearson,
    G,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Pearson => "chi2",
            Kind::G => "g-test",
        }
    }
}

fn validate(counts: &[u64], probs: &[f64], name: &str) -> Result<Vec<f64>, HatboxError> {
    if counts.len() != probs.len() {
        return Err(HatboxError::Invalid(format!(
            "{name}: {} counts but {} cell probabilities; expected one probability per cell",
            counts.len(),
            probs.len()
        )));
    }
    if let Some((i, p)) = probs
        .iter()
        .enumerate()
        .find(|(_, p)| !(p.is_finite() && **p >= 0.0))
    {
        return Err(HatboxError::Invalid(format!(
            "{name}: cell {i} has probability {p}; expected a finite number >= 0"
        )));
    }
    let sum: f64 = probs.iter().sum();
    if sum.is_nan() || (sum - 1.0).abs() > PROB_SUM_TOLERANCE {
        return Err(HatboxError::Invalid(format!(
            "{name}: cell probabilities sum to {sum}; expected 1 (within {PROB_SUM_TOLERANCE:e})"
        )));
    }
    Ok(probs.iter().map(|p| p / sum).collect())
}

fn counts_test(
    kind: Kind,
    counts: &[u64],
    probs: &[f64],
    min_expected: f64,
) -> Result<TestOutcome, HatboxError> {
    let name = kind.name();
    let probs = validate(counts, probs, name)?;
    let n: u64 = counts.iter().fold(0u64, |a, &c| a.saturating_add(c));
    if n == 0 {
        return Ok(TestOutcome::skipped(name, "no samples"));
    }
    let pooling = pool_by_expected(&probs, n, min_expected);
    let grouped = pooling.group_counts(counts);
    let in_support = pooling.cells_in_support();
    let needed = MIN_GROUPS.min(in_support).max(2);
    if grouped.outside_support == 0 && pooling.groups() < needed {
        return Ok(TestOutcome::skipped(
            name,
            format!(
                "n = {n} pools the {in_support} cells of positive probability into {} group(s) \
                 expecting >= {min_expected} each; the chi-square approximation needs at least \
                 {needed} groups",
                pooling.groups()
            ),
        ));
    }

    let nf = n as f64;
    let statistic: f64 = grouped
        .counts
        .iter()
        .zip(&pooling.group_prob)
        .map(|(&o, &p)| {
            let (o, e) = (o as f64, nf * p);
            match kind {
                Kind::Pearson => (o - e) * (o - e) / e,
                Kind::G if o > 0.0 => 2.0 * o * (o / e).ln(),
                Kind::G => 0.0,
            }
        })
        .sum();
    let dof = pooling.groups().saturating_sub(1).max(1) as f64;
    // Williams' correction for the G-test (see `g_test`).
    let williams_q = match kind {
        Kind::Pearson => 1.0,
        Kind::G => {
            let sum_inv_p: f64 = pooling.group_prob.iter().map(|p| 1.0 / p).sum();
            1.0 + (sum_inv_p - 1.0) / (6.0 * nf * dof)
        }
    };
    let raw_statistic = statistic;
    let statistic = statistic / williams_q;

    let mut metrics = Map::new();
    metrics.insert("cells".into(), json!(pooling.cells()));
    metrics.insert("cells_in_support".into(), json!(in_support));
    metrics.insert("groups".into(), json!(pooling.groups()));
    metrics.insert("min_expected".into(), json!(min_expected));
    metrics.insert(
        "smallest_group_expected".into(),
        finite_or_null(pooling.smallest_group_expected()),
    );
    let (max_res, max_cell) = largest_residual(counts, &probs, nf);
    metrics.insert("max_abs_residual".into(), finite_or_null(max_res));
    metrics.insert("max_residual_cell".into(), json!(max_cell));
    if let Kind::G = kind {
        metrics.insert("williams_q".into(), json!(williams_q));
        metrics.insert("g_uncorrected".into(), finite_or_null(raw_statistic));
    }

    let p_value = if grouped.outside_support > 0 {
        metrics.insert("outside_support".into(), json!(grouped.outside_support));
        metrics.insert(
            "first_outside_support_cell".into(),
            json!(grouped.first_outside_cell),
        );
        PValue::from_sf(0.0)
    } else {
        let sf = ChiSquared::new(dof)
            .map_err(|e| HatboxError::Invalid(format!("{name}: chi-square({dof}): {e}")))?
            .sf(statistic);
        let p = PValue::from_sf(sf);
        if p.is_upper_bound {
            let log10_p = ln_chi_square_sf(statistic, dof) / std::f64::consts::LN_10;
            metrics.insert("log10_p".into(), finite_or_null(log10_p));
        }
        p
    };
    Ok(TestOutcome::Ran(TestStat {
        name: name.to_string(),
        statistic,
        dof: Some(dof),
        p_value,
        metrics,
    }))
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The largest `|O - E| / sqrt(E)` over cells of positive probability, and its cell.
fn largest_residual(counts: &[u64], probs: &[f64], n: f64) -> (f64, usize) {
    let mut best = (0.0, 0);
    for (cell, (&o, &p)) in counts.iter().zip(probs).enumerate() {
        let e = n * p;
        if e > 0.0 {
            let r = (o as f64 - e).abs() / e.sqrt();
            if r > best.0 {
                best = (r, cell);
            }
        }
    }
    best
}

/// The range of Pearson's `X^2` (pooled as [`pearson_chi_square`] pools) over every set of
/// cell probabilities within `cell_error` of `probs`: the statistic's uncertainty from cell
/// probabilities known only to a cubature error bound.
///
/// Each group's term `(O - E)^2 / E = O^2 / E - 2 O + E` is convex in its expected count `E`,
/// which lies within `n * cell_error * (cells in the group)` of its computed value; so the
/// term's largest value is at an end of that interval and its smallest at `E = O` clamped into
/// it. Summing the ends bounds `X^2` (ignoring that true probabilities sum to 1, which only
/// widens the range). `None` when the test itself would not run.
pub(crate) fn pearson_statistic_range(
    counts: &[u64],
    probs: &[f64],
    cell_error: f64,
    min_expected: f64,
) -> Option<(f64, f64)> {
    let probs = validate(counts, probs, "chi2").ok()?;
    let n: u64 = counts.iter().fold(0u64, |a, &c| a.saturating_add(c));
    if n == 0 {
        return None;
    }
    let pooling = pool_by_expected(&probs, n, min_expected);
    let grouped = pooling.group_counts(counts);
    let mut cells_in = vec![0u64; pooling.groups()];
    for &g in &pooling.group_of_cell {
        if g != Pooling::OUTSIDE_SUPPORT {
            cells_in[g as usize] += 1;
        }
    }
    let nf = n as f64;
    let term = |o: f64, e: f64| (o - e) * (o - e) / e;
    let (mut lo, mut hi) = (0.0, 0.0);
    for ((&o, &p), &k) in grouped
        .counts
        .iter()
        .zip(&pooling.group_prob)
        .zip(&cells_in)
    {
        let (o, e) = (o as f64, nf * p);
        let d = nf * cell_error * k as f64;
        let (a, b) = ((e - d).max(e * 1e-3), e + d);
        hi += term(o, a).max(term(o, b));
        lo += term(o, o.clamp(a, b));
    }
    Some((lo, hi))
}

/// A statistic whose null limit is chi-square with `dof` degrees of freedom, as a
/// [`TestStat`]: the p-value from the survival function, and `log10_p` in the metrics where
/// that underflows (see [`ln_chi_square_sf`]).
pub(crate) fn chi_square_limit_stat(name: &str, statistic: f64, dof: f64) -> TestStat {
    let sf = ChiSquared::new(dof)
        .map(|d| d.sf(statistic))
        .unwrap_or(f64::NAN);
    let p_value = PValue::from_sf(sf);
    let mut metrics = Map::new();
    if p_value.is_upper_bound {
        let l = ln_chi_square_sf(statistic, dof) / std::f64::consts::LN_10;
        if l.is_finite() {
            metrics.insert("log10_p".into(), json!(l));
        }
    }
    TestStat {
        name: name.to_string(),
        statistic,
        dof: Some(dof),
        p_value,
        metrics,
    }
}

/// `ln P(chi2(dof) > x)`, for reporting p-values below the f64 range.
///
/// With `a = dof / 2`, `y = x / 2`, the survival function is the regularised upper incomplete
/// gamma function `Q(a, y) = y^a e^-y / Gamma(a) * CF(a, y)`, where `CF` is Legendre's
/// continued fraction `1/(y+1-a- 1(1-a)/(y+3-a- 2(2-a)/(y+5-a- ...)))` (Abramowitz and Stegun
/// 6.5.31), evaluated by the modified Lentz method (Press et al., *Numerical Recipes*, 3rd ed.,
/// sec. 5.2 and 6.2). It converges fast for `y > a + 1`, which holds wherever `Q` underflows;
/// elsewhere `ln(sf)` is returned directly.
pub(crate) fn ln_chi_square_sf(x: f64, dof: f64) -> f64 {
    let (a, y) = (0.5 * dof, 0.5 * x);
    if y.is_nan() || y <= a + 1.0 {
        return match ChiSquared::new(dof) {
            Ok(d) => d.sf(x).ln(),
            Err(_) => f64::NAN,
        };
    }
    const TINY: f64 = 1e-300;
    let mut b = y + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..10_000 {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < TINY {
            d = TINY;
        }
        c = b + an / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < 1e-15 {
            break;
        }
    }
    a * y.ln() - y - statrs::function::gamma::ln_gamma(a) + h.ln()
}

#[cfg(test)]
mod tests;
