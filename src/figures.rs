//! The data of a figure, what it plots and not how: what a check kind hands the report to
//! draw, beside its rows of results. The report turns
//! each [`Artifact`] into one PNG and shows it under the unit that made it.

use crate::stats::Partition;
use std::sync::Arc;

/// A picture for the report: `name` (unique within its unit; the file is
/// `<unit id>-<name>.png`, made file-safe) and a caption a reader can follow.
#[derive(Clone, Debug)]
pub struct Artifact {
    pub name: String,
    pub caption: String,
    pub plot: Plot,
}

#[derive(Clone, Debug)]
pub enum Plot {
    /// Values on cells of the sphere, drawn in the Hammer equal-area projection.
    Sphere(SphereField),
    /// A 2-D grid of values, e.g. the area element over (u, v).
    Heatmap(Heatmap),
    /// Lines, e.g. texel solid angle per row.
    Lines(LinePlot),
    /// Bars with whiskers, e.g. ns per sample with its spread.
    Bars(BarChart),
    /// log2 of the samples needed to reject, one bar per defect.
    SamplesToReject(RejectChart),
}

/// The cells a [`SphereField`] has values on.
#[derive(Clone)]
pub enum CellGrid {
    /// `n_theta` rows of polar angle (row i covers theta in [i pi / n_theta, (i + 1) pi /
    /// n_theta), theta from +z) times `n_phi` columns of azimuth (column j covers phi =
    /// atan2(y, x) in [2 pi j / n_phi, 2 pi (j + 1) / n_phi)); value index `i * n_phi + j`.
    ThetaPhi { n_theta: usize, n_phi: usize },
    /// The cells of a partition (cube texels, HEALPix ...); value index = `cell(omega)`.
    Partition(Arc<dyn Partition>),
}

impl std::fmt::Debug for CellGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CellGrid::ThetaPhi { n_theta, n_phi } => write!(f, "ThetaPhi({n_theta}x{n_phi})"),
            CellGrid::Partition(p) => write!(f, "Partition({})", p.name()),
        }
    }
}

impl CellGrid {
    pub fn len(&self) -> usize {
        match self {
            CellGrid::ThetaPhi { n_theta, n_phi } => n_theta * n_phi,
            CellGrid::Partition(p) => p.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The cell of a unit direction.
    pub fn cell(&self, omega: crate::geometry::Vec3<f64>) -> usize {
        match self {
            CellGrid::ThetaPhi { n_theta, n_phi } => {
                let theta = omega[2].clamp(-1.0, 1.0).acos();
                let mut phi = omega[1].atan2(omega[0]);
                if phi < 0.0 {
                    phi += std::f64::consts::TAU;
                }
                let i =
                    ((theta / std::f64::consts::PI * *n_theta as f64) as usize).min(n_theta - 1);
                let j = ((phi / std::f64::consts::TAU * *n_phi as f64) as usize).min(n_phi - 1);
                i * n_phi + j
            }
            CellGrid::Partition(p) => p.cell(omega),
        }
    }
}

/// Values on the cells of the sphere, with the value that means "no difference": 1 for an
/// observed/expected ratio, 0 for a Pearson residual (O - E) / sqrt(E). The colour scale is
/// diverging and centred there: linear over `[centre - range, centre + range]`, or with `log`
/// over `[centre / range, centre * range]` (ratios: 2 and 1/2 look equally strong). `range`
/// defaults to the largest departure from the centre.
#[derive(Clone, Debug)]
pub struct SphereField {
    pub title: String,
    /// What a value is, for the colour bar: `"observed / expected"`.
    pub label: String,
    pub cells: CellGrid,
    pub values: Vec<f64>,
    pub centre: f64,
    pub range: Option<f64>,
    pub log: bool,
    /// The counts the values were computed from, when the check kept them: the report's
    /// interactive sphere shows them per cell.
    pub counts: Option<CellCounts>,
}

/// Observed and expected counts per cell (index as [`SphereField::values`]): `expected[i]` is
/// `n p_i`, with `n` the directions binned and `p_i` the cell's exact probability.
#[derive(Clone, Debug)]
pub struct CellCounts {
    pub observed: Vec<u64>,
    pub expected: Vec<f64>,
}

impl SphereField {
    /// Observed/expected count ratio per cell; centre 1, log scale.
    pub fn ratio(title: impl Into<String>, cells: CellGrid, values: Vec<f64>) -> SphereField {
        SphereField {
            title: title.into(),
            label: "observed / expected".into(),
            cells,
            values,
            centre: 1.0,
            range: None,
            log: true,
            counts: None,
        }
    }
    /// Pearson residual (O - E) / sqrt(E) per cell; centre 0.
    pub fn residual(title: impl Into<String>, cells: CellGrid, values: Vec<f64>) -> SphereField {
        SphereField {
            title: title.into(),
            label: "(O - E) / sqrt(E)".into(),
            cells,
            values,
            centre: 0.0,
            range: None,
            log: false,
            counts: None,
        }
    }
    /// The same field with the counts its values came from.
    pub fn with_counts(self, counts: CellCounts) -> SphereField {
        SphereField {
            counts: Some(counts),
            ..self
        }
    }
}

/// A grid of `nx` x `ny` values, row-major from the bottom row (`values[j * nx + i]` is column
/// i of row j), over `x_range` x `y_range`. With a `centre` the colour scale is diverging
/// around it (e.g. area element / 4 pi around 1), else sequential from min to max.
#[derive(Clone, Debug)]
pub struct Heatmap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub value_label: String,
    pub nx: usize,
    pub ny: usize,
    pub values: Vec<f64>,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub centre: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

#[derive(Clone, Debug)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Logarithmic y axis (values must then be positive; others are left out).
    pub log_y: bool,
}

/// One bar: `value`, with a whisker from `low` to `high` when given (e.g. the quartiles of
/// the timed batches).
#[derive(Clone, Debug)]
pub struct Bar {
    pub label: String,
    pub value: f64,
    pub low: Option<f64>,
    pub high: Option<f64>,
}

#[derive(Clone, Debug)]
pub struct BarChart {
    pub title: String,
    pub y_label: String,
    pub bars: Vec<Bar>,
}

/// One defect: the smallest power-of-two sample count at which the family rejected it
/// (`log2_samples`), or None when it was not rejected up to `2^log2_max_tried`.
#[derive(Clone, Debug)]
pub struct RejectRow {
    pub label: String,
    pub log2_samples: Option<f64>,
    pub log2_max_tried: f64,
}

#[derive(Clone, Debug)]
pub struct RejectChart {
    pub title: String,
    pub rows: Vec<RejectRow>,
}
