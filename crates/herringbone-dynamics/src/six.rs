//! Paper 001's 6-DOF bending–torsion model of the whole herringbone pair, and
//! the torsional model on the relative mesh coordinate.
//!
//! 6-DOF: `δ = [x_p, y_p, θ_p, x_g, y_g, θ_g]` (y along the transverse line of
//! action, x across it, θ rotation). The two halves act in parallel and their
//! axial forces cancel, so (paper 001, section 1)
//!
//! ```text
//! k_my = k_m cos²β,  c_my = c_m cos²β,  e_y = e cos β
//! Δ_t  = y_p − y_g + R_p θ_p − R_g θ_g − e_y(t)
//! F_y  = k_my f(Δ_t) + c_my dΔ_t/dt          (f: dead zone of half-width b / cos β)
//! F_f  = λ f F_n                             (friction, across the line of action)
//! M δ̈ + C δ̇ + K δ = P(t),   C = αM + βK (Rayleigh) or per-element ratios
//! ```
//! with k_m, c_m the herringbone values (both halves: twice one half's), and the
//! same sign convention as the 12-DOF model, so that with f = 0 and no TE it is
//! exactly the 12-DOF model with the mesh's axial term removed (tested).
//!
//! Friction: every pair in contact carries F_n / n (equal load sharing, an
//! assumption: paper 001 gives only F_f = λ f F_n with F_n from the torque), at
//! s_k = s_A + (φ + k) p_bt along the path of contact; λ_k = +1 before the pitch
//! point (s_k < s_C), −1 after. Its moment arms are the involute radii of
//! curvature s_k (pinion) and T₁T₂ − s_k (gear). Sign convention (ours): the
//! pinion gets −λF along x and the moment −λF s_k, the gear +λF and +λF (T₁T₂ − s_k).
//!
//! Torsional: x = R_p θ_p − R_g θ_g, `m_e ẍ + cos β W = F₀ − F_s` with
//! `W = c_m cos β ẋ + k_m f(cos β x − e)`, m_e = I_p I_g / (I_p R_g² + I_g R_p²),
//! F₀ = T_p / R_p — the 12-DOF model's torsion with rigid bearings and supports.

use crate::excitation::{phase_fraction, PhaseTable, Pulse};
use crate::long::{pulse_with_window, MergedExcitation};
use crate::sim::{GearModel, MeshState};
use crate::twelve::{backlash, Params12};
use herringbone_core::{check, Error, Result};
use herringbone_ode::OdeSystem;

/// Path-of-contact data for friction (transverse plane, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactPath {
    /// T₁A, T₁C, T₁E along the line of action from the pinion's tangent point.
    pub start: f64,
    pub pitch_point: f64,
    pub end: f64,
    /// T₁T₂.
    pub line_of_action_length: f64,
    /// p_bt.
    pub base_pitch: f64,
}

/// Extra inputs of paper 001's model.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SixOptions {
    /// Friction coefficient f.
    pub friction_coefficient: f64,
    /// Needed when f > 0.
    pub path: Option<ContactPath>,
    /// TE amplitude e (m), harmonic at the mesh frequency: e(t) = e sin 2π t/T_m.
    pub te_amplitude_m: f64,
    /// Rayleigh (α, β); None: the 12-DOF parameters' element dampers.
    pub rayleigh: Option<(f64, f64)>,
}

/// Paper 001's 6-DOF model.
#[derive(Debug, Clone)]
pub struct Model6 {
    /// The per-half parameters it was built from.
    pub half: Params12,
    pub opts: SixOptions,
    m: [f64; 6],
    inv_m: [f64; 6],
    k_diag: [f64; 6],
    /// Dense damping matrix (row-major 6×6), including the mesh's damping.
    c: [f64; 36],
    /// Mesh damping c_my on Δ_t (element value, or β k̄_my under Rayleigh).
    c_my: f64,
    cb: f64,
    b_t: f64,
    inv_tm: f64,
    table: PhaseTable,
    pulse: Pulse,
    /// F_n of the whole pair (N).
    f_n: f64,
    /// Window tables of `[deviations]` (halves merged), [`crate::long`].
    long: Option<Box<MergedExcitation>>,
}

impl Model6 {
    /// From one half's 12-DOF parameters (the halves are merged: masses, supports,
    /// mesh stiffness and damping, torques and impact doubled).
    pub fn new(half: Params12, opts: SixOptions) -> Result<Self> {
        half.validate("lumped")?;
        check("model.friction_coefficient", opts.friction_coefficient).in_closed(0.0, 1.0)?;
        check("model.te_amplitude_um", opts.te_amplitude_m * 1e6).non_negative()?;
        if opts.friction_coefficient > 0.0 && opts.path.is_none() {
            return Err(Error::input(
                "model.friction_coefficient",
                opts.friction_coefficient,
                "friction needs the path of contact from the gear geometry (not available with [lumped])",
            ));
        }
        let cb = half.beta_1_rad.cos();
        let p = &half;
        let m = [
            2.0 * p.m_p,
            2.0 * p.m_p,
            2.0 * p.I_p,
            2.0 * p.m_g,
            2.0 * p.m_g,
            2.0 * p.I_g,
        ];
        let k_diag = [
            2.0 * p.k_py,
            2.0 * p.k_py,
            2.0 * p.k_pt,
            2.0 * p.k_gy,
            2.0 * p.k_gy,
            2.0 * p.k_gt,
        ];
        let k_mean = 2.0 * p.k_mean() * cb * cb;
        // Mesh coupling vector of Δ_t: [0, 1, R_p, 0, −1, −R_g].
        let g = [0.0, 1.0, p.R_p, 0.0, -1.0, -p.R_g];
        let mut c = [0.0; 36];
        let c_my = match opts.rayleigh {
            Some((_, beta)) => beta * k_mean,
            None => 2.0 * p.c_m * cb * cb,
        };
        match opts.rayleigh {
            Some((alpha, beta)) => {
                check("damping.rayleigh_alpha_per_s", alpha).non_negative()?;
                check("damping.rayleigh_beta_s", beta).non_negative()?;
                for i in 0..6 {
                    for j in 0..6 {
                        let kij = k_mean * g[i] * g[j] + if i == j { k_diag[i] } else { 0.0 };
                        c[i * 6 + j] = beta * kij + if i == j { alpha * m[i] } else { 0.0 };
                    }
                }
            }
            None => {
                let cd = [
                    2.0 * p.c_py,
                    2.0 * p.c_py,
                    2.0 * p.c_pt,
                    2.0 * p.c_gy,
                    2.0 * p.c_gy,
                    2.0 * p.c_gt,
                ];
                for i in 0..6 {
                    for j in 0..6 {
                        c[i * 6 + j] = c_my * g[i] * g[j] + if i == j { cd[i] } else { 0.0 };
                    }
                }
            }
        }
        let table = PhaseTable::new(&half.k_table, "lumped.k_table")?.scaled(2.0 * cb * cb);
        Ok(Model6 {
            inv_m: m.map(|v| 1.0 / v),
            m,
            k_diag,
            c,
            c_my,
            cb,
            b_t: p.half_backlash_m / cb,
            inv_tm: 1.0 / p.mesh_period_s,
            table,
            pulse: Pulse::new(&p.impact),
            f_n: 2.0 * p.T_p / (p.R_p * cb),
            opts,
            half,
            long: None,
        })
    }

    /// Drive the mesh with the window tables of `[deviations]` (the halves'
    /// mean per-half stiffness and normal excitation): k_my = 2 k cos²β,
    /// e_y = e / cos β (Δ_n = cos β Δ_t).
    pub fn with_long(mut self, long: MergedExcitation) -> Self {
        self.long = Some(Box::new(long));
        self
    }

    /// The left half's pulse at time t (phase fraction fr), scaled per tooth
    /// pair with the window's factors ([`crate::cycle_pulse`]).
    #[inline(always)]
    fn pulse_at(&self, t: f64, fr: f64) -> f64 {
        pulse_with_window(&self.pulse, self.long.as_deref(), t, self.inv_tm, fr)
    }

    /// k_my at time t (the one-cycle table, or the window's).
    #[inline(always)]
    fn k_my(&self, t: f64, fr: f64) -> f64 {
        match &self.long {
            Some(l) => 2.0 * self.cb * self.cb * l.at(t).0,
            None => self.table.at_fraction(fr),
        }
    }

    #[inline(always)]
    fn te(&self, t: f64) -> (f64, f64) {
        let (el, edl) = match &self.long {
            Some(l) => {
                let (_, e, ed) = l.at(t);
                (e / self.cb, ed / self.cb)
            }
            None => (0.0, 0.0),
        };
        if self.opts.te_amplitude_m == 0.0 {
            return (el, edl);
        }
        let w = 2.0 * std::f64::consts::PI * self.inv_tm;
        let e = self.opts.te_amplitude_m * self.cb;
        (e * (w * t).sin() + el, e * w * (w * t).cos() + edl)
    }

    /// Friction (force on the pinion along x, moment on the pinion, moment on the gear).
    fn friction(&self, fr: f64) -> (f64, f64, f64) {
        let f = self.opts.friction_coefficient;
        let path = match (&self.opts.path, f > 0.0) {
            (Some(p), true) => p,
            _ => return (0.0, 0.0, 0.0),
        };
        let mut n = 0usize;
        let mut s_list = [0.0f64; 16];
        let mut k = 0;
        loop {
            let s = path.start + (fr + k as f64) * path.base_pitch;
            if s > path.end || k >= 16 {
                break;
            }
            s_list[n] = s;
            n += 1;
            k += 1;
        }
        if n == 0 {
            return (0.0, 0.0, 0.0);
        }
        let fk = f * self.f_n / n as f64;
        let (mut fx, mut mp, mut mg) = (0.0, 0.0, 0.0);
        for &s in &s_list[..n] {
            let lam = if s < path.pitch_point { 1.0 } else { -1.0 };
            fx -= lam * fk;
            mp -= lam * fk * s;
            mg += lam * fk * (path.line_of_action_length - s);
        }
        (fx, mp, mg)
    }
}

impl OdeSystem for Model6 {
    fn dim(&self) -> usize {
        12
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let p = &self.half;
        let fr = phase_fraction(t, self.inv_tm, 0.0);
        let km = self.k_my(t, fr);
        let fs = 2.0 * self.pulse_at(t, fr);
        let (q, v) = y.split_at(6);
        let (e, ed) = self.te(t);
        let d = q[1] - q[4] + p.R_p * q[2] - p.R_g * q[5] - e;
        let fk = km * backlash(d, self.b_t);
        // The damping matrix holds the mesh damping c_my on Δ_t; the TE rate enters
        // through it as a force c_my ė_y along the mesh direction.
        let (fx, mfp, mfg) = self.friction(fr);
        // The mesh damping's TE part, c_my ė_y along the mesh direction g (C v holds c_my g (g·v)).
        let c_my_e = self.c_my * ed;
        let tp = 2.0 * p.T_p;
        let tg = 2.0 * p.T_g;
        let ext = [
            fx,
            -fk + c_my_e,
            -fk * p.R_p + tp - fs * p.R_p + mfp + c_my_e * p.R_p,
            -fx,
            fk - c_my_e,
            fk * p.R_g - tg + fs * p.R_g + mfg - c_my_e * p.R_g,
        ];
        dy[..6].copy_from_slice(v);
        for i in 0..6 {
            let mut cv = 0.0;
            for j in 0..6 {
                cv += self.c[i * 6 + j] * v[j];
            }
            dy[6 + i] = (ext[i] - cv - self.k_diag[i] * q[i]) * self.inv_m[i];
        }
    }

    // Switching location (run.locate_switching): the backlash boundaries
    // Δ_t = ±b_t and the impact pulse's start and end. The friction sign change
    // at the pitch point is not located.
    fn switching_count(&self) -> usize {
        2
    }
    fn switching(&self, t: f64, y: &[f64], g: &mut [f64]) -> usize {
        let p = &self.half;
        let d = y[1] - y[4] + p.R_p * y[2] - p.R_g * y[5] - self.te(t).0;
        g[0] = d - self.b_t;
        g[1] = d + self.b_t;
        2
    }
    fn next_time_event(&self, t: f64) -> f64 {
        let tm = self.half.mesh_period_s;
        match self.long.as_deref().and_then(|l| l.pulse.as_ref()) {
            // Each cycle's own pulse width (crate::cycle_pulse).
            Some(cp) => cp.next_edge(0, t, tm, 0.0),
            None => self.pulse.next_edge(t, tm, 0.0),
        }
    }
}

impl GearModel for Model6 {
    fn name(&self) -> &'static str {
        "6dof"
    }
    fn mesh_period(&self) -> f64 {
        self.half.mesh_period_s
    }
    fn initial_state(&self, y: &mut [f64]) -> Result<()> {
        // The 12-DOF static state without the axial term: bearings and supports in
        // series with the mean mesh stiffness (f = 0 friction-free mean, TE mean 0).
        let p = &self.half;
        let cb = self.cb;
        // k_my mean, whole pair (with window tables: theirs, and their mean
        // excitation added to the backlash).
        let (k0, b_t) = match &self.long {
            Some(l) => (
                2.0 * self.cb * self.cb * l.stiffness.mean(),
                self.b_t + l.te.mean() / self.cb,
            ),
            None => (self.table.mean(), self.b_t),
        };
        let fs = 2.0 * p.impact.mean();
        let (f0p, f0g) = (2.0 * p.T_p - fs * p.R_p, 2.0 * p.T_g - fs * p.R_g);
        let kd = &self.k_diag;
        let a = p.R_p * f0p / kd[2] + p.R_g * f0g / kd[5];
        let bflex = 1.0 / kd[1] + 1.0 / kd[4] + p.R_p * p.R_p / kd[2] + p.R_g * p.R_g / kd[5];
        let f = k0 * (a - b_t) / (1.0 + k0 * bflex);
        if !(f > 0.0) || !f.is_finite() {
            return Err(Error::input(
                "operating.load_torque_nm",
                herringbone_core::input::fmt_num(2.0 * p.T_g),
                "the static load does not close the backlash (needs supports k_py, k_gy, k_pt, k_gt > 0)",
            ));
        }
        let _ = cb;
        y.fill(0.0);
        y[1] = -f / kd[1];
        y[2] = (f0p - f * p.R_p) / kd[2];
        y[4] = f / kd[4];
        y[5] = (f * p.R_g - f0g) / kd[5];
        Ok(())
    }
    #[inline(always)]
    fn accelerations(&self, dydt: &[f64]) -> (f64, f64) {
        let a = &dydt[6..12];
        (
            a[1] - a[4] + self.half.R_p * a[2] - self.half.R_g * a[5],
            0.0,
        )
    }
    fn mesh_state(&self, t: f64, y: &[f64]) -> MeshState {
        let p = &self.half;
        let fr = phase_fraction(t, self.inv_tm, 0.0);
        let km = self.k_my(t, fr);
        let (q, v) = y.split_at(6);
        let (e, ed) = self.te(t);
        let d = q[1] - q[4] + p.R_p * q[2] - p.R_g * q[5] - e;
        let dd = v[1] - v[4] + p.R_p * v[2] - p.R_g * v[5] - ed;
        let c_my = self.c_my;
        // Reported in the normal direction per half, like the 12-DOF model:
        // Δ_n = cos β Δ_t, W_half = F_y / (2 cos β).
        let w = (km * backlash(d, self.b_t) + c_my * dd) / (2.0 * self.cb);
        MeshState {
            delta: [self.cb * d; 2],
            delta_dot: [self.cb * dd; 2],
            force: [w; 2],
            stiffness: [km / (2.0 * self.cb * self.cb); 2],
        }
    }
    fn half_backlash(&self) -> f64 {
        self.half.half_backlash_m
    }
    fn nominal_mesh_force(&self) -> f64 {
        self.half.T_p / (self.half.R_p * self.cb)
    }
    fn default_atol(&self, scale: f64) -> Vec<f64> {
        let p = &self.half;
        let w = 2.0 * std::f64::consts::PI / p.mesh_period_s;
        let q = [scale, scale, scale / p.R_p, scale, scale, scale / p.R_g];
        let mut a = q.to_vec();
        a.extend(q.iter().map(|v| v * w));
        a
    }
    fn dof_names(&self) -> &'static [&'static str] {
        &["x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g"]
    }
}

impl Model6 {
    /// Masses (diagonal of M).
    pub fn mass_diagonal(&self) -> [f64; 6] {
        self.m
    }
}

/// The torsional model on the relative mesh coordinate (state [x, ẋ]).
#[derive(Debug, Clone)]
pub struct ModelTorsional {
    pub half: Params12,
    pub te_amplitude_m: f64,
    m_e: f64,
    cb: f64,
    f0: f64,
    inv_tm: f64,
    table: PhaseTable,
    pulse: Pulse,
    /// Window tables of `[deviations]` (halves merged), [`crate::long`].
    long: Option<Box<MergedExcitation>>,
}

impl ModelTorsional {
    /// From one half's parameters (per half; the halves are alike).
    pub fn new(half: Params12, te_amplitude_m: f64) -> Result<Self> {
        half.validate("lumped")?;
        let p = &half;
        Ok(ModelTorsional {
            m_e: p.I_p * p.I_g / (p.I_p * p.R_g * p.R_g + p.I_g * p.R_p * p.R_p),
            cb: p.beta_1_rad.cos(),
            f0: p.T_p / p.R_p,
            inv_tm: 1.0 / p.mesh_period_s,
            table: PhaseTable::new(&p.k_table, "lumped.k_table")?,
            pulse: Pulse::new(&p.impact),
            te_amplitude_m,
            half,
            long: None,
        })
    }
    /// Drive the mesh with the window tables of `[deviations]` (per half, normal).
    pub fn with_long(mut self, long: MergedExcitation) -> Self {
        self.long = Some(Box::new(long));
        self
    }
    /// The pulse at time t (phase fraction fr), scaled per tooth pair with the
    /// window's factors ([`crate::cycle_pulse`]).
    #[inline(always)]
    fn pulse_at(&self, t: f64, fr: f64) -> f64 {
        pulse_with_window(&self.pulse, self.long.as_deref(), t, self.inv_tm, fr)
    }

    /// k_m at time t.
    #[inline(always)]
    fn k_m(&self, t: f64, fr: f64) -> f64 {
        match &self.long {
            Some(l) => l.at(t).0,
            None => self.table.at_fraction(fr),
        }
    }
    /// m_e (kg).
    pub fn equivalent_mass(&self) -> f64 {
        self.m_e
    }
    #[inline(always)]
    fn te(&self, t: f64) -> (f64, f64) {
        let (el, edl) = match &self.long {
            Some(l) => {
                let (_, e, ed) = l.at(t);
                (e, ed)
            }
            None => (0.0, 0.0),
        };
        if self.te_amplitude_m == 0.0 {
            return (el, edl);
        }
        let w = 2.0 * std::f64::consts::PI * self.inv_tm;
        (
            self.te_amplitude_m * (w * t).sin() + el,
            self.te_amplitude_m * w * (w * t).cos() + edl,
        )
    }
}

impl OdeSystem for ModelTorsional {
    fn dim(&self) -> usize {
        2
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        let fr = phase_fraction(t, self.inv_tm, 0.0);
        let km = self.k_m(t, fr);
        let fs = self.pulse_at(t, fr);
        let (e, ed) = self.te(t);
        let p = &self.half;
        let w =
            p.c_m * (self.cb * y[1] - ed) + km * backlash(self.cb * y[0] - e, p.half_backlash_m);
        dy[0] = y[1];
        dy[1] = (self.f0 - fs - self.cb * w) / self.m_e;
    }

    // Switching location: cos β x − e = ±b and the impact pulse's edges.
    fn switching_count(&self) -> usize {
        2
    }
    fn switching(&self, t: f64, y: &[f64], g: &mut [f64]) -> usize {
        let d = self.cb * y[0] - self.te(t).0;
        g[0] = d - self.half.half_backlash_m;
        g[1] = d + self.half.half_backlash_m;
        2
    }
    fn next_time_event(&self, t: f64) -> f64 {
        let tm = self.half.mesh_period_s;
        match self.long.as_deref().and_then(|l| l.pulse.as_ref()) {
            // Each cycle's own pulse width (crate::cycle_pulse).
            Some(cp) => cp.next_edge(0, t, tm, 0.0),
            None => self.pulse.next_edge(t, tm, 0.0),
        }
    }
}

impl GearModel for ModelTorsional {
    fn name(&self) -> &'static str {
        "torsional"
    }
    fn mesh_period(&self) -> f64 {
        self.half.mesh_period_s
    }
    fn initial_state(&self, y: &mut [f64]) -> Result<()> {
        let (k0, e0) = match &self.long {
            Some(l) => (l.stiffness.mean(), l.te.mean()),
            None => (self.table.mean(), 0.0),
        };
        let f = self.f0 - self.half.impact.mean();
        if !(f > 0.0) {
            return Err(Error::input(
                "operating.load_torque_nm",
                herringbone_core::input::fmt_num(2.0 * self.half.T_g),
                "the mean impact force exceeds the transmitted force; the static state has no contact",
            ));
        }
        y[0] = (f / (self.cb * k0) + self.half.half_backlash_m + e0) / self.cb;
        y[1] = 0.0;
        Ok(())
    }
    fn accelerations(&self, dydt: &[f64]) -> (f64, f64) {
        (dydt[1], 0.0)
    }
    fn mesh_state(&self, t: f64, y: &[f64]) -> MeshState {
        let fr = phase_fraction(t, self.inv_tm, 0.0);
        let km = self.k_m(t, fr);
        let (e, ed) = self.te(t);
        let p = &self.half;
        let d = self.cb * y[0] - e;
        let dd = self.cb * y[1] - ed;
        let w = p.c_m * dd + km * backlash(d, p.half_backlash_m);
        MeshState {
            delta: [d; 2],
            delta_dot: [dd; 2],
            force: [w; 2],
            stiffness: [km; 2],
        }
    }
    fn half_backlash(&self) -> f64 {
        self.half.half_backlash_m
    }
    fn nominal_mesh_force(&self) -> f64 {
        self.f0 / self.cb
    }
    fn default_atol(&self, scale: f64) -> Vec<f64> {
        vec![scale, scale * 2.0 * std::f64::consts::PI * self.inv_tm]
    }
    fn dof_names(&self) -> &'static [&'static str] {
        &["x"]
    }
}
