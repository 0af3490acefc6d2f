//! The chosen inputs of the precision sweep (see the parent module's doc) and the input-grid
//! step its angle bound allows for.

use crate::geometry::{angle_between, normalize, Vec3};
use crate::real::Real;

/// The input-grid step at `u`: the largest angle `f` moves when one coordinate moves by
/// `+-g`, staying in the closed square [0, 1]: the formulas are continuous up to its edge, and
/// a direction whose coordinate would be 1 (the cylindrical map's north pole) is represented
/// by the last float below 1.
pub(super) fn grid_step(f: &dyn Fn(&[f64]) -> Option<Vec3<f64>>, u: &[f64], g: f64) -> f64 {
    let Some(centre) = f(u) else { return 0.0 };
    let mut m = 0.0f64;
    let mut p = u.to_vec();
    for i in 0..u.len() {
        for d in [-g, g] {
            p[i] = u[i] + d;
            if (0.0..=1.0).contains(&p[i]) {
                if let Some(w) = f(&p) {
                    m = m.max(angle_between(normalize(w), normalize(centre)));
                }
            }
        }
        p[i] = u[i];
    }
    m
}

/// The chosen values of one coordinate (module doc), all in [0, 1).
pub(super) fn special_values<F: Real>() -> Vec<F> {
    let eps = F::epsilon();
    let half = F::lit(0.5);
    let one = F::one();
    vec![
        F::zero(),
        F::min_positive_value() * eps,
        F::min_positive_value(),
        eps / F::lit(2.0),
        F::lit(0.25),
        half - eps / F::lit(4.0),
        half,
        half + eps / F::lit(2.0),
        F::lit(0.75),
        one - eps,
        one - eps / F::lit(2.0),
    ]
}

/// Every `k`-tuple of chosen values.
pub(super) fn special_tuples<F: Real>(k: usize) -> Vec<Vec<F>> {
    let vals = special_values::<F>();
    let mut out: Vec<Vec<F>> = vec![Vec::new()];
    for _ in 0..k {
        out = out
            .into_iter()
            .flat_map(|t| {
                vals.iter().map(move |&v| {
                    let mut t = t.clone();
                    t.push(v);
                    t
                })
            })
            .collect();
    }
    out
}

/// The chosen directions for the inverses (module doc), rounded to `F`.
pub(super) fn special_directions<F: Real>() -> Vec<Vec3<F>> {
    let sub = F::min_positive_value().as_f64() * F::epsilon().as_f64();
    let ulp = F::epsilon().as_f64() / 2.0;
    let mut d: Vec<Vec3<f64>> = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
        [1.0, -0.0, 0.0],
        [-1.0, -0.0, 0.0],
        [-0.0, -0.0, 1.0],
        [-0.0, 0.0, -1.0],
    ];
    for t in [sub, 1e-30, ulp, ulp.sqrt()] {
        d.push([1.0, -t, 0.0]);
        d.push([1.0, -t, -t]);
        d.push([t, 0.0, 1.0]);
        d.push([0.0, -t, -1.0]);
        d.push([t, t, 1.0]);
        d.push([-t, t, -1.0]);
        d.push([1.0, 1.0, t]);
        d.push([-1.0, 1.0, -t]);
    }
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            d.push([sx, sy, 0.0]);
            for sz in [-1.0, 1.0] {
                d.push([sx, sy, sz]);
            }
        }
    }
    d.into_iter().map(|w| normalize(w).map(F::lit)).collect()
}

/// `u` widened exactly to f64, into `wide` (cleared first).
pub(super) fn widen_into<F: Real>(u: &[F], wide: &mut Vec<f64>) {
    wide.clear();
    wide.extend(u.iter().map(|x| x.as_f64()));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_values_are_in_the_unit_interval_and_distinct() {
        for v in [
            special_values::<f32>()
                .iter()
                .map(|x| *x as f64)
                .collect::<Vec<_>>(),
            special_values::<f64>(),
        ] {
            assert!(v.iter().all(|&x| (0.0..1.0).contains(&x)));
            let mut s = v.clone();
            s.sort_by(f64::total_cmp);
            s.dedup();
            assert_eq!(s.len(), v.len());
        }
        assert_eq!(special_tuples::<f32>(3).len(), 11 * 11 * 11);
    }
}
