//! results.json (schema `hatbox.results/1`, DESIGN.md): the [`Results`] model, pretty-printed.

use crate::atomic_file::write_atomic;
use crate::error::HatboxError;
use crate::results::Results;
use std::path::Path;

/// The file's name in the report directory.
pub const FILE: &str = "results.json";

/// The results as results.json holds them: pretty-printed JSON and a final newline.
pub fn to_string(results: &Results) -> Result<String, HatboxError> {
    let mut s = serde_json::to_string_pretty(results)
        .map_err(|e| HatboxError::Invalid(format!("cannot serialize results: {e}")))?;
    s.push('\n');
    Ok(s)
}

/// Writes `dir/results.json` atomically.
pub fn write(dir: &Path, results: &Results) -> Result<(), HatboxError> {
    write_atomic(&dir.join(FILE), to_string(results)?.as_bytes())
}
