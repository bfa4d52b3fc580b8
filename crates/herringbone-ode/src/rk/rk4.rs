//! Classical fixed-step RK4 (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.1,
//! table 1.2), with optional switching location: a grid step containing a
//! switching instant is cut there (see `events`), the grid is kept.

#![allow(clippy::needless_range_loop)]

use super::events::{event_tolerance, hermite, locate_first, side, EventWork, MAX_SPLITS};
use super::{all_finite, check_dims, eval};
use crate::{mul_add_if, next_up, OdeSystem};
use herringbone_core::{Error, Result};

/// Fixed-step classical RK4 with its stage workspace.
#[derive(Debug, Clone)]
pub struct Rk4 {
    n: usize,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    yt: Vec<f64>,
    /// Land steps on switching instants ([`Rk4::set_locate_switching`]).
    locate: bool,
    ev: EventWork,
    /// Steps per period of a [`crate::SampleGrid`] ([`Rk4::with_steps_per_period`];
    /// 0: one step per sample).
    pub(super) steps_per_period: u64,
    /// The state of a [`crate::Integrator::run_sampled`] run.
    pub(super) y_run: Vec<f64>,
}

impl Rk4 {
    /// Workspace for systems of `dim` states.
    pub fn new(dim: usize) -> Self {
        Rk4 {
            n: dim,
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            yt: vec![0.0; dim],
            locate: false,
            ev: EventWork::default(),
            steps_per_period: 0,
            y_run: vec![0.0; dim],
        }
    }

    /// The steps per period used on a [`crate::SampleGrid`] by
    /// [`crate::Integrator::run_sampled`] (a multiple of the grid's samples per
    /// period: samples fall on step starts). Default: one step per sample.
    pub fn with_steps_per_period(mut self, steps_per_period: u64) -> Self {
        self.steps_per_period = steps_per_period;
        self
    }

    /// Land steps on the system's switching instants
    /// ([`OdeSystem::next_time_event`] and the sign changes of
    /// [`OdeSystem::switching`]) instead of stepping across them: a grid step
    /// containing such an instant is split there (the grid itself, and with it
    /// the observation times, is kept). Off by default.
    pub fn set_locate_switching(&mut self, on: bool) {
        self.locate = on;
    }

    /// f(t, y) at the start of the last step (its stage 1).
    pub fn derivative(&self) -> &[f64] {
        &self.k1
    }

    /// Advance `y` from `t` to `t + h` in place.
    #[inline]
    pub fn step<S: OdeSystem + ?Sized>(&mut self, sys: &mut S, t: f64, h: f64, y: &mut [f64]) {
        sys.rhs(t, y, &mut self.k1[..self.n]);
        self.finish_step(sys, false, t, h, y);
    }

    /// Stages 2–4 and the update, with stage 1 (f(t, y)) already in
    /// [`Rk4::derivative`]'s buffer.
    #[inline(always)]
    fn finish_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        fma: bool,
        t: f64,
        h: f64,
        y: &mut [f64],
    ) {
        let n = self.n;
        let (k1, k2, k3, k4, yt) = (
            &self.k1[..n],
            &mut self.k2[..n],
            &mut self.k3[..n],
            &mut self.k4[..n],
            &mut self.yt[..n],
        );
        let y = &mut y[..n];
        let h2 = 0.5 * h;
        let h6 = h / 6.0;
        axpy_into(fma, yt, y, h2, k1);
        eval(sys, fma, t + h2, yt, k2);
        axpy_into(fma, yt, y, h2, k2);
        eval(sys, fma, t + h2, yt, k3);
        axpy_into(fma, yt, y, h, k3);
        eval(sys, fma, t + h, yt, k4);
        rk4_combine(fma, y, h6, k1, k2, k3, k4);
    }

    /// Integrate `n_steps` steps of size `h` from `t0` (step `k` starts at
    /// `t0 + k h`, not at an accumulated sum, so times do not drift). Before every
    /// step, `observe(sys, k, t_k, y_k, f(t_k, y_k))` is called with the step's
    /// first stage, so outputs that need the derivative cost no extra evaluation
    /// (the system is handed back so outputs can be computed from it). Fails
    /// with [`Error::Solver`] if the state becomes non-finite.
    pub fn integrate<S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        h: f64,
        n_steps: u64,
        y: &mut [f64],
        mut observe: F,
    ) -> Result<Rk4Stats>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, u64, f64, &[f64], &[f64]),
    {
        check_dims(sys.dim(), self.n, y.len())?;
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::solver(
                t0,
                y,
                format!("RK4: step size h = {h} must be finite and > 0"),
            ));
        }
        if self.locate && (sys.switching_count() > 0 || sys.next_time_event(t0).is_finite()) {
            self.ev.size(self.n, sys.switching_count());
            return crate::with_native_isa_fma(
                (self, sys, y, &mut observe),
                #[inline(always)]
                |(s, sys, y, o)| s.run_events::<false, _, _>(sys, t0, h, n_steps, y, o),
                #[inline(always)]
                |(s, sys, y, o)| s.run_events::<true, _, _>(sys, t0, h, n_steps, y, o),
            );
        }
        crate::with_native_isa_fma(
            (self, sys, y, &mut observe),
            #[inline(always)]
            |(s, sys, y, o)| s.run_plain::<false, _, _>(sys, t0, h, n_steps, y, o),
            #[inline(always)]
            |(s, sys, y, o)| s.run_plain::<true, _, _>(sys, t0, h, n_steps, y, o),
        )?;
        Ok(Rk4Stats {
            steps: n_steps,
            rhs_evaluations: 4 * n_steps,
            ..Default::default()
        })
    }
}

impl Rk4 {
    /// The fixed-step loop (inlined into both instruction-set variants).
    #[inline(always)]
    fn run_plain<const FMA: bool, S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        h: f64,
        n_steps: u64,
        y: &mut [f64],
        observe: &mut F,
    ) -> Result<()>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, u64, f64, &[f64], &[f64]),
    {
        let (n, fma) = (self.n, FMA);
        for k in 0..n_steps {
            let t = t0 + k as f64 * h;
            eval(sys, fma, t, y, &mut self.k1[..n]);
            observe(sys, k, t, y, &self.k1[..n]);
            self.finish_step(sys, fma, t, h, y);
            // A finiteness check every 64 steps: a state cannot recover from NaN,
            // so catching it a few steps late only shifts the reported time.
            if k & 63 == 63 && !all_finite(y) {
                return Err(Error::solver(
                    t + h,
                    y,
                    "RK4: state became non-finite (step too large for the system's stiffness?)",
                ));
            }
        }
        if !all_finite(y) {
            return Err(Error::solver(
                t0 + n_steps as f64 * h,
                y,
                "RK4: state became non-finite",
            ));
        }
        Ok(())
    }
}

/// `out = y + a x`. A function of its own so that the slices are noalias
/// arguments: inlined into a loop that also inlines a right-hand side, the
/// compiler could otherwise no longer prove the buffers disjoint and would not
/// vectorise.
#[inline(always)]
fn axpy_into(fma: bool, out: &mut [f64], y: &[f64], a: f64, x: &[f64]) {
    let n = out.len();
    let (y, x) = (&y[..n], &x[..n]);
    for i in 0..n {
        out[i] = mul_add_if(fma, a, x[i], y[i]);
    }
}

/// `y += h6 (k1 + 2 (k2 + k3) + k4)`, the RK4 update.
#[inline(always)]
fn rk4_combine(fma: bool, y: &mut [f64], h6: f64, k1: &[f64], k2: &[f64], k3: &[f64], k4: &[f64]) {
    let n = y.len();
    let (k1, k2, k3, k4) = (&k1[..n], &k2[..n], &k3[..n], &k4[..n]);
    for i in 0..n {
        let s = mul_add_if(fma, 2.0, k2[i] + k3[i], k1[i]) + k4[i];
        y[i] = mul_add_if(fma, h6, s, y[i]);
    }
}

impl Rk4 {
    /// The fixed-step loop with switching location: each grid step
    /// [t_k, t_k+1] is cut at the time events inside it and at the located sign
    /// changes of the switching functions (found on the cubic Hermite
    /// interpolant of the crossing step, which is then redone up to the
    /// instant), so that no RK4 step straddles a kink of the right-hand side.
    #[inline(always)]
    fn run_events<const FMA: bool, S, F>(
        &mut self,
        sys: &mut S,
        t0: f64,
        h: f64,
        n_steps: u64,
        y: &mut [f64],
        observe: &mut F,
    ) -> Result<Rk4Stats>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(&mut S, u64, f64, &[f64], &[f64]),
    {
        let (n, fma) = (self.n, FMA);
        let ng = sys.switching_count();
        let mut stats = Rk4Stats {
            steps: n_steps,
            ..Default::default()
        };
        if ng > 0 {
            sys.switching(t0, y, &mut self.ev.g_a);
        }
        // The next time event, asked for again only once it is passed.
        let mut te = f64::NEG_INFINITY;
        for k in 0..n_steps {
            let t = t0 + k as f64 * h;
            let t_next = t0 + (k + 1) as f64 * h;
            eval(sys, fma, t, y, &mut self.k1[..n]);
            stats.rhs_evaluations += 1;
            observe(sys, k, t, y, &self.k1[..n]);
            let mut a = t;
            let mut splits = 0u32;
            loop {
                let tol = event_tolerance(a, h);
                let mut b = t_next;
                if te <= a + tol {
                    // Passed or just landed on (within the tolerance): the next one.
                    te = sys.next_time_event(a);
                    if te <= a + tol {
                        te = sys.next_time_event(te);
                    }
                }
                if te < t_next - tol {
                    b = te;
                }
                if ng > 0 {
                    self.ev.y_a.copy_from_slice(&y[..n]);
                }
                self.finish_step(sys, fma, a, b - a, y);
                stats.rhs_evaluations += 3;
                if ng > 0 {
                    let ev = &mut self.ev;
                    sys.switching(b, y, &mut ev.g_b);
                    if (0..ng).any(|j| side(ev.g_a[j]) != side(ev.g_b[j])) && splits < MAX_SPLITS {
                        eval(sys, fma, b, y, &mut ev.f_b);
                        stats.rhs_evaluations += 1;
                        let (y_a, f_a, y_b, f_b) = (&ev.y_a, &self.k1[..n], &y[..n], &ev.f_b);
                        let root = locate_first(
                            sys,
                            a,
                            b,
                            &ev.g_a,
                            &ev.g_b,
                            &mut ev.g_t,
                            &mut ev.y_t,
                            |tt, out| hermite(a, b - a, y_a, f_a, y_b, f_b, tt, out),
                        );
                        // A root at the very start is landed on too (a tiny
                        // step): the state must be on the far side before a
                        // stage is evaluated there, or a right-hand side that
                        // jumps at the switch takes its first stage from the
                        // old branch for the whole step.
                        let min_step = 10.0 * (next_up(a) - a);
                        if let Some(r) = root.filter(|&r| r - a > min_step && b - r > tol) {
                            // Redo the step up to the instant, then go on from there.
                            y[..n].copy_from_slice(&self.ev.y_a);
                            self.finish_step(sys, fma, a, r - a, y);
                            stats.rhs_evaluations += 3;
                            stats.events += 1;
                            splits += 1;
                            a = r;
                            sys.switching(a, y, &mut self.ev.g_a);
                            eval(sys, fma, a, y, &mut self.k1[..n]);
                            stats.rhs_evaluations += 1;
                            continue;
                        }
                    }
                    std::mem::swap(&mut self.ev.g_a, &mut self.ev.g_b);
                }
                if b >= t_next {
                    break;
                }
                // Landed on a time event inside the grid step.
                stats.events += 1;
                a = b;
                eval(sys, fma, a, y, &mut self.k1[..n]);
                stats.rhs_evaluations += 1;
            }
            if k & 63 == 63 && !all_finite(y) {
                return Err(Error::solver(
                    t_next,
                    y,
                    "RK4: state became non-finite (step too large for the system's stiffness?)",
                ));
            }
        }
        if !all_finite(y) {
            return Err(Error::solver(
                t0 + n_steps as f64 * h,
                y,
                "RK4: state became non-finite",
            ));
        }
        Ok(stats)
    }
}

/// Counters of a fixed-step run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Rk4Stats {
    /// Steps of the grid taken.
    pub steps: u64,
    /// Right-hand-side evaluations by the integrator.
    pub rhs_evaluations: u64,
    /// Landings on switching instants (time events, located sign changes and
    /// their refinements; 0 unless switching location is on).
    pub events: u64,
}
