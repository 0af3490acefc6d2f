//! The shape the rejection samplers (cube rejection, Marsaglia) share: the rejection loop, the
//! [`super::Sampler`] built on it ([`RejectionMethod`]: a sampler writes its trial, its warp
//! and its batch bodies, and gets the rest), and the batch form: trials a block at a time, evaluated
//! without branches, the accepted ones compacted in order.
//!
//! A sample-at-a-time rejection loop pays a mispredicted branch on about half its trials
//! (the cube keeps `pi / 6 = 52%`, Marsaglia `pi / 4 = 79%`; a random outcome cannot be
//! predicted), and its serial shape keeps the compiler from vectorizing the arithmetic. The
//! block form draws the words of `B` trials (the generator's serial chain), evaluates all `B`
//! trials in a loop with no branches (the rejected ones too: their work is thrown away, which
//! is cheaper than the branch), then writes every result to the next free slot and advances
//! the slot by the trial's acceptance bit.
//!
//! The trials are the rejection loop's, drawn from the same words in the same order, and the
//! accepted ones are kept in order, so the output equals repeated single samples bit for bit.
//! A block runs only while more than `B` slots are free, so the last samples always come from
//! the rejection loop itself; the rejected trials at the end of the last block are then the
//! ones that loop would have drawn and discarded first, and the generator ends in the same
//! state as well.

use super::{axis, SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::rng::HatRng;
use crate::targets::Target;
use rand::RngCore;

/// A rejection sampler's own parts, in its own file: its info, its trial in each precision
/// (drawing its uniforms from the generator in the order its batch bodies draw them), its
/// warp of chosen uniforms, its batch fills and its pdf. [`rejection_sampler!`] makes it a
/// [`super::Sampler`] whose single samples are [`until_kept`] of its trials and that counts
/// them.
pub(crate) trait RejectionMethod: Send + Sync {
    /// Uniforms one trial takes: the arity of its warp.
    const UNIFORMS_PER_TRIAL: usize;
    fn info(&self) -> &SamplerInfo;
    /// One trial in f64: the direction, or `None` when it is rejected.
    fn trial_f64(rng: &mut HatRng) -> Option<Vec3<f64>>;
    /// One trial in f32.
    fn trial_f32(rng: &mut HatRng) -> Option<Vec3<f32>>;
    /// The trial of `UNIFORMS_PER_TRIAL` chosen uniforms (`None` for another count).
    fn warp_f64(u: &[f64]) -> Option<Vec3<f64>>;
    fn warp_f32(u: &[f32]) -> Option<Vec3<f32>>;
    /// The batch forms (`fill_f64_dispatched`, `fill_f32_dispatched` of
    /// [`super::dispatch::dispatched_fills`]): bit for bit repeated single samples.
    const FILL_F64: fn(&mut HatRng, &mut [Vec3<f64>]);
    const FILL_F32: fn(&mut HatRng, &mut [Vec3<f32>]);
    fn pdf(omega: Vec3<f64>) -> Option<f64>;

    /// A sample and the number of trials it took (>= 1).
    fn sample_f64_counting(&self, rng: &mut HatRng) -> (Vec3<f64>, u32) {
        until_kept(rng, Self::trial_f64)
    }
    /// The f32 twin of [`RejectionMethod::sample_f64_counting`].
    fn sample_f32_counting(&self, rng: &mut HatRng) -> (Vec3<f32>, u32) {
        until_kept(rng, Self::trial_f32)
    }
}

/// `impl Sampler for $t` of a [`RejectionMethod`] `$t`: single samples by [`until_kept`],
/// counted trials, its batch fills, pdf and warp. (A macro, not a blanket impl: Rust takes one
/// blanket impl of `Sampler`, and `warp.rs` has it.)
macro_rules! rejection_sampler {
    ($t:ty) => {
        impl $crate::samplers::Sampler for $t {
            fn info(&self) -> &$crate::samplers::SamplerInfo {
                RejectionMethod::info(self)
            }
            fn sample_trials(
                &self,
                precision: $crate::real::Precision,
                rng: &mut HatRng,
            ) -> Option<u32> {
                Some(match precision {
                    $crate::real::Precision::F64 => self.sample_f64_counting(rng).1,
                    $crate::real::Precision::F32 => self.sample_f32_counting(rng).1,
                })
            }
            fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
                self.sample_f64_counting(rng).0
            }
            fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
                self.sample_f32_counting(rng).0
            }
            fn fill_f64(&self, rng: &mut HatRng, out: &mut [Vec3<f64>]) {
                <$t as RejectionMethod>::FILL_F64(rng, out)
            }
            fn fill_f32(&self, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
                <$t as RejectionMethod>::FILL_F32(rng, out)
            }
            fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
                <$t as RejectionMethod>::pdf(omega)
            }
            fn warp_arity(&self) -> usize {
                <$t as RejectionMethod>::UNIFORMS_PER_TRIAL
            }
            fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
                <$t as RejectionMethod>::warp_f64(u)
            }
            fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
                <$t as RejectionMethod>::warp_f32(u)
            }
        }
    };
}

pub(crate) use rejection_sampler;

/// The info of a correct rejection sampler of the uniform sphere, which takes no parameter
/// (refusing any in `params`), `uniforms` uniforms a sample on average.
pub(crate) fn uniform_sphere_info(
    name: &str,
    params: &SamplerParams,
    uniforms: f64,
) -> Result<SamplerInfo, HatboxError> {
    axis::no_params(name, params)?;
    Ok(SamplerInfo {
        name: name.into(),
        claims: Target::UniformSphere,
        true_density: None,
        defect: None,
        uniforms: Uniforms::Expected(uniforms),
        map: None,
    })
}

/// The rejection loop (von Neumann 1951): trials until one is kept; the sample and the number
/// of trials it took (>= 1, saturating).
#[inline(always)]
pub(crate) fn until_kept<T>(
    rng: &mut HatRng,
    mut trial: impl FnMut(&mut HatRng) -> Option<T>,
) -> (T, u32) {
    let mut trials = 0u32;
    loop {
        trials = trials.saturating_add(1);
        if let Some(w) = trial(rng) {
            return (w, trials);
        }
    }
}

/// The generator's next `C x B` words as `C` trials of `B` words each take them: trial k
/// draws `w[0][k], w[1][k], ...` in that order, as a trial of [`until_kept`] draws its
/// uniforms.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
pub(crate) fn words_u64<const C: usize, const B: usize>(rng: &mut HatRng) -> [[u64; B]; C] {
    let mut w = [[0u64; B]; C];
    for k in 0..B {
        for wc in w.iter_mut() {
            wc[k] = rng.next_u64();
        }
    }
    w
}

/// The results of `B` trials, as three coordinate arrays and acceptance flags.
pub(crate) struct Block<F, const B: usize> {
    pub x: [F; B],
    pub y: [F; B],
    pub z: [F; B],
    pub keep: [bool; B],
}

impl<F: Copy + Default, const B: usize> Block<F, B> {
    pub fn new() -> Self {
        Block {
            x: [F::default(); B],
            y: [F::default(); B],
            z: [F::default(); B],
            keep: [false; B],
        }
    }

    /// Trial k's direction (garbage when rejected) and whether it is kept.
    #[inline(always)]
    pub(crate) fn set_parts(&mut self, k: usize, (p, keep): ([F; 3], bool)) {
        (self.x[k], self.y[k], self.z[k], self.keep[k]) = (p[0], p[1], p[2], keep);
    }
}

/// Fills `out` with accepted trials: `trials(rng, block)` runs the next `B` trials in order;
/// `one(rng)` is the sample-at-a-time rejection loop, which finishes the last (at most `B`)
/// samples.
#[inline(always)]
pub(crate) fn fill_in_blocks<F: Copy + Default, const B: usize>(
    rng: &mut HatRng,
    out: &mut [[F; 3]],
    mut trials: impl FnMut(&mut HatRng, &mut Block<F, B>),
    mut one: impl FnMut(&mut HatRng) -> [F; 3],
) {
    let mut block = Block::<F, B>::new();
    let mut i = 0;
    while out.len() - i > B {
        trials(rng, &mut block);
        // At trial k, i <= (i at the block's start) + k < out.len(): every write is in range.
        for k in 0..B {
            out[i] = [block.x[k], block.y[k], block.z[k]];
            i += block.keep[k] as usize;
        }
    }
    for o in &mut out[i..] {
        *o = one(rng);
    }
}
