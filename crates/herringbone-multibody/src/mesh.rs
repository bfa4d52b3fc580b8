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

use crate::adams::{Friction, Impact};
use crate::flank::{MeshDeviations, RunoutTerms};
use std::f64::consts::PI;

/// The flank geometry of a pair of rigid involute helical gears (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactGeometry {
    pub pinion_teeth: u32,
    pub gear_teeth: u32,
    pub pinion_base_radius: f64,
    pub gear_base_radius: f64,
    pub pinion_tip_radius: f64,
    pub gear_tip_radius: f64,
    /// Lowest radius of the usable involute (form circle), ≥ the base radius.
    pub pinion_form_radius: f64,
    pub gear_form_radius: f64,
    /// Half the angle a tooth subtends at the base circle, s_bt / (2 r_b).
    pub pinion_base_half_angle: f64,
    pub gear_base_half_angle: f64,
    /// β_b.
    pub base_helix_angle: f64,
    /// Face width of one half (m).
    pub face_width: f64,
    /// Gap between the halves (m).
    pub groove_width: f64,
    /// Working centre distance of the assembled pair (m).
    pub center_distance: f64,
}

impl ContactGeometry {
    /// From the validated pair of the geometry stage.
    pub fn from_pair(p: &herringbone_geometry::GearPair) -> Self {
        let form = |g: &herringbone_geometry::Gear| g.generated_form_radius().max(g.base_radius);
        ContactGeometry {
            pinion_teeth: p.pinion.teeth,
            gear_teeth: p.gear.teeth,
            pinion_base_radius: p.pinion.base_radius,
            gear_base_radius: p.gear.base_radius,
            pinion_tip_radius: p.pinion.tip_radius,
            gear_tip_radius: p.gear.tip_radius,
            pinion_form_radius: form(&p.pinion),
            gear_form_radius: form(&p.gear),
            pinion_base_half_angle: p.pinion.transverse_base_thickness()
                / (2.0 * p.pinion.base_radius),
            gear_base_half_angle: p.gear.transverse_base_thickness() / (2.0 * p.gear.base_radius),
            base_helix_angle: p.base_helix_angle,
            face_width: p.face_width,
            groove_width: p.groove_width,
            center_distance: p.center_distance,
        }
    }

    /// Transverse base pitch p_bt.
    pub fn base_pitch(&self) -> f64 {
        2.0 * PI * self.pinion_base_radius / self.pinion_teeth as f64
    }

    /// j_bt at centre distance `a`: p_bt − s_bt1 − s_bt2 + 2 (r_b1 + r_b2) inv α_w.
    pub fn transverse_backlash_at(&self, a: f64) -> f64 {
        let rs = self.pinion_base_radius + self.gear_base_radius;
        let inv_w = inv_at(rs, a);
        self.base_pitch()
            - 2.0 * self.pinion_base_radius * self.pinion_base_half_angle
            - 2.0 * self.gear_base_radius * self.gear_base_half_angle
            + 2.0 * rs * inv_w
    }

    /// Axial position of the centre of half `h` (0 = left / bearing-a side, 1 = right).
    pub fn half_center(&self, h: usize) -> f64 {
        let off = 0.5 * (self.face_width + self.groove_width);
        if h == 0 {
            -off
        } else {
            off
        }
    }
}

/// inv α_w for base-radius sum `rs` and centre distance `a` (0 if a ≤ rs).
#[inline]
fn inv_at(rs: f64, a: f64) -> f64 {
    if a <= rs {
        return 0.0;
    }
    let t = ((a - rs) * (a + rs)).sqrt() / rs;
    t - t.atan()
}

/// Positions and velocities of the two bodies (SI; pinion angle counter-clockwise,
/// gear angle clockwise = its direction of rotation when driven; centres relative
/// to their assembled positions (0, 0, 0) and (a, 0, 0)).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyState {
    /// θ₁, θ₂.
    pub angle: [f64; 2],
    /// ω₁, ω₂.
    pub speed: [f64; 2],
    /// Centre displacements [pinion, gear] × [x, y, z].
    pub disp: [[f64; 3]; 2],
    pub vel: [[f64; 3]; 2],
}

/// Generalised forces on the bodies: torques (pinion ccw, gear in its direction
/// of rotation) and forces on the centres.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GeneralizedForces {
    pub torque: [f64; 2],
    pub force: [[f64; 3]; 2],
}

/// Per-half detail of the mesh force on the gear, for output.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HalfForces {
    /// Force on the gear (x = centre line towards the gear, y, z).
    pub force_on_gear: [f64; 3],
    /// Σ of the normal contact forces (magnitudes).
    pub normal: f64,
    /// Moments about x and y of the force on the gear, about the gear centre.
    pub gear_moment: [f64; 2],
    /// Moments about x and y of the force on the pinion, about the pinion centre.
    pub pinion_moment: [f64; 2],
    /// Tooth pairs with at least one slice in contact (drive + back flanks).
    pub pairs_in_contact: u32,
    /// Smallest drive-flank gap over the slices (m; negative = penetration).
    pub min_drive_gap: f64,
    /// Smallest back-flank gap over the slices (m).
    pub min_back_gap: f64,
}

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

#[inline]
fn wrap(x: f64, center: f64, p: f64) -> f64 {
    let lo = center - 0.5 * p;
    x - p * ((x - lo) / p).floor()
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

    /// Contact forces at state `s`; `detail` (if given) receives the per-half forces.
    /// Allocation-free.
    pub fn forces(
        &self,
        s: &BodyState,
        mut detail: Option<&mut [HalfForces; 2]>,
    ) -> GeneralizedForces {
        let g = &self.geom;
        let rb1 = g.pinion_base_radius;
        let rb2 = g.gear_base_radius;
        let rs = rb1 + rb2;
        let dx = g.center_distance + s.disp[1][0] - s.disp[0][0];
        let dy = s.disp[1][1] - s.disp[0][1];
        let a = (dx * dx + dy * dy).sqrt();
        let (sin_g, cos_g) = if a > 0.0 {
            (dy / a, dx / a)
        } else {
            (0.0, 1.0)
        };
        let gamma = dy.atan2(dx);
        let mut out = GeneralizedForces::default();
        if let Some(d) = detail.as_deref_mut() {
            *d = [HalfForces {
                min_drive_gap: f64::INFINITY,
                min_back_gap: f64::INFINITY,
                ..Default::default()
            }; 2];
        }
        if a <= rs {
            // Base circles overlapping: not a meshing configuration; no involute contact.
            return out;
        }
        let cos_w = rs / a;
        let alpha_w = cos_w.acos();
        let sin_w = alpha_w.sin();
        let inv_w = alpha_w.tan() - alpha_w;
        let big_l = a * sin_w;
        let p = self.pitch;
        let nsl = self.slices;
        let width = g.face_width / nsl as f64;
        let rel_v = [s.vel[1][0] - s.vel[0][0], s.vel[1][1] - s.vel[0][1]];
        let c1 = [s.disp[0][0], s.disp[0][1]];
        let c2 = [g.center_distance + s.disp[1][0], s.disp[1][1]];
        let dev = self.deviations.as_deref();
        let runout = dev.map_or(RunoutTerms::default(), |d| {
            d.runout_terms(s.angle, s.speed, alpha_w, gamma)
        });
        // The path of contact in roll distance from T₁ (the deviations' roll fraction).
        let x_a = self.xi1_min.max(big_l - self.rho2_max);
        let x_len = (self.xi1_max.min(big_l - self.rho2_min) - x_a).max(f64::MIN_POSITIVE);
        for h in 0..2 {
            let hand = if h == 0 { 1.0 } else { -1.0 };
            let zc = g.half_center(h);
            let stagger = if h == 1 { self.half_stagger * p } else { 0.0 };
            let phase = self.half_phase_error;
            let mut seen = [[i64::MIN; 8]; 2];
            let mut nseen = [0usize; 2];
            for si in 0..2 {
                let sigma = if si == 0 { 1.0 } else { -1.0 };
                // Unit line of action n and profile direction t (global), for this side.
                let nl = [sin_w, sigma * cos_w];
                let n = [cos_g * nl[0] - sin_g * nl[1], sin_g * nl[0] + cos_g * nl[1]];
                let et = [cos_w, -sigma * sin_w];
                let e_t1 = [cos_g * et[0] - sin_g * et[1], sin_g * et[0] + cos_g * et[1]];
                let t = [-e_t1[0], -e_t1[1]];
                let gdot_rigid = -sigma * rb1 * s.speed[0]
                    + sigma * rb2 * s.speed[1]
                    + n[0] * rel_v[0]
                    + n[1] * rel_v[1]
                    + sigma * hand * self.tan_bb * (s.vel[0][2] - s.vel[1][2]);
                for k in 0..nsl {
                    let z = zc + (k as f64 + 0.5 - 0.5 * nsl as f64) * width;
                    let tau1 = (hand * (z - s.disp[0][2]) * self.tan_bb + stagger) / rb1;
                    let tau2 = -(hand * (z - s.disp[1][2]) * self.tan_bb + stagger) / rb2;
                    let psi1 = sigma * (s.angle[0] - gamma + tau1) + g.pinion_base_half_angle;
                    let psi2r = -sigma * (s.angle[1] + gamma)
                        + sigma * (tau2 + self.phi02)
                        + g.gear_base_half_angle;
                    let offset = if h == 1 {
                        phase + self.half_lead_error * (z - zc) / g.face_width
                    } else {
                        0.0
                    };
                    let raw = rs * inv_w - rb1 * psi1 - rb2 * psi2r - sigma * offset;
                    let ideal_gap = wrap(raw, self.wrap_center, p);
                    // Runout: the same offset for every pair of this side (0 if none:
                    // x − 0 = x, the ideal numbers to the bit).
                    let gap = ideal_gap - runout.material[si];
                    let gap_rate = gdot_rigid - runout.rate[si];
                    // Per-tooth deviations of the drive flanks: each pair its own gap.
                    let per_tooth = dev.filter(|_| si == 0);
                    match per_tooth {
                        None => {
                            if let Some(d) = detail.as_deref_mut() {
                                let m = if si == 0 {
                                    &mut d[h].min_drive_gap
                                } else {
                                    &mut d[h].min_back_gap
                                };
                                *m = m.min(gap);
                            }
                            if gap >= 0.0 {
                                continue;
                            }
                        }
                        Some(d) => {
                            if detail.is_none() && gap - d.drive_bound(h) >= 0.0 {
                                continue;
                            }
                        }
                    }
                    let delta_ideal = -gap * self.cos_bb;
                    let rate_ideal = -gap_rate * self.cos_bb;
                    // Wraps of the gap (pairs pinion tooth t with gear tooth t + wraps).
                    let wraps = ((raw - (self.wrap_center - 0.5 * p)) / p).floor() as i64;
                    let hz = (if h == 0 { zc - z } else { z - zc }) / g.face_width;
                    let mut pair_min = f64::INFINITY;
                    let u = rb1 * (psi1 + alpha_w) / p;
                    let base = u.floor();
                    let mut xi = (u - base) * p;
                    let mut idx = 0i64;
                    while xi <= self.xi1_max {
                        let (gap_pair, delta, delta_rate) = match per_tooth {
                            None => (gap, delta_ideal, rate_ideal),
                            Some(d) => {
                                // Entry-order number t = −k of the geometric tooth k.
                                let t = base as i64 - idx;
                                let x = ((xi - x_a) / x_len).clamp(0.0, 1.0);
                                let (m, dm_dx) = d.drive_material(h, t, wraps, x, hz);
                                let gp = gap - m;
                                let rate = gap_rate - dm_dx * rb1 * s.speed[0] / x_len;
                                (gp, -gp * self.cos_bb, -rate * self.cos_bb)
                            }
                        };
                        let rho2 = big_l - xi - gap_pair;
                        if xi >= self.xi1_min
                            && rho2 >= self.rho2_min
                            && rho2 <= self.rho2_max
                            && gap_pair < 0.0
                        {
                            let mut fnorm = self.slice_impact.force(delta, delta_rate);
                            if self.edge_taper > 0.0 {
                                let margin = (xi - self.xi1_min)
                                    .min(self.xi1_max - xi)
                                    .min(rho2 - self.rho2_min)
                                    .min(self.rho2_max - rho2);
                                fnorm *= crate::adams::step(margin, 0.0, 0.0, self.edge_taper, 1.0);
                            }
                            if fnorm > 0.0 {
                                let ft = fnorm * self.cos_bb;
                                let fz_g = -sigma * hand * fnorm * self.geom.base_helix_angle.sin();
                                let vs = sigma * (s.speed[0] * xi - s.speed[1] * rho2);
                                let fr = self.friction.coefficient(vs) * fnorm;
                                out.torque[0] += -sigma * ft * rb1 - sigma * fr * xi;
                                out.torque[1] += sigma * ft * rb2 + sigma * fr * rho2;
                                let fg = [ft * n[0] + fr * t[0], ft * n[1] + fr * t[1], fz_g];
                                for c in 0..3 {
                                    out.force[1][c] += fg[c];
                                    out.force[0][c] -= fg[c];
                                }
                                if let Some(d) = detail.as_deref_mut() {
                                    let hf = &mut d[h];
                                    for c in 0..3 {
                                        hf.force_on_gear[c] += fg[c];
                                    }
                                    hf.normal += fnorm;
                                    // Contact point (transverse) and moments about each centre.
                                    let px = c1[0] + rb1 * e_t1[0] + xi * n[0];
                                    let py = c1[1] + rb1 * e_t1[1] + xi * n[1];
                                    let (gx, gy, gz) = (px - c2[0], py - c2[1], z - s.disp[1][2]);
                                    hf.gear_moment[0] += gy * fg[2] - gz * fg[1];
                                    hf.gear_moment[1] += gz * fg[0] - gx * fg[2];
                                    let (qx, qy, qz) = (px - c1[0], py - c1[1], z - s.disp[0][2]);
                                    hf.pinion_moment[0] += -(qy * fg[2] - qz * fg[1]);
                                    hf.pinion_moment[1] += -(qz * fg[0] - qx * fg[2]);
                                    let tooth = idx - base as i64;
                                    let list = &mut seen[si];
                                    if !list[..nseen[si]].contains(&tooth) && nseen[si] < list.len()
                                    {
                                        list[nseen[si]] = tooth;
                                        nseen[si] += 1;
                                    }
                                }
                            }
                        }
                        if per_tooth.is_some()
                            && xi >= self.xi1_min
                            && rho2 >= self.rho2_min
                            && rho2 <= self.rho2_max
                        {
                            pair_min = pair_min.min(gap_pair);
                        }
                        xi += p;
                        idx += 1;
                    }
                    if let (Some(_), Some(d)) = (per_tooth, detail.as_deref_mut()) {
                        // The smallest gap of the pairs in the path (the runout-shifted
                        // common gap if none is): with zero deviations the ideal gap.
                        let shown = if pair_min.is_finite() { pair_min } else { gap };
                        d[h].min_drive_gap = d[h].min_drive_gap.min(shown);
                    }
                }
            }
            if let Some(d) = detail.as_deref_mut() {
                d[h].pairs_in_contact = (nseen[0] + nseen[1]) as u32;
            }
        }
        out
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use herringbone_core::involute::inv;

    /// Paper 002's pair with m_n = 1 mm (see the validation notes), face width 20 mm per half.
    pub(crate) fn paper002_geometry(center_distance: f64) -> ContactGeometry {
        let (z1, z2) = (48.0, 80.0);
        let mn = 1e-3;
        let beta = 18f64.to_radians();
        let an = 20f64.to_radians();
        let at = (an.tan() / beta.cos()).atan();
        let mt = mn / beta.cos();
        let (r1, r2) = (z1 * mt / 2.0, z2 * mt / 2.0);
        let (rb1, rb2) = (r1 * at.cos(), r2 * at.cos());
        // s_bt / (2 r_b) = π/(2z) + inv α_t for x = 0.
        ContactGeometry {
            pinion_teeth: 48,
            gear_teeth: 80,
            pinion_base_radius: rb1,
            gear_base_radius: rb2,
            pinion_tip_radius: r1 + mn,
            gear_tip_radius: r2 + mn,
            pinion_form_radius: rb1,
            gear_form_radius: rb2,
            pinion_base_half_angle: PI / (2.0 * z1) + inv(at),
            gear_base_half_angle: PI / (2.0 * z2) + inv(at),
            base_helix_angle: (beta.sin() * an.cos()).asin(),
            face_width: 20e-3,
            groove_width: 0.0,
            center_distance,
        }
    }

    pub(crate) fn contact(a: f64, slices: usize) -> ToothContact {
        let g = paper002_geometry(a);
        let im = Impact {
            stiffness: 2.9e6 * 1e3f64.powf(1.5),
            exponent: 1.5,
            max_damping: 3e4,
            penetration_depth: 1e-4,
        };
        let fr = Friction {
            static_coefficient: 0.0,
            dynamic_coefficient: 0.0,
            stiction_velocity: 0.1,
            friction_velocity: 1.0,
        };
        let jbt = g.transverse_backlash_at(a);
        ToothContact::new(g, im, fr, slices, 0.5 * jbt, 0.0)
    }

    #[test]
    fn standard_centre_distance_has_zero_backlash() {
        let g = paper002_geometry(0.0);
        let a0 = (g.pinion_base_radius + g.gear_base_radius)
            / (20f64.to_radians().tan() / 18f64.to_radians().cos())
                .atan()
                .cos();
        // Paper 002 Table 2: 67.2942 mm for 0 backlash (with m_n = 1 mm); the exact
        // (z1 + z2) m_n / (2 cos β) is 67.29358 mm: the paper's value is 0.6 µm off
        // (its 0.1 / 0.2 mm rows differ from it by the exact 0.1451 / 0.2882 mm).
        assert!((a0 * 1e3 - 67.2942).abs() < 1e-3, "{}", a0 * 1e3);
        assert!(g.transverse_backlash_at(a0).abs() < 1e-15);
    }

    /// The gap of the closed form equals the distance between the two flank curves
    /// measured along the line of action, found by bisection on the polar-form involutes.
    #[test]
    fn closed_form_gap_matches_polar_involute_curves() {
        let a = 67.4393e-3;
        let c = contact(a, 1);
        let g = &c.geom;
        let (rb1, rb2) = (g.pinion_base_radius, g.gear_base_radius);
        let alpha_w = ((rb1 + rb2) / a).acos();
        let n = [alpha_w.sin(), alpha_w.cos()];
        let t1 = [rb1 * alpha_w.cos(), -rb1 * alpha_w.sin()];
        for step in 0..7 {
            let theta1 = step as f64 * 0.013;
            let theta2 = step as f64 * 0.0071;
            let s = BodyState {
                angle: [theta1, theta2],
                ..Default::default()
            };
            let mut det = [HalfForces::default(); 2];
            // Use the left half's single slice at z = −b/2 (twist of that slice included).
            c.forces(&s, Some(&mut det));
            let gap_model = det[0].min_drive_gap;
            // Pinion leading flank of tooth k: polar angle θ1 + τ1 + 2πk/z1 + ψ_b1 − inv α(r).
            let z = g.half_center(0);
            let tau1 = z * c.tan_bb / rb1;
            let tau2 = -z * c.tan_bb / rb2;
            // Point on the line of action at distance ξ from T1.
            let on_line = |xi: f64| [t1[0] + xi * n[0], t1[1] + xi * n[1]];
            // Signed angular distance of a point from the pinion flank family (mod pitch).
            let p1 = 2.0 * PI / 48.0;
            let p2 = 2.0 * PI / 80.0;
            let f1 = |xi: f64| {
                let q = on_line(xi);
                let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
                let ang = q[1].atan2(q[0]);
                let flank = theta1 + tau1 + g.pinion_base_half_angle - (inv((rb1 / r).acos()));
                let d = ang - flank;
                d - p1 * (d / p1).round()
            };
            let f2 = |xi: f64| {
                let q = on_line(xi);
                let (x, y) = (q[0] - a, q[1]);
                let r = (x * x + y * y).sqrt();
                let ang = y.atan2(x);
                let flank =
                    PI - theta2 + tau2 + c.phi02 + g.gear_base_half_angle - inv((rb2 / r).acos());
                let d = ang - flank;
                d - p2 * (d / p2).round()
            };
            let root = |f: &dyn Fn(f64) -> f64, lo: f64, hi: f64| {
                let (mut lo, mut hi) = (lo, hi);
                for _ in 0..200 {
                    let m = 0.5 * (lo + hi);
                    if (f(lo) > 0.0) == (f(m) > 0.0) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                0.5 * (lo + hi)
            };
            // Crossings near the pitch point: bracket within ±p_bt/2 of it.
            let xp = rb1 * alpha_w.tan();
            let pb = g.base_pitch();
            // Find a pinion crossing in [xp − pb/2, xp + pb/2] by scanning for a sign change.
            let find = |f: &dyn Fn(f64) -> f64, from: f64, jump: f64| {
                let mut x = from;
                let dx = pb / 200.0;
                while f(x).signum() == f(x + dx).signum() || (f(x) - f(x + dx)).abs() > jump {
                    x += dx;
                }
                root(f, x, x + dx)
            };
            let x1 = find(&f1, xp - pb, p1 / 4.0);
            // The gear flank nearest the pinion flank (the wrap below picks the window).
            let x2 = find(&f2, x1 - 0.4 * pb, p2 / 4.0);
            let mut gap_geo = x2 - x1;
            gap_geo -= pb * ((gap_geo - (c.wrap_center - 0.5 * pb)) / pb).floor();
            // 1e-10 m: bisection to 1e-15 and acos near the base circle; the gap is ~1e-4 m.
            assert!(
                (gap_geo - gap_model).abs() < 1e-10,
                "step {step}: geo {gap_geo} model {gap_model}"
            );
        }
    }

    #[test]
    fn drive_plus_back_gap_is_the_backlash_of_the_centre_distance() {
        for a in [67.2942e-3, 67.4393e-3, 67.5824e-3] {
            let c = contact(a, 5);
            for i in 0..20 {
                let s = BodyState {
                    angle: [i as f64 * 0.37, i as f64 * 0.11],
                    ..Default::default()
                };
                let mut det = [HalfForces::default(); 2];
                c.forces(&s, Some(&mut det));
                for h in 0..2 {
                    let sum = det[h].min_drive_gap + det[h].min_back_gap;
                    let jbt = c.transverse_backlash();
                    // With several slices min() picks the same slice on both sides only when
                    // the gap is uniform across the width, which it is (no axial offset).
                    assert!(
                        (sum - jbt).abs() < 1e-12 || (sum - jbt - c.pitch).abs() < 1e-12,
                        "a={a} sum={sum} jbt={jbt}"
                    );
                }
            }
            // Paper 002 Table 2: 0.1 mm and 0.2 mm normal backlash at 67.4393 / 67.5824 mm.
            let jbn = c.transverse_backlash() * c.cos_bb;
            let want = if a > 67.5e-3 {
                0.2e-3
            } else if a > 67.4e-3 {
                0.1e-3
            } else {
                0.0
            };
            assert!((jbn - want).abs() < 1e-6, "a={a} jbn={jbn}");
        }
    }

    #[test]
    fn half_phase_error_moves_the_right_half_flanks_only() {
        // The gear's right half turned by ε along the line of action: its drive gap is
        // ε smaller, its back gap ε larger (their sum stays the backlash j_bt), and the
        // left half is untouched.
        let a = 67.4393e-3;
        let c0 = contact(a, 1);
        let mut c1 = contact(a, 1);
        let eps = 2e-6;
        c1.half_phase_error = eps;
        for i in 0..10 {
            let s = BodyState {
                angle: [i as f64 * 0.029, i as f64 * 0.017],
                ..Default::default()
            };
            let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
            c0.forces(&s, Some(&mut d0));
            c1.forces(&s, Some(&mut d1));
            assert_eq!(d0[0].min_drive_gap, d1[0].min_drive_gap);
            assert_eq!(d0[0].min_back_gap, d1[0].min_back_gap);
            // 1e-12 m: round-off of gaps of ~1e-4 m (away from the wrap at ± p_bt / 2).
            assert!((d0[1].min_drive_gap - eps - d1[1].min_drive_gap).abs() < 1e-12);
            assert!((d0[1].min_back_gap + eps - d1[1].min_back_gap).abs() < 1e-12);
        }
    }

    #[test]
    fn half_lead_error_tilts_the_right_half_flank_across_the_width() {
        // f_Hβ over the right half: the slice gaps shift by −f (z − z_c)/b, so the drive
        // gaps of the outermost slices differ by f (n − 1)/n and their mean is unchanged.
        let a = 67.4393e-3;
        let n = 5;
        let c0 = contact(a, n);
        let mut c1 = contact(a, n);
        let f = 3e-6;
        c1.half_lead_error = f;
        let s = BodyState::default();
        let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
        c0.forces(&s, Some(&mut d0));
        c1.forces(&s, Some(&mut d1));
        assert_eq!(d0[0].min_drive_gap, d1[0].min_drive_gap);
        // min over the slices: the slice at the + edge (z − z_c = 2b/5) closes by 0.4 f.
        let shift = 0.4 * f;
        assert!(
            (d0[1].min_drive_gap - shift - d1[1].min_drive_gap).abs() < 1e-12,
            "{} {}",
            d0[1].min_drive_gap,
            d1[1].min_drive_gap
        );
        assert!((d0[1].min_back_gap - shift - d1[1].min_back_gap).abs() < 1e-12);
    }

    #[test]
    fn static_mesh_torque_matches_virtual_work() {
        // Q_θ2 = −∂V/∂θ2: finite-difference the force field against its potential by
        // comparing the torque with F_t r_b2 for a uniformly penetrated mesh.
        let a = 67.2942e-3;
        let c = contact(a, 10);
        // Rotate the gear into the pinion by 1 µm of base arc beyond contact.
        let rb2 = c.geom.gear_base_radius;
        let s0 = BodyState::default();
        let mut det = [HalfForces::default(); 2];
        c.forces(&s0, Some(&mut det));
        let g0 = det[0].min_drive_gap;
        let s = BodyState {
            angle: [0.0, -(g0 + 1e-6) / rb2],
            ..Default::default()
        };
        let f = c.forces(&s, Some(&mut det));
        // Torque on the gear = r_b2 × Σ transverse normal force; the y-force = cos α_w of it.
        let n_total = det[0].normal + det[1].normal;
        let ft = n_total * c.cos_bb;
        assert!(n_total > 0.0);
        assert!(
            (f.torque[1] - ft * rb2).abs() < 1e-9 * ft * rb2,
            "{} vs {}",
            f.torque[1],
            ft * rb2
        );
        // Axial forces of the two halves cancel exactly for the symmetric mesh.
        assert!(
            (det[0].force_on_gear[2] + det[1].force_on_gear[2]).abs()
                < 1e-9 * det[0].force_on_gear[2].abs()
        );
        assert!(det[0].force_on_gear[2].abs() > 0.0);
        // Action = reaction.
        for k in 0..3 {
            assert!((f.force[0][k] + f.force[1][k]).abs() < 1e-12);
        }
    }
}
