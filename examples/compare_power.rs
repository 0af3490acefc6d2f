//! Samples needed, per two-sample test, to tell each catalog defect from its correct sampler:
//! the smallest n = 2^k (each sample, k = 8..=21) at which the test is rejected by Holm at
//! alpha 1e-3 inside the comparison family. One run per n, fixed seeds. Prints a Markdown table.
//!
//!     cargo run --release --example compare_power

use hatbox::checks::compare::{ComparisonFamily, ComparisonSpec};
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::samplers::{build, SamplerParams};

const PAIRS: [(&str, &str); 5] = [
    ("equal-area-cylindrical", "lat-long-naive"),
    ("cube-rejection", "mutant:cube-no-rejection"),
    ("equal-area-cylindrical", "mutant:hemisphere-only"),
    ("equal-area-cylindrical", "mutant:phi-short"),
    ("equal-area-cylindrical", "mutant:pole-bias"),
];

/// Test names without the partition sizes (`cube-64-chi2` -> `cube-chi2`,
/// `cube-64@rot1-chi2` -> `cube@rot1-chi2`), so that rows at different n line up.
fn column(name: &str) -> String {
    if !name.ends_with("-chi2") {
        return name.to_string();
    }
    let parts: Vec<String> = name
        .split('-')
        .filter_map(|p| match p.chars().next() {
            Some(c) if c.is_ascii_digit() => p.find('@').map(|i| p[i..].to_string()),
            _ => Some(p.to_string()),
        })
        .collect();
    parts.join("-").replace("-@", "@")
}

fn main() -> Result<(), hatbox::HatboxError> {
    let mut columns: Vec<String> = Vec::new();
    let mut rows = Vec::new();
    for (correct, defect) in PAIRS {
        let (a, b) = (
            build(correct, &SamplerParams::default())?,
            build(defect, &SamplerParams::default())?,
        );
        let mut first: Vec<(String, u32)> = Vec::new();
        let mut family_first = None;
        for k in 8..=21u32 {
            let n = 1u64 << k;
            let family = ComparisonFamily::new(ComparisonSpec::default_for(n))?;
            let sa = family.summarize_sampler(a.as_ref(), Precision::F64, n, 7, stream_id(correct));
            let sb = family.summarize_sampler(b.as_ref(), Precision::F64, n, 8, stream_id(defect));
            let v = family.compare(&sa, &sb, 1e-3)?.verdict(1e-3);
            if !v.passed && !v.inconclusive && family_first.is_none() {
                family_first = Some(k);
            }
            for r in v.rows.iter().filter(|r| r.rejected) {
                let c = column(&r.name);
                if !columns.contains(&c) {
                    columns.push(c.clone());
                }
                if !first.iter().any(|(x, _)| *x == c) {
                    first.push((c, k));
                }
            }
        }
        rows.push((correct, defect, family_first, first));
    }
    println!("| A | B | family | {} |", columns.join(" | "));
    println!("|---|---|---|{}", "---|".repeat(columns.len()));
    let cell = |k: Option<u32>| k.map_or("-".to_string(), |k| format!("2^{k}"));
    for (correct, defect, family_first, first) in rows {
        let cells: Vec<String> = columns
            .iter()
            .map(|c| cell(first.iter().find(|(x, _)| x == c).map(|(_, k)| *k)))
            .collect();
        println!(
            "| {correct} | {defect} | {} | {} |",
            cell(family_first),
            cells.join(" | ")
        );
    }
    Ok(())
}
