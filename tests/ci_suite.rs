//! End to end: `hatbox run suites/ci.toml` at reduced scale writes a results.json that follows
//! the schema of DESIGN.md (`hatbox.results/1`), a junit.xml, and an index.html that refers
//! only to files that exist and whose every image loads in headless Chromium.
//!
//! The browser part needs Debian's `chromium` (`.ci/run` installs it and sets
//! `HATBOX_BROWSER_TEST=required`, so in CI a missing browser is a failure). Elsewhere, without
//! a browser, that part is skipped with a notice on stderr; `HATBOX_CHROMIUM` names another
//! binary.

use std::path::Path;
use std::process::Command;

#[test]
fn ci_suite_at_reduced_scale_writes_a_valid_report() {
    let out_dir = std::env::temp_dir().join(format!("hatbox-ci-suite-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out_dir);
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("suites/ci.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(["run", suite.to_str().unwrap(), "--scale", "0.05", "--out"])
        .arg(&out_dir)
        .env("CI", "true")
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(code == 0 || code == 1, "exit {code}: {stderr}");

    let text = std::fs::read_to_string(out_dir.join("results.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["schema"], "hatbox.results/1");
    assert_eq!(v["suite"], "ci");
    assert_eq!(v["correction"], "holm");
    assert!(v["alpha"].as_f64().unwrap() > 0.0);
    assert!(v["seed"].is_u64());
    assert!(v["claims"].is_array());
    let checks = v["checks"].as_array().unwrap();
    assert!(checks.len() > 100, "{} rows", checks.len());
    same_figures_as_the_golden_run(&v);
    for c in checks {
        for key in ["id", "kind", "subject", "test", "expect", "outcome"] {
            assert!(c[key].is_string(), "{key} in {c}");
        }
        for key in ["samples", "seconds"] {
            assert!(c[key].is_number(), "{key} in {c}");
        }
        for key in ["statistic", "dof", "p_value", "threshold"] {
            assert!(c[key].is_number() || c[key].is_null(), "{key} in {c}");
        }
        assert!(c["passed"].is_boolean() && c["metrics"].is_object());
        if c["p_value"].is_number() && c["outcome"] != "skipped" {
            assert!(
                c["threshold"].is_number(),
                "a p-value row without its Holm threshold: {c}"
            );
        }
    }
    // At 5% of its budgets the gate still catches every defect but the subtlest (the pole bias
    // needs ~2^19 samples; here it gets 2e5), and never rejects a correct sampler. A skipped
    // row (the not-applicable `no-pit` row of a pdf-only target) neither passes nor fails.
    let failed: Vec<&str> = checks
        .iter()
        .filter(|c| c["passed"] == false && c["outcome"] != "skipped")
        .map(|c| c["id"].as_str().unwrap())
        .collect();
    assert!(
        failed.iter().all(|id| id.starts_with("defect-pole-bias/")),
        "unexpected failures: {failed:?}"
    );
    assert_eq!(code == 0, failed.is_empty());
    assert_eq!(
        v["verdict"],
        if failed.is_empty() { "pass" } else { "fail" }
    );

    let junit = std::fs::read_to_string(out_dir.join("junit.xml")).unwrap();
    assert!(junit.starts_with("<?xml") && junit.contains("<testsuite"));
    assert_eq!(junit.matches("<testcase").count(), checks.len());

    let html = std::fs::read_to_string(out_dir.join("index.html")).unwrap();
    let mut refs = 0;
    for attr in ["src=\"", "href=\""] {
        for piece in html.split(attr).skip(1) {
            let target = &piece[..piece.find('"').unwrap()];
            if target.starts_with('#') || target.contains("://") || target.starts_with("data:") {
                continue;
            }
            refs += 1;
            assert!(
                out_dir.join(target).is_file(),
                "index.html refers to missing {target}"
            );
        }
    }
    assert!(refs > 10, "index.html shows {refs} files");
    let img_tags = html.matches("<img").count();
    assert!(img_tags > 10, "{img_tags} images");
    images_load_in_chromium(&out_dir, &html, img_tags);
    let _ = std::fs::remove_dir_all(&out_dir);
}

/// Opens a copy of `index.html` with a probe script appended, in the same folder (so relative
/// paths resolve as they do for the report), in headless Chromium; after the load event the
/// probe writes the number of images and the sources of those that did not decode into a
/// `<meta>` element, which `--dump-dom` prints.
/// Behaviour is unchanged by refactors: every row but timing's (a measurement) has the
/// statistic, p-value, threshold, outcome and verdict that `tests/golden/ci-scale-0.05.json`
/// recorded. Figures are compared to 1e-9 relative, so a libm's last-ulp difference passes
/// and a changed test does not. After an intended change, regenerate the file and say why.
fn same_figures_as_the_golden_run(v: &serde_json::Value) {
    let golden: serde_json::Value =
        serde_json::from_str(include_str!("golden/ci-scale-0.05.json")).unwrap();
    assert_eq!(v["verdict"], golden["verdict"]);
    let rows: std::collections::BTreeMap<&str, &serde_json::Value> = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["id"].as_str().unwrap(), r))
        .collect();
    let close = |a: &serde_json::Value, b: &serde_json::Value| match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
        _ => a == b,
    };
    let mut differences = Vec::new();
    for g in golden["rows"].as_array().unwrap() {
        let id = g["id"].as_str().unwrap();
        let Some(r) = rows.get(id) else {
            differences.push(format!("{id}: missing"));
            continue;
        };
        for key in [
            "statistic",
            "dof",
            "p_value",
            "threshold",
            "samples",
            "outcome",
            "passed",
        ] {
            if !close(&r[key], &g[key]) {
                differences.push(format!("{id} {key}: {} (golden {})", r[key], g[key]));
            }
        }
    }
    assert!(
        differences.is_empty(),
        "{} differences from the golden run:\n{}",
        differences.len(),
        differences.join("\n")
    );
}

fn images_load_in_chromium(dir: &Path, html: &str, img_tags: usize) {
    let chromium = std::env::var("HATBOX_CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    let required = std::env::var("HATBOX_BROWSER_TEST").is_ok_and(|v| v == "required");
    if !Path::new(&chromium).is_file() {
        assert!(
            !required,
            "HATBOX_BROWSER_TEST=required but there is no browser at {chromium}"
        );
        eprintln!(
            "note: no browser at {chromium}; the image-loading check of index.html is skipped"
        );
        return;
    }
    let probe = r#"<script>window.addEventListener("load", () => {
  const broken = [...document.images]
    .filter((i) => !i.complete || i.naturalWidth === 0)
    .map((i) => i.getAttribute("src"));
  const m = document.createElement("meta");
  m.id = "hatbox-probe";
  m.setAttribute("content", `images=${document.images.length};broken=${broken.join(",")};`);
  document.head.appendChild(m);
});</script>"#;
    let page = match html.rfind("</body>") {
        Some(i) => format!("{}{probe}{}", &html[..i], &html[i..]),
        None => format!("{html}{probe}"),
    };
    let probe_path = dir.join("browser-probe.html");
    std::fs::write(&probe_path, page).unwrap();
    let profile = dir.join("chromium-profile");
    // The flags keep a sandboxed machine's closed network out of it (no background
    // connections, no component updates) and let it run as root.
    let out = Command::new(&chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", probe_path.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let content = dom
        .split("id=\"hatbox-probe\" content=\"")
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap_or_else(|| {
            panic!(
                "no probe result in Chromium's DOM (exit {:?}): {}",
                out.status.code(),
                String::from_utf8_lossy(&out.stderr)
            )
        });
    let images: usize = content
        .split("images=")
        .nth(1)
        .and_then(|r| r.split(';').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    let broken = content
        .split("broken=")
        .nth(1)
        .and_then(|r| r.split(';').next())
        .unwrap();
    assert_eq!(
        images, img_tags,
        "Chromium saw {images} images of {img_tags}"
    );
    assert!(broken.is_empty(), "images that did not load: {broken}");
}
