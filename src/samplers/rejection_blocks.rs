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

use super::dispatch::uniform53;
use super::{axis, SamplerInfo, SamplerParams, Uniforms};
use crate::error::HatboxError;
use crate::geometry::Vec3;
use crate::real::Real;
use crate::rng::{f32_from_bits, uniform_f64, HatRng};
use crate::targets::Target;
use rand::RngCore;

/// A rejection sampler's own parts, in its own file: its info, its trial of `C` uniforms
/// (without a branch, as [`RejectionMethod::trial_parts`]), its batch fills and its pdf.
/// [`rejection_sampler!`] makes it a [`super::Sampler`] whose single samples are
/// [`until_kept`] of its trials, that counts them, and whose warp of `C` chosen uniforms is
/// one trial.
pub(crate) trait RejectionMethod<const C: usize>: Send + Sync {
    fn info(&self) -> &SamplerInfo;
    /// One trial of `C` uniforms, evaluated without a branch: the direction (garbage when
    /// rejected) and whether it is kept.
    fn trial_parts<F: Real>(u: [F; C]) -> (Vec3<F>, bool);
    /// The batch forms (`fill_f64_dispatched`, `fill_f32_dispatched` of
    /// [`super::dispatch::dispatched_fills`], over [`fill_f64_in_blocks`] and
    /// [`fill_f32_in_blocks`]): bit for bit repeated single samples.
    const FILL_F64: fn(&mut HatRng, &mut [Vec3<f64>]);
    const FILL_F32: fn(&mut HatRng, &mut [Vec3<f32>]);
    fn pdf(omega: Vec3<f64>) -> Option<f64>;

    /// One trial: the direction, or `None` when it is rejected.
    #[inline(always)]
    fn trial<F: Real>(u: [F; C]) -> Option<Vec3<F>> {
        let (p, keep) = Self::trial_parts(u);
        keep.then_some(p)
    }
    /// A sample and the number of trials it took (>= 1), each trial from
    /// [`uniforms_f64`].
    #[inline(always)]
    fn sample_f64_counting(&self, rng: &mut HatRng) -> (Vec3<f64>, u32) {
        until_kept(rng, |r| Self::trial(uniforms_f64::<C>(r)))
    }
    /// The f32 twin of [`RejectionMethod::sample_f64_counting`], from [`uniforms_f32`].
    #[inline(always)]
    fn sample_f32_counting(&self, rng: &mut HatRng) -> (Vec3<f32>, u32) {
        until_kept(rng, |r| Self::trial(uniforms_f32::<C>(r)))
    }
}

/// `impl Sampler for $t` of a [`RejectionMethod<$c>`] `$t`: single samples by [`until_kept`],
/// counted trials, its batch fills, pdf and warp. (A macro, not a blanket impl: Rust takes one
/// blanket impl of `Sampler`, and `warp.rs` has it.)
macro_rules! rejection_sampler {
    ($t:ty, $c:literal) => {
        impl $crate::samplers::Sampler for $t {
            fn info(&self) -> &$crate::samplers::SamplerInfo {
                RejectionMethod::<$c>::info(self)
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
                <$t as RejectionMethod<$c>>::FILL_F64(rng, out)
            }
            fn fill_f32(&self, rng: &mut HatRng, out: &mut [Vec3<f32>]) {
                <$t as RejectionMethod<$c>>::FILL_F32(rng, out)
            }
            fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
                <$t as RejectionMethod<$c>>::pdf(omega)
            }
            fn warp_arity(&self) -> usize {
                $c
            }
            fn warp_f64(&self, u: &[f64]) -> Option<Vec3<f64>> {
                <$t as RejectionMethod<$c>>::trial(<[f64; $c]>::try_from(u).ok()?)
            }
            fn warp_f32(&self, u: &[f32]) -> Option<Vec3<f32>> {
                <$t as RejectionMethod<$c>>::trial(<[f32; $c]>::try_from(u).ok()?)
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

/// The `C` f64 uniforms of one trial, `rng::uniform_f64` in order.
#[inline(always)]
pub(crate) fn uniforms_f64<const C: usize>(rng: &mut HatRng) -> [f64; C] {
    let mut u = [0.0; C];
    for x in u.iter_mut() {
        *x = uniform_f64(rng);
    }
    u
}

/// The `C` f32 uniforms of one trial: each pair from one output (high half, low half, as
/// `rng::uniform_pair_f32`), an odd last one from the next 32-bit output (as
/// `rng::uniform_f32`).
#[inline(always)]
pub(crate) fn uniforms_f32<const C: usize>(rng: &mut HatRng) -> [f32; C] {
    words_of_trial_u32::<C>(rng).map(f32_from_bits)
}

/// The 32-bit words of one f32 trial of `C` uniforms, in the order [`uniforms_f32`] takes
/// them.
#[inline(always)]
fn words_of_trial_u32<const C: usize>(rng: &mut HatRng) -> [u32; C] {
    let mut w = [0u32; C];
    let mut c = 0;
    while c + 1 < C {
        let x = rng.next_u64();
        (w[c], w[c + 1]) = ((x >> 32) as u32, x as u32);
        c += 2;
    }
    if c < C {
        w[c] = rng.next_u32();
    }
    w
}

/// The generator's next `C x B` words as `C` trials of `B` words each take them: trial k
/// draws `w[0][k], w[1][k], ...` in that order, as a trial of [`until_kept`] draws its
/// uniforms.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn words_u64<const C: usize, const B: usize>(rng: &mut HatRng) -> [[u64; B]; C] {
    let mut w = [[0u64; B]; C];
    for k in 0..B {
        for wc in w.iter_mut() {
            wc[k] = rng.next_u64();
        }
    }
    w
}

/// The generator's next words as `B` f32 trials of `C` uniforms take them
/// ([`uniforms_f32`]), one coordinate array per uniform.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn words_u32<const C: usize, const B: usize>(rng: &mut HatRng) -> [[u32; B]; C] {
    let mut w = [[0u32; B]; C];
    for k in 0..B {
        let mut c = 0;
        while c + 1 < C {
            let x = rng.next_u64();
            (w[c][k], w[c + 1][k]) = ((x >> 32) as u32, x as u32);
            c += 2;
        }
        if c < C {
            w[c][k] = rng.next_u32();
        }
    }
    w
}

/// The results of `B` trials, as three coordinate arrays and acceptance flags.
struct Block<F, const B: usize> {
    x: [F; B],
    y: [F; B],
    z: [F; B],
    keep: [bool; B],
}

impl<F: Copy + Default, const B: usize> Block<F, B> {
    fn new() -> Self {
        Block {
            x: [F::default(); B],
            y: [F::default(); B],
            z: [F::default(); B],
            keep: [false; B],
        }
    }

    /// Trial k's direction (garbage when rejected) and whether it is kept.
    #[inline(always)]
    fn set_parts(&mut self, k: usize, (p, keep): ([F; 3], bool)) {
        (self.x[k], self.y[k], self.z[k], self.keep[k]) = (p[0], p[1], p[2], keep);
    }
}

/// Fills `out` with accepted trials: `trials(rng, block)` runs the next `B` trials in order;
/// `one(rng)` is the sample-at-a-time rejection loop, which finishes the last (at most `B`)
/// samples.
#[inline(always)]
fn fill_in_blocks<F: Copy + Default, const B: usize>(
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

/// The f64 batch form of `M`, a method whose trial takes `C` uniforms, `B` trials a block: the
/// words as [`RejectionMethod::sample_f64_counting`] draws them, the uniforms
/// `(w >> 11) 2^-53` (converted exactly without the packed 64-bit conversion when `NATIVE` is
/// false) and the trials without a branch; the last samples by the rejection loop.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
pub(crate) fn fill_f64_in_blocks<
    M: RejectionMethod<C>,
    const C: usize,
    const B: usize,
    const NATIVE: bool,
>(
    rng: &mut HatRng,
    out: &mut [Vec3<f64>],
) {
    let trials = |rng: &mut HatRng, b: &mut Block<f64, B>| {
        let w = words_u64::<C, B>(rng);
        for k in 0..B {
            let mut u = [0.0; C];
            for c in 0..C {
                u[c] = uniform53::<NATIVE>(w[c][k]);
            }
            b.set_parts(k, M::trial_parts(u));
        }
    };
    fill_in_blocks(rng, out, trials, |r| {
        until_kept(r, |r| M::trial(uniforms_f64::<C>(r))).0
    })
}

/// The f32 twin of [`fill_f64_in_blocks`], from the words [`uniforms_f32`] takes.
// Index loops over parallel arrays (one per coordinate), the shape the vectorizer wants.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
pub(crate) fn fill_f32_in_blocks<M: RejectionMethod<C>, const C: usize, const B: usize>(
    rng: &mut HatRng,
    out: &mut [Vec3<f32>],
) {
    let trials = |rng: &mut HatRng, b: &mut Block<f32, B>| {
        let w = words_u32::<C, B>(rng);
        for k in 0..B {
            let mut u = [0.0; C];
            for c in 0..C {
                u[c] = f32_from_bits(w[c][k]);
            }
            b.set_parts(k, M::trial_parts(u));
        }
    };
    fill_in_blocks(rng, out, trials, |r| {
        until_kept(r, |r| M::trial(uniforms_f32::<C>(r))).0
    })
}
