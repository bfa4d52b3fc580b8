//! The two instruction-set copies of the explicit integrators: the loops of
//! `dp54_sampled`/`Rk4::integrate` run, on a CPU with AVX2 and FMA, in a copy
//! that contracts `a * b + c` to fused multiply-adds and calls
//! `OdeSystem::rhs_fma`; `Dp54::step` and `Rk4::step` always run the portable
//! copy (separate roundings, `OdeSystem::rhs`). Both must solve the same
//! problem to within the integration tolerance, and the FMA right-hand side
//! must only be called where FMA hardware exists.

use herringbone_ode::rk::{dp54_sampled_with_derivative, Dp54, Dp54Options, Rk4};
use herringbone_ode::OdeSystem;

/// The Kepler orbit with eccentricity 0.5 (as in catalogue.rs), counting which
/// right-hand side is called. Its `rhs_fma` evaluates the same formula with
/// `mul_add` where a product is summed.
#[derive(Default)]
struct Kepler {
    plain: u64,
    fused: u64,
}
impl OdeSystem for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        self.plain += 1;
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = -y[0] / r3;
        d[3] = -y[1] / r3;
    }
    fn rhs_fma(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        self.fused += 1;
        let r3 = y[0].mul_add(y[0], y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = -y[0] / r3;
        d[3] = -y[1] / r3;
    }
}

fn fma_hardware() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

fn opts(rtol: f64) -> Dp54Options {
    Dp54Options {
        rtol,
        atol: vec![rtol * 1e-3],
        ..Default::default()
    }
}

#[test]
fn dp54_portable_and_fused_copies_agree_to_the_tolerance() {
    let e: f64 = 0.5;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let t_end = 2.0 * std::f64::consts::PI;
    let rtol = 1e-9;

    // Portable: the public single step.
    let mut sys_p = Kepler::default();
    let mut s = Dp54::new(4, opts(rtol)).unwrap();
    s.init(&mut sys_p, 0.0, &y0, t_end).unwrap();
    while s.t() < t_end {
        s.step(&mut sys_p).unwrap();
    }
    let (y_p, steps_p) = (s.y().to_vec(), s.stats().accepted);
    assert_eq!(sys_p.fused, 0, "the portable copy called rhs_fma");

    // The sampled loop (the FMA copy on FMA hardware), with the derivative at
    // each sample from the loop.
    let mut sys_f = Kepler::default();
    let mut s = Dp54::new(4, opts(rtol)).unwrap();
    let mut max_dy_err = 0.0f64;
    let samples: Vec<f64> = (1..=100).map(|j| t_end * j as f64 / 100.0).collect();
    dp54_sampled_with_derivative(
        &mut s,
        &mut sys_f,
        0.0,
        &y0,
        t_end,
        samples,
        |_, _, y, dy| {
            // dy is f(t, y) of the sampled state: velocities equal y[2..4].
            max_dy_err = max_dy_err
                .max((dy[0] - y[2]).abs())
                .max((dy[1] - y[3]).abs());
        },
    )
    .unwrap();
    assert_eq!(max_dy_err, 0.0, "sample derivative is not f(t, y(t))");
    let (y_f, steps_f) = (s.y().to_vec(), s.stats().accepted);
    if fma_hardware() {
        assert!(sys_f.fused > 0, "the FMA copy did not call rhs_fma");
        // Every integrator call after init, plus the 100 samples, is fused;
        // init's two are portable.
        assert_eq!(sys_f.plain, 2);
    } else {
        assert_eq!(sys_f.fused, 0);
    }
    // Rounding differences (one rounding instead of two per product sum) move
    // the solution by far less than the tolerance; a wrong coefficient in one
    // copy would move it by orders of magnitude more (a first-order error).
    // The orbit closes to ~1e-7 at this tolerance; the copies differ by ~2e-14
    // on an x86-64-v3 machine (bound: 500× that), and do differ there (the FMA
    // copy does contract).
    let diff = y_p
        .iter()
        .zip(&y_f)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-11, "portable and fused copies differ by {diff:e}");
    if fma_hardware() {
        assert!(diff > 0.0, "the FMA copy gave the portable copy's bits");
    }
    // The step sequences are the same up to a decision flipped by rounding.
    assert!(
        steps_p.abs_diff(steps_f) <= 2,
        "{steps_p} vs {steps_f} steps"
    );
}

#[test]
fn rk4_portable_and_fused_copies_agree_to_rounding() {
    let e: f64 = 0.5;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let n = 20_000u64;
    let h = 2.0 * std::f64::consts::PI / n as f64;

    let mut sys_p = Kepler::default();
    let mut rk = Rk4::new(4);
    let mut y_p = y0;
    for k in 0..n {
        rk.step(&mut sys_p, k as f64 * h, h, &mut y_p);
    }
    assert_eq!(sys_p.fused, 0);

    let mut sys_f = Kepler::default();
    let mut y_f = y0;
    Rk4::new(4)
        .integrate(&mut sys_f, 0.0, h, n, &mut y_f, |_, _, _, _, _| {})
        .unwrap();
    if fma_hardware() {
        assert_eq!((sys_f.plain, sys_f.fused), (0, 4 * n));
    }
    // The same fixed steps: the copies differ by accumulated rounding only
    // (20 000 steps × a few ulp, amplified by the orbit's shear), far below
    // RK4's own global error here (~1e-8): ~5e-14 measured, bound 200× that.
    let diff = y_p
        .iter()
        .zip(&y_f)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-11, "portable and fused copies differ by {diff:e}");
    if fma_hardware() {
        assert!(diff > 0.0, "the FMA copy gave the portable copy's bits");
    }
}
