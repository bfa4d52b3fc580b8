//! Unit tests of BDF: accuracy, orders, stiffness, LU, options.

#![allow(clippy::needless_range_loop)]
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
