//! Power: the smallest sample count (a power of two) at which each test of the family, and
//! the Holm-corrected family as a whole, rejects a known defect.
//!
//! For each N = 2^k the defect is sampled afresh (its own stream for each k), the family is
//! run, and a test counts as rejecting at N when its p-value is below its Holm threshold in
//! that run. Each N is one run, so the table shows where rejection sets in for these seeds,
//! not a rejection probability; the power test in `tests/power.rs` asserts the family rejects
//! every defect at the budget the suites give it.

use crate::checks::uniformity::{FamilySpec, UniformityFamily};
use crate::error::HatboxError;
use crate::real::Precision;
use crate::rng::stream_id;
use crate::samplers::Sampler;

/// One defect's row of the samples-needed table.
#[derive(Clone, Debug, serde::Serialize)]
pub struct PowerRow {
    /// The defect's catalog name.
    pub sampler: String,
    /// The target it claims, by name.
    pub target: String,
    /// The float type it ran in.
    pub precision: Precision,
    /// Smallest N at which the family rejected (vector checks included), if any up to the max.
    pub family: Option<u64>,
    /// Smallest N at which the vector checks failed, if they did.
    pub vectors: Option<u64>,
    /// Per test: the smallest N at which it rejected, among the N tried.
    pub tests: Vec<(String, Option<u64>)>,
    /// The largest N run: where the search stopped ([`SearchUntil`]) or `2^max_log2`. A test
    /// without a rejection was not rejected up to here.
    pub tried_up_to: u64,
}

/// Where the doubling search of [`samples_to_reject`] stops, short of `2^max_log2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchUntil {
    /// At the first N at which the family rejects: all that a suite's `vectors` row reports
    /// (`samples_to_reject`). A test that cannot see the defect (the azimuth's marginal of a
    /// sampler wrong only in its polar angle) would otherwise keep the search going to the
    /// largest N.
    FamilyRejects,
    /// Once the family and every test have rejected: the per-test table of `hatbox power`.
    EveryTestRejects,
}

/// Runs the doubling search for one sampler, N = 2^min_log2 .. 2^max_log2, until `until`.
///
/// The family is the default one for the largest N, so every N is binned on the same cells.
/// Each N is its own stream, so where the search stops changes no figure of the N before it:
/// `family` is the same under either [`SearchUntil`].
pub fn samples_to_reject(
    sampler: &dyn Sampler,
    precision: Precision,
    alpha: f64,
    (min_log2, max_log2): (u32, u32),
    seed: u64,
    until: SearchUntil,
) -> Result<PowerRow, HatboxError> {
    let target = sampler.info().claims.clone();
    let family = UniformityFamily::new(FamilySpec::default_for(
        target.clone(),
        1u64 << max_log2,
        precision,
    ))?;
    let mut row = PowerRow {
        sampler: sampler.info().name.clone(),
        target: target.name(),
        precision,
        family: None,
        vectors: None,
        tests: Vec::new(),
        tried_up_to: 0,
    };
    for k in min_log2..=max_log2 {
        let n = 1u64 << k;
        row.tried_up_to = n;
        let stream = stream_id(&format!("power/{}/{}", row.sampler, k));
        let data = family.run_sampler(sampler, precision, n, seed, stream, &|_| {});
        let verdict = family.evaluate(data).verdict(alpha);
        if !verdict.vector_failures.is_empty() && row.vectors.is_none() {
            row.vectors = Some(n);
        }
        if !verdict.passed && row.family.is_none() {
            row.family = Some(n);
        }
        for r in &verdict.rows {
            match row.tests.iter_mut().find(|(name, _)| *name == r.name) {
                Some((_, first)) => {
                    if r.rejected && first.is_none() {
                        *first = Some(n);
                    }
                }
                None => row.tests.push((r.name.clone(), r.rejected.then_some(n))),
            }
        }
        let done = match until {
            SearchUntil::FamilyRejects => row.family.is_some(),
            SearchUntil::EveryTestRejects => {
                row.family.is_some() && row.tests.iter().all(|(_, f)| f.is_some())
            }
        };
        if done {
            break;
        }
    }
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::{build, SamplerParams};

    fn search(name: &str, until: SearchUntil) -> PowerRow {
        let sampler = build(name, &SamplerParams::default()).unwrap();
        samples_to_reject(sampler.as_ref(), Precision::F64, 1e-3, (8, 13), 5, until).unwrap()
    }

    /// The suite's search stops where the family first rejects and reports the N the full
    /// search reports; the azimuth's marginal tests, blind to the naive lat-long map's defect
    /// (its azimuth is uniform), keep the full search going to the largest N.
    #[test]
    fn stopping_at_the_family_rejection_keeps_its_figure() {
        let short = search("lat-long-naive", SearchUntil::FamilyRejects);
        let full = search("lat-long-naive", SearchUntil::EveryTestRejects);
        let n = short
            .family
            .expect("the naive lat-long map is rejected by 2^13");
        assert_eq!(full.family, Some(n));
        assert_eq!(short.tried_up_to, n);
        assert_eq!(full.tried_up_to, 1 << 13);
        let ks_phi = full.tests.iter().find(|(t, _)| t == "ks-phi");
        assert_eq!(ks_phi.map(|(_, f)| *f), Some(None), "{:?}", full.tests);
    }

    /// A correct sampler is never rejected, so either search runs to the largest N.
    #[test]
    fn a_correct_sampler_is_searched_to_the_largest_n() {
        let row = search("equal-area-cylindrical", SearchUntil::FamilyRejects);
        assert_eq!((row.family, row.tried_up_to), (None, 1 << 13));
    }
}
