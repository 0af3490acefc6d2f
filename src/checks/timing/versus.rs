//! Timings compared side by side: each candidate against the fastest baseline of the same
//! float type and form (an f32 time says nothing about an f64 one, a batch loop nothing
//! about a single call).
//!
//! Two samplers timed in different units ran in different rounds, so a change of load on a
//! shared machine between them moves their ns per sample. Each unit is also timed against
//! the same two-uniform baseline in its own rounds ([`TimingData::ratio_to_rng`]); that ratio
//! does not move with the load, so candidates are compared by it, and the ns are quoted.

use super::TimingData;
use std::collections::BTreeMap;

/// One candidate against the group's baseline.
#[derive(Clone, Debug)]
pub struct Versus<'a> {
    /// The candidate's timing.
    pub timing: &'a TimingData,
    /// Candidate `ratio_to_rng` over the baseline's (medians): below 1 is faster.
    pub ratio: f64,
}

impl Versus<'_> {
    /// The candidate beat the baseline.
    pub fn faster(&self) -> bool {
        self.ratio < 1.0
    }
}

/// The timings of one (precision, form): the fastest baseline, every candidate against it,
/// and the other samplers timed beside them.
#[derive(Clone, Debug)]
pub struct TimingGroup<'a> {
    /// `f32` or `f64`.
    pub precision: &'static str,
    /// `batch` or `single`.
    pub form: &'static str,
    /// The fastest baseline sampler of the group (by ns per sample).
    pub baseline: &'a TimingData,
    /// Every candidate of the group, in the order given.
    pub candidates: Vec<Versus<'a>>,
    /// The timings that are neither a candidate nor the chosen baseline.
    pub others: Vec<&'a TimingData>,
}

/// Groups `timings` by (precision, form), in that order, and compares every candidate with
/// the fastest baseline of its group. Groups without a baseline or without a candidate are
/// left out: there is nothing to compare in them.
pub fn against_fastest_baseline<'a>(
    timings: &[&'a TimingData],
    is_baseline: impl Fn(&str) -> bool,
    is_candidate: impl Fn(&str) -> bool,
) -> Vec<TimingGroup<'a>> {
    let mut groups: BTreeMap<(&'static str, &'static str), Vec<&'a TimingData>> = BTreeMap::new();
    for t in timings {
        groups.entry((t.precision, t.form)).or_default().push(t);
    }
    let mut out = Vec::new();
    for ((precision, form), of_group) in groups {
        let Some(baseline) = of_group
            .iter()
            .copied()
            .filter(|t| is_baseline(&t.sampler))
            .min_by(|a, b| a.ns_per_sample.median.total_cmp(&b.ns_per_sample.median))
        else {
            continue;
        };
        let candidates: Vec<Versus<'a>> = of_group
            .iter()
            .filter(|t| is_candidate(&t.sampler))
            .map(|t| Versus {
                timing: t,
                ratio: t.ratio_to_rng.median / baseline.ratio_to_rng.median,
            })
            .collect();
        if candidates.is_empty() {
            continue;
        }
        let others = of_group
            .iter()
            .copied()
            .filter(|t| !is_candidate(&t.sampler) && !std::ptr::eq(*t, baseline))
            .collect();
        out.push(TimingGroup {
            precision,
            form,
            baseline,
            candidates,
            others,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::timing::Spread;

    fn timing(sampler: &str, precision: &'static str, ns: f64, ratio: f64) -> TimingData {
        let s = |x| Spread {
            median: x,
            lo: x,
            hi: x,
        };
        TimingData {
            sampler: sampler.into(),
            precision,
            form: "batch",
            batch_len: 1,
            batches: 1,
            ns_per_sample: s(ns),
            rng_ns_per_sample: s(ns / ratio),
            rand_distr_ns_per_sample: s(ns),
            ratio_to_rng: s(ratio),
            ratio_to_rand_distr: s(1.0),
            uniforms_per_sample: 2.0,
        }
    }

    #[test]
    fn candidates_meet_the_fastest_baseline_of_their_precision_by_ratio() {
        let t = [
            timing("map", "f64", 12.0, 1.2),
            timing("slow-cube", "f64", 11.0, 4.0),
            timing("cube", "f64", 10.0, 3.6),
            timing("gauss", "f64", 9.0, 3.0),
            timing("cube", "f32", 2.0, 0.5),
        ];
        let refs: Vec<&TimingData> = t.iter().collect();
        let groups = against_fastest_baseline(&refs, |s| s.contains("cube"), |s| s == "map");
        // No candidate in f32: one group.
        assert_eq!(groups.len(), 1);
        let g = &groups[0];
        assert_eq!((g.precision, g.form), ("f64", "batch"));
        assert_eq!(g.baseline.sampler, "cube");
        // More ns, but a lower ratio to its own rounds' baseline: faster.
        assert!((g.candidates[0].ratio - 1.2 / 3.6).abs() < 1e-12);
        assert!(g.candidates[0].faster());
        let others: Vec<&str> = g.others.iter().map(|t| t.sampler.as_str()).collect();
        assert_eq!(others, ["slow-cube", "gauss"]);
    }
}
