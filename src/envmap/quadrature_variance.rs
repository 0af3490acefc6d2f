//! The variance of one sample's importance-sampled estimate by quadrature rather than by
//! repeats: `int (L w)^2 / pdf dOmega - I^2` over the texels of a sampler's table. It is
//! free of the heavy tails that make a repeat-based variance of a small sun disk noisy, so it
//! is the figure claim C7 compares samplers by (`crate::envmap::efficiency`).

use super::samplers::EnvSampler;
use super::scenes::{Integral, Scene};

/// The variance of one sample's estimate, by quadrature rather than by repeats.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct QuadratureVariance {
    /// The sampler's name.
    pub sampler: String,
    /// The integral's label.
    pub integral: String,
    /// The known value of the integral, `int f w dOmega`.
    pub exact: f64,
    /// `int (f w)^2 / pdf dOmega`.
    pub(crate) second_moment: f64,
    /// `second_moment - exact^2`.
    pub variance_per_sample: f64,
    /// `variance_per_sample / exact^2`.
    pub rel_variance: f64,
}

/// `Var = int (L w)^2 / pdf dOmega - I^2` for a texel sampler of a scene, by the midpoint
/// rule on equal-solid-angle subtexels of every texel: 2 x 2 where the scene is smooth, and
/// for a sun-and-sky scene K x K (K from 16 to 256, subtexel <= 1/32 of the disk radius) on
/// the texels the disk may touch. Heavy tails make repeat-based variance estimates of the sun
/// noisy (the texels the disk barely touches); this is the figure to compare samplers by.
/// `None` for the baseline (no texels) or an integral without a known value.
pub fn variance_by_quadrature(
    sampler: &dyn EnvSampler,
    scene: &Scene,
    integral: Integral,
) -> Option<QuadratureVariance> {
    variances_by_quadrature(sampler, scene, &[integral]).pop()?
}

/// [`variance_by_quadrature`] of each of `integrals`, the same values bit for bit, from one
/// pass over the subtexels: their directions and the scene's radiance there, most of the
/// work, are the same for every integral; only the weight `w` differs.
pub fn variances_by_quadrature(
    sampler: &dyn EnvSampler,
    scene: &Scene,
    integrals: &[Integral],
) -> Vec<Option<QuadratureVariance>> {
    use super::parametrization::Parametrization;
    use super::quadrature::{disk_texels, for_each_subtexel};
    use rayon::prelude::*;
    let (Some(dist), Some(param)) = (sampler.distribution(), sampler.info().parametrization) else {
        return vec![None; integrals.len()];
    };
    // Every integral is summed; one without a known value is dropped at the end (callers
    // pass the known ones).
    let m = integrals.len();
    let (w, h) = (dist.width(), dist.height());
    let mut fine = std::collections::HashMap::new();
    if let Scene::SunAndSky {
        sun, half_angle, ..
    } = *scene
    {
        for (i, j, k) in disk_texels(param, w, h, sun, half_angle) {
            fine.insert((i, j), k);
        }
    }
    let rows: Vec<Vec<f64>> = (0..h)
        .into_par_iter()
        .map(|j| {
            let mut row = vec![0.0; m];
            let mut acc = vec![0.0; m];
            for i in 0..w {
                let k = fine.get(&(i, j)).copied().unwrap_or(2);
                let pdf_t = dist.pdf_texel(i, j);
                let omega_t = param.texel_solid_angle(w, h, i, j);
                acc.fill(0.0);
                for_each_subtexel(param, w, h, i, j, k, &mut |o| {
                    let radiance = scene.radiance(o);
                    if radiance == 0.0 {
                        // Every integrand is 0 here (a dark scene's texels are most of it).
                        return;
                    }
                    let jac = match param {
                        Parametrization::LatLong => {
                            2.0 * std::f64::consts::PI.powi(2) * o[0].hypot(o[1])
                        }
                        _ => 4.0 * std::f64::consts::PI,
                    };
                    for (a, integral) in acc.iter_mut().zip(integrals) {
                        let f = radiance * integral.weight(o);
                        if f != 0.0 {
                            *a += f * f * jac / pdf_t;
                        }
                    }
                });
                for (r, a) in row.iter_mut().zip(&acc) {
                    *r += a * omega_t / (k * k) as f64;
                }
            }
            row
        })
        .collect();
    integrals
        .iter()
        .enumerate()
        .map(|(q, integral)| {
            let exact = scene.integral(*integral)?;
            // Summed in row order: a parallel sum's order, and so its last bits, would depend
            // on how the rows were split between threads.
            let second_moment: f64 = rows.iter().map(|r| r[q]).sum();
            let variance = second_moment - exact * exact;
            Some(QuadratureVariance {
                sampler: sampler.info().name.to_string(),
                integral: integral.label(),
                exact,
                second_moment,
                variance_per_sample: variance,
                rel_variance: variance / (exact * exact),
            })
        })
        .collect()
}
