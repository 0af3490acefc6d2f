//! A partition under a fixed random rotation: `cell(omega) = inner.cell(R omega)`.
//!
//! The K-th rotation for a seed is `Rotation::from_uniforms(u1, u2, u3)` (Shoemake 1992, a
//! uniform random rotation) with the three uniforms drawn from `chunk_rng(seed,
//! stream_id("partition-rotation"), K)`, so it is the same on every run and every machine.
//! A rotation keeps the uniform distribution, so the cell probabilities under the uniform
//! target are the inner partition's; for any other target the rotated cells have no exact
//! probabilities here (callers bin uniform or PIT-transformed data with them).

use super::no_exact_probabilities;
use crate::error::HatboxError;
use crate::fastmath::with_widest_vectors;
use crate::geometry::{Rotation, Vec3};
use crate::rng::{chunk_rng, stream_id, uniform_f64};
use crate::stats::{CellProbabilities, Partition, LOOKUP_BLOCK};
use crate::targets::Target;

/// `inner` seen through a fixed rotation.
#[derive(Clone, Debug)]
pub(crate) struct Rotated<P> {
    inner: P,
    rotation: Rotation,
    k: u64,
}

impl<P: Partition> Rotated<P> {
    /// `inner` under the `k`-th fixed rotation derived from `rotation_seed`.
    pub fn new(inner: P, rotation_seed: u64, k: u64) -> Rotated<P> {
        let mut rng = chunk_rng(rotation_seed, stream_id("partition-rotation"), k);
        let (u1, u2, u3) = (
            uniform_f64(&mut rng),
            uniform_f64(&mut rng),
            uniform_f64(&mut rng),
        );
        Rotated {
            inner,
            rotation: Rotation::from_uniforms(u1, u2, u3),
            k,
        }
    }

    /// The rotation `R` applied before the inner partition.
    #[cfg(test)]
    pub fn rotation(&self) -> Rotation {
        self.rotation
    }
}

impl<P: Partition> Partition for Rotated<P> {
    fn name(&self) -> String {
        format!("{}@rot{}", self.inner.name(), self.k)
    }

    fn len(&self) -> usize {
        self.inner.len()
    }

    #[inline]
    fn cell(&self, omega: Vec3<f64>) -> usize {
        self.inner.cell(self.rotation.apply(omega))
    }

    /// A block at a time: the rotated directions into a buffer (in vector lanes where the CPU
    /// has them, the same bits), then the inner partition's own `count_into` on it, so that
    /// an inner partition behind a `dyn` is called once a block and keeps its vectorized
    /// look-up.
    fn count_into(&self, dirs: &[Vec3<f64>], counts: &mut [u32]) {
        let mut rotated = [[0.0; 3]; LOOKUP_BLOCK];
        let rotation = self.rotation;
        for block in dirs.chunks(LOOKUP_BLOCK) {
            with_widest_vectors(
                #[inline(always)]
                || {
                    for (r, &omega) in rotated.iter_mut().zip(block) {
                        *r = rotation.apply(omega);
                    }
                },
            );
            self.inner.count_into(&rotated[..block.len()], counts);
        }
    }

    fn cell_probabilities(&self, target: &Target) -> Result<CellProbabilities, HatboxError> {
        match target {
            Target::UniformSphere => self.inner.cell_probabilities(target),
            _ => Err(no_exact_probabilities(
                &self.name(),
                target,
                "a rotated partition is only for uniform (or PIT-transformed) directions",
            )),
        }
    }
}
