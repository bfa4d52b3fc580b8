//! The 12-DOF model's bearing forces k_b x + c_b ẋ (herringbone_dynamics::bearing)
//! against closed forms: the static load at rest, and the momentum balance
//! mean(F_b) = mean(mesh-force projection) of a dynamic run.

use herringbone_dynamics::bearing::BearingForce;
use herringbone_dynamics::excitation::MeshInPulse;
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{Atol, Method, RunSettings};
use herringbone_dynamics::simulate::{run_case_model, run_model, SimulateOutcome};
use herringbone_dynamics::six::{Model6, SixOptions};
use herringbone_dynamics::twelve::{Model12, Params12};

mod common;
use common::{bench_params, undamped, CASE};

fn settings(discard: u32, keep: u32) -> DynamicsSettings {
    let mut s = DynamicsSettings::from_case(CASE, "bench.toml").unwrap();
    s.run = RunSettings {
        discard_cycles: discard,
        keep_cycles: keep,
        samples_per_period: 100,
        locate_switching: false,
        method: Method::Dp54 {
            rtol: 1e-9,
            atol: Atol::Scale(1e-15),
        },
    };
    s
}

/// The bench parameters at rest: no damping, constant mesh stiffness, no impact.
fn at_rest() -> Params12 {
    let mut p = bench_params();
    undamped(&mut p);
    let k0 = p.k_mean();
    p.k_table = vec![k0; 16];
    p.impact = MeshInPulse::None;
    p
}

/// Fixed-step RK4: a state at rest (derivatives of the rounding's size) stays at
/// rest, where an adaptive method's error control lets ~rtol of motion through.
fn rk4(discard: u32, keep: u32) -> DynamicsSettings {
    let mut s = settings(discard, keep);
    s.run.method = Method::Rk4 {
        steps_per_period: 200,
    };
    s
}

fn run(p: Params12, s: &DynamicsSettings) -> SimulateOutcome {
    run_model(Model12::new(p).unwrap(), s, vec![], vec![]).unwrap()
}

fn channel<'a>(o: &'a SimulateOutcome, bearing: &str, direction: &str) -> &'a BearingForce {
    o.summary
        .bearing_forces
        .as_ref()
        .unwrap()
        .iter()
        .find(|c| c.bearing == bearing && c.direction == direction)
        .unwrap_or_else(|| panic!("no channel {bearing} {direction}"))
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Started at its static equilibrium with nothing to excite it, the undamped model
/// stays there: every line-of-action bearing carries cos β W of its half, every
/// axial bearing its share of sin β W. Tolerance 1e-12: the equilibrium is closed
/// form to rounding (its accelerations are ~1e-11 m/s², against forces of ~3 kN on
/// 6 kg), RK4 keeps a state at rest, and each force is a few rounded products.
#[test]
fn at_rest_the_bearings_carry_the_static_mesh_load() {
    let p = at_rest();
    let (cb, sb) = (p.beta_1_rad.cos(), p.beta_1_rad.sin());
    let (k_gz, k_gz12) = (p.k_gz, p.k_gz12);
    let o = run(p, &rk4(2, 4));
    let w = o.summary.max_dynamic_mesh_force_n;
    assert!(rel(o.summary.mean_dynamic_mesh_force_n, w) < 1e-12);
    for b in ["pinion_1", "pinion_2", "gear_1", "gear_2"] {
        let c = channel(&o, b, "line_of_action");
        assert!(
            rel(c.peak_n, cb * w) < 1e-12,
            "{b}: {} vs {}",
            c.peak_n,
            cb * w
        );
        // The pinion is pushed back along the line of action, the gear forward.
        let sign = if b.starts_with("pinion") { -1.0 } else { 1.0 };
        assert!(rel(c.mean_n, sign * cb * w) < 1e-12, "{b}");
    }
    assert!(rel(o.summary.peak_bearing_force_n.unwrap(), cb * w) < 1e-12);
    assert!(rel(o.summary.peak_bearing_force_gear_n.unwrap(), cb * w) < 1e-12);
    // A body's halves together: twice one half's.
    assert!(rel(channel(&o, "pinion", "line_of_action").peak_n, 2.0 * cb * w) < 1e-12);
    // Axially the gear's halves are pushed apart alike; the shaft between them
    // (k_gz12, stretched by 2 z_g) takes the share 2 k_gz12 / (k_gz + 2 k_gz12), so
    // each axial bearing carries k_gz / (k_gz + 2 k_gz12) sin β W, and the body as
    // a whole none.
    let share = k_gz / (k_gz + 2.0 * k_gz12);
    let g1 = channel(&o, "gear_1", "axial");
    assert!(
        rel(g1.peak_n, share * sb * w) < 1e-12,
        "{} vs {}",
        g1.peak_n,
        share * sb * w
    );
    assert!(rel(g1.mean_n, share * sb * w) < 1e-12);
    assert!(rel(channel(&o, "gear_2", "axial").mean_n, -share * sb * w) < 1e-12);
    assert!(o.summary.peak_net_axial_bearing_force_gear_n.unwrap() < 1e-12 * sb * w);
    // The floating pinion has no axial bearing.
    assert!(o.summary.peak_axial_bearing_force_pinion_n.is_none());
    assert!(o
        .summary
        .bearing_forces
        .as_ref()
        .unwrap()
        .iter()
        .all(|c| !(c.bearing.starts_with("pinion") && c.direction == "axial")));
}

/// A single helical half (no shaft between the halves' gears): its axial bearing
/// carries the whole sin β W, as the quasi-static estimate has it (tolerance as
/// above).
#[test]
fn a_single_helical_half_carries_sin_beta_w_axially() {
    let mut p = at_rest();
    p.k_gz12 = 0.0;
    let sb = p.beta_1_rad.sin();
    let o = run(p, &rk4(2, 4));
    let w = o.summary.max_dynamic_mesh_force_n;
    let ax = o.summary.peak_axial_bearing_force_gear_n.unwrap();
    assert!(rel(ax, sb * w) < 1e-12, "{ax} vs {}", sb * w);
    assert!(rel(o.summary.peak_axial_bearing_force_n.unwrap(), sb * w) < 1e-12);
}

/// With a pinion axial bearing the pinion's halves get axial channels, pushed
/// the other way: −k_pz / (k_pz + 2 k_pz12) sin β W each (tolerance as above).
#[test]
fn a_pinion_axial_bearing_carries_its_share() {
    let mut p = at_rest();
    p.k_pz = 3e8;
    let share = p.k_pz / (p.k_pz + 2.0 * p.k_pz12);
    let sb = p.beta_1_rad.sin();
    let o = run(p, &rk4(2, 4));
    let w = o.summary.max_dynamic_mesh_force_n;
    let p1 = channel(&o, "pinion_1", "axial");
    assert!(rel(p1.mean_n, -share * sb * w) < 1e-12, "{}", p1.mean_n);
    assert!(
        rel(
            o.summary.peak_axial_bearing_force_pinion_n.unwrap(),
            share * sb * w
        ) < 1e-12
    );
    assert!(o.summary.peak_net_axial_bearing_force_pinion_n.unwrap() < 1e-12 * sb * w);
}

/// The bench run (damping, stiffness ripple, impact, contact loss): over the kept
/// cycles m ẍ + F_b = F_mesh averages to mean(F_b) = mean(F_mesh), since the
/// mean of m ẍ is m (ẋ_end − ẋ_start) / T, which vanishes on the periodic orbit.
/// Tolerance 5e-4 of the mean force (6.6e-5 seen): the sample mean of ẍ over 100 samples per
/// period is not exactly its time mean, and the orbit is not exactly periodic after
/// 100 discarded cycles; both are far below the 17 % peak-to-peak of the force.
#[test]
fn mean_bearing_force_is_the_mean_mesh_force_projection() {
    let p = bench_params();
    let (cb, sb) = (p.beta_1_rad.cos(), p.beta_1_rad.sin());
    let o = run(p, &settings(100, 40));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (w1, w2) = (mean(&o.record.force[0]), mean(&o.record.force[1]));
    let c = |b| channel(&o, b, "line_of_action");
    assert!(
        rel(c("pinion_1").mean_n, -cb * w1) < 5e-4,
        "{} {}",
        c("pinion_1").mean_n,
        -cb * w1
    );
    assert!(rel(c("gear_1").mean_n, cb * w1) < 5e-4);
    assert!(rel(c("pinion_2").mean_n, -cb * w2) < 5e-4);
    assert!(rel(c("gear_2").mean_n, cb * w2) < 5e-4);
    // The gear body axially: the shaft coupling cancels between the halves, so
    // mean(F_gz1 + F_gz2) = sin β (mean W₁ − mean W₂).
    let net = channel(&o, "gear", "axial").mean_n;
    assert!((net - sb * (w1 - w2)).abs() < 5e-4 * sb * w1, "{net}");
    // The run is dynamic: the bearings' peak exceeds their mean.
    let peak = o.summary.peak_bearing_force_n.unwrap();
    assert!(peak > 1.05 * cb * w1, "{peak}");
    // And the summary's largest is the largest channel's.
    let all = o.summary.bearing_forces.as_ref().unwrap();
    let largest = all
        .iter()
        .filter(|c| c.per_half && c.direction == "line_of_action")
        .map(|c| c.peak_n)
        .fold(0.0, f64::max);
    assert_eq!(peak, largest);
    for ch in all {
        assert!(ch.min_n <= ch.mean_n && ch.mean_n <= ch.max_n, "{ch:?}");
        assert!(ch.peak_n == ch.max_n.abs().max(ch.min_n.abs()), "{ch:?}");
        assert!(ch.rms_n >= ch.mean_n.abs(), "{ch:?}");
    }
}

/// The nondimensional form gives the same bearing forces (its channels take the
/// state scales into the coefficients). Tolerance 1e-6: the two forms integrate
/// different rounding of the same equations at rtol 1e-9.
#[test]
fn nondimensional_run_gives_the_same_bearing_forces() {
    let p = bench_params();
    let s = settings(20, 5);
    let a = run(p.clone(), &s);
    let scales = herringbone_dynamics::nondim::scales(&p).unwrap();
    let b = run_case_model(Model12::new(p).unwrap(), Some(scales), &s, vec![], vec![]).unwrap();
    let (x, y) = (
        a.summary.bearing_forces.unwrap(),
        b.summary.bearing_forces.unwrap(),
    );
    assert_eq!(x.len(), y.len());
    for (c, d) in x.iter().zip(&y) {
        assert_eq!((&c.bearing, &c.direction), (&d.bearing, &d.direction));
        let scale = c.peak_n.max(1.0);
        assert!((c.peak_n - d.peak_n).abs() < 1e-6 * scale, "{c:?} {d:?}");
        assert!((c.mean_n - d.mean_n).abs() < 1e-6 * scale, "{c:?} {d:?}");
    }
}

/// The 6-DOF model has no per-half bearings of this model: no bearing keys.
#[test]
fn six_dof_reports_no_bearing_forces() {
    let m = Model6::new(bench_params(), SixOptions::default()).unwrap();
    let o = run_model(m, &settings(2, 2), vec![], vec![]).unwrap();
    assert!(o.summary.bearing_forces.is_none());
    assert!(o.summary.peak_bearing_force_n.is_none());
    let j = serde_json::to_value(&o.summary).unwrap();
    assert!(j.get("peak_bearing_force_n").is_none());
}
