//! Checks: one file a kind. Each returns data (results), never prints.

pub mod binning;
#[warn(missing_docs)]
pub mod compare;
pub mod distance;
pub mod distortion;
pub mod jacobian;
pub mod power;
pub mod precision;
#[warn(missing_docs)]
pub mod reported_density;
pub mod reported_pdf;
#[warn(missing_docs)]
pub mod timing;
pub mod uniformity;
