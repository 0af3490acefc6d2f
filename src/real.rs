//! The floating-point types hatbox runs every map and sampler in.
//!
//! Renderers ship f32; references are computed in f64. Every map and sampler is written once,
//! generic over [`Real`], and instantiated for both, so a precision check compares the very
//! code a renderer would run in f32 against the same formula in f64.

use num_traits::{Float, FloatConst};
use std::fmt::{Debug, Display};

/// `f32` or `f64`: the arithmetic a map or sampler is evaluated in.
pub trait Real: Float + FloatConst + Debug + Display + Default + Send + Sync + 'static {
    /// Name of the type as shown in reports: `"f32"` or `"f64"`.
    const NAME: &'static str;
    /// Converts a literal or an f64 value to this type (rounding to nearest).
    fn lit(x: f64) -> Self;
    /// Widens (exactly) to f64.
    fn as_f64(self) -> f64;
}

impl Real for f32 {
    const NAME: &'static str = "f32";
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        self as f64
    }
}

impl Real for f64 {
    const NAME: &'static str = "f64";
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn as_f64(self) -> f64 {
        self
    }
}

/// Which of the two float types a check runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Precision {
    /// IEEE 754 binary32.
    F32,
    /// IEEE 754 binary64.
    F64,
}

impl Precision {
    /// Both precisions, f32 first.
    pub const BOTH: [Precision; 2] = [Precision::F32, Precision::F64];
    /// `"f32"` or `"f64"`, as in suite files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}
