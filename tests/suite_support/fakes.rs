//! Small fake check kinds for tests/suite.rs: they implement [`CheckKind`] the way the real
//! kinds must (rows from `PlannedUnit::result`, random numbers from `chunk_rng`, chunks merged
//! in order, progress through `advance`), with figures simple enough to know exactly.

use hatbox::error::HatboxError;
use hatbox::figures::{CellGrid, Heatmap, LinePlot, Series, SphereField};
use hatbox::results::Outcome;
use hatbox::suite::evidence::Figures;
use hatbox::suite::{Artifact, CheckKind, PlannedUnit, Plot, RunContext, TestSpec, UnitOutput};
use rayon::prelude::*;

/// A jacobian kind that computes the figures from the maps' analytic area elements and exact
/// texel solid angles (the real kind uses finite differences), with all three plot types.
pub struct FakeJacobian;

impl CheckKind for FakeJacobian {
    fn kind(&self) -> &'static str {
        "jacobian"
    }
    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let map = hatbox::maps::by_name(unit.subject.map().unwrap())?;
        let four_pi = 4.0 * std::f64::consts::PI;
        let mut out = UnitOutput::default();
        for t in &unit.tests {
            let mut r = unit.result(&t.name());
            match *t {
                TestSpec::AreaElement { w, h } => {
                    let (w, h) = (w as usize, h as usize);
                    let mut values = Vec::with_capacity(w * h);
                    for j in 0..h {
                        for i in 0..w {
                            let (u, v) = ((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64);
                            values.push(map.area_element(u, v) / four_pi);
                        }
                    }
                    let dev = values.iter().map(|x| (x - 1.0).abs()).fold(0.0, f64::max);
                    r.metrics.insert("max_rel_dev_4pi".into(), dev.into());
                    r.metrics.insert("grid".into(), format!("{w}x{h}").into());
                    r.threshold = Some(1e-9);
                    // The claims read typed figures, as the real kind hands them.
                    out.figures.push((
                        r.id.clone(),
                        Figures::AreaElement {
                            max_rel_dev_4pi: dev,
                            bound: 1e-9,
                            grid: format!("{w}x{h}"),
                        },
                    ));
                    r.outcome = if map.is_equal_area() && dev > 1e-9 {
                        Outcome::Reject
                    } else {
                        Outcome::Accept
                    };
                    out.artifacts.push(Artifact {
                        name: "area-element".into(),
                        caption: format!("Area element / 4 pi over (u, v) of {}", map.name()),
                        plot: Plot::Heatmap(Heatmap {
                            title: format!("{}: area element / 4 pi", map.name()),
                            x_label: "u".into(),
                            y_label: "v".into(),
                            value_label: "J / 4 pi".into(),
                            nx: w,
                            ny: h,
                            values,
                            x_range: (0.0, 1.0),
                            y_range: (0.0, 1.0),
                            centre: Some(1.0),
                            log: false,
                            log_y: false,
                        }),
                    });
                    let (nt, np) = (45, 90);
                    let mut ratio = Vec::with_capacity(nt * np);
                    for i in 0..nt {
                        for j in 0..np {
                            let theta = (i as f64 + 0.5) / nt as f64 * std::f64::consts::PI;
                            let phi = (j as f64 + 0.5) / np as f64 * std::f64::consts::TAU;
                            let omega = [
                                theta.sin() * phi.cos(),
                                theta.sin() * phi.sin(),
                                theta.cos(),
                            ];
                            let [u, v] = map.inverse_f64(omega);
                            ratio.push(four_pi / map.area_element(u, v));
                        }
                    }
                    out.artifacts.push(Artifact {
                        name: "density".into(),
                        caption:
                            "Density of uniform (u, v) through the map over the uniform density"
                                .into(),
                        plot: Plot::Sphere(SphereField::ratio(
                            format!("{}: pdf / uniform", map.name()),
                            CellGrid::ThetaPhi {
                                n_theta: nt,
                                n_phi: np,
                            },
                            ratio,
                        )),
                    });
                }
                TestSpec::Texels { w, h } => {
                    let (w, h) = (w as usize, h as usize);
                    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
                    let mut rows = Vec::new();
                    for j in 0..h {
                        for i in 0..w {
                            let a = map.texel_solid_angle(w, h, i, j);
                            lo = lo.min(a);
                            hi = hi.max(a);
                        }
                        rows.push((j as f64, map.texel_solid_angle(w, h, 0, j)));
                    }
                    r.metrics
                        .insert(format!("texel_ratio_{w}x{h}"), (hi / lo).into());
                    out.figures.push((
                        r.id.clone(),
                        Figures::TexelRatio {
                            grid: format!("{w}x{h}"),
                            ratio: hi / lo,
                        },
                    ));
                    r.threshold = Some(1e-9);
                    r.outcome = if map.is_equal_area() && hi / lo - 1.0 > 1e-9 {
                        Outcome::Reject
                    } else {
                        Outcome::Accept
                    };
                    out.artifacts.push(Artifact {
                        name: "texels".into(),
                        caption: "Solid angle of texel (0, j) per row j".into(),
                        plot: Plot::Lines(LinePlot {
                            title: format!("{}: texel solid angle per row", map.name()),
                            x_label: "row j".into(),
                            y_label: "sr".into(),
                            series: vec![Series {
                                label: map.name().into(),
                                points: rows,
                            }],
                            log_x: false,
                            log_y: true,
                        }),
                    });
                }
                _ => unreachable!("the suite lists only area and texel tests"),
            }
            ctx.advance(unit.samples);
            out.results.push(r);
        }
        Ok(out)
    }
}

/// A kind that makes p-values from the unit's own random stream, in parallel chunks merged in
/// order: the mean of `samples` uniforms turned into a two-sided normal p-value (a real test
/// of the generator, exact enough at these sizes). For expect = reject it shifts the mean so
/// the first test must reject.
pub struct FakePValues;

fn normal_sf(z: f64) -> f64 {
    // Abramowitz and Stegun 7.1.26 for erfc, |error| < 1.5e-7: enough for a fake.
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.3275911 * x);
    let poly = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))));
    0.5 * poly * (-x * x).exp()
}

impl CheckKind for FakePValues {
    fn kind(&self) -> &'static str {
        "precision"
    }
    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        let chunk = 512u64;
        let chunks = unit.samples.div_ceil(chunk);
        let mut out = UnitOutput::default();
        for (k, t) in unit.tests.iter().enumerate() {
            let sums: Vec<f64> = (0..chunks)
                .into_par_iter()
                .map(|c| {
                    let mut rng = ctx.chunk_rng(unit, c * 16 + k as u64);
                    let n = chunk.min(unit.samples - c * chunk);
                    let s: f64 = (0..n).map(|_| hatbox::rng::uniform_f64(&mut rng)).sum();
                    ctx.advance(n);
                    s
                })
                .collect();
            let n = unit.samples as f64;
            let mut mean = sums.iter().sum::<f64>() / n;
            if unit.expect == hatbox::results::Expect::Reject && k == 0 {
                mean += 0.05;
            }
            let z = (mean - 0.5) / (1.0 / 12.0 / n).sqrt();
            let mut r = unit.result(&t.name());
            r.statistic = Some(z);
            r.p_value = Some((2.0 * normal_sf(z)).min(1.0));
            out.results.push(r);
        }
        Ok(out)
    }
}

/// Fails on its second unit, as a crash or an interrupt would stop a run part way.
pub struct FailsSecond(pub std::sync::atomic::AtomicUsize);

impl CheckKind for FailsSecond {
    fn kind(&self) -> &'static str {
        "jacobian"
    }
    fn run(&self, unit: &PlannedUnit, ctx: &RunContext) -> Result<UnitOutput, HatboxError> {
        if self.0.fetch_add(1, std::sync::atomic::Ordering::SeqCst) == 1 {
            return Err(HatboxError::Invalid("stopped".into()));
        }
        FakeJacobian.run(unit, ctx)
    }
}
