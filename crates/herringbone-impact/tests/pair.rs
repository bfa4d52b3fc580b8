//! The impact of paper 000's 17/44 pair with given mesh-in states (no LTCA): checks
//! that hold whatever the LTCA gives.

use herringbone_impact::*;

const CASE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

fn pair() -> herringbone_geometry::GearPair {
    herringbone_geometry::from_case(CASE, "paper000").unwrap()
}

fn state(d: f64) -> MeshInCondition {
    // 1.5e9 N/m per half and an incoming pair carrying 5 %: magnitudes of the order
    // an LTCA gives for this pair; the checks below do not depend on them.
    MeshInCondition::from_stiffness_and_share(d, 1.5e9, 0.05).unwrap()
}

#[test]
fn halves_agree_energy_balances_and_cushioned_is_lower() {
    let p = pair();
    let a = analyse(&p, [state(2e-6), state(2e-6)], &ImpactOptions::default()).unwrap();
    assert_eq!(a.halves[0], a.halves[1]);
    let h = &a.halves[0];
    let r = &h.result;
    let u = r.strain_energy_impacting_pair + r.strain_energy_other_pairs;
    // Rounding only: 1e-14 relative.
    assert!((u - r.kinetic_energy).abs() < 1e-14 * r.kinetic_energy);
    assert!(r.force < r.force_literature && r.force > 0.0);
    // D on the gear's tip circle.
    assert!((h.corner.radius_o2d - p.gear.tip_radius).abs() < 1e-12);
    // δ_t = δ_n / cos β_b.
    assert!((h.transverse_deflection - 2e-6 / p.base_helix_angle.cos()).abs() < 1e-18);
    assert!(h.width_fraction() > 0.0 && h.width_fraction() < 1.0);
}

#[test]
fn zero_deflection_gives_zero_impact() {
    let a = analyse(&pair(), [state(0.0), state(0.0)], &ImpactOptions::default()).unwrap();
    for h in &a.halves {
        assert!(h.impact_velocity.abs() < 1e-9);
        assert!(h.result.force.abs() < 1e-3 && h.result.force_literature.abs() < 1e-3);
        assert!(h.force_table(64).iter().all(|f| f.abs() < 1e-3));
    }
}

#[test]
fn force_is_linear_in_speed() {
    let p1 = pair();
    let mut p2 = p1.clone();
    p2.operating.pinion_speed *= 2.5;
    let o = ImpactOptions::default();
    let a1 = analyse(&p1, [state(2e-6); 2], &o).unwrap();
    let a2 = analyse(&p2, [state(2e-6); 2], &o).unwrap();
    let (f1, f2) = (a1.halves[0].result.force, a2.halves[0].result.force);
    assert!((f2 - 2.5 * f1).abs() < 1e-12 * f2, "{f1} {f2}");
    let (l1, l2) = (
        a1.halves[0].result.force_literature,
        a2.halves[0].result.force_literature,
    );
    assert!((l2 - 2.5 * l1).abs() < 1e-12 * l2);
}

#[test]
fn half_inertia_share_divides_force_by_sqrt2() {
    let p = pair();
    let whole = analyse(&p, [state(2e-6); 2], &ImpactOptions::default()).unwrap();
    let half = analyse(
        &p,
        [state(2e-6); 2],
        &ImpactOptions {
            inertia_share: InertiaShare::Half,
            ..ImpactOptions::default()
        },
    )
    .unwrap();
    let ratio = whole.halves[0].result.force / half.halves[0].result.force;
    assert!((ratio - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn study_keeps_the_clearance_and_lowers_contact_ratio_with_positive_coefficient() {
    let spec = herringbone_geometry::spec_from_case(CASE, "paper000").unwrap();
    let rows = contact_ratio_study_with(
        &spec,
        &PAPER000_COEFFICIENTS,
        &ImpactOptions::default(),
        |_| Ok([state(2e-6); 2]),
    )
    .unwrap();
    let base_clearance = spec.gear.dedendum_coefficient - spec.pinion.addendum_coefficient;
    for w in rows.windows(2) {
        // Coefficients fall along the list, so the contact ratio must rise.
        assert!(w[1].analysis.total_contact_ratio > w[0].analysis.total_contact_ratio);
    }
    for r in &rows {
        let c = r.gear_dedendum_coefficient - r.pinion_addendum_coefficient;
        assert!((c - base_clearance).abs() < 1e-12);
        assert!((r.pinion_addendum_coefficient - (1.0 - r.coefficient)).abs() < 1e-12);
    }
}

#[test]
fn corner_gap_agrees_with_the_ltca_independent_implementation() {
    // The LTCA computes the gap between the gear's tip corner and the pinion flank for a
    // gear flank crossing the line of action at s (its own derivation, in its own frame).
    // At our first-contact position that gap must be exactly the deflection made up.
    let p = pair();
    let model =
        herringbone_contact::HalfModel::new(&p, &herringbone_contact::StiffnessSettings::default())
            .unwrap();
    let g = corner_geometry(&p).unwrap();
    let cb = p.base_helix_angle.cos();
    for dn in [0.5e-6, 2e-6, 10e-6] {
        let c = corner_contact(&g, dn / cb).unwrap();
        let gap = model.corner_gap_normal(c.gear_roll);
        // Two independent solutions of the same involute geometry: agreement to 1e-6 of δ
        // (angles of ~1 rad differenced to ~1e-5 rad lose ~5 digits of 16).
        assert!((gap - dn).abs() < 1e-6 * dn + 1e-15, "gap {gap} vs {dn}");
    }
}

#[test]
fn outcome_round_trips_through_json_with_its_study() {
    let p = pair();
    let o = ImpactOptions {
        table_points: 64,
        ..ImpactOptions::default()
    };
    let a = analyse(&p, [state(2e-6), state(3e-6)], &o).unwrap();
    let rows =
        contact_ratio_study_with(
            &p.spec,
            &PAPER000_COEFFICIENTS,
            &o,
            |_| Ok([state(2e-6); 2]),
        )
        .unwrap();
    let out = ImpactOutcome::from_parts(a, Some(rows));
    let s = serde_json::to_string(&out).unwrap();
    let back: ImpactOutcome = serde_json::from_str(&s).unwrap();
    assert_eq!(back, out);
    let v = serde_json::to_value(&out.summary).unwrap();
    // The right half (larger δ) governs; the study has paper 000's five rows.
    assert_eq!(v["governing_half"], "right");
    assert_eq!(v["inertia_share"], "whole");
    assert_eq!(v["compliance_definition"], "impact_mean");
    assert_eq!(v["study"].as_array().unwrap().len(), 5);
    assert_eq!(v["study"][0]["paper000_impact_force_n"], 8896.0);
    assert_eq!(out.force_table.phase.len(), 64);
    assert_eq!(
        out.force_table.right,
        out.analysis.halves[1].force_table(64)
    );
}
