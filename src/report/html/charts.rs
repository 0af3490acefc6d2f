//! The page's charts, from the rows' figures and the units' plot data: time per sample (the
//! timing kind only), envmap time per sample apart from it, samples needed to reject each
//! defect, every p-value against U(0, 1), texel solid angle per row, and RMSE against time.

use super::svg::{dot_plot, line_chart, Axis, DotGroup, DotRow, Frame, Line};
use super::{metric, precision};
use crate::figures::Plot;
use crate::gate;
use crate::results::UnitArtifact;
use crate::results::{CheckResult, Results};
use std::collections::BTreeMap;

/// Subjects drawn as baselines in the timing chart: rejection from the cube, the common
/// alternative the equal-area samplers are measured against (the catalog's facts, not the
/// name: `mutant:cube-no-rejection` is no baseline).
fn is_baseline(subject: &str) -> bool {
    crate::samplers::is_rejection_baseline(subject)
}

fn timing_groups(rows: &[&CheckResult], key: &str) -> Vec<DotGroup> {
    let mut groups: BTreeMap<String, Vec<DotRow>> = BTreeMap::new();
    for r in rows {
        let Some(v) = metric(r, key) else { continue };
        let group = match precision(r) {
            "" => r.test.clone(),
            p => format!("{p}, {}", r.test),
        };
        groups.entry(group).or_default().push(DotRow {
            label: r.subject.clone(),
            value: v,
            low: metric(r, &format!("{key}_lo")),
            high: metric(r, &format!("{key}_hi")),
            marked: is_baseline(&r.subject),
        });
    }
    groups
        .into_iter()
        .map(|(name, mut rows)| {
            rows.sort_by(|a, b| a.value.total_cmp(&b.value));
            DotGroup { name, rows }
        })
        .collect()
}

/// ns per sample of the timing kind's rows, grouped by precision and batch/single, sorted.
pub fn timing(results: &Results, id: &str) -> Option<String> {
    let rows: Vec<&CheckResult> = results
        .checks
        .iter()
        .filter(|r| r.kind == "timing")
        .collect();
    let groups = timing_groups(&rows, "ns_per_sample");
    (!groups.is_empty()).then(|| {
        dot_plot(
            &Frame {
                id,
                title: "Time per sample",
                caption: "Nanoseconds per sample (log scale), median of the timed batches, with the spread the timing kind reports (ns_per_sample_lo to ns_per_sample_hi); one panel per precision and batch/single, fastest first. Orange squares: rejection from the cube, the baseline. Hover a row for its figures.",
            },
            &Axis {
                title: "ns per sample".into(),
                log: true,
            },
            &groups,
        )
    })
}

/// ns per sample of every other kind's rows that report it (the envmap efficiency rows).
pub fn other_timing(results: &Results, id: &str) -> Option<String> {
    let rows: Vec<&CheckResult> = results
        .checks
        .iter()
        .filter(|r| r.kind != "timing" && metric(r, "ns_per_sample").is_some())
        .collect();
    let mut groups: BTreeMap<String, Vec<DotRow>> = BTreeMap::new();
    for r in &rows {
        let unit = r.id.split('/').next().unwrap_or("");
        groups
            .entry(format!("{unit} ({})", r.subject))
            .or_default()
            .push(DotRow {
                label: r.test.clone(),
                value: metric(r, "ns_per_sample").unwrap_or(f64::NAN),
                low: metric(r, "ns_per_sample_lo"),
                high: metric(r, "ns_per_sample_hi"),
                marked: false,
            });
    }
    let groups: Vec<DotGroup> = groups
        .into_iter()
        .map(|(name, rows)| DotGroup { name, rows })
        .collect();
    (!groups.is_empty()).then(|| {
        dot_plot(
            &Frame {
                id,
                title: "Time per sample of the other rows that time themselves",
                caption: "Nanoseconds per sample (log scale) measured by rows outside the timing kind, e.g. the envmap efficiency rows, one per test; kept apart from the sampler timings because they time a different thing (a whole estimate).",
            },
            &Axis {
                title: "ns per sample".into(),
                log: true,
            },
            &groups,
        )
    })
}

/// The smallest sample count at which each known defect's family rejected it.
pub fn samples_to_reject(results: &Results, id: &str) -> Option<String> {
    let mut families: BTreeMap<String, DotRow> = BTreeMap::new();
    for r in &results.checks {
        let Some(v) = r.metrics.get("samples_to_reject") else {
            continue;
        };
        let family = r
            .metrics
            .get(gate::FAMILY)
            .and_then(|f| f.as_str())
            .unwrap_or(&r.id)
            .to_string();
        let tried = metric(r, "samples_to_reject_max").unwrap_or(r.samples as f64);
        let row = families.entry(family.clone()).or_insert(DotRow {
            label: family,
            value: f64::NAN,
            low: None,
            high: Some(tried),
            marked: true,
        });
        row.high = Some(row.high.unwrap_or(0.0).max(tried));
        if let Some(n) = v.as_f64().filter(|n| *n >= 1.0) {
            row.value = if row.value.is_nan() {
                n
            } else {
                row.value.min(n)
            };
            row.marked = false;
        }
    }
    let mut rows: Vec<DotRow> = families.into_values().collect();
    for r in &mut rows {
        if r.value.is_nan() {
            r.value = r.high.unwrap_or(f64::NAN);
        }
        r.low = Some(r.value);
    }
    (!rows.is_empty()).then(|| {
        dot_plot(
            &Frame {
                id,
                title: "Samples needed to reject each known defect",
                caption: "Smallest power-of-two sample count (log scale) at which each defect's family rejected it (blue dot), with a line to the largest count tried; an orange square at the largest count marks a defect not rejected up to it.",
            },
            &Axis {
                title: "samples".into(),
                log: true,
            },
            &[DotGroup {
                name: "known defects".into(),
                rows,
            }],
        )
    })
}

/// Every gated p-value of the run against the quantiles of U(0, 1), on -log10 axes.
pub fn p_value_qq(results: &Results, id: &str) -> Option<String> {
    let mut p: Vec<f64> = results
        .checks
        .iter()
        .filter(|r| gate::counts(r) && r.expect == crate::results::Expect::Accept)
        .filter_map(|r| {
            r.p_value
                .filter(|p| *p > 0.0 && p.is_finite() && !r.p_value_is_bound)
        })
        .collect();
    if p.len() < 3 {
        return None;
    }
    p.sort_by(f64::total_cmp);
    let n = p.len() as f64;
    let points: Vec<(f64, f64)> = p
        .iter()
        .enumerate()
        .map(|(i, p)| (-((i as f64 + 0.5) / n).log10(), -p.log10()))
        .collect();
    let top = points.first().map_or(1.0, |q| q.0.max(q.1));
    let caption = format!(
        "The {} p-values of the tests of correct samplers (known defects left out), sorted, against the quantiles of U(0, 1) they follow when every sampler is what it claims: points on the diagonal line. Both axes -log10 p, so the smallest p-values are at the right; a bend upwards there would mean too many small p-values.",
        p.len()
    );
    Some(line_chart(
        &Frame {
            id,
            title: "p-values of correct samplers against U(0, 1)",
            caption: &caption,
        },
        &Axis {
            title: "expected -log10 p".into(),
            log: false,
        },
        &Axis {
            title: "observed -log10 p".into(),
            log: false,
        },
        &[
            Line {
                label: "p-values".into(),
                points,
                markers: true,
            },
            Line {
                label: "U(0, 1): the diagonal".into(),
                points: vec![(0.0, 0.0), (top, top)],
                markers: false,
            },
        ],
    ))
}

/// The unit artifacts of the units `evidence` names (a unit id or its first segment).
pub fn of_units<'a>(
    artifacts: &'a [UnitArtifact],
    evidence: &'a [String],
) -> impl Iterator<Item = &'a UnitArtifact> + 'a {
    artifacts.iter().filter(move |a| {
        evidence.iter().any(|e| {
            a.unit_id == *e
                || a.unit_id
                    .strip_prefix(e.as_str())
                    .is_some_and(|r| r.starts_with('/'))
        })
    })
}

/// The line plots named `name` of some units in one chart (their series side by side).
pub fn merged_lines(
    artifacts: &[&UnitArtifact],
    name: &str,
    id: &str,
    log_x_from_log10: bool,
    log_y: bool,
) -> Option<String> {
    let mut lines = Vec::new();
    let mut labels = None;
    let mut captions = Vec::new();
    for a in artifacts.iter().filter(|a| a.artifact.name == name) {
        let Plot::Lines(l) = &a.artifact.plot else {
            continue;
        };
        labels.get_or_insert((l.title.clone(), l.x_label.clone(), l.y_label.clone()));
        captions.push(a.artifact.caption.clone());
        for s in &l.series {
            let prefix = if log_x_from_log10 {
                format!("{}: ", a.unit_id)
            } else {
                String::new()
            };
            lines.push(Line {
                label: format!("{prefix}{}", s.label),
                points: s
                    .points
                    .iter()
                    .map(|&(x, y)| (if log_x_from_log10 { 10f64.powf(x) } else { x }, y))
                    .collect(),
                markers: false,
            });
        }
    }
    let (title, x_label, y_label) = labels?;
    let x_title = if log_x_from_log10 {
        x_label
            .trim_start_matches("log10(")
            .trim_end_matches(')')
            .to_string()
    } else {
        x_label
    };
    captions.dedup();
    // One caption for the merged plots: the first's, without its plot's name.
    let caption = match captions.as_slice() {
        [one] => one.clone(),
        [first, ..] => format!(
            "One line per plot ({}): {}",
            captions.len(),
            first
                .split_once(": ")
                .map_or(first.as_str(), |(_, rest)| rest)
        ),
        [] => String::new(),
    };
    let title = if captions.len() > 1 {
        format!(
            "{} ({} plots)",
            title.split(": ").last().unwrap_or(&title),
            captions.len()
        )
    } else {
        title
    };
    Some(line_chart(
        &Frame {
            id,
            title: &title,
            caption: &caption,
        },
        &Axis {
            title: x_title,
            log: log_x_from_log10,
        },
        &Axis {
            title: y_label,
            log: log_y,
        },
        &lines,
    ))
}
