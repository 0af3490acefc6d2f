//! Counts per bin as bars, with the count each bin expects as a line over them: e.g. `cos
//! theta` of a cone sampler against the flat density of the uniform cap.

use super::{plot_error, short_number, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::Histogram;
use plotters::prelude::*;

const BARS: RGBColor = RGBColor(86, 180, 233);
const EXPECTED: RGBColor = RGBColor(213, 94, 0);

pub fn draw(canvas: &mut Canvas, h: &Histogram) -> Result<(), HatboxError> {
    if !h.is_consistent() {
        return Err(HatboxError::Invalid(format!(
            "histogram '{}': {} edges, {} counts and {} expectations (want bins + 1, bins, bins, edges ascending)",
            h.title,
            h.edges.len(),
            h.observed.len(),
            h.expected.len()
        )));
    }
    let (x0, x1) = (h.edges[0], h.edges[h.edges.len() - 1]);
    let top = h
        .observed
        .iter()
        .map(|&c| c as f64)
        .chain(h.expected.iter().copied())
        .fold(0.0, f64::max)
        .max(1.0)
        * 1.3;
    canvas.with_area(|root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&h.title, title_font(20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0f64..top)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_desc(&h.x_label)
            .y_desc(&h.y_label)
            .x_labels(6)
            .x_label_formatter(&|v| short_number(*v))
            .y_label_formatter(&|v| short_number(*v))
            .label_style(title_font(13))
            .axis_desc_style(title_font(15))
            .draw()
            .map_err(plot_error)?;
        chart
            .draw_series(h.observed.iter().enumerate().map(|(k, &c)| {
                Rectangle::new(
                    [(h.edges[k], 0.0), (h.edges[k + 1], c as f64)],
                    BARS.filled(),
                )
            }))
            .map_err(plot_error)?
            .label("observed")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], BARS.filled()));
        let steps: Vec<(f64, f64)> = h
            .expected
            .iter()
            .enumerate()
            .flat_map(|(k, &e)| [(h.edges[k], e), (h.edges[k + 1], e)])
            .collect();
        chart
            .draw_series(LineSeries::new(steps, EXPECTED.stroke_width(3)))
            .map_err(plot_error)?
            .label("expected (uniform)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], EXPECTED.stroke_width(3)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(title_font(14))
            .draw()
            .map_err(plot_error)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_inconsistent_histogram_is_an_error_not_a_picture() {
        let h = Histogram {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "n".into(),
            edges: vec![0.0, 1.0],
            observed: vec![1, 2],
            expected: vec![1.5, 1.5],
        };
        let mut c = Canvas::new(200, 100);
        let e = draw(&mut c, &h).unwrap_err().to_string();
        assert!(e.contains("2 edges"), "{e}");
    }
}
