//! Each lane of a batch equals the scalar path bit for bit (tolerance 0: the
//! lanes perform the scalar operations in the scalar order, and the orbits of a
//! bifurcation sweep are chaotic, so anything but identity would be visible only
//! by luck). Compared: the whole record (every channel at every sample and the
//! Poincaré states), the spectra, the Poincaré section and every summary field
//! but `wall_time_s`; errors compare equal as values.

use super::*;
use crate::simulate::simulate;

const BENCH: &str = include_str!("../../../../examples/bench_12dof_lumped.toml");

/// The bench case on fixed-step RK4, short, with `edits` (line replacements)
/// and `extra` keys appended to `[lumped]` (its last section).
fn case(edits: &[(&str, &str)], extra: &str) -> DynamicsSettings {
    let mut t = BENCH
        .replace("method = \"dp54\"", "method = \"rk4\"")
        .replace("discard_cycles = 100", "discard_cycles = 30")
        .replace("keep_cycles = 200", "keep_cycles = 20");
    for (a, b) in edits {
        assert!(t.contains(a), "{a}");
        t = t.replace(a, b);
    }
    t.push_str(extra);
    DynamicsSettings::from_case(&t, "bench.toml").unwrap()
}

const PERIOD: &str = "mesh_period_s = 0.0017647058823529412";

/// The bench case at `rpm` (mesh period scaled from 2000 rpm; the impact pulse
/// keeps its width in seconds).
fn at_speed(rpm: f64, edits: &[(&str, &str)], extra: &str) -> DynamicsSettings {
    let line = format!("mesh_period_s = {}", 0.0017647058823529412 * 2000.0 / rpm);
    let mut e: Vec<(&str, &str)> = vec![(PERIOD, line.as_str())];
    e.extend_from_slice(edits);
    case(&e, extra)
}

fn same(a: &SimulateOutcome, b: &SimulateOutcome) {
    assert_eq!(a.record, b.record);
    assert_eq!(a.spectra, b.spectra);
    assert_eq!(a.poincare, b.poincare);
    assert_eq!((&a.notes, &a.warnings), (&b.notes, &b.warnings));
    let mut sa = a.summary.clone();
    sa.wall_time_s = b.summary.wall_time_s;
    assert_eq!(sa, b.summary);
    assert_eq!(
        (&a.settings, a.half_backlash_m),
        (&b.settings, b.half_backlash_m)
    );
}

/// Batch `cases` and compare each with its scalar run.
fn check(cases: &[DynamicsSettings]) -> Vec<Result<SimulateOutcome>> {
    let up = Upstream::default();
    let bc: Vec<BatchCase> = cases
        .iter()
        .map(|s| BatchCase {
            pair: None,
            up: &up,
            settings: s,
        })
        .collect();
    let got = simulate_batch(&bc);
    assert_eq!(got.len(), cases.len());
    for (s, g) in cases.iter().zip(&got) {
        match (simulate(None, &up, s), g) {
            (Ok(a), Ok(b)) => same(&a, b),
            (Err(a), Err(b)) => assert_eq!(&a, b),
            (a, b) => panic!("scalar {:?} vs batch {:?}", a.err(), b.as_ref().err()),
        }
    }
    got
}

#[test]
fn four_speeds_equal_scalar_bit_for_bit() {
    // 1200–3400 rpm: below, at and above the bench speed; the faster ones lose
    // contact for part of the period (the dead zone's branches are exercised).
    let cases: Vec<_> = [1200.0, 2000.0, 2700.0, 3400.0]
        .iter()
        .map(|&r| at_speed(r, &[], ""))
        .collect();
    let got = check(&cases);
    let loss: Vec<f64> = got
        .iter()
        .map(|r| r.as_ref().unwrap().summary.contact_loss_fraction)
        .collect();
    assert!(loss.iter().any(|&l| l > 0.0), "{loss:?}");
}

#[test]
fn partial_batch_and_mixed_excitations() {
    // Three cases (a padded lane), one with a stagger of the right half (the
    // halves then differ in that lane only) and one with a larger backlash
    // reaching the dead zone's other branch, and a stronger impact.
    let cases = vec![
        at_speed(1800.0, &[], ""),
        at_speed(
            2200.0,
            &[(
                "kind = \"12dof\"",
                "kind = \"12dof\"\nstagger_fraction = 0.3",
            )],
            "",
        ),
        at_speed(
            2600.0,
            &[
                ("half_backlash_m = 1e-06", "half_backlash_m = 2e-06"),
                ("Fs_peak_N = 6000.0", "Fs_peak_N = 15000.0"),
            ],
            "",
        ),
    ];
    check(&cases);
}

/// The bench case at `rpm` on 10 RK4 steps (and samples) per period.
fn coarse(rpm: &[f64]) -> Vec<DynamicsSettings> {
    let e = [
        ("steps_per_period = 200", "steps_per_period = 10"),
        ("samples_per_period = 100", "samples_per_period = 10"),
    ];
    rpm.iter().map(|&r| at_speed(r, &e, "")).collect()
}

#[test]
fn a_lane_that_blows_up_fails_as_the_scalar_run_does() {
    // 10 steps per period: RK4 is stable (ω_max h < 2.78, top mode 3.7 kHz)
    // only at the shorter mesh periods; the slow lanes diverge and must fail
    // with the scalar path's error (same time, state, reason), the others not.
    let got = check(&coarse(&[500.0, 1000.0, 4000.0, 8000.0]));
    assert!(
        got[0].is_err() && got[3].is_ok(),
        "{:?}",
        got[0].as_ref().err()
    );
}

#[test]
fn unsupported_cases_are_named_and_refused() {
    let dp = case(&[("method = \"rk4\"", "method = \"dp54\"")], "");
    assert!(unsupported(&dp).unwrap().contains("run.method = \"dp54\""));
    let located = case(
        &[(
            "method = \"rk4\"",
            "method = \"rk4\"\nlocate_switching = true",
        )],
        "",
    );
    assert!(unsupported(&located).unwrap().contains("locate_switching"));
    let ok = case(&[], "");
    assert_eq!(unsupported(&ok), None);
    // A dp54 case in a batch is that case's error; the others still run.
    let up = Upstream::default();
    let bc = [&ok, &dp, &ok].map(|s| BatchCase {
        pair: None,
        up: &up,
        settings: s,
    });
    let r = simulate_batch(&bc);
    assert!(r[0].is_ok() && r[1].is_err() && r[2].is_ok());
    // Another grid does not share the batch either.
    let other = case(&[("keep_cycles = 20", "keep_cycles = 21")], "");
    let r = simulate_batch(&[
        bc[0],
        BatchCase {
            settings: &other,
            ..bc[0]
        },
    ]);
    assert!(r[0].is_ok() && r[1].is_err());
}

#[test]
fn table_pairs_read_the_scalar_table_bit_for_bit() {
    // The batch reads (k_i, k_{i+1} − k_i) formed once and clamps the index in
    // floating point; the scalar `at_fraction_fma` subtracts at every call and
    // clamps an i32. Tolerance 0: the same IEEE operations on the same values.
    // Tables of 2, 5, 64 and 7 samples with values of mixed magnitude (the
    // subtraction rounds), read at phases that cover every interval, its ends
    // and the wrap to k_0, plain and fused.
    use crate::excitation::{phase_fraction0, MeshInPulse, PhaseTable, Pulse};
    let lens = [2usize, 5, 64, 7];
    let tables: Vec<PhaseTable> = lens
        .iter()
        .map(|&n| {
            let v: Vec<f64> = (0..n)
                .map(|i| 3.1e8 * (1.0 + 0.37 * (i as f64 * 1.7).sin()) + 0.1 / (i as f64 + 0.3))
                .collect();
            PhaseTable::new(&v, "k").unwrap()
        })
        .collect();
    let pulses: Vec<Pulse> = (0..LANES).map(|_| Pulse::new(&MeshInPulse::None)).collect();
    let half = excite::HalfLanes::new(&tables, pulses, None);
    let inv_tm: V = [1.0 / 1.7e-3, 1.0 / 0.9e-3, 1.0 / 2.3e-3, 1.0 / 1.1e-3];
    // The fused reads use `f64::mul_add`, exact on every target (in software
    // without FMA hardware), so both copies are checked everywhere.
    for k in 0..5000 {
        let t: V = std::array::from_fn(|l| k as f64 * 1.37e-3 / inv_tm[l]);
        let (fused, plain) = (half.at::<true>(&t, &inv_tm), half.at::<false>(&t, &inv_tm));
        for l in 0..LANES {
            let fr = phase_fraction0(t[l], inv_tm[l]);
            let (want_fused, want_plain) = (
                tables[l].at_fraction_fma::<true>(fr),
                tables[l].at_fraction_fma::<false>(fr),
            );
            let bits = |x: f64| x.to_bits();
            assert_eq!(
                bits(fused.km[l]),
                bits(want_fused),
                "lane {l}, step {k}, φ {fr}"
            );
            assert_eq!(
                bits(plain.km[l]),
                bits(want_plain),
                "lane {l}, step {k}, φ {fr}"
            );
            assert_eq!(
                bits(half.plain(&t, &inv_tm)[l]),
                bits(want_plain),
                "lane {l}, step {k}"
            );
        }
    }
}

/// Whether `cases` push their bearing statistics across the lanes.
fn across_lanes(cases: &[DynamicsSettings]) -> bool {
    let up = Upstream::default();
    let stats: Vec<_> = (0..LANES)
        .map(|l| {
            let s = &cases[l.min(cases.len() - 1)];
            let c = BatchCase {
                pair: None,
                up: &up,
                settings: s,
            };
            prepare(l, &c).unwrap().model.bearing_channels()
        })
        .collect();
    BearingLanes::new(&stats.iter().collect::<Vec<_>>()).is_some()
}

#[test]
fn bearing_channels_across_lanes_and_per_lane() {
    // All four lanes with a pinion axial bearing (12 channels each): the
    // statistics are pushed across the lanes.
    let fixed = (
        "kind = \"12dof\"",
        "kind = \"12dof\"\nfloating_pinion = false",
    );
    let axial = "[bearings]\npinion_axial_n_per_m = 2.0e8\n";
    let all: Vec<_> = [1500.0, 2100.0, 2700.0, 3300.0]
        .iter()
        .map(|&r| at_speed(r, &[fixed], axial))
        .collect();
    let got = check(&all);
    let n_channels =
        |r: &Result<SimulateOutcome>| r.as_ref().unwrap().record.bearings.channels.len();
    assert!(got.iter().all(|r| n_channels(r) == 12));
    assert!(across_lanes(&all));
    // One lane without it (9 channels): the layouts differ, and each lane is
    // pushed on its own. (A term of k = c = 0 in some lanes only, the other
    // layout difference, cannot be built: every support but the pinion's axial
    // one must be stiff for the static equilibrium.)
    let mixed = vec![
        at_speed(1500.0, &[fixed], axial),
        at_speed(2100.0, &[], ""),
        at_speed(2700.0, &[fixed], axial),
    ];
    let got = check(&mixed);
    assert_eq!(n_channels(&got[1]), 9);
    assert!(!across_lanes(&mixed) && !across_lanes(&mixed[1..]));
    // The bench's floating pinion (9 channels) in every lane: across the lanes.
    assert!(across_lanes(&mixed[1..2]));
}

#[test]
fn pulses_of_every_kind_across_and_per_lane_equal_the_scalar_pulse() {
    // No pulse and half sines in one batch take the across-lanes sine; a
    // force table among them takes the per-lane path. Each lane's F_s equals the
    // scalar `Pulse::at` bit for bit at phases inside, on the edge of and past
    // every lane's pulse.
    use crate::excitation::{MeshInPulse, PhaseTable, Pulse};
    let sine = |peak_n: f64, width_fraction: f64| MeshInPulse::HalfSine {
        peak_n,
        width_fraction,
    };
    let table = MeshInPulse::Table {
        force_n: vec![0.0, 900.0, 1500.0, 700.0],
        width_fraction: 0.3,
    };
    let tables: Vec<PhaseTable> = (0..LANES)
        .map(|_| PhaseTable::new(&[1e9, 1.2e9, 1.1e9], "k").unwrap())
        .collect();
    let inv_tm: V = [1.0 / 1.7e-3, 1.0 / 0.9e-3, 1.0 / 2.3e-3, 1.0 / 1.1e-3];
    for (kinds, across) in [
        (
            [
                MeshInPulse::None,
                sine(6000.0, 0.1),
                sine(9000.0, 0.6),
                MeshInPulse::None,
            ],
            true,
        ),
        (
            [
                table,
                sine(6000.0, 0.1),
                MeshInPulse::None,
                sine(3000.0, 0.05),
            ],
            false,
        ),
    ] {
        let pulses: Vec<Pulse> = kinds.iter().map(Pulse::new).collect();
        let half = excite::HalfLanes::new(&tables, pulses.clone(), None);
        assert_eq!(pulses.iter().all(|p| p.half_sine().is_some()), across);
        for k in 0..4000 {
            let t: V = std::array::from_fn(|l| k as f64 * 0.731e-3 / inv_tm[l]);
            let got = half.at::<true>(&t, &inv_tm).fs;
            for l in 0..LANES {
                let fr = crate::excitation::phase_fraction0(t[l], inv_tm[l]);
                assert_eq!(
                    got[l].to_bits(),
                    pulses[l].at(fr).to_bits(),
                    "lane {l}, φ {fr}"
                );
            }
        }
    }
}

#[test]
fn a_batch_whose_lanes_all_blow_up_fails_each_as_the_scalar_run_does() {
    // All four lanes diverge (10 steps per period at low speed, see above): the
    // batch stops early and each lane gets the scalar path's error.
    let got = check(&coarse(&[400.0, 500.0, 600.0, 700.0]));
    assert!(got.iter().all(|r| r.is_err()));
}
