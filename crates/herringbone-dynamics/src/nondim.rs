//! The nondimensional form of the lumped models (`[model] nondimensional = true`).
//!
//! Paper 000 solves its 12-DOF equations "nondimensionalized" with a variable-step
//! Runge–Kutta method, as the gear-dynamics literature does since Kahraman & Singh
//! (J. Sound Vib. 142 (1990) 49–75; 146 (1991) 135–156): time is measured in
//! radians of the mesh natural frequency and displacements in a characteristic
//! length, so that the state is of order one and the equations carry only ratios.
//!
//! **Scales.** With the per-half mean mesh stiffness k̄_m and the equivalent mass of
//! the mesh m_e = I_p I_g / (I_p R_g² + I_g R_p²),
//!
//! ```text
//! ω_n = √(k̄_m / m_e),   τ = ω_n t,
//! L   = b                     (half backlash)            if b > 0,
//!     = F₀ / k̄_m, F₀ = T_p / (R_p cos β)  (static mesh deflection)  if b = 0,
//! ȳ = y / L (translations),  θ̄ = R θ / L (rotations, R = R_p or R_g),
//! ( )′ = d/dτ:  ȳ′ = ẏ / (L ω_n),  ȳ″ = ÿ / (L ω_n²).
//! ```
//!
//! **Equations.** Writing any of the models as M q̈ + C q̇ + K(t) q = F(t, q, q̇)
//! (diagonal M; the dead zone and the impact in F) and q = D q̄ with D the diagonal
//! of the scales above, they become
//!
//! ```text
//! q̄″ = (1 / (L ω_n²)) D̂⁻¹ M⁻¹ [F − C D q̄′ ω_n − K D q̄](τ/ω_n)      (D = L D̂)
//! ```
//!
//! i.e. for the left pinion's tangential DOF of paper 000's model
//!
//! ```text
//! ȳ″_p1 + 2ζ_py (ω_py/ω_n) ȳ′_p1 + (ω_py/ω_n)² ȳ_p1 = −(m_e/m_p) cos β W̄₁,
//! W̄₁ = W₁ / (k̄_m L) = 2ζ_m Δ̄′₁ + (k_m(τ)/k̄_m) f̄(Δ̄₁),   f̄ the dead zone of half-width b/L (= 1),
//! Δ̄₁ = cos β (ȳ_p1 − ȳ_g1 + θ̄_p1 − θ̄_g1) + sin β (z̄_p1 − z̄_g1),
//! ```
//!
//! with ω_py² = k_py/m_p, ζ_py = c_py/(2√(k_py m_p)), ζ_m = c_m/(2√(k̄_m m_e)),
//! and alike for the other eleven (torques T̄ = T/(R k̄_m L), impact F̄_s = F_s/(k̄_m L),
//! mesh phase τ/(ω_n T_m)). The dimensionless groups are those ratios; they are
//! evaluated through the dimensional right-hand side of the wrapped model, so the
//! two forms cannot drift apart.
//!
//! **Results** are reported in SI: [`GearModel::accelerations`] and
//! [`GearModel::mesh_state`] of the wrapper convert back (ÿ = L ω_n² ȳ″, t = τ/ω_n).
//! Its [`GearModel::mesh_period`] is the nondimensional ω_n T_m (the runner samples
//! in τ); [`Nondim::to_si_state`] and [`Nondim::omega_n`] convert sample times and
//! Poincaré states. The absolute tolerances scale with the states: a tolerance a on
//! y becomes a / D on ȳ, so DP54 takes the same steps as in the dimensional form up
//! to rounding, and RK4 with the same steps per mesh period is the same method
//! (Runge–Kutta methods commute with linear changes of variables). The switching
//! functions and time events of the inner model are forwarded (τ = ω_n t), so
//! `run.locate_switching` works in either form.

use crate::sim::{GearModel, MeshState};
use crate::twelve::Params12;
use herringbone_core::{check, Error, Result};
use herringbone_ode::OdeSystem;

/// ω_n = √(k̄_m/m_e) (rad/s) and the length L (m) of a model's per-half
/// parameters (see the module docs).
pub fn scales(p: &Params12) -> Result<(f64, f64)> {
    let m_e = p.I_p * p.I_g / (p.I_p * p.R_g * p.R_g + p.I_g * p.R_p * p.R_p);
    let k = p.k_mean();
    let omega = check("nondimensional.omega_n", (k / m_e).sqrt()).positive()?;
    let length = if p.half_backlash_m > 0.0 {
        p.half_backlash_m
    } else {
        let f0 = p.T_p.abs() / (p.R_p * p.beta_1_rad.cos());
        if !(f0 > 0.0) {
            return Err(Error::input(
                "model.nondimensional",
                "true",
                "needs a length scale: a backlash > 0 or a load (static mesh deflection) > 0",
            ));
        }
        f0 / k
    };
    Ok((omega, check("nondimensional.length", length).positive()?))
}

/// A model integrated in τ = ω_n t and q̄ = q / D (module docs).
#[derive(Debug, Clone)]
pub struct Nondim<M: GearModel> {
    inner: M,
    omega: f64,
    length: f64,
    /// D_i of every state (positions L·{1, 1/R}, velocities × ω_n).
    scale: Vec<f64>,
    /// 1 / (D_i ω_n): converts dy/dt to dȳ/dτ.
    inv_scale_omega: Vec<f64>,
    y: Vec<f64>,
    dy: Vec<f64>,
}

impl<M: GearModel> Nondim<M> {
    /// Wrap `inner` with frequency `omega` (rad/s) and length `length` (m). The
    /// per-DOF scales come from the model's displacement convention
    /// (`default_atol(1.0)`: 1 for translations, 1/R for rotations).
    pub fn new(inner: M, omega: f64, length: f64) -> Result<Self> {
        check("nondimensional.omega_n", omega).positive()?;
        check("nondimensional.length", length).positive()?;
        let n = inner.dim();
        let unit = inner.default_atol(1.0);
        if unit.len() != n || n % 2 != 0 {
            return Err(Error::input(
                "model.nondimensional",
                "true",
                "the model's state is not [positions, velocities]",
            ));
        }
        let h = n / 2;
        let mut scale = vec![0.0; n];
        for i in 0..h {
            scale[i] = length * unit[i];
            scale[h + i] = scale[i] * omega;
        }
        let inv_scale_omega = scale.iter().map(|d| 1.0 / (d * omega)).collect();
        Ok(Nondim {
            inner,
            omega,
            length,
            scale,
            inv_scale_omega,
            y: vec![0.0; n],
            dy: vec![0.0; n],
        })
    }

    /// The wrapped (dimensional) model.
    pub fn inner(&self) -> &M {
        &self.inner
    }

    /// ω_n (rad/s): t = τ / ω_n.
    pub fn omega_n(&self) -> f64 {
        self.omega
    }

    /// L (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// State scales D (y = D ȳ).
    pub fn state_scale(&self) -> &[f64] {
        &self.scale
    }

    /// ȳ → y in place.
    pub fn to_si_state(&self, y: &mut [f64]) {
        for (v, d) in y.iter_mut().zip(&self.scale) {
            *v *= d;
        }
    }

    /// Per-state absolute tolerances given for y, as tolerances on ȳ.
    pub fn scale_atol(&self, atol: &[f64]) -> Result<Vec<f64>> {
        if atol.len() != self.scale.len() {
            return Err(Error::input(
                "run.atol",
                format!("<{} values>", atol.len()),
                format!("needs {} values (one per state)", self.scale.len()),
            ));
        }
        Ok(atol.iter().zip(&self.scale).map(|(a, d)| a / d).collect())
    }

    /// ȳ, dȳ/dτ → y, dy/dt in the scratch buffers.
    #[inline(always)]
    fn si(&self, ybar: &[f64], out: &mut [f64]) {
        for ((o, v), d) in out.iter_mut().zip(ybar).zip(&self.scale) {
            *o = v * d;
        }
    }
}

impl<M: GearModel> OdeSystem for Nondim<M> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    #[inline]
    fn rhs(&mut self, tau: f64, ybar: &[f64], dybar: &mut [f64]) {
        let mut y = std::mem::take(&mut self.y);
        let mut dy = std::mem::take(&mut self.dy);
        self.si(ybar, &mut y);
        self.inner.rhs(tau / self.omega, &y, &mut dy);
        for ((o, v), s) in dybar.iter_mut().zip(&dy).zip(&self.inv_scale_omega) {
            *o = v * s;
        }
        self.y = y;
        self.dy = dy;
    }

    fn switching_count(&self) -> usize {
        self.inner.switching_count()
    }

    /// The inner model's switching functions at t = τ/ω_n, y = D ȳ (only their
    /// signs matter, so they stay in SI).
    fn switching(&self, tau: f64, ybar: &[f64], g: &mut [f64]) -> usize {
        let n = ybar.len();
        let mut buf = [0.0f64; 64];
        if n <= 64 {
            self.si(ybar, &mut buf[..n]);
            self.inner.switching(tau / self.omega, &buf[..n], g)
        } else {
            let mut v = vec![0.0; n];
            self.si(ybar, &mut v);
            self.inner.switching(tau / self.omega, &v, g)
        }
    }

    /// The inner model's next time event, in τ. Strictly after `tau`: the round
    /// trip τ → t → τ can land an event on or before `tau` by rounding, which would
    /// clamp the integrator to an empty step; then the following event is taken.
    fn next_time_event(&self, tau: f64) -> f64 {
        let te = self.inner.next_time_event(tau / self.omega);
        let r = te * self.omega;
        if r > tau {
            r
        } else {
            self.inner.next_time_event(te) * self.omega
        }
    }
}

impl<M: GearModel> GearModel for Nondim<M> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    /// ω_n T_m: the mesh period in τ.
    fn mesh_period(&self) -> f64 {
        self.inner.mesh_period() * self.omega
    }
    fn initial_state(&self, y: &mut [f64]) -> Result<()> {
        self.inner.initial_state(y)?;
        for (v, d) in y.iter_mut().zip(&self.scale) {
            *v /= d;
        }
        Ok(())
    }
    /// SI accelerations from dȳ/dτ (ÿ = D_vel ω_n ȳ″).
    fn accelerations(&self, dybar: &[f64]) -> (f64, f64) {
        // Called once per sample: a stack buffer keeps it allocation-free for
        // every model here (at most 24 states).
        let n = dybar.len();
        let mut buf = [0.0f64; 64];
        if n <= 64 {
            for i in 0..n {
                buf[i] = dybar[i] * self.scale[i] * self.omega;
            }
            self.inner.accelerations(&buf[..n])
        } else {
            let v: Vec<f64> = (0..n)
                .map(|i| dybar[i] * self.scale[i] * self.omega)
                .collect();
            self.inner.accelerations(&v)
        }
    }
    fn mesh_state(&self, tau: f64, ybar: &[f64]) -> MeshState {
        let n = ybar.len();
        let mut buf = [0.0f64; 64];
        if n <= 64 {
            self.si(ybar, &mut buf[..n]);
            self.inner.mesh_state(tau / self.omega, &buf[..n])
        } else {
            let mut v = vec![0.0; n];
            self.si(ybar, &mut v);
            self.inner.mesh_state(tau / self.omega, &v)
        }
    }
    fn half_backlash(&self) -> f64 {
        self.inner.half_backlash()
    }
    fn nominal_mesh_force(&self) -> f64 {
        self.inner.nominal_mesh_force()
    }
    /// The dimensional model's tolerances for `scale` (m), on ȳ.
    fn default_atol(&self, scale: f64) -> Vec<f64> {
        self.inner
            .default_atol(scale)
            .iter()
            .zip(&self.scale)
            .map(|(a, d)| a / d)
            .collect()
    }
    fn dof_names(&self) -> &'static [&'static str] {
        self.inner.dof_names()
    }
    /// The inner model's channels, their coefficients times D (the run pushes ȳ).
    fn bearing_channels(&self) -> crate::bearing::BearingStats {
        self.inner.bearing_channels().scaled(&self.scale)
    }
}
