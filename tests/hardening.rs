//! Issue-10 hardening: what a hostile or unlucky user can do to the command line and the
//! suite parser, each answered with the documented exit code and a message that names the
//! place, never a panic, a hang or a pass on no evidence.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

fn hatbox() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hatbox"))
}

/// A suite of `n` small unnamed checks.
fn many_checks(n: usize) -> String {
    let mut s = String::from("name = \"many\"\nseed = 1\n");
    for _ in 0..n {
        s.push_str("\n[[check]]\nkind = \"uniformity\"\nsamplers = [\"marsaglia\"]\ntests = [\"sobolev\"]\nsamples = 1000\n");
    }
    s
}

fn parse_seconds(src: &str) -> f64 {
    (0..3)
        .map(|_| {
            let t = Instant::now();
            let suite = hatbox::suite::parse_str(src, Path::new("many.toml")).unwrap();
            assert!(suite.checks.len() > 1);
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Parsing is linear in the number of checks: 4x the checks costs about 4x, where the
/// quadratic parser (each check's line found by a scan from the start) cost 16x. The bound 9
/// leaves room for a noisy machine and still separates the two.
#[test]
fn suite_parsing_is_linear() {
    let small = many_checks(2500);
    let large = many_checks(10000);
    let ratio = parse_seconds(&large) / parse_seconds(&small);
    assert!(ratio < 9.0, "4x the checks took {ratio:.1}x the time");
    let suite = hatbox::suite::parse_str(&large, Path::new("many.toml")).unwrap();
    assert_eq!(suite.checks[9999].id, "uniformity-10000");
}

/// The place of an error is the same whether found by the binary search or a scan.
#[test]
fn error_places_name_the_line_in_long_suites() {
    let mut src = many_checks(3000);
    src.push_str("\n[[check]]\nkind = \"uniformity\"\nsamplers = [\"marsaglai\"]\n");
    let e = hatbox::suite::parse_str(&src, Path::new("many.toml"))
        .err()
        .expect("a misspelt sampler is an error")
        .to_string();
    let line = src.lines().count();
    assert!(e.contains(&format!("line {line}, column 13")), "{e}");
}

/// A reader that closes the pipe early is not an error (exit 0 with the verdict's code, no
/// panic); a full disk is (exit 2, naming standard output).
#[test]
fn closed_and_full_standard_output() {
    let mut child = hatbox()
        .arg("list")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = hatbox().arg("list").stdout(full).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(
            e.contains("standard output") && e.contains("No space"),
            "{e}"
        );
    }
}
