//! The lumped dynamic response of a case: parameters ([`crate::params`]) → model
//! (12-DOF, 6-DOF or torsional, optionally nondimensional) → integration over the
//! discarded and kept mesh cycles ([`crate::sim`]) → statistics of the kept
//! cycles ([`SimulateSummary`]: RMS and peak-to-peak accelerations, dynamic
//! factor W_max / W_static, contact-loss and back-side fractions, DTE
//! peak-to-peak, the Poincaré period, the mesh harmonics of the Hann spectrum).
//!
//! [`SimulateOutcome`] holds the summary (its serialisation is `simulate --json`),
//! the time series, the spectra and the Poincaré section the report renders.

use crate::bearing::{BearingStats, Direction};
use crate::nondim::Nondim;
use crate::params::{self, right_on_common_phase, Upstream};
use crate::settings::{DynamicsSettings, ModelKind};
use crate::sim::{self, Atol, Counters, GearModel, Method, Record, RunSettings};
use crate::six::{ContactPath, Model6, ModelTorsional, SixOptions};
use crate::twelve::{Model12, Params12};
use herringbone_analysis as an;
use herringbone_core::{Error, Result};
use herringbone_geometry::GearPair;
use herringbone_ode::OdeSystem;
use serde::{Deserialize, Serialize};

/// The `simulate --json` object: ../shared/docs/interface.md's keys, then the
/// extras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SimulateSummary {
    /// `"12dof"`, `"6dof"` or `"torsional"`.
    pub model: String,
    /// `"rk4"`, `"dp54"` or `"bdf"`.
    pub integrator: String,
    /// Attempted integration steps (accepted + rejected).
    pub steps: u64,
    /// Right-hand-side evaluations of the integrator.
    pub rhs_evaluations: u64,
    /// Wall time of the integration (s).
    pub wall_time_s: f64,
    /// f_m = 1 / T_m (Hz).
    pub mesh_frequency_hz: f64,
    /// RMS circumferential mesh acceleration of the left pair (m/s²).
    pub rms_mesh_acceleration_m_s2: f64,
    /// RMS pinion axial acceleration (m/s²).
    pub rms_axial_acceleration_m_s2: f64,
    /// Largest dynamic mesh force of either half (N).
    pub max_dynamic_mesh_force_n: f64,
    /// W_max / W_static.
    pub dynamic_factor: f64,
    /// Fraction of the kept time with |Δ| < b (both halves' mean).
    pub contact_loss_fraction: f64,
    /// Fraction of the kept time with Δ < −b (both halves' mean).
    pub back_side_contact_fraction: f64,
    pub peak_to_peak_mesh_acceleration_m_s2: f64,
    pub peak_to_peak_axial_acceleration_m_s2: f64,
    /// Mean dynamic mesh force of the two halves (N).
    pub mean_dynamic_mesh_force_n: f64,
    /// Static normal mesh force of one half from the torque (N).
    pub static_mesh_force_n: f64,
    /// Peak-to-peak of the left mesh deflection Δ₁ (µm).
    pub dte_peak_to_peak_um: f64,
    /// RMS of the floating pinion's axial rigid-body (centre-of-mass) acceleration
    /// ½(z̈_p1 + z̈_p2) = −sin β (W₁ − W₂)/(2 m_p) (12-DOF without a pinion axial
    /// bearing; the shaft coupling cancels). Zero for identical halves: only the
    /// difference of the halves' mesh forces moves the pinion as a whole.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rms_pinion_axial_com_acceleration_m_s2: Option<f64>,
    /// Rejected steps (0 for RK4).
    pub rejected_steps: u64,
    /// Kept samples.
    pub samples: usize,
    pub discard_cycles: u32,
    pub keep_cycles: u32,
    /// Smallest k ≤ 8 for which the Poincaré points repeat every k cycles within
    /// `run.steady_state_tolerance` of the orbit's size (absent: not periodic, see
    /// `orbit`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steady_state_period_cycles: Option<usize>,
    /// The Poincaré section's classification and its evidence.
    pub orbit: OrbitSummary,
    /// The largest peaks of the mesh-acceleration spectrum, largest first, with
    /// their mesh orders.
    pub largest_spectrum_peaks: Vec<SpectrumPeak>,
    /// RMS change of the Poincaré points from one cycle to the next, relative
    /// (absent when not finite, e.g. a single kept cycle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cycle_to_cycle_change: Option<f64>,
    /// The mesh-acceleration amplitude at h f_m, h = 1..6.
    pub mesh_harmonics: Vec<MeshHarmonic>,
    /// With `[deviations]`: the mesh-acceleration lines at the shaft orders,
    /// n f_m ± k f_s around the first mesh harmonics and the rotational orders
    /// k f_s, labelled by order (absent for an ideal pair, whose excitation
    /// repeats every mesh cycle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft_orders: Option<Vec<ShaftOrderLine>>,
    /// 12-DOF: the largest force k_b x + c_b ẋ a line-of-action bearing of one
    /// half carries over the kept samples, pinion or gear (N; [`crate::bearing`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_bearing_force_n: Option<f64>,
    /// 12-DOF: the largest axial force one half's axial bearing carries (the
    /// gear's; the pinion's too when it has one) (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_axial_bearing_force_n: Option<f64>,
    /// 12-DOF: the largest line-of-action bearing force of a pinion half (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_bearing_force_pinion_n: Option<f64>,
    /// 12-DOF: the largest line-of-action bearing force of a gear half (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_bearing_force_gear_n: Option<f64>,
    /// 12-DOF: the largest axial bearing force of a gear half (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_axial_bearing_force_gear_n: Option<f64>,
    /// 12-DOF: the largest axial force of the gear's two halves' bearings
    /// together, |F_gz1 + F_gz2| (N): the herringbone's halves push the gear
    /// apart alike, so this is what their difference leaves on the body.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_net_axial_bearing_force_gear_n: Option<f64>,
    /// 12-DOF with a pinion axial bearing: the largest axial bearing force of a
    /// pinion half (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_axial_bearing_force_pinion_n: Option<f64>,
    /// 12-DOF with a pinion axial bearing: |F_pz1 + F_pz2| at its largest (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_net_axial_bearing_force_pinion_n: Option<f64>,
    /// 12-DOF: every bearing channel (each half, and each body's halves together)
    /// with its peak, mean, RMS and extremes over the kept samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bearing_forces: Option<Vec<crate::bearing::BearingForce>>,
}

/// A mesh-acceleration line at a shaft order (deviations per tooth).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ShaftOrderLine {
    /// "pinion" or "gear".
    pub shaft: String,
    /// e.g. "1×f_m − 1×f_pinion", "1×f_pinion".
    pub label: String,
    /// Mesh harmonic n (0: the rotational order).
    pub mesh_harmonic: u32,
    /// Signed shaft order k of the sideband.
    pub sideband: i32,
    pub frequency_hz: f64,
    /// f / f_shaft.
    pub shaft_order: f64,
    /// Largest amplitude within ±1 bin (m/s²).
    pub mesh_acceleration_amplitude_m_s2: f64,
}

/// The shaft-order lines of a run's mesh-acceleration spectrum: sidebands ±1..3
/// around the first 3 mesh harmonics and the first 3 rotational orders of both
/// gears.
pub fn shaft_order_lines(out: &SimulateOutcome, teeth: [u32; 2]) -> Vec<ShaftOrderLine> {
    let s = herringbone_analysis::Spectrum {
        frequency_hz: out.spectra.frequency_hz.clone(),
        amplitude: out.spectra.mesh_acceleration_amplitude_m_s2.clone(),
    };
    an::shaft_orders(&s, out.summary.mesh_frequency_hz, teeth, 3, 3)
        .into_iter()
        .map(|p| ShaftOrderLine {
            shaft: p.shaft.to_string(),
            label: p.label,
            mesh_harmonic: p.mesh_harmonic,
            sideband: p.sideband,
            frequency_hz: p.frequency_hz,
            shaft_order: p.shaft_order,
            mesh_acceleration_amplitude_m_s2: p.amplitude,
        })
        .collect()
}

/// What the Poincaré section shows: the left and right mesh's (Δ, dΔ/dt) at the
/// start of each of the last ≤ 50 kept cycles, each channel against its
/// peak-to-peak over the kept record ([`herringbone_analysis::classify_orbit`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct OrbitSummary {
    /// "periodic", "quasi_periodic", "chaotic" or "transient".
    pub kind: String,
    /// The period in mesh cycles (periodic only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub period_cycles: Option<usize>,
    /// d_k, k = 1..8: the largest return distance after k cycles, relative to the
    /// orbit's size (periodic with period k where d_k ≤ tolerance).
    pub return_distances: Vec<f64>,
    /// `run.steady_state_tolerance`.
    pub tolerance: f64,
    /// Poincaré points used.
    pub cycles: usize,
}

/// One of the largest peaks of the mesh-acceleration spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SpectrumPeak {
    /// f / f_m.
    pub mesh_order: f64,
    /// f (Hz).
    pub frequency_hz: f64,
    /// Amplitude (m/s²).
    pub mesh_acceleration_amplitude_m_s2: f64,
}

/// The Hann-spectrum line of the mesh acceleration at a mesh harmonic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct MeshHarmonic {
    /// h.
    pub harmonic: u32,
    /// h f_m (Hz).
    pub frequency_hz: f64,
    /// Largest amplitude within ±2 bins of h f_m (m/s²).
    pub mesh_acceleration_amplitude_m_s2: f64,
}

/// Hann-windowed one-sided amplitude spectra of the two output accelerations
/// ([`herringbone_analysis::spectrum`]) over the kept samples.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct AccelerationSpectra {
    pub frequency_hz: Vec<f64>,
    pub mesh_acceleration_amplitude_m_s2: Vec<f64>,
    pub axial_acceleration_amplitude_m_s2: Vec<f64>,
}

/// The left mesh at the start of every kept mesh period.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoincareSection {
    pub time_s: Vec<f64>,
    /// Δ₁ (m).
    pub delta_1_m: Vec<f64>,
    /// dΔ₁/dt (m/s).
    pub delta_dot_1_m_s: Vec<f64>,
}

/// Everything a lumped simulation produces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulateOutcome {
    /// The `simulate --json` object.
    pub summary: SimulateSummary,
    /// The case's source name.
    pub source: String,
    /// The run settings used.
    pub settings: RunSettings,
    /// b (m): half the normal backlash.
    pub half_backlash_m: f64,
    /// Every channel at every kept sample (SI).
    pub record: Record,
    /// Spectra of the mesh and axial acceleration.
    pub spectra: AccelerationSpectra,
    /// Poincaré section of the left mesh.
    pub poincare: PoincareSection,
    /// Where the inputs came from (printed in the text output).
    pub notes: Vec<String>,
    /// Warnings (the pair's and the run's; printed on stderr).
    pub warnings: Vec<String>,
}

impl SimulateOutcome {
    /// The `simulate --json` object (the serialised summary; the facade's
    /// `Outcome::to_json` adds `schema_version`).
    pub fn to_json(&self) -> Result<serde_json::Value> {
        serde_json::to_value(&self.summary).map_err(|e| Error::io("<simulate summary>", e))
    }
}

/// Simulate a case: `pair` (ignored with `[lumped]`; required otherwise), the
/// upstream stages' results `up` and the validated settings `s`.
///
/// ```
/// use herringbone_dynamics::{simulate, settings::DynamicsSettings, params::Upstream};
/// let text = include_str!("../../../examples/bench_12dof_lumped.toml")
///     .replace("discard_cycles = 100", "discard_cycles = 2")
///     .replace("keep_cycles = 200", "keep_cycles = 4");
/// let s = DynamicsSettings::from_case(&text, "bench.toml").unwrap();
/// let out = simulate::simulate(None, &Upstream::default(), &s).unwrap();
/// assert_eq!(out.summary.model, "12dof");
/// assert_eq!(out.summary.samples, 400);
/// ```
pub fn simulate(
    pair: Option<&GearPair>,
    up: &Upstream,
    s: &DynamicsSettings,
) -> Result<SimulateOutcome> {
    if s.kind == ModelKind::Multibody {
        return Err(multibody_error("simulate"));
    }
    let pair = if s.is_lumped() { None } else { pair };
    let (mut p12, mut notes) = params::params12(pair, up, s)?;
    let mut warnings = pair.map(|p| p.warnings.clone()).unwrap_or_default();
    if s.is_lumped() {
        notes.push("lumped parameters from [lumped]".into());
    }
    let f0 = p12.T_p / p12.R_p;
    if p12.impact.mean() >= f0 {
        warnings.push(format!(
            "the time-mean impact force {:.0} N exceeds the transmitted force {:.0} N per half: the mean mesh force of the run will be negative (back-side contact); see docs/validation.md, Paper 000 Table 3",
            p12.impact.mean(),
            f0
        ));
        notes.push(format!(
            "the time-mean impact force {:.0} N exceeds the transmitted force {:.0} N per half: no loaded static equilibrium exists with it, so the run starts from the equilibrium under the torques alone",
            p12.impact.mean(),
            f0
        ));
    }
    let scales = nondim_scales(s, &p12)?;
    let mut out = match s.kind {
        ModelKind::TwelveDof => {
            let (sb, m_p, floating) = (
                p12.beta_1_rad.sin(),
                p12.m_p,
                p12.k_pz == 0.0 && p12.c_pz == 0.0,
            );
            let long = params::long_excitation(up, &p12)?;
            let long = params::with_cycle_pulse(long, pair, up, &p12, &mut notes)?;
            let mut m = Model12::new(p12)?;
            if let Some((l, note)) = long {
                notes.push(note);
                m = m.with_long(l);
            }
            let mut out = run_case_model(m, scales, s, notes, warnings)?;
            if floating {
                let f = &out.record.force;
                let a: Vec<f64> = f[0]
                    .iter()
                    .zip(&f[1])
                    .map(|(w1, w2)| -sb * (w1 - w2) / (2.0 * m_p))
                    .collect();
                out.summary.rms_pinion_axial_com_acceleration_m_s2 = Some(an::rms(&a));
            }
            out
        }
        ModelKind::SixDof => {
            // Paper 001's model merges the halves: with a right table of its own the
            // merged stiffness is the mean of the halves at the common phase (the
            // impact stays the left half's, doubled).
            if !p12.k_table_right.is_empty() && p12.k_table_right.len() == p12.k_table.len() {
                let r = right_on_common_phase(&p12);
                for (l, r) in p12.k_table.iter_mut().zip(r) {
                    *l = 0.5 * (*l + r);
                }
                notes.push("6-DOF: the halves merged; mesh stiffness = mean of the two halves' tables at the common phase".into());
            }
            let path = pair.map(|g| {
                let pc = g.path_of_contact();
                ContactPath {
                    start: pc.start,
                    pitch_point: pc.pitch_point,
                    end: pc.end,
                    line_of_action_length: pc.line_of_action_length,
                    base_pitch: g.transverse_base_pitch(),
                }
            });
            let opts = SixOptions {
                friction_coefficient: s.friction_coefficient,
                path,
                te_amplitude_m: s.te_amplitude_m,
                rayleigh: s.rayleigh,
            };
            let long = params::long_excitation(up, &p12)?;
            let long = params::with_cycle_pulse(long, pair, up, &p12, &mut notes)?;
            let mut m = Model6::new(p12, opts)?;
            if let Some((l, note)) = long {
                notes.push(format!("{note}; 6-DOF: the mean of the halves"));
                m = m.with_long(l.merged()?);
            }
            run_case_model(m, scales, s, notes, warnings)?
        }
        ModelKind::Torsional => {
            let long = params::long_excitation(up, &p12)?;
            let long = params::with_cycle_pulse(long, pair, up, &p12, &mut notes)?;
            let mut m = ModelTorsional::new(p12, s.te_amplitude_m)?;
            if let Some((l, note)) = long {
                notes.push(format!("{note}; torsional: the mean of the halves"));
                m = m.with_long(l.merged()?);
            }
            run_case_model(m, scales, s, notes, warnings)?
        }
        ModelKind::Multibody => return Err(multibody_error("simulate")),
    };
    if let (Some(period), Some(_)) = (up.period, pair) {
        let teeth = [period.teeth[0] as u32, period.teeth[1] as u32];
        out.summary.shaft_orders = Some(shaft_order_lines(&out, teeth));
    }
    out.source = s.source.clone();
    Ok(out)
}

/// The summary with the bearing-force keys of `b` (unchanged without channels
/// or samples).
fn with_bearing_forces(mut s: SimulateSummary, b: &BearingStats) -> SimulateSummary {
    use crate::bearing::Direction::{Axial, LineOfAction};
    if b.is_empty() || b.n == 0 {
        return s;
    }
    let peak = |body: Option<&str>, dir: Direction, per_half: bool| {
        b.peak_of(|c| {
            c.direction == dir
                && c.per_half == per_half
                && body.is_none_or(|n| c.bearing.starts_with(n))
        })
    };
    s.peak_bearing_force_n = peak(None, LineOfAction, true);
    s.peak_axial_bearing_force_n = peak(None, Axial, true);
    s.peak_bearing_force_pinion_n = peak(Some("pinion"), LineOfAction, true);
    s.peak_bearing_force_gear_n = peak(Some("gear"), LineOfAction, true);
    s.peak_axial_bearing_force_gear_n = peak(Some("gear"), Axial, true);
    s.peak_net_axial_bearing_force_gear_n = peak(Some("gear"), Axial, false);
    s.peak_axial_bearing_force_pinion_n = peak(Some("pinion"), Axial, true);
    s.peak_net_axial_bearing_force_pinion_n = peak(Some("pinion"), Axial, false);
    s.bearing_forces = Some(b.summary());
    s
}

/// The error of a lumped analysis asked of a `model.kind = "multibody"` case.
pub(crate) fn multibody_error(what: &str) -> Error {
    Error::input(
        "model.kind",
        "\"multibody\"",
        format!("{what} takes model.kind = \"12dof\", \"6dof\" or \"torsional\" (the lumped models; modal also takes a case with [[shaft]] or [housing]); \"multibody\" is taken by simulate (the start-up) and stress (its tooth stresses through the start-up)"),
    )
}

/// (ω_n, L) when the case asks for the nondimensional form.
fn nondim_scales(s: &DynamicsSettings, p: &Params12) -> Result<Option<(f64, f64)>> {
    if s.nondimensional {
        Ok(Some(crate::nondim::scales(p)?))
    } else {
        Ok(None)
    }
}

/// Run a built model, in nondimensional form if `scales` = Some((ω_n, L)): the
/// record and statistics come back in SI either way.
pub fn run_case_model<M: GearModel>(
    m: M,
    scales: Option<(f64, f64)>,
    s: &DynamicsSettings,
    mut notes: Vec<String>,
    warnings: Vec<String>,
) -> Result<SimulateOutcome> {
    let Some((omega, length)) = scales else {
        return run_model(m, s, notes, warnings);
    };
    let mut nd = Nondim::new(m, omega, length)?;
    let mut settings = s.run.clone();
    // Tolerances given per state are on y; the integrator sees ȳ.
    if let Method::Dp54 {
        atol: Atol::PerState(a),
        ..
    }
    | Method::Bdf {
        atol: Atol::PerState(a),
        ..
    } = &mut settings.method
    {
        *a = nd.scale_atol(a)?;
    }
    notes.push(format!(
        "nondimensional form: tau = omega_n t with omega_n = {omega:.6e} rad/s, displacements / {:.6e} m",
        length
    ));
    let t0 = std::time::Instant::now();
    let (mut record, counters) = sim::run_record(&mut nd, &settings)?;
    let wall = t0.elapsed().as_secs_f64();
    for t in &mut record.time_s {
        *t /= omega;
    }
    let dim = nd.dim();
    for row in record.poincare_states.chunks_mut(dim) {
        nd.to_si_state(row);
    }
    let integrator = settings.method.name();
    outcome(
        nd.inner(),
        integrator,
        counters,
        wall,
        record,
        s,
        notes,
        warnings,
    )
}

/// Run a built model with the case's settings and take the statistics.
pub fn run_model<M: GearModel>(
    mut m: M,
    s: &DynamicsSettings,
    notes: Vec<String>,
    warnings: Vec<String>,
) -> Result<SimulateOutcome> {
    let t0 = std::time::Instant::now();
    let (record, counters) = sim::run_record(&mut m, &s.run)?;
    let wall = t0.elapsed().as_secs_f64();
    outcome(
        &m,
        s.run.method.name(),
        counters,
        wall,
        record,
        s,
        notes,
        warnings,
    )
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn outcome<M: GearModel>(
    m: &M,
    integrator: &str,
    counters: Counters,
    wall_time_s: f64,
    record: Record,
    s: &DynamicsSettings,
    notes: Vec<String>,
    warnings: Vec<String>,
) -> Result<SimulateOutcome> {
    let r = &record;
    let run = &s.run;
    let b = m.half_backlash();
    let f_m = 1.0 / m.mesh_period();
    let fmax = r.force[0]
        .iter()
        .chain(r.force[1].iter())
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let (loss1, back1) = an::contact_fractions(&r.delta[0], b);
    let (loss2, back2) = an::contact_fractions(&r.delta[1], b);
    let fs = run.samples_per_period as f64 * f_m;
    let spec = an::spectrum(&r.mesh_acceleration, fs)?;
    let spec_z = an::spectrum(&r.axial_acceleration, fs)?;
    let dim = m.dim();
    let pts = &r.poincare_states;
    // The last 50 kept cycles decide periodicity (the earlier ones may still
    // carry the slow torsional-support transient).
    let tail_rows = (pts.len() / dim).min(50);
    let tail = &pts[pts.len() - tail_rows * dim..];
    let change = an::cycle_to_cycle_change(tail, dim);
    let spp = run.samples_per_period as usize;
    let orbit = {
        let chans = [&r.delta[0], &r.delta_dot[0], &r.delta[1], &r.delta_dot[1]];
        let sections: Vec<Vec<f64>> = chans.iter().map(|c| an::poincare(c, spp, 0)).collect();
        let rows = sections.iter().map(Vec::len).min().unwrap_or(0);
        let tail_n = rows.min(50);
        let tails: Vec<&[f64]> = sections.iter().map(|v| &v[rows - tail_n..rows]).collect();
        // The orbit's size: each channel's peak-to-peak over the kept record, floored
        // at 1e-12 of its magnitude so a constant channel does not divide by zero.
        let size: Vec<f64> = chans
            .iter()
            .map(|c| {
                let (lo, hi) = an::min_max(c);
                (hi - lo).max(1e-12 * lo.abs().max(hi.abs())).max(1e-300)
            })
            .collect();
        let c = an::classify_orbit(&tails, &size, 8, s.steady_state_tolerance);
        OrbitSummary {
            kind: c.kind.name().to_string(),
            period_cycles: c.period,
            return_distances: c.return_distances,
            tolerance: s.steady_state_tolerance,
            cycles: tail_n,
        }
    };
    let largest_spectrum_peaks = an::largest_peaks(&spec, f_m, 8)
        .into_iter()
        .map(|p| SpectrumPeak {
            mesh_order: p.mesh_order,
            frequency_hz: p.frequency_hz,
            mesh_acceleration_amplitude_m_s2: p.amplitude,
        })
        .collect();
    let nominal = m.nominal_mesh_force();
    let summary = SimulateSummary {
        model: m.name().to_string(),
        integrator: integrator.to_string(),
        steps: counters.steps,
        rhs_evaluations: counters.rhs_evaluations,
        wall_time_s,
        mesh_frequency_hz: f_m,
        rms_mesh_acceleration_m_s2: an::rms(&r.mesh_acceleration),
        rms_axial_acceleration_m_s2: an::rms(&r.axial_acceleration),
        max_dynamic_mesh_force_n: fmax,
        dynamic_factor: an::dynamic_factor(&[fmax], nominal),
        contact_loss_fraction: 0.5 * (loss1 + loss2),
        back_side_contact_fraction: 0.5 * (back1 + back2),
        peak_to_peak_mesh_acceleration_m_s2: an::peak_to_peak(&r.mesh_acceleration),
        peak_to_peak_axial_acceleration_m_s2: an::peak_to_peak(&r.axial_acceleration),
        mean_dynamic_mesh_force_n: 0.5 * (an::mean(&r.force[0]) + an::mean(&r.force[1])),
        static_mesh_force_n: nominal,
        dte_peak_to_peak_um: 1e6 * an::peak_to_peak(&r.delta[0]),
        rms_pinion_axial_com_acceleration_m_s2: None,
        rejected_steps: counters.rejected,
        samples: r.time_s.len(),
        discard_cycles: run.discard_cycles,
        keep_cycles: run.keep_cycles,
        steady_state_period_cycles: orbit.period_cycles,
        orbit,
        largest_spectrum_peaks,
        cycle_to_cycle_change: change.is_finite().then_some(change),
        mesh_harmonics: an::mesh_harmonics(&spec, f_m, 6)
            .into_iter()
            .map(|h| MeshHarmonic {
                harmonic: h.harmonic,
                frequency_hz: h.frequency_hz,
                mesh_acceleration_amplitude_m_s2: h.amplitude,
            })
            .collect(),
        shaft_orders: None,
        peak_bearing_force_n: None,
        peak_axial_bearing_force_n: None,
        peak_bearing_force_pinion_n: None,
        peak_bearing_force_gear_n: None,
        peak_axial_bearing_force_gear_n: None,
        peak_net_axial_bearing_force_gear_n: None,
        peak_axial_bearing_force_pinion_n: None,
        peak_net_axial_bearing_force_pinion_n: None,
        bearing_forces: None,
    };
    let summary = with_bearing_forces(summary, &r.bearings);
    let poincare = PoincareSection {
        time_s: an::poincare(&r.time_s, spp, 0),
        delta_1_m: an::poincare(&r.delta[0], spp, 0),
        delta_dot_1_m_s: an::poincare(&r.delta_dot[0], spp, 0),
    };
    let spectra = AccelerationSpectra {
        frequency_hz: spec.frequency_hz,
        mesh_acceleration_amplitude_m_s2: spec.amplitude,
        axial_acceleration_amplitude_m_s2: spec_z.amplitude,
    };
    Ok(SimulateOutcome {
        summary,
        source: s.source.clone(),
        settings: run.clone(),
        half_backlash_m: b,
        record,
        spectra,
        poincare,
        notes,
        warnings,
    })
}
