//! `hatbox compare` on N x 4 files: the reported pdfs compared where the directions coincide
//! (exit 0 for equal pdfs, 1 for a perturbed one), weighed against their own directions where
//! they do not.

use std::io::Write;
use std::path::PathBuf;
use std::process::Command;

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
    let d = std::env::temp_dir().join(format!("hatbox-compare-pdfs-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let path: PathBuf = d.join(name);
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
