//! `housing.mesh_size_mm` far too small is refused before Gmsh meshes the .geo
//! (issue 16 item 2: Gmsh's work is unbounded before the estimate after meshing
//! can run). At 0.5 mm the example housing (V ≈ 3.14e7 mm³) forecasts
//! ≥ 6√2 V / h³ ≈ 2.1e9 tetrahedra, some 1600× the 4 × 16 GiB threshold; Gmsh
//! itself would run for days.

use std::path::Path;

mod common;
use common::{assert_input_error, run, stderr};

fn gmsh_available() -> bool {
    std::process::Command::new("gmsh")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn case(dir: &Path, size_mm: f64) -> std::path::PathBuf {
    let geo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/housing/housing.geo");
    let text = format!(
        "[housing]\ngeo = \"{}\"\nmesh_size_mm = {size_mm}\nelement_order = 2\n\
         youngs_modulus_gpa = 130.0\npoisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\n\
         clamped = [\"bolt_holes\"]\nmodes = 8\n",
        geo.display()
    );
    common::write_case(dir, "case.toml", &text)
}

#[test]
fn a_tiny_mesh_size_is_refused_before_gmsh_runs() {
    if !gmsh_available() {
        eprintln!("gmsh not installed: skipped");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let p = case(dir.path(), 0.5);
    let out = run(["modal", p.to_str().expect("utf-8 path")]);
    assert_input_error(&out, "housing.mesh_size_mm", "mesh_size_mm = 0.5");
    let err = stderr(&out);
    assert!(
        err.contains("= 0.5") && err.contains("before meshing"),
        "{err}"
    );
    assert!(err.contains("16 GiB"), "{err}");
}

/// On a terminal Gmsh's meshing shows the steps it has done (1D, 2D, 3D,
/// optimisation: the forecast's coarsest first-order mesh, which runs before the
/// refusal above), a fraction, where the bar read `0/1 Gmsh runs` until Gmsh ended.
#[test]
fn gmsh_meshing_counts_its_steps_on_a_terminal() {
    if !gmsh_available() {
        eprintln!("gmsh not installed: skipped");
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let p = case(dir.path(), 0.5);
    let cmd = format!(
        "'{}' modal '{}'",
        env!("CARGO_BIN_EXE_herringbone"),
        p.display()
    );
    let Ok(o) = std::process::Command::new("script")
        .args(["-qc", &cmd, "/dev/null"])
        .env("TERM", "xterm")
        .output()
    else {
        eprintln!("skipped: util-linux `script` (a pseudo-terminal) is not available");
        return;
    };
    let shown = String::from_utf8_lossy(&o.stdout);
    assert!(shown.contains("housing meshing (Gmsh)"), "{shown}");
    assert!(
        shown.contains("/4 Gmsh steps (1D, 2D, 3D, optimise"),
        "{shown}"
    );
    assert!(shown.contains("housing.mesh_size_mm"), "{shown}");
}
