//! `hatbox check --expect reported`: an N x 4 file's directions against the pdf reported with
//! each, with no target (see `hatbox::checks::reported_density`).

use super::check::{
    family_json, nothing_tested, open, parse_axis, print_family, records_hint,
    with_record_failures, CheckArgs,
};
use super::stdout::say;
use super::Outcome;
use hatbox::checks::reported_density::{
    run_reported_density, ReportedDensityResult, ReportedDensitySpec, Support,
};
use hatbox::checks::uniformity::with_threads;
use hatbox::HatboxError;

pub fn run(args: &CheckArgs) -> anyhow::Result<Outcome> {
    let axis = parse_axis(&args.axis)?;
    let support = Support::parse(&args.support, axis)?;
    let (mut reader, format, precision) = open(args)?;
    let n_hint = records_hint(&args.samples, format, precision, 4);
    let spec = ReportedDensitySpec::for_records(n_hint, axis, support, precision);
    let (result, found) = with_threads(args.threads, || {
        run_reported_density(
            reader.as_mut(),
            &args.samples,
            spec,
            !args.unordered,
            &|_| {},
        )
    })??;
    if result.vectors.n == 0 {
        return Err(HatboxError::input(&args.samples, "end of file", "no directions").into());
    }
    let verdict = result.verdict(args.alpha);
    if let Some(e) = nothing_tested(&verdict, result.n, &args.samples) {
        return Err(e.into());
    }
    let failures = found.failures();
    let (verdict_name, summary) = with_record_failures(&verdict, &failures);
    let tested = found
        .cells
        .iter()
        .filter(|c| c.tested_index.is_some())
        .count();
    if args.json {
        let mut out = family_json(&(verdict_name, summary), &verdict, &result, precision);
        let extra = serde_json::json!({
            "target": "reported",
            "support": found.support,
            "pilot": found.pilot,
            "tested_records": found.tested_records,
            "cells_tested": tested,
            "cells": found.cells,
            "taper_depth": found.taper_depth,
            "worst_cell": found.worst,
            "worst_cell_in_words": found.worst_in_words(),
            "reported_pdf": found.reported,
            "reported_pdf_failures": failures,
        });
        if let serde_json::Value::Object(m) = extra {
            out.extend(m);
        }
        say!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        print_family(&verdict, &result, precision)?;
        print_cells(&found, tested)?;
        for f in &failures {
            say!("reported pdf check failed: {f}");
        }
        say!("max |norm - 1| = {:.3e}", result.vectors.max_norm_error);
        say!("{summary}");
    }
    Ok(if verdict.passed && failures.is_empty() {
        Outcome::Pass
    } else {
        Outcome::Fail
    })
}

fn print_cells(found: &ReportedDensityResult, tested: usize) -> anyhow::Result<()> {
    let mut why: Vec<(&str, usize)> = Vec::new();
    for c in &found.cells {
        if let Some(r) = c.left_out {
            match why.iter_mut().find(|(w, _)| *w == r) {
                Some((_, k)) => *k += 1,
                None => why.push((r, 1)),
            }
        }
    }
    let left: Vec<String> = why.iter().map(|(w, k)| format!("{k} {w}")).collect();
    say!(
        "cells: {tested} of {} tested, fitted to the first {} records (the pilot, not tested); {} records tested{}",
        found.cells.len(),
        found.pilot,
        found.tested_records,
        if left.is_empty() {
            String::new()
        } else {
            format!("; left out: {}", left.join(", "))
        }
    );
    if found.taper_depth > 0.0 {
        say!(
            "weights psi/pdf, psi = min(1, depth / {:.4e}): tapered to 0 at the support's edge, where 1/pdf is heavy-tailed",
            found.taper_depth
        );
    }
    if let Some(w) = found.worst_in_words() {
        say!("most deviant {w}");
    }
    Ok(())
}
