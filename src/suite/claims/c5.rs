//! Claim C5 (CLAIMS.md): the equal-area samplers against the rejection samplers, by the
//! timing rows' same-run ratios.

use super::precision;
use crate::checks::timing::TimingData;
use crate::results::{CheckResult, ClaimVerdict};
use crate::suite::evidence::TypedEvidence;
use std::collections::BTreeMap;

/// A correct sampler that rejects from the cube (its catalog facts), the baseline C5
/// compares the equal-area samplers with: the rejection method CLAIMS.md names. A known
/// defect is never a baseline.
fn is_rejection_baseline(subject: &str) -> bool {
    crate::samplers::facts(subject)
        .rejection
        .is_some_and(|r| r.trials_in == crate::samplers::TrialDomain::Cube)
        && crate::samplers::build(subject, &crate::samplers::SamplerParams::default())
            .is_ok_and(|s| s.info().defect.is_none())
}

/// C5: the equal-area samplers against the rejection samplers, compared within each
/// (precision, test) of the timing rows: every equal-area row against the fastest
/// rejection row of the same precision and form (an f32 time says nothing about an f64
/// one), by their `ratio_to_rng` (each unit timed against the same two-uniform baseline in
/// its own rounds), since a load change on a shared machine between two units moves their
/// ns but not their ratios. The figures are the typed [`TimingData`] behind the rows.
/// Reproduced when every equal-area row is faster, qualified when some are (e.g. only with a
/// fast sincos), refuted when none is. The rejection samplers' measured acceptance is quoted.
pub(super) fn timing(ev: &[&CheckResult], typed: &TypedEvidence) -> (ClaimVerdict, String) {
    let timing = |r: &CheckResult| -> Option<&TimingData> { typed.timing(&r.id) };
    let timed: Vec<&CheckResult> = ev.iter().copied().filter(|r| timing(r).is_some()).collect();
    if timed.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no timing figures (ns per sample): the suite times no sampler".into(),
        );
    }
    let mut groups: BTreeMap<(String, String), Vec<&CheckResult>> = BTreeMap::new();
    for r in &timed {
        let p = timing(r).map_or("", |t| t.precision).to_string();
        groups.entry((p, r.test.clone())).or_default().push(r);
    }
    let ns = |r: &CheckResult| timing(r).map_or(f64::NAN, |t| t.ns_per_sample.median);
    let ratio = |r: &CheckResult| timing(r).map_or(f64::NAN, |t| t.ratio_to_rng.median);
    let mut parts = Vec::new();
    let (mut compared, mut faster) = (0usize, 0usize);
    for ((prec, test), rows) in &groups {
        let Some(rejection) = rows
            .iter()
            .filter(|r| is_rejection_baseline(&r.subject))
            .min_by(|a, b| ns(a).total_cmp(&ns(b)))
        else {
            continue;
        };
        let ea: Vec<&&CheckResult> = rows
            .iter()
            .filter(|r| crate::samplers::facts(&r.subject).equal_area)
            .collect();
        if ea.is_empty() {
            continue;
        }
        let mut figures = Vec::new();
        for r in &ea {
            let (mine, theirs) = (ratio(r), ratio(rejection));
            compared += 1;
            let wins = mine < theirs;
            faster += wins as usize;
            figures.push(format!(
                "{} {:.2} ns ({:.2}x, {})",
                r.subject,
                ns(r),
                mine / theirs,
                if wins { "faster" } else { "slower" }
            ));
        }
        let others: Vec<String> = rows
            .iter()
            .filter(|r| !crate::samplers::facts(&r.subject).equal_area && r.id != rejection.id)
            .map(|r| format!("{} {:.2} ns", r.subject, ns(r)))
            .collect();
        let label = [prec.as_str(), test.as_str()]
            .iter()
            .filter(|s| !s.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" ");
        parts.push(format!(
            "{label}: {} {:.2} ns; {}{}",
            rejection.subject,
            ns(rejection),
            figures.join(", "),
            if others.is_empty() {
                String::new()
            } else {
                format!("; also {}", others.join(", "))
            }
        ));
    }
    for r in ev {
        if let Some(a) = typed.acceptance(&r.id) {
            parts.push(format!(
                "{}{} acceptance {:.4} [{:.4}, {:.4}] (exact {:.4})",
                r.subject,
                precision(r, typed),
                a.rate,
                a.lo,
                a.hi,
                a.exact
            ));
        }
    }
    if compared == 0 {
        let have: Vec<String> = timed
            .iter()
            .map(|r| format!("{}{} {:.2} ns", r.subject, precision(r, typed), ns(r)))
            .collect();
        return (
            ClaimVerdict::Pending,
            format!(
                "needs an equal-area sampler and a rejection sampler timed side by side in one \
                 precision and form; have: {}",
                have.join(", ")
            ),
        );
    }
    let verdict = if faster == compared {
        ClaimVerdict::Reproduced
    } else if faster > 0 {
        ClaimVerdict::Qualified
    } else {
        ClaimVerdict::Refuted
    };
    (
        verdict,
        format!(
            "{faster} of {compared} equal-area timings beat the fastest rejection sampler; {}",
            parts.join("; ")
        ),
    )
}
