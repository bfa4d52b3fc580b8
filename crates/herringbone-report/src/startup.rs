//! The multibody start-up ([`StartupOutcome`]): text summary, `time_series.csv`,
//! `bearing_forces.csv` (read by the housing response), `spectra.csv`, one SVG per
//! result and `summary.json`.

use crate::plot::{Grid, LinePlot};
use crate::{write_csv, write_json};
use herringbone_core::{Error, Result};
use herringbone_multibody::{StartupOutcome, BEARINGS};
use std::path::Path;

/// The human-readable summary.
pub fn text(o: &StartupOutcome) -> String {
    let s = &o.summary;
    let th = &s.theoretical_forces;
    let er = &s.force_error_percent;
    let st = |v: Option<f64>| v.map_or("not reached".to_string(), |t| format!("{t:.4} s"));
    let mut t = String::new();
    t +=
        "herringbone simulate — contact multibody model (rigid gears, IMPACT tooth contact, BDF)\n";
    t += &format!(
        "  centre distance {:.4} mm, normal backlash {:.4} mm, mesh frequency {:.2} Hz\n",
        s.center_distance_mm, s.normal_backlash_mm, s.mesh_frequency_hz
    );
    t += &format!(
        "  integrator: BDF, {} steps ({} rejected), {} f-evaluations, {:.2} s wall\n",
        s.steps,
        s.error_rejections + s.newton_failures,
        s.rhs_evaluations,
        s.wall_time_s
    );
    t += &format!(
        "  start-up: stage 1 ends {}, stage 2 ends {}, peak mesh force {:.1} N\n",
        st(o.stages.stage1_end_s),
        st(o.stages.stage2_end_s),
        s.startup_peak_mesh_force_n
    );
    t += &format!("  steady part from {:.4} s:\n", s.steady_start_s);
    t += &format!(
        "    gear speed {:.2} … {:.2} °/s (range {:.2}, mean {:.2})\n",
        s.steady_speed_min_deg_s,
        s.steady_speed_max_deg_s,
        s.steady_speed_range_deg_s,
        s.steady_speed_mean_deg_s
    );
    t += &format!(
        "    mesh force {:.1} … {:.1} N, separated {:.2} % of the time\n",
        s.steady_mesh_force_min_n,
        s.steady_mesh_force_max_n,
        100.0 * s.separated_fraction
    );
    t += "    mean forces (simulation / theory):\n";
    for (name, a, b, e) in [
        (
            "tangential",
            s.mean_tangential_force_n,
            th.tangential_n,
            er.tangential,
        ),
        ("radial", s.mean_radial_force_n, th.radial_n, er.radial),
        (
            "axial per half",
            s.mean_axial_force_per_half_n,
            th.axial_per_half_n,
            er.axial_per_half,
        ),
        ("normal", s.mean_normal_force_n, th.normal_n, er.normal),
    ] {
        t += &format!("      {name:<15} {a:9.3} N / {b:9.3} N ({e:+.2} %)\n");
    }
    t += &format!(
        "    axial resultant {:.4} N ({:.3} % of one half's peak {:.2} N)\n",
        s.mean_axial_resultant_n,
        s.axial_resultant_percent_of_half_peak,
        s.peak_axial_force_per_half_n
    );
    t += &format!(
        "    tooth pairs in contact (both halves): {:.2} on average\n",
        s.mean_pairs_in_contact
    );
    t += "    mean bearing forces (magnitude):";
    for (b, f) in BEARINGS.iter().zip(s.mean_bearing_force_n.as_array()) {
        t += &format!(" {b} {f:.1} N");
    }
    t += "\n";
    if let Some(p) = s.speed_spectrum_peaks.first() {
        t += &format!(
            "    speed spectrum: peak near f_m at {:.2} Hz, dominant {:.1} Hz\n",
            p.frequency_hz, s.speed_dominant_frequency_hz
        );
    }
    t
}

/// Write every file of the start-up into `dir` (atomically, each file).
/// The two halves' forces as two lines, or, when they coincide to plotting
/// precision, as one line named "left = right half (max difference X N)":
/// two identical curves drawn over each other read as one anyway, and the name
/// says why there is one. Coinciding: the largest difference is at most 10⁻³ of
/// the halves' span, 0.3 px on a plot area of at most 300 px height.
fn halves(p: &mut LinePlot, t: &[f64], h: &[Vec<f64>; 2]) {
    let (l, r) = (&h[0], &h[1]);
    let finite = |v: &&f64| v.is_finite();
    let lo = l
        .iter()
        .chain(r)
        .filter(finite)
        .fold(f64::INFINITY, |a, v| a.min(*v));
    let hi = l
        .iter()
        .chain(r)
        .filter(finite)
        .fold(f64::NEG_INFINITY, |a, v| a.max(*v));
    let diff = l
        .iter()
        .zip(r)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if diff.is_finite() && hi >= lo && diff <= 1e-3 * (hi - lo) {
        let name = format!(
            "left = right half (max difference {} N)",
            crate::html::format::sig(diff, 2)
        );
        p.line(&name, t, l);
    } else {
        p.line("left half", t, l).line("right half", t, r);
    }
}

pub fn write(dir: &Path, o: &StartupOutcome) -> Result<()> {
    let s = &o.series;
    let t = &s.time;
    write_csv(
        &dir.join("time_series.csv"),
        &[
            "time_s",
            "pinion_speed_deg_s",
            "gear_speed_deg_s",
            "gear_acceleration_rad_s2",
            "pinion_axial_acceleration_m_s2",
            "mesh_acceleration_m_s2",
            "transmission_error_um",
            "left_tangential_n",
            "left_radial_n",
            "left_axial_n",
            "left_normal_n",
            "left_pairs_in_contact",
            "right_tangential_n",
            "right_radial_n",
            "right_axial_n",
            "right_normal_n",
            "right_pairs_in_contact",
            "total_tangential_n",
            "total_radial_n",
            "axial_resultant_n",
            "total_normal_n",
            "left_drive_gap_um",
            "left_back_gap_um",
        ],
        &[
            t,
            &s.pinion_speed_deg_s,
            &s.gear_speed_deg_s,
            &s.gear_acceleration_rad_s2,
            &s.pinion_axial_acceleration_m_s2,
            &s.mesh_acceleration_m_s2,
            &s.transmission_error_um,
            &s.tangential[0],
            &s.radial[0],
            &s.axial[0],
            &s.normal[0],
            &s.pairs[0],
            &s.tangential[1],
            &s.radial[1],
            &s.axial[1],
            &s.normal[1],
            &s.pairs[1],
            &s.total_tangential,
            &s.total_radial,
            &s.axial_resultant,
            &s.total_normal,
            &s.drive_gap_um,
            &s.back_gap_um,
        ],
    )?;
    let bf = &o.bearing_forces;
    let mut names: Vec<String> = vec!["time_s".into()];
    let mut cols: Vec<&[f64]> = vec![&bf.time_s];
    for b in &bf.bearings {
        for (c, ax) in ["fx", "fy", "fz"].iter().enumerate() {
            names.push(format!("{}_{ax}_n", b.name));
            cols.push(&b.force_n[c]);
        }
    }
    let refs: Vec<&str> = names.iter().map(|n| n.as_str()).collect();
    write_csv(&dir.join("bearing_forces.csv"), &refs, &cols)?;
    let (ss, fs) = (&o.speed_spectrum, &o.force_spectrum);
    let n = ss.amplitude.len().min(fs.amplitude.len());
    write_csv(
        &dir.join("spectra.csv"),
        &[
            "frequency_hz",
            "gear_speed_amplitude_deg_s",
            "mesh_force_amplitude_n",
        ],
        &[&ss.frequency_hz, &ss.amplitude, &fs.amplitude[..n]],
    )?;
    let stage_marks = |p: &mut LinePlot| {
        if let Some(t1) = o.stages.stage1_end_s {
            p.marker_x(t1, "end of stage 1");
        }
        if let Some(t2) = o.stages.stage2_end_s {
            p.marker_x(t2, "end of stage 2");
        }
    };
    let mut p = LinePlot::new("Driven gear speed", "time (s)", "speed (°/s)");
    p.line("gear", t, &s.gear_speed_deg_s);
    p.line("pinion speed × z1/z2", t, &s.kinematic_gear_speed_deg_s);
    stage_marks(&mut p);
    p.write_svg(&dir.join("gear_speed.svg"))?;
    let mut p = LinePlot::new(
        "Driven gear angular acceleration",
        "time (s)",
        "acceleration (rad/s²)",
    );
    p.line("gear", t, &s.gear_acceleration_rad_s2);
    stage_marks(&mut p);
    p.write_svg(&dir.join("gear_acceleration.svg"))?;
    let mut p = LinePlot::new(
        "Pinion axial acceleration (0 on revolute joints)",
        "time (s)",
        "acceleration (m/s²)",
    );
    p.line("pinion centre, z", t, &s.pinion_axial_acceleration_m_s2);
    stage_marks(&mut p);
    p.write_svg(&dir.join("pinion_axial_acceleration.svg"))?;
    let mut p = LinePlot::new("Mesh force (normal)", "time (s)", "force (N)");
    p.line("total", t, &s.total_normal);
    halves(&mut p, t, &s.normal);
    stage_marks(&mut p);
    p.write_svg(&dir.join("mesh_force.svg"))?;
    // Small multiples: the halves' components coincide when the halves are alike.
    let mut g = Grid::new("Mesh force components on the gear", 3);
    for (name, total, halves) in [
        ("tangential", &s.total_tangential, &s.tangential),
        ("radial", &s.total_radial, &s.radial),
    ] {
        let mut p = LinePlot::new(name, "time (s)", "force (N)");
        p.line("total", t, total);
        self::halves(&mut p, t, halves);
        g.panel(p);
    }
    let mut p = LinePlot::new("axial", "time (s)", "force (N)");
    p.line("left half", t, &s.axial[0])
        .line("right half", t, &s.axial[1])
        .line("resultant", t, &s.axial_resultant);
    g.panel(p);
    g.write_svg(&dir.join("mesh_force_components.svg"))?;
    let mut p = LinePlot::new("Tooth pairs in contact", "time (s)", "pairs");
    p.line("left half", t, &s.pairs[0]);
    p.line("right half", t, &s.pairs[1]);
    p.write_svg(&dir.join("teeth_in_contact.svg"))?;
    let mut p = LinePlot::new(
        "Transmission error and flank gaps (left half)",
        "time (s)",
        "µm",
    );
    p.line(
        "transmission error r_b2 θ2 − r_b1 θ1",
        t,
        &s.transmission_error_um,
    );
    p.line("smallest drive-flank gap", t, &s.drive_gap_um);
    p.line("smallest back-flank gap", t, &s.back_gap_um);
    p.write_svg(&dir.join("transmission_error.svg"))?;
    // One panel per bearing: equal bearings' curves would hide each other.
    let mags: Vec<Vec<f64>> = bf
        .bearings
        .iter()
        .map(|b| b.transverse_magnitude_n())
        .collect();
    let mut g = Grid::new("Bearing forces on the housing (transverse magnitude)", 2);
    for (k, (b, m)) in bf.bearings.iter().zip(&mags).enumerate() {
        let mut p = LinePlot::new(&b.name, "time (s)", "force (N)");
        p.series_style_offset(k).line(&b.name, &bf.time_s, m);
        g.panel(p);
    }
    g.write_svg(&dir.join("bearing_forces.svg"))?;
    let mut g = Grid::new("Bearing forces on the housing (axial, z)", 2);
    for (k, b) in bf.bearings.iter().enumerate() {
        let mut p = LinePlot::new(&b.name, "time (s)", "force (N)");
        p.series_style_offset(k)
            .line(&b.name, &bf.time_s, &b.force_n[2]);
        g.panel(p);
    }
    g.write_svg(&dir.join("bearing_forces_axial.svg"))?;
    let fm = o.summary.mesh_frequency_hz;
    let fmax = (10.0 * fm).max(1.0);
    for (name, file, sp, unit) in [
        (
            "Gear speed spectrum (steady part)",
            "speed_spectrum.svg",
            ss,
            "°/s",
        ),
        (
            "Mesh force spectrum (steady part)",
            "force_spectrum.svg",
            fs,
            "N",
        ),
    ] {
        let k = sp
            .frequency_hz
            .iter()
            .position(|&f| f > fmax)
            .unwrap_or(sp.frequency_hz.len());
        let mut p = LinePlot::new(name, "frequency (Hz)", &format!("amplitude ({unit})"));
        p.line("amplitude", &sp.frequency_hz[..k], &sp.amplitude[..k]);
        // Every order inside the band (the largest steady peaks sit at 7-9 f_m in
        // paper 002's start-up); the value in Hz on the first only, so that the
        // labels stay short.
        for h in (1..10).filter(|&h| (h as f64) * fm < fmax) {
            let label = match h {
                1 => format!("1 f_m = {fm:.1} Hz"),
                _ => format!("{h} f_m"),
            };
            p.marker_x(h as f64 * fm, &label);
        }
        p.write_svg(&dir.join(file))?;
        // The full band, where the contact resonance shows.
        let mut p = LinePlot::new(
            &format!("{name}, full band"),
            "frequency (Hz)",
            &format!("amplitude ({unit})"),
        );
        p.line("amplitude", &sp.frequency_hz, &sp.amplitude);
        p.log_y();
        p.write_svg(&dir.join(file.replace(".svg", "_full.svg")))?;
    }
    let json = serde_json::to_value(&o.summary).map_err(|e| Error::io("summary.json", e))?;
    write_json(&dir.join("summary.json"), &json)
}
