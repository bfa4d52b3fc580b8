//! `herringbone modal` on lumped cases.

mod common;
use common::json_of;

#[test]
fn modal_json_has_interface_keys_and_bench_frequencies() {
    let dir = tempfile::tempdir().unwrap();
    let case = dir.path().join("bench.toml");
    std::fs::write(
        &case,
        include_str!("../../../examples/bench_12dof_lumped.toml"),
    )
    .unwrap();
    let v = json_of([
        "modal",
        case.to_str().unwrap(),
        "--json",
        "--out",
        dir.path().join("o").to_str().unwrap(),
    ]);
    let f = v["natural_frequencies_hz"].as_array().unwrap();
    assert_eq!(f.len(), 12);
    // README note 6: lowest mode 53 Hz (torsional supports), top 3696 Hz.
    assert!((f[0].as_f64().unwrap() - 53.0).abs() < 0.6);
    assert!((f[11].as_f64().unwrap() - 3696.0).abs() < 1.0);
    let m = &v["modes"][0];
    assert!(m.get("frequency_hz").is_some() && m.get("kind").is_some() && m.get("shape").is_some());
    assert_eq!(m["kind"], "torsional");
    // The damped state-matrix modes: the bench README lists these (|λ|/2π); its
    // two close axial modes are 1084.29 and 1254.01 Hz (README, to the Hz).
    let d = v["damped_modes"].as_array().unwrap();
    assert_eq!(d.len(), 12);
    let fd: Vec<f64> = d
        .iter()
        .map(|m| m["frequency_hz"].as_f64().unwrap())
        .collect();
    assert!(fd.iter().any(|f| (f - 1084.29).abs() < 1.0), "{fd:?}");
    assert!(fd.iter().any(|f| (f - 1254.01).abs() < 1.0), "{fd:?}");
    assert!(d.iter().all(|m| {
        let z = m["damping_ratio"].as_f64().unwrap();
        z > 0.0 && z < 1.0
    }));
    assert!(dir.path().join("o/campbell.svg").exists());
}

#[test]
fn modal_of_builtin_example() {
    let v = json_of(["modal", "--json"]);
    assert_eq!(v["natural_frequencies_hz"].as_array().unwrap().len(), 12);
}
