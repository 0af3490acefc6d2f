//! Lines over a shared x axis, e.g. the texel solid angle of each row of a W x H map for
//! each parametrization.

use super::{plot_error, short_number, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::LinePlot;
use plotters::coord::combinators::IntoLogRange;
use plotters::prelude::*;

/// Colours of successive series (ColorBrewer Set1, Brewer 2003).
pub const SERIES: [RGBColor; 6] = [
    RGBColor(228, 26, 28),
    RGBColor(55, 126, 184),
    RGBColor(77, 175, 74),
    RGBColor(152, 78, 163),
    RGBColor(255, 127, 0),
    RGBColor(166, 86, 40),
];

pub fn draw(canvas: &mut Canvas, plot: &LinePlot) -> Result<(), HatboxError> {
    let keep = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!plot.log_y || y > 0.0);
    let points: Vec<Vec<(f64, f64)>> = plot
        .series
        .iter()
        .map(|s| s.points.iter().copied().filter(keep).collect())
        .collect();
    let all = points.iter().flatten();
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 1.0, 2.0);
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        let pad = 0.05 * y0.abs().max(1e-300);
        (y0, y1) = (y0 - pad, y1 + pad);
    }
    canvas.with_area(|root| {
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&plot.title, title_font(20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        if plot.log_y {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, (y0 / 1.2..y1 * 1.2).log_scale())
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc(&plot.x_label)
                .y_desc(&plot.y_label)
                .x_label_formatter(&|v| short_number(*v))
                .y_label_formatter(&|v| short_number(*v))
                .label_style(title_font(13))
                .axis_desc_style(title_font(15))
                .draw()
                .map_err(plot_error)?;
            for (k, (s, pts)) in plot.series.iter().zip(&points).enumerate() {
                let c = SERIES[k % SERIES.len()];
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(s.label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(title_font(14))
                .draw()
                .map_err(plot_error)
        } else {
            let pad = 0.05 * (y1 - y0);
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0 - pad..y1 + pad)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc(&plot.x_label)
                .y_desc(&plot.y_label)
                .x_label_formatter(&|v| short_number(*v))
                .y_label_formatter(&|v| short_number(*v))
                .label_style(title_font(13))
                .axis_desc_style(title_font(15))
                .draw()
                .map_err(plot_error)?;
            for (k, (s, pts)) in plot.series.iter().zip(&points).enumerate() {
                let c = SERIES[k % SERIES.len()];
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(s.label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(title_font(14))
                .draw()
                .map_err(plot_error)
        }
    })
}
