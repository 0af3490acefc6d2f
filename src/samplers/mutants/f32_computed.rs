//! The `Sampler` shape of a mutant whose defect is f32 rounding: the f64 forms run the f32
//! computation and widen its result, so that `sample_f64` shows the same bug `sample_f32` has,
//! and both draw the same f32 uniforms (two from one generator output).

/// `impl Sampler for $ty`, from the type's `info` field and its inherent
/// `warp32(&self, u0: f32, u1: f32) -> Vec3<f32>` and `true_pdf(&self, omega) -> Option<f64>`:
/// single samples and `warp_f64` widen `warp32`'s output exactly (`to_f64`).
macro_rules! f32_computed_sampler {
    ($ty:ident) => {
        impl $crate::samplers::Sampler for $ty {
            fn info(&self) -> &$crate::samplers::SamplerInfo {
                &self.info
            }
            fn sample_f64(&self, rng: &mut $crate::rng::HatRng) -> $crate::geometry::Vec3<f64> {
                $crate::geometry::to_f64(self.sample_f32(rng))
            }
            fn sample_f32(&self, rng: &mut $crate::rng::HatRng) -> $crate::geometry::Vec3<f32> {
                let (u0, u1) = $crate::rng::uniform_pair_f32(rng);
                self.warp32(u0, u1)
            }
            fn pdf(&self, omega: $crate::geometry::Vec3<f64>) -> Option<f64> {
                self.true_pdf(omega)
            }
            fn warp_arity(&self) -> usize {
                2
            }
            fn warp_f64(&self, u: &[f64]) -> Option<$crate::geometry::Vec3<f64>> {
                match *u {
                    [a, b] => Some($crate::geometry::to_f64(self.warp32(a as f32, b as f32))),
                    _ => None,
                }
            }
            fn warp_f32(&self, u: &[f32]) -> Option<$crate::geometry::Vec3<f32>> {
                match *u {
                    [a, b] => Some(self.warp32(a, b)),
                    _ => None,
                }
            }
        }
    };
}

pub(crate) use f32_computed_sampler;
