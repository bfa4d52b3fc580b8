//! Explicit Runge–Kutta methods: classical RK4 and Dormand–Prince 5(4).
//!
//! * [`Rk4`]: the classical four-stage method (Hairer, Nørsett & Wanner,
//!   *Solving ODEs I*, II.1, table 1.2), fixed step.
//! * [`Dp54`]: the Dormand–Prince 5(4) pair (Dormand & Prince 1980) with local
//!   extrapolation, written as a faithful copy of `scipy.integrate.RK45`: the same
//!   tableau and error vector `E`, the RMS error norm with scale
//!   `atol_i + rtol max(|y_i|, |y_new,i|)`, the step factor `0.9 err^(-1/5)` clipped
//!   to [0.2, 10] with no growth right after a rejection, SciPy's initial-step rule
//!   (HNW I, II.4) and SciPy's quartic dense output (Shampine 1986, matrix `P`).
//!   Step counts are therefore comparable with SciPy's and with the C reference
//!   `c_dp54` in `../shared/bench/`.
//!
//! Both are generic over [`OdeSystem`] (monomorphised: no dynamic dispatch in the
//! hot loop) and keep all stage vectors in a caller-owned workspace, so a step
//! allocates nothing.

// The stage loops index several arrays in lockstep, as the tableau reads; iterator
// chains would hide the formulas without being faster.
#![allow(clippy::needless_range_loop)]

use crate::{mul_add_if, OdeSystem};
use herringbone_core::{Error, Result};

/// f(t, y) through [`OdeSystem::rhs_fma`] in the FMA copy of a loop, else
/// [`OdeSystem::rhs`].
#[inline(always)]
fn eval<S: OdeSystem + ?Sized>(sys: &mut S, fma: bool, t: f64, y: &[f64], dydt: &mut [f64]) {
    if fma {
        sys.rhs_fma(t, y, dydt)
    } else {
        sys.rhs(t, y, dydt)
    }
}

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
}

/// Buffers of switching location (sized at the start of a run, reused after).
#[derive(Debug, Clone, Default)]
struct EventWork {
    /// Switching functions at the start and end of the step, and a trial point.
    g_a: Vec<f64>,
    g_b: Vec<f64>,
    g_t: Vec<f64>,
    /// State at the step start, f at the step end, an interpolated state.
    y_a: Vec<f64>,
    f_b: Vec<f64>,
    y_t: Vec<f64>,
}

impl EventWork {
    fn size(&mut self, n: usize, ng: usize) {
        for v in [&mut self.g_a, &mut self.g_b, &mut self.g_t] {
            v.resize(ng, 0.0);
        }
        for v in [&mut self.y_a, &mut self.f_b, &mut self.y_t] {
            v.resize(n, 0.0);
        }
    }
}

/// Steps through at most this many located switching instants per step of the
/// grid (RK4) or per accepted step (DP54) before accepting a crossing: a guard
/// against chattering switching functions.
const MAX_SPLITS: u32 = 16;

/// Width of the bracket a located switching instant is narrowed to: 1e-12
/// relative to the time (and at least to the step), about 4500 ulp — far below
/// any step, far above rounding.
fn event_tolerance(t: f64, h: f64) -> f64 {
    1e-12 * t.abs().max(h.abs())
}

/// Whether g is on the positive side (zero counts as non-positive, so a root
/// exactly at a step end is crossed once, not twice).
#[inline(always)]
fn side(g: f64) -> bool {
    g > 0.0
}

/// The earliest sign change of the switching functions between `g_a` (at `a`) and
/// `g_b` (at `b`), located on the interpolant `interp(t, y)` by the Illinois
/// variant of regula falsi (Dowell & Jarratt 1971) to [`event_tolerance`].
/// Returns the right end of the final bracket: a point already on the far side,
/// so the step that lands there has crossed and the next one does not see the
/// crossing again. `None` if no function changes sign.
#[allow(clippy::too_many_arguments)]
fn locate_first<S: OdeSystem + ?Sized>(
    sys: &S,
    a: f64,
    b: f64,
    g_a: &[f64],
    g_b: &[f64],
    g_t: &mut [f64],
    y_t: &mut [f64],
    mut interp: impl FnMut(f64, &mut [f64]),
) -> Option<f64> {
    let tol = event_tolerance(a, b - a);
    let mut best: Option<f64> = None;
    for j in 0..g_a.len() {
        if side(g_a[j]) == side(g_b[j]) {
            continue;
        }
        let (mut lo, mut hi) = (a, best.unwrap_or(b));
        let (mut f_lo, mut f_hi) = (g_a[j], g_b[j]);
        if let Some(bt) = best {
            // Only an earlier root can matter: is there a sign change before bt?
            interp(bt, y_t);
            sys.switching(bt, y_t, g_t);
            if side(g_t[j]) == side(g_a[j]) {
                continue;
            }
            f_hi = g_t[j];
            hi = bt;
        }
        let mut last = 0i8;
        for _ in 0..200 {
            if hi - lo <= tol {
                break;
            }
            let mut t = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            if !(t > lo && t < hi) {
                t = 0.5 * (lo + hi);
            }
            // Move at least half the tolerance from either end: once one end sits
            // on the root to rounding, the secant point would stay beside it and
            // only the slow halving of the other end's value would close the
            // bracket; a point half a tolerance inside closes it at once.
            let min_move = 0.5 * tol;
            t = t.clamp(lo + min_move, hi - min_move);
            interp(t, y_t);
            sys.switching(t, y_t, g_t);
            let ft = g_t[j];
            if side(ft) == side(f_hi) {
                hi = t;
                f_hi = ft;
                if last == -1 {
                    f_lo *= 0.5;
                }
                last = -1;
            } else {
                lo = t;
                f_lo = ft;
                if last == 1 {
                    f_hi *= 0.5;
                }
                last = 1;
            }
        }
        best = Some(hi);
    }
    best
}

/// Cubic Hermite interpolation of a step from (y_a, f_a) at `a` to (y_b, f_b) at
/// `a + h`: order 3 (local error O(h⁴)), RK4's own accuracy is not needed for
/// locating (the step is redone to the located instant).
#[allow(clippy::too_many_arguments)]
#[inline]
fn hermite(
    a: f64,
    h: f64,
    y_a: &[f64],
    f_a: &[f64],
    y_b: &[f64],
    f_b: &[f64],
    t: f64,
    out: &mut [f64],
) {
    let th = (t - a) / h;
    let (t2, t3) = (th * th, th * th * th);
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = (t3 - 2.0 * t2 + th) * h;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = (t3 - t2) * h;
    for i in 0..out.len() {
        out[i] = h00 * y_a[i] + h10 * f_a[i] + h01 * y_b[i] + h11 * f_b[i];
    }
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
        }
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

/// `out = y + h Σ_m a_m k_m`, summed left to right as the tableau reads (the
/// same rounding as the written-out formula). `out` is a noalias argument, so
/// the loop vectorises wherever this is inlined.
#[inline(always)]
fn lincomb<const M: usize>(
    fma: bool,
    out: &mut [f64],
    y: &[f64],
    h: f64,
    a: &[f64; M],
    k: [&[f64]; M],
) {
    let n = out.len();
    let y = &y[..n];
    // Re-sliced to n (so the loop has no bounds checks) by hand: `array::map`
    // is only an inline hint, and in a large enough loop LLVM leaves it a call.
    let mut kn: [&[f64]; M] = [&[]; M];
    for m in 0..M {
        kn[m] = &k[m][..n];
    }
    let k = kn;
    for i in 0..n {
        let mut s = a[0] * k[0][i];
        for m in 1..M {
            s = mul_add_if(fma, a[m], k[m][i], s);
        }
        out[i] = mul_add_if(fma, h, s, y[i]);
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

fn check_dims(sys: usize, ws: usize, y: usize) -> Result<()> {
    if sys != ws || y != ws {
        return Err(Error::solver(
            0.0,
            &[],
            format!("dimension mismatch: system {sys}, workspace {ws}, state {y}"),
        ));
    }
    Ok(())
}

#[inline]
fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}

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

/// Tolerances and limits of [`Dp54`].
#[derive(Debug, Clone, PartialEq)]
pub struct Dp54Options {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance, one per state (length `dim`) or one for all (length 1).
    pub atol: Vec<f64>,
    /// Largest step (∞ = no limit, as SciPy's default).
    pub max_step: f64,
    /// Initial step; `None`: SciPy's rule.
    pub first_step: Option<f64>,
    /// Give up after this many attempted steps.
    pub max_steps: u64,
    /// Land steps on the system's switching instants: steps are clamped to
    /// [`OdeSystem::next_time_event`], and an accepted step across a sign change
    /// of [`OdeSystem::switching`] is located on its dense output and redone up
    /// to the instant. Off by default (SciPy's behaviour).
    pub locate_switching: bool,
}

impl Default for Dp54Options {
    fn default() -> Self {
        Dp54Options {
            rtol: 1e-3,
            atol: vec![1e-6],
            max_step: f64::INFINITY,
            first_step: None,
            max_steps: u64::MAX,
            locate_switching: false,
        }
    }
}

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
    n: usize,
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
    sample_buf: Vec<f64>,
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
        herringbone_core::check("rtol", opts.rtol).positive()?;
        let atol: Vec<f64> = match opts.atol.len() {
            1 => vec![opts.atol[0]; dim],
            l if l == dim => opts.atol.clone(),
            l => {
                return Err(Error::input(
                    "atol",
                    format!("<{l} values>"),
                    format!("must have 1 or {dim} values"),
                ))
            }
        };
        for a in &atol {
            herringbone_core::check("atol", *a).non_negative()?;
        }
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
            Some(h) => {
                herringbone_core::check("first_step", h).positive()?;
                h.min(t_end - t0)
            }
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
    fn step_impl<const FMA: bool, S: OdeSystem + ?Sized>(&mut self, sys: &mut S) -> Result<()> {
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
    fn dense_impl(&self, fma: bool, t: f64, out: &mut [f64]) {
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

/// The next representable f64 above `x` (numpy's nextafter(x, inf)).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

/// Integrate with [`Dp54`] from `(t0, y0)` to `t_end`, calling
/// `observe(sys, t_s, y(t_s))` at every sample time of `samples` (ascending, in
/// `[t0, t_end]`) from the dense output, exactly as SciPy's `t_eval` does. The
/// observer gets the system back so it can evaluate outputs from the equations of
/// motion. Returns the counters; the final state is `solver.y()`.
pub fn dp54_sampled<S, I, F>(
    solver: &mut Dp54,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    samples: I,
    mut observe: F,
) -> Result<Dp54Stats>
where
    S: OdeSystem + ?Sized,
    I: IntoIterator<Item = f64>,
    F: FnMut(&mut S, f64, &[f64]),
{
    sampled::<false, _, _, _>(
        solver,
        sys,
        t0,
        y0,
        t_end,
        samples,
        #[inline(always)]
        |s, t, y, _| observe(s, t, y),
    )
}

/// As [`dp54_sampled`], handing the observer f(t_s, y(t_s)) as well:
/// `observe(sys, t_s, y(t_s), f(t_s, y(t_s)))`. The derivative is evaluated in
/// the integrator's loop (in its FMA copy through [`OdeSystem::rhs_fma`]), one
/// evaluation per sample, not counted in [`Dp54Stats::rhs_evaluations`] (as
/// the bench's `nfev`).
pub fn dp54_sampled_with_derivative<S, I, F>(
    solver: &mut Dp54,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    samples: I,
    observe: F,
) -> Result<Dp54Stats>
where
    S: OdeSystem + ?Sized,
    I: IntoIterator<Item = f64>,
    F: FnMut(&mut S, f64, &[f64], &[f64]),
{
    sampled::<true, _, _, _>(solver, sys, t0, y0, t_end, samples, observe)
}

/// [`dp54_sampled`] (`DERIV` false: the observer's derivative is an empty
/// slice) and [`dp54_sampled_with_derivative`].
#[inline(always)]
fn sampled<const DERIV: bool, S, I, F>(
    solver: &mut Dp54,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    samples: I,
    mut observe: F,
) -> Result<Dp54Stats>
where
    S: OdeSystem + ?Sized,
    I: IntoIterator<Item = f64>,
    F: FnMut(&mut S, f64, &[f64], &[f64]),
{
    solver.init(sys, t0, y0, t_end)?;
    let n = solver.n;
    let mut samples = samples.into_iter().peekable();
    let mut buf = solver.yt_scratch_for_samples();
    let (ys, dys) = buf.split_at_mut(n);
    // Samples at t0 itself come from the initial state.
    while let Some(&ts) = samples.peek() {
        if ts > t0 {
            break;
        }
        if ts == t0 {
            if DERIV {
                sys.rhs(ts, y0, dys);
                observe(sys, ts, y0, dys);
            } else {
                observe(sys, ts, y0, &[]);
            }
        }
        samples.next();
    }
    let r = crate::with_native_isa_fma(
        (&mut *solver, sys, &mut samples, ys, dys, &mut observe),
        #[inline(always)]
        |(so, sys, sa, ys, dys, ob)| {
            sampled_loop::<false, DERIV, _, _, _>(so, sys, t_end, sa, ys, dys, ob)
        },
        #[inline(always)]
        |(so, sys, sa, ys, dys, ob)| {
            sampled_loop::<true, DERIV, _, _, _>(so, sys, t_end, sa, ys, dys, ob)
        },
    );
    solver.return_scratch(buf);
    r?;
    Ok(solver.stats())
}

/// The step-and-sample loop of [`sampled`], with FMA contraction or not.
#[inline(always)]
fn sampled_loop<const FMA: bool, const DERIV: bool, S, I, F>(
    solver: &mut Dp54,
    sys: &mut S,
    t_end: f64,
    samples: &mut std::iter::Peekable<I>,
    ys: &mut [f64],
    dys: &mut [f64],
    observe: &mut F,
) -> Result<()>
where
    S: OdeSystem + ?Sized,
    I: Iterator<Item = f64>,
    F: FnMut(&mut S, f64, &[f64], &[f64]),
{
    while solver.t() < t_end {
        solver.step_impl::<FMA, S>(sys)?;
        let t_new = solver.t();
        while let Some(&ts) = samples.peek() {
            if ts > t_new {
                break;
            }
            solver.dense_impl(FMA, ts, ys);
            if DERIV {
                eval(sys, FMA, ts, ys, dys);
                observe(sys, ts, ys, dys);
            } else {
                observe(sys, ts, ys, &[]);
            }
            samples.next();
        }
    }
    Ok(())
}

impl Dp54 {
    fn yt_scratch_for_samples(&mut self) -> Vec<f64> {
        let mut v = std::mem::take(&mut self.sample_buf);
        v.resize(2 * self.n, 0.0);
        v
    }
    fn return_scratch(&mut self, v: Vec<f64>) {
        self.sample_buf = v;
    }
}
