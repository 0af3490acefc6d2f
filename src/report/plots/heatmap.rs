//! A 2-D grid of values as coloured cells over its (x, y) ranges, with a colour bar: e.g. the
//! area element over (u, v), divided by 4 pi and centred on 1.

use super::colour::Scale;
use super::{colour_bar, plot_error, short_number, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::Heatmap;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Grids larger than this are block-averaged to at most this many cells a side before drawing.
pub const MAX_SIDE: usize = 400;

/// Block means of a row-major grid down to at most `MAX_SIDE` per side; NaN cells are left out
/// of their block's mean.
pub fn downsample(nx: usize, ny: usize, values: &[f64]) -> (usize, usize, Vec<f64>) {
    let fx = nx.div_ceil(MAX_SIDE).max(1);
    let fy = ny.div_ceil(MAX_SIDE).max(1);
    if fx == 1 && fy == 1 {
        return (nx, ny, values.to_vec());
    }
    let (mx, my) = (nx.div_ceil(fx), ny.div_ceil(fy));
    let mut sum = vec![0.0; mx * my];
    let mut count = vec![0u32; mx * my];
    for j in 0..ny {
        for i in 0..nx {
            let v = values[j * nx + i];
            if v.is_finite() {
                let k = (j / fy) * mx + i / fx;
                sum[k] += v;
                count[k] += 1;
            }
        }
    }
    let out = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / f64::from(c) } else { f64::NAN })
        .collect();
    (mx, my, out)
}

pub fn draw(canvas: &mut Canvas, h: &Heatmap) -> Result<(), HatboxError> {
    if h.values.len() != h.nx * h.ny || h.nx == 0 || h.ny == 0 {
        return Err(HatboxError::Invalid(format!(
            "heatmap '{}': {} values for a {} x {} grid",
            h.title,
            h.values.len(),
            h.nx,
            h.ny
        )));
    }
    let (nx, ny, values) = downsample(h.nx, h.ny, &h.values);
    let scale = match h.centre {
        Some(c) => Scale::diverging(c, None, &values),
        None if h.log => Scale::log_sequential(&values),
        None => Scale::sequential(&values),
    };
    canvas.with_area(|root| {
        let (plot, bar) = root.split_horizontally(820);
        let (x0, x1) = h.x_range;
        let (y0, y1) = h.y_range;
        let mut builder = ChartBuilder::on(&plot);
        builder
            .caption(&h.title, title_font(20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60);
        let dx = (x1 - x0) / nx as f64;
        let cells = |row: &dyn Fn(usize) -> (f64, f64)| -> Vec<Rectangle<(f64, f64)>> {
            (0..ny)
                .flat_map(|j| {
                    let (b, t) = row(j);
                    let values = &values;
                    let scale = &scale;
                    (0..nx).map(move |i| {
                        let a = x0 + dx * i as f64;
                        Rectangle::new(
                            [(a, b), (a + dx, t)],
                            scale.colour(values[j * nx + i]).filled(),
                        )
                    })
                })
                .collect()
        };
        if h.log_y && y0 > 0.0 && y1 > y0 {
            let r = (y1 / y0).powf(1.0 / ny as f64);
            let row = |j: usize| (y0 * r.powi(j as i32), y0 * r.powi(j as i32 + 1));
            let chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(plot_error)?;
            cells_on(chart, h, cells(&row))?;
        } else {
            let dy = (y1 - y0) / ny as f64;
            let row = |j: usize| (y0 + dy * j as f64, y0 + dy * (j + 1) as f64);
            let chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(plot_error)?;
            cells_on(chart, h, cells(&row))?;
        }
        colour_bar(&bar.margin(30, 40, 0, 0), &scale, &h.value_label)
    })
}

/// The axes and the cells of a heatmap on a chart of either kind of y axis.
fn cells_on<'a, Y>(
    mut chart: ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    h: &Heatmap,
    cells: Vec<Rectangle<(f64, f64)>>,
) -> Result<(), HatboxError>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(&h.x_label)
        .y_desc(&h.y_label)
        .x_label_formatter(&|v| short_number(*v))
        .y_label_formatter(&|v| short_number(*v))
        .label_style(title_font(13))
        .axis_desc_style(title_font(15))
        .draw()
        .map_err(plot_error)?;
    chart.draw_series(cells).map_err(plot_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_averages_blocks() {
        let nx = 2 * MAX_SIDE;
        let values: Vec<f64> = (0..nx).map(|i| (i % 2) as f64).collect();
        let (mx, my, out) = downsample(nx, 1, &values);
        assert_eq!((mx, my), (MAX_SIDE, 1));
        assert!(out.iter().all(|&v| (v - 0.5).abs() < 1e-15));
    }
}
