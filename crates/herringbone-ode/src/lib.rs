//! ODE integrators for herringbone's models.
//!
//! Every model implements [`OdeSystem`]; every method integrates any
//! [`OdeSystem`]. The explicit methods (`rk`) are written by hand because the
//! benchmark against hand-written C demands it; the implicit BDF (`bdf`) is for
//! stiff systems (stiff bearings, penalty contact).

pub mod bdf;
pub mod rk;

/// Run `f` compiled for the best instruction set this CPU offers.
///
/// The integrators' loops (and every right-hand side the compiler inlines into
/// them) are compiled twice: for the portable baseline and, on x86-64, with AVX2
/// and FMA (x86-64-v3), chosen at run time. The reference C is built with
/// `-march=native`; without this a Rust build for the default target runs SSE2
/// code with half the vector width, two-operand forms and a library call for every
/// `floor`. Results are bitwise the same either way: Rust never contracts
/// `a * b + c` into an FMA, so only the instruction encoding changes.
#[inline(always)]
pub fn with_native_isa<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has just been checked for every feature `x86_64_v3`
            // is compiled with.
            return unsafe { x86_64_v3(f) };
        }
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,popcnt")]
unsafe fn x86_64_v3<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// A first-order system dy/dt = f(t, y) of fixed dimension.
///
/// Implementations must not allocate in [`OdeSystem::rhs`]: it is the hot loop.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;

    /// Write f(t, y) into `dydt` (both of length [`OdeSystem::dim`]).
    fn rhs(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);

    /// Write the Jacobian ∂f/∂y at (t, y) into `jac`, row-major `dim × dim`
    /// (`jac[i * dim + j] = ∂f_i/∂y_j`), and return `true`; or return `false`
    /// (the default) to let implicit methods use finite differences.
    fn jacobian(&mut self, _t: f64, _y: &[f64], _jac: &mut [f64]) -> bool {
        false
    }

    /// Number of switching functions of [`OdeSystem::switching`] (0, the
    /// default: none).
    fn switching_count(&self) -> usize {
        0
    }

    /// Write the switching functions g_j(t, y), j < [`OdeSystem::switching_count`],
    /// into `g` and return how many were written. They are continuous functions
    /// whose sign changes are the state events where the right-hand side has a
    /// kink or a jump (a contact that closes or opens: g = Δ − b). With switching
    /// location on, the integrators land a step on every sign change instead of
    /// stepping across it. Default: none.
    fn switching(&self, _t: f64, _y: &[f64], _g: &mut [f64]) -> usize {
        0
    }

    /// The first instant strictly after `t` where the right-hand side is known to
    /// change form in time alone (an excitation pulse starting or ending), or ∞
    /// (the default: none). With switching location on, steps are clamped to
    /// land on these instants.
    fn next_time_event(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
}
