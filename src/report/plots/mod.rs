//! PNG plots with plotters: each [`Plot`] drawn into an in-memory RGB buffer, text in the
//! bundled Liberation Sans (SIL OFL 1.1, assets/fonts/) through plotters' pure-Rust
//! `ab_glyph` backend (no fontconfig or freetype), encoded with the `png` crate so the report
//! layer writes the file atomically.

pub mod bars;
pub mod colour;
pub mod font;
pub mod heatmap;
pub mod histogram;
pub mod lines;
pub mod sphere;

use crate::error::HatboxError;
use crate::figures::Plot;
use colour::Scale;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Size of every plot, pixels.
pub const WIDTH: u32 = 960;
pub const HEIGHT: u32 = 540;

/// The PNG bytes of a plot.
pub fn render(plot: &Plot) -> Result<Vec<u8>, HatboxError> {
    font::ensure()?;
    let mut canvas = Canvas::new(WIDTH, HEIGHT);
    match plot {
        Plot::Sphere(f) => sphere::draw(&mut canvas, f)?,
        Plot::Heatmap(h) => heatmap::draw(&mut canvas, h)?,
        Plot::Lines(l) => lines::draw(&mut canvas, l)?,
        Plot::Bars(b) => bars::draw_bars(&mut canvas, b)?,
        Plot::SamplesToReject(r) => bars::draw_reject(&mut canvas, r)?,
        Plot::Histogram(h) => histogram::draw(&mut canvas, h)?,
    }
    canvas.png()
}

/// An RGB buffer, white to start with.
pub struct Canvas {
    pub w: u32,
    pub h: u32,
    pub buf: Vec<u8>,
}

impl Canvas {
    pub fn new(w: u32, h: u32) -> Canvas {
        Canvas {
            w,
            h,
            buf: vec![255; (w * h * 3) as usize],
        }
    }

    pub fn set(&mut self, x: u32, y: u32, c: RGBColor) {
        if x < self.w && y < self.h {
            let i = ((y * self.w + x) * 3) as usize;
            self.buf[i..i + 3].copy_from_slice(&[c.0, c.1, c.2]);
        }
    }

    /// Draws with plotters on the buffer.
    pub fn with_area(
        &mut self,
        draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), HatboxError>,
    ) -> Result<(), HatboxError> {
        let root = BitMapBackend::with_buffer(&mut self.buf, (self.w, self.h)).into_drawing_area();
        draw(&root)?;
        root.present().map_err(plot_error)
    }

    pub fn png(self) -> Result<Vec<u8>, HatboxError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.w, self.h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            let mut writer = enc.write_header().map_err(plot_error)?;
            writer.write_image_data(&self.buf).map_err(plot_error)?;
            writer.finish().map_err(plot_error)?;
        }
        Ok(out)
    }
}

pub fn plot_error(e: impl std::fmt::Display) -> HatboxError {
    HatboxError::Invalid(format!("drawing a plot failed: {e}"))
}

pub fn title_font(size: u32) -> TextStyle<'static> {
    ("sans-serif", size).into_font().color(&BLACK)
}

/// A vertical colour bar for `scale` with tick labels and `label`, filling `area`.
pub fn colour_bar(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    scale: &Scale,
    label: &str,
) -> Result<(), HatboxError> {
    let (lo, hi) = scale.bounds();
    // A log scale draws in log10(value) and labels with the value.
    let log = matches!(
        scale,
        Scale::LogDiverging { .. } | Scale::LogSequential { .. }
    );
    let (a0, a1) = if log {
        (lo.log10(), hi.log10())
    } else {
        (lo, hi)
    };
    let value = |y: f64| if log { 10f64.powf(y) } else { y };
    let mut chart = ChartBuilder::on(area)
        .margin_top(20)
        .margin_bottom(20)
        .margin_right(10)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..1f64, a0..a1)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(7)
        .y_label_formatter(&|v| short_number(value(*v)))
        .y_desc(if log {
            format!("{label} (log scale)")
        } else {
            label.to_string()
        })
        .label_style(title_font(13))
        .axis_desc_style(title_font(14))
        .draw()
        .map_err(plot_error)?;
    let steps = 200;
    chart
        .draw_series((0..steps).map(|k| {
            let a = a0 + (a1 - a0) * k as f64 / steps as f64;
            let b = a0 + (a1 - a0) * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                scale.colour(value(0.5 * (a + b))).filled(),
            )
        }))
        .map_err(plot_error)?;
    Ok(())
}

/// A number in a few characters for a tick label.
pub fn short_number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}
