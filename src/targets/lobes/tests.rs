use super::*;
use crate::stats::quadrature::integrate;
use std::f64::consts::TAU;

/// Every family at ordinary and extreme parameters.
fn lobes() -> Vec<Lobe> {
    let mut v = Vec::new();
    for k in [0.0, 1e-9, 1e-3, 1.0, 10.0, 1e4, 1e6, 1e8] {
        v.push(Lobe::new("vmf", k).unwrap());
    }
    // g < 0 only where its mass (near h = 2) is resolved in f64: the targets use a backward
    // lobe about the antipodal axis with -g ([`Lobe::canonical`]).
    for g in [-0.5, -1e-7, 0.0, 1e-7, 0.3, 0.9, 0.999, 0.999999] {
        v.push(Lobe::new("hg", g).unwrap());
    }
    for a in [1e-6, 1e-4, 0.01, 0.3, 1.0, 3.0] {
        v.push(Lobe::new("ggx", a).unwrap());
    }
    for n in [0.0, 1.0, 10.0, 1e3, 1e6, 1e8] {
        v.push(Lobe::new("phong", n).unwrap());
    }
    v
}

/// Breakpoints that resolve the lobe: geometric steps about its median versine.
fn points(l: &Lobe) -> Vec<f64> {
    let top = l.support_versine();
    let m = l.median_versine().max(1e-300);
    let mut p = vec![0.0];
    let mut x = m * 1e-6;
    while x < top {
        p.push(x);
        x *= 2.0;
    }
    p.push(top);
    p
}

fn mass(l: &Lobe, a: f64, b: f64) -> f64 {
    let mut pts: Vec<f64> = points(l).into_iter().filter(|&x| x > a && x < b).collect();
    pts.insert(0, a);
    pts.push(b);
    let e = integrate(|h| TAU * l.pdf_versine(h), &pts, 1e-12, 20_000);
    assert!(
        e.converged,
        "{}: [{a:e}, {b:e}] did not converge: {e:?}",
        l.name()
    );
    e.value
}

#[test]
fn every_pdf_integrates_to_one() {
    for l in lobes() {
        let m = mass(&l, 0.0, l.support_versine());
        assert!((m - 1.0).abs() < 1e-10, "{}: integral {m}", l.name());
    }
}

#[test]
fn the_cdf_is_the_integral_of_the_pdf() {
    for l in lobes() {
        for q in [1e-6, 0.01, 0.3, 0.5, 0.9, 0.999] {
            let h = l.versine_of(q);
            let m = mass(&l, 0.0, h);
            let w = l.cdf_versine(h);
            assert!(
                (m - w).abs() <= 1e-10 * w.max(1e-3),
                "{} at h = {h:e}: integral {m}, cdf {w}",
                l.name()
            );
        }
    }
}

#[test]
fn the_warp_inverts_the_cdf() {
    for l in lobes() {
        for q in [1e-12, 1e-6, 0.01, 0.5, 0.9, 1.0 - 1e-9] {
            let w = l.cdf_versine(l.versine_of(q));
            assert!(
                (w - q).abs() <= 1e-12 * q.max(1e-6).min(1.0 - q).max(q * 1e-3) + 1e-15,
                "{}: cdf(versine_of({q})) = {w}",
                l.name()
            );
        }
    }
}

#[test]
fn the_f32_warp_keeps_relative_precision_at_extreme_parameters() {
    for l in lobes() {
        for q in [1e-6f32, 0.1, 0.5, 0.9] {
            let h64 = l.versine_of(q as f64);
            let h32 = l.versine_of(q) as f64;
            if h64 < 1e-30 {
                continue;
            }
            assert!(
                ((h32 - h64) / h64).abs() < 2e-5,
                "{} at xi = {q}: f32 {h32:e}, f64 {h64:e}",
                l.name()
            );
        }
    }
}

#[test]
fn bad_parameters_name_their_range() {
    for (s, want) in [
        ("vmf:-1", "kappa"),
        ("vmf:nan", "kappa"),
        ("vmf:1e9", "kappa"),
        ("hg:1", "g"),
        ("hg:-1.5", "g"),
        ("ggx:0", "alpha"),
        ("ggx:-0.1", "alpha"),
        ("phong:-1", "exponent"),
        ("phong:inf", "exponent"),
    ] {
        let e = Lobe::parse(s)
            .expect("a lobe family")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(want) && (e.contains("range") || e.contains("finite")),
            "{s}: {e}"
        );
    }
    assert!(Lobe::parse("cap:0.5").is_none());
    assert_eq!(Lobe::parse("ggx:0.01").unwrap().unwrap().name(), "ggx:0.01");
}

#[test]
fn a_backward_lobe_is_the_forward_one_about_the_antipode() {
    for g in [-0.999999, -0.999, -0.5, -1e-7] {
        let l = Lobe::new("hg", g).unwrap();
        let (flip, c) = l.canonical();
        assert!(flip);
        assert_eq!(c, Lobe::new("hg", -g).unwrap());
        for h in [0.0, 1e-6, 0.3, 1.0, 1.7, 2.0] {
            let (a, b) = (l.pdf_versine(2.0 - h), c.pdf_versine(h));
            assert!((a - b).abs() <= 1e-9 * b, "g = {g}, h = {h}: {a} vs {b}");
        }
    }
    let (flip, _) = Lobe::new("hg", 0.5).unwrap().canonical();
    assert!(!flip);
}
