//! Reading and writing environment maps: Radiance .hdr and OpenEXR through the `image`
//! crate, and tone-mapped PNG previews.
//!
//! Files store texel rows top to bottom. Lat-long and octahedral files store texel row j as
//! image row j (lat-long: north at the top, as environment maps are distributed). The
//! equal-area cylindrical map has v = 0 at z = -1, so its files store texel row j as image
//! row H - 1 - j: north at the top there too, and a converted map looks the same way up.

use super::map::{EnvMap, Texels, LUMINANCE_WEIGHTS};
use super::parametrization::Parametrization;
use crate::error::HatboxError;
use std::path::Path;

/// The most texels a loaded map may have: 2^26, 8192 x 8192 (an 8192 x 4096 lat-long map
/// is the largest the project tests). Checked from the file's header before decoding, so a
/// small file that claims huge dimensions is refused without allocating for them.
pub const MAX_ENVMAP_PIXELS: u64 = 1 << 26;

/// The most texels a map file may claim per byte it holds, so that memory follows what the
/// file really holds: deflate compresses at most 1032:1 (RFC 1951: a 258-byte match in about
/// 2 bits), so a ZIP-compressed EXR of 6-byte half RGB texels holds at most 172 texels a byte,
/// and an RLE Radiance file at most 16 (127-texel runs at 2 bytes a channel). A file claiming
/// more has a damaged header.
pub const MAX_ENVMAP_PIXELS_PER_BYTE: u64 = 256;

/// The most bytes the decoder may allocate for one image (3 GiB, `image::Limits::max_alloc`):
/// a map of [`MAX_ENVMAP_PIXELS`] as RGBA f32 needs 1 GiB.
pub(crate) const MAX_ENVMAP_ALLOC: u64 = 3 << 30;

/// The image row holding texel row j.
fn file_row(param: Parametrization, h: usize, j: usize) -> usize {
    match param {
        Parametrization::EqualAreaCylindrical => h - 1 - j,
        _ => j,
    }
}

/// Guesses a file's parametrization from its aspect: 2:1 lat-long, 1:1 octahedral.
pub(crate) fn guess_parametrization(w: usize, h: usize) -> Option<Parametrization> {
    if w == 2 * h {
        Some(Parametrization::LatLong)
    } else if w == h {
        Some(Parametrization::EqualAreaOctahedral)
    } else {
        None
    }
}

/// Loads a .hdr or .exr file (any format `image` decodes, as linear f32 RGB) in `param`, or
/// in the parametrization its aspect suggests. Texel values are not checked here; building a
/// sampler or resampling refuses NaN, infinite or negative texels, naming the first.
pub fn load(path: &Path, param: Option<Parametrization>) -> Result<EnvMap, HatboxError> {
    let reader = image::ImageReader::open(path).map_err(|error| HatboxError::Io {
        file: path.to_path_buf(),
        error,
    })?;
    let mut reader = reader
        .with_guessed_format()
        .map_err(|error| HatboxError::Io {
            file: path.to_path_buf(),
            error,
        })?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_ENVMAP_ALLOC);
    reader.limits(limits.clone());
    // The header alone gives the dimensions; refuse a map too large before any texel
    // buffer is allocated (a few KB of EXR can claim a display window of billions).
    let mut decoder = reader
        .into_decoder()
        .map_err(|e| HatboxError::input(path, "header", e.to_string()))?;
    let (w, h) = image::ImageDecoder::dimensions(&decoder);
    let pixels = w as u64 * h as u64;
    if pixels > MAX_ENVMAP_PIXELS {
        return Err(HatboxError::input(
            path,
            "header",
            format!(
                "the image is {w}x{h} ({pixels} texels), more than the {MAX_ENVMAP_PIXELS} \
                 (8192x8192) this tool loads; resample it smaller first"
            ),
        ));
    }
    if pixels == 0 {
        return Err(HatboxError::input(
            path,
            "header",
            format!("the image is {w}x{h}: it has no texels"),
        ));
    }
    let file_bytes = std::fs::metadata(path).map_or(u64::MAX, |m| m.len());
    if pixels > MAX_ENVMAP_PIXELS_PER_BYTE.saturating_mul(file_bytes) {
        return Err(HatboxError::input(
            path,
            "header",
            format!(
                "the image claims {w}x{h} ({pixels} texels) but the file holds only {file_bytes} \
                 bytes: more than the {MAX_ENVMAP_PIXELS_PER_BYTE} texels per byte any RGB map \
                 compresses to (a damaged or forged header)"
            ),
        ));
    }
    let decoding = |e: image::ImageError| HatboxError::input(path, "decoding", e.to_string());
    limits
        .reserve(image::ImageDecoder::total_bytes(&decoder))
        .map_err(decoding)?;
    image::ImageDecoder::set_limits(&mut decoder, limits).map_err(decoding)?;
    let img = image::DynamicImage::from_decoder(decoder).map_err(decoding)?;
    let rgb = img.into_rgb32f();
    let (w, h) = (rgb.width() as usize, rgb.height() as usize);
    let param = match param.or_else(|| guess_parametrization(w, h)) {
        Some(p) => p,
        None => {
            return Err(HatboxError::input(
                path,
                "size",
                format!(
                "{w}x{h} is neither 2:1 (lat-long) nor 1:1 (octahedral); state the parametrization"
            ),
            ))
        }
    };
    let raw = rgb.into_raw();
    let mut texels = vec![[0.0f32; 3]; w * h];
    for j in 0..h {
        let r = file_row(param, h, j);
        for i in 0..w {
            let k = 3 * (r * w + i);
            texels[j * w + i] = [raw[k], raw[k + 1], raw[k + 2]];
        }
    }
    EnvMap::new(param, w, h, Texels::RgbF32(texels))
        .map_err(|e| HatboxError::input(path, "size", e.to_string()))
}

/// Writes a map by extension: `.hdr` or `.exr` as f32 RGB, `.png` as a tone-mapped preview,
/// atomically ([`crate::atomic_file::write_atomic_with`]): the encoder streams into a
/// temporary file beside `path` that replaces it only once written and synced, so a full disk
/// or any other write error is returned naming `path` and leaves no partial file.
pub fn save(map: &EnvMap, path: &Path) -> Result<(), HatboxError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("hdr") | Some("exr") => {
            let (w, h) = (map.width(), map.height());
            let mut raw = vec![0.0f32; 3 * w * h];
            for j in 0..h {
                let r = file_row(map.parametrization(), h, j);
                for i in 0..w {
                    let c = map.rgb(i, j);
                    let k = 3 * (r * w + i);
                    for q in 0..3 {
                        raw[k + q] = c[q] as f32;
                    }
                }
            }
            let img = image::Rgb32FImage::from_raw(w as u32, h as u32, raw).ok_or_else(|| {
                HatboxError::Invalid(format!("{}: image buffer size", path.display()))
            })?;
            let format = if ext.as_deref() == Some("hdr") {
                image::ImageFormat::Hdr
            } else {
                image::ImageFormat::OpenExr
            };
            let img = image::DynamicImage::ImageRgb32F(img);
            crate::atomic_file::write_atomic_with(path, |w| {
                img.write_to(w, format).map_err(|e| encode_error(path, e))
            })
        }
        Some("png") => write_png_preview(map, path, None),
        _ => Err(HatboxError::input(
            path,
            "extension",
            "expected .hdr, .exr or .png",
        )),
    }
}

/// The tone map of a preview: Reinhard's global operator (Reinhard, Stark, Shirley,
/// Ferwerda, "Photographic tone reproduction for digital images", SIGGRAPH 2002, eq. 1-3):
/// scale by `key / L_avg` with `L_avg` the log-average luminance (`key` 0.18 unless an
/// `exposure` multiplier is given), `x / (1 + x)` per channel, then the sRGB transfer curve
/// (IEC 61966-2-1) to 8 bits.
pub(crate) fn tone_map(map: &EnvMap, exposure: Option<f64>) -> Vec<u8> {
    let (w, h) = (map.width(), map.height());
    let scale = exposure.unwrap_or_else(|| {
        let mut acc = 0.0;
        for j in 0..h {
            for i in 0..w {
                acc += (1e-6 + map.luminance(i, j).max(0.0)).ln();
            }
        }
        let avg = (acc / (w * h) as f64).exp();
        0.18 / avg
    });
    let srgb = |x: f64| {
        let x = x.clamp(0.0, 1.0);
        let y = if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        };
        (y * 255.0 + 0.5) as u8
    };
    let mut out = vec![0u8; 3 * w * h];
    for j in 0..h {
        let r = file_row(map.parametrization(), h, j);
        for i in 0..w {
            let c = map.rgb(i, j);
            for q in 0..3 {
                let x = if c[q].is_finite() { c[q] * scale } else { 0.0 };
                out[3 * (r * w + i) + q] = srgb(x / (1.0 + x));
            }
        }
    }
    out
}

/// Writes a tone-mapped 8-bit PNG preview (see `tone_map`), atomically as [`save`] does.
pub fn write_png_preview(
    map: &EnvMap,
    path: &Path,
    exposure: Option<f64>,
) -> Result<(), HatboxError> {
    let px = tone_map(map, exposure);
    let img = image::RgbImage::from_raw(map.width() as u32, map.height() as u32, px)
        .ok_or_else(|| HatboxError::Invalid(format!("{}: image buffer size", path.display())))?;
    crate::atomic_file::write_atomic_with(path, |w| {
        img.write_to(w, image::ImageFormat::Png)
            .map_err(|e| encode_error(path, e))
    })
}

/// An encoder's error: the OS error of a failed write as it is, naming the file; anything
/// else as an encoding error.
fn encode_error(path: &Path, e: image::ImageError) -> HatboxError {
    match e {
        image::ImageError::IoError(error) => HatboxError::Io {
            file: path.to_path_buf(),
            error,
        },
        e => HatboxError::input(path, "encoding", e.to_string()),
    }
}

/// Rec. 709 luminance of linear RGB.
pub fn luminance_of(c: [f64; 3]) -> f64 {
    LUMINANCE_WEIGHTS[0] * c[0] + LUMINANCE_WEIGHTS[1] * c[1] + LUMINANCE_WEIGHTS[2] * c[2]
}
