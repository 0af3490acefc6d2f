//! Atomic file writes: the bytes go to a temporary file in the same directory, are synced to
//! disk, and the file is renamed over the target (rename is atomic within a file system on
//! POSIX), then the directory is synced. A reader sees the old file or the new one, never
//! half of one; a run killed mid-write leaves at most a `.NAME.tmp-PID-N` file, which the
//! next run removes ([`remove_stale_temps`]). Every error (a full disk, a directory that does
//! not exist or cannot be written, a failed flush) is returned naming the target, and the
//! temporary file is removed: a failed write leaves the target as it was (absent, or the old
//! file) and no temporary file.
//!
//! A target that exists and is not a regular file (a device such as `/dev/null` or
//! `/dev/full`, a FIFO) cannot be replaced by rename without destroying it, so it is written
//! in place, and its write errors are returned all the same. A symbolic link is followed: the
//! file it points to is replaced, the link is kept.

use crate::error::HatboxError;
use std::fs::{self, File};
use std::io::{BufWriter, Cursor, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

const TMP_MARK: &str = ".tmp-";

fn io(file: &Path) -> impl FnOnce(std::io::Error) -> HatboxError + '_ {
    move |error| HatboxError::Io {
        file: file.to_path_buf(),
        error,
    }
}

/// [`Write`] and [`Seek`] together, to be used as one trait object.
trait WriteSeek: Write + Seek {}
impl<T: Write + Seek> WriteSeek for T {}

/// What an encoder writes into: [`Write`] and [`Seek`] (image encoders such as OpenEXR's
/// seek back to fill in offset tables); the temporary file, or a buffer in memory.
pub struct Sink<'a>(&'a mut dyn WriteSeek);

impl Write for Sink<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.0.write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush()
    }
}

impl Seek for Sink<'_> {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.0.seek(pos)
    }
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), HatboxError> {
    write_atomic_with(path, |w| w.write_all(bytes).map_err(io(path)))
}

/// Writes what `encode` writes to `path` atomically: `encode` streams into a buffered
/// temporary file (an error it returns, or one of the final flush and sync, removes the
/// temporary file and is returned), which is then renamed over `path`. Errors of the writer
/// that `encode` sees should be returned as they are ([`HatboxError::Io`] naming `path`).
pub fn write_atomic_with(
    path: &Path,
    encode: impl FnOnce(&mut Sink<'_>) -> Result<(), HatboxError>,
) -> Result<(), HatboxError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut target = path.to_path_buf();
    if let Ok(meta) = fs::metadata(path) {
        if meta.is_dir() {
            return Err(HatboxError::Io {
                file: path.to_path_buf(),
                error: std::io::Error::other("is a directory, expected a file to write"),
            });
        }
        if !meta.is_file() {
            return write_in_place(path, encode);
        }
        if fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
            target = fs::canonicalize(path).map_err(io(path))?;
        }
    }
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .ok_or_else(|| HatboxError::Invalid(format!("{} is not a file name", path.display())))?
        .to_string_lossy()
        .into_owned();
    let tmp = dir.join(format!(
        ".{name}{TMP_MARK}{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let file = File::create(&tmp).map_err(io(path))?;
    let result = (|| {
        let mut w = BufWriter::new(file);
        encode(&mut Sink(&mut w))?;
        let f = w.into_inner().map_err(|e| HatboxError::Io {
            file: path.to_path_buf(),
            error: e.into_error(),
        })?;
        f.sync_all().map_err(io(path))?;
        drop(f);
        fs::rename(&tmp, &target).map_err(io(path))?;
        // Makes the rename itself durable; not every platform can open a directory.
        sync_dir(&dir);
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A device or FIFO: encoded in memory (it may not seek), then written and flushed.
fn write_in_place(
    path: &Path,
    encode: impl FnOnce(&mut Sink<'_>) -> Result<(), HatboxError>,
) -> Result<(), HatboxError> {
    let mut buf = Cursor::new(Vec::new());
    encode(&mut Sink(&mut buf))?;
    let mut f = fs::OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(io(path))?;
    f.write_all(buf.get_ref()).map_err(io(path))?;
    f.flush().map_err(io(path))
}

/// Syncs a directory's entries to disk, where the platform can open a directory.
pub fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Removes temporary files an interrupted earlier write left in `dir`.
pub fn remove_stale_temps(dir: &Path) -> Result<(), HatboxError> {
    for entry in fs::read_dir(dir).map_err(io(dir))? {
        let entry = entry.map_err(io(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.contains(TMP_MARK) {
            let _ = fs::remove_file(entry.path());
        }
    }
    Ok(())
}

/// Whether a file name is one of this module's temporary files.
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(TMP_MARK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_file_and_leaves_no_temp() {
        let dir = std::env::temp_dir().join(format!("hatbox-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        fs::write(dir.join(".a.json.tmp-1-1"), b"stale").unwrap();
        remove_stale_temps(&dir).unwrap();
        let names: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["a.json".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failing_encoder_leaves_neither_target_nor_temp() {
        let dir = std::env::temp_dir().join(format!("hatbox-atomic-fail-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join("out.exr");
        let e = write_atomic_with(&p, |w| {
            w.write_all(&[7u8; 100_000]).map_err(io(&p))?;
            Err(HatboxError::Io {
                file: p.clone(),
                error: std::io::Error::from_raw_os_error(28), // ENOSPC
            })
        })
        .unwrap_err();
        assert!(e.to_string().contains("out.exr"), "{e}");
        assert!(names(&dir).is_empty(), "{:?}", names(&dir));

        // An existing file stays as it was.
        write_atomic(&p, b"old").unwrap();
        let _ = write_atomic_with(&p, |_| Err(HatboxError::Invalid("encoder failed".into())))
            .unwrap_err();
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(names(&dir), ["out.exr"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_file() {
        let p = std::env::temp_dir()
            .join(format!("hatbox-atomic-none-{}", std::process::id()))
            .join("sub/x.png");
        let e = write_atomic(&p, b"x").unwrap_err().to_string();
        assert!(e.contains("sub/x.png"), "{e}");
        assert!(!p.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_full_device_is_an_error_and_is_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let full = Path::new("/dev/full");
        if !fs::metadata(full).is_ok_and(|m| m.file_type().is_char_device()) {
            eprintln!("notice: no /dev/full character device; skipped");
            return;
        }
        let e = write_atomic(full, &[1u8; 65536]).unwrap_err().to_string();
        assert!(e.contains("/dev/full"), "{e}");
        assert!(fs::metadata(full).unwrap().file_type().is_char_device());
        // /dev/null takes the bytes in place.
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        assert!(fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device());
    }
}
