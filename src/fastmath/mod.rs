//! Fast elementary functions: for the samplers with a proven error bound, for the statistics
//! with a measured one.
//!
//! [`sincos_2pi_f32`] and [`sincos_2pi_f64`] give `(sin 2 pi u, cos 2 pi u)` for u in [0, 1),
//! the azimuth step of the equal-area cylindrical map, without a library `sin_cos`: the
//! reduction of `2 pi u` to a quadrant is exact there, so two short polynomials suffice, and
//! being branch-free they vectorize in batch loops. Bounds: at most 2 ulp in f32, at most
//! 2.25e-16 absolute in f64, and 1.91e-16 for [`sincos_2pi_fused_f64`], the same polynomials
//! by fused multiply-adds, which the f64 batch sampler uses (proof in the `sincos_2pi` module
//! docs; coefficients and bounds computed by `tools/sincos_remez.py`).
//!
//! For the statistics, `atan2` (the azimuth of the marginal tests) and `ln`, `ln_1p`
//! (Anderson-Darling's logarithms) follow fdlibm's methods and constants, branch-free so that
//! blocks of them vectorize; their error against libm is measured by their tests (at most
//! 1 ulp seen, 2 ulp asserted) rather than proven.

mod atan2;
mod coefficients;
mod log;
mod near_unit;
mod quarter_turns;
mod select;
mod sincos_2pi;
mod vector_dispatch;

pub(crate) use atan2::atan2;
pub(crate) use log::{ln, ln_1p};
pub(crate) use near_unit::{scaled_by_inverse_norm, NEAR_UNIT};
pub(crate) use quarter_turns::{quarter_turns, QUARTER_TURNS_MAX_ABS_ERROR};
pub(crate) use select::{select_f64, select_u32, truncate_clamped, truncate_clamped_u32};
#[cfg(target_arch = "x86_64")]
pub(crate) use vector_dispatch::avx512_detected;
#[cfg(test)]
pub(crate) use vector_dispatch::without_avx512;
pub(crate) use vector_dispatch::{realign_frame, with_fused_multiply_add, with_widest_vectors};

pub(crate) use coefficients::{COS_F32, COS_F64, SIN_F32, SIN_F64};
pub use sincos_2pi::{
    sincos_2pi_f32, sincos_2pi_f64, sincos_2pi_fused_f64, SINCOS_2PI_F32_MAX_ULP,
    SINCOS_2PI_F64_MAX_ABS_ERROR, SINCOS_2PI_FUSED_F64_MAX_ABS_ERROR,
};
pub(crate) use sincos_2pi::{
    sincos_quarter_turns_f32, sincos_quarter_turns_fused_f64, ROUND_F32, ROUND_F64,
};

#[cfg(test)]
mod tests;
