//! Claim C5 (CLAIMS.md): the equal-area samplers against the rejection samplers, by the
//! timing rows' same-run ratios.

use super::precision;
use crate::checks::timing::versus::against_fastest_baseline;
use crate::checks::timing::TimingData;
use crate::results::{CheckResult, ClaimVerdict};
use crate::suite::evidence::TypedEvidence;

use crate::samplers::is_rejection_baseline;

/// C5: the equal-area samplers against the rejection samplers, compared within each
/// (precision, test) of the timing rows: every equal-area row against the fastest
/// rejection row of the same precision and form (an f32 time says nothing about an f64
/// one), by their `ratio_to_rng` (each unit timed against the same two-uniform baseline in
/// its own rounds), since a load change on a shared machine between two units moves their
/// ns but not their ratios. The figures are the typed [`TimingData`] behind the rows.
/// Reproduced when every equal-area row is faster, qualified when some are (e.g. only with a
/// fast sincos), refuted when none is. The rejection samplers' measured acceptance is quoted.
pub(super) fn timing(ev: &[&CheckResult], typed: &TypedEvidence) -> (ClaimVerdict, String) {
    let timed: Vec<(&CheckResult, &TimingData)> = ev
        .iter()
        .filter_map(|r| typed.timing(&r.id).map(|t| (*r, t)))
        .collect();
    if timed.is_empty() {
        return (
            ClaimVerdict::Pending,
            "no timing figures (ns per sample): the suite times no sampler".into(),
        );
    }
    let timings: Vec<&TimingData> = timed.iter().map(|(_, t)| *t).collect();
    let groups = against_fastest_baseline(&timings, is_rejection_baseline, |s| {
        crate::samplers::facts(s).equal_area
    });
    let mut parts = Vec::new();
    let (mut compared, mut faster) = (0usize, 0usize);
    for g in &groups {
        compared += g.candidates.len();
        faster += g.candidates.iter().filter(|v| v.faster()).count();
        let figures: Vec<String> = g
            .candidates
            .iter()
            .map(|v| {
                format!(
                    "{} {:.2} ns ({:.2}x, {})",
                    v.timing.sampler,
                    v.timing.ns_per_sample.median,
                    v.ratio,
                    if v.faster() { "faster" } else { "slower" }
                )
            })
            .collect();
        let others: Vec<String> = g
            .others
            .iter()
            .map(|t| format!("{} {:.2} ns", t.sampler, t.ns_per_sample.median))
            .collect();
        parts.push(format!(
            "{} {}: {} {:.2} ns; {}{}",
            g.precision,
            g.form,
            g.baseline.sampler,
            g.baseline.ns_per_sample.median,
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
            .map(|(r, t)| {
                format!(
                    "{}{} {:.2} ns",
                    r.subject,
                    precision(r, typed),
                    t.ns_per_sample.median
                )
            })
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
