//! The area-element check (CLAIMS.md C1, C2): for each map, the area element
//! `|dF/du x dF/dv|` measured by finite differences of `forward_f64` against the analytic one
//! and against 4 pi, the exact texel solid angles, and each map-based sampler's pdf against
//! `1 / area_element`.
//!
//! # Method
//!
//! Both partial derivatives come from Richardson-extrapolated difference quotients
//! (`richardson`); the stencil stays inside `[0, 1]^2` and inside one smooth piece of the map,
//! one-sided near the square's edges and the octahedral folds (`smoothness`). The grid
//! ([`Grid`]) is an odd, evenly spaced lattice plus points within 1e-7 of the poles, the seam
//! and the folds.
//!
//! # Deviation from the analytic element
//!
//! `|J_fd - J| / max(J, ANALYTIC_FLOOR)`: relative wherever the analytic element `J` exceeds
//! [`ANALYTIC_FLOOR`] = `4 pi * 1e-12` (a trillionth of the mean element), absolute in units of
//! that floor below it. The floor only matters where `J` is zero or within round-off of zero
//! (the lat-long map exactly at a pole); at the grid's closest points to the lat-long poles
//! (1e-9 away) `J = 2 pi^2 sin(pi v)` is still 6e-8, so the figure stays relative there.
//!
//! # Resolution
//!
//! A difference quotient resolves no better than the absolute round-off of `forward` over its
//! step, and next to a pole or a fold junction the step must stay below the distance to it.
//! The cylindrical maps keep (x, y) relatively accurate at the poles (`2 sqrt(v (1 - v))`,
//! `sin(pi v)`), so every one of their points resolves. The octahedral map, computed as in
//! pbrt-v4 (`a = 2u - 1`, `r = 1 - |1 - (|a| + |b|)|`), carries only ~1e-16 absolute precision
//! in (x, y). Steps that are multiples of 2^-50 (`smoothness::STEP_QUANTUM`) keep its first
//! affine steps exact, so at its poles the deviation stays near 1e-11 even 1e-9 away, though
//! Richardson's error estimate there (which sees the round-off of the tiny steps) does not
//! certify it; at its fold junctions (the edge midpoints), where the smooth piece around a
//! nearby point is a wedge thinner than the distance in both directions, the deviation itself
//! reaches ~4e-8 at 1e-9 away.
//!
//! So each point carries Richardson's error estimate, and is *resolved* when that estimate,
//! relative to J, is at most [`RESOLUTION`]. The gates are: the largest deviation over resolved
//! points; that unresolved points occur only within [`VERTEX_ZONE`] of a pole or fold junction
//! (anywhere else they would mean an unmodelled kink); and that at unresolved points the
//! deviation stays within [`CONSISTENCY`] times the estimate. The all-points maxima are
//! reported beside them.

mod deviations;
mod richardson;
mod smoothness;
mod texels;

pub use deviations::{deviation_map, pole_deviation_map};
pub use smoothness::Grid;

use crate::geometry::{cross, norm};
use crate::maps::SphereMap;
use crate::samplers::{Sampler, SamplerEntry};
use deviations::Deviations;
use rayon::prelude::*;
use smoothness::{stencil, Axis, Smoothness};
use std::f64::consts::PI;
use texels::{texel_stats, TexelStats};

const FOUR_PI: f64 = 4.0 * PI;

/// Below this analytic element, deviations are measured in units of it (see the module doc).
pub const ANALYTIC_FLOOR: f64 = FOUR_PI * 1e-12;
/// CLAIMS.md C1: the finite-difference element must match the analytic one, and an
/// equal-area map's must match 4 pi, to this relative deviation in f64.
pub const AREA_ELEMENT_BOUND: f64 = 1e-9;
/// A point is resolved when Richardson's error estimate, relative to J, is at most this.
pub const RESOLUTION: f64 = 1e-10;
/// Unresolved points are allowed only this close to a pole or fold junction of the map
/// (distance in the square).
pub const VERTEX_ZONE: f64 = 1e-6;
/// At an unresolved point, the deviation must be at most this many error estimates.
pub const CONSISTENCY: f64 = 4.0;
/// An equal-area map's texels must all subtend the same solid angle to this relative spread.
pub const EQUAL_TEXEL_BOUND: f64 = 1e-12;
/// Texel solid angles must sum to 4 pi to this relative deviation.
pub const TEXEL_SUM_BOUND: f64 = 1e-12;
/// A map-based sampler's pdf must equal `1 / area_element` to this relative deviation: a pdf
/// computed in f64 from a direction rounds at ~1e-16 per step; 1e-9 leaves room for the
/// amplification of that by `1 / sin(theta)` at the grid's points nearest the poles.
pub const PDF_BOUND: f64 = 1e-9;
/// The relative tolerance to which CLAIMS.md quotes a map's texel ratios
/// (`maps::MapFacts::texel_ratios`, C2 for lat-long).
pub const TEXEL_RATIO_TOLERANCE: f64 = 1e-3;
/// Texel grid widths; the height is `width / aspect` (so 512x256 and 4096x2048 for the
/// cylindrical maps, 512x512 and 4096x4096 for the octahedral one).
pub const TEXEL_WIDTHS: [usize; 2] = [512, 4096];
/// `theta_max` given to samplers that need one, when building them to read their pdf: the
/// catalog's listing value.
pub const DEFAULT_THETA_MAX: f64 = crate::samplers::LISTING_THETA_MAX;

/// What to run: the grid and the texel sizes whose sums are checked.
#[derive(Clone, Debug, serde::Serialize)]
pub struct JacobianConfig {
    /// Where the area element is compared.
    pub grid: Grid,
    /// Grid widths at which the texel solid angles are summed (height = width / aspect).
    pub texel_sum_widths: Vec<usize>,
}

impl Default for JacobianConfig {
    fn default() -> Self {
        JacobianConfig {
            grid: Grid::default(),
            texel_sum_widths: vec![2, 6, 512, 1000, 4096],
        }
    }
}

/// The whole check: one entry a map, then every bound with its verdict.
#[derive(Clone, Debug, serde::Serialize)]
pub struct JacobianReport {
    /// What was run.
    pub config: JacobianConfig,
    /// [`ANALYTIC_FLOOR`], the denominator's floor of the relative deviations.
    pub analytic_floor: f64,
    /// One entry a map of the registry.
    pub maps: Vec<MapJacobian>,
    /// Samplers that could not be built, or that name a map that does not exist.
    pub sampler_errors: Vec<SamplerError>,
    /// Every bound, with its verdict.
    pub bounds: Vec<Bound>,
    /// Every bound held.
    pub passed: bool,
}

/// One map's figures: its finite-difference area element against the analytic one, its
/// texel solid angles, and the pdfs of the samplers through it.
#[derive(Clone, Debug, serde::Serialize)]
pub struct MapJacobian {
    /// The map's registry name.
    pub map: String,
    /// Whether the registry states the map equal-area (area element 4 pi everywhere).
    pub equal_area: bool,
    /// Grid points evaluated.
    pub points: usize,
    /// Grid points skipped for lying within 1e-12 of a fold.
    pub skipped_points: usize,
    /// Points where the finite-difference element was not finite (a defect if nonzero).
    pub non_finite_points: usize,
    /// Over every point: `max |J_fd - J| / max(J, floor)`.
    pub max_rel_dev_analytic: f64,
    /// Where that maximum is, (u, v).
    pub max_rel_dev_analytic_at: [f64; 2],
    /// Richardson's error estimate of `J_fd` there (relative, like the deviation).
    pub fd_error_estimate_at_max: f64,
    /// The same maximum over the points where both derivatives had room for a central
    /// stencil: what the map's round-off allows, apart from the one-sided stencils' own error.
    pub max_rel_dev_analytic_central: f64,
    /// The same maximum over resolved points only (the gated figure).
    pub max_rel_dev_analytic_resolved: f64,
    /// Where that maximum is, (u, v).
    pub max_rel_dev_analytic_resolved_at: [f64; 2],
    /// For the equal-area maps, `max |J_fd / 4 pi - 1|` over every point.
    pub max_rel_dev_4pi: Option<f64>,
    /// Where that maximum is, (u, v).
    pub max_rel_dev_4pi_at: Option<[f64; 2]>,
    /// For the equal-area maps, `max |J_fd / 4 pi - 1|` over resolved points.
    pub max_rel_dev_4pi_resolved: Option<f64>,
    /// Points whose error estimate exceeds [`RESOLUTION`].
    pub unresolved_points: usize,
    /// The largest distance of an unresolved point from a pole or fold junction.
    pub unresolved_max_vertex_distance: Option<f64>,
    /// The largest deviation over error estimate among the unresolved points.
    pub unresolved_max_dev_over_estimate: Option<f64>,
    /// The two texel grids `texel_ratio_*` were computed on, `[width, height]`.
    pub texel_grids: [[usize; 2]; 2],
    /// The ratios the map registry states on those grids (`maps::MapFacts::texel_ratios`),
    /// which the check must reproduce; not part of the report.
    #[serde(skip)]
    pub stated_texel_ratios: [Option<f64>; 2],
    /// Largest over smallest texel solid angle, on the first of `texel_grids`.
    pub texel_ratio_512x256: f64,
    /// The same on the second of `texel_grids`.
    pub texel_ratio_4096x2048: f64,
    /// The sum of the exact texel solid angles at each of the config's widths.
    pub texel_sums: Vec<TexelSum>,
    /// The samplers that push uniform (u, v) through this map.
    pub samplers: Vec<SamplerPdf>,
}

/// The exact texel solid angles of one grid, summed: 4 pi for a map that covers the sphere
/// once.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TexelSum {
    /// Grid width in texels.
    pub width: usize,
    /// Grid height in texels.
    pub height: usize,
    /// The sum, steradians.
    pub sum: f64,
    /// `|sum / 4 pi - 1|`.
    pub rel_dev_4pi: f64,
}

/// A sampler that pushes uniform (u, v) through this map: its declared (true) pdf at
/// `forward(u, v)` against `1 / area_element(u, v)` over the grid.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SamplerPdf {
    /// The sampler's catalog name.
    pub sampler: String,
    /// Whether it is a known defect; its pdf is then the true density it has, held to the
    /// same bound.
    pub known_defect: bool,
    /// `max |pdf * area_element - 1|`, over the points where the sampler gives a pdf.
    pub max_rel_dev_pdf: Option<f64>,
    /// Where that maximum is, (u, v).
    pub max_rel_dev_pdf_at: Option<[f64; 2]>,
    /// Points where `pdf` returned `None` or a non-finite value.
    pub points_without_pdf: usize,
}

/// A sampler that could not be built with default parameters, or that names a map the
/// catalog does not have.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SamplerError {
    /// The sampler's catalog name.
    pub sampler: String,
    /// What went wrong.
    pub error: String,
}

/// One bound: what was measured, the limit, and whether it held.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Bound {
    /// `<map>/<figure>` or `<map>/sampler/<sampler>/<figure>`, e.g.
    /// `lat-long/fd_points_finite`.
    pub id: String,
    /// The figure measured.
    pub value: Option<f64>,
    /// The limit it is held to, as text (`<= 1e-9 over points resolved to ...`).
    pub limit: String,
    /// Whether it held.
    pub passed: bool,
}

/// Runs the check on [`crate::maps::catalog`] and [`crate::samplers::catalog`].
pub fn jacobian_check(config: &JacobianConfig) -> JacobianReport {
    let samplers = build_with_defaults(&crate::samplers::catalog());
    jacobian_check_with(&crate::maps::catalog(), &samplers, config)
}

/// Builds every entry at its listing parameters ([`SamplerEntry::listing_params`]: a needed
/// `theta_max` or lobe parameter at the catalog's listing value), keeping the error of any
/// that fails.
pub fn build_with_defaults(
    entries: &[SamplerEntry],
) -> Vec<Result<Box<dyn Sampler>, SamplerError>> {
    entries
        .iter()
        .map(|entry| {
            (entry.build)(&entry.listing_params()).map_err(|e| SamplerError {
                sampler: entry.name.to_string(),
                error: e.to_string(),
            })
        })
        .collect()
}

/// Runs the check on the given maps and samplers (built, or the error of building them).
/// Samplers whose `info().map` names none of `maps` are skipped, unless the name is not in
/// [`crate::maps::catalog`] at all, which is an error.
pub fn jacobian_check_with(
    maps: &[Box<dyn SphereMap>],
    samplers: &[Result<Box<dyn Sampler>, SamplerError>],
    config: &JacobianConfig,
) -> JacobianReport {
    let known_maps = crate::maps::names();
    let mut built: Vec<&dyn Sampler> = Vec::new();
    let mut sampler_errors = Vec::new();
    for s in samplers {
        match s {
            Ok(s) => {
                if let Some(m) = s.info().map {
                    if !known_maps.contains(&m) {
                        sampler_errors.push(SamplerError {
                            sampler: s.info().name.clone(),
                            error: format!("names map '{m}', which is not in the map catalog"),
                        });
                    }
                }
                built.push(s.as_ref());
            }
            Err(e) => sampler_errors.push(e.clone()),
        }
    }

    let mut results = Vec::new();
    for map in maps {
        let on_map: Vec<&dyn Sampler> = built
            .iter()
            .copied()
            .filter(|s| s.info().map == Some(map.name()))
            .collect();
        results.push(check_map(map.as_ref(), &on_map, config));
    }
    let bounds = bounds(&results, &sampler_errors);
    let passed = bounds.iter().all(|b| b.passed);
    JacobianReport {
        config: config.clone(),
        analytic_floor: ANALYTIC_FLOOR,
        maps: results,
        sampler_errors,
        bounds,
        passed,
    }
}

/// One grid point's finite-difference element.
struct PointResult {
    uv: [f64; 2],
    j_fd: f64,
    fd_error: f64,
    central: bool,
}

/// `|dF/du x dF/dv|` at (u, v), with an error estimate from the two derivatives' estimates
/// (`|e_u x F_v| + |F_u x e_v|` to first order) and whether both stencils were central, or
/// `None` on a kink.
fn fd_area_element(
    map: &dyn SphereMap,
    shape: Smoothness,
    u: f64,
    v: f64,
) -> Option<(f64, f64, bool)> {
    let (su, hu) = stencil(shape, Axis::U, u, v)?;
    let (sv, hv) = stencil(shape, Axis::V, u, v)?;
    let q = smoothness::STEP_QUANTUM;
    let du = richardson::derivative(&|t| map.forward_f64(t, v), u, su, hu, q);
    let dv = richardson::derivative(&|t| map.forward_f64(u, t), v, sv, hv, q);
    let j = norm(cross(du.value, dv.value));
    let err = du.error * norm(dv.value) + norm(du.value) * dv.error;
    let central = su == richardson::Stencil::Central && sv == richardson::Stencil::Central;
    Some((j, err, central))
}

/// The two texel grids of [`TEXEL_WIDTHS`] (height = width / aspect) with their statistics,
/// and the texel sums on the grids of `config.texel_sum_widths` (statistics reused where a
/// grid is one of the two).
fn texel_results(
    map: &dyn SphereMap,
    config: &JacobianConfig,
) -> ([[usize; 2]; 2], Vec<TexelStats>, Vec<TexelSum>) {
    let widths = TEXEL_WIDTHS;
    let grid_of = |w: usize| [w, (w / map.aspect().max(1)).max(1)];
    let texel_grids = [grid_of(widths[0]), grid_of(widths[1])];
    let stats: Vec<TexelStats> = texel_grids
        .iter()
        .map(|&[w, h]| texel_stats(map, w, h))
        .collect();
    let mut sum_grids: Vec<[usize; 2]> = config
        .texel_sum_widths
        .iter()
        .map(|&w| grid_of(w))
        .collect();
    sum_grids.sort();
    sum_grids.dedup();
    let texel_sums: Vec<TexelSum> = sum_grids
        .into_iter()
        .map(|[w, h]| {
            let sum = match texel_grids.iter().position(|g| *g == [w, h]) {
                Some(k) => stats[k].sum,
                None => texel_stats(map, w, h).sum,
            };
            TexelSum {
                width: w,
                height: h,
                sum,
                rel_dev_4pi: (sum / FOUR_PI - 1.0).abs(),
            }
        })
        .collect();
    (texel_grids, stats, texel_sums)
}

/// The whole check of one map: the finite-difference element on the grid against the
/// analytic one (and 4 pi), the texel statistics, and each map-based sampler's pdf.
fn check_map(
    map: &dyn SphereMap,
    samplers: &[&dyn Sampler],
    config: &JacobianConfig,
) -> MapJacobian {
    let shape = map.facts().smoothness;
    let points = config.grid.points(shape);
    let evaluated: Vec<Option<PointResult>> = points
        .par_iter()
        .map(|&[u, v]| {
            fd_area_element(map, shape, u, v).map(|(j_fd, fd_error, central)| PointResult {
                uv: [u, v],
                j_fd,
                fd_error,
                central,
            })
        })
        .collect();

    let d = Deviations::of(map, shape, &evaluated);

    let (texel_grids, stats, texel_sums) = texel_results(map, config);

    let sampler_results = samplers
        .iter()
        .map(|s| sampler_pdf(*s, map, &points))
        .collect();

    let equal_area = map.is_equal_area();
    MapJacobian {
        map: map.name().to_string(),
        equal_area,
        points: points.len(),
        skipped_points: d.skipped,
        non_finite_points: d.non_finite,
        max_rel_dev_analytic: d.all.value,
        max_rel_dev_analytic_at: d.all.at,
        fd_error_estimate_at_max: d.all.estimate,
        max_rel_dev_analytic_central: d.central.value,
        max_rel_dev_analytic_resolved: d.resolved.value,
        max_rel_dev_analytic_resolved_at: d.resolved.at,
        max_rel_dev_4pi: equal_area.then_some(d.all_4pi.value),
        max_rel_dev_4pi_at: equal_area.then_some(d.all_4pi.at),
        max_rel_dev_4pi_resolved: equal_area.then_some(d.resolved_4pi.value),
        unresolved_points: d.unresolved,
        unresolved_max_vertex_distance: d.unresolved_distance,
        unresolved_max_dev_over_estimate: d.unresolved_ratio,
        texel_grids,
        stated_texel_ratios: texel_grids.map(|g| {
            let stated = map.facts().texel_ratios;
            stated.iter().find(|t| t.grid == g).map(|t| t.ratio)
        }),
        texel_ratio_512x256: stats[0].max / stats[0].min,
        texel_ratio_4096x2048: stats[1].max / stats[1].min,
        texel_sums,
        samplers: sampler_results,
    }
}

fn sampler_pdf(sampler: &dyn Sampler, map: &dyn SphereMap, points: &[[f64; 2]]) -> SamplerPdf {
    let mut max: Option<(f64, [f64; 2])> = None;
    let mut without = 0;
    for &[u, v] in points {
        let pdf = sampler.pdf(map.forward_f64(u, v));
        match pdf {
            Some(p) if p.is_finite() => {
                let dev = (p * map.area_element(u, v) - 1.0).abs();
                if max.is_none_or(|(m, _)| dev > m) {
                    max = Some((dev, [u, v]));
                }
            }
            _ => without += 1,
        }
    }
    SamplerPdf {
        sampler: sampler.info().name.clone(),
        known_defect: sampler.info().defect.is_some(),
        max_rel_dev_pdf: max.map(|m| m.0),
        max_rel_dev_pdf_at: max.map(|m| m.1),
        points_without_pdf: without,
    }
}

fn bound(id: String, value: Option<f64>, limit: String, ok: bool) -> Bound {
    Bound {
        id,
        value,
        limit,
        passed: ok,
    }
}

/// Every bound the check holds the maps to, one row each.
fn bounds(maps: &[MapJacobian], sampler_errors: &[SamplerError]) -> Vec<Bound> {
    let mut out = Vec::new();
    for m in maps {
        let name = &m.map;
        out.push(bound(
            format!("{name}/fd_points_finite"),
            Some(m.non_finite_points as f64),
            "== 0".into(),
            m.non_finite_points == 0,
        ));
        out.push(bound(
            format!("{name}/max_rel_dev_analytic_resolved"),
            Some(m.max_rel_dev_analytic_resolved),
            format!("<= {AREA_ELEMENT_BOUND:e} over points resolved to {RESOLUTION:e}"),
            m.max_rel_dev_analytic_resolved <= AREA_ELEMENT_BOUND,
        ));
        if let Some(d) = m.max_rel_dev_4pi_resolved {
            out.push(bound(
                format!("{name}/max_rel_dev_4pi_resolved"),
                Some(d),
                format!("<= {AREA_ELEMENT_BOUND:e} over points resolved to {RESOLUTION:e}"),
                d <= AREA_ELEMENT_BOUND,
            ));
        }
        if m.unresolved_points > 0 {
            let d = m.unresolved_max_vertex_distance.unwrap_or(f64::INFINITY);
            out.push(bound(
                format!("{name}/unresolved_only_near_vertices"),
                Some(d),
                format!(
                    "{} unresolved points, all within {VERTEX_ZONE:e} of a pole or fold junction",
                    m.unresolved_points
                ),
                d <= VERTEX_ZONE,
            ));
            let ratio = m.unresolved_max_dev_over_estimate.unwrap_or(f64::INFINITY);
            out.push(bound(
                format!("{name}/unresolved_within_estimate"),
                Some(ratio),
                format!("deviation <= {CONSISTENCY} x error estimate at unresolved points"),
                ratio <= CONSISTENCY,
            ));
        }
        let ratios = [m.texel_ratio_512x256, m.texel_ratio_4096x2048];
        for (k, ratio) in ratios.into_iter().enumerate() {
            let [w, h] = m.texel_grids[k];
            let id = format!("{name}/texel_ratio_{w}x{h}");
            if m.equal_area {
                let dev = (ratio - 1.0).abs();
                let lim = format!("|ratio - 1| <= {EQUAL_TEXEL_BOUND:e}");
                out.push(bound(id, Some(ratio), lim, dev <= EQUAL_TEXEL_BOUND));
            } else if let Some(want) = m.stated_texel_ratios[k] {
                let dev = (ratio / want - 1.0).abs();
                let lim = format!("{want} to {TEXEL_RATIO_TOLERANCE:e} relative (CLAIMS.md C2)");
                out.push(bound(id, Some(ratio), lim, dev <= TEXEL_RATIO_TOLERANCE));
            }
        }
        for t in &m.texel_sums {
            out.push(bound(
                format!("{name}/texel_sum_{}x{}", t.width, t.height),
                Some(t.rel_dev_4pi),
                format!("|sum / 4pi - 1| <= {TEXEL_SUM_BOUND:e}"),
                t.rel_dev_4pi <= TEXEL_SUM_BOUND,
            ));
        }
        for s in &m.samplers {
            let ok = s.points_without_pdf == 0 && s.max_rel_dev_pdf.is_some_and(|d| d <= PDF_BOUND);
            out.push(bound(
                format!("{name}/sampler/{}/pdf_vs_area_element", s.sampler),
                s.max_rel_dev_pdf,
                format!("|pdf * area_element - 1| <= {PDF_BOUND:e} at every grid point"),
                ok,
            ));
        }
    }
    for e in sampler_errors {
        out.push(bound(
            format!("sampler/{}/usable", e.sampler),
            None,
            format!(
                "builds with default parameters and names a known map ({})",
                e.error
            ),
            false,
        ));
    }
    out
}

#[cfg(test)]
mod tests;
