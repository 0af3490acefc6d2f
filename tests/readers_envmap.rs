//! Environment maps whose headers claim huge dimensions are refused from the header, before
//! any texel buffer is allocated.

use hatbox::envmap::io::{load, MAX_ENVMAP_PIXELS};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn temp(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hatbox-readers-envmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn refused_quickly(p: &Path, want: &[&str]) {
    let t = Instant::now();
    let e = load(p, None).unwrap_err().to_string();
    assert!(
        t.elapsed() < Duration::from_secs(5),
        "took {:?}",
        t.elapsed()
    );
    for w in want {
        assert!(e.contains(w), "{w:?} not in: {e}");
    }
    assert!(e.contains(&p.display().to_string()), "{e}");
}

#[test]
fn the_largest_test_map_is_within_the_limit() {
    const { assert!(MAX_ENVMAP_PIXELS >= 8192 * 4096) };
}

#[test]
fn hdr_header_claiming_huge_dimensions_is_refused() {
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n".to_vec();
    bytes.extend([2, 2, 0x40, 0x00, 0x81, 0x80]);
    let p = temp("huge.hdr", &bytes);
    refused_quickly(&p, &["100000x100000", "67108864"]);
    // The case: an RLE .hdr of 16384 x 8192.
    let mut bytes = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n".to_vec();
    bytes.extend([2, 2, 0x40, 0x00, 0x81, 0x80]);
    let p = temp("wide.hdr", &bytes);
    refused_quickly(&p, &["16384x8192", "67108864"]);
}

#[test]
fn exr_display_window_claiming_huge_dimensions_is_refused() {
    // A valid 8x4 EXR, then its displayWindow patched to claim 20000 x 10000.
    let small = temp("small.exr", b"");
    let img = image::Rgb32FImage::from_pixel(8, 4, image::Rgb([1.0, 0.5, 0.25]));
    image::DynamicImage::ImageRgb32F(img).save(&small).unwrap();
    let mut bytes = std::fs::read(&small).unwrap();
    let key = b"displayWindow\0box2i\0";
    let at = bytes
        .windows(key.len())
        .position(|w| w == key)
        .expect("an EXR has a displayWindow")
        + key.len();
    assert_eq!(&bytes[at..at + 4], &16u32.to_le_bytes());
    let b = at + 4;
    bytes[b + 8..b + 12].copy_from_slice(&19999i32.to_le_bytes());
    bytes[b + 12..b + 16].copy_from_slice(&9999i32.to_le_bytes());
    let p = temp("huge.exr", &bytes);
    refused_quickly(&p, &["20000x10000", "67108864"]);
}

#[test]
fn truncated_and_garbage_maps_are_errors() {
    let p = temp(
        "cut.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 4 +X 8\n\x02\x02",
    );
    assert!(load(&p, None).is_err());
    let p = temp(
        "zero.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 0 +X 0\n",
    );
    assert!(load(&p, None).is_err());
    let p = temp("junk.exr", b"v/1\x01junk");
    assert!(load(&p, None).is_err());
}
