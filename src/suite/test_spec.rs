//! The grammar of the `tests` entries of a check, one list per check kind.
//!
//! uniformity: `cube:M` (6 M^2 cube-map texels), `healpix:NSIDE` (12 NSIDE^2 cells),
//! `lat-long:WxH` (W x H latitude-longitude cells with exact areas), any of them followed by
//! `@rot:K` (the same partition under the K-th fixed random rotation of the run), `sobolev` or
//! `sobolev:D` (spherical-harmonic Sobolev tests of degrees 1..=D, D <= 4), `serial` or
//! `serial:M` (independence of successive directions: lag-1 harmonic cross moments and the
//! pair chi-square on cube:M x cube:M, M <= 8, sized by the budget when M is not given), `ks` and `ad`
//! (Kolmogorov-Smirnov and Anderson-Darling on the target's marginals), `g` (the G-test on
//! every listed partition, beside Pearson's chi-square).
//! jacobian: `area:WxH` (the area element by finite differences on a W x H grid against the
//! analytic one and 4 pi), `texels:WxH` (exact solid angle of every texel of a W x H map).
//! precision, timing, envmap: the names in [`PRECISION_TESTS`], [`TIMING_TESTS`],
//! [`ENVMAP_TESTS`].

use super::Kind;
use crate::error::nearest_name;

/// Largest number of cells a partition may have (memory for counts and probabilities).
pub const MAX_CELLS: u64 = 1 << 25;
/// Largest grid of a jacobian test.
pub const MAX_GRID_POINTS: u64 = 1 << 26;

/// Named precision tests: `round-trip` (inverse of forward against the input, in ulps),
/// `unit-norm` (max |norm - 1|), `poles` and `seam` (the same near v = 0, 1 and u = 0, 1),
/// `cone` (the cone formulas at small theta_max, against an f64 or exact reference).
pub const PRECISION_TESTS: &[&str] = &["round-trip", "unit-norm", "poles", "seam", "cone"];
/// Named timing tests: `batch` (the `fill_*` form), `single` (one call a sample).
pub const TIMING_TESTS: &[&str] = &["batch", "single"];
/// The compare kind's tests: `family`, the two-sample family ([`crate::checks::compare`])
/// without the serial tests; `serial`, the serial tests of each stream.
pub const COMPARE_TESTS: &[&str] = &["family", "serial", "cost"];
/// Named envmap tests (suites/README.md): `pdf` (the pdf returned with a sample against the
/// pdf evaluated at its direction), `pdf-integral` (the pdf integrated by quadrature),
/// `zero-variance` (L / pdf for the map's own texel lookup), `chi2` (samples against the
/// correct sampler's density on an independent partition), `lit-texel` (a single-lit-texel
/// map is sampled only there), `efficiency` (RMSE against run time for known integrals),
/// `ops` (the work per sample).
pub const ENVMAP_TESTS: &[&str] = &[
    "pdf",
    "pdf-integral",
    "zero-variance",
    "chi2",
    "lit-texel",
    "efficiency",
    "ops",
];

/// The forms a uniformity test takes, for error messages.
pub const UNIFORMITY_FORMS: &[&str] = &[
    "cube:M",
    "healpix:NSIDE",
    "lat-long:WxH",
    "fitted:RINGSxSECTORS",
    "sobolev",
    "sobolev:D",
    "serial",
    "serial:M",
    "ks",
    "ad",
    "g",
];
/// The forms a jacobian test takes.
pub const JACOBIAN_FORMS: &[&str] = &["area:WxH", "texels:WxH"];

/// A partition of the sphere named by a test entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PartitionFamily {
    /// 6 m^2 cube-map texels.
    Cube {
        /// Texels along a face's edge.
        m: u32,
    },
    /// 12 nside^2 HEALPix cells.
    Healpix {
        /// Cells along a base pixel's edge.
        nside: u32,
    },
    /// w x h latitude-longitude cells.
    LatLong {
        /// Columns of azimuth.
        w: u32,
        /// Rows of polar angle.
        h: u32,
    },
    /// rings x sectors cells fitted to a lobe or density target
    /// ([`crate::stats::partitions::FittedRings`]).
    Fitted {
        /// Rings of polar angle about the target's axis.
        rings: u32,
        /// Sectors of azimuth in each ring.
        sectors: u32,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
/// A partition a test bins on: its family and size, and the rotation it is turned by, if any.
pub struct PartitionSpec {
    /// Which partition, and its size.
    pub family: PartitionFamily,
    /// The K of `@rot:K`: the partition under the K-th fixed random rotation of the run.
    pub rotation: Option<u32>,
}

impl PartitionSpec {
    /// The name [`crate::stats::Partition::name`] gives it: `cube-64`, `healpix-16`,
    /// `lat-long-64x32`, `cube-16@rot1`.
    pub fn name(&self) -> String {
        let base = match self.family {
            PartitionFamily::Cube { m } => format!("cube-{m}"),
            PartitionFamily::Healpix { nside } => format!("healpix-{nside}"),
            PartitionFamily::LatLong { w, h } => format!("lat-long-{w}x{h}"),
            PartitionFamily::Fitted { rings, sectors } => format!("fitted-{rings}x{sectors}"),
        };
        match self.rotation {
            Some(k) => format!("{base}@rot{k}"),
            None => base,
        }
    }

    /// Its number of cells.
    pub fn cells(&self) -> u64 {
        match self.family {
            PartitionFamily::Cube { m } => 6 * u64::from(m) * u64::from(m),
            PartitionFamily::Healpix { nside } => 12 * u64::from(nside) * u64::from(nside),
            PartitionFamily::LatLong { w, h } => u64::from(w) * u64::from(h),
            PartitionFamily::Fitted { rings, sectors } => u64::from(rings) * u64::from(sectors),
        }
    }
}

/// One parsed `tests` entry.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum TestSpec {
    /// Pearson chi-square (and the G-test when the check lists `g`) on a partition.
    Partition(PartitionSpec),
    /// Sobolev tests of degrees 1..=max_degree and their sum.
    Sobolev {
        /// The highest degree tested.
        max_degree: u8,
    },
    /// The serial tests; the pair chi-square on `cube:m` x `cube:m` (sized by the sample
    /// budget when `None`).
    Serial {
        /// Texels along a cube face's edge, or `None` to size it by the budget.
        m: Option<u32>,
    },
    /// Kolmogorov-Smirnov on the marginals.
    Ks,
    /// Anderson-Darling on the marginals.
    Ad,
    /// The G-test on every partition of the check.
    G,
    /// Area element by finite differences on a w x h grid.
    AreaElement {
        /// Grid columns.
        w: u32,
        /// Grid rows.
        h: u32,
    },
    /// Exact texel solid angles of a w x h map.
    Texels {
        /// Map width in texels.
        w: u32,
        /// Map height in texels.
        h: u32,
    },
    /// A named test of the precision, timing, envmap or compare kinds.
    Named(&'static str),
    /// compare only: the total variation between A and B on the equivalence partition must
    /// be certified below epsilon (its upper confidence bound below it). Stored as the bits
    /// of the f64 so that the spec stays `Eq` and `Hash`; [`TestSpec::epsilon`] reads it.
    Equivalence {
        /// `epsilon.to_bits()`.
        epsilon_bits: u64,
    },
}

impl TestSpec {
    /// A short name for ids and reports: `cube-64`, `sobolev-4`, `ks`, `area-1024x512` ...
    pub fn name(&self) -> String {
        match self {
            TestSpec::Partition(p) => p.name(),
            TestSpec::Sobolev { max_degree } => format!("sobolev-{max_degree}"),
            TestSpec::Serial { m: None } => "serial".into(),
            TestSpec::Serial { m: Some(m) } => format!("serial-{m}"),
            TestSpec::Ks => "ks".into(),
            TestSpec::Ad => "ad".into(),
            TestSpec::G => "g".into(),
            TestSpec::AreaElement { w, h } => format!("area-{w}x{h}"),
            TestSpec::Texels { w, h } => format!("texels-{w}x{h}"),
            TestSpec::Named(n) => (*n).into(),
            TestSpec::Equivalence { .. } => "equivalence".into(),
        }
    }

    /// The epsilon of an `equivalence:E` entry.
    pub fn epsilon(&self) -> Option<f64> {
        match self {
            TestSpec::Equivalence { epsilon_bits } => Some(f64::from_bits(*epsilon_bits)),
            _ => None,
        }
    }

    /// Parses one entry for a check of `kind`; the error is a sentence naming what was
    /// expected (and the nearest valid name for a misspelt one).
    pub fn parse(kind: Kind, s: &str) -> Result<TestSpec, String> {
        match kind {
            Kind::Uniformity | Kind::Density => parse_uniformity(s),
            Kind::Jacobian => parse_jacobian(s),
            Kind::Precision => parse_named(s, "precision", PRECISION_TESTS),
            Kind::Timing => parse_named(s, "timing", TIMING_TESTS),
            Kind::Envmap => parse_named(s, "envmap", ENVMAP_TESTS),
            Kind::Compare => parse_compare(s),
        }
    }

    /// The tests a check of `kind` runs when it lists none.
    pub fn defaults(kind: Kind) -> Vec<TestSpec> {
        let specs: &[&str] = match kind {
            Kind::Uniformity => &[
                "cube:64",
                "healpix:16",
                "lat-long:64x32",
                "cube:16@rot:1",
                "sobolev",
                "serial",
                "ks",
            ],
            Kind::Density => &[
                "fitted:64x32",
                "lat-long:64x32",
                "cube:64",
                "healpix:16",
                "cube:16@rot:1",
                "sobolev",
                "serial",
                "ks",
            ],
            Kind::Jacobian => &["area:1024x512", "texels:512x256"],
            Kind::Precision => PRECISION_TESTS,
            Kind::Timing => &["batch"],
            Kind::Envmap => &["pdf", "pdf-integral", "zero-variance", "chi2"],
            Kind::Compare => &["family"],
        };
        specs
            .iter()
            .map(|s| TestSpec::parse(kind, s).expect("default test specs parse"))
            .collect()
    }
}

fn unknown(s: &str, what: &str, forms: &[&str]) -> String {
    let heads: Vec<&str> = forms
        .iter()
        .map(|f| f.split(':').next().unwrap_or(f))
        .collect();
    let head = s.split([':', '@']).next().unwrap_or(s);
    let hint = nearest_name(head, &heads)
        .and_then(|h| forms.iter().find(|f| f.starts_with(h)))
        .map(|f| format!(" (did you mean '{f}'?)"))
        .unwrap_or_default();
    format!(
        "unknown {what} test '{s}'{hint}; valid: {}",
        forms.join(", ")
    )
}

fn parse_named(s: &str, what: &str, valid: &'static [&'static str]) -> Result<TestSpec, String> {
    valid
        .iter()
        .find(|&&v| v == s)
        .map(|&v| TestSpec::Named(v))
        .ok_or_else(|| unknown(s, what, valid))
}

/// A compare test: `family`, `serial`, or `equivalence:E` with 0 < E < 1.
fn parse_compare(s: &str) -> Result<TestSpec, String> {
    let Some(e) = s.strip_prefix("equivalence:") else {
        return parse_named(s, "compare", COMPARE_TESTS).map_err(|m| {
            format!("{m}, equivalence:E (certify total variation < E, with 0 < E < 1)")
        });
    };
    match e.parse::<f64>() {
        Ok(x) if x > 0.0 && x < 1.0 => Ok(TestSpec::Equivalence {
            epsilon_bits: x.to_bits(),
        }),
        _ => Err(format!(
            "'{s}': equivalence:E needs a total variation bound 0 < E < 1, e.g. equivalence:0.05"
        )),
    }
}

fn parse_count(s: &str, what: &str, max: u64) -> Result<u32, String> {
    match s.parse::<u64>() {
        Ok(n) if n >= 1 && n <= max => Ok(n as u32),
        _ => Err(format!(
            "{what} must be a whole number from 1 to {max}, got '{s}'"
        )),
    }
}

fn parse_grid(s: &str, what: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("{what} must be WxH (e.g. 64x32), got '{s}'"))?;
    let w = parse_count(w, "W", 1 << 16)?;
    let h = parse_count(h, "H", 1 << 16)?;
    Ok((w, h))
}

fn parse_uniformity(s: &str) -> Result<TestSpec, String> {
    match s {
        "sobolev" => return Ok(TestSpec::Sobolev { max_degree: 4 }),
        "serial" => return Ok(TestSpec::Serial { m: None }),
        "ks" => return Ok(TestSpec::Ks),
        "ad" => return Ok(TestSpec::Ad),
        "g" => return Ok(TestSpec::G),
        _ => {}
    }
    if let Some(m) = s.strip_prefix("serial:") {
        let m = parse_count(m, "the serial pair partition's cube size M", 8)?;
        return Ok(TestSpec::Serial { m: Some(m) });
    }
    if let Some(d) = s.strip_prefix("sobolev:") {
        let d = parse_count(d, "the Sobolev degree D", 4)?;
        return Ok(TestSpec::Sobolev {
            max_degree: d as u8,
        });
    }
    let (base, rotation) = match s.split_once('@') {
        Some((base, rot)) => {
            let k = rot
                .strip_prefix("rot:")
                .ok_or_else(|| format!("a rotation is written @rot:K, got '@{rot}' in '{s}'"))?;
            let k = k
                .parse::<u32>()
                .map_err(|_| format!("K in @rot:K must be a whole number, got '{k}'"))?;
            (base, Some(k))
        }
        None => (s, None),
    };
    let (head, arg) = base
        .split_once(':')
        .ok_or_else(|| unknown(s, "uniformity", UNIFORMITY_FORMS))?;
    let family = match head {
        "cube" => PartitionFamily::Cube {
            m: parse_count(arg, "M in cube:M", 2048)?,
        },
        "healpix" => PartitionFamily::Healpix {
            nside: parse_count(arg, "NSIDE in healpix:NSIDE", 1024)?,
        },
        "lat-long" => {
            let (w, h) = parse_grid(arg, "the size in lat-long:WxH")?;
            PartitionFamily::LatLong { w, h }
        }
        "fitted" => {
            let (rings, sectors) = parse_grid(arg, "the size in fitted:RINGSxSECTORS")?;
            let most = crate::stats::partitions::FittedRings::MAX_SIDE as u32;
            if rings > most || sectors > most || rotation.is_some() {
                return Err(format!(
                    "'{s}': fitted cells take at most {most} rings and {most} sectors, and no rotation (they are fitted about the target's axis)"
                ));
            }
            PartitionFamily::Fitted { rings, sectors }
        }
        _ => return Err(unknown(s, "uniformity", UNIFORMITY_FORMS)),
    };
    let spec = PartitionSpec { family, rotation };
    if spec.cells() > MAX_CELLS {
        return Err(format!(
            "'{s}' has {} cells; at most {MAX_CELLS} are allowed",
            spec.cells()
        ));
    }
    Ok(TestSpec::Partition(spec))
}

fn parse_jacobian(s: &str) -> Result<TestSpec, String> {
    let (head, arg) = s
        .split_once(':')
        .ok_or_else(|| unknown(s, "jacobian", JACOBIAN_FORMS))?;
    let (w, h) = match head {
        "area" | "texels" => parse_grid(arg, &format!("the size in {head}:WxH"))?,
        _ => return Err(unknown(s, "jacobian", JACOBIAN_FORMS)),
    };
    if u64::from(w) * u64::from(h) > MAX_GRID_POINTS {
        return Err(format!(
            "'{s}' has {} points; at most {MAX_GRID_POINTS} are allowed",
            u64::from(w) * u64::from(h)
        ));
    }
    Ok(if head == "area" {
        TestSpec::AreaElement { w, h }
    } else {
        TestSpec::Texels { w, h }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniformity_specs_parse_to_partition_names() {
        let name = |s| TestSpec::parse(Kind::Uniformity, s).unwrap().name();
        assert_eq!(name("cube:64"), "cube-64");
        assert_eq!(name("healpix:16"), "healpix-16");
        assert_eq!(name("lat-long:64x32"), "lat-long-64x32");
        assert_eq!(name("cube:16@rot:1"), "cube-16@rot1");
        assert_eq!(name("sobolev"), "sobolev-4");
        assert_eq!(name("sobolev:2"), "sobolev-2");
        assert_eq!(name("serial"), "serial");
        assert_eq!(name("serial:4"), "serial-4");
        assert_eq!(name("ks"), "ks");
    }

    #[test]
    fn bad_specs_say_what_was_expected() {
        let err = |k, s| TestSpec::parse(k, s).unwrap_err();
        assert!(err(Kind::Uniformity, "cube:0").contains("from 1 to 2048"));
        assert!(err(Kind::Uniformity, "cub:64").contains("did you mean 'cube:M'"));
        assert!(err(Kind::Uniformity, "sobolev:5").contains("from 1 to 4"));
        assert!(err(Kind::Uniformity, "serial:9").contains("from 1 to 8"));
        assert!(err(Kind::Uniformity, "cube:16@rotate:1").contains("@rot:K"));
        assert!(err(Kind::Uniformity, "lat-long:64").contains("WxH"));
        assert!(err(Kind::Uniformity, "healpix:2048").contains("1024"));
        assert!(err(Kind::Jacobian, "texel:8x4").contains("did you mean 'texels:WxH'"));
        assert!(err(Kind::Precision, "round-trp").contains("did you mean 'round-trip'"));
        // A uniformity test is not a jacobian test.
        assert!(TestSpec::parse(Kind::Jacobian, "cube:64").is_err());
    }

    #[test]
    fn defaults_parse_for_every_kind() {
        for k in Kind::ALL {
            assert!(!TestSpec::defaults(k).is_empty(), "{k:?}");
        }
    }
}
