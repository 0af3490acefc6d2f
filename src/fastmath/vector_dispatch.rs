//! Run-time dispatch of the engine's pass loops to AVX-512 or AVX2, and of fused multiply-adds
//! to the FMA instruction.
//!
//! The crate is built for baseline x86-64 (SSE2: two f64 lanes). [`with_widest_vectors`]
//! runs a closure inside a function compiled with `#[target_feature(enable = "avx2")]`, into
//! which LLVM inlines the closure and everything it calls inline (a callee's features are a
//! subset of the caller's), so the loops in it vectorize four f64 lanes wide. The CPU is asked
//! once (`is_x86_feature_detected!` caches CPUID in an atomic), a few ns against a loop of
//! thousands of directions. On a CPU with AVX-512 the closure is compiled for that instead,
//! eight f64 lanes wide.
//!
//! The three compilations give the same bits: Rust never contracts `a * b + c` into a fused
//! multiply-add by itself and never reassociates float sums, so a vectorized loop computes
//! each lane exactly as the scalar loop would (the same reasoning as the samplers' dispatch,
//! [`crate::samplers`]' `dispatch` module).

/// A local of this type realigns its function's stack frame to 64 bytes ([`realign_frame`]).
#[repr(C, align(64))]
struct FrameAlignment(u8);

/// Realigns the stack frame of the function it is inlined into to 64 bytes, so that the
/// compiler's 32-byte spill slots of AVX2 registers never straddle two cache lines.
///
/// Without it, the compiler keeps the frame 16-byte aligned (the ABI's) and spills with
/// unaligned moves to slots at multiples of 32 from the stack pointer (as the disassembly of
/// the harmonic block shows: `vmovupd %ymm0,(%rsp)`, no realignment); on a thread whose stack
/// depth puts the stack pointer at 16 mod 32, half the slots straddle two cache lines, and
/// every spill and reload of them is a split access. Which threads that hits depends on every frame
/// above, so an unrelated change can move it: the `sobolev` unit of 1e8 directions on two
/// threads took 0.58 s against 0.46 s, the same loop compiled to the same instructions, after
/// a change to the frames of its callers, and 0.47 s once its frame was realigned.
#[inline(always)]
pub(crate) fn realign_frame() {
    let frame = FrameAlignment(0);
    // Its address escapes, so it lives in the frame, with its alignment.
    std::hint::black_box(&frame);
}

/// Runs `f`, compiled for AVX-512 when the running CPU has it, else for AVX2 when it has
/// that, and for the baseline otherwise.
#[inline(always)]
pub(crate) fn with_widest_vectors<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if avx512_detected() {
            // SAFETY: the CPU has the features `avx512` is compiled for.
            return unsafe { avx512(f) };
        }
        #[target_feature(enable = "avx2")]
        unsafe fn avx2<R>(f: impl FnOnce() -> R) -> R {
            // The pass loops inlined here hold more vectors than there are registers.
            realign_frame();
            f()
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has the one feature `avx2` is compiled for.
            return unsafe { avx2(f) };
        }
    }
    f()
}

/// Whether the CPU has the AVX-512 subsets [`avx512`] is compiled for (the engine's
/// hand-written AVX-512 passes need no more). The `avx512*` target features need Rust 1.89;
/// older compilers build only the AVX2 and baseline paths.
#[cfg(target_arch = "x86_64")]
#[rustversion::since(1.89)]
#[inline(always)]
pub(crate) fn avx512_detected() -> bool {
    #[cfg(test)]
    if AVX512_SET_ASIDE.with(std::cell::Cell::get) {
        return false;
    }
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512dq")
        && std::arch::is_x86_feature_detected!("avx512vl")
        && std::arch::is_x86_feature_detected!("avx512bw")
        && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
#[rustversion::before(1.89)]
#[inline(always)]
pub(crate) fn avx512_detected() -> bool {
    false
}

#[cfg(test)]
thread_local! {
    /// Set by [`without_avx512`]: this thread's passes take the AVX2 path.
    static AVX512_SET_ASIDE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with this thread's passes and hand-written AVX-512 forms set aside, as on a CPU
/// with AVX2 and no AVX-512, so that the tests check both paths on a machine that has both.
#[cfg(test)]
pub(crate) fn without_avx512<R>(f: impl FnOnce() -> R) -> R {
    let before = AVX512_SET_ASIDE.with(|c| c.replace(true));
    let r = f();
    AVX512_SET_ASIDE.with(|c| c.set(before));
    r
}

/// `f` compiled for AVX-512: 32 vector registers of eight f64 lanes, and packed conversions
/// between f64 and 64-bit integers. Fused multiply-adds come with it, so a `mul_add` inlined
/// here is one instruction; it rounds once, as the C library's `fma` does on the other paths.
#[cfg(target_arch = "x86_64")]
#[rustversion::since(1.89)]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx512bw,avx2,fma")]
unsafe fn avx512<R>(f: impl FnOnce() -> R) -> R {
    // 64-byte spill slots, one cache line each.
    realign_frame();
    f()
}

#[cfg(target_arch = "x86_64")]
#[rustversion::before(1.89)]
unsafe fn avx512<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// Runs `f` compiled with the `fma` target feature when the running CPU has it, so that each
/// `mul_add` inlined into it is one instruction (one reached through a function pointer or a
/// call that is not inlined stays as compiled for the baseline); otherwise compiled for the
/// baseline, where `mul_add` calls the C library's `fma`. Both round each fused operation
/// once, correctly (`fastmath::sincos_2pi_fused_f64` has the caveat), so the bits are the
/// same either way: only the speed depends on the CPU. For scalar code whose batch
/// form already runs in an FMA-compiled variant (the samplers' `dispatch`).
#[inline(always)]
pub(crate) fn with_fused_multiply_add<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "fma")]
        unsafe fn fused<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        if std::arch::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU has the one feature `fused` is compiled for.
            return unsafe { fused(f) };
        }
    }
    f()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The switch the tests use to reach the AVX2 path on an AVX-512 CPU turns detection off
    /// for its closure only, nested or not, and on this thread only.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn without_avx512_sets_it_aside_for_its_closure_only() {
        let cpu = avx512_detected();
        assert!(!without_avx512(avx512_detected));
        assert!(!without_avx512(
            || without_avx512(avx512_detected) || avx512_detected()
        ));
        assert_eq!(avx512_detected(), cpu);
        let elsewhere = without_avx512(|| std::thread::spawn(avx512_detected).join());
        assert_eq!(elsewhere.expect("the thread ran"), cpu);
    }
}
