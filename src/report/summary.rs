//! Plots of the whole run, drawn from the rows' metrics rather than from any one unit:
//! timing bars (the timing kind's rows with `ns_per_sample`, whiskers from
//! `ns_per_sample_lo` to `ns_per_sample_hi`, 24 a PNG; other rows that report
//! `ns_per_sample` in PNGs of their own) and the samples-needed-to-reject chart (every family with a
//! `samples_to_reject` metric: the smallest over its tests, null when none rejected, tried up
//! to `samples_to_reject_max` or the row's samples).

use crate::figures::{Artifact, Bar, BarChart, Plot, RejectChart, RejectRow};
use crate::results::Results;
use crate::results::UnitArtifact;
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

/// Bars a PNG holds at most, so that each row keeps a legible line of its own.
const BARS_PER_PNG: usize = 24;

/// The file of page `i` (from 0) of a paged plot: `STEM.png`, `STEM-2.png`, ...
fn page_file(stem: &str, i: usize) -> String {
    if i == 0 {
        format!("{stem}.png")
    } else {
        format!("{stem}-{}.png", i + 1)
    }
}

/// `bars` as PNGs of at most [`BARS_PER_PNG`] bars: `STEM.png`, `STEM-2.png`, ...
fn paged_bars(out: &mut Vec<UnitArtifact>, bars: Vec<Bar>, stem: &str, title: &str, caption: &str) {
    let pages = bars.len().div_ceil(BARS_PER_PNG);
    for (i, chunk) in bars.chunks(BARS_PER_PNG).enumerate() {
        let (file, title) = if pages == 1 {
            (page_file(stem, i), title.to_string())
        } else {
            (
                page_file(stem, i),
                format!("{title} ({} of {pages})", i + 1),
            )
        };
        out.push(UnitArtifact {
            unit_id: String::new(),
            file,
            artifact: Artifact {
                name: stem.trim_start_matches("summary-").into(),
                caption: caption.into(),
                plot: Plot::Bars(BarChart {
                    title,
                    y_label: "ns per sample".into(),
                    bars: chunk.to_vec(),
                }),
            },
        });
    }
}

/// The run-wide plots this run has data for.
pub fn plots(results: &Results) -> Vec<UnitArtifact> {
    let mut out = Vec::new();
    let bars = |timing_kind: bool| -> Vec<Bar> {
        results
            .checks
            .iter()
            .filter(|r| (r.kind == "timing") == timing_kind)
            .filter_map(|r| {
                num(r, "ns_per_sample").map(|v| Bar {
                    label: format!("{} {}", label(r), r.test),
                    value: v,
                    low: num(r, "ns_per_sample_lo"),
                    high: num(r, "ns_per_sample_hi"),
                })
            })
            .collect()
    };
    paged_bars(
        &mut out,
        bars(true),
        "summary-timing",
        "Time per sample",
        "Nanoseconds per sample of the samplers, median of the timed batches; whiskers span the spread the timing kind reports (ns_per_sample_lo to ns_per_sample_hi).",
    );
    paged_bars(
        &mut out,
        bars(false),
        "summary-other-timing",
        "Time per sample of other rows",
        "Nanoseconds per sample measured by rows outside the timing kind (the envmap efficiency rows), apart from the samplers' timings.",
    );
    let mut families: BTreeMap<String, (String, Option<f64>, f64)> = BTreeMap::new();
    for r in &results.checks {
        let Some(v) = r.metrics.get("samples_to_reject") else {
            continue;
        };
        let family = r
            .metrics
            .get(crate::gate::FAMILY)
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
    // As many rows a PNG as the timing bars, each page named like them.
    let rows: Vec<RejectRow> = families
        .into_values()
        .map(|(label, log2_samples, log2_max_tried)| RejectRow {
            label,
            log2_samples,
            log2_max_tried,
        })
        .collect();
    let pages = rows.len().div_ceil(BARS_PER_PNG);
    for (i, chunk) in rows.chunks(BARS_PER_PNG).enumerate() {
        let title = "Samples needed to reject each known defect";
        out.push(UnitArtifact {
            unit_id: String::new(),
            file: page_file("summary-samples-to-reject", i),
            artifact: Artifact {
                name: "samples-to-reject".into(),
                caption: "Smallest power-of-two sample count at which each known defect's family of tests rejected it, on a log2 axis (tick k: 2^k samples); grey: not rejected up to the largest count tried, shown there.".into(),
                plot: Plot::SamplesToReject(RejectChart {
                    title: if pages > 1 {
                        format!("{title} ({} of {pages})", i + 1)
                    } else {
                        title.into()
                    },
                    rows: chunk.to_vec(),
                }),
            },
        });
    }
    out
}
