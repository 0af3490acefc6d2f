use super::super::test_support::*;
use super::super::*;
use std::io::Write;
use std::time::Duration;

fn le8(rows: &[[f64; 3]]) -> Vec<u8> {
    rows.iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect()
}

fn fortran8(rows: &[[f64; 3]]) -> Vec<u8> {
    (0..3)
        .flat_map(|c| rows.iter().map(move |r| r[c]))
        .flat_map(|x| x.to_le_bytes())
        .collect()
}

fn err_of(name: &str, bytes: &[u8]) -> String {
    let p = temp(name, bytes);
    read_all(&p, SampleFormat::Npy).unwrap_err().to_string()
}

#[test]
fn npy_in_every_byte_order_and_layout() {
    let rows = [[1.0f64, 2.0, 3.0], [4.0, 5.0, 6.0]];
    let be4: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|x| (*x as f32).to_be_bytes())
        .collect();
    for (name, bytes) in [
        ("a.npy", npy("<f8", false, "(2, 3)", &le8(&rows))),
        ("b.npy", npy(">f4", false, "(2, 3)", &be4)),
        ("c.npy", npy("<f8", true, "(2, 3)", &fortran8(&rows))),
    ] {
        let p = temp(name, &bytes);
        assert_eq!(
            read_all(&p, SampleFormat::Npy).unwrap(),
            rows.to_vec(),
            "{name}"
        );
    }
}

#[test]
fn npy_of_directions_and_reported_pdfs() {
    let rows = [[0.0f64, 0.0, 1.0, 0.5], [1.0, 0.0, 0.0, 0.25]];
    let data: Vec<u8> = rows
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let p = temp("four.npy", &npy("<f8", false, "(2, 4)", &data));
    let (mut r, _) = open_samples(&p, SampleFormat::Npy).unwrap();
    assert_eq!(r.columns(), 4);
    let mut out = Vec::new();
    while r.read(&mut out, 1).unwrap() > 0 {}
    let mut pdfs = Vec::new();
    r.take_reported_pdfs(&mut pdfs);
    assert_eq!(out, vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]);
    assert_eq!(pdfs, vec![0.5, 0.25]);
}

#[test]
fn npy_errors_name_the_problem() {
    let e = err_of("shape.npy", &npy("<f8", false, "(2, 5)", &[0u8; 80]));
    assert!(e.contains("not (N, 3) or (N, 4)"), "{e}");
    let e = err_of("fortran4.npy", &npy("<f8", true, "(2, 4)", &[0u8; 64]));
    assert!(e.contains("C order only"), "{e}");
    let e = err_of("dtype.npy", &npy("<i4", false, "(2, 3)", &[0u8; 24]));
    assert!(e.contains("not float32 or float64"), "{e}");
    let e = err_of("short.npy", &npy("<f8", false, "(2, 3)", &[0u8; 40]));
    assert!(e.contains("byte 168") && e.contains("ends early"), "{e}");
    let e = err_of("empty.npy", b"");
    assert!(e.contains("no directions"), "{e}");
}

#[test]
fn npy_header_is_parsed_as_a_dict() {
    let rows = [[0.0, 0.0, 1.0]; 10];
    // A key inside a string value does not fool the reader; the unknown key is refused.
    let h = "{'note': \"'shape': (1000, 3)\", 'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)}";
    let e = err_of("note.npy", &npy_with_header(h, &le8(&rows)));
    assert!(
        e.contains("unknown key 'note'") && e.contains("byte 11"),
        "{e}"
    );
    // Double-quoted keys and values are valid Python.
    let h = "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (10, 3), }";
    let p = temp("dq.npy", &npy_with_header(h, &le8(&rows)));
    assert_eq!(read_all(&p, SampleFormat::Npy).unwrap(), rows.to_vec());
    // Python 2's long integers.
    let h = "{'descr': '<f8', 'fortran_order': False, 'shape': (10L, 3L), }";
    let p = temp("long.npy", &npy_with_header(h, &le8(&rows)));
    assert_eq!(read_all(&p, SampleFormat::Npy).unwrap().len(), 10);
    for (h, want) in [
        (
            "{'descr': '<f8', 'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)}",
            "appears twice",
        ),
        ("{'descr': '<f8', 'shape': (10, 3)}", "no 'fortran_order'"),
        (
            "{'descr': '<f8', 'fortran_order': 0, 'shape': (10, 3)}",
            "expected True or False",
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': 10}",
            "expected a tuple",
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (10, 3)} x",
            "after the dict",
        ),
        (
            "{'descr': '<f8, 'fortran_order': False, 'shape': (10, 3)}",
            "expected ',' or '}'",
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999, 3)}",
            "does not fit in 64 bits",
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (-1, 3)}",
            "negative",
        ),
        (
            "{'descr': [('x', '<f8')], 'fortran_order': False, 'shape': (10,)}",
            "structured dtype",
        ),
        ("{'descr': '<f8'", "expected ',' or '}'"),
        (
            "{'descr': '<f8', 'fortran_order': Flase, 'shape': (10, 3)}",
            "(the value of 'fortran_order'): 'Flase' is not a value",
        ),
    ] {
        let e = err_of("bad-header.npy", &npy_with_header(h, &le8(&rows)));
        assert!(e.contains(want) && e.contains("byte "), "{h}: {e}");
    }
}

#[test]
fn npy_minor_versions_other_than_0_are_refused() {
    let mut v = npy("<f8", false, "(1, 3)", &[0u8; 24]);
    v[7] = 1;
    let e = err_of("v11.npy", &v);
    assert!(e.contains("byte 6") && e.contains("version 1.1"), "{e}");
}

#[test]
fn npy_trailing_bytes_are_refused() {
    let rows = [[0.0, 0.0, 1.0]; 20];
    let e = err_of("trail.npy", &npy("<f8", false, "(10, 3)", &le8(&rows)));
    assert!(
        e.contains("byte 368") && e.contains("240 extra bytes past the declared shape (10, 3)"),
        "{e}"
    );
    let e = err_of("trail1.npy", &npy("<f8", true, "(10, 3)", &[0u8; 241]));
    assert!(e.contains("1 extra bytes"), "{e}");
}

#[test]
fn npy_huge_headers_and_shapes_are_refused_before_allocating() {
    let mut v = b"\x93NUMPY\x02\x00".to_vec();
    v.extend(0xffff_ffffu32.to_le_bytes());
    v.extend(b"{'descr': '<f8'");
    let e = err_of("hdrlen.npy", &v);
    assert!(
        e.contains("byte 8") && e.contains("4294967295") && e.contains("65536"),
        "{e}"
    );
    // A length within the cap but past the end of the file.
    let mut v = b"\x93NUMPY\x02\x00".to_vec();
    v.extend(60000u32.to_le_bytes());
    v.extend(b"{'descr': '<f8'");
    let e = err_of("hdrcut.npy", &v);
    assert!(
        e.contains("byte 27") && e.contains("ends in the header"),
        "{e}"
    );
    for (descr, fortran, want) in [
        ("<f8", true, "more than 2^64"),
        ("<f4", true, "holds only 24 bytes"),
        ("<f4", false, "holds only 24 bytes"),
    ] {
        let e = err_of(
            "huge.npy",
            &npy(descr, fortran, "(1000000000000000000, 3)", &[0u8; 24]),
        );
        assert!(e.contains(want), "{descr} {fortran}: {e}");
    }
}

/// Runs `f` on a thread and fails (rather than hangs) after a timeout.
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .expect("timed out: the reader hangs")
}

fn fifo(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hatbox-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    let ok = std::process::Command::new("mkfifo")
        .arg(&p)
        .status()
        .expect("mkfifo runs")
        .success();
    assert!(ok, "mkfifo {}", p.display());
    p
}

/// Writes `bytes` into the FIFO at `p` on a thread, then reads it as npy.
fn read_fifo(name: &str, bytes: Vec<u8>) -> Result<Vec<[f64; 3]>, String> {
    let p = fifo(&format!("fifo-{name}"));
    let q = p.clone();
    let writer = std::thread::spawn(move || {
        // A reader that stops early closes its end: the write then fails, harmlessly.
        if let Ok(mut f) = std::fs::OpenOptions::new().write(true).open(&q) {
            let _ = f.write_all(&bytes);
        }
    });
    let out = within(20, move || {
        let r = read_all(&p, SampleFormat::Npy).map_err(|e| e.to_string());
        let _ = std::fs::remove_file(&p);
        r
    });
    let _ = writer.join();
    out
}

#[test]
fn fortran_npy_from_a_fifo_is_read_once() {
    let rows: Vec<[f64; 3]> = (0..5000)
        .map(|i| [i as f64, -(i as f64), 0.5 * i as f64])
        .collect();
    let bytes = npy(
        "<f8",
        true,
        &format!("({}, 3)", rows.len()),
        &fortran8(&rows),
    );
    assert_eq!(read_fifo("f.npy", bytes).unwrap(), rows);
    // C order through a FIFO, and the trailing-byte check on a stream.
    let bytes = npy("<f8", false, "(5000, 3)", &le8(&rows));
    assert_eq!(read_fifo("c.npy", bytes).unwrap(), rows);
    let mut bytes = npy("<f8", false, "(4000, 3)", &le8(&rows));
    bytes.truncate(bytes.len() - 8);
    let e = read_fifo("ct.npy", bytes).unwrap_err();
    assert!(e.contains("23992 extra bytes"), "{e}");
    let mut bytes = npy("<f8", true, "(4000, 3)", &le8(&rows));
    bytes.truncate(bytes.len() - 8);
    let e = read_fifo("ft.npy", bytes).unwrap_err();
    assert!(e.contains("23992 extra bytes"), "{e}");
    // Truncated, and too large to hold.
    let bytes = npy("<f8", true, "(6000, 3)", &fortran8(&rows));
    let e = read_fifo("fs.npy", bytes).unwrap_err();
    assert!(e.contains("byte 120128") && e.contains("ends early"), "{e}");
    let bytes = npy("<f8", true, "(100000000, 3)", &fortran8(&rows));
    let e = read_fifo("fl.npy", bytes).unwrap_err();
    assert!(
        e.contains("C order") && e.contains("regular file") && e.contains("1073741824"),
        "{e}"
    );
}
