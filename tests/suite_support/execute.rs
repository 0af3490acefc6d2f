//! What `hatbox run` does with a plan, through the library: run it, rewriting results.json in
//! the staging directory after every unit, then write the report and swap it into `dir`
//! (`hatbox::report::write_staged`). The command's own copy is `execute` in src/cli/run.rs.

use hatbox::error::HatboxError;
use hatbox::suite::{CheckKind, Plan, RunOutput};
use std::path::Path;

/// Runs `plan` with `kinds` and writes its report into `dir`, silently.
pub fn execute(
    plan: &Plan,
    kinds: &[&dyn CheckKind],
    dir: &Path,
) -> Result<RunOutput, HatboxError> {
    hatbox::report::write_staged(dir, |staging| {
        let out = hatbox::suite::run_plan(plan, kinds, &hatbox::progress::Silent, &mut |r, _| {
            hatbox::report::json::write(staging, r)
        })?;
        hatbox::report::write_all(staging, &out.results, &out.artifacts)?;
        Ok(out)
    })
}
