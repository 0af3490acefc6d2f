//! The suite frame end to end through the library API: malformed suites give errors with
//! the line, a run with small fake check kinds writes a results.json that round-trips and
//! matches the schema, a junit.xml that parses, an index.html whose every reference exists,
//! and leaves no temporary file; results do not depend on the thread count.

#[path = "suite_support/execute.rs"]
mod execute;
#[path = "suite_support/fakes.rs"]
mod fakes;

use execute::execute;
use fakes::{FailsSecond, FakeJacobian, FakePValues};
use hatbox::results::{CheckResult, ClaimVerdict, Outcome, Results, Verdict};
use hatbox::suite::{plan, CheckKind, Plan, PlanOptions};
use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-suite-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn parse_err(src: &str) -> String {
    match hatbox::suite::parse_str(src, Path::new("bad.toml")) {
        Ok(_) => panic!("parsed: {src}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn malformed_suites_name_the_line() {
    let e = parse_err("name = \"x\"\n[[check]\nkind = \"jacobian\"\n");
    assert!(e.starts_with("bad.toml: line 2"), "{e}");

    let e = parse_err(
        "name = \"x\"\n\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsampels = 10\n",
    );
    assert!(e.contains("line 6"), "{e}");
    assert!(e.contains("did you mean 'samples'"), "{e}");

    let e = parse_err("name = \"x\"\n[[check]]\nkind = \"jacobain\"\nmaps = [\"lat-long\"]\n");
    assert!(e.contains("line 3, column 8"), "{e}");
    assert!(e.contains("did you mean 'jacobian'"), "{e}");

    let e = parse_err("name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-lng\"]\n");
    assert!(e.contains("line 4"), "{e}");
    assert!(e.contains("did you mean 'lat-long'"), "{e}");

    let e = parse_err(
        "name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsamples = -5\n",
    );
    assert!(e.contains("line 5"), "{e}");
    assert!(e.contains("positive"), "{e}");

    let e = parse_err(
        "name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsamples = 0\n",
    );
    assert!(e.contains("line 5"), "{e}");

    let e = parse_err(
        "name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsamples = 2.5e0\n",
    );
    assert!(e.contains("line 5") && e.contains("whole number"), "{e}");

    let e = parse_err(
        "name = \"x\"\n[[check]]\nkind = \"uniformity\"\nsamplers = [\"no-such-sampler\"]\n",
    );
    assert!(e.contains("line 4") && e.contains("unknown sampler"), "{e}");

    let e = parse_err("name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\ntests = [\"texel:8x4\"]\n");
    assert!(
        e.contains("line 5") && e.contains("did you mean 'texels:WxH'"),
        "{e}"
    );

    let e = parse_err("name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\n[[claim]]\nid = \"C1\"\nevidence = [\"jacobain\"]\n");
    assert!(
        e.contains("line 7") && e.contains("did you mean 'jacobian'"),
        "{e}"
    );

    let e = parse_err("name = \"x\"\n[[check]]\nkind = \"jacobian\"\nsamplers = [\"a\"]\n");
    assert!(e.contains("line 4"), "{e}");

    let e = parse_err("name = \"../x\"\n");
    assert!(e.contains("line 1"), "{e}");
}

#[test]
fn budgets_written_as_exact_floats_are_accepted() {
    let s = hatbox::suite::parse_str(
        "name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsamples = 1e7\n",
        Path::new("ok.toml"),
    )
    .unwrap();
    assert_eq!(s.checks[0].samples, 10_000_000);
    assert_eq!(s.checks[0].id, "jacobian");
    assert_eq!(s.alpha, 1e-3);
}

const SUITE: &str = r#"
name = "frame-test"
seed = 7
description = "The suite frame with fake kinds."

[[check]]
kind = "jacobian"
id = "area"
maps = ["equal-area-cylindrical", "lat-long", "equal-area-octahedral"]
tests = ["area:64x32", "texels:64x32"]

[[check]]
kind = "precision"
id = "fake-p"
maps = ["equal-area-cylindrical"]
precision = ["f32", "f64"]
tests = ["round-trip", "unit-norm"]
samples = 4096

[[check]]
kind = "precision"
id = "fake-defect"
maps = ["lat-long"]
tests = ["round-trip", "unit-norm"]
expect = "reject"
samples = 4096

[[check]]
kind = "timing"
maps = []
samplers = []
"#;

fn suite_plan(dir: &Path, threads: usize) -> Plan {
    let file = dir.join("frame.toml");
    std::fs::write(
        &file,
        SUITE.replace(
            "[[check]]\nkind = \"timing\"\nmaps = []\nsamplers = []\n",
            "",
        ),
    )
    .unwrap();
    let mut src = std::fs::read_to_string(&file).unwrap();
    src.push_str("\n[[claim]]\nid = \"C1\"\ntext = \"area element 4 pi\"\nevidence = [\"area\"]\n");
    src.push_str("\n[[claim]]\nid = \"C2\"\ntext = \"equal texels\"\nevidence = [\"area\"]\n");
    src.push_str(
        "\n[[claim]]\nid = \"C5\"\ntext = \"rejection is needless\"\nevidence = [\"fake-p\"]\n",
    );
    std::fs::write(&file, src).unwrap();
    let suite = hatbox::suite::load(&file).unwrap();
    plan(
        &suite,
        &PlanOptions {
            threads: Some(threads),
            ..Default::default()
        },
    )
    .unwrap()
}

/// Checks a results.json value against the hatbox.results/1 schema of DESIGN.md.
fn check_schema(v: &serde_json::Value) {
    assert_eq!(v["schema"], "hatbox.results/1");
    assert!(v["suite"].is_string());
    assert!(v["seed"].is_u64());
    assert!(matches!(
        v["verdict"].as_str(),
        Some("pass" | "fail" | "incomplete")
    ));
    assert!(v["alpha"].is_f64());
    assert_eq!(v["correction"], "holm");
    for c in v["checks"].as_array().unwrap() {
        for k in ["id", "kind", "subject", "test"] {
            assert!(c[k].is_string(), "{k} in {c}");
        }
        assert!(c["samples"].is_u64());
        for k in ["statistic", "dof", "p_value", "threshold"] {
            assert!(c[k].is_null() || c[k].is_number(), "{k} in {c}");
        }
        assert!(matches!(c["expect"].as_str(), Some("accept" | "reject")));
        assert!(matches!(
            c["outcome"].as_str(),
            Some("accept" | "reject" | "skipped")
        ));
        assert!(c["passed"].is_boolean());
        assert!(c["seconds"].is_number());
        assert!(c["metrics"].is_object());
    }
    for c in v["claims"].as_array().unwrap() {
        assert!(c["id"].is_string() && c["measured"].is_string());
        assert!(matches!(
            c["verdict"].as_str(),
            Some("reproduced" | "refuted" | "qualified" | "pending")
        ));
        assert!(c["evidence"].is_array());
    }
}

fn referenced_files(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        let mut rest = html;
        while let Some(i) = rest.find(attr) {
            rest = &rest[i + attr.len()..];
            let end = rest.find('"').unwrap();
            // In-page anchors (#unit-...) are links within the page, not files.
            if !rest[..end].starts_with('#') {
                out.push(rest[..end].to_string());
            }
        }
    }
    out
}

#[test]
fn a_run_writes_a_consistent_report() {
    let dir = temp_dir("report");
    let plan = suite_plan(&dir, 2);
    let out_dir = dir.join("out");
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    let out = execute(&plan, &kinds, &out_dir).unwrap();

    // results.json round-trips and matches the schema.
    let text = std::fs::read_to_string(out_dir.join("results.json")).unwrap();
    let back: Results = serde_json::from_str(&text).unwrap();
    assert_eq!(back, out.results);
    check_schema(&serde_json::from_str(&text).unwrap());
    assert!(back.run.as_ref().unwrap().complete);

    // 3 maps x 2 tests, 2 precisions x 2 tests, 1 x 2 tests.
    assert_eq!(back.checks.len(), 12);
    let holm_m = back.checks.iter().filter(|r| r.p_value.is_some()).count();
    assert_eq!(holm_m, 6);
    let defect = back
        .checks
        .iter()
        .find(|r| r.id == "fake-defect/lat-long/f64/round-trip")
        .unwrap();
    assert_eq!(defect.outcome, Outcome::Reject);
    assert_eq!(
        defect.threshold,
        Some(1e-3 / 6.0),
        "the smallest p is held to alpha / m"
    );
    let sibling = back
        .checks
        .iter()
        .find(|r| r.id == "fake-defect/lat-long/f64/unit-norm")
        .unwrap();
    assert!(
        sibling.passed,
        "a defect's family passes when one of its tests rejects"
    );
    assert_eq!(back.verdict, Verdict::Pass, "{text}");

    let claim = |id: &str| back.claims.iter().find(|c| c.id == id).unwrap();
    assert_eq!(
        claim("C1").verdict,
        ClaimVerdict::Reproduced,
        "{:?}",
        claim("C1")
    );
    assert!(claim("C1").measured.contains("max |J/4pi - 1|"));
    assert_eq!(claim("C2").verdict, ClaimVerdict::Reproduced);
    assert!(
        claim("C2").measured.contains("lat-long max/min"),
        "{}",
        claim("C2").measured
    );
    assert_eq!(claim("C5").verdict, ClaimVerdict::Pending);

    // junit.xml is well-formed, one testcase per row, no failures.
    let xml = std::fs::read_to_string(out_dir.join("junit.xml")).unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let cases = doc
        .descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .count();
    assert_eq!(cases, 12);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("failure"))
            .count(),
        0
    );

    // index.html: verdict before claims before the p-value table; every reference exists.
    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    let pos = |s: &str| html.find(s).unwrap_or_else(|| panic!("{s} missing"));
    assert!(pos("PASS: suite frame-test") < pos("<h2>Claims</h2>"));
    assert!(pos("<h2>Claims</h2>") < pos("<h2>Results by unit</h2>"));
    let refs = referenced_files(&html);
    let pngs: Vec<&String> = refs.iter().filter(|r| r.ends_with(".png")).collect();
    assert_eq!(pngs.len(), 3 * 3, "three plots for each of three maps");
    for r in &refs {
        assert!(
            !r.contains("://") && !r.starts_with('/'),
            "{r} is not a local file"
        );
        assert!(out_dir.join(r).is_file(), "{r} does not exist");
    }
    for p in pngs {
        let bytes = std::fs::read(out_dir.join(p)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{p}");
    }

    // No temporary file is left.
    for e in std::fs::read_dir(&out_dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            !hatbox::atomic_file::is_temp_name(&name),
            "{name} left behind"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn without_seconds(rows: &[CheckResult]) -> Vec<CheckResult> {
    rows.iter()
        .cloned()
        .map(|mut r| {
            r.seconds = 0.0;
            r
        })
        .collect()
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let dir = temp_dir("threads");
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    let mut runs = Vec::new();
    for threads in [1, 2, 3] {
        let plan = suite_plan(&dir, threads);
        let out =
            hatbox::suite::run_plan(&plan, &kinds, &hatbox::progress::Silent, &mut |_, _| Ok(()))
                .unwrap();
        runs.push(without_seconds(&out.results.checks));
    }
    assert_eq!(runs[0], runs[1]);
    assert_eq!(runs[0], runs[2]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn only_scale_and_missing_kinds() {
    let dir = temp_dir("only");
    let suite = hatbox::suite::parse_str(SUITE, Path::new("frame.toml"));
    // The timing check names no samplers: a suite error, at its line.
    let e = suite.unwrap_err().to_string();
    assert!(
        e.contains("timing check needs a non-empty list of samplers"),
        "{e}"
    );
    let plan = suite_plan(&dir, 1);
    let suite = plan.suite.clone();
    let narrowed = hatbox::suite::plan(
        &suite,
        &PlanOptions {
            only: Some("area/lat-*,fake-p/*/f32".into()),
            scale: Some(1e-6),
            threads: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    let ids: Vec<&str> = narrowed.units.iter().map(|u| u.id.as_str()).collect();
    assert_eq!(
        ids,
        ["area/lat-long/f64", "fake-p/equal-area-cylindrical/f32"]
    );
    assert!(
        narrowed.units.iter().all(|u| u.samples == 1),
        "scaled budgets stay at least 1"
    );
    assert!(narrowed.render().contains("2 units"));
    let e = hatbox::suite::plan(
        &suite,
        &PlanOptions {
            only: Some("aera".into()),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("did you mean 'area'"), "{e}");

    // Without the precision kind its units are skipped: the evidence asked for is missing,
    // so the run is inconclusive, never a pass.
    let only_jacobian: [&dyn CheckKind; 1] = [&FakeJacobian];
    let out = hatbox::suite::run_plan(
        &plan,
        &only_jacobian,
        &hatbox::progress::Silent,
        &mut |_, _| Ok(()),
    )
    .unwrap();
    let skipped: Vec<&CheckResult> = out
        .results
        .checks
        .iter()
        .filter(|r| r.outcome == Outcome::Skipped)
        .collect();
    assert_eq!(skipped.len(), 3);
    assert!(skipped[0].metrics["skip_reason"]
        .as_str()
        .unwrap()
        .contains("is not in this build"));
    assert_eq!(out.results.verdict, Verdict::Inconclusive);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_interrupted_run_keeps_the_finished_units() {
    let dir = temp_dir("interrupt");
    let plan = suite_plan(&dir, 1);
    let out_dir = dir.join("out");
    let failing = FailsSecond(Default::default());
    let kinds: [&dyn CheckKind; 1] = [&failing];
    let e = execute(&plan, &kinds, &out_dir).unwrap_err();
    assert!(e.to_string().contains("area/lat-long/f64"), "{e}");
    // The partial results stay in the staging directory; no report took out_dir's place.
    assert!(!out_dir.exists());
    let staging = dir.join(format!(".out.staging-{}", std::process::id()));
    let back: Results =
        serde_json::from_str(&std::fs::read_to_string(staging.join("results.json")).unwrap())
            .unwrap();
    assert_eq!(back.verdict, Verdict::Incomplete);
    let run = back.run.unwrap();
    assert!(!run.complete);
    assert_eq!(run.units_done, 1);
    assert_eq!(back.checks.len(), 2);
    assert!(back
        .checks
        .iter()
        .all(|r| r.id.starts_with("area/equal-area-cylindrical/")));
    let names: Vec<String> = std::fs::read_dir(&staging)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["results.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_suites_in_suites_parse() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("suites");
    let mut n = 0;
    for e in std::fs::read_dir(&root).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            n += 1;
            match hatbox::suite::load(&p) {
                Ok(s) => assert!(!s.checks.is_empty(), "{}", p.display()),
                // Until the sampler catalog is merged, the first sampler name is unknown;
                // everything before it parsed.
                Err(e) if hatbox::samplers::names().is_empty() => {
                    assert!(
                        e.to_string().contains("unknown sampler"),
                        "{}: {e}",
                        p.display()
                    )
                }
                Err(e) => panic!("{e}"),
            }
        }
    }
    assert!(n >= 3, "ci, claims and stress suites");
}

#[test]
fn a_precision_sweep_is_estimated_once_in_the_unit_that_makes_it() {
    // The three precision units of the frame suite read one sweep (4096 inputs a row): the
    // run makes it in the first, so the plan charges that unit alone, whichever it is.
    let dir = temp_dir("sweep-estimate");
    let plan = suite_plan(&dir, 1);
    let precision: Vec<f64> = plan
        .units
        .iter()
        .filter(|u| u.id.starts_with("fake-"))
        .map(|u| u.estimate_seconds)
        .collect();
    assert_eq!(precision.len(), 3);
    assert!(precision[0] > 0.0, "{precision:?}");
    assert!(precision[1..].iter().all(|&s| s == 0.0), "{precision:?}");
    let later = hatbox::suite::plan(
        &plan.suite,
        &PlanOptions {
            only: Some("fake-defect".into()),
            threads: Some(1),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(later.units.len(), 1);
    assert_eq!(later.units[0].estimate_seconds, precision[0]);
    std::fs::remove_dir_all(&dir).unwrap();
}
