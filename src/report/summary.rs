//! Plots of the whole run, drawn from the rows' metrics rather than from any one unit:
//! timing bars (every row with `ns_per_sample`, whiskers from `ns_per_sample_lo` to
//! `ns_per_sample_hi`) and the samples-needed-to-reject chart (every family with a
//! `samples_to_reject` metric: the smallest over its tests, null when none rejected, tried up
//! to `samples_to_reject_max` or the row's samples).

use crate::figures::{Artifact, Bar, BarChart, Plot, RejectChart, RejectRow};
use crate::results::Results;
use crate::suite::UnitArtifact;
use std::collections::BTreeMap;

fn num(r: &crate::results::CheckResult, k: &str) -> Option<f64> {
    r.metrics.get(k).and_then(|v| v.as_f64())
}

fn label(r: &crate::results::CheckResult) -> String {
    match r.metrics.get("precision").and_then(|v| v.as_str()) {
        Some(p) => format!("{} ({p})", r.subject),
        None => r.subject.clone(),
    }
}

/// The run-wide plots this run has data for.
pub fn plots(results: &Results) -> Vec<UnitArtifact> {
    let mut out = Vec::new();
    let bars: Vec<Bar> = results
        .checks
        .iter()
        .filter_map(|r| {
            num(r, "ns_per_sample").map(|v| Bar {
                label: format!("{} {}", label(r), r.test),
                value: v,
                low: num(r, "ns_per_sample_lo"),
                high: num(r, "ns_per_sample_hi"),
            })
        })
        .collect();
    if !bars.is_empty() {
        out.push(UnitArtifact {
            unit_id: String::new(),
            file: "summary-timing.png".into(),
            artifact: Artifact {
                name: "timing".into(),
                caption: "Nanoseconds per sample, median of the timed batches; whiskers span the spread the timing kind reports (ns_per_sample_lo to ns_per_sample_hi).".into(),
                plot: Plot::Bars(BarChart {
                    title: "Time per sample".into(),
                    y_label: "ns per sample".into(),
                    bars,
                }),
            },
        });
    }
    let mut families: BTreeMap<String, (String, Option<f64>, f64)> = BTreeMap::new();
    for r in &results.checks {
        let Some(v) = r.metrics.get("samples_to_reject") else {
            continue;
        };
        let family = r
            .metrics
            .get(crate::suite::gate::FAMILY)
            .and_then(|f| f.as_str())
            .unwrap_or(&r.id)
            .to_string();
        let tried = num(r, "samples_to_reject_max")
            .unwrap_or(r.samples as f64)
            .max(1.0)
            .log2();
        let entry = families.entry(family).or_insert((label(r), None, tried));
        entry.2 = entry.2.max(tried);
        if let Some(n) = v.as_f64().filter(|n| *n >= 1.0) {
            let l = n.log2();
            entry.1 = Some(entry.1.map_or(l, |e: f64| e.min(l)));
        }
    }
    if !families.is_empty() {
        out.push(UnitArtifact {
            unit_id: String::new(),
            file: "summary-samples-to-reject.png".into(),
            artifact: Artifact {
                name: "samples-to-reject".into(),
                caption: "Smallest power-of-two sample count at which each defect's family rejected it (grey: not rejected up to the largest count tried).".into(),
                plot: Plot::SamplesToReject(RejectChart {
                    title: "Samples needed to reject each known defect".into(),
                    rows: families
                        .into_values()
                        .map(|(label, log2_samples, log2_max_tried)| RejectRow {
                            label,
                            log2_samples,
                            log2_max_tried,
                        })
                        .collect(),
                }),
            },
        });
    }
    out
}
