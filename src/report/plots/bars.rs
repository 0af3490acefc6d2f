//! Horizontal bars, one a row, with optional whiskers: timing (ns per sample with the spread
//! of the timed batches) and the samples-needed-to-reject chart (log2 N per defect).

use super::{plot_error, short_number, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::{BarChart, RejectChart};
use plotters::prelude::*;

struct Row {
    label: String,
    value: f64,
    whisker: Option<(f64, f64)>,
    colour: RGBColor,
    note: String,
}

const BAR: RGBColor = RGBColor(55, 126, 184);
const CAUGHT: RGBColor = RGBColor(214, 96, 77);
const MISSED: RGBColor = RGBColor(170, 170, 170);

pub fn draw_bars(canvas: &mut Canvas, chart: &BarChart) -> Result<(), HatboxError> {
    let rows: Vec<Row> = chart
        .bars
        .iter()
        .map(|b| Row {
            label: b.label.clone(),
            value: b.value,
            whisker: match (b.low, b.high) {
                (Some(l), Some(h)) => Some((l, h)),
                _ => None,
            },
            colour: BAR,
            note: short_number(b.value),
        })
        .collect();
    hbars(canvas, &chart.title, &chart.y_label, &rows, &|v| {
        short_number(v)
    })
}

pub fn draw_reject(canvas: &mut Canvas, chart: &RejectChart) -> Result<(), HatboxError> {
    let rows: Vec<Row> = chart
        .rows
        .iter()
        .map(|r| match r.log2_samples {
            Some(v) => Row {
                label: r.label.clone(),
                value: v,
                whisker: None,
                colour: CAUGHT,
                note: format!("2^{} = {} samples", short_number(v), short_number(v.exp2())),
            },
            None => Row {
                label: r.label.clone(),
                value: r.log2_max_tried,
                whisker: None,
                colour: MISSED,
                note: format!("not rejected up to 2^{}", short_number(r.log2_max_tried)),
            },
        })
        .collect();
    hbars(
        canvas,
        &chart.title,
        "samples needed to reject (log2 axis: tick k is 2^k samples)",
        &rows,
        &|v| format!("2^{}", short_number(v)),
    )
}

/// Fewest row slots of a bar chart: a chart of few rows keeps bars of the height they would
/// have among this many, with the slots below them empty, not bars that fill the canvas.
pub const MIN_SLOTS: usize = 10;

/// Rows top to bottom in the given order, `ticks` labelling the value axis. plotters'
/// segmented `0..k` has k + 1 segments, so `n` slots use `0..n - 1`; there are at least
/// [`MIN_SLOTS`].
fn hbars(
    canvas: &mut Canvas,
    title: &str,
    x_label: &str,
    rows: &[Row],
    ticks: &dyn Fn(f64) -> String,
) -> Result<(), HatboxError> {
    let n = rows.len().max(MIN_SLOTS);
    // Segment of row i, counted from the bottom.
    let seg = |i: usize| n - 1 - i;
    let x_max = rows
        .iter()
        .flat_map(|r| [r.value, r.whisker.map_or(0.0, |w| w.1)])
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let x_max = if x_max > 0.0 { x_max * 1.25 } else { 1.0 };
    let label_px = rows
        .iter()
        .map(|r| r.label.chars().count())
        .max()
        .unwrap_or(4)
        .clamp(4, 40) as u32
        * 8
        + 10;
    canvas.with_area(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, title_font(20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(label_px)
            .build_cartesian_2d(0f64..x_max, (0..n - 1).into_segmented())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(n)
            .y_label_formatter(&|v| match v {
                SegmentValue::CenterOf(k) if *k < n => {
                    rows.get(seg(*k)).map_or(String::new(), |r| r.label.clone())
                }
                _ => String::new(),
            })
            .x_label_formatter(&|v| ticks(*v))
            .x_desc(x_label)
            .label_style(title_font(13))
            .axis_desc_style(title_font(15))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(rows.iter().enumerate().map(|(i, r)| {
                let v = if r.value.is_finite() {
                    r.value.max(0.0)
                } else {
                    0.0
                };
                let mut rect = Rectangle::new(
                    [
                        (0.0, SegmentValue::Exact(seg(i))),
                        (v, SegmentValue::Exact(seg(i) + 1)),
                    ],
                    r.colour.filled(),
                );
                rect.set_margin(5, 5, 0, 0);
                rect
            }))
            .map_err(plot_error)?;
        for (i, r) in rows.iter().enumerate() {
            if let Some((lo, hi)) = r.whisker {
                let at = |x: f64| (x, SegmentValue::CenterOf(seg(i)));
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![at(lo), at(hi)],
                        BLACK.stroke_width(2),
                    )))
                    .map_err(plot_error)?;
                for x in [lo, hi] {
                    chart
                        .draw_series(std::iter::once(
                            EmptyElement::at(at(x))
                                + PathElement::new(vec![(0, -7), (0, 7)], BLACK.stroke_width(2)),
                        ))
                        .map_err(plot_error)?;
                }
            }
            let end = r.whisker.map_or(r.value, |w| w.1.max(r.value));
            let end = if end.is_finite() { end } else { 0.0 };
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((end, SegmentValue::CenterOf(seg(i))))
                        + Text::new(r.note.clone(), (6, -7), title_font(13)),
                ))
                .map_err(plot_error)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use crate::figures::{Bar, BarChart, Plot, RejectChart, RejectRow};

    #[test]
    fn bar_charts_render_to_png() {
        let bars = Plot::Bars(BarChart {
            title: "Time per sample".into(),
            y_label: "ns per sample".into(),
            bars: vec![
                Bar {
                    label: "equal-area-cylindrical (f64)".into(),
                    value: 27.0,
                    low: Some(25.0),
                    high: Some(30.0),
                },
                Bar {
                    label: "cube-rejection (f64)".into(),
                    value: 25.0,
                    low: None,
                    high: None,
                },
            ],
        });
        let reject = Plot::SamplesToReject(RejectChart {
            title: "Samples needed to reject".into(),
            rows: vec![
                RejectRow {
                    label: "lat-long-naive".into(),
                    log2_samples: Some(10.0),
                    log2_max_tried: 24.0,
                },
                RejectRow {
                    label: "mutant:pole-bias".into(),
                    log2_samples: None,
                    log2_max_tried: 24.0,
                },
            ],
        });
        for p in [bars, reject] {
            let png = super::super::render(&p).unwrap();
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
            if let Some(dir) = std::env::var_os("HATBOX_PLOT_DIR") {
                let name = match p {
                    Plot::Bars(_) => "bars.png",
                    _ => "reject.png",
                };
                std::fs::write(std::path::Path::new(&dir).join(name), &png).unwrap();
            }
        }
    }
}
