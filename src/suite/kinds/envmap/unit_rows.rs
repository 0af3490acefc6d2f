//! The rows of the envmap tests that check one sampler at a time (`pdf`, `pdf-integral`,
//! `zero-variance`, `chi2`, `lit-texel`, `ops`); `efficiency` runs every sampler of a unit
//! together, in [`super::efficiency`].

use super::{
    bound, build, chi2, correct_sampler, informational, new_row, size_of, Built, CHECK_SAMPLES,
    PDF_BOUND, ZERO_VARIANCE_BOUND,
};
use crate::envmap::checks::{lit_texel, pdf_consistency, pdf_integral, zero_variance};
use crate::envmap::{build_sampler, EnvSampler, Scene};
use crate::error::HatboxError;
use crate::results::CheckResult;
use crate::rng::chunk_rng;
use crate::suite::plan::PlannedUnit;
use crate::suite::run::RunContext;
use serde_json::json;
use std::sync::Arc;
use std::time::Instant;

/// What the tests of one unit share.
pub(super) struct UnitRun<'a, 'b> {
    pub(super) unit: &'a PlannedUnit,
    pub(super) ctx: &'a RunContext<'b>,
    pub(super) scene_name: &'a str,
    pub(super) seed: u64,
    /// Samplers in the unit (they share its progress budget).
    pub(super) samplers: usize,
}

impl UnitRun<'_, '_> {
    /// The row of `test` for sampler `si` of the unit, `b`, and its picture (the chi2
    /// residuals) in `pictures`; `None` for `efficiency`, which runs every sampler of the
    /// unit together.
    pub(super) fn test_row(
        &self,
        test: &str,
        si: usize,
        b: &Built,
        pictures: &mut Vec<crate::suite::Artifact>,
    ) -> Result<Option<CheckResult>, HatboxError> {
        let mut row = new_row(self.unit, test, b, self.scene_name);
        let row_ref = &mut row;
        match test {
            "pdf" => self.pdf(row_ref, b),
            "pdf-integral" => pdf_integral_row(row_ref, b),
            "zero-variance" => self.zero_variance(row_ref, b),
            "chi2" => pictures.push(self.chi2(row_ref, si, b)?),
            "lit-texel" => self.lit_texel(row_ref, b),
            "ops" => self.ops(row_ref, b),
            _ => return Ok(None),
        }
        Ok(Some(row))
    }

    /// The directions a check of one sampler draws: the unit's budget, at most
    /// [`CHECK_SAMPLES`].
    fn check_samples(&self) -> u64 {
        self.unit.samples.min(CHECK_SAMPLES)
    }

    /// `pdf`: the pdf returned with each sample against the sampler's `direction_pdf` there.
    fn pdf(&self, row: &mut CheckResult, b: &Built) {
        let (s, n, seed) = (b.sampler.as_ref().as_ref(), self.check_samples(), self.seed);
        let c = pdf_consistency(s, n, seed);
        row.samples = n;
        bound(
            row,
            c.max_rel_diff <= PDF_BOUND && c.bad_pdf == 0,
            PDF_BOUND,
        );
        row.metrics
            .insert("max_rel_diff".into(), json!(c.max_rel_diff));
        row.metrics.insert("over_1e12".into(), json!(c.over_1e12));
        row.metrics.insert("bad_pdf".into(), json!(c.bad_pdf));
        row.metrics
            .insert("worst_direction".into(), json!(c.worst_direction));
    }

    /// `zero-variance`: the spread of `L / pdf` over samples, round-off for the equal-area
    /// samplers (held to a bound), shown for lat-long.
    fn zero_variance(&self, row: &mut CheckResult, b: &Built) {
        let (s, n, seed) = (b.sampler.as_ref().as_ref(), self.check_samples(), self.seed);
        let z = zero_variance(s, &b.map, n, seed);
        row.samples = n;
        if b.map.parametrization().is_equal_area() {
            bound(
                row,
                z.rel_spread <= ZERO_VARIANCE_BOUND,
                ZERO_VARIANCE_BOUND,
            );
        } else {
            informational(row);
            row.metrics.insert(
                    "why_informational".into(),
                    json!("lat-long samples are uniform in theta inside a texel, so L / pdf varies as sin(theta_j) / sin(theta)"),
                );
        }
        row.metrics.insert("rel_spread".into(), json!(z.rel_spread));
        row.metrics.insert("rel_std".into(), json!(z.rel_std));
        row.metrics.insert("power".into(), json!(z.power));
        row.metrics.insert("mean".into(), json!(z.mean));
    }

    /// `chi2`: the sampler's counts on its map's texels against the probabilities of a
    /// correct sampler's tables (its own, unless it is a known defect), and the picture of
    /// its residuals with the counts.
    fn chi2(
        &self,
        row: &mut CheckResult,
        si: usize,
        b: &Built,
    ) -> Result<crate::suite::Artifact, HatboxError> {
        let (unit, ctx) = (self.unit, self.ctx);
        let s = b.sampler.as_ref().as_ref();
        let reference = if b.kind.defect().is_some() {
            let p = b.map.parametrization();
            match &b.scene {
                Some(scene) => {
                    build(
                        ctx,
                        correct_sampler(p),
                        scene,
                        p,
                        size_of(unit, p),
                        unit.envmap.method,
                    )?
                    .sampler
                }
                None => Arc::new(build_sampler(
                    correct_sampler(p),
                    &b.map,
                    unit.envmap.method,
                )?),
            }
        } else {
            b.sampler.clone()
        };
        let share = 1.0 / self.samplers as f64;
        let counts = chi2::count(s, unit.samples, unit, ctx, (si as u64) << 40, share)?;
        let p = chi2::fill_row(row, s, reference.as_ref().as_ref(), &b.map, &counts)?;
        chi2::residual_picture(
            format!("chi2-{}", s.info().name),
            &format!("{} on {}", s.info().name, self.scene_name),
            &counts,
            &p,
        )
    }

    /// `lit-texel`: on a scene with one lit texel, every sample falls in it.
    fn lit_texel(&self, row: &mut CheckResult, b: &Built) {
        let (s, n, seed) = (b.sampler.as_ref().as_ref(), self.check_samples(), self.seed);
        match b.scene {
            Some(Scene::LitTexel { i, j, .. }) => {
                let c = lit_texel(s, &b.map, (i, j), n, seed);
                row.samples = n;
                bound(row, c.outside == 0, 0.0);
                row.metrics.insert("texel".into(), json!([i, j]));
                row.metrics.insert("outside".into(), json!(c.outside));
                if let Some((d, t)) = c.first_outside {
                    row.metrics.insert(
                        "first_outside".into(),
                        json!({"direction": d, "texel": [t.0, t.1]}),
                    );
                }
            }
            _ => {
                // Not applicable, rather than evidence missing: the test has nothing to
                // check on this scene, so the row is shown and gates nothing.
                row.skip(format!(
                    "{} is not a single-lit-texel scene",
                    self.scene_name
                ));
                row.set_informational();
            }
        }
    }

    /// `ops`: what a sample costs, shown beside the gate.
    fn ops(&self, row: &mut CheckResult, b: &Built) {
        let (s, seed) = (b.sampler.as_ref().as_ref(), self.seed);
        informational(row);
        let info = s.info();
        row.metrics.insert("warp_ops".into(), json!(info.warp_ops));
        row.metrics.insert("uniforms_per_sample".into(), json!(2));
        row.metrics.insert(
            "table_bytes".into(),
            json!(s.distribution().map_or(0, |d| d.heap_bytes())),
        );
        row.metrics
            .insert("build_seconds".into(), json!(b.build_seconds));
        row.metrics
            .insert("sample_ns".into(), json!(sample_ns(s, seed)));
    }
}

/// `pdf-integral`: the sampler's pdf integrated over its own texel grid, 1 to within the
/// round-off of its `4 W H` terms (and, shown, over a 720 x 360 sphere grid).
fn pdf_integral_row(row: &mut CheckResult, b: &Built) {
    let s = b.sampler.as_ref().as_ref();
    let q = pdf_integral(s, 720, 360);
    let d = s.distribution().map_or(1, |d| d.width() * d.height());
    let terms = 4 * d;
    let limit = (terms as f64 + 8.0) * f64::EPSILON;
    let own = q.own_grid.unwrap_or(q.sphere_grid);
    row.samples = terms as u64;
    bound(row, (own - 1.0).abs() <= limit, limit);
    row.metrics.insert("own_grid".into(), json!(own));
    row.metrics
        .insert("own_grid_error".into(), json!(own - 1.0));
    row.metrics
        .insert("sphere_grid".into(), json!(q.sphere_grid));
    row.metrics
        .insert("sphere_grid_cells".into(), json!(q.sphere_grid_cells));
}

/// ns per `sample_with_pdf` alone: the median of 9 batches of 2^16 samples.
fn sample_ns(s: &dyn EnvSampler, seed: u64) -> f64 {
    let n = 1u64 << 16;
    let mut times: Vec<f64> = (0..9)
        .map(|k| {
            let mut rng = chunk_rng(seed, 0x006f_7073, k);
            let t0 = Instant::now();
            let mut acc = 0.0;
            for _ in 0..n {
                let (d, p) = s.sample_with_pdf(&mut rng);
                acc += d[0] + p;
            }
            std::hint::black_box(acc);
            t0.elapsed().as_secs_f64() * 1e9 / n as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}
