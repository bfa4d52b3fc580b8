//! LTCA invariants, limits and paper 001's trends.

use herringbone_contact::compliance::{SectionIntegrals, ToothElastic};
use herringbone_contact::profile::ToothSection;
use herringbone_contact::{MeshCycle, StiffnessSettings};
use herringbone_geometry::GearPair;

const PAPER001: &str = include_str!("../../../examples/paper001_stiffness_hub.toml");

fn case(replacements: &[(&str, &str)], stiffness: &str) -> String {
    let mut t = PAPER001.to_string();
    for (a, b) in replacements {
        assert!(t.contains(a), "{a}");
        t = t.replace(a, b);
    }
    // Replace the [stiffness] section by the test's own.
    let cut = t.find("[stiffness]").unwrap();
    t.truncate(cut);
    t.push_str("[stiffness]\n");
    t.push_str(stiffness);
    t
}

fn run(text: &str) -> (GearPair, StiffnessSettings, MeshCycle) {
    let doc = herringbone_core::Doc::parse(text, "test.toml").unwrap();
    let pair = herringbone_geometry::from_doc(&doc).unwrap();
    let st = StiffnessSettings::from_doc(&doc).unwrap();
    let cycle = herringbone_contact::mesh_cycle(&pair, &st).unwrap();
    (pair, st, cycle)
}

#[test]
fn stiffness_outcome_round_trips_through_json() {
    let (pair, st, cycle) = run(&case(&[], "positions = 16\nslices = 8\n"));
    let o = herringbone_contact::StiffnessOutcome::new(&pair, &st, cycle).unwrap();
    let s = serde_json::to_string(&o).unwrap();
    let back: herringbone_contact::StiffnessOutcome = serde_json::from_str(&s).unwrap();
    assert_eq!(back, o);
    let v = serde_json::to_value(&o.summary).unwrap();
    assert_eq!(v["number_of_positions"], 16);
    assert_eq!(v["positions"]["phase"].as_array().unwrap().len(), 16);
    // Per-width stiffness in ISO's terms: k cos² β_b / b.
    let cb = pair.base_helix_angle.cos();
    let want = o.summary.mean_mesh_stiffness_n_per_m * cb * cb / (pair.face_width * 1e9);
    assert!((o.summary.mesh_stiffness_per_width_n_per_mm_um - want).abs() < 1e-12 * want);
}

fn p2p(v: &[f64]) -> f64 {
    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - v.iter().cloned().fold(f64::INFINITY, f64::min)
}

#[test]
fn herringbone_is_twice_a_half_for_symmetric_halves_and_shares_sum_to_one() {
    let (_, _, c) = run(&case(&[], "positions = 24\nslices = 24\n"));
    for k in 0..c.positions {
        let kl = c.halves[0].stiffness[k];
        // Same model, same phase, same load: identical to rounding.
        assert!((c.herringbone_stiffness[k] - 2.0 * kl).abs() <= 1e-12 * kl);
        for h in &c.halves {
            let s: f64 = h.load_share[k].iter().sum();
            assert!((s - 1.0).abs() < 1e-9, "sum of load sharing {s} at {k}");
            assert!(h.load_share[k].iter().all(|&v| v >= 0.0));
        }
    }
    assert!(
        (c.herringbone_mean_stiffness - 2.0 * c.halves[0].mean_stiffness).abs()
            < 1e-9 * c.herringbone_mean_stiffness
    );
    // Stagger by half a base pitch: the herringbone table is the sum of shifted halves.
    let (_, _, s) = run(&case(&[], "positions = 24\nslices = 24\nstagger = 0.5\n"));
    for k in 0..24 {
        let expect = s.halves[0].stiffness[k] + s.halves[0].stiffness[(k + 12) % 24];
        assert!(
            (s.herringbone_stiffness[k] - expect).abs() < 1e-6 * expect,
            "{k}"
        );
    }
    assert!(p2p(&s.herringbone_stiffness) <= p2p(&c.herringbone_stiffness) * (1.0 + 1e-9));
}

#[test]
fn stiffness_proportional_to_e_with_linear_contact_law() {
    // Linear contact law and no load-dependent engagement: every compliance is ∝ 1/E,
    // the contact set does not depend on E, so k ∝ E exactly.
    let st =
        "positions = 16\nslices = 16\ncontact_law = \"linear\"\nengagement_outside_path = false\n";
    let (_, _, a) = run(&case(
        &[("youngs_modulus_gpa = 209.0", "youngs_modulus_gpa = 100.0")],
        st,
    ));
    let (_, _, b) = run(&case(
        &[("youngs_modulus_gpa = 209.0", "youngs_modulus_gpa = 200.0")],
        st,
    ));
    for k in 0..16 {
        let r = b.halves[0].stiffness[k] / a.halves[0].stiffness[k];
        assert!((r - 2.0).abs() < 1e-9, "ratio {r}");
    }
    // With Weber's law and corner contact the model is homogeneous in (F, E): scaling
    // both by 2 doubles k exactly.
    let st = "positions = 16\nslices = 16\n";
    let (_, _, a) = run(&case(
        &[("youngs_modulus_gpa = 209.0", "youngs_modulus_gpa = 100.0")],
        st,
    ));
    let (_, _, b) = run(&case(
        &[
            ("youngs_modulus_gpa = 209.0", "youngs_modulus_gpa = 200.0"),
            ("load_torque_nm = 6000.0", "load_torque_nm = 12000.0"),
        ],
        st,
    ));
    for k in 0..16 {
        let r = b.halves[0].stiffness[k] / a.halves[0].stiffness[k];
        // 1e-7: the nonlinear contact iteration stops at 1e-9 relative change.
        assert!((r - 2.0).abs() < 1e-7, "ratio {r}");
    }
}

#[test]
fn spur_limit_equals_the_two_dimensional_potential_energy_stiffness() {
    // β = 0: every slice is the same spur tooth and the face coupling sees a uniform
    // load, so k = Σ_pairs b / (c̃₁ + c̃₂ + c_H) with the per-width compliances of the
    // potential-energy method (checked against Tian's closed form in the unit tests).
    let text = case(
        &[("helix_angle_deg = 28.2024", "helix_angle_deg = 0.0")],
        "positions = 20\nslices = 8\ncontact_law = \"linear\"\nengagement_outside_path = false\n",
    );
    let (pair, _, c) = run(&text);
    let path = pair.path_of_contact();
    let p = pair.transverse_base_pitch();
    let mut sections = Vec::new();
    for (g, name) in [(&pair.pinion, "pinion"), (&pair.gear, "gear")] {
        let sec = ToothSection::from_gear(g, name).unwrap();
        let el = ToothElastic {
            youngs_modulus: g.material.youngs_modulus,
            poisson_ratio: g.material.poisson_ratio,
            plane_strain: true,
            body_inner_radius: Some(g.bore_radius),
        };
        sections.push((SectionIntegrals::new(&sec), sec, el));
    }
    let e = pair.pinion.material.youngs_modulus;
    let nu = pair.pinion.material.poisson_ratio;
    let c_h = 4.0 * (1.0 - nu * nu) / (std::f64::consts::PI * e);
    for k in 0..20 {
        let mut kk = 0.0;
        for j in -1..4 {
            let s = path.start + (c.phase[k] + j as f64) * p;
            if s < path.start || s > path.end {
                continue;
            }
            let r1 = (pair.pinion.base_radius.powi(2) + s * s).sqrt();
            let t2 = path.line_of_action_length - s;
            let r2 = (pair.gear.base_radius.powi(2) + t2 * t2).sqrt();
            let c1 = sections[0]
                .0
                .compliance_at_radius(&sections[0].1, &sections[0].2, r1)
                .total();
            let c2 = sections[1]
                .0
                .compliance_at_radius(&sections[1].1, &sections[1].2, r2)
                .total();
            kk += pair.face_width / (c1 + c2 + c_h);
        }
        // 2e-3: the LTCA interpolates the compliance from a 257-point table.
        let ltca = c.halves[0].stiffness[k];
        assert!(
            (ltca / kk - 1.0).abs() < 2e-3,
            "position {k}: LTCA {ltca:.5e} vs 2-D {kk:.5e}"
        );
    }
    // Single-pair stiffness per width near the pitch point lies in the range the
    // potential-energy literature and ISO 6336 (c′_th ≈ 14–20 N/(mm µm)) report.
    let single = c.halves[0]
        .pair_stiffness
        .iter()
        .flatten()
        .cloned()
        .fold(0.0, f64::max);
    let per_width = single / (pair.face_width * 1e9);
    assert!(
        per_width > 8.0 && per_width < 30.0,
        "single-pair stiffness per width {per_width}"
    );
}

#[test]
fn converges_with_slices_and_positions() {
    let k = |n: usize, p: usize| {
        run(&case(&[], &format!("positions = {p}\nslices = {n}\n")))
            .2
            .halves[0]
            .mean_stiffness
    };
    let (k12, k24, k48) = (k(12, 16), k(24, 16), k(48, 16));
    // Mean stiffness: differences shrink, and 24 slices are within 1 % of 48.
    assert!((k24 - k12).abs() > (k48 - k24).abs());
    assert!((k24 / k48 - 1.0).abs() < 0.01, "{k24} {k48}");
    // Positions: the mean over 16 positions within 1 % of the mean over 64.
    let k64 = k(24, 64);
    assert!((k24 / k64 - 1.0).abs() < 0.01, "{k24} {k64}");
}

#[test]
fn loaded_contact_ratio_exceeds_unloaded_and_rises_with_load() {
    let eps = |t: f64| {
        let (_, _, c) = run(&case(
            &[("load_torque_nm = 6000.0", &format!("load_torque_nm = {t}"))],
            "positions = 32\nslices = 24\n",
        ));
        (
            c.halves[0].unloaded_contact_ratio,
            c.halves[0].loaded_contact_ratio,
        )
    };
    let (u, l1) = eps(1000.0);
    let (_, l3) = eps(3000.0);
    let (_, l6) = eps(6000.0);
    assert!(
        l1 > u && l3 > l1 && l6 > l3,
        "unloaded {u}, loaded {l1} {l3} {l6}"
    );
}

#[test]
fn misalignment_moves_load_to_one_end_and_lowers_stiffness() {
    let base = "positions = 16\nslices = 24\n";
    let (pair, _, a) = run(&case(&[], base));
    let (_, _, m) = run(&case(
        &[],
        &format!("{base}[stiffness.left]\nlead_slope_deviation_um = 20.0\n"),
    ));
    let centroid = |c: &MeshCycle| {
        let h = &c.halves[0];
        let (fz, f): (f64, f64) = h
            .points
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p.force * p.z, b + p.force));
        fz / f
    };
    let b = pair.face_width;
    assert!(
        (centroid(&a) / b - 0.5).abs() < 0.01,
        "aligned centroid {}",
        centroid(&a) / b
    );
    // Positive deviation opens the gap towards z = b: the load moves to z = 0.
    assert!(
        centroid(&m) / b < 0.45,
        "misaligned centroid {}",
        centroid(&m) / b
    );
    assert!(m.halves[0].mean_stiffness < a.halves[0].mean_stiffness);
    // The right half was not misaligned.
    assert!((m.halves[1].mean_stiffness / a.halves[1].mean_stiffness - 1.0).abs() < 1e-9);
}

#[test]
fn tip_relief_lowers_loaded_te_fluctuation_at_design_load() {
    // A spur version of the pair (contact ratio 1.7) where the unmodified LTE has the
    // classical single/double contact steps; relief about equal to the design
    // deflection, starting at the highest/lowest point of single contact.
    let spur = [("helix_angle_deg = 28.2024", "helix_angle_deg = 0.0")];
    let st = "positions = 40\nslices = 4\n";
    let (pair, _, a) = run(&case(&spur, st));
    let path = pair.path_of_contact();
    let r_start = |rb: f64, t: f64| 2e3 * (rb * rb + t * t).sqrt();
    let d1 = r_start(pair.pinion.base_radius, path.inner_single_point);
    let d2 = r_start(
        pair.gear.base_radius,
        path.line_of_action_length - path.outer_single_point,
    );
    let delta = a.halves[0]
        .elastic_approach
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        * 1e6;
    let m = format!("{st}[stiffness.modification]\npinion_tip_relief_um = {delta:.2}\npinion_tip_relief_start_diameter_mm = {d1}\ngear_tip_relief_um = {delta:.2}\ngear_tip_relief_start_diameter_mm = {d2}\n");
    let (_, _, r) = run(&case(&spur, &m));
    let (pa, pr) = (p2p(&a.halves[0].loaded_te), p2p(&r.halves[0].loaded_te));
    assert!(pr < 0.7 * pa, "LTE p2p without relief {pa:e}, with {pr:e}");
}

#[test]
fn hub_removed_is_stiffer_and_stiffness_rises_with_torque_and_e() {
    let st = "positions = 16\nslices = 24\n";
    let (pair, _, hub) = run(&case(&[], st));
    // Paper 001 Table 4: without the hub (a rim clamped 1.2 tooth depths below the root).
    let rim = 1.2 * 2.25 * pair.normal_module * 1e3;
    let (_, _, nohub) = run(&case(
        &[],
        &format!("{st}pinion_rim_thickness_mm = {rim}\ngear_rim_thickness_mm = {rim}\n"),
    ));
    assert!(nohub.halves[0].mean_stiffness > 1.03 * hub.halves[0].mean_stiffness);
    // Table 5: rising with torque, less and less (the mean over the cycle; the max is
    // affected by the slice discretisation at this resolution).
    let ks: Vec<f64> = [1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
        .iter()
        .map(|t| {
            run(&case(
                &[("load_torque_nm = 6000.0", &format!("load_torque_nm = {t}"))],
                st,
            ))
            .2
            .halves[0]
                .mean_stiffness
        })
        .collect();
    for w in ks.windows(2) {
        assert!(w[1] > w[0], "{ks:?}");
    }
    for w in ks.windows(3) {
        assert!(w[2] - w[1] < w[1] - w[0], "not asymptotic: {ks:?}");
    }
    // Table 6: linear in E at fixed torque. Weber's law and the load-dependent
    // engagement (larger at low E) bend the line slightly, as paper 001's own values do
    // (0.38 at 50 GPa vs 0.36 on the line through 200 GPa): the least-squares line
    // k = a + c E must explain more than 99.5 % of the variation.
    let ke: Vec<(f64, f64)> = [50.0, 100.0, 150.0, 200.0]
        .iter()
        .map(|e| {
            (
                *e,
                run(&case(
                    &[(
                        "youngs_modulus_gpa = 209.0",
                        &format!("youngs_modulus_gpa = {e}"),
                    )],
                    st,
                ))
                .2
                .halves[0]
                    .mean_stiffness,
            )
        })
        .collect();
    let n = ke.len() as f64;
    let (mx, my) = (
        ke.iter().map(|p| p.0).sum::<f64>() / n,
        ke.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = ke.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = ke.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = ke.iter().map(|p| (p.1 - my).powi(2)).sum();
    let r2 = sxy * sxy / (sxx * syy);
    assert!(r2 > 0.995, "R² {r2}: {ke:?}");
    assert!(ke.windows(2).all(|w| w[1].1 > w[0].1));
}

#[test]
fn mesh_in_state_is_consistent() {
    let (_, _, c) = run(&case(&[], "positions = 32\nslices = 24\n"));
    let mi = &c.mesh_in[0];
    assert!(
        mi.load_sharing_ratio > 0.0 && mi.load_sharing_ratio < 0.5,
        "{mi:?}"
    );
    // q_s = 1/(LSR k), q_r = 1/((1 − LSR) k): in parallel they give the mesh compliance.
    let k_par = 1.0 / mi.compliance_single_pair + 1.0 / mi.compliance_other_pairs;
    assert!((k_par / mi.mesh_stiffness - 1.0).abs() < 1e-9);
    assert!(mi.compliance_single_pair > mi.compliance_other_pairs);
    assert_eq!(c.halves[0].loaded_te[0], mi.loaded_te);
    // Any phase: periodic interpolation reproduces the table at the nodes.
    for k in 0..32 {
        assert!((c.herringbone_stiffness_at(c.phase[k]) - c.herringbone_stiffness[k]).abs() < 1e-6);
    }
}
