//! SVG plots with plotters and a bundled font (DejaVu Sans, `assets/`), so plots
//! look the same on every machine and need no system fonts.
//!
//! Two kinds cover every result of herringbone: [`LinePlot`] (time histories,
//! spectra, phase planes, Poincaré sections, study curves, outlines of teeth with
//! [`LinePlot::equal_aspect`]) and [`Heatmap`] (contact patterns, fields over two
//! coordinates). Both build an SVG string in memory and write it atomically.
//! Series are decimated to the plot's pixels ([`crate::decimate`]: M4 per pixel
//! column for x-monotone lines), so a 10⁶-sample history draws ≤ 4 points per
//! pixel column; the CSV files keep every sample.

use herringbone_core::{Error, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

pub static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

fn ensure_font() {
    REGISTER.call_once(|| {
        // The bundled font is valid; failure would only mean plots without text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Where the legend box sits inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// Upper right corner (the default).
    #[default]
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
    /// Middle of the right edge.
    MiddleRight,
    /// In a column right of the plot area, off every data point. A plot whose
    /// corners all hold data puts its legend there by itself.
    Outside,
}

/// Where [`LinePlot::draw_on`] puts the legend.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Spot {
    /// In the column right of the plot area.
    Column,
    /// In the corner covering least data (the caller moves it to the column
    /// when that corner covers data).
    Corner,
    /// In the plot area where it covers least data: a panel too narrow for a
    /// column.
    Anywhere,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Line,
    Points,
}

#[derive(Debug, Clone)]
struct Series {
    name: String,
    x: Vec<f64>,
    y: Vec<f64>,
    kind: Kind,
}

/// A 2-D plot of one or more series.
#[derive(Debug, Clone)]
pub struct LinePlot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    markers: Vec<(f64, String)>,
    log_y: bool,
    equal_aspect: bool,
    legend: Legend,
    width: u32,
    height: u32,
    style_offset: usize,
    full_resolution: bool,
    legend_only: bool,
}

fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::io("<svg>", format!("plotting failed: {e}"))
}

/// Finite (x, y) pairs of a series (and y > 0 on a log axis).
fn finite_points<'a>(
    x: &'a [f64],
    y: &'a [f64],
    log_y: bool,
) -> impl Iterator<Item = (f64, f64)> + 'a {
    x.iter()
        .zip(y)
        .map(|(a, b)| (*a, *b))
        .filter(move |(a, b)| a.is_finite() && b.is_finite() && (!log_y || *b > 0.0))
}

/// Pad a range so that a constant series still has a visible axis.
fn padded(lo: f64, hi: f64, frac: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi > lo {
        let d = (hi - lo) * frac;
        (lo - d, hi + d)
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.05 };
        (lo - d, hi + d)
    }
}

impl LinePlot {
    /// A plot with a title and axis labels (labels carry units: `time (s)`).
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        LinePlot {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            series: Vec::new(),
            markers: Vec::new(),
            log_y: false,
            equal_aspect: false,
            legend: Legend::default(),
            width: 900,
            height: 560,
            style_offset: 0,
            full_resolution: false,
            legend_only: false,
        }
    }

    /// Add a series drawn as a line.
    pub fn line(&mut self, name: &str, x: &[f64], y: &[f64]) -> &mut Self {
        self.push(name, x, y, Kind::Line)
    }

    /// Add a series drawn as points (Poincaré sections, bifurcation diagrams).
    pub fn points(&mut self, name: &str, x: &[f64], y: &[f64]) -> &mut Self {
        self.push(name, x, y, Kind::Points)
    }

    fn push(&mut self, name: &str, x: &[f64], y: &[f64], kind: Kind) -> &mut Self {
        let n = x.len().min(y.len());
        self.series.push(Series {
            name: name.to_string(),
            x: x[..n].to_vec(),
            y: y[..n].to_vec(),
            kind,
        });
        self
    }

    /// A labelled vertical line at `x` (mesh-frequency harmonics, stage ends).
    pub fn marker_x(&mut self, x: f64, label: &str) -> &mut Self {
        if x.is_finite() {
            self.markers.push((x, label.to_string()));
        }
        self
    }

    /// Replace the title.
    pub fn set_title(&mut self, title: &str) -> &mut Self {
        self.title = title.to_string();
        self
    }

    /// Start the series styles at `k` (a panel of a [`Grid`] keeps its own colour).
    pub fn series_style_offset(&mut self, k: usize) -> &mut Self {
        self.style_offset = k;
        self
    }

    /// Logarithmic y axis (non-positive values are left out).
    pub fn log_y(&mut self) -> &mut Self {
        self.log_y = true;
        self
    }

    /// Draw every sample instead of decimating to the screen's pixels
    /// ([`crate::decimate`]); the SVG then grows with the data (for a vector
    /// figure that will be zoomed, and to check the decimation against).
    pub fn full_resolution(&mut self) -> &mut Self {
        self.full_resolution = true;
        self
    }

    /// Draw only the title and the legend of the series, no axes, ticks or
    /// frame: the key panel of a [`Grid`] whose panels share one set of styles
    /// (the series may be empty).
    pub fn legend_only(&mut self) -> &mut Self {
        self.legend_only = true;
        self
    }

    /// Same scale on both axes (tooth outlines, mode shapes).
    pub fn equal_aspect(&mut self) -> &mut Self {
        self.equal_aspect = true;
        self
    }

    /// Where the legend goes (default upper right), to keep it off the data.
    pub fn legend_at(&mut self, legend: Legend) -> &mut Self {
        self.legend = legend;
        self
    }

    /// Size in pixels (default 900 × 560).
    pub fn size(&mut self, width: u32, height: u32) -> &mut Self {
        self.width = width.max(200);
        self.height = height.max(150);
        self
    }

    /// `legend_w`: pixels taken from the width by a legend column.
    fn ranges(&self, legend_w: f64) -> ((f64, f64), (f64, f64)) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for s in &self.series {
            for (x, y) in finite_points(&s.x, &s.y, self.log_y) {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        for (x, _) in &self.markers {
            x0 = x0.min(*x);
            x1 = x1.max(*x);
        }
        if self.log_y {
            if !(y0.is_finite() && y1.is_finite()) {
                return (padded(x0, x1, 0.0), (1e-3, 1.0));
            }
            let (a, b) = (
                y0.log10().floor(),
                y1.log10().ceil().max(y0.log10().floor() + 1.0),
            );
            return (padded(x0, x1, 0.0), (10f64.powf(a), 10f64.powf(b)));
        }
        let mut xr = padded(x0, x1, 0.0);
        let mut yr = padded(y0, y1, 0.05);
        if self.equal_aspect {
            // Plot area is about (w − 110) × (h − 110) pixels; widen the tighter range.
            let (pw, ph) = (
                self.width as f64 - 110.0 - legend_w,
                self.height as f64 - 110.0,
            );
            let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
            let scale = (dx / pw).max(dy / ph);
            let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
            xr = (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw);
            yr = (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph);
        }
        (xr, yr)
    }

    /// The plot as an SVG document; the legend goes outside the plot area when
    /// every corner holds data (or when asked to, [`Legend::Outside`]).
    pub fn to_svg(&self) -> Result<String> {
        let outside = self.legend == Legend::Outside;
        let (svg, covers) = self.render((self.width, self.height), outside)?;
        if covers && self.legend_column_fits(self.width) {
            return Ok(self.render((self.width, self.height), true)?.0);
        }
        Ok(svg)
    }

    /// The plot drawn alone on `size` pixels, and whether its legend (inside, in
    /// its best corner) covers data.
    fn render(&self, size: (u32, u32), outside: bool) -> Result<(String, bool)> {
        ensure_font();
        let mut buf = String::new();
        let mut extra = String::new();
        let covers;
        {
            let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            covers = self.draw_on(&root, &mut extra, outside)?;
            root.present().map_err(plot_err)?;
        }
        Ok((crate::plot_draw::splice(buf, &extra), covers))
    }

    /// Whether this plot, drawn on `size` pixels, needs its legend outside.
    fn legend_goes_outside(&self, size: (u32, u32)) -> Result<bool> {
        if self.legend_only {
            return Ok(false);
        }
        Ok(self.legend == Legend::Outside
            || (self.legend_column_fits(size.0) && self.render(size, false)?.1))
    }

    /// Width (px) of the legend column (box and gaps).
    fn legend_column_w(&self) -> f64 {
        crate::plot_draw::legend_size(&self.named()).0 + 16.0
    }

    /// The plot area beside a legend column must keep 450 px: plotters puts about
    /// ten x tick labels of up to ~40 px each (in a 450-px panel of small
    /// multiples a column crowded them into each other), so a narrower plot keeps
    /// its legend inside. 110 px: the y label area and margins.
    fn legend_column_fits(&self, width: u32) -> bool {
        width as f64 - 110.0 - self.legend_column_w() >= 450.0
    }

    /// Legend entries: style, name, drawn as dots.
    fn named(&self) -> Vec<(crate::plot_draw::Style, &str, bool)> {
        self.series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.name.is_empty())
            .map(|(i, s)| {
                (
                    crate::plot_draw::style_of(i + self.style_offset, i),
                    s.name.as_str(),
                    s.kind == Kind::Points,
                )
            })
            .collect()
    }

    /// Draw the plot on `area`; the series, markers and legend go into `extra` as
    /// SVG elements in the backend's pixel coordinates (plotters draws the frame,
    /// ticks and captions). With `outside` the plot area gives up a column on the
    /// right for the legend. Returns whether an inside legend covers data.
    fn draw_on<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, plotters::coord::Shift>,
        extra: &mut String,
        outside: bool,
    ) -> Result<bool> {
        use crate::plot_draw as d;
        let named = self.named();
        let (w, h) = area.dim_in_pixel();
        if self.legend_only {
            let area = area
                .margin(12, 12, 12, 12)
                .titled(&self.title, ("sans-serif", if h < 400 { 16 } else { 20 }))
                .map_err(plot_err)?;
            let (x, y) = area.get_base_pixel();
            // Left edge where the other panels' plot areas begin (past the y labels).
            d::legend_box(extra, &named, (x as f64 + 66.0, y as f64 + 8.0));
            return Ok(false);
        }
        let spot = match (outside, self.legend_column_fits(w)) {
            (true, _) => Spot::Column,
            (false, true) => Spot::Corner,
            // No column to fall back on: anywhere free of data will do.
            (false, false) => Spot::Anywhere,
        };
        // The column: the box, a gap of 12 px to the plot area and 4 px to the edge.
        let legend_w = if outside && !named.is_empty() {
            self.legend_column_w().min(0.5 * w as f64).round()
        } else {
            0.0
        };
        let (area, _) = area.split_horizontally(w - legend_w as u32);
        let area = &area;
        let w = w - legend_w as u32;
        let ((x0, x1), (y0, y1)) = self.ranges(legend_w);
        // Plot area height: the area less caption (~30), margins and x labels.
        let plot_h = (h as f64 - 30.0 - 24.0 - 44.0).max(50.0);
        let rows = d::marker_rows(&self.markers, x0, x1, w as f64 - 110.0);
        let band = if rows.is_empty() {
            0.0
        } else {
            (rows.iter().max().copied().unwrap_or(0) + 1) as f64 * d::ROW_H + 6.0
        };
        let (y0, y1) = d::extend_top(y0, y1, band / plot_h, self.log_y);
        let (xs, xl) = d::axis_scale(x0, x1, &self.x_label);
        let (ys, yl) = if self.log_y {
            (0, self.y_label.clone())
        } else {
            d::axis_scale(y0, y1, &self.y_label)
        };
        let xfmt = d::tick_formatter(x0, x1, xs);
        let yfmt = d::tick_formatter(y0, y1, ys);
        let mut builder = ChartBuilder::on(area);
        builder
            .caption(&self.title, ("sans-serif", if h < 400 { 16 } else { 20 }))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(78);
        let tick_style = ("sans-serif", 13);
        let covers = if self.log_y {
            let decades = (y1 / y0).log10().max(1e-9);
            let px_per_decade = plot_h / decades;
            let chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(plot_err)?;
            let mut chart = chart;
            chart
                .configure_mesh()
                .x_desc(&xl)
                .y_desc(&yl)
                .x_label_formatter(&xfmt)
                .y_label_formatter(&|v: &f64| d::log_tick(*v, px_per_decade))
                .label_style(tick_style)
                .draw()
                .map_err(plot_err)?;
            self.emit(
                extra,
                &|p| chart.backend_coord(&p),
                (x0, x1),
                (y0, y1),
                &rows,
                spot,
            )
        } else {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc(&xl)
                .y_desc(&yl)
                .x_label_formatter(&xfmt)
                .y_label_formatter(&yfmt)
                .label_style(tick_style)
                .draw()
                .map_err(plot_err)?;
            self.emit(
                extra,
                &|p| chart.backend_coord(&p),
                (x0, x1),
                (y0, y1),
                &rows,
                spot,
            )
        };
        Ok(covers)
    }

    /// Series, markers and legend as SVG elements, through `to_px`; whether the
    /// legend (inside) covers data.
    fn emit(
        &self,
        extra: &mut String,
        to_px: &dyn Fn((f64, f64)) -> (i32, i32),
        (x0, x1): (f64, f64),
        (y0, y1): (f64, f64),
        rows: &[usize],
        spot: Spot,
    ) -> bool {
        use crate::plot_draw as d;
        let (left, top) = to_px((x0, y1));
        let (right, bottom) = to_px((x1, y0));
        let mut occupied: Vec<(f64, f64)> = Vec::new();
        for (i, s) in self.series.iter().enumerate() {
            let style = d::style_of(i + self.style_offset, i);
            let all: Vec<(i32, i32)> = finite_points(&s.x, &s.y, self.log_y).map(to_px).collect();
            let kept = match (self.full_resolution, s.kind) {
                (true, _) => all,
                (false, Kind::Line) => crate::decimate::line(&all),
                (false, Kind::Points) => crate::decimate::dots(&all),
            };
            let px: Vec<(f64, f64)> = kept.iter().map(|&(a, b)| (a as f64, b as f64)).collect();
            match s.kind {
                Kind::Line => d::polyline(extra, &px, &style),
                Kind::Points => d::dots(extra, &px, &style),
            }
            // The legend keeps off the data: a line counts along its segments (a
            // mode shape of 14 stations crosses a box between its vertices), at
            // the occupancy's cell size so a flat line leaves no gap.
            match s.kind {
                Kind::Line => occupied.extend(d::trace(&px, 2.0)),
                Kind::Points => occupied.extend(px),
            }
        }
        let grey = "#787878";
        for (k, (x, label)) in self.markers.iter().enumerate() {
            let (mx, _) = to_px((*x, y0));
            d::vline(extra, mx as f64, top as f64, bottom as f64, grey);
            if !label.is_empty() {
                let row = rows.get(k).copied().unwrap_or(0);
                d::text(
                    extra,
                    mx as f64 + 3.0,
                    top as f64 + 3.0 + row as f64 * d::ROW_H,
                    label,
                    d::SMALL,
                    "start",
                    grey,
                );
            }
        }
        let named = self.named();
        if named.is_empty() {
            return false;
        }
        if spot == Spot::Column {
            d::legend_box(extra, &named, (right as f64 + 12.0, top as f64));
            return false;
        }
        let band = if rows.is_empty() {
            0.0
        } else {
            (rows.iter().max().copied().unwrap_or(0) + 1) as f64 * d::ROW_H + 6.0
        };
        let (at, covered) = d::legend_place(
            d::legend_size(&named),
            (left as f64, top as f64 + band, right as f64, bottom as f64),
            self.legend,
            &occupied,
            spot == Spot::Anywhere,
        );
        d::legend_box(extra, &named, at);
        covered > 0
    }

    /// Write the SVG atomically to `path`.
    pub fn write_svg(&self, path: &Path) -> Result<()> {
        let svg = self.to_svg()?;
        crate::write_atomic(path, svg.as_bytes())
    }
}

/// Small multiples: panels of [`LinePlot`]s in a grid under one title, for series
/// that would coincide on one axis (four equal bearing forces, the halves' force
/// components).
#[derive(Debug, Clone)]
pub struct Grid {
    title: String,
    cols: usize,
    panels: Vec<LinePlot>,
    panel_w: u32,
    panel_h: u32,
}

impl Grid {
    /// A grid of `cols` columns (at least 1).
    pub fn new(title: &str, cols: usize) -> Self {
        Grid {
            title: title.to_string(),
            cols: cols.max(1),
            panels: Vec::new(),
            panel_w: 450,
            panel_h: 300,
        }
    }

    /// Add a panel (its own title, axes and series).
    pub fn panel(&mut self, p: LinePlot) -> &mut Self {
        self.panels.push(p);
        self
    }

    /// The grid as one SVG document.
    pub fn to_svg(&self) -> Result<String> {
        ensure_font();
        let n = self.panels.len().max(1);
        let cols = self.cols.min(n);
        let rows = n.div_ceil(cols);
        let (w, h) = (self.panel_w * cols as u32, 40 + self.panel_h * rows as u32);
        let mut buf = String::new();
        let mut extra = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let root = root
                .titled(&self.title, ("sans-serif", 22))
                .map_err(plot_err)?;
            let areas = root.split_evenly((rows, cols));
            for (p, a) in self.panels.iter().zip(areas.iter()) {
                let outside = p.legend_goes_outside(a.dim_in_pixel())?;
                p.draw_on(a, &mut extra, outside)?;
            }
            root.present().map_err(plot_err)?;
        }
        Ok(crate::plot_draw::splice(buf, &extra))
    }

    /// Write the SVG atomically to `path`.
    pub fn write_svg(&self, path: &Path) -> Result<()> {
        let svg = self.to_svg()?;
        crate::write_atomic(path, svg.as_bytes())
    }
}

/// A scalar field over a regular grid, drawn as coloured cells with a colour bar.
#[derive(Debug, Clone)]
pub struct Heatmap {
    title: String,
    x_label: String,
    y_label: String,
    nx: usize,
    ny: usize,
    x_range: (f64, f64),
    y_range: (f64, f64),
    /// Row-major values: `values[j * nx + i]` at cell (i, j), j along y.
    values: Vec<f64>,
    value_label: String,
}

/// Viridis-like colour map on [0, 1].
fn colormap(t: f64) -> RGBColor {
    const STOPS: [(f64, (f64, f64, f64)); 5] = [
        (0.0, (68.0, 1.0, 84.0)),
        (0.25, (59.0, 82.0, 139.0)),
        (0.5, (33.0, 145.0, 140.0)),
        (0.75, (94.0, 201.0, 98.0)),
        (1.0, (253.0, 231.0, 37.0)),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    for w in STOPS.windows(2) {
        let ((t0, c0), (t1, c1)) = (w[0], w[1]);
        if t <= t1 {
            let s = (t - t0) / (t1 - t0);
            let mix = |a: f64, b: f64| (a + s * (b - a)).round() as u8;
            return RGBColor(mix(c0.0, c1.0), mix(c0.1, c1.1), mix(c0.2, c1.2));
        }
    }
    RGBColor(253, 231, 37)
}

impl Heatmap {
    /// A heatmap of `values` (row-major, `nx` cells along x, `ny` along y) over the
    /// given coordinate ranges.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        title: &str,
        x_label: &str,
        y_label: &str,
        nx: usize,
        ny: usize,
        x_range: (f64, f64),
        y_range: (f64, f64),
        values: Vec<f64>,
    ) -> Self {
        Heatmap {
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            nx,
            ny,
            x_range,
            y_range,
            values,
            value_label: String::new(),
        }
    }

    /// Label of the colour bar (the value and its unit).
    pub fn value_label(mut self, label: &str) -> Self {
        self.value_label = label.to_string();
        self
    }

    /// The heatmap as an SVG document.
    pub fn to_svg(&self) -> Result<String> {
        ensure_font();
        if self.nx == 0 || self.ny == 0 || self.values.len() != self.nx * self.ny {
            return Err(plot_err("heatmap values do not match nx × ny"));
        }
        let (vmin, vmax) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (vmin, vmax) = if vmin.is_finite() && vmax > vmin {
            (vmin, vmax)
        } else {
            (vmin.min(0.0), vmin.max(0.0) + 1.0)
        };
        let (x0, x1) = padded(self.x_range.0, self.x_range.1, 0.0);
        let (y0, y1) = padded(self.y_range.0, self.y_range.1, 0.0);
        let mut buf = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, (900, 560)).into_drawing_area();
            root.fill(&WHITE).map_err(plot_err)?;
            let (main, bar) = root.split_horizontally(790);
            let mut chart = ChartBuilder::on(&main)
                .caption(&self.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(72)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(plot_err)?;
            let (dx, dy) = ((x1 - x0) / self.nx as f64, (y1 - y0) / self.ny as f64);
            let cells = (0..self.ny).flat_map(|j| (0..self.nx).map(move |i| (i, j)));
            chart
                .draw_series(cells.map(|(i, j)| {
                    let v = self.values[j * self.nx + i];
                    let c = colormap((v - vmin) / (vmax - vmin));
                    let (xa, ya) = (x0 + i as f64 * dx, y0 + j as f64 * dy);
                    Rectangle::new([(xa, ya), (xa + dx, ya + dy)], c.filled())
                }))
                .map_err(plot_err)?;
            let mut cb = ChartBuilder::on(&bar)
                .margin_top(44)
                .margin_bottom(56)
                .margin_right(8)
                .y_label_area_size(60)
                .caption(&self.value_label, ("sans-serif", 12))
                .build_cartesian_2d(0.0..1.0, vmin..vmax)
                .map_err(plot_err)?;
            cb.configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(plot_err)?;
            let steps = 64;
            cb.draw_series((0..steps).map(|k| {
                let a = vmin + (vmax - vmin) * k as f64 / steps as f64;
                let b = vmin + (vmax - vmin) * (k + 1) as f64 / steps as f64;
                Rectangle::new(
                    [(0.0, a), (1.0, b)],
                    colormap(k as f64 / (steps - 1) as f64).filled(),
                )
            }))
            .map_err(plot_err)?;
            root.present().map_err(plot_err)?;
        }
        Ok(buf)
    }

    /// Write the SVG atomically to `path`.
    pub fn write_svg(&self, path: &Path) -> Result<()> {
        let svg = self.to_svg()?;
        crate::write_atomic(path, svg.as_bytes())
    }
}

#[cfg(test)]
#[path = "plot_tests.rs"]
mod tests;
