//! Inline SVG charts of the page: a dot plot with intervals (one row per item, so labels never
//! share a line) and a line chart on linear or true logarithmic axes, each in a `<figure>`
//! with its unit in the axis title and a caption saying how to read it. Text is sized so that
//! no two labels overlap: row labels are shortened to fit their column (the full label is in
//! the row's `<title>`), tick labels are thinned to fit the axis, and legend entries get a
//! line each.

use crate::report::junit::escape;
use std::fmt::Write as _;

/// Width of every chart, in CSS pixels (it scales down with the page: `viewBox`).
const WIDTH: f64 = 760.0;
/// Font size of labels, px; an average glyph of the sans-serif font is below 0.62 of it.
const FONT: f64 = 11.0;
const GLYPH: f64 = FONT * 0.62;
/// Series colours (Okabe-Ito, legible to the colour-blind).
const COLOURS: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

/// An axis: its title (with the unit) and whether it is logarithmic (base 10).
pub struct Axis {
    pub title: String,
    pub log: bool,
}

/// One row of a dot plot: a value with an optional interval; `marked` rows (baselines) are
/// drawn as squares in another colour.
pub struct DotRow {
    pub label: String,
    pub value: f64,
    pub low: Option<f64>,
    pub high: Option<f64>,
    pub marked: bool,
}

/// Rows under a heading.
pub struct DotGroup {
    pub name: String,
    pub rows: Vec<DotRow>,
}

/// One line of a line chart; with `markers` its points are drawn as dots and not joined.
/// `colour` picks a series colour (by default the line's place), `dashed` a dashed stroke:
/// lines of one thing in several runs share a colour and differ in dash.
pub struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub markers: bool,
    pub colour: Option<usize>,
    pub dashed: bool,
}

/// The size of a line chart: its width and the height of its plot area, CSS pixels.
#[derive(Clone, Copy)]
pub struct Size {
    pub width: f64,
    pub plot_height: f64,
}

/// A full-width chart.
pub const FULL: Size = Size {
    width: WIDTH,
    plot_height: 300.0,
};

/// A panel of small multiples, several to a row.
pub const PANEL: Size = Size {
    width: 390.0,
    plot_height: 210.0,
};

/// What every chart has: an id (for the page's self-test), a title and a caption.
pub struct Frame<'a> {
    pub id: &'a str,
    pub title: &'a str,
    pub caption: &'a str,
}

/// A mapping from data to pixels along one axis.
struct Scale {
    lo: f64,
    hi: f64,
    from: f64,
    to: f64,
    log: bool,
}

impl Scale {
    fn new(values: impl Iterator<Item = f64>, log: bool, from: f64, to: f64) -> Scale {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
            let v = if log { v.log10() } else { v };
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            (lo, hi) = (0.0, 1.0);
        }
        if log {
            (lo, hi) = (lo.floor(), hi.ceil());
        }
        if hi - lo < 1e-12 {
            (lo, hi) = (lo - 0.5, hi + 0.5);
        }
        if !log {
            let pad = (hi - lo) * 0.05;
            (lo, hi) = (
                if lo >= 0.0 && lo - pad < 0.0 {
                    0.0
                } else {
                    lo - pad
                },
                hi + pad,
            );
        }
        Scale {
            lo,
            hi,
            from,
            to,
            log,
        }
    }
    /// The pixel of a value; None for values a log axis cannot show.
    fn px(&self, v: f64) -> Option<f64> {
        let v = if self.log {
            if v <= 0.0 || !v.is_finite() {
                return None;
            }
            v.log10()
        } else {
            v
        };
        v.is_finite()
            .then(|| self.from + (v - self.lo) / (self.hi - self.lo) * (self.to - self.from))
    }
    /// Tick values and their labels: decades on a log axis, 1-2-5 steps on a linear one,
    /// thinned until each label fits in its share of `room` pixels.
    fn ticks(&self, room: f64) -> Vec<(f64, String)> {
        let mut out = Vec::new();
        if self.log {
            let decades = (self.hi - self.lo).round() as i64;
            let mut step = 1i64;
            while decades / step > 8 {
                step += 1;
            }
            let mut k = self.lo.round() as i64;
            while k as f64 <= self.hi + 1e-9 {
                out.push((10f64.powi(k as i32), decade(k)));
                k += step;
            }
        } else {
            let raw = (self.hi - self.lo) / 6.0;
            let mag = 10f64.powf(raw.log10().floor());
            let step = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .map(|m| m * mag)
                .find(|s| *s >= raw)
                .unwrap_or(10.0 * mag);
            let mut t = (self.lo / step).ceil() * step;
            while t <= self.hi + step * 1e-9 {
                out.push((t, short_number(t)));
                t += step;
            }
        }
        let widest = out.iter().map(|(_, l)| l.len()).max().unwrap_or(1) as f64 * GLYPH + 8.0;
        let fit = ((room / widest).floor() as usize).max(2);
        let every = out.len().div_ceil(fit).max(1);
        out.into_iter().step_by(every).collect()
    }
}

fn decade(k: i64) -> String {
    match k {
        0 => "1".into(),
        1 => "10".into(),
        2 => "100".into(),
        _ => format!("1e{k}"),
    }
}

/// A tick or value label: at most 4 significant digits.
pub fn short_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if (1e-3..1e5).contains(&v.abs()) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// `label` cut to `chars` characters, an ellipsis marking the cut.
fn fit(label: &str, chars: usize) -> String {
    if label.chars().count() <= chars {
        label.to_string()
    } else {
        let mut s: String = label.chars().take(chars.saturating_sub(1)).collect();
        s.push('\u{2026}');
        s
    }
}

fn open(s: &mut String, frame: &Frame<'_>, width: f64, height: f64) {
    let _ = write!(
        s,
        "<figure class=\"chart\" id=\"{id}\"><svg viewBox=\"0 0 {width} {height}\" width=\"{width}\" height=\"{height}\" role=\"img\" aria-label=\"{t}\" font-size=\"{FONT}\"><text x=\"{x}\" y=\"16\" text-anchor=\"middle\" font-weight=\"bold\" font-size=\"13\">{t}</text>",
        id = escape(frame.id),
        t = escape(&fit(frame.title, (width / (13.0 * 0.62)) as usize - 2)),
        x = width / 2.0
    );
}

fn close(s: &mut String, frame: &Frame<'_>) {
    let _ = write!(
        s,
        "</svg><figcaption>{}</figcaption></figure>",
        escape(frame.caption)
    );
}

/// The horizontal axis at `y` with ticks, grid lines up to `top`, and its title.
fn x_axis(s: &mut String, x: &Scale, axis: &Axis, y: f64, top: f64) {
    let _ = write!(
        s,
        "<line x1=\"{}\" x2=\"{}\" y1=\"{y}\" y2=\"{y}\" stroke=\"#444\"/>",
        x.from, x.to
    );
    for (v, label) in x.ticks(x.to - x.from) {
        let Some(px) = x.px(v) else { continue };
        let _ = write!(
            s,
            "<line x1=\"{px:.1}\" x2=\"{px:.1}\" y1=\"{top}\" y2=\"{y}\" stroke=\"#e4e4e4\"/><text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            y + 17.0,
            escape(&label)
        );
    }
    let _ = write!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
        (x.from + x.to) / 2.0,
        y + 33.0,
        escape(&axis_title(axis))
    );
}

/// The left edge of the plot area of a line chart or histogram, in px: room for tick labels
/// and the rotated axis title.
const LEFT: f64 = 70.0;

/// The vertical axis at `LEFT` from `top` down `plot_h`, its ticks with grid lines across to
/// `width - 20`, and its title, rotated (a vertical axis has room for a label per 16 px).
fn y_axis(s: &mut String, y: &Scale, axis: &Axis, top: f64, plot_h: f64, width: f64) {
    let bottom = top + plot_h;
    let _ = write!(
        s,
        "<line x1=\"{LEFT}\" x2=\"{LEFT}\" y1=\"{top}\" y2=\"{bottom}\" stroke=\"#444\"/>"
    );
    for (v, label) in y.ticks_vertical(plot_h) {
        let Some(py) = y.px(v) else { continue };
        let _ = write!(
            s,
            "<line x1=\"{LEFT}\" x2=\"{:.1}\" y1=\"{py:.1}\" y2=\"{py:.1}\" stroke=\"#e4e4e4\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            width - 20.0,
            LEFT - 8.0,
            py + 4.0,
            escape(&label)
        );
    }
    let _ = write!(
        s,
        "<text transform=\"translate(14 {:.1}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
        (top + bottom) / 2.0,
        escape(&fit(&axis_title(axis), (plot_h / GLYPH) as usize))
    );
}

fn axis_title(axis: &Axis) -> String {
    if axis.log {
        format!("{} (log scale)", axis.title)
    } else {
        axis.title.clone()
    }
}

/// A dot plot: one row per item under group headings, value and interval on `axis`.
pub fn dot_plot(frame: &Frame<'_>, axis: &Axis, groups: &[DotGroup]) -> String {
    const ROW: f64 = 17.0;
    const HEAD: f64 = 22.0;
    const LABELS: f64 = 250.0;
    let rows: usize = groups.iter().map(|g| g.rows.len()).sum();
    let plot_top = 30.0;
    let plot_bottom = plot_top + rows as f64 * ROW + groups.len() as f64 * HEAD;
    let height = plot_bottom + 44.0;
    let x = Scale::new(
        groups.iter().flat_map(|g| {
            g.rows
                .iter()
                .flat_map(|r| [Some(r.value), r.low, r.high].into_iter().flatten())
        }),
        axis.log,
        LABELS + 10.0,
        WIDTH - 20.0,
    );
    let mut s = String::new();
    open(&mut s, frame, WIDTH, height);
    x_axis(&mut s, &x, axis, plot_bottom, plot_top);
    let chars = (LABELS / GLYPH) as usize;
    let mut y = plot_top;
    for g in groups {
        y += HEAD;
        let _ = write!(
            s,
            "<text x=\"4\" y=\"{:.1}\" font-weight=\"bold\">{}</text>",
            y - 6.0,
            escape(&fit(&g.name, chars))
        );
        for r in &g.rows {
            let cy = y + ROW / 2.0;
            let colour = if r.marked { COLOURS[1] } else { COLOURS[0] };
            let _ = write!(
                s,
                "<g><title>{}: {}{}</title><text x=\"{LABELS}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
                escape(&r.label),
                short_number(r.value),
                match (r.low, r.high) {
                    (Some(l), Some(h)) => format!(" [{} to {}]", short_number(l), short_number(h)),
                    _ => String::new(),
                },
                cy + 4.0,
                escape(&fit(&r.label, chars))
            );
            if let (Some(l), Some(h)) = (r.low.and_then(|v| x.px(v)), r.high.and_then(|v| x.px(v)))
            {
                let _ = write!(
                    s,
                    "<line x1=\"{l:.1}\" x2=\"{h:.1}\" y1=\"{cy:.1}\" y2=\"{cy:.1}\" stroke=\"{colour}\" stroke-width=\"2\"/>"
                );
            }
            if let Some(px) = x.px(r.value) {
                if r.marked {
                    let _ = write!(
                        s,
                        "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"8\" height=\"8\" fill=\"{colour}\"/>",
                        px - 4.0,
                        cy - 4.0
                    );
                } else {
                    let _ = write!(
                        s,
                        "<circle cx=\"{px:.1}\" cy=\"{cy:.1}\" r=\"4\" fill=\"{colour}\"/>"
                    );
                }
            }
            let _ = write!(s, "</g>");
            y += ROW;
        }
    }
    close(&mut s, frame);
    s
}

/// A full-width line chart: lines (or dots) on `x` and `y`, a legend below with a line per
/// entry.
pub fn line_chart(frame: &Frame<'_>, x_axis_of: &Axis, y_axis_of: &Axis, lines: &[Line]) -> String {
    line_chart_sized(frame, x_axis_of, y_axis_of, lines, FULL)
}

/// A line chart of the given size. On a log axis the data are placed by log10 of their
/// value and the ticks are the decades, labelled with the value (`1e-3`, `1`, `100`).
pub fn line_chart_sized(
    frame: &Frame<'_>,
    x_axis_of: &Axis,
    y_axis_of: &Axis,
    lines: &[Line],
    size: Size,
) -> String {
    let (width, plot_h) = (size.width, size.plot_height);
    let (top, bottom) = (30.0, 30.0 + plot_h);
    let legend_top = bottom + 52.0;
    let height = legend_top + lines.len() as f64 * 16.0 + 6.0;
    let points = || lines.iter().flat_map(|l| l.points.iter());
    let x = Scale::new(points().map(|p| p.0), x_axis_of.log, LEFT, width - 20.0);
    let y = Scale::new(points().map(|p| p.1), y_axis_of.log, bottom, top);
    let mut s = String::new();
    open(&mut s, frame, width, height);
    x_axis(&mut s, &x, x_axis_of, bottom, top);
    y_axis(&mut s, &y, y_axis_of, top, plot_h, width);
    for (i, l) in lines.iter().enumerate() {
        let colour = COLOURS[l.colour.unwrap_or(i) % COLOURS.len()];
        let dash = if l.dashed {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        let px: Vec<(f64, f64)> = l
            .points
            .iter()
            .filter_map(|&(a, b)| Some((x.px(a)?, y.px(b)?)))
            .collect();
        if l.markers {
            for (a, b) in &px {
                let _ = write!(
                    s,
                    "<circle cx=\"{a:.1}\" cy=\"{b:.1}\" r=\"2.5\" fill=\"{colour}\"/>"
                );
            }
        } else {
            let path: Vec<String> = px.iter().map(|(a, b)| format!("{a:.1},{b:.1}")).collect();
            let _ = write!(
                s,
                "<polyline fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.8\"{dash} points=\"{}\"/>",
                path.join(" ")
            );
        }
        let ly = legend_top + i as f64 * 16.0;
        let _ = write!(
            s,
            "<line x1=\"{LEFT}\" x2=\"{:.1}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"{colour}\" stroke-width=\"3\"{dash}/><text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            LEFT + 16.0,
            ly - 4.0,
            ly - 4.0,
            LEFT + 22.0,
            ly,
            escape(&fit(&l.label, ((width - LEFT - 40.0) / GLYPH) as usize))
        );
    }
    close(&mut s, frame);
    s
}

/// A histogram: `observed[k]` as a bar over `[edges[k], edges[k + 1]]`, `expected[k]` as a
/// step line over the bars, a legend below.
pub fn histogram(
    frame: &Frame<'_>,
    x_axis_of: &Axis,
    y_axis_of: &Axis,
    edges: &[f64],
    observed: &[u64],
    expected: &[f64],
    size: Size,
) -> String {
    let (top, bottom) = (30.0, 30.0 + size.plot_height);
    let legend_top = bottom + 52.0;
    let height = legend_top + 2.0 * 16.0 + 6.0;
    let x = Scale::new(edges.iter().copied(), false, LEFT, size.width - 20.0);
    let y = Scale::new(
        observed
            .iter()
            .map(|&c| c as f64)
            .chain(expected.iter().copied())
            .chain([0.0]),
        false,
        bottom,
        top,
    );
    let mut s = String::new();
    open(&mut s, frame, size.width, height);
    x_axis(&mut s, &x, x_axis_of, bottom, top);
    y_axis(&mut s, &y, y_axis_of, top, size.plot_height, size.width);
    let zero = y.px(0.0).unwrap_or(bottom);
    let mut steps = Vec::new();
    for (k, &c) in observed.iter().enumerate() {
        let (Some(a), Some(b), Some(h)) = (x.px(edges[k]), x.px(edges[k + 1]), y.px(c as f64))
        else {
            continue;
        };
        let e = expected.get(k).copied().unwrap_or(f64::NAN);
        let _ = write!(
            s,
            "<rect x=\"{a:.1}\" y=\"{h:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\" fill-opacity=\"0.75\"><title>[{}, {}]: observed {c}, expected {}</title></rect>",
            (b - a - 0.5).max(0.5),
            (zero - h).max(0.0),
            COLOURS[5],
            short_number(edges[k]),
            short_number(edges[k + 1]),
            short_number(e)
        );
        if let Some(py) = y.px(e) {
            steps.push(format!("{a:.1},{py:.1} {b:.1},{py:.1}"));
        }
    }
    let _ = write!(
        s,
        "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"2.5\" points=\"{}\"/>",
        COLOURS[1],
        steps.join(" ")
    );
    for (i, (label, colour)) in [
        ("observed count", COLOURS[5]),
        ("expected count", COLOURS[1]),
    ]
    .into_iter()
    .enumerate()
    {
        let ly = legend_top + i as f64 * 16.0;
        let _ = write!(
            s,
            "<rect x=\"{LEFT}\" y=\"{:.1}\" width=\"14\" height=\"8\" fill=\"{colour}\"/><text x=\"{:.1}\" y=\"{ly:.1}\">{label}</text>",
            ly - 8.0,
            LEFT + 22.0
        );
    }
    close(&mut s, frame);
    s
}

impl Scale {
    /// Ticks of a vertical axis: labels stacked, one per 16 px at most.
    fn ticks_vertical(&self, room: f64) -> Vec<(f64, String)> {
        let all = self.ticks(f64::INFINITY);
        let fit = ((room / 16.0).floor() as usize).max(2);
        let every = all.len().div_ceil(fit).max(1);
        all.into_iter().step_by(every).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_are_decades_and_thin_to_fit() {
        let s = Scale::new([0.002, 300.0].into_iter(), true, 0.0, 600.0);
        let t = s.ticks(600.0);
        assert_eq!(t.first().unwrap().1, "1e-3");
        assert_eq!(t.last().unwrap().1, "1e3");
        let narrow = s.ticks(60.0);
        assert!(narrow.len() < t.len(), "{narrow:?}");
    }

    #[test]
    fn long_labels_are_cut_with_an_ellipsis() {
        assert_eq!(fit("abcdef", 4), "abc\u{2026}");
        assert_eq!(fit("abc", 4), "abc");
    }

    #[test]
    fn a_dot_plot_has_a_row_per_item_and_its_caption() {
        let groups = [DotGroup {
            name: "f32 batch".into(),
            rows: vec![DotRow {
                label: "a".into(),
                value: 2.0,
                low: Some(1.0),
                high: Some(3.0),
                marked: false,
            }],
        }];
        let frame = Frame {
            id: "c",
            title: "t",
            caption: "how to read it",
        };
        let svg = dot_plot(
            &frame,
            &Axis {
                title: "ns".into(),
                log: true,
            },
            &groups,
        );
        assert_eq!(svg.matches("<circle").count(), 1);
        assert!(svg.contains("how to read it") && svg.contains("ns (log scale)"));
    }

    #[test]
    fn a_histogram_has_a_bar_per_bin_the_expected_line_and_its_axes() {
        let frame = Frame {
            id: "h",
            title: "cos theta",
            caption: "bars against the line",
        };
        let axis = |t: &str| Axis {
            title: t.into(),
            log: false,
        };
        let svg = histogram(
            &frame,
            &axis("cos theta"),
            &axis("directions per bin"),
            &[0.5, 0.75, 1.0],
            &[9, 11],
            &[10.0, 10.0],
            PANEL,
        );
        assert_eq!(svg.matches("<title>[").count(), 2, "{svg}");
        assert!(svg.contains("observed 11, expected 10"), "{svg}");
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains("directions per bin") && svg.contains(">cos theta<"));
    }
}
