//! `hatbox check` on hostile and unusual sample files: FIFOs, standard input, text precision,
//! huge norms and headers. Every bad input exits 2 with the file and the place named; no
//! input hangs.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("hatbox-readers-cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs hatbox with `stdin` fed from a thread; kills it (and fails) after 60 s.
fn hatbox_with(args: &[&str], stdin: Option<Vec<u8>>) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_hatbox"))
        .args(args)
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let feeder = stdin.map(|bytes| {
        let mut pipe = child.stdin.take().unwrap();
        std::thread::spawn(move || {
            let _ = pipe.write_all(&bytes);
        })
    });
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("hatbox {args:?} hangs");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let out = child.wait_with_output().unwrap();
    if let Some(f) = feeder {
        let _ = f.join();
    }
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn hatbox(args: &[&str]) -> (i32, String, String) {
    hatbox_with(args, None)
}

/// Uniform directions from an LCG and the Archimedes map.
fn uniform(n: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let z = 2.0 * next() - 1.0;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let p = std::f64::consts::TAU * next();
            [r * p.cos(), r * p.sin(), z]
        })
        .collect()
}

fn npy(descr: &str, fortran: bool, shape: &str, data: &[u8]) -> Vec<u8> {
    let mut h = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': {shape}, }}",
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
    v
}

fn fortran_f8(rows: &[[f64; 3]]) -> Vec<u8> {
    (0..3)
        .flat_map(|c| rows.iter().map(move |r| r[c]))
        .flat_map(|x| x.to_le_bytes())
        .collect()
}

fn json(stdout: &str) -> serde_json::Value {
    serde_json::from_str(stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

fn mkfifo(p: &Path) {
    let _ = std::fs::remove_file(p);
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}

#[test]
fn fortran_npy_through_a_fifo_and_stdin_is_read() {
    let rows = uniform(20000, 7);
    let bytes = npy("<f8", true, "(20000, 3)", &fortran_f8(&rows));
    let args = |p: &str| {
        vec![
            "check".to_string(),
            "--samples".into(),
            p.to_string(),
            "--format".into(),
            "npy".into(),
            "--expect".into(),
            "uniform".into(),
            "--json".into(),
        ]
    };
    // Standard input, as `-` and as /dev/stdin.
    for p in ["-", "/dev/stdin"] {
        let a = args(p);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        let (code, out, err) = hatbox_with(&a, Some(bytes.clone()));
        assert!(code == 0 || code == 1, "{p}: exit {code}: {err}");
        let j = json(&out);
        assert_eq!(j["n"], 20000, "{p}");
        assert_eq!(j["vectors"]["non_unit"], 0, "{p}");
    }
    // A FIFO, written by a thread.
    let fifo = dir().join("dirs.npy");
    mkfifo(&fifo);
    let f = fifo.clone();
    let b = bytes.clone();
    let writer = std::thread::spawn(move || {
        if let Ok(mut w) = std::fs::OpenOptions::new().write(true).open(&f) {
            let _ = w.write_all(&b);
        }
    });
    let a = args(fifo.to_str().unwrap());
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, out, err) = hatbox(&a);
    writer.join().unwrap();
    assert!(code == 0 || code == 1, "fifo: exit {code}: {err}");
    assert_eq!(json(&out)["n"], 20000);
    // Too large for memory from a stream: refused with advice, not read.
    let big = npy("<f8", true, "(100000000, 3)", &fortran_f8(&rows));
    let (code, _, err) = hatbox_with(
        &[
            "check",
            "--samples",
            "-",
            "--format",
            "npy",
            "--expect",
            "uniform",
        ],
        Some(big),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("<stdin>") && err.contains("C order"), "{err}");
}

fn text_file(name: &str, rows: &[[f64; 3]], digits: usize) -> PathBuf {
    let mut s = String::new();
    for r in rows {
        s += &format!(
            "{:.*e} {:.*e} {:.*e}\n",
            digits - 1,
            r[0],
            digits - 1,
            r[1],
            digits - 1,
            r[2]
        );
    }
    let p = dir().join(name);
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn text_is_judged_in_the_precision_its_digits_carry() {
    // Exact f32 unit vectors printed with 9 significant digits (%.9g): within f32 round-off of
    // unit norm, which is far above the f64 tolerance.
    let f32_rows: Vec<[f64; 3]> = uniform(1000, 11)
        .iter()
        .map(|r| {
            let v = r.map(|x| x as f32);
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|x| (x / n) as f64)
        })
        .collect();
    let p = text_file("f32.txt", &f32_rows, 9);
    let (code, out, err) = hatbox(&[
        "check",
        "--samples",
        p.to_str().unwrap(),
        "--expect",
        "uniform",
        "--json",
    ]);
    let j = json(&out);
    assert_eq!(j["vectors"]["non_unit"], 0, "exit {code}: {err}\n{out}");
    assert_eq!(j["vectors"]["norm_tolerance"], 1e-5);
    // The same from standard input.
    let text = std::fs::read(&p).unwrap();
    let (_, out, err) = hatbox_with(
        &[
            "check",
            "--samples",
            "-",
            "--format",
            "text",
            "--expect",
            "uniform",
            "--json",
        ],
        Some(text),
    );
    assert_eq!(json(&out)["vectors"]["non_unit"], 0, "{err}");
    // f64 text with 17 digits is still held to 1e-10: norms off by 1e-9 fail.
    let off: Vec<[f64; 3]> = uniform(1000, 13)
        .iter()
        .map(|r| r.map(|x| x * (1.0 + 1e-9)))
        .collect();
    let p = text_file("f64.txt", &off, 17);
    let (code, out, _) = hatbox(&[
        "check",
        "--samples",
        p.to_str().unwrap(),
        "--expect",
        "uniform",
        "--json",
    ]);
    let j = json(&out);
    assert_eq!(code, 1);
    assert_eq!(j["vectors"]["non_unit"], 1000);
    assert_eq!(j["vectors"]["norm_tolerance"], 1e-10);
}

#[test]
fn huge_norms_are_non_unit_not_non_finite() {
    let mut rows = uniform(2000, 17);
    rows[5] = [1e300, 0.0, 0.0];
    let p = text_file("huge-norm.txt", &rows, 17);
    let (code, out, err) = hatbox(&[
        "check",
        "--samples",
        p.to_str().unwrap(),
        "--expect",
        "uniform",
        "--json",
    ]);
    assert_eq!(code, 1, "{err}");
    let j = json(&out);
    assert_eq!(j["vectors"]["non_finite"], 0);
    assert_eq!(j["vectors"]["non_unit"], 1);
    assert_eq!(j["vectors"]["first_non_unit"], 5);
    assert_eq!(j["vectors"]["max_norm_error"], 1e300);
}

#[test]
fn hostile_headers_and_lines_exit_2_with_the_place() {
    let d = dir();
    let cases: Vec<(&str, Vec<u8>, &str, &[&str])> = vec![
        (
            "hdrlen.npy",
            {
                let mut v = b"\x93NUMPY\x02\x00".to_vec();
                v.extend(0xffff_ffffu32.to_le_bytes());
                v.extend(b"{'descr': '<f8'");
                v
            },
            "npy",
            &["byte 8", "65536"],
        ),
        (
            "shape.npy",
            npy("<f8", true, "(1000000000000000000, 3)", &[0u8; 48]),
            "npy",
            &["too large"],
        ),
        (
            "shape4.npy",
            npy("<f4", true, "(1000000000000000000, 3)", &[0u8; 48]),
            "npy",
            &["holds only 48 bytes"],
        ),
        (
            "note.npy",
            {
                let mut h = "{'note': \"'shape': (1000, 3)\", 'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)}".to_string();
                while (10 + h.len() + 1) % 64 != 0 {
                    h.push(' ');
                }
                h.push('\n');
                let mut v = b"\x93NUMPY\x01\x00".to_vec();
                v.extend((h.len() as u16).to_le_bytes());
                v.extend(h.as_bytes());
                v.extend(vec![0u8; 1000 * 24]);
                v
            },
            "npy",
            &["unknown key 'note'"],
        ),
        (
            "trailing.npy",
            npy("<f8", false, "(10, 3)", &vec![0u8; 480]),
            "npy",
            &["240 extra bytes", "byte 368"],
        ),
        (
            "noline.txt",
            vec![b'7'; 1 << 20],
            "text",
            &["line 1 (byte 0)", "4096"],
        ),
    ];
    for (name, bytes, format, want) in cases {
        let p = d.join(name);
        std::fs::write(&p, &bytes).unwrap();
        let (code, _, err) = hatbox(&[
            "check",
            "--samples",
            p.to_str().unwrap(),
            "--format",
            format,
            "--expect",
            "uniform",
        ]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(name), "{name}: {err}");
        for w in want {
            assert!(err.contains(w), "{name}: {w:?} not in {err}");
        }
        // The same bytes through standard input.
        let (code, _, err) = hatbox_with(
            &[
                "check",
                "--samples",
                "-",
                "--format",
                format,
                "--expect",
                "uniform",
            ],
            Some(bytes),
        );
        assert_eq!(code, 2, "{name} (stdin): {err}");
    }
}
