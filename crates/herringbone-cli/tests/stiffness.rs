//! `herringbone stiffness`: the interface keys, output files and input errors.

mod common;
use common::{assert_input_error, bin};

const CASE: &str = include_str!("../../../examples/paper001_stiffness_hub.toml");

fn write_case(dir: &std::path::Path, stiffness: &str) -> std::path::PathBuf {
    let mut t = CASE.to_string();
    let cut = t.find("[stiffness]").unwrap();
    t.truncate(cut);
    t.push_str("[stiffness]\n");
    t.push_str(stiffness);
    let p = dir.join("case.toml");
    std::fs::write(&p, t).unwrap();
    p
}

#[test]
fn json_has_exactly_the_interface_keys_and_out_writes_tables_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "positions = 16\nslices = 12\n");
    let out = dir.path().join("out");
    let o = bin()
        .args(["stiffness"])
        .arg(&case)
        .args(["--json", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "mean_mesh_stiffness_n_per_m",
        "min_mesh_stiffness_n_per_m",
        "max_mesh_stiffness_n_per_m",
        "fluctuation_percent",
        "herringbone_mean_mesh_stiffness_n_per_m",
        "mesh_stiffness_per_width_n_per_mm_um",
        "unloaded_contact_ratio",
        "loaded_contact_ratio",
        "peak_to_peak_lte_um",
    ] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "{k}");
    }
    for k in [
        "c_prime_n_per_mm_um",
        "c_gamma_alpha_n_per_mm_um",
        "c_gamma_beta_n_per_mm_um",
    ] {
        assert!(
            v["iso6336"][k].as_f64().is_some_and(|x| x > 0.0),
            "iso6336.{k}"
        );
    }
    for k in ["phase", "mesh_stiffness_n_per_m", "lte_um"] {
        assert_eq!(
            v["positions"][k].as_array().map(|a| a.len()),
            Some(16),
            "positions.{k}"
        );
    }
    let mean = v["mean_mesh_stiffness_n_per_m"].as_f64().unwrap();
    let herr = v["herringbone_mean_mesh_stiffness_n_per_m"]
        .as_f64()
        .unwrap();
    assert!(
        (herr / mean - 2.0).abs() < 1e-9,
        "symmetric halves: herringbone = 2 × half"
    );
    assert!(
        v["loaded_contact_ratio"].as_f64().unwrap() > v["unloaded_contact_ratio"].as_f64().unwrap()
    );
    for f in [
        "summary.json",
        "stiffness_cycle.csv",
        "load_sharing_left.csv",
        "load_sharing_right.csv",
        "contact_points_left.csv",
        "stiffness_halves.svg",
        "stiffness_herringbone.svg",
        "lte.svg",
        "load_sharing_left.svg",
        "contact_pattern_left.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("stiffness_cycle.csv")).unwrap();
    assert_eq!(csv.lines().count(), 17);
}

#[test]
fn command_line_resolution_overrides_the_case() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "positions = 16\nslices = 12\n");
    let o = bin()
        .args(["stiffness"])
        .arg(&case)
        .args(["--json", "--positions", "8", "--slices", "6"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["positions"]["phase"].as_array().unwrap().len(), 8);
    assert_eq!(v["slices"].as_f64(), Some(6.0));
}

fn fails_naming(stiffness: &str, extra: &[&str], key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), stiffness);
    let o = bin()
        .args(["stiffness"])
        .arg(&case)
        .args(extra)
        .output()
        .unwrap();
    assert_input_error(&o, key, &format!("{stiffness} {extra:?}"));
}

#[test]
fn bad_input_exits_2_and_names_the_key() {
    fails_naming("slices = 0\n", &[], "stiffness.slices");
    fails_naming("positions = 2.5\n", &[], "stiffness.positions");
    fails_naming("contact_law = \"hertz\"\n", &[], "stiffness.contact_law");
    fails_naming(
        "face_coupling = \"plate\"\n",
        &[],
        "stiffness.face_coupling",
    );
    fails_naming(
        "coupling_length_mm = -1.0\n",
        &[],
        "stiffness.coupling_length_mm",
    );
    fails_naming("stagger = 1.5\n", &[], "stiffness.stagger");
    fails_naming("load_torque_nm = 0.0\n", &[], "stiffness.load_torque_nm");
    fails_naming(
        "pinion_rim_thickness_mm = 500.0\n",
        &[],
        "stiffness.pinion_rim_thickness_mm",
    );
    fails_naming(
        "gear_web_thickness_mm = 0.0\n",
        &[],
        "stiffness.gear_web_thickness_mm",
    );
    fails_naming(
        "[stiffness.left]\nlead_slope_deviation_um = nan\n",
        &[],
        "stiffness.left.lead_slope_deviation_um",
    );
    fails_naming(
        "[stiffness.right]\naxis_misalignment_urad = inf\n",
        &[],
        "stiffness.right.axis_misalignment_urad",
    );
    fails_naming(
        "[stiffness.modification]\npinion_tip_relief_um = -3.0\n",
        &[],
        "stiffness.modification.pinion_tip_relief_um",
    );
    fails_naming("[stiffness.modification]\ngear_tip_relief_um = 5.0\ngear_tip_relief_start_diameter_mm = 10.0\n", &[], "stiffness.modification.gear_tip_relief_start_diameter_mm");
    fails_naming(
        "[stiffness.modification]\nlead_crowning_um = -1.0\n",
        &[],
        "stiffness.modification.lead_crowning_um",
    );
    fails_naming("slicez = 4\n", &[], "did you mean `slices`");
    fails_naming("", &["--positions", "2"], "--positions");
    fails_naming("", &["--slices", "5000"], "--slices");
}
