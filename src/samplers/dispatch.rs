//! Run-time dispatch of the batch samplers to the widest vector unit the CPU has, and the
//! exact integer-to-float conversion their vectorized bodies share. Each batch sampler
//! writes one portable body, generic where the vector width matters, and `dispatched!`
//! compiles it three times (AVX-512, AVX2 with FMA, baseline) behind one function; a sampler
//! may give a hand-written body for one variant instead (the fast equal-area sampler's AVX2
//! intrinsics). The results are bit-identical across the three (tested in each sampler), so
//! a machine's vector features change its speed, never its output. Intel and AMD CPUs with
//! AVX2 also have FMA (both came with Haswell and Excavator); one without would take the
//! baseline for every sampler.
//!
//! How the dispatch works. The crate is built for the baseline x86-64 (SSE2), so an ordinary
//! function may use no wider instructions. `dispatched!` wraps the body, marked
//! `#[inline(always)]`, in `unsafe fn`s carrying `#[target_feature(enable = "avx2,fma")]` (or
//! the AVX-512 set): the body is inlined into each and LLVM vectorizes that copy for those
//! features. At each call `is_x86_feature_detected!` asks whether the running CPU has them
//! (CPUID once, then a cached atomic load, a few ns against a batch of thousands of
//! samples), and the widest variant it has runs; calling a `target_feature` function is
//! `unsafe` exactly because it must not run on a CPU without its features, which that check
//! rules out. Elsewhere than x86-64 only the baseline is compiled. The variants cannot
//! differ in their results: Rust never contracts `a * b + c` into a fused multiply-add by
//! itself, an explicit `mul_add` rounds once whether it is the instruction (AVX2 and AVX-512
//! variants) or the C library's `fma` (baseline), the bodies use no estimates (`rsqrt`,
//! `rcp`) and the same operations in the same order in every lane, and the one conversion a
//! width changes ([`int53_to_f64`]) is exact.

/// `n as f64` for `n < 2^53`, exact either way. `NATIVE = false` avoids the integer-to-float
/// conversion, which x86 has in packed form for 64-bit integers only from AVX-512DQ on. The
/// float with exponent field `0x433` and significand bits `n mod 2^52` is `2^52 + (n mod
/// 2^52)`; bit 52 of `n` falls on the exponent field's lowest bit, which `0x433` has set, so
/// OR-ing in all of `n` makes that float. It is `n` when bit 52 is set; otherwise subtracting
/// `2^52` leaves `n`, exactly (both in [2^52, 2^53)). Five integer and float operations a
/// lane, against eight for a split into 32-bit halves.
#[inline(always)]
pub(crate) fn int53_to_f64<const NATIVE: bool>(n: u64) -> f64 {
    if NATIVE {
        n as f64
    } else {
        const TWO_52_BITS: u64 = 0x4330_0000_0000_0000;
        let m = f64::from_bits(TWO_52_BITS | n);
        // All ones when bit 52 is clear (n < 2^53, so n >> 52 is 0 or 1), else zero.
        let bit_52_clear = (n >> 52).wrapping_sub(1);
        m - f64::from_bits(TWO_52_BITS & bit_52_clear)
    }
}

/// The uniform `(w >> 11) 2^-53` of a word, as `rng::uniform_f64` makes it, by
/// [`int53_to_f64`].
#[inline(always)]
pub(crate) fn uniform53<const NATIVE: bool>(w: u64) -> f64 {
    const TWO_M53: f64 = 1.0 / (1u64 << 53) as f64;
    int53_to_f64::<NATIVE>(w >> 11) * TWO_M53
}

/// `$name(rng, out)`: the batch body compiled for AVX-512 (packed 64-bit integer conversion,
/// 8 f64 lanes), for AVX2 with FMA (a CPU with AVX2 and without FMA takes the baseline), and for
/// the baseline, chosen at run time by CPU feature detection. The AVX-512 variant needs Rust
/// 1.89 (`avx512*` target features); older compilers build the other two.
macro_rules! dispatched {
    ($name:ident, $vec:ty, $avx512:expr, $avx2:expr, $base:expr) => {
        fn $name(rng: &mut HatRng, out: &mut [$vec]) {
            #[cfg(target_arch = "x86_64")]
            {
                /// Runs the AVX-512 variant if the CPU has it; false if it did not run.
                #[rustversion::since(1.89)]
                fn try_avx512(rng: &mut HatRng, out: &mut [$vec]) -> bool {
                    #[target_feature(enable = "avx512f,avx512dq,avx512vl,fma")]
                    unsafe fn avx512(rng: &mut HatRng, out: &mut [$vec]) {
                        crate::fastmath::realign_frame();
                        $avx512(rng, out)
                    }
                    let has = std::arch::is_x86_feature_detected!("avx512f")
                        && std::arch::is_x86_feature_detected!("avx512dq")
                        && std::arch::is_x86_feature_detected!("avx512vl")
                        && std::arch::is_x86_feature_detected!("fma");
                    if has {
                        // SAFETY: the features the function is compiled for are present.
                        unsafe { avx512(rng, out) };
                    }
                    has
                }
                #[rustversion::before(1.89)]
                fn try_avx512(_: &mut HatRng, _: &mut [$vec]) -> bool {
                    false
                }
                #[target_feature(enable = "avx2,fma")]
                unsafe fn avx2(rng: &mut HatRng, out: &mut [$vec]) {
                    // Some batches spill vectors (`fastmath::realign_frame`).
                    crate::fastmath::realign_frame();
                    $avx2(rng, out)
                }
                if try_avx512(rng, out) {
                    return;
                }
                if std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
                {
                    // SAFETY: the features the function is compiled for are present.
                    return unsafe { avx2(rng, out) };
                }
            }
            $base(rng, out)
        }
    };
}

pub(crate) use dispatched;

/// A batch sampler's two dispatched fills, `fill_f64_dispatched` and `fill_f32_dispatched`,
/// from its f64 body (generic over `NATIVE`: the packed 64-bit conversion in the AVX-512
/// variant only, [`int53_to_f64`]) and its f32 body.
macro_rules! dispatched_fills {
    ($f64_body:ident, $f32_body:ident) => {
        $crate::samplers::dispatch::dispatched!(
            fill_f64_dispatched,
            Vec3<f64>,
            $f64_body::<true>,
            $f64_body::<false>,
            $f64_body::<false>
        );
        $crate::samplers::dispatch::dispatched!(
            fill_f32_dispatched,
            Vec3<f32>,
            $f32_body,
            $f32_body,
            $f32_body
        );
    };
}

pub(crate) use dispatched_fills;
