//! Geometric tooth contact between two rigid involute helical gears, sliced
//! across the face width.
//!
//! ## The gap between two involute flanks
//!
//! In a transverse section, a flank of a gear with base radius r_b whose involute
//! starts on the base circle at polar angle ψ has its points at polar angle
//! ψ − inv α_y at radius r_y = r_b / cos α_y (the polar form of the involute,
//! leading flank; ψ = η + s_bt/(2 r_b) for the tooth centred at η, s_bt the base
//! tooth thickness). Every involute of a circle is normal to the tangents of that
//! circle, so the flank crosses the line of action — the common internal tangent
//! T₁T₂ of the two base circles, at the working pressure angle cos α_w = (r_b1 + r_b2)/a
//! of the *current* centre distance a — at the roll distance r_b (ψ − φ_T) from the
//! tangent point, and there its normal is the line of action itself. The signed
//! gap between a pinion flank and a gear flank along their common normal is
//! therefore exact and closed-form (no polygon, no root search):
//!
//! g = (r_b1 + r_b2) inv α_w − r_b1 ψ₁ − r_b2 (ψ₂ − π)
//!
//! with both angles measured from the current centre line (pinion counter-clockwise,
//! gear clockwise, i.e. each in its direction of rotation when the pinion drives),
//! reduced modulo the base pitch p_bt = 2π r_b1/z₁ = 2π r_b2/z₂ because every pair
//! of meshing teeth sees the same gap. Summed over the drive and back flanks,
//! g_drive + g_back = p_bt − s_bt1 − s_bt2 + 2 (r_b1 + r_b2) inv α_w = j_bt, paper 002's
//! eq. (2): the backlash is a consequence of the tooth thicknesses and the centre
//! distance, not a parameter. The back flanks are the mirror image about the centre
//! line (angles and the line of action's transverse direction change sign).
//!
//! A pair touches only where both flanks exist: the crossing must lie at roll
//! distance ξ₁ ∈ [ξ_form1, ξ_tip1] from T₁ on the pinion and ρ₂ = L − ξ₁ − g ∈
//! [ξ_form2, ξ_tip2] from T₂ on the gear (L = a sin α_w, ξ_tip = √(r_a² − r_b²)),
//! which gives the path of contact and with it the time-varying number of pairs.
//! Contact off the line of action (corner contact outside the path, which needs
//! tooth deflection larger than the profile's end relief) is not modelled; the
//! impact crate treats mesh-in corner contact.
//!
//! ## Helical halves and slices
//!
//! Each half is cut into slices across its face width. A slice at axial position z
//! sees the transverse section turned by τ₁ = s (z − z_p) tan β_b / r_b1 on the
//! pinion and τ₂ = −s (z − z_g) tan β_b / r_b2 on the gear (s = ±1 the hand of the
//! half, z_p, z_g the bodies' axial displacements), so the contact lines run
//! inclined at β_b across the plane of action and the two halves' opposite hands
//! make axial forces that cancel. The penetration along the flank normal of the
//! helicoid is δ = −g cos β_b; its force F = IMPACT(δ, δ̇) (k and c per tooth pair
//! over the whole face width of one half, shared among the slices by width) acts
//! along the normal (cos β_b n_transverse, ∓ sin β_b ẑ). Every generalised force
//! follows from virtual work, Q_q = −F ∂δ/∂q = F cos β_b ∂g/∂q, with
//! ∂g/∂θ₁ = −σ r_b1, ∂g/∂θ₂ = σ r_b2, ∂g/∂c₂ = −∂g/∂c₁ = n (the unit line of action),
//! ∂g/∂z_g = −∂g/∂z_p = −σ s tan β_b (σ = +1 drive flanks, −1 back flanks).
//!
//! Sliding friction acts along the profile (perpendicular to the line of action, in
//! the transverse plane), with the slip speed v = ω₁ ρ₁ − ω₂ ρ₂ (ρ the roll distances,
//! the flanks' radii of curvature) and the Adams coefficient μ(v).

mod forces;
mod geometry;
mod state;
#[cfg(test)]
pub(crate) mod tests;

pub use geometry::ContactGeometry;
pub use state::{BodyState, GeneralizedForces, HalfForces};

use crate::adams::{Friction, Impact};
use crate::flank::MeshDeviations;
use geometry::inv_at;

/// The contact model: geometry, slices, contact law, friction.
#[derive(Debug, Clone)]
pub struct ToothContact {
    pub geom: ContactGeometry,
    pub impact: Impact,
    pub friction: Friction,
    /// Slices per half.
    pub slices: usize,
    /// Phase of the gear teeth: the drive-flank gap at rest, as assembled (m, transverse).
    pub initial_drive_gap: f64,
    /// Shift of the right half's teeth along the line of action (fraction of p_bt).
    pub half_stagger: f64,
    /// Roll length (m) over which a pair's force is faded in by STEP at each end of
    /// the active profiles (tip and form circles): the edge rounding of real teeth.
    /// 0 = a sharp edge, where the force jumps as a loaded pair enters the path of
    /// contact; a positive value makes the force continuous in the state, which the
    /// bushing model (whose centre motion moves the path ends) needs.
    pub edge_taper: f64,
    /// Manufacturing phase error of the gear's right half against its left half: its
    /// teeth turned by this arc along the transverse line of action (m), positive
    /// closing the right half's drive flanks (and opening its back flanks as much).
    /// With axially fixed gears it shifts load from one half to the other; with an
    /// axially free body the body floats until the halves share again.
    pub half_phase_error: f64,
    /// Helix (lead) error of the gear's right half over its face width (m, along the line
    /// of action, as f_Hβ): the flank offset grows linearly across the half, from
    /// −f/2 at one edge to +f/2 at the other (added to the phase error; 0 at the half's centre).
    pub half_lead_error: f64,
    /// Each tooth's manufacturing deviations ([`crate::flank`]); `None` = ideal teeth
    /// (the code path of the ideal mesh, untouched).
    deviations: Option<Box<MeshDeviations>>,
    // Derived.
    slice_impact: Impact,
    phi02: f64,
    tan_bb: f64,
    cos_bb: f64,
    pitch: f64,
    wrap_center: f64,
    xi1_min: f64,
    xi1_max: f64,
    rho2_min: f64,
    rho2_max: f64,
}

impl ToothContact {
    /// Build the contact model. `impact` is the law per tooth pair over one half's
    /// face width; `initial_drive_gap` in m along the transverse line of action.
    pub fn new(
        geom: ContactGeometry,
        impact: Impact,
        friction: Friction,
        slices: usize,
        initial_drive_gap: f64,
        half_stagger: f64,
    ) -> Self {
        let n = slices.max(1) as f64;
        let slice_impact = Impact {
            stiffness: impact.stiffness / n,
            max_damping: impact.max_damping / n,
            ..impact
        };
        let rb1 = geom.pinion_base_radius;
        let rb2 = geom.gear_base_radius;
        let rs = rb1 + rb2;
        let inv_w = inv_at(rs, geom.center_distance);
        // Drive gap at rest (θ = 0, slice at the body centre): choose the gear's tooth phase.
        let phi02 = (rs * inv_w
            - rb1 * geom.pinion_base_half_angle
            - rb2 * geom.gear_base_half_angle
            - initial_drive_gap)
            / rb2;
        let pitch = geom.base_pitch();
        let jbt = geom.transverse_backlash_at(geom.center_distance);
        let sq = |r: f64, rb: f64| ((r * r - rb * rb).max(0.0)).sqrt();
        ToothContact {
            slice_impact,
            phi02,
            tan_bb: geom.base_helix_angle.tan(),
            cos_bb: geom.base_helix_angle.cos(),
            pitch,
            wrap_center: 0.5 * jbt,
            xi1_min: sq(geom.pinion_form_radius, rb1),
            xi1_max: sq(geom.pinion_tip_radius, rb1),
            rho2_min: sq(geom.gear_form_radius, rb2),
            rho2_max: sq(geom.gear_tip_radius, rb2),
            geom,
            impact,
            friction,
            slices: slices.max(1),
            initial_drive_gap,
            half_stagger,
            edge_taper: 0.0,
            half_phase_error: 0.0,
            half_lead_error: 0.0,
            deviations: None,
        }
    }

    /// Give the teeth their deviations (`None`: ideal teeth).
    pub fn set_deviations(&mut self, d: Option<MeshDeviations>) {
        self.deviations = d.map(Box::new);
    }

    /// The teeth's deviations, if any.
    pub fn deviations(&self) -> Option<&MeshDeviations> {
        self.deviations.as_deref()
    }

    /// Backlash along the transverse line of action at the assembled centre distance.
    pub fn transverse_backlash(&self) -> f64 {
        self.geom.transverse_backlash_at(self.geom.center_distance)
    }
}
