//! The stiff integrator on the lumped models: BDF reproduces the explicit
//! methods' answer, and on stiff supports it needs far fewer steps.

use herringbone_dynamics::sim::{run_rms, Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;

mod common;
use common::bench_params;

fn settings(method: Method) -> RunSettings {
    RunSettings {
        discard_cycles: 30,
        keep_cycles: 10,
        samples_per_period: 100,
        locate_switching: false,
        method,
    }
}

#[test]
fn bdf_reproduces_rk4_on_the_bench_case() {
    let p = bench_params();
    let rk = run_rms(
        &mut Model12::new(p.clone()).unwrap(),
        &settings(Method::Rk4 {
            steps_per_period: 800,
        }),
    )
    .unwrap();
    let bdf = run_rms(
        &mut Model12::new(p).unwrap(),
        &settings(Method::Bdf {
            rtol: 1e-9,
            atol: Atol::Scale(1e-15),
        }),
    )
    .unwrap();
    // Same 30 + 10 cycles from the same static state (measured 8e-6 apart); the
    // 6 kN impact pulse's kinks limit BDF's order locally, so 0.2 % is allowed —
    // still far below any modelling difference.
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(bdf.rms_mesh_acceleration, rk.rms_mesh_acceleration) < 2e-3,
        "{} vs {}",
        bdf.rms_mesh_acceleration,
        rk.rms_mesh_acceleration
    );
    assert!(
        rel(bdf.rms_axial_acceleration, rk.rms_axial_acceleration) < 2e-3,
        "{} vs {}",
        bdf.rms_axial_acceleration,
        rk.rms_axial_acceleration
    );
}

#[test]
fn bdf_takes_far_fewer_steps_than_dp54_on_stiff_bearings() {
    // Bearings 10^6 times stiffer: the highest natural frequency rises ~1000×,
    // which bounds DP54's step (stability), not BDF's (accuracy of the slow,
    // mesh-frequency response).
    let mut p = bench_params();
    for k in [&mut p.k_py, &mut p.k_gy] {
        *k *= 1e6;
    }
    for (c, k, m) in [(&mut p.c_py, p.k_py, p.m_p), (&mut p.c_gy, p.k_gy, p.m_g)] {
        // Keep 10 % damping on the stiffened supports.
        *c = 0.2 * (k * m).sqrt();
    }
    let dp = run_rms(
        &mut Model12::new(p.clone()).unwrap(),
        &settings(Method::Dp54 {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        }),
    )
    .unwrap();
    let bdf = run_rms(
        &mut Model12::new(p).unwrap(),
        &settings(Method::Bdf {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        }),
    )
    .unwrap();
    // Measured: 20 737 BDF steps against 421 363 DP54 steps (20×); 10× is the
    // margin that still fails if BDF were step-limited by the stiff modes.
    assert!(
        bdf.counters.steps * 10 < dp.counters.steps,
        "bdf {} steps vs dp54 {}",
        bdf.counters.steps,
        dp.counters.steps
    );
    // Both at rtol 1e-6 (measured 6e-5 apart); 1e-3 is the tolerances' margin.
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(
        rel(bdf.rms_mesh_acceleration, dp.rms_mesh_acceleration) < 1e-3,
        "{} vs {}",
        bdf.rms_mesh_acceleration,
        dp.rms_mesh_acceleration
    );
}

#[test]
fn bdf_rejects_switching_location_naming_both_keys() {
    // BDF does not land steps on switching instants: asking for it is an input
    // error (not silently ignored), at case reading and at run time.
    let mut s = settings(Method::Bdf {
        rtol: 1e-6,
        atol: Atol::Scale(1e-12),
    });
    s.locate_switching = true;
    let e = run_rms(&mut Model12::new(bench_params()).unwrap(), &s).unwrap_err();
    let m = e.to_string();
    assert!(
        e.is_input() && m.starts_with("run.locate_switching = true") && m.contains("run.method"),
        "{m}"
    );
    let text = include_str!("../../../examples/bench_12dof_lumped.toml").replace(
        "method = \"dp54\"",
        "method = \"bdf\"\nlocate_switching = true",
    );
    let e =
        herringbone_dynamics::DynamicsSettings::from_case(&text, "bdf_located.toml").unwrap_err();
    assert!(e.to_string().contains("run.locate_switching"), "{e}");
    // The explicit methods accept it.
    for method in [
        Method::Rk4 {
            steps_per_period: 100,
        },
        Method::Dp54 {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        },
    ] {
        let s = RunSettings {
            locate_switching: true,
            ..settings(method)
        };
        s.validate().unwrap();
    }
}
