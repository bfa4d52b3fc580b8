//! Properties of the corner contact over random standard pairs and deflections.

use herringbone_impact::{corner_contact, CornerGeometry};
use proptest::prelude::*;

fn geometry(z1: f64, z2: f64, m: f64, alpha_deg: f64, ha: f64) -> Option<CornerGeometry> {
    let a = alpha_deg.to_radians();
    let (r1, r2) = (z1 * m / 2.0, z2 * m / 2.0);
    CornerGeometry::new(r1 * a.cos(), r2 * a.cos(), r2 + ha * m, r1 + r2, a).ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn corner_point_invariants(
        z1 in 14.0f64..40.0, z2 in 20.0f64..120.0, m in 1e-3f64..10e-3,
        alpha in 17.0f64..25.0, ha in 0.8f64..1.2, d_rel in 1e-6f64..3e-3,
    ) {
        let g = geometry(z1.round(), z2.round(), m, alpha, ha);
        prop_assume!(g.is_some());
        let g = g.unwrap();
        // Deflection as a fraction of the module: 1e-6 .. 3e-3 of m_n (1 nm to 30 µm).
        let delta = d_rel * m;
        let c = corner_contact(&g, delta);
        prop_assume!(c.is_ok());
        let c = c.unwrap();
        // On the tip circle to rounding.
        prop_assert!((c.radius_o2d - g.tip_radius_gear).abs() < 1e-12 * g.tip_radius_gear);
        // The paper's θ formula is the geometric angle.
        prop_assert!((c.theta - c.theta_paper_formula(&g)).abs() < 1e-9);
        // Early contact, closing velocity, instantaneous base radius below r_b2.
        prop_assert!(c.gear_roll < c.mesh_in_roll);
        prop_assert!(c.instantaneous_base_radius_gear < g.base_radius_gear);
        prop_assert!(c.impact_velocity(&g, 100.0) > 0.0);
        // A larger deflection moves D further and raises v_s (monotone).
        if let Ok(c2) = corner_contact(&g, 1.5 * delta) {
            prop_assert!(c2.gear_roll < c.gear_roll);
            prop_assert!(c2.impact_velocity(&g, 100.0) > c.impact_velocity(&g, 100.0));
        }
    }
}
