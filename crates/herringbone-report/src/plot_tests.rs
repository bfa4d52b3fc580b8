//! Tests of [`crate::plot`]: the legend placement, dots, text overlaps.

use super::*;

#[test]
fn a_few_published_points_are_large_dots_with_a_dot_in_the_legend() {
    let x: Vec<f64> = (0..50).map(|i| 2.7 + i as f64 * 0.01).collect();
    let y: Vec<f64> = x.iter().map(|t| 12.0 - t).collect();
    let mut p = LinePlot::new("impact force", "ε (-)", "F (kN)");
    p.line("ours", &x, &y)
        .points("paper", &[2.72, 2.91, 3.3], &[9.2, 8.6, 6.5]);
    let svg = p.to_svg().unwrap();
    // Three data dots and the legend's dot, each r = 4 (r = 2 was 4 px across).
    assert_eq!(svg.matches("r=\"4\"").count(), 4, "{svg}");
    assert!(!svg.contains("r=\"2\""), "{svg}");
}

#[test]
fn the_legend_keeps_off_a_line_that_crosses_a_corner_between_its_vertices() {
    // One segment from the lower left to the upper right corner: no vertex
    // lies inside the upper-right legend box, but the line runs through it.
    let mut p = LinePlot::new("diagonal", "x (-)", "y (-)");
    p.line("diagonal", &[0.0, 1.0], &[0.0, 1.0]);
    let svg = p.to_svg().unwrap();
    let rect = svg
        .lines()
        .find(|l| l.contains("fill-opacity=\"0.88\""))
        .expect("a legend box");
    let attr = |name: &str| -> f64 {
        let v = rect.split(&format!(" {name}=\"")).nth(1).unwrap();
        v.split('"').next().unwrap().parse().unwrap()
    };
    let (x, y) = (attr("x"), attr("y"));
    // Upper left or lower right: off the diagonal.
    let upper_right = x > 450.0 && y < 280.0;
    let lower_left = x < 450.0 && y > 280.0;
    assert!(
        !upper_right && !lower_left,
        "legend at ({x}, {y}) on the line"
    );
}

/// No point of any series, traced along its segments in 1-px steps (not only
/// at the vertices), lies under the legend box.
fn assert_no_data_under_legend(svg: &str) {
    let ((bx, by, bw, bh), lines) = legend_and_data(svg);
    for pts in &lines {
        for q in crate::plot_draw::trace(pts, 1.0) {
            let hit = q.0 >= bx && q.0 <= bx + bw && q.1 >= by && q.1 <= by + bh;
            assert!(
                !hit,
                "data at {q:?} under the legend ({bx}, {by}, {bw}, {bh})"
            );
        }
    }
}

/// The legend box (x, y, w, h) and the vertices of every series polyline outside
/// it (plotters draws its axes as polylines with `opacity` first).
/// Left, top, width, height (px).
type Rect = (f64, f64, f64, f64);

fn legend_and_data(svg: &str) -> (Rect, Vec<Vec<(f64, f64)>>) {
    let attr = |line: &str, name: &str| -> f64 {
        let v = line.split(&format!(" {name}=\"")).nth(1).unwrap();
        v.split('"').next().unwrap().parse().unwrap()
    };
    let rect = svg
        .lines()
        .find(|l| l.contains("fill-opacity=\"0.88\""))
        .expect("a legend box");
    let b = (
        attr(rect, "x"),
        attr(rect, "y"),
        attr(rect, "width"),
        attr(rect, "height"),
    );
    let inside = |p: &(f64, f64)| p.0 >= b.0 && p.0 <= b.0 + b.2 && p.1 >= b.1 && p.1 <= b.1 + b.3;
    let lines = svg
        .lines()
        .filter(|l| l.starts_with("<polyline fill=\"none\" stroke=\""))
        .map(|l| {
            let pts = l.split(" points=\"").nth(1).unwrap();
            pts.split('"')
                .next()
                .unwrap()
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect::<Vec<(f64, f64)>>()
        })
        // The legend's own line samples lie wholly in its box.
        .filter(|pts| !pts.iter().all(inside))
        .collect();
    (b, lines)
}

#[test]
fn a_legend_goes_right_of_the_plot_when_no_corner_is_free_and_covers_no_data() {
    // Lines along the top, the middle and the bottom: every corner and the
    // middle of the right edge hold data.
    let x: Vec<f64> = (0..=20).map(|i| i as f64 * 0.05).collect();
    let mut p = LinePlot::new("three levels", "x (-)", "y (-)");
    for (name, level) in [("top", 1.0), ("middle", 0.5), ("bottom", 0.0)] {
        p.line(name, &x, &vec![level; x.len()]);
    }
    let svg = p.to_svg().unwrap();
    let ((bx, _, bw, _), lines) = legend_and_data(&svg);
    assert_eq!(lines.len(), 3, "{svg}");
    assert_no_data_under_legend(&svg);
    for pts in &lines {
        // The column lies right of the plot area, whole, inside the image.
        assert!(pts.iter().all(|q| q.0 + 12.0 <= bx), "{pts:?} vs {bx}");
    }
    assert!(bx + bw <= 900.0, "legend off the image: {bx} + {bw}");
    assert!(crate::textbox::overlaps(&svg).is_empty());
    // With a free corner the legend stays inside (the column is for need).
    let mut q = LinePlot::new("one level", "x (-)", "y (-)");
    q.line("bottom", &x, &vec![0.0; x.len()])
        .line("top", &x[..5], &[1.0; 5]);
    let ((qx, ..), qlines) = legend_and_data(&q.to_svg().unwrap());
    assert!(
        qlines.iter().flatten().any(|pt| pt.0 > qx),
        "legend at {qx} outside"
    );
}

#[test]
fn line_plot_renders_series_markers_and_text() {
    let x: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    let y: Vec<f64> = x.iter().map(|t| (6.0 * t).sin()).collect();
    let mut p = LinePlot::new("sine", "time (s)", "value (-)");
    p.line("sin 6t", &x, &y).marker_x(0.5, "f_m");
    let svg = p.to_svg().unwrap();
    assert!(svg.starts_with("<svg"), "{}", &svg[..50.min(svg.len())]);
    assert!(svg.contains("sin 6t") && svg.contains("time (s)") && svg.contains("f_m"));
    assert!(svg.contains("<polyline"));
}

#[test]
fn log_and_degenerate_inputs_do_not_fail() {
    let mut p = LinePlot::new("log", "f (Hz)", "amp");
    p.log_y()
        .line("a", &[1.0, 2.0, 3.0], &[0.0, 1e-3, f64::NAN]);
    assert!(p.to_svg().is_ok());
    let mut q = LinePlot::new("const", "x", "y");
    q.points("", &[1.0, 1.0], &[2.0, 2.0]).equal_aspect();
    assert!(q.to_svg().is_ok());
    let empty = LinePlot::new("empty", "x", "y");
    assert!(empty.to_svg().is_ok());
}

/// Every plot type with crowded labels: marker labels 1–8 f_m at 48 Hz, a
/// legend, ticks of 2.5e9, a log axis, small multiples and a heatmap — no two
/// text boxes may overlap (the "1 f_m = 48.0 Hz2 f_m = 96.0 Hz").
#[test]
fn no_text_overlaps_in_any_plot_type() {
    let f: Vec<f64> = (0..500).map(|i| i as f64).collect();
    let a: Vec<f64> = f.iter().map(|x| 1.0 + (x / 7.0).sin().abs()).collect();
    let mut p = LinePlot::new("spectrum", "frequency (Hz)", "amplitude (N)");
    p.line("amplitude", &f, &a).line("second", &f, &a);
    for h in 1..=8 {
        p.marker_x(
            48.0 * h as f64,
            &format!("{h} f_m = {:.1} Hz", 48.0 * h as f64),
        );
    }
    let k: Vec<f64> = f.iter().map(|x| 2.51e9 + 1e7 * (x / 30.0).sin()).collect();
    let mut q = LinePlot::new("stiffness", "phase", "k (N/m)");
    q.line("left half", &f, &k).line("right half", &f, &k);
    q.marker_x(100.0, "end of stage 1")
        .marker_x(104.0, "end of stage 2");
    let mut l = p.clone();
    l.log_y();
    let mut g = Grid::new("small multiples", 2);
    g.panel(p.clone()).panel(q.clone()).panel(l.clone());
    let h = Heatmap::new(
        "map",
        "x (mm)",
        "y (mm)",
        2,
        2,
        (0.0, 1.0),
        (0.0, 2e-5),
        vec![0.0, 1.0, 2.0, 3.0],
    )
    .value_label("pressure (MPa)");
    for (name, svg) in [
        ("line", p.to_svg().unwrap()),
        ("scaled", q.to_svg().unwrap()),
        ("log", l.to_svg().unwrap()),
        ("grid", g.to_svg().unwrap()),
        ("heatmap", h.to_svg().unwrap()),
    ] {
        let o = crate::textbox::overlaps(&svg);
        assert!(o.is_empty(), "{name}: {o:?}");
        assert!(!svg.contains("2510000000"), "{name}: unscaled ticks");
    }
    // The ticks carry the power of ten in the axis label.
    assert!(q.to_svg().unwrap().contains("k (10⁹ N/m)"));
}

#[test]
fn heatmap_checks_shape_and_renders() {
    let h = Heatmap::new(
        "p",
        "x",
        "y",
        3,
        2,
        (0.0, 3.0),
        (0.0, 1.0),
        vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
    );
    assert!(h
        .clone()
        .value_label("MPa")
        .to_svg()
        .unwrap()
        .contains("<rect"));
    let bad = Heatmap::new("p", "x", "y", 3, 3, (0.0, 3.0), (0.0, 1.0), vec![0.0; 4]);
    assert!(bad.to_svg().is_err());
}

#[test]
fn a_panel_too_narrow_for_a_legend_column_puts_its_legend_between_the_curves() {
    // The start-up report's axial panel (backlash 0): the halves' forces ramp to
    // ±40 N and their resultant stays on 0, so every corner and the middle of the
    // right edge hold data; a 450-px panel has no room for a legend column. The
    // box must sit in a gap between the curves, off every line.
    let t: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.5 / 2000.0).collect();
    let ramp = |t: f64| 40.0 * (t / 0.04).min(1.0) + 2.0 * (900.0 * t).sin();
    let right: Vec<f64> = t.iter().map(|&t| ramp(t)).collect();
    let left: Vec<f64> = t.iter().map(|&t| -ramp(t)).collect();
    let mut p = LinePlot::new("axial", "time (s)", "force (N)");
    p.line("left half", &t, &left)
        .line("right half", &t, &right)
        .line("resultant", &t, &vec![0.0; t.len()]);
    let mut g = Grid::new("Mesh force components on the gear", 3);
    g.panel(p);
    let svg = g.to_svg().unwrap();
    let ((bx, _, bw, _), lines) = legend_and_data(&svg);
    assert_eq!(lines.len(), 3, "{svg}");
    assert_no_data_under_legend(&svg);
    // Inside the 450-px panel, not in a column beyond it.
    assert!(bx + bw <= 450.0, "legend off the panel: {bx} + {bw}");
    assert!(crate::textbox::overlaps(&svg).is_empty());
}

#[test]
fn occupancy_counts_the_cells_under_a_box() {
    let occ = crate::plot_draw::Occupancy::new(
        (10.0, 20.0, 110.0, 120.0),
        &[(15.0, 25.0), (15.5, 25.5), (100.0, 100.0), (500.0, 500.0)],
    );
    // The first two points share a 2-px cell; the last lies outside the area.
    assert_eq!(occ.count((10.0, 20.0), (100.0, 100.0)), 2);
    assert_eq!(occ.count((10.0, 20.0), (20.0, 20.0)), 1);
    assert_eq!(occ.count((30.0, 30.0), (20.0, 20.0)), 0);
}

/// Every `<text>` of an SVG: its x (px) and its content.
fn texts(svg: &str) -> Vec<(f64, String)> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let x = t.split(" x=\"").nth(1)?.split('"').next()?.parse().ok()?;
            let body = t.split_once('>')?.1.split("</text>").next()?;
            Some((x, body.trim().to_string()))
        })
        .collect()
}

#[test]
fn a_legend_only_panel_draws_its_title_and_legend_and_no_axes() {
    // The tolerance study's key panel: its series are empty, so axes would be
    // the empty plot's default 0–1 range (ticks 0.0 … 1.0, a frame and a mesh).
    let k: Vec<f64> = (1..=20).map(|i| i as f64).collect();
    let mut data = LinePlot::new("rms", "samples K", "rms (m/s²)");
    data.line("", &k, &k).line("", &k, &k);
    let mut key = LinePlot::new("line styles of every panel", "", "");
    key.line("mean", &[], &[]).line("P50", &[], &[]);
    key.legend_only();
    let mut g = Grid::new("convergence", 2);
    g.panel(data).panel(key);
    let svg = g.to_svg().unwrap();
    // Right column (x ≥ 450): the key's title and entries, nothing else (the
    // grid's title is centred on the whole width, so at 450).
    let right: Vec<String> = texts(&svg)
        .into_iter()
        .filter(|(x, t)| *x >= 450.0 && t != "convergence")
        .map(|(_, t)| t)
        .collect();
    assert_eq!(
        right,
        ["line styles of every panel", "mean", "P50"],
        "{svg}"
    );
    // No frame or mesh lines there either: every line right of 450 px is one
    // of the legend's two samples.
    let lines_right = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") || l.starts_with("<line"))
        .filter(|l| {
            let first_x = l
                .split(" points=\"")
                .nth(1)
                .or_else(|| l.split(" x1=\"").nth(1))
                .and_then(|p| p.split([',', '"']).next())
                .and_then(|x| x.parse::<f64>().ok())
                .unwrap_or(0.0);
            first_x >= 450.0
        })
        .count();
    assert_eq!(lines_right, 2, "{svg}");
    assert!(crate::textbox::overlaps(&svg).is_empty());
}
