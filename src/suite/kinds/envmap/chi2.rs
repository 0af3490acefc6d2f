//! The `chi2` test of the envmap kind: an importance sampler's directions against the density
//! a correct sampler of the same map has, binned on a partition the map was not built on.
//!
//! The partition is [`LatLongCells`] of [`CELLS`] = 73 x 37 cells, equal steps in phi and in
//! theta. 73 and 37 are primes, so no cell edge coincides with a texel edge of a map whose W
//! and H are not multiples of them (every power-of-two map), other than the seam phi = 0 and
//! the poles: the test sees how the samples spread inside texels, not only how often each
//! texel is drawn. Every cell is a zone sector (phi in [phi0, phi1], z in [z0, z1]), so its
//! probability under a texel sampler is exact: [`EnvSampler::probability_of_zone_sector`]
//! integrates the sampler's piecewise density over it in closed form (lat-long and
//! cylindrical texels are zone sectors too; octahedral texels by exact polygon overlap).
//!
//! The reference density is that of the *correct* sampler of the map's parametrization, built
//! on the same map: for a correct sampler its own (so it passes at any n), for the known
//! defect `mutant:envmap-lat-long-no-sin` the lat-long sampler with the sin(theta) weight. For
//! the equal-area samplers that density is exactly the map's own, `Y(omega) / P`. For
//! lat-long with sin(theta) it is not: its texel probabilities are `Y Omega / P`, but inside a
//! texel it is uniform in theta rather than in solid angle (pbrt's construction), so a
//! test against `Y / P` would reject it at large n for coarse maps. That departure is
//! reported as the noncentrality `noncentrality_vs_map_density` (the chi-square's expected
//! excess over its degrees of freedom at this n), beside the test.

use crate::checks::binning::{count_source, Draw, Generated, Tally};
use crate::envmap::checks::map_probabilities_of_zone_sectors;
use crate::envmap::parametrization::{lat_long_row_z, ZoneSector};
use crate::envmap::{EnvMap, EnvSampler};
use crate::error::HatboxError;
use crate::figures::{Artifact, CellCounts, CellGrid, Plot, SphereField};
use crate::geometry::Vec3;
use crate::results::CheckResult;
use crate::rng::HatRng;
use crate::stats::chi_square::{pearson_chi_square, pearson_residuals, DEFAULT_MIN_EXPECTED};
use crate::stats::noncentrality::chi_square_noncentrality;
use crate::stats::partitions::LatLongCells;
use crate::stats::{Partition, TestOutcome};
use crate::suite::plan::PlannedUnit;
use crate::suite::run::RunContext;
use serde_json::json;
use std::f64::consts::TAU;
use std::sync::Arc;

/// `(n_phi, n_theta)` of the partition.
pub const CELLS: (usize, usize) = (73, 37);

/// Samples drawn per chunk (each chunk its own generator). Fixed: changing it changes which
/// generator draws which sample.
const CHUNK: usize = 1 << 18;

/// The zone sector of every cell of `LatLongCells::new(CELLS)`, in its index order
/// `j n_phi + i` (row j from +z).
pub fn cell_sectors() -> Vec<ZoneSector> {
    let (np, nt) = CELLS;
    let mut out = Vec::with_capacity(np * nt);
    for j in 0..nt {
        let z = [lat_long_row_z(nt, j + 1), lat_long_row_z(nt, j)];
        for i in 0..np {
            out.push(ZoneSector {
                phi: [TAU * i as f64 / np as f64, TAU * (i + 1) as f64 / np as f64],
                z,
            });
        }
    }
    out
}

/// The exact cell probabilities under `sampler`'s own density.
pub fn cell_probabilities(sampler: &dyn EnvSampler) -> Result<Vec<f64>, HatboxError> {
    cell_sectors()
        .iter()
        .map(|s| {
            sampler.probability_of_zone_sector(s).ok_or_else(|| {
                HatboxError::Invalid(format!(
                    "{} gives no exact zone-sector probabilities; the chi2 test needs them",
                    sampler.info().name
                ))
            })
        })
        .collect()
}

/// An importance sampler's samples, one at a time: a chunk is drawn whole, then counted; the
/// run's progress advances by `share` of its samples.
struct EnvDraw<'a> {
    sampler: &'a dyn EnvSampler,
    ctx: &'a RunContext<'a>,
    share: f64,
}

impl Draw for EnvDraw<'_> {
    type Scratch = Vec<Vec3<f64>>;
    fn draw<T: Tally>(
        &self,
        k: u64,
        rng: &mut HatRng,
        len: usize,
        buf: &mut Vec<Vec3<f64>>,
        tally: &mut T,
    ) {
        buf.clear();
        buf.extend((0..len).map(|_| self.sampler.sample_with_pdf(rng).0));
        tally.add_chunk(k, buf);
        self.ctx.advance((len as f64 * self.share) as u64);
    }
}

/// Counts of `n` samples of `sampler` in the cells, by the counting engine of
/// [`crate::checks::binning`]: chunk k of [`CHUNK`] samples draws from
/// `ctx.chunk_rng(unit, stream_offset + k)`. Progress advances by `progress_share` of each
/// chunk's samples (the unit's budget is shared among its samplers).
pub fn count(
    sampler: &dyn EnvSampler,
    n: u64,
    unit: &PlannedUnit,
    ctx: &RunContext,
    stream_offset: u64,
    progress_share: f64,
) -> Result<Vec<u64>, HatboxError> {
    let cells = LatLongCells::new(CELLS.0, CELLS.1)?;
    let draw = EnvDraw {
        sampler,
        ctx,
        share: progress_share,
    };
    let mut source = Generated::new(n, CHUNK, ctx.seed(), unit.stream, draw);
    source.first_chunk = stream_offset;
    Ok(count_source(&cells, &source))
}

/// Fills `row` (a p-value row: threshold and outcome are the runner's) with the chi-square
/// of `sampler`'s samples against `reference`'s density on `map`; returns the cells'
/// probabilities under the reference (the test's expectation, `n p_i` a cell).
pub fn fill_row(
    row: &mut CheckResult,
    sampler: &dyn EnvSampler,
    reference: &dyn EnvSampler,
    map: &EnvMap,
    counts: &[u64],
) -> Result<Vec<f64>, HatboxError> {
    let n: u64 = counts.iter().sum();
    let expected = cell_probabilities(reference)?;
    row.metrics.insert(
        "partition".into(),
        json!(format!(
            "lat-long-{}x{} (equal phi, equal theta)",
            CELLS.0, CELLS.1
        )),
    );
    row.metrics
        .insert("reference_density".into(), json!(reference.info().name));
    if sampler.info().name != reference.info().name {
        let own = cell_probabilities(sampler)?;
        row.metrics.insert(
            "noncentrality".into(),
            json!(chi_square_noncentrality(&own, &expected, n as f64)),
        );
    }
    if !map.parametrization().is_equal_area() {
        if let Some(d) = map_probabilities_of_zone_sectors(map, &cell_sectors()) {
            let own = cell_probabilities(sampler)?;
            row.metrics.insert(
                "noncentrality_vs_map_density".into(),
                json!(chi_square_noncentrality(&own, &d, n as f64)),
            );
        }
    }
    match pearson_chi_square(counts, &expected, DEFAULT_MIN_EXPECTED)? {
        TestOutcome::Ran(t) => {
            row.statistic = Some(t.statistic);
            row.dof = t.dof;
            row.p_value = Some(t.p_value.value);
            row.p_value_is_bound = t.p_value.is_upper_bound;
            row.metrics.extend(t.metrics);
        }
        TestOutcome::Skipped(s) => row.skip(s.reason),
    }
    Ok(expected)
}

/// The picture of a chi2 row (`name`, unique in its unit): the Pearson residuals
/// `(O - E) / sqrt(E)` of `counts` against `E = n p_i` on the test's cells, with the counts,
/// so that the report draws the Hammer map and the interactive sphere of the binned field.
pub fn residual_picture(
    name: String,
    what: &str,
    counts: &[u64],
    probabilities: &[f64],
) -> Result<Artifact, HatboxError> {
    let cells: Arc<dyn Partition> = Arc::new(LatLongCells::new(CELLS.0, CELLS.1)?);
    let n: u64 = counts.iter().sum();
    Ok(Artifact {
        name,
        caption: format!(
            "{what}: Pearson residuals (O - E)/sqrt(E) of {n} samples on the chi2 test's {} x {} cells (equal steps in phi and theta), against the correct sampler's density",
            CELLS.0, CELLS.1
        ),
        plot: Plot::Sphere(
            SphereField::residual(
                format!("{what}: chi2 residuals"),
                CellGrid::Partition(cells),
                pearson_residuals(counts, probabilities),
            )
            .with_counts(CellCounts {
                observed: counts.to_vec(),
                expected: probabilities.iter().map(|p| p * n as f64).collect(),
            }),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::envmap::{build_sampler, EnvSamplerKind, Parametrization, SamplingMethod, Scene};
    use crate::stats::Partition;

    #[test]
    fn cell_sectors_match_the_partition_and_probabilities_sum_to_one() {
        let cells = LatLongCells::new(CELLS.0, CELLS.1).unwrap();
        for (k, s) in cell_sectors().iter().enumerate().step_by(97) {
            let phi = 0.5 * (s.phi[0] + s.phi[1]);
            let z = 0.5 * (s.z[0] + s.z[1]);
            let r = ((1.0 - z) * (1.0 + z)).sqrt();
            assert_eq!(cells.cell([r * phi.cos(), r * phi.sin(), z]), k);
        }
        let map = Scene::gradient_sky()
            .to_map(Parametrization::EqualAreaOctahedral, 16, 16)
            .unwrap();
        let s = build_sampler(
            EnvSamplerKind::EqualAreaOctahedral,
            &map,
            SamplingMethod::Alias,
        )
        .unwrap();
        let total: f64 = cell_probabilities(s.as_ref()).unwrap().iter().sum();
        assert!((total - 1.0).abs() < 1e-12, "{total}");
    }

    #[test]
    fn counts_keep_the_stream_layout() {
        // The plain loop this file had before it used the counting engine: chunk k of CHUNK
        // samples from `ctx.chunk_rng(unit, offset + k)`, one sample at a time. The engine must
        // give exactly its counts, or every chi2 row of the envmap kind would change.
        let map = Scene::gradient_sky()
            .to_map(Parametrization::LatLong, 16, 8)
            .unwrap();
        let s = build_sampler(EnvSamplerKind::LatLongSin, &map, SamplingMethod::Alias).unwrap();
        let id = "envmap/gradient-sky/f64".to_string();
        let unit = PlannedUnit {
            stream: crate::rng::stream_id(&id),
            id,
            check_id: "envmap".into(),
            kind: crate::suite::Kind::Envmap,
            subject: crate::suite::plan::Subject::Sampler("lat-long-sin".into()),
            precision: crate::real::Precision::F64,
            samples: 0,
            tests: Vec::new(),
            params: Default::default(),
            expect: crate::results::Expect::Accept,
            envmap: Default::default(),
            estimate_seconds: 0.0,
        };
        let ctx = RunContext::standalone(3, 1e-3);
        let (n, offset) = (2 * CHUNK as u64 + 5, 1u64 << 40);
        let cells = LatLongCells::new(CELLS.0, CELLS.1).unwrap();
        let mut want = vec![0u64; cells.len()];
        for k in 0..3 {
            let mut rng = ctx.chunk_rng(&unit, offset + k);
            for _ in 0..(CHUNK as u64).min(n - k * CHUNK as u64) {
                want[cells.cell(s.sample_with_pdf(&mut rng).0)] += 1;
            }
        }
        assert_eq!(
            count(s.as_ref(), n, &unit, &ctx, offset, 1.0).unwrap(),
            want
        );
    }
}
