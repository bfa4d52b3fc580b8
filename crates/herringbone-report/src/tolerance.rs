//! Tolerance study output: the summary of K drawn gearboxes of one accuracy grade
//! (built by `herringbone::tolerance`) rendered as text, JSON, CSV and SVG.
//!
//! Files: `tolerance.json` (the whole summary), `tolerance_samples.csv` (one row per
//! sample: its outputs and the deviation features re-drawn from grade/seed/sample),
//! `tolerance_percentiles.csv` (each output's percentiles with their confidence
//! intervals), `tolerance_convergence.svg` (estimate vs K, one panel per output),
//! `tolerance_cdf.svg` (each output's empirical distribution function) and
//! `tolerance_correlation.svg` (Spearman ρ of each output with each deviation type).

use crate::plot::{Grid, Legend, LinePlot};
use herringbone_core::{Error, Result};
use herringbone_geometry::deviation::iso1328::Tolerances;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One percentile estimate with its distribution-free confidence interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantile {
    /// Probability p in (0, 1).
    pub p: f64,
    /// Hyndman–Fan type 7 estimate (linear between order statistics).
    pub estimate: f64,
    /// Order statistics x_(l) and x_(u) bounding the p-quantile.
    pub ci_low: f64,
    pub ci_high: f64,
    /// P(x_(l) ≤ ξ_p < x_(u)) from the binomial distribution (the nominal level when
    /// K is large enough; less when the interval hit the sample's extremes).
    pub coverage: f64,
}

/// The estimates from the first `k` samples (sample order 0..k).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergencePoint {
    pub k: usize,
    pub mean: f64,
    pub quantiles: Vec<Quantile>,
}

/// Distribution of one output over the samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutputStats {
    /// The outcome key (`rms_mesh_acceleration_m_s2`, …).
    pub key: String,
    pub n: usize,
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub sd: f64,
    pub min: f64,
    pub max: f64,
    pub quantiles: Vec<Quantile>,
    pub convergence: Vec<ConvergencePoint>,
}

/// Spearman rank correlation of one output with one deviation feature; `None` when
/// either is constant over the samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Correlation {
    pub output: String,
    pub feature: String,
    /// Absent from the JSON when undefined.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spearman: Option<f64>,
}

/// One sample: its index, its outputs (in [`ToleranceSummary::outputs`] order) and
/// its deviation features (in [`ToleranceSummary::features`] order, µm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRow {
    pub sample: u64,
    pub outputs: Vec<f64>,
    pub features: Vec<f64>,
}

/// A sample whose analysis failed, with its error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedSample {
    pub sample: u64,
    pub error: String,
}

/// The tolerance study's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToleranceSummary {
    pub case_file: String,
    pub grade: u8,
    pub seed: u64,
    /// Samples asked for (K).
    pub samples: usize,
    /// Samples that came back from a previous run's point files.
    pub resumed: usize,
    pub failed: Vec<FailedSample>,
    /// ISO 1328-1:2013 tolerances of the pinion and the gear (m, rounded).
    pub tolerances: [Tolerances; 2],
    pub outputs: Vec<OutputStats>,
    pub features: Vec<String>,
    pub correlations: Vec<Correlation>,
    /// |ρ| above which a correlation differs from 0 at the 5 % level
    /// (≈ 1.96/√(n − 1), the large-sample null distribution of Spearman's ρ).
    pub significance_5pct: f64,
    /// How the intervals were computed (stated in every output).
    pub method: String,
    pub rows: Vec<SampleRow>,
    pub notes: Vec<String>,
}

fn fmt(v: f64) -> String {
    if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.4e}")
    }
}

/// Console text: tolerances, each output's percentiles with intervals, the strongest
/// correlations.
pub fn text(s: &ToleranceSummary) -> String {
    let mut o = String::new();
    let ok = s.samples - s.failed.len();
    o += &format!(
        "tolerance study: ISO 1328-1:2013 grade {}, seed {}, {} samples ({} ok, {} failed, {} resumed)\n",
        s.grade, s.seed, s.samples, ok, s.failed.len(), s.resumed
    );
    o += "tolerances (µm)      f_pT    F_pT   f_HαT   f_fαT    F_αT   f_HβT   f_fβT    F_βT    F_rT\n";
    for (name, t) in ["pinion", "gear"].iter().zip(&s.tolerances) {
        o += &format!("  {name:<16}");
        for v in [
            t.f_pt, t.f_p, t.f_ha, t.f_fa, t.f_alpha, t.f_hb, t.f_fb, t.f_beta, t.f_r,
        ] {
            o += &format!(" {:>7}", fmt(v * 1e6));
        }
        o += "\n";
    }
    o += &format!("{}\n", s.method);
    for out in &s.outputs {
        o += &format!(
            "  {}: mean {} sd {} (min {}, max {}, n {})\n",
            out.key,
            fmt(out.mean),
            fmt(out.sd),
            fmt(out.min),
            fmt(out.max),
            out.n
        );
        for q in &out.quantiles {
            o += &format!(
                "    P{:<4} {}  [{}, {}] (coverage {:.1} %)\n",
                fmt(q.p * 100.0),
                fmt(q.estimate),
                fmt(q.ci_low),
                fmt(q.ci_high),
                q.coverage * 100.0
            );
        }
    }
    o += &format!(
        "rank correlation (Spearman ρ; |ρ| > {:.3} differs from 0 at 5 %), strongest per output:\n",
        s.significance_5pct
    );
    for out in &s.outputs {
        let mut c: Vec<&Correlation> = s
            .correlations
            .iter()
            .filter(|c| c.output == out.key && c.spearman.is_some())
            .collect();
        c.sort_by(|a, b| {
            let f = |x: &Correlation| x.spearman.map_or(0.0, f64::abs);
            f(b).total_cmp(&f(a))
        });
        let top: Vec<String> = c
            .iter()
            .take(3)
            .map(|c| format!("{} {:+.3}", c.feature, c.spearman.unwrap_or(0.0)))
            .collect();
        if top.is_empty() {
            o += &format!("  {}: (no deviation feature varies)\n", out.key);
        } else {
            o += &format!("  {}: {}\n", out.key, top.join(", "));
        }
    }
    for f in &s.failed {
        o += &format!("failed sample {}: {}\n", f.sample, f.error);
    }
    for n in &s.notes {
        o += &format!("note: {n}\n");
    }
    o
}

/// The summary as JSON (finite numbers only).
pub fn json(s: &ToleranceSummary) -> Result<serde_json::Value> {
    let v = serde_json::to_value(s)
        .map_err(|e| Error::io("tolerance.json", format!("serialising failed: {e}")))?;
    crate::check_finite_json(&v, "")?;
    Ok(v)
}

/// A short axis label for an output key.
fn label(key: &str) -> String {
    for (suffix, unit) in [
        ("_m_s2", "m/s²"),
        ("_um", "µm"),
        ("_mpa", "MPa"),
        ("_n", "N"),
    ] {
        if let Some(stem) = key.strip_suffix(suffix) {
            return format!("{} ({unit})", stem.replace('_', " "));
        }
    }
    key.replace('_', " ")
}

/// Estimate vs K: mean and each percentile with its interval, one panel per output.
/// The seven series fill every corner of a panel (the intervals are widest at small
/// K, the percentiles spread over the range at every K), so a legend in a panel
/// covers data wherever it goes: the panels carry none and one more panel, without
/// data, holds the legend of the styles they share.
pub fn convergence_svg(s: &ToleranceSummary) -> Result<String> {
    let mut g = Grid::new(
        &format!(
            "Tolerance study, grade {}: estimate vs number of samples K",
            s.grade
        ),
        2,
    );
    let mut names = vec!["mean".to_string()];
    for out in &s.outputs {
        let mut p = LinePlot::new(&label(&out.key), "samples K", &label(&out.key));
        let k: Vec<f64> = out.convergence.iter().map(|c| c.k as f64).collect();
        let mean: Vec<f64> = out.convergence.iter().map(|c| c.mean).collect();
        // Unnamed: no legend in the panel (the styles follow the series' order).
        p.line("", &k, &mean);
        for (j, q) in out.quantiles.iter().enumerate() {
            let pick = |f: fn(&Quantile) -> f64| -> Vec<f64> {
                out.convergence
                    .iter()
                    .map(|c| c.quantiles.get(j).map_or(f64::NAN, f))
                    .collect()
            };
            let name = format!("P{}", fmt(q.p * 100.0));
            p.line("", &k, &pick(|q| q.estimate));
            // The interval as one closed outline (lower bound out, upper bound back),
            // so each interval is one series in one style.
            let (lo, hi) = (pick(|q| q.ci_low), pick(|q| q.ci_high));
            let kx: Vec<f64> = k.iter().chain(k.iter().rev()).copied().collect();
            let band: Vec<f64> = lo.iter().chain(hi.iter().rev()).copied().collect();
            p.line("", &kx, &band);
            let ci = format!("{name}: 95 % CI (outline)");
            if !names.contains(&name) {
                names.push(name);
                names.push(ci);
            }
        }
        g.panel(p);
    }
    // The legend panel: the same series order (so the same styles), no data.
    let mut key = LinePlot::new("line styles of every panel", "", "");
    for n in &names {
        key.line(n, &[], &[]);
    }
    key.legend_only();
    g.panel(key);
    g.to_svg()
}

/// Empirical distribution function of each output.
pub fn cdf_svg(s: &ToleranceSummary) -> Result<String> {
    let mut g = Grid::new(
        &format!(
            "Tolerance study, grade {}: distribution over the samples",
            s.grade
        ),
        2,
    );
    for (j, out) in s.outputs.iter().enumerate() {
        let mut v: Vec<f64> = s
            .rows
            .iter()
            .filter_map(|r| r.outputs.get(j).copied())
            .filter(|x| x.is_finite())
            .collect();
        v.sort_by(f64::total_cmp);
        let n = v.len().max(1) as f64;
        let f: Vec<f64> = (0..v.len()).map(|i| (i as f64 + 0.5) / n).collect();
        let mut p = LinePlot::new(&label(&out.key), &label(&out.key), "fraction of samples");
        p.line("empirical CDF", &v, &f);
        p.legend_at(Legend::LowerRight);
        g.panel(p);
    }
    g.to_svg()
}

/// Escape text for SVG.
fn esc(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A deviation feature's axis label: `pinion_fpt_max` → `pinion max |f_pt|`.
fn feature_label(f: &str) -> String {
    let (gear, q) = f.split_once('_').unwrap_or(("", f));
    let q = match q {
        "fpt_max" => "max |f_pt| (µm)",
        "Fp" => "F_p (µm)",
        "fHa_rms" => "RMS f_Hα (µm)",
        "ffa_rms" => "RMS f_fα (µm)",
        "fHb_rms" => "RMS f_Hβ (µm)",
        "Fr" => "runout F_r (µm)",
        other => other,
    };
    format!("{gear} {q}").trim().to_string()
}

/// Diverging colour of ρ in [−1, 1]: blue (−1), white (0), red (+1).
fn diverging(rho: f64) -> (u8, u8, u8) {
    let t = if rho.is_finite() {
        rho.clamp(-1.0, 1.0)
    } else {
        0.0
    };
    let (end, a) = if t < 0.0 {
        ((33.0, 102.0, 172.0), -t)
    } else {
        ((178.0, 24.0, 43.0), t)
    };
    let mix = |e: f64| (255.0 + a * (e - 255.0)).round() as u8;
    (mix(end.0), mix(end.1), mix(end.2))
}

/// Spearman ρ of each output (rows, labelled by output) with each deviation feature
/// (columns, labelled by gear and deviation type), on a fixed ±1 diverging scale,
/// each cell printed; |ρ| below the 5 % threshold in grey, undefined cells "n/a".
/// Written as SVG text directly (the category labels need exact placement).
pub fn correlation_svg(s: &ToleranceSummary) -> Result<String> {
    let (nx, ny) = (s.features.len(), s.outputs.len());
    if nx == 0 || ny == 0 {
        return Err(Error::io(
            "tolerance_correlation.svg",
            "no outputs or no deviation features to correlate",
        ));
    }
    let (left, top, cell_w, cell_h) = (300.0, 64.0, 46.0, 34.0);
    let (plot_w, plot_h) = (nx as f64 * cell_w, ny as f64 * cell_h);
    let (bar_x, width) = (left + plot_w + 40.0, left + plot_w + 130.0);
    let height = top + plot_h + 200.0;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    o += &format!(
        "<text x=\"{:.1}\" y=\"28\" font-size=\"18\" text-anchor=\"middle\">{}</text>\n",
        width / 2.0,
        esc(&format!(
            "Spearman rank correlation of each output with each deviation, grade {} ({} samples)",
            s.grade,
            s.rows.len()
        ))
    );
    o += &format!(
        "<text x=\"{:.1}\" y=\"48\" font-size=\"12\" text-anchor=\"middle\" fill=\"#555\">{}</text>\n",
        width / 2.0,
        esc(&format!(
            "|ρ| > {:.3} differs from 0 at the 5 % level; grey numbers: not significant",
            s.significance_5pct
        ))
    );
    for (j, out) in s.outputs.iter().enumerate() {
        let y = top + j as f64 * cell_h;
        o += &format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"end\" dominant-baseline=\"middle\">{}</text>\n",
            left - 8.0,
            y + cell_h / 2.0,
            esc(&label(&out.key))
        );
        for (i, f) in s.features.iter().enumerate() {
            let x = left + i as f64 * cell_w;
            let rho = s
                .correlations
                .iter()
                .find(|c| c.output == out.key && &c.feature == f)
                .and_then(|c| c.spearman);
            let (r, g, b) = rho.map_or((235, 235, 235), diverging);
            o += &format!(
                "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{cell_w:.1}\" height=\"{cell_h:.1}\" fill=\"rgb({r},{g},{b})\" stroke=\"white\"/>\n"
            );
            let (text, colour) = match rho {
                Some(v) if v.abs() > s.significance_5pct => (
                    format!("{v:+.2}"),
                    if v.abs() > 0.6 { "white" } else { "black" },
                ),
                Some(v) => (format!("{v:+.2}"), "#888"),
                None => ("n/a".to_string(), "#888"),
            };
            o += &format!(
                "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\" dominant-baseline=\"middle\" fill=\"{colour}\">{text}</text>\n",
                x + cell_w / 2.0,
                y + cell_h / 2.0
            );
        }
    }
    for (i, f) in s.features.iter().enumerate() {
        let (x, y) = (left + (i as f64 + 0.5) * cell_w, top + plot_h + 8.0);
        o += &format!(
            "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"12\" text-anchor=\"end\" dominant-baseline=\"middle\" transform=\"rotate(-60 {x:.1} {y:.1})\">{}</text>\n",
            esc(&feature_label(f))
        );
    }
    o += &format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"13\" text-anchor=\"middle\">deviation feature of each drawn gearbox</text>\n",
        left + plot_w / 2.0,
        height - 12.0
    );
    let steps = 40;
    let bh = plot_h.max(120.0);
    for k in 0..steps {
        let v = 1.0 - 2.0 * (k as f64 + 0.5) / steps as f64;
        let (r, g, b) = diverging(v);
        o += &format!(
            "<rect x=\"{bar_x:.1}\" y=\"{:.2}\" width=\"18\" height=\"{:.2}\" fill=\"rgb({r},{g},{b})\"/>\n",
            top + bh * k as f64 / steps as f64,
            bh / steps as f64 + 0.3
        );
    }
    for v in [1.0, 0.5, 0.0, -0.5, -1.0] {
        o += &format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" dominant-baseline=\"middle\">{v:+.1}</text>\n",
            bar_x + 24.0,
            top + bh * (1.0 - v) / 2.0
        );
    }
    o += &format!(
        "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\">Spearman ρ</text>\n",
        bar_x + 9.0,
        top - 8.0
    );
    o += "</svg>\n";
    Ok(o)
}

/// Write the study's files into `dir` (each atomically).
pub fn write(dir: &Path, s: &ToleranceSummary) -> Result<()> {
    crate::write_json(&dir.join("tolerance.json"), &json(s)?)?;
    let mut headers: Vec<String> = vec!["sample".into()];
    headers.extend(s.outputs.iter().map(|o| o.key.clone()));
    headers.extend(s.features.iter().map(|f| format!("{f}_um")));
    let mut cols: Vec<Vec<f64>> = vec![s.rows.iter().map(|r| r.sample as f64).collect()];
    for j in 0..s.outputs.len() {
        cols.push(
            s.rows
                .iter()
                .map(|r| r.outputs.get(j).copied().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    for j in 0..s.features.len() {
        cols.push(
            s.rows
                .iter()
                .map(|r| r.features.get(j).copied().unwrap_or(f64::NAN))
                .collect(),
        );
    }
    let h: Vec<&str> = headers.iter().map(String::as_str).collect();
    let c: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    crate::write_csv(&dir.join("tolerance_samples.csv"), &h, &c)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let pc = dir.join("tolerance_percentiles.csv");
    w.write_record([
        "output", "p", "estimate", "ci_low", "ci_high", "coverage", "n",
    ])
    .map_err(|e| Error::io(&pc, e))?;
    for o in &s.outputs {
        for q in &o.quantiles {
            w.write_record([
                o.key.clone(),
                format!("{}", q.p),
                format!("{:.10e}", q.estimate),
                format!("{:.10e}", q.ci_low),
                format!("{:.10e}", q.ci_high),
                format!("{:.6}", q.coverage),
                o.n.to_string(),
            ])
            .map_err(|e| Error::io(&pc, e))?;
        }
    }
    let bytes = w.into_inner().map_err(|e| Error::io(&pc, e))?;
    crate::write_atomic(&pc, &bytes)?;
    if !s.outputs.is_empty() {
        crate::write_atomic(
            &dir.join("tolerance_convergence.svg"),
            convergence_svg(s)?.as_bytes(),
        )?;
        crate::write_atomic(&dir.join("tolerance_cdf.svg"), cdf_svg(s)?.as_bytes())?;
        crate::write_atomic(
            &dir.join("tolerance_correlation.svg"),
            correlation_svg(s)?.as_bytes(),
        )?;
    }
    Ok(())
}
