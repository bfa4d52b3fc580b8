//! `herringbone impact`: interface keys, the study's files, and input errors.

mod common;
use common::{assert_input_error, bin, json_of, write_case};
use std::ffi::OsStr;

const BASE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");
const STUDY: &str = include_str!("../../../examples/paper000_contact_ratio_study.toml");

const KEYS: [&str; 8] = [
    "impact_force_n",
    "impact_force_literature_n",
    "impact_velocity_m_s",
    "mesh_in_deflection_um",
    "theta_deg",
    "contact_ratio",
    "compliance_impacting_pair_m_per_n",
    "compliance_other_pairs_m_per_n",
];

#[test]
fn json_has_the_interface_keys_and_physical_values() {
    let v = json_of(["impact", "--json"]);
    for k in KEYS {
        let x = v[k]
            .as_f64()
            .unwrap_or_else(|| panic!("key {k} missing or not a number"));
        assert!(x.is_finite(), "{k}");
    }
    let f = v["impact_force_n"].as_f64().unwrap();
    let fl = v["impact_force_literature_n"].as_f64().unwrap();
    assert!(
        f > 0.0 && f <= fl,
        "cushioned {f} must not exceed literature {fl}"
    );
    assert!(v["halves"]["left"]["impact_force_n"].is_number());
    assert!(v["halves"]["right"]["impact_force_n"].is_number());
}

#[test]
fn compliance_definition_is_reported_and_selects_the_reading() {
    let v = json_of(["impact", "--json"]);
    assert_eq!(v["compliance_definition"], "impact_mean");
    let l = &v["halves"]["left"];
    let w = l["impact_window_width_fraction"].as_f64().unwrap();
    // The window is t_c / T_m of the reported contact time (fixed point to 1e-10),
    // within one mesh cycle.
    let tc = l["contact_time_s"].as_f64().unwrap();
    let tm = v["mesh_period_s"].as_f64().unwrap();
    assert!(w > 0.0 && w <= 1.0);
    assert!((w - (tc / tm).min(1.0)).abs() < 1e-8, "{w} vs {}", tc / tm);
    assert!(l["impact_window_iterations"].as_f64().unwrap() >= 1.0);
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(
        dir.path(),
        "first.toml",
        &format!("{BASE}\n[impact]\ncompliance_definition = \"first_loaded\"\n"),
    );
    let f = json_of([OsStr::new("impact"), p.as_os_str(), OsStr::new("--json")]);
    assert_eq!(f["compliance_definition"], "first_loaded");
    assert!(f["halves"]["left"]["impact_window_width_fraction"].is_null());
    // The first loaded position's L_s is a corner slice's: far smaller than the mean
    // over the impact, so q_s is larger.
    assert!(
        f["compliance_impacting_pair_m_per_n"].as_f64().unwrap()
            > 2.0 * v["compliance_impacting_pair_m_per_n"].as_f64().unwrap()
    );
}

#[test]
fn given_mesh_in_state_is_used_and_energy_balances() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        "{BASE}\n[impact]\nmesh_in_deflection_um = 2.0\ncompliance_impacting_pair_m_per_n = 1.0e-8\ncompliance_other_pairs_m_per_n = 1.0e-9\n"
    );
    let p = write_case(dir.path(), "c.toml", &text);
    let v = json_of([OsStr::new("impact"), p.as_os_str(), OsStr::new("--json")]);
    assert_eq!(v["mesh_in_deflection_um"].as_f64().unwrap(), 2.0);
    assert_eq!(
        v["compliance_impacting_pair_m_per_n"].as_f64().unwrap(),
        1.0e-8
    );
    let h = &v["halves"]["left"];
    let ek = h["kinetic_energy_j"].as_f64().unwrap();
    let u = h["strain_energy_impacting_pair_j"].as_f64().unwrap()
        + h["strain_energy_other_pairs_j"].as_f64().unwrap();
    // Rounding, plus JSON's shortest round-trip printing: 1e-13 relative.
    assert!((u - ek).abs() < 1e-13 * ek, "{u} vs {ek}");
}

#[test]
fn study_writes_table_plot_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(dir.path(), "study.toml", STUDY);
    let out = dir.path().join("out");
    let v = json_of([
        OsStr::new("impact"),
        p.as_os_str(),
        OsStr::new("--json"),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    let rows = v["study"].as_array().expect("study rows");
    assert_eq!(rows.len(), 5);
    for f in [
        "contact_ratio_study.csv",
        "contact_ratio_study.svg",
        "impact_force_table.csv",
        "impact_force.svg",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("contact_ratio_study.csv")).unwrap();
    assert_eq!(csv.lines().count(), 6);
    // Contact ratio rises as the coefficient falls (the rows are in the paper's order).
    let eps: Vec<f64> = rows
        .iter()
        .map(|r| r["contact_ratio"].as_f64().unwrap())
        .collect();
    assert!(eps.windows(2).all(|w| w[1] > w[0]), "{eps:?}");
    // Paper 000's findings, with the LTCA's mesh-in state: the force falls as the contact
    // ratio rises, the cushioned model stays below the literature model, and the
    // cushioning (relative gap) is larger at low contact ratio.
    let f: Vec<f64> = rows
        .iter()
        .map(|r| r["impact_force_n"].as_f64().unwrap())
        .collect();
    let fl: Vec<f64> = rows
        .iter()
        .map(|r| r["impact_force_literature_n"].as_f64().unwrap())
        .collect();
    assert!(f.windows(2).all(|w| w[1] < w[0]), "{f:?}");
    let gap: Vec<f64> = f.iter().zip(&fl).map(|(a, b)| 1.0 - a / b).collect();
    assert!(gap.iter().all(|&g| g > 0.0), "{gap:?}");
    assert!(gap[0] > gap[gap.len() - 1], "{gap:?}");
}

fn expect_input_error(extra: &str, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(
        dir.path(),
        "bad.toml",
        &format!("{BASE}\n[impact]\n{extra}\n"),
    );
    let out = bin()
        .args([OsStr::new("impact"), p.as_os_str(), OsStr::new("--json")])
        .output()
        .unwrap();
    assert_input_error(&out, key, extra);
}

#[test]
fn bad_impact_keys_exit_2_naming_the_key() {
    expect_input_error("inertia_share = \"all\"", "impact.inertia_share");
    expect_input_error("table_points = 3", "impact.table_points");
    expect_input_error(
        "mesh_in_deflection_um = -1.0",
        "impact.mesh_in_deflection_um",
    );
    expect_input_error(
        "compliance_impacting_pair_m_per_n = 0.0",
        "impact.compliance_impacting_pair_m_per_n",
    );
    expect_input_error(
        "compliance_other_pairs_m_per_n = -1e-9",
        "impact.compliance_other_pairs_m_per_n",
    );
    expect_input_error(
        "study_pinion_height_coefficients = [1.5]",
        "impact.study_pinion_height_coefficients",
    );
    expect_input_error(
        "study_pinion_height_coefficients = []",
        "impact.study_pinion_height_coefficients",
    );
    expect_input_error("table_pionts = 64", "table_points");
    expect_input_error(
        "compliance_definition = \"mean\"",
        "impact.compliance_definition",
    );
    // Too large for a corner contact, with the compliances from the LTCA's window.
    expect_input_error(
        "mesh_in_deflection_um = 900.0",
        "impact.mesh_in_deflection_um",
    );
    // A deflection that no corner contact can make up.
    expect_input_error(
        "mesh_in_deflection_um = 900.0\ncompliance_impacting_pair_m_per_n = 1e-8\ncompliance_other_pairs_m_per_n = 1e-9",
        "impact.mesh_in_deflection_um",
    );
}
