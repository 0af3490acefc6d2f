//! How far a sampler's true density is from the target it claims: the total variation
//! distance `TV = 1/2 * integral |p - q| d omega`, by quadrature.
//!
//! The integral runs in the target's own polar coordinates, `d omega = sin(theta) dtheta
//! dphi`, where `|p - q| sin(theta)` stays bounded even for densities like the naive lat-long
//! map's `1 / (2 pi^2 sin theta)` (CLAIMS.md C4: TV = 0.2105). The theta range is split at
//! the target's support edge, where the integrand jumps (and, for a lobe, at its quantiles);
//! each piece uses the midpoint rule on 1024 x 512 cells, enough for the three digits a report
//! quotes.

use crate::geometry::{frame_from_axis, from_frame};
use crate::samplers::Sampler;
use crate::targets::Target;
use std::f64::consts::{PI, TAU};

/// `TV(sampler, claimed target)`, or `None` when the sampler has no density (all its mass on
/// a curve or a point: the distance is then 1, and says nothing a test needs).
pub fn total_variation_from_target(sampler: &dyn Sampler) -> Option<f64> {
    let target = sampler.info().claims.clone();
    let frame = frame_from_axis(target.axis());
    let edges: Vec<f64> = match target {
        Target::UniformSphere => vec![0.0, PI],
        Target::UniformHemisphere { .. } | Target::CosineHemisphere { .. } => {
            vec![0.0, PI / 2.0, PI]
        }
        Target::Cap { theta_max, .. } if theta_max < PI => vec![0.0, theta_max, PI],
        Target::Cap { .. } => vec![0.0, PI],
        Target::Density { .. } => {
            let edge = (1.0 - target.support_versine()).clamp(-1.0, 1.0).acos();
            if edge < PI {
                vec![0.0, edge, PI]
            } else {
                vec![0.0, PI]
            }
        }
        Target::Lobe { lobe, .. } => {
            // Pieces between the lobe's quantiles, so a narrow lobe gets all 1024 steps of
            // each piece where its mass is.
            let mut e = vec![0.0];
            for q in [0.25f64, 0.5, 0.75, 0.9, 0.99, 0.999, 0.9999] {
                let t = (1.0 - lobe.versine_of(q)).clamp(-1.0, 1.0).acos();
                if t > *e.last().unwrap() {
                    e.push(t);
                }
            }
            let edge = (1.0 - lobe.support_versine()).clamp(-1.0, 1.0).acos();
            if edge > *e.last().unwrap() {
                e.push(edge);
            }
            if PI > *e.last().unwrap() {
                e.push(PI);
            }
            e
        }
    };
    let (n_theta, n_phi) = (1024usize, 512usize);
    let mut total = 0.0;
    for w in edges.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let dt = (t1 - t0) / n_theta as f64;
        let dp = TAU / n_phi as f64;
        for i in 0..n_theta {
            let theta = t0 + (i as f64 + 0.5) * dt;
            let (st, ct) = theta.sin_cos();
            let mut ring = 0.0;
            for j in 0..n_phi {
                let phi = (j as f64 + 0.5) * dp;
                let (sp, cp) = phi.sin_cos();
                let omega = from_frame(&frame, [st * cp, st * sp, ct]);
                let p = sampler.pdf(omega)?;
                ring += (p - target.pdf(omega)).abs();
            }
            total += ring * st * dt * dp;
        }
    }
    Some(0.5 * total)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::samplers::{build, SamplerParams};

    #[test]
    fn naive_lat_long_is_0_2105_from_uniform() {
        // Closed form: TV = 1/2 * integral_0^pi |1/pi - sin(theta)/2| dtheta; the integrand
        // changes sign at theta_0 = asin(2/pi), which gives TV = 2 theta_0 / pi + cos(theta_0) - 1.
        let t0 = (2.0 / PI).asin();
        let exact = 2.0 * t0 / PI + t0.cos() - 1.0;
        let s = build("lat-long-naive", &SamplerParams::default()).unwrap();
        let tv = total_variation_from_target(s.as_ref()).unwrap();
        assert!((tv - 0.2105).abs() < 5e-4, "tv = {tv}");
        assert!((tv - exact).abs() < 1e-5, "tv = {tv}, exact = {exact}");
    }

    #[test]
    fn a_correct_sampler_is_at_distance_zero() {
        let s = build(
            "cone-versine",
            &SamplerParams {
                theta_max: Some(0.2),
                ..Default::default()
            },
        )
        .unwrap();
        assert!(total_variation_from_target(s.as_ref()).unwrap() < 1e-12);
        let s = build("mutant:shared-uniform", &SamplerParams::default()).unwrap();
        assert!(total_variation_from_target(s.as_ref()).is_none());
    }
}
