//! Area-weighted resampling between parametrizations, and the `envmap convert` operation.
//!
//! Each destination texel gets the solid-angle-weighted average of the source (looked up
//! piecewise-constantly) over its footprint:
//! - zone-sector to zone-sector (lat-long or cylindrical to lat-long or cylindrical), exact:
//!   texels are rectangles in (phi, z) (`dOmega = dphi dz`), so the overlap of a source and a
//!   destination texel is `overlap_phi * overlap_z`, separable; the result is
//!   `sum L_src overlap / Omega_dst`, and total power is preserved up to round-off;
//! - into or out of the octahedral map, by supersampled quadrature: the mean of the source
//!   at the centres of k x k subtexels of equal solid angle of each destination texel (a
//!   midpoint rule, exact for a constant map), followed by one global rescale by
//!   `P_src / P_quadrature` so that total power is preserved to round-off. The rescale
//!   hides nothing: [`ResampleReport::quadrature_power_error`] is the relative power error
//!   before it, and [`ResampleReport::texel_error_estimate`] (on request) the largest change
//!   of a texel, relative to the mean texel value, between k and 2k subtexels.

use super::io;
use super::map::{EnvMap, Texels};
use super::parametrization::Parametrization;
use super::quadrature::for_each_subtexel;
use super::zone::overlap;
use crate::error::HatboxError;
use rayon::prelude::*;
use std::f64::consts::TAU;
use std::path::Path;

/// How a resampling was done and how good it is.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ResampleReport {
    /// The source map's parametrization.
    pub from: Parametrization,
    /// The result's parametrization.
    pub to: Parametrization,
    /// The result's width, texels.
    pub width: usize,
    /// The result's height, texels.
    pub height: usize,
    /// `"exact zone-sector overlap"` or `"midpoint quadrature k x k, rescaled to the source power"`.
    pub method: String,
    /// Subtexels a side for quadrature (0 when exact).
    pub subtexels: usize,
    /// Luminance power of the source, `sum Y Omega`.
    pub power_in: f64,
    /// Luminance power of the result.
    pub power_out: f64,
    /// `|P_quadrature / P_src - 1|` before the rescale (0 when exact).
    pub quadrature_power_error: f64,
    /// `max |texel(k) - texel(2k)| / mean texel`, when asked for.
    pub texel_error_estimate: Option<f64>,
}

/// Options for [`resample`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ResampleOptions {
    /// Subtexels a side for quadrature; `None`: enough that a subtexel is at most a quarter
    /// of a source texel near the equator (at least 4, at most 32).
    pub subtexels: Option<usize>,
    /// Also resample with twice the subtexels and report the largest texel change.
    pub estimate_error: bool,
}

/// Resamples `src` into `to` at `w x h`. The source must be valid (finite, >= 0).
pub fn resample(
    src: &EnvMap,
    to: Parametrization,
    w: usize,
    h: usize,
    options: ResampleOptions,
) -> Result<(EnvMap, ResampleReport), HatboxError> {
    if let Some(b) = src.first_bad_texel() {
        return Err(HatboxError::Invalid(format!("cannot resample: {b}")));
    }
    if w == 0 || h == 0 {
        return Err(HatboxError::Invalid(format!(
            "resample size {w}x{h}: expected at least 1x1"
        )));
    }
    let from = src.parametrization();
    let power_in = src.total_power();
    let rgb = src.texels().channels() == 3;
    let exact = from.has_zone_sector_texels() && to.has_zone_sector_texels();
    let (values, method, k, quad_err, est) = if exact {
        (
            exact_overlap(src, to, w, h),
            "exact zone-sector overlap".to_string(),
            0,
            0.0,
            None,
        )
    } else {
        // Mean texel sides (in radians, sqrt of the mean solid angle) set the default.
        let side = |n: usize| (4.0 * std::f64::consts::PI / n as f64).sqrt();
        let k = options
            .subtexels
            .unwrap_or_else(|| {
                let ratio = side(w * h) / side(src.width() * src.height());
                ((4.0 * ratio).ceil() as usize).clamp(4, 32)
            })
            .max(1);
        let mut v = quadrature(src, to, w, h, k);
        let p_quad = luminance_power(&v, to, w, h, rgb);
        let scale = if p_quad > 0.0 { power_in / p_quad } else { 1.0 };
        v.iter_mut().flatten().for_each(|x| *x *= scale);
        let est = if options.estimate_error {
            let mut v2 = quadrature(src, to, w, h, 2 * k);
            let p2 = luminance_power(&v2, to, w, h, rgb);
            let s2 = if p2 > 0.0 { power_in / p2 } else { 1.0 };
            v2.iter_mut().flatten().for_each(|x| *x *= s2);
            let mean = power_in / (4.0 * std::f64::consts::PI);
            let d = v
                .iter()
                .zip(&v2)
                .map(|(a, b)| (luminance(a, rgb) - luminance(b, rgb)).abs())
                .fold(0.0, f64::max);
            Some(if mean > 0.0 { d / mean } else { 0.0 })
        } else {
            None
        };
        (
            v,
            format!("midpoint quadrature {k} x {k}, rescaled to the source power"),
            k,
            if power_in > 0.0 {
                (p_quad / power_in - 1.0).abs()
            } else {
                0.0
            },
            est,
        )
    };
    let texels = if rgb {
        Texels::RgbF64(values)
    } else {
        Texels::LuminanceF64(values.into_iter().map(|c| c[0]).collect())
    };
    let map = EnvMap::new(to, w, h, texels)?;
    let power_out = map.total_power();
    Ok((
        map,
        ResampleReport {
            from,
            to,
            width: w,
            height: h,
            method,
            subtexels: k,
            power_in,
            power_out,
            quadrature_power_error: quad_err,
            texel_error_estimate: est,
        },
    ))
}

/// Luminance as [`EnvMap::luminance`] computes it: the value itself for a luminance map.
fn luminance(c: &[f64; 3], rgb: bool) -> f64 {
    let w = super::map::LUMINANCE_WEIGHTS;
    if rgb {
        w[0] * c[0] + w[1] * c[1] + w[2] * c[2]
    } else {
        c[0]
    }
}

fn luminance_power(v: &[[f64; 3]], p: Parametrization, w: usize, h: usize, rgb: bool) -> f64 {
    (0..h)
        .map(|j| {
            (0..w)
                .map(|i| luminance(&v[j * w + i], rgb) * p.texel_solid_angle(w, h, i, j))
                .sum::<f64>()
        })
        .sum()
}

/// Row z ranges of a zone-sector grid.
fn row_z(p: Parametrization, h: usize) -> Vec<[f64; 2]> {
    (0..h)
        .map(|j| p.zone_sector(1, h, 0, j).expect("zone-sector grid").z)
        .collect()
}

/// `(source index, destination index, overlap length)` of two partitions of one interval.
fn overlaps(src: &[[f64; 2]], dst: &[[f64; 2]]) -> Vec<(usize, usize, f64)> {
    let mut order: Vec<usize> = (0..dst.len()).collect();
    order.sort_by(|&a, &b| dst[a][0].total_cmp(&dst[b][0]));
    let mut out = Vec::new();
    for (s, iv) in src.iter().enumerate() {
        let start = order.partition_point(|&d| dst[d][1] <= iv[0]);
        for &d in &order[start..] {
            if dst[d][0] >= iv[1] {
                break;
            }
            let o = overlap(*iv, dst[d]);
            if o > 0.0 {
                out.push((s, d, o));
            }
        }
    }
    out
}

fn exact_overlap(src: &EnvMap, to: Parametrization, w: usize, h: usize) -> Vec<[f64; 3]> {
    let (sw, sh) = (src.width(), src.height());
    let phi = |n: usize| -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| [TAU * i as f64 / n as f64, TAU * (i + 1) as f64 / n as f64])
            .collect()
    };
    let phi_ov = overlaps(&phi(sw), &phi(w));
    let z_ov = overlaps(&row_z(src.parametrization(), sh), &row_z(to, h));
    // Per source row: power per unit z in each destination column.
    let rows: Vec<Vec<[f64; 3]>> = (0..sh)
        .into_par_iter()
        .map(|j| {
            let mut r = vec![[0.0; 3]; w];
            for &(i, d, o) in &phi_ov {
                let c = src.rgb(i, j);
                for k in 0..3 {
                    r[d][k] += c[k] * o;
                }
            }
            r
        })
        .collect();
    let mut out = vec![[0.0f64; 3]; w * h];
    for &(j, d, o) in &z_ov {
        let row = &mut out[d * w..(d + 1) * w];
        for (acc, r) in row.iter_mut().zip(&rows[j]) {
            for k in 0..3 {
                acc[k] += r[k] * o;
            }
        }
    }
    out.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (i, c) in row.iter_mut().enumerate() {
            let omega = to.texel_solid_angle(w, h, i, j);
            c.iter_mut().for_each(|x| *x /= omega);
        }
    });
    out
}

fn quadrature(src: &EnvMap, to: Parametrization, w: usize, h: usize, k: usize) -> Vec<[f64; 3]> {
    let mut out = vec![[0.0f64; 3]; w * h];
    out.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        for (i, c) in row.iter_mut().enumerate() {
            let mut acc = [0.0; 3];
            for_each_subtexel(to, w, h, i, j, k, &mut |o| {
                let l = src.lookup_rgb(o);
                for q in 0..3 {
                    acc[q] += l[q];
                }
            });
            let n = (k * k) as f64;
            *c = [acc[0] / n, acc[1] / n, acc[2] / n];
        }
    });
    out
}

/// The default destination size: the same texel count in the destination's aspect
/// (W x W/2 for the cylindrical maps, sqrt(W H) a side for the octahedral one).
pub fn default_size(src_w: usize, src_h: usize, to: Parametrization) -> (usize, usize) {
    let n = (src_w * src_h) as f64;
    match to.aspect() {
        1 => {
            let s = n.sqrt().round().max(1.0) as usize;
            (s, s)
        }
        _ => {
            let h = (n / 2.0).sqrt().round().max(1.0) as usize;
            (2 * h, h)
        }
    }
}

/// `hatbox envmap convert IN OUT --to P [--size WxH] [--from P]`: loads IN (.hdr or .exr; its
/// parametrization `from`, or guessed from the aspect: 2:1 lat-long, 1:1 octahedral),
/// resamples it into `to` and writes OUT (.hdr, .exr, or .png for a tone-mapped preview).
pub fn convert(
    input: &Path,
    output: &Path,
    to: Parametrization,
    size: Option<(usize, usize)>,
    from: Option<Parametrization>,
    options: ResampleOptions,
) -> Result<ResampleReport, HatboxError> {
    let src = io::load(input, from)?;
    let (w, h) = size.unwrap_or_else(|| default_size(src.width(), src.height(), to));
    let (map, report) = resample(&src, to, w, h, options).map_err(|e| match e {
        HatboxError::Invalid(m) => HatboxError::input(input, "texels", m),
        e => e,
    })?;
    io::save(&map, output)?;
    Ok(report)
}
