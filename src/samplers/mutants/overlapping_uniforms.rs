//! `mutant:overlapping-uniforms`: sample `i` made from uniforms `t_i, t_{i+1}` instead of
//! `t_{2i}, t_{2i+1}`.
//!
//! The bug: a batch sampler fills a buffer of uniforms and reads it with stride 1 instead of
//! 2 (`map(u[i], u[i + 1])` for `map(u[2 i], u[2 i + 1])`), or a sequence index is advanced by
//! one where it should advance by the dimension. Each direction is exactly uniform: its two
//! uniforms are distinct and independent, so its density is the correct `1 / (4 pi)` and every
//! test that looks at one direction at a time passes at any sample size. But successive
//! directions share a uniform: through the cylindrical map `phi_i = 2 pi t_i`,
//! `z_i = 2 t_{i+1} - 1`, so `phi_{i+1} = pi (z_i + 1)`, and a renderer averaging successive
//! directions averages dependent ones. Only the serial tests ([`crate::stats::serial`]) can
//! see it. One uniform consumed a sample; the single-sample form peeks the next uniform
//! without consuming it, so the stream of samples is that of the buffered bug exactly.

use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::maps::EqualAreaCylindrical;
use crate::rng::{uniform_f32, uniform_f64, HatRng};
use crate::samplers::axis::no_params;
use crate::samplers::{Sampler, SamplerInfo, SamplerParams, Uniforms};
use crate::targets::Target;
use std::f64::consts::PI;

/// The equal-area cylindrical map fed `(t_i, t_{i+1})` for sample `i` (see the module doc).
pub struct OverlappingUniforms {
    info: SamplerInfo,
}

impl OverlappingUniforms {
    /// The registry name.
    pub const NAME: &'static str = "mutant:overlapping-uniforms";

    /// The sampler; it takes no parameters.
    pub fn new(params: &SamplerParams) -> Result<OverlappingUniforms, HatboxError> {
        no_params(Self::NAME, params)?;
        Ok(OverlappingUniforms {
            info: SamplerInfo {
                name: Self::NAME.into(),
                claims: Target::UniformSphere,
                true_density: Some(
                    "1/(4 pi) for each direction, but successive directions are dependent: \
                     phi_{i+1} = pi (z_i + 1)"
                        .into(),
                ),
                defect: Some(
                    "uniform buffer read with stride 1: each sample reuses a uniform of the one \
                     before (marginals exact, successive samples dependent)",
                ),
                uniforms: Uniforms::Fixed(1),
                map: None,
            },
        })
    }
}

impl Sampler for OverlappingUniforms {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        let t = uniform_f64(rng);
        let next = uniform_f64(&mut rng.clone());
        EqualAreaCylindrical::forward(t, next)
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        let t = uniform_f32(rng);
        let next = uniform_f32(&mut rng.clone());
        EqualAreaCylindrical::forward(t, next)
    }
    fn pdf(&self, _omega: Vec3<f64>) -> Option<f64> {
        Some(0.25 / PI)
    }
    fn warp_arity(&self) -> usize {
        2
    }
    fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
        match *u {
            [a, b] => Some(EqualAreaCylindrical::forward(a, b)),
            _ => None,
        }
    }
    fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
        match *u {
            [a, b] => Some(EqualAreaCylindrical::forward(a, b)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::chunk_rng;

    #[test]
    fn successive_samples_share_a_uniform() {
        let s = OverlappingUniforms::new(&SamplerParams::default()).unwrap();
        let mut rng = chunk_rng(9, 0, 0);
        let a = s.sample_f64(&mut rng);
        let b = s.sample_f64(&mut rng);
        // phi_b = pi (z_a + 1), up to the rounding of the map.
        let phi_b = b[1].atan2(b[0]).rem_euclid(2.0 * PI);
        assert!(
            (phi_b - PI * (a[2] + 1.0)).abs() < 1e-12,
            "{phi_b} {}",
            a[2]
        );
        let mut batch = [[0.0f64; 3]; 2];
        s.fill_f64(&mut chunk_rng(9, 0, 0), &mut batch);
        assert_eq!(batch, [a, b]);
    }
}
