//! Corner-contact (out-of-line) geometry at mesh-in, in the transverse plane.
//!
//! # Set-up
//! Pinion 1 (driving, centre O₁ at the origin) and gear 2 (driven, centre O₂ at
//! (a_w, 0)); the theoretical line of action N₁N₂ is tangent to both base circles
//! (N₁ on r_b1, N₂ on r_b2) and crosses O₁O₂ at the pitch point P under the working
//! transverse pressure angle α_w. Its direction u = (sin α_w, cos α_w) is the direction
//! in which the contact point travels; the length N₁N₂ is a_w sin α_w. A position on it
//! is the roll distance s from N₁. The theoretical start of contact B₂ is where the
//! driven gear's tip circle r_a2 cuts N₁N₂: s_B2 = a_w sin α_w − √(r_a2² − r_b2²).
//!
//! Every driving flank of the pinion is an involute of r_b1 whose normal at a point Q is
//! the tangent from Q to r_b1 (touching at T₁); along a flank the invariant
//! ψ₁(Q) = φ(T₁) + |QT₁| / r_b1 is constant (φ = polar angle), and turning the pinion by
//! Δφ₁ adds Δφ₁ to it. The same holds for the gear flanks about O₂ with r_b2. A flank
//! crossing N₁N₂ at roll distance s has ψ₁ = −α_w + s / r_b1 (pinion) or
//! ψ₂ = π − α_w + (a_w sin α_w − s) / r_b2 (gear).
//!
//! # Loaded mesh-in (Li & Wang; Lin, Wang & Huston; Zhou & Tang)
//! Under load the pairs already in contact deflect by the loaded transmission error
//! δ (along the transverse line of action; δ_t = δ_n / cos β_b from the normal
//! deflection of the flanks). Relative to the rigid conjugate position the gear lags:
//! every pinion flank stands δ further along u than the gear flank it meets. The
//! incoming pinion flank therefore reaches the tip corner D of the incoming gear tooth
//! *before* the gear flank's extension would reach B₂: at a gear position s_g < s_B2 at
//! which
//!
//! ```text
//!   ψ₁(D(s_g)) = −α_w + (s_g + δ) / r_b1,     D(s_g) = gear flank ∩ tip circle r_a2,
//! ```
//!
//! solved here by bisection (the left side minus the right side is monotone in s_g).
//! D lies on the driven gear's tip circle, r_O2D = r_a2, off the theoretical line of
//! action. Contact is between the gear's tip corner and the pinion flank, so the common
//! normal at D is the pinion flank's normal: the tangent from D to r_b1. Its distance
//! from O₂ is the *instantaneous base radius* r′_b2 of the gear; its angle to N₁N₂ is
//! θ, which paper 000 writes as θ = arccos(r′_b2 / r_O2D) − ∠PO₂D − α (both are
//! computed here and checked equal in the tests).
//!
//! # Impact velocity
//! The pinion flank point at D moves along the normal at ω₁ r_b1 (the normal is tangent
//! to r_b1); the gear's corner D moves along the same normal at ω₂ r′_b2. Their
//! difference closes the gap:
//!
//! ```text
//!   v_s = ω₁ r_b1 − ω₂ r′_b2 = ω₂ (r_b2 − r′_b2)     (ω₁ r_b1 = ω₂ r_b2 nominally)
//! ```
//!
//! (the classic out-of-line meshing impact velocity of Li Runfang & Wang Jianjun,
//! *Gear system dynamics*, 1997, and Zhou Changjiang & Tang Jinyuan's mesh-in impact
//! model, which paper 000 cites as its literature model). For small δ, v_s grows as √δ:
//! the corner D moves along the tip circle by O(√δ) and the normal turns with it.

use herringbone_core::{check, Error, Result};
use std::f64::consts::PI;

/// The transverse-plane geometry the corner contact needs (SI units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CornerGeometry {
    /// r_b1 of the driving pinion (m).
    pub base_radius_pinion: f64,
    /// r_b2 of the driven gear (m).
    pub base_radius_gear: f64,
    /// r_a2, the tip radius of the driven gear (m).
    pub tip_radius_gear: f64,
    /// a_w, the working centre distance (m).
    pub center_distance: f64,
    /// α_w, the working transverse pressure angle (rad).
    pub working_pressure_angle: f64,
}

impl CornerGeometry {
    /// Validated transverse geometry. Errors name the quantity, its value and the rule.
    pub fn new(
        base_radius_pinion: f64,
        base_radius_gear: f64,
        tip_radius_gear: f64,
        center_distance: f64,
        working_pressure_angle: f64,
    ) -> Result<Self> {
        check("base_radius_pinion", base_radius_pinion).positive()?;
        check("base_radius_gear", base_radius_gear).positive()?;
        check("center_distance", center_distance).positive()?;
        check("working_pressure_angle", working_pressure_angle).in_open(0.0, PI / 2.0)?;
        if !(tip_radius_gear.is_finite() && tip_radius_gear > base_radius_gear) {
            return Err(Error::input(
                "tip_radius_gear",
                tip_radius_gear,
                format!("must exceed the gear's base radius {base_radius_gear} m"),
            ));
        }
        let g = CornerGeometry {
            base_radius_pinion,
            base_radius_gear,
            tip_radius_gear,
            center_distance,
            working_pressure_angle,
        };
        let rb_sum = base_radius_pinion + base_radius_gear;
        let expected = center_distance * working_pressure_angle.cos();
        if (rb_sum - expected).abs() > 1e-9 * center_distance {
            return Err(Error::input(
                "working_pressure_angle",
                working_pressure_angle,
                format!("must satisfy a_w cos(alpha_w) = r_b1 + r_b2 ({expected} m vs {rb_sum} m)"),
            ));
        }
        if g.mesh_in_roll() <= 0.0 {
            return Err(Error::input(
                "tip_radius_gear",
                tip_radius_gear,
                "the gear's tip circle reaches beyond the pinion's base-circle tangency point N1 \
                 (tip interference); reduce the gear's addendum",
            ));
        }
        Ok(g)
    }

    /// Length N₁N₂ of the theoretical line of action (m).
    pub fn line_of_action_length(&self) -> f64 {
        self.center_distance * self.working_pressure_angle.sin()
    }

    /// Roll distance s_B2 from N₁ of the theoretical start of contact B₂ (m).
    pub fn mesh_in_roll(&self) -> f64 {
        let rb2 = self.base_radius_gear;
        let ra2 = self.tip_radius_gear;
        self.line_of_action_length() - (ra2 * ra2 - rb2 * rb2).sqrt()
    }

    /// Unit direction u of the theoretical line of action (contact travel).
    pub fn line_direction(&self) -> [f64; 2] {
        let a = self.working_pressure_angle;
        [a.sin(), a.cos()]
    }

    /// N₁, the tangency point on the pinion's base circle.
    pub fn n1(&self) -> [f64; 2] {
        let a = self.working_pressure_angle;
        [
            self.base_radius_pinion * a.cos(),
            -self.base_radius_pinion * a.sin(),
        ]
    }

    /// The point of N₁N₂ at roll distance s from N₁.
    pub fn point_on_line(&self, s: f64) -> [f64; 2] {
        let n1 = self.n1();
        let u = self.line_direction();
        [n1[0] + s * u[0], n1[1] + s * u[1]]
    }

    /// The pitch point P.
    pub fn pitch_point(&self) -> [f64; 2] {
        [
            self.base_radius_pinion / self.working_pressure_angle.cos(),
            0.0,
        ]
    }

    /// The gear centre O₂.
    pub fn gear_center(&self) -> [f64; 2] {
        [self.center_distance, 0.0]
    }

    /// The pinion-flank invariant ψ₁(Q) and the tangency point's polar angle φ(T₁).
    fn pinion_flank_invariant(&self, q: [f64; 2]) -> (f64, f64) {
        let rb1 = self.base_radius_pinion;
        let r2 = q[0] * q[0] + q[1] * q[1];
        let l = (r2 - rb1 * rb1).max(0.0).sqrt();
        let phi_t = q[1].atan2(q[0]) - l.atan2(rb1);
        (phi_t + l / rb1, phi_t)
    }

    /// The tip corner of the gear flank whose extension crosses N₁N₂ at roll s_g.
    fn gear_tip_corner(&self, s_g: f64) -> [f64; 2] {
        let rb2 = self.base_radius_gear;
        let ra2 = self.tip_radius_gear;
        let psi2 = PI - self.working_pressure_angle + (self.line_of_action_length() - s_g) / rb2;
        let l2 = (ra2 * ra2 - rb2 * rb2).sqrt();
        let phi_t = psi2 - l2 / rb2;
        let o2 = self.gear_center();
        [
            o2[0] + rb2 * phi_t.cos() - l2 * phi_t.sin(),
            o2[1] + rb2 * phi_t.sin() + l2 * phi_t.cos(),
        ]
    }
}

/// The corner contact at mesh-in for one loaded transmission error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CornerContact {
    /// δ, the transverse deflection along the line of action made up by the impact (m).
    pub deflection: f64,
    /// The first-contact point D (m, frame with O₁ at the origin, O₂ at (a_w, 0)).
    pub point_d: [f64; 2],
    /// r_O2D, the distance O₂D (= r_a2) (m).
    pub radius_o2d: f64,
    /// r′_b2, the instantaneous base radius of the gear: distance from O₂ to the common
    /// normal at D (m).
    pub instantaneous_base_radius_gear: f64,
    /// θ, angle between the instantaneous and the theoretical line of action (rad).
    pub theta: f64,
    /// ∠PO₂D (rad).
    pub angle_p_o2_d: f64,
    /// Roll distance of the gear flank's extension on N₁N₂ at first contact (m).
    pub gear_roll: f64,
    /// Roll distance s_B2 of the theoretical start of contact (m).
    pub mesh_in_roll: f64,
    /// How much earlier than theoretical the pair meets, as gear rotation (rad).
    pub early_gear_rotation: f64,
    /// Unit direction of the common normal at D (instantaneous line of action).
    pub normal: [f64; 2],
}

impl CornerContact {
    /// Impact velocity v_s along the common normal at D (m/s) for pinion speed ω₁
    /// (rad/s), with the gear at the nominal ratio ω₂ = ω₁ r_b1 / r_b2.
    pub fn impact_velocity(&self, g: &CornerGeometry, pinion_speed: f64) -> f64 {
        let gear_speed = pinion_speed * g.base_radius_pinion / g.base_radius_gear;
        impact_velocity(
            pinion_speed,
            gear_speed,
            g.base_radius_pinion,
            self.instantaneous_base_radius_gear,
        )
    }

    /// θ by paper 000's formula θ = arccos(r′_b2 / r_O2D) − ∠PO₂D − α_w.
    pub fn theta_paper_formula(&self, g: &CornerGeometry) -> f64 {
        (self.instantaneous_base_radius_gear / self.radius_o2d)
            .clamp(-1.0, 1.0)
            .acos()
            - self.angle_p_o2_d
            - g.working_pressure_angle
    }
}

/// v_s = ω₁ r_b1 − ω₂ r′_b2: the closing speed of the pinion flank and the gear's tip
/// corner along their common normal at D (magnitudes of the angular speeds, rad/s).
pub fn impact_velocity(
    pinion_speed: f64,
    gear_speed: f64,
    base_radius_pinion: f64,
    instantaneous_base_radius_gear: f64,
) -> f64 {
    pinion_speed * base_radius_pinion - gear_speed * instantaneous_base_radius_gear
}

/// The corner contact D for a transverse deflection δ ≥ 0 (m) along the line of action.
///
/// δ = 0 gives D = B₂, θ = 0, r′_b2 = r_b2. Errors if δ is negative, not finite, or
/// so large that the tip corner would have to meet the pinion inside its base circle.
pub fn corner_contact(g: &CornerGeometry, deflection: f64) -> Result<CornerContact> {
    let delta = check("mesh_in_deflection", deflection).non_negative()?;
    let rb1 = g.base_radius_pinion;
    let alpha = g.working_pressure_angle;
    let s_b2 = g.mesh_in_roll();
    // Residual: pinion-flank invariant of the gear's tip corner minus that of the
    // advanced pinion flank; negative at s_B2 (by −δ/r_b1), growing as s_g decreases.
    let residual = |s_g: f64| -> f64 {
        let d = g.gear_tip_corner(s_g);
        g.pinion_flank_invariant(d).0 - (-alpha + (s_g + delta) / rb1)
    };
    let mut hi = s_b2;
    let mut lo = s_b2;
    let mut step = (4.0 * delta).max(1e-12 * g.center_distance);
    let mut f_lo = residual(lo);
    if delta > 0.0 {
        let mut found = false;
        for _ in 0..200 {
            lo = s_b2 - step;
            if lo <= 0.0 {
                break;
            }
            f_lo = residual(lo);
            if f_lo > 0.0 {
                found = true;
                break;
            }
            hi = lo;
            step *= 2.0;
        }
        if !found {
            return Err(Error::input(
                "mesh_in_deflection",
                deflection,
                "too large for corner contact: the gear's tip corner would meet the pinion \
                 below its base-circle tangency point N1",
            ));
        }
        // Bisection to the last bit: the residual is monotone and cheap.
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            let f_mid = residual(mid);
            if f_mid > 0.0 {
                lo = mid;
                f_lo = f_mid;
            } else {
                hi = mid;
            }
        }
        let _ = f_lo;
    }
    let s_g = if delta > 0.0 { 0.5 * (lo + hi) } else { s_b2 };
    let d = if delta > 0.0 {
        g.gear_tip_corner(s_g)
    } else {
        g.point_on_line(s_b2)
    };
    let (_, phi_t) = g.pinion_flank_invariant(d);
    let normal = [-phi_t.sin(), phi_t.cos()];
    let o2 = g.gear_center();
    let (dx, dy) = (o2[0] - d[0], o2[1] - d[1]);
    let r_b2_inst = (dx * normal[1] - dy * normal[0]).abs();
    let u = g.line_direction();
    let cross = u[0] * normal[1] - u[1] * normal[0];
    let dot = u[0] * normal[0] + u[1] * normal[1];
    let theta = cross.atan2(dot).abs();
    let p = g.pitch_point();
    let ang_p = (p[1] - o2[1]).atan2(p[0] - o2[0]);
    let ang_d = (d[1] - o2[1]).atan2(d[0] - o2[0]);
    let mut angle_p_o2_d = (ang_d - ang_p).abs();
    if angle_p_o2_d > PI {
        angle_p_o2_d = 2.0 * PI - angle_p_o2_d;
    }
    Ok(CornerContact {
        deflection: delta,
        point_d: d,
        radius_o2d: (dx * dx + dy * dy).sqrt(),
        instantaneous_base_radius_gear: r_b2_inst,
        theta,
        angle_p_o2_d,
        gear_roll: s_g,
        mesh_in_roll: s_b2,
        early_gear_rotation: (s_b2 - s_g) / g.base_radius_gear,
        normal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paper 000's 17/44 pair: m_n 6 mm, α_t 20°, β 24.43°, standard centre distance.
    pub(crate) fn paper_geometry() -> CornerGeometry {
        let mt = 6.0e-3 / 24.43f64.to_radians().cos();
        let at = 20f64.to_radians();
        CornerGeometry::new(
            17.0 * mt / 2.0 * at.cos(),
            44.0 * mt / 2.0 * at.cos(),
            44.0 * mt / 2.0 + 6.0e-3,
            61.0 * mt / 2.0,
            at,
        )
        .unwrap()
    }

    #[test]
    fn d_lies_on_tip_circle_and_on_advanced_pinion_flank() {
        let g = paper_geometry();
        for delta in [1e-8, 1e-7, 1e-6, 5e-6, 2e-5] {
            let c = corner_contact(&g, delta).unwrap();
            // 1e-12 relative: D is built on the tip circle; only rounding separates them.
            assert!((c.radius_o2d - g.tip_radius_gear).abs() < 1e-12 * g.tip_radius_gear);
            // Contact condition solved by bisection to the last bit: residual in angle
            // within 1e-12 rad (the invariant is ~1 rad, rounding ~1e-16 per step).
            let (psi, _) = g.pinion_flank_invariant(c.point_d);
            let want = -g.working_pressure_angle + (c.gear_roll + delta) / g.base_radius_pinion;
            assert!((psi - want).abs() < 1e-12, "delta {delta}: {psi} vs {want}");
            assert!(
                c.gear_roll < c.mesh_in_roll,
                "first contact must come early"
            );
            assert!(c.instantaneous_base_radius_gear < g.base_radius_gear);
        }
    }

    #[test]
    fn theta_equals_paper_formula() {
        let g = paper_geometry();
        for delta in [1e-7, 1e-6, 1e-5] {
            let c = corner_contact(&g, delta).unwrap();
            // Both are the same angle by construction; 1e-10 rad covers acos's
            // conditioning near r'_b2/r_a2 ~ 0.9.
            assert!(
                (c.theta - c.theta_paper_formula(&g)).abs() < 1e-10,
                "{} vs {}",
                c.theta,
                c.theta_paper_formula(&g)
            );
            assert!(c.theta > 0.0);
        }
    }

    #[test]
    fn zero_deflection_is_theoretical_start_of_contact() {
        let g = paper_geometry();
        let c = corner_contact(&g, 0.0).unwrap();
        let b2 = g.point_on_line(g.mesh_in_roll());
        assert!((c.point_d[0] - b2[0]).abs() < 1e-15 && (c.point_d[1] - b2[1]).abs() < 1e-15);
        assert!(c.theta.abs() < 1e-9);
        assert!((c.instantaneous_base_radius_gear - g.base_radius_gear).abs() < 1e-12);
        assert!(c.impact_velocity(&g, 200.0).abs() < 1e-9);
    }

    #[test]
    fn d_tends_to_b2_as_deflection_vanishes() {
        let g = paper_geometry();
        let b2 = g.point_on_line(g.mesh_in_roll());
        let mut last = f64::INFINITY;
        for k in 0..8 {
            let delta = 1e-5 * 10f64.powi(-k);
            let c = corner_contact(&g, delta).unwrap();
            let dist = ((c.point_d[0] - b2[0]).powi(2) + (c.point_d[1] - b2[1]).powi(2)).sqrt();
            assert!(dist < last, "distance must shrink monotonically");
            // |DB2| = O(sqrt(delta)): the tip corner slides along the tip circle as the
            // square root of the gap (the flanks meet at a corner, not tangentially).
            // Bound with a generous constant from the geometry (~ r_a2 scale).
            assert!(
                dist < 0.5 * (delta * g.tip_radius_gear).sqrt() * 10.0,
                "{dist}"
            );
            last = dist;
        }
        assert!(last < 1e-6);
    }

    #[test]
    fn impact_velocity_grows_as_sqrt_deflection() {
        let g = paper_geometry();
        let w = 2000.0 * 2.0 * PI / 60.0;
        let v1 = corner_contact(&g, 1e-8).unwrap().impact_velocity(&g, w);
        let v2 = corner_contact(&g, 1e-10).unwrap().impact_velocity(&g, w);
        // Leading order v ∝ √δ: ratio √100 = 10 within 2 % (next order term O(δ)).
        assert!((v1 / v2 - 10.0).abs() < 0.2, "{}", v1 / v2);
    }

    #[test]
    fn impact_velocity_is_linear_in_speed() {
        let g = paper_geometry();
        let c = corner_contact(&g, 2e-6).unwrap();
        let v1 = c.impact_velocity(&g, 100.0);
        let v2 = c.impact_velocity(&g, 300.0);
        assert!((v2 - 3.0 * v1).abs() < 1e-12 * v2.abs());
        assert!(v1 > 0.0);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let g = paper_geometry();
        assert!(corner_contact(&g, -1e-6).is_err());
        assert!(corner_contact(&g, f64::NAN).is_err());
        // Deflection of the order of the whole approach path cannot be made up at a corner.
        assert!(corner_contact(&g, 0.05).is_err());
        assert!(CornerGeometry::new(0.05, 0.13, 0.12, 0.2, 0.3).is_err());
    }
}
