//! The `uniformity` check kind: one sampler in one float type through the uniformity family
//! ([`crate::checks::uniformity`]), one row per test plus a `vectors` row.
//!
//! Rows: `<partition>-chi2`, `<partition>-max` (and `-g`), the same with `pit:` for non-uniform
//! targets,
//! `sobolev-1` .. `sobolev-4`, `sobolev-1..4`, `serial-sh-1`, `serial-sh-1..2`,
//! `serial-cube-M-chi2`, `ks-w`, `ks-phi`, `ad-w`, `ad-phi`, and
//! `vectors` (finite, unit, in support: a figure held to a bound, not a p-value). For a unit
//! that expects a rejection, the `vectors` row also carries `tv_distance` (the total
//! variation distance of the sampler's true density from its claimed target, by quadrature)
//! and `samples_to_reject` (the smallest N = 2^k, k >= 8, up to the budget, at which the
//! family rejects within itself at the suite's alpha).

use crate::checks::distance::total_variation_from_target;
use crate::checks::power::{samples_to_reject, SearchUntil};
use crate::checks::uniformity::{
    FamilyData, FamilyResult, FamilySpec, UniformityFamily, DEFAULT_MARGINAL_CAP,
};
use crate::error::HatboxError;
use crate::figures::{Artifact, CellCounts, CellGrid, Histogram, Plot, SphereField};
use crate::results::{CheckResult, Expect, Outcome};
use crate::samplers::build;
use crate::stats::chi_square::pearson_residuals;
use crate::stats::partitions::parse_partition;
use crate::stats::serial::default_pair_cube;
use crate::stats::vectors::norm_tolerance;
use crate::suite::evidence::Figures;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::suite::test_spec::{PartitionFamily, TestSpec};
use crate::targets::Target;
use serde_json::json;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// The uniformity kind.
pub struct UniformityKind;

/// The partition spec [`parse_partition`] reads, for a suite test entry.
fn partition_spec(p: &crate::suite::test_spec::PartitionSpec) -> String {
    let base = match p.family {
        PartitionFamily::Cube { m } => format!("cube:{m}"),
        PartitionFamily::Healpix { nside } => format!("healpix:{nside}"),
        PartitionFamily::LatLong { w, h } => format!("lat-long:{w}x{h}"),
        PartitionFamily::Fitted { rings, sectors } => format!("fitted:{rings}x{sectors}"),
    };
    match p.rotation {
        Some(k) => format!("{base}@rot:{k}"),
        None => base,
    }
}

/// Which family rows a unit's `tests` list asks for.
struct Wanted {
    sobolev_max: Option<u8>,
    ks: bool,
    ad: bool,
}

impl Wanted {
    fn keeps(&self, name: &str) -> bool {
        if let Some(d) = name.strip_prefix("sobolev-") {
            return match (self.sobolev_max, d) {
                (None, _) => false,
                (Some(m), "1..4") => m == 4,
                (Some(m), d) => d.parse::<u8>().is_ok_and(|k| k <= m),
            };
        }
        if name.starts_with("ks-") {
            return self.ks;
        }
        if name.starts_with("ad-") {
            return self.ad;
        }
        true
    }
}

impl UniformityKind {
    /// The family a unit's tests ask for, and the tests that do not apply to its target (those
    /// that need a probability integral transform, for a target given by its pdf alone).
    fn family_spec(unit: &PlannedUnit, target: Target) -> (FamilySpec, Wanted, Vec<String>) {
        let pit = target.has_pit();
        let mut spec = FamilySpec::default_for(target, unit.samples, unit.precision);
        spec.partitions.clear();
        spec.sobolev = false;
        spec.serial = None;
        spec.marginals = false;
        spec.marginal_cap = DEFAULT_MARGINAL_CAP;
        let mut wanted = Wanted {
            sobolev_max: None,
            ks: false,
            ad: false,
        };
        let mut dropped = Vec::new();
        for t in &unit.tests {
            let local = matches!(
                t,
                TestSpec::Partition(p) if p.rotation.is_none()
                    && matches!(p.family, PartitionFamily::LatLong { .. } | PartitionFamily::Fitted { .. })
            );
            if !pit && !local && !matches!(t, TestSpec::G) {
                dropped.push(t.name());
                continue;
            }
            match t {
                TestSpec::Partition(p) => spec.partitions.push(partition_spec(p)),
                TestSpec::Sobolev { max_degree } => {
                    spec.sobolev = true;
                    wanted.sobolev_max = Some(*max_degree);
                }
                TestSpec::Serial { m } => {
                    spec.serial = Some(m.unwrap_or_else(|| default_pair_cube(unit.samples)));
                }
                TestSpec::Ks => {
                    spec.marginals = true;
                    wanted.ks = true;
                }
                TestSpec::Ad => {
                    spec.marginals = true;
                    wanted.ad = true;
                }
                TestSpec::G => spec.g_test = true,
                _ => {}
            }
        }
        (spec, wanted, dropped)
    }
}

impl CheckKind for UniformityKind {
    fn kind(&self) -> &'static str {
        "uniformity"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let start = Instant::now();
        let name = unit
            .subject
            .sampler()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no sampler", unit.id)))?;
        let sampler = build(name, &unit.params)?;
        let target = sampler.info().claims.clone();
        let (spec, wanted, dropped) = Self::family_spec(unit, target.clone());
        let key = format!("uniformity-family:{spec:?}");
        let family: Arc<UniformityFamily> =
            ctx.cached(&key, || UniformityFamily::new(spec.clone()))?;

        let reported = AtomicU64::new(0);
        let progress = |done: u64| {
            let before = reported.swap(done, Ordering::Relaxed);
            ctx.advance(done.saturating_sub(before));
        };
        let data = family.run_sampler(
            sampler.as_ref(),
            unit.precision,
            unit.samples,
            ctx.seed(),
            unit.stream,
            &progress,
        );
        // The maps and the cap's histogram read the counts and the marginal values that the
        // evaluation consumes.
        let mut artifacts = residual_maps(unit, &family, &data)?;
        artifacts.extend(cap_histogram(unit, &target, &data.marginal_w));
        let result = family.evaluate(data);
        let seconds = start.elapsed().as_secs_f64();
        let mut out = UnitOutput {
            results: test_rows(unit, &result, &wanted, seconds),
            artifacts,
            ..UnitOutput::default()
        };
        if !dropped.is_empty() {
            let mut row = unit.result("no-pit");
            row.skip(format!(
                "target '{}' is given by its pdf alone and has no probability integral transform; not applicable: {}",
                result.target,
                dropped.join(", ")
            ));
            row.set_informational();
            out.results.push(row);
        }
        vectors_row(unit, ctx, sampler.as_ref(), &result, seconds, &mut out)?;
        Ok(out)
    }
}

/// One row per test of the family that the unit asked for, with the p-value rows' statistic
/// and the cell-probability error that bounds their decision.
fn test_rows(
    unit: &PlannedUnit,
    result: &FamilyResult,
    wanted: &Wanted,
    seconds: f64,
) -> Vec<CheckResult> {
    let mut rows = Vec::new();
    for t in result.tests.iter().filter(|t| wanted.keeps(&t.name)) {
        let mut row = unit.result(&t.name);
        row.seconds = seconds;
        match &t.result {
            Ok(s) => {
                row.statistic = Some(s.statistic);
                row.dof = s.dof;
                row.p_value = Some(s.p_value.value);
                row.p_value_is_bound = s.p_value.is_upper_bound;
                row.metrics.extend(s.metrics.clone());
            }
            Err(reason) => row.skip(reason.clone()),
        }
        if result.max_cell_probability_error > 0.0 && t.binned {
            row.metrics.insert(
                "max_cell_probability_error".into(),
                json!(result.max_cell_probability_error),
            );
        }
        if let Some((lo, hi)) = t.cubature_p_range {
            row.metrics.insert(
                crate::gate::CUBATURE_P_RANGE.into(),
                json!([lo.value, hi.value]),
            );
        }
        rows.push(row);
    }
    rows
}

/// The `vectors` row: every direction finite and of unit norm (and a lobe target's pdf
/// integrating to 1). For a known defect it also carries its exact distance from the target
/// (the figure claim C4 quotes) and the samples the family needs to reject it.
fn vectors_row(
    unit: &PlannedUnit,
    ctx: &RunContext,
    sampler: &dyn crate::samplers::Sampler,
    result: &FamilyResult,
    seconds: f64,
    out: &mut UnitOutput,
) -> Result<(), HatboxError> {
    let v = &result.vectors;
    let mut row = unit.result("vectors");
    row.seconds = seconds;
    row.threshold = Some(norm_tolerance(unit.precision));
    row.outcome = if v.passed() {
        Outcome::Accept
    } else {
        Outcome::Reject
    };
    row.metrics.insert(
        "vectors".into(),
        serde_json::to_value(v).unwrap_or_default(),
    );
    row.metrics
        .insert("max_norm_error".into(), json!(v.max_norm_error));
    if let Some(i) = result.pdf_integral {
        row.metrics.insert("pdf_integral".into(), json!(i.value));
        row.metrics
            .insert("pdf_integral_error".into(), json!(i.abs_error));
        if !i.is_one() {
            row.outcome = Outcome::Reject;
        }
    }
    if !v.passed() {
        row.metrics.insert("failures".into(), json!(v.failures()));
    }
    if unit.expect == Expect::Reject {
        if let Some(tv) = total_variation_from_target(sampler) {
            row.metrics.insert("tv_distance".into(), json!(tv));
            out.figures
                .push((row.id.clone(), Figures::TotalVariation(tv)));
        }
        let max_log2 = 63 - unit.samples.max(256).leading_zeros();
        let power = samples_to_reject(
            sampler,
            unit.precision,
            ctx.alpha(),
            (8, max_log2),
            ctx.seed(),
            SearchUntil::FamilyRejects,
        )?;
        row.metrics
            .insert("samples_to_reject".into(), json!(power.family));
        row.metrics
            .insert("samples_to_reject_max".into(), json!(1u64 << max_log2));
    }
    out.results.push(row);
    Ok(())
}

/// The density ratio and Pearson residual maps of the first lat-long or HEALPix binning (the
/// ones that draw as a map); none when the unit bins on neither.
fn residual_maps(
    unit: &PlannedUnit,
    family: &UniformityFamily,
    data: &FamilyData,
) -> Result<Vec<Artifact>, HatboxError> {
    let names = family.binning_names();
    let pick = names
        .iter()
        .position(|n| n.starts_with("lat-long") || n.starts_with("pit:lat-long"))
        .or_else(|| {
            names
                .iter()
                .position(|n| n.starts_with("healpix") || n.starts_with("pit:healpix"))
        });
    let Some(i) = pick else {
        return Ok(Vec::new());
    };
    let Some(probs) = family.binning_probabilities(i) else {
        return Ok(Vec::new());
    };
    let binning = names[i];
    let spec = family.spec().partitions.iter().find(|s| {
        let base = binning.trim_start_matches("pit:");
        parse_partition(s, 0).is_ok_and(|p| p.name() == base)
    });
    let Some(spec) = spec else {
        return Ok(Vec::new());
    };
    let partition: Arc<dyn crate::stats::Partition> =
        Arc::from(parse_partition(spec, family.spec().rotation_seed)?);
    let counts = &data.counts[i];
    let n: u64 = counts.iter().sum();
    let residuals = pearson_residuals(counts, probs);
    let ratio: Vec<f64> = counts
        .iter()
        .zip(probs)
        .map(|(&c, &p)| {
            let e = p * n as f64;
            if e > 0.0 {
                c as f64 / e
            } else {
                f64::NAN
            }
        })
        .collect();
    let space = if binning.starts_with("pit:") {
        " (after the target's probability integral transform)"
    } else {
        ""
    };
    let subject = unit.subject.name();
    Ok(vec![
        Artifact {
            name: "ratio".into(),
            caption: format!(
                "{subject} ({}): observed / expected density on {binning}{space}, Hammer projection",
                unit.precision.name()
            ),
            plot: Plot::Sphere(SphereField::ratio(
                format!("{subject} {}: O/E", unit.precision.name()),
                CellGrid::Partition(partition.clone()),
                ratio,
            )),
        },
        Artifact {
            name: "residuals".into(),
            caption: format!(
                "{subject} ({}): Pearson residuals (O - E)/sqrt(E) on {binning}{space}",
                unit.precision.name()
            ),
            plot: Plot::Sphere(
                SphereField::residual(
                    format!("{subject} {}: residuals", unit.precision.name()),
                    CellGrid::Partition(partition),
                    residuals,
                )
                .with_counts(CellCounts {
                    observed: counts.clone(),
                    expected: probs.iter().map(|p| p * n as f64).collect(),
                }),
            ),
        },
    ])
}

/// Bins of the cap histogram.
pub const CAP_BINS: usize = 40;

/// For a cap target, the histogram of `cos theta` (angle to the cap's axis) of the directions
/// the marginal tests kept, `marginal_w` (`w = (1 - cos theta) / (1 - cos theta_max)`, so
/// `cos theta = 1 - w (1 - cos theta_max)`), in [`CAP_BINS`] equal bins of
/// `[cos theta_max, 1]`: the cap's pdf `1 / (2 pi (1 - cos theta_max))` makes `cos theta`
/// uniform there (CLAIMS.md C6), so each bin expects `n / CAP_BINS`. A cap narrower than
/// `1 - cos theta_max = 1e-3` is binned in `1 - cos theta`, which keeps its digits. None for
/// other targets or without kept directions.
fn cap_histogram(unit: &PlannedUnit, target: &Target, marginal_w: &[f64]) -> Option<Artifact> {
    let Target::Cap { theta_max, .. } = *target else {
        return None;
    };
    if marginal_w.is_empty() {
        return None;
    }
    let versine = target.support_versine();
    let mut observed = vec![0u64; CAP_BINS];
    for &w in marginal_w {
        if (0.0..=1.0).contains(&w) {
            observed[((w * CAP_BINS as f64) as usize).min(CAP_BINS - 1)] += 1;
        }
    }
    let n: u64 = observed.iter().sum();
    let narrow = versine < 1e-3;
    // Bin k of w is [k, k + 1] / CAP_BINS: 1 - cos theta in versine times that, cos theta in
    // 1 minus it (reversed, so that the edges ascend).
    let (edges, observed, x_label) = if narrow {
        let edges = (0..=CAP_BINS)
            .map(|k| versine * k as f64 / CAP_BINS as f64)
            .collect();
        (edges, observed, "1 - cos theta (theta from the cap's axis)")
    } else {
        let edges = (0..=CAP_BINS)
            .map(|k| 1.0 - versine * (CAP_BINS - k) as f64 / CAP_BINS as f64)
            .collect();
        observed.reverse();
        (edges, observed, "cos theta (theta from the cap's axis)")
    };
    let subject = unit.subject.name();
    let precision = unit.precision.name();
    let axis = if narrow { "1 - cos theta" } else { "cos theta" };
    Some(Artifact {
        name: "cos-theta".into(),
        caption: format!(
            "{subject} ({precision}), theta_max = {theta_max}: the first {n} directions binned by {axis} in {CAP_BINS} equal bins of the cap (bars), against the {:.1} a bin the uniform cap expects (line): its pdf 1 / (2 pi (1 - cos theta_max)) makes cos theta uniform on [cos theta_max, 1]. Bars should scatter about the line by about sqrt({:.0}).",
            n as f64 / CAP_BINS as f64,
            n as f64 / CAP_BINS as f64
        ),
        plot: Plot::Histogram(Histogram {
            title: format!("{subject} {precision}: {axis}"),
            x_label: x_label.into(),
            y_label: "directions per bin".into(),
            edges,
            observed,
            expected: vec![n as f64 / CAP_BINS as f64; CAP_BINS],
        }),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wanted_filters_degrees_and_marginals() {
        let w = Wanted {
            sobolev_max: Some(2),
            ks: true,
            ad: false,
        };
        assert!(w.keeps("sobolev-1") && w.keeps("sobolev-2"));
        assert!(!w.keeps("sobolev-3") && !w.keeps("sobolev-1..4"));
        assert!(w.keeps("ks-w") && !w.keeps("ad-phi"));
        assert!(w.keeps("cube-16-chi2"));
    }
}
