//! Post-processing of a run: start-up stages, steady-speed statistics, spectra.
//!
//! Stages (papers 002/003): 1 — no tooth contact yet (the gear turns backwards
//! under the load ramp while the pinion accelerates); 2 — impacts with
//! separation; 3 — continuous contact. Stage 1 ends at the first output sample with
//! a contact force; stage 2 ends where the first full mesh period 1/f_m of
//! uninterrupted contact begins (a bounce never lasts a whole mesh period, while in
//! stage 3 the brief contact losses that larger backlash causes in steady running
//! are shorter than that). Spectra: one-sided amplitude spectra of the steady part
//! by [`herringbone_analysis::spectrum`] (periodic Hann window, amplitude-corrected
//! by 2/Σw, mean removed; see there for the DC and Nyquist bins).

use crate::config::{Drive, MultibodyConfig};
use crate::outcome::{
    BearingForceMeans, BearingForces, ForceErrorPercent, ForcePeak, SpeedPeak, StageEnds,
    StartupSeries, StartupSummary, SteadySpectrum, TheoreticalForces,
};
use herringbone_core::Result;

/// End times of stages 1 and 2 (s); `None` if the stage never ends in the run.
pub fn stages(time: &[f64], contact_force: &[f64], mesh_period: f64) -> (Option<f64>, Option<f64>) {
    let first = contact_force.iter().position(|&f| f > 0.0);
    let Some(i1) = first else {
        return (None, None);
    };
    let t1 = time[i1];
    let mut run_start: Option<usize> = None;
    for i in i1..time.len() {
        if contact_force[i] > 0.0 {
            let s = *run_start.get_or_insert(i);
            if time[i] - time[s] >= mesh_period {
                return (Some(t1), Some(time[s]));
            }
        } else {
            run_start = None;
        }
    }
    (Some(t1), None)
}

/// min, max, mean of a slice (0s for an empty one).
pub fn min_max_mean(x: &[f64]) -> (f64, f64, f64) {
    if x.is_empty() {
        return (0.0, 0.0, 0.0);
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut s = 0.0;
    for &v in x {
        lo = lo.min(v);
        hi = hi.max(v);
        s += v;
    }
    (lo, hi, s / x.len() as f64)
}

/// Largest change between consecutive samples.
pub fn largest_jump(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(0.0, f64::max)
}

impl SteadySpectrum {
    /// The one-sided amplitude spectrum of `x` sampled at interval `dt` by
    /// [`herringbone_analysis::spectrum`] (periodic Hann window, mean removed); empty
    /// for fewer than 4 samples.
    pub fn of(x: &[f64], dt: f64) -> Result<SteadySpectrum> {
        if x.len() < 4 {
            return Ok(SteadySpectrum::default());
        }
        let s = herringbone_analysis::spectrum(x, 1.0 / dt)?;
        Ok(SteadySpectrum {
            frequency_hz: s.frequency_hz,
            amplitude: s.amplitude,
        })
    }

    /// The largest amplitude within ±`tol_hz` of `f`: (frequency, amplitude).
    pub fn peak_near(&self, f: f64, tol_hz: f64) -> Option<(f64, f64)> {
        let mut best: Option<(f64, f64)> = None;
        for (fi, ai) in self.frequency_hz.iter().zip(&self.amplitude) {
            if (fi - f).abs() <= tol_hz && best.is_none_or(|b| *ai > b.1) {
                best = Some((*fi, *ai));
            }
        }
        best
    }

    /// The frequency of the largest amplitude above `f_min`.
    pub fn dominant(&self, f_min: f64) -> Option<(f64, f64)> {
        let mut best: Option<(f64, f64)> = None;
        for (fi, ai) in self.frequency_hz.iter().zip(&self.amplitude) {
            if *fi >= f_min && best.is_none_or(|b| *ai > b.1) {
                best = Some((*fi, *ai));
            }
        }
        best
    }
}

/// The steady-part statistics of a run and its spectra.
pub struct Steady {
    /// The summary; the step counters, geometry and wall time are filled in by the caller.
    pub summary: StartupSummary,
    pub stages: StageEnds,
    pub speed_spectrum: SteadySpectrum,
    pub force_spectrum: SteadySpectrum,
}

/// 100 (sim − theory) / theory (0 where the theory is 0).
fn pct(sim: f64, theory: f64) -> f64 {
    if theory != 0.0 {
        100.0 * (sim - theory) / theory
    } else {
        0.0
    }
}

/// RMS of `x[i0..]` (0 for an empty window).
fn rms_from(x: &[f64], i0: usize) -> f64 {
    let w = &x[i0.min(x.len())..];
    if w.is_empty() {
        return 0.0;
    }
    (w.iter().map(|v| v * v).sum::<f64>() / w.len() as f64).sqrt()
}

/// Stages, steady statistics (from `multibody.steady_start_s`, or the end of the
/// ramps and of stage 2), spectra and the comparison with `theory`. `fm` is the mesh
/// frequency (Hz), `dt` the output interval (s).
pub fn summarize(
    s: &StartupSeries,
    bearings: &BearingForces,
    cfg: &MultibodyConfig,
    fm: f64,
    dt: f64,
    theory: TheoreticalForces,
) -> Result<Steady> {
    let mesh_period = if fm > 0.0 { 1.0 / fm } else { cfg.end_time };
    let (st1, st2) = stages(&s.time, &s.total_normal, mesh_period);
    let ramps_end = match cfg.drive {
        Drive::Speed(r) | Drive::Torque(r) => r.end,
    }
    .max(cfg.load.end);
    let default_start = ramps_end.max(st2.unwrap_or(ramps_end));
    let mut steady_start = cfg.steady_start.unwrap_or(default_start);
    // Keep at least a tenth of the run for the statistics.
    if steady_start > 0.9 * cfg.end_time {
        steady_start = 0.9 * cfg.end_time;
    }
    let i0 = s.time.iter().position(|&t| t >= steady_start).unwrap_or(0);
    let w = |v: &Vec<f64>| -> Vec<f64> { v[i0..].to_vec() };
    let (_, _, mt) = min_max_mean(&s.total_tangential[i0..]);
    let (_, _, mr) = min_max_mean(&s.total_radial[i0..]);
    let (_, _, mn) = min_max_mean(&s.total_normal[i0..]);
    let (_, _, ma) = min_max_mean(&s.axial_resultant[i0..]);
    let mut ax_half = 0.0;
    let mut peak_half = 0.0f64;
    for h in 0..2 {
        let abs: Vec<f64> = s.axial[h][i0..].iter().map(|v| v.abs()).collect();
        let (_, hi, mean) = min_max_mean(&abs);
        ax_half += 0.5 * mean;
        peak_half = peak_half.max(hi);
    }
    let speed = w(&s.gear_speed_deg_s);
    let force = w(&s.total_normal);
    let (smin, smax, smean) = min_max_mean(&speed);
    let (fmin, fmax, _) = min_max_mean(&force);
    let separated = force.iter().filter(|&&f| f <= 0.0).count() as f64 / force.len().max(1) as f64;
    // The start-up phase: the ramps and the impacts (stage 2), whichever lasts longer.
    let startup_end = st2.unwrap_or(cfg.end_time).max(ramps_end);
    let startup_peak = s
        .time
        .iter()
        .zip(&s.total_normal)
        .filter(|(t, _)| **t <= startup_end)
        .map(|(_, f)| *f)
        .fold(0.0, f64::max);
    let pairs: Vec<f64> = (i0..s.time.len())
        .map(|i| s.pairs[0][i] + s.pairs[1][i])
        .collect();
    let (_, _, mpairs) = min_max_mean(&pairs);
    let mut mean_bearing = [0.0; 4];
    for (mb, b) in mean_bearing.iter_mut().zip(&bearings.bearings) {
        let f = &b.force_n;
        let m: Vec<f64> = (i0..s.time.len())
            .map(|i| (f[0][i].powi(2) + f[1][i].powi(2) + f[2][i].powi(2)).sqrt())
            .collect();
        *mb = min_max_mean(&m).2;
    }
    let speed_spectrum = SteadySpectrum::of(&speed, dt)?;
    let force_spectrum = SteadySpectrum::of(&force, dt)?;
    let df = 1.0 / (speed.len().max(1) as f64 * dt);
    let peaks = |sp: &SteadySpectrum| -> Vec<(usize, f64, f64)> {
        (1..=5)
            .filter_map(|k| sp.peak_near(k as f64 * fm, 1.5 * df))
            .enumerate()
            .map(|(k, (f, a))| (k + 1, f, a))
            .collect()
    };
    let dynamic_factor = if mn > 0.0 { fmax / mn } else { 0.0 };
    let end = cfg.end_time;
    let summary = StartupSummary {
        model: "multibody".into(),
        integrator: "bdf".into(),
        steps: 0,
        rhs_evaluations: 0,
        error_rejections: 0,
        newton_failures: 0,
        jacobian_evaluations: 0,
        lu_decompositions: 0,
        wall_time_s: 0.0,
        mesh_frequency_hz: fm,
        rms_mesh_acceleration_m_s2: rms_from(&s.mesh_acceleration_m_s2, i0),
        rms_axial_acceleration_m_s2: rms_from(&s.pinion_axial_acceleration_m_s2, i0),
        max_dynamic_mesh_force_n: fmax,
        dynamic_factor,
        contact_loss_fraction: separated,
        mean_tangential_force_n: mt,
        mean_radial_force_n: mr,
        mean_axial_force_per_half_n: ax_half,
        mean_normal_force_n: mn,
        mean_axial_resultant_n: ma,
        startup_peak_mesh_force_n: startup_peak,
        stage1_end_s: st1.unwrap_or(end),
        stage2_end_s: st2.unwrap_or(end),
        stage2_ended: st2.is_some(),
        steady_speed_min_deg_s: smin,
        steady_speed_max_deg_s: smax,
        steady_mesh_force_min_n: fmin,
        steady_mesh_force_max_n: fmax,
        steady_start_s: s.time[i0],
        steady_speed_mean_deg_s: smean,
        steady_speed_range_deg_s: smax - smin,
        steady_speed_largest_jump_deg_s: largest_jump(&speed),
        steady_mesh_force_fluctuation_n: fmax - fmin,
        separated_fraction: separated,
        mean_pairs_in_contact: mpairs,
        peak_axial_force_per_half_n: peak_half,
        axial_resultant_percent_of_half_peak: if peak_half > 0.0 {
            100.0 * ma.abs() / peak_half
        } else {
            0.0
        },
        center_distance_mm: 0.0,
        normal_backlash_mm: 0.0,
        transverse_backlash_mm: 0.0,
        theoretical_forces: theory,
        force_error_percent: ForceErrorPercent {
            tangential: pct(mt, theory.tangential_n),
            radial: pct(mr, theory.radial_n),
            axial_per_half: pct(ax_half, theory.axial_per_half_n),
            normal: pct(mn, theory.normal_n),
        },
        mean_bearing_force_n: BearingForceMeans {
            pinion_a: mean_bearing[0],
            pinion_b: mean_bearing[1],
            gear_a: mean_bearing[2],
            gear_b: mean_bearing[3],
        },
        speed_spectrum_peaks: peaks(&speed_spectrum)
            .into_iter()
            .map(|(harmonic, frequency_hz, amplitude_deg_s)| SpeedPeak {
                harmonic,
                frequency_hz,
                amplitude_deg_s,
            })
            .collect(),
        force_spectrum_peaks: peaks(&force_spectrum)
            .into_iter()
            .map(|(harmonic, frequency_hz, amplitude_n)| ForcePeak {
                harmonic,
                frequency_hz,
                amplitude_n,
            })
            .collect(),
        speed_dominant_frequency_hz: speed_spectrum.dominant(0.5 * fm).map_or(0.0, |p| p.0),
        force_dominant_frequency_hz: force_spectrum.dominant(0.5 * fm).map_or(0.0, |p| p.0),
    };
    Ok(Steady {
        summary,
        stages: StageEnds {
            stage1_end_s: st1,
            stage2_end_s: st2,
        },
        speed_spectrum,
        force_spectrum,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stage_detection_on_a_synthetic_record() {
        // 0–0.01 s no contact, 0.01–0.03 s bouncing (contact every other ms), then contact.
        let dt = 1e-4;
        let time: Vec<f64> = (0..5000).map(|i| i as f64 * dt).collect();
        let f: Vec<f64> = time
            .iter()
            .map(|&t| {
                if t < 0.01 {
                    0.0
                } else if t < 0.03 {
                    if ((t * 1000.0) as i64) % 2 == 0 {
                        5.0
                    } else {
                        0.0
                    }
                } else {
                    100.0
                }
            })
            .collect();
        let (s1, s2) = stages(&time, &f, 1.0 / 48.0);
        assert!((s1.unwrap() - 0.01).abs() < 1.5 * dt);
        assert!((s2.unwrap() - 0.03).abs() < 1.5 * dt, "{s2:?}");
        let (a, b) = stages(&time, &vec![0.0; 5000], 0.02);
        assert!(a.is_none() && b.is_none());
    }

    #[test]
    fn spectrum_recovers_a_sine_amplitude_and_frequency() {
        let dt = 5e-5;
        let x: Vec<f64> = (0..8000)
            .map(|i| 3.0 + 2.0 * (2.0 * std::f64::consts::PI * 48.0 * i as f64 * dt).sin())
            .collect();
        let s = SteadySpectrum::of(&x, dt).unwrap();
        let (f, a) = s.dominant(1.0).unwrap();
        // Resolution 1/(N dt) = 2.5 Hz; Hann scalloping loss ≤ 15 % off-bin (48 Hz is
        // 19.2 bins: 0.2 bin off, loss ≈ 1.6 %).
        assert!((f - 48.0).abs() <= 2.5, "{f}");
        assert!((a - 2.0).abs() < 0.05 * 2.0, "{a}");
    }
}
