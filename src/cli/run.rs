//! `hatbox run SUITE.toml`: plan a suite, run it, write the report.

use super::stdout::{say, say_raw};
use super::Outcome;
use anyhow::Context;
use clap::Args;
use hatbox::error::HatboxError;
use hatbox::progress::ProgressSink;
use hatbox::results::Verdict;
use hatbox::suite::{CheckKind, Plan, PlanOptions, RunOutput, Suite};
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// The suite file (see suites/README.md).
    pub suite: PathBuf,
    /// Where the report goes; default reports/<suite name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overrides the suite's seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Multiplies every sample budget (each stays at least 1).
    #[arg(long)]
    pub scale: Option<f64>,
    /// Worker threads; default: one per core.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Runs only the units whose id starts with, or matches (with * and ?), one of these
    /// comma-separated patterns (check ids or unit ids).
    #[arg(long)]
    pub only: Option<String>,
    /// Prints the plan (units, budgets, estimated time, what gets built) and runs nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// Runs the suite with the given check kinds. Pass when every gate held, Fail when one
/// failed; bad input is an error (exit 2).
pub fn run(args: &RunArgs, kinds: &[&dyn CheckKind]) -> anyhow::Result<Outcome> {
    let suite = hatbox::suite::load(&args.suite)?;
    let plan = hatbox::suite::plan(
        &suite,
        &PlanOptions {
            seed: args.seed,
            scale: args.scale,
            only: args.only.clone(),
            threads: args.threads,
        },
    )?;
    if args.dry_run {
        say_raw!("{}", plan.render());
        return Ok(Outcome::Pass);
    }
    let dir = args.out.clone().unwrap_or_else(|| default_out_dir(&suite));
    let progress = hatbox::progress::for_stderr();
    let out = execute(&plan, kinds, &dir, progress.as_ref())
        .with_context(|| format!("running suite {}", args.suite.display()))?;
    say!(
        "{}; report in {}",
        hatbox::progress::verdict_line(&out.results),
        dir.join(hatbox::report::html::FILE).display()
    );
    for c in &out.results.claims {
        say!("  {} {:?}: {}", c.id, c.verdict, c.measured);
    }
    Ok(match out.results.verdict {
        Verdict::Pass => Outcome::Pass,
        Verdict::Fail | Verdict::Inconclusive | Verdict::Incomplete => Outcome::Fail,
    })
}

/// `reports/<suite name>`, the default output directory.
pub fn default_out_dir(suite: &Suite) -> PathBuf {
    Path::new("reports").join(&suite.name)
}

/// Runs `plan` and has the report written into `dir` as it goes
/// ([`hatbox::report::write_staged`]): results.json is rewritten after every unit, marked
/// incomplete, then the PNGs, junit.xml, index.html and the final results.json are written,
/// and the report replaces `dir` only when the run has finished. An interrupted run leaves
/// `dir` as it was; its error names the staging results.json that keeps the finished units.
pub fn execute(
    plan: &Plan,
    kinds: &[&dyn CheckKind],
    dir: &Path,
    progress: &dyn ProgressSink,
) -> Result<RunOutput, HatboxError> {
    hatbox::report::write_staged(dir, |staging| {
        let out = hatbox::suite::run_plan(plan, kinds, progress, &mut |results, _| {
            hatbox::report::json::write(staging, results)
        })?;
        hatbox::report::write_all(staging, &out.results, &out.artifacts)?;
        Ok(out)
    })
}
