//! Reports of a run: results.json, junit.xml, index.html and the PNG plots it shows, each
//! file written atomically, and the directory replaced as a whole when the run finishes
//! ([`swap`]): the report directory always holds one run's report, or none.

pub mod diff;
pub mod html;
pub mod json;
pub mod junit;
pub(crate) mod plots;
pub mod summary;
pub mod swap;

use crate::atomic_file as atomic;
use crate::error::HatboxError;
use crate::results::Results;
use crate::results::UnitArtifact;
use std::path::Path;

/// A plot as the page shows it: its file, or why it could not be drawn.
#[derive(Clone, Debug)]
pub struct PlotFile {
    /// The unit that made it; empty for run-wide plots.
    pub unit_id: String,
    /// The PNG's file name in the report directory.
    pub file: String,
    /// The caption shown under it.
    pub caption: String,
    /// Why it could not be drawn, if it could not.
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
    let all: Vec<&UnitArtifact> = summary.iter().chain(artifacts).collect();
    let pngs = render_all(&all, results.run.as_ref().map_or(0, |r| r.threads))?;
    let mut files = Vec::new();
    for (a, png) in all.into_iter().zip(pngs) {
        let error = match png {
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

/// The PNG bytes of each plot (or why it could not be drawn), in order, drawn on `threads`
/// threads (0: one per core), as many as the run had: each plot is drawn on its own canvas,
/// so the bytes do not depend on the threads.
fn render_all(
    artifacts: &[&UnitArtifact],
    threads: usize,
) -> Result<Vec<Result<Vec<u8>, HatboxError>>, HatboxError> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| HatboxError::Invalid(format!("cannot start {threads} threads: {e}")))?;
    Ok(pool.install(|| {
        artifacts
            .par_iter()
            .map(|a| plots::render(&a.artifact.plot))
            .collect()
    }))
}

/// Writes a report into `dir` by the protocol of [`swap`]: `write` is given a sibling staging
/// directory `.NAME.staging-PID` and writes every file there (a run rewrites results.json after
/// every unit, marked incomplete, then writes [`write_all`]); the staging directory replaces
/// `dir` only when `write` returns `Ok`. When it fails, `dir` is left as it was, and the error
/// names the staging results.json that keeps what was written.
pub fn write_staged<T>(
    dir: &Path,
    write: impl FnOnce(&Path) -> Result<T, HatboxError>,
) -> Result<T, HatboxError> {
    let staged = swap::Staged::prepare(dir)?;
    match write(staged.staging()) {
        Ok(out) => {
            staged.commit()?;
            Ok(out)
        }
        Err(e) => Err(staged.abandon(e)),
    }
}
