//! Quadrature on texels: midpoint rules on equal-solid-angle subtexels, and the sun disk's
//! share of the texels it touches.
//!
//! A texel is split into k x k subtexels of equal solid angle: equal steps in (phi, z) for
//! the zone-sector texels of the lat-long and cylindrical maps (`dOmega = dphi dz`), equal
//! steps in (u, v) for the equal-area octahedral map. The midpoint rule on them errs by
//! O(h^2) of a texel for smooth integrands and by the subtexels a discontinuity cuts for
//! indicator functions (the sun disk): about `perimeter / subtexel side` subtexels.

use super::parametrization::{Parametrization, ZoneSector};
use super::texel_discs::{texel_centre, texel_discs, texel_radius, TexelDiscs};
use crate::geometry::{angle_between, norm, sub, versine_to_axis, Vec3};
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

/// [`midpoint_quadrature`] of an integrand of the height z alone, `f(omega) = g(omega_z)`: the
/// same subtexels and the same sum to the bit, without the subtexels' azimuths.
pub(crate) fn midpoint_quadrature_of_height(
    param: Parametrization,
    (w, h): (usize, usize),
    (i, j): (usize, usize),
    k: usize,
    g: &dyn Fn(f64) -> f64,
) -> f64 {
    let omega_t = param.texel_solid_angle(w, h, i, j);
    let mut acc = 0.0;
    match param.zone_sector(w, h, i, j) {
        Some(s) => {
            for b in 0..k {
                let gz = g(subtexel_height(&s, b, k));
                for _ in 0..k {
                    acc += gz;
                }
            }
        }
        None => for_each_subtexel_uv(w, h, i, j, k, &mut |u, v| acc += g(param.height(u, v))),
    }
    acc * omega_t / (k * k) as f64
}

/// The height of the subtexels of row b (of k) of a zone sector.
#[inline(always)]
fn subtexel_height(s: &ZoneSector, b: usize, k: usize) -> f64 {
    s.z[0] + (s.z[1] - s.z[0]) * (b as f64 + 0.5) / k as f64
}

/// Calls `f` at the (u, v) centres of the k x k subtexels of texel (i, j), v outer.
#[inline(always)]
fn for_each_subtexel_uv(
    w: usize,
    h: usize,
    i: usize,
    j: usize,
    k: usize,
    f: &mut impl FnMut(f64, f64),
) {
    let kf = k as f64;
    for b in 0..k {
        let v = (j as f64 + (b as f64 + 0.5) / kf) / h as f64;
        for a in 0..k {
            let u = (i as f64 + (a as f64 + 0.5) / kf) / w as f64;
            f(u, v);
        }
    }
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
            // The azimuth of a subtexel depends on its column alone: its sine and cosine are
            // taken once a column, not once a subtexel (k times fewer calls of libm's sincos).
            let mut trig_on_stack = [(0.0, 0.0); 8];
            let mut trig_on_heap = Vec::new();
            let trig: &mut [(f64, f64)] = if k <= trig_on_stack.len() {
                &mut trig_on_stack[..k]
            } else {
                trig_on_heap.resize(k, (0.0, 0.0));
                &mut trig_on_heap
            };
            for (a, t) in trig.iter_mut().enumerate() {
                let phi = s.phi[0] + (s.phi[1] - s.phi[0]) * (a as f64 + 0.5) / kf;
                *t = phi.sin_cos();
            }
            for b in 0..k {
                let z = subtexel_height(&s, b, k);
                let r = ((1.0 - z) * (1.0 + z)).max(0.0).sqrt();
                for &(sp, cp) in trig.iter() {
                    f([r * cp, r * sp, z]);
                }
            }
        }
        None => for_each_subtexel_uv(w, h, i, j, k, &mut |u, v| f(param.forward(u, v))),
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
    disk_texels_with(
        texel_discs(param, w, h).as_deref(),
        param,
        (w, h),
        axis,
        alpha,
    )
}

/// [`disk_texels`] with the grid's discs tabled, or (`None`) taken texel by texel: the same
/// texels either way.
fn disk_texels_with(
    discs: Option<&TexelDiscs>,
    param: Parametrization,
    (w, h): (usize, usize),
    axis: Vec3<f64>,
    alpha: f64,
) -> Vec<(usize, usize, usize)> {
    let keep = |i: usize, j: usize, c: Vec3<f64>, radius: &dyn Fn() -> f64| {
        let d = angle_between(c, axis);
        if d > alpha + PI / 2.0 {
            return None;
        }
        let r = radius();
        let k = ((2.0 * r / (alpha / 32.0)).ceil() as usize).clamp(16, 256);
        (d <= alpha + r).then_some((i, j, k))
    };
    let Some(discs) = discs else {
        // A grid too large to table: each disc as it is needed, the radius only for texels
        // facing the axis.
        return (0..h)
            .into_par_iter()
            .flat_map_iter(|j| {
                (0..w).filter_map(move |i| {
                    let c = texel_centre(param, w, h, i, j);
                    keep(i, j, c, &|| texel_radius(param, w, h, (i, j), c))
                })
            })
            .collect();
    };
    // The angle 2 asin(chord / 2) grows with the chord: a chord past the one of
    // reach = alpha + max_radius rules a texel out before any arcsine, since then its angle
    // exceeds reach >= alpha + r. The margin (1e-9 relative) is about 1e7 times the few ulp
    // that sin, asin and the chord's norm err by; reach / 2 below 1.5 keeps sin increasing
    // (below pi / 2), and a larger reach culls nothing.
    let reach = alpha + discs.max_radius;
    let far_chord = if reach < 3.0 {
        2.0 * (0.5 * reach).sin() * (1.0 + 1e-9) + 1e-12
    } else {
        f64::INFINITY
    };
    (0..h)
        .into_par_iter()
        .flat_map_iter(|j| {
            (0..w).filter_map(move |i| {
                let t = j * w + i;
                let c = discs.centres[t];
                if norm(sub(c, axis)) > far_chord {
                    return None;
                }
                keep(i, j, c, &|| discs.radii[t])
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabled_and_untabled_discs_pick_the_same_disk_texels() {
        use crate::geometry::normalize;
        for param in Parametrization::ALL {
            let (w, h) = (96 * param.aspect(), 96);
            let discs = texel_discs(param, w, h).unwrap();
            for (axis, alpha) in [
                ([0.3, -0.2, 0.9], 0.0046),
                ([0.0, 0.0, 1.0], 0.02),
                ([-0.7, 0.1, -0.1], 0.3),
                ([1.0, 0.0, 0.0], 2.0),
            ] {
                let axis = normalize(axis);
                let tabled = disk_texels_with(Some(&discs), param, (w, h), axis, alpha);
                let each = disk_texels_with(None, param, (w, h), axis, alpha);
                assert!(!tabled.is_empty(), "{param:?} {axis:?} {alpha}");
                assert_eq!(tabled, each, "{param:?} {axis:?} {alpha}");
            }
        }
    }

    #[test]
    fn quadrature_of_the_height_is_the_full_quadrature_to_the_bit() {
        let g = |z: f64| 0.3 + 1.7 * z - 0.4 * z * z;
        for param in Parametrization::ALL {
            let (w, h) = (12 * param.aspect(), 12);
            for j in 0..h {
                for i in 0..w {
                    for k in [1, 3, 8, 11] {
                        let full = midpoint_quadrature(param, w, h, i, j, k, &|o| g(o[2]));
                        let of_z = midpoint_quadrature_of_height(param, (w, h), (i, j), k, &g);
                        assert_eq!(full.to_bits(), of_z.to_bits(), "{param:?} ({i}, {j}) k={k}");
                    }
                }
            }
        }
    }
}
