//! Impact mechanics of the mesh-in corner contact: the energy balance of paper 000.
//!
//! # Kinetic energy
//! The impulse acts along the common normal at D with lever arms r_b1 (pinion) and
//! r′_b2 (gear), so the relative motion along that normal has the equivalent mass
//!
//! ```text
//!   1/m_eq = r_b1²/I₁ + r′_b2²/I₂   ⇒   m_eq = I₁ I₂ / (I₁ r′_b2² + I₂ r_b1²)
//!   E_k = ½ m_eq v_s² = ½ I₁ I₂ v_s² / (I₁ r′_b2² + I₂ r_b1²)          (paper 000)
//! ```
//!
//! # Strain energy, compliance vs stiffness
//! Paper 000 writes the balance as E_k = ½ q_s δ_s² + ½ q_r δ_r² while calling q_s, q_r
//! compliances. With compliances (m/N) the strain energy of a spring is ½ q F², or
//! ½ δ²/q; the form ½ q δ² only holds if q is a stiffness. The force formula the paper
//! derives from it, F_s = v_s √(I₁I₂) / √((I₁ r′_b2² + I₂ r_b1²)(q_s + q_r cos²θ)), is
//! dimensionally a force only with q as compliance, and follows exactly from
//!
//! ```text
//!   E_k = ½ q_s F_s² + ½ q_r F_r²,   F_r = F_s cos θ
//!       = ½ δ_s²/q_s + ½ δ_r²/q_r,   δ_s = q_s F_s,  δ_r = q_r F_r
//! ```
//!
//! i.e. the impacting pair (compliance q_s, force F_s along the instantaneous line of
//! action) in series with the pairs already in contact (combined compliance q_r), which
//! take the component F_s cos θ of the impact force along the theoretical line of action.
//! So: q are compliances throughout, and the paper's ½ q δ² is read as ½ δ²/q (its
//! symbols there are stiffnesses k = 1/q). The tests check E_k = U_s + U_r to rounding.
//!
//! The *literature model* (Li Runfang & Wang Jianjun 1997; Zhou & Tang; paper 000's [8])
//! has only the impacting pair: E_k = ½ q_s F_s², F_lit = v_s √(m_eq / q_s). It is the
//! limit q_r → 0 of the cushioned model, and always ≥ it.
//!
//! # Contact time
//! Each model is a mass m_eq striking a linear spring of compliance q_eff
//! (q_s + q_r cos²θ, or q_s): the force is the half-sine F(t) = F_s sin(π t / t_c) with
//! t_c = π √(m_eq q_eff) (Goldsmith, *Impact*, 1960, linear-spring collision), whose
//! peak is F_s = v_s √(m_eq/q_eff) and whose impulse 2 F_s t_c / π = 2 m_eq v_s.

use herringbone_core::{check, Result};

/// Plain inputs of the impact force (SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpactInputs {
    /// I₁ of the pinion (kg m²).
    pub inertia_pinion: f64,
    /// I₂ of the gear (kg m²).
    pub inertia_gear: f64,
    /// r_b1 (m).
    pub base_radius_pinion: f64,
    /// r′_b2 (m).
    pub instantaneous_base_radius_gear: f64,
    /// v_s (m/s).
    pub impact_velocity: f64,
    /// q_s, compliance of the single impacting pair at D (m/N).
    pub compliance_impacting_pair: f64,
    /// q_r, combined compliance of the pairs already in contact (m/N).
    pub compliance_other_pairs: f64,
    /// θ (rad).
    pub theta: f64,
}

/// Result of the energy balance for one helical half.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpactResult {
    /// m_eq (kg).
    pub equivalent_mass: f64,
    /// E_k (J).
    pub kinetic_energy: f64,
    /// F_s with the cushioning of the pairs in contact (paper 000) (N).
    pub force: f64,
    /// F_s of the literature model, impacting pair only (N).
    pub force_literature: f64,
    /// δ_s = q_s F_s (m).
    pub deflection_impacting_pair: f64,
    /// δ_r = q_r F_s cos θ (m).
    pub deflection_other_pairs: f64,
    /// ½ q_s F_s² (J).
    pub strain_energy_impacting_pair: f64,
    /// ½ q_r (F_s cos θ)² (J).
    pub strain_energy_other_pairs: f64,
    /// Half-sine duration of the cushioned model, π √(m_eq (q_s + q_r cos²θ)) (s).
    pub contact_time: f64,
    /// Half-sine duration of the literature model, π √(m_eq q_s) (s).
    pub contact_time_literature: f64,
}

/// m_eq = I₁ I₂ / (I₁ r′_b2² + I₂ r_b1²).
pub fn equivalent_mass(
    inertia_pinion: f64,
    inertia_gear: f64,
    base_radius_pinion: f64,
    instantaneous_base_radius_gear: f64,
) -> f64 {
    let r2 = instantaneous_base_radius_gear;
    inertia_pinion * inertia_gear
        / (inertia_pinion * r2 * r2 + inertia_gear * base_radius_pinion * base_radius_pinion)
}

/// The impact forces of both models and the energy split. Errors name the input.
pub fn impact(inp: &ImpactInputs) -> Result<ImpactResult> {
    let i1 = check("inertia_pinion", inp.inertia_pinion).positive()?;
    let i2 = check("inertia_gear", inp.inertia_gear).positive()?;
    let rb1 = check("base_radius_pinion", inp.base_radius_pinion).positive()?;
    let rb2 = check(
        "instantaneous_base_radius_gear",
        inp.instantaneous_base_radius_gear,
    )
    .positive()?;
    // v_s < 0 would mean the corner recedes; the impact only exists for closing speeds,
    // and v_s = 0 (no deflection) gives no impact.
    let v = check("impact_velocity", inp.impact_velocity).non_negative()?;
    let qs = check("compliance_impacting_pair", inp.compliance_impacting_pair).positive()?;
    let qr = check("compliance_other_pairs", inp.compliance_other_pairs).non_negative()?;
    let theta = check("theta", inp.theta).finite()?;
    let m = equivalent_mass(i1, i2, rb1, rb2);
    let c2 = theta.cos().powi(2);
    let q_eff = qs + qr * c2;
    // Paper 000's closed form, written as the paper does.
    let force = v * (i1 * i2).sqrt() / ((i1 * rb2 * rb2 + i2 * rb1 * rb1) * q_eff).sqrt();
    let force_literature = v * (i1 * i2).sqrt() / ((i1 * rb2 * rb2 + i2 * rb1 * rb1) * qs).sqrt();
    let f_r = force * theta.cos();
    Ok(ImpactResult {
        equivalent_mass: m,
        kinetic_energy: 0.5 * m * v * v,
        force,
        force_literature,
        deflection_impacting_pair: qs * force,
        deflection_other_pairs: qr * f_r,
        strain_energy_impacting_pair: 0.5 * qs * force * force,
        strain_energy_other_pairs: 0.5 * qr * f_r * f_r,
        contact_time: std::f64::consts::PI * (m * q_eff).sqrt(),
        contact_time_literature: std::f64::consts::PI * (m * qs).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> ImpactInputs {
        ImpactInputs {
            inertia_pinion: 0.065,
            inertia_gear: 3.70,
            base_radius_pinion: 0.05266,
            instantaneous_base_radius_gear: 0.1347,
            impact_velocity: 0.12,
            compliance_impacting_pair: 2.0e-9,
            compliance_other_pairs: 4.0e-10,
            theta: 0.021,
        }
    }

    #[test]
    fn energy_balance_holds_to_rounding() {
        for (v, qs, qr, th) in [
            (0.12, 2e-9, 4e-10, 0.021),
            (1.0, 1e-9, 1e-9, 0.3),
            (0.01, 5e-8, 1e-11, 0.0),
        ] {
            let r = impact(&ImpactInputs {
                impact_velocity: v,
                compliance_impacting_pair: qs,
                compliance_other_pairs: qr,
                theta: th,
                ..base()
            })
            .unwrap();
            let u = r.strain_energy_impacting_pair + r.strain_energy_other_pairs;
            // A handful of roundings in products and one sqrt: 1e-14 relative.
            assert!(
                (u - r.kinetic_energy).abs() < 1e-14 * r.kinetic_energy,
                "{u} vs {}",
                r.kinetic_energy
            );
            // Stiffness form of the same balance: ½ δ²/q.
            let u2 = 0.5 * r.deflection_impacting_pair.powi(2) / qs
                + 0.5 * r.deflection_other_pairs.powi(2) / qr;
            assert!((u2 - r.kinetic_energy).abs() < 1e-14 * r.kinetic_energy);
            // Literature model: all of E_k in the impacting pair.
            let ul = 0.5 * qs * r.force_literature.powi(2);
            assert!((ul - r.kinetic_energy).abs() < 1e-14 * r.kinetic_energy);
        }
    }

    #[test]
    fn vanishing_other_pairs_compliance_gives_literature_model() {
        let r = impact(&ImpactInputs {
            compliance_other_pairs: 0.0,
            ..base()
        })
        .unwrap();
        assert_eq!(r.force, r.force_literature);
        // Continuity: q_r → 0 approaches the literature force as 1 − q_r cos²θ/(2 q_s).
        let r = impact(&ImpactInputs {
            compliance_other_pairs: 1e-15,
            ..base()
        })
        .unwrap();
        assert!((r.force / r.force_literature - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cushioned_force_is_below_literature() {
        let r = impact(&base()).unwrap();
        assert!(r.force < r.force_literature);
        assert!(r.contact_time > r.contact_time_literature);
    }

    #[test]
    fn zero_velocity_gives_zero_force_and_force_is_linear_in_velocity() {
        let r0 = impact(&ImpactInputs {
            impact_velocity: 0.0,
            ..base()
        })
        .unwrap();
        assert_eq!(r0.force, 0.0);
        assert_eq!(r0.force_literature, 0.0);
        let r1 = impact(&base()).unwrap();
        let r2 = impact(&ImpactInputs {
            impact_velocity: 0.36,
            ..base()
        })
        .unwrap();
        assert!((r2.force - 3.0 * r1.force).abs() < 1e-12 * r2.force);
        // Contact time of a linear spring is independent of the speed.
        assert!((r2.contact_time - r1.contact_time).abs() < 1e-15);
    }

    #[test]
    fn half_sine_impulse_equals_momentum_reversal() {
        let r = impact(&base()).unwrap();
        let impulse = 2.0 * r.force * r.contact_time / std::f64::consts::PI;
        // Elastic linear collision: impulse 2 m_eq v_s, exact up to rounding.
        let want = 2.0 * r.equivalent_mass * base().impact_velocity;
        assert!((impulse - want).abs() < 1e-13 * want);
    }

    #[test]
    fn bad_inputs_are_errors_naming_the_input() {
        let e = impact(&ImpactInputs {
            compliance_impacting_pair: 0.0,
            ..base()
        })
        .unwrap_err();
        assert!(e.to_string().contains("compliance_impacting_pair"));
        let e = impact(&ImpactInputs {
            inertia_gear: f64::NAN,
            ..base()
        })
        .unwrap_err();
        assert!(e.to_string().contains("inertia_gear"));
        assert!(impact(&ImpactInputs {
            compliance_other_pairs: -1.0,
            ..base()
        })
        .is_err());
    }
}
