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
/// `a * b + c` into an FMA, so only the instruction encoding changes (for the
/// fused variant see [`with_native_isa_fma`]).
#[inline(always)]
pub fn with_native_isa<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if has_v3() {
            // SAFETY: the CPU has just been checked for every feature `x86_64_v3`
            // is compiled with.
            return unsafe { x86_64_v3(f) };
        }
    }
    f()
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn has_v3() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// As [`with_native_isa`], running `fused(state)` in the copy compiled with FMA
/// and `plain(state)` otherwise (typically the same loop instantiated with a
/// `const FMA: bool` of `true` and `false`, so that the flag is a compile-time
/// constant in each copy; a plain `bool` argument was not folded by LLVM). The
/// integrators' fused copy evaluates `a * b + c` as one fused multiply-add
/// ([`mul_add_if`]) and calls [`OdeSystem::rhs_fma`], as gcc's default
/// contraction (`-ffp-contract=fast`) does in the reference C. The portable
/// copy never reaches `f64::mul_add` (a slow library call
/// without FMA hardware). Results are therefore bit-reproducible per
/// instruction set only: with and without FMA they differ in the last bits
/// (rounding once instead of twice), well inside any integration tolerance.
#[inline(always)]
pub fn with_native_isa_fma<T, R>(
    state: T,
    plain: impl FnOnce(T) -> R,
    fused: impl FnOnce(T) -> R,
) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        if has_v3() {
            // SAFETY: as in `with_native_isa`.
            return unsafe {
                x86_64_v3(
                    #[inline(always)]
                    move || fused(state),
                )
            };
        }
    }
    let _ = &fused;
    plain(state)
}

/// `a * b + c`, fused (one rounding) if `fma`, else two roundings. Only pass
/// `true` from code running under [`with_native_isa_fma`]'s `true` branch (or
/// otherwise known to run on FMA hardware).
#[inline(always)]
pub fn mul_add_if(fma: bool, a: f64, b: f64, c: f64) -> f64 {
    if fma {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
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

    /// [`OdeSystem::rhs`] for callers compiled with FMA (the integrators' copy
    /// under [`with_native_isa_fma`]): an implementation may evaluate its
    /// products and sums with `f64::mul_add` here. The default is
    /// [`OdeSystem::rhs`]. Only ever called on FMA hardware.
    #[inline(always)]
    fn rhs_fma(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.rhs(t, y, dydt)
    }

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
