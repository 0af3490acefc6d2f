//! A field on the sphere in the Hammer projection (E. Hammer, 1892): equal-area, so a cell's
//! share of the picture is its share of the sphere and a density error is not exaggerated
//! toward the poles as in a lat-long plot.
//!
//! With longitude lambda in [-pi, pi] and latitude p:
//! forward `x = 2 sqrt(2) cos p sin(lambda/2) / s`, `y = sqrt(2) sin p / s`,
//! `s = sqrt(1 + cos p cos(lambda/2))`; inverse, for (x/(2 sqrt 2))^2 + (y/sqrt 2)^2 <= 1,
//! `z = sqrt(1 - (x/4)^2 - (y/2)^2)`, `lambda = 2 atan2(z x, 2 (2 z^2 - 1))`, `p = asin(z y)`.
//! Here lambda is the azimuth phi = atan2(y, x) (phi = 0 at the centre, increasing to the
//! right) and p = pi/2 - theta (+z up). Each pixel is coloured by the cell its direction falls
//! in, so any partition (cube texels, HEALPix, theta-phi cells) draws with its true cells.

use super::colour::Scale;
use super::{colour_bar, plot_error, title_font, Canvas};
use crate::error::HatboxError;
use crate::figures::SphereField;
use plotters::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};

const LEFT: u32 = 20;
const TOP: u32 = 50;
const MAP_W: u32 = 780;
const MAP_H: u32 = 390;

/// The inverse Hammer projection: the unit direction at (x, y) of the projection plane, or
/// None outside the ellipse.
pub fn inverse(x: f64, y: f64) -> Option<[f64; 3]> {
    let a = x / (2.0 * SQRT_2);
    let b = y / SQRT_2;
    if a * a + b * b > 1.0 {
        return None;
    }
    let z = (1.0 - (x / 4.0).powi(2) - (y / 2.0).powi(2))
        .max(0.0)
        .sqrt();
    let lon = 2.0 * (z * x).atan2(2.0 * (2.0 * z * z - 1.0));
    let lat = (z * y).clamp(-1.0, 1.0).asin();
    Some([lat.cos() * lon.cos(), lat.cos() * lon.sin(), lat.sin()])
}

/// The forward Hammer projection of longitude and latitude (radians).
pub fn forward(lon: f64, lat: f64) -> (f64, f64) {
    let s = (1.0 + lat.cos() * (lon / 2.0).cos()).sqrt();
    (
        2.0 * SQRT_2 * lat.cos() * (lon / 2.0).sin() / s,
        SQRT_2 * lat.sin() / s,
    )
}

fn to_pixel(x: f64, y: f64) -> (i32, i32) {
    let cx = f64::from(LEFT) + f64::from(MAP_W) / 2.0;
    let cy = f64::from(TOP) + f64::from(MAP_H) / 2.0;
    (
        (cx + x / (2.0 * SQRT_2) * f64::from(MAP_W) / 2.0).round() as i32,
        (cy - y / SQRT_2 * f64::from(MAP_H) / 2.0).round() as i32,
    )
}

pub fn draw(canvas: &mut Canvas, field: &SphereField) -> Result<(), HatboxError> {
    if field.values.len() != field.cells.len() {
        return Err(HatboxError::Invalid(format!(
            "sphere plot '{}': {} values for {} cells",
            field.title,
            field.values.len(),
            field.cells.len()
        )));
    }
    let scale = if field.log && field.centre > 0.0 {
        Scale::log_diverging(field.centre, field.range, &field.values)
    } else {
        Scale::diverging(field.centre, field.range, &field.values)
    };
    for py in TOP..TOP + MAP_H {
        for px in LEFT..LEFT + MAP_W {
            let x = (f64::from(px - LEFT) + 0.5) / f64::from(MAP_W) * 4.0 * SQRT_2 - 2.0 * SQRT_2;
            let y = SQRT_2 - (f64::from(py - TOP) + 0.5) / f64::from(MAP_H) * 2.0 * SQRT_2;
            if let Some(omega) = inverse(x, y) {
                let v = field.values[field.cells.cell(omega).min(field.values.len() - 1)];
                canvas.set(px, py, scale.colour(v));
            }
        }
    }
    canvas.with_area(|root| {
        root.draw(&Text::new(field.title.clone(), (20, 14), title_font(20)))
            .map_err(plot_error)?;
        let grey = RGBColor(90, 90, 90).mix(0.6);
        // Parallels every 30 degrees, meridians every 60, and the outline.
        for k in -2i32..=2 {
            let lat = f64::from(k) * PI / 6.0;
            let pts: Vec<(i32, i32)> = (0..=180)
                .map(|i| {
                    let (x, y) = forward(-PI + 2.0 * PI * f64::from(i) / 180.0, lat);
                    to_pixel(x, y)
                })
                .collect();
            root.draw(&PathElement::new(pts, grey.stroke_width(1)))
                .map_err(plot_error)?;
        }
        for k in -3i32..=3 {
            let lon = f64::from(k) * PI / 3.0;
            let pts: Vec<(i32, i32)> = (0..=90)
                .map(|i| {
                    let (x, y) = forward(lon, -FRAC_PI_2 + PI * f64::from(i) / 90.0);
                    to_pixel(x, y)
                })
                .collect();
            let style = if k.abs() == 3 {
                BLACK.stroke_width(1)
            } else {
                grey.stroke_width(1)
            };
            root.draw(&PathElement::new(pts, style)).map_err(plot_error)?;
        }
        let note = "Hammer equal-area projection: +z up, phi = 0 at the centre, phi increasing to the right; grid every 30 degrees of latitude, 60 of phi";
        root.draw(&Text::new(note, (20, (TOP + MAP_H + 18) as i32), title_font(13)))
            .map_err(plot_error)?;
        let bar = root.margin(30, 30, 0, 0).split_horizontally(820).1;
        colour_bar(&bar, &scale, &field.label)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_undoes_forward() {
        for &(lon, lat) in &[(0.0, 0.0), (1.0, 0.5), (-2.5, -1.2), (3.0, 1.4)] {
            let (x, y) = forward(lon, lat);
            let w = inverse(x, y).unwrap();
            let expect = [
                lat.cos() * f64::cos(lon),
                lat.cos() * f64::sin(lon),
                lat.sin(),
            ];
            for i in 0..3 {
                assert!((w[i] - expect[i]).abs() < 1e-12, "{lon} {lat}");
            }
        }
        assert!(inverse(2.9, 0.0).is_none());
        // The centre is phi = 0 on the equator, the top is the north pole.
        assert!((inverse(0.0, 0.0).unwrap()[0] - 1.0).abs() < 1e-12);
        assert!((inverse(0.0, SQRT_2).unwrap()[2] - 1.0).abs() < 1e-12);
    }

    /// Two cells: the northern and the southern hemisphere.
    struct Hemispheres;

    impl crate::stats::Partition for Hemispheres {
        fn name(&self) -> String {
            "hemispheres".into()
        }
        fn len(&self) -> usize {
            2
        }
        fn cell(&self, omega: crate::geometry::Vec3<f64>) -> usize {
            usize::from(omega[2] < 0.0)
        }
        fn cell_probabilities(
            &self,
            _: &crate::targets::Target,
        ) -> Result<crate::stats::CellProbabilities, HatboxError> {
            Ok(crate::stats::CellProbabilities {
                p: vec![0.5, 0.5],
                max_abs_error: 0.0,
                method: "closed form",
            })
        }
    }

    #[test]
    fn partition_cells_are_coloured_by_their_values() {
        super::super::font::ensure().unwrap();
        let field = SphereField::residual(
            "residuals",
            crate::figures::CellGrid::Partition(std::sync::Arc::new(Hemispheres)),
            vec![2.0, -2.0],
        );
        let mut canvas = Canvas::new(super::super::WIDTH, super::super::HEIGHT);
        draw(&mut canvas, &field).unwrap();
        let pixel = |x: u32, y: u32| {
            let i = ((y * canvas.w + x) * 3) as usize;
            (canvas.buf[i], canvas.buf[i + 2])
        };
        let cx = LEFT + MAP_W / 2 + 40;
        let (r, b) = pixel(cx, TOP + MAP_H / 4);
        // The ends of the diverging scale: +2 and -2 are its full red and full blue.
        assert_eq!((r, b), (103, 31), "north is red");
        let (r, b) = pixel(cx, TOP + 3 * MAP_H / 4);
        assert_eq!((r, b), (5, 97), "south is blue");
        // Outside the ellipse the canvas stays white.
        assert_eq!(pixel(LEFT + 2, TOP + 2), (255, 255));
        let wrong = SphereField::residual(
            "short",
            crate::figures::CellGrid::Partition(std::sync::Arc::new(Hemispheres)),
            vec![1.0],
        );
        assert!(draw(&mut canvas, &wrong).is_err());
    }

    #[test]
    fn equal_area_cells_cover_equal_pixel_counts() {
        // Pixels per hemisphere (z > 0 vs z < 0) and per half of phi are equal to within the
        // rim's pixelation, as an equal-area projection must give.
        let (mut north, mut east, mut all) = (0u32, 0u32, 0u32);
        for py in 0..MAP_H {
            for px in 0..MAP_W {
                let x = (f64::from(px) + 0.5) / f64::from(MAP_W) * 4.0 * SQRT_2 - 2.0 * SQRT_2;
                let y = SQRT_2 - (f64::from(py) + 0.5) / f64::from(MAP_H) * 2.0 * SQRT_2;
                if let Some(w) = inverse(x, y) {
                    all += 1;
                    north += u32::from(w[2] > 0.0);
                    // phi in (0, pi/2): one quarter of the sphere.
                    east += u32::from(w[1] > 0.0 && w[0] > 0.0);
                }
            }
        }
        let frac = |n: u32| f64::from(n) / f64::from(all);
        assert!((frac(north) - 0.5).abs() < 0.005, "{}", frac(north));
        assert!((frac(east) - 0.25).abs() < 0.005, "{}", frac(east));
    }
}
