//! The transverse tooth section as the slicing method needs it: the half-thickness
//! `h` and the centreline position `x` (distance from the gear centre along the
//! tooth centreline) from the root circle to the tip, sampled densely.
//!
//! Two constructors:
//! * [`ToothSection::involute_from_base`] — the analytic involute tooth of Yang & Lin
//!   (1987) / Tian (2004), rooted at the base circle, with no fillet. It is what the
//!   published closed-form potential-energy integrals describe (used in the tests).
//! * [`ToothSection::from_gear`] — the involute plus the trochoidal fillet cut by the
//!   rounded tip of the generating rack, sampled from herringbone-geometry's
//!   [`ToothProfile`] (one implementation of the rack generation for the whole
//!   toolkit; there the normal rack's tip circle is the ellipse of semi-axes ρ and
//!   ρ/cos β it is in the transverse plane).

use herringbone_core::involute::inv;
use herringbone_core::{Error, Result};
use herringbone_geometry::profile::ToothProfile;
use herringbone_geometry::Gear;
use std::f64::consts::PI;

/// One tooth's transverse section, sampled from the root (index 0) to the tip.
#[derive(Debug, Clone)]
pub struct ToothSection {
    /// Centreline coordinate x (m), increasing.
    pub x: Vec<f64>,
    /// Half-thickness h (m) at x.
    pub h: Vec<f64>,
    /// Radius of the root circle r_f (m), where the beam is clamped.
    pub root_radius: f64,
    /// Half-angle θ_f of the tooth at the root circle (rad), Sainsot's θ_f.
    pub root_half_angle: f64,
    /// Base radius r_b (m).
    pub base_radius: f64,
    /// Tip radius r_a (m).
    pub tip_radius: f64,
    /// Lowest radius of the involute (m): the form circle, or r_b.
    pub involute_start_radius: f64,
    /// Half-angle of the involute at the base circle ψ_b (rad): ψ(r) = ψ_b − inv α_r.
    pub base_half_angle: f64,
}

const N_INVOLUTE: usize = 1200;
const N_FILLET: usize = 600;

impl ToothSection {
    /// The involute tooth of Yang & Lin / Tian: profile from the base circle to the
    /// tip, beam clamped at the base circle, half-angle at the base circle
    /// `base_half_angle` (α₂ = π/(2z) + inv α₀ for a standard spur gear).
    pub fn involute_from_base(base_radius: f64, tip_radius: f64, base_half_angle: f64) -> Self {
        let mut x = Vec::with_capacity(N_INVOLUTE + 1);
        let mut h = Vec::with_capacity(N_INVOLUTE + 1);
        // Sample in roll length so the tip-side points are as dense as the root side.
        let t_max = (tip_radius * tip_radius - base_radius * base_radius).sqrt();
        for k in 0..=N_INVOLUTE {
            let t = t_max * k as f64 / N_INVOLUTE as f64;
            let r = (base_radius * base_radius + t * t).sqrt();
            let a = (base_radius / r).min(1.0).acos();
            let psi = base_half_angle - inv(a);
            x.push(r * psi.cos());
            h.push(r * psi.sin());
        }
        ToothSection {
            x,
            h,
            root_radius: base_radius,
            root_half_angle: base_half_angle,
            base_radius,
            tip_radius,
            involute_start_radius: base_radius,
            base_half_angle,
        }
    }

    /// The rack-generated section of gear `g` (herringbone-geometry's exact
    /// involute and trochoidal fillet, the rack tip taken as the ellipse it is in
    /// the transverse plane), sampled for the slicing integrals: the fillet from the
    /// root circle to the form circle on r = r_f + (r_F − r_f) t² (the fillet leaves
    /// the root circle tangentially, ψ ∝ √(r − r_f), so uniform t is uniform along
    /// the curve), the involute uniformly in roll length. `section` names the gear
    /// (`pinion`/`gear`) in errors.
    pub fn from_gear(g: &Gear, section: &str) -> Result<Self> {
        let profile = ToothProfile::new(g);
        let z = g.teeth as f64;
        let half_pitch = PI / z;
        let (rf, ra, rb) = (
            profile.root_radius(),
            profile.tip_radius(),
            profile.base_radius(),
        );
        let r_form = profile.form_radius().clamp(rf, ra);
        if r_form >= ra {
            return Err(Error::input(
                format!("{section}.tip_diameter_mm"),
                2e3 * ra,
                "tip circle must lie above the form circle of the fillet",
            ));
        }
        // ψ_b from the involute at the tip: ψ(r) = ψ_b − inv α_r.
        let psi_b = profile.half_angle(ra) + inv((rb / ra).min(1.0).acos());
        let mut xs = Vec::with_capacity(N_FILLET + N_INVOLUTE + 2);
        let mut hs = Vec::with_capacity(N_FILLET + N_INVOLUTE + 2);
        let mut push = |r: f64, psi: f64| {
            // Adjacent fillets meet in the middle of the space: the root half-angle
            // cannot exceed half the angular pitch.
            let psi = psi.min(half_pitch);
            let (px, ph) = (r * psi.cos(), r * psi.sin());
            if xs.last().is_some_and(|&last| px <= last) {
                return;
            }
            xs.push(px);
            hs.push(ph);
        };
        for k in 0..N_FILLET {
            let t = k as f64 / N_FILLET as f64;
            let r = rf + (r_form - rf) * t * t;
            push(r, profile.half_angle(r));
        }
        let t0 = (r_form * r_form - rb * rb).max(0.0).sqrt();
        let t1 = (ra * ra - rb * rb).sqrt();
        for k in 0..=N_INVOLUTE {
            let t = t0 + (t1 - t0) * k as f64 / N_INVOLUTE as f64;
            let r = (rb * rb + t * t).sqrt().clamp(r_form, ra);
            push(r, profile.half_angle(r));
        }
        if hs.iter().any(|v| *v <= 0.0) {
            return Err(Error::input(
                format!("{section}.tip_diameter_mm"),
                2e3 * ra,
                "the tooth is pointed below the tip circle",
            ));
        }
        Ok(ToothSection {
            x: xs,
            h: hs,
            root_radius: rf,
            root_half_angle: profile.half_angle(rf).min(half_pitch),
            base_radius: rb,
            tip_radius: ra,
            involute_start_radius: r_form,
            base_half_angle: psi_b,
        })
    }

    /// Half-angle of the involute at radius r (rad).
    pub fn involute_half_angle(&self, r: f64) -> f64 {
        let a = (self.base_radius / r).min(1.0).acos();
        self.base_half_angle - inv(a)
    }
}
