//! `hatbox diff`: what changed between two runs' results.json.

use super::stdout::say;
use super::Outcome;
use hatbox::report::diff::{diff, load_results, text, write};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    about = "What changed between two runs: flipped verdicts, p-values across their thresholds, timings beyond their noise, claims",
    long_about = "Compares two results.json files that `hatbox run` wrote (a branch against main, a \
sampler variant against the reference), matching rows by id and claims by id. It lists the rows that \
held before and not now (regressions; a skipped or missing row does not hold), the rows fixed, the p-values \
that crossed their thresholds, the timing rows whose ns-per-sample intervals no longer overlap, the claims \
whose verdict changed, and the rows only one run has.\n\nExit codes: 0 no gate that held now fails, 1 one \
does (or the old run passed and the new one does not), 2 a file is missing or is not a results.json."
)]
pub struct DiffArgs {
    /// The earlier run's results.json (or its report directory).
    pub old: PathBuf,
    /// The later run's results.json (or its report directory).
    pub new: PathBuf,
    /// Print the diff as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also write diff.json and diff.html into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

fn results_file(p: &std::path::Path) -> PathBuf {
    if p.is_dir() {
        p.join("results.json")
    } else {
        p.to_path_buf()
    }
}

pub fn run(args: &DiffArgs) -> anyhow::Result<Outcome> {
    let (old_path, new_path) = (results_file(&args.old), results_file(&args.new));
    let old = load_results(&old_path)?;
    let new = load_results(&new_path)?;
    let d = diff(&old, &new);
    if let Some(dir) = &args.out {
        write(dir, &d, &old_path, &new_path)?;
    }
    if args.json {
        let mut v = serde_json::to_value(&d)?;
        v["regressed"] = serde_json::json!(d.regressed());
        say!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for line in text(&d) {
            say!("{line}");
        }
    }
    Ok(if d.regressed() {
        Outcome::Fail
    } else {
        Outcome::Pass
    })
}
