//! N x 4 files: a direction and the pdf its sampler reported, in every format `check` reads.
//! A right pdf passes; a GGX pdf without its cos(theta_h) factor, a zero or a NaN fails with
//! the record named; a ragged text file or a Fortran-order (N, 4) array is refused by name.

use std::path::PathBuf;
use std::process::Command;

const ALPHA: f64 = 0.3;
const N: usize = 100_000;

/// GGX normals of roughness 0.3 (Walter et al. 2007), by a generator of this file's own, with
/// the density `D cos theta` and `D` alone.
fn ggx_records() -> Vec<([f64; 3], f64, f64)> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..N)
        .map(|_| {
            let (xi, x2) = (uniform(), uniform());
            let t2 = ALPHA * ALPHA * xi / (1.0 - xi);
            let r = (1.0 + t2).sqrt();
            let (s, c) = (t2.sqrt() / r, 1.0 / r);
            let phi = std::f64::consts::TAU * x2;
            let q = 1.0 + (ALPHA * ALPHA - 1.0) * c * c;
            let d = ALPHA * ALPHA / (std::f64::consts::PI * q * q);
            ([s * phi.cos(), s * phi.sin(), c], d * c, d)
        })
        .collect()
}

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-reported-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn npy(name: &str, shape: &str, fortran: bool, data: &[u8]) -> PathBuf {
    let mut h = format!(
        "{{'descr': '<f4', 'fortran_order': {}, 'shape': {shape}, }}",
        if fortran { "True" } else { "False" }
    );
    while (10 + h.len() + 1) % 64 != 0 {
        h.push(' ');
    }
    h.push('\n');
    let mut v = b"\x93NUMPY\x01\x00".to_vec();
    v.extend((h.len() as u16).to_le_bytes());
    v.extend(h.as_bytes());
    v.extend(data);
    let p = dir().join(name);
    std::fs::write(&p, v).unwrap();
    p
}

fn check(path: &PathBuf, extra: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(["check", "--samples"])
        .arg(path)
        .args(["--expect", "ggx:0.3"])
        .args(extra)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap(), text)
}

#[test]
fn a_right_pdf_passes_in_every_format() {
    let recs = ggx_records();
    let f32s: Vec<u8> = recs
        .iter()
        .flat_map(|(d, p, _)| [d[0], d[1], d[2], *p].map(|x| (x as f32).to_le_bytes()))
        .flatten()
        .collect();
    let f64s: Vec<u8> = recs
        .iter()
        .flat_map(|(d, p, _)| [d[0], d[1], d[2], *p].map(f64::to_le_bytes))
        .flatten()
        .collect();
    let text: String = recs
        .iter()
        .map(|(d, p, _)| format!("{:.17e} {:.17e} {:.17e} {:.17e}\n", d[0], d[1], d[2], p))
        .collect();
    let t = dir().join("right.txt");
    std::fs::write(&t, text).unwrap();
    let r32 = dir().join("right.f32x4");
    std::fs::write(&r32, &f32s).unwrap();
    let r64 = dir().join("right.f64x4");
    std::fs::write(&r64, &f64s).unwrap();
    let n = npy("right.npy", &format!("({N}, 4)"), false, &f32s);
    for p in [&t, &r32, &r64, &n] {
        let (code, out) = check(p, &["--json"]);
        assert_eq!(code, 0, "{}: {out}", p.display());
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(v["reported_pdf"]["records"], N as u64, "{}", p.display());
        assert_eq!(v["reported_pdf"]["over_tolerance"], 0);
    }
}

#[test]
fn a_ggx_pdf_without_its_cosine_fails_naming_the_record() {
    let text: String = ggx_records()
        .iter()
        .map(|(d, _, no_cos)| {
            format!(
                "{:.17e} {:.17e} {:.17e} {:.17e}\n",
                d[0], d[1], d[2], no_cos
            )
        })
        .collect();
    let p = dir().join("no_cos.txt");
    std::fs::write(&p, text).unwrap();
    let (code, out) = check(&p, &[]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("FAIL: the reported pdfs") && out.contains("differ from the target's"),
        "{out}"
    );
    // The directions themselves are right: their tests hold.
    assert!(out.contains("the directions alone: PASS"), "{out}");
}

#[test]
fn zero_and_nan_pdfs_fail_and_ragged_or_fortran_files_are_refused() {
    let mut text: String = ggx_records()
        .iter()
        .take(5000)
        .map(|(d, p, _)| format!("{:.17e} {:.17e} {:.17e} {:.17e}\n", d[0], d[1], d[2], p))
        .collect();
    text.push_str("0 0 1 0\n0 0 1 nan\n");
    let p = dir().join("zero.txt");
    std::fs::write(&p, &text).unwrap();
    let (code, out) = check(&p, &[]);
    assert_eq!(code, 1, "{out}");
    assert!(
        out.contains("2 reported pdfs are not finite and positive (first at record 5000)"),
        "{out}"
    );

    text.push_str("0 0 1\n");
    let p = dir().join("ragged.txt");
    std::fs::write(&p, &text).unwrap();
    let (code, out) = check(&p, &[]);
    assert_eq!(code, 2, "{out}");
    assert!(
        out.contains("line 5003") && out.contains("four numbers"),
        "{out}"
    );

    let p = npy("fortran.npy", "(10, 4)", true, &[0u8; 160]);
    let (code, out) = check(&p, &[]);
    assert_eq!(code, 2, "{out}");
    assert!(out.contains("C order"), "{out}");
}
