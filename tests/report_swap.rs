//! Issue 10, item 8: a report never disagrees with itself. The set results.json + junit.xml +
//! index.html + PNGs in the output directory is always one run's, or absent: an interrupted
//! run (an error partway, or a kill) leaves the previous complete report untouched, its
//! partial results say `incomplete` (never `pass`), and a rerun replaces every file together.
//!
//! The files' agreement is checked through what each of them states: the seed (results.json
//! `seed`, the junit `seed` property, the page's "seed N") and the run id (`run.run_id`, the
//! junit `run_id` property, the page's `run-id` element).

#[path = "suite_support/execute.rs"]
mod execute;
#[allow(dead_code)]
#[path = "suite_support/fakes.rs"]
mod fakes;

use execute::execute;
use fakes::{FailsSecond, FakeJacobian, FakePValues};
use hatbox::suite::{plan, CheckKind, Plan, PlanOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

const SUITE: &str = r#"
name = "swap-test"
seed = 7

[[check]]
kind = "jacobian"
id = "area"
maps = ["equal-area-cylindrical", "lat-long", "equal-area-octahedral"]
tests = ["area:32x16", "texels:32x16"]

[[check]]
kind = "precision"
id = "fake-p"
maps = ["equal-area-cylindrical"]
precision = ["f32", "f64"]
tests = ["round-trip", "unit-norm"]
samples = 4096
"#;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-report-swap-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn suite_plan(dir: &Path, seed: u64, only: Option<&str>) -> Plan {
    let file = dir.join("swap.toml");
    std::fs::write(&file, SUITE).unwrap();
    let suite = hatbox::suite::load(&file).unwrap();
    plan(
        &suite,
        &PlanOptions {
            seed: Some(seed),
            only: only.map(str::to_string),
            threads: Some(1),
            ..Default::default()
        },
    )
    .unwrap()
}

/// Every file of a directory, by name, with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The run id results.json states for `results` (through JSON, so that this file also
/// builds against a hatbox without run ids, where the tests fail instead).
fn run_id_of(results: &hatbox::results::Results) -> String {
    serde_json::to_value(results).unwrap()["run"]["run_id"]
        .as_str()
        .unwrap_or("")
        .to_string()
}

fn between<'a>(s: &'a str, start: &str, end: &str) -> Option<&'a str> {
    let i = s.find(start)? + start.len();
    let j = s[i..].find(end)?;
    Some(&s[i..i + j])
}

/// The seed and run id the three files of the report in `dir` state, after checking that
/// they state the same ones; also that junit.xml has one testcase per row, and that every
/// PNG in `dir` is one the page shows (none left from another run) and the other way round.
fn identity(dir: &Path) -> (u64, String) {
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let junit = std::fs::read_to_string(dir.join("junit.xml")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let seed = json["seed"].as_u64().unwrap();
    let run_id = json["run"]["run_id"].as_str().unwrap_or("").to_string();
    assert_eq!(
        between(&junit, "<property name=\"seed\" value=\"", "\""),
        Some(seed.to_string().as_str()),
        "junit.xml is from another run than results.json"
    );
    assert!(
        html.contains(&format!("seed {seed}.")),
        "index.html is from another run than results.json"
    );
    assert!(!run_id.is_empty(), "results.json names no run_id");
    assert_eq!(
        between(&junit, "<property name=\"run_id\" value=\"", "\""),
        Some(run_id.as_str()),
        "junit.xml is from another run than results.json"
    );
    assert_eq!(
        between(&html, "id=\"run-id\">", "<"),
        Some(run_id.as_str()),
        "index.html is from another run than results.json"
    );
    let rows = json["checks"].as_array().unwrap().len();
    assert_eq!(junit.matches("<testcase").count(), rows);
    let mut shown: Vec<String> = html
        .split("<img src=\"")
        .skip(1)
        .map(|r| r[..r.find('"').unwrap()].to_string())
        .collect();
    shown.sort();
    let pngs: Vec<String> = names(dir)
        .into_iter()
        .filter(|n| n.ends_with(".png"))
        .collect();
    assert_eq!(pngs, shown, "the PNGs in the directory are not the page's");
    (seed, run_id)
}

/// Only `NAME` is left in `root`: no staging or old directory.
fn only_the_report_in(root: &Path, name: &str) {
    let left: Vec<String> = names(root)
        .into_iter()
        .filter(|n| n != "swap.toml")
        .collect();
    assert_eq!(left, [name], "left beside the report");
}

#[test]
fn an_interrupted_rerun_leaves_the_complete_report_untouched() {
    let root = temp_dir("interrupted");
    let dir = root.join("out");
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    let first = execute(&suite_plan(&root, 1, None), &kinds, &dir).unwrap();
    assert_eq!(identity(&dir).0, 1);
    let before = snapshot(&dir);
    assert!(before.keys().any(|n| n.ends_with(".png")));

    // A rerun with another seed whose second unit fails (exit 2 in the CLI).
    let failing = FailsSecond(Default::default());
    let kinds: [&dyn CheckKind; 2] = [&failing, &FakePValues];
    let e = execute(&suite_plan(&root, 2, None), &kinds, &dir)
        .unwrap_err()
        .to_string();
    assert!(e.contains("area/lat-long/f64"), "{e}");
    assert_eq!(snapshot(&dir), before, "the complete report was changed");
    assert_eq!(identity(&dir).0, 1);
    assert_eq!(identity(&dir).1, run_id_of(&first.results));

    // The partial results are kept where the error says, marked incomplete.
    let staging = root.join(format!(".out.staging-{}", std::process::id()));
    let partial = staging.join("results.json");
    assert!(e.contains(&partial.display().to_string()), "{e}");
    assert!(
        e.contains(&format!("{} was left as it was", dir.display())),
        "{e}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&partial).unwrap()).unwrap();
    assert_eq!(v["verdict"], "incomplete");
    assert_eq!(v["seed"], 2);
    assert_eq!(v["run"]["complete"], false);
    assert_eq!(v["run"]["units_done"], 1);

    // The next run clears what the interrupted one left and swaps its report in.
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    execute(&suite_plan(&root, 3, None), &kinds, &dir).unwrap();
    assert_eq!(identity(&dir).0, 3);
    only_the_report_in(&root, "out");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_first_run_interrupted_leaves_no_report() {
    let root = temp_dir("first");
    let dir = root.join("out");
    let failing = FailsSecond(Default::default());
    let kinds: [&dyn CheckKind; 1] = [&failing];
    let e = execute(&suite_plan(&root, 1, None), &kinds, &dir)
        .unwrap_err()
        .to_string();
    assert!(
        !dir.exists(),
        "an incomplete report took the report's place"
    );
    assert!(e.contains("no report was written to"), "{e}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn partial_results_are_incomplete_never_pass() {
    let root = temp_dir("partial");
    let plan = suite_plan(&root, 1, None);
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    let mut seen = Vec::new();
    let mut partial = None;
    let out = hatbox::suite::run_plan(&plan, &kinds, &hatbox::progress::Silent, &mut |r, _| {
        let v = serde_json::to_value(r).unwrap();
        if v["run"]["complete"] == false && partial.is_none() {
            partial = Some(r.clone());
        }
        seen.push((
            v["run"]["complete"].as_bool().unwrap(),
            v["verdict"].as_str().unwrap().to_string(),
        ));
        Ok(())
    })
    .unwrap();
    assert_eq!(seen.len(), plan.units.len());
    for (complete, verdict) in &seen[..seen.len() - 1] {
        assert!(!complete);
        assert_eq!(verdict, "incomplete");
    }
    assert_eq!(seen.last().unwrap(), &(true, "pass".to_string()));
    assert_eq!(
        serde_json::to_value(&out.results).unwrap()["verdict"],
        "pass"
    );

    // junit.xml and index.html of partial results say so too.
    let partial = partial.unwrap();
    let junit = hatbox::report::junit::to_string(&partial);
    assert!(
        junit.contains(r#"<property name="verdict" value="incomplete"/>"#),
        "{junit}"
    );
    assert!(junit.contains(r#"errors="1""#), "{junit}");
    assert!(junit.contains("<error message=\"the run is incomplete: 1 of 5 units ran\""));
    roxmltree::Document::parse(&junit).unwrap();
    let html = hatbox::report::html::to_string(&partial, &[]);
    assert!(html.contains("INCOMPLETE: suite swap-test"), "{html}");
    assert!(!html.contains("PASS"), "{html}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_rerun_replaces_every_file_together() {
    let root = temp_dir("rerun");
    let dir = root.join("out");
    let kinds: [&dyn CheckKind; 2] = [&FakeJacobian, &FakePValues];
    execute(&suite_plan(&root, 1, None), &kinds, &dir).unwrap();
    let (_, first_id) = identity(&dir);
    assert!(names(&dir).iter().any(|n| n.starts_with("area-lat-long")));
    // Different results: another seed, and only the fake-p units (no jacobian plots).
    let second = execute(&suite_plan(&root, 2, Some("fake-p")), &kinds, &dir).unwrap();
    let (seed, id) = identity(&dir);
    assert_eq!(seed, 2);
    assert_ne!(id, first_id);
    assert_eq!(id, run_id_of(&second.results));
    assert!(
        !names(&dir).iter().any(|n| n.starts_with("area-")),
        "plots of the earlier run are left: {:?}",
        names(&dir)
    );
    only_the_report_in(&root, "out");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_directory_that_is_not_a_report_is_refused_before_the_run() {
    let root = temp_dir("foreign");
    let dir = root.join("out");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("thesis.tex"), "mine").unwrap();
    let kinds: [&dyn CheckKind; 1] = [&FakeJacobian];
    let e = execute(&suite_plan(&root, 1, None), &kinds, &dir)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'thesis.tex'"), "{e}");
    assert_eq!(names(&dir), ["thesis.tex"]);
    only_the_report_in(&root, "out");
    std::fs::remove_dir_all(&root).unwrap();
}

/// The real thing: `hatbox run` killed (SIGKILL) a second into a rerun leaves the earlier
/// complete report as it was; the next run cleans up and replaces it.
#[test]
fn a_killed_run_leaves_the_earlier_report() {
    let root = temp_dir("kill");
    let dir = root.join("r");
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("suites/ci.toml");
    let run = |extra: &[&str]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_hatbox"));
        c.arg("run")
            .arg(&suite)
            .args(["--scale", "0.05", "--threads", "1", "--out"])
            .arg(&dir)
            .args(extra);
        c
    };
    let quick = ["--only", "precision", "--seed", "5"];
    let o = run(&quick).output().unwrap();
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains(&format!("report in {}", dir.join("index.html").display())),
        "{stdout}"
    );
    let before = snapshot(&dir);
    assert_eq!(identity(&dir).0, 5);

    // The whole suite takes tens of seconds; kill it after one.
    let mut child = run(&["--seed", "6"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let finished = child.try_wait().unwrap().is_some();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!finished, "the run finished before it could be killed");
    assert_eq!(snapshot(&dir), before, "a killed run changed the report");
    let staging = root.join(format!(".r.staging-{}", child.id()));
    assert!(staging.is_dir(), "{:?}", names(&root));
    if let Ok(text) = std::fs::read_to_string(staging.join("results.json")) {
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["verdict"], "incomplete");
    }

    let o = run(&quick).output().unwrap();
    assert!(matches!(o.status.code(), Some(0 | 1)));
    identity(&dir);
    assert_eq!(
        names(&root),
        ["r"],
        "the killed run's staging directory is left"
    );
    std::fs::remove_dir_all(&root).unwrap();
}
