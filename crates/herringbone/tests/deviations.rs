//! Manufacturing deviations per tooth end to end (issue 17): `[deviations]` →
//! LTCA over the window → 12-DOF `simulate`.

use herringbone::dynamics::SimulateOutcome;
use herringbone::{run, Analysis, Case, Inputs, Outcome};

const PAPER000: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

/// Paper 000's pair, a coarse LTCA, fixed-step RK4, 4 pinion revolutions kept
/// (68 mesh cycles: an integer number of revolutions, so the spectrum has no
/// leakage at the shaft orders), `extra` appended.
fn case(extra: &str, dir: &std::path::Path) -> Case {
    let text = PAPER000
        .replace(
            "method = \"dp54\"",
            "method = \"rk4\"\nsteps_per_period = 200",
        )
        .replace("discard_cycles = 100", "discard_cycles = 34")
        .replace("keep_cycles = 200", "keep_cycles = 68")
        + "\n[stiffness]\npositions = 32\nslices = 16\n"
        + extra;
    Case {
        text,
        file: dir.join("case.toml").display().to_string(),
    }
}

fn simulate(c: &Case) -> SimulateOutcome {
    let inputs = Inputs::from_case(c).unwrap();
    let Outcome { results, .. } = run(&inputs, &Analysis::Simulate).unwrap();
    match results {
        herringbone::Results::Simulate(o) => *o,
        _ => panic!("not a simulate outcome"),
    }
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("hb-dev-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One-sided amplitude of `x` (uniform samples) at `cycles_per_record` cycles
/// over the record (a DFT bin: exact for an integer number of periods).
fn amplitude(x: &[f64], cycles_per_record: f64) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let (mut re, mut im) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let a = 2.0 * std::f64::consts::PI * cycles_per_record * i as f64 / n;
        re += (v - mean) * a.cos();
        im -= (v - mean) * a.sin();
    }
    2.0 * (re * re + im * im).sqrt() / n
}

#[test]
fn all_zero_deviations_equal_the_ideal_run_bit_for_bit() {
    let d = tmp("zero");
    std::fs::write(d.join("p.csv"), "tooth,flank,f_pt_um,f_Ha_um\n3,both,0,0\n").unwrap();
    let ideal = simulate(&case("", &d));
    let zero = simulate(&case(
        "[deviations]\npinion_csv = \"p.csv\"\ngear_runout_um = 0\n",
        &d,
    ));
    assert_eq!(zero.record, ideal.record);
    let mut s = zero.summary.clone();
    s.wall_time_s = ideal.summary.wall_time_s;
    assert_eq!(s, ideal.summary);
}

#[test]
fn one_pinion_pitch_error_gives_a_once_per_revolution_pulse_and_sidebands() {
    let d = tmp("pitch");
    // Flank 6 of the pinion stands 10 µm out (f_pt,6 = +10, f_pt,7 = −10 µm).
    std::fs::write(
        d.join("p.csv"),
        "# one tooth out of position\ntooth,f_pt_um\n6,10\n7,-10\n",
    )
    .unwrap();
    let ideal = simulate(&case("", &d));
    let dev = simulate(&case("[deviations]\npinion_csv = \"p.csv\"\n", &d));
    assert_ne!(dev.record.force, ideal.record.force);
    // 68 kept cycles = 4 pinion revolutions: the pinion order is bin 4, the
    // mesh frequency bin 68, its sidebands bins 64 and 72.
    let f = &dev.record.force[0];
    let fi = &ideal.record.force[0];
    let (a1, a1i) = (amplitude(f, 4.0), amplitude(fi, 4.0));
    let (lo, hi) = (amplitude(f, 64.0), amplitude(f, 72.0));
    let (loi, hii) = (amplitude(fi, 64.0), amplitude(fi, 72.0));
    // The ideal run repeats every mesh cycle: at the shaft orders only the
    // decay of the start-up transient (the supports' slow modes), below 1e-5 of
    // the static force and 1 % of the deviation's lines.
    let f0 = ideal.summary.static_mesh_force_n;
    for (i, d) in [(a1i, a1), (loi, lo), (hii, hi)] {
        assert!(
            i < 1e-5 * f0 && i < 0.01 * d,
            "ideal {i} vs deviation {d} (F0 {f0})"
        );
    }
    // Closed-form estimate of the excitation, in the linear regime (an error
    // small against the elastic approach F/k ≈ 2 µm: 0.2 µm): to first order
    // the loaded TE changes by −a_n s₆(t), s₆ the load share of the pair with
    // tooth 6 and a_n = cos β_b cos α_t a the position error along the normal.
    // The shares of the passing pairs add up to 1 at every instant, so one
    // pair's share integrates to one mesh period T_m over its passage: the
    // once-per-revolution pulse has area a_n T_m, and its Fourier amplitude at
    // the pinion frequency f_p = f_m / z₁ is 2 a_n / z₁ · |sinc(π ε / z₁)| for a
    // share of constant height 1/ε over ε cycles (ε the loaded contact ratio).
    // The window tables must give that within 10 % (the share is not a box, and
    // pairs at the ends of the zone change their contact by second order).
    let inputs = Inputs::from_case(&case("", &d)).unwrap();
    let pair = inputs.pair().unwrap();
    let (cycle, model) = herringbone::contact::PeriodModel::new(pair, &inputs.stiffness).unwrap();
    let small = 0.2e-6;
    let mut dv = herringbone::geometry::deviation::PairDeviations::zero(17, 44);
    for h in 0..2 {
        dv.pinion.halves[h][5].f_pt = small;
        dv.pinion.halves[h][6].f_pt = -small;
    }
    let period = model.evaluate(&dv, 17).unwrap();
    let n = cycle.positions;
    let te: Vec<f64> = (0..17 * n)
        .map(|i| period.halves[0].loaded_te[i] - cycle.halves[0].loaded_te[i % n])
        .collect();
    let a_n = pair.base_helix_angle.cos() * pair.pinion.transverse_pressure_angle.cos() * small;
    let eps = cycle.halves[0].loaded_contact_ratio;
    let x = std::f64::consts::PI * eps / 17.0;
    let want = 2.0 * a_n / 17.0 * (x.sin() / x).abs();
    let got = amplitude(&te, 1.0);
    assert!(
        (got / want - 1.0).abs() < 0.1,
        "TE at f_p {got:e} vs closed form {want:e}"
    );
    // The pulse area (time integral below the baseline, in mesh periods).
    let base = te.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let area: f64 = te.iter().map(|v| v - base).sum::<f64>() / n as f64;
    assert!((area / a_n + 1.0).abs() < 0.1, "area {area:e} vs {a_n:e}");
    let a_n = a_n * 10e-6 / small;
    // The dynamic mesh force carries the pinion order and its sidebands
    // around the mesh frequency: below the first mode the quasi-static force
    // change is the mesh stiffness times the TE change shared with the
    // supports — at least 1 % of k̄ a_n/z₁ each.
    let kbar = 1.5e9;
    let floor = 0.01 * kbar * a_n / 17.0;
    assert!(
        a1 > floor && lo > floor && hi > floor,
        "{a1} {lo} {hi} vs {floor}"
    );
    // And the summary says where they are, labelled by shaft order.
    assert!(!dev.summary.mesh_harmonics.is_empty());
}

#[test]
fn runout_gives_a_once_per_revolution_modulation() {
    let d = tmp("runout");
    let ideal = simulate(&case("", &d));
    let dev = simulate(&case("[deviations]\npinion_runout_um = 20\n", &d));
    let f = &dev.record.force[0];
    // Runout moves every pair alike: a TE e(t) = −cos β_b e cos(2π f_p t),
    // e = F_r/2 = 10 µm, once per pinion revolution (bin 4 of 4 revolutions),
    // nothing at two revolutions' period beyond its harmonics' leakage.
    let a1 = amplitude(f, 4.0);
    let a_half = amplitude(f, 2.0);
    assert!(a1 > 100.0 * a_half, "{a1} vs {a_half}");
    // The ideal run: only the start-up transient's decay (see above).
    assert!(amplitude(&ideal.record.force[0], 4.0) < 0.01 * a1);
}

#[test]
fn bad_csv_is_an_input_error_naming_file_line_and_key() {
    let d = tmp("bad");
    std::fs::write(d.join("p.csv"), "tooth,f_pt_um\n1,2\n2,x\n").unwrap();
    let e = Inputs::from_case(&case("[deviations]\npinion_csv = \"p.csv\"\n", &d)).unwrap_err();
    assert!(e.is_input());
    let m = e.to_string();
    assert!(
        m.contains("deviations.pinion_csv") && m.contains("p.csv:3") && m.contains("f_pt_um"),
        "{m}"
    );
    let e =
        Inputs::from_case(&case("[deviations]\npinion_csv = \"missing.csv\"\n", &d)).unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("deviations.pinion_csv"),
        "{e}"
    );
}

/// The dynamic-factor check (docs/validation.md "Deviations: the dynamic-factor
/// check"): a pinion flank 10 µm out of position, four times the static
/// deflection (≈ 2.4 µm per half), so that its pair takes the load alone when
/// it enters. With the LTCA's secant stiffness k′ = F/(δ′ − δ₀′) (session 5) the
/// excitation e jumped by the 10 µm within one LTCA step and the mesh damper
/// turned the jump into a force spike whose height grew with the LTCA
/// resolution. With the tangent stiffness and the branch-free rate the peak is
/// a property of the gearbox: 32 and 64 LTCA positions give the same dynamic
/// factor within 10 % (measured: 2.060 and 2.089; the secant split of session 5
/// gave 1.785 and 2.145, 17 % apart, and fails this test), and
/// the peak stays below the rigid-gear bound F + k_pair,max cb ca a with
/// k_pair,max ≤ the ideal mesh stiffness's maximum (the pair alone cannot be
/// stiffer than the whole mesh) amplified by at most 2 (an undamped step).
#[test]
fn dynamic_factor_of_a_standing_out_tooth_does_not_depend_on_the_ltca_resolution() {
    let d = tmp("kv");
    std::fs::write(d.join("p.csv"), "tooth,f_pt_um\n6,10\n7,-10\n").unwrap();
    let extra = "[deviations]\npinion_csv = \"p.csv\"\n";
    let coarse = simulate(&case(extra, &d));
    let mut fine = case(extra, &d);
    fine.text = fine.text.replace("positions = 32", "positions = 64");
    let fine = simulate(&fine);
    let (kc, kf) = (coarse.summary.dynamic_factor, fine.summary.dynamic_factor);
    assert!(
        (kc - kf).abs() < 0.1 * kf,
        "K_v {kc} (32 positions) vs {kf} (64 positions)"
    );
    // Rigid bound: static force plus the whole mesh's stiffness times the
    // normal flank offset (cos β_b cos α_t a ≤ a), doubled for an undamped step.
    let f0 = fine.summary.static_mesh_force_n;
    let kmax = 1.5e9 * 1.1; // the case's mesh stiffness per half, +10 %
    let bound = f0 + 2.0 * kmax * 10e-6;
    assert!(
        fine.summary.max_dynamic_mesh_force_n < bound,
        "peak {} N above the rigid step bound {bound} N",
        fine.summary.max_dynamic_mesh_force_n
    );
}

/// Said, not silent: analyses that run the ideal mesh although the case has
/// deviations record (and print) that they ignored them; the lumped simulate
/// and the multibody start-up, which use them, do not (the start-up says how).
#[test]
fn analyses_that_ignore_deviations_say_so() {
    let d = tmp("ignored");
    std::fs::write(d.join("p.csv"), "tooth,f_pt_um\n6,10\n7,-10\n").unwrap();
    let c = case("[deviations]\npinion_csv = \"p.csv\"\n", &d);
    let inputs = Inputs::from_case(&c).unwrap();
    let said = |a: &Analysis| herringbone::stages::deviations_ignored(&inputs, a);
    let modal = run(&inputs, &Analysis::Modal).unwrap();
    assert!(modal
        .assumptions
        .iter()
        .any(|a| a.key == "deviations" && a.value == "ignored by modal"));
    assert!(said(&Analysis::Simulate).is_none());
    for a in [Analysis::Impact, Analysis::Stiffness] {
        assert!(said(&a).is_some_and(|x| x.value.starts_with("ignored by")));
    }
    // The multibody start-up: the same case with `model.kind = "multibody"`.
    let mb = PAPER000_MB.replace("[pinion]", "[deviations]\npinion_runout_um = 5\n\n[pinion]");
    let mb = Inputs::from_case(&Case {
        text: mb,
        file: d.join("mb.toml").display().to_string(),
    })
    .unwrap();
    // It takes them (each tooth's flank offsets in its contact) and says how.
    assert!(herringbone::stages::deviations_ignored(&mb, &Analysis::Simulate).is_none());
    let x = herringbone::stages::multibody_deviation_assumption(&mb, &Analysis::Simulate).unwrap();
    assert_eq!(x.key, "deviations.multibody");
    assert!(x.value.contains("pitch, profile, helix and runout"));
    assert!(
        herringbone::stages::multibody_deviation_assumption(&inputs, &Analysis::Simulate).is_none()
    );
    // Without deviations nothing is said.
    let ideal = Inputs::from_case(&case("", &d)).unwrap();
    assert!(herringbone::stages::deviations_ignored(&ideal, &Analysis::Modal).is_none());
}

const PAPER000_MB: &str = include_str!("../../../examples/paper001_multibody.toml");

/// Issue 17 item 2: with the impact stage's pulse, a tooth standing out changes
/// the mesh-in impact of the cycles its pair takes part in, by the force the
/// impact stage gives at that cycle's mesh-in deflection, and no other cycle's.
#[test]
fn a_standing_out_tooth_changes_only_its_cycles_impact_by_the_impact_stage_force() {
    use herringbone::dynamics::cycle_pulse::CyclePulse;
    let d = tmp("impact");
    let text = |extra: &str| {
        let mut c = case(extra, &d);
        c.text = c
            .text
            .replace("impact = \"half_sine\"", "impact = \"impact\"");
        c
    };
    let inputs = Inputs::from_case(&text("")).unwrap();
    let pair = inputs.pair().unwrap();
    let (cycle, model) = herringbone::contact::PeriodModel::new(pair, &inputs.stiffness).unwrap();
    let ia =
        herringbone::impact::analyse_cycle(pair, Some(&cycle), &inputs.stiffness, &inputs.impact)
            .unwrap();
    // Pinion tooth 6 (index 5) 2 µm out of position (f_pt,6 = +2, f_pt,7 = −2 µm),
    // about the ideal mesh-in deflection (≈ 2 µm) itself.
    let a = 2e-6;
    let mut dv = herringbone::geometry::deviation::PairDeviations::zero(17, 44);
    for h in 0..2 {
        dv.pinion.halves[h][5].f_pt = a;
        dv.pinion.halves[h][6].f_pt = -a;
    }
    let period = model.evaluate(&dv, 17).unwrap();
    let stagger = inputs.stiffness.stagger.rem_euclid(1.0);
    let (cp, note) = CyclePulse::new(pair, &ia, &cycle, &period, stagger).unwrap();
    assert!(note.contains("per tooth pair"), "{note}");
    let eps = cycle.halves[0].loaded_contact_ratio;
    for h in 0..2 {
        let f0 = ia.halves[h].pulse.peak_force;
        assert!(f0 > 0.0);
        let mut changed = Vec::new();
        for c in 0..17 {
            // The impact stage itself at this cycle's deflection.
            let mut states = [ia.halves[0].state, ia.halves[1].state];
            states[h].normal_deflection = cp.deflection[h][c];
            let exact = herringbone::impact::analyse(pair, states, &ia.options).unwrap();
            let want = exact.halves[h].pulse.peak_force / f0;
            // 33 interpolation nodes over the window's deflection range: the
            // linear interpolation error of the smooth F_s(δ) is below 0.5 %.
            let s = cp.scale[h][c];
            assert!(
                (s - want).abs() <= 5e-3 * want.max(1e-3),
                "half {h} cycle {c}: factor {s} vs impact stage {want}"
            );
            // Unaffected cycles differ by rounding only (the mean-free pitch
            // positions move every tooth by a/17 alike).
            if (s - 1.0).abs() > 1e-9 {
                changed.push(c);
            }
        }
        // The tooth enters at cycle 5 and stays in the zone for ⌈ε⌉ cycles
        // after (loaded contact ratio ε): only those cycles' pulses change.
        let last = 5 + eps.ceil() as usize;
        assert!(changed.contains(&5), "half {h}: changed {changed:?}");
        assert!(
            changed.iter().all(|&c| (5..=last).contains(&c)),
            "half {h}: changed {changed:?}, tooth in the zone at cycles 5..={last}"
        );
        // And by a noticeable amount at the tooth's own mesh-in.
        assert!((cp.scale[h][5] - 1.0).abs() > 0.05, "{:?}", cp.scale[h]);
    }
    // The run applies them and says so (a note and an assumption).
    std::fs::write(d.join("p.csv"), "tooth,f_pt_um\n6,2\n7,-2\n").unwrap();
    let with = text("[deviations]\npinion_csv = \"p.csv\"\n");
    let said = herringbone::stages::deviation_impact_assumption(
        &Inputs::from_case(&with).unwrap(),
        &Analysis::Simulate,
    );
    assert!(said.is_some_and(|a| a.value.starts_with("per tooth pair")));
    let given = Inputs::from_case(&case("[deviations]\npinion_csv = \"p.csv\"\n", &d)).unwrap();
    assert!(
        herringbone::stages::deviation_impact_assumption(&given, &Analysis::Simulate).is_none()
    );
    let out = simulate(&with);
    assert!(
        out.notes
            .iter()
            .any(|n| n.contains("mesh-in impact per tooth pair")),
        "{:?}",
        out.notes
    );
}
