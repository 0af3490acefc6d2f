//! `hatbox compare` end to end: files written as another program would write them, and
//! catalog samplers; exit codes 0 (same), 1 (told apart), 2 (bad input). N x 4 files: the
//! reported pdfs compared where the directions coincide (exit 0 for equal pdfs, 1 for a
//! perturbed one), weighed against their own directions where they do not.

use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-compare-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn hatbox(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Directions from a tiny independent generator (an LCG and the Archimedes map with
/// `v' = v^power`: uniform for power 1), written as raw little-endian f64 triples.
fn write_directions(name: &str, n: usize, seed: u64, power: f64) -> String {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let path = dir().join(name);
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    for _ in 0..n {
        let z = 2.0 * next().powf(power) - 1.0;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let p = std::f64::consts::TAU * next();
        for x in [r * p.cos(), r * p.sin(), z] {
            f.write_all(&x.to_le_bytes()).unwrap();
        }
    }
    path.display().to_string()
}

#[test]
fn same_law_holds_and_a_pole_bias_fails() {
    let a = write_directions("a.f64", 100_000, 1, 1.0);
    let b = write_directions("b.f64", 150_000, 2, 1.0);
    let (code, out, err) = hatbox(&["compare", "--a", &a, "--b", &b]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("PASS: 17 tests held"), "{out}");
    let (code, out, err) = hatbox(&["compare", "--a", &a, "--b", &b, "--pooled-rings", "32x8"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("pooled-rings-32x8-chi2"), "{out}");
    assert!(out.contains("150000 directions (f64)"), "{out}");
    assert!(out.contains("total variation <"), "{out}");
    let biased = write_directions("biased.f64", 150_000, 3, 1.05);
    let (code, out, _) = hatbox(&["compare", "--a", &a, "--b", &biased, "--json"]);
    assert_eq!(code, 1, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["verdict"], "fail");
    let failed: Vec<&str> = v["tests"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| t["passed"] == false)
        .map(|t| t["name"].as_str().unwrap())
        .collect();
    assert!(failed.contains(&"ks-w"), "{failed:?}");
    assert!(v["equivalence"]["tv_upper"].as_f64().unwrap() > 0.0);
}

#[test]
fn an_epsilon_the_counts_cannot_certify_fails() {
    let a = write_directions("e1.f64", 20_000, 4, 1.0);
    let b = write_directions("e2.f64", 20_000, 5, 1.0);
    let (code, out, _) = hatbox(&["compare", "--a", &a, "--b", &b, "--epsilon", "0.01"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("is not below --epsilon 0.01"), "{out}");
    let (code, out, _) = hatbox(&["compare", "--a", &a, "--b", &b, "--epsilon", "0.5"]);
    assert_eq!(code, 0, "{out}");
}

#[test]
fn catalog_samplers_are_compared_and_timed() {
    let (code, out, err) = hatbox(&[
        "compare",
        "--a-sampler",
        "cube-rejection",
        "--b-sampler",
        "mutant:cube-no-rejection",
        "--samples",
        "100000",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("harmonics-4"), "{out}");
    assert!(out.contains("cost: B (mutant:cube-no-rejection)"), "{out}");
    // A file against a catalog sampler.
    let a = write_directions("c.f64", 50_000, 6, 1.0);
    let (code, out, err) = hatbox(&[
        "compare",
        "--a",
        &a,
        "--b-sampler",
        "marsaglia",
        "--samples",
        "60000",
    ]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn bad_input_exits_2_naming_the_file() {
    let a = write_directions("ok.f64", 1000, 7, 1.0);
    let bad = dir().join("bad.txt");
    std::fs::write(&bad, "0 0 1\n0 1 zero\n").unwrap();
    let bad = bad.display().to_string();
    let (code, _, err) = hatbox(&["compare", "--a", &a, "--b", &bad]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad.txt") && err.contains("line 2"), "{err}");
    let (code, _, err) = hatbox(&["compare", "--a", &a, "--b", "/nonexistent/x.npy"]);
    assert_eq!(code, 2);
    assert!(err.contains("/nonexistent/x.npy"), "{err}");
    let (code, _, err) = hatbox(&["compare", "--a", &a]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = hatbox(&["compare", "--a", &a, "--b-sampler", "marsaglla"]);
    assert_eq!(code, 2);
    assert!(err.contains("marsaglia"), "{err}");
    let (code, _, err) = hatbox(&["compare", "--a", &a, "--b", &a, "--pooled-rings", "16y4"]);
    assert_eq!(code, 2);
    assert!(err.contains("RINGSxSECTORS"), "{err}");
    let (code, _, err) = hatbox(&["compare", "--a", &a, "--b", &a, "--axis", "1,2"]);
    assert_eq!(code, 2);
    assert!(err.contains("--axis"), "{err}");
}

/// Cosine-weighted hemisphere directions from an LCG with their pdf `cos theta / pi`, the
/// pdf of record `perturb.0` multiplied by `perturb.1`, written as `x y z pdf` lines.
fn write_cosine(name: &str, n: usize, seed: u64, perturb: (usize, f64)) -> String {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let path: PathBuf = dir().join(name);
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    for i in 0..n {
        let (u, v) = (next(), next());
        let (r, z, phi) = (u.sqrt(), (1.0 - u).sqrt(), std::f64::consts::TAU * v);
        let scale = if i == perturb.0 { perturb.1 } else { 1.0 };
        let pdf = scale * z / std::f64::consts::PI;
        writeln!(
            f,
            "{:.17e} {:.17e} {:.17e} {:.17e}",
            r * phi.cos(),
            r * phi.sin(),
            z,
            pdf
        )
        .unwrap();
    }
    path.display().to_string()
}

#[test]
fn equal_pdfs_at_the_same_directions_hold_and_a_perturbed_one_fails() {
    let n = 20_000;
    let a = write_cosine("a.txt", n, 1, (0, 1.0));
    let b = write_cosine("b.txt", n, 1, (0, 1.0));
    let (code, out, err) = hatbox(&["compare", "--a", &a, "--b", &b]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains(
            "reported pdfs at 20000 coincident directions: largest relative difference 0.000e0"
        ),
        "{out}"
    );
    let c = write_cosine("c.txt", n, 1, (12_345, 1.01));
    let (code, out, err) = hatbox(&["compare", "--a", &a, "--b", &c]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("(record 12345)"), "{out}");
    let (code, out, _) = hatbox(&["compare", "--a", &a, "--b", &c, "--pdf-tolerance", "0.02"]);
    assert_eq!(code, 0, "{out}");
    let (code, out, _) = hatbox(&["compare", "--a", &a, "--b", &c, "--json"]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p = &v["reported_pdfs"];
    assert_eq!(p["coincide"], true);
    assert_eq!(p["worst_record"], 12_345);
    let rel = p["max_relative_difference"].as_f64().unwrap();
    assert!((rel - 0.01 / 1.01).abs() < 1e-9, "{rel}");
}

#[test]
fn other_directions_fall_back_to_the_mass_test() {
    let a = write_cosine("d.txt", 20_000, 2, (0, 1.0));
    let b = write_cosine("e.txt", 30_000, 3, (0, 1.0));
    let (code, out, err) = hatbox(&["compare", "--a", &a, "--b", &b]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("the directions do not coincide (from record 0)"),
        "{out}"
    );
    assert!(out.contains("\npdf-mass "), "{out}");
}
