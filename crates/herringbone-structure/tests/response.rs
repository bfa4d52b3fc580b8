//! Modal superposition against closed-form single-DOF responses.

#![allow(clippy::needless_range_loop)]

use herringbone_structure::response::{fourier_amplitude, ModalBasis, Propagator};
use std::f64::consts::PI;

fn sdof(omega: f64, zeta: f64) -> ModalBasis {
    ModalBasis {
        omega: vec![omega],
        zeta: vec![zeta],
        inputs: vec![vec![1.0]],
        outputs: vec![vec![1.0]],
        residual: Vec::new(),
    }
}

/// Step force F₀ from rest: u = F₀/k [1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)]
/// (Chopra, *Dynamics of Structures*, eq. 4.3.4); the piecewise-linear exact
/// integrator reproduces it to round-off for any step.
#[test]
fn single_mode_step_response_is_exact() {
    let (om, ze, f0) = (2.0 * PI * 50.0, 0.05, 3.0);
    let dt = 1.3e-3; // deliberately coarse: 15 steps per period
    let n = 400;
    let b = sdof(om, ze);
    let r = b.time_response(&[vec![f0; n]], dt);
    let wd = om * (1.0 - ze * ze).sqrt();
    let k = om * om;
    for j in 0..n {
        let t = j as f64 * dt;
        let e = (-ze * om * t).exp();
        let u =
            f0 / k * (1.0 - e * ((wd * t).cos() + ze / (1.0 - ze * ze).sqrt() * (wd * t).sin()));
        let v = f0 / k * e * (om / (1.0 - ze * ze).sqrt()) * (wd * t).sin();
        assert!(
            (r.u[0][j] - u).abs() < 1e-12 * f0 / k,
            "u at {t}: {} vs {u}",
            r.u[0][j]
        );
        assert!((r.v[0][j] - v).abs() < 1e-10 * f0 / k * om, "v at {t}");
        let a = f0 - 2.0 * ze * om * v - k * u;
        assert!((r.a[0][j] - a).abs() < 1e-9 * f0);
    }
}

/// Undamped rigid mode (ω = 0): q = F t²/2 exactly.
#[test]
fn rigid_mode_uniform_acceleration() {
    let p = Propagator::new(0.0, 0.0, 0.01);
    let mut z = [0.0, 0.0];
    for _ in 0..100 {
        z = p.step(z, 2.0, 2.0);
    }
    assert!((z[0] - 1.0).abs() < 1e-12, "{}", z[0]); // 2 · 1² / 2
    assert!((z[1] - 2.0).abs() < 1e-12);
}

/// A sinusoidal force: after the transient decays, the time response, its
/// spectrum and the steady-state harmonic solution agree with the closed form
/// |u| = F/k / √((1−r²)² + (2ζr)²).
#[test]
fn harmonic_steady_state_matches_time_domain_and_closed_form() {
    let (om, ze, f0) = (2.0 * PI * 80.0, 0.04, 1.0);
    let fexc = 100.0;
    let dt = 1.0 / (fexc * 40.0);
    let n = 40 * 400; // 4 s; transient e^{-ζωt} ≈ 1e-35
    let force: Vec<f64> = (0..n)
        .map(|j| f0 * (2.0 * PI * fexc * j as f64 * dt).sin())
        .collect();
    let b = sdof(om, ze);
    let r = b.time_response(std::slice::from_ref(&force), dt);
    let rr = 2.0 * PI * fexc / om;
    let exact = f0 / (om * om) / ((1.0 - rr * rr).powi(2) + (2.0 * ze * rr).powi(2)).sqrt();
    // last 2 s: a whole number of periods
    let tail = &r.u[0][n / 2..];
    let amp_t = tail.iter().fold(0.0f64, |a, &x| a.max(x.abs()));
    // sampled peak: 40 samples per period, cos(π/40) worst case
    assert!(
        (amp_t / exact - 1.0).abs() < 3.1e-3,
        "time {amp_t} vs {exact}"
    );
    let fh = fourier_amplitude(&force[n / 2..], dt, 2.0 * PI * fexc);
    let h = b.harmonic(&[fh], 2.0 * PI * fexc);
    let amp_h = (h[0].0 * h[0].0 + h[0].1 * h[0].1).sqrt();
    assert!(
        (amp_h / exact - 1.0).abs() < 1e-9,
        "harmonic {amp_h} vs {exact}"
    );
    // The integrator is exact for the piecewise-linear interpolant of the samples;
    // at Ω the interpolant of a sampled sine has amplitude sinc²(Ωh/2).
    let x = 2.0 * PI * fexc * dt / 2.0;
    let interp = (x.sin() / x).powi(2);
    let sp = herringbone_analysis::spectrum(tail, 1.0 / dt).unwrap();
    let (fr, am) = (sp.frequency_hz, sp.amplitude);
    let kmax = (1..am.len())
        .max_by(|&a, &b| am[a].total_cmp(&am[b]))
        .unwrap();
    assert!((fr[kmax] - fexc).abs() < 1e-9);
    // Hann window, tone on a bin: amplitude exact to leakage of the transient (none)
    assert!(
        (am[kmax] / (exact * interp) - 1.0).abs() < 1e-6,
        "spectrum {} vs {}",
        am[kmax],
        exact * interp
    );
}

/// A bearing force is a large mean plus a small mesh-frequency ripple, and the
/// response window need not hold a whole number of mesh periods. The harmonic
/// amplitude must not pick up the mean: 100 N + 1 N sin over 19.2 periods.
/// Hann leakage of the mean at 19.2 bins is ≈ 2·100/(π·19.2·(19.2²−1)) ≈ 0.9 % of
/// the 1 N ripple, hence 2 %; a plain rectangular DFT leaks ≈ 100 % here.
#[test]
fn fourier_amplitude_ignores_the_mean_off_whole_periods() {
    let (f, dt) = (48.0, 5e-5);
    let n = 8000; // 0.4 s = 19.2 periods
    let x: Vec<f64> = (0..n)
        .map(|j| 100.0 + (2.0 * PI * f * j as f64 * dt + 0.3).sin())
        .collect();
    let (r, i) = fourier_amplitude(&x, dt, 2.0 * PI * f);
    let a = (r * r + i * i).sqrt();
    assert!((a - 1.0).abs() < 0.02, "amplitude {a}");
}
