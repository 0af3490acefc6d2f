//! Quadrature on texels: midpoint rules on equal-solid-angle subtexels, and the sun disk's
//! share of the texels it touches.
//!
//! A texel is split into k x k subtexels of equal solid angle: equal steps in (phi, z) for
//! the zone-sector texels of the lat-long and cylindrical maps (`dOmega = dphi dz`), equal
//! steps in (u, v) for the equal-area octahedral map. The midpoint rule on them errs by
//! O(h^2) of a texel for smooth integrands and by the subtexels a discontinuity cuts for
//! indicator functions (the sun disk): about `perimeter / subtexel side` subtexels.

use super::parametrization::Parametrization;
use crate::geometry::{angle_between, versine_to_axis, Vec3};
use crate::targets::one_minus_cos;
use rayon::prelude::*;
use std::f64::consts::PI;

/// `int_texel f dOmega` by the midpoint rule on k x k subtexels of equal solid angle: equal
/// steps in (phi, z) for zone-sector texels, in (u, v) for the (equal-area) octahedral map.
pub(crate) fn midpoint_quadrature(
    param: Parametrization,
    w: usize,
    h: usize,
    i: usize,
    j: usize,
    k: usize,
    f: &dyn Fn(Vec3<f64>) -> f64,
) -> f64 {
    let omega_t = param.texel_solid_angle(w, h, i, j);
    let mut acc = 0.0;
    for_each_subtexel(param, w, h, i, j, k, &mut |o| acc += f(o));
    acc * omega_t / (k * k) as f64
}

/// Calls `f` at the centres of the k x k equal-solid-angle subtexels of texel (i, j).
pub(crate) fn for_each_subtexel(
    param: Parametrization,
    w: usize,
    h: usize,
    i: usize,
    j: usize,
    k: usize,
    f: &mut dyn FnMut(Vec3<f64>),
) {
    let kf = k as f64;
    match param.zone_sector(w, h, i, j) {
        Some(s) => {
            for b in 0..k {
                let z = s.z[0] + (s.z[1] - s.z[0]) * (b as f64 + 0.5) / kf;
                let r = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
                for a in 0..k {
                    let phi = s.phi[0] + (s.phi[1] - s.phi[0]) * (a as f64 + 0.5) / kf;
                    let (sp, cp) = phi.sin_cos();
                    f([r * cp, r * sp, z]);
                }
            }
        }
        None => {
            for b in 0..k {
                let v = (j as f64 + (b as f64 + 0.5) / kf) / h as f64;
                for a in 0..k {
                    let u = (i as f64 + (a as f64 + 0.5) / kf) / w as f64;
                    f(param.forward(u, v));
                }
            }
        }
    }
}

/// The texels a disk of half-angle `alpha` about `axis` may touch (centre within `alpha`
/// plus 1.1 times the texel's centre-to-boundary radius), each with the subtexels a side
/// (16 to 256) that make a subtexel at most 1/32 of the disk radius.
pub(crate) fn disk_texels(
    param: Parametrization,
    w: usize,
    h: usize,
    axis: Vec3<f64>,
    alpha: f64,
) -> Vec<(usize, usize, usize)> {
    let texel_centre = |i: usize, j: usize| {
        param.forward((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64)
    };
    let texel_radius = |i: usize, j: usize| {
        let c = texel_centre(i, j);
        let mut r: f64 = 0.0;
        for (a, b) in [
            (0.0, 0.0),
            (1.0, 0.0),
            (0.0, 1.0),
            (1.0, 1.0),
            (0.5, 0.0),
            (0.0, 0.5),
            (1.0, 0.5),
            (0.5, 1.0),
        ] {
            let u = ((i as f64 + a) / w as f64).min(1.0);
            let v = ((j as f64 + b) / h as f64).min(1.0);
            r = r.max(angle_between(c, param.forward(u, v)));
        }
        1.1 * r
    };
    (0..h)
        .into_par_iter()
        .flat_map_iter(|j| {
            (0..w).filter_map(move |i| {
                let d = angle_between(texel_centre(i, j), axis);
                if d > alpha + PI / 2.0 {
                    return None;
                }
                let r = texel_radius(i, j);
                let k = ((2.0 * r / (alpha / 32.0)).ceil() as usize).clamp(16, 256);
                (d <= alpha + r).then_some((i, j, k))
            })
        })
        .collect()
}

/// Adds to each texel average the sun disk's `int_{texel and disk} excess dOmega / Omega_t`,
/// over the [`disk_texels`].
pub(crate) fn add_sun(
    values: &mut [f64],
    param: Parametrization,
    w: usize,
    h: usize,
    sun: Vec3<f64>,
    alpha: f64,
    excess: &(dyn Fn(Vec3<f64>) -> f64 + Sync),
) {
    let cap = one_minus_cos(alpha);
    let adds: Vec<(usize, f64)> = disk_texels(param, w, h, sun, alpha)
        .par_iter()
        .map(|&(i, j, k)| {
            let mut acc = 0.0;
            for_each_subtexel(param, w, h, i, j, k, &mut |o| {
                if versine_to_axis(o, sun) <= cap {
                    acc += excess(o);
                }
            });
            (j * w + i, acc / (k * k) as f64)
        })
        .collect();
    for (idx, a) in adds {
        values[idx] += a;
    }
}
