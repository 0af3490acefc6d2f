//! Lines over a shared x axis, e.g. the texel solid angle of each row of a W x H map for
//! each parametrization.

use super::{plot_error, short_number, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::LinePlot;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::ValueFormatter;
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
    let keep = |&(x, y): &(f64, f64)| {
        x.is_finite() && y.is_finite() && (!plot.log_x || x > 0.0) && (!plot.log_y || y > 0.0)
    };
    let points: Vec<Vec<(f64, f64)>> = plot
        .series
        .iter()
        .map(|s| s.points.iter().copied().filter(keep).collect())
        .collect();
    let (x0, x1) = bounds(points.iter().flatten().map(|p| p.0), plot.log_x);
    let (y0, y1) = bounds(points.iter().flatten().map(|p| p.1), plot.log_y);
    canvas.with_area(|root| {
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&plot.title, title_font(20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80);
        // A log axis: plotters' logarithmic coordinate (ticks at decades), not log10 values.
        match (plot.log_x, plot.log_y) {
            (false, false) => lines_on(
                builder
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(plot_error)?,
                plot,
                &points,
            ),
            (false, true) => lines_on(
                builder
                    .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                    .map_err(plot_error)?,
                plot,
                &points,
            ),
            (true, false) => lines_on(
                builder
                    .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(plot_error)?,
                plot,
                &points,
            ),
            (true, true) => lines_on(
                builder
                    .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                    .map_err(plot_error)?,
                plot,
                &points,
            ),
        }
    })
}

/// The range an axis shows of `values`: padded by 5% (a linear axis) or a factor 1.2 (a log
/// one), and some range when there are no values or one.
fn bounds(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo {
            (lo / 2.0, hi * 2.0)
        } else {
            (lo / 1.2, hi * 1.2)
        }
    } else if hi <= lo {
        let pad = 0.05 * lo.abs().max(1e-300);
        (lo - pad, hi + pad)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

fn lines_on<'a, X, Y>(
    mut chart: ChartContext<'a, BitMapBackend<'a>, Cartesian2d<X, Y>>,
    plot: &LinePlot,
    points: &[Vec<(f64, f64)>],
) -> Result<(), HatboxError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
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
    for (k, (s, pts)) in plot.series.iter().zip(points).enumerate() {
        let c = SERIES[k % SERIES.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
            .map_err(plot_error)?
            .label(s.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(title_font(14))
        .draw()
        .map_err(plot_error)
}
