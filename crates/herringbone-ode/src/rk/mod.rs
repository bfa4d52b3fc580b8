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
//! allocates nothing. Both implement [`crate::Integrator`].
//!
//! The module is split as the methods are: `rk4` (the fixed-step method),
//! `dp54` (the adaptive pair, its tableau and dense output), `events` (switching
//! location shared by both: bracketing and the Illinois root finder) and
//! `sampled` (the drivers that integrate over an output grid, in the portable
//! and the FMA copy of the loop). Every public item is re-exported here.

// The stage loops index several arrays in lockstep, as the tableau reads; iterator
// chains would hide the formulas without being faster.
#![allow(clippy::needless_range_loop)]

use crate::{mul_add_if, OdeSystem};
use herringbone_core::{Error, Result};

mod dp54;
mod events;
mod rk4;
mod sampled;

pub use dp54::{Dp54, Dp54Options, Dp54Stats};
pub use rk4::{Rk4, Rk4Stats};
pub use sampled::{dp54_sampled, dp54_sampled_with_derivative};

/// f(t, y) through [`OdeSystem::rhs_fma`] in the FMA copy of a loop, else
/// [`OdeSystem::rhs`].
#[inline(always)]
pub(crate) fn eval<S: OdeSystem + ?Sized>(
    sys: &mut S,
    fma: bool,
    t: f64,
    y: &[f64],
    dydt: &mut [f64],
) {
    if fma {
        sys.rhs_fma(t, y, dydt)
    } else {
        sys.rhs(t, y, dydt)
    }
}

/// `out = y + h Σ_m a_m k_m`, summed left to right as the tableau reads (the
/// same rounding as the written-out formula). `out` is a noalias argument, so
/// the loop vectorises wherever this is inlined.
#[inline(always)]
pub(crate) fn lincomb<const M: usize>(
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

pub(crate) fn check_dims(sys: usize, ws: usize, y: usize) -> Result<()> {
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
pub(crate) fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}
