//! Adaptive Dormand–Prince 5(4) (Dormand & Prince 1980) as `scipy.integrate.RK45`:
//! tableau, error estimate, step-size control and SciPy's quartic dense output
//! (Shampine 1986). The drivers over output times are in `sampled`.

#![allow(clippy::needless_range_loop)]

use super::events::{event_tolerance, locate_first, side, EventWork, MAX_SPLITS};
use super::{all_finite, check_dims, eval, lincomb};
use crate::{mul_add_if, next_up, OdeSystem, StepControl};
use herringbone_core::{Error, Result};

// ---------------------------------------------------------------------------
// ---------------------------------------------------------------------------
// Dormand–Prince 5(4), as scipy.integrate.RK45

const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const A1: [f64; 1] = [1.0 / 5.0];
const A2: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A3: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A4: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A5: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
const E: [f64; 7] = [
    -71.0 / 57600.0,
    0.0,
    71.0 / 16695.0,
    -71.0 / 1920.0,
    17253.0 / 339200.0,
    -22.0 / 525.0,
    1.0 / 40.0,
];
const P: [[f64; 4]; 7] = [
    [
        1.0,
        -8048581381.0 / 2820520608.0,
        8663915743.0 / 2820520608.0,
        -12715105075.0 / 11282082432.0,
    ],
    [0.0, 0.0, 0.0, 0.0],
    [
        0.0,
        131558114200.0 / 32700410799.0,
        -68118460800.0 / 10900136933.0,
        87487479700.0 / 32700410799.0,
    ],
    [
        0.0,
        -1754552775.0 / 470086768.0,
        14199869525.0 / 1410260304.0,
        -10690763975.0 / 1880347072.0,
    ],
    [
        0.0,
        127303824393.0 / 49829197408.0,
        -318862633887.0 / 49829197408.0,
        701980252875.0 / 199316789632.0,
    ],
    [
        0.0,
        -282668133.0 / 205662961.0,
        2019193451.0 / 616988883.0,
        -1453857185.0 / 822651844.0,
    ],
    [
        0.0,
        40617522.0 / 29380423.0,
        -110615467.0 / 29380423.0,
        69997945.0 / 29380423.0,
    ],
];
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// −1/(error estimator order + 1), the exponent of the step-size controller.
const ERR_EXP: f64 = -1.0 / 5.0;

/// Tolerances and limits of [`Dp54`]: the common base of the adaptive methods
/// ([`crate::StepControl`]; DP54 has no options of its own). Its defaults are
/// SciPy's (rtol 1e-3, atol 1e-6, no step limit); switching location is off by
/// default (SciPy's behaviour).
pub type Dp54Options = StepControl;

/// Counters of an adaptive run (the same meaning as `c_dp54`'s output).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dp54Stats {
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts.
    pub rejected: u64,
    /// Right-hand-side evaluations made by the integrator (initial derivative,
    /// initial-step probe and 6 per attempt), not counting any the caller makes.
    pub rhs_evaluations: u64,
    /// Landings on switching instants (time events, located sign changes and
    /// their refinements; 0 unless switching location is on).
    pub events: u64,
    /// Accepted attempts discarded because they crossed a switching instant
    /// (redone up to it; not in `accepted` or `rejected`).
    pub redone: u64,
}

impl Dp54Stats {
    /// Attempted steps (accepted + rejected).
    pub fn attempted(&self) -> u64 {
        self.accepted + self.rejected
    }
}

/// Adaptive Dormand–Prince 5(4) with dense output: workspace and step state.
///
/// Use: [`Dp54::init`] once, then [`Dp54::step`] until [`Dp54::t`] reaches the end;
/// after each step [`Dp54::dense`] interpolates inside `[t_old, t]`.
#[derive(Debug, Clone)]
pub struct Dp54 {
    pub(super) n: usize,
    opts: Dp54Options,
    atol: Vec<f64>,
    /// K[0..7] stages, row-major 7 × n; K[0] = f(t, y), K[6] = f(t_new, y_new).
    k: Vec<f64>,
    y: Vec<f64>,
    y_new: Vec<f64>,
    y_old: Vec<f64>,
    yt: Vec<f64>,
    /// K[6] of the last accepted step is f(t, y) but not yet moved to K[0]: the
    /// stages stay intact for [`Dp54::dense`] until the next step begins.
    fsal_pending: bool,
    /// Buffer for sampled dense-output states (kept to stay allocation-free over
    /// repeated runs).
    pub(super) sample_buf: Vec<f64>,
    t: f64,
    t_old: f64,
    h: f64,
    h_abs: f64,
    t_end: f64,
    stats: Dp54Stats,
    /// Switching location: g at the current point, at the trial end, scratch.
    ev: EventWork,
    /// The next time event (∞ with switching location off).
    t_event: f64,
}

impl Dp54 {
    /// Workspace for systems of `dim` states with the given options.
    pub fn new(dim: usize, opts: Dp54Options) -> Result<Self> {
        let atol = opts.checked_atol(dim)?;
        Ok(Dp54 {
            n: dim,
            opts,
            atol,
            k: vec![0.0; 7 * dim],
            y: vec![0.0; dim],
            y_new: vec![0.0; dim],
            y_old: vec![0.0; dim],
            yt: vec![0.0; dim],
            fsal_pending: false,
            sample_buf: vec![0.0; 2 * dim],
            t: 0.0,
            t_old: 0.0,
            h: 0.0,
            h_abs: 0.0,
            t_end: 0.0,
            stats: Dp54Stats::default(),
            ev: EventWork::default(),
            t_event: f64::INFINITY,
        })
    }

    /// Current time (end of the last accepted step).
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Start of the last accepted step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }
    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }
    /// f(t, y) at the current point (the FSAL stage).
    pub fn derivative(&self) -> &[f64] {
        if self.fsal_pending {
            &self.k[6 * self.n..7 * self.n]
        } else {
            &self.k[..self.n]
        }
    }
    /// Counters so far.
    pub fn stats(&self) -> Dp54Stats {
        self.stats
    }
    /// The step size the next attempt will use.
    pub fn next_step_size(&self) -> f64 {
        self.h_abs
    }

    /// Start at (t0, y0), integrating towards `t_end` (> t0).
    pub fn init<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t0: f64,
        y0: &[f64],
        t_end: f64,
    ) -> Result<()> {
        check_dims(sys.dim(), self.n, y0.len())?;
        if t_end <= t0 || t_end.is_nan() || !t0.is_finite() || !t_end.is_finite() {
            return Err(Error::solver(
                t0,
                y0,
                format!("DP54: end time {t_end} must be finite and after the start {t0}"),
            ));
        }
        if !all_finite(y0) {
            return Err(Error::solver(t0, y0, "DP54: initial state is not finite"));
        }
        let n = self.n;
        self.stats = Dp54Stats::default();
        self.fsal_pending = false;
        self.y.copy_from_slice(y0);
        self.t = t0;
        self.t_old = t0;
        self.t_end = t_end;
        let (k0, rest) = self.k.split_at_mut(n);
        sys.rhs(t0, &self.y, k0);
        self.stats.rhs_evaluations = 1;
        if !all_finite(k0) {
            return Err(Error::solver(
                t0,
                y0,
                "DP54: derivative at the initial state is not finite",
            ));
        }
        self.h_abs = match self.opts.first_step {
            // Checked positive by `StepControl::checked_atol` in `Dp54::new`.
            Some(h) => h.min(t_end - t0),
            None => {
                // HNW I, II.4 — scipy.integrate._ivp.common.select_initial_step.
                let rtol = self.opts.rtol;
                let (mut d0, mut d1) = (0.0, 0.0);
                for i in 0..n {
                    let s = self.atol[i] + self.y[i].abs() * rtol;
                    d0 += (self.y[i] / s) * (self.y[i] / s);
                    d1 += (k0[i] / s) * (k0[i] / s);
                }
                let d0 = (d0 / n as f64).sqrt();
                let d1 = (d1 / n as f64).sqrt();
                let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
                    1e-6
                } else {
                    0.01 * d0 / d1
                };
                h0 = h0.min(t_end - t0);
                for i in 0..n {
                    self.yt[i] = self.y[i] + h0 * k0[i];
                }
                let k1 = &mut rest[..n];
                sys.rhs(t0 + h0, &self.yt, k1);
                self.stats.rhs_evaluations += 1;
                let mut d2 = 0.0;
                for i in 0..n {
                    let s = self.atol[i] + self.y[i].abs() * rtol;
                    let e = (k1[i] - k0[i]) / s;
                    d2 += e * e;
                }
                let d2 = (d2 / n as f64).sqrt() / h0;
                let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
                    (h0 * 1e-3).max(1e-6)
                } else {
                    (0.01 / d1.max(d2)).powf(1.0 / 5.0)
                };
                (100.0 * h0).min(h1).min(t_end - t0)
            }
        };
        self.h_abs = self.h_abs.min(self.opts.max_step);
        self.t_event = f64::INFINITY;
        if self.opts.locate_switching {
            self.t_event = f64::NEG_INFINITY;
            let ng = sys.switching_count();
            self.ev.size(n, ng);
            if ng > 0 {
                sys.switching(t0, &self.y, &mut self.ev.g_a);
            }
        }
        Ok(())
    }

    /// The next time event after `t` (skipping one within the tolerance of `t`,
    /// which is the one just landed on).
    #[inline]
    fn next_time_event<S: OdeSystem + ?Sized>(sys: &S, t: f64, h: f64) -> f64 {
        let te = sys.next_time_event(t);
        if te <= t + event_tolerance(t, h) {
            sys.next_time_event(te)
        } else {
            te
        }
    }

    /// Take one accepted step (retrying with smaller steps as needed). Fails if the
    /// step size underflows (SciPy's limit: 10 ulp of t) or `max_steps` is reached.
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S) -> Result<()> {
        self.step_impl::<false, S>(sys)
    }

    #[inline(always)]
    pub(super) fn step_impl<const FMA: bool, S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<()> {
        let (n, fma) = (self.n, FMA);
        let t = self.t;
        if t >= self.t_end {
            return Err(Error::solver(t, &self.y, "DP54: already at the end time"));
        }
        if self.fsal_pending {
            let (k0, rest) = self.k.split_at_mut(n);
            k0.copy_from_slice(&rest[5 * n..6 * n]);
            self.fsal_pending = false;
        }
        let rtol = self.opts.rtol;
        let max_step = self.opts.max_step;
        let min_step = 10.0 * (next_up(t) - t);
        let mut h_abs = self.h_abs.min(max_step);
        let mut rejected = false;
        let locate = self.opts.locate_switching;
        let ng = if locate { self.ev.g_a.len() } else { 0 };
        if locate && self.t_event <= t + event_tolerance(t, h_abs) {
            self.t_event = Self::next_time_event(sys, t, h_abs);
        }
        let t_event = self.t_event;
        let mut splits = 0u32;
        // The step-size proposal of a step that was redone up to a switching
        // instant: the landing step is short by construction, its own proposal
        // would throttle the steps after the instant.
        let mut proposal_before = 0.0f64;
        let mut landing = false;
        loop {
            if h_abs < min_step {
                return Err(Error::solver(
                    t,
                    &self.y,
                    format!("DP54: step size {h_abs:.3e} s fell below the limit {min_step:.3e} s (stiff or discontinuous right-hand side, or non-finite state)"),
                ));
            }
            if self.stats.attempted() >= self.opts.max_steps {
                return Err(Error::solver(
                    t,
                    &self.y,
                    format!("DP54: reached the limit of {} steps", self.opts.max_steps),
                ));
            }
            let mut t_new = t + h_abs;
            if t_new > self.t_end {
                t_new = self.t_end;
            }
            let mut at_time_event = false;
            if t_new >= t_event {
                t_new = t_event;
                at_time_event = true;
            }
            let h = t_new - t;
            h_abs = h;
            let err = self.attempt(sys, fma, t, h, rtol);
            self.stats.rhs_evaluations += 6;
            if err < 1.0 {
                let mut factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    MAX_FACTOR.min(SAFETY * err.powf(ERR_EXP))
                };
                if rejected {
                    factor = factor.min(1.0);
                }
                if ng > 0 {
                    let ev = &mut self.ev;
                    sys.switching(t_new, &self.y_new, &mut ev.g_b);
                    if splits < MAX_SPLITS && (0..ng).any(|j| side(ev.g_a[j]) != side(ev.g_b[j])) {
                        let (y0, k) = (&self.y[..n], &self.k[..7 * n]);
                        let root = locate_first(
                            sys,
                            t,
                            t_new,
                            &ev.g_a,
                            &ev.g_b,
                            &mut ev.g_t,
                            &mut ev.y_t,
                            // Unfused: `locate_first` is not inlined, so it is
                            // compiled without FMA, where `mul_add` would be a
                            // library call (DP54 located: 134 M, unfused 97 M).
                            |tt, out| dense_raw(false, n, y0, k, t, h, tt, out),
                        );
                        let tol = event_tolerance(t, h);
                        // A root at the very start is landed on too (see RK4).
                        if let Some(r) = root.filter(|&r| r - t > 2.0 * min_step && t_new - r > tol)
                        {
                            // Redo the step up to the located instant.
                            proposal_before = proposal_before.max(h_abs * factor);
                            h_abs = r - t;
                            landing = true;
                            splits += 1;
                            self.stats.redone += 1;
                            continue;
                        }
                    }
                    std::mem::swap(&mut ev.g_a, &mut ev.g_b);
                }
                if landing || at_time_event {
                    self.stats.events += 1;
                }
                self.h_abs = (h_abs * factor).max(proposal_before);
                self.h = h;
                self.t_old = t;
                self.t = t_new;
                self.stats.accepted += 1;
                std::mem::swap(&mut self.y_old, &mut self.y);
                std::mem::swap(&mut self.y, &mut self.y_new);
                // FSAL: K[6] = f(t_new, y_new) becomes K[0] when the next step begins.
                self.fsal_pending = true;
                return Ok(());
            }
            // err ≥ 1 or NaN (a non-finite trial state): shrink. NaN takes the
            // smallest factor so a blow-up is retried with a much smaller step.
            let f = SAFETY * err.powf(ERR_EXP);
            h_abs *= if f.is_nan() {
                MIN_FACTOR
            } else {
                MIN_FACTOR.max(f)
            };
            rejected = true;
            landing = false;
            self.stats.rejected += 1;
        }
    }

    /// One trial step of size h from (t, y): fills K[1..7] and y_new, returns the
    /// scaled RMS error norm.
    #[inline(always)]
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        fma: bool,
        t: f64,
        h: f64,
        rtol: f64,
    ) -> f64 {
        let n = self.n;
        let y = &self.y[..n];
        let yt = &mut self.yt[..n];
        let y_new = &mut self.y_new[..n];
        let (k0, rest) = self.k.split_at_mut(n);
        let (k1, rest) = rest.split_at_mut(n);
        let (k2, rest) = rest.split_at_mut(n);
        let (k3, rest) = rest.split_at_mut(n);
        let (k4, rest) = rest.split_at_mut(n);
        let (k5, k6) = rest.split_at_mut(n);
        let (k0, k1, k2, k3, k4, k5) = (
            &k0[..n],
            &mut k1[..n],
            &mut k2[..n],
            &mut k3[..n],
            &mut k4[..n],
            &mut k5[..n],
        );
        lincomb(fma, yt, y, h, &A1, [k0]);
        eval(sys, fma, t + C[1] * h, yt, k1);
        lincomb(fma, yt, y, h, &A2, [k0, k1]);
        eval(sys, fma, t + C[2] * h, yt, k2);
        lincomb(fma, yt, y, h, &A3, [k0, k1, k2]);
        eval(sys, fma, t + C[3] * h, yt, k3);
        lincomb(fma, yt, y, h, &A4, [k0, k1, k2, k3]);
        eval(sys, fma, t + C[4] * h, yt, k4);
        lincomb(fma, yt, y, h, &A5, [k0, k1, k2, k3, k4]);
        eval(sys, fma, t + C[5] * h, yt, k5);
        // B[1] = 0: the sum skips K[1], in the same order as the tableau.
        lincomb(
            fma,
            y_new,
            y,
            h,
            &[B[0], B[2], B[3], B[4], B[5]],
            [k0, k2, k3, k4, k5],
        );
        let k6 = &mut k6[..n];
        eval(sys, fma, t + h, y_new, k6);
        let atol = &self.atol[..n];
        let mut err = 0.0;
        for i in 0..n {
            // max(|y|, |y_new|) by comparison: f64::max's NaN handling costs
            // instructions per component, and a NaN makes err NaN (a rejection)
            // either way.
            let (ya, yb) = (y[i].abs(), y_new[i].abs());
            let sc = atol[i] + (if ya > yb { ya } else { yb }) * rtol;
            let mut s = E[0] * k0[i];
            s = mul_add_if(fma, E[2], k2[i], s);
            s = mul_add_if(fma, E[3], k3[i], s);
            s = mul_add_if(fma, E[4], k4[i], s);
            s = mul_add_if(fma, E[5], k5[i], s);
            s = mul_add_if(fma, E[6], k6[i], s);
            let e = h * s / sc;
            err += e * e;
        }
        (err / n as f64).sqrt()
    }

    /// The dense-output state at `t` in `[t_old, t]` of the last accepted step
    /// (SciPy's quartic interpolant, order 4), written into `out`. Valid until the
    /// next [`Dp54::step`].
    #[inline(always)]
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        self.dense_impl(false, t, out);
    }

    #[inline(always)]
    pub(super) fn dense_impl(&self, fma: bool, t: f64, out: &mut [f64]) {
        dense_raw(
            fma,
            self.n,
            &self.y_old,
            &self.k,
            self.t_old,
            self.h,
            t,
            out,
        );
    }
}

/// SciPy's quartic interpolant of the step of size `h` from (t0, y0) with the
/// stages `k` (row-major 7 × n), at `t`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn dense_raw(fma: bool, n: usize, y0: &[f64], k: &[f64], t0: f64, h: f64, t: f64, out: &mut [f64]) {
    let x = (t - t0) / h;
    let mut w = [0.0; 7];
    for (l, wl) in w.iter_mut().enumerate() {
        let p = &P[l];
        *wl = x * (p[0] + x * (p[1] + x * (p[2] + x * p[3])));
    }
    let k = &k[..7 * n];
    let kl = |l: usize| &k[l * n..(l + 1) * n];
    // w[1] multiplies K[1], whose row of P is zero: skipped, as SciPy's
    // product with a zero row adds nothing.
    lincomb(
        fma,
        &mut out[..n],
        &y0[..n],
        h,
        &[w[0], w[2], w[3], w[4], w[5], w[6]],
        [kl(0), kl(2), kl(3), kl(4), kl(5), kl(6)],
    );
}
