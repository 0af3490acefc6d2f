//! Reports of a run: results.json, junit.xml, index.html and the PNG plots it shows, each
//! file written atomically, and the directory replaced as a whole when the run finishes
//! ([`swap`]): the report directory always holds one run's report, or none.

pub mod atomic;
#[warn(missing_docs)]
pub mod diff;
pub mod html;
pub mod json;
pub mod junit;
pub mod plots;
pub mod summary;
pub mod swap;

use crate::error::HatboxError;
use crate::results::Results;
use crate::suite::UnitArtifact;
use std::path::Path;

/// A plot as the page shows it: its file, or why it could not be drawn.
#[derive(Clone, Debug)]
pub struct PlotFile {
    /// The unit that made it; empty for run-wide plots.
    pub unit_id: String,
    pub file: String,
    pub caption: String,
    pub error: Option<String>,
}

/// Creates `dir` and removes temporary files an interrupted earlier write left there.
pub fn prepare_dir(dir: &Path) -> Result<(), HatboxError> {
    std::fs::create_dir_all(dir).map_err(|error| HatboxError::Io {
        file: dir.to_path_buf(),
        error,
    })?;
    atomic::remove_stale_temps(dir)
}

/// Writes every file of the report into `dir`: the PNGs (run-wide plots first), junit.xml,
/// index.html, and results.json last. A plot that cannot be drawn is named on the page with
/// the reason instead of failing the report.
pub fn write_all(
    dir: &Path,
    results: &Results,
    artifacts: &[UnitArtifact],
) -> Result<Vec<PlotFile>, HatboxError> {
    prepare_dir(dir)?;
    let summary = summary::plots(results);
    let mut files = Vec::new();
    for a in summary.iter().chain(artifacts) {
        let error = match plots::render(&a.artifact.plot) {
            Ok(png) => {
                atomic::write_atomic(&dir.join(&a.file), &png)?;
                None
            }
            Err(e) => Some(e.to_string()),
        };
        files.push(PlotFile {
            unit_id: a.unit_id.clone(),
            file: a.file.clone(),
            caption: a.artifact.caption.clone(),
            error,
        });
    }
    junit::write(dir, results)?;
    html::write(dir, results, &files, artifacts)?;
    json::write(dir, results)?;
    Ok(files)
}

/// `reports/<suite name>`, the default output directory.
pub fn default_out_dir(suite: &crate::suite::Suite) -> std::path::PathBuf {
    Path::new("reports").join(&suite.name)
}

/// Runs `plan` and writes its report into `dir`, by the protocol of [`swap`]: everything goes
/// to a sibling staging directory `.NAME.staging-PID` (results.json rewritten after every
/// unit, marked incomplete, then the PNGs, junit.xml, index.html and the final results.json),
/// which replaces `dir` only when the run has finished. An interrupted run leaves `dir` as it
/// was; its error names the staging results.json that keeps the finished units.
pub fn execute(
    plan: &crate::suite::Plan,
    kinds: &[&dyn crate::suite::CheckKind],
    dir: &Path,
    progress: &dyn crate::suite::progress_sink::ProgressSink,
) -> Result<crate::suite::RunOutput, HatboxError> {
    let staged = swap::Staged::prepare(dir)?;
    let staging = staged.staging().to_path_buf();
    let run = (|| {
        let out = crate::suite::run_plan(plan, kinds, progress, &mut |results, _| {
            json::write(&staging, results)
        })?;
        write_all(&staging, &out.results, &out.artifacts)?;
        Ok(out)
    })();
    match run {
        Ok(out) => {
            staged.commit()?;
            Ok(out)
        }
        Err(e) => Err(staged.abandon(e)),
    }
}
