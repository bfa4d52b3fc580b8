//! Rigid multibody start-up and steady-speed simulation of a herringbone pair with
//! geometric tooth contact (the IMPACT penalty law of MSC Adams), STEP drives and a
//! stiff BDF integrator (papers 001, 002, 003).
//!
//! Data flow: the case text → [`herringbone_geometry::from_case`] (the pair, its
//! centre distance and backlash) and [`config::MultibodyConfig`] (`[multibody]`) →
//! [`mesh::ToothContact`] (closed-form flank gaps, IMPACT per slice) →
//! [`model::Model`] (equations of motion) → [`herringbone_ode::bdf::Bdf`] (output
//! at fixed intervals) → [`Series`] (time histories) and [`Summary`] (stages,
//! steady statistics, spectra).

#![allow(clippy::needless_range_loop)] // index loops over halves, flanks, axes read as the formulas

pub mod adams;
pub mod config;
pub mod mesh;
pub mod model;
pub mod post;

use config::{Drive, MultibodyConfig, Support};
use herringbone_core::{Error, Result};
use herringbone_geometry::GearPair;
use herringbone_ode::bdf::{Bdf, BdfOptions, BdfStats};
use herringbone_ode::StepControl;
use mesh::{HalfForces, MeshGeometry, ToothContact};
use model::Model;
use post::Spectrum;

/// Top-level case-file sections this stage reads.
pub const SECTIONS: &[&str] = &["multibody"];

/// Bearing names in output order: a = left-half side, b = right-half side.
pub const BEARINGS: [&str; 4] = ["pinion_a", "pinion_b", "gear_a", "gear_b"];

/// Time histories at the output times (SI unless the name says otherwise).
#[derive(Debug, Clone, Default)]
pub struct Series {
    pub time: Vec<f64>,
    pub pinion_speed_deg_s: Vec<f64>,
    pub gear_speed_deg_s: Vec<f64>,
    pub gear_acceleration_rad_s2: Vec<f64>,
    /// Axial acceleration of the pinion centre (m/s²; 0 on revolute joints, which hold it).
    pub pinion_axial_acceleration_m_s2: Vec<f64>,
    /// Acceleration of the drive-flank approach along the transverse line of action
    /// (m/s²): r_b2 ω̇₂ − r_b1 ω̇₁ + n · (a_gear − a_pinion), n the line of action at the
    /// assembled centre distance (the centre terms are 0 on revolute joints).
    pub mesh_acceleration_m_s2: Vec<f64>,
    /// r_b2 θ₂ − r_b1 θ₁ (µm).
    pub transmission_error_um: Vec<f64>,
    /// Per half [left, right], force on the gear: tangential (y), radial (x), axial (z).
    pub tangential: [Vec<f64>; 2],
    pub radial: [Vec<f64>; 2],
    pub axial: [Vec<f64>; 2],
    /// Σ normal contact forces per half.
    pub normal: [Vec<f64>; 2],
    /// Tooth pairs in contact per half.
    pub pairs: [Vec<f64>; 2],
    /// Smallest drive / back flank gap (µm, transverse) of the left half.
    pub drive_gap_um: Vec<f64>,
    pub back_gap_um: Vec<f64>,
    pub total_tangential: Vec<f64>,
    pub total_radial: Vec<f64>,
    pub axial_resultant: Vec<f64>,
    pub total_normal: Vec<f64>,
    /// Bearing forces on the housing, [bearing][x, y, z], order of [`BEARINGS`].
    pub bearing: [[Vec<f64>; 3]; 4],
}

/// Scalar results.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Summary {
    pub mesh_frequency_hz: f64,
    pub steady_start_s: f64,
    pub mean_tangential_force_n: f64,
    pub mean_radial_force_n: f64,
    pub mean_axial_force_per_half_n: f64,
    pub mean_normal_force_n: f64,
    pub mean_axial_resultant_n: f64,
    pub peak_axial_force_per_half_n: f64,
    pub startup_peak_mesh_force_n: f64,
    pub stage1_end_s: Option<f64>,
    pub stage2_end_s: Option<f64>,
    pub steady_speed_min_deg_s: f64,
    pub steady_speed_max_deg_s: f64,
    pub steady_speed_mean_deg_s: f64,
    pub steady_speed_largest_jump_deg_s: f64,
    pub steady_mesh_force_min_n: f64,
    pub steady_mesh_force_max_n: f64,
    pub separated_fraction: f64,
    pub mean_pairs_in_contact: f64,
    pub mean_bearing_force_n: [f64; 4],
    /// Mesh-harmonic peaks (k f_m, amplitude) of the speed (°/s) and force (N) spectra.
    pub speed_peaks: Vec<(f64, f64)>,
    pub force_peaks: Vec<(f64, f64)>,
    pub speed_dominant_hz: f64,
    pub force_dominant_hz: f64,
}

/// Theoretical forces of papers 002/003 (helical gear formulas at the reference
/// circle, whole pair): F_t = 2T₁/d₁, F_r = F_t tan α_n / cos β, F_a = F_t tan β, F_n = F_t/(cos α_n cos β).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theory {
    pub tangential: f64,
    pub radial: f64,
    /// Per half: each half carries half the load.
    pub axial_per_half: f64,
    pub normal: f64,
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct Simulation {
    pub pair: GearPair,
    pub config: MultibodyConfig,
    pub series: Series,
    pub summary: Summary,
    pub theory: Theory,
    pub speed_spectrum: Spectrum,
    pub force_spectrum: Spectrum,
    pub stats: BdfStats,
    pub wall_time_s: f64,
    /// Transverse backlash j_bt at the assembled centre distance (m).
    pub transverse_backlash: f64,
}

/// Lever-rule split of a body's load on the housing between bearings at axial
/// positions `za < zb`: `total` is the force the body puts on its supports (x, y, z)
/// acting at its centre, `moment` the moments (x, y) of the mesh forces about the
/// centre. Axial load is shared equally (both bearings locate axially).
pub fn split_bearings(total: [f64; 3], moment: [f64; 2], za: f64, zb: f64) -> [[f64; 3]; 2] {
    let span = zb - za;
    // Σ z_j H_jx = M_y, Σ z_j H_jy = −M_x, H_a + H_b = total.
    let hbx = (moment[1] - za * total[0]) / span;
    let hby = (-moment[0] - za * total[1]) / span;
    [
        [total[0] - hbx, total[1] - hby, 0.5 * total[2]],
        [hbx, hby, 0.5 * total[2]],
    ]
}

/// The pieces of a run, before integration: the pair, the validated config, the
/// model and the BDF options (tolerances from `multibody.error`).
pub struct Setup {
    pub pair: GearPair,
    pub config: MultibodyConfig,
    pub model: Model,
    pub options: BdfOptions,
    /// Reference pinion speed (rad/s): the drive speed, or `[operating]`'s for a torque drive.
    pub reference_speed: f64,
    /// Transverse backlash at the assembled centre distance (m).
    pub transverse_backlash: f64,
}

/// Read and validate the case into a [`Setup`].
pub fn setup(text: &str, file: &str) -> Result<Setup> {
    let pair = herringbone_geometry::from_case(text, file)?;
    let total_width = 2.0 * pair.face_width + pair.groove_width;
    let cfg = MultibodyConfig::from_case(
        text,
        file,
        pair.operating.pinion_speed,
        pair.operating.load_torque,
        total_width,
    )?;
    let geom = MeshGeometry::from_pair(&pair);
    let jbt = geom.transverse_backlash_at(geom.center_distance);
    let mut contact = ToothContact::new(
        geom.clone(),
        cfg.impact,
        cfg.friction,
        cfg.slices_per_half,
        cfg.initial_backlash_fraction * jbt.max(0.0),
        cfg.half_stagger,
    );
    contact.edge_taper = cfg.edge_taper;
    contact.half_phase_error = cfg.half_phase_error;
    contact.half_lead_error = cfg.half_lead_error;
    let inertia = [pair.pinion.polar_inertia, pair.gear.polar_inertia];
    let mass = [pair.pinion.mass, pair.gear.mass];
    for (i, name) in ["pinion", "gear"].iter().enumerate() {
        herringbone_core::check(&format!("{name}.inertia_kg_m2"), inertia[i]).positive()?;
        herringbone_core::check(&format!("{name}.mass_kg"), mass[i]).positive()?;
    }
    let model = Model::new(contact, &cfg, inertia, mass);
    let w_ref = match cfg.drive {
        Drive::Speed(r) => r.value,
        Drive::Torque(_) => pair.operating.pinion_speed,
    };
    let v_ref = w_ref * geom.pinion_base_radius;
    let options = BdfOptions {
        step: StepControl {
            rtol: cfg.error,
            atol: model.atol(cfg.error, v_ref, w_ref),
            max_step: cfg.max_step,
            first_step: Some((cfg.max_step * 0.01).min(1e-6)),
            // A run that needs more than ~200 steps per output interval has lost its way
            // (chattering contact); fail with the state instead of running for hours.
            max_steps: 200 * cfg.output_steps as u64 + 100_000,
            ..StepControl::default()
        },
        ..Default::default()
    };
    Ok(Setup {
        pair,
        config: cfg,
        model,
        options,
        reference_speed: w_ref,
        transverse_backlash: jbt,
    })
}

/// Run the case. `progress(t)` is called as the integration passes output times.
pub fn simulate(text: &str, file: &str, mut progress: impl FnMut(f64, f64)) -> Result<Simulation> {
    let started = std::time::Instant::now();
    let Setup {
        pair,
        config: cfg,
        mut model,
        options: opts,
        reference_speed: w_ref,
        transverse_backlash: jbt,
    } = setup(text, file)?;
    let n = model.initial_state().len();
    let mut bdf = Bdf::new(n, opts)?;
    let n_out = cfg.output_steps;
    let dt = cfg.end_time / n_out as f64;
    let t_out: Vec<f64> = (0..=n_out).map(|i| i as f64 * dt).collect();
    let mut states: Vec<f64> = Vec::with_capacity((n_out + 1) * n);
    let y0 = model.initial_state();
    let end = cfg.end_time;
    let stats = bdf.integrate(&mut model, 0.0, &y0, &t_out, |t, y| {
        states.extend_from_slice(y);
        progress(t, end);
        Ok(())
    })?;
    let series = collect_series(&model, &cfg, &t_out, &states, n)?;
    let mesh_frequency_hz = pair.pinion.teeth as f64 * w_ref / (2.0 * std::f64::consts::PI);
    let (summary, speed_spectrum, force_spectrum) = summarize(&series, &cfg, mesh_frequency_hz, dt);
    let nf = pair.nominal_forces_at_torque(cfg.load.value);
    let theory = Theory {
        tangential: nf.tangential,
        radial: nf.radial,
        axial_per_half: nf.axial_per_half,
        normal: nf.normal,
    };
    Ok(Simulation {
        pair,
        config: cfg,
        series,
        summary,
        theory,
        speed_spectrum,
        force_spectrum,
        stats,
        wall_time_s: started.elapsed().as_secs_f64(),
        transverse_backlash: jbt,
    })
}

fn collect_series(
    model: &Model,
    cfg: &MultibodyConfig,
    t_out: &[f64],
    states: &[f64],
    n: usize,
) -> Result<Series> {
    let mut s = Series::default();
    let deg = 180.0 / std::f64::consts::PI;
    let rb1 = model.contact.geom.pinion_base_radius;
    let rb2 = model.contact.geom.gear_base_radius;
    let alpha_w = ((rb1 + rb2) / model.contact.geom.center_distance)
        .min(1.0)
        .acos();
    // Drive-flank line of action (gap rate n · (v_gear − v_pinion), see mesh.rs).
    let line_of_action = [alpha_w.sin(), alpha_w.cos()];
    for (i, &t) in t_out.iter().enumerate() {
        let y = &states[i * n..(i + 1) * n];
        if y.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver(t, y, "state is not finite"));
        }
        let mut det = [HalfForces::default(); 2];
        let (bs, f) = model.contact_forces(t, y, Some(&mut det));
        let (acc, spring) = model.accelerations(t, &bs, &f);
        s.time.push(t);
        s.pinion_speed_deg_s.push(bs.speed[0] * deg);
        s.gear_speed_deg_s.push(bs.speed[1] * deg);
        s.gear_acceleration_rad_s2.push(acc[1]);
        let bushing = matches!(cfg.support, Support::Bushing { .. });
        let centre_acc = |b: usize, c: usize| {
            if bushing {
                (f.force[b][c] - spring[b][c]) / model.mass[b]
            } else {
                0.0
            }
        };
        s.pinion_axial_acceleration_m_s2.push(centre_acc(0, 2));
        s.mesh_acceleration_m_s2.push(
            rb2 * acc[1] - rb1 * acc[0]
                + line_of_action[0] * (centre_acc(1, 0) - centre_acc(0, 0))
                + line_of_action[1] * (centre_acc(1, 1) - centre_acc(0, 1)),
        );
        s.transmission_error_um
            .push((rb2 * bs.angle[1] - rb1 * bs.angle[0]) * 1e6);
        let mut tot = [0.0; 4];
        for h in 0..2 {
            let d = &det[h];
            s.tangential[h].push(d.force_on_gear[1]);
            s.radial[h].push(d.force_on_gear[0]);
            s.axial[h].push(d.force_on_gear[2]);
            s.normal[h].push(d.normal);
            s.pairs[h].push(d.pairs_in_contact as f64);
            tot[0] += d.force_on_gear[1];
            tot[1] += d.force_on_gear[0];
            tot[2] += d.force_on_gear[2];
            tot[3] += d.normal;
        }
        let gap = |g: f64| if g.is_finite() { g * 1e6 } else { 0.0 };
        s.drive_gap_um.push(gap(det[0].min_drive_gap));
        s.back_gap_um.push(gap(det[0].min_back_gap));
        s.total_tangential.push(tot[0]);
        s.total_radial.push(tot[1]);
        s.axial_resultant.push(tot[2]);
        s.total_normal.push(tot[3]);
        // Loads on the housing: the mesh force on each body (rigid joints) or the
        // bushing force, and the mesh moments about the body centre.
        for b in 0..2 {
            let total = if bushing { spring[b] } else { f.force[b] };
            let mut m = [0.0; 2];
            for d in &det {
                let mm = if b == 0 {
                    d.pinion_moment
                } else {
                    d.gear_moment
                };
                m[0] += mm[0];
                m[1] += mm[1];
            }
            let (za, zb) = if b == 0 {
                (cfg.bearings.pinion[0], cfg.bearings.pinion[1])
            } else {
                (cfg.bearings.gear[0], cfg.bearings.gear[1])
            };
            let hb = split_bearings(total, m, za, zb);
            for j in 0..2 {
                for c in 0..3 {
                    s.bearing[2 * b + j][c].push(hb[j][c]);
                }
            }
        }
    }
    Ok(s)
}

fn summarize(s: &Series, cfg: &MultibodyConfig, fm: f64, dt: f64) -> (Summary, Spectrum, Spectrum) {
    let mesh_period = if fm > 0.0 { 1.0 / fm } else { cfg.end_time };
    let (st1, st2) = post::stages(&s.time, &s.total_normal, mesh_period);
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
    let (_, _, mt) = post::min_max_mean(&s.total_tangential[i0..]);
    let (_, _, mr) = post::min_max_mean(&s.total_radial[i0..]);
    let (_, _, mn) = post::min_max_mean(&s.total_normal[i0..]);
    let (_, _, ma) = post::min_max_mean(&s.axial_resultant[i0..]);
    let mut ax_half = 0.0;
    let mut peak_half = 0.0f64;
    for h in 0..2 {
        let abs: Vec<f64> = s.axial[h][i0..].iter().map(|v| v.abs()).collect();
        let (_, hi, mean) = post::min_max_mean(&abs);
        ax_half += 0.5 * mean;
        peak_half = peak_half.max(hi);
    }
    let speed = w(&s.gear_speed_deg_s);
    let force = w(&s.total_normal);
    let (smin, smax, smean) = post::min_max_mean(&speed);
    let (fmin, fmax, _) = post::min_max_mean(&force);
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
    let (_, _, mpairs) = post::min_max_mean(&pairs);
    let mut mean_bearing = [0.0; 4];
    for (j, mb) in mean_bearing.iter_mut().enumerate() {
        let m: Vec<f64> = (i0..s.time.len())
            .map(|i| {
                (s.bearing[j][0][i].powi(2)
                    + s.bearing[j][1][i].powi(2)
                    + s.bearing[j][2][i].powi(2))
                .sqrt()
            })
            .collect();
        *mb = post::min_max_mean(&m).2;
    }
    let speed_spectrum = Spectrum::of(&speed, dt);
    let force_spectrum = Spectrum::of(&force, dt);
    let df = 1.0 / (speed.len().max(1) as f64 * dt);
    let peaks = |sp: &Spectrum| -> Vec<(f64, f64)> {
        (1..=5)
            .filter_map(|k| sp.peak_near(k as f64 * fm, 1.5 * df))
            .collect()
    };
    let summary = Summary {
        mesh_frequency_hz: fm,
        steady_start_s: s.time[i0],
        mean_tangential_force_n: mt,
        mean_radial_force_n: mr,
        mean_axial_force_per_half_n: ax_half,
        mean_normal_force_n: mn,
        mean_axial_resultant_n: ma,
        peak_axial_force_per_half_n: peak_half,
        startup_peak_mesh_force_n: startup_peak,
        stage1_end_s: st1,
        stage2_end_s: st2,
        steady_speed_min_deg_s: smin,
        steady_speed_max_deg_s: smax,
        steady_speed_mean_deg_s: smean,
        steady_speed_largest_jump_deg_s: post::largest_jump(&speed),
        steady_mesh_force_min_n: fmin,
        steady_mesh_force_max_n: fmax,
        separated_fraction: separated,
        mean_pairs_in_contact: mpairs,
        mean_bearing_force_n: mean_bearing,
        speed_peaks: peaks(&speed_spectrum),
        force_peaks: peaks(&force_spectrum),
        speed_dominant_hz: speed_spectrum.dominant(0.5 * fm).map_or(0.0, |p| p.0),
        force_dominant_hz: force_spectrum.dominant(0.5 * fm).map_or(0.0, |p| p.0),
    };
    (summary, speed_spectrum, force_spectrum)
}
