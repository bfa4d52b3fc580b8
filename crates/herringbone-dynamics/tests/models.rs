//! Invariants and closed-form checks of the lumped models.

use herringbone_dynamics::excitation::MeshInPulse;
use herringbone_dynamics::modal::{self, linearize12, linearize_torsional};
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{run_record, run_rms, Atol, GearModel, Method, RunSettings};
use herringbone_dynamics::six::{Model6, ModelTorsional, SixOptions};
use herringbone_dynamics::twelve::{backlash, Model12, Params12};
use herringbone_ode::rk::{dp54_sampled, Dp54, Dp54Options};
use herringbone_ode::OdeSystem;

mod common;
use common::{bench_params, undamped, CASE};

fn rk4(discard: u32, keep: u32) -> RunSettings {
    RunSettings {
        discard_cycles: discard,
        keep_cycles: keep,
        samples_per_period: 100,
        locate_switching: false,
        method: Method::Rk4 {
            steps_per_period: 200,
        },
    }
}

#[test]
fn dead_zone_is_symmetric_and_zero_inside() {
    let b = 1e-6;
    for i in -300..=300 {
        let d = i as f64 * 1e-8;
        assert_eq!(backlash(-d, b), -backlash(d, b), "d = {d}");
        if d.abs() <= b {
            assert_eq!(backlash(d, b), 0.0);
        } else {
            assert!((backlash(d, b).abs() - (d.abs() - b)).abs() < 1e-20);
        }
    }
}

#[test]
fn undamped_linear_12dof_conserves_energy() {
    // No damping, no backlash, constant stiffness, no torque or impact: linear and
    // conservative, E = ½ vᵀMv + ½ qᵀKq with K the linearised stiffness (exact here).
    let mut p = bench_params();
    undamped(&mut p);
    p.half_backlash_m = 0.0;
    let k0 = p.k_mean();
    p.k_table = vec![k0; 16];
    p.T_p = 0.0;
    p.T_g = 0.0;
    p.impact = MeshInPulse::None;
    let lin = linearize12(&p);
    let mut m = Model12::new(p).unwrap();
    let n = 12;
    let energy = |y: &[f64]| {
        let mut e = 0.0;
        for i in 0..n {
            e += 0.5 * lin.mass[i] * y[n + i] * y[n + i];
            for j in 0..n {
                e += 0.5 * y[i] * lin.stiffness[i * n + j] * y[j];
            }
        }
        e
    };
    let mut y0 = vec![0.0; 24];
    y0[0] = 1e-6;
    y0[4] = -5e-7;
    y0[8] = 2e-5;
    y0[13] = 1e-3;
    let e0 = energy(&y0);
    let mut s = Dp54::new(
        24,
        Dp54Options {
            rtol: 1e-10,
            atol: m.default_atol(1e-16),
            ..Default::default()
        },
    )
    .unwrap();
    let mut worst = 0.0f64;
    let samples: Vec<f64> = (1..=200).map(|k| k as f64 * 1e-4).collect();
    dp54_sampled(&mut s, &mut m, 0.0, &y0, 0.02, samples, |_, _, y| {
        worst = worst.max(((energy(y) - e0) / e0).abs());
    })
    .unwrap();
    // rtol 1e-10 per step over ~10⁴ steps: energy held to ~1e-7 relative.
    assert!(worst < 1e-6, "relative energy drift {worst}");
}

#[test]
fn torsional_harmonic_response_matches_closed_form() {
    // Linear torsional model (constant k, b = 0, no impact) forced by a TE
    // e(t) = e sin ωt at the mesh frequency: m_e ẍ + cb² c ẋ + cb² k x = F₀ + cb (c ė + k e).
    // Steady state: X = cb (k + iωc) e / (cb² k − m_e ω² + iω cb² c); RMS(ẍ) = ω²|X|/√2.
    let mut p = bench_params();
    let k0 = p.k_mean();
    p.k_table = vec![k0; 8];
    p.half_backlash_m = 0.0;
    p.impact = MeshInPulse::None;
    let e = 1e-6;
    let cb = p.beta_1_rad.cos();
    let w = 2.0 * std::f64::consts::PI / p.mesh_period_s;
    let mut m = ModelTorsional::new(p.clone(), e).unwrap();
    let me = m.equivalent_mass();
    let (re_n, im_n) = (cb * k0 * e, cb * w * p.c_m * e);
    let (re_d, im_d) = (cb * cb * k0 - me * w * w, w * cb * cb * p.c_m);
    let x = ((re_n * re_n + im_n * im_n) / (re_d * re_d + im_d * im_d)).sqrt();
    let expected = w * w * x / 2f64.sqrt();
    let r = run_rms(
        &mut m,
        &RunSettings {
            discard_cycles: 200,
            keep_cycles: 50,
            samples_per_period: 100,
            locate_switching: false,
            method: Method::Rk4 {
                steps_per_period: 400,
            },
        },
    )
    .unwrap();
    // RK4 at 400 steps per period: phase/amplitude error ~ (ωh)⁴ ≈ 6e-9; the
    // transient (ζ ≈ 0.1 of the ~1.7 kHz mode) is gone after 200 cycles. 1e-6.
    assert!(
        (r.rms_mesh_acceleration / expected - 1.0).abs() < 1e-6,
        "{} vs {expected}",
        r.rms_mesh_acceleration
    );
}

#[test]
fn symmetric_halves_keep_y_theta_equal_and_z_antisymmetric() {
    let mut m = Model12::new(bench_params()).unwrap();
    let (rec, _) = run_record(&mut m, &rk4(0, 20)).unwrap();
    let dim = 24;
    for row in rec.poincare_states.chunks(dim) {
        for (a, b) in [(0, 6), (2, 8), (3, 9), (5, 11)] {
            assert_eq!(
                row[a].to_bits(),
                row[b].to_bits(),
                "y/θ halves differ: {} vs {}",
                row[a],
                row[b]
            );
            assert_eq!(row[12 + a].to_bits(), row[12 + b].to_bits());
        }
        for (a, b) in [(1, 7), (4, 10)] {
            assert_eq!(
                row[a].to_bits(),
                (-row[b]).to_bits(),
                "z not antisymmetric: {} vs {}",
                row[a],
                row[b]
            );
        }
    }
    // Stagger breaks the symmetry.
    let mut p = bench_params();
    p.stagger = 0.5;
    let mut m = Model12::new(p).unwrap();
    let (rec, _) = run_record(&mut m, &rk4(0, 5)).unwrap();
    let last = &rec.poincare_states[rec.poincare_states.len() - dim..];
    assert!((last[0] - last[6]).abs() > 1e-12);
}

#[test]
fn right_half_table_equal_to_the_left_changes_nothing_and_a_shifted_one_equals_stagger() {
    let dim = 24;
    let base = bench_params();
    let run = |p: Params12| {
        let mut m = Model12::new(p).unwrap();
        let (rec, _) = run_record(&mut m, &rk4(0, 5)).unwrap();
        rec.poincare_states[rec.poincare_states.len() - dim..].to_vec()
    };
    let plain = run(base.clone());
    let mut same = base.clone();
    same.k_table_right = base.k_table.clone();
    same.impact_right = Some(base.impact.clone());
    // Same table through the other path: the same arithmetic, bit for bit.
    assert_eq!(plain, run(same));
    // A right table rotated by half the samples is a stagger of exactly 0.5 when
    // the table has an even length (the lookup interpolates the same samples);
    // the impact pulse is staggered alike by giving none (so it stays unstaggered
    // in one run) — compare with the pulse removed.
    let n = base.k_table.len();
    assert_eq!(n % 2, 0, "bench table length is even");
    let mut rot = base.clone();
    rot.impact = MeshInPulse::None;
    let mut staggered = rot.clone();
    staggered.stagger = 0.5;
    rot.k_table_right = (0..n).map(|j| base.k_table[(j + n / 2) % n]).collect();
    let (a, b) = (run(rot), run(staggered));
    for (x, y) in a.iter().zip(&b) {
        // Phase arithmetic differs by one rounding in the fraction: tiny.
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-12), "{x} vs {y}");
    }
}

#[test]
fn six_dof_equals_twelve_dof_without_axial_coupling() {
    let p = bench_params();
    let s = rk4(20, 20);
    let mut m12 = Model12::new(p.clone()).unwrap().without_axial_coupling();
    let mut m6 = Model6::new(p, SixOptions::default()).unwrap();
    let (r12, _) = run_record(&mut m12, &s).unwrap();
    let (r6, _) = run_record(&mut m6, &s).unwrap();
    let scale = r12
        .mesh_acceleration
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    for (a, b) in r12.mesh_acceleration.iter().zip(&r6.mesh_acceleration) {
        // Same equations summed over two identical halves: rounding only.
        assert!((a - b).abs() < 1e-9 * scale, "{a} vs {b}");
    }
    for (a, b) in r12.force[0].iter().zip(&r6.force[0]) {
        assert!((a - b).abs() < 1e-9 * 1e4, "{a} vs {b}");
    }
    // With the axial coupling the 12-DOF answer is different (the test can fail).
    let mut m12a = Model12::new(bench_params()).unwrap();
    let (ra, _) = run_record(&mut m12a, &s).unwrap();
    let diff = ra
        .mesh_acceleration
        .iter()
        .zip(&r6.mesh_acceleration)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(diff > 1e-3 * scale);
}

#[test]
fn two_dof_torsional_modes_match_closed_form() {
    let p = bench_params();
    let lin = linearize_torsional(&p);
    let modes = modal::modes(&lin).unwrap();
    let (a, c, d) = (lin.stiffness[0], -lin.stiffness[1], lin.stiffness[3]);
    let (ip, ig) = (lin.mass[0], lin.mass[1]);
    // I_p I_g ω⁴ − (a I_g + d I_p) ω² + (a d − c²) = 0.
    let bq = a * ig + d * ip;
    let disc = (bq * bq - 4.0 * ip * ig * (a * d - c * c)).sqrt();
    let w1 = ((bq - disc) / (2.0 * ip * ig)).sqrt() / (2.0 * std::f64::consts::PI);
    let w2 = ((bq + disc) / (2.0 * ip * ig)).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(
        (modes[0].frequency_hz / w1 - 1.0).abs() < 1e-9,
        "{} vs {w1}",
        modes[0].frequency_hz
    );
    assert!(
        (modes[1].frequency_hz / w2 - 1.0).abs() < 1e-9,
        "{} vs {w2}",
        modes[1].frequency_hz
    );
    assert!(modes.iter().all(|m| m.kind == modal::DofKind::Torsional));
}

#[test]
fn twelve_dof_modes_match_bench_readme() {
    // ../shared/bench/README.md, note 6, quoted to the nearest Hz. These are the
    // undamped modes: ten of twelve agree to the quoting (within 0.6 Hz); the 7th
    // and 8th (axial, close together) read 1078.2 and 1261.7 against 1084 and 1254
    // (±0.6 %), because the README lists |λ|/2π of the damped state matrix, where
    // the non-proportional damping pushes the two close modes apart (reproduced
    // exactly by `damped_modes_of_the_bench_case_are_the_readme_list`). Hence
    // max(0.6 Hz, 0.7 %) here. See docs/validation.md.
    let want = [
        53.0, 82.0, 109.0, 676.0, 705.0, 807.0, 1084.0, 1254.0, 1348.0, 2089.0, 3640.0, 3696.0,
    ];
    let modes = modal::modes(&linearize12(&bench_params())).unwrap();
    for (m, w) in modes.iter().zip(want) {
        assert!(
            (m.frequency_hz - w).abs() < (0.6f64).max(7e-3 * w),
            "{} vs {w}",
            m.frequency_hz
        );
    }
}

#[test]
fn dp54_and_rk4_agree_on_torsional_and_six_dof() {
    // Both integrators on the nonlinear 6-DOF and torsional models: the RMS agrees
    // to well within 0.1 % (integration error only).
    let p = bench_params();
    let s_rk = rk4(50, 50);
    let s_dp = RunSettings {
        method: Method::Dp54 {
            rtol: 1e-7,
            atol: Atol::Scale(1e-13),
        },
        ..s_rk.clone()
    };
    let a = run_rms(
        &mut Model6::new(p.clone(), SixOptions::default()).unwrap(),
        &s_rk,
    )
    .unwrap();
    let b = run_rms(
        &mut Model6::new(p.clone(), SixOptions::default()).unwrap(),
        &s_dp,
    )
    .unwrap();
    assert!(
        (a.rms_mesh_acceleration / b.rms_mesh_acceleration - 1.0).abs() < 1e-3,
        "{a:?} {b:?}"
    );
    let a = run_rms(&mut ModelTorsional::new(p.clone(), 0.0).unwrap(), &s_rk).unwrap();
    let b = run_rms(&mut ModelTorsional::new(p, 0.0).unwrap(), &s_dp).unwrap();
    assert!(
        (a.rms_mesh_acceleration / b.rms_mesh_acceleration - 1.0).abs() < 1e-3,
        "{a:?} {b:?}"
    );
    assert!(a.rms_mesh_acceleration > 1.0);
}

#[test]
fn lumped_validation_names_keys() {
    let bad = CASE.replace("k_table_n = 256", "k_table_n = 255");
    // [lumped] is validated when the case is read.
    let e = DynamicsSettings::from_case(&bad, "b.toml").unwrap_err();
    assert!(e.to_string().contains("lumped.k_table_n"), "{e}");
    let bad = CASE.replace("m_p = ", "m_p = -");
    // [lumped] is validated when the case is read.
    let e = DynamicsSettings::from_case(&bad, "b.toml").unwrap_err();
    assert!(e.to_string().contains("lumped.m_p"), "{e}");
    let bad = CASE.replace("method = \"dp54\"", "method = \"euler\"");
    let e = DynamicsSettings::from_case(&bad, "b.toml").unwrap_err();
    assert!(e.to_string().contains("run.method"), "{e}");
    let bad = CASE
        .replace("steps_per_period = 200", "steps_per_period = 150")
        .replace("method = \"dp54\"", "method = \"rk4\"");
    let e = DynamicsSettings::from_case(&bad, "b.toml").unwrap_err();
    assert!(e.to_string().contains("run.steps_per_period"), "{e}");
}

#[test]
fn solver_failure_is_reported_with_time() {
    // RK4 with 2 steps per mesh period is unstable for the 3.7 kHz mode.
    let mut m = Model12::new(bench_params()).unwrap();
    let s = RunSettings {
        samples_per_period: 1,
        method: Method::Rk4 {
            steps_per_period: 2,
        },
        ..rk4(200, 10)
    };
    let e = run_rms(&mut m, &s).unwrap_err();
    assert!(matches!(e, herringbone_core::Error::Solver { .. }), "{e:?}");
    let _ = m.dim();
}

#[test]
fn damped_modes_of_the_bench_case_are_the_readme_list() {
    // ../shared/bench/README.md note 6 lists 53, 82, 109, 676, 705, 807, 1084,
    // 1254, 1348, 2089, 3640, 3696 Hz. They are |λ|/2π of the damped state matrix
    // (ζ = 0.1 on every element, non-proportional): rounded to the Hz as printed,
    // all twelve agree. The undamped 7th and 8th (1078.2, 1261.7) do not.
    let p = bench_params();
    let lin = linearize12(&p);
    let dm = modal::damped_modes(&lin, &modal::damping12(&p)).unwrap();
    // Underdamped pairs only (ζ < 1): there are exactly twelve.
    let under: Vec<_> = dm.iter().filter(|m| m.damped_frequency_hz > 0.0).collect();
    assert_eq!(under.len(), 12);
    let readme = [
        53.0, 82.0, 109.0, 676.0, 705.0, 807.0, 1084.0, 1254.0, 1348.0, 2089.0, 3640.0, 3696.0,
    ];
    for (m, r) in under.iter().zip(readme) {
        assert_eq!(m.frequency_hz.round(), r, "{m:?}");
    }
    let und = modal::modes(&lin).unwrap();
    assert!((und[6].frequency_hz - 1078.2).abs() < 0.1);
    assert!((und[7].frequency_hz - 1261.7).abs() < 0.1);
}

#[test]
fn damped_modes_closed_forms() {
    // One DOF: λ = −ζω ± iω√(1 − ζ²), so |λ| = ω and −Re λ/|λ| = ζ exactly.
    let (m, k, zeta): (f64, f64, f64) = (2.0, 8.0e6, 0.07);
    let c = 2.0 * zeta * (k * m).sqrt();
    let sys = modal::LinearSystem {
        names: vec!["x"],
        kinds: vec![modal::DofKind::Lateral],
        mass: vec![m],
        stiffness: vec![k],
    };
    let d = modal::damped_modes(&sys, &[c]).unwrap();
    let w = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    assert!((d[0].frequency_hz / w - 1.0).abs() < 1e-12);
    assert!((d[0].damping_ratio - zeta).abs() < 1e-12);
    assert!((d[0].damped_frequency_hz / (w * (1.0 - zeta * zeta).sqrt()) - 1.0).abs() < 1e-12);
    // Proportional damping C = βK leaves |λ| at the undamped ω of every mode.
    let p = bench_params();
    let lin = linearize12(&p);
    let beta = 1e-6;
    let cmat: Vec<f64> = lin.stiffness.iter().map(|v| beta * v).collect();
    let dm = modal::damped_modes(&lin, &cmat).unwrap();
    let und = modal::modes(&lin).unwrap();
    for (a, b) in dm.iter().zip(&und) {
        // The non-symmetric 24 × 24 eigensolver is backward stable: errors of about
        // ε‖A‖ with ‖A‖ ~ 1e9 s⁻², ~1e-7 relative for the low modes (measured 6e-8
        // at 109 Hz). 1e-6.
        assert!(
            (a.frequency_hz / b.frequency_hz - 1.0).abs() < 1e-6,
            "{a:?} {b:?}"
        );
    }
}
