//! The outcomes serialise and read back equal (serde_json's `float_roundtrip`),
//! and their summaries hold the interface keys.

mod common;
use common::CASE;
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::{lumped_modal, simulate, LumpedModalOutcome, SimulateOutcome, Upstream};

fn short_bench() -> DynamicsSettings {
    let text = CASE
        .replace("discard_cycles = 100", "discard_cycles = 5")
        .replace("keep_cycles = 200", "keep_cycles = 10");
    DynamicsSettings::from_case(&text, "bench.toml").unwrap()
}

#[test]
fn simulate_outcome_round_trips() {
    let o = simulate(None, &Upstream::default(), &short_bench()).unwrap();
    let s = serde_json::to_string(&o).unwrap();
    let back: SimulateOutcome = serde_json::from_str(&s).unwrap();
    assert_eq!(back, o);
    let v = o.to_json().unwrap();
    for k in [
        "model",
        "integrator",
        "steps",
        "rhs_evaluations",
        "wall_time_s",
        "mesh_frequency_hz",
        "rms_mesh_acceleration_m_s2",
        "rms_axial_acceleration_m_s2",
        "max_dynamic_mesh_force_n",
        "dynamic_factor",
        "contact_loss_fraction",
        "mesh_harmonics",
        "rms_pinion_axial_com_acceleration_m_s2",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["samples"], 1000);
    assert_eq!(
        v["mesh_harmonics"][0]["mesh_acceleration_amplitude_m_s2"],
        serde_json::json!(o.summary.mesh_harmonics[0].mesh_acceleration_amplitude_m_s2)
    );
    // The stored spectra are the ones the harmonics were read from.
    let h = &o.summary.mesh_harmonics[0];
    let df = o.spectra.frequency_hz[1];
    let k = (h.frequency_hz / df).round() as usize;
    let peak = o.spectra.mesh_acceleration_amplitude_m_s2[k - 2..=k + 2]
        .iter()
        .cloned()
        .fold(0.0, f64::max);
    assert_eq!(peak, h.mesh_acceleration_amplitude_m_s2);
    assert_eq!(o.poincare.time_s.len(), 10);
}

#[test]
fn lumped_modal_outcome_round_trips() {
    let o = lumped_modal(None, &Upstream::default(), &short_bench()).unwrap();
    let s = serde_json::to_string(&o).unwrap();
    let back: LumpedModalOutcome = serde_json::from_str(&s).unwrap();
    assert_eq!(back, o);
    let v = serde_json::to_value(&o.summary).unwrap();
    assert_eq!(v["natural_frequencies_hz"].as_array().unwrap().len(), 12);
    assert_eq!(v["damped_modes"].as_array().unwrap().len(), 12);
    // No pair: no speeds in rpm.
    assert!(v["campbell"][0].get("pinion_speed_rpm").is_none());
    assert_eq!(v["model"], "12dof");
}

#[test]
fn keep_cycles_has_one_range() {
    let bad = CASE.replace("keep_cycles = 200", "keep_cycles = 2000000");
    let e = DynamicsSettings::from_case(&bad, "b.toml").unwrap_err();
    assert!(e.to_string().contains("run.keep_cycles"), "{e}");
    let ok = CASE.replace("keep_cycles = 200", "keep_cycles = 1000000");
    assert_eq!(
        DynamicsSettings::from_case(&ok, "b.toml")
            .unwrap()
            .run
            .keep_cycles,
        1_000_000
    );
}

#[test]
fn multibody_kind_reads_but_the_lumped_analyses_refuse_it() {
    let s = DynamicsSettings::from_case("[model]\nkind = \"multibody\"\n", "m.toml").unwrap();
    let e = simulate(None, &Upstream::default(), &s).unwrap_err();
    assert!(e.to_string().contains("model.kind"), "{e}");
    let e = lumped_modal(None, &Upstream::default(), &s).unwrap_err();
    assert!(e.to_string().contains("model.kind"), "{e}");
}

#[test]
fn ltca_without_the_cycle_names_the_key() {
    let text = include_str!("../../../examples/paper000_contact_ratio_330.toml");
    let s = DynamicsSettings::from_case(text, "c.toml").unwrap();
    assert!(s.needs_mesh_cycle() && s.needs_impact());
    let doc = herringbone_core::Doc::parse(text, "c.toml").unwrap();
    let pair = herringbone_geometry::case::from_doc(&doc).unwrap();
    let e = simulate(Some(&pair), &Upstream::default(), &s).unwrap_err();
    assert!(e.to_string().contains("mesh.stiffness"), "{e}");
}
