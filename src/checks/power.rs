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
    /// Per test: the smallest N at which it rejected.
    pub tests: Vec<(String, Option<u64>)>,
}

/// Runs the doubling search for one sampler, N = 2^min_log2 .. 2^max_log2.
///
/// The family is the default one for the largest N, so every N is binned on the same cells.
pub fn samples_to_reject(
    sampler: &dyn Sampler,
    precision: Precision,
    alpha: f64,
    min_log2: u32,
    max_log2: u32,
    seed: u64,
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
    };
    for k in min_log2..=max_log2 {
        let n = 1u64 << k;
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
        if row.family.is_some() && row.tests.iter().all(|(_, f)| f.is_some()) {
            break;
        }
    }
    Ok(row)
}
