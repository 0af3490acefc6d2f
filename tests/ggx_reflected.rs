//! `ggx-reflected` against its target `ggx-reflected:ALPHA:THETA_O` (the visible-normal pdf
//! times the reflection's Jacobian `1 / (4 |wo . h|)`, a density given by its pdf): it passes in
//! f32 and f64 at 2^20 samples, its pdf integrates to 1 by the engine's cubature, and a sampler
//! of visible normals claimed as reflected directions is rejected.

use hatbox::checks::uniformity::{FamilySpec, UniformityFamily};
use hatbox::real::Precision;
use hatbox::rng::stream_id;
use hatbox::samplers::{self, Param, Sampler, SamplerParams};
use hatbox::targets::ggx_reflected;

fn build(name: &str, alpha: f64, theta_o: f64) -> Box<dyn Sampler> {
    let p = SamplerParams::default()
        .with(Param::Alpha, alpha)
        .with(Param::ThetaI, theta_o);
    samplers::build(name, &p).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn reflected_directions_follow_their_pdf_and_normals_do_not() {
    let n = 1 << 20;
    for (alpha, theta_o) in [(0.3, 0.0), (0.5, 1.2)] {
        let target = ggx_reflected(alpha, theta_o).unwrap();
        for precision in Precision::BOTH {
            let family =
                UniformityFamily::new(FamilySpec::default_for(target.clone(), n, precision))
                    .unwrap();
            let s = build("ggx-reflected", alpha, theta_o);
            assert_eq!(s.info().claims.name(), target.name());
            let run = |s: &dyn Sampler| {
                let data = family.run_sampler(s, precision, n, 1, stream_id("r"), &|_| {});
                family.evaluate(data)
            };
            let result = run(s.as_ref());
            let i = result.pdf_integral.unwrap();
            assert!((i.value - 1.0).abs() < 1e-9, "{i:?}");
            let v = result.verdict(1e-3);
            assert!(
                v.passed,
                "({alpha}, {theta_o}) {precision:?}: {}",
                v.one_line()
            );
            // The normals themselves are not the reflected directions.
            let normals = build("ggx-visible", alpha, theta_o);
            let v = run(normals.as_ref()).verdict(1e-3);
            assert!(!v.passed && !v.inconclusive, "{}", v.one_line());
        }
    }
}
