//! The commands. Each subcommand lives in its own file, takes its clap `Args` struct and
//! returns an [`Outcome`]; adding one is a variant in [`Command`] and an arm in [`run`].

mod stdout;

mod check;
mod check_reported;
mod compare;
mod diff;
mod envmap;
mod jacobian;
mod list;
mod power;
mod precision;
mod run;
mod scene;

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

/// What a command found: every gate held (exit 0), a gate failed (1), or the input or the
/// arguments were wrong (2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    Pass,
    Fail,
}

#[derive(Parser, Debug)]
#[command(
    name = "hatbox",
    version,
    about = "Puts sphere-direction samplers side by side and tells, with statistics and timings, whether each does what it claims.",
    long_about = None
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a suite: plan it, run its checks, write results.json, index.html, PNG plots and
    /// junit.xml (see suites/README.md).
    Run(run::RunArgs),
    /// Test directions made by any program (a file or standard input) against a target.
    Check(check::CheckArgs),
    /// Test whether two samplers (files or catalog samplers) draw the same distribution.
    Compare(compare::CompareArgs),
    /// Area elements by finite differences, exact texel solid angles, and map-based sampler
    /// pdfs against 1 / area element (CLAIMS.md C1, C2).
    Jacobian(jacobian::JacobianArgs),
    /// The maps, samplers and targets that exist.
    List(list::ListArgs),
    /// Precision sweep: every map and sampler in f32 and f64 at the extremes (poles, seam,
    /// 0, 1 - ulp, tiny cones) against an f64 reference.
    Precision(precision::PrecisionArgs),
    /// The samples-needed-to-reject table: smallest N = 2^k at which each test rejects each
    /// known defect.
    Power(power::PowerArgs),
    /// Environment-map files: convert between parametrizations (power preserved), preview.
    Envmap(envmap::EnvmapArgs),
    Diff(diff::DiffArgs),
    /// Test exactly the samplers a pbrt-v4 or Mitsuba 3 scene uses, at its parameters.
    Scene(scene::SceneArgs),
}

/// clap parser of a family-wise level: a number strictly between 0 and 1.
pub(crate) fn alpha_arg(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(a) if a > 0.0 && a < 1.0 => Ok(a),
        Ok(a) => Err(format!(
            "the level must lie strictly between 0 and 1, got {a}"
        )),
        Err(_) => Err(format!(
            "'{s}' is not a number (expected a level in (0, 1))"
        )),
    }
}

/// clap parser of a positive finite number (an exposure, a scale).
pub(crate) fn positive_arg(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        Ok(x) => Err(format!("expected a positive finite number, got {x}")),
        Err(_) => Err(format!(
            "'{s}' is not a number (expected a positive finite number)"
        )),
    }
}

/// Runs one parsed command.
fn run(command: Command) -> anyhow::Result<Outcome> {
    match command {
        Command::Jacobian(args) => jacobian::run(&args),
        Command::List(args) => list::run(&args),
        Command::Run(args) => {
            let kinds = hatbox::suite::kinds::all();
            let refs: Vec<&dyn hatbox::suite::CheckKind> =
                kinds.iter().map(|k| k.as_ref()).collect();
            run::run(&args, &refs)
        }
        Command::Scene(args) => {
            let kinds = hatbox::suite::kinds::all();
            let refs: Vec<&dyn hatbox::suite::CheckKind> =
                kinds.iter().map(|k| k.as_ref()).collect();
            scene::run(&args, &refs)
        }
        Command::Check(args) => check::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Precision(args) => precision::run(&args),
        Command::Power(args) => power::run(&args),
        Command::Envmap(args) => envmap::run(&args),
        Command::Diff(args) => diff::run(&args),
    }
}

pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return argument_error(e),
    };
    match run(cli.command) {
        Ok(Outcome::Pass) => ExitCode::SUCCESS,
        Ok(Outcome::Fail) => ExitCode::from(1),
        Err(e) => {
            eprintln!("hatbox: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// Prints clap's error (exit 2) or its help / version (exit 0). An unknown subcommand always
/// gets the nearest valid one named: clap only suggests names that are close (Jaro > 0.7),
/// so for anything else hatbox names the closest itself.
fn argument_error(e: clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if !e.use_stderr() {
        // --help and --version: a closed pipe is fine, a full disk is not (see stdout.rs).
        return match stdout::write(&e.render().to_string()) {
            Ok(()) => ExitCode::SUCCESS,
            Err(err) => {
                eprintln!("hatbox: error: {err:#}");
                ExitCode::from(2)
            }
        };
    }
    if e.kind() == ErrorKind::InvalidSubcommand {
        if let Some(ContextValue::String(given)) = e.get(ContextKind::InvalidSubcommand) {
            // The subcommands valid where the error happened: the top level, or a nested
            // command's (`hatbox envmap convrt`).
            let cmd = Cli::command();
            let parent = std::env::args()
                .skip(1)
                .take_while(|a| a != given)
                .filter(|a| !a.starts_with('-'))
                .fold(&cmd, |c, a| c.find_subcommand(&a).unwrap_or(c));
            let valid: Vec<&str> = parent
                .get_subcommands()
                .map(|s| s.get_name())
                .filter(|n| *n != "help")
                .collect();
            let nearest = closest_name(given, &valid);
            eprintln!(
                "error: unrecognized subcommand '{given}'; the nearest valid one is '{nearest}' (valid: {})",
                valid.join(", ")
            );
            let path: Vec<&str> = std::iter::once("hatbox")
                .chain((parent.get_name() != cmd.get_name()).then_some(parent.get_name()))
                .collect();
            eprintln!("\nFor more information, try '{} --help'.", path.join(" "));
            return ExitCode::from(2);
        }
    }
    let _ = e.print();
    ExitCode::from(2)
}

/// [`hatbox::error::nearest_name`] when it finds a plausible typo, otherwise the most similar
/// name however far (normalized Damerau-Levenshtein), so an error can always name one.
fn closest_name<'a>(given: &str, valid: &[&'a str]) -> &'a str {
    hatbox::error::nearest_name(given, valid).unwrap_or_else(|| {
        valid
            .iter()
            .copied()
            .max_by(|a, b| {
                let sa = strsim::normalized_damerau_levenshtein(given, a);
                let sb = strsim::normalized_damerau_levenshtein(given, b);
                sa.total_cmp(&sb)
            })
            .unwrap_or("help")
    })
}
