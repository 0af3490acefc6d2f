//! Checks: one file a kind. Each returns data (results), never prints.

pub mod binning;
pub mod compare;
pub mod distance;
pub mod distortion;
pub mod jacobian;
pub mod power;
pub mod precision;
pub mod reported_density;
pub mod reported_pdf;
pub mod timing;
pub mod uniformity;
