//! Colour scales: a diverging one for differences from a centre value, a sequential one for
//! magnitudes.
//!
//! Diverging: ColorBrewer's 11-class RdBu (Brewer, Harrower, "ColorBrewer.org", Penn State,
//! 2003), blue below the centre, white at it, red above. Sequential: viridis (van der Walt,
//! Smith, matplotlib, 2015), sampled at 9 anchors. Both interpolated linearly in sRGB between
//! anchors, which is close enough for 11 and 9 anchors.

use plotters::style::RGBColor;

const RDBU: [(u8, u8, u8); 11] = [
    (5, 48, 97),
    (33, 102, 172),
    (67, 147, 195),
    (146, 197, 222),
    (209, 229, 240),
    (247, 247, 247),
    (253, 219, 199),
    (244, 165, 130),
    (214, 96, 77),
    (178, 24, 43),
    (103, 0, 31),
];

const VIRIDIS: [(u8, u8, u8); 9] = [
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 144, 141),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
];

/// The colour of cells with no value (NaN).
pub const MISSING: RGBColor = RGBColor(190, 190, 190);

fn interpolate(anchors: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.5 } else { t.clamp(0.0, 1.0) };
    let x = t * (anchors.len() - 1) as f64;
    let i = (x.floor() as usize).min(anchors.len() - 2);
    let f = x - i as f64;
    let lerp = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * f).round() as u8;
    let (a, b) = (anchors[i], anchors[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// A map from values to colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scale {
    /// White at `centre`, full blue at `centre - range`, full red at `centre + range`.
    Diverging { centre: f64, range: f64 },
    /// Diverging on a log scale, for ratios: white at `centre`, full blue at
    /// `centre / factor`, full red at `centre * factor` (a ratio of 2 and of 1/2 are equally
    /// strong). Zero and negative values take the lowest colour.
    LogDiverging { centre: f64, factor: f64 },
    /// Viridis from `min` to `max`.
    Sequential { min: f64, max: f64 },
    /// Viridis over log10 of the value, from `min` to `max` (> 0); zero and negative values
    /// take the lowest colour.
    LogSequential { min: f64, max: f64 },
}

impl Scale {
    /// A diverging scale around `centre` reaching the largest |v - centre| of `values`
    /// (or `range` when given), at least 1e-3 of the centre's size.
    pub fn diverging(centre: f64, range: Option<f64>, values: &[f64]) -> Scale {
        let r = range.unwrap_or_else(|| {
            values
                .iter()
                .filter(|v| v.is_finite())
                .map(|v| (v - centre).abs())
                .fold(0.0, f64::max)
        });
        // A field within 1e-3 of its centre is drawn on a +-1e-3 scale: near white, as it
        // should look, with tick labels that still differ.
        let floor = 1e-3 * centre.abs().max(1.0);
        Scale::Diverging {
            centre,
            range: if r.is_finite() && r > floor { r } else { floor },
        }
    }

    /// A log-diverging scale around `centre > 0` reaching the largest max(v / c, c / v) of the
    /// positive finite `values` (or `factor` when given), at least 1.001.
    pub fn log_diverging(centre: f64, factor: Option<f64>, values: &[f64]) -> Scale {
        let f = factor.unwrap_or_else(|| {
            values
                .iter()
                .filter(|v| v.is_finite() && **v > 0.0)
                .map(|v| (v / centre).max(centre / v))
                .fold(1.0, f64::max)
        });
        Scale::LogDiverging {
            centre,
            factor: if f.is_finite() && f > 1.001 { f } else { 1.001 },
        }
    }

    /// A sequential scale over the finite values' range.
    pub fn sequential(values: &[f64]) -> Scale {
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.iter().filter(|v| v.is_finite()) {
            min = min.min(*v);
            max = max.max(*v);
        }
        if !min.is_finite() {
            (min, max) = (0.0, 1.0);
        }
        if max <= min {
            let pad = 1e-3 * min.abs().max(1.0);
            (min, max) = (min - pad, max + pad);
        }
        Scale::Sequential { min, max }
    }

    /// A log-sequential scale over the whole decades that hold the positive finite values.
    pub fn log_sequential(values: &[f64]) -> Scale {
        let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.iter().filter(|v| v.is_finite() && **v > 0.0) {
            min = min.min(*v);
            max = max.max(*v);
        }
        if !min.is_finite() {
            (min, max) = (0.1, 1.0);
        }
        let (lo, hi) = (
            min.log10().floor(),
            max.log10().ceil().max(min.log10().floor() + 1.0),
        );
        Scale::LogSequential {
            min: 10f64.powf(lo),
            max: 10f64.powf(hi),
        }
    }

    pub fn colour(&self, v: f64) -> RGBColor {
        if !v.is_finite() {
            return MISSING;
        }
        match *self {
            Scale::Diverging { centre, range } => {
                interpolate(&RDBU, 0.5 + 0.5 * (v - centre) / range)
            }
            Scale::LogDiverging { centre, factor } => {
                if v <= 0.0 {
                    interpolate(&RDBU, 0.0)
                } else {
                    interpolate(&RDBU, 0.5 + 0.5 * (v / centre).ln() / factor.ln())
                }
            }
            Scale::Sequential { min, max } => interpolate(&VIRIDIS, (v - min) / (max - min)),
            Scale::LogSequential { min, max } => {
                if v <= 0.0 {
                    interpolate(&VIRIDIS, 0.0)
                } else {
                    interpolate(&VIRIDIS, (v / min).log10() / (max / min).log10())
                }
            }
        }
    }

    /// The values at the two ends of the colour bar.
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Scale::Diverging { centre, range } => (centre - range, centre + range),
            Scale::LogDiverging { centre, factor } => (centre / factor, centre * factor),
            Scale::Sequential { min, max } | Scale::LogSequential { min, max } => (min, max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diverging_is_white_at_the_centre_and_blue_red_at_the_ends() {
        let s = Scale::diverging(1.0, None, &[0.5, 1.0, 1.25]);
        assert_eq!(s.bounds(), (0.5, 1.5));
        assert_eq!(s.colour(1.0), RGBColor(247, 247, 247));
        assert_eq!(s.colour(0.5), RGBColor(5, 48, 97));
        assert_eq!(s.colour(9.0), RGBColor(103, 0, 31));
        assert_eq!(s.colour(f64::NAN), MISSING);
    }

    #[test]
    fn log_diverging_treats_a_ratio_and_its_inverse_alike() {
        let s = Scale::log_diverging(1.0, None, &[0.25, 1.0, 2.0]);
        assert_eq!(s.bounds(), (0.25, 4.0));
        assert_eq!(s.colour(1.0), RGBColor(247, 247, 247));
        assert_eq!(s.colour(0.25), RGBColor(5, 48, 97));
        assert_eq!(s.colour(4.0), RGBColor(103, 0, 31));
        assert_eq!(s.colour(0.0), RGBColor(5, 48, 97));
    }

    #[test]
    fn log_sequential_spans_whole_decades() {
        let s = Scale::log_sequential(&[3e-15, 0.0, 2e-10, f64::NAN]);
        assert_eq!(s.bounds(), (1e-15, 1e-9));
        assert_eq!(s.colour(1e-15), s.colour(0.0));
        assert_eq!(s.colour(1e-9), RGBColor(253, 231, 37));
    }

    #[test]
    fn a_constant_field_is_white() {
        let s = Scale::diverging(0.0, None, &[0.0, 0.0]);
        assert_eq!(s.colour(0.0), RGBColor(247, 247, 247));
        let q = Scale::sequential(&[3.0, 3.0]);
        let (lo, hi) = q.bounds();
        assert!(lo < 3.0 && hi > 3.0);
    }
}
