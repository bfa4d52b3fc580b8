//! Text, CSV and SVG of a lumped simulation ([`SimulateOutcome`]):
//! `time_series.csv`, `spectrum.csv`, `poincare.csv`, `summary.json`,
//! `shaft_orders.csv` (with `[deviations]`: the lines at the shaft orders),
//! `time_history.svg` (last 5 kept cycles), `spectrum.svg` (to 8.5 f_m),
//! `phase_plane.svg` and `poincare.svg`.

use crate::plot::LinePlot;
use crate::{write_csv, write_json};
use herringbone_core::{Error, Result};
use herringbone_dynamics::SimulateOutcome;
use std::path::Path;

/// The human-readable summary.
pub fn text(o: &SimulateOutcome) -> String {
    let s = &o.summary;
    let mut t = String::new();
    t.push_str(&format!("herringbone simulate: {}\n", o.source));
    t.push_str(&format!(
        "  model {} , integrator {} : {} steps ({} rejected), {} RHS evaluations, {:.3} s\n",
        s.model, s.integrator, s.steps, s.rejected_steps, s.rhs_evaluations, s.wall_time_s
    ));
    t.push_str(&format!(
        "  mesh frequency {:.2} Hz; statistics over {} kept cycles after {} discarded\n",
        s.mesh_frequency_hz, s.keep_cycles, s.discard_cycles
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
        s.static_mesh_force_n,
        s.dynamic_factor
    ));
    if let (Some(p), Some(g), Some(a), Some(n)) = (
        s.peak_bearing_force_pinion_n,
        s.peak_bearing_force_gear_n,
        s.peak_axial_bearing_force_gear_n,
        s.peak_net_axial_bearing_force_gear_n,
    ) {
        t.push_str(&format!(
            "  peak bearing force (k_b x + c_b ẋ, one half's bearing): line of action pinion {p:.1} N, gear {g:.1} N; axial gear {a:.1} N (net on the gear {n:.1} N)\n"
        ));
    }
    t.push_str(&format!(
        "  contact loss {:.2} % of the time, back-side contact {:.2} %, DTE peak-to-peak {:.3} µm\n",
        100.0 * s.contact_loss_fraction,
        100.0 * s.back_side_contact_fraction,
        s.dte_peak_to_peak_um
    ));
    let o_ = &s.orbit;
    let d: Vec<String> = o_
        .return_distances
        .iter()
        .map(|d| format!("{d:.1e}"))
        .collect();
    t.push_str(&match (o_.kind.as_str(), o_.period_cycles) {
        ("periodic", Some(k)) => format!(
            "  steady state: period-{k} orbit (Poincaré points repeat every {k} mesh cycles within {:.0e} of the orbit's size)\n",
            o_.tolerance
        ),
        ("quasi_periodic", _) => "  steady state: quasi-periodic (not periodic within 8 cycles; the Poincaré points lie on a curve)\n".to_string(),
        ("transient", _) => "  steady state: not reached (the Poincaré points still converge: keep more cycles)\n".to_string(),
        _ => "  steady state: chaotic (not periodic within 8 cycles; the Poincaré points fill an area)\n".to_string(),
    });
    t.push_str(&format!(
        "    return distances after 1..{} cycles over the last {} (relative to the orbit's size): {}\n",
        d.len(),
        o_.cycles,
        d.join(", ")
    ));
    let h: Vec<String> = s
        .mesh_harmonics
        .iter()
        .map(|p| {
            format!(
                "{}×f_m {:.3}",
                p.harmonic, p.mesh_acceleration_amplitude_m_s2
            )
        })
        .collect();
    t.push_str(&format!(
        "  mesh-acceleration harmonics (m/s²): {}\n",
        h.join(", ")
    ));
    let peaks: Vec<String> = s
        .largest_spectrum_peaks
        .iter()
        .map(|p| {
            let order = if (p.mesh_order - p.mesh_order.round()).abs() < 0.01 {
                format!("{}", p.mesh_order.round())
            } else {
                format!("{:.2}", p.mesh_order)
            };
            format!("{order}×f_m {:.3}", p.mesh_acceleration_amplitude_m_s2)
        })
        .collect();
    t.push_str(&format!(
        "  largest mesh-acceleration peaks (m/s²): {}\n",
        peaks.join(", ")
    ));
    if let Some(lines) = &s.shaft_orders {
        // Deviations per tooth: the lines at the shaft orders, largest first per shaft.
        for shaft in ["pinion", "gear"] {
            let mut v: Vec<_> = lines.iter().filter(|l| l.shaft == shaft).collect();
            v.sort_by(|a, b| {
                b.mesh_acceleration_amplitude_m_s2
                    .total_cmp(&a.mesh_acceleration_amplitude_m_s2)
            });
            let txt: Vec<String> = v
                .iter()
                .take(6)
                .map(|l| format!("{} {:.3}", l.label, l.mesh_acceleration_amplitude_m_s2))
                .collect();
            if !txt.is_empty() {
                t.push_str(&format!(
                    "  shaft orders of the {shaft} (m/s², largest first): {}\n",
                    txt.join(", ")
                ));
            }
        }
    }
    for n in &o.notes {
        t.push_str(&format!("  note: {n}\n"));
    }
    t
}

fn um(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x * 1e6).collect()
}

/// Write the CSV time series, spectrum, Poincaré points, `summary.json` and the
/// SVG plots into `dir`.
pub fn write(dir: &Path, o: &SimulateOutcome) -> Result<()> {
    let r = &o.record;
    let d1 = um(&r.delta[0]);
    let d2 = um(&r.delta[1]);
    write_csv(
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
    let sp = &o.spectra;
    write_csv(
        &dir.join("spectrum.csv"),
        &[
            "frequency_hz",
            "mesh_acceleration_amplitude_m_s2",
            "axial_acceleration_amplitude_m_s2",
        ],
        &[
            &sp.frequency_hz,
            &sp.mesh_acceleration_amplitude_m_s2,
            &sp.axial_acceleration_amplitude_m_s2,
        ],
    )?;
    if let Some(lines) = &o.summary.shaft_orders {
        // Shaft-order lines (deviations per tooth); labels in summary.json.
        let col = |f: &dyn Fn(&herringbone_dynamics::simulate::ShaftOrderLine) -> f64| {
            lines.iter().map(f).collect::<Vec<f64>>()
        };
        let shaft = col(&|l| if l.shaft == "pinion" { 1.0 } else { 2.0 });
        let n = col(&|l| l.mesh_harmonic as f64);
        let k = col(&|l| l.sideband as f64);
        let f = col(&|l| l.frequency_hz);
        let a = col(&|l| l.mesh_acceleration_amplitude_m_s2);
        write_csv(
            &dir.join("shaft_orders.csv"),
            &[
                "shaft_1_pinion_2_gear",
                "mesh_harmonic",
                "shaft_order_sideband",
                "frequency_hz",
                "mesh_acceleration_amplitude_m_s2",
            ],
            &[&shaft, &n, &k, &f, &a],
        )?;
    }
    let pd = um(&o.poincare.delta_1_m);
    let pv = &o.poincare.delta_dot_1_m_s;
    write_csv(
        &dir.join("poincare.csv"),
        &["time_s", "delta_1_um", "delta_dot_1_m_s"],
        &[&o.poincare.time_s, &pd, pv],
    )?;
    let summary =
        serde_json::to_value(&o.summary).map_err(|e| Error::io(dir.join("summary.json"), e))?;
    write_json(&dir.join("summary.json"), &summary)?;

    // Plots: the last 5 kept cycles of the time history, the spectrum over the
    // listed peaks.
    let f_m = o.summary.mesh_frequency_hz;
    let spp = o.settings.samples_per_period as usize;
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

    // The band reaches the largest peaks the summary lists (at least 8 orders), so
    // that each listed peak is on the plot with its order marked; 40 orders at most.
    let orders = o
        .summary
        .largest_spectrum_peaks
        .iter()
        .map(|p| p.mesh_order)
        .filter(|m| m.is_finite())
        .fold(8.0_f64, f64::max)
        .round()
        .min(40.0) as usize;
    let f_max = (orders as f64 + 0.5) * f_m;
    let k_max = sp
        .frequency_hz
        .iter()
        .position(|&f| f > f_max)
        .unwrap_or(sp.frequency_hz.len());
    let mut p = LinePlot::new(
        "Spectrum of the mesh acceleration (Hann window)",
        "frequency (Hz)",
        "amplitude (m/s²)",
    );
    p.line(
        "mesh (left pair)",
        &sp.frequency_hz[..k_max],
        &sp.mesh_acceleration_amplitude_m_s2[..k_max],
    );
    p.line(
        "pinion axial",
        &sp.frequency_hz[..k_max],
        &sp.axial_acceleration_amplitude_m_s2[..k_max],
    );
    for h in 1..=orders {
        p.marker_x(h as f64 * f_m, &format!("{h}×f_m"));
    }
    p.write_svg(&dir.join("spectrum.svg"))?;

    let mut p = LinePlot::new(
        "Phase plane of the left mesh (last 5 cycles)",
        "Δ₁ (µm)",
        "dΔ₁/dt (mm/s)",
    );
    let v_mm_s: Vec<f64> = r.delta_dot[0][s0..].iter().map(|v| v * 1e3).collect();
    p.line("orbit", &d1[s0..], &v_mm_s);
    let b = o.half_backlash_m * 1e6;
    p.marker_x(b, "+b");
    p.marker_x(-b, "−b");
    p.write_svg(&dir.join("phase_plane.svg"))?;

    let mut p = LinePlot::new(
        "Poincaré section at the mesh period",
        "Δ₁ (µm)",
        "dΔ₁/dt (mm/s)",
    );
    // The last cycle's orbit under the points: the axes take the orbit's scale,
    // so a period-1 fixed point is one dot on it, not a rounding-sized cloud.
    let s1 = r.time_s.len().saturating_sub(spp);
    let orbit_v_mm_s: Vec<f64> = r.delta_dot[0][s1..].iter().map(|v| v * 1e3).collect();
    p.line("orbit (last cycle)", &d1[s1..], &orbit_v_mm_s);
    let pv_mm_s: Vec<f64> = pv.iter().map(|v| v * 1e3).collect();
    p.points("kept cycles", &pd, &pv_mm_s);
    p.write_svg(&dir.join("poincare.svg"))?;
    Ok(())
}
