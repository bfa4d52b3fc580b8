//! `herringbone simulate` with `[model] kind = "multibody"`: start-up with geometric
//! tooth contact and backlash (papers 001–003's Adams model), see
//! `herringbone_multibody`.
//!
//! `--json`: the keys of docs/interface.md (the `simulate` keys and the multibody
//! block) plus step statistics, theory comparison and spectral peaks. `--out DIR`:
//! `time_series.csv`, `bearing_forces.csv` (for the housing response),
//! `spectra.csv`, one SVG per result and `summary.json`.

use crate::cmd::simulate::Args;
use crate::common::Output;
use herringbone::case::Case;
use herringbone::multibody::{Simulation, BEARINGS};
use herringbone::report::plot::LinePlot;
use herringbone::report::{num, write_csv, write_json};
use herringbone::Error;
use serde_json::{Map, Value};
use std::path::Path;

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "multibody {bar:40} {percent:>3}% t = {msg} s  ({elapsed})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut last = 0u64;
    let sim = herringbone::multibody::simulate(&case.text, &case.file, |t, end| {
        let p = ((t / end) * 1000.0) as u64;
        if p > last {
            last = p;
            bar.set_position(p);
            bar.set_message(format!("{t:.4}"));
        }
    });
    bar.finish_and_clear();
    let sim = sim?;
    for w in &sim.pair.warnings {
        eprintln!("warning: {w}");
    }
    let json = summary_json(&sim)?;
    if let Some(dir) = &args.common.out {
        write_outputs(dir, &sim, &json)?;
    }
    Ok(Output {
        text: text(&sim),
        json,
    })
}

fn put(m: &mut Map<String, Value>, key: &str, v: f64) -> Result<(), Error> {
    m.insert(key.to_string(), num(key, v)?);
    Ok(())
}

fn pct(sim: f64, theory: f64) -> f64 {
    if theory != 0.0 {
        100.0 * (sim - theory) / theory
    } else {
        0.0
    }
}

/// RMS of a series over the steady part (from `steady_start_s`).
fn steady_rms(sim: &Simulation, x: &[f64]) -> f64 {
    let i0 = sim
        .series
        .time
        .iter()
        .position(|&t| t >= sim.summary.steady_start_s)
        .unwrap_or(0);
    let w = &x[i0.min(x.len())..];
    if w.is_empty() {
        return 0.0;
    }
    (w.iter().map(|v| v * v).sum::<f64>() / w.len() as f64).sqrt()
}

/// The `simulate --json` object of the multibody model.
pub fn summary_json(sim: &Simulation) -> Result<Value, Error> {
    let s = &sim.summary;
    let th = &sim.theory;
    let end = sim.config.end_time;
    let mut m = Map::new();
    m.insert("model".into(), Value::String("multibody".into()));
    m.insert("integrator".into(), Value::String("bdf".into()));
    m.insert("steps".into(), Value::from(sim.stats.steps));
    m.insert(
        "rhs_evaluations".into(),
        Value::from(sim.stats.rhs_evaluations),
    );
    put(&mut m, "wall_time_s", sim.wall_time_s)?;
    put(&mut m, "mesh_frequency_hz", s.mesh_frequency_hz)?;
    put(
        &mut m,
        "rms_mesh_acceleration_m_s2",
        // The mesh approach r_b2 ω̇₂ − r_b1 ω̇₁ + n·(a₂ − a₁) along the line of action.
        steady_rms(sim, &sim.series.mesh_acceleration_m_s2),
    )?;
    // Pinion centre's axial acceleration over the steady part: 0 on revolute joints
    // (they hold it axially); with bushings the pinion floats on its axial stiffness.
    put(
        &mut m,
        "rms_axial_acceleration_m_s2",
        steady_rms(sim, &sim.series.pinion_axial_acceleration_m_s2),
    )?;
    put(
        &mut m,
        "max_dynamic_mesh_force_n",
        s.steady_mesh_force_max_n,
    )?;
    put(
        &mut m,
        "dynamic_factor",
        if s.mean_normal_force_n > 0.0 {
            s.steady_mesh_force_max_n / s.mean_normal_force_n
        } else {
            0.0
        },
    )?;
    put(&mut m, "contact_loss_fraction", s.separated_fraction)?;
    put(&mut m, "mean_tangential_force_n", s.mean_tangential_force_n)?;
    put(&mut m, "mean_radial_force_n", s.mean_radial_force_n)?;
    put(
        &mut m,
        "mean_axial_force_per_half_n",
        s.mean_axial_force_per_half_n,
    )?;
    put(&mut m, "mean_normal_force_n", s.mean_normal_force_n)?;
    put(&mut m, "mean_axial_resultant_n", s.mean_axial_resultant_n)?;
    put(
        &mut m,
        "startup_peak_mesh_force_n",
        s.startup_peak_mesh_force_n,
    )?;
    put(&mut m, "stage1_end_s", s.stage1_end_s.unwrap_or(end))?;
    put(&mut m, "stage2_end_s", s.stage2_end_s.unwrap_or(end))?;
    m.insert("stage2_ended".into(), Value::Bool(s.stage2_end_s.is_some()));
    put(&mut m, "steady_speed_min_deg_s", s.steady_speed_min_deg_s)?;
    put(&mut m, "steady_speed_max_deg_s", s.steady_speed_max_deg_s)?;
    put(&mut m, "steady_mesh_force_min_n", s.steady_mesh_force_min_n)?;
    put(&mut m, "steady_mesh_force_max_n", s.steady_mesh_force_max_n)?;
    // Beside the interface keys.
    put(&mut m, "steady_start_s", s.steady_start_s)?;
    put(&mut m, "steady_speed_mean_deg_s", s.steady_speed_mean_deg_s)?;
    put(
        &mut m,
        "steady_speed_range_deg_s",
        s.steady_speed_max_deg_s - s.steady_speed_min_deg_s,
    )?;
    put(
        &mut m,
        "steady_speed_largest_jump_deg_s",
        s.steady_speed_largest_jump_deg_s,
    )?;
    put(
        &mut m,
        "steady_mesh_force_fluctuation_n",
        s.steady_mesh_force_max_n - s.steady_mesh_force_min_n,
    )?;
    put(&mut m, "separated_fraction", s.separated_fraction)?;
    put(&mut m, "mean_pairs_in_contact", s.mean_pairs_in_contact)?;
    put(
        &mut m,
        "peak_axial_force_per_half_n",
        s.peak_axial_force_per_half_n,
    )?;
    put(
        &mut m,
        "axial_resultant_percent_of_half_peak",
        if s.peak_axial_force_per_half_n > 0.0 {
            100.0 * s.mean_axial_resultant_n.abs() / s.peak_axial_force_per_half_n
        } else {
            0.0
        },
    )?;
    put(&mut m, "center_distance_mm", sim.pair.center_distance * 1e3)?;
    put(&mut m, "normal_backlash_mm", sim.pair.normal_backlash * 1e3)?;
    put(
        &mut m,
        "transverse_backlash_mm",
        sim.transverse_backlash * 1e3,
    )?;
    m.insert(
        "error_rejections".into(),
        Value::from(sim.stats.error_rejections),
    );
    m.insert(
        "newton_failures".into(),
        Value::from(sim.stats.newton_failures),
    );
    m.insert(
        "jacobian_evaluations".into(),
        Value::from(sim.stats.jacobian_evaluations),
    );
    m.insert(
        "lu_decompositions".into(),
        Value::from(sim.stats.lu_decompositions),
    );
    let mut t = Map::new();
    put(&mut t, "tangential_n", th.tangential)?;
    put(&mut t, "radial_n", th.radial)?;
    put(&mut t, "axial_per_half_n", th.axial_per_half)?;
    put(&mut t, "normal_n", th.normal)?;
    m.insert("theoretical_forces".into(), Value::Object(t));
    let mut e = Map::new();
    put(
        &mut e,
        "tangential",
        pct(s.mean_tangential_force_n, th.tangential),
    )?;
    put(&mut e, "radial", pct(s.mean_radial_force_n, th.radial))?;
    put(
        &mut e,
        "axial_per_half",
        pct(s.mean_axial_force_per_half_n, th.axial_per_half),
    )?;
    put(&mut e, "normal", pct(s.mean_normal_force_n, th.normal))?;
    m.insert("force_error_percent".into(), Value::Object(e));
    let mut b = Map::new();
    for (j, name) in BEARINGS.iter().enumerate() {
        put(&mut b, name, s.mean_bearing_force_n[j])?;
    }
    m.insert("mean_bearing_force_n".into(), Value::Object(b));
    let peaks = |p: &[(f64, f64)], unit: &str| -> Result<Value, Error> {
        let mut v = Vec::new();
        for (k, (f, a)) in p.iter().enumerate() {
            let mut o = Map::new();
            o.insert("harmonic".into(), Value::from(k + 1));
            put(&mut o, "frequency_hz", *f)?;
            put(&mut o, &format!("amplitude_{unit}"), *a)?;
            v.push(Value::Object(o));
        }
        Ok(Value::Array(v))
    };
    m.insert(
        "speed_spectrum_peaks".into(),
        peaks(&s.speed_peaks, "deg_s")?,
    );
    m.insert("force_spectrum_peaks".into(), peaks(&s.force_peaks, "n")?);
    put(&mut m, "speed_dominant_frequency_hz", s.speed_dominant_hz)?;
    put(&mut m, "force_dominant_frequency_hz", s.force_dominant_hz)?;
    Ok(Value::Object(m))
}

fn text(sim: &Simulation) -> String {
    let s = &sim.summary;
    let th = &sim.theory;
    let st = |v: Option<f64>| v.map_or("not reached".to_string(), |t| format!("{t:.4} s"));
    let mut o = String::new();
    o +=
        "herringbone simulate — contact multibody model (rigid gears, IMPACT tooth contact, BDF)\n";
    o += &format!(
        "  centre distance {:.4} mm, normal backlash {:.4} mm, mesh frequency {:.2} Hz\n",
        sim.pair.center_distance * 1e3,
        sim.pair.normal_backlash * 1e3,
        s.mesh_frequency_hz
    );
    o += &format!(
        "  integrator: BDF, {} steps ({} rejected), {} f-evaluations, {:.2} s wall\n",
        sim.stats.steps,
        sim.stats.error_rejections + sim.stats.newton_failures,
        sim.stats.rhs_evaluations,
        sim.wall_time_s
    );
    o += &format!(
        "  start-up: stage 1 ends {}, stage 2 ends {}, peak mesh force {:.1} N\n",
        st(s.stage1_end_s),
        st(s.stage2_end_s),
        s.startup_peak_mesh_force_n
    );
    o += &format!("  steady part from {:.4} s:\n", s.steady_start_s);
    o += &format!(
        "    gear speed {:.2} … {:.2} °/s (range {:.2}, mean {:.2})\n",
        s.steady_speed_min_deg_s,
        s.steady_speed_max_deg_s,
        s.steady_speed_max_deg_s - s.steady_speed_min_deg_s,
        s.steady_speed_mean_deg_s
    );
    o += &format!(
        "    mesh force {:.1} … {:.1} N, separated {:.2} % of the time\n",
        s.steady_mesh_force_min_n,
        s.steady_mesh_force_max_n,
        100.0 * s.separated_fraction
    );
    o += "    mean forces (simulation / theory):\n";
    for (name, a, b) in [
        ("tangential", s.mean_tangential_force_n, th.tangential),
        ("radial", s.mean_radial_force_n, th.radial),
        (
            "axial per half",
            s.mean_axial_force_per_half_n,
            th.axial_per_half,
        ),
        ("normal", s.mean_normal_force_n, th.normal),
    ] {
        o += &format!(
            "      {name:<15} {a:9.3} N / {b:9.3} N ({:+.2} %)\n",
            pct(a, b)
        );
    }
    o += &format!(
        "    axial resultant {:.4} N ({:.3} % of one half's peak {:.2} N)\n",
        s.mean_axial_resultant_n,
        if s.peak_axial_force_per_half_n > 0.0 {
            100.0 * s.mean_axial_resultant_n.abs() / s.peak_axial_force_per_half_n
        } else {
            0.0
        },
        s.peak_axial_force_per_half_n
    );
    o += &format!(
        "    tooth pairs in contact (both halves): {:.2} on average\n",
        s.mean_pairs_in_contact
    );
    o += "    mean bearing forces (magnitude):";
    for (j, b) in BEARINGS.iter().enumerate() {
        o += &format!(" {b} {:.1} N", s.mean_bearing_force_n[j]);
    }
    o += "\n";
    if let Some((f, _)) = s.speed_peaks.first() {
        o += &format!(
            "    speed spectrum: peak near f_m at {f:.2} Hz, dominant {:.1} Hz\n",
            s.speed_dominant_hz
        );
    }
    o
}

fn write_outputs(dir: &Path, sim: &Simulation, json: &Value) -> Result<(), Error> {
    let s = &sim.series;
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
    let mut names: Vec<String> = vec!["time_s".into()];
    let mut cols: Vec<&[f64]> = vec![t];
    for (j, b) in BEARINGS.iter().enumerate() {
        for (c, ax) in ["fx", "fy", "fz"].iter().enumerate() {
            names.push(format!("{b}_{ax}_n"));
            cols.push(&s.bearing[j][c]);
        }
    }
    let refs: Vec<&str> = names.iter().map(|n| n.as_str()).collect();
    write_csv(&dir.join("bearing_forces.csv"), &refs, &cols)?;
    write_csv(
        &dir.join("spectra.csv"),
        &[
            "frequency_hz",
            "gear_speed_amplitude_deg_s",
            "mesh_force_amplitude_n",
        ],
        &[
            &sim.speed_spectrum.frequency_hz,
            &sim.speed_spectrum.amplitude,
            &sim.force_spectrum.amplitude[..sim
                .speed_spectrum
                .amplitude
                .len()
                .min(sim.force_spectrum.amplitude.len())],
        ],
    )?;
    let sm = &sim.summary;
    let stage_marks = |p: &mut LinePlot| {
        if let Some(t1) = sm.stage1_end_s {
            p.marker_x(t1, "end of stage 1");
        }
        if let Some(t2) = sm.stage2_end_s {
            p.marker_x(t2, "end of stage 2");
        }
    };
    let mut p = LinePlot::new("Driven gear speed", "time (s)", "speed (°/s)");
    p.line("gear", t, &s.gear_speed_deg_s);
    let nominal: Vec<f64> = s
        .pinion_speed_deg_s
        .iter()
        .map(|w| w * sim.pair.pinion.teeth as f64 / sim.pair.gear.teeth as f64)
        .collect();
    p.line("pinion speed × z1/z2", t, &nominal);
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
    p.line("left half", t, &s.normal[0]);
    p.line("right half", t, &s.normal[1]);
    stage_marks(&mut p);
    p.write_svg(&dir.join("mesh_force.svg"))?;
    let mut p = LinePlot::new("Mesh force components on the gear", "time (s)", "force (N)");
    p.line("tangential (total)", t, &s.total_tangential);
    p.line("radial (total)", t, &s.total_radial);
    p.line("tangential left half", t, &s.tangential[0]);
    p.line("tangential right half", t, &s.tangential[1]);
    p.line("radial left half", t, &s.radial[0]);
    p.line("radial right half", t, &s.radial[1]);
    p.line("axial left half", t, &s.axial[0]);
    p.line("axial right half", t, &s.axial[1]);
    p.line("axial resultant", t, &s.axial_resultant);
    p.write_svg(&dir.join("mesh_force_components.svg"))?;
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
    let mut p = LinePlot::new(
        "Bearing forces on the housing (transverse magnitude)",
        "time (s)",
        "force (N)",
    );
    let mags: Vec<Vec<f64>> = (0..4)
        .map(|j| {
            (0..t.len())
                .map(|i| s.bearing[j][0][i].hypot(s.bearing[j][1][i]))
                .collect()
        })
        .collect();
    for (j, b) in BEARINGS.iter().enumerate() {
        p.line(b, t, &mags[j]);
    }
    p.write_svg(&dir.join("bearing_forces.svg"))?;
    let mut p = LinePlot::new(
        "Bearing forces on the housing (axial, z)",
        "time (s)",
        "force (N)",
    );
    for (j, b) in BEARINGS.iter().enumerate() {
        p.line(b, t, &s.bearing[j][2]);
    }
    p.write_svg(&dir.join("bearing_forces_axial.svg"))?;
    let fm = sm.mesh_frequency_hz;
    let fmax = (10.0 * fm).max(1.0);
    for (name, file, sp, unit) in [
        (
            "Gear speed spectrum (steady part)",
            "speed_spectrum.svg",
            &sim.speed_spectrum,
            "°/s",
        ),
        (
            "Mesh force spectrum (steady part)",
            "force_spectrum.svg",
            &sim.force_spectrum,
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
        for h in 1..=5 {
            p.marker_x(h as f64 * fm, &format!("{h} f_m = {:.1} Hz", h as f64 * fm));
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
    write_json(&dir.join("summary.json"), json)
}
