//! `gaussian`: three independent standard normals, normalized.
//!
//! Muller, "A note on a method for generating points uniformly on n-dimensional spheres",
//! Comm. ACM 2(4), 19-20, 1959: the standard normal density in R^3 depends only on `|x|`, so
//! `x / |x|` is uniform on the sphere. pdf `1 / (4 pi)`. The normals are rand_distr's
//! `StandardNormal` (the ZIGNOR ziggurat, Doornik 2005), whose f32 value is the f64 one
//! rounded, so the f32 and f64 samplers see the same normals from the same generator state.
//!
//! A triple with `r^2 < 1e-30` is drawn again, so that `x / |x|` never divides by zero or
//! loses the direction to underflow; for chi-square with 3 degrees of freedom that happens
//! with probability about 1e-46 and changes no figure.
//!
//! Uniforms: the ziggurat takes one 64-bit word an attempt and accepts on the first attempt
//! most of the time; 1.0220 words a normal, measured over 1e8 normals (seed 1), so
//! 3.066 a sample.

use super::{axis, Sampler, SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::{scale, Vec3};
use crate::real::Real;
use crate::rng::HatRng;
use crate::targets::Target;
use rand::Rng;
use rand_distr::StandardNormal;
use std::f64::consts::PI;

/// `r^2` below which the three normals are drawn again.
const R2_MIN: f64 = 1e-30;

/// 64-bit words per standard normal drawn by rand_distr's ziggurat, measured (see above).
const WORDS_PER_NORMAL: f64 = 1.0220;

pub(crate) struct Gaussian {
    info: SamplerInfo,
}

impl Gaussian {
    pub fn new(params: &SamplerParams) -> Result<Gaussian, HatboxError> {
        axis::no_params("gaussian", params)?;
        Ok(Gaussian {
            info: SamplerInfo {
                name: "gaussian".into(),
                claims: Target::UniformSphere,
                true_density: None,
                defect: None,
                uniforms: Uniforms::Expected(3.0 * WORDS_PER_NORMAL),
                map: None,
            },
        })
    }
}

#[inline(always)]
fn normalized_normals<F: Real>(rng: &mut HatRng) -> Vec3<F>
where
    StandardNormal: rand_distr::Distribution<F>,
{
    loop {
        let p: Vec3<F> = [
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        ];
        let r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        if r2 >= F::lit(R2_MIN) {
            return scale(p, F::one() / r2.sqrt());
        }
    }
}

impl Sampler for Gaussian {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        normalized_normals(rng)
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        normalized_normals(rng)
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        Some(0.25 / PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{angle_between, to_f64};
    use crate::rng::chunk_rng;

    #[test]
    fn f32_and_f64_agree_from_the_same_state() {
        let s = Gaussian::new(&SamplerParams::default()).unwrap();
        let mut rng = chunk_rng(5, 0, 0);
        for _ in 0..1000 {
            let mut r32 = rng.clone();
            let a = s.sample_f64(&mut rng);
            let b = s.sample_f32(&mut r32);
            assert_eq!(rng, r32);
            assert!(angle_between(a, to_f64(b)) < 1e-6);
        }
    }
}
