//! The page's charts, from the rows' figures and the units' plot data: time per sample (the
//! timing kind only), envmap time per sample apart from it, samples needed to reject each
//! defect, every p-value against U(0, 1), texel solid angle per row, and RMSE against time.

use super::svg::{
    dot_plot, histogram, line_chart, line_chart_sized, Axis, DotGroup, DotRow, Frame, Line, Size,
    FULL, PANEL,
};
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
                colour: None,
                dashed: false,
            },
            Line {
                label: "U(0, 1): the diagonal".into(),
                points: vec![(0.0, 0.0), (top, top)],
                markers: false,
                colour: None,
                dashed: false,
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

/// The line plots named `name` of some units in one chart (their series side by side), on
/// log axes where `log_x` / `log_y` say, else where the plots' own say. With units of more
/// than one check, a series is labelled with its check; series of one label share a colour, dashed in
/// the units after the first that has it.
pub fn merged_lines(
    artifacts: &[&UnitArtifact],
    name: &str,
    id: &str,
    (log_x, log_y): (Option<bool>, Option<bool>),
    size: Size,
) -> Option<String> {
    let of_name: Vec<(&UnitArtifact, &crate::figures::LinePlot)> = artifacts
        .iter()
        .filter(|a| a.artifact.name == name)
        .filter_map(|a| match &a.artifact.plot {
            Plot::Lines(l) => Some((*a, l)),
            _ => None,
        })
        .collect();
    let (_, first) = of_name.first()?;
    let units: Vec<&str> = {
        let mut u: Vec<&str> = of_name.iter().map(|(a, _)| a.unit_id.as_str()).collect();
        u.dedup();
        u
    };
    // Series are labelled with their unit where the units' check ids tell them apart.
    let by_unit = {
        let mut segments: Vec<&str> = units.iter().map(|u| unit_segment(u)).collect();
        segments.sort();
        segments.dedup();
        segments.len() > 1
    };
    let mut labels: Vec<&str> = Vec::new();
    let mut lines = Vec::new();
    let mut captions = Vec::new();
    let mut dashed_any = false;
    for (a, l) in &of_name {
        captions.push(a.artifact.caption.clone());
        let unit = units.iter().position(|u| *u == a.unit_id).unwrap_or(0);
        for s in &l.series {
            let (colour, again) = match labels.iter().position(|x| *x == s.label) {
                Some(k) => (k, true),
                None => {
                    labels.push(&s.label);
                    (labels.len() - 1, false)
                }
            };
            dashed_any |= again && unit > 0;
            lines.push(Line {
                label: if by_unit {
                    format!("{}: {}", unit_segment(&a.unit_id), s.label)
                } else {
                    s.label.clone()
                },
                points: s.points.clone(),
                markers: false,
                colour: Some(colour),
                dashed: again && unit > 0,
            });
        }
    }
    captions.dedup();
    // One caption for the merged plots: the first's, without its plot's name.
    let caption = match captions.as_slice() {
        [one] => one.clone(),
        [first, ..] => format!(
            "One line per series and unit ({} plots{}): {}",
            captions.len(),
            if dashed_any {
                "; a series again in a later unit is dashed, in its colour"
            } else {
                ""
            },
            first
                .split_once(": ")
                .map_or(first.as_str(), |(_, rest)| rest)
        ),
        [] => String::new(),
    };
    let title = if captions.len() > 1 {
        format!(
            "{} ({} plots)",
            first.title.split(": ").last().unwrap_or(&first.title),
            captions.len()
        )
    } else {
        first.title.clone()
    };
    let (log_x, log_y) = (log_x.unwrap_or(first.log_x), log_y.unwrap_or(first.log_y));
    Some(line_chart_sized(
        &Frame {
            id,
            title: &title,
            caption: &caption,
        },
        &Axis {
            title: first.x_label.clone(),
            log: log_x,
        },
        &Axis {
            title: first.y_label.clone(),
            log: log_y,
        },
        &lines,
        size,
    ))
}

/// The first segment of a unit id (the suite's check id).
fn unit_segment(unit_id: &str) -> &str {
    unit_id.split('/').next().unwrap_or(unit_id)
}

/// The RMSE-against-time panels of the efficiency units: one chart per integral (in the
/// order the units drew them), each merging every unit's plot of that integral, on log-log
/// axes, in a `.panels` grid.
pub fn rmse_panels(artifacts: &[&UnitArtifact], id: &str) -> Option<String> {
    let mut names: Vec<&str> = Vec::new();
    for a in artifacts {
        let n = a.artifact.name.as_str();
        if n.starts_with("rmse-vs-time") && !names.contains(&n) {
            names.push(n);
        }
    }
    let panels: Vec<String> = names
        .iter()
        .enumerate()
        .filter_map(|(k, name)| {
            merged_lines(
                artifacts,
                name,
                &format!("{id}-{k}"),
                (Some(true), Some(true)),
                PANEL,
            )
        })
        .collect();
    (!panels.is_empty()).then(|| format!("<div class=\"panels\">{}</div>", panels.concat()))
}

/// A full-width chart of the line plots named `name`.
pub fn merged_lines_full(
    artifacts: &[&UnitArtifact],
    name: &str,
    id: &str,
    log_y: bool,
) -> Option<String> {
    merged_lines(artifacts, name, id, (None, Some(log_y)), FULL)
}

/// The histogram named `name` of the first unit whose id contains `prefer` (else the first
/// unit that drew one), as an SVG chart with the unit's caption.
pub fn histogram_of(
    artifacts: &[&UnitArtifact],
    name: &str,
    prefer: &str,
    id: &str,
) -> Option<String> {
    let mut of_name: Vec<&&UnitArtifact> = artifacts
        .iter()
        .filter(|a| a.artifact.name == name)
        .collect();
    of_name.sort_by_key(|a| !a.unit_id.contains(prefer));
    let a = of_name.first()?;
    let Plot::Histogram(h) = &a.artifact.plot else {
        return None;
    };
    h.is_consistent().then(|| {
        histogram(
            &Frame {
                id,
                title: &h.title,
                caption: &a.artifact.caption,
            },
            &Axis {
                title: h.x_label.clone(),
                log: false,
            },
            &Axis {
                title: h.y_label.clone(),
                log: false,
            },
            &h.edges,
            &h.observed,
            &h.expected,
            PANEL,
        )
    })
}
