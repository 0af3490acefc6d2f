//! `hatbox power`: the samples-needed-to-reject table for every known defect.

use super::stdout::{say, say_raw};
use super::Outcome;
use hatbox::checks::power::{samples_to_reject, PowerRow, SearchUntil};
use hatbox::real::Precision;
use hatbox::samplers::catalog;
use hatbox::HatboxError;

#[derive(clap::Args, Debug)]
#[command(
    about = "Smallest sample count (a power of 2) at which each test rejects each known defect",
    long_about = "For every known-defect sampler (hatbox list marks them), runs the uniformity \
family at N = 2^min .. 2^max and reports, per test and for the Holm-corrected family, the smallest \
N at which it rejected at --alpha. Exit 1 if some defect is never rejected up to 2^max."
)]
pub struct PowerArgs {
    /// Smallest N is 2^MIN.
    #[arg(long, default_value_t = 8)]
    pub min_log2: u32,
    /// Largest N is 2^MAX (2^23 = 8.4e6), at most 2^32.
    #[arg(long, default_value_t = 23)]
    pub max_log2: u32,
    /// Family-wise error rate (Holm within each defect's family), in (0, 1).
    #[arg(long, default_value_t = 1e-3, value_parser = super::alpha_arg, allow_negative_numbers = true)]
    pub alpha: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Only these samplers (comma-separated names).
    #[arg(long)]
    pub only: Option<String>,
    #[arg(long)]
    pub json: bool,
}

fn fmt_n(n: Option<u64>) -> String {
    match n {
        Some(n) => format!("2^{}", n.trailing_zeros()),
        None => "-".into(),
    }
}

pub fn run(args: &PowerArgs) -> anyhow::Result<Outcome> {
    if args.min_log2 > args.max_log2 || args.max_log2 > 32 {
        return Err(HatboxError::Invalid(format!(
            "--min-log2 {} / --max-log2 {}: need min <= max <= 32",
            args.min_log2, args.max_log2
        ))
        .into());
    }
    let wanted: Option<Vec<String>> = args
        .only
        .as_ref()
        .map(|s| s.split(',').map(|t| t.trim().to_string()).collect());
    let names = hatbox::samplers::names();
    if let Some(w) = &wanted {
        for n in w {
            if !names.contains(&n.as_str()) {
                return Err(HatboxError::unknown_name("sampler", n, &names).into());
            }
        }
    }
    // Every known defect, built once; `--only` picks among them.
    let mut defects = Vec::new();
    for entry in catalog() {
        let sampler = (entry.build)(&entry.listing_params())?;
        if sampler.info().defect.is_some() {
            defects.push((entry.name, sampler));
        }
    }
    let chosen: Vec<_> = defects
        .iter()
        .filter(|(name, _)| wanted.as_ref().is_none_or(|w| w.iter().any(|n| n == name)))
        .collect();
    if chosen.is_empty() {
        let names: Vec<&str> = defects.iter().map(|(name, _)| *name).collect();
        return Err(HatboxError::Invalid(format!(
            "--only {}: no known defect among them, so there is nothing to reject; the defects are {}",
            wanted.unwrap_or_default().join(","),
            names.join(", ")
        ))
        .into());
    }
    let mut rows: Vec<PowerRow> = Vec::new();
    for (name, sampler) in chosen {
        eprintln!("power: {name} ...");
        rows.push(samples_to_reject(
            sampler.as_ref(),
            Precision::F64,
            args.alpha,
            (args.min_log2, args.max_log2),
            args.seed,
            SearchUntil::EveryTestRejects,
        )?);
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        let mut tests: Vec<String> = Vec::new();
        for r in &rows {
            for (t, _) in &r.tests {
                if !tests.contains(t) {
                    tests.push(t.clone());
                }
            }
        }
        say!(
            "Smallest N (power of 2) at which each test rejects, alpha = {} (Holm within the family), N up to 2^{}; '-' = not rejected.",
            args.alpha, args.max_log2
        );
        say_raw!("| defect | target | family | vectors |");
        for t in &tests {
            say_raw!(" {t} |");
        }
        say!();
        say_raw!("|---|---|---|---|");
        for _ in &tests {
            say_raw!("---|");
        }
        say!();
        for r in &rows {
            say_raw!(
                "| {} | {} | {} | {} |",
                r.sampler,
                r.target,
                fmt_n(r.family),
                fmt_n(r.vectors)
            );
            for t in &tests {
                let n = r.tests.iter().find(|(x, _)| x == t).and_then(|(_, n)| *n);
                say_raw!(" {} |", fmt_n(n));
            }
            say!();
        }
    }
    Ok(if rows.iter().all(|r| r.family.is_some()) {
        Outcome::Pass
    } else {
        Outcome::Fail
    })
}
