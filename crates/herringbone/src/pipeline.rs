//! The simulate pipeline across stages: geometry → (LTCA stiffness, impact pulse)
//! → lumped model → integration → statistics. Used by `herringbone simulate` and
//! by sweeps.

use crate::case::Case;
use herringbone_analysis as an;
use herringbone_core::Result;
use herringbone_dynamics::case::{self as dcase, DynamicsCase, External, Kind, StiffnessSource};
use herringbone_dynamics::nondim::Nondim;
use herringbone_dynamics::sim::{self, Atol, Counters, GearModel, Method, Record, RunSettings};
use herringbone_dynamics::six::{ContactPath, Model6, ModelTorsional, SixOptions};
use herringbone_dynamics::twelve::Model12;
use herringbone_ode::OdeSystem;
use herringbone_report::num;
use serde_json::{json, Map, Value};

/// Everything a simulate run produces.
#[derive(Debug, Clone)]
pub struct SimulateOutcome {
    pub model: &'static str,
    pub integrator: &'static str,
    pub counters: Counters,
    pub wall_time_s: f64,
    pub mesh_frequency_hz: f64,
    pub settings: RunSettings,
    pub half_backlash_m: f64,
    pub nominal_mesh_force_n: f64,
    pub record: Record,
    pub summary: Summary,
    /// Notes on where inputs came from (printed in the text output).
    pub notes: Vec<String>,
    /// Warnings from the stages (printed on stderr by the CLI).
    pub warnings: Vec<String>,
}

/// The statistics of the kept cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub rms_mesh_acceleration_m_s2: f64,
    pub rms_axial_acceleration_m_s2: f64,
    /// RMS of the floating pinion's axial rigid-body (centre-of-mass) acceleration
    /// ½(z̈_p1 + z̈_p2) = −sin β (W₁ − W₂)/(2 m_p) (12-DOF without a pinion axial
    /// bearing; the shaft coupling cancels). Zero for identical halves: only the
    /// difference of the halves' mesh forces moves the pinion as a whole.
    pub rms_pinion_axial_com_acceleration_m_s2: Option<f64>,
    pub peak_to_peak_mesh_acceleration_m_s2: f64,
    pub peak_to_peak_axial_acceleration_m_s2: f64,
    pub max_dynamic_mesh_force_n: f64,
    pub mean_dynamic_mesh_force_n: f64,
    pub dynamic_factor: f64,
    pub contact_loss_fraction: f64,
    pub back_side_contact_fraction: f64,
    pub dte_peak_to_peak_um: f64,
    /// Smallest k ≤ 8 for which the Poincaré points repeat every k cycles (0: none).
    pub steady_state_period_cycles: usize,
    pub cycle_to_cycle_change: f64,
    /// (harmonic, frequency, amplitude of the mesh acceleration) for h = 1..6.
    pub mesh_harmonics: Vec<an::HarmonicPeak>,
}

/// Data the other stages contribute, computed here when the case asks for it:
/// `[mesh] stiffness = "ltca"` runs the LTCA stage (herringbone-contact) and takes
/// both halves' k(phase) tables; `[mesh] impact = "impact"` runs the impact stage
/// (herringbone-impact) and takes both halves' cushioned half-sine pulses (peak
/// F_s, contact time t_c).
///
/// Phase origins: the LTCA's positions k/n are on the left half's phase (0 at the
/// left half's mesh-in); its right half at position k is at its own pair phase
/// ψ = k/n + s, s = `stiffness.stagger` (so the right half meshes in at k/n = −s).
/// The model reads the right half at its own phase t/T_m + stagger, so the right
/// table is handed over in its own phase (the LTCA column shifted by s) and the
/// model's stagger is s mod 1: the stagger is applied once, and the right pulse
/// (phase 0 at the right half's own mesh-in) starts at the right half's mesh-in.
fn external(
    case: &Case,
    dc: &DynamicsCase,
    pair: Option<&herringbone_geometry::GearPair>,
) -> Result<(External, Vec<String>)> {
    let mut ext = External::default();
    let mut notes = Vec::new();
    if pair.is_none() {
        return Ok((ext, notes));
    }
    if dc.stiffness == StiffnessSource::Ltca {
        let st = herringbone_contact::StiffnessSettings::from_case(&case.text, &case.file)?;
        let cycle = herringbone_contact::mesh_cycle(pair.ok_or_else(no_pair)?, &st)?;
        let n = match dc.mesh.table_samples {
            Some(v) => {
                herringbone_core::check("mesh.table_samples", v).integer_in(8, 65536)? as usize
            }
            None => 256,
        };
        let stagger = st.stagger.rem_euclid(1.0);
        let left = &cycle.halves[0];
        let right = &cycle.halves[1];
        let table = herringbone_dynamics::excitation::resample_periodic(
            &cycle.phase,
            &left.stiffness,
            n,
            "ltca",
        )?;
        let table_right =
            own_phase_table(&cycle.phase, &right.stiffness, stagger, n, "ltca.right")?;
        for (name, h) in [("left", left), ("right", right)] {
            notes.push(format!(
                "mesh stiffness from the LTCA, {name} half: mean {:.4e} N/m, fluctuation {:.2} %, loaded contact ratio {:.3}",
                h.mean_stiffness, h.fluctuation_percent, h.loaded_contact_ratio
            ));
        }
        ext.stiffness = Some(table);
        ext.stiffness_right = Some(table_right);
        ext.stagger = Some(stagger);
    }
    if dc.impact_from_stage {
        let g = pair.ok_or_else(no_pair)?;
        let st = herringbone_contact::StiffnessSettings::from_case(&case.text, &case.file)?;
        let opts = herringbone_impact::options_from_case(&case.text, &case.file)?;
        let cycle = if herringbone_impact::needs_cycle(&opts) {
            Some(herringbone_contact::mesh_cycle(g, &st)?)
        } else {
            None
        };
        let ia = herringbone_impact::analyse_cycle(g, cycle.as_ref(), &st, &opts)?;
        let pulses: Vec<_> = ia.halves.iter().map(pulse_of).collect();
        for (name, h) in ["left", "right"].iter().zip(ia.halves.iter()) {
            notes.push(format!(
                "impact from the impact stage, {name} half: F_s = {:.1} N over {:.1} % of the mesh period (v_s = {:.4} m/s)",
                h.pulse.peak_force,
                100.0 * h.width_fraction(),
                h.impact_velocity
            ));
        }
        if let Some(g) = pair {
            // The corner contact D → B₂ lasts, kinematically, the early gear rotation
            // over the gear speed; the half-sine's t_c is the free linear-spring
            // collision time. When t_c is far longer, the pulse outlasts the corner
            // contact it models (see docs/validation.md, Table 3).
            let w2 = g.operating.pinion_speed * g.pinion.base_radius / g.gear.base_radius;
            let h = &ia.halves[0];
            if w2 > 0.0 {
                notes.push(format!(
                    "impact stage, left half: corner contact D to B2 lasts {:.1} µs (early gear rotation {:.4} deg at {:.2} rad/s); the pulse's contact time is {:.1} µs",
                    1e6 * h.corner.early_gear_rotation / w2,
                    h.corner.early_gear_rotation.to_degrees(),
                    w2,
                    1e6 * h.pulse.duration
                ));
            }
        }
        ext.impact = Some(pulses[0].clone());
        ext.impact_right = Some(pulses[1].clone());
        if ext.stagger.is_none() {
            let st = herringbone_contact::StiffnessSettings::from_case(&case.text, &case.file)?;
            ext.stagger = Some(st.stagger.rem_euclid(1.0));
        }
    }
    Ok((ext, notes))
}

fn no_pair() -> herringbone_core::Error {
    herringbone_core::Error::input("pair", "<missing>", "the case needs a [pair] section")
}

/// One half's impact pulse for the dynamics.
fn pulse_of(h: &herringbone_impact::HalfImpact) -> herringbone_dynamics::excitation::ImpactPulse {
    let w = h.width_fraction();
    if w < 1.0 {
        herringbone_dynamics::excitation::ImpactPulse::HalfSine {
            peak_n: h.pulse.peak_force,
            width_fraction: w,
        }
    } else {
        // Contact longer than a mesh period: the impact stage's superposed table.
        herringbone_dynamics::excitation::ImpactPulse::Table {
            force_n: h.force_table(1024),
            width_fraction: 1.0,
        }
    }
}

/// A table given at the common phases `phase` (left half's origin) of a half whose
/// own phase there is `phase + shift`, resampled to `n` samples of its own phase.
fn own_phase_table(
    phase: &[f64],
    value: &[f64],
    shift: f64,
    n: usize,
    key: &str,
) -> Result<Vec<f64>> {
    let mut rows: Vec<(f64, f64)> = phase
        .iter()
        .zip(value)
        .map(|(&p, &v)| ((p + shift).rem_euclid(1.0), v))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (ph, v): (Vec<f64>, Vec<f64>) = rows.into_iter().unzip();
    herringbone_dynamics::excitation::resample_periodic(&ph, &v, n, key)
}

/// The right half's table read at the common phase j/n (the model reads it at
/// j/n + stagger).
fn right_on_common_phase(p: &herringbone_dynamics::twelve::Params12) -> Vec<f64> {
    let r = &p.k_table_right;
    let n = r.len();
    (0..n)
        .map(|j| {
            let x = (j as f64 / n as f64 + p.stagger).rem_euclid(1.0) * n as f64;
            let i = (x.floor() as usize).min(n - 1);
            let w = x - i as f64;
            r[i] + w * (r[(i + 1) % n] - r[i])
        })
        .collect()
}

/// Build the model of a case and run it with every channel recorded.
pub fn simulate(case: &Case) -> Result<SimulateOutcome> {
    let dc = dcase::read(&case.text, &case.file)?;
    let pair = if dc.lumped.is_none() {
        Some(herringbone_geometry::from_case(&case.text, &case.file)?)
    } else {
        None
    };
    let (ext, mut notes) = external(case, &dc, pair.as_ref())?;
    let mut warnings = pair
        .as_ref()
        .map(|p| p.warnings.clone())
        .unwrap_or_default();
    let mut p12 = dc.params12(pair.as_ref(), &ext)?;
    if dc.lumped.is_some() {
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
    match dc.kind {
        Kind::TwelveDof => {
            let (sb, m_p, floating) = (
                p12.beta_1_rad.sin(),
                p12.m_p,
                p12.k_pz == 0.0 && p12.c_pz == 0.0,
            );
            let scales = nondim_scales(&dc, &p12)?;
            let m = Model12::new(p12)?;
            let mut out = run_case_model(m, scales, &dc, notes, warnings)?;
            if floating {
                let f = &out.record.force;
                let a: Vec<f64> = f[0]
                    .iter()
                    .zip(&f[1])
                    .map(|(w1, w2)| -sb * (w1 - w2) / (2.0 * m_p))
                    .collect();
                out.summary.rms_pinion_axial_com_acceleration_m_s2 = Some(an::rms(&a));
            }
            Ok(out)
        }
        Kind::SixDof => {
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
            let path = pair.as_ref().map(|g| {
                let pc = g.path_of_contact();
                ContactPath {
                    start: pc.start,
                    pitch_point: pc.pitch_point,
                    end: pc.end,
                    line_of_action_length: pc.line_of_action_length,
                    base_pitch: g.transverse_base_pitch(),
                }
            });
            let rayleigh = match (dc.damping.rayleigh_alpha_per_s, dc.damping.rayleigh_beta_s) {
                (None, None) => None,
                (a, b) => Some((a.unwrap_or(0.0), b.unwrap_or(0.0))),
            };
            let opts = SixOptions {
                friction_coefficient: dc.model.friction_coefficient.unwrap_or(0.0),
                path,
                te_amplitude_m: dc.model.te_amplitude_um.unwrap_or(0.0) * 1e-6,
                rayleigh,
            };
            let scales = nondim_scales(&dc, &p12)?;
            run_case_model(Model6::new(p12, opts)?, scales, &dc, notes, warnings)
        }
        Kind::Torsional => {
            let scales = nondim_scales(&dc, &p12)?;
            let m = ModelTorsional::new(p12, dc.model.te_amplitude_um.unwrap_or(0.0) * 1e-6)?;
            run_case_model(m, scales, &dc, notes, warnings)
        }
    }
}

/// (ω_n, L) when the case asks for the nondimensional form.
fn nondim_scales(
    dc: &DynamicsCase,
    p: &herringbone_dynamics::twelve::Params12,
) -> Result<Option<(f64, f64)>> {
    if dc.model.nondimensional.unwrap_or(false) {
        Ok(Some(herringbone_dynamics::nondim::scales(p)?))
    } else {
        Ok(None)
    }
}

/// Run a built model, in nondimensional form if `scales` = Some((ω_n, L)): the
/// record and statistics come back in SI either way.
pub fn run_case_model<M: GearModel>(
    m: M,
    scales: Option<(f64, f64)>,
    dc: &DynamicsCase,
    mut notes: Vec<String>,
    warnings: Vec<String>,
) -> Result<SimulateOutcome> {
    let Some((omega, length)) = scales else {
        return run_model(m, dc, notes, warnings);
    };
    let mut nd = Nondim::new(m, omega, length)?;
    let mut settings = dc.run.clone();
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
    let inner = nd.inner();
    let summary = summarize(inner, &record, &dc.run, dc.steady_state_tolerance)?;
    Ok(SimulateOutcome {
        model: inner.name(),
        integrator: settings.method.name(),
        counters,
        wall_time_s: wall,
        mesh_frequency_hz: 1.0 / inner.mesh_period(),
        half_backlash_m: inner.half_backlash(),
        nominal_mesh_force_n: inner.nominal_mesh_force(),
        settings: dc.run.clone(),
        record,
        summary,
        notes,
        warnings,
    })
}

/// Run a built model with the case's settings and take the statistics.
pub fn run_model<M: GearModel>(
    mut m: M,
    dc: &DynamicsCase,
    notes: Vec<String>,
    warnings: Vec<String>,
) -> Result<SimulateOutcome> {
    let settings = dc.run.clone();
    let t0 = std::time::Instant::now();
    let (record, counters) = sim::run_record(&mut m, &settings)?;
    let wall = t0.elapsed().as_secs_f64();
    let summary = summarize(&m, &record, &settings, dc.steady_state_tolerance)?;
    Ok(SimulateOutcome {
        model: m.name(),
        integrator: settings.method.name(),
        counters,
        wall_time_s: wall,
        mesh_frequency_hz: 1.0 / m.mesh_period(),
        half_backlash_m: m.half_backlash(),
        nominal_mesh_force_n: m.nominal_mesh_force(),
        settings,
        record,
        summary,
        notes,
        warnings,
    })
}

fn summarize<M: GearModel>(m: &M, r: &Record, s: &RunSettings, tol: f64) -> Result<Summary> {
    let b = m.half_backlash();
    let fmax = r.force[0]
        .iter()
        .chain(r.force[1].iter())
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    let (loss1, back1) = an::contact_fractions(&r.delta[0], b);
    let (loss2, back2) = an::contact_fractions(&r.delta[1], b);
    let fs = s.samples_per_period as f64 / m.mesh_period();
    let spec = an::spectrum(&r.mesh_acceleration, fs)?;
    let f_m = 1.0 / m.mesh_period();
    let dim = m.dim();
    let pts = &r.poincare_states;
    // The last 50 kept cycles decide periodicity (the earlier ones may still
    // carry the slow torsional-support transient).
    let tail_rows = (pts.len() / dim).min(50);
    let tail = &pts[pts.len() - tail_rows * dim..];
    let period = an::detect_period(tail, dim, 8, tol).unwrap_or(0);
    Ok(Summary {
        rms_mesh_acceleration_m_s2: an::rms(&r.mesh_acceleration),
        rms_axial_acceleration_m_s2: an::rms(&r.axial_acceleration),
        rms_pinion_axial_com_acceleration_m_s2: None,
        peak_to_peak_mesh_acceleration_m_s2: an::peak_to_peak(&r.mesh_acceleration),
        peak_to_peak_axial_acceleration_m_s2: an::peak_to_peak(&r.axial_acceleration),
        max_dynamic_mesh_force_n: fmax,
        mean_dynamic_mesh_force_n: 0.5 * (an::mean(&r.force[0]) + an::mean(&r.force[1])),
        dynamic_factor: an::dynamic_factor(&[fmax], m.nominal_mesh_force()),
        contact_loss_fraction: 0.5 * (loss1 + loss2),
        back_side_contact_fraction: 0.5 * (back1 + back2),
        dte_peak_to_peak_um: 1e6 * an::peak_to_peak(&r.delta[0]),
        steady_state_period_cycles: period,
        cycle_to_cycle_change: an::cycle_to_cycle_change(tail, dim),
        mesh_harmonics: an::mesh_harmonics(&spec, f_m, 6),
    })
}

impl SimulateOutcome {
    /// The `simulate --json` object (interface.md keys first, then extras).
    pub fn to_json(&self) -> Result<Value> {
        let o = self;
        let s = &o.summary;
        let mut m = Map::new();
        m.insert("model".into(), json!(o.model));
        m.insert("integrator".into(), json!(o.integrator));
        m.insert("steps".into(), json!(o.counters.steps));
        m.insert("rhs_evaluations".into(), json!(o.counters.rhs_evaluations));
        m.insert("wall_time_s".into(), num("wall_time_s", o.wall_time_s)?);
        m.insert(
            "mesh_frequency_hz".into(),
            num("mesh_frequency_hz", o.mesh_frequency_hz)?,
        );
        for (k, v) in [
            ("rms_mesh_acceleration_m_s2", s.rms_mesh_acceleration_m_s2),
            ("rms_axial_acceleration_m_s2", s.rms_axial_acceleration_m_s2),
            ("max_dynamic_mesh_force_n", s.max_dynamic_mesh_force_n),
            ("dynamic_factor", s.dynamic_factor),
            ("contact_loss_fraction", s.contact_loss_fraction),
            ("back_side_contact_fraction", s.back_side_contact_fraction),
            (
                "peak_to_peak_mesh_acceleration_m_s2",
                s.peak_to_peak_mesh_acceleration_m_s2,
            ),
            (
                "peak_to_peak_axial_acceleration_m_s2",
                s.peak_to_peak_axial_acceleration_m_s2,
            ),
            ("mean_dynamic_mesh_force_n", s.mean_dynamic_mesh_force_n),
            ("static_mesh_force_n", o.nominal_mesh_force_n),
            ("dte_peak_to_peak_um", s.dte_peak_to_peak_um),
        ] {
            m.insert(k.into(), num(k, v)?);
        }
        if let Some(v) = s.rms_pinion_axial_com_acceleration_m_s2 {
            m.insert(
                "rms_pinion_axial_com_acceleration_m_s2".into(),
                num("rms_pinion_axial_com_acceleration_m_s2", v)?,
            );
        }
        m.insert("rejected_steps".into(), json!(o.counters.rejected));
        m.insert("samples".into(), json!(o.record.time_s.len()));
        m.insert("discard_cycles".into(), json!(o.settings.discard_cycles));
        m.insert("keep_cycles".into(), json!(o.settings.keep_cycles));
        m.insert(
            "steady_state_period_cycles".into(),
            json!(s.steady_state_period_cycles),
        );
        if s.cycle_to_cycle_change.is_finite() {
            m.insert(
                "cycle_to_cycle_change".into(),
                num("cycle_to_cycle_change", s.cycle_to_cycle_change)?,
            );
        }
        let h: Vec<Value> = s
            .mesh_harmonics
            .iter()
            .map(|p| {
                Ok(json!({
                    "harmonic": p.harmonic,
                    "frequency_hz": num("frequency_hz", p.frequency_hz)?,
                    "mesh_acceleration_amplitude_m_s2": num("amplitude", p.amplitude)?,
                }))
            })
            .collect::<Result<_>>()?;
        m.insert("mesh_harmonics".into(), Value::Array(h));
        Ok(Value::Object(m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CASE_330: &str = include_str!("../../../examples/paper000_contact_ratio_330.toml");

    /// The ε 3.30 case, short run, a coarse LTCA (the right half's handling is
    /// what is tested, not the LTCA's resolution), plus `extra` TOML.
    fn case(extra: &str) -> Case {
        let text = CASE_330
            .replace("discard_cycles = 100", "discard_cycles = 10")
            .replace("keep_cycles = 200", "keep_cycles = 20")
            + "\n[stiffness]\npositions = 32\nslices = 16\n"
            + extra;
        Case {
            text,
            file: "test.toml".into(),
        }
    }

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    #[test]
    fn misaligned_right_half_gives_different_half_forces() {
        let c = case("[stiffness.right]\nlead_slope_deviation_um = 8.0\n");
        let dc = dcase::read(&c.text, &c.file).unwrap();
        let pair = herringbone_geometry::from_case(&c.text, &c.file).unwrap();
        let (ext, _) = external(&c, &dc, Some(&pair)).unwrap();
        let (l, r) = (
            ext.stiffness.as_ref().unwrap(),
            ext.stiffness_right.as_ref().unwrap(),
        );
        let diff = rms(&l.iter().zip(r).map(|(a, b)| a - b).collect::<Vec<_>>());
        // An 8 µm lead slope deviation changes the loaded contact of a 75 mm
        // face markedly: the tables must differ by more than 1 % RMS.
        assert!(diff > 0.01 * rms(l), "tables differ by {diff}");
        assert_ne!(ext.impact, ext.impact_right);
        let out = simulate(&c).unwrap();
        let f = &out.record.force;
        let d = rms(&f[0]
            .iter()
            .zip(&f[1])
            .map(|(a, b)| a - b)
            .collect::<Vec<_>>());
        assert!(
            d > 0.01 * rms(&f[0]),
            "dynamic forces of the halves differ by {d} N RMS only"
        );
    }

    #[test]
    fn identical_halves_give_the_single_table_result() {
        let c = case("");
        let dc = dcase::read(&c.text, &c.file).unwrap();
        let pair = herringbone_geometry::from_case(&c.text, &c.file).unwrap();
        let (ext, _) = external(&c, &dc, Some(&pair)).unwrap();
        // Both halves alike: the LTCA computes the same numbers for each.
        assert_eq!(ext.stiffness, ext.stiffness_right);
        assert_eq!(ext.impact, ext.impact_right);
        assert_eq!(ext.stagger, Some(0.0));
        let out = simulate(&c).unwrap();
        // The same model fed only the left half's data (the previous pipeline).
        let left_only = External {
            stiffness_right: None,
            impact_right: None,
            stagger: None,
            ..ext.clone()
        };
        let p = dc.params12(Some(&pair), &left_only).unwrap();
        assert!(p.k_table_right.is_empty() && p.impact_right.is_none());
        let old = run_model(Model12::new(p).unwrap(), &dc, vec![], vec![]).unwrap();
        // Bitwise: the right half's excitation is the same numbers either way.
        assert_eq!(out.record.force, old.record.force);
        // (The pipeline adds the pinion's rigid-body axial acceleration, 0 here.)
        let mut want = old.summary.clone();
        want.rms_pinion_axial_com_acceleration_m_s2 = Some(0.0);
        assert_eq!(out.summary, want);
        // And the halves stay equal.
        assert_eq!(out.record.force[0], out.record.force[1]);
    }

    #[test]
    fn ltca_stagger_is_applied_once() {
        // Stagger 0.25 = 8 of 32 LTCA positions: the right half's own-phase table
        // is the left's exactly (identical halves), and the model's stagger is 0.25.
        let c = case("stagger = 0.25\n");
        let dc = dcase::read(&c.text, &c.file).unwrap();
        let pair = herringbone_geometry::from_case(&c.text, &c.file).unwrap();
        let (ext, _) = external(&c, &dc, Some(&pair)).unwrap();
        assert_eq!(ext.stagger, Some(0.25));
        let (l, r) = (
            ext.stiffness.as_ref().unwrap(),
            ext.stiffness_right.as_ref().unwrap(),
        );
        for (a, b) in l.iter().zip(r) {
            // Rounding of k/n + 0.25 in the phase shift only.
            assert!((a - b).abs() < 1e-9 * a, "{a} vs {b}");
        }
        let p = dc.params12(Some(&pair), &ext).unwrap();
        assert_eq!(p.stagger, 0.25);
        // Common-phase view of the right half = the LTCA's right column.
        let st = herringbone_contact::StiffnessSettings::from_case(&c.text, &c.file).unwrap();
        let cycle = herringbone_contact::mesh_cycle(&pair, &st).unwrap();
        let common = right_on_common_phase(&p);
        let n = common.len();
        for k in 0..32 {
            let j = k * n / 32;
            let want = cycle.halves[1].stiffness[k];
            assert!((common[j] - want).abs() < 1e-6 * want, "k {k}");
        }
        // A second, different stagger in [model] is an input error naming the key.
        let c2 = case("stagger = 0.25\n");
        let c2 = Case {
            text: c2.text.replace(
                "floating_pinion = true",
                "floating_pinion = true\nstagger_fraction = 0.5",
            ),
            ..c2
        };
        let e = simulate(&c2).unwrap_err().to_string();
        assert!(e.contains("model.stagger_fraction"), "{e}");
    }
}
