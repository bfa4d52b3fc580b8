//! Results a user can trust (issue 13 items 1, 2, 5, 6): the physical impact
//! pulse, no silent invented inputs, the steady state with its evidence, and the
//! spectrum's largest peaks.

mod common;
use common::{assert_input_error, assert_success, json_of, run, stderr, write_case};

const MARINE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");
const CASE_330: &str = include_str!("../../../examples/paper000_contact_ratio_330.toml");
const GEOMETRY_ONLY: &str = include_str!("../../../examples/paper001_31x102.toml");

fn file(text: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = write_case(dir.path(), "case.toml", text);
    let s = p.to_str().unwrap().to_string();
    (dir, s)
}

fn keys(v: &serde_json::Value) -> Vec<String> {
    v["assumptions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["key"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn impact_pulse_lasts_the_corner_contact_by_default() {
    let (_d, p) = file(CASE_330);
    let v = json_of(["impact", &p, "--json"]);
    let h = &v["halves"]["left"];
    let t_d = h["corner_contact_time_s"].as_f64().unwrap();
    let t_c = h["contact_time_s"].as_f64().unwrap();
    let t_p = h["pulse_duration_s"].as_f64().unwrap();
    // The pulse is the corner contact D -> B2 (24.8 µs at paper 000's point,
    // docs/validation.md), far shorter than the free collision (1.08 ms).
    assert_eq!(t_p, t_d);
    assert!(t_d > 1e-6 && t_d < 0.1 * t_c, "t_D {t_d} vs t_c {t_c}");
    // Its mean is the half-sine's impulse per period, 2 F_s t_p / (π T_m).
    let f = h["impact_force_n"].as_f64().unwrap();
    let tm = v["mesh_period_s"].as_f64().unwrap();
    let mean = h["mean_impact_force_n"].as_f64().unwrap();
    assert!((mean - 2.0 * f * t_p / (std::f64::consts::PI * tm)).abs() < 1e-9 * mean);
    assert!(keys(&v).contains(&"impact.pulse_duration".to_string()));
    // The old default and an explicit duration stay available.
    let (_d, p) = file(&format!(
        "{CASE_330}\n[impact]\npulse_duration = \"free_collision\"\n"
    ));
    let v = json_of(["impact", &p, "--json"]);
    let h = &v["halves"]["left"];
    assert_eq!(h["pulse_duration_s"], h["contact_time_s"]);
    assert!(!keys(&v).contains(&"impact.pulse_duration".to_string()));
    let (_d, p) = file(&format!("{CASE_330}\n[impact]\npulse_duration_ms = 0.1\n"));
    let v = json_of(["impact", &p, "--json"]);
    let t = v["halves"]["left"]["pulse_duration_s"].as_f64().unwrap();
    assert!((t - 1e-4).abs() < 1e-18);
}

#[test]
fn corner_contact_pulse_keeps_the_teeth_on_the_drive_side() {
    // With the free-collision pulse the mean mesh force went negative (−1456 N)
    // and the teeth sat in back-side contact 45 % of the time (docs/validation.md,
    // Table 3). The corner-contact pulse's mean is below the load.
    let text = CASE_330
        .replace("discard_cycles = 100", "discard_cycles = 40")
        .replace("keep_cycles = 200", "keep_cycles = 40");
    let (_d, p) = file(&text);
    let v = json_of(["simulate", &p, "--json"]);
    let back = v["back_side_contact_fraction"].as_f64().unwrap();
    let mean = v["mean_dynamic_mesh_force_n"].as_f64().unwrap();
    let stat = v["static_mesh_force_n"].as_f64().unwrap();
    assert_eq!(back, 0.0);
    // The mesh carries the load: the mean is the static force less the impact's
    // mean share (a few %).
    assert!(mean > 0.9 * stat && mean < 1.1 * stat, "{mean} vs {stat}");
}

#[test]
fn geometry_only_case_computes_what_it_needs_and_says_so() {
    let (_d, p) = file(GEOMETRY_ONLY);
    let out = run(["simulate", &p, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let k = keys(&v);
    for key in [
        "mesh.stiffness",
        "mesh.impact",
        "damping.ratio",
        "pinion.inertia_kg_m2",
    ] {
        assert!(k.contains(&key.to_string()), "{key} not in {k:?}");
    }
    let err = stderr(&out);
    assert!(err.contains("note: mesh.stiffness = \"ltca\""), "{err}");
    // No invented 1.5e9 N/m or 6000 N anywhere.
    assert!(!err.contains("1.5e9") && !err.contains("6000"), "{err}");
    let a = v["assumptions"].as_array().unwrap();
    assert!(a.iter().all(|a| a["why"].as_str().unwrap().len() > 10));
}

#[test]
fn shapes_without_their_values_are_refused() {
    let cases = [
        (
            "[mesh]\nstiffness = \"constant\"\n",
            "mesh.mean_stiffness_n_per_m",
        ),
        (
            "[mesh]\nstiffness = \"contact_ratio\"\nfluctuation = 0.1\n",
            "mesh.mean_stiffness_n_per_m",
        ),
        (
            "[mesh]\nimpact = \"half_sine\"\nimpact_width_fraction = 0.1\n",
            "mesh.impact_peak_n",
        ),
        (
            "[mesh]\nimpact_peak_n = 5000.0\n",
            "mesh.impact_width_fraction",
        ),
    ];
    for (extra, key) in cases {
        let (_d, p) = file(&format!("{GEOMETRY_ONLY}\n{extra}"));
        assert_input_error(&run(["simulate", &p, "--json"]), key, extra);
    }
}

#[test]
fn geometry_lists_no_dynamics_assumptions() {
    let v = json_of(["geometry", "--json"]);
    assert!(keys(&v).is_empty(), "{:?}", keys(&v));
}

#[test]
fn builtin_steady_state_is_period_one_with_its_evidence() {
    let out = run(["simulate", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let o = &v["orbit"];
    assert_eq!(o["kind"], "periodic", "{o}");
    assert_eq!(o["period_cycles"], 1);
    assert_eq!(v["steady_state_period_cycles"], 1);
    let d = o["return_distances"].as_array().unwrap();
    assert_eq!(d.len(), 8);
    assert!(d[0].as_f64().unwrap() <= o["tolerance"].as_f64().unwrap());
    let text = run(["simulate"]);
    let t = String::from_utf8_lossy(&text.stdout);
    assert!(
        t.contains("period-1 orbit") && t.contains("return distances"),
        "{t}"
    );
}

#[test]
fn a_run_without_impact_reports_its_period() {
    let text = MARINE.replace("impact = \"half_sine\"", "impact = \"none\"");
    assert_ne!(text, MARINE);
    let (_d, p) = file(&text);
    let v = json_of(["simulate", &p, "--json"]);
    assert_eq!(v["orbit"]["kind"], "periodic", "{}", v["orbit"]);
    assert!(v["steady_state_period_cycles"].as_u64().unwrap() >= 1);
}

#[test]
fn spectrum_summary_lists_the_largest_peaks_with_their_orders() {
    let v = json_of(["simulate", "--json"]);
    let p = v["largest_spectrum_peaks"].as_array().unwrap();
    assert_eq!(p.len(), 8);
    let amp: Vec<f64> = p
        .iter()
        .map(|p| p["mesh_acceleration_amplitude_m_s2"].as_f64().unwrap())
        .collect();
    assert!(
        amp.windows(2).all(|w| w[0] >= w[1]),
        "largest first: {amp:?}"
    );
    let orders: Vec<f64> = p
        .iter()
        .map(|p| p["mesh_order"].as_f64().unwrap())
        .collect();
    // The built-in run's 7× and 8× lines are among its largest (issue 13): a list
    // of harmonics 1-6 hid them.
    assert!(
        orders[..3].iter().any(|o| (o - 7.0).abs() < 1e-6),
        "{orders:?}"
    );
    assert!(
        orders[..3].iter().any(|o| (o - 8.0).abs() < 1e-6),
        "{orders:?}"
    );
    for (q, o) in p.iter().zip(&orders) {
        let f = q["frequency_hz"].as_f64().unwrap();
        assert!((f / v["mesh_frequency_hz"].as_f64().unwrap() - o).abs() < 1e-12);
    }
}

/// The spectrum plot shows every peak the summary lists, with its order marked
/// (it stopped at 8.5 f_m while the 9×-14× lines of ε = 3.30 were among the
/// largest listed).
#[test]
fn spectrum_plot_reaches_every_listed_peak_with_its_order_marked() {
    let (d, p) = file(CASE_330);
    let dir = d.path().join("run");
    let out = run(["simulate", &p, "--out", dir.to_str().unwrap(), "--quiet"]);
    assert_success(&out);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let svg = std::fs::read_to_string(dir.join("spectrum.svg")).unwrap();
    let peaks = v["largest_spectrum_peaks"].as_array().unwrap();
    assert!(!peaks.is_empty());
    for q in peaks {
        let order = q["mesh_order"].as_f64().unwrap().round();
        assert!(
            svg.contains(&format!(">{order}×f_m</text>")),
            "peak of order {order} ({} Hz) not marked on spectrum.svg",
            q["frequency_hz"]
        );
    }
}
