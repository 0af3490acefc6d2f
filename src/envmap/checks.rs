//! What the `envmap` check kind measures, as data (no verdicts, no printing).
//!
//! - [`pdf_consistency`]: the pdf returned with a sample against the pdf evaluated at its
//!   direction (max relative difference);
//! - [`pdf_integral`]: the sampler's `direction_pdf` integrated over the sphere, on the
//!   sampler's own grid weighted by the analytic area element (exact for a correct pdf, so it
//!   tests `pdf_dir * J = pdf_uv`) and on an independent equal-solid-angle (phi, z) grid;
//! - [`zero_variance`]: `L / pdf` for the map looked up by the texels that built the table;
//!   constant (to round-off) for the equal-area samplers;
//! - [`lit_texel`]: a single-lit-texel map must be sampled only inside that texel;
//! - exact probabilities for chi-square: of zone sectors under the map's density
//!   ([`map_probabilities_of_zone_sectors`]) and of any partition's cells under a texel sampler
//!   by texel subdivision with an error estimate ([`cell_probabilities_by_subdivision`]).

use super::map::EnvMap;
use super::octahedral_cells::zone_sector_texel_overlaps;
use super::parametrization::ZoneSector;
use super::samplers::EnvSampler;
use super::zone::sector_overlap;
use crate::geometry::Vec3;
use crate::rng::{chunk_rng, stream_id};
use crate::stats::{CellProbabilities, Partition};
use std::f64::consts::PI;

/// `|a - b| / max(|a|, |b|)`, 0 when both are equal (infinite included).
fn rel_diff(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// Returned pdf against evaluated pdf.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PdfConsistency {
    /// Directions drawn.
    pub samples: u64,
    /// The largest `|returned - evaluated| / max(|returned|, |evaluated|)`.
    pub max_rel_diff: f64,
    /// Samples whose relative difference exceeds 1e-12 (a sample that lands, by rounding,
    /// in a neighbouring texel counts here).
    pub(crate) over_1e12: u64,
    /// Samples with a zero, negative or non-finite returned pdf.
    pub bad_pdf: u64,
    pub(crate) worst_direction: Vec3<f64>,
}

/// Draws `n` samples (stream `sampler name`, chunk 0 under `seed`) and compares each
/// returned pdf with `direction_pdf` at the returned direction.
pub fn pdf_consistency(sampler: &dyn EnvSampler, n: u64, seed: u64) -> PdfConsistency {
    let mut rng = chunk_rng(seed, stream_id(sampler.info().name), 0);
    let mut out = PdfConsistency {
        samples: n,
        max_rel_diff: 0.0,
        over_1e12: 0,
        bad_pdf: 0,
        worst_direction: [0.0, 0.0, 1.0],
    };
    for _ in 0..n {
        let (d, p) = sampler.sample_with_pdf(&mut rng);
        if !(p.is_finite() && p > 0.0) {
            out.bad_pdf += 1;
        }
        let r = rel_diff(p, sampler.direction_pdf(d));
        if r > 1e-12 {
            out.over_1e12 += 1;
        }
        if r > out.max_rel_diff || r.is_nan() {
            out.max_rel_diff = r;
            out.worst_direction = d;
        }
    }
    out
}

/// The pdf integrated over the sphere two ways.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PdfIntegral {
    /// `sum over k x k (u, v) midpoints per texel of pdf_dir(F(u, v)) J(u, v) du dv`: exactly
    /// `sum p_ij = 1` (round-off) when `pdf_dir = pdf_uv / J`; `None` for the baseline.
    pub own_grid: Option<f64>,
    /// `(4 pi / N) sum pdf_dir` at the centres of an `n_phi x n_z` grid of equal cells in
    /// (phi, z): independent of the sampler; its error is bounded by `max pdf` times the
    /// solid angle of grid cells cut by texel edges, and for lat-long by the `1/sin` pole.
    pub sphere_grid: f64,
    pub(crate) sphere_grid_cells: [usize; 2],
}

/// See [`PdfIntegral`].
pub fn pdf_integral(sampler: &dyn EnvSampler, n_phi: usize, n_z: usize) -> PdfIntegral {
    let own_grid = match (sampler.distribution(), sampler.info().parametrization) {
        (Some(dist), Some(param)) => {
            let (w, h, k) = (dist.width(), dist.height(), 2usize);
            let mut acc = 0.0;
            for j in 0..h {
                let mut row = 0.0;
                for b in 0..k {
                    let v = (j as f64 + (b as f64 + 0.5) / k as f64) / h as f64;
                    for i in 0..w {
                        for a in 0..k {
                            let u = (i as f64 + (a as f64 + 0.5) / k as f64) / w as f64;
                            let d = param.forward(u, v);
                            row += sampler.direction_pdf(d) * param.area_element(u, v);
                        }
                    }
                }
                acc += row;
            }
            Some(acc / (w * h * k * k) as f64)
        }
        _ => None,
    };
    let mut acc = 0.0;
    for b in 0..n_z {
        let z = -1.0 + 2.0 * (b as f64 + 0.5) / n_z as f64;
        let r = ((1.0 - z) * (1.0 + z)).sqrt();
        let mut row = 0.0;
        for a in 0..n_phi {
            let (s, c) = (2.0 * PI * (a as f64 + 0.5) / n_phi as f64).sin_cos();
            row += sampler.direction_pdf([r * c, r * s, z]);
        }
        acc += row;
    }
    PdfIntegral {
        own_grid,
        sphere_grid: acc * 4.0 * PI / (n_phi * n_z) as f64,
        sphere_grid_cells: [n_phi, n_z],
    }
}

/// `L / pdf` over samples, for the map's own texel lookup.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ZeroVariance {
    /// Directions drawn.
    pub samples: u64,
    /// `sum Y Omega`, what `L / pdf` estimates.
    pub power: f64,
    /// The mean of `L / pdf` over the samples.
    pub mean: f64,
    /// `(max - min) / power` of `L / pdf` over the samples.
    pub rel_spread: f64,
    /// Standard deviation of one `L / pdf`, over `power`.
    pub rel_std: f64,
}

/// `L(omega) / pdf` with `L` the map's piecewise-constant lookup: for the equal-area
/// samplers every value is `sum Y Omega` (the texel probability is `Y_ij Omega_ij / P` and
/// the density constant on the texel), so `rel_spread` is round-off.
pub fn zero_variance(sampler: &dyn EnvSampler, map: &EnvMap, n: u64, seed: u64) -> ZeroVariance {
    let mut rng = chunk_rng(seed, stream_id(sampler.info().name) ^ 0x7a65_726f, 0);
    let power = map.total_power();
    let (mut lo, mut hi, mut sum, mut sum2) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    for _ in 0..n {
        let (d, p) = sampler.sample_with_pdf(&mut rng);
        let x = map.lookup_luminance(d) / p;
        lo = lo.min(x);
        hi = hi.max(x);
        sum += x;
        sum2 += (x - power) * (x - power);
    }
    let nf = n.max(1) as f64;
    ZeroVariance {
        samples: n,
        power,
        mean: sum / nf,
        rel_spread: (hi - lo) / power,
        rel_std: (sum2 / nf).sqrt() / power,
    }
}

/// Where samples of a single-lit-texel map land.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LitTexelCheck {
    /// The lit texel (i, j).
    pub texel: (usize, usize),
    /// Directions drawn.
    pub samples: u64,
    /// Samples whose direction's texel (by the map's inverse) is not the lit one.
    pub outside: u64,
    pub(crate) first_outside: Option<(Vec3<f64>, (usize, usize))>,
}

/// Draws `n` directions from `sampler` built on `map`, whose only non-zero texel is `texel`,
/// and counts those whose texel, by the map's inverse, is not the lit one: a texel sampler
/// has all its mass on the lit texel.
pub fn lit_texel(
    sampler: &dyn EnvSampler,
    map: &EnvMap,
    texel: (usize, usize),
    n: u64,
    seed: u64,
) -> LitTexelCheck {
    let mut rng = chunk_rng(seed, stream_id(sampler.info().name) ^ 0x006c_6974, 0);
    let mut out = LitTexelCheck {
        texel,
        samples: n,
        outside: 0,
        first_outside: None,
    };
    for _ in 0..n {
        let d = sampler.sample_with_pdf(&mut rng).0;
        let t = map.texel_of(d);
        if t != texel {
            out.outside += 1;
            out.first_outside.get_or_insert((d, t));
        }
    }
    out
}

/// The exact probabilities of zone sectors (phi within [0, 2 pi]) under the map's density
/// `Y / P`: `sum Y_ij |texel_ij and sector| / P` for each of `sectors`, for every
/// parametrization. The total power `P`, a sum over every texel, is summed once for all of
/// them: the chi-square's 73 x 37 cells of a 1024 x 512 lat-long map share one sum of 524288
/// texel solid angles.
pub fn map_probabilities_of_zone_sectors(map: &EnvMap, sectors: &[ZoneSector]) -> Option<Vec<f64>> {
    let power = map.total_power();
    sectors
        .iter()
        .map(|s| Some(map_power_of_zone_sector(map, s)? / power))
        .collect()
}

/// `sum Y_ij |texel_ij and sector|`: the map's power in a zone sector.
fn map_power_of_zone_sector(map: &EnvMap, s: &ZoneSector) -> Option<f64> {
    let p = map.parametrization();
    let (w, h) = (map.width(), map.height());
    if !p.has_zone_sector_texels() {
        // Octahedral: exact polygon overlaps (`octahedral_cells`).
        let acc: f64 = zone_sector_texel_overlaps(w, h, s)
            .iter()
            .map(|&(i, j, f)| map.luminance(i, j) * map.texel_solid_angle(i, j) * f)
            .sum();
        return Some(acc);
    }
    let mut acc = 0.0;
    for j in 0..h {
        let row = p.zone_sector(w, h, 0, j)?;
        if row.z[1] <= s.z[0] || row.z[0] >= s.z[1] {
            continue;
        }
        for i in 0..w {
            let t = p.zone_sector(w, h, i, j)?;
            let o = sector_overlap(&t, s);
            if o > 0.0 {
                acc += map.luminance(i, j) * o;
            }
        }
    }
    Some(acc)
}

/// Cell probabilities of any partition under a texel sampler: each texel's probability is
/// spread evenly over the points of a Fibonacci lattice in the texel's (u, v) square (within a
/// texel every texel sampler is uniform in (u, v)) and given to the cell holding each point.
/// A lattice rather than a k x k grid because grid centres line up with the octahedral map's
/// diagonal meridians, which makes the count error O(1/k) instead of O(log N / N).
/// `max_abs_error` estimates the error as the largest change of a cell between the lattice of
/// at least `points` points and the next larger Fibonacci lattice (whose result is returned).
/// `None` for samplers without a texel table.
pub fn cell_probabilities_by_subdivision(
    sampler: &dyn EnvSampler,
    partition: &dyn Partition,
    points: usize,
) -> Option<CellProbabilities> {
    let dist = sampler.distribution()?;
    let param = sampler.info().parametrization?;
    // Fibonacci lattice (Zaremba; Niederreiter 1992, ch. 5): point m of F_n is
    // ((m + 1/2) / F_n, frac((m F_{n-1} + 1/2) / F_n)).
    let (mut f0, mut f1) = (1usize, 2usize);
    while f1 < points.max(2) {
        (f0, f1) = (f1, f0 + f1);
    }
    let spread = |fa: usize, fb: usize| {
        let lattice: Vec<(f64, f64)> = (0..fb)
            .map(|m| {
                let a = (m as f64 + 0.5) / fb as f64;
                let b = ((m * fa) % fb) as f64 / fb as f64 + 0.5 / fb as f64;
                (a, b)
            })
            .collect();
        let mut p = vec![0.0f64; partition.len()];
        let (w, h) = (dist.width(), dist.height());
        for j in 0..h {
            for i in 0..w {
                let pt = dist.texel_probability(i, j);
                if pt == 0.0 {
                    continue;
                }
                let share = pt / fb as f64;
                for &(a, b) in &lattice {
                    let u = (i as f64 + a) / w as f64;
                    let v = (j as f64 + b) / h as f64;
                    p[partition.cell(param.forward(u, v))] += share;
                }
            }
        }
        p
    };
    let p = spread(f0, f1);
    let p2 = spread(f1, f0 + f1);
    let err = p
        .iter()
        .zip(&p2)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    Some(CellProbabilities {
        p: p2,
        max_abs_error: err,
        method: "Fibonacci-lattice subdivision of texels in (u, v); error: max change between two successive lattices",
    })
}
