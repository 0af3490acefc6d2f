//! Property tests of every reader of user input: npy, raw f32 and f64, text,
//! TOML suites (parsed, then planned), Radiance HDR and OpenEXR. Inputs are random bytes
//! and mutations (flipped, set, inserted, deleted bytes, truncation) of valid files built
//! here. Each case must return `Ok` or `Err` without panicking, and must not allocate more
//! than [`PEAK_BOUND`] bytes above what was live before the call (a map file: 64 bytes for each
//! texel it can claim, see [`envmap_bound`]): a counting global
//! allocator tracks the peak of live heap bytes during one parse (a failure proptest then
//! shrinks). So that a header claiming gigabytes cannot take the machine, the allocator
//! refuses outright any request that would lift the parse past [`HARD_LIMIT`]: the reader
//! then returns an error, which fails the case, or (as `Vec` does) aborts the test binary,
//! after a line on stderr naming the reader and the file holding the input.
//!
//! Cases per parser: 10000 (`HATBOX_PARSER_CASES` overrides it), from a fixed seed
//! (`HATBOX_PARSER_SEED`). The tests take one global lock each case, so the allocator's
//! counts belong to one parse.

use hatbox::sample_files::{open_samples, SampleFormat};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Heap bytes one parse of an input of a few KB may hold at once, above what was live
/// before it. The readers stream (a 1 MiB buffer and chunks of 2^16 directions of 24 bytes,
/// 1.5 MiB each): 64 MiB leaves room for any honest reader and none for one that believes a
/// header.
const PEAK_BOUND: usize = 64 << 20;
/// Past this (above what was live before the parse) a request is refused, not counted.
const HARD_LIMIT: usize = 1 << 30;

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// While set, a request that would lift the live bytes above `LIMIT` is refused.
static MEASURING: AtomicBool = AtomicBool::new(false);
static LIMIT: AtomicUsize = AtomicUsize::new(usize::MAX);
/// The largest request refused during the current parse (0: none).
static REFUSED: AtomicUsize = AtomicUsize::new(0);
/// What is being parsed (the reader and the file holding the input), for the refusal line.
static NOTE_PTR: AtomicPtr<u8> = AtomicPtr::new(std::ptr::null_mut());
static NOTE_LEN: AtomicUsize = AtomicUsize::new(0);

impl Counting {
    fn admit(size: usize) -> bool {
        if MEASURING.load(Ordering::Relaxed)
            && LIVE.load(Ordering::Relaxed).saturating_add(size) > LIMIT.load(Ordering::Relaxed)
        {
            REFUSED.fetch_max(size, Ordering::Relaxed);
            // Unbuffered and allocation-free, so it is seen even if the reader then aborts.
            let mut err = std::io::stderr();
            let _ = err.write_all(
                b"parsers_proptest: refused a request past the hard limit of 1 GiB, reading ",
            );
            let ptr = NOTE_PTR.load(Ordering::Relaxed);
            if !ptr.is_null() {
                // SAFETY: `measured` keeps the note alive while MEASURING is set.
                let note =
                    unsafe { std::slice::from_raw_parts(ptr, NOTE_LEN.load(Ordering::Relaxed)) };
                let _ = err.write_all(note);
            }
            let _ = err.write_all(b"\n");
            return false;
        }
        true
    }

    fn grew(size: usize) {
        let now = LIVE.fetch_add(size, Ordering::Relaxed) + size;
        PEAK.fetch_max(now, Ordering::Relaxed);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if !Self::admit(layout.size()) {
            return std::ptr::null_mut();
        }
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            Self::grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if !Self::admit(layout.size()) {
            return std::ptr::null_mut();
        }
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            Self::grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let old = layout.size();
        if new_size > old && !Self::admit(new_size - old) {
            return std::ptr::null_mut();
        }
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            if new_size >= old {
                Self::grew(new_size - old);
            } else {
                LIVE.fetch_sub(old - new_size, Ordering::Relaxed);
            }
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

static SERIAL: Mutex<()> = Mutex::new(());

fn serial() -> MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// Runs `f` (one parse of the input in `file`) and returns its result; fails the case when
/// a request was refused or the peak of live heap bytes above those live before it passed
/// [`PEAK_BOUND`].
fn measured<T>(what: &str, file: &Path, f: impl FnOnce() -> T) -> Result<T, TestCaseError> {
    measured_within(what, file, PEAK_BOUND, f)
}

/// A map file may take [`ENVMAP_BYTES_PER_TEXEL`] of heap for each texel it can claim, and it
/// can claim at most `MAX_ENVMAP_PIXELS_PER_BYTE` texels per byte it holds: memory follows
/// what the file really holds.
const ENVMAP_BYTES_PER_TEXEL: usize = 64;

fn envmap_bound(file_len: usize) -> usize {
    let texels = hatbox::envmap::io::MAX_ENVMAP_PIXELS_PER_BYTE as usize * file_len;
    PEAK_BOUND.max(ENVMAP_BYTES_PER_TEXEL * texels)
}

fn measured_within<T>(
    what: &str,
    file: &Path,
    bound: usize,
    f: impl FnOnce() -> T,
) -> Result<T, TestCaseError> {
    let note = format!("{what} (the input is in {})", file.display()).into_bytes();
    NOTE_LEN.store(note.len(), Ordering::SeqCst);
    NOTE_PTR.store(note.as_ptr() as *mut u8, Ordering::SeqCst);
    let base = LIVE.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    REFUSED.store(0, Ordering::SeqCst);
    LIMIT.store(base.saturating_add(HARD_LIMIT), Ordering::SeqCst);
    MEASURING.store(true, Ordering::SeqCst);
    let out = f();
    MEASURING.store(false, Ordering::SeqCst);
    NOTE_PTR.store(std::ptr::null_mut(), Ordering::SeqCst);
    drop(note);
    let peak = PEAK.load(Ordering::SeqCst).saturating_sub(base);
    let refused = REFUSED.load(Ordering::SeqCst);
    prop_assert!(
        refused == 0,
        "{what}: asked for {refused} bytes in one request, past the hard limit of {HARD_LIMIT}"
    );
    prop_assert!(
        peak <= bound,
        "{what}: peak {peak} bytes above the bound of {bound}"
    );
    Ok(out)
}

fn cases() -> u32 {
    std::env::var("HATBOX_PARSER_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000)
}

/// A fixed seed by default, so CI does not flake; `HATBOX_PARSER_SEED=random` (or a number)
/// explores further.
fn seed() -> RngSeed {
    match std::env::var("HATBOX_PARSER_SEED").as_deref() {
        Ok("random") => RngSeed::Random,
        Ok(s) => RngSeed::Fixed(s.parse().expect("HATBOX_PARSER_SEED: a u64 or 'random'")),
        Err(_) => RngSeed::Fixed(2007),
    }
}

fn config() -> Config {
    Config {
        cases: cases(),
        rng_seed: seed(),
        max_shrink_iters: 2000,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hatbox-parsers-proptest-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

// ------------------------------------------------------------------ valid inputs

fn directions(n: usize) -> Vec<[f64; 3]> {
    // A fixed spiral of unit vectors: valid, distinct, no RNG needed.
    (0..n)
        .map(|i| {
            let z = 1.0 - (2 * i + 1) as f64 / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = i as f64 * 2.399_963_229_728_653;
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

fn npy(version: u8, descr: &str, fortran: bool, rows: &[[f64; 3]]) -> Vec<u8> {
    let mut h = format!(
        "{{'descr': '{descr}', 'fortran_order': {}, 'shape': ({}, 3), }}",
        if fortran { "True" } else { "False" },
        rows.len()
    );
    let pre = if version == 1 { 10 } else { 12 };
    while (pre + h.len() + 1) % 64 != 0 {
        h.push(' ');
    }
    h.push('\n');
    let mut v = b"\x93NUMPY".to_vec();
    v.extend([version, 0]);
    if version == 1 {
        v.extend((h.len() as u16).to_le_bytes());
    } else {
        v.extend((h.len() as u32).to_le_bytes());
    }
    v.extend(h.as_bytes());
    let values: Vec<f64> = if fortran {
        (0..3)
            .flat_map(|c| rows.iter().map(move |r| r[c]))
            .collect()
    } else {
        rows.iter().flatten().copied().collect()
    };
    for x in values {
        match descr {
            "<f4" => v.extend((x as f32).to_le_bytes()),
            ">f4" => v.extend((x as f32).to_be_bytes()),
            "<f8" => v.extend(x.to_le_bytes()),
            _ => v.extend(x.to_be_bytes()),
        }
    }
    v
}

fn npy_bases() -> Vec<Vec<u8>> {
    let d = directions(16);
    vec![
        npy(1, "<f4", false, &d),
        npy(2, "<f8", true, &d),
        npy(3, ">f4", false, &d),
        npy(1, ">f8", true, &d[..4]),
    ]
}

fn text_bases() -> Vec<Vec<u8>> {
    let d = directions(16);
    let mut a = String::from("# x y z\n");
    for v in &d {
        a.push_str(&format!("{:.17e} {:.17e} {:.17e}\n", v[0], v[1], v[2]));
    }
    let mut b = String::new();
    for v in &d {
        b.push_str(&format!(
            "{},{},\t{}\r\n",
            v[0] as f32, v[1] as f32, v[2] as f32
        ));
    }
    vec![a.into_bytes(), b.into_bytes()]
}

fn raw_base(width: usize) -> Vec<u8> {
    directions(16)
        .iter()
        .flatten()
        .flat_map(|&x| {
            if width == 4 {
                (x as f32).to_le_bytes().to_vec()
            } else {
                x.to_le_bytes().to_vec()
            }
        })
        .collect()
}

fn suite_bases() -> Vec<Vec<u8>> {
    vec![
        include_bytes!("../suites/ci.toml").to_vec(),
        include_bytes!("bad_inputs/files/suites/ok.toml").to_vec(),
        include_bytes!("bad_inputs/files/suites/ok_envmap.toml").to_vec(),
        br#"name = "p"
seed = 3
alpha = 0.01
[[check]]
kind = "uniformity"
id = "cone"
samplers = ["cone-versine", "hemisphere"]
precision = ["f32", "f64"]
tests = ["cube:4", "healpix:2@rot:1", "lat-long:8x4", "sobolev:2", "serial:1", "ks", "ad", "g"]
samples = 1e4
params = { theta_max = 0.5, axis = [0, 1, 1] }
[[check]]
kind = "timing"
samplers = ["marsaglia"]
tests = ["batch", "single"]
samples = 65536
[[claim]]
id = "C3"
text = "t"
evidence = ["cone"]
"#
        .to_vec(),
    ]
}

fn hdr_bases() -> Vec<Vec<u8>> {
    // A flat (uncompressed) file, and the same map as hatbox writes it (RLE scanlines).
    let flat = include_bytes!("bad_inputs/files/envmap/ok.hdr").to_vec();
    let map = hatbox::envmap::io::load(Path::new("tests/bad_inputs/files/envmap/ok.hdr"), None)
        .expect("ok.hdr loads");
    let rle_path = scratch("base-rle.hdr");
    hatbox::envmap::io::save(&map, &rle_path).expect("writes an .hdr");
    let rle = std::fs::read(&rle_path).unwrap();
    vec![flat, rle]
}

fn exr_bases() -> Vec<Vec<u8>> {
    vec![
        include_bytes!("bad_inputs/files/envmap/ok.exr").to_vec(),
        include_bytes!("bad_inputs/files/envmap/ok_tiled.exr").to_vec(),
    ]
}

// ------------------------------------------------------------------ strategies

#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Set(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Truncate(usize),
    /// A little-endian u32 written over 4 bytes: header lengths, sizes, offsets, windows.
    Word(usize, u32),
}

fn edit() -> impl Strategy<Value = Edit> {
    let word = prop_oneof![
        Just(0u32),
        Just(1),
        Just(0x7fff_ffff),
        Just(0xffff_ffff),
        Just(0x8000_0000),
        Just(20000),
        any::<u32>()
    ];
    prop_oneof![
        (any::<usize>(), 1u8..=255).prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i, b)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(i, b)| Edit::Insert(i, b)),
        (any::<usize>(), 1usize..32).prop_map(|(i, n)| Edit::Delete(i, n)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), word).prop_map(|(i, w)| Edit::Word(i, w)),
    ]
}

fn apply(mut v: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for e in edits {
        let n = v.len();
        match e {
            Edit::Flip(i, b) if n > 0 => v[i % n] ^= b,
            Edit::Set(i, b) if n > 0 => v[i % n] = *b,
            Edit::Insert(i, b) => {
                let at = i % (n + 1);
                v.splice(at..at, b.iter().copied());
            }
            Edit::Delete(i, k) if n > 0 => {
                let at = i % n;
                v.drain(at..(at + k).min(n));
            }
            Edit::Truncate(i) => v.truncate(i % (n + 1)),
            Edit::Word(i, w) if n >= 4 => {
                let at = i % (n - 3);
                v[at..at + 4].copy_from_slice(&w.to_le_bytes());
            }
            _ => {}
        }
    }
    v
}

/// Mutations of one of `bases` (1 to 8 edits, mostly in the first 128 bytes, where the
/// headers are), the bases themselves, and random bytes behind an optional `prefix`.
fn inputs(bases: Vec<Vec<u8>>, prefix: &'static [u8]) -> BoxedStrategy<Vec<u8>> {
    let n = bases.len();
    let bases2 = bases.clone();
    let header_edit = (edit(), any::<bool>()).prop_map(|(e, head)| {
        if !head {
            return e;
        }
        match e {
            Edit::Flip(i, b) => Edit::Flip(i % 128, b),
            Edit::Set(i, b) => Edit::Set(i % 128, b),
            Edit::Insert(i, b) => Edit::Insert(i % 128, b),
            Edit::Delete(i, k) => Edit::Delete(i % 128, k),
            Edit::Word(i, w) => Edit::Word(i % 128, w),
            t => t,
        }
    });
    prop_oneof![
        8 => (0..n, prop::collection::vec(header_edit, 1..8))
            .prop_map(move |(b, es)| apply(bases[b].clone(), &es)),
        1 => (0..n).prop_map(move |b| bases2[b].clone()),
        2 => prop::collection::vec(any::<u8>(), 0..2048).prop_map(move |mut v| {
            let mut p = prefix.to_vec();
            p.append(&mut v);
            p
        }),
        1 => prop::collection::vec(any::<u8>(), 0..64),
    ]
    .boxed()
}

fn text_like() -> BoxedStrategy<Vec<u8>> {
    let token = prop_oneof![
        Just("0".to_string()),
        Just("1".to_string()),
        Just("-0.5".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("1e400".to_string()),
        Just("1e-400".to_string()),
        Just("\u{feff}".to_string()),
        Just("#".to_string()),
        Just(",".to_string()),
        Just(" ".to_string()),
        Just("\t".to_string()),
        Just("\r\n".to_string()),
        Just("\n".to_string()),
        "[0-9eE+.-]{1,12}",
        any::<f64>().prop_map(|x| format!("{x:e}")),
    ];
    prop::collection::vec(token, 0..200)
        .prop_map(|t| t.concat().into_bytes())
        .boxed()
}

fn toml_like() -> BoxedStrategy<Vec<u8>> {
    let line = prop_oneof![
        Just("name = \"x\"".to_string()),
        Just("[[check]]".to_string()),
        Just("[[claim]]".to_string()),
        Just("kind = \"uniformity\"".to_string()),
        Just("kind = \"envmap\"".to_string()),
        Just("samplers = [\"marsaglia\", \"cone-naive\"]".to_string()),
        Just("scenes = [\"constant\"]".to_string()),
        Just("maps = [\"lat-long\"]".to_string()),
        Just("expect = \"reject\"".to_string()),
        Just("samples = 9007199254740992".to_string()),
        Just("params = { theta_max = 1e-300, axis = [1e200, 0, 0] }".to_string()),
        Just("size = \"16384x4096\"".to_string()),
        Just("id = \"C1\"".to_string()),
        Just("evidence = [\"uniformity\"]".to_string()),
        "[a-z_]{1,10} = [0-9a-z\"\\[\\]{},.=-]{0,20}",
        "[ -~]{0,40}",
    ];
    prop::collection::vec(line, 0..24)
        .prop_map(|l| l.join("\n").into_bytes())
        .boxed()
}

// ------------------------------------------------------------------ the parsers

/// Directions asked for per `read` call. The CLI asks for 2^16 (the readers' buffers grow
/// with it, to 1.5 MiB); 2^12 keeps a case cheap and changes nothing a header can claim.
const READ_CHUNK: usize = 1 << 12;

/// Reads every direction of `bytes` written to a file, in chunks as the CLI does.
fn read_samples(name: &str, format: SampleFormat, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    let _guard = serial();
    measured(name, &path, || {
        let (mut reader, _) = match open_samples(&path, format) {
            Ok(r) => r,
            Err(e) => return Err(e),
        };
        let mut out = Vec::new();
        let mut total = 0usize;
        loop {
            out.clear();
            let k = reader.read(&mut out, READ_CHUNK)?;
            if k == 0 {
                return Ok(total);
            }
            total += k;
        }
    })?
    .map(|_| ())
    .or(Ok(()))
}

fn parse_suite(bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = scratch("suite.toml");
    std::fs::write(&path, bytes).unwrap();
    let text = String::from_utf8_lossy(bytes).into_owned();
    let _guard = serial();
    measured("suite", &path, || {
        // From the file (UTF-8 checked by the loader) and from the text; a suite that parses
        // is planned, since the planner validates what the run will use.
        let from_file = hatbox::suite::load(&path);
        let from_text = hatbox::suite::parse_str(&text, &path);
        for suite in [from_file, from_text].into_iter().flatten() {
            let _ = hatbox::suite::plan(&suite, &hatbox::suite::PlanOptions::default());
        }
    })
}

fn load_envmap(name: &str, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = scratch(name);
    std::fs::write(&path, bytes).unwrap();
    let _guard = serial();
    measured_within(name, &path, envmap_bound(bytes.len()), || {
        let _ = hatbox::envmap::io::load(&path, None);
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn npy_reader(bytes in inputs(npy_bases(), b"\x93NUMPY")) {
        read_samples("case.npy", SampleFormat::Npy, &bytes)?;
    }

    #[test]
    fn raw_f32_reader(bytes in inputs(vec![raw_base(4)], b"")) {
        read_samples("case.f32", SampleFormat::F32, &bytes)?;
    }

    #[test]
    fn raw_f64_reader(bytes in inputs(vec![raw_base(8)], b"")) {
        read_samples("case.f64", SampleFormat::F64, &bytes)?;
    }

    #[test]
    fn text_reader(bytes in prop_oneof![inputs(text_bases(), b""), text_like()]) {
        read_samples("case.txt", SampleFormat::Text, &bytes)?;
    }

    #[test]
    fn suite_parser(bytes in prop_oneof![inputs(suite_bases(), b"name = \"x\"\n"), toml_like()]) {
        parse_suite(&bytes)?;
    }

    #[test]
    fn hdr_reader(bytes in inputs(hdr_bases(), b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n")) {
        load_envmap("case.hdr", &bytes)?;
    }

    #[test]
    fn exr_reader(bytes in inputs(exr_bases(), b"\x76\x2f\x31\x01\x02\x00\x00\x00")) {
        load_envmap("case.exr", &bytes)?;
    }
}
