//! Switching location shared by RK4 and DP54.
//!
//! With switching location on, a step that would straddle a kink of the
//! right-hand side is cut there instead: time events ([`OdeSystem::next_time_event`])
//! clamp the step, and a sign change of a switching function
//! ([`OdeSystem::switching`]) between the ends of an accepted step is located on
//! the step's interpolant (cubic Hermite for RK4, the dense output for DP54) by
//! the Illinois variant of regula falsi (Dowell & Jarratt 1971), and the step is
//! redone up to the located instant.

#![allow(clippy::needless_range_loop)]

use crate::OdeSystem;

/// Buffers of switching location (sized at the start of a run, reused after).
#[derive(Debug, Clone, Default)]
pub(super) struct EventWork {
    /// Switching functions at the start and end of the step, and a trial point.
    pub(super) g_a: Vec<f64>,
    pub(super) g_b: Vec<f64>,
    pub(super) g_t: Vec<f64>,
    /// State at the step start, f at the step end, an interpolated state.
    pub(super) y_a: Vec<f64>,
    pub(super) f_b: Vec<f64>,
    pub(super) y_t: Vec<f64>,
}

impl EventWork {
    pub(super) fn size(&mut self, n: usize, ng: usize) {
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
pub(super) const MAX_SPLITS: u32 = 16;

/// Width of the bracket a located switching instant is narrowed to: 1e-12
/// relative to the time (and at least to the step), about 4500 ulp — far below
/// any step, far above rounding.
pub(super) fn event_tolerance(t: f64, h: f64) -> f64 {
    1e-12 * t.abs().max(h.abs())
}

/// Whether g is on the positive side (zero counts as non-positive, so a root
/// exactly at a step end is crossed once, not twice).
#[inline(always)]
pub(super) fn side(g: f64) -> bool {
    g > 0.0
}

/// The earliest sign change of the switching functions between `g_a` (at `a`) and
/// `g_b` (at `b`), located on the interpolant `interp(t, y)` by the Illinois
/// variant of regula falsi (Dowell & Jarratt 1971) to [`event_tolerance`].
/// Returns the right end of the final bracket: a point already on the far side,
/// so the step that lands there has crossed and the next one does not see the
/// crossing again. `None` if no function changes sign.
#[allow(clippy::too_many_arguments)]
pub(super) fn locate_first<S: OdeSystem + ?Sized>(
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
pub(super) fn hermite(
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
