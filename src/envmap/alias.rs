//! The alias method: O(1) sampling of a discrete distribution.
//!
//! Walker, "An efficient method for generating discrete random variables with general
//! distributions", ACM TOMS 3(3), 1977; built in O(n) by Vose, "A linear algorithm for
//! generating random numbers with a given distribution", IEEE TSE 17(9), 1991.
//!
//! Column k of n keeps a threshold `prob[k]` and an `alias[k]`: draw `x = xi n`, column
//! `k = floor(x)`, fraction `f = x - k`; return k if `f < prob[k]`, else `alias[k]`. The
//! probability of outcome m is `(prob[m] + sum_{k: alias[k] = m} (1 - prob[k])) / n`, equal
//! to `w_m / sum w` up to round-off in the build (about `n` ulps of the mean weight).
//! A zero weight gets `prob = 0` and is never returned (`f < 0` never holds).

/// One column of an alias table, with its outcome's weight beside it so that a draw that
/// keeps its column reads one cache line (the distribution's pdf needs the weight).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct AliasEntry {
    /// Threshold in [0, 1]: keep this column when the fraction is below it.
    pub(crate) prob: f64,
    /// The weight of outcome k (this column's own), as given.
    pub weight: f64,
    /// The outcome a draw takes when the fraction is at or above `prob`.
    pub alias: u32,
}

/// Builds the alias table of the entries' weights in place (`prob`, `alias`), with `small`
/// and `large` as scratch work lists. The weights must be finite, >= 0, with a positive sum
/// (the caller checks).
pub(crate) fn build_entries(
    entries: &mut [AliasEntry],
    small: &mut Vec<u32>,
    large: &mut Vec<u32>,
) {
    let n = entries.len();
    let sum: f64 = entries.iter().map(|e| e.weight).sum();
    let scale = n as f64 / sum;
    small.clear();
    large.clear();
    for (k, e) in entries.iter_mut().enumerate() {
        e.prob = e.weight * scale;
        e.alias = k as u32;
        if e.prob < 1.0 {
            small.push(k as u32);
        } else {
            large.push(k as u32);
        }
    }
    // Vose's pairing: a small column is topped up by a large one, whose excess stays.
    while let (Some(&s), Some(&l)) = (small.last(), large.last()) {
        small.pop();
        large.pop();
        entries[s as usize].alias = l;
        let rest = (entries[l as usize].prob + entries[s as usize].prob) - 1.0;
        entries[l as usize].prob = rest;
        if rest < 1.0 {
            small.push(l);
        } else {
            large.push(l);
        }
    }
    // What is left holds 1 up to round-off. A zero weight cannot be left (its column would
    // need the whole excess of the others), but if round-off ever left one, it must still
    // never be drawn: point it at a column that may be.
    let fallback = entries.iter().rposition(|e| e.weight > 0.0).unwrap_or(0) as u32;
    for &k in large.iter().chain(small.iter()) {
        let e = &mut entries[k as usize];
        if e.weight > 0.0 {
            e.prob = 1.0;
        } else {
            e.prob = 0.0;
            e.alias = fallback;
        }
    }
}

/// Draws from a table: the outcome, its weight, and the uniform remapped into [0, 1) for
/// reuse (the fraction within the chosen branch, uniform given the outcome).
#[inline(always)]
pub(crate) fn sample_from(entries: &[AliasEntry], xi: f64) -> (usize, f64, f64) {
    let n = entries.len();
    let x = xi * n as f64;
    let k = (x as usize).min(n - 1);
    let f = x - k as f64;
    let e = entries[k];
    if f < e.prob {
        (k, e.weight, below_one(f / e.prob))
    } else {
        let a = e.alias as usize;
        (
            a,
            entries[a].weight,
            below_one((f - e.prob) / (1.0 - e.prob)),
        )
    }
}

/// Clamps into [0, 1): a remapped uniform that rounds to 1 becomes the float below it.
#[inline(always)]
pub(crate) fn below_one(t: f64) -> f64 {
    t.clamp(0.0, 1.0 - f64::EPSILON / 2.0)
}

/// An owned alias table.
#[derive(Clone, Debug)]
pub struct AliasTable {
    entries: Vec<AliasEntry>,
}

impl AliasTable {
    /// The table of `weights` (finite, >= 0, positive sum; `None` otherwise).
    pub fn new(weights: &[f64]) -> Option<AliasTable> {
        let ok = !weights.is_empty()
            && weights.iter().all(|w| w.is_finite() && *w >= 0.0)
            && weights.iter().sum::<f64>() > 0.0
            && weights.len() <= u32::MAX as usize;
        if !ok {
            return None;
        }
        let mut entries: Vec<AliasEntry> = weights
            .iter()
            .map(|&weight| AliasEntry {
                weight,
                ..Default::default()
            })
            .collect();
        let n = weights.len();
        build_entries(
            &mut entries,
            &mut Vec::with_capacity(n),
            &mut Vec::with_capacity(n),
        );
        Some(AliasTable { entries })
    }

    /// The number of outcomes.
    pub fn len(&self) -> usize {
        self.entries.len()
    }
    /// Whether there are no outcomes.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
    /// The columns, one per outcome.
    pub fn entries(&self) -> &[AliasEntry] {
        &self.entries
    }

    /// An outcome and the remapped uniform.
    #[inline(always)]
    pub fn sample(&self, xi: f64) -> (usize, f64) {
        let (k, _, f) = sample_from(&self.entries, xi);
        (k, f)
    }

    /// The probability of each outcome as the table really draws it (see the module doc).
    pub fn outcome_probabilities(&self) -> Vec<f64> {
        implied_probabilities(&self.entries)
    }
}

/// The probabilities a table draws with, from its thresholds and aliases.
pub fn implied_probabilities(entries: &[AliasEntry]) -> Vec<f64> {
    let n = entries.len();
    let mut p = vec![0.0; n];
    for (k, e) in entries.iter().enumerate() {
        p[k] += e.prob;
        p[e.alias as usize] += 1.0 - e.prob;
    }
    p.iter_mut().for_each(|x| *x /= n as f64);
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_draws_the_weights_and_never_a_zero() {
        let w = [0.0, 3.0, 0.0, 1.0, 1e-12, 6.0, 0.0];
        let t = AliasTable::new(&w).unwrap();
        let p = t.outcome_probabilities();
        let s: f64 = w.iter().sum();
        for k in 0..w.len() {
            assert!(
                (p[k] - w[k] / s).abs() < 1e-15,
                "{k}: {} vs {}",
                p[k],
                w[k] / s
            );
            if w[k] == 0.0 {
                assert_eq!(p[k], 0.0);
            }
        }
        // Every column and every fraction: a zero-weight outcome never comes out.
        for m in 0..7000 {
            let (k, r) = t.sample(m as f64 / 7000.0);
            assert!(w[k] > 0.0 && (0.0..1.0).contains(&r));
        }
        assert!(AliasTable::new(&[0.0, 0.0]).is_none());
        assert!(AliasTable::new(&[1.0, f64::NAN]).is_none());
    }
}
