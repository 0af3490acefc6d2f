//! The RMSE-against-time curves of several samplers: the relative RMSE of an estimate of N
//! samples against the wall time of one estimate, at several N, for a log-log picture (an
//! unbiased estimator falls with slope -1/2).
//!
//! A unit has already timed R estimates of N0 samples for its efficiency figures
//! (`crate::envmap::efficiency`), and those give the curve's points at N0 and at its
//! multiples g N0 for free: the mean of g independent estimates of N0 samples is an estimate
//! of g N0 samples (the same estimator, `(1 / gN0) sum f w / pdf`, over the union of their
//! samples), and the sum of their wall times is its wall time, give or take g - 1 reads of the
//! clock. So only the counts below N0, and multiples whose R / g groups would be fewer than
//! the curve's own repeats, are timed afresh.

use super::efficiency::{
    figures_of_runs, side_by_side_runs, Contestant, Integrand, Known, Repeats, Runs,
};
use super::scenes::Scene;

/// Where a point of the curve came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CurvePointSource {
    /// Timed for the curve: `repeats` estimates, every contestant side by side.
    Timed { repeats: u64 },
    /// The unit's own timed estimates of this many samples, `repeats` of them.
    Measured { repeats: u64 },
    /// The unit's estimates pooled in consecutive groups of `group`: `repeats` estimates of
    /// `group` times the unit's samples, each timed as the sum of its group's times.
    Pooled { group: u64, repeats: u64 },
}

/// One sample count of the curve and where its estimates came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct CurvePoint {
    /// N, the samples of one estimate.
    pub samples: u64,
    /// Where its estimates came from.
    pub source: CurvePointSource,
}

/// `curves[k][c]`: contestant c's `(seconds per estimate, relative RMSE)` on integral k, one
/// point a sample count.
pub(crate) type Curves = Vec<Vec<Vec<(f64, f64)>>>;

/// Consecutive groups of `group` repeats `(estimate, seconds)` as one repeat each: the mean
/// of the estimates and the sum of the seconds. A partial group at the end is dropped, so
/// that every pooled estimate has the same number of samples.
pub(crate) fn pooled(runs: &[(f64, f64)], group: usize) -> Vec<(f64, f64)> {
    runs.chunks_exact(group.max(1))
        .map(|g| {
            let estimate = g.iter().map(|r| r.0).sum::<f64>() / g.len() as f64;
            (estimate, g.iter().map(|r| r.1).sum())
        })
        .collect()
}

/// The RMSE-against-time curves of every contestant on each of `known`, at each of
/// `sample_counts`: `out[k][c]` is contestant c's `(seconds per estimate, relative RMSE)` on
/// integral k at each count where both are positive, and beside it where each count's
/// estimates came from. `measured` is `(N0, runs)`, the unit's own estimates of N0 samples
/// ([`side_by_side_runs`] under the same contestants and integrals); a count g N0 with at
/// least `repeats` groups of g is taken from them (see the module doc), any other count is
/// timed: `repeats` estimates, side by side, streams of [`side_by_side_runs`] under `stream`.
pub(crate) fn error_curves(
    contestants: &[Contestant<'_>],
    scene: &Scene,
    known: &[Known<'_>],
    sample_counts: &[u64],
    (repeats, seed): (u64, u64),
    stream: u64,
    measured: (u64, &Runs),
) -> (Curves, Vec<CurvePoint>) {
    let integrand = Integrand::Scene(scene);
    let (n0, runs0) = measured;
    let measured_repeats = runs0
        .iter()
        .flatten()
        .map(|r| r.len() as u64)
        .min()
        .unwrap_or(0);
    let mut curves = vec![vec![Vec::new(); contestants.len()]; known.len()];
    let mut points = Vec::with_capacity(sample_counts.len());
    for &n in sample_counts {
        let group = if n0 > 0 && n % n0 == 0 { n / n0 } else { 0 };
        let (runs, source) = if group == 1 && measured_repeats >= repeats {
            let source = CurvePointSource::Measured {
                repeats: measured_repeats,
            };
            (None, source)
        } else if group > 1 && measured_repeats / group >= repeats {
            let g = group as usize;
            let pooled_runs: Runs = runs0
                .iter()
                .map(|of_k| of_k.iter().map(|est| pooled(est, g)).collect())
                .collect();
            let source = CurvePointSource::Pooled {
                group,
                repeats: measured_repeats / group,
            };
            (Some(pooled_runs), source)
        } else {
            let plan = Repeats {
                samples: n,
                repeats,
                seed,
            };
            let timed = side_by_side_runs(contestants, integrand, known, plan, stream);
            (Some(timed), CurvePointSource::Timed { repeats })
        };
        let figures = figures_of_runs(
            contestants,
            integrand,
            known,
            n,
            runs.as_ref().unwrap_or(runs0),
        );
        for (of_k, curves_k) in figures.iter().zip(curves.iter_mut()) {
            for (r, curve) in of_k.iter().zip(curves_k.iter_mut()) {
                if r.seconds > 0.0 && r.rmse > 0.0 {
                    curve.push((r.seconds, r.rel_rmse));
                }
            }
        }
        points.push(CurvePoint { samples: n, source });
    }
    (curves, points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pooling_averages_estimates_and_adds_times_in_whole_groups() {
        let runs = [(1.0, 0.5), (3.0, 0.25), (2.0, 1.0), (6.0, 2.0), (9.0, 9.0)];
        assert_eq!(pooled(&runs, 2), vec![(2.0, 0.75), (4.0, 3.0)]);
        assert_eq!(pooled(&runs, 1), runs.to_vec());
        assert!(pooled(&runs, 6).is_empty());
    }

    /// Pooled by fours, 256 estimates of N0 = 256 samples are 64 estimates of 1024, whose
    /// relative RMSE is half theirs for an unbiased estimator. For near-normal estimates the
    /// log of an RMSE from R repeats has a standard deviation of about `1 / sqrt(2 R)`, so the
    /// log of the ratio has `sqrt(1/128 + 1/512) = 0.10`; the bounds are 4 of those.
    #[test]
    fn pooled_points_are_estimates_of_the_pooled_sample_count() {
        use crate::envmap::SamplingMethod;
        use crate::envmap::{build_sampler, EnvSamplerKind, Integral, Parametrization};
        let scene = Scene::gradient_sky();
        let map = scene
            .to_map(Parametrization::EqualAreaCylindrical, 32, 16)
            .unwrap();
        let sampler = build_sampler(
            EnvSamplerKind::EqualAreaCylindrical,
            &map,
            SamplingMethod::Alias,
        )
        .unwrap();
        let contestants = [Contestant {
            short: "eac",
            sampler: sampler.as_ref(),
        }];
        let integral = Integral::TotalPower;
        let known = [Known {
            label: "power",
            integral,
            exact: scene.integral(integral).unwrap(),
        }];
        let plan = Repeats {
            samples: 256,
            repeats: 256,
            seed: 7,
        };
        let integrand = Integrand::Scene(&scene);
        let runs = side_by_side_runs(&contestants, integrand, &known, plan, 1);
        let (curves, points) = error_curves(
            &contestants,
            &scene,
            &known,
            &[64, 256, 1024, 4096],
            (48, 7),
            2,
            (256, &runs),
        );
        let sources: Vec<CurvePointSource> = points.iter().map(|p| p.source).collect();
        assert_eq!(
            sources,
            [
                CurvePointSource::Timed { repeats: 48 },
                CurvePointSource::Measured { repeats: 256 },
                CurvePointSource::Pooled {
                    group: 4,
                    repeats: 64
                },
                // 256 / 16 = 16 groups are fewer than the curve's 48 repeats.
                CurvePointSource::Timed { repeats: 48 },
            ]
        );
        let rel_rmse: Vec<f64> = curves[0][0].iter().map(|p| p.1).collect();
        assert_eq!(rel_rmse.len(), 4, "{rel_rmse:?}");
        let ratio = rel_rmse[2] / (rel_rmse[1] / 2.0);
        assert!((0.67..1.5).contains(&ratio), "{rel_rmse:?}: ratio {ratio}");
    }
}
