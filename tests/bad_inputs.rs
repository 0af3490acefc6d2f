//! The bad-input corpus (issue 10): every case of `tests/bad_inputs/cases.toml` runs the
//! release binary on one bad input and checks its exit code and a fragment of its message.
//! Whatever a case expects, a panic (exit 101), a death by a signal it does not allow (an
//! abort on memory, SIGKILL), or a hang (past its timeout) is a failure. Every mismatch is
//! reported at once.
//!
//! Each case runs under `bash -c` with its own temporary directory as the working directory
//! and an address-space limit (`ulimit -v`, default 2 GiB), so a reader that allocates what
//! a header claims aborts instead of taking the machine. `tests/bad_inputs/gen.py` writes the
//! files and the manifest.
//!
//! `BAD_INPUTS_FILTER=substring` runs only the cases whose name contains it;
//! `BAD_INPUTS_REPORT=path` writes every failure, with its stderr head, to that file.

use serde::Deserialize;
use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::Read;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Cases the corpus must hold (issue 10, "Done when").
const MIN_CASES: usize = 300;
const DEFAULT_TIMEOUT_S: u64 = 20;
const DEFAULT_MEM_MIB: u64 = 2048;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    case: Vec<Case>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    group: String,
    /// argv after `hatbox`; `{files}` and `{tmp}` are substituted.
    args: Vec<String>,
    /// Allowed exit codes; 128 + n stands for death by signal n (141: SIGPIPE).
    exit: Vec<i32>,
    /// Each must appear in stderr or stdout (ASCII case-insensitive).
    #[serde(default)]
    fragments: Vec<String>,
    /// At least one must appear, when given.
    #[serde(default)]
    any_of: Vec<String>,
    /// A file to feed as standard input.
    #[serde(default)]
    stdin: Option<String>,
    /// A shell pipeline whose output is standard input.
    #[serde(default)]
    stdin_cmd: Option<String>,
    /// `devfull` (stdout is /dev/full) or `closed-pipe` (stdout is a pipe with no reader).
    #[serde(default)]
    stdout: Option<String>,
    /// `[target, name]`: symlinks made in the case's directory first.
    #[serde(default)]
    symlinks: Vec<[String; 2]>,
    /// A FIFO `name` in the case's directory, written from the file `from`.
    #[serde(default)]
    fifo: Option<Fifo>,
    #[serde(default)]
    timeout_s: Option<u64>,
    #[serde(default)]
    mem_mib: Option<u64>,
    #[serde(default)]
    #[allow(dead_code)]
    note: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Fifo {
    name: String,
    from: String,
}

struct Outcome {
    code: Option<i32>,
    timed_out: bool,
    stdout: String,
    stderr: String,
    seconds: f64,
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs")
}

fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn run_case(case: &Case, tmp: &Path) -> std::io::Result<Outcome> {
    let files = corpus_dir().join("files");
    let subst = |s: &str| {
        s.replace("{files}", &files.to_string_lossy())
            .replace("{tmp}", &tmp.to_string_lossy())
    };
    fs::create_dir_all(tmp)?;
    for [target, name] in &case.symlinks {
        std::os::unix::fs::symlink(subst(target), tmp.join(name))?;
    }
    let mem_kib = case.mem_mib.unwrap_or(DEFAULT_MEM_MIB) * 1024;
    let mut script = format!("ulimit -v {mem_kib} || exit 99\n");
    if let Some(f) = &case.fifo {
        let fifo = tmp.join(&f.name);
        script.push_str(&format!(
            "mkfifo {fifo} || exit 99\n{{ cat {src} > {fifo}; }} &\n",
            fifo = shell_quote(&fifo.to_string_lossy()),
            src = shell_quote(&subst(&f.from)),
        ));
    }
    let run = match &case.stdin_cmd {
        Some(src) => format!("{} | \"$@\"", subst(src)),
        None => "exec \"$@\"".to_string(),
    };
    match case.stdout.as_deref() {
        Some("closed-pipe") => {
            // The reader (`true`) is gone before hatbox writes: every write gets EPIPE.
            script.push_str(&format!(
                "{{ sleep 0.3; {run}; }} | true\nexit \"${{PIPESTATUS[0]}}\"\n"
            ));
        }
        Some("devfull") | None => script.push_str(&format!("{run}\n")),
        Some(other) => {
            return Err(std::io::Error::other(format!(
                "unknown stdout mode '{other}'"
            )))
        }
    }
    let out_path = tmp.join("stdout.txt");
    let err_path = tmp.join("stderr.txt");
    let mut cmd = Command::new("bash");
    cmd.arg("-c")
        .arg(&script)
        .arg("bash")
        .arg(env!("CARGO_BIN_EXE_hatbox"))
        .args(case.args.iter().map(|a| subst(a)))
        .current_dir(tmp)
        .env("NO_COLOR", "1")
        .stderr(File::create(&err_path)?)
        .process_group(0);
    match case.stdout.as_deref() {
        Some("devfull") => {
            cmd.stdout(fs::OpenOptions::new().write(true).open("/dev/full")?);
        }
        _ => {
            cmd.stdout(File::create(&out_path)?);
        }
    }
    match &case.stdin {
        Some(p) => {
            cmd.stdin(File::open(subst(p))?);
        }
        None => {
            cmd.stdin(Stdio::null());
        }
    }
    let start = Instant::now();
    let mut child = cmd.spawn()?;
    let timeout = Duration::from_secs(case.timeout_s.unwrap_or(DEFAULT_TIMEOUT_S));
    let (status, timed_out) = loop {
        if let Some(s) = child.try_wait()? {
            break (Some(s), false);
        }
        if start.elapsed() > timeout {
            // The whole process group: bash, hatbox and any feeding pipeline.
            kill_group(child.id());
            let _ = child.wait();
            break (None, true);
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    // A feeding pipeline or FIFO writer may outlive hatbox: end the group.
    kill_group(child.id());
    let code = status.map(|s| match (s.code(), s.signal()) {
        (Some(c), _) => c,
        (None, Some(sig)) => 128 + sig,
        (None, None) => -1,
    });
    let read = |p: &Path| -> String {
        let mut v = Vec::new();
        if let Ok(mut f) = File::open(p) {
            let _ = f.by_ref().take(1 << 20).read_to_end(&mut v);
        }
        String::from_utf8_lossy(&v).into_owned()
    };
    Ok(Outcome {
        code,
        timed_out,
        stdout: read(&out_path),
        stderr: read(&err_path),
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// SIGKILL to the process group `pgid` (the case's bash and everything it started), by
/// bash's builtin `kill`: procps-ng 4.0's `kill -KILL -N` can signal every process instead.
fn kill_group(pgid: u32) {
    if pgid > 1 {
        let _ = Command::new("bash")
            .arg("-c")
            .arg(format!("kill -KILL -- -{pgid} 2>/dev/null"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
    }
}

fn head(s: &str, n: usize) -> String {
    let t: String = s.chars().take(n).collect();
    let t = t.trim_end().replace('\n', "\n      | ");
    if s.chars().count() > n {
        format!("{t} ...")
    } else {
        t
    }
}

/// Why a case failed, or None.
fn judge(case: &Case, o: &Outcome) -> Option<String> {
    let mut why = Vec::new();
    match o.code {
        None if o.timed_out => why.push(format!("hang: no exit after {:.0} s", o.seconds)),
        None => why.push("no exit status".to_string()),
        Some(101) => why.push("panic (exit 101)".to_string()),
        Some(c) if c > 128 && !case.exit.contains(&c) => why.push(format!(
            "killed by signal {}{} (expected exit {:?})",
            c - 128,
            match c - 128 {
                6 => " (SIGABRT: an abort, e.g. memory allocation failed)",
                9 => " (SIGKILL)",
                11 => " (SIGSEGV)",
                13 => " (SIGPIPE)",
                _ => "",
            },
            case.exit
        )),
        Some(c) if !case.exit.contains(&c) => {
            why.push(format!("exit {c}, expected {:?}", case.exit))
        }
        Some(_) => {}
    }
    let text = format!("{}\n{}", o.stderr, o.stdout).to_ascii_lowercase();
    let missing: Vec<&str> = case
        .fragments
        .iter()
        .filter(|f| !text.contains(&f.to_ascii_lowercase()))
        .map(String::as_str)
        .collect();
    if !missing.is_empty() {
        why.push(format!("message lacks {missing:?}"));
    }
    if !case.any_of.is_empty()
        && !case
            .any_of
            .iter()
            .any(|f| text.contains(&f.to_ascii_lowercase()))
    {
        why.push(format!("message has none of {:?}", case.any_of));
    }
    if why.is_empty() {
        None
    } else {
        Some(why.join("; "))
    }
}

#[test]
fn bad_inputs_are_refused_cleanly() {
    let dir = corpus_dir();
    let text = fs::read_to_string(dir.join("cases.toml")).expect("tests/bad_inputs/cases.toml");
    let manifest: Manifest = toml::from_str(&text).expect("cases.toml parses");
    let mut names = std::collections::BTreeSet::new();
    for c in &manifest.case {
        assert!(names.insert(&c.name), "case name {} is used twice", c.name);
        assert!(!c.exit.is_empty(), "case {} allows no exit code", c.name);
    }
    let filter = std::env::var("BAD_INPUTS_FILTER").ok();
    if filter.is_none() {
        assert!(
            manifest.case.len() >= MIN_CASES,
            "the corpus holds {} cases, fewer than {MIN_CASES}",
            manifest.case.len()
        );
    }
    let cases: Vec<&Case> = manifest
        .case
        .iter()
        .filter(|c| filter.as_ref().is_none_or(|f| c.name.contains(f.as_str())))
        .collect();
    let root = std::env::temp_dir().join(format!("hatbox-bad-inputs-{}", std::process::id()));
    let _ = fs::remove_dir_all(&root);
    fs::create_dir_all(&root).unwrap();
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .clamp(2, 4);
    let next = AtomicUsize::new(0);
    let failures: Mutex<Vec<(String, String, String)>> = Mutex::new(Vec::new());
    let started = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(i) else { break };
                let tmp = root.join(&case.name);
                let verdict = match run_case(case, &tmp) {
                    Ok(o) => judge(case, &o).map(|w| {
                        let msg = if o.stderr.trim().is_empty() {
                            format!("(stdout) {}", head(&o.stdout, 400))
                        } else {
                            head(&o.stderr, 400)
                        };
                        (w, msg)
                    }),
                    Err(e) => Some((format!("could not run the case: {e}"), String::new())),
                };
                if let Some((why, msg)) = verdict {
                    failures.lock().unwrap().push((
                        format!("{} [{}]", case.name, case.group),
                        why,
                        msg,
                    ));
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap();
    failures.sort();
    let mut by_group: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for c in &cases {
        let e = by_group.entry(c.group.as_str()).or_default();
        e.0 += 1;
        if failures
            .iter()
            .any(|(n, _, _)| n == &format!("{} [{}]", c.name, c.group))
        {
            e.1 += 1;
        }
    }
    let mut report = String::new();
    for (name, why, msg) in &failures {
        report.push_str(&format!("{name}: {why}\n      | {msg}\n"));
    }
    let summary: Vec<String> = by_group
        .iter()
        .map(|(g, (n, f))| format!("{g} {}/{n}", n - f))
        .collect();
    let line = format!(
        "{} of {} cases handled right in {:.1} s (passed/total by group: {})",
        cases.len() - failures.len(),
        cases.len(),
        started.elapsed().as_secs_f64(),
        summary.join(", ")
    );
    if let Ok(p) = std::env::var("BAD_INPUTS_REPORT") {
        fs::write(&p, format!("{line}\n\n{report}")).unwrap();
    }
    if failures.is_empty() {
        let _ = fs::remove_dir_all(&root);
    }
    eprintln!("{line}");
    assert!(
        failures.is_empty(),
        "{} bad inputs were not handled right:\n{report}\n{line}",
        failures.len()
    );
}
