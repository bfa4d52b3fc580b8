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

#![allow(clippy::needless_range_loop)] // index loops over states and matrix rows read as the formulas

use crate::{next_up, Integrator, OdeSystem, SampleGrid, StepControl, Work};
use herringbone_core::{Error, Result};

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

    /// LU of I − cJ with partial pivoting, in place.
    fn factor(&mut self, c: f64) -> bool {
        let n = self.n;
        self.stats.lu_decompositions += 1;
        let a = &mut self.lu;
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = -c * self.jac[i * n + j];
            }
            a[i * n + i] += 1.0;
        }
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] * inv;
                a[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= l * a[k * n + j];
                    }
                }
            }
        }
        true
    }

    /// Solve (LU) x = b in place.
    ///
    /// [`Bdf::factor`] swaps whole rows (the multipliers of earlier columns too, as
    /// LAPACK's `getrf`), so the stored L belongs to the fully permuted matrix: all
    /// interchanges are applied to b first (`laswp`), then L and U are solved. (Applying
    /// each interchange just before its column's elimination is the LINPACK convention,
    /// where earlier multipliers are not swapped; mixing the two gives a wrong solution
    /// as soon as a later pivot moves a row with stored multipliers — which a system of
    /// a few states never does, and the 14-state bushing model does at every contact.)
    fn solve_lu(lu: &[f64], piv: &[usize], n: usize, b: &mut [f64]) {
        for k in 0..n {
            let p = piv[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for k in 0..n {
            let bk = b[k];
            if bk != 0.0 {
                for i in k + 1..n {
                    b[i] -= lu[i * n + k] * bk;
                }
            }
        }
        for k in (0..n).rev() {
            let mut s = b[k];
            for j in k + 1..n {
                s -= lu[k * n + j] * b[j];
            }
            b[k] = s / lu[k * n + k];
        }
    }

    /// The matrix R(factor) of Shampine–Reichelt (order+1 square), into `out`.
    fn compute_r(order: usize, factor: f64, out: &mut [f64; 36]) {
        let m = order + 1;
        // M[0][j] = 1, M[i][j] = (i − 1 − factor j) / i for i, j ≥ 1; R = cumprod over rows.
        for j in 0..m {
            out[j] = 1.0;
        }
        for i in 1..m {
            for j in 0..m {
                let mij = if j == 0 {
                    // Column 0 of M (j index 0 ↔ J = 0 not used: SciPy's M has shape (order+1)²
                    // with I = 1..order, J = 1..order placed in M[1:, 1:]; M[1:, 0] = 0.
                    0.0
                } else {
                    (i as f64 - 1.0 - factor * j as f64) / i as f64
                };
                out[i * m + j] = out[(i - 1) * m + j] * mij;
            }
        }
    }

    /// Rescale D for a step-size change by `factor` at the current order.
    fn change_d(&mut self, factor: f64) {
        let order = self.order;
        let m = order + 1;
        let n = self.n;
        let mut r = [0.0; 36];
        let mut u = [0.0; 36];
        Self::compute_r(order, factor, &mut r);
        Self::compute_r(order, 1.0, &mut u);
        // RU = R U; D[:m] ← RUᵀ D[:m].
        let mut ru = [0.0; 36];
        for i in 0..m {
            for j in 0..m {
                let mut s = 0.0;
                for k in 0..m {
                    s += r[i * m + k] * u[k * m + j];
                }
                ru[i * m + j] = s;
            }
        }
        for i in 0..m {
            for c in 0..n {
                let mut s = 0.0;
                for k in 0..m {
                    s += ru[k * m + i] * self.d[k * n + c];
                }
                self.d_tmp[i * n + c] = s;
            }
        }
        self.d[..m * n].copy_from_slice(&self.d_tmp[..m * n]);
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

impl Integrator for Bdf {
    fn name(&self) -> &'static str {
        "bdf"
    }

    /// Steps from t = 0 up to the last sample (not beyond: the last step is
    /// clipped there), observing from the dense output (the step's end state
    /// where a sample falls on it). The derivative at a sample is one plain
    /// [`OdeSystem::rhs`] evaluation, not counted in [`Work::rhs_evaluations`]
    /// (as for the other methods; [`BdfStats::rhs_evaluations`] does not count
    /// it either).
    fn run_sampled<S, F>(
        &mut self,
        sys: &mut S,
        y0: &[f64],
        grid: &SampleGrid,
        mut observe: F,
    ) -> Result<Work>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, usize, f64, &[f64], &[f64]),
    {
        grid.check()?;
        let t0 = 0.0;
        self.init(sys, t0, y0)?;
        let (first, count) = (grid.first(), grid.len());
        let dt = grid.interval();
        let time = |i: u64| (first + i) as f64 * dt;
        if count > 0 {
            let t_end = time(count - 1);
            let mut ys = std::mem::take(&mut self.out_y);
            let mut fs = std::mem::take(&mut self.out_f);
            let mut idx = 0u64;
            while idx < count && time(idx) <= t0 {
                sys.rhs(time(idx), y0, &mut fs);
                observe(sys, idx as usize, time(idx), y0, &fs);
                idx += 1;
            }
            let mut r = Ok(());
            while idx < count {
                if let Err(e) = self.step(sys, t_end) {
                    r = Err(e);
                    break;
                }
                while idx < count && time(idx) <= self.t {
                    let ts = time(idx);
                    if ts == self.t {
                        ys.copy_from_slice(&self.y);
                    } else {
                        self.dense(ts, &mut ys);
                    }
                    sys.rhs(ts, &ys, &mut fs);
                    observe(sys, idx as usize, ts, &ys, &fs);
                    idx += 1;
                }
            }
            self.out_y = ys;
            self.out_f = fs;
            r?;
        }
        let st = self.stats;
        Ok(Work {
            steps: st.steps + st.error_rejections + st.newton_failures,
            rejected: st.error_rejections + st.newton_failures,
            rhs_evaluations: st.rhs_evaluations,
            events: 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default options with `rtol` and `atol`.
    fn bdf_opts(rtol: f64, atol: Vec<f64>) -> BdfOptions {
        let mut o = BdfOptions::default();
        o.step.rtol = rtol;
        o.step.atol = atol;
        o
    }

    struct Linear {
        lambda: f64,
    }
    impl OdeSystem for Linear {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
            f[0] = self.lambda * y[0];
        }
    }

    #[test]
    fn exponential_decay_to_tolerance() {
        let mut s = Linear { lambda: -1.0 };
        let opts = bdf_opts(1e-6, vec![1e-10]);
        let mut b = Bdf::new(1, opts).unwrap();
        let mut last = 0.0;
        b.integrate(&mut s, 0.0, &[1.0], &[0.5, 1.0, 2.0], |t, y| {
            last = y[0];
            // 20 × rtol: BDF's global error accumulates local errors over the run.
            assert!(
                (y[0] - (-t).exp()).abs() < 2e-5 * (-t).exp(),
                "t={t} y={}",
                y[0]
            );
            Ok(())
        })
        .unwrap();
        assert!(last > 0.0);
    }

    #[test]
    fn compute_r_at_factor_one_squares_to_identity() {
        // U = R(1) satisfies U² = I (Shampine–Reichelt), so an unchanged step leaves D alone.
        for order in 1..=MAX_ORDER {
            let m = order + 1;
            let mut u = [0.0; 36];
            Bdf::compute_r(order, 1.0, &mut u);
            for i in 0..m {
                for j in 0..m {
                    let mut s = 0.0;
                    for k in 0..m {
                        s += u[i * m + k] * u[k * m + j];
                    }
                    let want = if i == j { 1.0 } else { 0.0 };
                    assert!((s - want).abs() < 1e-12, "order {order} ({i},{j}) = {s}");
                }
            }
        }
    }

    /// Robertson's chemical kinetics (Hairer & Wanner II, IV.1): stiffness ratio ~1e11.
    struct Robertson;
    impl OdeSystem for Robertson {
        fn dim(&self) -> usize {
            3
        }
        fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
            f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
            f[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
            f[2] = 3e7 * y[1] * y[1];
        }
        fn jacobian(&mut self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
            j.copy_from_slice(&[
                -0.04,
                1e4 * y[2],
                1e4 * y[1],
                0.04,
                -1e4 * y[2] - 6e7 * y[1],
                -1e4 * y[1],
                0.0,
                6e7 * y[1],
                0.0,
            ]);
            true
        }
    }

    #[test]
    fn robertson_reference_values_at_40() {
        // Reference (Hairer & Wanner, RADAU5 at tol 1e-12): y(40) =
        // (0.7158270687, 9.185534764e-6, 0.2841637457).
        let want = [0.715_827_068_7, 9.185_534_764e-6, 0.284_163_745_7];
        let opts = bdf_opts(1e-6, vec![1e-8, 1e-12, 1e-8]);
        let mut b = Bdf::new(3, opts).unwrap();
        let mut got = [0.0; 3];
        let st = b
            .integrate(&mut Robertson, 0.0, &[1.0, 0.0, 0.0], &[40.0], |_, y| {
                got.copy_from_slice(y);
                Ok(())
            })
            .unwrap();
        // 1e-4 relative: a few hundred steps at rtol 1e-6 accumulate to ~1e-5.
        for i in 0..3 {
            assert!(
                (got[i] - want[i]).abs() < 1e-4 * want[i],
                "component {i}: {} vs {}",
                got[i],
                want[i]
            );
        }
        // Mass conservation is a linear invariant every BDF step preserves exactly.
        assert!((got.iter().sum::<f64>() - 1.0).abs() < 1e-10);
        // Stiff: an explicit method would need ~1e5 steps; BDF needs a few hundred.
        assert!(st.steps < 2000, "{st:?}");
    }

    #[test]
    fn robertson_with_finite_difference_jacobian() {
        struct Fd(Robertson);
        impl OdeSystem for Fd {
            fn dim(&self) -> usize {
                3
            }
            fn rhs(&mut self, t: f64, y: &[f64], f: &mut [f64]) {
                self.0.rhs(t, y, f)
            }
        }
        let want = [0.715_827_068_7, 9.185_534_764e-6, 0.284_163_745_7];
        let opts = bdf_opts(1e-6, vec![1e-8, 1e-12, 1e-8]);
        let mut b = Bdf::new(3, opts).unwrap();
        let mut got = [0.0; 3];
        b.integrate(
            &mut Fd(Robertson),
            0.0,
            &[1.0, 0.0, 0.0],
            &[40.0],
            |_, y| {
                got.copy_from_slice(y);
                Ok(())
            },
        )
        .unwrap();
        for i in 0..3 {
            assert!((got[i] - want[i]).abs() < 1e-4 * want[i], "component {i}");
        }
    }

    /// y' = A y with A = P diag(−1, −1e4) P⁻¹, P = [[1, 1], [1, −1]].
    struct StiffLinear;
    impl OdeSystem for StiffLinear {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
            let (l1, l2) = (-1.0, -1e4);
            let a = 0.5 * (l1 + l2);
            let b = 0.5 * (l1 - l2);
            f[0] = a * y[0] + b * y[1];
            f[1] = b * y[0] + a * y[1];
        }
    }

    fn stiff_linear_exact(t: f64) -> [f64; 2] {
        // y0 = (2, 0) = P (1, 1): modes e^{−t} and e^{−1e4 t}.
        let (u, v) = ((-t).exp(), (-1e4 * t).exp());
        [u + v, u - v]
    }

    #[test]
    fn stiff_linear_system_matches_closed_form_in_few_steps() {
        let opts = bdf_opts(1e-6, vec![1e-9]);
        let mut b = Bdf::new(2, opts).unwrap();
        let times: Vec<f64> = (1..=10).map(|i| i as f64).collect();
        let st = b
            .integrate(&mut StiffLinear, 0.0, &[2.0, 0.0], &times, |t, y| {
                let e = stiff_linear_exact(t);
                // 1e-4 of the slow mode: global error over hundreds of steps at rtol 1e-6.
                for i in 0..2 {
                    assert!(
                        (y[i] - e[i]).abs() < 1e-4 * (-t).exp() + 1e-8,
                        "t={t} i={i} {} {}",
                        y[i],
                        e[i]
                    );
                }
                Ok(())
            })
            .unwrap();
        // Explicit methods are stability-limited to h < 2.8e-4 here: > 35,000 steps.
        assert!(st.steps < 1000, "{st:?}");
    }

    #[test]
    fn fixed_step_convergence_orders_one_and_two() {
        // On y' = −y over [0, 1] with a fixed step (first = max step, loose tolerances so
        // no step is rejected), BDF-1 must converge at order 1 and BDF-2 at order 2.
        for (order, lo, hi) in [(1usize, 0.9, 1.1), (2, 1.8, 2.2)] {
            let mut errs = Vec::new();
            for &h in &[0.01, 0.005] {
                let opts = BdfOptions {
                    step: StepControl {
                        first_step: Some(h),
                        max_step: h,
                        ..bdf_opts(0.5, vec![0.5]).step
                    },
                    max_order: order,
                    min_order: order,
                };
                let mut b = Bdf::new(1, opts).unwrap();
                let mut y1 = 0.0;
                let st = b
                    .integrate(&mut Linear { lambda: -1.0 }, 0.0, &[1.0], &[1.0], |_, y| {
                        y1 = y[0];
                        Ok(())
                    })
                    .unwrap();
                assert_eq!(st.error_rejections, 0);
                errs.push((y1 - (-1.0f64).exp()).abs());
            }
            let p = (errs[0] / errs[1]).log2();
            assert!(
                p > lo && p < hi,
                "order {order}: observed {p} from {errs:?}"
            );
        }
    }

    #[test]
    fn error_is_proportional_to_tolerance() {
        // Tolerance proportionality: tightening rtol by 100 cuts the error by ≳ 10.
        let mut errs = Vec::new();
        for rtol in [1e-4, 1e-6] {
            let opts = bdf_opts(rtol, vec![rtol * 1e-3]);
            let mut b = Bdf::new(2, opts).unwrap();
            let mut e = 0.0f64;
            b.integrate(
                &mut StiffLinear,
                0.0,
                &[2.0, 0.0],
                &[1.0, 2.0, 3.0],
                |t, y| {
                    e = e.max((y[0] - stiff_linear_exact(t)[0]).abs());
                    Ok(())
                },
            )
            .unwrap();
            errs.push(e);
        }
        assert!(errs[1] < errs[0] / 10.0, "{errs:?}");
    }

    struct VanDerPol {
        mu: f64,
    }
    impl OdeSystem for VanDerPol {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, _t: f64, y: &[f64], f: &mut [f64]) {
            f[0] = y[1];
            f[1] = self.mu * (1.0 - y[0] * y[0]) * y[1] - y[0];
        }
    }

    #[test]
    fn van_der_pol_relaxation_period() {
        // μ = 1000: the limit-cycle period is μ(3 − 2 ln 2) + 3 a μ^{−1/3} + O(ln μ / μ)
        // with a = 2.338 (first zero of Ai(−x)) (Grasman 1987): T = 1614.4. 0.5 %: the
        // O(ln μ/μ) term and the crossing detection on the output grid.
        let mu = 1000.0;
        let t_want = mu * (3.0 - 2.0 * 2f64.ln()) + 3.0 * 2.338 * mu.powf(-1.0 / 3.0);
        let opts = bdf_opts(1e-6, vec![1e-8]);
        let mut b = Bdf::new(2, opts).unwrap();
        let times: Vec<f64> = (0..=26_000).map(|i| i as f64 * 0.1).collect();
        let mut prev = 2.0;
        let mut crossings = Vec::new();
        let st = b
            .integrate(&mut VanDerPol { mu }, 0.0, &[2.0, 0.0], &times, |t, y| {
                if prev > 0.0 && y[0] <= 0.0 {
                    crossings.push(t);
                }
                prev = y[0];
                Ok(())
            })
            .unwrap();
        assert!(crossings.len() >= 2, "{crossings:?}");
        let period = crossings[1] - crossings[0];
        assert!(
            (period - t_want).abs() < 0.005 * t_want,
            "period {period} vs {t_want}"
        );
        assert!(st.steps < 20_000, "{st:?}");
    }

    #[test]
    fn lu_solve_is_exact_with_many_row_interchanges() {
        // I − cJ for a badly row-scaled J (the structure of a stiff second-order system:
        // position rows [I, −c I], velocity rows [−c K, I − c C]) needs a pivot swap in
        // several columns; the solution must satisfy the system to round-off.
        let n = 8;
        let mut b = Bdf::new(n, BdfOptions::default()).unwrap();
        let c = 7.8e-9;
        let half = n / 2;
        for i in 0..n {
            for j in 0..n {
                b.jac[i * n + j] = 0.0;
            }
        }
        for i in 0..half {
            b.jac[i * n + half + i] = 1.0;
            for j in 0..half {
                // K: diagonal 1.6e9, couplings of ±3e7 (a contact between the bodies).
                let k = if i == j {
                    -1.6e9
                } else {
                    3e7 * ((i + 2 * j) as f64).sin()
                };
                b.jac[(half + i) * n + j] = k;
                b.jac[(half + i) * n + half + j] = if i == j { -3.2e4 } else { 0.0 };
            }
        }
        assert!(b.factor(c));
        let swaps = (0..n).filter(|&k| b.piv[k] != k).count();
        assert!(
            swaps >= 2,
            "the test needs several interchanges, got {swaps}"
        );
        let x_true: Vec<f64> = (0..n).map(|i| 1e-12 * (1.0 + i as f64)).collect();
        let mut rhs = vec![0.0; n];
        for i in 0..n {
            let mut s = x_true[i];
            for j in 0..n {
                s -= c * b.jac[i * n + j] * x_true[j];
            }
            rhs[i] = s;
        }
        let mut x = rhs.clone();
        Bdf::solve_lu(&b.lu, &b.piv, n, &mut x);
        for i in 0..n {
            // Condition number of I − cJ here is ~1e2: 1e-12 relative is round-off.
            assert!(
                (x[i] - x_true[i]).abs() < 1e-12 * x_true[i].abs(),
                "x[{i}] = {} vs {}",
                x[i],
                x_true[i]
            );
        }
    }

    #[test]
    fn bad_options_are_input_errors() {
        let e = Bdf::new(2, bdf_opts(0.0, vec![1e-7])).unwrap_err();
        assert!(e.is_input() && e.to_string().starts_with("rtol = 0"), "{e}");
        let e = Bdf::new(2, bdf_opts(1e-4, vec![1.0; 3])).unwrap_err();
        assert!(e.is_input() && e.to_string().starts_with("atol = "), "{e}");
        // Switching location is rejected, not ignored.
        let mut opts = BdfOptions::default();
        opts.step.locate_switching = true;
        let e = Bdf::new(2, opts).unwrap_err();
        assert!(
            e.is_input() && e.to_string().starts_with("locate_switching = true"),
            "{e}"
        );
    }
}
