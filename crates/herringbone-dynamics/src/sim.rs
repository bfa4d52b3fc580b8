//! Running a lumped model: integration from the static equilibrium over discarded
//! and kept mesh cycles, sampling the outputs at fixed phases of the kept cycles.
//!
//! The sampling follows ../shared/bench/README.md exactly: samples at
//! `t_j = T_m j / n_s` for `j = n_d n_s … (n_d + n_k) n_s − 1`; accelerations come
//! from the equations of motion at the sample points (RK4: the first stage of the
//! step starting there; DP54: f at the dense-output state), never from finite
//! differences. Statistics are taken over the kept samples.
//!
//! Everything is generic over the model and over a [`Sink`] that consumes the
//! samples, so the RMS-only path used by benchmarks and sweeps and the full
//! recording path share one monomorphised loop.

use crate::bearing::BearingStats;
use herringbone_core::{check, Error, Result};
use herringbone_ode::bdf::{Bdf, BdfOptions};
use herringbone_ode::rk::{Dp54, Rk4};
use herringbone_ode::{Integrator, OdeSystem, SampleGrid, StepControl};

/// Deflections, velocities, forces and stiffness of both meshes (index 0: left
/// half, 1: right; single-mesh models repeat the one mesh).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshState {
    /// Δ (m): the mesh deflection along the normal line of action (DTE).
    pub delta: [f64; 2],
    /// dΔ/dt (m/s).
    pub delta_dot: [f64; 2],
    /// Dynamic mesh force W = c_m Δ̇ + k_m f(Δ) (N).
    pub force: [f64; 2],
    /// k_m(t) (N/m).
    pub stiffness: [f64; 2],
}

/// What every lumped gear model provides to the runner.
pub trait GearModel: OdeSystem {
    /// `"torsional"`, `"6dof"`, `"12dof"`.
    fn name(&self) -> &'static str;
    /// Mesh period T_m (s).
    fn mesh_period(&self) -> f64;
    /// The initial state (static equilibrium).
    fn initial_state(&self, y: &mut [f64]) -> Result<()>;
    /// (circumferential mesh acceleration of the left pair, pinion axial
    /// acceleration) from the state derivative.
    fn accelerations(&self, dydt: &[f64]) -> (f64, f64);
    /// Mesh quantities at (t, y).
    fn mesh_state(&self, t: f64, y: &[f64]) -> MeshState;
    /// Half the backlash b (m).
    fn half_backlash(&self) -> f64;
    /// The static normal mesh force of one mesh from the torque (N), the
    /// reference of the dynamic factor.
    fn nominal_mesh_force(&self) -> f64;
    /// Absolute tolerances per state for a displacement scale `scale` (m).
    fn default_atol(&self, scale: f64) -> Vec<f64>;
    /// Names of the DOFs (the first half of the state).
    fn dof_names(&self) -> &'static [&'static str];
    /// The bearing channels of the model ([`crate::bearing`]), before any sample;
    /// none for a model without bearing DOFs.
    fn bearing_channels(&self) -> BearingStats {
        BearingStats::default()
    }
}

/// The integration method.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "name", rename_all = "snake_case")]
pub enum Method {
    /// Classical RK4 with a fixed number of steps per mesh period.
    Rk4 {
        /// Steps per mesh period (a multiple of the samples per period).
        steps_per_period: u32,
    },
    /// Adaptive Dormand–Prince 5(4) (SciPy's RK45).
    Dp54 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: Atol,
    },
    /// Variable-order BDF (orders 1–5, SciPy's BDF form, finite-difference or
    /// analytic Jacobian; herringbone-ode's `Bdf`) for stiff supports: stiff
    /// bearings or shaft couplings make the explicit methods' step size follow
    /// the highest natural frequency, the implicit one only the accuracy.
    Bdf {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: Atol,
    },
}

/// Absolute tolerance of the adaptive method.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Atol {
    /// A displacement scale (m): the model turns it into per-state tolerances
    /// (angles scale/R, velocities × 2π f_m — the bench's rule).
    Scale(f64),
    /// One value per state.
    PerState(Vec<f64>),
}

impl Method {
    /// `"rk4"`, `"dp54"` or `"bdf"`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 { .. } => "rk4",
            Method::Dp54 { .. } => "dp54",
            Method::Bdf { .. } => "bdf",
        }
    }
}

/// How long to run and how to sample.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunSettings {
    /// Mesh cycles integrated and discarded before statistics.
    pub discard_cycles: u32,
    /// Mesh cycles kept for statistics.
    pub keep_cycles: u32,
    /// Samples per mesh period.
    pub samples_per_period: u32,
    /// The integrator.
    pub method: Method,
    /// Land steps on the switching instants (backlash boundaries |Δ| = b and the
    /// impact pulse's start and end) instead of stepping across them
    /// (`run.locate_switching`, default false).
    pub locate_switching: bool,
}

impl Default for RunSettings {
    /// The bench's settings: 100 discarded, 200 kept cycles, 100 samples per
    /// period, DP54 at rtol 1e-6.
    fn default() -> Self {
        RunSettings {
            discard_cycles: 100,
            keep_cycles: 200,
            samples_per_period: 100,
            locate_switching: false,
            method: Method::Dp54 {
                rtol: 1e-6,
                atol: Atol::Scale(1e-12),
            },
        }
    }
}

impl RunSettings {
    /// Check the settings (keys named as in `[run]`).
    pub fn validate(&self) -> Result<()> {
        check("run.keep_cycles", self.keep_cycles as f64).integer_in(1, 1_000_000)?;
        check("run.samples_per_period", self.samples_per_period as f64).integer_in(1, 100_000)?;
        match &self.method {
            Method::Rk4 { steps_per_period } => {
                check("run.steps_per_period", *steps_per_period as f64)
                    .integer_in(1, 10_000_000)?;
                if steps_per_period % self.samples_per_period != 0 {
                    return Err(Error::input(
                        "run.steps_per_period",
                        steps_per_period,
                        format!(
                            "must be a multiple of run.samples_per_period = {} (samples fall on step starts)",
                            self.samples_per_period
                        ),
                    ));
                }
            }
            Method::Dp54 { rtol, atol } | Method::Bdf { rtol, atol } => {
                if self.locate_switching && matches!(self.method, Method::Bdf { .. }) {
                    return Err(Error::input(
                        "run.locate_switching",
                        true,
                        "is not available with run.method = \"bdf\" (BDF does not land steps on switching instants): use run.method = \"dp54\" or \"rk4\", or run.locate_switching = false",
                    ));
                }
                check("run.rtol", *rtol).in_open(0.0, 1.0)?;
                match atol {
                    Atol::Scale(s) => {
                        check("run.atol_m", *s).positive()?;
                    }
                    Atol::PerState(v) => {
                        for a in v {
                            check("run.atol", *a).positive()?;
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// Integrator counters of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct Counters {
    /// Attempted steps (accepted + rejected).
    pub steps: u64,
    /// Rejected steps (0 for RK4).
    pub rejected: u64,
    /// Right-hand-side evaluations by the integrator (not counting the ones at the
    /// output samples, as the bench's `nfev`).
    pub rhs_evaluations: u64,
}

/// Consumer of the kept samples.
pub trait Sink<M: GearModel + ?Sized> {
    /// One sample at time `t`, state `y`, derivative `dydt`, index `j` from 0.
    fn push(&mut self, model: &M, j: usize, t: f64, y: &[f64], dydt: &[f64]);
}

/// Sums of squares of the two output accelerations: the benchmark's statistic.
#[derive(Debug, Clone, Copy, Default)]
pub struct RmsSink {
    pub sum_mesh: f64,
    pub sum_axial: f64,
    pub n: usize,
}

impl RmsSink {
    /// (RMS mesh, RMS axial acceleration).
    pub fn rms(&self) -> (f64, f64) {
        let n = self.n.max(1) as f64;
        ((self.sum_mesh / n).sqrt(), (self.sum_axial / n).sqrt())
    }
}

impl<M: GearModel + ?Sized> Sink<M> for RmsSink {
    #[inline(always)]
    fn push(&mut self, model: &M, _j: usize, _t: f64, _y: &[f64], dydt: &[f64]) {
        let (am, az) = model.accelerations(dydt);
        self.sum_mesh += am * am;
        self.sum_axial += az * az;
        self.n += 1;
    }
}

/// Every output channel at every kept sample (preallocated, no per-sample
/// allocation).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Record {
    pub time_s: Vec<f64>,
    pub mesh_acceleration: Vec<f64>,
    pub axial_acceleration: Vec<f64>,
    /// Δ₁, Δ₂ (m).
    pub delta: [Vec<f64>; 2],
    /// dΔ/dt of both meshes (m/s).
    pub delta_dot: [Vec<f64>; 2],
    /// W of both meshes (N).
    pub force: [Vec<f64>; 2],
    /// k_m(t) of mesh 1 (N/m).
    pub stiffness: Vec<f64>,
    /// Full states at the start of every kept mesh period (Poincaré section),
    /// row-major, `dim` per row.
    pub poincare_states: Vec<f64>,
    /// Samples per period (to find the Poincaré points).
    pub samples_per_period: usize,
    /// Each bearing's force statistics over the kept samples (accumulated, no
    /// series; empty for a model without bearing DOFs).
    #[serde(default)]
    pub bearings: BearingStats,
}

impl Record {
    fn with_capacity(n: usize, spp: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Record {
            time_s: v(),
            mesh_acceleration: v(),
            axial_acceleration: v(),
            delta: [v(), v()],
            delta_dot: [v(), v()],
            force: [v(), v()],
            stiffness: v(),
            poincare_states: Vec::new(),
            samples_per_period: spp,
            bearings: BearingStats::default(),
        }
    }
}

impl<M: GearModel + ?Sized> Sink<M> for Record {
    fn push(&mut self, model: &M, j: usize, t: f64, y: &[f64], dydt: &[f64]) {
        let (am, az) = model.accelerations(dydt);
        let ms = model.mesh_state(t, y);
        self.time_s.push(t);
        self.mesh_acceleration.push(am);
        self.axial_acceleration.push(az);
        for h in 0..2 {
            self.delta[h].push(ms.delta[h]);
            self.delta_dot[h].push(ms.delta_dot[h]);
            self.force[h].push(ms.force[h]);
        }
        self.stiffness.push(ms.stiffness[0]);
        self.bearings.push(y);
        if j % crate::progress::EVERY == 0 {
            crate::progress::set_done(j as u64);
        }
        if j % self.samples_per_period == 0 {
            self.poincare_states.extend_from_slice(y);
        }
    }
}

/// Integrate `model` with `settings`, feeding the kept samples to `sink`. The
/// methods differ only in how they are built; the run is one loop for all
/// ([`herringbone_ode::Integrator::run_sampled`] in [`drive`]).
pub fn run_with<M: GearModel, K: Sink<M>>(
    model: &mut M,
    settings: &RunSettings,
    sink: &mut K,
) -> Result<Counters> {
    settings.validate()?;
    let n = model.dim();
    let grid = SampleGrid {
        period: model.mesh_period(),
        per_period: settings.samples_per_period as u64,
        skip_periods: settings.discard_cycles as u64,
        periods: settings.keep_cycles as u64,
    };
    let mut y0 = vec![0.0; n];
    model.initial_state(&mut y0)?;
    // Tolerances and switching location of the adaptive methods, keys of `[run]`.
    let step = |model: &M, rtol: f64, atol: &Atol, base: StepControl| StepControl {
        rtol,
        atol: match atol {
            Atol::Scale(s) => model.default_atol(*s),
            Atol::PerState(v) => v.clone(),
        },
        locate_switching: settings.locate_switching,
        ..base
    };
    match &settings.method {
        Method::Rk4 { steps_per_period } => {
            let mut rk = Rk4::new(n).with_steps_per_period(*steps_per_period as u64);
            rk.set_locate_switching(settings.locate_switching);
            drive(&mut rk, model, &y0, &grid, sink)
        }
        Method::Dp54 { rtol, atol } => {
            let opts = step(model, *rtol, atol, StepControl::default());
            let mut s = Dp54::new(n, opts).map_err(|e| e.in_section("run"))?;
            drive(&mut s, model, &y0, &grid, sink)
        }
        Method::Bdf { rtol, atol } => {
            let base = BdfOptions::default();
            let opts = BdfOptions {
                step: step(model, *rtol, atol, base.step.clone()),
                ..base
            };
            let mut s = Bdf::new(n, opts).map_err(|e| e.in_section("run"))?;
            drive(&mut s, model, &y0, &grid, sink)
        }
    }
}

/// The one integration loop: `integrator` over the kept samples of `grid`,
/// each handed to `sink` with the method's own derivative.
fn drive<I: Integrator, M: GearModel, K: Sink<M>>(
    integrator: &mut I,
    model: &mut M,
    y0: &[f64],
    grid: &SampleGrid,
    sink: &mut K,
) -> Result<Counters> {
    let w = integrator.run_sampled(model, y0, grid, |m, j, t, y, dydt| {
        sink.push(m, j, t, y, dydt)
    })?;
    Ok(Counters {
        steps: w.steps,
        rejected: w.rejected,
        rhs_evaluations: w.rhs_evaluations,
    })
}

/// RMS of the two output accelerations (the benchmark's result).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RmsResult {
    pub rms_mesh_acceleration: f64,
    pub rms_axial_acceleration: f64,
    pub samples: usize,
    pub counters: Counters,
}

/// Run and return only the RMS values (the fast path: benches, sweeps).
pub fn run_rms<M: GearModel>(model: &mut M, settings: &RunSettings) -> Result<RmsResult> {
    let mut sink = RmsSink::default();
    let counters = run_with(model, settings, &mut sink)?;
    let (m, a) = sink.rms();
    Ok(RmsResult {
        rms_mesh_acceleration: m,
        rms_axial_acceleration: a,
        samples: sink.n,
        counters,
    })
}

/// Run and record every output channel.
pub fn run_record<M: GearModel>(
    model: &mut M,
    settings: &RunSettings,
) -> Result<(Record, Counters)> {
    let n = (settings.keep_cycles as usize) * settings.samples_per_period as usize;
    let mut rec = Record::with_capacity(n, settings.samples_per_period as usize);
    rec.bearings = model.bearing_channels();
    rec.poincare_states
        .reserve(settings.keep_cycles as usize * model.dim());
    crate::progress::set_total(n as u64);
    let c = run_with(model, settings, &mut rec)?;
    Ok((rec, c))
}
