//! The outcomes of `modal` and `response` round-trip through JSON unchanged
//! (serialise, read back, equal), and the summaries alone read back into the
//! same variant (the untagged housing/shaft enums).

use herringbone_core::Doc;
use herringbone_structure::outcome::{ResponseSummary, StructureModalSummary, StructureMode};
use herringbone_structure::{study, ResponseOutcome, StructureCase, StructureModalOutcome};
use std::path::{Path, PathBuf};
use std::process::Command;

fn case(text: &str, file: &str) -> StructureCase {
    StructureCase::from_doc(&Doc::parse(text, file).unwrap()).unwrap()
}

fn round_trip<T>(x: &T) -> T
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let s = serde_json::to_string(x).unwrap();
    serde_json::from_str(&s).unwrap()
}

const SHAFT: &str = "[[shaft]]\nname = \"s\"\nyoungs_modulus_gpa = 210.0\npoisson_ratio = 0.3\n\
    density_kg_m3 = 7850.0\nmodes = 6\nelements_per_segment = 8\n\
    segments = [ { length_mm = 600.0, outer_diameter_mm = 40.0 } ]\n\
    disks = [ { name = \"mid\", position_mm = 300.0, mass_kg = 5.0, polar_inertia_kg_m2 = 0.01, diametral_inertia_kg_m2 = 0.005 } ]\n\
    bearings = [\n  { name = \"a\", position_mm = 0.0, radial_stiffness_n_per_m = 1e9, axial_stiffness_n_per_m = 1e9, torsional_stiffness_nm_per_rad = 1e6, radial_damping_n_s_per_m = 100.0 },\n  \
    { name = \"b\", position_mm = 600.0, radial_stiffness_n_per_m = 1e9 },\n]\n";

#[test]
fn shaft_modal_outcome_round_trips() {
    let o = study::modal(&case(SHAFT, "shaft.toml")).unwrap();
    assert_eq!(o.summary.model, "shaft");
    assert_eq!(o.summary.modes.len(), 6);
    assert!(matches!(o.summary.modes[0], StructureMode::Shaft(_)));
    assert!(o.housing.is_none());
    let back: StructureModalOutcome = round_trip(&o);
    assert_eq!(back, o);
    let s: StructureModalSummary = round_trip(&o.summary);
    assert_eq!(s, o.summary);
    // the summary's JSON has no `housing` key without a housing
    let v = serde_json::to_value(&o.summary).unwrap();
    assert!(v.get("housing").is_none());
    assert!(v["modes"][0]["shape"]["z_mm"].as_array().unwrap().len() > 8);
}

#[test]
fn shaft_response_outcomes_round_trip() {
    // harmonic only
    let text = format!(
        "{SHAFT}[response]\nforce_at = \"mid\"\nharmonic_force_n = 1000.0\nmesh_frequency_hz = 5.0\n"
    );
    let o = study::response(&case(&text, "shaft.toml"), None).unwrap();
    let ResponseSummary::Shaft(s) = &o.summary else {
        panic!("a shaft summary")
    };
    assert_eq!(s.samples, 0);
    assert!(s.time_step_s.is_none());
    let a = s.channels.iter().find(|c| c.node == "a").unwrap();
    assert!(a.peak_bearing_force_n.is_some());
    let m = s.channels.iter().find(|c| c.node == "mid").unwrap();
    assert!(m.peak_bearing_force_n.is_none());
    assert_eq!(round_trip(&o), o);
    assert_eq!(round_trip(&o.summary), o.summary);

    // from a CSV given as `forces` (replaces the harmonic input)
    let dir = tempdir("shaft");
    let csv = dir.join("f.csv");
    let mut s = String::from("time_s,mesh_force_1_n,mesh_force_2_n\n");
    for j in 0..400 {
        let t = j as f64 * 1e-3;
        s.push_str(&format!("{t:e},{:e},100\n", 50.0 * (31.4 * t).sin()));
    }
    std::fs::write(&csv, s).unwrap();
    let o: ResponseOutcome = study::response(&case(&text, "shaft.toml"), Some(&csv)).unwrap();
    let ResponseSummary::Shaft(s) = &o.summary else {
        panic!("a shaft summary")
    };
    assert_eq!(s.samples, 400);
    assert!(s.time_step_s.is_some());
    assert_eq!(round_trip(&o), o);
    assert_eq!(round_trip(&o.summary), o.summary);
    std::fs::remove_dir_all(&dir).ok();
}

fn tempdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hb-structure-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn gmsh_available() -> bool {
    Command::new("gmsh")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The housing of examples/housing/housing.geo, coarse (150 mm, tet10): modal and
/// response outcomes round-trip.
#[test]
fn housing_outcomes_round_trip() {
    if !gmsh_available() {
        eprintln!("skipped: gmsh not found — housing outcome test NOT run");
        return;
    }
    let geo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/housing/housing.geo");
    let dir = tempdir("housing");
    let fm = 516.7;
    let names = ["pinion_a", "pinion_b", "gear_a", "gear_b"];
    let mut s = String::from("time_s");
    for n in names {
        s.push_str(&format!(",{n}_fx_n,{n}_fy_n,{n}_fz_n"));
    }
    s.push('\n');
    let dt = 1.0 / (fm * 20.0);
    for j in 0..200 {
        let t = j as f64 * dt;
        s.push_str(&format!("{t:e}"));
        for _ in names {
            let f = 1000.0 * (2.0 * std::f64::consts::PI * fm * t).sin();
            s.push_str(&format!(",{f:e},{:e},0", 0.5 * f));
        }
        s.push('\n');
    }
    std::fs::write(dir.join("bearing_forces.csv"), s).unwrap();
    let text = format!(
        "[housing]\ngeo = \"{}\"\nmesh_size_mm = 150.0\nelement_order = 2\nyoungs_modulus_gpa = 130.0\n\
         poisson_ratio = 0.25\ndensity_kg_m3 = 7300.0\nclamped = [\"bolt_holes\"]\nmodes = 4\n\
         [response]\nforces_csv = \"bearing_forces.csv\"\nmesh_frequency_hz = {fm}\nstress_times_s = [0.005]\n\
         points = [{{ name = \"A\", group = \"pinion_a\" }}, {{ name = \"B\", x_mm = 340.0, y_mm = 100.0, z_mm = 320.0 }}]\n",
        geo.display()
    );
    let file = dir.join("case.toml");
    let file = file.to_str().unwrap();
    let c = case(&text, file);
    let o = study::modal(&c).unwrap();
    assert_eq!(o.summary.model, "housing");
    assert!(matches!(o.summary.modes[0], StructureMode::Housing(_)));
    let h = o.housing.as_ref().unwrap();
    assert_eq!(h.mode_displacements.len(), 4);
    assert_eq!(h.grid.nodes_per_cell, 10);
    assert_eq!(round_trip(&o), o);
    assert_eq!(round_trip(&o.summary), o.summary);

    // forces_csv resolved against the case file's directory
    let r = study::response(&c, None).unwrap();
    let ResponseSummary::Housing(s) = &r.summary else {
        panic!("a housing summary")
    };
    assert_eq!(s.points.len(), 6);
    assert_eq!(s.mesh_frequency_hz, Some(fm));
    assert_eq!(round_trip(&r), r);
    assert_eq!(round_trip(&r.summary), r.summary);
    std::fs::remove_dir_all(&dir).ok();
}
