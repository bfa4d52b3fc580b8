//! Plausibility warnings (issue 13 item 3): one test per rule. Each implausible
//! value is accepted with a warning naming its key, and `--strict` makes it an
//! input error (exit 2) naming the same key. Thresholds and sources:
//! docs/config.md, "Plausibility"; crates/herringbone/src/plausibility.rs.

mod common;
use common::{assert_input_error, assert_success, run, stderr, write_case};

const BASE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

/// The built-in pair with `edits` applied (each `from` must occur in the case).
fn case(edits: &[(&str, &str)]) -> (tempfile::TempDir, std::path::PathBuf) {
    let mut text = BASE.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from} not in the base case");
        text = text.replace(from, to);
    }
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(dir.path(), "case.toml", &text);
    (dir, p)
}

/// `geometry` warns naming `key`; `geometry --strict` refuses naming `key`.
fn warns_and_strict_refuses(edits: &[(&str, &str)], key: &str) {
    let (_d, p) = case(edits);
    let path = p.to_str().unwrap();
    let out = run(["geometry", path]);
    assert_success(&out);
    let err = stderr(&out);
    assert!(
        err.contains(&format!("warning: {key} = ")) && err.contains("implausible"),
        "{key}: {err}"
    );
    let out = run(["geometry", path, "--strict"]);
    assert_input_error(&out, key, "--strict");
}

#[test]
fn the_builtin_case_is_plausible_even_strictly() {
    let out = run(["geometry", "--strict"]);
    assert_success(&out);
    assert!(!stderr(&out).contains("implausible"), "{}", stderr(&out));
}

#[test]
fn module_in_metres_is_flagged() {
    // 0.006 "mm": metres typed into _mm (the bores would not fit: removed).
    warns_and_strict_refuses(
        &[
            ("normal_module_mm = 6.0", "normal_module_mm = 0.006"),
            ("face_width_mm = 75.0", "face_width_mm = 0.075"),
            ("bore_diameter_mm = 50.0", "bore_diameter_mm = 0.0"),
            ("bore_diameter_mm = 120.0", "bore_diameter_mm = 0.0"),
        ],
        "pair.normal_module_mm",
    );
}

#[test]
fn face_width_far_below_the_module_is_flagged() {
    // b/m_n = 0.075/6 = 0.0125 per half.
    warns_and_strict_refuses(
        &[("face_width_mm = 75.0", "face_width_mm = 0.075")],
        "pair.face_width_mm",
    );
}

#[test]
fn youngs_modulus_ten_times_steel_is_flagged() {
    // 206e9 (pascal typed into _gpa) is beyond the hard limit [1, 1e4] GPa and refused
    // outright (exit 2); 2060 GPa (a slipped digit) is legal input but no material.
    warns_and_strict_refuses(
        &[("youngs_modulus_gpa = 206.0", "youngs_modulus_gpa = 2060")],
        "material.youngs_modulus_gpa",
    );
}

#[test]
fn density_below_any_metal_is_flagged() {
    // 7.85 (g/cm^3 typed into _kg_m3) is beyond the hard limit [100, 1e5] and refused
    // outright (exit 2); 700 kg/m^3 is legal input but lighter than any gear material.
    warns_and_strict_refuses(
        &[("density_kg_m3 = 7850.0", "density_kg_m3 = 700")],
        "material.density_kg_m3",
    );
}

#[test]
fn torque_beyond_any_material_is_flagged() {
    // 800 kN m on the 17/44 m_n 6 pair: σ_H0 ≈ 31.6 × the base case's.
    warns_and_strict_refuses(
        &[("load_torque_nm = 800.0", "load_torque_nm = 800000")],
        "operating.load_torque_nm",
    );
}

#[test]
fn pitch_line_velocity_over_200_m_s_is_flagged() {
    // r_w1 ≈ 56 mm: 40 000 rpm gives ≈ 235 m/s.
    warns_and_strict_refuses(
        &[("pinion_speed_rpm = 2000.0", "pinion_speed_rpm = 40000")],
        "operating.pinion_speed_rpm",
    );
}

/// The two studies run their points without a single run's tail: the case's
/// warnings are still printed, once, before any point runs, and `--strict`
/// refuses them (tolerance took no `--strict` and printed no warning).
#[test]
fn sweep_and_tolerance_warn_about_an_implausible_case_and_strict_refuses_it() {
    let (_d, p) = case(&[("density_kg_m3 = 7850.0", "density_kg_m3 = 700")]);
    let path = p.to_str().unwrap();
    let key = "material.density_kg_m3";
    let sweep = [
        "sweep",
        path,
        "--set",
        "operating.load_torque_nm=700,800",
        "--analysis",
        "geometry",
    ];
    let out = run(sweep);
    assert_success(&out);
    let err = stderr(&out);
    assert_eq!(
        err.matches(&format!("warning: {key} = 700: implausible"))
            .count(),
        1,
        "sweep: {err}"
    );
    let out = run(sweep.iter().copied().chain(["--strict"]));
    assert_input_error(&out, key, "sweep --strict");

    let tol = ["tolerance", path, "--grade", "6", "--samples", "2"];
    let out = run(tol.iter().copied().chain(["--strict"]));
    assert_input_error(&out, key, "tolerance --strict");
    assert!(stderr(&out).contains("(--strict)"), "{}", stderr(&out));
    // Without --strict the case is warned about before anything runs (an unknown
    // --analysis then stops the study, so that no sample runs in this test).
    let out = run(tol.iter().copied().chain(["--analysis", "nonsense"]));
    let err = stderr(&out);
    assert!(
        err.contains(&format!("warning: {key} = 700: implausible")),
        "tolerance: {err}"
    );
}
