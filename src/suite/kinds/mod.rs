//! The check kinds a suite runs: adapters from the checks (which return data) to result rows.

pub(crate) mod compare;
mod density;
pub(crate) mod envmap;
mod jacobian;
pub(crate) mod precision;
mod timing;
mod uniformity;

pub use compare::CompareKind;
pub use density::{density_target_of, DensityKind};
pub use envmap::EnvmapKind;
pub use jacobian::JacobianKind;
pub use precision::PrecisionKind;
pub use timing::TimingKind;
pub use uniformity::UniformityKind;

/// Every check kind, for `hatbox run`.
pub fn all() -> Vec<Box<dyn crate::suite::CheckKind>> {
    vec![
        Box::new(UniformityKind),
        Box::new(JacobianKind),
        Box::new(PrecisionKind),
        Box::new(TimingKind),
        Box::new(EnvmapKind),
        Box::new(DensityKind),
        Box::new(CompareKind),
    ]
}
