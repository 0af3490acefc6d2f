//! A scene plan written out: as a suite's TOML (suites/README.md), which
//! [`crate::suite::parse_str`] reads back into the suite `hatbox scene` runs, and as the JSON
//! of `hatbox scene --dry-run --json`.

use super::plan::{SceneCheck, ScenePlan};
use super::Source;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// The suite's name: `scene-` and the file's stem, with every character a suite name does not
/// take made `-`, at most 100 characters.
pub fn suite_name(plan: &ScenePlan) -> String {
    let stem = plan
        .file
        .file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    let clean: String = format!("scene-{stem}")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .take(100)
        .collect();
    clean
}

/// Each check's id: its family, or `<family>-<n>` when the family has several checks.
pub fn check_ids(plan: &ScenePlan) -> Vec<String> {
    let mut total: BTreeMap<&str, usize> = BTreeMap::new();
    for c in &plan.checks {
        *total.entry(c.family.as_str()).or_default() += 1;
    }
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    plan.checks
        .iter()
        .map(|c| {
            let n = seen.entry(c.family.as_str()).or_default();
            *n += 1;
            if total[c.family.as_str()] == 1 {
                c.family.clone()
            } else {
                format!("{}-{n}", c.family)
            }
        })
        .collect()
}

fn quote(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

fn list(items: &[&str]) -> String {
    let q: Vec<String> = items.iter().map(|s| quote(s)).collect();
    format!("[{}]", q.join(", "))
}

/// The scene file's places that need the check, `file:line, ...`.
fn citations(sources: &[Source]) -> String {
    let c: Vec<String> = sources.iter().map(Source::cite).collect();
    c.join(", ")
}

/// The plan as a suite file. Image paths are written as the planner reached them (from the
/// current directory), so the suite runs from where `hatbox scene` ran.
pub fn suite_toml(plan: &ScenePlan) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The samplers {} uses, at its parameters: written by `hatbox scene --emit-suite`.\n# Keys: suites/README.md. Image paths are relative to the directory hatbox ran in.",
        plan.file.display()
    );
    let _ = writeln!(s, "name = {}", quote(&suite_name(plan)));
    let _ = writeln!(s, "seed = 1\nalpha = 1e-3");
    let _ = writeln!(
        s,
        "description = {}",
        quote(&format!(
            "The samplers the scene {} uses, at its own parameters.",
            plan.file.display()
        ))
    );
    for n in &plan.not_tested {
        let _ = writeln!(
            s,
            "# not tested: {} ({}): {}",
            n.construct,
            n.source.cite(),
            n.reason.replace('\n', " ")
        );
    }
    for (c, id) in plan.checks.iter().zip(check_ids(plan)) {
        check_toml(&mut s, c, &id);
    }
    s
}

fn check_toml(s: &mut String, c: &SceneCheck, id: &str) {
    let _ = writeln!(s, "\n[[check]]\nkind = {}", quote(c.kind.name()));
    let _ = writeln!(s, "id = {}", quote(id));
    let _ = writeln!(
        s,
        "description = {}",
        quote(&format!("{}; needed at {}", c.why, citations(&c.sources)))
    );
    if let Some((image, map)) = &c.image {
        let scene = format!(
            "{}{}",
            crate::suite::kinds::envmap::FILE_SCENE,
            image.display()
        );
        let _ = writeln!(s, "scenes = {}", list(&[&scene]));
        let _ = writeln!(s, "maps = {}", list(&[map.name()]));
    } else {
        let names: Vec<&str> = c.samplers.iter().map(String::as_str).collect();
        let _ = writeln!(s, "samplers = {}", list(&names));
    }
    let _ = writeln!(s, "precision = {}", list(c.precision()));
    if let Some(tests) = c.tests() {
        let _ = writeln!(s, "tests = {}", list(tests));
    }
    if !c.params.is_empty() {
        // `{:?}` is the shortest text that reads back as the same f64.
        let p: Vec<String> = c
            .params
            .iter()
            .map(|(k, v)| format!("{k} = {v:?}"))
            .collect();
        let _ = writeln!(s, "params = {{ {} }}", p.join(", "));
    }
}

fn source_json(s: &Source) -> Value {
    json!({"file": s.file.display().to_string(), "line": s.line, "column": s.column})
}

/// The plan as the JSON of `--dry-run --json`: `{"scene", "suite", "checks": [{"id", "kind",
/// "family", "samplers", "params", "precision", "source": {"file", "line", "column"},
/// "sources", "why"}], "not_tested": [{"construct", "reason", "source"}]}`; `source` is the
/// first construct that needs the check, `sources` all of them.
pub fn plan_json(plan: &ScenePlan) -> Value {
    let checks: Vec<Value> = plan
        .checks
        .iter()
        .zip(check_ids(plan))
        .map(|(c, id)| {
            let params: serde_json::Map<String, Value> = match &c.image {
                Some((image, map)) => [
                    ("image".to_string(), json!(image.display().to_string())),
                    ("map".to_string(), json!(map.name())),
                ]
                .into_iter()
                .collect(),
                None => c
                    .params
                    .iter()
                    .map(|(k, v)| (k.to_string(), json!(v)))
                    .collect(),
            };
            json!({
                "id": id,
                "kind": c.kind.name(),
                "family": c.family,
                "samplers": c.samplers,
                "params": params,
                "precision": c.precision(),
                "source": source_json(&c.sources[0]),
                "sources": c.sources.iter().map(source_json).collect::<Vec<_>>(),
                "why": c.why,
            })
        })
        .collect();
    let not_tested: Vec<Value> = plan
        .not_tested
        .iter()
        .map(|n| json!({"construct": n.construct, "reason": n.reason, "source": source_json(&n.source)}))
        .collect();
    json!({
        "scene": plan.file.display().to_string(),
        "suite": suite_name(plan),
        "checks": checks,
        "not_tested": not_tested,
    })
}

/// The plan in words, for the terminal: one line a check with its citations, then what is
/// not tested.
pub fn plan_text(plan: &ScenePlan) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "scene {}: {} check(s), {} construct(s) not tested",
        plan.file.display(),
        plan.checks.len(),
        plan.not_tested.len()
    );
    for (c, id) in plan.checks.iter().zip(check_ids(plan)) {
        let what = match &c.image {
            Some((image, map)) => format!("{} in {}", image.display(), map.name()),
            None => {
                let p: Vec<String> = c.params.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{} {}", c.samplers.join(", "), p.join(", "))
            }
        };
        let _ = writeln!(s, "  {id:<20} {:<10} {}", c.kind.name(), what.trim_end());
        let _ = writeln!(s, "  {:<20} {}", "", c.why);
        let _ = writeln!(s, "  {:<20} needed at {}", "", citations(&c.sources));
    }
    if !plan.not_tested.is_empty() {
        let _ = writeln!(s, "not tested:");
        for n in &plan.not_tested {
            let _ = writeln!(s, "  {} ({}): {}", n.construct, n.source.cite(), n.reason);
        }
    }
    s
}
