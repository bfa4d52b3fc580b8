//! Backward differentiation formulae (BDF) for stiff systems.
//!
//! [`Bdf`] is a variable-order (1–5), variable-step BDF in the quasi-constant
//! step-size form of Shampine & Reichelt (*The MATLAB ODE Suite*, SIAM J. Sci.
//! Comput. 18, 1997) with the modified divided differences `D` of
//! `scipy.integrate.BDF` (which it follows step for step, with `κ = 0`, i.e.
//! the classical BDF rather than the NDF):
//!
//! * predictor y⁽⁰⁾ = Σ_{j≤k} D_j, corrector solved by simplified Newton on
//!   (I − c J) Δ = c f(t_{n+1}, y) − ψ − d with c = h / α_k, α_k = Σ_{j≤k} 1/j,
//!   ψ = Σ_{j=1..k} γ_j D_j / α_k, at most 4 iterations, convergence-rate test
//!   of Hairer & Wanner (*Solving ODEs II*, IV.8);
//! * local error estimate E = d / (k + 1) (the error constant of BDF-k), RMS norm
//!   with scale atol_i + rtol |y_i|, step factor 0.9 (2·4+1)/(2·4+n_iter) E^{−1/(k+1)}
//!   clipped to [0.2, 10];
//! * order change after k + 1 equal steps from the estimates at orders k − 1, k,
//!   k + 1; a step change rescales `D` by the matrices R(ρ) U of Shampine–Reichelt;
//! * the Jacobian is reused across steps and re-evaluated only when Newton fails
//!   (the LU of I − cJ is redone whenever c changes);
//! * dense output between steps from the same polynomial (SciPy's
//!   `BdfDenseOutput`), so output at fixed intervals costs no extra f-evaluations.
//!
//! The Jacobian comes from [`OdeSystem::jacobian`] or, if that returns `false`,
//! forward differences with increment √ε · max(|y_j|, atol_j / rtol). Linear
//! algebra is a dense LU with partial pivoting on the caller-owned workspace: the
//! systems integrated here have a few to a few tens of states, where a
//! hand-written LU beats any general library. Nothing is allocated after
//! [`Bdf::new`].

//!
//! Files: this one (options, the step, Newton, dense output, [`Bdf::integrate`]),
//! `lu` (the dense LU of I − cJ), `history` (rescaling the differences D on a
//! step-size change) and `sampled` (the [`crate::Integrator`] driver).

#![allow(clippy::needless_range_loop)] // index loops over states and matrix rows read as the formulas

use crate::{next_up, OdeSystem, StepControl};
use herringbone_core::{Error, Result};

mod history;
mod lu;
mod sampled;
#[cfg(test)]
mod tests;

/// Highest BDF order (BDF-6 and above are not zero-stable).
pub const MAX_ORDER: usize = 5;
const NEWTON_MAXITER: usize = 4;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Options of [`Bdf`]: the common [`StepControl`] and BDF's order limits.
#[derive(Debug, Clone, PartialEq)]
pub struct BdfOptions {
    /// Tolerances and step limits (defaults here: rtol 1e-4, atol 1e-7, at most
    /// 10⁷ steps). `step.locate_switching` must stay false: BDF does not land
    /// steps on switching instants (its difference history would span the
    /// instant, so landing alone gains nothing), and [`Bdf::new`] rejects it
    /// rather than ignore it.
    pub step: StepControl,
    /// Highest order used (1..=5); lower it to study a fixed-order method.
    pub max_order: usize,
    /// Lowest order the order selection may go down to once reached (1 = free).
    pub min_order: usize,
}

impl Default for BdfOptions {
    fn default() -> Self {
        BdfOptions {
            step: StepControl {
                rtol: 1e-4,
                atol: vec![1e-7],
                max_steps: 10_000_000,
                ..StepControl::default()
            },
            max_order: MAX_ORDER,
            min_order: 1,
        }
    }
}

/// Work counters of a [`Bdf`] run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BdfStats {
    /// Accepted steps.
    pub steps: u64,
    /// Steps rejected by the error test.
    pub error_rejections: u64,
    /// Steps rejected because Newton did not converge (even with a fresh Jacobian).
    pub newton_failures: u64,
    /// Evaluations of f (including those for finite-difference Jacobians).
    pub rhs_evaluations: u64,
    /// Jacobian evaluations (analytic or finite-difference).
    pub jacobian_evaluations: u64,
    /// LU decompositions of I − cJ.
    pub lu_decompositions: u64,
}

/// Variable-order variable-step BDF integrator with its workspace.
#[derive(Debug, Clone)]
pub struct Bdf {
    n: usize,
    opts: BdfOptions,
    stats: BdfStats,
    t: f64,
    h_abs: f64,
    order: usize,
    n_equal_steps: usize,
    /// Differences, (MAX_ORDER + 3) rows of n.
    d: Vec<f64>,
    /// Scratch for rescaling D.
    d_tmp: Vec<f64>,
    jac: Vec<f64>,
    lu: Vec<f64>,
    piv: Vec<usize>,
    lu_valid: bool,
    /// The c of the current LU.
    lu_c: f64,
    jac_valid: bool,
    atol: Vec<f64>,
    y: Vec<f64>,
    y_new: Vec<f64>,
    y_pred: Vec<f64>,
    f: Vec<f64>,
    f2: Vec<f64>,
    dy: Vec<f64>,
    dsum: Vec<f64>,
    psi: Vec<f64>,
    scale: Vec<f64>,
    tmp: Vec<f64>,
    /// State and derivative at a sample of [`Integrator::run_sampled`].
    out_y: Vec<f64>,
    out_f: Vec<f64>,
    gamma: [f64; MAX_ORDER + 2],
    alpha: [f64; MAX_ORDER + 2],
    error_const: [f64; MAX_ORDER + 2],
}

impl Bdf {
    /// Workspace for a system of `dim` states.
    pub fn new(dim: usize, opts: BdfOptions) -> Result<Self> {
        let atol = opts.step.checked_atol(dim)?;
        // BDF's own limits beyond the common ones: rtol < 1, atol > 0 (the
        // finite-difference increment divides by rtol and scales with atol).
        herringbone_core::check("rtol", opts.step.rtol).in_open(0.0, 1.0)?;
        for &a in &atol {
            herringbone_core::check("atol", a).positive()?;
        }
        herringbone_core::check("max_order", opts.max_order as f64)
            .integer_in(1, MAX_ORDER as i64)?;
        if opts.step.locate_switching {
            return Err(Error::input(
                "locate_switching",
                true,
                "is not available with BDF (it does not land steps on switching instants): use DP54 or RK4, or turn it off",
            ));
        }
        let mut gamma = [0.0; MAX_ORDER + 2];
        for k in 1..MAX_ORDER + 2 {
            gamma[k] = gamma[k - 1] + 1.0 / k as f64;
        }
        // κ = 0 (classical BDF): α = γ, error constant 1/(k+1).
        let alpha = gamma;
        let mut error_const = [0.0; MAX_ORDER + 2];
        for (k, e) in error_const.iter_mut().enumerate() {
            *e = 1.0 / (k as f64 + 1.0);
        }
        let z = || vec![0.0; dim];
        Ok(Bdf {
            n: dim,
            opts,
            stats: BdfStats::default(),
            t: 0.0,
            h_abs: 0.0,
            order: 1,
            n_equal_steps: 0,
            d: vec![0.0; (MAX_ORDER + 3) * dim],
            d_tmp: vec![0.0; (MAX_ORDER + 1) * dim],
            jac: vec![0.0; dim * dim],
            lu: vec![0.0; dim * dim],
            piv: vec![0; dim],
            lu_valid: false,
            lu_c: f64::NAN,
            jac_valid: false,
            atol,
            y: z(),
            y_new: z(),
            y_pred: z(),
            f: z(),
            f2: z(),
            dy: z(),
            dsum: z(),
            psi: z(),
            scale: z(),
            tmp: z(),
            out_y: z(),
            out_f: z(),
            gamma,
            alpha,
            error_const,
        })
    }

    /// Counters so far.
    pub fn stats(&self) -> BdfStats {
        self.stats
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Current order.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Step size for the next step.
    pub fn step_size(&self) -> f64 {
        self.h_abs
    }

    fn rms(&self, v: &[f64], scale: &[f64]) -> f64 {
        let mut s = 0.0;
        for i in 0..self.n {
            let x = v[i] / scale[i];
            s += x * x;
        }
        (s / self.n as f64).sqrt()
    }

    /// Start at (t0, y0).
    pub fn init<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t0: f64, y0: &[f64]) -> Result<()> {
        let n = self.n;
        if sys.dim() != n || y0.len() != n {
            return Err(Error::input("bdf.dim", y0.len(), format!("must be {n}")));
        }
        if y0.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver(t0, y0, "initial state is not finite"));
        }
        self.stats = BdfStats::default();
        self.t = t0;
        self.y.copy_from_slice(y0);
        sys.rhs(t0, y0, &mut self.f);
        self.stats.rhs_evaluations += 1;
        if self.f.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver(t0, y0, "f(t0, y0) is not finite"));
        }
        let h0 = match self.opts.step.first_step {
            Some(h) => h,
            None => self.initial_step(sys, t0),
        };
        self.h_abs = h0.min(self.opts.step.max_step);
        self.d.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            self.d[i] = y0[i];
            self.d[n + i] = self.f[i] * self.h_abs;
        }
        self.order = 1;
        self.n_equal_steps = 0;
        self.lu_valid = false;
        self.jac_valid = false;
        self.evaluate_jacobian(sys, t0, true)?;
        Ok(())
    }

    /// Hairer–Wanner I, II.4 (as SciPy's `select_initial_step`, order 1).
    fn initial_step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t0: f64) -> f64 {
        let n = self.n;
        for i in 0..n {
            self.scale[i] = self.atol[i] + self.opts.step.rtol * self.y[i].abs();
        }
        let d0 = self.rms(&self.y, &self.scale);
        let d1 = self.rms(&self.f, &self.scale);
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        for i in 0..n {
            self.tmp[i] = self.y[i] + h0 * self.f[i];
        }
        sys.rhs(t0 + h0, &self.tmp, &mut self.f2);
        self.stats.rhs_evaluations += 1;
        for i in 0..n {
            self.dy[i] = self.f2[i] - self.f[i];
        }
        let d2 = self.rms(&self.dy, &self.scale) / h0;
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(0.5)
        };
        let h = (100.0 * h0).min(h1);
        if h.is_finite() && h > 0.0 {
            h
        } else {
            1e-6
        }
    }

    /// J at (t, y_at): `use_y` = current y, else the predictor.
    fn evaluate_jacobian<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        use_y: bool,
    ) -> Result<()> {
        let n = self.n;
        let y: &mut Vec<f64> = if use_y { &mut self.y } else { &mut self.y_pred };
        self.stats.jacobian_evaluations += 1;
        if !sys.jacobian(t, y, &mut self.jac) {
            sys.rhs(t, y, &mut self.f2);
            self.stats.rhs_evaluations += 1;
            let sq = f64::EPSILON.sqrt();
            for j in 0..n {
                let yj = y[j];
                let mut h = sq * yj.abs().max(self.atol[j] / self.opts.step.rtol);
                let yh = yj + h;
                h = yh - yj;
                y[j] = yh;
                sys.rhs(t, y, &mut self.tmp);
                self.stats.rhs_evaluations += 1;
                y[j] = yj;
                for i in 0..n {
                    self.jac[i * n + j] = (self.tmp[i] - self.f2[i]) / h;
                }
            }
        }
        if self.jac.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver(t, y, "Jacobian is not finite"));
        }
        self.jac_valid = true;
        self.lu_valid = false;
        Ok(())
    }

    /// Take one step towards `t_bound` (never past it).
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t_bound: f64) -> Result<()> {
        let n = self.n;
        let t = self.t;
        let max_step = self.opts.step.max_step;
        let min_step = 10.0 * (next_up(t.abs()) - t.abs()).max(f64::MIN_POSITIVE);
        if self.h_abs > max_step {
            let f = max_step / self.h_abs;
            self.change_d(f);
            self.h_abs = max_step;
            self.n_equal_steps = 0;
            self.lu_valid = false;
        } else if self.h_abs < min_step {
            let f = min_step / self.h_abs;
            self.change_d(f);
            self.h_abs = min_step;
            self.n_equal_steps = 0;
            self.lu_valid = false;
        }
        let mut current_jac = false;
        let (t_new, n_iter, error_norm) = loop {
            if self.stats.steps + self.stats.error_rejections + self.stats.newton_failures
                >= self.opts.step.max_steps
            {
                return Err(Error::solver(
                    t,
                    &self.y,
                    format!("more than {} steps", self.opts.step.max_steps),
                ));
            }
            if self.h_abs < min_step {
                return Err(Error::solver(t, &self.y, "step size too small (the problem may be discontinuous or the tolerances too tight)"));
            }
            let mut t_new = t + self.h_abs;
            if t_new > t_bound {
                t_new = t_bound;
                let f = (t_new - t) / self.h_abs;
                self.change_d(f);
                self.n_equal_steps = 0;
                self.lu_valid = false;
            }
            let h = t_new - t;
            self.h_abs = h;
            let order = self.order;
            for i in 0..n {
                let mut s = 0.0;
                for k in 0..=order {
                    s += self.d[k * n + i];
                }
                self.y_pred[i] = s;
                self.scale[i] = self.atol[i] + self.opts.step.rtol * s.abs();
            }
            let a_k = self.alpha[order];
            for i in 0..n {
                let mut s = 0.0;
                for k in 1..=order {
                    s += self.gamma[k] * self.d[k * n + i];
                }
                self.psi[i] = s / a_k;
            }
            let c = h / a_k;
            if c != self.lu_c {
                self.lu_valid = false;
            }
            let newton_tol = (10.0 * f64::EPSILON / self.opts.step.rtol)
                .max(0.03f64.min(self.opts.step.rtol.sqrt()));
            let mut converged;
            let mut iters;
            loop {
                if !self.lu_valid {
                    if !self.factor(c) {
                        converged = false;
                        iters = 0;
                        if current_jac {
                            break;
                        }
                        self.evaluate_jacobian(sys, t_new, false)?;
                        current_jac = true;
                        continue;
                    }
                    self.lu_valid = true;
                    self.lu_c = c;
                }
                (converged, iters) = self.newton(sys, t_new, c, newton_tol);
                if converged || current_jac {
                    break;
                }
                self.evaluate_jacobian(sys, t_new, false)?;
                current_jac = true;
            }
            if !converged {
                self.stats.newton_failures += 1;
                self.change_d(0.5);
                self.h_abs *= 0.5;
                self.n_equal_steps = 0;
                self.lu_valid = false;
                continue;
            }
            for i in 0..n {
                self.scale[i] = self.atol[i] + self.opts.step.rtol * self.y_new[i].abs();
                self.tmp[i] = self.error_const[order] * self.dsum[i];
            }
            let err = self.rms(&self.tmp, &self.scale);
            if err > 1.0 {
                let safety =
                    0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + iters) as f64;
                let factor = MIN_FACTOR.max(safety * err.powf(-1.0 / (order as f64 + 1.0)));
                self.stats.error_rejections += 1;
                self.change_d(factor);
                self.h_abs *= factor;
                self.n_equal_steps = 0;
                // Newton converged, so the Jacobian stays; the LU is redone for the new c.
                continue;
            }
            break (t_new, iters, err);
        };
        self.stats.steps += 1;
        self.n_equal_steps += 1;
        self.t = t_new;
        self.y.copy_from_slice(&self.y_new);
        let order = self.order;
        // D[order+2] = d − D[order+1]; D[order+1] = d; D[i] += D[i+1] downwards.
        for i in 0..n {
            let d = self.dsum[i];
            if order + 2 < MAX_ORDER + 3 {
                self.d[(order + 2) * n + i] = d - self.d[(order + 1) * n + i];
            }
            self.d[(order + 1) * n + i] = d;
        }
        for k in (0..=order).rev() {
            for i in 0..n {
                self.d[k * n + i] += self.d[(k + 1) * n + i];
            }
        }
        if self.n_equal_steps < order + 1 {
            return Ok(());
        }
        let safety = 0.9 * (2 * NEWTON_MAXITER + 1) as f64 / (2 * NEWTON_MAXITER + n_iter) as f64;
        let err_m = if order > self.opts.min_order.max(1) {
            for i in 0..n {
                self.tmp[i] = self.error_const[order - 1] * self.d[order * n + i];
            }
            self.rms(&self.tmp, &self.scale)
        } else {
            f64::INFINITY
        };
        let err_p = if order < self.opts.max_order {
            for i in 0..n {
                self.tmp[i] = self.error_const[order + 1] * self.d[(order + 2) * n + i];
            }
            self.rms(&self.tmp, &self.scale)
        } else {
            f64::INFINITY
        };
        let norms = [err_m, error_norm, err_p];
        let mut best = 0;
        let mut best_f = f64::NEG_INFINITY;
        for (j, &e) in norms.iter().enumerate() {
            let p = (order + j) as f64; // orders k−1, k, k+1 have exponents 1/k, 1/(k+1), 1/(k+2)
            let f = if e == 0.0 {
                f64::INFINITY
            } else {
                e.powf(-1.0 / p)
            };
            if f > best_f {
                best_f = f;
                best = j;
            }
        }
        self.order = (order as isize + best as isize - 1) as usize;
        let factor = MAX_FACTOR.min(safety * best_f);
        self.h_abs *= factor;
        self.change_d(factor);
        self.n_equal_steps = 0;
        self.lu_valid = false;
        Ok(())
    }

    /// Simplified Newton for the corrector; leaves y in `y_new`, Σ Δ in `dsum`.
    fn newton<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t_new: f64,
        c: f64,
        tol: f64,
    ) -> (bool, usize) {
        let n = self.n;
        self.y_new.copy_from_slice(&self.y_pred);
        self.dsum.iter_mut().for_each(|v| *v = 0.0);
        let mut dy_norm_old = f64::NAN;
        for k in 0..NEWTON_MAXITER {
            sys.rhs(t_new, &self.y_new, &mut self.f);
            self.stats.rhs_evaluations += 1;
            if self.f.iter().any(|v| !v.is_finite()) {
                return (false, k + 1);
            }
            for i in 0..n {
                self.dy[i] = c * self.f[i] - self.psi[i] - self.dsum[i];
            }
            Self::solve_lu(&self.lu, &self.piv, n, &mut self.dy);
            let dy_norm = self.rms(&self.dy, &self.scale);
            let rate = if dy_norm_old.is_nan() {
                f64::NAN
            } else {
                dy_norm / dy_norm_old
            };
            if !rate.is_nan()
                && (rate >= 1.0
                    || rate.powi((NEWTON_MAXITER - k) as i32) / (1.0 - rate) * dy_norm > tol)
            {
                return (false, k + 1);
            }
            for i in 0..n {
                self.y_new[i] += self.dy[i];
                self.dsum[i] += self.dy[i];
            }
            if dy_norm == 0.0 || (!rate.is_nan() && rate / (1.0 - rate) * dy_norm < tol) {
                return (true, k + 1);
            }
            dy_norm_old = dy_norm;
        }
        (false, NEWTON_MAXITER)
    }

    /// The interpolant of the last step at `t` (within the last step, or a
    /// little beyond) into `out`.
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        let order = self.order;
        let h = self.h_abs;
        out[..n].copy_from_slice(&self.d[..n]);
        let mut p = 1.0;
        for j in 0..order {
            let t_shift = self.t - h * j as f64;
            let denom = h * (1.0 + j as f64);
            p *= (t - t_shift) / denom;
            for i in 0..n {
                out[i] += self.d[(j + 1) * n + i] * p;
            }
        }
    }

    /// Integrate from (t0, y0) and call `out(t, y)` at every time of `t_out`
    /// (increasing, ≥ t0; times equal to t0 get y0). Returns the counters.
    pub fn integrate<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        t_out: &[f64],
        mut out: F,
    ) -> Result<BdfStats>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(f64, &[f64]) -> Result<()>,
    {
        self.init(sys, t0, y0)?;
        let mut buf = vec![0.0; self.n];
        let t_end = match t_out.last() {
            Some(&t) => t,
            None => return Ok(self.stats),
        };
        let mut idx = 0;
        while idx < t_out.len() && t_out[idx] <= t0 {
            out(t_out[idx], y0)?;
            idx += 1;
        }
        while idx < t_out.len() {
            let t_prev = self.t;
            self.step(sys, t_end)?;
            while idx < t_out.len() && t_out[idx] <= self.t {
                if t_out[idx] < t_prev {
                    return Err(Error::input(
                        "t_out",
                        t_out[idx],
                        "output times must increase",
                    ));
                }
                if t_out[idx] == self.t {
                    buf.copy_from_slice(&self.y);
                } else {
                    self.dense(t_out[idx], &mut buf);
                }
                out(t_out[idx], &buf)?;
                idx += 1;
            }
        }
        Ok(self.stats)
    }
}
