//! The backlash study of papers 002/003 through `herringbone sweep` on the contact
//! multibody model: the start-up peak force and the steady speed fluctuation grow
//! with backlash (the papers' trend), and a second run resumes every point.

use std::process::Command;

fn csv_column(text: &str, name: &str) -> Vec<f64> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(j).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn backlash_sweep_on_multibody_model_shows_papers_trend_and_resumes() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let dir = tempfile::tempdir().unwrap();
    let run = || {
        Command::new(env!("CARGO_BIN_EXE_herringbone"))
            .current_dir(root)
            .args([
                "sweep",
                "examples/paper002_startup_backlash_0.toml",
                "--set",
                "pair.normal_backlash_mm=0,0.1",
                "--json",
                "--out",
            ])
            .arg(dir.path())
            .output()
            .unwrap()
    };
    let first = run();
    assert!(
        first.status.success(),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let csv = std::fs::read_to_string(dir.path().join("sweep.csv")).unwrap();
    let peak = csv_column(&csv, "startup_peak_mesh_force_n");
    let speed = csv_column(&csv, "steady_speed_range_deg_s");
    assert_eq!(peak.len(), 2);
    // The papers' trend: more backlash, harder start-up impact and larger speed jumps.
    assert!(peak[1] > 1.5 * peak[0], "peak force {peak:?}");
    assert!(speed[1] > speed[0], "speed range {speed:?}");
    // The sweep shows the start-up's own quantities (13.7): its table columns and
    // one plot per headline quantity, no (empty) bifurcation diagram.
    let v: serde_json::Value = serde_json::from_slice(&first.stdout).unwrap();
    assert_eq!(v["analysis"], "simulate");
    assert!(dir
        .path()
        .join("startup_peak_mesh_force_n_vs_pair_normal_backlash_mm.svg")
        .exists());
    assert!(!dir
        .path()
        .join("bifurcation_pair_normal_backlash_mm.svg")
        .exists());
    let text = Command::new(env!("CARGO_BIN_EXE_herringbone"))
        .current_dir(root)
        .args([
            "sweep",
            "examples/paper002_startup_backlash_0.toml",
            "--set",
            "pair.normal_backlash_mm=0,0.1",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("startup_peak_mesh_force_n") && !text.contains("rms_axial"),
        "{text}"
    );
    let second = run();
    assert!(second.status.success());
    let v: serde_json::Value = serde_json::from_slice(&second.stdout).unwrap();
    assert_eq!(v["resumed_points"].as_u64(), Some(2), "{v}");
}

/// The multibody contact takes each tooth's deviations, so a tolerance study of a
/// start-up case runs (the sweep's check once refused `deviations.sample` as never read
/// by the multibody model) and its gearboxes differ: the start-up peak force is not the
/// same for every sample.
#[test]
fn tolerance_study_of_a_multibody_start_up_draws_different_gearboxes() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let out = Command::new(env!("CARGO_BIN_EXE_herringbone"))
        .current_dir(root)
        .args([
            "tolerance",
            "examples/paper002_startup_backlash_0.1.toml",
            "--grade",
            "6",
            "--samples",
            "4",
            "--seed",
            "1",
            "--json",
            "--quiet",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let o = v["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["key"] == "startup_peak_mesh_force_n")
        .unwrap_or_else(|| panic!("no start-up peak in {v}"));
    let (lo, hi) = (o["min"].as_f64().unwrap(), o["max"].as_f64().unwrap());
    assert!(hi > lo, "every sample gave {lo} N");
}
