//! What [`crate::plot::LinePlot`] draws itself, as SVG elements in pixel
//! coordinates, after plotters has drawn the frame: series in distinct colour and
//! dash styles (so identical curves stay visible), marker labels placed in rows
//! so none overlaps another, a legend put in a corner free of data (or, when
//! every corner holds data, in a column right of the plot area; in a panel too
//! narrow for the column, in the free place nearest the corner),
//! and tick labels scaled by a power of ten named in the axis label (never
//! "2510000000.0").

use crate::html::format::esc;
use crate::plot::Legend;

/// Okabe–Ito colours (colour-blind safe), yellow left out: it is invisible on white.
pub const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];
/// Dash patterns cycled with the colours (solid, dashed, dotted, dash-dot).
const DASHES: [&str; 4] = ["", "8 4", "2 3", "9 3 2 3"];

/// Font size (px) of marker labels and legend entries: plotters' 13 pt label
/// style as its SVG writes it (13 / 1.24).
pub const SMALL: f64 = 10.48;
/// Height of one row of marker labels (px).
pub const ROW_H: f64 = 14.0;

/// A series' stroke.
pub struct Style {
    pub color: &'static str,
    pub dash: &'static str,
    pub width: f64,
}

/// Style of series `i`: colour and dash change together, so two series never share
/// both until 28 of them; later series are thinner so an earlier identical one shows.
pub fn style(i: usize) -> Style {
    style_of(i, i)
}

/// Colour `c` of the palette with dash pattern `d` (a panel of small multiples
/// keeps its own colour but draws its one series solid).
pub fn style_of(c: usize, d: usize) -> Style {
    Style {
        color: PALETTE[c % PALETTE.len()],
        dash: DASHES[d % DASHES.len()],
        width: if d == 0 { 2.2 } else { 1.8 },
    }
}

/// Insert `extra` before the closing `</svg>` of plotters' document.
pub fn splice(mut svg: String, extra: &str) -> String {
    if let Some(i) = svg.rfind("</svg>") {
        svg.insert_str(i, extra);
    }
    svg
}

pub fn polyline(out: &mut String, px: &[(f64, f64)], s: &Style) {
    if px.len() < 2 {
        dots(out, px, s);
        return;
    }
    out.push_str("<polyline fill=\"none\" stroke=\"");
    out.push_str(s.color);
    out.push_str(&format!("\" stroke-width=\"{}\"", s.width));
    if !s.dash.is_empty() {
        out.push_str(&format!(" stroke-dasharray=\"{}\"", s.dash));
    }
    out.push_str(" stroke-linejoin=\"round\" points=\"");
    let mut last = (f64::NAN, f64::NAN);
    for p in px {
        // Consecutive points on the same pixel add nothing.
        if *p != last {
            out.push_str(&format!("{},{} ", p.0, p.1));
            last = *p;
        }
    }
    out.push_str("\"/>\n");
}

/// The points of a polyline every `step` px along its segments (its vertices
/// included), for telling where a line runs, not only where its vertices are.
pub fn trace(px: &[(f64, f64)], step: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(px.len());
    for w in px.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = ((b.0 - a.0).hypot(b.1 - a.1) / step).ceil().clamp(1.0, 1e4) as usize;
        for k in 0..n {
            let f = k as f64 / n as f64;
            out.push((a.0 + f * (b.0 - a.0), a.1 + f * (b.1 - a.1)));
        }
    }
    out.extend(px.last());
    out
}

/// Dots of radius 2 px for a cloud (a Poincaré section); a series of a few
/// points (published values beside a curve) gets radius 4, ringed in white, so
/// that each stands out of the grid and of a line it sits on.
pub fn dots(out: &mut String, px: &[(f64, f64)], s: &Style) {
    let few = px.len() <= FEW_DOTS;
    for p in px {
        dot(out, *p, s, few);
    }
}

/// At most this many dots are drawn large (see [`dots`]).
pub const FEW_DOTS: usize = 64;

fn dot(out: &mut String, p: (f64, f64), s: &Style, large: bool) {
    if large {
        out.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"{}\" stroke=\"#FFFFFF\" stroke-width=\"1\"/>\n",
            p.0, p.1, s.color
        ));
    } else {
        out.push_str(&format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"2\" fill=\"{}\"/>\n",
            p.0, p.1, s.color
        ));
    }
}

pub fn vline(out: &mut String, x: f64, y0: f64, y1: f64, color: &str) {
    out.push_str(&format!(
        "<line x1=\"{x}\" y1=\"{y0}\" x2=\"{x}\" y2=\"{y1}\" stroke=\"{color}\" stroke-width=\"1\"/>\n"
    ));
}

/// Text with its top at `y` (plotters' convention, `dy="0.76em"`).
pub fn text(out: &mut String, x: f64, y: f64, s: &str, size: f64, anchor: &str, color: &str) {
    out.push_str(&format!(
        "<text x=\"{x}\" y=\"{y}\" dy=\"0.76em\" text-anchor=\"{anchor}\" font-family=\"sans-serif\" font-size=\"{size}\" fill=\"{color}\">{}</text>\n",
        esc(s)
    ));
}

/// Row of each marker's label so that no two labels in a row overlap: greedy,
/// first row whose last label ends left of this one (markers sorted by x).
/// `plot_w` is the plot area's width in pixels.
pub fn marker_rows(markers: &[(f64, String)], x0: f64, x1: f64, plot_w: f64) -> Vec<usize> {
    let mut order: Vec<usize> = (0..markers.len()).collect();
    order.sort_by(|&a, &b| markers[a].0.total_cmp(&markers[b].0));
    let mut ends: Vec<f64> = Vec::new();
    let mut rows = vec![0; markers.len()];
    let span = (x1 - x0).abs().max(f64::MIN_POSITIVE);
    for k in order {
        let (x, label) = &markers[k];
        if label.is_empty() {
            continue;
        }
        let px = (x - x0) / span * plot_w;
        let w = crate::textbox::text_width(label, SMALL) + 3.0;
        let row = match ends.iter().position(|e| *e + 4.0 < px) {
            Some(r) => r,
            None => {
                ends.push(f64::NEG_INFINITY);
                ends.len() - 1
            }
        };
        ends[row] = px + w;
        rows[k] = row;
    }
    if ends.is_empty() {
        Vec::new()
    } else {
        rows
    }
}

/// Raise the top of the y range by `frac` of the plot height, for the label band.
pub fn extend_top(y0: f64, y1: f64, frac: f64, log: bool) -> (f64, f64) {
    if frac <= 0.0 {
        return (y0, y1);
    }
    let f = frac.min(0.6) / (1.0 - frac.min(0.6));
    if log {
        (y0, y1 * (y1 / y0).powf(f))
    } else {
        (y0, y1 + (y1 - y0) * f)
    }
}

use crate::html::format::superscript;

/// The power of ten (a multiple of 3) the ticks of `[lo, hi]` are divided by, and
/// the axis label with it: "stiffness (N/m)" → "stiffness (10⁹ N/m)".
pub fn axis_scale(lo: f64, hi: f64, label: &str) -> (i32, String) {
    let m = lo.abs().max(hi.abs());
    if !(m.is_finite() && m > 0.0) {
        return (0, label.to_string());
    }
    let e = m.log10().floor() as i32;
    if (-2..4).contains(&e) {
        return (0, label.to_string());
    }
    let e3 = 3 * e.div_euclid(3);
    let p = format!("10{}", superscript(e3));
    let l = match (label.rfind('('), label.ends_with(')')) {
        (Some(i), true) => format!("{}({} {}", &label[..i], p, &label[i + 1..]),
        _ => format!("{label} (× {p})"),
    };
    (e3, l)
}

/// Tick labels of `[lo, hi]` divided by 10^`e`, with as many decimals as the tick
/// step needs.
pub fn tick_formatter(lo: f64, hi: f64, e: i32) -> impl Fn(&f64) -> String {
    let scale = 10f64.powi(e);
    let step = ((hi - lo).abs() / scale / 10.0).max(f64::MIN_POSITIVE);
    let decimals = (-(step.log10().floor())).clamp(0.0, 8.0) as usize;
    move |v: &f64| {
        let x = v / scale;
        let s = format!("{x:.decimals$}");
        if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
            s[1..].to_string()
        } else {
            s
        }
    }
}

/// A log-axis tick: powers of ten as 10ⁿ, others to 2 significant digits; with
/// fewer than 150 px per decade only 1, 2 and 5 × 10ⁿ are labelled, under 60 px
/// only the decades (plotters puts a tick at every 1…9 × 10ⁿ).
pub fn log_tick(v: f64, px_per_decade: f64) -> String {
    let e = v.log10();
    let m = v / 10f64.powf(e.floor());
    let near = |k: f64| (m - k).abs() < 1e-6 * k;
    let decade = (e - e.round()).abs() < 1e-9;
    let shown =
        decade || (px_per_decade >= 150.0) || (px_per_decade >= 60.0 && (near(2.0) || near(5.0)));
    if !shown {
        return String::new();
    }
    if decade && !(-2..=3).contains(&(e.round() as i32)) {
        format!("10{}", superscript(e.round() as i32))
    } else {
        crate::html::format::sig(v, 2)
    }
}

/// Width and height (px) of the legend box of `entries`.
pub fn legend_size(entries: &[(Style, &str, bool)]) -> (f64, f64) {
    let tw = entries
        .iter()
        .map(|(_, s, _)| crate::textbox::text_width(s, SMALL))
        .fold(0.0, f64::max);
    (
        LEGEND_PAD * 3.0 + LEGEND_SAMPLE + tw,
        LEGEND_PAD * 2.0 + entries.len() as f64 * (ROW_H + 1.0),
    )
}

const LEGEND_PAD: f64 = 5.0;
const LEGEND_SAMPLE: f64 = 26.0;

/// Data pixels of a plot area binned into cells of `CELL` (2) px, with a
/// summed-area table, so the data under any box is counted in O(1) and a legend
/// can be tried at every position of a small panel.
pub struct Occupancy {
    left: f64,
    top: f64,
    nx: usize,
    ny: usize,
    /// `sum[j * (nx + 1) + i]`: occupied cells with column < i and row < j.
    sum: Vec<u32>,
}

/// Cell size (px) of [`Occupancy`]: finer than a legend entry row (14 px), and
/// a line traced at 2 px marks every cell it runs through.
const CELL: f64 = 2.0;

impl Occupancy {
    /// The cells of `area` (left, top, right, bottom) holding any of `points`.
    pub fn new((l, t, r, b): (f64, f64, f64, f64), points: &[(f64, f64)]) -> Self {
        let nx = ((r - l) / CELL).ceil().clamp(1.0, 1e4) as usize;
        let ny = ((b - t) / CELL).ceil().clamp(1.0, 1e4) as usize;
        let mut cells = vec![0u32; nx * ny];
        for &(x, y) in points {
            let (i, j) = (((x - l) / CELL).floor(), ((y - t) / CELL).floor());
            if i >= 0.0 && j >= 0.0 && (i as usize) < nx && (j as usize) < ny {
                cells[j as usize * nx + i as usize] = 1;
            }
        }
        let mut sum = vec![0u32; (nx + 1) * (ny + 1)];
        for j in 0..ny {
            let mut row = 0;
            for i in 0..nx {
                row += cells[j * nx + i];
                sum[(j + 1) * (nx + 1) + i + 1] = sum[j * (nx + 1) + i + 1] + row;
            }
        }
        Occupancy {
            left: l,
            top: t,
            nx,
            ny,
            sum,
        }
    }

    /// Occupied cells touched by the box with top-left `(x, y)` and size `(w, h)`.
    pub fn count(&self, (x, y): (f64, f64), (w, h): (f64, f64)) -> usize {
        let idx = |v: f64, n: usize| (v / CELL).clamp(0.0, n as f64);
        let (i0, i1) = (
            idx(x - self.left, self.nx).floor() as usize,
            idx(x + w - self.left, self.nx).ceil() as usize,
        );
        let (j0, j1) = (
            idx(y - self.top, self.ny).floor() as usize,
            idx(y + h - self.top, self.ny).ceil() as usize,
        );
        let s = |i: usize, j: usize| self.sum[j * (self.nx + 1) + i] as i64;
        (s(i1, j1) - s(i0, j1) - s(i1, j0) + s(i0, j0)).max(0) as usize
    }
}

/// Clear space (px) kept between a legend placed by the scan and the data: a
/// box touching a line reads as covering it.
const CLEARANCE: f64 = 4.0;

/// Top-left corner of the legend box of size `(w, h)` in the corner of `area`
/// (left, top, right, bottom) with the fewest of the `occupied` data pixels under
/// it, the requested corner first; and how many data cells it covers there (0: a
/// free corner). With `scan` (a panel too narrow for a legend column) and every
/// corner covered, the box is tried at every 4 px of the area and goes to the
/// free place nearest the requested corner (the gap between two curves), or,
/// with none free, to the place covering least.
pub fn legend_place(
    (w, h): (f64, f64),
    area: (f64, f64, f64, f64),
    wanted: Legend,
    occupied: &[(f64, f64)],
    scan: bool,
) -> ((f64, f64), usize) {
    let (l, t, r, b) = area;
    let corner = |c: Legend| -> (f64, f64) {
        match c {
            Legend::UpperRight | Legend::Outside => (r - w - 8.0, t + 8.0),
            Legend::UpperLeft => (l + 8.0, t + 8.0),
            Legend::LowerRight => (r - w - 8.0, b - h - 8.0),
            Legend::LowerLeft => (l + 8.0, b - h - 8.0),
            Legend::MiddleRight => (r - w - 8.0, 0.5 * (t + b - h)),
        }
    };
    let occ = Occupancy::new(area, occupied);
    let covered = |p: (f64, f64)| occ.count(p, (w, h));
    let mut best = corner(wanted);
    let mut least = covered(best);
    for c in [
        Legend::UpperRight,
        Legend::UpperLeft,
        Legend::LowerRight,
        Legend::LowerLeft,
        Legend::MiddleRight,
    ] {
        let p = corner(c);
        let n = covered(p);
        if n < least {
            (best, least) = (p, n);
        }
    }
    if least == 0 || !scan {
        return (best, least);
    }
    let home = corner(wanted);
    let c = CLEARANCE;
    let mut key = (usize::MAX, f64::INFINITY);
    let mut y = t + 8.0;
    while y + h + 8.0 <= b {
        let mut x = l + 8.0;
        while x + w + 8.0 <= r {
            let n = occ.count((x - c, y - c), (w + 2.0 * c, h + 2.0 * c));
            let d = (x - home.0).hypot(y - home.1);
            if n < key.0 || (n == key.0 && d < key.1) {
                key = (n, d);
                best = (x, y);
            }
            x += 4.0;
        }
        y += 4.0;
    }
    (best, covered(best))
}

/// The legend box with its top-left corner at `(x, y)`; an entry whose series is
/// drawn as dots (`true`) shows a dot, not a line.
pub fn legend_box(out: &mut String, entries: &[(Style, &str, bool)], (x, y): (f64, f64)) {
    let (w, h) = legend_size(entries);
    let (pad, sample) = (LEGEND_PAD, LEGEND_SAMPLE);
    out.push_str(&format!(
        "<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\" fill-opacity=\"0.88\" stroke=\"#000000\" stroke-width=\"1\"/>\n"
    ));
    for (k, (s, name, is_dots)) in entries.iter().enumerate() {
        let yy = y + pad + k as f64 * (ROW_H + 1.0);
        let ym = yy + 0.5 * ROW_H;
        if *is_dots {
            dot(out, (x + pad + 0.5 * sample, ym), s, true);
        } else {
            polyline(out, &[(x + pad, ym), (x + pad + sample, ym)], s);
        }
        text(
            out,
            x + 2.0 * pad + sample,
            yy + 1.5,
            name,
            SMALL,
            "start",
            "#000000",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_scale_names_the_power_of_ten() {
        let (e, l) = axis_scale(2.43e9, 2.51e9, "mesh stiffness (N/m)");
        assert_eq!(e, 9);
        assert_eq!(l, "mesh stiffness (10⁹ N/m)");
        let f = tick_formatter(2.43e9, 2.51e9, e);
        assert_eq!(f(&2.51e9), "2.510");
        assert_eq!(axis_scale(0.0, 48.0, "f (Hz)").0, 0);
        let (e, l) = axis_scale(0.0, 2e-5, "x (m)");
        assert_eq!((e, l.as_str()), (-6, "x (10⁻⁶ m)"));
        assert_eq!(tick_formatter(-1.0, 1.0, 0)(&-0.0), "0.0");
    }

    #[test]
    fn marker_labels_that_would_touch_go_to_new_rows() {
        let m: Vec<(f64, String)> = (1..=8)
            .map(|k| (48.0 * k as f64, format!("{k} f_m = {} Hz", 48 * k)))
            .collect();
        // 48 px between markers, labels ~70 px wide: they must stagger.
        let rows = marker_rows(&m, 0.0, 400.0, 400.0);
        assert!(rows.iter().any(|r| *r > 0), "{rows:?}");
        // Labels in one row never overlap.
        for a in 0..m.len() {
            for b in a + 1..m.len() {
                if rows[a] == rows[b] {
                    let (pa, pb) = (m[a].0, m[b].0);
                    let wa = crate::textbox::text_width(&m[a].1, SMALL);
                    assert!(pa + wa < pb || pb + crate::textbox::text_width(&m[b].1, SMALL) < pa);
                }
            }
        }
        let far: Vec<(f64, String)> = vec![(0.0, "a".into()), (300.0, "b".into())];
        assert_eq!(marker_rows(&far, 0.0, 400.0, 800.0), vec![0, 0]);
    }
}
