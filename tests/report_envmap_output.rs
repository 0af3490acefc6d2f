//! Issue 10, item 7: `hatbox envmap convert` and `envmap preview` never lose output silently.
//! A write that fails (a full device, a full file system, a directory that does not exist)
//! exits 2 with a message naming the file and the OS error, prints no "wrote", and leaves no
//! partial file: the target is absent, or the earlier file as it was, and no temporary file.
//!
//! The full-file-system cases mount a 64 KiB tmpfs, which needs root (or CAP_SYS_ADMIN);
//! without it they are skipped with a notice on stderr.

use hatbox::envmap::{io, Parametrization, Scene};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hatbox(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .output()
        .expect("the hatbox binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-report-out-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A small lat-long map in `dir`.
fn input(dir: &Path) -> PathBuf {
    let src = Scene::gradient_sky()
        .to_map(Parametrization::LatLong, 64, 32)
        .unwrap();
    let p = dir.join("sky.exr");
    io::save(&src, &p).unwrap();
    p
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A 64 KiB tmpfs at `dir`, unmounted on drop; `None` (with a notice) where mounting is not
/// allowed.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(dir: &Path) -> Option<Tmpfs> {
        std::fs::create_dir_all(dir).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs", s(dir)])
            .output()
            .is_ok_and(|o| o.status.success());
        if !ok {
            eprintln!("notice: cannot mount a tmpfs at {} (needs root); the full-file-system case is skipped", dir.display());
            return None;
        }
        Some(Tmpfs(dir.to_path_buf()))
    }

    /// Fills the file system to the last byte, leaving `keep` bytes free.
    fn fill(&self, keep: usize) {
        use std::io::Write;
        let mut f = std::fs::File::create(self.0.join("filler")).unwrap();
        let block = vec![0u8; 1024];
        while f.write_all(&block).is_ok() {}
        drop(f);
        let len = std::fs::metadata(self.0.join("filler")).unwrap().len();
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(self.0.join("filler"))
            .unwrap();
        f.set_len(len.saturating_sub(keep as u64)).unwrap();
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).output();
    }
}

#[test]
fn preview_to_a_full_device_exits_2_naming_it() {
    if !Path::new("/dev/full").exists() {
        eprintln!("notice: no /dev/full; skipped");
        return;
    }
    let dir = temp_dir("devfull");
    let src = input(&dir);
    let o = hatbox(&["envmap", "preview", s(&src), "/dev/full"]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "stdout {out}\nstderr {err}");
    assert!(err.contains("/dev/full"), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(!out.contains("wrote"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn output_into_a_missing_directory_exits_2_naming_the_file() {
    let dir = temp_dir("missing");
    let src = input(&dir);
    let target = dir.join("no-such-dir").join("out.png");
    let o = hatbox(&["envmap", "preview", s(&src), s(&target)]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "stdout {out}\nstderr {err}");
    assert!(err.contains("no-such-dir/out.png"), "{err}");
    assert!(!out.contains("wrote"), "{out}");
    let target = dir.join("no-such-dir").join("out.exr");
    let o = hatbox(&["envmap", "convert", s(&src), s(&target), "--to", "lat-long"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("no-such-dir/out.exr"));
    assert!(text(&o.stdout).is_empty(), "{}", text(&o.stdout));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_large_exr_on_a_full_file_system_leaves_no_truncated_file() {
    let dir = temp_dir("enospc-exr");
    let src = input(&dir);
    let mnt = dir.join("mnt");
    let Some(fs) = Tmpfs::mount(&mnt) else {
        return;
    };
    // 512x256 f32 RGB is 1.5 MB, far more than the 64 KiB the file system holds.
    let target = mnt.join("big.exr");
    let o = hatbox(&[
        "envmap",
        "convert",
        s(&src),
        s(&target),
        "--to",
        "equal-area-cylindrical",
        "--size",
        "512x256",
    ]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "stdout {out}\nstderr {err}");
    assert!(err.contains("big.exr"), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(names(&mnt).is_empty(), "left behind: {:?}", names(&mnt));

    // The same into a file that exists: it stays as it was.
    std::fs::write(&target, b"the earlier file").unwrap();
    let o = hatbox(&[
        "envmap",
        "convert",
        s(&src),
        s(&target),
        "--to",
        "lat-long",
        "--size",
        "512x256",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert_eq!(std::fs::read(&target).unwrap(), b"the earlier file");
    assert_eq!(names(&mnt), ["big.exr"]);
    drop(fs);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_preview_on_a_full_file_system_prints_no_wrote_and_keeps_the_old_file() {
    let dir = temp_dir("enospc-png");
    let src = input(&dir);
    let mnt = dir.join("mnt");
    let Some(fs) = Tmpfs::mount(&mnt) else {
        return;
    };
    let target = mnt.join("sky.png");
    std::fs::write(&target, b"the earlier preview").unwrap();
    fs.fill(0);
    let o = hatbox(&["envmap", "preview", s(&src), s(&target)]);
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    assert_eq!(o.status.code(), Some(2), "stdout {out}\nstderr {err}");
    assert!(err.contains("sky.png"), "{err}");
    assert!(err.contains("No space left on device"), "{err}");
    assert!(!out.contains("wrote"), "{out}");
    assert_eq!(std::fs::read(&target).unwrap(), b"the earlier preview");
    assert_eq!(names(&mnt), ["filler", "sky.png"]);

    // With room, the same command writes the preview and says so.
    std::fs::remove_file(mnt.join("filler")).unwrap();
    let o = hatbox(&["envmap", "preview", s(&src), s(&target)]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("wrote"));
    assert_eq!(image::open(&target).unwrap().width(), 64);
    assert_eq!(names(&mnt), ["sky.png"]);
    drop(fs);
    std::fs::remove_dir_all(&dir).unwrap();
}
