//! CLI tests of `herringbone modal` (shaft/housing) and `herringbone response`.

use std::path::{Path, PathBuf};

mod common;
use common::{assert_input_error, assert_success, bin, json_of};
use std::process::Command;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn gmsh_available() -> bool {
    Command::new("gmsh")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

#[test]
fn modal_shafts_json() {
    let v = json_of([
        "modal",
        examples().join("paper001_shafts.toml").to_str().unwrap(),
        "--json",
    ]);
    let f = v["natural_frequencies_hz"].as_array().unwrap();
    assert_eq!(f.len(), 10);
    // the bearings leave the rotation about the axis free: mode 1 is rigid (0 Hz)
    assert!(f[0].as_f64().unwrap() < 1.0);
    assert_eq!(v["modes"][0]["kind"], "rigid_rotation");
    assert!(v["modes"][1]["shape"]["ux"].is_array());
    assert_eq!(v["shafts"].as_array().unwrap().len(), 2);
    // bending pairs of an axisymmetric shaft: repeated frequencies (paper 001 Table 9)
    let fa: Vec<f64> = v["shafts"][0]["natural_frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(fa
        .windows(2)
        .any(|w| w[0] > 1.0 && (w[1] / w[0] - 1.0).abs() < 1e-6));
}

fn write_case(dir: &Path, extra: &str) -> PathBuf {
    let geo = examples().join("housing/housing.geo");
    let text = format!(
        "[housing]\ngeo = \"{}\"\nmesh_size_mm = 150.0\nelement_order = 2\nyoungs_modulus_gpa = 130.0\npoisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\nclamped = [\"bolt_holes\"]\nmodes = 8\n{extra}",
        geo.display()
    );
    let p = dir.join("case.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Synthetic bearing forces: mean load plus a mesh-frequency ripple (until the
/// multibody CSV exists).
fn write_forces(dir: &Path, fm: f64) -> PathBuf {
    let mut s = String::from("time_s");
    let names = ["pinion_a", "pinion_b", "gear_a", "gear_b"];
    for n in names {
        s.push_str(&format!(",{n}_fx_n,{n}_fy_n,{n}_fz_n"));
    }
    s.push('\n');
    let dt = 1.0 / (fm * 20.0);
    for j in 0..800 {
        let t = j as f64 * dt;
        s.push_str(&format!("{t:e}"));
        for (b, _) in names.iter().enumerate() {
            let sign = if b < 2 { 1.0 } else { -1.0 };
            let ramp = (t / 0.005).min(1.0);
            let fx = sign * ramp * (8000.0 + 800.0 * (2.0 * std::f64::consts::PI * fm * t).sin());
            let fy = ramp * (3000.0 + 300.0 * (2.0 * std::f64::consts::PI * fm * t).cos());
            s.push_str(&format!(",{fx:e},{fy:e},0"));
        }
        s.push('\n');
    }
    let p = dir.join("bearing_forces.csv");
    std::fs::write(&p, s).unwrap();
    p
}

#[test]
fn housing_modal_and_response_from_geo() {
    if !gmsh_available() {
        eprintln!("skipped: gmsh not found — housing CLI test NOT run");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let fm = 516.7;
    let forces = write_forces(dir.path(), fm);
    let case = write_case(
        dir.path(),
        &format!("[response]\ndamping_ratio = 0.02\nmesh_frequency_hz = {fm}\nt_start_s = 0.01\npoints = [{{ name = \"A\", group = \"pinion_a\" }}, {{ name = \"B\", x_mm = 340.0, y_mm = 100.0, z_mm = 320.0 }}]\nstress_times_s = [0.05]\n"),
    );
    let out = bin()
        .args(["modal", case.to_str().unwrap(), "--json", "--out"])
        .arg(dir.path().join("modal"))
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f: Vec<f64> = v["natural_frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 8);
    assert!(f[0] > 10.0 && f.windows(2).all(|w| w[1] >= w[0]));
    assert!(v["modes"][0]["kind"].is_string());
    assert!(v["housing"]["orthogonality_error"].as_f64().unwrap() < 1e-8);
    assert!(dir.path().join("modal/housing_modes.vtu").exists());
    assert!(dir.path().join("modal/housing_modes.csv").exists());

    let out = bin()
        .args(["response", case.to_str().unwrap(), "--json", "--forces"])
        .arg(&forces)
        .arg("--out")
        .arg(dir.path().join("resp"))
        .output()
        .unwrap();
    assert_success(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 6);
    // the ripple is at the mesh frequency: the spectrum peaks there (bin 1/T)
    let px = &pts[0];
    assert!(px["peak_displacement_um"].as_f64().unwrap() > 0.0);
    // The time response's spectrum at the mesh frequency and the steady-state
    // harmonic solution describe the same forced vibration; they differ by the
    // leakage of the start-up transient into the Hann window (factor 2 allowed).
    let at_mesh = px["spectrum_amplitude_at_mesh_frequency_um"]
        .as_f64()
        .unwrap();
    let harm = px["harmonic_amplitude_um"][0].as_f64().unwrap();
    eprintln!(
        "A x: spectrum at f_m {at_mesh} um, harmonic {harm} um, dominant {} Hz",
        px["dominant_frequency_hz"]
    );
    assert!(
        harm > 0.0 && at_mesh / harm > 0.5 && at_mesh / harm < 2.0,
        "spectrum {at_mesh} vs harmonic {harm}"
    );
    assert!(!v["hot_spots"].as_array().unwrap().is_empty());
    for f in [
        "response.csv",
        "response_spectrum.svg",
        "housing_stress.vtu",
        "summary.json",
    ] {
        assert!(dir.path().join("resp").join(f).exists(), "{f}");
    }
}

fn expect_input_error(args: &[&str], key: &str) {
    let out = bin().args(args).output().unwrap();
    assert_input_error(&out, key, "");
}

#[test]
fn validation_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad_shaft.toml");
    let shaft = std::fs::read_to_string(examples().join("paper001_shafts.toml")).unwrap();
    std::fs::write(
        &p,
        shaft.replacen("poisson_ratio = 0.29", "poisson_ratio = 0.7", 1),
    )
    .unwrap();
    expect_input_error(&["modal", p.to_str().unwrap()], "shaft[0].poisson_ratio");

    let p2 = dir.path().join("bad_pos.toml");
    std::fs::write(
        &p2,
        shaft.replacen("position_mm = 150.0", "position_mm = 9000.0", 1),
    )
    .unwrap();
    expect_input_error(
        &["modal", p2.to_str().unwrap()],
        "shaft[0].bearings[0].position_mm",
    );

    let p3 = dir.path().join("bad_coupling.toml");
    std::fs::write(&p3, "[housing]\nmesh = \"x.msh\"\nyoungs_modulus_gpa = 130.0\npoisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\ncoupling = \"glue\"\n").unwrap();
    expect_input_error(&["modal", p3.to_str().unwrap()], "housing.coupling");

    let p4 = dir.path().join("no_mesh.toml");
    std::fs::write(
        &p4,
        "[housing]\nyoungs_modulus_gpa = 130.0\npoisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\n",
    )
    .unwrap();
    expect_input_error(&["modal", p4.to_str().unwrap()], "housing.mesh");

    let p5 = dir.path().join("bad_damping.toml");
    std::fs::write(&p5, "[housing]\nmesh = \"x.msh\"\nyoungs_modulus_gpa = 130.0\npoisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\n[response]\nforces_csv = \"f.csv\"\ndamping_ratio = 1.5\n").unwrap();
    expect_input_error(
        &["response", p5.to_str().unwrap()],
        "response.damping_ratio",
    );

    let p6 = dir.path().join("misspelt.toml");
    std::fs::write(&p6, "[housing]\nmesh = \"x.msh\"\nyoungs_modulus_gpa = 130.0\npoisson_ration = 0.25\ndensity_kg_m3 = 7300.0\n").unwrap();
    expect_input_error(&["modal", p6.to_str().unwrap()], "poisson_ration");

    if gmsh_available() {
        let case = write_case(dir.path(), "");
        let bad = dir.path().join("bad.csv");
        std::fs::write(&bad, "time_s,pinion_a_fx_n\n0,1\n").unwrap();
        expect_input_error(
            &[
                "response",
                case.to_str().unwrap(),
                "--forces",
                bad.to_str().unwrap(),
            ],
            "response.forces_csv",
        );
    } else {
        eprintln!("skipped: gmsh not found — forces CSV validation test NOT run");
    }
}

/// A single simply supported shaft (pins of 1e12 N/m at both ends, axial and
/// torsional support at one), loaded at the mid-span disk "mid".
fn write_shaft_case(dir: &Path, response: &str) -> PathBuf {
    let text = format!(
        "[[shaft]]\nname = \"s\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850.0\nmodes = 8\nelements_per_segment = 10\nsegments = [ {{ length_mm = 600.0, outer_diameter_mm = 40.0 }} ]\ndisks = [ {{ name = \"mid\", position_mm = 300.0, mass_kg = 5.0, polar_inertia_kg_m2 = 0.01, diametral_inertia_kg_m2 = 0.005 }} ]\nbearings = [\n  {{ name = \"a\", position_mm = 0.0, radial_stiffness_n_per_m = 1e12, axial_stiffness_n_per_m = 1e12, torsional_stiffness_nm_per_rad = 1e6 }},\n  {{ name = \"b\", position_mm = 600.0, radial_stiffness_n_per_m = 1e12 }},\n]\n[response]\n{response}"
    );
    let p = dir.join("shaft.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn channel<'a>(v: &'a serde_json::Value, node: &str, dir: &str) -> &'a serde_json::Value {
    v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["node"] == node && c["direction"] == dir)
        .unwrap()
}

/// Shaft response from the CLI, harmonic and from a CSV. Quasi-static checks
/// (the force's 5 Hz is 1/40 of the first bending mode, ≈ 200 Hz): the two
/// bearings share the mid-span force equally and their sum equals it — to
/// (f/f₁)² ≈ 1e-3 for the harmonic amplitude; for the slowly ramped CSV force,
/// whose ringing has decayed (ζ = 0.05, 0.5 s), to 1e-4.
#[test]
fn shaft_response_harmonic_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_shaft_case(
        dir.path(),
        "force_at = \"mid\"\nforce_direction = [0.0, 1.0, 0.0]\nharmonic_force_n = 1000.0\nmesh_frequency_hz = 5.0\ndamping_ratio = 0.05\nresidual_flexibility = true\n",
    );
    let v = json_of(["response", case.to_str().unwrap(), "--json"]);
    assert_eq!(v["shaft"], "s");
    let ra = channel(&v, "a", "y")["harmonic_bearing_force_n"][0]
        .as_f64()
        .unwrap();
    let rb = channel(&v, "b", "y")["harmonic_bearing_force_n"][0]
        .as_f64()
        .unwrap();
    assert!(((ra + rb) / 1000.0 - 1.0).abs() < 2e-3, "{ra} + {rb}");
    assert!((ra / rb - 1.0).abs() < 1e-6);
    assert!(
        channel(&v, "mid", "y")["harmonic_displacement_um"][0]
            .as_f64()
            .unwrap()
            > 0.0
    );

    // A simulate-style CSV: the two halves' mesh forces, ramped over 0.2 s.
    let mut s = String::from("time_s,mesh_force_1_n,mesh_force_2_n\n");
    for j in 0..=2000 {
        let t = j as f64 * 2.5e-4;
        let r = (t / 0.2).min(1.0);
        let w = 400.0 * (0.5 - 0.5 * (std::f64::consts::PI * r).cos());
        s.push_str(&format!("{t:e},{w:e},{w:e}\n"));
    }
    let csv = dir.path().join("time_series.csv");
    std::fs::write(&csv, s).unwrap();
    let out = bin()
        .args(["response", case.to_str().unwrap(), "--json", "--forces"])
        .arg(&csv)
        .arg("--out")
        .arg(dir.path().join("r"))
        .output()
        .unwrap();
    assert_success(&out);
    let text = std::fs::read_to_string(dir.path().join("r/shaft_response.csv")).unwrap();
    let head: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let col = |name: &str| last[head.iter().position(|h| *h == name).unwrap()];
    let (fa, fb) = (col("a_fy_n"), col("b_fy_n"));
    assert!(((fa + fb) / 800.0 - 1.0).abs() < 1e-4, "{fa} + {fb}");
    assert!(dir.path().join("r/summary.json").exists());
}

/// Bad shaft-response input: exit 2 and the key named.
#[test]
fn shaft_response_input_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (resp, key) in [
        ("force_at = \"nope\"\nharmonic_force_n = 1.0\nmesh_frequency_hz = 5.0\n", "response.force_at"),
        ("force_at = \"mid\"\nharmonic_force_n = 1.0\n", "response.mesh_frequency_hz"),
        ("force_at = \"mid\"\nforce_direction = [0.0, 0.0, 0.0]\nharmonic_force_n = 1.0\nmesh_frequency_hz = 5.0\n", "response.force_direction"),
        ("force_at = \"mid\"\nshaft = \"t\"\nharmonic_force_n = 1.0\nmesh_frequency_hz = 5.0\n", "response.shaft"),
        ("force_at = \"mid\"\n", "response.forces_csv"),
        ("force_at = \"mid\"\nforces_csv = \"x.csv\"\nharmonic_force_n = 1.0\nmesh_frequency_hz = 5.0\n", "response.harmonic_force_n"),
    ] {
        let case = write_shaft_case(dir.path(), resp);
        let out = bin()
            .args(["response", case.to_str().unwrap()])
            .output()
            .unwrap();
        assert_input_error(&out, key, "");
    }
}
