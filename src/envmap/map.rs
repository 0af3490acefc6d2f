//! The environment map: W x H texels of radiance in a stated [`Parametrization`].
//!
//! Texel (i, j) covers `u in [i/W, (i+1)/W)`, `v in [j/H, (j+1)/H)` and holds the radiance
//! averaged over its footprint; looked up by direction, the map is the piecewise-constant
//! function `L(omega) = L[texel_of(omega)]`. Its total power is `sum_ij Y_ij Omega_ij` with
//! `Omega_ij` the exact texel solid angle and `Y` the luminance (Rec. ITU-R BT.709 weights
//! 0.2126, 0.7152, 0.0722, the weights pbrt and Mitsuba use to importance-sample RGB maps).

use super::parametrization::Parametrization;
use crate::error::HatboxError;
use crate::geometry::Vec3;

/// Rec. 709 luminance weights for linear RGB.
pub(crate) const LUMINANCE_WEIGHTS: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The texel values, row-major (index `j * W + i`): f32 as loaded from files, f64 as
/// computed (procedural scenes and resampling keep f64 so that power is preserved to 1e-9).
#[derive(Clone, Debug, PartialEq)]
pub enum Texels {
    /// One f32 channel, as loaded.
    LuminanceF32(Vec<f32>),
    /// Linear RGB in f32, as loaded.
    RgbF32(Vec<[f32; 3]>),
    /// One f64 channel, as computed.
    LuminanceF64(Vec<f64>),
    /// Linear RGB in f64, as computed.
    RgbF64(Vec<[f64; 3]>),
}

impl Texels {
    /// The number of texels, `W H`.
    pub fn len(&self) -> usize {
        match self {
            Texels::LuminanceF32(v) => v.len(),
            Texels::RgbF32(v) => v.len(),
            Texels::LuminanceF64(v) => v.len(),
            Texels::RgbF64(v) => v.len(),
        }
    }
    /// Whether there are no texels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// 1 for luminance, 3 for RGB.
    pub fn channels(&self) -> usize {
        match self {
            Texels::LuminanceF32(_) | Texels::LuminanceF64(_) => 1,
            _ => 3,
        }
    }
}

/// A texel that is not a finite, non-negative radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BadTexel {
    /// The texel's column.
    pub i: usize,
    /// The texel's row.
    pub j: usize,
    /// 0 for luminance maps; 0, 1, 2 for R, G, B.
    pub channel: usize,
    /// The value found there.
    pub value: f64,
}

impl std::fmt::Display for BadTexel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = if self.value.is_nan() {
            "NaN"
        } else if self.value.is_infinite() {
            "infinite"
        } else {
            "negative"
        };
        write!(
            f,
            "texel (i={}, j={}) channel {} is {what} ({}); expected a finite radiance >= 0",
            self.i, self.j, self.channel, self.value
        )
    }
}

/// An environment map.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvMap {
    width: usize,
    height: usize,
    param: Parametrization,
    texels: Texels,
}

impl EnvMap {
    /// A map from row-major texels; an error if the size is zero or does not match.
    /// Values are not checked here: [`EnvMap::validate`] does that, and every distribution
    /// built from a map calls it.
    pub fn new(
        param: Parametrization,
        width: usize,
        height: usize,
        texels: Texels,
    ) -> Result<EnvMap, HatboxError> {
        if width == 0 || height == 0 {
            return Err(HatboxError::Invalid(format!(
                "environment map size {width}x{height}: expected at least 1x1"
            )));
        }
        let n = width.checked_mul(height).ok_or_else(|| {
            HatboxError::Invalid(format!("environment map size {width}x{height} overflows"))
        })?;
        if texels.len() != n {
            return Err(HatboxError::Invalid(format!(
                "environment map {width}x{height} needs {n} texels, got {}",
                texels.len()
            )));
        }
        Ok(EnvMap {
            width,
            height,
            param,
            texels,
        })
    }

    /// A luminance map from a function of the texel index, f64.
    pub fn from_fn(
        param: Parametrization,
        width: usize,
        height: usize,
        f: impl Fn(usize, usize) -> f64,
    ) -> Result<EnvMap, HatboxError> {
        let mut v = Vec::with_capacity(width.saturating_mul(height));
        for j in 0..height {
            for i in 0..width {
                v.push(f(i, j));
            }
        }
        EnvMap::new(param, width, height, Texels::LuminanceF64(v))
    }

    /// W, texels a row.
    pub fn width(&self) -> usize {
        self.width
    }
    /// H, rows.
    pub fn height(&self) -> usize {
        self.height
    }
    /// The square-to-sphere map its texels are laid out by.
    pub fn parametrization(&self) -> Parametrization {
        self.param
    }
    /// The texel values.
    pub fn texels(&self) -> &Texels {
        &self.texels
    }

    /// Texel (i, j) as linear RGB (a luminance map gives three equal channels).
    #[inline]
    pub(crate) fn rgb(&self, i: usize, j: usize) -> [f64; 3] {
        let k = j * self.width + i;
        match &self.texels {
            Texels::LuminanceF32(v) => [v[k] as f64; 3],
            Texels::RgbF32(v) => [v[k][0] as f64, v[k][1] as f64, v[k][2] as f64],
            Texels::LuminanceF64(v) => [v[k]; 3],
            Texels::RgbF64(v) => v[k],
        }
    }

    /// Luminance of texel (i, j): the value itself for a luminance map, Rec. 709 Y for RGB.
    #[inline]
    pub fn luminance(&self, i: usize, j: usize) -> f64 {
        let k = j * self.width + i;
        let y = |c: [f64; 3]| {
            LUMINANCE_WEIGHTS[0] * c[0] + LUMINANCE_WEIGHTS[1] * c[1] + LUMINANCE_WEIGHTS[2] * c[2]
        };
        match &self.texels {
            Texels::LuminanceF32(v) => v[k] as f64,
            Texels::RgbF32(v) => y([v[k][0] as f64, v[k][1] as f64, v[k][2] as f64]),
            Texels::LuminanceF64(v) => v[k],
            Texels::RgbF64(v) => y(v[k]),
        }
    }

    /// The texel holding direction `omega`.
    #[inline]
    pub(crate) fn texel_of(&self, omega: Vec3<f64>) -> (usize, usize) {
        self.param.texel_of(self.width, self.height, omega)
    }

    /// Luminance at a direction: the piecewise-constant lookup of the texel holding it.
    #[inline]
    pub fn lookup_luminance(&self, omega: Vec3<f64>) -> f64 {
        let (i, j) = self.texel_of(omega);
        self.luminance(i, j)
    }

    /// RGB at a direction (nearest texel).
    pub(crate) fn lookup_rgb(&self, omega: Vec3<f64>) -> [f64; 3] {
        let (i, j) = self.texel_of(omega);
        self.rgb(i, j)
    }

    /// Exact solid angle of texel (i, j).
    #[inline]
    pub fn texel_solid_angle(&self, i: usize, j: usize) -> f64 {
        self.param.texel_solid_angle(self.width, self.height, i, j)
    }

    /// The first texel (row-major: smallest j, then smallest i, then channel) that is NaN,
    /// infinite or negative.
    pub fn first_bad_texel(&self) -> Option<BadTexel> {
        let bad = |x: f64| !(x.is_finite() && x >= 0.0);
        for j in 0..self.height {
            for i in 0..self.width {
                let k = j * self.width + i;
                let c: [f64; 3] = match &self.texels {
                    Texels::LuminanceF32(v) => [v[k] as f64, 0.0, 0.0],
                    Texels::LuminanceF64(v) => [v[k], 0.0, 0.0],
                    _ => self.rgb(i, j),
                };
                for (channel, &x) in c.iter().enumerate().take(self.texels.channels()) {
                    if bad(x) {
                        return Some(BadTexel {
                            i,
                            j,
                            channel,
                            value: x,
                        });
                    }
                }
            }
        }
        None
    }

    /// Checks that every texel is a finite radiance >= 0 and that some texel is positive: a
    /// map that cannot be importance-sampled is refused with an error naming the first bad
    /// texel (or saying that all are zero).
    pub fn validate(&self) -> Result<(), HatboxError> {
        if let Some(b) = self.first_bad_texel() {
            return Err(HatboxError::Invalid(format!(
                "environment map {}x{} ({}): {b}",
                self.width,
                self.height,
                self.param.name()
            )));
        }
        let any_positive =
            (0..self.height).any(|j| (0..self.width).any(|i| self.luminance(i, j) > 0.0));
        if !any_positive {
            return Err(HatboxError::Invalid(format!(
                "environment map {}x{} ({}): every texel is zero; expected some radiance > 0 to importance-sample",
                self.width,
                self.height,
                self.param.name()
            )));
        }
        Ok(())
    }

    /// The explicit alternative to refusing a bad map: every NaN, infinite or negative
    /// channel becomes 0 (as renderers that "sanitize" inputs do). Returns how many channels
    /// were replaced. An all-zero map is still refused by [`EnvMap::validate`].
    pub fn replace_bad_texels_with_zero(&mut self) -> usize {
        let mut n = 0;
        let mut fix32 = |x: &mut f32| {
            if !(x.is_finite() && *x >= 0.0) {
                *x = 0.0;
                n += 1;
            }
        };
        match &mut self.texels {
            Texels::LuminanceF32(v) => v.iter_mut().for_each(&mut fix32),
            Texels::RgbF32(v) => v.iter_mut().flatten().for_each(&mut fix32),
            Texels::LuminanceF64(v) => v.iter_mut().for_each(|x| {
                if !(x.is_finite() && *x >= 0.0) {
                    *x = 0.0;
                    n += 1;
                }
            }),
            Texels::RgbF64(v) => v.iter_mut().flatten().for_each(|x| {
                if !(x.is_finite() && *x >= 0.0) {
                    *x = 0.0;
                    n += 1;
                }
            }),
        }
        n
    }

    /// `sum_ij Y_ij Omega_ij`: the integral of the looked-up luminance over the sphere, in f64
    /// (row sums first, so that rows of very different magnitude do not swamp each other).
    pub fn total_power(&self) -> f64 {
        (0..self.height)
            .map(|j| {
                (0..self.width)
                    .map(|i| self.luminance(i, j) * self.texel_solid_angle(i, j))
                    .sum::<f64>()
            })
            .sum()
    }

    /// Per-channel total power `sum_ij L_ij Omega_ij`.
    pub fn total_power_rgb(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for j in 0..self.height {
            for i in 0..self.width {
                let c = self.rgb(i, j);
                let o = self.texel_solid_angle(i, j);
                for k in 0..3 {
                    p[k] += c[k] * o;
                }
            }
        }
        p
    }

    /// The map's own density of directions, `Y(omega) / total_power`: what an ideal
    /// importance sampler of this map would have, and the density a chi-square test of its
    /// samples compares against. Each call sums the total power over every texel; for many
    /// directions, divide [`EnvMap::lookup_luminance`] by one [`EnvMap::total_power`].
    pub fn radiance_density(&self, omega: Vec3<f64>) -> f64 {
        self.lookup_luminance(omega) / self.total_power()
    }

    /// The same map with f32 texels (as written to files).
    pub fn to_f32(&self) -> EnvMap {
        let texels = match &self.texels {
            Texels::LuminanceF64(v) => Texels::LuminanceF32(v.iter().map(|&x| x as f32).collect()),
            Texels::RgbF64(v) => Texels::RgbF32(
                v.iter()
                    .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
                    .collect(),
            ),
            t => t.clone(),
        };
        EnvMap {
            texels,
            ..self.clone_shape()
        }
    }

    fn clone_shape(&self) -> EnvMap {
        EnvMap {
            width: self.width,
            height: self.height,
            param: self.param,
            texels: Texels::LuminanceF64(Vec::new()),
        }
    }
}
