//! The contact forces at a state: every slice's flank gaps in closed form, the
//! IMPACT law and friction per tooth pair ([`super`], equations in its docs).

use super::{BodyState, GeneralizedForces, HalfForces, ToothContact};
use crate::flank::RunoutTerms;

#[inline]
fn wrap(x: f64, center: f64, p: f64) -> f64 {
    let lo = center - 0.5 * p;
    x - p * ((x - lo) / p).floor()
}

impl ToothContact {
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
