//! A catalogue of test problems with analytic solutions, run against every
//! explicit method (in the manner of diffsol's test problems): convergence order,
//! energy conservation, tolerance proportionality, dense output, and failures.

use herringbone_ode::bdf::{Bdf, BdfOptions};
use herringbone_ode::rk::{dp54_sampled, Dp54, Dp54Options, Rk4};
use herringbone_ode::{Integrator, OdeSystem, SampleGrid};

/// y' = cos(t) y, y(0) = 1: y = exp(sin t). Smooth, non-autonomous, nonlinear in t.
struct ExpSin;
impl OdeSystem for ExpSin {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = t.cos() * y[0];
    }
}

/// Undamped oscillator x'' + ω² x = 0, x(0) = 1, v(0) = 0: x = cos ωt,
/// energy E = (v² + ω² x²)/2 conserved.
struct Oscillator {
    w: f64,
}
impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = -self.w * self.w * y[0];
    }
}

/// A 2-body Kepler orbit with eccentricity 0.5 (HNW I, II.10 problem set): the
/// exact solution after one period returns to the start.
struct Kepler;
impl OdeSystem for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        let r3 = (y[0] * y[0] + y[1] * y[1]).powf(1.5);
        d[0] = y[2];
        d[1] = y[3];
        d[2] = -y[0] / r3;
        d[3] = -y[1] / r3;
    }
}

/// y' = y², y(0) = 1: y = 1/(1 − t) blows up at t = 1.
struct BlowUp;
impl OdeSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[0] * y[0];
    }
}

fn rk4_final<S: OdeSystem>(sys: &mut S, y0: &[f64], t_end: f64, n: u64) -> Vec<f64> {
    let mut y = y0.to_vec();
    let mut m = Rk4::new(y.len());
    m.integrate(sys, 0.0, t_end / n as f64, n, &mut y, |_, _, _, _, _| {})
        .unwrap();
    y
}

/// DP54 run with a forced fixed step h (no rejections: rtol huge, max_step = h),
/// so the global error shows the order of the 5th-order propagated solution.
fn dp54_fixed_final<S: OdeSystem>(sys: &mut S, y0: &[f64], t_end: f64, n: u64) -> Vec<f64> {
    let h = t_end / n as f64;
    let opts = Dp54Options {
        rtol: 1e12,
        atol: vec![1e12],
        max_step: h,
        first_step: Some(h),
        max_steps: 10 * n,
        locate_switching: false,
    };
    let mut s = Dp54::new(y0.len(), opts).unwrap();
    s.init(sys, 0.0, y0, t_end).unwrap();
    while s.t() < t_end {
        s.step(sys).unwrap();
    }
    assert_eq!(s.stats().rejected, 0);
    s.y().to_vec()
}

fn observed_order(errs: &[f64]) -> Vec<f64> {
    errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn rk4_converges_at_order_4() {
    let exact = 2f64.sin().exp();
    let errs: Vec<f64> = [20u64, 40, 80, 160]
        .iter()
        .map(|&n| (rk4_final(&mut ExpSin, &[1.0], 2.0, n)[0] - exact).abs())
        .collect();
    // Asymptotic order 4: log2 of the error ratio on halving h; 3.8–4.2 allows the
    // pre-asymptotic range of the coarsest grid.
    for p in observed_order(&errs) {
        assert!(
            (3.8..4.2).contains(&p),
            "orders {:?}",
            observed_order(&errs)
        );
    }
}

#[test]
fn dp54_converges_at_order_5() {
    let exact = 2f64.sin().exp();
    let errs: Vec<f64> = [10u64, 20, 40, 80]
        .iter()
        .map(|&n| (dp54_fixed_final(&mut ExpSin, &[1.0], 2.0, n)[0] - exact).abs())
        .collect();
    // Order 5 of the propagated (local-extrapolation) solution; 4.7–5.5 for the
    // pre-asymptotic coarse grids (errors stay well above rounding, ~1e-12 at n=80).
    for p in observed_order(&errs) {
        assert!(
            (4.7..5.5).contains(&p),
            "orders {:?} errs {:?}",
            observed_order(&errs),
            errs
        );
    }
}

#[test]
fn dense_output_is_fourth_order_inside_steps() {
    // Interpolant error inside a step is O(h^5) locally -> O(h^4) globally at most;
    // check it against the exact solution at mid-step points for two step sizes.
    let mut errs = Vec::new();
    for n in [20u64, 40] {
        let h = 2.0 / n as f64;
        let opts = Dp54Options {
            rtol: 1e12,
            atol: vec![1e12],
            max_step: h,
            first_step: Some(h),
            max_steps: 10 * n,
            locate_switching: false,
        };
        let mut s = Dp54::new(1, opts).unwrap();
        let samples: Vec<f64> = (0..n).map(|k| (k as f64 + 0.37) * h).collect();
        let mut worst = 0.0f64;
        dp54_sampled(&mut s, &mut ExpSin, 0.0, &[1.0], 2.0, samples, |_, t, y| {
            worst = worst.max((y[0] - t.sin().exp()).abs());
        })
        .unwrap();
        errs.push(worst);
    }
    let p = (errs[0] / errs[1]).log2();
    assert!(p > 3.7, "dense-output order {p}, errors {errs:?}");
}

#[test]
fn undamped_oscillator_conserves_energy() {
    let w = 2.0 * std::f64::consts::PI * 50.0;
    let t_end = 1.0; // 50 periods
    let energy = |y: &[f64]| 0.5 * (y[1] * y[1] + w * w * y[0] * y[0]);
    let e0 = energy(&[1.0, 0.0]);
    // RK4 with 100 steps per period: energy drift per step ~ (ωh)^6/144, so over
    // 5000 steps the relative drift is ~ 5000 (2π/100)^6/144 ≈ 2e-6; allow 1e-5.
    let y = rk4_final(&mut Oscillator { w }, &[1.0, 0.0], t_end, 5000);
    assert!(
        ((energy(&y) - e0) / e0).abs() < 1e-5,
        "RK4 drift {}",
        (energy(&y) - e0) / e0
    );
    assert!((y[0] - (w * t_end).cos()).abs() < 1e-3);
    // DP54 at rtol 1e-9: energy held to ~1e-7 relative over 50 periods (the error
    // per step is kept at 1e-9 relative and accumulates about linearly).
    let mut s = Dp54::new(
        2,
        Dp54Options {
            rtol: 1e-9,
            atol: vec![1e-12],
            ..Default::default()
        },
    )
    .unwrap();
    let mut worst = 0.0f64;
    let samples: Vec<f64> = (0..=1000).map(|k| k as f64 * 1e-3).collect();
    dp54_sampled(
        &mut s,
        &mut Oscillator { w },
        0.0,
        &[1.0, 0.0],
        t_end,
        samples,
        |_, _, y| {
            worst = worst.max(((energy(y) - e0) / e0).abs());
        },
    )
    .unwrap();
    assert!(worst < 1e-6, "DP54 energy error {worst}");
}

#[test]
fn dp54_error_scales_with_tolerance_and_kepler_orbit_closes() {
    // Eccentricity 0.5: x0 = 1-e, vy0 = sqrt((1+e)/(1-e)), period 2π.
    let e: f64 = 0.5;
    let y0 = [1.0 - e, 0.0, 0.0, ((1.0 + e) / (1.0 - e)).sqrt()];
    let t_end = 2.0 * std::f64::consts::PI;
    let mut errs = Vec::new();
    for rtol in [1e-6, 1e-9] {
        let mut s = Dp54::new(
            4,
            Dp54Options {
                rtol,
                atol: vec![rtol * 1e-3],
                ..Default::default()
            },
        )
        .unwrap();
        s.init(&mut Kepler, 0.0, &y0, t_end).unwrap();
        while s.t() < t_end {
            s.step(&mut Kepler).unwrap();
        }
        let err = s
            .y()
            .iter()
            .zip(&y0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        errs.push(err);
    }
    // Tolerance proportionality: 1000× tighter tolerance gives a much smaller error
    // (for order 5 control, error ∝ tol roughly; demand at least 100×).
    assert!(
        errs[0] < 1e-3 && errs[1] < errs[0] / 100.0,
        "errors {errs:?}"
    );
}

#[test]
fn dp54_reports_step_size_underflow_with_time_and_state() {
    let mut s = Dp54::new(
        1,
        Dp54Options {
            rtol: 1e-6,
            atol: vec![1e-9],
            ..Default::default()
        },
    )
    .unwrap();
    let r = dp54_sampled(
        &mut s,
        &mut BlowUp,
        0.0,
        &[1.0],
        2.0,
        std::iter::empty(),
        |_, _, _| {},
    );
    let e = r.unwrap_err();
    match &e {
        herringbone_core::Error::Solver { time, reason, .. } => {
            // The singularity is at t = 1; the numerical solution passes it by a hair.
            assert!(*time > 0.9 && *time < 1.001, "failed at {time}");
            assert!(reason.contains("step size"), "{reason}");
        }
        other => panic!("expected a solver error, got {other:?}"),
    }
}

#[test]
fn rk4_reports_non_finite_state() {
    // Explicit RK4 on a stiff decay with h λ = -100 (stability limit ≈ -2.79) blows up.
    struct Stiff;
    impl OdeSystem for Stiff {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = -1e4 * y[0];
        }
    }
    let mut y = [1.0];
    let r = Rk4::new(1).integrate(&mut Stiff, 0.0, 1e-2, 10_000, &mut y, |_, _, _, _, _| {});
    assert!(matches!(r, Err(herringbone_core::Error::Solver { .. })));
}

#[test]
fn rk4_observer_sees_stage_one_derivative() {
    let mut seen = Vec::new();
    let mut y = [1.0, 0.0];
    Rk4::new(2)
        .integrate(
            &mut Oscillator { w: 1.0 },
            0.0,
            0.1,
            3,
            &mut y,
            |_, k, t, y, d| {
                seen.push((k, t, y[0], d[1]));
            },
        )
        .unwrap();
    assert_eq!(seen.len(), 3);
    for &(_, _, x, a) in &seen {
        assert_eq!(a, -x); // f(t, y) at the step start: x'' = -x
    }
    assert_eq!(seen[2].1, 0.2);
}

#[test]
fn bad_tolerance_vector_is_an_input_error() {
    let e = Dp54::new(
        3,
        Dp54Options {
            atol: vec![1.0, 2.0],
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.is_input() && e.to_string().contains("atol"));
    let e = Dp54::new(
        3,
        Dp54Options {
            rtol: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("rtol"));
}

// ---------------------------------------------------------------------------
// Switching location

/// A mass between two springs with a gap: x'' = −ω² f(x) with the dead zone
/// f(x) = x − s (x > s), 0 (|x| ≤ s), x + s (x < −s) — the backlash law of the
/// gear models, piecewise linear. The right-hand side is continuous but kinks at
/// |x| = s, so v' = −ω² f(x(t)) has a slope jump there and a step across the
/// switching instant commits an O(h²) error in v (the stage quadrature of a
/// kinked integrand). Switching functions x − s and x + s.
struct GapOscillator {
    w: f64,
    gap: f64,
}

impl GapOscillator {
    const V0: f64 = 1.0;

    /// Exact state at t from x(0) = 0, x'(0) = V0: free flights across the gap
    /// at ±V0 (2s/V0), and contact half-waves u = x ∓ s = (v/ω) sin ωτ lasting
    /// π/ω that send the mass back at −v. Period T = 4s/V0 + 2π/ω.
    fn exact(&self, t: f64) -> [f64; 2] {
        let tc = std::f64::consts::PI / self.w;
        let (mut x, mut v, mut left) = (0.0, Self::V0, t);
        loop {
            let wall = self.gap * v.signum();
            let tf = (wall - x) / v;
            if left <= tf {
                return [x + v * left, v];
            }
            left -= tf;
            if left <= tc {
                let (sn, cs) = (self.w * left).sin_cos();
                return [wall + v / self.w * sn, v * cs];
            }
            left -= tc;
            x = wall;
            v = -v;
        }
    }

    fn period(&self) -> f64 {
        4.0 * self.gap / Self::V0 + 2.0 * std::f64::consts::PI / self.w
    }
}

impl OdeSystem for GapOscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        let x = y[0];
        let f = if x > self.gap {
            x - self.gap
        } else if x < -self.gap {
            x + self.gap
        } else {
            0.0
        };
        d[1] = -self.w * self.w * f;
    }
    fn switching_count(&self) -> usize {
        2
    }
    fn switching(&self, _t: f64, y: &[f64], g: &mut [f64]) -> usize {
        g[0] = y[0] - self.gap;
        g[1] = y[0] + self.gap;
        2
    }
}

const GAP: GapOscillator = GapOscillator { w: 10.0, gap: 0.5 };
/// Covers 1.4 periods (T = 2 + 0.2π = 2.63 s; switching instants at 0.5,
/// 0.81, 1.81, 2.13, 3.13 s), ending in contact, off the grids below.
const GAP_T_END: f64 = 3.3;

fn rk4_gap(n: u64, locate: bool) -> (f64, u64) {
    let mut sys = GAP;
    let mut y = vec![0.0, GapOscillator::V0];
    let mut m = Rk4::new(2);
    m.set_locate_switching(locate);
    let st = m
        .integrate(
            &mut sys,
            0.0,
            GAP_T_END / n as f64,
            n,
            &mut y,
            |_, _, _, _, _| {},
        )
        .unwrap();
    let ex = GAP.exact(GAP_T_END);
    ((y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()), st.events)
}

fn dp54_fixed_gap(n: u64, locate: bool) -> (f64, u64) {
    let h = GAP_T_END / n as f64;
    let mut sys = GAP;
    let mut s = Dp54::new(
        2,
        Dp54Options {
            rtol: 1e12,
            atol: vec![1e12],
            max_step: h,
            first_step: Some(h),
            max_steps: 100 * n,
            locate_switching: locate,
        },
    )
    .unwrap();
    s.init(&mut sys, 0.0, &[0.0, GapOscillator::V0], GAP_T_END)
        .unwrap();
    while s.t() < GAP_T_END {
        s.step(&mut sys).unwrap();
    }
    let ex = GAP.exact(GAP_T_END);
    let y = s.y();
    (
        (y[0] - ex[0]).abs().max((y[1] - ex[1]).abs()),
        s.stats().events,
    )
}

/// Least-squares slope of log(error) against log(n): the observed order.
fn fitted_order(ns: &[u64], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let (mx, my) = (
        xs.iter().sum::<f64>() / xs.len() as f64,
        ys.iter().sum::<f64>() / ys.len() as f64,
    );
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    -sxy / sxx
}

#[test]
fn gap_oscillator_closed_form_is_periodic_and_continuous() {
    let o = GAP;
    let t = o.period();
    for s in [0.1, 0.7, 1.3] {
        let (a, b) = (o.exact(s), o.exact(s + t));
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    }
    // Continuous through the end of the first contact (t = 0.5 + π/ω).
    let te = 0.5 + std::f64::consts::PI / o.w;
    let (a, b) = (o.exact(te - 1e-9), o.exact(te + 1e-9));
    assert!((a[0] - b[0]).abs() < 1e-8 && (a[1] - b[1]).abs() < 1e-7);
}

#[test]
fn rk4_recovers_order_4_across_backlash_with_switching_location() {
    let ns = [200u64, 400, 800, 1600];
    let (on, off): (Vec<_>, Vec<_>) = ns
        .iter()
        .map(|&n| (rk4_gap(n, true), rk4_gap(n, false)))
        .unzip();
    let e_on: Vec<f64> = on.iter().map(|r| r.0).collect();
    let e_off: Vec<f64> = off.iter().map(|r| r.0).collect();
    let (p_on, p_off) = (fitted_order(&ns, &e_on), fitted_order(&ns, &e_off));
    // Located: every step within one linear piece, RK4's order 4 (3.6 for the
    // pre-asymptotic coarse end of the fit). Stepped across: each of the five
    // crossings leaves an O(h²) error, order ≈ 2 (2.6: margin for the scatter of
    // where the crossings fall inside their steps).
    assert!(p_on > 3.6, "located: order {p_on}, errors {e_on:?}");
    assert!(
        p_off < 2.6,
        "stepped across: order {p_off}, errors {e_off:?}"
    );
    assert!(on.iter().all(|r| r.1 >= 5), "{on:?}");
    assert!(e_on[3] < 1e-3 * e_off[3], "{e_on:?} vs {e_off:?}");
}

#[test]
fn dp54_recovers_order_5_across_backlash_with_switching_location() {
    let ns = [100u64, 200, 400, 800];
    let (on, off): (Vec<_>, Vec<_>) = ns
        .iter()
        .map(|&n| (dp54_fixed_gap(n, true), dp54_fixed_gap(n, false)))
        .unzip();
    let e_on: Vec<f64> = on.iter().map(|r| r.0).collect();
    let e_off: Vec<f64> = off.iter().map(|r| r.0).collect();
    let (p_on, p_off) = (fitted_order(&ns, &e_on), fitted_order(&ns, &e_off));
    // Located: order 5 of the propagated solution (4.5 for the coarse end);
    // stepped across: ≈ 2, as RK4.
    assert!(p_on > 4.5, "located: order {p_on}, errors {e_on:?}");
    assert!(
        p_off < 2.6,
        "stepped across: order {p_off}, errors {e_off:?}"
    );
    assert!(on.iter().all(|r| r.1 >= 5), "{on:?}");
}

/// y' = max(0, t − t_s): a kink in time at t_s, announced as a time event.
/// y(t) = (t − t_s)²/2 after it — a polynomial both RK4 and DP54 integrate
/// exactly on steps that do not straddle t_s.
struct Ramp {
    ts: f64,
}
impl OdeSystem for Ramp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _y: &[f64], d: &mut [f64]) {
        d[0] = (t - self.ts).max(0.0);
    }
    fn next_time_event(&self, t: f64) -> f64 {
        if t < self.ts {
            self.ts
        } else {
            f64::INFINITY
        }
    }
}

#[test]
fn steps_land_on_time_events() {
    let ts = 0.3141592653589793;
    let exact = (1.0 - ts) * (1.0 - ts) / 2.0;
    for locate in [true, false] {
        let mut y = vec![0.0];
        let mut m = Rk4::new(1);
        m.set_locate_switching(locate);
        let st = m
            .integrate(&mut Ramp { ts }, 0.0, 0.1, 10, &mut y, |_, _, _, _, _| {})
            .unwrap();
        let e_rk4 = (y[0] - exact).abs();
        let mut s = Dp54::new(
            1,
            Dp54Options {
                rtol: 1e12,
                atol: vec![1e12],
                max_step: 0.1,
                first_step: Some(0.1),
                locate_switching: locate,
                ..Default::default()
            },
        )
        .unwrap();
        s.init(&mut Ramp { ts }, 0.0, &[0.0], 1.0).unwrap();
        while s.t() < 1.0 {
            s.step(&mut Ramp { ts }).unwrap();
        }
        let e_dp = (s.y()[0] - exact).abs();
        if locate {
            // Exact up to rounding (a few ulp of 0.24).
            assert!(e_rk4 < 1e-15 && e_dp < 1e-15, "{e_rk4} {e_dp}");
            assert_eq!(st.events, 1);
            assert_eq!(s.stats().events, 1);
        } else {
            // The straddling step errs by O(h³) ~ 1e-4 here.
            assert!(e_rk4 > 1e-7 && e_dp > 1e-7, "{e_rk4} {e_dp}");
        }
    }
}

/// Every method through the one driver: the samples are the grid's (times
/// j T/m after the skipped periods, in order, once each), the state is the
/// solution to the method's accuracy and the derivative is f at the state.
fn check_grid_driver<I: Integrator>(integrator: &mut I, tol: f64) -> herringbone_ode::Work {
    let w = 2.0;
    let grid = SampleGrid {
        period: std::f64::consts::PI,
        per_period: 8,
        skip_periods: 1,
        periods: 3,
    };
    let mut seen = Vec::new();
    let work = integrator
        .run_sampled(
            &mut Oscillator { w },
            &[1.0, 0.0],
            &grid,
            |sys, j, t, y, d| {
                let mut f = [0.0; 2];
                sys.rhs(t, y, &mut f);
                assert_eq!(d, &f[..], "derivative at sample {j}");
                seen.push((j, t, y[0]));
            },
        )
        .unwrap();
    assert_eq!(seen.len() as u64, grid.len());
    for (i, &(j, t, x)) in seen.iter().enumerate() {
        assert_eq!(j, i);
        // RK4's samples are its step starts, k (T/p): t_j to rounding.
        let tj = (8 + i) as f64 * (std::f64::consts::PI / 8.0);
        if integrator.name() == "rk4" {
            assert!((t - tj).abs() <= 4.0 * f64::EPSILON * tj, "{t} vs {tj}");
        } else {
            assert_eq!(t, tj);
        }
        assert!(
            (x - (w * t).cos()).abs() < tol,
            "{}: sample {j}: {x}",
            integrator.name()
        );
    }
    work
}

#[test]
fn one_driver_samples_the_grid_with_every_method() {
    let work = check_grid_driver(&mut Rk4::new(2).with_steps_per_period(800), 1e-8);
    assert_eq!(
        (work.steps, work.rejected, work.rhs_evaluations),
        (3200, 0, 12800)
    );
    let mut dp = Dp54::new(
        2,
        Dp54Options {
            rtol: 1e-10,
            atol: vec![1e-12],
            ..Default::default()
        },
    )
    .unwrap();
    let work = check_grid_driver(&mut dp, 1e-8);
    assert_eq!(work.steps, dp.stats().attempted());
    let mut opts = BdfOptions::default();
    opts.step.rtol = 1e-9;
    opts.step.atol = vec![1e-12];
    let mut bdf = Bdf::new(2, opts).unwrap();
    let work = check_grid_driver(&mut bdf, 1e-5);
    let st = bdf.stats();
    assert_eq!(work.rhs_evaluations, st.rhs_evaluations);
    assert_eq!(work.rejected, st.error_rejections + st.newton_failures);
    // RK4's step count must be a multiple of the samples per period.
    let e = Rk4::new(2)
        .with_steps_per_period(12)
        .run_sampled(
            &mut Oscillator { w: 1.0 },
            &[1.0, 0.0],
            &SampleGrid {
                period: 1.0,
                per_period: 8,
                skip_periods: 0,
                periods: 1,
            },
            |_, _, _, _, _| {},
        )
        .unwrap_err();
    assert!(e.is_input() && e.to_string().contains("multiple"), "{e}");
}
