//! A report directory replaced as a whole: a run writes its whole report (the results.json it
//! rewrites after every unit, then the PNGs, junit.xml, index.html and the final
//! results.json) into a fresh sibling staging directory, and only a finished report is
//! swapped in. So the set results.json + junit.xml + index.html + PNGs in `DIR` is always one
//! run's (the same `run_id` in all three files), or absent.
//!
//! The protocol, for `DIR = PARENT/NAME` and this process's id `PID`:
//!
//! 1. **Start** ([`Staged::prepare`]). Create `PARENT`. Recover from a killed earlier run:
//!    directories `PARENT/.NAME.old-P` and `PARENT/.NAME.staging-P` whose process `P` is no
//!    longer running (on Linux, no `/proc/P`; without `/proc`, untouched for 24 hours; `P`
//!    equal to this process counts as finished, so concurrent runs into one `DIR` from one
//!    process are not supported). If `DIR` is missing and such an `.old-` directory exists, a
//!    run was killed between the two renames of step 3: the newest `.old-` directory (the last
//!    complete report) is renamed back to `DIR`. The other `.old-` and the `.staging-`
//!    directories (the partial results of interrupted runs) are then removed. `DIR`, if it
//!    exists, must be an earlier report (a results.json of this schema, and only
//!    results.json, junit.xml, index.html, PNGs and temporary files of [`crate::atomic_file`]) or
//!    empty, and on the same file system as `PARENT`: anything else is refused before the run
//!    starts, because step 3 replaces `DIR` as a whole. Then `PARENT/.NAME.staging-PID` is
//!    created empty.
//! 2. **Run.** Everything is written into the staging directory, each file atomically. An
//!    interrupted run (an error, exit 2, or a kill) leaves `DIR` as it was; its finished
//!    units' results stay in `PARENT/.NAME.staging-PID/results.json`, with verdict
//!    `incomplete` (the error message names that file), until the next run into `DIR` starts.
//! 3. **Swap** ([`Staged::commit`]), once the final results.json is written. `DIR` is
//!    checked again as in step 1, renamed to `PARENT/.NAME.old-PID` (if it exists), the
//!    staging directory is renamed to `DIR`, `PARENT` is synced, and the old directory is
//!    removed. If the second rename fails, the first is undone.
//!
//! The window: the two renames of step 3 are not one atomic step. Between them `DIR` does not
//! exist; the previous report is whole in `.NAME.old-PID`, the new one whole in
//! `.NAME.staging-PID`. A reader in that window sees no report, never a mixed one; a kill in
//! that window is repaired by the next run's step 1, which restores the previous report (the
//! new one is dropped with the staging directory). A kill after the second rename leaves the
//! new report in `DIR` and a stale `.old-` directory that the next run removes. Two processes
//! running into one `DIR` at once: the last to swap wins, or one fails cleanly at its swap
//! (exit 2, its report left in its staging directory); neither leaves a mixed report.

use super::{html, json, junit};
use crate::atomic_file as atomic;
use crate::error::HatboxError;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

const STAGING_MARK: &str = ".staging-";
const OLD_MARK: &str = ".old-";

fn io(file: &Path) -> impl FnOnce(std::io::Error) -> HatboxError + '_ {
    move |error| HatboxError::Io {
        file: file.to_path_buf(),
        error,
    }
}

/// A report being written into a staging directory, to be swapped into its directory.
#[derive(Debug)]
pub struct Staged {
    dir: PathBuf,
    parent: PathBuf,
    name: String,
    staging: PathBuf,
    existed: bool,
}

/// `.NAME.staging-PID` or `.NAME.old-PID`.
fn marked(name: &str, mark: &str, pid: u32) -> String {
    format!(".{name}{mark}{pid}")
}

/// The process id in a `.NAME<mark>PID` entry of `PARENT`, if `entry` is one.
fn pid_of(entry: &str, name: &str, mark: &str) -> Option<u32> {
    let rest = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix(mark)?;
    if rest.is_empty() || !rest.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    rest.parse().ok()
}

/// Whether the run that made `path` (process `pid`) has finished, so that what it left can
/// be recovered or removed.
fn finished(pid: u32, path: &Path) -> bool {
    if pid == std::process::id() {
        return true;
    }
    if Path::new("/proc/self").exists() {
        return !Path::new("/proc").join(pid.to_string()).exists();
    }
    fs::metadata(path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| SystemTime::now().duration_since(t).ok())
        .is_some_and(|age| age > Duration::from_secs(24 * 3600))
}

/// Whether a file of a report directory is one hatbox writes there.
fn is_report_file(name: &str) -> bool {
    matches!(name, json::FILE | junit::FILE | html::FILE)
        || (name.ends_with(".png") && name.len() > 4)
        || atomic::is_temp_name(name)
}

/// `dir` with a last component naming it and a parent: a symbolic link is followed (its
/// target is replaced, the link kept), `.` and `..` are resolved.
fn resolve(dir: &Path) -> Result<(PathBuf, PathBuf, String), HatboxError> {
    let mut d = dir.to_path_buf();
    let is_link = fs::symlink_metadata(&d).is_ok_and(|m| m.file_type().is_symlink());
    if is_link || d.file_name().is_none() {
        d = fs::canonicalize(&d).map_err(io(dir))?;
    }
    let name = d
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| {
            HatboxError::Invalid(format!(
                "{}: a report directory needs a name and a parent directory",
                dir.display()
            ))
        })?;
    let parent = match d.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((d, parent, name))
}

/// Whether `dir` exists; an error unless it is absent, empty or an earlier report on the file
/// system of `parent`.
fn check_replaceable(dir: &Path, parent: &Path) -> Result<bool, HatboxError> {
    let meta = match fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(io(dir)(e)),
    };
    if !meta.is_dir() {
        return Err(HatboxError::input(
            dir,
            "report directory",
            "exists and is not a directory",
        ));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let parent_dev = fs::metadata(parent).map_err(io(parent))?.dev();
        if meta.dev() != parent_dev {
            return Err(HatboxError::input(
                dir,
                "report directory",
                "is a mount point; a finished report replaces its directory by rename, so name a directory inside it",
            ));
        }
    }
    #[cfg(not(unix))]
    let _ = parent;
    let mut foreign = Vec::new();
    let mut any = false;
    let mut has_results = false;
    for entry in fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        any = true;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().map_err(io(dir))?.is_file();
        if is_file && is_report_file(&name) {
            if name == json::FILE {
                has_results = true;
            }
        } else {
            foreign.push(name);
        }
    }
    if !any {
        return Ok(true);
    }
    let ours = has_results && {
        let text = fs::read(dir.join(json::FILE)).unwrap_or_default();
        let head = String::from_utf8_lossy(&text[..text.len().min(4096)]).into_owned();
        head.contains("\"hatbox.results/")
    };
    if foreign.is_empty() && ours {
        return Ok(true);
    }
    foreign.sort();
    let what = if foreign.is_empty() {
        "no hatbox results.json".to_string()
    } else {
        let shown: Vec<String> = foreign.iter().take(3).map(|f| format!("'{f}'")).collect();
        let more = foreign.len().saturating_sub(3);
        format!(
            "{}{} that hatbox did not write",
            shown.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        )
    };
    Err(HatboxError::input(
        dir,
        "report directory",
        format!(
            "holds {what}; a finished report replaces its directory as a whole, so the output directory must be new, empty, or an earlier hatbox report"
        ),
    ))
}

/// Step 1 of the protocol, recovery: restores an old report a kill left between the renames,
/// removes what finished runs left.
fn recover(dir: &Path, parent: &Path, name: &str) -> Result<(), HatboxError> {
    let mut olds = Vec::new();
    let mut stagings = Vec::new();
    for entry in fs::read_dir(parent).map_err(io(parent))? {
        let entry = entry.map_err(io(parent))?;
        let entry_name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        if let Some(pid) = pid_of(&entry_name, name, OLD_MARK) {
            if finished(pid, &path) {
                olds.push(path);
            }
        } else if let Some(pid) = pid_of(&entry_name, name, STAGING_MARK) {
            if finished(pid, &path) {
                stagings.push(path);
            }
        }
    }
    let missing =
        matches!(fs::symlink_metadata(dir), Err(e) if e.kind() == std::io::ErrorKind::NotFound);
    if missing && !olds.is_empty() {
        let modified = |p: &PathBuf| {
            fs::metadata(p)
                .and_then(|m| m.modified())
                .unwrap_or(SystemTime::UNIX_EPOCH)
        };
        olds.sort_by_key(modified);
        let newest = olds.pop().expect("not empty");
        fs::rename(&newest, dir).map_err(|e| {
            HatboxError::Invalid(format!(
                "{}: cannot restore the report an interrupted run left in {}: {e}",
                dir.display(),
                newest.display()
            ))
        })?;
        atomic::sync_dir(parent);
    }
    for p in olds.iter().chain(&stagings) {
        let _ = fs::remove_dir_all(p);
    }
    Ok(())
}

impl Staged {
    /// Step 1 of the protocol: recovers what a killed run left, checks that `dir` may be
    /// replaced, and creates the empty staging directory.
    pub fn prepare(dir: &Path) -> Result<Staged, HatboxError> {
        let (dir, parent, name) = resolve(dir)?;
        fs::create_dir_all(&parent).map_err(io(&parent))?;
        recover(&dir, &parent, &name)?;
        let existed = check_replaceable(&dir, &parent)?;
        let staging = parent.join(marked(&name, STAGING_MARK, std::process::id()));
        if fs::symlink_metadata(&staging).is_ok() {
            fs::remove_dir_all(&staging).map_err(io(&staging))?;
        }
        fs::create_dir(&staging).map_err(io(&staging))?;
        Ok(Staged {
            dir,
            parent,
            name,
            staging,
            existed,
        })
    }

    /// Where the report is written until [`Staged::commit`].
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// Step 3 of the protocol: swaps the finished report in the staging directory into the
    /// report directory.
    pub fn commit(self) -> Result<(), HatboxError> {
        let kept = |what: &str| {
            format!(
                "{what}; {} was left as it was, and the finished report is in {}",
                self.dir.display(),
                self.staging.display()
            )
        };
        atomic::sync_dir(&self.staging);
        let exists = check_replaceable(&self.dir, &self.parent)
            .map_err(|e| HatboxError::Invalid(kept(&e.to_string())))?;
        let old = self
            .parent
            .join(marked(&self.name, OLD_MARK, std::process::id()));
        if exists {
            if fs::symlink_metadata(&old).is_ok() {
                let _ = fs::remove_dir_all(&old);
            }
            fs::rename(&self.dir, &old).map_err(|e| {
                HatboxError::Invalid(kept(&format!(
                    "{}: cannot move the earlier report aside to {}: {e}",
                    self.dir.display(),
                    old.display()
                )))
            })?;
        }
        if let Err(e) = fs::rename(&self.staging, &self.dir) {
            let undone = !exists || fs::rename(&old, &self.dir).is_ok();
            let message = format!(
                "{}: cannot move the finished report in from {}: {e}",
                self.dir.display(),
                self.staging.display()
            );
            return Err(HatboxError::Invalid(if undone {
                kept(&message)
            } else {
                format!(
                    "{message}; the earlier report is in {}, the finished one in {}",
                    old.display(),
                    self.staging.display()
                )
            }));
        }
        atomic::sync_dir(&self.parent);
        if exists {
            let _ = fs::remove_dir_all(&old);
        }
        Ok(())
    }

    /// An interrupted run: the error, with where the report directory and the partial results
    /// stand. An empty staging directory (no unit finished) is removed.
    pub fn abandon(self, error: HatboxError) -> HatboxError {
        let left = if self.existed {
            format!("{} was left as it was", self.dir.display())
        } else {
            format!("no report was written to {}", self.dir.display())
        };
        let partial = self.staging.join(json::FILE);
        let kept = if partial.is_file() {
            format!(
                "the finished units' results (verdict incomplete) are in {}",
                partial.display()
            )
        } else {
            let _ = fs::remove_dir_all(&self.staging);
            "no unit finished".to_string()
        };
        HatboxError::Invalid(format!("{error}; {left}; {kept}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pids_are_read_only_from_our_own_names() {
        assert_eq!(pid_of(".out.staging-123", "out", STAGING_MARK), Some(123));
        assert_eq!(pid_of(".out.old-7", "out", OLD_MARK), Some(7));
        assert_eq!(pid_of(".out.old-7x", "out", OLD_MARK), None);
        assert_eq!(pid_of(".out.old-", "out", OLD_MARK), None);
        assert_eq!(pid_of(".other.old-7", "out", OLD_MARK), None);
        assert_eq!(pid_of(".out.x.old-7", "out", OLD_MARK), None);
        assert_eq!(pid_of("out.old-7", "out", OLD_MARK), None);
    }

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hatbox-swap-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_directory_with_other_files_is_refused_and_kept() {
        let root = temp("foreign");
        let dir = root.join("out");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("notes.txt"), "mine").unwrap();
        let e = Staged::prepare(&dir).unwrap_err().to_string();
        assert!(e.contains("'notes.txt'") && e.contains("out"), "{e}");
        // PNGs alone are not a report either.
        fs::remove_file(dir.join("notes.txt")).unwrap();
        fs::write(dir.join("holiday.png"), "png").unwrap();
        let e = Staged::prepare(&dir).unwrap_err().to_string();
        assert!(e.contains("no hatbox results.json"), "{e}");
        assert!(dir.join("holiday.png").is_file());
        let names: Vec<_> = fs::read_dir(&root).unwrap().collect();
        assert_eq!(names.len(), 1, "no staging directory is left");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_kill_between_the_renames_is_repaired() {
        let root = temp("window");
        let dir = root.join("out");
        // The state a kill between the two renames leaves: no DIR, the old report aside,
        // the new one staged, both by a process that is gone.
        let dead = u32::MAX - 1;
        let old = root.join(marked("out", OLD_MARK, dead));
        let staging = root.join(marked("out", STAGING_MARK, dead));
        fs::create_dir_all(&old).unwrap();
        fs::create_dir_all(&staging).unwrap();
        fs::write(old.join(json::FILE), "{\"schema\": \"hatbox.results/1\"}").unwrap();
        fs::write(staging.join(json::FILE), "{}").unwrap();
        let staged = Staged::prepare(&dir).unwrap();
        assert!(staged.existed);
        assert_eq!(
            fs::read_to_string(dir.join(json::FILE)).unwrap(),
            "{\"schema\": \"hatbox.results/1\"}"
        );
        assert!(!old.exists() && !staging.exists());
        fs::write(
            staged.staging().join(json::FILE),
            "{\"schema\": \"hatbox.results/1\", \"new\": 1}",
        )
        .unwrap();
        let staging_now = staged.staging().to_path_buf();
        staged.commit().unwrap();
        assert!(fs::read_to_string(dir.join(json::FILE))
            .unwrap()
            .contains("new"));
        let mut names: Vec<String> = fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["out"]);
        assert!(!staging_now.exists());
        fs::remove_dir_all(&root).unwrap();
    }
}
