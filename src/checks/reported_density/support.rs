//! The support a sampler declares, and the solid angle of a ring sector inside it.
//!
//! A test of directions against the pdf they report ([`super`]) knows the pdf only at the
//! samples, so it cannot find where the pdf is 0: the user declares it. The support is the
//! sphere, or the intersection of caps `omega . b >= cos(theta_max)` (a hemisphere is the cap of
//! `pi / 2`). GGX visible normals for an incident `wi` live on the hemisphere about the normal
//! and the one about `wi` (`max(0, wi . h)` in their pdf), a reflected direction on the cap
//! about the normal of `pi - theta_i`.
//!
//! The cells are sectors `h0 <= h < h1`, `phi0 <= phi < phi1` in the versine `h = 1 - cos theta`
//! and azimuth about the test's axis, with `d omega = dh dphi`. On the meridian at `phi` a cap
//! about `b` (in the axis's frame) is `A sin(theta) + B cos(theta) >= c` with
//! `A = b_x cos(phi) + b_y sin(phi)`, `B = b_z`: `R cos(theta - delta) >= c`, one arc of
//! `theta`, so one or two intervals of `h`. The sector's solid angle in the support is
//! `integral_{phi0}^{phi1} |[h0, h1] and allowed(phi)| dphi`: exact for caps about the axis
//! itself, by adaptive Gauss-Kronrod (to 1e-12 relative) for tilted ones.

use crate::error::HatboxError;
use crate::geometry::{dot, normalize, to_frame, Vec3};
use crate::stats::quadrature::integrate;
use crate::targets::one_minus_cos;
use std::f64::consts::{FRAC_PI_2, PI};

/// One cap `omega . axis >= cos_max` of a support.
#[derive(Clone, Debug, PartialEq)]
pub struct SupportCap {
    /// The cap's axis (unit).
    pub axis: Vec3<f64>,
    /// Its half-angle, radians, in (0, pi].
    pub theta_max: f64,
}

/// The sphere (no caps) or an intersection of caps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Support {
    /// The caps that intersect to the support; none for the sphere.
    pub caps: Vec<SupportCap>,
}

fn parse_axis_text(s: &str, what: &str) -> Result<Vec3<f64>, HatboxError> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| HatboxError::Invalid(format!("{what}: expected an axis x,y,z after '@'")))?;
    let a: Vec3<f64> = match v.as_slice() {
        [x, y, z] => [*x, *y, *z],
        _ => {
            return Err(HatboxError::Invalid(format!(
                "{what}: expected three numbers x,y,z after '@'"
            )))
        }
    };
    let len = dot(a, a).sqrt();
    if !(len.is_finite() && len > 0.0) {
        return Err(HatboxError::Invalid(format!(
            "{what}: the axis must be a finite nonzero vector"
        )));
    }
    Ok(normalize(a))
}

impl Support {
    /// Parses `sphere`, `hemisphere` or `cap:THETA_MAX`, each optionally `@x,y,z` (default: the
    /// test's `axis`); several specs intersect.
    pub fn parse(specs: &[String], axis: Vec3<f64>) -> Result<Support, HatboxError> {
        let mut caps = Vec::new();
        for spec in specs {
            let what = format!("--support '{spec}'");
            let (kind, cap_axis) = match spec.split_once('@') {
                Some((k, a)) => (k.trim(), parse_axis_text(a, &what)?),
                None => (spec.trim(), axis),
            };
            let theta_max = match kind {
                "sphere" => continue,
                "hemisphere" => FRAC_PI_2,
                k => match k.strip_prefix("cap:").map(str::parse::<f64>) {
                    Some(Ok(t)) if t > 0.0 && t <= PI => t,
                    Some(_) => {
                        return Err(HatboxError::Invalid(format!(
                            "{what}: THETA_MAX must be a number in (0, pi] (radians)"
                        )))
                    }
                    None => {
                        return Err(HatboxError::Invalid(format!(
                            "{what}: expected sphere, hemisphere or cap:THETA_MAX, each optionally @x,y,z"
                        )))
                    }
                },
            };
            caps.push(SupportCap {
                axis: cap_axis,
                theta_max,
            });
        }
        Ok(Support { caps })
    }

    /// True when the unit direction lies in every cap, allowing `tolerance` of `omega . axis`
    /// for the rounding of a direction on the boundary.
    pub fn contains(&self, omega: Vec3<f64>, tolerance: f64) -> bool {
        self.caps
            .iter()
            .all(|c| dot(omega, c.axis) >= c.theta_max.cos() - tolerance)
    }

    /// In words, for messages and JSON.
    pub fn describe(&self) -> String {
        if self.caps.is_empty() {
            return "the sphere".into();
        }
        let caps: Vec<String> = self
            .caps
            .iter()
            .map(|c| {
                let [x, y, z] = c.axis;
                if c.theta_max == FRAC_PI_2 {
                    format!("the hemisphere about ({x}, {y}, {z})")
                } else {
                    format!("the cap of {} rad about ({x}, {y}, {z})", c.theta_max)
                }
            })
            .collect();
        caps.join(" and ")
    }

    /// How far inside the support a unit direction is: the least `omega . b - cos(theta_max)`
    /// over the caps (infinite for the sphere, negative outside).
    pub fn depth(&self, omega: Vec3<f64>) -> f64 {
        self.caps
            .iter()
            .map(|c| dot(omega, c.axis) - c.theta_max.cos())
            .fold(f64::INFINITY, f64::min)
    }

    /// `integral of psi d omega` over the sector `h0..h1` x `phi0..phi1` about `frame[2]` inside
    /// the support, with the taper `psi = min(1, depth / depth0)` (`depth0 = 0`: no taper, the
    /// sector's solid angle in the support).
    pub fn sector_integral(
        &self,
        frame: &[Vec3<f64>; 3],
        (h0, h1): (f64, f64),
        (phi0, phi1): (f64, f64),
        depth0: f64,
    ) -> f64 {
        let local: Vec<(Vec3<f64>, f64)> = self
            .caps
            .iter()
            .map(|c| (to_frame(frame, c.axis), c.theta_max.cos()))
            .collect();
        let tilted = local.iter().any(|(b, _)| b[0].hypot(b[1]) > 1e-15);
        let inner = |phi: f64| meridian_integral(&local, phi, (h0, h1), depth0);
        if !tilted {
            return (phi1 - phi0) * inner(phi0);
        }
        let pieces = 16;
        let points: Vec<f64> = (0..=pieces)
            .map(|k| phi0 + (phi1 - phi0) * k as f64 / pieces as f64)
            .collect();
        let tol = 1e-12 * (phi1 - phi0) * (h1 - h0);
        integrate(inner, &points, tol, 8192).value
    }
}

fn arcs_in_versine(a: f64, b: f64, c: f64) -> Vec<(f64, f64)> {
    theta_arcs(a, b, c)
        .iter()
        .map(|&(t0, t1)| (one_minus_cos(t0), one_minus_cos(t1)))
        .collect()
}

/// `integral of psi dh` over `[h0, h1] and allowed(phi)` on the meridian at `phi`, for caps
/// `(b, cos_max)` in the axis's frame.
fn meridian_integral(
    caps: &[(Vec3<f64>, f64)],
    phi: f64,
    (h0, h1): (f64, f64),
    depth0: f64,
) -> f64 {
    let (sp, cp) = phi.sin_cos();
    // Per cap: `A sin(theta) + B cos(theta) >= c` on this meridian.
    let coeffs: Vec<(f64, f64, f64)> = caps
        .iter()
        .map(|&(b, c)| (b[0] * cp + b[1] * sp, b[2], c))
        .collect();
    let mut set = vec![(h0, h1)];
    let mut kinks = Vec::new();
    for &(a, b, c) in &coeffs {
        set = intersect(&set, &arcs_in_versine(a, b, c));
        if set.is_empty() {
            return 0.0;
        }
        if depth0 > 0.0 {
            // Where this cap's depth reaches depth0, psi has a kink.
            for (lo, hi) in arcs_in_versine(a, b, c + depth0) {
                kinks.extend([lo, hi]);
            }
        }
    }
    if depth0 <= 0.0 {
        return set.iter().map(|(a, b)| b - a).sum();
    }
    let psi = |h: f64| {
        let (ct, st) = (1.0 - h, (h * (2.0 - h)).max(0.0).sqrt());
        let depth = coeffs
            .iter()
            .map(|&(a, b, c)| a * st + b * ct - c)
            .fold(f64::INFINITY, f64::min);
        (depth / depth0).clamp(0.0, 1.0)
    };
    set.iter()
        .map(|&(lo, hi)| {
            let mut points = vec![lo];
            points.extend(kinks.iter().copied().filter(|&k| k > lo && k < hi));
            points.push(hi);
            points.sort_by(f64::total_cmp);
            integrate(psi, &points, 1e-13 * (hi - lo), 4096).value
        })
        .sum()
}

/// The `theta` in `[0, pi]` with `a sin(theta) + b cos(theta) >= c`, as intervals.
fn theta_arcs(a: f64, b: f64, c: f64) -> Vec<(f64, f64)> {
    let r = a.hypot(b);
    if r <= c {
        return Vec::new();
    }
    if -r >= c {
        return vec![(0.0, PI)];
    }
    let delta = a.atan2(b);
    let beta = (c / r).acos();
    [-2.0 * PI, 0.0, 2.0 * PI]
        .iter()
        .filter_map(|&k| {
            let (lo, hi) = ((delta - beta + k).max(0.0), (delta + beta + k).min(PI));
            (hi > lo).then_some((lo, hi))
        })
        .collect()
}

fn intersect(a: &[(f64, f64)], b: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for &(a0, a1) in a {
        for &(b0, b1) in b {
            let (lo, hi) = (a0.max(b0), a1.min(b1));
            if hi > lo {
                out.push((lo, hi));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::frame_from_axis;
    use std::f64::consts::TAU;

    fn total(support: &Support, axis: Vec3<f64>, rings: usize, sectors: usize) -> f64 {
        let f = frame_from_axis(axis);
        let mut s = 0.0;
        for i in 0..rings {
            for j in 0..sectors {
                let h = (
                    2.0 * i as f64 / rings as f64,
                    2.0 * (i + 1) as f64 / rings as f64,
                );
                let p = (
                    TAU * j as f64 / sectors as f64,
                    TAU * (j + 1) as f64 / sectors as f64,
                );
                s += support.sector_integral(&f, h, p, 0.0);
            }
        }
        s
    }

    #[test]
    fn sectors_add_up_to_the_support_for_caps_about_any_axis() {
        let z = [0.0, 0.0, 1.0];
        let tilt = normalize([0.6, 0.3, 0.5]);
        let sphere = Support::default();
        assert!((total(&sphere, z, 5, 7) - 4.0 * PI).abs() < 1e-12);
        let hemi = Support::parse(&["hemisphere@0.6,0.3,0.5".into()], z).unwrap();
        assert!((total(&hemi, z, 6, 5) - TAU).abs() < 1e-9);
        let cap = Support::parse(&["cap:0.4".into()], tilt).unwrap();
        let want = TAU * one_minus_cos(0.4);
        assert!((total(&cap, z, 9, 4) - want).abs() < 1e-9 * want);
        // A lune: hemispheres about z and about x meet in a quarter of the sphere.
        let lune = Support::parse(&["hemisphere".into(), "hemisphere@1,0,0".into()], z).unwrap();
        assert!((total(&lune, z, 4, 6) - PI).abs() < 1e-9);
        assert!((total(&lune, tilt, 4, 6) - PI).abs() < 1e-9);
    }

    #[test]
    fn a_quarter_sphere_sector_is_exact() {
        // Hemisphere x >= 0 and the half y >= 0 of the azimuth about z: a quarter of the sphere.
        let hemi = Support::parse(&["hemisphere@1,0,0".into()], [0.0, 0.0, 1.0]).unwrap();
        let f = frame_from_axis([0.0, 0.0, 1.0]);
        let a = hemi.sector_integral(&f, (0.0, 2.0), (0.0, PI), 0.0);
        assert!((a - PI).abs() < 1e-10, "{a}");
    }

    #[test]
    fn the_taper_integrates_to_its_closed_form() {
        // Hemisphere about z: psi = min(1, cos(theta) / d0), so the integral over the whole
        // hemisphere is 2 pi (1 - d0 / 2); the same cap seen from a tilted axis agrees.
        let d0 = 0.2;
        let z = [0.0, 0.0, 1.0];
        let hemi = Support::parse(&["hemisphere".into()], z).unwrap();
        let want = TAU * (1.0 - d0 / 2.0);
        let f = frame_from_axis(z);
        let a = hemi.sector_integral(&f, (0.0, 2.0), (0.0, TAU), d0);
        assert!((a - want).abs() < 1e-12, "{a} {want}");
        let tilt = normalize([0.5, -0.2, 0.7]);
        let f = frame_from_axis(tilt);
        let mut s = 0.0;
        for i in 0..4 {
            for j in 0..5 {
                let h = (0.5 * i as f64, 0.5 * (i + 1) as f64);
                let p = (TAU * j as f64 / 5.0, TAU * (j + 1) as f64 / 5.0);
                s += hemi.sector_integral(&f, h, p, d0);
            }
        }
        assert!((s - want).abs() < 1e-8, "{s} {want}");
    }

    #[test]
    fn contains_and_bad_specs() {
        let s = Support::parse(&["hemisphere".into()], [0.0, 0.0, 1.0]).unwrap();
        assert!(s.contains([0.0, 0.0, 1.0], 0.0) && !s.contains([0.0, 0.0, -1.0], 0.0));
        assert!(s.contains([1.0, 0.0, -1e-9], 1e-8));
        for bad in [
            "hemi",
            "cap:0",
            "cap:4",
            "cap:x",
            "sphere@1,2",
            "cap:1@0,0,0",
        ] {
            let e = Support::parse(&[bad.to_string()], [0.0, 0.0, 1.0]).unwrap_err();
            assert!(e.to_string().contains(bad), "{e}");
        }
    }
}
