//! What the samplers share about their parameters: checking `theta_max` and the axis, and
//! turning coordinates about an axis into world coordinates.

use super::SamplerParams;
use crate::error::HatboxError;
use crate::geometry::{frame_from_axis, from_frame, norm, scale, Vec3};
use crate::real::Real;
use crate::targets::Z_AXIS;

/// The smallest cone half-angle a cone sampler accepts, radians. Below it even the versine
/// form's `2 sin^2(theta_max / 2)` (about 5e-17) is far under the resolution any check has,
/// and f32 outputs cannot place a direction that close to a non-coordinate axis anyway.
pub const THETA_MAX_MIN: f64 = 1e-8;

/// `theta_max` for a sampler that takes one: the given value, else `default`; an error when
/// neither exists or the value is outside [`THETA_MAX_MIN`, pi].
pub(crate) fn theta_max(
    name: &str,
    params: &SamplerParams,
    default: Option<f64>,
) -> Result<f64, HatboxError> {
    let t = params.theta_max.or(default).ok_or_else(|| {
        HatboxError::Invalid(format!(
            "sampler '{name}' needs theta_max (radians, in [{THETA_MAX_MIN:e}, pi])"
        ))
    })?;
    if !(THETA_MAX_MIN..=std::f64::consts::PI).contains(&t) {
        return Err(HatboxError::Invalid(format!(
            "sampler '{name}': theta_max {t:e} is outside [{THETA_MAX_MIN:e}, pi] (radians)"
        )));
    }
    Ok(t)
}

/// An error when a sampler that takes no `theta_max` is given one: silently ignoring it
/// would test something other than what the user asked for.
pub(crate) fn no_theta_max(name: &str, params: &SamplerParams) -> Result<(), HatboxError> {
    match params.theta_max {
        None => Ok(()),
        Some(t) => Err(HatboxError::Invalid(format!(
            "sampler '{name}' takes no theta_max (got {t:e})"
        ))),
    }
}

/// An error when a sampler without an axis (the uniform-sphere samplers and their mutants)
/// is given an axis other than the default z.
pub(crate) fn no_axis(name: &str, params: &SamplerParams) -> Result<(), HatboxError> {
    if params.axis == Z_AXIS {
        Ok(())
    } else {
        Err(HatboxError::Invalid(format!(
            "sampler '{name}' takes no axis (got {:?}; it samples the whole sphere about z)",
            params.axis
        )))
    }
}

/// Both parameter checks of a sampler that takes neither `theta_max` nor an axis.
pub(crate) fn no_params(name: &str, params: &SamplerParams) -> Result<(), HatboxError> {
    no_theta_max(name, params)?;
    no_axis(name, params)
}

/// The axis, normalized; an error when it is zero or not finite.
pub(crate) fn unit_axis(name: &str, params: &SamplerParams) -> Result<Vec3<f64>, HatboxError> {
    let a = params.axis;
    let n = norm(a);
    if !(n.is_finite() && n > 0.0) {
        return Err(HatboxError::Invalid(format!(
            "sampler '{name}': axis {a:?} is not a nonzero finite vector"
        )));
    }
    Ok(scale(a, 1.0 / n))
}

/// The frame of an axis-symmetric sampler: local `(x, y, z)` with z along the axis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AxisFrame {
    axis: Vec3<f64>,
    frame: [Vec3<f64>; 3],
    /// The axis is +z: local coordinates are world coordinates, with no rounding at all
    /// (which keeps tiny cones about z exact in f32).
    is_z: bool,
}

impl AxisFrame {
    pub(crate) fn new(axis: Vec3<f64>) -> AxisFrame {
        AxisFrame {
            axis,
            frame: frame_from_axis(axis),
            is_z: axis == Z_AXIS,
        }
    }

    pub(crate) fn axis(&self) -> Vec3<f64> {
        self.axis
    }

    /// Local coordinates to world coordinates, in `F`; the frame is rounded to `F`.
    #[inline(always)]
    pub(crate) fn world_of<F: Real>(&self, local: Vec3<F>) -> Vec3<F> {
        if self.is_z {
            return local;
        }
        let f = self.frame.map(|row| row.map(F::lit));
        from_frame(&f, local)
    }
}
