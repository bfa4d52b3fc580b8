//! Start-up and steady running of paper 002's pair in the contact multibody model.
//!
//! The full 0.5 s runs of the backlash study are in the CLI tests and the
//! validation notes; here shortened runs (the same physics, fewer output steps)
//! keep the suite fast.

mod common;
use common::inputs;
use herringbone_multibody::{
    mesh::ContactGeometry, simulate, split_bearings, StartupOutcome, StartupSummary,
};

fn case(backlash_mm: f64, end_s: f64, steps: usize, extra: &str) -> String {
    let path = format!(
        "{}/../../examples/paper002_startup_backlash_0.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(path).unwrap();
    let text = text
        .replace(
            "normal_backlash_mm = 0\n",
            &format!("normal_backlash_mm = {backlash_mm}\n"),
        )
        .replace("end_time_s = 0.5", &format!("end_time_s = {end_s}"))
        .replace("output_steps = 10000", &format!("output_steps = {steps}"));
    format!("{text}\n{extra}")
}

fn run(text: &str) -> StartupOutcome {
    let (pair, cfg) = inputs(text);
    simulate(&pair, &cfg, |_, _| {}).unwrap()
}

#[test]
fn outcome_round_trips_through_json() {
    let sim = run(&case(0.1, 0.03, 300, ""));
    let text = serde_json::to_string(&sim).unwrap();
    let back: StartupOutcome = serde_json::from_str(&text).unwrap();
    assert_eq!(back, sim);
    // The summary alone is the `simulate --json` object.
    let v = serde_json::to_value(&sim.summary).unwrap();
    assert_eq!(v["model"], "multibody");
    assert_eq!(
        v["theoretical_forces"]["tangential_n"],
        sim.summary.theoretical_forces.tangential_n
    );
    let back: StartupSummary = serde_json::from_value(v).unwrap();
    assert_eq!(back, sim.summary);
    // Bearing forces read back on their own (the housing response's input).
    let b = serde_json::to_string(&sim.bearing_forces).unwrap();
    assert_eq!(
        serde_json::from_str::<herringbone_multibody::BearingForces>(&b).unwrap(),
        sim.bearing_forces
    );
}

#[test]
fn example_file_has_the_keys_the_test_edits() {
    let t = case(0.2, 0.3, 6000, "");
    assert!(
        t.contains("normal_backlash_mm = 0.2\n")
            && t.contains("end_time_s = 0.3")
            && t.contains("output_steps = 6000")
    );
}

#[test]
fn steady_mean_forces_match_theory_within_1_5_percent() {
    // Paper 002 Table 3: the Adams means were within 1.5 % of F_t, F_r, F_a, F_n.
    // Zero backlash (the standard centre distance, where the working pitch circle is
    // the reference circle the formulas use). Over whole mesh periods the mean
    // transmitted torque equals the load, so the residual is the start-up ringing
    // and the steady window not being a whole number of mesh periods.
    let sim = run(&case(0.0, 0.3, 6000, ""));
    let s = &sim.summary;
    let th = &sim.summary.theoretical_forces;
    for (name, got, want) in [
        ("tangential", s.mean_tangential_force_n, th.tangential_n),
        ("radial", s.mean_radial_force_n, th.radial_n),
        (
            "axial per half",
            s.mean_axial_force_per_half_n,
            th.axial_per_half_n,
        ),
        ("normal", s.mean_normal_force_n, th.normal_n),
    ] {
        let err = (got - want).abs() / want;
        assert!(
            err < 0.015,
            "{name}: {got} vs {want} ({:.3} %)",
            100.0 * err
        );
    }
    // Paper 002's Table 3 values (F_t 237.7641 N, F_n 266.0444 N) are the theory here.
    assert!((th.tangential_n - 237.7641).abs() < 1e-3 && (th.normal_n - 266.0444).abs() < 1e-3);
    // Axial cancellation: the resultant is a small fraction of one half's peak (paper: 1.68 %).
    assert!(
        s.mean_axial_resultant_n.abs() < 0.0168 * s.peak_axial_force_per_half_n,
        "{s:?}"
    );
}

#[test]
fn zero_backlash_small_load_never_separates() {
    // 1 N m instead of 10: with zero backlash the flanks are in contact from the start,
    // and under a steady (if small) load the drive flanks never lift off.
    let sim = run(&case(0.0, 0.15, 3000, "").replace("torque_nm = 10.0", "torque_nm = 1.0"));
    let s = &sim.series;
    // From the first output step on, some flank is always in contact.
    for i in 1..s.time.len() {
        assert!(s.total_normal[i] > 0.0, "separated at t = {}", s.time[i]);
    }
    // (With zero backlash the flanks are never both open: g_drive + g_back = j_bt = 0.
    // Under 1 N m the contact ringing left from the start-up is larger than the static
    // deflection, so the load passes between drive and back flanks — rattle without
    // separation.)
    assert_eq!(sim.summary.separated_fraction, 0.0);
    // Zero backlash: the first contact is immediate (stage 1 lasts at most one output step).
    assert!(sim.stages.stage1_end_s.unwrap() <= 0.15 / 3000.0 + 1e-12);
}

#[test]
fn backlash_study_trends() {
    // Papers 002/003: the start-up peak force, the stage-2 duration and the steady
    // speed fluctuation grow with backlash.
    let a = run(&case(0.0, 0.2, 4000, ""));
    let b = run(&case(0.2, 0.2, 4000, ""));
    let (sa, sb) = (&a.summary, &b.summary);
    assert!(
        sb.startup_peak_mesh_force_n > 1.5 * sa.startup_peak_mesh_force_n,
        "{} {}",
        sa.startup_peak_mesh_force_n,
        sb.startup_peak_mesh_force_n
    );
    assert!(b.stages.stage1_end_s.unwrap() > a.stages.stage1_end_s.unwrap());
    let range = |s: &StartupSummary| s.steady_speed_max_deg_s - s.steady_speed_min_deg_s;
    assert!(range(sb) > range(sa), "{} {}", range(sa), range(sb));
    // The mean gear speed is the kinematic one, 60 rpm × 48/80 = 216 °/s, within 0.5 %.
    for s in [sa, sb] {
        assert!(
            (s.steady_speed_mean_deg_s - 216.0).abs() < 0.005 * 216.0,
            "{}",
            s.steady_speed_mean_deg_s
        );
    }
}

#[test]
fn mesh_frequency_is_z_n_over_60() {
    let sim = run(&case(0.0, 0.1, 2000, ""));
    // 48 teeth × 60 rpm / 60 = 48 Hz (papers 002/003 quote 24 Hz: see the validation notes).
    assert!((sim.summary.mesh_frequency_hz - 48.0).abs() < 1e-9);
}

#[test]
fn lever_rule_split_sums_to_the_load_and_balances_moments() {
    let total = [10.0, -4.0, 3.0];
    let moment = [0.7, -0.2];
    let (za, zb) = (-0.03, 0.05);
    let h = split_bearings(total, moment, za, zb);
    for c in 0..3 {
        assert!((h[0][c] + h[1][c] - total[c]).abs() < 1e-12);
    }
    assert!((za * h[0][0] + zb * h[1][0] - moment[1]).abs() < 1e-12);
    assert!((za * h[0][1] + zb * h[1][1] + moment[0]).abs() < 1e-12);
    // A force at the centre with symmetric bearings splits in halves.
    let h = split_bearings([8.0, 2.0, 0.0], [0.0, 0.0], -0.1, 0.1);
    assert!((h[0][0] - 4.0).abs() < 1e-12 && (h[1][1] - 1.0).abs() < 1e-12);
}

#[test]
fn static_equilibrium_gives_theoretical_forces_exactly() {
    // Static load case: turn the gear against the pinion until the mesh torque equals
    // the load (bisection on the transmission error); the mesh forces are then
    // F_t = T / r_w2 (= 2 T₁ / d₁ at zero backlash), F_r = F_t tan α_wt, axial per half
    // F_t/2 tan β_w, F_n = F_t /(cos α_wt cos β_b) — exact for rigid involutes, whatever
    // the number of pairs in contact. No friction at rest (zero slip).
    use herringbone_multibody::adams::{Friction, Impact};
    use herringbone_multibody::mesh::{BodyState, HalfForces, ToothContact};
    let text = case(0.0, 0.1, 100, "");
    let (pair, _) = inputs(&text);
    let geom = ContactGeometry::from_pair(&pair);
    let im = Impact {
        stiffness: 2.9e6 * 1e3f64.powf(1.5),
        exponent: 1.5,
        max_damping: 3e4,
        penetration_depth: 1e-4,
    };
    let fr = Friction {
        static_coefficient: 0.3,
        dynamic_coefficient: 0.1,
        stiction_velocity: 0.1,
        friction_velocity: 1.0,
    };
    let c = ToothContact::new(geom.clone(), im, fr, 20, 0.0, 0.0);
    let load = 10.0;
    for theta1 in [0.0, 0.01, 0.023, 0.05] {
        let torque = |e: f64| {
            let s = BodyState {
                angle: [
                    theta1,
                    (e + geom.pinion_base_radius * theta1) / geom.gear_base_radius,
                ],
                ..Default::default()
            };
            c.forces(&s, None).torque[1]
        };
        let (mut lo, mut hi) = (-1e-5, 0.0);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if torque(m) > load {
                lo = m;
            } else {
                hi = m;
            }
        }
        let e = 0.5 * (lo + hi);
        let s = BodyState {
            angle: [
                theta1,
                (e + geom.pinion_base_radius * theta1) / geom.gear_base_radius,
            ],
            ..Default::default()
        };
        let mut d = [HalfForces::default(); 2];
        c.forces(&s, Some(&mut d));
        let ft = d[0].force_on_gear[1] + d[1].force_on_gear[1];
        let frad = d[0].force_on_gear[0] + d[1].force_on_gear[0];
        let fn_ = d[0].normal + d[1].normal;
        let nf = pair.nominal_forces_at_torque(load);
        // 1e-6 relative: bisection to machine precision; the torque is continuous in e.
        assert!(
            (ft - nf.tangential).abs() < 1e-6 * nf.tangential,
            "θ1 {theta1}: {ft} vs {}",
            nf.tangential
        );
        assert!(
            (frad - nf.radial).abs() < 1e-6 * nf.radial,
            "{frad} vs {}",
            nf.radial
        );
        assert!(
            (fn_ - nf.normal).abs() < 1e-6 * nf.normal,
            "{fn_} vs {}",
            nf.normal
        );
        assert!((d[0].force_on_gear[2].abs() - nf.axial_per_half).abs() < 1e-6 * nf.axial_per_half);
        assert!((d[0].force_on_gear[2] + d[1].force_on_gear[2]).abs() < 1e-9);
    }
}

#[test]
fn axial_float_balances_a_half_phase_error_by_the_closed_form() {
    // A phase error ε of the gear's right half (its teeth turned by ε along the line of
    // action) on axially fixed gears shifts load to the right half: the axial forces no
    // longer cancel. On bushings the bodies float axially until both halves' gaps are
    // equal again: relative shift u = ε / (2 tan β_b) (each half's gap changes by
    // ± tan β_b u), held by the two axial springs in series, so the mean axial resultant
    // is k_ax u / 2 = k_ax ε / (4 tan β_b).
    let eps = 1e-6;
    let ka = 1e6;
    let fixed = run(&case(0.0, 0.1, 1000, "").replace(
        "initial_backlash_fraction = 0.5",
        "initial_backlash_fraction = 0.5\nhalf_phase_error_um = 1.0",
    ));
    let floating_case = case(0.0, 0.1, 1000, "")
        .replace("support = \"revolute\"", "support = \"bushing\"")
        .replace(
            "initial_backlash_fraction = 0.5",
            "initial_backlash_fraction = 0.5\nhalf_phase_error_um = 1.0",
        )
        + &format!("\n[multibody.bushing]\naxial_stiffness_n_per_m = {ka}\n");
    let floating = run(&floating_case);
    let tan_bb = inputs(&floating_case).0.base_helix_angle.tan();
    let want = ka * eps / (4.0 * tan_bb);
    let got = floating.summary.mean_axial_resultant_n.abs();
    // 5 %: the imbalance that holds the springs needs a slightly unequal load split
    // itself (of order want / axial mesh stiffness), and the window holds some ringing.
    assert!(
        (got - want).abs() < 0.05 * want,
        "floating: {got} N vs closed form {want} N"
    );
    // Axially fixed, a 1 µm error (about the elastic approach of a half) moves most of
    // the load to one half: the resultant is tens of times the floating one.
    let fixed_res = fixed.summary.mean_axial_resultant_n.abs();
    assert!(
        fixed_res > 20.0 * got,
        "fixed {fixed_res} N, floating {got} N"
    );
    // Never more than one half's whole axial force (F_t tan β_w over one half alone).
    assert!(fixed_res < 2.0 * fixed.summary.theoretical_forces.axial_per_half_n * 1.05);
}

#[test]
fn contact_damping_at_the_real_approach_removes_the_steady_ringing() {
    // What decides whether the mesh force touches zero after the start-up (validation
    // notes): at 60 rpm the mesh is driven quasi-statically, so the steady fluctuation
    // is the start-up ringing of the contact mode, which Adams' IMPACT leaves almost
    // undamped when the damping ramps in over d_max = 0.1 mm while the approach is
    // ≈ 1 µm. With d_max = 1 µm the damping acts and the ringing is gone.
    let base = case(0.2, 0.2, 4000, "");
    let loose = run(&base);
    let damped = run(&base.replace("penetration_depth_mm = 0.1", "penetration_depth_mm = 0.001"));
    let range = |s: &StartupSummary| s.steady_mesh_force_max_n - s.steady_mesh_force_min_n;
    let (l, d) = (&loose.summary, &damped.summary);
    // Damped: the force stays within 5 % of its mean (266 N) and never separates.
    assert!(range(d) < 0.05 * d.mean_normal_force_n, "{}", range(d));
    assert_eq!(d.separated_fraction, 0.0);
    // Undamped (the Adams default): several times the damped range.
    assert!(range(l) > 5.0 * range(d), "{} vs {}", range(l), range(d));
}
