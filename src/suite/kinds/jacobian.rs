//! The `jacobian` check kind: one map's area element and texel solid angles
//! ([`crate::checks::jacobian`]), one row per bound, plus `texels-WxH` rows for the grids a
//! suite names, and the area-element and per-row texel pictures.
//!
//! Rows carry `max_rel_dev_4pi`, `bound` and `grid` on the area-element row, `texel_ratio`
//! and `grid` on each `texels-...` row, and `max_anisotropy` on the informational
//! `distortion-WxH` row (texel shape, [`crate::checks::distortion`]); claims C1 and C2 read
//! the same figures typed ([`Figures::AreaElement`], [`Figures::TexelRatio`],
//! [`Figures::Distortion`]).

use crate::checks::distortion::{default_grid, texel_distortion};
use crate::checks::jacobian::{
    deviation_map, jacobian_check, pole_deviation_map, Grid, JacobianConfig, JacobianReport,
    AREA_ELEMENT_BOUND,
};
use crate::error::HatboxError;
use crate::figures::{Artifact, Heatmap, LinePlot, Plot, Series};
use crate::maps::{by_name, Smoothness, SphereMap};
use crate::results::Outcome;
use crate::suite::evidence::Figures;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::{CheckKind, RunContext, UnitOutput};
use crate::suite::test_spec::TestSpec;
use serde_json::json;
use std::time::Instant;

/// The jacobian kind.
pub struct JacobianKind;

/// `|max/min texel solid angle - expected|` is held to this, relative: the equal-area maps
/// expect 1, lat-long `cot(pi / 2H)` (the product-of-sines form of its polar and equatorial
/// rows; 162.97 at H = 256, 1303.8 at H = 2048, CLAIMS.md C2).
pub const TEXEL_RATIO_BOUND: f64 = 1e-12;

/// Max over min texel solid angle of a W x H grid of `map`, and the ratio it should have.
pub fn texel_ratio(map: &dyn SphereMap, w: usize, h: usize) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    // Columns of the cylindrical maps share a row's solid angle, but the octahedral one's do
    // not have to: visit every texel unless the grid is large, then every 7th column.
    let step = if w * h > 1 << 22 { 7 } else { 1 };
    for j in 0..h {
        for i in (0..w).step_by(step) {
            let a = map.texel_solid_angle(w, h, i, j);
            lo = lo.min(a);
            hi = hi.max(a);
        }
    }
    let expected = if map.is_equal_area() {
        1.0
    } else {
        1.0 / (std::f64::consts::PI / (2.0 * h as f64)).tan()
    };
    (hi / lo, expected)
}

impl CheckKind for JacobianKind {
    fn kind(&self) -> &'static str {
        "jacobian"
    }

    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let start = Instant::now();
        let name = unit
            .subject
            .map()
            .ok_or_else(|| HatboxError::Invalid(format!("unit {}: no map", unit.id)))?;
        let map = by_name(name)?;
        let divisions = unit
            .tests
            .iter()
            .find_map(|t| match t {
                TestSpec::AreaElement { w, h } => Some((*w).max(*h) as usize),
                _ => None,
            })
            .unwrap_or(Grid::default().divisions)
            .clamp(8, 4096);
        let report = ctx.cached(&format!("jacobian-report:{divisions}"), || {
            let config = JacobianConfig {
                grid: Grid {
                    divisions,
                    ..Grid::default()
                },
                ..JacobianConfig::default()
            };
            Ok(jacobian_check(&config))
        })?;
        let mut out = UnitOutput {
            artifacts: pictures(map.as_ref()),
            ..UnitOutput::default()
        };
        bound_rows(unit, &report, name, divisions, start, &mut out)?;
        texel_rows(unit, map.as_ref(), start, &mut out);
        distortion_row(unit, map.as_ref(), start, &mut out);
        Ok(out)
    }
}

/// One row per bound the jacobian check held map `name` to; the resolved area-element row
/// carries the figure claim C1 reads.
fn bound_rows(
    unit: &PlannedUnit,
    report: &JacobianReport,
    name: &str,
    divisions: usize,
    start: Instant,
    out: &mut UnitOutput,
) -> Result<(), HatboxError> {
    let seconds = start.elapsed().as_secs_f64();
    let m = report
        .maps
        .iter()
        .find(|m| m.map == name)
        .ok_or_else(|| HatboxError::Invalid(format!("jacobian report has no map {name}")))?;
    let grid = format!("{divisions}x{divisions}");
    let prefix = format!("{name}/");
    for b in report.bounds.iter().filter(|b| b.id.starts_with(&prefix)) {
        let test = &b.id[prefix.len()..];
        let mut row = unit.result(test);
        row.seconds = seconds;
        row.outcome = if b.passed {
            Outcome::Accept
        } else {
            Outcome::Reject
        };
        row.metrics.insert("value".into(), json!(b.value));
        row.metrics.insert("limit".into(), json!(b.limit));
        if test == "max_rel_dev_analytic_resolved" {
            row.threshold = Some(AREA_ELEMENT_BOUND);
            row.metrics
                .insert("max_rel_dev_analytic".into(), json!(b.value));
            row.metrics.insert(
                "max_rel_dev_analytic_at".into(),
                json!(m.max_rel_dev_analytic_resolved_at),
            );
            row.metrics.insert("grid".into(), json!(grid));
        }
        if test == "max_rel_dev_4pi_resolved" {
            row.threshold = Some(AREA_ELEMENT_BOUND);
            row.metrics.insert("max_rel_dev_4pi".into(), json!(b.value));
            row.metrics
                .insert("bound".into(), json!(AREA_ELEMENT_BOUND));
            row.metrics.insert("grid".into(), json!(grid));
            row.metrics
                .insert("max_rel_dev_4pi_at".into(), json!(m.max_rel_dev_4pi_at));
            if let Some(value) = b.value {
                out.figures.push((
                    row.id.clone(),
                    Figures::AreaElement {
                        max_rel_dev_4pi: value,
                        bound: AREA_ELEMENT_BOUND,
                        grid: grid.clone(),
                    },
                ));
            }
        }
        out.results.push(row);
    }
    Ok(())
}

/// A `texels-WxH` row for every grid the unit names, with the figure claim C2 reads.
fn texel_rows(unit: &PlannedUnit, map: &dyn SphereMap, start: Instant, out: &mut UnitOutput) {
    for t in &unit.tests {
        let TestSpec::Texels { w, h } = t else {
            continue;
        };
        let (w, h) = (*w as usize, *h as usize);
        let (ratio, expected) = texel_ratio(map, w, h);
        let dev = (ratio / expected - 1.0).abs();
        let mut row = unit.result(&t.name());
        row.seconds = start.elapsed().as_secs_f64();
        row.threshold = Some(TEXEL_RATIO_BOUND);
        row.outcome = if dev <= TEXEL_RATIO_BOUND {
            Outcome::Accept
        } else {
            Outcome::Reject
        };
        row.metrics.insert("texel_ratio".into(), json!(ratio));
        row.metrics.insert("expected_ratio".into(), json!(expected));
        row.metrics.insert("grid".into(), json!(format!("{w}x{h}")));
        row.metrics.insert("bound".into(), json!(TEXEL_RATIO_BOUND));
        out.figures.push((
            row.id.clone(),
            Figures::TexelRatio {
                grid: format!("{w}x{h}"),
                ratio,
            },
        ));
        out.results.push(row);
    }
}

/// The informational `distortion-WxH` row: equal area is not equal shape (CLAIMS.md,
/// "Shape"), reported, not gated.
fn distortion_row(unit: &PlannedUnit, map: &dyn SphereMap, start: Instant, out: &mut UnitOutput) {
    let (w, h) = default_grid(map);
    let d = texel_distortion(map, w, h);
    let mut row = unit.result(&format!("distortion-{w}x{h}"));
    row.seconds = start.elapsed().as_secs_f64();
    row.set_informational();
    row.metrics.insert("grid".into(), json!(format!("{w}x{h}")));
    row.metrics
        .insert("max_anisotropy".into(), json!(d.max_anisotropy));
    row.metrics
        .insert("max_anisotropy_theta".into(), json!(d.max_at_theta));
    row.metrics
        .insert("median_anisotropy".into(), json!(d.median_anisotropy));
    row.metrics.insert(
        "fraction_anisotropy_above_4".into(),
        json!(d.fraction_above_4),
    );
    out.figures.push((row.id.clone(), Figures::Distortion(d)));
    out.results.push(row);
}

/// The relative deviation of the finite-difference area element from the analytic one over
/// (u, v) on a log colour scale (where the check is tight and where loose), the analytic
/// area element itself in units of 4 pi for a map that is not equal-area (an equal-area
/// map's is 1 everywhere, a blank picture), and the texel solid angle per row of a
/// 512-wide grid in units of the equal-area texel 4 pi / (W H).
fn pictures(map: &dyn SphereMap) -> Vec<Artifact> {
    let (nx, ny) = (128usize, 64usize);
    // A cylindrical map's poles are the edges v = 0, 1: its rows go by the distance to the
    // nearer pole on a log axis, down to the check grid's 1e-7 from a pole, where the
    // differences loosen; other maps on the plain (u, v) square.
    let by_pole = matches!(
        map.facts().smoothness,
        Smoothness::Cylindrical | Smoothness::Entire
    );
    let closest = 1e-7;
    let deviation = if by_pole {
        pole_deviation_map(map, nx, ny, closest)
    } else {
        deviation_map(map, nx, ny)
    };
    let largest = deviation
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let (y_label, y_range, rows) = if by_pole {
        (
            "distance to the nearer pole, min(v, 1 - v)",
            (closest, 0.5),
            format!("{ny} rows of distance {closest:.0e} to 1/2 from the nearer pole (v or 1 - v, the larger deviation of the two)"),
        )
    } else {
        ("v", (0.0, 1.0), format!("{ny} rows of v"))
    };
    let mut out = vec![Artifact {
        name: "area-element-deviation".into(),
        caption: format!(
            "{}: relative deviation |J_fd / J - 1| of the area element by Richardson-extrapolated finite differences of the map from the analytic J = |dF/du x dF/dv|, on {nx} columns of u and {rows}; log colour scale, largest {largest:.1e} against the C1 bound {AREA_ELEMENT_BOUND:.0e}. Dark: the differences agree to round-off; brighter: looser, as where a stencil must shrink near a pole or fold. Grey: no stencil fits (on a kink).",
            map.name()
        ),
        plot: Plot::Heatmap(Heatmap {
            title: format!("{}: |J_fd / J - 1|", map.name()),
            x_label: "u".into(),
            y_label: y_label.into(),
            value_label: "|J_fd / J - 1| (relative)".into(),
            nx,
            ny,
            values: deviation,
            x_range: (0.0, 1.0),
            y_range,
            centre: None,
            log: true,
            log_y: by_pole,
        }),
    }];
    if !map.is_equal_area() {
        let mut values = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let (u, v) = ((i as f64 + 0.5) / nx as f64, (j as f64 + 0.5) / ny as f64);
                values.push(map.area_element(u, v) / (4.0 * std::f64::consts::PI));
            }
        }
        out.push(Artifact {
            name: "area-element".into(),
            caption: format!(
                "{}: analytic area element |dF/du x dF/dv| over (u, v), in units of 4 pi (1 = equal-area)",
                map.name()
            ),
            plot: Plot::Heatmap(Heatmap {
                title: format!("{}: area element / 4 pi", map.name()),
                x_label: "u".into(),
                y_label: "v".into(),
                value_label: "J / 4 pi".into(),
                nx,
                ny,
                values,
                x_range: (0.0, 1.0),
                y_range: (0.0, 1.0),
                centre: Some(1.0),
                log: false,
                log_y: false,
            }),
        });
    }
    let w = 512usize;
    let h = w / map.aspect();
    let unit_texel = 4.0 * std::f64::consts::PI / (w * h) as f64;
    let rows: Vec<(f64, f64)> = (0..h)
        .map(|j| (j as f64, map.texel_solid_angle(w, h, 0, j) / unit_texel))
        .collect();
    out.push(
        Artifact {
            name: "texel-rows".into(),
            caption: format!(
                "{}: exact solid angle of the texels of column 0, {w}x{h} grid, per row, in units of 4 pi / (W H)",
                map.name()
            ),
            plot: Plot::Lines(LinePlot {
                title: format!("{}: texel solid angle per row", map.name()),
                x_label: "row j".into(),
                y_label: "solid angle x W H / 4 pi".into(),
                series: vec![Series {
                    label: map.name().into(),
                    points: rows,
                }],
                log_x: false,
                log_y: false,
            }),
        });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::maps::{EqualAreaCylindrical, EqualAreaOctahedral, LatLong};

    #[test]
    fn texel_ratios_match_their_closed_forms() {
        let (r, e) = texel_ratio(&LatLong, 512, 256);
        assert!((r / 162.97 - 1.0).abs() < 1e-3 && (r / e - 1.0).abs() < 1e-12);
        let (r, e) = texel_ratio(&EqualAreaCylindrical, 512, 256);
        assert!(e == 1.0 && (r - 1.0).abs() < 1e-12);
        let (r, _) = texel_ratio(&EqualAreaOctahedral, 64, 64);
        assert!((r - 1.0).abs() < 1e-12);
    }
}
