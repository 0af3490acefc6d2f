//! What the samplers share about their parameters: checking `theta_max`, the lobe
//! parameters and the axis, refusing parameters a sampler does not take, and turning
//! coordinates about an axis into world coordinates.

use super::{Param, SamplerParams};
use crate::error::HatboxError;
use crate::geometry::{frame_from_axis, from_frame, norm, scale, Vec3};
use crate::real::Real;
use crate::targets::{Lobe, Z_AXIS};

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
    only_param(name, params, Some(Param::ThetaMax))?;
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

/// The lobe of a lobe sampler: `param` as given, else `default`, made into the lobe of
/// `param`'s family; an error naming the parameter and its range when it is missing or out
/// of range, or when another scalar parameter is given.
pub(crate) fn lobe(
    name: &str,
    params: &SamplerParams,
    param: Param,
    default: Option<f64>,
) -> Result<Lobe, HatboxError> {
    only_param(name, params, Some(param))?;
    let family = param.lobe_family().ok_or_else(|| {
        HatboxError::Invalid(format!(
            "sampler '{name}': {} is no lobe parameter",
            param.name()
        ))
    })?;
    let x = params.get(param).or(default).ok_or_else(|| {
        HatboxError::Invalid(format!(
            "sampler '{name}' needs {} ({})",
            param.name(),
            param.range()
        ))
    })?;
    Lobe::new(family, x).map_err(|e| HatboxError::Invalid(format!("sampler '{name}': {e}")))
}

/// An error when a sampler is given a scalar parameter other than the one it takes
/// (`takes`; `None` for a sampler that takes none): silently ignoring it would test
/// something other than what the user asked for.
pub(crate) fn only_param(
    name: &str,
    params: &SamplerParams,
    takes: Option<Param>,
) -> Result<(), HatboxError> {
    only_params(name, params, takes.as_slice())
}

/// [`only_param`] for a sampler that takes several parameters (`takes`).
pub(crate) fn only_params(
    name: &str,
    params: &SamplerParams,
    takes: &[Param],
) -> Result<(), HatboxError> {
    match params.given().find(|(p, _)| !takes.contains(p)) {
        None => Ok(()),
        Some((p, v)) => Err(HatboxError::Invalid(match takes {
            [] => format!("sampler '{name}' takes no {} (got {v:e})", p.name()),
            [t] => format!(
                "sampler '{name}' takes no {} (got {v:e}); its parameter is {}",
                p.name(),
                t.name()
            ),
            ts => format!(
                "sampler '{name}' takes no {} (got {v:e}); its parameters are {}",
                p.name(),
                ts.iter()
                    .map(|t| t.name())
                    .collect::<Vec<_>>()
                    .join(" and ")
            ),
        })),
    }
}

/// An error when a sampler that takes no scalar parameter (`theta_max`, `kappa`, `g`,
/// `alpha`, `exponent`, `theta_i`) is given one.
pub(crate) fn no_scalar_params(name: &str, params: &SamplerParams) -> Result<(), HatboxError> {
    only_param(name, params, None)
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

/// Both parameter checks of a sampler that takes neither a scalar parameter nor an axis.
pub(crate) fn no_params(name: &str, params: &SamplerParams) -> Result<(), HatboxError> {
    no_scalar_params(name, params)?;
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
