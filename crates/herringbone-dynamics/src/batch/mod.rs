//! Several 12-DOF simulations at once: up to [`LANES`] cases that share the
//! fixed-step RK4 grid (steps and samples per period, discarded and kept cycles)
//! are integrated together, one trajectory per SIMD lane (4 × f64: one AVX2
//! register; the portable copy uses SSE2 pairs), for the throughput of
//! bifurcation sweeps over speed (issue 15, item 7).
//!
//! Each lane is the scalar path exactly: the same equations
//! ([`crate::twelve`], paper 000 section 2), the same RK4 (t_k = k h,
//! y_{k+1} = y_k + h/6 (k₁ + 2 (k₂ + k₃) + k₄)), the same initial state, the same
//! samples and statistics ([`crate::simulate`]). Every floating-point operation of
//! a lane is the one the scalar path performs, in its order, with fused
//! multiply-adds exactly where the scalar FMA copy has them (both pick their copy
//! with [`herringbone_ode::with_native_isa_fma`]), so a lane's record equals the
//! scalar record **bit for bit** — which is what `batch/tests.rs` checks (and
//! `herringbone::sweep_batch`'s tests through the facade). Bitwise, not to a tolerance, because a
//! bifurcation sweep runs into chaotic orbits, where any difference in the last
//! bit grows to the orbit's size within a few hundred mesh cycles.
//!
//! What the batch does not take ([`unsupported`]; the caller runs those on the
//! scalar path and records the reason): other models (6-DOF, torsional,
//! multibody), adaptive methods (dp54, bdf: each lane would need its own steps),
//! switching location (steps split per lane), the nondimensional form.
//!
//! The only difference in the outcome is `wall_time_s`: the batch's
//! integration wall time divided by the number of cases in it.

mod bearings;
mod excite;
mod kernel;

use crate::params::{self, Upstream};
use crate::settings::{DynamicsSettings, ModelKind};
use crate::sim::{Counters, GearModel, Method, Record};
use crate::simulate::SimulateOutcome;
use crate::twelve::Model12;
use bearings::BearingLanes;
use excite::{SampleLanes, V};
use herringbone_analysis as an;
use herringbone_core::{Error, Result};
use herringbone_geometry::GearPair;
use herringbone_ode::{OdeSystem, SampleGrid};
use kernel::{Lanes12, Rk4Lanes, Steps};

/// Trajectories per batch: 4 × f64 fill one 256-bit AVX2 register.
pub const LANES: usize = 4;

/// Why a case cannot be integrated in a batch (`None`: it can).
pub fn unsupported(s: &DynamicsSettings) -> Option<String> {
    if s.kind != ModelKind::TwelveDof {
        return Some(format!(
            "model.kind = \"{}\": the SIMD batch integrates the 12-DOF model only",
            match s.kind {
                ModelKind::SixDof => "6dof",
                ModelKind::Torsional => "torsional",
                ModelKind::Multibody => "multibody",
                ModelKind::TwelveDof => "12dof",
            }
        ));
    }
    if !matches!(s.run.method, Method::Rk4 { .. }) {
        return Some(format!(
            "run.method = \"{}\": the SIMD batch takes fixed-step RK4 only (adaptive steps differ per case)",
            s.run.method.name()
        ));
    }
    if s.run.locate_switching {
        return Some(
            "run.locate_switching = true: landing on switching instants splits steps per case"
                .into(),
        );
    }
    if s.nondimensional {
        return Some(
            "model.nondimensional = true: the SIMD batch integrates the SI form only".into(),
        );
    }
    None
}

/// What cases must share to run in one batch: (steps per period, samples per
/// period, discarded cycles, kept cycles). `None` for an unsupported case.
pub fn grid_signature(s: &DynamicsSettings) -> Option<(u32, u32, u32, u32)> {
    match (&s.run.method, unsupported(s)) {
        (Method::Rk4 { steps_per_period }, None) => Some((
            *steps_per_period,
            s.run.samples_per_period,
            s.run.discard_cycles,
            s.run.keep_cycles,
        )),
        _ => None,
    }
}

/// One case of a batch: what [`crate::simulate`] takes.
#[derive(Debug, Clone, Copy)]
pub struct BatchCase<'a> {
    pub pair: Option<&'a GearPair>,
    pub up: &'a Upstream<'a>,
    pub settings: &'a DynamicsSettings,
}

/// A lane ready to integrate: its model, settings and run bookkeeping.
struct Lane<'a> {
    index: usize,
    model: Model12,
    settings: &'a DynamicsSettings,
    y0: Vec<f64>,
    h: f64,
    notes: Vec<String>,
    warnings: Vec<String>,
}

/// Simulate up to [`LANES`] cases in one batch: the result of each is what
/// [`crate::simulate`] gives it (apart from `wall_time_s`). Every case must pass
/// [`unsupported`] and share one [`grid_signature`]; a case that does not is an
/// error of that case (the caller runs it on the scalar path instead).
pub fn simulate_batch(cases: &[BatchCase]) -> Vec<Result<SimulateOutcome>> {
    let mut out: Vec<Option<Result<SimulateOutcome>>> = (0..cases.len()).map(|_| None).collect();
    let sig = cases.first().and_then(|c| grid_signature(c.settings));
    let mut lanes: Vec<Lane> = Vec::with_capacity(LANES);
    for (i, c) in cases.iter().enumerate() {
        if i >= LANES || grid_signature(c.settings).is_none() || grid_signature(c.settings) != sig {
            out[i] = Some(Err(Error::input(
                "run.method",
                c.settings.run.method.name(),
                format!(
                    "this case cannot share the batch ({}); run it on the scalar path",
                    unsupported(c.settings)
                        .unwrap_or_else(|| "another RK4 grid, or more than 4 cases".into())
                ),
            )));
            continue;
        }
        match prepare(i, c) {
            Ok(l) => lanes.push(l),
            Err(e) => out[i] = Some(Err(e)),
        }
    }
    if !lanes.is_empty() {
        for (i, r) in run_lanes(&lanes) {
            out[i] = Some(r);
        }
    }
    out.into_iter()
        .map(|r| r.unwrap_or_else(|| Err(Error::solver(0.0, &[], "batch lane not run"))))
        .collect()
}

/// The scalar [`crate::simulate`] up to the integration, for one 12-DOF case,
/// and the scalar runner's checks before its first step (`RunSettings::validate`,
/// the static state, the grid, the step size), in the scalar order, so a case
/// fails here with the scalar path's error.
fn prepare<'a>(index: usize, c: &BatchCase<'a>) -> Result<Lane<'a>> {
    let s = c.settings;
    let pair = if s.is_lumped() { None } else { c.pair };
    let (p12, mut notes) = params::params12(pair, c.up, s)?;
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
    let model = Model12::new(p12)?;
    s.run.validate()?;
    let mut y0 = vec![0.0; model.dim()];
    model.initial_state(&mut y0)?;
    let grid = grid_of(&model, s);
    grid.check()?;
    let Method::Rk4 { steps_per_period } = s.run.method else {
        return Err(Error::input(
            "run.method",
            s.run.method.name(),
            "must be rk4",
        ));
    };
    let h = grid.period / steps_per_period as f64;
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::solver(
            0.0,
            &y0,
            format!("RK4: step size h = {h} must be finite and > 0"),
        ));
    }
    Ok(Lane {
        index,
        model,
        settings: s,
        y0,
        h,
        notes,
        warnings,
    })
}

fn grid_of(m: &Model12, s: &DynamicsSettings) -> SampleGrid {
    SampleGrid {
        period: m.mesh_period(),
        per_period: s.run.samples_per_period as u64,
        skip_periods: s.run.discard_cycles as u64,
        periods: s.run.keep_cycles as u64,
    }
}

/// An empty record with room for every kept sample ([`Sampler::flush`]
/// appends a block's samples at a time). Content, not capacity, is what equals
/// the scalar `Record`.
fn sized_record(s: &DynamicsSettings, dim: usize) -> Record {
    let n = s.run.keep_cycles as usize * s.run.samples_per_period as usize;
    let v = || Vec::with_capacity(n);
    Record {
        time_s: v(),
        mesh_acceleration: v(),
        axial_acceleration: v(),
        delta: [v(), v()],
        delta_dot: [v(), v()],
        force: [v(), v()],
        stiffness: v(),
        poincare_states: Vec::with_capacity(s.run.keep_cycles as usize * dim),
        samples_per_period: s.run.samples_per_period as usize,
        bearings: Default::default(),
    }
}

/// Integrate the lanes together and finish each case as the scalar path does.
fn run_lanes(lanes: &[Lane]) -> Vec<(usize, Result<SimulateOutcome>)> {
    let n_real = lanes.len();
    // Unused lanes repeat the last real case; their results are dropped.
    let pick = |l: usize| &lanes[l.min(n_real - 1)];
    let params: Vec<&crate::twelve::Params12> = (0..LANES).map(|l| &pick(l).model.params).collect();
    let m = match Lanes12::new(&params) {
        Ok(m) => m,
        Err(e) => return lanes.iter().map(|l| (l.index, Err(e.clone()))).collect(),
    };
    let s0 = lanes[0].settings;
    let Method::Rk4 { steps_per_period } = s0.run.method else {
        return Vec::new();
    };
    let n_per = steps_per_period as u64;
    let spp = s0.run.samples_per_period as u64;
    let run = Run {
        h: std::array::from_fn(|l| pick(l).h),
        n_steps: (s0.run.discard_cycles as u64 + s0.run.keep_cycles as u64) * n_per,
        first: s0.run.discard_cycles as u64 * n_per,
        stride: n_per / spp,
    };
    let mut y = [[0.0; LANES]; 24];
    for (l, row) in (0..LANES).map(|l| (l, &pick(l).y0)) {
        for i in 0..24 {
            y[i][l] = row[i];
        }
    }
    let mut records: Vec<Record> = (0..n_real)
        .map(|l| Record {
            bearings: lanes[l].model.bearing_channels(),
            ..sized_record(lanes[l].settings, 24)
        })
        .collect();
    let mut failed: Vec<Option<Error>> = vec![None; n_real];
    let sl = SampleLanes::new(&params);
    let t0 = std::time::Instant::now();
    let written = herringbone_ode::with_native_isa_fma(
        (&m, &mut y, &mut records, &mut failed, &sl, &run),
        #[inline(always)]
        |(m, y, r, f, ms, run)| integrate::<false>(m, y, r, f, ms, run),
        #[inline(always)]
        |(m, y, r, f, ms, run)| integrate::<true>(m, y, r, f, ms, run),
    );
    debug_assert!(records.iter().all(|r| r.time_s.len() == written));
    let wall = t0.elapsed().as_secs_f64() / n_real as f64;
    let counters = Counters {
        steps: run.n_steps,
        rejected: 0,
        rhs_evaluations: 4 * run.n_steps,
    };
    lanes
        .iter()
        .zip(records)
        .zip(failed)
        .map(|((lane, record), fail)| {
            let r = match fail {
                Some(e) => Err(e),
                None => finish(lane, record, counters, wall),
            };
            (lane.index, r)
        })
        .collect()
}

/// The fixed-step grid all lanes share (their step sizes differ).
struct Run {
    h: V,
    n_steps: u64,
    first: u64,
    stride: u64,
}

/// The channels of a record's samples: t, the mesh and axial accelerations,
/// Δ, Δ̇ and W of each half, and k_m.
const CHANNELS: usize = 10;

/// Steps whose excitations are computed together before they are integrated
/// (a divisor of the 64 between finiteness checks).
const BLOCK: usize = 16;

/// The scalar `Rk4::run_plain` with the `run_sampled` observer and the `Record`
/// sink, for all lanes at once. A lane whose state becomes non-finite gets the
/// scalar path's error at the same step; the others go on. Returns the number
/// of samples written.
///
/// The excitations of [`BLOCK`] steps (at t, t + h/2 and t + h each) are
/// computed first, in their own loop: they are functions of time alone, and
/// the table reads (a gather per lane) and the pulse's sine kept inside the RK4
/// stages spilled the whole stage state (when the sine was libm's, around
/// every call).
#[inline(always)]
fn integrate<const FMA: bool>(
    m: &Lanes12,
    y: &mut [V; 24],
    records: &mut [Record],
    failed: &mut [Option<Error>],
    sl: &SampleLanes,
    run: &Run,
) -> usize {
    let n_real = records.len();
    let mut ws = Rk4Lanes::default();
    let st = Steps::new(run.h);
    let mut next = run.first;
    let mut sampler = Sampler::new(records);
    let t0 = 0.0_f64;
    let mut yl = [0.0; 24];
    let lane_of = |x: &[V; 24], l: usize, out: &mut [f64; 24]| {
        for i in 0..24 {
            out[i] = x[i][l];
        }
    };
    let time = |k: u64| -> V { std::array::from_fn(|l| t0 + k as f64 * run.h[l]) };
    let mut ex = [[excite::Exc::default(); 3]; BLOCK];
    let mut k0 = 0u64;
    while k0 < run.n_steps {
        let nb = (run.n_steps - k0).min(BLOCK as u64) as usize;
        for (b, e) in ex.iter_mut().enumerate().take(nb) {
            let t = time(k0 + b as u64);
            // The scalar stage times t + h/2 and t + h (not t_{k+1} = (k + 1) h).
            let (th2, th) = (add(t, st.h2), add(t, st.h));
            *e = [
                m.excitation::<FMA>(&t),
                m.excitation::<FMA>(&th2),
                m.excitation::<FMA>(&th),
            ];
        }
        for (b, [e1, e2, e4]) in ex.iter().enumerate().take(nb) {
            let k = k0 + b as u64;
            ws.first_stage::<FMA>(m, e1, &st, y);
            if k == next {
                let t = time(k);
                sampler.take(records, sl, &m.plain(&t), y, &ws.a1, t);
                next += run.stride;
            }
            ws.finish_step::<FMA>(m, e2, e4, &st, y);
            if k & 63 == 63 {
                for l in 0..n_real {
                    if failed[l].is_none() && !(0..24).all(|i| y[i][l].is_finite()) {
                        lane_of(y, l, &mut yl);
                        failed[l] = Some(Error::solver(
                            time(k)[l] + run.h[l],
                            &yl,
                            "RK4: state became non-finite (step too large for the system's stiffness?)",
                        ));
                    }
                }
                if failed.iter().all(Option::is_some) {
                    return sampler.finish(records);
                }
            }
        }
        sampler.flush(records);
        k0 += nb as u64;
    }
    for l in 0..n_real {
        if failed[l].is_none() && !(0..24).all(|i| y[i][l].is_finite()) {
            lane_of(y, l, &mut yl);
            failed[l] = Some(Error::solver(
                t0 + run.n_steps as f64 * run.h[l],
                &yl,
                "RK4: state became non-finite",
            ));
        }
    }
    sampler.finish(records)
}

/// Per-lane sum (the step times' t + h/2 and t + h).
#[inline(always)]
fn add(a: V, b: V) -> V {
    std::array::from_fn(|l| a[l] + b[l])
}

/// The kept samples of a block of steps, held across the lanes until the
/// block ends and then appended to each lane's record channel by channel (a
/// channel's values in a row, where storing each value as it came went through
/// four records' ten channels at every sample).
/// The bearing statistics are pushed across the lanes at once
/// ([`BearingLanes`]) when every lane has the same channels.
struct Sampler {
    /// The held samples per lane and channel ([`CHANNELS`]), each channel's
    /// values in a row, so that a flush appends them as one slice.
    stage: [[[f64; BLOCK]; CHANNELS]; LANES],
    /// Samples in `stage`.
    held: usize,
    /// Samples taken (written or held).
    j: usize,
    per_period: usize,
    bearings: Option<BearingLanes>,
}

impl Sampler {
    fn new(records: &[Record]) -> Self {
        // Unused lanes repeat the last real one.
        let stats: Vec<&crate::bearing::BearingStats> = (0..LANES)
            .filter_map(|l| records.get(l).or(records.last()).map(|r| &r.bearings))
            .collect();
        Sampler {
            stage: [[[0.0; BLOCK]; CHANNELS]; LANES],
            held: 0,
            j: 0,
            per_period: records.first().map_or(1, |r| r.samples_per_period.max(1)),
            bearings: BearingLanes::new(&stats),
        }
    }

    /// Sample `j` of every lane: what the scalar `Record` sink pushes
    /// (`accelerations`, `mesh_state`, the bearing forces, the Poincaré state
    /// every period, the progress every `progress::EVERY` samples), from the
    /// batch's own state, the stage's accelerations and the unfused k_m at this time.
    #[inline(always)]
    fn take(
        &mut self,
        records: &mut [Record],
        sl: &SampleLanes,
        km_plain: &[V; 2],
        y: &[V; 24],
        a1: &[V; 12],
        t: V,
    ) {
        let j = self.j;
        // A block of BLOCK steps holds at most BLOCK samples (one per step at
        // most), and `integrate` flushes after every block: the test only keeps
        // an index the grid never produces from panicking.
        if self.held < BLOCK {
            let s = sl.sample(km_plain, y, a1);
            let b = self.held;
            for (l, st) in self.stage.iter_mut().enumerate() {
                let v = [
                    t[l],
                    s.mesh_acceleration[l],
                    s.axial_acceleration[l],
                    s.delta[0][l],
                    s.delta_dot[0][l],
                    s.force[0][l],
                    s.delta[1][l],
                    s.delta_dot[1][l],
                    s.force[1][l],
                    s.stiffness[l],
                ];
                for (c, x) in st.iter_mut().zip(v) {
                    c[b] = x;
                }
            }
            self.held += 1;
        }
        match &mut self.bearings {
            Some(b) => b.push(y),
            None => {
                for (l, r) in records.iter_mut().enumerate() {
                    if !r.bearings.is_empty() {
                        let yl: [f64; 24] = std::array::from_fn(|i| y[i][l]);
                        r.bearings.push(&yl);
                    }
                }
            }
        }
        // The lanes share the samples per period (`grid_signature`).
        if j % self.per_period == 0 {
            for (l, r) in records.iter_mut().enumerate() {
                r.poincare_states.extend(y.iter().map(|x| x[l]));
            }
        }
        if j % crate::progress::EVERY == 0 {
            crate::progress::set_done(j as u64);
        }
        self.j += 1;
    }

    /// Append the held samples to the records.
    fn flush(&mut self, records: &mut [Record]) {
        let n = self.held;
        for (r, st) in records.iter_mut().zip(&self.stage) {
            let [t, am, az, d0, dd0, f0, d1, dd1, f1, k] = st;
            r.time_s.extend_from_slice(&t[..n]);
            r.mesh_acceleration.extend_from_slice(&am[..n]);
            r.axial_acceleration.extend_from_slice(&az[..n]);
            r.delta[0].extend_from_slice(&d0[..n]);
            r.delta_dot[0].extend_from_slice(&dd0[..n]);
            r.force[0].extend_from_slice(&f0[..n]);
            r.delta[1].extend_from_slice(&d1[..n]);
            r.delta_dot[1].extend_from_slice(&dd1[..n]);
            r.force[1].extend_from_slice(&f1[..n]);
            r.stiffness.extend_from_slice(&k[..n]);
        }
        self.held = 0;
    }

    /// Flush, and give each lane its bearing statistics; the samples taken.
    fn finish(mut self, records: &mut [Record]) -> usize {
        self.flush(records);
        if let Some(b) = &self.bearings {
            for (l, r) in records.iter_mut().enumerate() {
                b.write(l, &mut r.bearings);
            }
        }
        self.j
    }
}

/// The scalar `run_model` after the integration, and `simulate`'s 12-DOF tail.
fn finish(lane: &Lane, record: Record, counters: Counters, wall: f64) -> Result<SimulateOutcome> {
    let s = lane.settings;
    let p = &lane.model.params;
    let (sb, m_p, floating) = (p.beta_1_rad.sin(), p.m_p, p.k_pz == 0.0 && p.c_pz == 0.0);
    let mut out = crate::simulate::outcome(
        &lane.model,
        s.run.method.name(),
        counters,
        wall,
        record,
        s,
        lane.notes.clone(),
        lane.warnings.clone(),
    )?;
    if floating {
        let f = &out.record.force;
        let a: Vec<f64> = f[0]
            .iter()
            .zip(&f[1])
            .map(|(w1, w2)| -sb * (w1 - w2) / (2.0 * m_p))
            .collect();
        out.summary.rms_pinion_axial_com_acceleration_m_s2 = Some(an::rms(&a));
    }
    out.source = s.source.clone();
    Ok(out)
}

#[cfg(test)]
mod tests;
