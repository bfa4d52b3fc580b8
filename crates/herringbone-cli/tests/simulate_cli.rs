//! `herringbone simulate` from the command line.

mod common;
use common::{assert_input_error, assert_success, bin, json_of, write_case};

const BENCH: &str = include_str!("../../../examples/bench_12dof_lumped.toml");

#[test]
fn builtin_example_runs_and_prints_interface_keys() {
    let v = json_of(["simulate", "--json"]);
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
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["model"], "12dof");
    // f_m = 2000 rpm × 17 / 60.
    assert!((v["mesh_frequency_hz"].as_f64().unwrap() - 566.6666666).abs() < 1e-4);
    let rms = v["rms_mesh_acceleration_m_s2"].as_f64().unwrap();
    assert!(rms > 1.0 && rms < 1e4, "{rms}");
}

/// The 12-DOF text output prints the bearing forces the summary holds (the same
/// numbers, to the 0.1 N the line prints), and the JSON's per-body peaks bound the
/// whole: the largest line-of-action half-bearing is the larger of the two bodies'.
#[test]
fn text_output_prints_the_bearing_forces_of_the_summary() {
    let v = json_of(["simulate", "--json"]);
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("missing {k}"));
    let (p, g) = (
        f("peak_bearing_force_pinion_n"),
        f("peak_bearing_force_gear_n"),
    );
    assert_eq!(f("peak_bearing_force_n"), p.max(g));
    let out = common::run(["simulate"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.contains("peak bearing force"))
        .unwrap_or_else(|| panic!("no bearing-force line in:\n{text}"));
    for (what, x) in [
        ("pinion", p),
        ("gear", g),
        ("axial gear", f("peak_axial_bearing_force_gear_n")),
        ("net on the gear", f("peak_net_axial_bearing_force_gear_n")),
    ] {
        assert!(
            line.contains(&format!("{what} {x:.1} N")),
            "{what} {x:.1} N not in {line}"
        );
    }
}

#[test]
fn bench_case_via_lumped_reproduces_reference_and_writes_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "bench.toml", BENCH);
    let out_dir = dir.path().join("out");
    let v = json_of([
        "simulate",
        case.to_str().unwrap(),
        "--json",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    // 0.05 % of the reference 100.7789 / 44.0555 (the acceptance limit).
    let m = v["rms_mesh_acceleration_m_s2"].as_f64().unwrap();
    let a = v["rms_axial_acceleration_m_s2"].as_f64().unwrap();
    assert!((m / 100.7789 - 1.0).abs() < 5e-4, "{m}");
    assert!((a / 44.0555 - 1.0).abs() < 5e-4, "{a}");
    // README: the teeth separate for about 14 % of the time.
    let loss = v["contact_loss_fraction"].as_f64().unwrap();
    assert!((loss - 0.14).abs() < 0.01, "{loss}");
    for f in [
        "summary.json",
        "time_series.csv",
        "spectrum.csv",
        "poincare.csv",
        "time_history.svg",
        "spectrum.svg",
        "phase_plane.svg",
        "poincare.svg",
    ] {
        assert!(out_dir.join(f).exists(), "missing {f}");
    }
    let csv = std::fs::read_to_string(out_dir.join("time_series.csv")).unwrap();
    assert_eq!(csv.lines().count(), 20001);
}

#[test]
fn rk4_method_from_case() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(
        dir.path(),
        "rk4.toml",
        &BENCH.replace("method = \"dp54\"", "method = \"rk4\""),
    );
    let v = json_of(["simulate", case.to_str().unwrap(), "--json"]);
    assert_eq!(v["integrator"], "rk4");
    assert_eq!(v["steps"], 60000);
    assert!((v["rms_mesh_acceleration_m_s2"].as_f64().unwrap() / 100.7865053 - 1.0).abs() < 1e-7);
}

#[test]
fn bdf_method_from_case() {
    let dir = tempfile::tempdir().unwrap();
    let text = BENCH
        .replace("method = \"dp54\"", "method = \"bdf\"")
        .replace("discard_cycles = 100", "discard_cycles = 30")
        .replace("keep_cycles = 200", "keep_cycles = 10");
    let case = write_case(dir.path(), "bdf.toml", &text);
    let v = json_of(["simulate", case.to_str().unwrap(), "--json"]);
    assert_eq!(v["integrator"], "bdf");
    // Near the bench's value after 30 + 10 cycles (the transient has not fully
    // settled; 0.5 % is far outside the integrator's tolerance but well inside
    // what any wrong wiring would give).
    let rms = v["rms_mesh_acceleration_m_s2"].as_f64().unwrap();
    assert!((rms / 100.7789 - 1.0).abs() < 5e-3, "{rms}");
}

fn expect_input_error(text: &str, key: &str) {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(dir.path(), "bad.toml", text);
    let out = bin()
        .args(["simulate", case.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert_input_error(&out, key, "");
}

#[test]
fn validation_errors_exit_2_and_name_the_key() {
    expect_input_error(
        &BENCH.replace("method = \"dp54\"", "method = \"euler\""),
        "run.method",
    );
    expect_input_error(&BENCH.replace("rtol = 1e-06", "rtol = 2.0"), "run.rtol");
    expect_input_error(
        &BENCH.replace("keep_cycles = 200", "keep_cycles = 0"),
        "run.keep_cycles",
    );
    expect_input_error(
        &BENCH.replace("k_table_n = 256", "k_table_n = 7"),
        "lumped.k_table_n",
    );
    expect_input_error(&BENCH.replace("m_g = ", "m_g = -"), "lumped.m_g");
    expect_input_error(
        &BENCH.replace("half_backlash_m = 1e-06", "half_backlash_m = -1e-06"),
        "lumped.half_backlash_m",
    );
    expect_input_error(
        &BENCH.replace("kind = \"12dof\"", "kind = \"24dof\""),
        "model.kind",
    );
    expect_input_error(&BENCH.replace("T_p = ", "T_pp = 1.0\nT_p = "), "T_pp");
    expect_input_error(
        &BENCH
            .replace("[run]", "[run]\nsteps_per_period = 150\nmethod = \"rk4\"")
            .replace(
                "method = \"dp54\"      # or \"rk4\" (steps_per_period = 200)\n",
                "",
            )
            .replace("steps_per_period = 200\n", ""),
        "run.steps_per_period",
    );
    expect_input_error(
        &BENCH.replace("Fs_width_s = ", "Fs_width_s = 1.0 #"),
        "lumped.Fs_width_s",
    );
    let builtin = include_str!("../../../examples/paper000_marine_17x44.toml");
    expect_input_error(
        &builtin.replace("stiffness = \"contact_ratio\"", "stiffness = \"magic\""),
        "mesh.stiffness",
    );
    expect_input_error(
        &builtin.replace("ratio = 0.1 ", "ratio = -0.1 "),
        "damping.ratio",
    );
    expect_input_error(
        &builtin.replace("fluctuation = 0.1", "fluctuation = 1.5"),
        "mesh.fluctuation",
    );
    expect_input_error(
        &builtin.replace("impact_width_fraction = 0.1", "impact_width_fraction = 0"),
        "mesh.impact_width_fraction",
    );
    expect_input_error(
        &builtin.replace(
            "pinion_radial_n_per_m = 1e9",
            "pinion_radial_n_per_m = -1e9",
        ),
        "bearings.pinion_radial_n_per_m",
    );
    expect_input_error(
        &builtin.replace(
            "floating_pinion = true",
            "floating_pinion = true\nstagger_fraction = 1.5",
        ),
        "model.stagger_fraction",
    );
}

#[test]
fn six_dof_and_torsional_models_run() {
    let builtin = include_str!("../../../examples/paper000_marine_17x44.toml");
    let dir = tempfile::tempdir().unwrap();
    for (kind, extra) in [
        (
            "6dof",
            "friction_coefficient = 0.05\nte_amplitude_um = 1.0\n",
        ),
        ("torsional", ""),
    ] {
        let text = builtin
            .replace("kind = \"12dof\"", &format!("kind = \"{kind}\"\n{extra}"))
            .replace("discard_cycles = 100", "discard_cycles = 20")
            .replace("keep_cycles = 200", "keep_cycles = 20");
        let case = write_case(dir.path(), &format!("{kind}.toml"), &text);
        let v = json_of(["simulate", case.to_str().unwrap(), "--json"]);
        assert_eq!(v["model"], kind);
        assert!(v["rms_mesh_acceleration_m_s2"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn right_half_keys_are_checked_and_com_axial_reported() {
    let builtin = include_str!("../../../examples/paper000_marine_17x44.toml");
    // A right-half Fourier table only with stiffness = "fourier".
    expect_input_error(
        &builtin.replace(
            "fluctuation = 0.1",
            "fluctuation = 0.1\nfourier_cos_right = [0.1]",
        ),
        "mesh.fourier_cos_right",
    );
    expect_input_error(
        &builtin.replace(
            "fluctuation = 0.1",
            "fluctuation = 0.1\ntable_csv_right = \"k.csv\"",
        ),
        "mesh.table_csv_right",
    );
    // A stagger in [model] that contradicts the LTCA's [stiffness] stagger.
    let ltca = include_str!("../../../examples/paper000_contact_ratio_330.toml");
    expect_input_error(
        &(ltca.replace(
            "floating_pinion = true",
            "floating_pinion = true\nstagger_fraction = 0.5",
        ) + "\n[stiffness]\npositions = 16\nslices = 8\nstagger = 0.25\n"),
        "model.stagger_fraction",
    );
    // Fourier right half: the halves differ, so the floating pinion moves axially
    // as a whole; identical halves (the built-in case) leave it at rest exactly.
    let four = builtin
        .replace(
            "stiffness = \"contact_ratio\"",
            "stiffness = \"fourier\"\nfourier_cos = [0.1]\nfourier_cos_right = [0.1, 0.05]",
        )
        .replace("keep_cycles = 200", "keep_cycles = 20")
        .replace("discard_cycles = 100", "discard_cycles = 20");
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, text: &str| -> serde_json::Value {
        let case = write_case(dir.path(), name, text);
        let out = bin()
            .args(["simulate", case.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        assert_success(&out);
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = run("four.toml", &four);
    let a = v["rms_pinion_axial_com_acceleration_m_s2"]
        .as_f64()
        .unwrap();
    assert!(a > 1e-3, "{a}");
    let same = run(
        "same.toml",
        &builtin
            .replace("keep_cycles = 200", "keep_cycles = 20")
            .replace("discard_cycles = 100", "discard_cycles = 20"),
    );
    assert_eq!(
        same["rms_pinion_axial_com_acceleration_m_s2"].as_f64(),
        Some(0.0)
    );
}

#[test]
fn nondimensional_option_gives_the_dimensional_answer_in_si() {
    let dir = tempfile::tempdir().unwrap();
    let base = BENCH
        .replace("keep_cycles = 200", "keep_cycles = 30")
        .replace("discard_cycles = 100", "discard_cycles = 20");
    let run = |name: &str, text: &str| -> serde_json::Value {
        let case = write_case(dir.path(), name, text);
        let out = bin()
            .args(["simulate", case.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        assert_success(&out);
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let a = run("dim.toml", &base);
    let b = run(
        "nd.toml",
        &base.replace(
            "kind = \"12dof\"",
            "kind = \"12dof\"\nnondimensional = true",
        ),
    );
    for k in [
        "rms_mesh_acceleration_m_s2",
        "rms_axial_acceleration_m_s2",
        "max_dynamic_mesh_force_n",
    ] {
        let (x, y) = (a[k].as_f64().unwrap(), b[k].as_f64().unwrap());
        // DP54 at rtol 1e-6: the two forms differ by the integration error (< 1e-4).
        assert!((x - y).abs() < 1e-4 * x.abs(), "{k}: {x} vs {y}");
    }
    // Reported in SI: the mesh frequency is the dimensional one.
    assert_eq!(a["mesh_frequency_hz"], b["mesh_frequency_hz"]);
    expect_input_error(
        &base.replace("kind = \"12dof\"", "kind = \"12dof\"\nnondimensional = 1"),
        "nondimensional",
    );
}
