//! Files and text of a `response` ([`ResponseOutcome`]).
//!
//! Housing: `response.csv` (u, v, a per point and direction),
//! `response_displacement.svg`, `response_spectrum.svg` (to 4 f_mesh),
//! `housing_stress.vtu` (element von Mises stresses). Shaft (with a time
//! response): `shaft_response.csv` (force, displacements, and the bearing
//! forces in the `<bearing>_f{x,y,z}_n` naming the housing response reads),
//! `shaft_bearing_forces.svg`. Both: `summary.json`.

use crate::plot::LinePlot;
use crate::{vtu, write_atomic, write_csv, write_json};
use herringbone_core::{Error, Result};
use herringbone_structure::outcome::{
    HousingResponseData, HousingResponseSummary, ResponseData, ResponseOutcome, ResponseSummary,
    ShaftResponseData, ShaftResponseSummary,
};
use std::fmt::Write;
use std::path::Path;

/// The human-readable summary.
pub fn text(o: &ResponseOutcome) -> String {
    match (&o.summary, &o.data) {
        (ResponseSummary::Housing(s), _) => housing_text(s),
        (ResponseSummary::Shaft(s), ResponseData::Shaft(d)) => shaft_text(s, d),
        (ResponseSummary::Shaft(s), _) => shaft_text(s, &ShaftResponseData::default()),
    }
}

/// Write every file into `dir`.
pub fn write(dir: &Path, o: &ResponseOutcome) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    match &o.data {
        ResponseData::Housing(d) => write_housing(dir, d)?,
        ResponseData::Shaft(d) => write_shaft(dir, d)?,
    }
    let v = serde_json::to_value(&o.summary).map_err(|e| Error::io("summary.json", e))?;
    write_json(&dir.join("summary.json"), &v)
}

fn housing_text(s: &HousingResponseSummary) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "housing response: {} modes, {} DOFs, {} samples, dt = {:.3e} s",
        s.modes, s.dofs, s.samples, s.time_step_s
    );
    // "at mesh freq" is the steady-state harmonic solution at f_mesh (the figure
    // docs/validation.md says to use); the windowed spectrum's bin there also holds
    // the transient's leakage, so it is printed only under its own name.
    // Units in text: µm and mm/s (the CSV headers keep ASCII `um`).
    let _ = writeln!(
        text,
        "{:<10} {:>3} {:>14} {:>14} {:>14} {:>12} {:>27} {:>22}",
        "point",
        "dir",
        "peak disp µm",
        "peak vel mm/s",
        "peak acc m/s²",
        "dominant Hz",
        "at mesh freq µm (harmonic)",
        "spectrum bin f_m µm"
    );
    for p in &s.points {
        let harmonic = p
            .harmonic_amplitude_um
            .first()
            .map(|v| format!("{v:.5}"))
            .unwrap_or_else(|| "-".into());
        let _ = writeln!(
            text,
            "{:<10} {:>3} {:>14.4} {:>14.4} {:>14.4} {:>12.1} {:>27} {:>22.5}",
            p.point,
            p.direction,
            p.peak_displacement_um,
            p.peak_velocity_um_s * 1e-3,
            p.peak_acceleration_m_s2,
            p.dominant_frequency_hz,
            harmonic,
            p.spectrum_amplitude_at_mesh_frequency_um
        );
    }
    let _ = writeln!(text, "stress hot spots (max von Mises over the run):");
    for h in &s.hot_spots {
        let _ = writeln!(
            text,
            "  element {:>7} at ({:.0}, {:.0}, {:.0}) mm: {:.3} MPa at t = {:.4} s, near {}",
            h.element, h.x_mm, h.y_mm, h.z_mm, h.max_von_mises_mpa, h.time_s, h.near
        );
    }
    text
}

fn shaft_text(s: &ShaftResponseSummary, d: &ShaftResponseData) -> String {
    let mut text = String::new();
    let e = d.force_direction;
    let _ = writeln!(
        text,
        "shaft \"{}\" response: force at {} (z = {:.1} mm, direction [{:.3}, {:.3}, {:.3}]), {} modes{}",
        s.shaft,
        s.force_at,
        s.force_position_mm,
        e[0],
        e[1],
        e[2],
        s.modes,
        if s.residual_flexibility { " + residual flexibility" } else { "" }
    );
    if let (Some(dt), Some(t0), Some(t1)) = (s.time_step_s, d.time.first(), d.time.last()) {
        let _ = writeln!(
            text,
            "{} samples, dt = {:.3e} s, window {:.4} … {:.4} s",
            s.samples, dt, t0, t1
        );
    }
    let _ = writeln!(
        text,
        "{:<10} {:>3} {:>14} {:>16} {:>16} {:>18}",
        "node", "dir", "peak disp µm", "peak bearing N", "mean bearing N", "harmonic µm | N"
    );
    // A harmonic-only run has no time history: no peaks or means.
    let timed = s.samples > 0;
    let dash = |v: Option<f64>| match v {
        Some(v) if timed => format!("{v:.4e}"),
        _ => "-".to_string(),
    };
    for c in &s.channels {
        let none = Vec::new();
        let hr = c.harmonic_bearing_force_n.as_ref().unwrap_or(&none);
        let harm: Vec<String> = c
            .harmonic_displacement_um
            .iter()
            .enumerate()
            .map(|(h, u)| match hr.get(h) {
                Some(f) => format!("{u:.3e} | {f:.3e}"),
                None => format!("{u:.3e}"),
            })
            .collect();
        let _ = writeln!(
            text,
            "{:<10} {:>3} {:>14} {:>16} {:>16} {:>18}",
            c.node,
            c.direction,
            dash(Some(c.peak_displacement_um)),
            dash(c.peak_bearing_force_n),
            dash(c.mean_bearing_force_n),
            harm.join(", ")
        );
    }
    text
}

/// Where the start-up ringing has died out: the start of the first of ten equal
/// blocks of the window after which every block's RMS displacement, in every
/// channel, stays within 25 % of the last block's (None if it never does, or the
/// window is too short to tell).
fn settle_time(
    time: &[f64],
    channels: &[herringbone_structure::outcome::ChannelSeries],
) -> Option<f64> {
    const BLOCKS: usize = 10;
    let n = time.len();
    if n < 10 * BLOCKS {
        return None;
    }
    let len = n / BLOCKS;
    let rms = |u: &[f64], k: usize| -> f64 {
        let b = &u[k * len..(k + 1) * len];
        (b.iter().map(|v| v * v).sum::<f64>() / b.len() as f64).sqrt()
    };
    let mut first = 0;
    for c in channels.iter().filter(|c| c.displacement.len() == n) {
        let last = rms(&c.displacement, BLOCKS - 1);
        if last <= 0.0 {
            continue;
        }
        let settled = (0..BLOCKS)
            .rev()
            .take_while(|&k| (rms(&c.displacement, k) - last).abs() <= 0.25 * last)
            .last()
            .unwrap_or(BLOCKS - 1);
        first = first.max(settled);
    }
    (first > 0 && first < BLOCKS - 1).then(|| time[first * len])
}

fn write_housing(dir: &Path, d: &HousingResponseData) -> Result<()> {
    let mut heads: Vec<String> = vec!["time_s".into()];
    let mut cols: Vec<&[f64]> = vec![&d.time];
    for c in &d.channels {
        heads.push(format!("{}_u{}_m", c.point, c.direction));
        cols.push(&c.displacement);
        heads.push(format!("{}_v{}_m_s", c.point, c.direction));
        cols.push(&c.velocity);
        heads.push(format!("{}_a{}_m_s2", c.point, c.direction));
        cols.push(&c.acceleration);
    }
    let hr: Vec<&str> = heads.iter().map(|s| s.as_str()).collect();
    write_csv(&dir.join("response.csv"), &hr, &cols)?;
    // x, y and z of every point; the spectrum's bin width is 1 / window.
    let mut pd = LinePlot::new("Housing displacement", "time (s)", "displacement (µm)");
    let df = d
        .channels
        .first()
        .and_then(|c| Some(c.spectrum_hz.get(1)? - c.spectrum_hz.first()?))
        .filter(|v| v.is_finite() && *v > 0.0);
    let title = match (df, d.time.first(), d.time.last()) {
        (Some(df), Some(a), Some(b)) => format!(
            "Displacement spectrum: {} s window, resolution {} Hz",
            crate::html::format::sig(b - a, 3),
            crate::html::format::sig(df, 3)
        ),
        _ => "Displacement spectrum".to_string(),
    };
    let mut ps = LinePlot::new(&title, "frequency (Hz)", "amplitude (µm)");
    let fmax = d
        .mesh_frequency_hz
        .map(|f| 4.0 * f)
        .unwrap_or(f64::INFINITY);
    for c in &d.channels {
        let u: Vec<f64> = c.displacement.iter().map(|v| v * 1e6).collect();
        pd.line(&format!("{} {}", c.point, c.direction), &d.time, &u);
        let n = c
            .spectrum_hz
            .iter()
            .take_while(|&&f| f <= fmax)
            .count()
            .max(2)
            .min(c.spectrum_m.len());
        let a: Vec<f64> = c.spectrum_m[..n].iter().map(|v| v * 1e6).collect();
        ps.line(
            &format!("{} {}", c.point, c.direction),
            &c.spectrum_hz[..n],
            &a,
        );
    }
    match settle_time(&d.time, &d.channels) {
        Some(t) => {
            pd.marker_x(t, "start-up ringing | steady");
        }
        None if d.time.len() >= 100 => {
            // Say so rather than leave the reader to take ringing for steady response.
            pd.set_title(
                "Housing displacement: still start-up ringing (the RMS of tenths of the window has not settled)",
            );
        }
        None => {}
    }
    if let Some(f) = d.mesh_frequency_hz {
        ps.marker_x(f, "mesh frequency");
    }
    pd.write_svg(&dir.join("response_displacement.svg"))?;
    ps.write_svg(&dir.join("response_spectrum.svg"))?;
    let cells: Vec<(&str, &[f64])> = d
        .cell_scalars
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    write_atomic(
        &dir.join("housing_stress.vtu"),
        vtu::vtu(&d.grid, &[], &cells).as_bytes(),
    )
}

fn write_shaft(dir: &Path, d: &ShaftResponseData) -> Result<()> {
    if d.time.is_empty() {
        return Ok(());
    }
    let mut heads: Vec<String> = vec!["time_s".into(), "force_n".into()];
    let mut cols: Vec<&[f64]> = vec![&d.time, &d.force];
    for c in &d.channels {
        heads.push(format!("{}_u{}_m", c.name, c.direction));
        cols.push(&c.displacement);
    }
    // Bearing forces on the housing, in the bearing_forces.csv naming the
    // housing response reads (`<bearing>_f{x,y,z}_n`).
    for c in d.channels.iter().filter(|c| c.is_bearing) {
        heads.push(format!("{}_f{}_n", c.name, c.direction));
        cols.push(&c.reaction);
    }
    let hr: Vec<&str> = heads.iter().map(|s| s.as_str()).collect();
    write_csv(&dir.join("shaft_response.csv"), &hr, &cols)?;
    let mut pd = LinePlot::new("shaft bearing forces", "time (s)", "force (N)");
    for c in d
        .channels
        .iter()
        .filter(|c| c.is_bearing && c.direction != 'z')
    {
        pd.line(
            &format!("{} f{}", c.name, c.direction),
            &d.time,
            &c.reaction,
        );
    }
    pd.write_svg(&dir.join("shaft_bearing_forces.svg"))
}

#[cfg(test)]
mod trust_tests {
    use super::*;

    /// Issue 13 item 4: the console's "at mesh freq" column is the harmonic
    /// solution (the figure to use), labelled; the spectrum bin, which holds the
    /// transient's leakage, appears only under its own name.
    #[test]
    fn at_mesh_freq_column_is_the_harmonic_solution() {
        let s: HousingResponseSummary = serde_json::from_value(serde_json::json!({
            "modes": 20, "natural_frequencies_hz": [100.0], "dofs": 300, "samples": 10,
            "time_step_s": 1e-5,
            "points": [{
                "point": "A", "direction": "x", "peak_displacement_um": 3.0,
                "peak_velocity_um_s": 1.0, "peak_acceleration_m_s2": 1.0,
                "dominant_frequency_hz": 516.7,
                "spectrum_amplitude_at_mesh_frequency_um": 2.416,
                "harmonic_amplitude_um": [0.0398, 0.01]
            }],
            "point_locations": [], "hot_spots": [], "mesh_frequency_hz": 516.7
        }))
        .unwrap();
        let t = housing_text(&s);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[1].contains("at mesh freq µm (harmonic)"), "{t}");
        assert!(lines[1].contains("spectrum bin f_m µm"), "{t}");
        // The harmonic value comes first (in the "at mesh freq" column), the
        // spectrum bin after it.
        let row = lines[2];
        let (h, b) = (row.find("0.03980").unwrap(), row.find("2.41600").unwrap());
        assert!(h < b, "{row}");
        // One spelling in text: µm, velocities in mm/s; ASCII "um" nowhere.
        assert!(
            lines[1].contains("peak disp µm") && lines[1].contains("peak vel mm/s"),
            "{t}"
        );
        // m/s² as every other text output writes it (it read m/s2).
        assert!(lines[1].contains("peak acc m/s²"), "{t}");
        assert!(!t.contains(" um"), "{t}");
        assert!(row.contains("0.0010"), "1 µm/s is 0.0010 mm/s: {row}");
    }
}
