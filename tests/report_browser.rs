//! The HTML report as a reader meets it, in headless Chromium: `hatbox run` writes the claims
//! suite (at 0.1% of its budgets) and the ci suite (at 5%), and each `index.html#selftest` runs
//! the page's own script check (`src/report/html/report.js`): it opens every unit, clicks a
//! numeric header twice (ascending, then descending), filters the rows by a kind, drags a
//! sphere and hovers over it, measures every text label of every chart for overlaps with the
//! DOM's bounding boxes, and lists every attribute or loaded resource that points at the
//! network. The result is a JSON object in `#selftest-result`, which `--dump-dom` prints.
//!
//! Needs Debian's `chromium` (`.ci/run` installs it and sets `HATBOX_BROWSER_TEST=required`);
//! elsewhere, without a browser, the browser part is skipped with a notice on stderr;
//! `HATBOX_CHROMIUM` names another binary. `HATBOX_SCREENSHOT=FILE` also saves a 1280x900
//! screenshot of the top of the claims report there (how `assets/report-top.png` is made).

use std::path::{Path, PathBuf};
use std::process::Command;

fn run_suite(suite: &str, scale: &str, name: &str) -> PathBuf {
    let out_dir = std::env::temp_dir().join(format!("hatbox-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out_dir);
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join(suite);
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(["run", suite.to_str().unwrap(), "--scale", scale, "--out"])
        .arg(&out_dir)
        .env("CI", "true")
        .output()
        .unwrap();
    let code = out.status.code().unwrap();
    assert!(
        code == 0 || code == 1,
        "exit {code}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out_dir
}

/// The browser, or None (with a notice) when there is none and it is not required.
fn chromium() -> Option<String> {
    let chromium = std::env::var("HATBOX_CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    let required = std::env::var("HATBOX_BROWSER_TEST").is_ok_and(|v| v == "required");
    if Path::new(&chromium).is_file() {
        return Some(chromium);
    }
    assert!(
        !required,
        "HATBOX_BROWSER_TEST=required but there is no browser at {chromium}"
    );
    eprintln!("note: no browser at {chromium}; the browser check of index.html is skipped");
    None
}

/// Flags that keep a sandboxed machine's closed network out of it and let it run as root.
fn headless(chromium: &str, profile: &Path) -> Command {
    let mut c = Command::new(chromium);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// Runs the page's self-test and returns its verdict.
fn selftest(chromium: &str, dir: &Path) -> serde_json::Value {
    let out = headless(chromium, &dir.join("chromium-profile"))
        .args([
            "--window-size=1280,900",
            "--virtual-time-budget=20000",
            "--dump-dom",
        ])
        .arg(format!(
            "file://{}#selftest",
            dir.join("index.html").display()
        ))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let text = dom
        .split("<pre id=\"selftest-result\">")
        .nth(1)
        .and_then(|rest| rest.split("</pre>").next())
        .unwrap_or_else(|| {
            panic!(
                "no self-test result in Chromium's DOM (exit {:?}): {}",
                out.status.code(),
                String::from_utf8_lossy(&out.stderr)
            )
        });
    serde_json::from_str(&unescape(text)).unwrap()
}

/// What the page must show, from the page's own markup and results.json, and what the
/// browser saw of it.
fn check_page(chromium: &str, dir: &Path, cards: usize, pictures: usize) -> serde_json::Value {
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for attr in [
        "src=\"http",
        "href=\"http",
        "src=\"//",
        "href=\"//",
        "url(http",
    ] {
        assert!(!html.contains(attr), "index.html has {attr}");
    }
    let v = selftest(chromium, dir);
    let n = |k: &str| v[k].as_u64().unwrap_or_else(|| panic!("{k} in {v}")) as usize;
    assert_eq!(v["errors"], serde_json::json!([]), "{v}");
    assert_eq!(n("cards"), cards, "{v}");
    assert!(
        n("card_pictures") >= pictures,
        "cards without a picture: {v}"
    );
    assert_eq!(n("charts"), html.matches("<figure class=\"chart\"").count());
    assert!(n("charts") >= 3, "{v}");
    assert_eq!(n("images"), html.matches("<img").count());
    assert_eq!(
        v["overlaps"],
        serde_json::json!([]),
        "labels that overlap: {v}"
    );
    assert_eq!(v["sorted"], true, "{v}");
    assert_eq!(v["filtered"], true, "{v}");
    assert_eq!(v["unfiltered"], true, "{v}");
    assert_eq!(
        n("spheres"),
        html.matches("<canvas class=\"sphere\"").count()
    );
    assert!(n("spheres") > 0, "{v}");
    assert_eq!(v["dragged"], true, "{v}");
    let hover = v["hover"].as_str().unwrap();
    assert!(
        hover.contains("observed") && hover.contains("expected") && hover.contains("solid angle"),
        "{v}"
    );
    assert_eq!(v["network"], serde_json::json!([]), "{v}");
    v
}

/// The markup of claim card `id`, up to the next card.
fn card<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html
        .find(&format!("id=\"claim-{id}\""))
        .unwrap_or_else(|| panic!("no card {id}"));
    let rest = &html[start..];
    let end = rest[1..].find("id=\"claim-").map_or(rest.len(), |e| e + 1);
    &rest[..end]
}

#[test]
fn the_claims_report_works_in_a_browser() {
    let dir = run_suite("suites/claims.toml", "0.001", "claims-report");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let claims = results["claims"].as_array().unwrap().len();
    assert!(claims >= 7, "{claims} claims");
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    for id in ["C1", "C2", "C3", "C4", "C5", "C6", "C7"] {
        assert!(html.contains(&format!("id=\"claim-{id}\"")), "no card {id}");
    }
    // The cards' pictures, from the page's markup: C1 the area-element deviation map, C6
    // the histogram of cos theta with its expected line, C7 one RMSE-against-time panel per
    // integral on log-log axes; an interactive sphere for the envmap units too.
    assert!(
        html.contains("area-element-deviation.png"),
        "C1 has no deviation map"
    );
    let c6 = card(&html, "C6");
    assert!(
        c6.contains("id=\"card-c6\"")
            && c6.contains("directions per bin")
            && c6.contains("<polyline"),
        "C6 has no histogram: {c6}"
    );
    let c7 = card(&html, "C7");
    let panels = c7.matches("<figure class=\"chart\" id=\"card-c7-").count();
    assert!(
        panels >= 6,
        "C7 has {panels} panels, want power, 4 irradiances and the sun positions"
    );
    assert_eq!(
        c7.matches("seconds per estimate (log scale)").count(),
        panels,
        "every C7 panel has a log time axis"
    );
    assert_eq!(c7.matches("relative RMSE (log scale)").count(), panels);
    assert!(html.contains("summary-samples-to-reject.png"));
    let Some(chromium) = chromium() else { return };
    let v = check_page(&chromium, &dir, claims, claims);
    // Every new chart is drawn with its labels (the overlap check above covers them).
    for id in ["card-c6", "card-c7-0", "card-c7-5", "card-c2", "card-c5"] {
        let labels = v["chart_labels"][id].as_u64().unwrap_or(0);
        assert!(labels >= 8, "chart {id} shows {labels} labels: {v}");
    }
    assert_eq!(v["card_images_loaded"], true, "{v}");
    let images = v["card_images"].as_array().unwrap();
    assert!(
        images
            .iter()
            .any(|i| i.as_str().unwrap().ends_with("area-element-deviation.png")),
        "{v}"
    );
    let sphere_units: Vec<&str> = v["sphere_units"]
        .as_array()
        .unwrap()
        .iter()
        .map(|u| u.as_str().unwrap())
        .collect();
    assert!(
        sphere_units.contains(&"unit-envmap") && sphere_units.contains(&"unit-envmap-defect"),
        "no sphere for the envmap units: {sphere_units:?}"
    );
    if let Ok(file) = std::env::var("HATBOX_SCREENSHOT") {
        let out = headless(&chromium, &dir.join("chromium-profile"))
            .args(["--window-size=1280,900", "--virtual-time-budget=5000"])
            .arg(format!("--screenshot={file}"))
            .arg(format!("file://{}", dir.join("index.html").display()))
            .output()
            .unwrap();
        assert!(
            Path::new(&file).is_file(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_ci_report_works_in_a_browser() {
    let dir = run_suite("suites/ci.toml", "0.05", "ci-report");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    let units: std::collections::BTreeSet<&str> = results["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap().split('/').next().unwrap())
        .collect();
    let cards = match results["claims"].as_array().unwrap().len() {
        0 => units.len(),
        n => n,
    };
    let Some(chromium) = chromium() else { return };
    // A unit card shows a picture when its unit drew one.
    check_page(&chromium, &dir, cards, 1);
    let _ = std::fs::remove_dir_all(&dir);
}
