//! The bench case shared by the dynamics tests.

// Each test binary includes this module and uses a subset of it.
#![allow(dead_code)]

use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::twelve::Params12;

/// ../shared/bench/params.json through `[lumped]`.
pub const CASE: &str = include_str!("../../../../examples/bench_12dof_lumped.toml");

/// The bench case's 12-DOF parameters.
pub fn bench_params() -> Params12 {
    let c = DynamicsSettings::from_case(CASE, "bench.toml").unwrap();
    c.params12(None, &Default::default()).unwrap()
}

/// Every damper of the 12-DOF model set to zero (bearings, couplings, mesh and the
/// pinion's axial bearing), for the conservative closed forms.
pub fn undamped(p: &mut Params12) {
    for c in [
        &mut p.c_py,
        &mut p.c_pz12,
        &mut p.c_pt,
        &mut p.c_gy,
        &mut p.c_gz,
        &mut p.c_gz12,
        &mut p.c_gt,
        &mut p.c_m,
        &mut p.c_pz,
    ] {
        *c = 0.0;
    }
}
