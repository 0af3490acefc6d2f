//! Tests of the area-element check, with test-only samplers (the real catalog lives in
//! `crate::samplers` and may be empty on a branch).

use super::*;
use crate::geometry::Vec3;
use crate::maps::{EqualAreaCylindrical, LatLong};
use crate::rng::{uniform_f32, uniform_f64, HatRng};
use crate::samplers::{Sampler, SamplerInfo, Uniforms};
use crate::targets::Target;

/// Uniform (u, v) through a map, declaring the pdf `pdf_scale / area_element` (1 for a
/// correct sampler).
struct ThroughMap {
    info: SamplerInfo,
    pdf_scale: f64,
}

impl Sampler for ThroughMap {
    fn info(&self) -> &SamplerInfo {
        &self.info
    }
    fn sample_f64(&self, rng: &mut HatRng) -> Vec3<f64> {
        let map = crate::maps::by_name(self.info.map.unwrap_or_default()).unwrap();
        map.forward_f64(uniform_f64(rng), uniform_f64(rng))
    }
    fn sample_f32(&self, rng: &mut HatRng) -> Vec3<f32> {
        let map = crate::maps::by_name(self.info.map.unwrap_or_default()).unwrap();
        map.forward_f32(uniform_f32(rng), uniform_f32(rng))
    }
    fn pdf(&self, omega: Vec3<f64>) -> Option<f64> {
        let density = match self.info.map {
            Some("lat-long") => {
                // 1 / (2 pi^2 sin theta), sin theta from the direction without cancellation.
                let sin_theta = omega[0].hypot(omega[1]);
                1.0 / (2.0 * PI * PI * sin_theta)
            }
            _ => 1.0 / FOUR_PI,
        };
        Some(self.pdf_scale * density)
    }
}

fn through(name: &'static str, map: &'static str, pdf_scale: f64, defect: bool) -> ThroughMap {
    ThroughMap {
        info: SamplerInfo {
            name: name.to_string(),
            claims: Target::UniformSphere,
            true_density: None,
            defect: defect.then_some("test: wrong pdf"),
            uniforms: Uniforms::Fixed(2),
            map: Some(map),
        },
        pdf_scale,
    }
}

fn test_samplers() -> Vec<Result<Box<dyn Sampler>, SamplerError>> {
    vec![
        Ok(Box::new(through(
            "t-cyl",
            "equal-area-cylindrical",
            1.0,
            false,
        ))),
        Ok(Box::new(through("t-latlong", "lat-long", 1.0, false))),
        Ok(Box::new(through(
            "t-wrong-pdf",
            "equal-area-cylindrical",
            2.0,
            false,
        ))),
        Ok(Box::new(through(
            "t-defect",
            "equal-area-cylindrical",
            2.0,
            true,
        ))),
        Ok(Box::new(through("t-no-such-map", "lat-lon", 1.0, false))),
        Err(SamplerError {
            sampler: "t-broken".into(),
            error: "cannot build".into(),
        }),
    ]
}

fn small_config() -> JacobianConfig {
    JacobianConfig {
        grid: Grid {
            divisions: 31,
            ..Grid::default()
        },
        texel_sum_widths: vec![6, 512],
    }
}

fn bound_named<'a>(r: &'a JacobianReport, id: &str) -> &'a Bound {
    r.bounds
        .iter()
        .find(|b| b.id == id)
        .unwrap_or_else(|| panic!("no bound {id}"))
}

#[test]
fn figures_of_issue_2_are_reached() {
    let r = jacobian_check_with(&crate::maps::catalog(), &[], &small_config());
    for m in &r.maps {
        assert_eq!(m.non_finite_points, 0, "{}", m.map);
        assert!(
            m.max_rel_dev_analytic_resolved <= AREA_ELEMENT_BOUND,
            "{m:?}"
        );
    }
    // The cylindrical maps keep (x, y) relatively accurate at the poles: every point resolves,
    // and the figure holds over all of them, 1e-9 from poles and seam included.
    let cyl = &r.maps[0];
    assert_eq!(cyl.map, "equal-area-cylindrical");
    assert_eq!(cyl.unresolved_points, 0);
    assert!(cyl.max_rel_dev_4pi.unwrap() <= 1e-9);
    assert!(cyl.max_rel_dev_analytic_central <= 1e-12);
    assert!((cyl.texel_ratio_512x256 - 1.0).abs() <= 1e-12);
    let ll = r.maps.iter().find(|m| m.map == "lat-long").unwrap();
    assert!(ll.max_rel_dev_4pi.is_none());
    assert_eq!(ll.unresolved_points, 0);
    assert!((ll.texel_ratio_512x256 / 162.97 - 1.0).abs() < 1e-3);
    assert!((ll.texel_ratio_4096x2048 / 1303.8 - 1.0).abs() < 1e-3);
    let oct = r
        .maps
        .iter()
        .find(|m| m.map == "equal-area-octahedral")
        .unwrap();
    assert_eq!(oct.texel_grids, [[512, 512], [4096, 4096]]);
    // Its unresolved points sit next to poles and fold junctions only (see the module doc).
    assert!(oct.unresolved_max_vertex_distance.unwrap_or(0.0) <= VERTEX_ZONE);
    assert!(r.passed, "{:#?}", r.bounds);
}

#[test]
fn finite_differences_see_a_wrong_analytic_element() {
    // A map whose analytic element is off by 1e-6 relative in one corner of the square: the
    // check must find it there, well above its own resolution.
    struct Skewed;
    impl SphereMap for Skewed {
        fn name(&self) -> &'static str {
            "skewed"
        }
        fn summary(&self) -> &'static str {
            "test"
        }
        fn is_equal_area(&self) -> bool {
            true
        }
        fn aspect(&self) -> usize {
            2
        }
        fn facts(&self) -> crate::maps::MapFacts {
            crate::maps::MapFacts {
                smoothness: crate::maps::Smoothness::Unknown,
                texel_ratios: &[],
            }
        }
        fn forward_f64(&self, u: f64, v: f64) -> Vec3<f64> {
            EqualAreaCylindrical::forward(u, v)
        }
        fn forward_f32(&self, u: f32, v: f32) -> Vec3<f32> {
            EqualAreaCylindrical::forward(u, v)
        }
        fn inverse_f64(&self, omega: Vec3<f64>) -> [f64; 2] {
            EqualAreaCylindrical::inverse(omega)
        }
        fn inverse_f32(&self, omega: Vec3<f32>) -> [f32; 2] {
            EqualAreaCylindrical::inverse(omega)
        }
        fn area_element(&self, u: f64, v: f64) -> f64 {
            let bump = if u > 0.9 && v > 0.9 { 1e-6 } else { 0.0 };
            FOUR_PI * (1.0 + bump)
        }
        fn texel_solid_angle(&self, w: usize, h: usize, i: usize, j: usize) -> f64 {
            EqualAreaCylindrical::texel_solid_angle(w, h, i, j)
        }
    }
    let maps: Vec<Box<dyn SphereMap>> = vec![Box::new(Skewed)];
    let r = jacobian_check_with(&maps, &[], &small_config());
    let m = &r.maps[0];
    let d = m.max_rel_dev_analytic_resolved;
    assert!((d - 1e-6).abs() < 1e-9, "{d:e}");
    let [u, v] = m.max_rel_dev_analytic_resolved_at;
    assert!(u > 0.9 && v > 0.9);
    assert!(m.max_rel_dev_4pi_resolved.unwrap() < 1e-9);
    assert!(!bound_named(&r, "skewed/max_rel_dev_analytic_resolved").passed);
    assert!(!r.passed);
}

#[test]
fn map_based_sampler_pdfs_are_checked() {
    let samplers = test_samplers();
    let r = jacobian_check_with(&crate::maps::catalog(), &samplers, &small_config());
    let cyl = &r.maps[0];
    let names: Vec<&str> = cyl.samplers.iter().map(|s| s.sampler.as_str()).collect();
    assert_eq!(names, ["t-cyl", "t-wrong-pdf", "t-defect"]);
    assert!(cyl.samplers[0].max_rel_dev_pdf.unwrap() < 1e-14);
    assert!((cyl.samplers[1].max_rel_dev_pdf.unwrap() - 1.0).abs() < 1e-12);

    let cyl_ok = bound_named(
        &r,
        "equal-area-cylindrical/sampler/t-cyl/pdf_vs_area_element",
    );
    assert!(cyl_ok.passed);
    let wrong = bound_named(
        &r,
        "equal-area-cylindrical/sampler/t-wrong-pdf/pdf_vs_area_element",
    );
    assert!(!wrong.passed);
    let defect = bound_named(
        &r,
        "equal-area-cylindrical/sampler/t-defect/pdf_vs_area_element",
    );
    // A known defect that names a map declares its true pdf, which must still be 1 / J.
    assert!(!defect.passed);

    // The lat-long sampler's pdf 1/(2 pi^2 sin theta) diverges at the poles; the grid's points
    // 1e-9 from them must still agree with 1 / area_element.
    let ll = r.maps.iter().find(|m| m.map == "lat-long").unwrap();
    assert_eq!(ll.samplers.len(), 1);
    let d = ll.samplers[0].max_rel_dev_pdf.unwrap();
    assert!(d <= PDF_BOUND, "{d:e}");

    let errors: Vec<&str> = r
        .sampler_errors
        .iter()
        .map(|e| e.sampler.as_str())
        .collect();
    assert_eq!(errors, ["t-no-such-map", "t-broken"]);
    assert!(!bound_named(&r, "sampler/t-broken/usable").passed);
    assert!(!bound_named(&r, "sampler/t-no-such-map/usable").passed);

    // Checking one map leaves out the samplers of the others without calling them errors.
    let only = vec![crate::maps::by_name("lat-long").unwrap()];
    let r = jacobian_check_with(&only, &samplers, &small_config());
    assert_eq!(r.maps.len(), 1);
    assert_eq!(r.maps[0].samplers.len(), 1);
    let errors: Vec<&str> = r
        .sampler_errors
        .iter()
        .map(|e| e.sampler.as_str())
        .collect();
    assert_eq!(errors, ["t-no-such-map", "t-broken"]);
    assert!(!r.passed);
}

#[test]
fn texel_sums_are_4pi() {
    let r = jacobian_check_with(&crate::maps::catalog(), &[], &small_config());
    for m in &r.maps {
        assert!(!m.texel_sums.is_empty());
        for t in &m.texel_sums {
            assert!(
                t.rel_dev_4pi <= 1e-12,
                "{} {}x{}: {:e}",
                m.map,
                t.width,
                t.height,
                t.rel_dev_4pi
            );
        }
    }
}

#[test]
fn lat_long_near_pole_is_relative() {
    // At v = 1e-9 the analytic element is 6e-8, far above the floor: the deviation there is a
    // relative one, so a 1e-6 relative error at that point would show as 1e-6.
    let j = LatLong::area_element(0.3, 1e-9);
    assert!(j > 1e3 * ANALYTIC_FLOOR);
}

#[test]
fn deviation_maps_hold_the_bound_and_see_a_wrong_element() {
    // The cylindrical map's finite differences match its analytic element everywhere, even
    // 1e-7 from a pole; a map whose analytic element is off by 1e-6 shows that everywhere.
    let pole = pole_deviation_map(&EqualAreaCylindrical, 16, 12, 1e-7);
    assert_eq!(pole.len(), 16 * 12);
    assert!(
        pole.iter()
            .all(|d| d.is_finite() && *d < AREA_ELEMENT_BOUND),
        "{pole:?}"
    );
    let plain = deviation_map(&LatLong, 16, 8);
    assert!(plain
        .iter()
        .all(|d| d.is_finite() && *d < AREA_ELEMENT_BOUND));

    struct Scaled;
    impl SphereMap for Scaled {
        fn name(&self) -> &'static str {
            "scaled"
        }
        fn summary(&self) -> &'static str {
            "equal-area cylindrical with an analytic element 1e-6 too large"
        }
        fn is_equal_area(&self) -> bool {
            true
        }
        fn aspect(&self) -> usize {
            2
        }
        fn facts(&self) -> crate::maps::MapFacts {
            EqualAreaCylindrical.facts()
        }
        fn forward_f64(&self, u: f64, v: f64) -> Vec3<f64> {
            EqualAreaCylindrical.forward_f64(u, v)
        }
        fn forward_f32(&self, u: f32, v: f32) -> Vec3<f32> {
            EqualAreaCylindrical.forward_f32(u, v)
        }
        fn inverse_f64(&self, omega: Vec3<f64>) -> [f64; 2] {
            EqualAreaCylindrical.inverse_f64(omega)
        }
        fn inverse_f32(&self, omega: Vec3<f32>) -> [f32; 2] {
            EqualAreaCylindrical.inverse_f32(omega)
        }
        fn area_element(&self, u: f64, v: f64) -> f64 {
            EqualAreaCylindrical.area_element(u, v) * (1.0 + 1e-6)
        }
        fn texel_solid_angle(&self, w: usize, h: usize, i: usize, j: usize) -> f64 {
            EqualAreaCylindrical.texel_solid_angle(w, h, i, j)
        }
    }
    let wrong = deviation_map(&Scaled, 8, 4);
    assert!(
        wrong.iter().all(|d| (d / 1e-6 - 1.0).abs() < 1e-3),
        "{wrong:?}"
    );
}
