//! The tolerance study's derived outputs (`herringbone::tolerance::Derivation`): the
//! quasi-static bearing forces are the closed forms cos β W_max and |sin β| W_max; the
//! ISO 6336-3 root stress grows with the run's K_v less than proportionally (K_Fβ and
//! K_Fα fall as the load per width rises), depends on each sample's drawn deviations,
//! and is larger for a coarser grade; keys an outcome already has are kept.

use herringbone::case::Case;
use herringbone::tolerance::{self, Derivation, BEARING_KEYS, ROOT_STRESS_KEYS};
use herringbone::Inputs;
use serde_json::{json, Value};

fn study(grade: u8) -> (Inputs, f64) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/paper000_contact_ratio_330.toml"
    );
    let case = Case::load(std::path::Path::new(path)).unwrap();
    let case = tolerance::study_case(&case, grade, 7).unwrap();
    let inputs = Inputs::from_case(&case).unwrap();
    let beta = inputs.pair().unwrap().helix_angle;
    (inputs, beta)
}

fn outcome(k_v: f64, w: f64) -> Value {
    json!({ "dynamic_factor": k_v, "max_dynamic_mesh_force_n": w })
}

fn derived(d: &Derivation, sample: u64, k_v: f64) -> Value {
    let mut v = outcome(k_v, 25_000.0);
    d.apply(sample, &mut v).unwrap();
    v
}

#[test]
fn bearing_forces_are_the_closed_forms() {
    let (inputs, beta) = study(6);
    let d = Derivation::new(&inputs, 6, 7).unwrap();
    let v = derived(&d, 3, 1.4);
    // Paper 000: β = 24.43°, W_max = 25 kN: 22.76 kN along the line of action,
    // 10.34 kN axial (rounding only: the same two products).
    let w = 25_000.0;
    assert!((v[BEARING_KEYS[0]].as_f64().unwrap() - beta.cos() * w).abs() < 1e-9);
    assert!((v[BEARING_KEYS[1]].as_f64().unwrap() - beta.sin().abs() * w).abs() < 1e-9);
    assert!((v[BEARING_KEYS[0]].as_f64().unwrap() - 22_762.0).abs() < 1.0);
}

#[test]
fn root_stress_grows_with_k_v_less_than_proportionally() {
    let (inputs, _) = study(6);
    let d = Derivation::new(&inputs, 6, 7).unwrap();
    for sample in [0u64, 5, 11] {
        let a = derived(&d, sample, 1.0);
        let b = derived(&d, sample, 2.0);
        for k in ROOT_STRESS_KEYS {
            let (sa, sb) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
            // σ_F = σ_F0 K_A K_v K_Fβ K_Fα: twice K_v gives more stress, but K_Fβ,
            // K_Fα fall with the load per width, so less than twice.
            assert!(
                sa > 0.0 && sb > sa && sb <= 2.0 * sa * (1.0 + 1e-12),
                "{k}: {sa} {sb}"
            );
        }
        // Below 1 the run's K_v is taken as 1 (ISO's K_v >= 1).
        let c = derived(&d, sample, 0.8);
        assert_eq!(c[ROOT_STRESS_KEYS[0]], a[ROOT_STRESS_KEYS[0]]);
    }
}

#[test]
fn root_stress_sees_each_samples_deviations() {
    let (inputs, _) = study(8);
    let d = Derivation::new(&inputs, 8, 7).unwrap();
    let s: Vec<f64> = (0..12)
        .map(|i| derived(&d, i, 1.3)[ROOT_STRESS_KEYS[0]].as_f64().unwrap())
        .collect();
    // Same K_v, different drawn f_pb / f_fα / f_ma: not all the same stress.
    let (lo, hi) = s
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
    assert!(hi > lo * (1.0 + 1e-6), "{s:?}");
    let r = d.rating_of(2);
    assert!(r.base_pitch_deviation_um.unwrap() > 0.0);
    assert!(r.f_ma_um.iter().all(|f| f.unwrap() >= 0.0));
}

#[test]
fn coarser_grade_gives_more_root_stress() {
    // The same sample's draws scale with the tolerances (same random streams): grade 8's
    // deviations are ≈ 4× grade 4's, so K_Hα and K_Hβ, hence σ_F, are not smaller.
    let (fine, _) = study(4);
    let (coarse, _) = study(8);
    let (df, dc) = (
        Derivation::new(&fine, 4, 7).unwrap(),
        Derivation::new(&coarse, 8, 7).unwrap(),
    );
    for sample in 0..6 {
        for k in ROOT_STRESS_KEYS {
            let a = derived(&df, sample, 1.3)[k].as_f64().unwrap();
            let b = derived(&dc, sample, 1.3)[k].as_f64().unwrap();
            assert!(b >= a, "sample {sample} {k}: grade 4 {a} > grade 8 {b}");
        }
    }
}

#[test]
fn an_outcomes_own_keys_are_kept() {
    let (inputs, _) = study(6);
    let d = Derivation::new(&inputs, 6, 7).unwrap();
    let mut v = json!({
        "dynamic_factor": 1.2, "max_dynamic_mesh_force_n": 1000.0,
        "peak_bearing_force_n": 5.0, "peak_root_stress_pinion_mpa": 7.0,
        "peak_root_stress_gear_mpa": 8.0
    });
    d.apply(0, &mut v).unwrap();
    assert_eq!(v["peak_bearing_force_n"], 5.0);
    assert_eq!(v["peak_root_stress_pinion_mpa"], 7.0);
    assert!(v[BEARING_KEYS[1]].as_f64().is_some());
}

#[test]
fn summary_lists_the_derived_outputs_and_says_how() {
    let (inputs, _) = study(6);
    let points: Vec<(u64, Result<Value, String>)> = (0..20)
        .map(|i| {
            (
                i,
                Ok(outcome(1.1 + 0.01 * i as f64, 20_000.0 + 100.0 * i as f64)),
            )
        })
        .collect();
    let s = tolerance::summarize_study(&inputs, 6, 7, points).unwrap();
    let keys: Vec<&str> = s.outputs.iter().map(|o| o.key.as_str()).collect();
    for k in ROOT_STRESS_KEYS.iter().chain(&BEARING_KEYS) {
        assert!(keys.contains(k), "{k} missing from {keys:?}");
    }
    assert!(s.notes.iter().any(|n| n.contains("ISO 6336-3")));
    assert!(s.notes.iter().any(|n| n.contains("quasi-static")));
}

#[test]
fn a_runs_own_bearing_forces_are_used_and_said_so() {
    // A 12-DOF outcome carries its dynamic bearing forces: they are the study's
    // outputs as they are (not cos β W_max), with every per-body key, and the notes
    // say where they came from and state no quasi-static estimate.
    let (inputs, beta) = study(6);
    let points: Vec<(u64, Result<Value, String>)> = (0..12)
        .map(|i| {
            let w = 20_000.0 + 100.0 * i as f64;
            let mut v = outcome(1.1 + 0.01 * i as f64, w);
            let m = v.as_object_mut().unwrap();
            // A dynamic peak above the quasi-static one, not proportional to W_max.
            let f = 1.2 * beta.cos() * w + 50.0 * ((i * 7) % 5) as f64;
            m.insert(BEARING_KEYS[0].into(), json!(f));
            m.insert(BEARING_KEYS[1].into(), json!(0.3 * f));
            m.insert("peak_bearing_force_gear_n".into(), json!(f));
            m.insert(
                "peak_net_axial_bearing_force_gear_n".into(),
                json!(10.0 + i as f64),
            );
            (i, Ok(v))
        })
        .collect();
    let first = points[0].1.as_ref().unwrap()[BEARING_KEYS[0]]
        .as_f64()
        .unwrap();
    let s = tolerance::summarize_study(&inputs, 6, 7, points).unwrap();
    let stats = |k: &str| s.outputs.iter().find(|o| o.key == k).unwrap();
    assert_eq!(stats(BEARING_KEYS[0]).min, first);
    for k in [
        "peak_bearing_force_gear_n",
        "peak_net_axial_bearing_force_gear_n",
    ] {
        assert_eq!(stats(k).n, 12, "{k}");
    }
    assert!(s
        .notes
        .iter()
        .any(|n| n.contains("from the run (12 samples)")));
    assert!(
        !s.notes.iter().any(|n| n.contains("quasi-static")),
        "{:?}",
        s.notes
    );
}

#[test]
fn the_axial_peak_is_listed_once_when_the_pinion_floats() {
    // A 12-DOF outcome of a floating pinion: the gear's half-bearings are the only
    // axial ones, so `peak_axial_bearing_force_n` is `peak_axial_bearing_force_gear_n`
    // (with_bearing_forces takes the largest over the axial channels). The study
    // lists the axial peak once and says which key stands for both; with a pinion
    // axial bearing the two differ and both are listed. Along the line of action
    // both bodies have bearings: the all-bearings and the gear's peak stay apart
    // even in samples where they happen to be equal.
    let (inputs, _) = study(6);
    let run = |pinion_axial: bool| {
        let points: Vec<(u64, Result<Value, String>)> = (0..6)
            .map(|i| {
                let w = 20_000.0 + 100.0 * i as f64;
                let mut v = outcome(1.1 + 0.01 * i as f64, w);
                let m = v.as_object_mut().unwrap();
                let (gear, pinion) = (0.4 * w, 0.3 * w);
                m.insert(BEARING_KEYS[0].into(), json!(0.9 * w));
                m.insert("peak_bearing_force_gear_n".into(), json!(0.9 * w));
                m.insert("peak_bearing_force_pinion_n".into(), json!(0.7 * w));
                m.insert("peak_axial_bearing_force_gear_n".into(), json!(gear));
                if pinion_axial {
                    m.insert("peak_axial_bearing_force_pinion_n".into(), json!(pinion));
                }
                m.insert(BEARING_KEYS[1].into(), json!(gear));
                (i, Ok(v))
            })
            .collect();
        tolerance::summarize_study(&inputs, 6, 7, points).unwrap()
    };
    let floating = run(false);
    let keys: Vec<&str> = floating.outputs.iter().map(|o| o.key.as_str()).collect();
    assert!(keys.contains(&BEARING_KEYS[1]), "{keys:?}");
    assert!(
        !keys.contains(&"peak_axial_bearing_force_gear_n"),
        "{keys:?}"
    );
    for k in [
        BEARING_KEYS[0],
        "peak_bearing_force_gear_n",
        "peak_bearing_force_pinion_n",
    ] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    assert!(
        floating.notes.iter().any(|n| n
            .contains("`peak_axial_bearing_force_n` stands for `peak_axial_bearing_force_gear_n`")),
        "{:?}",
        floating.notes
    );
    let held = run(true);
    let keys: Vec<&str> = held.outputs.iter().map(|o| o.key.as_str()).collect();
    for k in [
        BEARING_KEYS[1],
        "peak_axial_bearing_force_gear_n",
        "peak_axial_bearing_force_pinion_n",
    ] {
        assert!(keys.contains(&k), "{k} missing from {keys:?}");
    }
    assert!(!held.notes.iter().any(|n| n.contains("stands for")));
    // The line-of-action peak equals the gear's in every sample here: said, not
    // merged.
    assert!(floating.notes.iter().any(
        |n| n.contains("`peak_bearing_force_n` equals `peak_bearing_force_gear_n` in every sample")
    ));
}
