//! One chunk through the family: the per-worker accumulator and the passes a block of
//! directions goes through (vector checks and frame, cell look-ups, harmonic sums, serial
//! pairs), in stream order within the chunk.

use super::{Space, UniformityFamily, CHUNK, HARMONICS};
use crate::checks::binning::{add_counts, Spares, Tally};
use crate::fastmath::with_widest_vectors;
use crate::geometry::{to_f64, to_frame, versine_to_axis, Vec3};
use crate::real::Real;
use crate::stats::serial::{SerialMoments, FEATURES};
use crate::stats::sobolev::SobolevAccumulator;
use crate::stats::vectors::{norm_tolerance, VectorStats};
use crate::targets::{
    azimuth_about_z, uniform_with_azimuth_of, uniform_with_azimuth_of_block, Target, Z_AXIS,
};
use std::f64::consts::TAU;

/// Directions a pass takes at a time within a chunk: the block's copies in the target's frame
/// and in the uniform space (24 bytes a direction each) stay in the core's L2 cache beside
/// the partitions' count tables from pass to pass, where a whole chunk's (1.5 MB a copy)
/// would not.
const BLOCK: usize = 2048;

impl UniformityFamily {
    /// Processes chunk `k` of directions: counts and vector stats go into `acc`; returns
    /// the chunk's floating-point sums and, for chunks within the marginal cap, its marginal
    /// values.
    ///
    /// The chunk goes through [`BLOCK`] directions at a time, and each block in passes, one
    /// test at a time: first the vector checks (and the frame and transform), then each
    /// partition's cell look-ups (one dynamic call a block, the look-up inlined into its
    /// loop), the harmonic sums, and the serial pairs. The loops of the passes are
    /// branch-free where the data is random and run in AVX-512 or AVX2 lanes where the CPU
    /// has them ([`with_widest_vectors`]), with the same bits as the baseline build. The sums
    /// still add the directions in stream order, and the serial pairs run on across blocks as
    /// they did across the whole chunk.
    fn process_chunk<F: Real>(&self, k: u64, dirs: &[Vec3<F>], acc: &mut Partial) -> ChunkSums {
        let first = k * CHUNK as u64;
        let keep = if self.spec.marginals {
            (self.spec.marginal_cap as u64)
                .saturating_sub(first)
                .min(dirs.len() as u64) as usize
        } else {
            0
        };
        let Partial {
            vectors,
            counts,
            serial_counts,
            local,
            pit,
            spares,
            ..
        } = acc;
        let mut sums = ChunkSums {
            k,
            sobolev: SobolevAccumulator::default(),
            serial: SerialMoments::default(),
            marginal_w: spares.marginal_room(keep),
            marginal_phi: spares.marginal_room(keep),
        };
        // The first member of a serial pair whose second is in the next block.
        let mut pending: Option<usize> = None;
        // The cells of the binning the serial pair table derives its own from.
        let mut fine = [0u32; BLOCK];
        for (b, block) in dirs.chunks(BLOCK).enumerate() {
            let start = b * BLOCK;
            let keep = keep.saturating_sub(start).min(block.len());
            self.testable_directions(
                first + start as u64,
                block,
                keep,
                vectors,
                (local, pit),
                (&mut sums.marginal_w, &mut sums.marginal_phi),
            );
            let pit: &[Vec3<f64>] = if self.needs_pit { pit } else { local };
            for (i, (b, counts)) in self.binnings.iter().zip(counts.iter_mut()).enumerate() {
                let x = match b.space {
                    Space::Local => &local[..],
                    Space::Pit => pit,
                };
                match self.serial_from {
                    Some(f) if f.index == i => {
                        b.partition.count_into_keeping_cells(x, counts, &mut fine)
                    }
                    _ => b.partition.count_into(x, counts),
                }
            }
            if self.spec.sobolev || self.serial_pairs.is_some() {
                self.harmonic_sums(pit, &mut sums);
            }
            if let Some(sp) = &self.serial_pairs {
                pending = match self.serial_from {
                    // The binning's cells of this block, in the serial space (`pit`).
                    Some(f) => {
                        sp.count_pairs_from_finer(&fine[..pit.len()], f, pending, serial_counts)
                    }
                    None => sp.count_pairs(pit, pending, serial_counts),
                };
            }
        }
        sums
    }

    /// The harmonic pass (for the Sobolev or the serial tests), a few hundred directions at a
    /// time: their polynomials, with the harmonic sums added as they are made, then the
    /// serial tests' lag-1 products over the stored features; each sum in a fixed order (in
    /// AVX-512 or AVX2 lanes where the CPU has them, with the same bits).
    fn harmonic_sums(&self, pit: &[Vec3<f64>], sums: &mut ChunkSums) {
        // 24 KB of rows, of which the serial tests' features are written and read: in L1.
        const HARMONIC_BLOCK: usize = 128;
        let serial = self.serial_pairs.is_some();
        with_widest_vectors(
            #[inline(always)]
            || {
                let mut polys = [[0.0; HARMONICS]; HARMONIC_BLOCK];
                for block in pit.chunks(HARMONIC_BLOCK) {
                    let polys = &mut polys[..block.len()];
                    // The harmonic sums are made as the polynomials are (the serial tests
                    // take the rest of their moments from them too); only the serial tests'
                    // features are stored, for their lag-1 products to read back.
                    if serial {
                        sums.sobolev.push_block::<FEATURES>(block, polys);
                        sums.serial.push_block(polys);
                    } else {
                        sums.sobolev.push_block::<0>(block, &mut []);
                    }
                }
            },
        )
    }

    /// The vector-check pass of a block whose first direction has stream index `first`:
    /// records every direction in `vectors`, and puts each testable one, in the target's frame
    /// and nudged into its support, in `local` (and its probability integral transform in
    /// `pit` when the family needs it). Appends the marginal values `(w, phi / 2 pi)` of the
    /// testable directions among the block's first `keep` to `marginals`.
    fn testable_directions<F: Real>(
        &self,
        first: u64,
        dirs: &[Vec3<F>],
        keep: usize,
        vectors: &mut VectorStats,
        (local, pit): (&mut Vec<Vec3<f64>>, &mut Vec<Vec3<f64>>),
        (mw, mphi): (&mut Vec<f64>, &mut Vec<f64>),
    ) {
        let tol = norm_tolerance(self.spec.precision);
        let target = &self.spec.target;
        pit.clear();
        let in_place = !matches!(target, Target::UniformSphere)
            || !matches!(self.target_z, Target::UniformSphere)
            || self.frame.is_some()
            || self.needs_pit
            || keep > 0;
        // The usual block, every direction finite and unit: the unit vectors in vector lanes,
        // then what the target needs of each, in place.
        let usual = with_widest_vectors(
            #[inline(always)]
            || vectors.record_unit_block(dirs, tol, local),
        );
        if usual {
            if in_place {
                let support_tol = target.support_versine() * tol + tol;
                if !self.inside_support_by_versines(local, keep, support_tol, pit, mw) {
                    for (i, l) in local.iter_mut().enumerate() {
                        if !target.in_support(*l, support_tol) {
                            vectors.record_out_of_support(first + i as u64);
                        }
                        *l = self.in_target_frame(*l, i < keep, true, pit, (mw, &mut *mphi));
                    }
                }
                // The transforms are a vector pass of their own; their entries hold w until
                // here, one for each direction of `local`.
                if self.needs_pit {
                    debug_assert_eq!(pit.len(), local.len());
                    with_widest_vectors(
                        #[inline(always)]
                        || uniform_with_azimuth_of_block(pit, local),
                    );
                }
                // The kept azimuths are a pass of their own, where they vectorize.
                debug_assert_eq!(self.target_z.axis(), crate::targets::Z_AXIS);
                let start = mphi.len();
                mphi.resize(start + keep, 0.0);
                with_widest_vectors(
                    #[inline(always)]
                    || {
                        for (phi, &l) in mphi[start..].iter_mut().zip(&local[..keep]) {
                            *phi = azimuth_about_z(l) / TAU;
                        }
                    },
                );
            }
            return;
        }
        local.clear();
        pit.clear();
        for (i, &d) in dirs.iter().enumerate() {
            let Some(unit) = vectors.record(first + i as u64, to_f64(d), tol, target) else {
                continue;
            };
            local.push(self.in_target_frame(unit, i < keep, false, pit, (mw, &mut *mphi)));
        }
    }

    /// The usual block in vector passes: when every unit direction of `local` lies strictly
    /// inside the support, where the support check counts none and the nudge moves none,
    /// turns `local` into the target's frame and puts what [`Self::in_target_frame`] would in
    /// `pit` (`[w, 0, 0]`, for [`uniform_with_azimuth_of_block`]) and `mw` (the first `keep`
    /// of `w`), and returns true. A block with a direction on or past the support's boundary
    /// returns false with `local`, `pit` and `mw` as they were, for the direction-by-direction
    /// pass.
    ///
    /// The same values: the support check's versine is the world direction's to the target's
    /// axis (`h <= 1 - cos theta_max + tol`); the nudge's (`h < 1 - cos theta_max` leaves the
    /// direction as it is) and `w`'s ([`Target::polar_within_of_versines`]) are one versine of
    /// the direction in the target's frame (by the same [`to_frame`]) to +z. For a target about
    /// +z, which has no frame, the three are one.
    fn inside_support_by_versines(
        &self,
        local: &mut Vec<Vec3<f64>>,
        keep: usize,
        support_tol: f64,
        pit: &mut Vec<Vec3<f64>>,
        mw: &mut Vec<f64>,
    ) -> bool {
        let target = &self.spec.target;
        let axis = target.axis();
        if self.target_z.axis() != Z_AXIS || (self.frame.is_none() && axis != Z_AXIS) {
            return false;
        }
        // `Target::in_support` and `Target::nudge_into_support` as bounds on h.
        let (in_support_up_to, untouched_below) = (
            target.largest_versine_in_support(support_tol),
            self.target_z.versine_left_unnudged(),
        );
        let mut hs = [0.0; BLOCK];
        let hs = &mut hs[..local.len()];
        let inside = with_widest_vectors(
            #[inline(always)]
            || match &self.frame {
                None => {
                    let mut inside = true;
                    for (h, &l) in hs.iter_mut().zip(local.iter()) {
                        *h = versine_to_axis(l, Z_AXIS);
                        inside &= (*h <= in_support_up_to) & (*h < untouched_below);
                    }
                    inside
                }
                // The directions in the target's frame go into `pit` until the block is known
                // to be usual.
                Some(f) => {
                    pit.clear();
                    pit.resize(local.len(), [0.0; 3]);
                    let mut inside = true;
                    for ((h, turned), &l) in hs.iter_mut().zip(pit.iter_mut()).zip(local.iter()) {
                        *turned = to_frame(f, l);
                        *h = versine_to_axis(*turned, Z_AXIS);
                        inside &=
                            (versine_to_axis(l, axis) <= in_support_up_to) & (*h < untouched_below);
                    }
                    inside
                }
            },
        );
        if !inside {
            pit.clear();
            return false;
        }
        if self.frame.is_some() {
            std::mem::swap(local, pit);
        }
        pit.clear();
        if self.needs_pit || keep > 0 {
            with_widest_vectors(
                #[inline(always)]
                || {
                    self.target_z
                        .polar_within_of_versines(hs, self.support_versine_z)
                },
            );
            mw.extend_from_slice(&hs[..keep]);
        }
        if self.needs_pit {
            pit.extend(hs.iter().map(|&w| [w, 0.0, 0.0]));
        }
        true
    }

    /// A testable unit direction in the target's frame, nudged into its support; its
    /// transform goes into `pit` when the family needs it, and its marginal values into
    /// `marginals` when it is `kept`. With `vector_after` the caller finishes both in vector
    /// passes: the azimuth is not appended, and the transform's entry is `[w, 0, 0]` for
    /// [`uniform_with_azimuth_of_block`].
    #[inline(always)]
    fn in_target_frame(
        &self,
        unit: Vec3<f64>,
        kept: bool,
        vector_after: bool,
        pit: &mut Vec<Vec3<f64>>,
        (mw, mphi): (&mut Vec<f64>, &mut Vec<f64>),
    ) -> Vec3<f64> {
        let l = match &self.frame {
            Some(f) => to_frame(f, unit),
            None => unit,
        };
        let l = self.target_z.nudge_into_support(l);
        if self.needs_pit || kept {
            let w = self.target_z.own_polar_within(l, self.support_versine_z);
            if kept {
                mw.push(w);
            }
            if self.needs_pit {
                pit.push(if vector_after {
                    [w, 0.0, 0.0]
                } else {
                    uniform_with_azimuth_of(w, l)
                });
            }
            if kept && !vector_after {
                mphi.push(self.target_z.own_azimuth(l) / TAU);
            }
        }
        l
    }
}

/// The floating-point sums of one chunk, merged in chunk order, and its marginal values.
pub(super) struct ChunkSums {
    pub(super) k: u64,
    pub(super) sobolev: SobolevAccumulator,
    pub(super) serial: SerialMoments,
    pub(super) marginal_w: Vec<f64>,
    pub(super) marginal_phi: Vec<f64>,
}

/// What one wave of a run leaves for the next ([`Spares`]): the tables of its workers'
/// [`Partial`]s (about 2 MB each with the serial pair table) and its chunks' marginal values.
#[derive(Default)]
pub(super) struct WaveSpares {
    tables: Spares<PartialTables>,
    marginals: Spares<Vec<f64>>,
}

impl WaveSpares {
    /// An empty vector with room for `keep` marginal values (none for 0).
    fn marginal_room(&self, keep: usize) -> Vec<f64> {
        if keep == 0 {
            return Vec::new();
        }
        let mut v = self.marginals.take().unwrap_or_default();
        v.clear();
        v.reserve(keep);
        v
    }

    /// Keeps a chunk's marginal values' vector, once they are copied out, for a later chunk
    /// while later chunks keep marginal values (`more`); past the marginal cap none do, and
    /// the vectors, with any spares left, are freed.
    pub(super) fn give_marginals(&self, v: Vec<f64>, more: bool) {
        if !more {
            while self.marginals.take().is_some() {}
        } else if v.capacity() > 0 {
            self.marginals.give(v);
        }
    }
}

/// The tables of a [`Partial`], which a worker of a later wave reuses.
struct PartialTables {
    counts: Vec<Vec<u32>>,
    serial_counts: Vec<u64>,
    local: Vec<Vec3<f64>>,
    pit: Vec<Vec3<f64>>,
}

/// Per-worker accumulator of one wave. Its tables go back to the run's [`WaveSpares`] when it
/// is dropped.
pub(super) struct Partial<'f> {
    family: &'f UniformityFamily,
    spares: &'f WaveSpares,
    pub(super) vectors: VectorStats,
    /// Cell counts of [`Partition::count_into`](crate::stats::Partition::count_into), in u32:
    /// a wave has at most [`WAVE_DIRECTIONS`](super::WAVE_DIRECTIONS) directions.
    pub(super) counts: Vec<Vec<u32>>,
    pub(super) serial_counts: Vec<u64>,
    pub(super) chunks: Vec<ChunkSums>,
    /// Scratch of [`UniformityFamily::process_chunk`], reused from chunk to chunk: the
    /// chunk's testable directions in the target's frame, and their transform.
    local: Vec<Vec3<f64>>,
    pit: Vec<Vec3<f64>>,
}

impl<'f> Partial<'f> {
    /// Zero counts, in tables from `spares` where it has some.
    pub(super) fn new(f: &'f UniformityFamily, spares: &'f WaveSpares) -> Partial<'f> {
        let tables = match spares.tables.take() {
            Some(mut t) => {
                t.counts.iter_mut().for_each(|c| c.fill(0));
                t.serial_counts.fill(0);
                t
            }
            None => PartialTables {
                counts: f
                    .binnings
                    .iter()
                    .map(|b| vec![0u32; b.partition.len()])
                    .collect(),
                serial_counts: f.serial_cell_counts(),
                local: Vec::new(),
                pit: Vec::new(),
            },
        };
        Partial {
            family: f,
            spares,
            vectors: VectorStats::default(),
            counts: tables.counts,
            serial_counts: tables.serial_counts,
            chunks: Vec::new(),
            local: tables.local,
            pit: tables.pit,
        }
    }
}

impl Drop for Partial<'_> {
    fn drop(&mut self) {
        self.spares.tables.give(PartialTables {
            counts: std::mem::take(&mut self.counts),
            serial_counts: std::mem::take(&mut self.serial_counts),
            local: std::mem::take(&mut self.local),
            pit: std::mem::take(&mut self.pit),
        });
    }
}

impl Tally for Partial<'_> {
    fn add_chunk<F: Real>(&mut self, k: u64, dirs: &[Vec3<F>]) {
        let family = self.family;
        let sums = family.process_chunk(k, dirs, self);
        self.chunks.push(sums);
    }

    fn merge(mut self, mut o: Self) -> Self {
        self.vectors.merge(&o.vectors);
        // The two hold different directions of one wave, fewer than 2^32 together.
        for (c, m) in self.counts.iter_mut().zip(&o.counts) {
            add_counts(c, m);
        }
        add_counts(&mut self.serial_counts, &o.serial_counts);
        self.chunks.append(&mut o.chunks);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::checks::uniformity::FamilySpec;
    use crate::maps::EqualAreaCylindrical;
    use crate::real::Precision;
    use crate::rng::{chunk_rng, uniform_f64};
    use crate::targets::Lobe;

    /// Unit directions of the whole sphere, uniform (the vector pass must take only those of
    /// a block strictly inside the support).
    fn sphere_directions(n: usize, seed: u64) -> Vec<Vec3<f64>> {
        let mut rng = chunk_rng(seed, 0, 0);
        (0..n)
            .map(|_| {
                let u = uniform_f64(&mut rng);
                EqualAreaCylindrical::forward(u, uniform_f64(&mut rng))
            })
            .collect()
    }

    /// What the direction-by-direction pass makes of a block inside the support: the
    /// directions in the target's frame, `pit` and the marginal `w`.
    fn one_by_one(
        family: &UniformityFamily,
        local: &[Vec3<f64>],
        keep: usize,
    ) -> (Vec<Vec3<f64>>, Vec<Vec3<f64>>, Vec<f64>) {
        let (mut pit, mut mw, mut mphi) = (Vec::new(), Vec::new(), Vec::new());
        let turned = (local.iter().enumerate())
            .map(|(i, &l)| {
                family.in_target_frame(l, i < keep, true, &mut pit, (&mut mw, &mut mphi))
            })
            .collect();
        (turned, pit, mw)
    }

    #[test]
    fn directions_inside_the_support_in_vector_passes_as_one_by_one() {
        let lobe = |family, x, axis| Target::Lobe {
            axis,
            lobe: Lobe::new(family, x).unwrap(),
        };
        let oblique = crate::geometry::normalize([0.3, -0.5, 0.8]);
        let targets = [
            Target::UniformSphere,
            Target::UniformHemisphere { axis: Z_AXIS },
            Target::CosineHemisphere { axis: Z_AXIS },
            Target::Cap {
                axis: Z_AXIS,
                theta_max: 1.0,
            },
            lobe("phong", 20.0, Z_AXIS),
            lobe("hg", 0.7, Z_AXIS),
            // Targets about other axes, turned into their frames.
            Target::UniformHemisphere { axis: oblique },
            Target::Cap {
                axis: [0.0, 1.0, 0.0],
                theta_max: 1.0,
            },
            lobe("phong", 20.0, oblique),
            lobe("hg", -0.7, oblique),
        ];
        let tol = norm_tolerance(Precision::F64);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for target in targets {
            let name = target.name();
            let family = UniformityFamily::new(FamilySpec::default_for(
                target.clone(),
                1 << 20,
                Precision::F64,
            ))
            .unwrap();
            let limit = target.support_versine();
            let support_tol = limit * tol + tol;
            let in_frame = |l| family.frame.map_or(l, |f| to_frame(&f, l));
            // A block strictly inside the support (every versine below the nudge's bound).
            let inside: Vec<Vec3<f64>> = sphere_directions(3 * BLOCK, 5)
                .into_iter()
                .filter(|&l| versine_to_axis(in_frame(l), Z_AXIS) < family.support_versine_z)
                .take(BLOCK - 3)
                .collect();
            assert!(inside.len() > 100, "{name}");
            for keep in [0, 17, inside.len()] {
                let (mut local, mut pit, mut mw) = (inside.clone(), Vec::new(), vec![-1.0]);
                let took = family.inside_support_by_versines(
                    &mut local,
                    keep,
                    support_tol,
                    &mut pit,
                    &mut mw,
                );
                assert!(took, "{name}");
                let (local_1, pit_1, mw_1) = one_by_one(&family, &inside, keep);
                assert_eq!(
                    bits(&local.concat()),
                    bits(&local_1.concat()),
                    "{name} keep {keep}"
                );
                assert_eq!(bits(&mw[1..]), bits(&mw_1), "{name} keep {keep}");
                assert_eq!(
                    bits(&pit.concat()),
                    bits(&pit_1.concat()),
                    "{name} keep {keep}"
                );
            }
            // One direction past the support (or, for a support of the whole sphere, at its
            // far end, which the nudge moves): the block goes one by one, and the vector pass
            // leaves the block and the marginal values as they were.
            if !matches!(target, Target::UniformSphere) {
                let mut edge = inside.clone();
                let h = (1.01 * limit).min(2.0);
                let r = (h * (2.0 - h)).max(0.0).sqrt();
                let [t, _, n] = crate::geometry::frame_from_axis(target.axis());
                edge[40] = std::array::from_fn(|k| r * t[k] + (1.0 - h) * n[k]);
                let (mut local, mut pit, mut mw) = (edge.clone(), Vec::new(), vec![-1.0]);
                let took = family.inside_support_by_versines(
                    &mut local,
                    50,
                    support_tol,
                    &mut pit,
                    &mut mw,
                );
                assert!(!took, "{name}");
                assert_eq!((local, pit, mw), (edge, vec![], vec![-1.0]), "{name}");
            }
        }
    }
}
