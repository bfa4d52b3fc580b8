//! `herringbone simulate [CASE] [--json] [--out DIR]`: the lumped dynamic response.
//!
//! Without CASE it runs the built-in example (paper 000's 17/44 marine pair).

use crate::common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::pipeline::{self, SimulateOutcome};
use herringbone::report::{self, plot::LinePlot};
use herringbone::Error;
use serde_json::Value;
use std::path::Path;

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let out = pipeline::simulate(case)?;
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    let json = out.to_json()?;
    if let Some(dir) = &args.common.out {
        write_outputs(dir, &out, &json)?;
    }
    Ok(Output {
        text: text(&out, case),
        json,
    })
}

fn text(o: &SimulateOutcome, case: &Case) -> String {
    let s = &o.summary;
    let mut t = String::new();
    t.push_str(&format!("herringbone simulate: {}\n", case.file));
    t.push_str(&format!(
        "  model {} , integrator {} : {} steps ({} rejected), {} RHS evaluations, {:.3} s\n",
        o.model,
        o.integrator,
        o.counters.steps,
        o.counters.rejected,
        o.counters.rhs_evaluations,
        o.wall_time_s
    ));
    t.push_str(&format!(
        "  mesh frequency {:.2} Hz; statistics over {} kept cycles after {} discarded\n",
        o.mesh_frequency_hz, o.settings.keep_cycles, o.settings.discard_cycles
    ));
    t.push_str(&format!(
        "  RMS circumferential mesh acceleration (left pair)  {:.4} m/s²  (peak-to-peak {:.4})\n",
        s.rms_mesh_acceleration_m_s2, s.peak_to_peak_mesh_acceleration_m_s2
    ));
    t.push_str(&format!(
        "  RMS pinion axial acceleration                       {:.4} m/s²  (peak-to-peak {:.4})\n",
        s.rms_axial_acceleration_m_s2, s.peak_to_peak_axial_acceleration_m_s2
    ));
    if let Some(a) = s.rms_pinion_axial_com_acceleration_m_s2 {
        t.push_str(&format!(
            "  RMS pinion axial rigid-body acceleration (½(z̈_p1 + z̈_p2), from W₁ − W₂) {a:.4} m/s²\n"
        ));
    }
    t.push_str(&format!(
        "  dynamic mesh force: max {:.1} N, mean {:.1} N, static {:.1} N, dynamic factor {:.3}\n",
        s.max_dynamic_mesh_force_n,
        s.mean_dynamic_mesh_force_n,
        o.nominal_mesh_force_n,
        s.dynamic_factor
    ));
    t.push_str(&format!(
        "  contact loss {:.2} % of the time, back-side contact {:.2} %, DTE peak-to-peak {:.3} µm\n",
        100.0 * s.contact_loss_fraction,
        100.0 * s.back_side_contact_fraction,
        s.dte_peak_to_peak_um
    ));
    t.push_str(&match s.steady_state_period_cycles {
        0 => "  steady state: the orbit does not repeat within 8 cycles (transient, quasi-periodic or chaotic)\n".to_string(),
        k => format!("  steady state: period-{k} orbit (Poincaré points repeat every {k} mesh cycles)\n"),
    });
    let h: Vec<String> = s
        .mesh_harmonics
        .iter()
        .map(|p| format!("{} {:.3}", p.label, p.amplitude))
        .collect();
    t.push_str(&format!(
        "  mesh-acceleration harmonics (m/s²): {}\n",
        h.join(", ")
    ));
    for n in &o.notes {
        t.push_str(&format!("  note: {n}\n"));
    }
    t
}

/// CSV time series, spectrum, Poincaré points, summary.json and SVG plots.
pub fn write_outputs(dir: &Path, o: &SimulateOutcome, summary: &Value) -> Result<(), Error> {
    let r = &o.record;
    let um = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<f64>>();
    let d1 = um(&r.delta[0]);
    let d2 = um(&r.delta[1]);
    report::write_csv(
        &dir.join("time_series.csv"),
        &[
            "time_s",
            "mesh_acceleration_m_s2",
            "axial_acceleration_m_s2",
            "delta_1_um",
            "delta_2_um",
            "delta_dot_1_m_s",
            "mesh_force_1_n",
            "mesh_force_2_n",
            "mesh_stiffness_1_n_per_m",
        ],
        &[
            &r.time_s,
            &r.mesh_acceleration,
            &r.axial_acceleration,
            &d1,
            &d2,
            &r.delta_dot[0],
            &r.force[0],
            &r.force[1],
            &r.stiffness,
        ],
    )?;
    let fs = o.settings.samples_per_period as f64 * o.mesh_frequency_hz;
    let spec = herringbone::analysis::spectrum(&r.mesh_acceleration, fs)?;
    let spec_z = herringbone::analysis::spectrum(&r.axial_acceleration, fs)?;
    report::write_csv(
        &dir.join("spectrum.csv"),
        &[
            "frequency_hz",
            "mesh_acceleration_amplitude_m_s2",
            "axial_acceleration_amplitude_m_s2",
        ],
        &[&spec.frequency_hz, &spec.amplitude, &spec_z.amplitude],
    )?;
    let spp = o.settings.samples_per_period as usize;
    let pd = herringbone::analysis::poincare(&d1, spp, 0);
    let pv = herringbone::analysis::poincare(&r.delta_dot[0], spp, 0);
    let pt = herringbone::analysis::poincare(&r.time_s, spp, 0);
    report::write_csv(
        &dir.join("poincare.csv"),
        &["time_s", "delta_1_um", "delta_dot_1_m_s"],
        &[&pt, &pd, &pv],
    )?;
    report::write_json(&dir.join("summary.json"), summary)?;

    // Plots: the last 5 kept cycles of the time history, spectrum up to 8 f_m.
    let n_last = (5 * spp).min(r.time_s.len());
    let s0 = r.time_s.len() - n_last;
    let tms: Vec<f64> = r.time_s[s0..].iter().map(|t| t * 1e3).collect();
    let mut p = LinePlot::new(
        "Circumferential mesh and pinion axial acceleration (last 5 mesh cycles)",
        "time (ms)",
        "acceleration (m/s²)",
    );
    p.line("mesh (left pair)", &tms, &r.mesh_acceleration[s0..]);
    p.line("pinion axial", &tms, &r.axial_acceleration[s0..]);
    p.write_svg(&dir.join("time_history.svg"))?;

    let f_max = 8.5 * o.mesh_frequency_hz;
    let k_max = spec
        .frequency_hz
        .iter()
        .position(|&f| f > f_max)
        .unwrap_or(spec.frequency_hz.len());
    let mut p = LinePlot::new(
        "Spectrum of the mesh acceleration (Hann window)",
        "frequency (Hz)",
        "amplitude (m/s²)",
    );
    p.line(
        "mesh (left pair)",
        &spec.frequency_hz[..k_max],
        &spec.amplitude[..k_max],
    );
    p.line(
        "pinion axial",
        &spec_z.frequency_hz[..k_max],
        &spec_z.amplitude[..k_max],
    );
    for h in 1..=8 {
        p.marker_x(h as f64 * o.mesh_frequency_hz, &format!("{h}×f_m"));
    }
    p.write_svg(&dir.join("spectrum.svg"))?;

    let mut p = LinePlot::new(
        "Phase plane of the left mesh (last 5 cycles)",
        "Δ₁ (µm)",
        "dΔ₁/dt (m/s)",
    );
    p.line("orbit", &d1[s0..], &r.delta_dot[0][s0..]);
    let b = o.half_backlash_m * 1e6;
    p.marker_x(b, "+b");
    p.marker_x(-b, "−b");
    p.write_svg(&dir.join("phase_plane.svg"))?;

    let mut p = LinePlot::new(
        "Poincaré section at the mesh period",
        "Δ₁ (µm)",
        "dΔ₁/dt (m/s)",
    );
    p.points("kept cycles", &pd, &pv);
    p.write_svg(&dir.join("poincare.svg"))?;
    Ok(())
}
