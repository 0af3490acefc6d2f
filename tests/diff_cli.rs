//! `hatbox diff` end to end: identical runs exit 0 and say so; a gate that held and now fails
//! exits 1 and is named; a fix alone exits 0; a timing that moved beyond its noise and a claim
//! that changed are listed; a file that is not a results.json exits 2 naming it.

use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::Command;

fn row(id: &str, passed: bool, p: f64, ns: Option<(f64, f64, f64)>) -> Value {
    let mut metrics = json!({});
    if let Some((m, lo, hi)) = ns {
        metrics = json!({"ns_per_sample": m, "ns_per_sample_lo": lo, "ns_per_sample_hi": hi});
    }
    json!({
        "id": id, "kind": "uniformity", "subject": "s", "test": "t", "samples": 1000,
        "statistic": 1.0, "dof": 1.0, "p_value": p, "threshold": 1e-3,
        "expect": "accept", "outcome": if passed { "accept" } else { "reject" },
        "passed": passed, "seconds": 0.1, "metrics": metrics
    })
}

fn results(verdict: &str, rows: Vec<Value>, claim: &str) -> Value {
    json!({
        "schema": "hatbox.results/1", "suite": "ci", "seed": 1, "verdict": verdict,
        "alpha": 1e-3, "correction": "holm", "checks": rows,
        "claims": [{"id": "C1", "verdict": claim, "measured": "m", "evidence": []}]
    })
}

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p
}

fn diff(a: &Path, b: &Path, extra: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .arg("diff")
        .arg(a)
        .arg(b)
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn diff_exits_by_regression_and_names_what_changed() {
    let dir = std::env::temp_dir().join(format!("hatbox-diff-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = results(
        "pass",
        vec![
            row("a", true, 0.5, None),
            row("b", true, 0.2, None),
            row("timing/x/batch", true, 0.5, Some((2.0, 1.9, 2.1))),
        ],
        "reproduced",
    );
    let old = write(&dir, "old.json", &base);
    let same = write(&dir, "same.json", &base);
    let (code, out, err) = diff(&old, &same, &[]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("SAME"), "{out}");

    let worse = write(
        &dir,
        "worse.json",
        &results(
            "fail",
            vec![
                row("a", false, 1e-9, None),
                row("b", true, 0.3, None),
                row("timing/x/batch", true, 0.5, Some((3.0, 2.9, 3.1))),
            ],
            "refuted",
        ),
    );
    let out_dir = dir.join("report");
    let (code, out, _) = diff(&old, &worse, &["--out", out_dir.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("regressions") && out.contains("  a: held"),
        "{out}"
    );
    assert!(
        out.contains("timing/x/batch") && out.contains("1.50x"),
        "{out}"
    );
    assert!(out.contains("claim C1: reproduced -> refuted"), "{out}");
    assert!(out.contains("REGRESSED"), "{out}");
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("diff.json")).unwrap()).unwrap();
    assert_eq!(j["regressions"][0]["id"], "a");
    let page = std::fs::read_to_string(out_dir.join("diff.html")).unwrap();
    assert!(
        page.contains("REGRESSED") && !page.contains("http"),
        "{page}"
    );

    // The reverse is a fix, not a regression; --json says so.
    let (code, out, _) = diff(&worse, &old, &["--json"]);
    assert_eq!(code, 0, "{out}");
    let j: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["regressed"], false);
    assert_eq!(j["fixes"][0]["id"], "a");

    // A held row that is gone is evidence lost.
    let fewer = write(
        &dir,
        "fewer.json",
        &results("pass", vec![row("a", true, 0.5, None)], "reproduced"),
    );
    let (code, out, _) = diff(&old, &fewer, &[]);
    assert_eq!(code, 1, "{out}");

    let not_results = write(&dir, "other.json", &json!({"schema": "something/2"}));
    let (code, _, err) = diff(&old, &not_results, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("other.json") && err.contains("hatbox.results/1"),
        "{err}"
    );
    let (code, _, err) = diff(&old, &dir.join("missing.json"), &[]);
    assert_eq!(code, 2);
    assert!(err.contains("missing.json"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
