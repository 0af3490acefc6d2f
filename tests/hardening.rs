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
    (0..5)
        .map(|_| {
            let t = Instant::now();
            let suite = hatbox::suite::parse_str(src, Path::new("many.toml")).unwrap();
            assert!(suite.checks.len() > 1);
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Parsing is linear in the number of checks: 4x the checks costs about 4x, where the
/// quadratic parser (each check's line found by a scan from the start) cost 16x. The fastest
/// of five runs of each, and the bound 10, leave room for a noisy machine (the other tests of
/// this file run beside it) and still separate the two.
#[test]
fn suite_parsing_is_linear() {
    let small = many_checks(2500);
    let large = many_checks(10000);
    let ratio = parse_seconds(&large) / parse_seconds(&small);
    assert!(ratio < 10.0, "4x the checks took {ratio:.1}x the time");
    let suite = hatbox::suite::parse_str(&large, Path::new("many.toml")).unwrap();
    assert_eq!(suite.checks[9999].id, "uniformity-10000");
}

/// The place of an error is the same whether found by the binary search or a scan.
#[test]
fn error_places_name_the_line_in_long_suites() {
    let mut src = many_checks(3000);
    src.push_str("\n[[check]]\nkind = \"uniformity\"\nsamplers = [\"marsaglai\"]\n");
    let e = hatbox::suite::parse_str(&src, Path::new("many.toml"))
        .expect_err("a misspelt sampler is an error")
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

/// Runs hatbox with `args`; (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = hatbox().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_file(name: &str, contents: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hatbox-hardening-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

/// A suite of one check after the given `[[check]]` body.
fn suite_with(name: &str, check: &str) -> std::path::PathBuf {
    temp_file(
        &format!("{name}.toml"),
        format!("name = \"{name}\"\n\n[[check]]\n{check}").as_bytes(),
    )
}

/// Every refusal happens at `--dry-run`, with the suite's line, before anything runs.
#[test]
fn the_planner_refuses_what_the_run_would() {
    let cases: [(&str, &str, &str); 6] = [
        (
            "theta-not-taken",
            "kind = \"uniformity\"\nsamplers = [\"marsaglia\"]\nparams = { theta_max = 0.5 }\n",
            "takes no theta_max",
        ),
        (
            "theta-tiny",
            "kind = \"uniformity\"\nsamplers = [\"cone-versine\"]\nparams = { theta_max = 1e-300 }\n",
            "got 1e-300",
        ),
        (
            "envmap-reject-octahedral",
            "kind = \"envmap\"\nscenes = [\"sun-and-sky\"]\nmaps = [\"equal-area-octahedral\"]\nexpect = \"reject\"\n",
            "no known envmap defect",
        ),
        (
            "timing-huge",
            "kind = \"timing\"\nsamplers = [\"marsaglia\"]\nsamples = 9007199254740992\n",
            "largest budget of a timing check",
        ),
        (
            "long-id",
            &format!("kind = \"jacobian\"\nid = \"{}\"\nmaps = [\"lat-long\"]\n", "a".repeat(300)),
            "at most 100",
        ),
        (
            "whole-sphere-axis",
            "kind = \"uniformity\"\nsamplers = [\"marsaglia\"]\nparams = { axis = [1, 0, 0] }\n",
            "takes no axis",
        ),
    ];
    for (name, check, fragment) in cases {
        let suite = suite_with(name, check);
        let (code, _, err) = run(&["run", suite.to_str().unwrap(), "--dry-run"]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(fragment), "{name}: {err}");
        assert!(err.contains("line "), "{name}: no line in {err}");
        assert!(
            err.len() < 400,
            "{name}: message of {} bytes: {err}",
            err.len()
        );
    }
}

/// Values the planner must accept: a huge but finite axis is a direction, not an overflow.
#[test]
fn a_huge_axis_is_a_direction() {
    let suite = suite_with(
        "huge-axis",
        "kind = \"uniformity\"\nsamplers = [\"cone-versine\"]\nparams = { theta_max = 0.5, axis = [1e200, 0, 0] }\ntests = [\"sobolev\"]\nsamples = 4096\n",
    );
    let s = hatbox::suite::load(&suite).unwrap();
    assert_eq!(s.checks[0].params.axis, [1.0, 0.0, 0.0]);
    let (code, _, err) = run(&["run", suite.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 0, "{err}");
}

/// Scales and thread counts past the stated caps are refused before anything runs.
#[test]
fn scale_and_threads_are_capped() {
    let suite = suite_with(
        "caps",
        "kind = \"uniformity\"\nsamplers = [\"marsaglia\"]\nsamples = 1e6\n",
    );
    let s = suite.to_str().unwrap();
    for (args, fragment) in [
        (vec!["--scale", "1e300"], "largest budget"),
        (vec!["--threads", "100000"], "at most 1024"),
        (vec!["--threads", "0"], "at least 1"),
    ] {
        let mut argv = vec!["run", s, "--dry-run"];
        argv.extend(args.iter());
        let (code, _, err) = run(&argv);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(fragment), "{args:?}: {err}");
    }
}

#[test]
fn an_empty_suite_is_refused() {
    let suite = temp_file("empty.toml", b"name = \"empty\"\nseed = 1\n");
    let (code, _, err) = run(&["run", suite.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no [[check]]"), "{err}");
}

/// Levels and exposures outside their domains are argument errors (exit 2), not a run.
#[test]
fn levels_and_exposures_are_checked() {
    for alpha in ["0", "nan", "5", "-1", "1"] {
        let (code, _, err) = run(&["power", "--alpha", alpha, "--only", "lat-long-naive"]);
        assert_eq!(code, 2, "power --alpha {alpha}: {err}");
        assert!(err.contains("--alpha"), "{err}");
    }
    for exposure in ["nan", "0", "inf", "-5"] {
        let (code, _, err) = run(&[
            "envmap",
            "preview",
            "in.hdr",
            "out.png",
            "--exposure",
            exposure,
        ]);
        assert_eq!(code, 2, "--exposure {exposure}: {err}");
        assert!(err.contains("--exposure"), "{err}");
    }
}

/// A cap narrower than any float resolves is refused; one that is fine is accepted.
#[test]
fn cap_angles_below_the_resolvable_are_refused() {
    let file = temp_file("one.txt", b"0 0 1\n");
    for t in ["1e-15", "1e-300", "0", "-1", "4"] {
        let (code, _, err) = run(&[
            "check",
            "--samples",
            file.to_str().unwrap(),
            "--format",
            "text",
            "--expect",
            &format!("cap:{t}"),
        ]);
        assert_eq!(code, 2, "cap:{t}: {err}");
        assert!(err.contains("cap angle"), "{err}");
    }
}

/// Ten directions are not evidence: the verdict is inconclusive (exit 1), and says which
/// tests did not run.
#[test]
fn too_few_directions_do_not_pass() {
    let mut text = String::new();
    for i in 0..10 {
        let phi = i as f64;
        let z: f64 = 0.1 * i as f64 - 0.45;
        let r = (1.0 - z * z).sqrt();
        text.push_str(&format!("{} {} {}\n", r * phi.cos(), r * phi.sin(), z));
    }
    let file = temp_file("ten.txt", text.as_bytes());
    let (code, out, err) = run(&[
        "check",
        "--samples",
        file.to_str().unwrap(),
        "--expect",
        "uniform",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("INCONCLUSIVE"), "{out}");
    assert!(out.contains("sobolev"), "{out}");
    let (code, out, _) = run(&[
        "check",
        "--samples",
        file.to_str().unwrap(),
        "--expect",
        "uniform",
        "--json",
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"], "inconclusive");
}

/// Caps wider than a hemisphere leave cube cells wholly outside the support; their corner
/// formulas cancel to about -1e-17, which must count as 0, not skip the cube test. Cap 2.0 has
/// such cells at most cube resolutions (cube:16 has 20 of them).
#[test]
fn wide_caps_keep_their_cube_tests() {
    use hatbox::api::UniformityCheck;
    use hatbox::stats::partitions::parse_partition;
    use hatbox::targets::{Target, Z_AXIS};
    let target = Target::Cap {
        axis: Z_AXIS,
        theta_max: 2.0,
    };
    let raw = parse_partition("cube:16", 0)
        .unwrap()
        .cell_probabilities(&target)
        .unwrap();
    assert!(raw.p.iter().any(|&p| p < 0.0), "the case this test is for");
    let params = hatbox::samplers::SamplerParams {
        theta_max: Some(2.0),
        axis: Z_AXIS,
        ..Default::default()
    };
    let sampler = hatbox::samplers::build("cone-versine", &params).unwrap();
    let report = UniformityCheck::new(target)
        .samples(1 << 16)
        .run_sampler(sampler.as_ref(), hatbox::real::Precision::F64)
        .unwrap();
    assert!(
        report.verdict.skipped.is_empty(),
        "{:?}",
        report.verdict.skipped
    );
    assert!(report.passed(), "{}", report.one_line());
}

/// The precision sweep's cone rows judge distinctness against what the sample count allows.
#[test]
fn a_short_precision_sweep_holds() {
    let (code, out, err) = run(&[
        "precision",
        "--cone-samples",
        "1000",
        "--random-inputs",
        "2000",
    ]);
    assert_eq!(code, 0, "{out}{err}");
}

/// `hatbox precision --threads` is refused outside 1..=1024 and does not change the report.
#[test]
fn the_precision_sweep_takes_a_thread_count() {
    let short = [
        "precision",
        "--cone-samples",
        "1000",
        "--random-inputs",
        "2000",
    ];
    for (threads, fragment) in [("0", "at least 1"), ("100000", "at most 1024")] {
        let mut argv = short.to_vec();
        argv.extend(["--threads", threads]);
        let (code, _, err) = run(&argv);
        assert_eq!(code, 2, "--threads {threads}: {err}");
        assert!(err.contains(fragment), "--threads {threads}: {err}");
    }
    let report = |threads: Option<&str>| {
        let mut argv = short.to_vec();
        argv.push("--json");
        argv.extend(threads.map(|t| ["--threads", t]).into_iter().flatten());
        let (code, out, err) = run(&argv);
        assert_eq!(code, 0, "{threads:?}: {err}");
        out
    };
    assert_eq!(report(Some("1")), report(None));
}

/// A suite that is not UTF-8 names the byte; a byte-order mark is accepted.
#[test]
fn suite_encodings() {
    let bad = temp_file(
        "latin1.toml",
        b"name = \"x\"\n# caf\xe9\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\n",
    );
    let (code, _, err) = run(&["run", bad.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 2, column 6 (byte 16)") && err.contains("0xe9"),
        "{err}"
    );
    let bom = temp_file(
        "bom.toml",
        b"\xef\xbb\xbfname = \"bom\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\n",
    );
    let (code, _, err) = run(&["run", bom.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 0, "{err}");
}
