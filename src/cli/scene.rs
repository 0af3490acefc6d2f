//! `hatbox scene FILE [--dry-run] [--json] [--out DIR] [--scale F] [--emit-suite OUT.toml]`:
//! reads a pbrt-v4 (`.pbrt`) or Mitsuba 3 (`.xml`) scene, plans the checks of exactly the
//! samplers it uses at its parameters ([`hatbox::scene`]), and runs them as the suite
//! `hatbox run` would run (same report, JSON and exit codes).

use super::stdout::{say, say_raw};
use super::Outcome;
use anyhow::Context;
use clap::Args;
use hatbox::results::Verdict;
use hatbox::scene::emit;
use hatbox::suite::{CheckKind, PlanOptions};
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// The scene: a pbrt-v4 file (.pbrt) or a Mitsuba 3 file (.xml).
    pub scene: PathBuf,
    /// Prints the plan (checks with the scene lines that need them, what is not tested, and
    /// the suite's units) and runs nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Prints the plan as JSON: {"checks": [{"kind", "family", "params", "source"}, ...],
    /// "not_tested": [...]}; after a run, with the verdict and the report's directory.
    #[arg(long)]
    pub json: bool,
    /// Where the report goes; default reports/scene-<file stem>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Multiplies every sample budget (each stays at least 1).
    #[arg(long, value_parser = super::positive_arg)]
    pub scale: Option<f64>,
    /// Overrides the seed (1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads; default: one per core.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Also writes the plan as a suite file, for `hatbox run` (and for editing).
    #[arg(long, value_name = "OUT.toml")]
    pub emit_suite: Option<PathBuf>,
}

/// Plans the scene and runs it with the given check kinds.
pub fn run(args: &SceneArgs, kinds: &[&dyn CheckKind]) -> anyhow::Result<Outcome> {
    let facts = hatbox::scene::load(&args.scene)?;
    let plan = hatbox::scene::plan::plan(&facts);
    let toml = emit::suite_toml(&plan);
    if let Some(out) = &args.emit_suite {
        hatbox::atomic_file::write_atomic(out, toml.as_bytes())?;
        eprintln!("hatbox: wrote {}", out.display());
    }
    let mut json = emit::plan_json(&plan);
    if plan.checks.is_empty() {
        // A suite with no check is refused (it would pass on no evidence): nothing is run, and
        // a run is not a pass.
        if args.json {
            say!("{}", serde_json::to_string_pretty(&json)?);
        } else {
            say_raw!("{}", emit::plan_text(&plan));
            say!("nothing to test: the scene uses none of the samplers hatbox checks");
        }
        return Ok(if args.dry_run {
            Outcome::Pass
        } else {
            Outcome::Fail
        });
    }
    let virtual_file =
        Path::new(&format!("{} (planned suite)", args.scene.display())).to_path_buf();
    let suite = hatbox::suite::parse_str(&toml, &virtual_file)
        .context("the suite planned from the scene is refused (use --emit-suite to see it)")?;
    let suite_plan = hatbox::suite::plan(
        &suite,
        &PlanOptions {
            seed: args.seed,
            scale: args.scale,
            only: None,
            threads: args.threads,
        },
    )?;
    if args.dry_run {
        if args.json {
            say!("{}", serde_json::to_string_pretty(&json)?);
        } else {
            say_raw!("{}\n{}", emit::plan_text(&plan), suite_plan.render());
        }
        return Ok(Outcome::Pass);
    }
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| super::run::default_out_dir(&suite));
    if !args.json {
        say_raw!("{}", emit::plan_text(&plan));
    }
    let progress = hatbox::progress::for_stderr();
    let out = super::run::execute(&suite_plan, kinds, &dir, progress.as_ref())
        .with_context(|| format!("running scene {}", args.scene.display()))?;
    let report = dir.join(hatbox::report::html::FILE);
    if args.json {
        json["verdict"] = serde_json::to_value(out.results.verdict)?;
        json["report"] = serde_json::json!(report.display().to_string());
        say!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        say!(
            "{}; report in {}",
            hatbox::progress::verdict_line(&out.results),
            report.display()
        );
    }
    Ok(match out.results.verdict {
        Verdict::Pass => Outcome::Pass,
        Verdict::Fail | Verdict::Inconclusive | Verdict::Incomplete => Outcome::Fail,
    })
}
