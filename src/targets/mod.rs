//! Target distributions: what a sampler claims to sample, as a density on the sphere.
//!
//! Each target gives its pdf with respect to solid angle, its support, and its probability
//! integral transform to the uniform sphere (`to_uniform`): the map that sends the target
//! distribution to the uniform one, built from the target's own polar angle and azimuth
//! about its axis, computed from the direction in f64. The exact probabilities of partition
//! cells live with the partitions (`stats`).

use crate::geometry::{frame_from_axis, to_frame, versine_to_axis, Vec3};
use std::f64::consts::{FRAC_1_PI, PI, TAU};

mod density;
pub mod lobes;
mod reflected;
mod visible_normals;
pub use density::Density;
pub use lobes::Lobe;
pub use reflected::ggx_reflected;
pub use visible_normals::ggx_visible_normals;

/// A distribution of directions with a known density.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Uniform on the sphere, pdf `1 / (4 pi)`.
    UniformSphere,
    /// Uniform on the hemisphere `dot(omega, axis) >= 0`, pdf `1 / (2 pi)`.
    UniformHemisphere {
        /// The pole of the hemisphere (unit).
        axis: Vec3<f64>,
    },
    /// Cosine-weighted on the hemisphere about `axis`, pdf `cos(theta) / pi`.
    CosineHemisphere {
        /// The normal (unit): `cos theta = dot(omega, axis)`.
        axis: Vec3<f64>,
    },
    /// Uniform on the cap `theta <= theta_max` about `axis`,
    /// pdf `1 / (2 pi (1 - cos theta_max))`.
    Cap {
        /// The cap's centre (unit).
        axis: Vec3<f64>,
        /// The half-angle, radians, in (0, pi].
        theta_max: f64,
    },
    /// An axis-symmetric lobe (von Mises-Fisher, Henyey-Greenstein, GGX normals, Phong) about
    /// `axis`, with the pdf of [`Lobe::pdf_versine`].
    Lobe {
        /// The lobe's mode (unit).
        axis: Vec3<f64>,
        /// The lobe, about +z in its own frame.
        lobe: Lobe,
    },
    /// Any density, given by its pdf (world coordinates), with `axis` pointing at its mode:
    /// the fitted cells are rings about it. It has no probability integral transform.
    Density {
        /// Where the density peaks (unit).
        axis: Vec3<f64>,
        /// The pdf and its support.
        density: Density,
    },
}

/// The +z axis, `[0, 0, 1]`: the default axis of every axis-symmetric target and sampler.
pub const Z_AXIS: Vec3<f64> = [0.0, 0.0, 1.0];

/// `1 - cos(t)` without cancellation: `2 sin^2(t / 2)`.
#[inline]
pub fn one_minus_cos(t: f64) -> f64 {
    let s = (0.5 * t).sin();
    2.0 * s * s
}

/// The azimuth of `omega` about +z in [0, 2 pi), branch-free so that a block of them
/// vectorizes. Not libm's `atan2`, whose call and branches cost a tenth of a uniformity check:
/// [`crate::fastmath::atan2`], within 2 ulp of it.
#[inline(always)]
pub(crate) fn azimuth_about_z(omega: Vec3<f64>) -> f64 {
    let phi = crate::fastmath::atan2(omega[1], omega[0]);
    let phi = crate::fastmath::select_f64(phi < 0.0, phi + TAU, phi);
    // A tiny negative angle rounds up to 2 pi: that direction's azimuth is 0.
    crate::fastmath::select_f64(phi >= TAU, 0.0, phi)
}

/// The direction of the uniform sphere with `z = 1 - 2 w` and the azimuth `phi` of `l`, a
/// direction in the target's own frame (axis +z): `(cos phi, sin phi)` is `(x, y) / sqrt(x^2 +
/// y^2)` of `l`, with no trigonometry. On the axis, where `x` and `y` are zeros, they are the
/// sine and cosine of [`azimuth_about_z`], whose signed zeros pick which of the cells meeting
/// at the pole the transformed direction falls in. `w` is clamped into [0, 1] (values outside
/// come only from directions outside the support, which the vector checks count).
#[inline]
pub(crate) fn uniform_with_azimuth_of(w: f64, l: Vec3<f64>) -> Vec3<f64> {
    let TransformParts { z, r, rho, .. } = TransformParts::of(w, l);
    let (c, s) = if rho > 0.0 {
        (l[0] / rho, l[1] / rho)
    } else {
        let (s, c) = azimuth_about_z(l).sin_cos();
        (c, s)
    };
    [r * c, r * s, z]
}

/// What the transform of [`uniform_with_azimuth_of`] takes before the azimuth, shared with its
/// block form so that the two compute the same bits.
struct TransformParts {
    /// `w` clamped into [0, 1].
    w: f64,
    /// `z = 1 - 2 w`.
    z: f64,
    /// `r = 2 sqrt(w (1 - w))`, the radius at height z.
    r: f64,
    /// `rho = sqrt(x^2 + y^2)` of `l`: zero on the axis.
    rho: f64,
}

impl TransformParts {
    #[inline(always)]
    fn of(w: f64, l: Vec3<f64>) -> TransformParts {
        let w = w.clamp(0.0, 1.0);
        TransformParts {
            w,
            z: 1.0 - 2.0 * w,
            r: 2.0 * (w * (1.0 - w)).sqrt(),
            rho: TransformParts::rho(l),
        }
    }

    /// `rho = sqrt(x^2 + y^2)` of `l`.
    #[inline(always)]
    fn rho(l: Vec3<f64>) -> f64 {
        (l[0] * l[0] + l[1] * l[1]).sqrt()
    }
}

/// [`uniform_with_azimuth_of`] of a block in vector lanes: on entry `pit[i][0]` holds the
/// `w` of `local[i]`, on return `pit[i]` is `uniform_with_azimuth_of(w, local[i])`, the same
/// bits. The lanes on the axis (`rho = 0`), which need the trigonometric azimuth, keep their
/// `w` in `pit[i][1]` through the vector pass and are redone one by one after it.
#[inline(always)]
pub(crate) fn uniform_with_azimuth_of_block(pit: &mut [Vec3<f64>], local: &[Vec3<f64>]) {
    let mut on_axis = false;
    for (p, &l) in pit.iter_mut().zip(local) {
        let TransformParts { w, z, r, rho } = TransformParts::of(p[0], l);
        let off_axis = rho > 0.0;
        on_axis |= !off_axis;
        *p = [
            r * (l[0] / rho),
            crate::fastmath::select_f64(off_axis, r * (l[1] / rho), w),
            z,
        ];
    }
    if on_axis {
        for (p, &l) in pit.iter_mut().zip(local) {
            // As in the vector pass: a NaN rho counts as on the axis.
            let off_axis = TransformParts::rho(l) > 0.0;
            if !off_axis {
                *p = uniform_with_azimuth_of(p[1], l);
            }
        }
    }
}

impl Target {
    /// The same target about +z (what it is in its own frame).
    pub fn about_z(&self) -> Target {
        match self {
            Target::UniformSphere => Target::UniformSphere,
            Target::UniformHemisphere { .. } => Target::UniformHemisphere { axis: Z_AXIS },
            Target::CosineHemisphere { .. } => Target::CosineHemisphere { axis: Z_AXIS },
            Target::Cap { theta_max, .. } => Target::Cap {
                axis: Z_AXIS,
                theta_max: *theta_max,
            },
            Target::Lobe { lobe, .. } => Target::Lobe {
                axis: Z_AXIS,
                lobe: lobe.canonical().1,
            },
            Target::Density { axis, density } => Target::Density {
                axis: Z_AXIS,
                density: density.in_frame_of(*axis),
            },
        }
    }

    /// A target given by its pdf alone ([`Density`]), with `axis` (normalized here) pointing
    /// at its mode.
    pub fn density(axis: Vec3<f64>, density: Density) -> Target {
        let n = crate::geometry::norm(axis);
        let axis = if n.is_finite() && n > 0.0 {
            crate::geometry::scale(axis, 1.0 / n)
        } else {
            Z_AXIS
        };
        Target::Density { axis, density }
    }

    /// Whether the target has a probability integral transform ([`Target::to_uniform`]), on
    /// which the PIT-space binnings, the Sobolev, serial and marginal tests run. Every target
    /// but a [`Density`] given by its pdf alone has one.
    pub(crate) fn has_pit(&self) -> bool {
        !matches!(self, Target::Density { .. })
    }

    /// The lobe, for a lobe target.
    pub fn lobe(&self) -> Option<Lobe> {
        match *self {
            Target::Lobe { lobe, .. } => Some(lobe),
            _ => None,
        }
    }

    /// The names `parse` accepts, for error messages.
    pub const NAMES: [&'static str; 10] = [
        "uniform",
        "hemisphere",
        "cosine",
        "cap:THETA_MAX",
        "vmf:KAPPA",
        "hg:G",
        "ggx:ALPHA",
        "phong:EXPONENT",
        "ggx-visible:ALPHA:THETA_I",
        "ggx-reflected:ALPHA:THETA_O",
    ];

    /// Parses `uniform`, `hemisphere`, `cosine`, `cap:THETA_MAX` (radians, in
    /// [[`THETA_MAX_MIN`](crate::samplers::THETA_MAX_MIN), pi]) or a lobe
    /// (`vmf:KAPPA`, `hg:G`, `ggx:ALPHA`, `phong:EXPONENT`, see [`Lobe::parse`]).
    pub fn parse(s: &str, axis: Vec3<f64>) -> Result<Target, crate::error::HatboxError> {
        use crate::error::HatboxError;
        let n = crate::geometry::norm(axis);
        if !(n.is_finite() && n > 0.0) {
            return Err(HatboxError::Invalid(format!(
                "axis {axis:?} is not a nonzero finite vector"
            )));
        }
        let axis = crate::geometry::scale(axis, 1.0 / n);
        match s {
            "uniform" => Ok(Target::UniformSphere),
            "hemisphere" => Ok(Target::UniformHemisphere { axis }),
            "cosine" => Ok(Target::CosineHemisphere { axis }),
            _ => {
                if let Some(t) = s.strip_prefix("cap:") {
                    let theta_max: f64 = t.parse().map_err(|_| {
                        HatboxError::Invalid(format!(
                            "cap angle '{t}' is not a number (expected cap:THETA_MAX in radians, 1e-8 <= THETA_MAX <= pi)"
                        ))
                    })?;
                    let min = crate::samplers::THETA_MAX_MIN;
                    if !(min..=PI).contains(&theta_max) {
                        return Err(HatboxError::Invalid(format!(
                            "cap angle {theta_max:e} is outside [{min:e}, pi] (radians): below {min:e} rad no f32 or f64 direction resolves the cap"
                        )));
                    }
                    Ok(Target::Cap { axis, theta_max })
                } else if let Some((family, rest)) = s
                    .strip_prefix("ggx-visible:")
                    .map(|r| ("ggx-visible", r))
                    .or_else(|| {
                        s.strip_prefix("ggx-reflected:")
                            .map(|r| ("ggx-reflected", r))
                    })
                {
                    let bad = || {
                        HatboxError::Invalid(format!(
                            "target '{s}': expected {family}:ALPHA:THETA (roughness, and the polar angle of the incident direction in radians)"
                        ))
                    };
                    let (a, t) = rest.split_once(':').ok_or_else(bad)?;
                    let a: f64 = a.parse().map_err(|_| bad())?;
                    let t: f64 = t.parse().map_err(|_| bad())?;
                    if axis != Z_AXIS {
                        return Err(HatboxError::Invalid(format!(
                            "target '{s}': {family} is about the normal +z (the incident direction is in the xz-plane); --axis is not used"
                        )));
                    }
                    if family == "ggx-visible" {
                        ggx_visible_normals(a, t)
                    } else {
                        ggx_reflected(a, t)
                    }
                } else if let Some(lobe) = Lobe::parse(s) {
                    Ok(Target::Lobe { axis, lobe: lobe? })
                } else {
                    Err(HatboxError::unknown_name("target", s, &Target::NAMES))
                }
            }
        }
    }

    /// Short name, as `hatbox check --expect` spells it.
    pub fn name(&self) -> String {
        match self {
            Target::UniformSphere => "uniform".into(),
            Target::UniformHemisphere { .. } => "hemisphere".into(),
            Target::CosineHemisphere { .. } => "cosine".into(),
            Target::Cap { theta_max, .. } => format!("cap:{theta_max}"),
            Target::Lobe { lobe, .. } => lobe.name(),
            Target::Density { density, .. } => density.name().to_string(),
        }
    }

    /// The axis of the target's own frame: the axis it is symmetric about (z for the uniform
    /// sphere), pointing at its mass. For a backward lobe (Henyey-Greenstein with `g < 0`)
    /// that is the antipode of the axis it was given ([`Lobe::canonical`]), and
    /// [`Target::about_z`] is the forward lobe of `-g`.
    pub fn axis(&self) -> Vec3<f64> {
        match *self {
            Target::UniformSphere => Z_AXIS,
            Target::UniformHemisphere { axis }
            | Target::CosineHemisphere { axis }
            | Target::Cap { axis, .. }
            | Target::Density { axis, .. } => axis,
            Target::Lobe { axis, lobe } => {
                if lobe.canonical().0 {
                    crate::geometry::scale(axis, -1.0)
                } else {
                    axis
                }
            }
        }
    }

    /// `1 - cos(theta_max)`: the solid angle of the support over 2 pi.
    pub fn support_versine(&self) -> f64 {
        match *self {
            Target::UniformSphere => 2.0,
            Target::UniformHemisphere { .. } | Target::CosineHemisphere { .. } => 1.0,
            Target::Cap { theta_max, .. } => one_minus_cos(theta_max),
            Target::Lobe { lobe, .. } => lobe.support_versine(),
            Target::Density { ref density, .. } => density.support(),
        }
    }

    /// Density with respect to solid angle at the unit direction `omega`.
    pub fn pdf(&self, omega: Vec3<f64>) -> f64 {
        let h = versine_to_axis(omega, self.axis());
        match *self {
            Target::UniformSphere => 0.25 * FRAC_1_PI,
            Target::UniformHemisphere { .. } => {
                if h <= 1.0 {
                    0.5 * FRAC_1_PI
                } else {
                    0.0
                }
            }
            Target::CosineHemisphere { .. } => ((1.0 - h) * FRAC_1_PI).max(0.0),
            Target::Cap { .. } => {
                let hm = self.support_versine();
                if h <= hm {
                    1.0 / (TAU * hm)
                } else {
                    0.0
                }
            }
            Target::Lobe { lobe, .. } => lobe.canonical().1.pdf_versine(h),
            Target::Density { ref density, .. } => {
                if h <= density.support() {
                    density.pdf(omega)
                } else {
                    0.0
                }
            }
        }
    }

    /// The target's own coordinates of `omega`: `(w, phi)` with `w` the CDF of the polar
    /// angle about the axis and `phi` in [0, 2 pi) the azimuth in the axis frame. Under the
    /// target, `w ~ U(0, 1)` and `phi ~ U(0, 2 pi)`, independent:
    /// - uniform: `w = (1 - cos theta) / 2`;
    /// - hemisphere: `w = 1 - cos theta`;
    /// - cosine: `w = sin^2 theta`;
    /// - cap: `w = (1 - cos theta) / (1 - cos theta_max)`;
    /// - lobe: `w = W(1 - cos theta)`, its mass within that versine ([`Lobe::cdf_versine`]).
    ///
    /// `1 - cos theta` is `|omega - axis|^2 / 2`, stable near the axis. Outside the support,
    /// `w` exceeds 1 (or is undefined for the cosine target's lower half, where it returns
    /// `1 + h - 1 > 1`). `phi` comes from a branch-free `atan2` within 2 ulp of libm's, with
    /// the same bits on every CPU.
    pub fn own_coordinates(&self, omega: Vec3<f64>) -> (f64, f64) {
        (
            self.own_polar_within(omega, self.support_versine()),
            self.own_azimuth(omega),
        )
    }

    /// The `w` of [`Target::own_coordinates`], with the target's [`Target::support_versine`]
    /// given: a loop over directions works it out once (for a cap it is a sine) rather than
    /// once a direction.
    #[inline]
    pub(crate) fn own_polar_within(&self, omega: Vec3<f64>, support_versine: f64) -> f64 {
        let mut w = [versine_to_axis(omega, self.axis())];
        self.polar_within_of_versines(&mut w, support_versine);
        w[0]
    }

    /// [`Target::own_polar_within`] of each direction of a block, given in place by its
    /// versine to the axis `h = |omega - axis|^2 / 2`. The target's kind is decided once a
    /// block, so that each kind's loop is its arithmetic alone, in vector lanes where that is
    /// branch-free (a cap's is one division); [`Target::own_polar_within`] is this on a block
    /// of one, so the two give the same bits.
    #[inline(always)]
    pub(crate) fn polar_within_of_versines(&self, hs: &mut [f64], support_versine: f64) {
        match *self {
            Target::UniformSphere => hs.iter_mut().for_each(|h| *h *= 0.5),
            Target::UniformHemisphere { .. } => {}
            // sin^2 = (1 - cos)(1 + cos) = h (2 - h)
            Target::CosineHemisphere { .. } => hs.iter_mut().for_each(|h| {
                *h = if *h <= 1.0 { *h * (2.0 - *h) } else { *h };
            }),
            Target::Cap { .. } => hs.iter_mut().for_each(|h| *h /= support_versine),
            Target::Lobe { lobe, .. } => {
                let lobe = lobe.canonical().1;
                let hm = lobe.support_versine();
                for h in hs {
                    *h = if *h <= hm {
                        lobe.cdf_versine(*h)
                    } else {
                        1.0 + *h
                    };
                }
            }
            // No transform: the uniform sphere's coordinates, which the family never uses
            // as a PIT for such a target ([`Target::has_pit`]).
            Target::Density { .. } => hs.iter_mut().for_each(|h| *h *= 0.5),
        }
    }

    /// The `phi` of [`Target::own_coordinates`]: the azimuth in the axis frame.
    #[inline]
    pub(crate) fn own_azimuth(&self, omega: Vec3<f64>) -> f64 {
        azimuth_about_z(self.in_own_frame(omega))
    }

    /// `omega` in the axis frame (itself for the +z axis).
    #[inline]
    fn in_own_frame(&self, omega: Vec3<f64>) -> Vec3<f64> {
        let axis = self.axis();
        if axis == Z_AXIS {
            omega
        } else {
            to_frame(&frame_from_axis(axis), omega)
        }
    }

    /// The probability integral transform to the uniform sphere: the direction with
    /// `z = 1 - 2 w` and azimuth `phi` (see [`Target::own_coordinates`]). Under the target it
    /// is uniform on the sphere, so binning-free uniformity tests apply to every target.
    pub fn to_uniform(&self, omega: Vec3<f64>) -> Vec3<f64> {
        let w = self.own_polar_within(omega, self.support_versine());
        uniform_with_azimuth_of(w, self.in_own_frame(omega))
    }

    /// For a unit direction in the target's own frame (axis +z): itself when it lies strictly
    /// inside the support, otherwise the point just inside the support boundary at the same
    /// azimuth.
    ///
    /// The uniformity family bins directions that passed the vector checks, which allow a
    /// rounding tolerance; a direction exactly on the boundary (an f32 hemisphere sample with
    /// z = 0, probability 2^-24 a sample) would otherwise fall in a cell of probability 0 and
    /// reject a correct sampler. Moving it by at most the tolerance cannot hide a defect: the
    /// vector checks count every direction outside the support before this.
    pub(crate) fn nudge_into_support(&self, local: Vec3<f64>) -> Vec3<f64> {
        if matches!(self, Target::UniformSphere)
            || versine_to_axis(local, Z_AXIS) < self.versine_left_unnudged()
        {
            return local;
        }
        let h = self.support_versine() * (1.0 - 4.0 * f64::EPSILON);
        let r = (h * (2.0 - h)).sqrt();
        let rho = local[0].hypot(local[1]);
        if rho > 0.0 {
            [local[0] / rho * r, local[1] / rho * r, 1.0 - h]
        } else {
            [r, 0.0, 1.0 - h]
        }
    }

    /// The versine to +z below which [`Target::nudge_into_support`] leaves a direction as it
    /// is: the support's own, and infinite for the uniform sphere, which it never moves.
    #[inline]
    pub(crate) fn versine_left_unnudged(&self) -> f64 {
        match self {
            Target::UniformSphere => f64::INFINITY,
            _ => self.support_versine(),
        }
    }

    /// Whether `omega` lies in the support, allowing `tol` in `1 - cos theta`.
    pub fn in_support(&self, omega: Vec3<f64>, tol: f64) -> bool {
        matches!(self, Target::UniformSphere)
            || versine_to_axis(omega, self.axis()) <= self.largest_versine_in_support(tol)
    }

    /// The largest versine to the axis that [`Target::in_support`] accepts with tolerance
    /// `tol`: infinite for the uniform sphere, whose support is every direction.
    #[inline]
    pub(crate) fn largest_versine_in_support(&self, tol: f64) -> f64 {
        match self {
            Target::UniformSphere => f64::INFINITY,
            _ => self.support_versine() + tol,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_errors() {
        assert_eq!(
            Target::parse("uniform", Z_AXIS).unwrap(),
            Target::UniformSphere
        );
        assert!(matches!(
            Target::parse("cap:0.5", [0.0, 0.0, 2.0]).unwrap(),
            Target::Cap { theta_max, axis } if theta_max == 0.5 && axis == Z_AXIS
        ));
        assert!(Target::parse("cap:4", Z_AXIS).is_err());
        assert!(Target::parse("cap:x", Z_AXIS).is_err());
        let e = Target::parse("hemisphre", Z_AXIS).unwrap_err().to_string();
        assert!(e.contains("did you mean 'hemisphere'"), "{e}");
    }

    #[test]
    fn boundary_directions_move_just_inside() {
        let h = Target::UniformHemisphere { axis: Z_AXIS };
        let d = h.nudge_into_support([1.0, 0.0, 0.0]);
        assert!(d[2] > 0.0 && d[2] < 1e-14 && (crate::geometry::norm(d) - 1.0).abs() < 1e-15);
        assert_eq!(h.nudge_into_support([0.6, 0.0, 0.8]), [0.6, 0.0, 0.8]);
        let c = Target::Cap {
            axis: Z_AXIS,
            theta_max: 0.5,
        };
        let edge = [0.5f64.sin(), 0.0, 0.5f64.cos()];
        let d = c.nudge_into_support(edge);
        assert!(versine_to_axis(d, Z_AXIS) < c.support_versine());
        assert!(crate::geometry::angle_between(d, edge) < 1e-14);
    }

    #[test]
    fn own_coordinates_of_cap_boundary() {
        let t = Target::Cap {
            axis: Z_AXIS,
            theta_max: 1e-6,
        };
        let th: f64 = 1e-6;
        let (w, _) = t.own_coordinates([th.sin(), 0.0, th.cos()]);
        assert!((w - 1.0).abs() < 1e-9, "w = {w}");
    }

    /// The transform takes the azimuth's cosine and sine as `(x, y) / rho`: within a few ulp
    /// of the sine and cosine of the azimuth, and on the axis, where the signed zeros of `x`
    /// and `y` pick the cell at the pole, the same bits.
    #[test]
    fn the_transform_keeps_the_azimuth_without_trigonometry() {
        let by_angle = |w: f64, l: Vec3<f64>| {
            let r = 2.0 * (w * (1.0 - w)).sqrt();
            let (s, c) = azimuth_about_z(l).sin_cos();
            [r * c, r * s, 1.0 - 2.0 * w]
        };
        let mut rng = crate::rng::chunk_rng(21, 0, 0);
        for i in 0..100_000 {
            let v: Vec3<f64> = std::array::from_fn(|_| rand::Rng::random::<f64>(&mut rng) - 0.5);
            let l = crate::geometry::normalize(v);
            let w = (i as f64 + 0.5) / 1e5;
            let (a, b) = (uniform_with_azimuth_of(w, l), by_angle(w, l));
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() <= 1e-15, "{l:?}: {a:?} against {b:?}");
            }
        }
        for (x, y) in [(0.0, 0.0), (-0.0, 0.0), (0.0, -0.0), (-0.0, -0.0)] {
            for w in [0.0, 0.25, 1.0] {
                let l = [x, y, 1.0];
                let (a, b) = (uniform_with_azimuth_of(w, l), by_angle(w, l));
                assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "{l:?}, w = {w}");
            }
        }
    }

    /// The block form is the one-at-a-time transform to the bit, on-axis lanes included, and
    /// `w` outside [0, 1] is clamped alike.
    #[test]
    fn the_block_transform_is_the_single_one() {
        let mut rng = crate::rng::chunk_rng(22, 0, 0);
        let mut local: Vec<Vec3<f64>> = (0..1000)
            .map(|_| {
                let v: Vec3<f64> =
                    std::array::from_fn(|_| rand::Rng::random::<f64>(&mut rng) - 0.5);
                crate::geometry::normalize(v)
            })
            .collect();
        for (k, pole) in [
            [0.0, 0.0, 1.0],
            [-0.0, 0.0, 1.0],
            [0.0, -0.0, -1.0],
            [-0.0, -0.0, 1.0],
        ]
        .into_iter()
        .enumerate()
        {
            local[100 * k + 7] = pole;
        }
        let ws: Vec<f64> = (0..local.len())
            .map(|i| (i as f64 - 3.0) / (local.len() as f64 - 6.0))
            .collect();
        let mut pit: Vec<Vec3<f64>> = ws.iter().map(|&w| [w, 0.0, 0.0]).collect();
        uniform_with_azimuth_of_block(&mut pit, &local);
        for ((p, &w), &l) in pit.iter().zip(&ws).zip(&local) {
            let one = uniform_with_azimuth_of(w, l);
            assert_eq!(p.map(f64::to_bits), one.map(f64::to_bits), "{l:?}, w = {w}");
        }
    }
}
