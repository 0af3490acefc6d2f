//! The data of a figure, what it plots and not how: what a check kind hands the report to
//! draw, beside its rows of results. The report turns
//! each [`Artifact`] into one PNG and shows it under the unit that made it.

#![warn(missing_docs)]

use crate::stats::Partition;
use std::sync::Arc;

/// A picture for the report: `name` (unique within its unit; the file is
/// `<unit id>-<name>.png`, made file-safe) and a caption a reader can follow.
#[derive(Clone, Debug)]
pub struct Artifact {
    /// Unique within its unit; names the PNG file.
    pub name: String,
    /// One or two sentences under the picture: what is plotted and what to look for.
    pub caption: String,
    /// The data.
    pub plot: Plot,
}

/// What kind of picture, with its data.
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
    /// Counts per bin of a scalar against the counts expected, e.g. `cos theta` of a cone.
    Histogram(Histogram),
}

/// The cells a [`SphereField`] has values on.
#[derive(Clone)]
pub enum CellGrid {
    /// `n_theta` rows of polar angle (row i covers theta in [i pi / n_theta, (i + 1) pi /
    /// n_theta), theta from +z) times `n_phi` columns of azimuth (column j covers phi =
    /// atan2(y, x) in [2 pi j / n_phi, 2 pi (j + 1) / n_phi)); value index `i * n_phi + j`.
    ThetaPhi {
        /// Rows of polar angle.
        n_theta: usize,
        /// Columns of azimuth.
        n_phi: usize,
    },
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
    /// The number of cells.
    pub fn len(&self) -> usize {
        match self {
            CellGrid::ThetaPhi { n_theta, n_phi } => n_theta * n_phi,
            CellGrid::Partition(p) => p.len(),
        }
    }
    /// Whether there are no cells.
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
    /// The title above the picture.
    pub title: String,
    /// What a value is, for the colour bar: `"observed / expected"`.
    pub label: String,
    /// The cells the values are on.
    pub cells: CellGrid,
    /// One value per cell, in the grid's index order.
    pub values: Vec<f64>,
    /// The value that means "no difference", where the diverging scale is neutral.
    pub centre: f64,
    /// The departure from `centre` at the ends of the scale; `None`: the largest one.
    pub range: Option<f64>,
    /// A logarithmic scale, for ratios.
    pub log: bool,
    /// The counts the values were computed from, when the check kept them: the report's
    /// interactive sphere shows them per cell.
    pub counts: Option<CellCounts>,
}

/// Observed and expected counts per cell (index as [`SphereField::values`]): `expected[i]` is
/// `n p_i`, with `n` the directions binned and `p_i` the cell's exact probability.
#[derive(Clone, Debug)]
pub struct CellCounts {
    /// Directions that fell in each cell.
    pub observed: Vec<u64>,
    /// `n p_i`: the count each cell should have on average.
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
/// around it (e.g. area element / 4 pi around 1), else sequential from min to max, over
/// whole decades of the positive values with `log` (e.g. a relative error; zero takes the
/// lowest colour).
#[derive(Clone, Debug)]
pub struct Heatmap {
    /// The title above the picture.
    pub title: String,
    /// The horizontal axis.
    pub x_label: String,
    /// The vertical axis.
    pub y_label: String,
    /// What a colour stands for, for the colour bar.
    pub value_label: String,
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// `nx * ny` values, `values[j * nx + i]` for column i of row j.
    pub values: Vec<f64>,
    /// The x interval the columns cover.
    pub x_range: (f64, f64),
    /// The y interval the rows cover.
    pub y_range: (f64, f64),
    /// The neutral value of a diverging scale; `None` for a sequential one.
    pub centre: Option<f64>,
    /// A logarithmic sequential scale (without a `centre`).
    pub log: bool,
    /// A logarithmic y axis: row j covers `[y0 r^j, y0 r^(j + 1)]`, `r = (y1 / y0)^(1 / ny)`
    /// (`y_range` then positive).
    pub log_y: bool,
}

/// One line of a [`LinePlot`].
#[derive(Clone, Debug)]
pub struct Series {
    /// Its legend entry.
    pub label: String,
    /// `(x, y)` points, joined in order.
    pub points: Vec<(f64, f64)>,
}

/// Lines on shared axes.
#[derive(Clone, Debug)]
pub struct LinePlot {
    /// The title above the picture.
    pub title: String,
    /// The horizontal axis.
    pub x_label: String,
    /// The vertical axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// Logarithmic x axis (values must then be positive; others are left out).
    pub log_x: bool,
    /// Logarithmic y axis (values must then be positive; others are left out).
    pub log_y: bool,
}

/// One bar: `value`, with a whisker from `low` to `high` when given (e.g. the quartiles of
/// the timed batches).
#[derive(Clone, Debug)]
pub struct Bar {
    /// Under the bar.
    pub label: String,
    /// Its height.
    pub value: f64,
    /// The whisker's lower end.
    pub low: Option<f64>,
    /// The whisker's upper end.
    pub high: Option<f64>,
}

/// Labelled bars with optional whiskers.
#[derive(Clone, Debug)]
pub struct BarChart {
    /// The title above the picture.
    pub title: String,
    /// The value axis.
    pub y_label: String,
    /// The bars, left to right.
    pub bars: Vec<Bar>,
}

/// One defect: the smallest power-of-two sample count at which the family rejected it
/// (`log2_samples`), or None when it was not rejected up to `2^log2_max_tried`.
#[derive(Clone, Debug)]
pub struct RejectRow {
    /// The defect's name.
    pub label: String,
    /// log2 of the smallest sample count that rejected it; `None`: not rejected.
    pub log2_samples: Option<f64>,
    /// log2 of the largest sample count tried.
    pub log2_max_tried: f64,
}

/// For each defect, how many samples the tests needed to reject it.
#[derive(Clone, Debug)]
pub struct RejectChart {
    /// The title above the picture.
    pub title: String,
    /// One bar per defect.
    pub rows: Vec<RejectRow>,
}

/// Counts of a scalar in bins against the count each bin should have: observed as bars,
/// expected as a line over them (Nori's warptest shows the same pair side by side).
#[derive(Clone, Debug)]
pub struct Histogram {
    /// The title above the picture.
    pub title: String,
    /// The scalar binned, with its unit.
    pub x_label: String,
    /// What a count is, e.g. `"directions per bin"`.
    pub y_label: String,
    /// `bins + 1` ascending bin edges.
    pub edges: Vec<f64>,
    /// Values that fell in each bin.
    pub observed: Vec<u64>,
    /// The count each bin should have on average, `n p_i`.
    pub expected: Vec<f64>,
}

impl Histogram {
    /// Whether the bins, counts and expectations agree in number (one more edge than bins).
    pub fn is_consistent(&self) -> bool {
        let bins = self.observed.len();
        bins > 0
            && self.expected.len() == bins
            && self.edges.len() == bins + 1
            && self.edges.windows(2).all(|e| e[0] < e[1])
    }
}
