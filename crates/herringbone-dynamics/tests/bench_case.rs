//! The 12-DOF case of ../shared/bench/params.json, given through `[lumped]`
//! (examples/bench_12dof_lumped.toml), against the reference values of
//! ../shared/bench/README.md.

use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{run_rms, Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;

const CASE: &str = include_str!("../../../examples/bench_12dof_lumped.toml");
/// The tight-tolerance reference (c_dp54 at rtol 1e-10, atol × 1e-4).
const REF_MESH: f64 = 100.7789;
const REF_AXIAL: f64 = 44.0555;

fn model() -> Model12 {
    let c = DynamicsSettings::from_case(CASE, "bench_12dof_lumped.toml").unwrap();
    Model12::new(c.params12(None, &Default::default()).unwrap()).unwrap()
}

fn settings(method: Method) -> RunSettings {
    RunSettings {
        method,
        ..RunSettings::default()
    }
}

#[test]
fn static_state_matches_bench() {
    // README: W = 2732.4 N and Delta_0 = 2.822 µm.
    let m = model();
    let mut y = [0.0; 24];
    let w = m.static_state(&mut y).unwrap();
    assert!((w - 2732.4).abs() < 0.05, "W = {w}");
}

#[test]
fn rk4_200_steps_reproduces_reference_and_c() {
    let r = run_rms(
        &mut model(),
        &settings(Method::Rk4 {
            steps_per_period: 200,
        }),
    )
    .unwrap();
    // 0.05 % of the reference (the acceptance limit).
    assert!(
        (r.rms_mesh_acceleration / REF_MESH - 1.0).abs() < 5e-4,
        "{r:?}"
    );
    assert!(
        (r.rms_axial_acceleration / REF_AXIAL - 1.0).abs() < 5e-4,
        "{r:?}"
    );
    // The same algorithm as c_rk4/numba/numpy (which agree to 10 digits): 100.7865053
    // and 44.05515572; we allow 1e-7 relative for a different rounding order.
    assert!(
        (r.rms_mesh_acceleration / 100.7865053 - 1.0).abs() < 1e-7,
        "{}",
        r.rms_mesh_acceleration
    );
    assert!(
        (r.rms_axial_acceleration / 44.05515572 - 1.0).abs() < 1e-7,
        "{}",
        r.rms_axial_acceleration
    );
    assert_eq!(r.samples, 20000);
    assert_eq!(r.counters.rhs_evaluations, 240000);
}

#[test]
fn dp54_rtol_1e6_reproduces_reference_with_c_step_counts() {
    let r = run_rms(
        &mut model(),
        &settings(Method::Dp54 {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        }),
    )
    .unwrap();
    assert!(
        (r.rms_mesh_acceleration / REF_MESH - 1.0).abs() < 5e-4,
        "{r:?}"
    );
    assert!(
        (r.rms_axial_acceleration / REF_AXIAL - 1.0).abs() < 5e-4,
        "{r:?}"
    );
    // c_dp54 took 31700 attempted steps with 7178 rejected, SciPy 31374: the same
    // algorithm differs only through rounding order, so within 2 %.
    let steps = r.counters.steps as f64;
    assert!((steps / 31700.0 - 1.0).abs() < 0.02, "{r:?}");
    assert!(
        (r.counters.rejected as f64 / 7178.0 - 1.0).abs() < 0.05,
        "{r:?}"
    );
    assert_eq!(r.samples, 20000);
}
