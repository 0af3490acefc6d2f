//! `hatbox scene`: the plans of the fixture scenes in tests/scenes (pbrt-v4 and Mitsuba 3),
//! the JSON schema of `--dry-run --json`, bad scene input (exit 2 with file, line and
//! column), the emitted suite read back by `hatbox run`, and an end-to-end run of a scene
//! with a sphere light, two rough materials and an environment image the test writes.

use hatbox::envmap::{io, EnvMap, Parametrization};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn hatbox(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("hatbox runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-scene-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dry_run_json(scene: &str) -> Value {
    let (code, out, err) = hatbox(&["scene", scene, "--dry-run", "--json"]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

/// Every check has the schema's keys with their types; returns (family, params) pairs.
fn checks_of(plan: &Value) -> Vec<(String, serde_json::Map<String, Value>)> {
    let checks = plan["checks"].as_array().expect("checks is a list");
    for c in checks {
        assert!(c["kind"].is_string(), "{c}");
        assert!(c["family"].is_string(), "{c}");
        assert!(c["params"].is_object(), "{c}");
        assert!(c["source"]["file"].is_string(), "{c}");
        assert!(c["source"]["line"].as_u64().unwrap() >= 1, "{c}");
    }
    for n in plan["not_tested"].as_array().expect("not_tested is a list") {
        assert!(
            n["reason"].is_string() && n["source"]["line"].is_u64(),
            "{n}"
        );
    }
    checks
        .iter()
        .map(|c| {
            (
                c["family"].as_str().unwrap().to_string(),
                c["params"].as_object().unwrap().clone(),
            )
        })
        .collect()
}

fn param(checks: &[(String, serde_json::Map<String, Value>)], family: &str, key: &str) -> Vec<f64> {
    let mut v: Vec<f64> = checks
        .iter()
        .filter(|(f, _)| f == family)
        .filter_map(|(_, p)| p.get(key).and_then(Value::as_f64))
        .collect();
    v.sort_by(f64::total_cmp);
    v
}

fn reasons(plan: &Value) -> String {
    plan["not_tested"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| format!("{} | {}\n", n["construct"], n["reason"]))
        .collect()
}

#[test]
fn pbrt_scene_plans_its_own_parameters_with_the_roughness_remap() {
    let plan = dry_run_json("tests/scenes/living-room.pbrt");
    let checks = checks_of(&plan);
    // roughness 0.0625 (materials.pbrt, used) and 0.01 remap to alpha = sqrt: 0.25 and 0.1;
    // 0.2 with remaproughness false stays 0.2; the unused named material (0.3) is not planned.
    assert_eq!(param(&checks, "ggx", "alpha"), vec![0.1, 0.2, 0.25]);
    assert_eq!(param(&checks, "ggx-visible", "alpha"), vec![0.1, 0.2, 0.25]);
    // Cones: the spot's 15 degrees, and the sphere light of radius 0.25 at (3, 40, 5) seen
    // from its nearest viewpoint, the disk at (0, 3, 0).
    let d = (9.0f64 + 37.0 * 37.0 + 25.0).sqrt();
    let cones = param(&checks, "cone", "theta_max");
    assert_eq!(cones.len(), 2, "{cones:?}");
    assert!(
        ((cones[0] - (0.25 / d).asin()) / cones[0]).abs() < 1e-12,
        "{cones:?}"
    );
    assert!((cones[1] - 15f64.to_radians()).abs() < 1e-15);
    assert_eq!(param(&checks, "hg", "g"), vec![0.7]);
    let diffuse: Vec<&Value> = plan["checks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["family"] == "cosine-hemisphere")
        .collect();
    assert_eq!(diffuse.len(), 1);
    // Both diffuse surfaces and the coated diffuse base merge into one check citing all three.
    assert_eq!(diffuse[0]["sources"].as_array().unwrap().len(), 3);
    let r = reasons(&plan);
    assert!(
        r.contains("image missing") && r.contains("textures/sky.exr"),
        "{r}"
    );
    assert!(r.contains("LightSource \\\"point\\\""), "{r}");
    assert!(r.contains("perfect specular"), "{r}");
    // An included file's needs cite the included file.
    assert!(plan.to_string().contains("materials.pbrt"), "{plan}");
}

#[test]
fn mitsuba_scene_plans_ggx_spot_sphere_light_and_hg() {
    let plan = dry_run_json("tests/scenes/living-room.xml");
    let checks = checks_of(&plan);
    assert_eq!(param(&checks, "ggx", "alpha"), vec![0.25]);
    assert_eq!(param(&checks, "hg", "g"), vec![0.7]);
    let cones = param(&checks, "cone", "theta_max");
    let d = (9.0f64 + 1600.0 + 25.0).sqrt();
    assert!(
        ((cones[0] - (0.25 / d).asin()) / cones[0]).abs() < 1e-12,
        "{cones:?}"
    );
    assert!((cones[1] - 15f64.to_radians()).abs() < 1e-15);
    assert!(checks.iter().any(|(f, _)| f == "cosine-hemisphere"));
    let r = reasons(&plan);
    assert!(r.contains("beckmann"), "{r}");
    assert!(r.contains("image missing"), "{r}");
}

#[test]
fn bad_scene_input_exits_2_naming_file_line_and_column() {
    for (scene, place) in [
        ("tests/scenes/bad-bracket.pbrt", "bad-bracket.pbrt: line 2, column 16:"),
        ("tests/scenes/unknown-directive.pbrt", "unknown-directive.pbrt: line 4, column 3: unknown directive 'Shpae' (did you mean 'Shape'?)"),
        ("tests/scenes/missing-include.pbrt", "missing-include.pbrt: line 2, column 9: tests/scenes/no-such-file.pbrt"),
        ("tests/scenes/bad.xml", "bad.xml: line 4, column 3:"),
        ("tests/scenes/unknown-tag.xml", "unknown-tag.xml: line 2, column 3: unknown tag <emiter>"),
        ("tests/scenes/self-include.pbrt", "self-include.pbrt: line 2, column 9: includes nest deeper than 32"),
    ] {
        let (code, out, err) = hatbox(&["scene", scene, "--dry-run"]);
        assert_eq!(code, 2, "{scene}: {out}{err}");
        assert!(err.contains(place), "{scene}: {err}");
    }
}

/// A 32 x 32 octahedral sky: 1 everywhere, 5 in a checker of 8 x 8 texel blocks.
fn write_sky(path: &Path) {
    let map = EnvMap::from_fn(Parametrization::EqualAreaOctahedral, 32, 32, |i, j| {
        if (i / 8 + j / 8) % 2 == 0 {
            5.0
        } else {
            1.0
        }
    })
    .unwrap();
    io::save(&map, path).unwrap();
}

#[test]
fn a_scene_with_a_sphere_light_two_rough_materials_and_a_sky_runs_and_passes() {
    let dir = temp_dir("e2e");
    write_sky(&dir.join("sky.exr"));
    let scene = dir.join("scene.pbrt");
    std::fs::write(
        &scene,
        "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\"\nWorldBegin\n\
         LightSource \"infinite\" \"string filename\" \"sky.exr\"\n\
         AttributeBegin\n  Translate 0 8 0\n  AreaLightSource \"diffuse\" \"rgb L\" [10 10 10]\n  Shape \"sphere\" \"float radius\" 0.1\nAttributeEnd\n\
         Material \"conductor\" \"float roughness\" 0.09\nShape \"sphere\"\n\
         AttributeBegin\n  Translate 3 0 0\n  Material \"dielectric\" \"float roughness\" 0.16\n  Shape \"sphere\"\nAttributeEnd\n",
    )
    .unwrap();
    let out = dir.join("report");
    let suite = dir.join("emitted.toml");
    let (code, stdout, err) = hatbox(&[
        "scene",
        scene.to_str().unwrap(),
        "--scale",
        "0.02",
        "--out",
        out.to_str().unwrap(),
        "--emit-suite",
        suite.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stdout}{err}");
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["verdict"], "pass");
    let ids: Vec<&str> = results["checks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    let has = |prefix: &str| ids.iter().any(|id| id.starts_with(prefix));
    let sky = format!(
        "envmap/file:{}@equal-area-octahedral/f64/chi2",
        dir.join("sky.exr").display()
    );
    assert!(has(&sky), "{ids:?}");
    for unit in [
        "cone/cone-versine/f32/ks",
        "cone/cone-versine/f64/ks",
        "ggx-1/ggx/f32/",
        "ggx-2/ggx/f64/",
        "ggx-visible-1/ggx-visible/f32/",
        "ggx-visible-2/ggx-visible/f64/",
        "cosine-hemisphere/cosine-hemisphere/f64/",
    ] {
        assert!(has(unit), "{unit} missing from {ids:?}");
    }
    // The emitted suite is a suite `hatbox run` takes.
    let (code, plan, err) = hatbox(&["run", suite.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 0, "{err}");
    assert!(plan.contains("ggx-visible-2/ggx-visible/f64"), "{plan}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mitsuba_envmap_that_is_present_is_planned_in_lat_long() {
    let dir = temp_dir("mitsuba-sky");
    let map = EnvMap::from_fn(Parametrization::LatLong, 16, 8, |i, _| 1.0 + i as f64).unwrap();
    io::save(&map, &dir.join("sky.exr")).unwrap();
    let scene = dir.join("sky.xml");
    std::fs::write(
        &scene,
        "<scene version=\"3.0.0\">\n  <emitter type=\"envmap\">\n    <string name=\"filename\" value=\"sky.exr\"/>\n  </emitter>\n</scene>\n",
    )
    .unwrap();
    let plan = dry_run_json(scene.to_str().unwrap());
    let checks = checks_of(&plan);
    assert_eq!(checks.len(), 1, "{plan}");
    assert_eq!(checks[0].0, "envmap");
    assert_eq!(checks[0].1["map"], "lat-long");
    assert!(checks[0].1["image"].as_str().unwrap().ends_with("sky.exr"));
    assert_eq!(plan["checks"][0]["source"]["line"], 3);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_suite_file_scene_must_exist_and_name_its_map() {
    let dir = temp_dir("file-scene");
    let missing = dir.join("missing.toml");
    std::fs::write(
        &missing,
        "name = \"x\"\n[[check]]\nkind = \"envmap\"\nscenes = [\"file:no-such-sky.exr\"]\nmaps = [\"lat-long\"]\n",
    )
    .unwrap();
    let (code, _, err) = hatbox(&["run", missing.to_str().unwrap(), "--dry-run"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 4, column 11: scene image 'no-such-sky.exr' is not a file"),
        "{err}"
    );
    let sky = dir.join("sky.exr");
    let map = EnvMap::from_fn(Parametrization::LatLong, 16, 8, |_, j| 1.0 + j as f64).unwrap();
    io::save(&map, &sky).unwrap();
    let no_map = dir.join("no-map.toml");
    std::fs::write(
        &no_map,
        format!(
            "name = \"x\"\n[[check]]\nkind = \"envmap\"\nscenes = [\"file:{}\"]\nsamples = 64\n",
            sky.display()
        ),
    )
    .unwrap();
    let out = dir.join("report");
    let (code, _, err) = hatbox(&[
        "run",
        no_map.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("needs the map it is in"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
