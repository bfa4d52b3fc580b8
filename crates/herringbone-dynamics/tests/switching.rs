//! Switching-instant location (`run.locate_switching`) on the 12-DOF bench case
//! of ../shared/bench (examples/bench_12dof_lumped.toml): the backlash
//! boundaries Δ = ±b of both halves are state events and the impact pulse's start
//! and end are time events. Locating them must leave the RMS values where the
//! tight-tolerance reference puts them, and land on every contact loss/regain.

use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{run_rms, Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;
use herringbone_ode::OdeSystem;

const CASE: &str = include_str!("../../../examples/bench_12dof_lumped.toml");
/// The tight-tolerance reference of ../shared/bench/README.md.
const REF_MESH: f64 = 100.7789;
const REF_AXIAL: f64 = 44.0555;
/// The same reference to the digits of the README's results table
/// (c_dp54_tol0.0001).
const REF_MESH_FULL: f64 = 100.778922;
const REF_AXIAL_FULL: f64 = 44.055477;

fn model() -> Model12 {
    let c = DynamicsSettings::from_case(CASE, "bench_12dof_lumped.toml").unwrap();
    Model12::new(c.params12(None, &Default::default()).unwrap()).unwrap()
}

fn run(method: Method, locate: bool) -> (f64, f64, u64) {
    let r = run_rms(
        &mut model(),
        &RunSettings {
            method,
            locate_switching: locate,
            ..RunSettings::default()
        },
    )
    .unwrap();
    (
        r.rms_mesh_acceleration,
        r.rms_axial_acceleration,
        r.counters.rhs_evaluations,
    )
}

#[test]
fn model12_switching_functions_and_time_events() {
    let m = model();
    assert_eq!(m.switching_count(), 4);
    let mut y = [0.0; 24];
    m.static_state(&mut y).unwrap();
    let mut g = [0.0; 4];
    m.switching(0.0, &y, &mut g);
    // In contact at the static state: Δ = 2.822 µm > b = 1 µm on both halves.
    let b = m.params.half_backlash_m;
    assert!((g[0] + b - 2.822e-6).abs() < 1e-9 && g[0] > 0.0 && g[1] > 0.0);
    assert_eq!(g[0], g[2]);
    // Pulse start (phase 0) and end (phase 0.1) of every mesh period.
    let tm = m.params.mesh_period_s;
    let t1 = m.next_time_event(0.0);
    assert!((t1 / tm - 0.1).abs() < 1e-12, "{t1}");
    let t2 = m.next_time_event(t1);
    assert!((t2 / tm - 1.0).abs() < 1e-12, "{t2}");
    let t3 = m.next_time_event(t2);
    assert!((t3 / tm - 1.1).abs() < 1e-12, "{t3}");
}

#[test]
fn locating_switching_keeps_bench_rms() {
    for (method, name) in [
        (
            Method::Rk4 {
                steps_per_period: 200,
            },
            "rk4",
        ),
        (
            Method::Dp54 {
                rtol: 1e-6,
                atol: Atol::Scale(1e-12),
            },
            "dp54",
        ),
    ] {
        let (m0, a0, n0) = run(method.clone(), false);
        let (m1, a1, n1) = run(method, true);
        eprintln!("{name}: off {m0:.8} {a0:.8} ({n0} f) on {m1:.8} {a1:.8} ({n1} f)");
        // Both within the 0.05 % of the reference ...
        for (v, r) in [
            (m0, REF_MESH),
            (a0, REF_AXIAL),
            (m1, REF_MESH),
            (a1, REF_AXIAL),
        ] {
            assert!((v / r - 1.0).abs() < 5e-4, "{name}: {v} vs {r}");
        }
        // ... and locating changes them by less than the methods' own distance
        // from the reference (RK4 at 200 steps: +0.0075 %; 0.01 % allowed).
        assert!((m1 / m0 - 1.0).abs() < 1e-4, "{name}: {m1} vs {m0}");
        assert!((a1 / a0 - 1.0).abs() < 1e-4, "{name}: {a1} vs {a0}");
        // Landing on the kinks removes most of the discretisation error: within
        // 0.002 % of the tight reference (measured: RK4 +0.0006 %/−0.0002 %,
        // DP54 −0.0004 %/+0.0003 %; RK4 without location is at +0.0075 %).
        assert!((m1 / REF_MESH_FULL - 1.0).abs() < 2e-5, "{name}: {m1}");
        assert!((a1 / REF_AXIAL_FULL - 1.0).abs() < 2e-5, "{name}: {a1}");
    }
}

#[test]
fn torsional_and_6dof_models_locate_their_backlash_boundaries() {
    use herringbone_dynamics::six::{Model6, ModelTorsional, SixOptions};
    let c = DynamicsSettings::from_case(CASE, "bench_12dof_lumped.toml").unwrap();
    let p = c.params12(None, &Default::default()).unwrap();
    let rk4 = |steps_per_period, locate| RunSettings {
        method: Method::Rk4 { steps_per_period },
        locate_switching: locate,
        discard_cycles: 50,
        keep_cycles: 50,
        ..RunSettings::default()
    };
    let tors = ModelTorsional::new(p.clone(), 0.0).unwrap();
    let six = Model6::new(p, SixOptions::default()).unwrap();
    let rms = |s: &RunSettings, which: usize| {
        if which == 0 {
            run_rms(&mut tors.clone(), s).unwrap().rms_mesh_acceleration
        } else {
            run_rms(&mut six.clone(), s).unwrap().rms_mesh_acceleration
        }
    };
    for which in [0, 1] {
        // Reference: located, 1600 steps per period.
        let r = rms(&rk4(1600, true), which);
        let e_on = (rms(&rk4(200, true), which) / r - 1.0).abs();
        let e_off = (rms(&rk4(200, false), which) / r - 1.0).abs();
        // Measured: located 5e-8 (torsional) and 1.2e-5 (6-DOF) against
        // 1.2e-4 and 2.3e-4 stepping across the backlash boundaries.
        assert!(e_on < 3e-5, "model {which}: located error {e_on}");
        assert!(e_off > 3.0 * e_on, "model {which}: {e_off} vs {e_on}");
    }
}
