//! The envmap check kind through `hatbox run`, claim C7's verdict, the envmap suite keys, and
//! `hatbox envmap convert` (power preserved; unreadable files, bad texels and unknown
//! parametrizations refused with exit 2), and the scenes in `hatbox list`.

use hatbox::envmap::{io, EnvMap, Parametrization, Scene, Texels};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn hatbox(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .output()
        .expect("the hatbox binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-envmap-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

const SMALL_SUITE: &str = r#"
name = "envmap-small"
seed = 3
[[check]]
kind = "envmap"
id = "correct"
scenes = ["sun-and-sky", "lit-texel-pole"]
maps = ["equal-area-cylindrical", "lat-long", "equal-area-octahedral"]
tests = ["pdf", "pdf-integral", "zero-variance", "chi2", "lit-texel", "ops"]
samples = 200000
size = "64x32"
[[check]]
kind = "envmap"
id = "defect"
scenes = ["gradient-sky"]
maps = ["lat-long"]
tests = ["pdf", "chi2"]
samples = 100000
size = "64x32"
expect = "reject"
[[check]]
kind = "envmap"
id = "efficiency"
scenes = ["sun-and-sky"]
tests = ["efficiency"]
samples = 65536
size = "32x16"
method = "alias"
[[claim]]
id = "C7"
evidence = ["correct", "defect", "efficiency"]
"#;

#[test]
fn a_small_envmap_suite_passes_catches_the_defect_and_decides_c7() {
    let dir = temp_dir("run");
    let suite = dir.join("small.toml");
    std::fs::write(&suite, SMALL_SUITE).unwrap();
    let out = dir.join("out");
    let o = hatbox(&["run", s(&suite), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let checks = r["checks"].as_array().unwrap();
    let row = |id: &str| {
        checks
            .iter()
            .find(|c| c["id"] == id)
            .unwrap_or_else(|| panic!("no row {id}"))
    };
    // Bounded figures: the pdf returned equals the pdf evaluated; equal-area L / pdf is flat.
    let pdf = row("correct/sun-and-sky@equal-area-octahedral/f64/pdf@equal-area-octahedral");
    assert_eq!(pdf["outcome"], "accept");
    assert!(pdf["metrics"]["max_rel_diff"].as_f64().unwrap() <= 1e-12);
    let zv =
        row("correct/sun-and-sky@equal-area-cylindrical/f64/zero-variance@equal-area-cylindrical");
    assert!(zv["metrics"]["rel_spread"].as_f64().unwrap() <= 1e-12);
    // Lat-long's L / pdf is not flat: informational, its spread reported.
    let zl = row("correct/sun-and-sky@lat-long/f64/zero-variance@lat-long-sin");
    assert_eq!(zl["metrics"]["gate"], false);
    assert!(zl["metrics"]["rel_spread"].as_f64().unwrap() > 1e-3);
    // The lit polar texel is the only one sampled; a non-lit scene skips the test.
    let lit = row("correct/lit-texel-pole@lat-long/f64/lit-texel@lat-long-sin");
    assert_eq!(lit["metrics"]["outside"], 0);
    assert_eq!(
        row("correct/sun-and-sky@lat-long/f64/lit-texel@lat-long-sin")["outcome"],
        "skipped"
    );
    // chi2 is a p-value row held to Holm; the defect is rejected by it.
    let chi = row("correct/sun-and-sky@equal-area-cylindrical/f64/chi2@equal-area-cylindrical");
    assert!(chi["p_value"].as_f64().is_some() && chi["threshold"].as_f64().is_some());
    let d = row("defect/gradient-sky@lat-long/f64/chi2@lat-long-no-sin");
    assert_eq!(d["outcome"], "reject");
    assert_eq!(d["passed"], true);
    assert!(d["metrics"]["noncentrality"].as_f64().unwrap() > 1e3);
    // Efficiency rows for every sampler and the baseline, and the RMSE-against-time plot.
    let eff: Vec<&serde_json::Value> = checks
        .iter()
        .filter(|c| c["test"].as_str().unwrap().starts_with("efficiency-power@"))
        .collect();
    assert_eq!(eff.len(), 4, "three samplers and the uniform baseline");
    for e in &eff {
        for k in ["rmse", "seconds", "efficiency", "ns_per_sample"] {
            assert!(
                e["metrics"][k].as_f64().unwrap() > 0.0,
                "{k} of {}",
                e["id"]
            );
        }
    }
    assert!(out
        .join("efficiency-sun-and-sky-f64-rmse-vs-time-power.png")
        .exists());
    let c7 = &r["claims"][0];
    assert_ne!(c7["verdict"], "pending", "{}", c7["measured"]);
    assert_ne!(c7["verdict"], "refuted", "{}", c7["measured"]);
    let m = c7["measured"].as_str().unwrap();
    assert!(
        m.contains("equal-area-cylindrical efficiency") && m.contains("ns per sample"),
        "{m}"
    );
}

fn suite_error(extra: &str) -> String {
    let src =
        format!("name = \"x\"\n[[check]]\nkind = \"envmap\"\nscenes = [\"constant\"]\n{extra}\n");
    match hatbox::suite::parse_str(&src, Path::new("x.toml")) {
        Ok(_) => panic!("parsed: {src}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn envmap_suite_keys_are_checked() {
    assert!(suite_error("size = \"0x4\"").contains("line 5"));
    assert!(suite_error("size = \"64by32\"").contains("WxH"));
    let e = suite_error("method = \"alais\"");
    assert!(e.contains("did you mean 'alias'"), "{e}");
    let src = "name = \"x\"\n[[check]]\nkind = \"envmap\"\nscenes = [\"sun-and-skye\"]\n";
    let e = hatbox::suite::parse_str(src, Path::new("x.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 4") && e.contains("did you mean 'sun-and-sky'"),
        "{e}"
    );
    let src =
        "name = \"x\"\n[[check]]\nkind = \"jacobian\"\nmaps = [\"lat-long\"]\nsize = \"8x4\"\n";
    let e = hatbox::suite::parse_str(src, Path::new("x.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("keys of envmap checks"), "{e}");
}

/// A lat-long map of the gradient sky in RGB with a colour tilt, as f32.
fn sky_map(w: usize, h: usize) -> EnvMap {
    let sky = Scene::gradient_sky()
        .to_map(Parametrization::LatLong, w, h)
        .unwrap();
    let t: Vec<[f32; 3]> = (0..w * h)
        .map(|k| {
            let y = sky.luminance(k % w, k / w) as f32;
            [0.8 * y, y, 1.3 * y]
        })
        .collect();
    EnvMap::new(Parametrization::LatLong, w, h, Texels::RgbF32(t)).unwrap()
}

#[test]
fn convert_preserves_total_power() {
    let dir = temp_dir("convert");
    let input = dir.join("sky.hdr");
    io::save(&sky_map(64, 32), &input).unwrap();
    let loaded = io::load(&input, None).unwrap();
    for (to, exact) in [
        ("equal-area-cylindrical", true),
        ("equal-area-octahedral", false),
    ] {
        let out = dir.join(format!("{to}.exr"));
        let o = hatbox(&[
            "envmap",
            "convert",
            s(&input),
            s(&out),
            "--to",
            to,
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        // f64 result: exact overlap preserves power to round-off; quadrature is rescaled.
        assert!(j["relative_power_change"].as_f64().unwrap() < 1e-12, "{j}");
        assert!(j["report"].is_null(), "flattened report");
        assert_eq!(j["method"].as_str().unwrap().starts_with("exact"), exact);
        // As written (f32 texels): within f32 rounding of the input's power.
        let p = Parametrization::parse(to).unwrap();
        let back = io::load(&out, Some(p)).unwrap();
        let rel = back.total_power() / loaded.total_power() - 1.0;
        assert!(rel.abs() < 1e-6, "{to}: {rel}");
    }
    let png = dir.join("preview.png");
    let o = hatbox(&["envmap", "preview", s(&input), s(&png)]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(std::fs::metadata(&png).unwrap().len() > 0);
}

#[test]
fn convert_refuses_bad_input_with_exit_2() {
    let dir = temp_dir("bad");
    let out = dir.join("out.exr");
    let missing = dir.join("missing.hdr");
    let o = hatbox(&[
        "envmap",
        "convert",
        s(&missing),
        s(&out),
        "--to",
        "lat-long",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.hdr"), "{}", stderr(&o));

    let garbage = dir.join("garbage.hdr");
    std::fs::write(&garbage, b"not an image").unwrap();
    let o = hatbox(&[
        "envmap",
        "convert",
        s(&garbage),
        s(&out),
        "--to",
        "lat-long",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("garbage.hdr"), "{}", stderr(&o));

    for (value, word) in [
        (f32::NAN, "NaN"),
        (-1.0, "negative"),
        (f32::INFINITY, "infinite"),
    ] {
        let mut t = vec![[1.0f32; 3]; 8 * 4];
        t[2 * 8 + 3][1] = value;
        let map = EnvMap::new(Parametrization::LatLong, 8, 4, Texels::RgbF32(t)).unwrap();
        let bad = dir.join("bad.exr");
        io::save(&map, &bad).unwrap();
        let o = hatbox(&[
            "envmap",
            "convert",
            s(&bad),
            s(&out),
            "--to",
            "equal-area-cylindrical",
        ]);
        assert_eq!(o.status.code(), Some(2), "{word}");
        let e = stderr(&o);
        assert!(
            e.contains("texel (i=3, j=2) channel 1") && e.contains(word),
            "{e}"
        );
        let o = hatbox(&[
            "envmap",
            "convert",
            s(&bad),
            s(&out),
            "--to",
            "equal-area-cylindrical",
            "--replace-bad-texels",
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(j["replaced_channels"], 1);
    }

    let o = hatbox(&[
        "envmap",
        "convert",
        s(&missing),
        s(&out),
        "--to",
        "equal-area-cylindrcal",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("did you mean 'equal-area-cylindrical'"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn list_shows_the_scenes() {
    let o = hatbox(&["list", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let names: Vec<&str> = j["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x["name"].as_str().unwrap())
        .collect();
    let want: Vec<&str> = hatbox::envmap::catalog::SCENES
        .iter()
        .map(|x| x.0)
        .collect();
    assert_eq!(names, want);
    assert!(j["envmap_samplers"]
        .as_array()
        .unwrap()
        .iter()
        .any(|x| x["name"] == "mutant:envmap-lat-long-no-sin" && x["known_defect"] == true));
    let text = String::from_utf8(hatbox(&["list"]).stdout).unwrap();
    assert!(text.contains("stiff-checkerboard") && text.contains("sun-and-sky"));
}
