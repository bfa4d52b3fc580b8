//! The nondimensional form gives the dimensional answer.

use herringbone_dynamics::nondim::{scales, Nondim};
use herringbone_dynamics::sim::{run_rms, Atol, GearModel, Method, RunSettings};
use herringbone_dynamics::six::{Model6, SixOptions};
use herringbone_dynamics::twelve::Model12;

mod common;
use common::bench_params;

fn settings(method: Method) -> RunSettings {
    RunSettings {
        discard_cycles: 20,
        keep_cycles: 30,
        samples_per_period: 100,
        locate_switching: false,
        method,
    }
}

fn rk4() -> Method {
    Method::Rk4 {
        steps_per_period: 200,
    }
}

fn dp54(rtol: f64) -> Method {
    Method::Dp54 {
        rtol,
        atol: Atol::Scale(1e-12 * rtol / 1e-6),
    }
}

/// (RMS mesh, RMS axial, attempted steps) of the dimensional and nondimensional runs.
fn both<M: GearModel + Clone>(m: M, w: f64, l: f64, method: Method) -> [(f64, f64, u64); 2] {
    let s = settings(method);
    let a = run_rms(&mut m.clone(), &s).unwrap();
    let b = run_rms(&mut Nondim::new(m, w, l).unwrap(), &s).unwrap();
    [
        (
            a.rms_mesh_acceleration,
            a.rms_axial_acceleration,
            a.counters.steps,
        ),
        (
            b.rms_mesh_acceleration,
            b.rms_axial_acceleration,
            b.counters.steps,
        ),
    ]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

#[test]
fn scales_are_mesh_frequency_and_backlash() {
    let p = bench_params();
    let (w, l) = scales(&p).unwrap();
    // README: m_e = 10.49 kg, k̄ = 1.5e9 N/m → ω_n = √(k̄/m_e) ≈ 2π · 1902 Hz.
    assert!(
        (w / (2.0 * std::f64::consts::PI) - 1902.0).abs() < 5.0,
        "{w}"
    );
    assert_eq!(l, 1e-6);
    // Without backlash the length is the static mesh deflection F₀/k̄.
    let mut q = p.clone();
    q.half_backlash_m = 0.0;
    let (_, l0) = scales(&q).unwrap();
    let f0 = q.T_p / (q.R_p * q.beta_1_rad.cos());
    assert!((l0 - f0 / q.k_mean()).abs() < 1e-18);
    // The nondimensional static state is of order one (Δ̄ ≈ Δ₀/b = 2.82).
    let nd = Nondim::new(Model12::new(p).unwrap(), w, l).unwrap();
    let mut y = vec![0.0; 24];
    nd.initial_state(&mut y).unwrap();
    let big = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(big > 0.1 && big < 100.0, "{big}");
}

#[test]
fn nondimensional_12dof_equals_dimensional_rk4_and_dp54() {
    let p = bench_params();
    let (w, l) = scales(&p).unwrap();
    let m = Model12::new(p).unwrap();
    // RK4 with the same steps per mesh period is the same method on linearly
    // scaled variables: only rounding differs (the orbit is periodic, so it does
    // not grow). 1e-9 relative.
    let [a, b] = both(m.clone(), w, l, rk4());
    assert!(rel(a.0, b.0) < 1e-9 && rel(a.1, b.1) < 1e-9, "{a:?} {b:?}");
    dp54_agrees(m, w, l);
}

/// DP54: both forms against a tight dimensional reference (rtol 1e-10). The
/// step controller's accept/reject decisions at the kinks (impact pulse, contact
/// loss) flip on rounding, so the step sequences part and the two answers differ
/// by the integration error itself: the bench's DP54 at rtol 1e-6 is 1e-5 from
/// its reference (README). So: each form within 1e-4 of the reference at rtol
/// 1e-6, and the two forms' difference falls ≥ 10× (measured ~100×) at rtol 1e-9.
fn dp54_agrees<M: GearModel + Clone>(m: M, w: f64, l: f64) {
    let s = settings(dp54(1e-10));
    let r = run_rms(&mut m.clone(), &s).unwrap();
    let [a, b] = both(m.clone(), w, l, dp54(1e-6));
    let [c, d] = both(m, w, l, dp54(1e-9));
    let e = |x: &(f64, f64, u64)| rel(x.0, r.rms_mesh_acceleration);
    assert!(e(&a) < 1e-4 && e(&b) < 1e-4, "{a:?} {b:?}");
    assert!(
        rel(a.2 as f64, b.2 as f64) < 0.02,
        "steps {} vs {}",
        a.2,
        b.2
    );
    let (d6, d9) = (rel(a.0, b.0), rel(c.0, d.0));
    assert!(d9 < 1e-6 && d9 < 0.1 * d6.max(1e-8), "{d6:e} -> {d9:e}");
    if r.rms_axial_acceleration > 0.0 {
        assert!(rel(a.1, b.1) < 1e-4 && rel(c.1, d.1) < 1e-6);
    }
}

#[test]
fn nondimensional_6dof_equals_dimensional() {
    let p = bench_params();
    let (w, l) = scales(&p).unwrap();
    let m = Model6::new(p, SixOptions::default()).unwrap();
    let [a, b] = both(m.clone(), w, l, rk4());
    assert!(rel(a.0, b.0) < 1e-9, "{a:?} {b:?}");
    dp54_agrees(m, w, l);
}

#[test]
fn bad_scales_are_input_errors() {
    let p = bench_params();
    let m = Model12::new(p.clone()).unwrap();
    assert!(Nondim::new(m.clone(), 0.0, 1e-6).is_err());
    assert!(Nondim::new(m, 1.0, f64::NAN).is_err());
    let mut q = p;
    q.half_backlash_m = 0.0;
    q.T_p = 0.0;
    let e = scales(&q).unwrap_err().to_string();
    assert!(e.contains("model.nondimensional"), "{e}");
}

#[test]
fn switching_location_is_forwarded() {
    // With run.locate_switching the wrapper must land on the same backlash and
    // impact-pulse instants (forwarded in τ): RK4 then gives the dimensional
    // answer to rounding (1e-8: the located roots differ by rounding only).
    let p = bench_params();
    let (w, l) = scales(&p).unwrap();
    let m = Model12::new(p).unwrap();
    let nd = Nondim::new(m.clone(), w, l).unwrap();
    let y = [1e-6; 24];
    let mut g = [0.0; 4];
    let mut h = [0.0; 4];
    let ybar: Vec<f64> = y.iter().zip(nd.state_scale()).map(|(v, d)| v / d).collect();
    use herringbone_ode::OdeSystem;
    assert_eq!(nd.switching_count(), m.switching_count());
    m.switching(1e-3, &y, &mut g);
    nd.switching(1e-3 * w, &ybar, &mut h);
    for (a, b) in g.iter().zip(&h) {
        assert!((a - b).abs() < 1e-15, "{a} {b}");
    }
    assert!((nd.next_time_event(1e-3 * w) / w - m.next_time_event(1e-3)).abs() < 1e-15);
    let mut s = settings(rk4());
    s.locate_switching = true;
    let a = run_rms(&mut m.clone(), &s).unwrap();
    let b = run_rms(&mut Nondim::new(m, w, l).unwrap(), &s).unwrap();
    assert!(
        rel(a.rms_mesh_acceleration, b.rms_mesh_acceleration) < 1e-8,
        "{a:?} {b:?}"
    );
}
