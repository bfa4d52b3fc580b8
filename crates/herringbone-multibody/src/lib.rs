//! Rigid multibody start-up and steady-speed simulation of a herringbone pair with
//! geometric tooth contact (the IMPACT penalty law of MSC Adams), STEP drives and a
//! stiff BDF integrator (papers 001, 002, 003).
//!
//! Data flow: the validated [`GearPair`] (geometry stage) and
//! [`config::MultibodyConfig`] (`[multibody]`, validated by the facade's `Inputs`) →
//! [`mesh::ToothContact`] (closed-form flank gaps, IMPACT per slice) →
//! [`model::Model`] (equations of motion) → [`herringbone_ode::bdf::Bdf`] (output
//! at fixed intervals) → [`record`] (time histories, bearing forces) →
//! [`post`] (stages, steady statistics, spectra) → [`StartupOutcome`].
//!
//! ```no_run
//! # fn main() -> herringbone_core::Result<()> {
//! use herringbone_core::Doc;
//! let text = std::fs::read_to_string("examples/paper002_startup_backlash_0.toml").unwrap();
//! let doc = Doc::parse(&text, "paper002")?;
//! let pair = herringbone_geometry::case::from_doc(&doc)?;
//! let cfg = herringbone_multibody::config::MultibodyConfig::from_doc(
//!     &doc,
//!     pair.operating.pinion_speed,
//!     pair.operating.load_torque,
//!     2.0 * pair.face_width + pair.groove_width,
//! )?;
//! let run = herringbone_multibody::simulate(&pair, &cfg, |_t, _end| {})?;
//! println!("start-up peak {:.1} N", run.summary.startup_peak_mesh_force_n);
//! # Ok(())
//! # }
//! ```

#![allow(clippy::needless_range_loop)] // index loops over halves, flanks, axes read as the formulas

pub mod adams;
pub mod config;
pub mod flank;
pub mod mesh;
pub mod model;
pub mod outcome;
pub mod post;
pub mod record;

pub use outcome::{
    BearingForceHistory, BearingForceMeans, BearingForces, ForceErrorPercent, ForcePeak, SpeedPeak,
    StageEnds, StartupOutcome, StartupSeries, StartupSummary, SteadySpectrum, TheoreticalForces,
    BEARINGS,
};

use config::{Drive, MultibodyConfig};
use herringbone_core::Result;
use herringbone_geometry::deviation::PairDeviations;
use herringbone_geometry::GearPair;
use herringbone_ode::bdf::{Bdf, BdfOptions};
use herringbone_ode::StepControl;
use mesh::{ContactGeometry, ToothContact};
use model::Model;

/// Top-level case-file sections this stage reads.
pub const SECTIONS: &[&str] = &["multibody"];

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

/// The pieces of a run, before integration: the model and the BDF options
/// (tolerances from `multibody.error`).
pub struct Setup {
    pub model: Model,
    pub options: BdfOptions,
    /// Reference pinion speed (rad/s): the drive speed, or `[operating]`'s for a torque drive.
    pub reference_speed: f64,
    /// Transverse backlash at the assembled centre distance (m).
    pub transverse_backlash: f64,
}

/// Build the model of `pair` with the `[multibody]` settings `cfg` (ideal teeth).
pub fn setup(pair: &GearPair, cfg: &MultibodyConfig) -> Result<Setup> {
    setup_with(pair, cfg, None)
}

/// [`setup`] with each tooth's manufacturing deviations in the contact
/// ([`flank`]); all-zero deviations are the ideal teeth (the same numbers).
pub fn setup_with(
    pair: &GearPair,
    cfg: &MultibodyConfig,
    deviations: Option<&PairDeviations>,
) -> Result<Setup> {
    let geom = ContactGeometry::from_pair(pair);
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
    if let Some(d) = deviations.filter(|d| !d.is_zero()) {
        let rs = geom.pinion_base_radius + geom.gear_base_radius;
        let alpha_w0 = (rs / geom.center_distance).min(1.0).acos();
        contact.set_deviations(Some(flank::MeshDeviations::from_pair(
            d,
            [pair.pinion.teeth as usize, pair.gear.teeth as usize],
            pair.pinion.transverse_pressure_angle.cos(),
            alpha_w0,
        )?));
    }
    let inertia = [pair.pinion.polar_inertia, pair.gear.polar_inertia];
    let mass = [pair.pinion.mass, pair.gear.mass];
    for (i, name) in ["pinion", "gear"].iter().enumerate() {
        herringbone_core::check(&format!("{name}.inertia_kg_m2"), inertia[i]).positive()?;
        herringbone_core::check(&format!("{name}.mass_kg"), mass[i]).positive()?;
    }
    check_penetration(pair, cfg, &geom)?;
    let model = Model::new(contact, cfg, inertia, mass);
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
        model,
        options,
        reference_speed: w_ref,
        transverse_backlash: jbt,
    })
}

/// Largest static tooth interpenetration, as a fraction of the normal module,
/// that the rigid-tooth IMPACT contact may need to carry the applied torques.
///
/// The contact model is rigid teeth with a small overlap δ carrying
/// F = k δ^e. At a tenth of the module the overlap is already ~6 % of the
/// tooth thickness at the pitch circle (π m_n / 2) and two orders of magnitude
/// above real tooth deflections (tens of µm at full load); beyond it the flank
/// gap functions no longer describe contact (teeth pass through each other)
/// and the integration degenerates (torque 1e9 N m: 2.1e6 steps in 36 s, then
/// "more than … steps", issue 16 item 9).
pub const MAX_PENETRATION_MODULES: f64 = 0.1;

/// Refuse torques whose static interpenetration exceeds
/// [`MAX_PENETRATION_MODULES`]: the gear torque T₂ (the load, or the drive
/// torque × z₂/z₁) over the gear base radius is the transverse force, half of it
/// per helix half, carried in the worst case by one tooth pair:
/// δ = (T₂ / (2 r_b2 k))^(1/e).
fn check_penetration(pair: &GearPair, cfg: &MultibodyConfig, geom: &ContactGeometry) -> Result<()> {
    let ratio = pair.gear.teeth as f64 / pair.pinion.teeth as f64;
    let mut torques = vec![(cfg.load_key, cfg.load.value, cfg.load.value)];
    if let Drive::Torque(r) = cfg.drive {
        torques.push(("multibody.drive.torque_nm", r.value, r.value.abs() * ratio));
    }
    let k = cfg.impact.stiffness;
    let e = cfg.impact.exponent;
    let limit = MAX_PENETRATION_MODULES * pair.normal_module;
    let t_max = 2.0 * geom.gear_base_radius * k * limit.powf(e);
    for (key, value, t2) in torques {
        let delta = (t2 / (2.0 * geom.gear_base_radius * k)).powf(1.0 / e);
        if delta.is_nan() || delta > limit {
            let per_gear = if key == "multibody.drive.torque_nm" {
                format!(
                    " on the pinion ({} N m on the gear)",
                    herringbone_core::input::fmt_num(t2)
                )
            } else {
                String::new()
            };
            return Err(herringbone_core::Error::input(
                key,
                herringbone_core::input::fmt_num(value),
                format!(
                    "must be at most {t_max:.3e} N m on the gear for this pair and contact law: \
                     the torque{per_gear} needs a static tooth interpenetration of {:.3e} mm, \
                     more than {MAX_PENETRATION_MODULES} normal module ({} mm) that the \
                     rigid-tooth contact (multibody.contact.stiffness_n_per_mm, exponent) \
                     can represent",
                    delta * 1e3,
                    herringbone_core::input::fmt_num(limit * 1e3),
                ),
            ));
        }
    }
    Ok(())
}

/// Run the start-up of `pair` with the `[multibody]` settings `cfg`.
/// `progress(t, end_time)` is called as the integration passes output times.
pub fn simulate(
    pair: &GearPair,
    cfg: &MultibodyConfig,
    progress: impl FnMut(f64, f64),
) -> Result<StartupOutcome> {
    simulate_with(pair, cfg, None, progress)
}

/// [`simulate`] with each tooth's manufacturing deviations in the contact.
pub fn simulate_with(
    pair: &GearPair,
    cfg: &MultibodyConfig,
    deviations: Option<&PairDeviations>,
    mut progress: impl FnMut(f64, f64),
) -> Result<StartupOutcome> {
    let started = std::time::Instant::now();
    let Setup {
        mut model,
        options: opts,
        reference_speed: w_ref,
        transverse_backlash: jbt,
    } = setup_with(pair, cfg, deviations)?;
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
    let teeth = [pair.pinion.teeth, pair.gear.teeth];
    let (series, bearing_forces) = record::collect(&model, cfg, teeth, &t_out, &states, n)?;
    let mesh_frequency_hz = pair.pinion.teeth as f64 * w_ref / (2.0 * std::f64::consts::PI);
    let nf = pair.nominal_forces_at_torque(cfg.load.value);
    let theory = TheoreticalForces {
        tangential_n: nf.tangential,
        radial_n: nf.radial,
        axial_per_half_n: nf.axial_per_half,
        normal_n: nf.normal,
    };
    let steady = post::summarize(&series, &bearing_forces, cfg, mesh_frequency_hz, dt, theory)?;
    let post::Steady {
        mut summary,
        stages,
        speed_spectrum,
        force_spectrum,
    } = steady;
    summary.steps = stats.steps;
    summary.rhs_evaluations = stats.rhs_evaluations;
    summary.error_rejections = stats.error_rejections;
    summary.newton_failures = stats.newton_failures;
    summary.jacobian_evaluations = stats.jacobian_evaluations;
    summary.lu_decompositions = stats.lu_decompositions;
    summary.center_distance_mm = pair.center_distance * 1e3;
    summary.normal_backlash_mm = pair.normal_backlash * 1e3;
    summary.transverse_backlash_mm = jbt * 1e3;
    summary.wall_time_s = started.elapsed().as_secs_f64();
    Ok(StartupOutcome {
        summary,
        stages,
        series,
        bearing_forces,
        speed_spectrum,
        force_spectrum,
        warnings: pair.warnings.clone(),
    })
}
