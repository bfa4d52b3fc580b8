//! The time histories of a run: every output state turned into body speeds,
//! accelerations, per-half mesh forces, flank gaps and the bearing forces on the
//! housing ([`crate::split_bearings`]).

use crate::config::{MultibodyConfig, Support};
use crate::mesh::HalfForces;
use crate::model::Model;
use crate::outcome::{BearingForceHistory, BearingForces, StartupSeries, BEARINGS};
use herringbone_core::{Error, Result};

/// The series and bearing forces at the output times `t_out` from the states
/// (`n` per output time, concatenated). `teeth` = [z₁, z₂].
pub fn collect(
    model: &Model,
    cfg: &MultibodyConfig,
    teeth: [u32; 2],
    t_out: &[f64],
    states: &[f64],
    n: usize,
) -> Result<(StartupSeries, BearingForces)> {
    let mut s = StartupSeries::default();
    let mut bearing: [[Vec<f64>; 3]; 4] = Default::default();
    let deg = 180.0 / std::f64::consts::PI;
    let rb1 = model.contact.geom.pinion_base_radius;
    let rb2 = model.contact.geom.gear_base_radius;
    let alpha_w = ((rb1 + rb2) / model.contact.geom.center_distance)
        .min(1.0)
        .acos();
    // Drive-flank line of action (gap rate n · (v_gear − v_pinion), see mesh/forces.rs).
    let line_of_action = [alpha_w.sin(), alpha_w.cos()];
    for (i, &t) in t_out.iter().enumerate() {
        let y = &states[i * n..(i + 1) * n];
        if y.iter().any(|v| !v.is_finite()) {
            return Err(Error::solver(t, y, "state is not finite"));
        }
        let mut det = [HalfForces::default(); 2];
        let (bs, f) = model.contact_forces(t, y, Some(&mut det));
        let (acc, spring) = model.accelerations(t, &bs, &f);
        s.time.push(t);
        s.pinion_speed_deg_s.push(bs.speed[0] * deg);
        s.gear_speed_deg_s.push(bs.speed[1] * deg);
        s.kinematic_gear_speed_deg_s
            .push(bs.speed[0] * deg * teeth[0] as f64 / teeth[1] as f64);
        s.gear_acceleration_rad_s2.push(acc[1]);
        let bushing = matches!(cfg.support, Support::Bushing { .. });
        let centre_acc = |b: usize, c: usize| {
            if bushing {
                (f.force[b][c] - spring[b][c]) / model.mass[b]
            } else {
                0.0
            }
        };
        s.pinion_axial_acceleration_m_s2.push(centre_acc(0, 2));
        s.mesh_acceleration_m_s2.push(
            rb2 * acc[1] - rb1 * acc[0]
                + line_of_action[0] * (centre_acc(1, 0) - centre_acc(0, 0))
                + line_of_action[1] * (centre_acc(1, 1) - centre_acc(0, 1)),
        );
        s.transmission_error_um
            .push((rb2 * bs.angle[1] - rb1 * bs.angle[0]) * 1e6);
        let mut tot = [0.0; 4];
        for h in 0..2 {
            let d = &det[h];
            s.tangential[h].push(d.force_on_gear[1]);
            s.radial[h].push(d.force_on_gear[0]);
            s.axial[h].push(d.force_on_gear[2]);
            s.normal[h].push(d.normal);
            s.pairs[h].push(d.pairs_in_contact as f64);
            tot[0] += d.force_on_gear[1];
            tot[1] += d.force_on_gear[0];
            tot[2] += d.force_on_gear[2];
            tot[3] += d.normal;
        }
        let gap = |g: f64| if g.is_finite() { g * 1e6 } else { 0.0 };
        s.drive_gap_um.push(gap(det[0].min_drive_gap));
        s.back_gap_um.push(gap(det[0].min_back_gap));
        s.total_tangential.push(tot[0]);
        s.total_radial.push(tot[1]);
        s.axial_resultant.push(tot[2]);
        s.total_normal.push(tot[3]);
        // Loads on the housing: the mesh force on each body (rigid joints) or the
        // bushing force, and the mesh moments about the body centre.
        for b in 0..2 {
            let total = if bushing { spring[b] } else { f.force[b] };
            let mut m = [0.0; 2];
            for d in &det {
                let mm = if b == 0 {
                    d.pinion_moment
                } else {
                    d.gear_moment
                };
                m[0] += mm[0];
                m[1] += mm[1];
            }
            let (za, zb) = if b == 0 {
                (cfg.bearings.pinion[0], cfg.bearings.pinion[1])
            } else {
                (cfg.bearings.gear[0], cfg.bearings.gear[1])
            };
            let hb = crate::split_bearings(total, m, za, zb);
            for j in 0..2 {
                for c in 0..3 {
                    bearing[2 * b + j][c].push(hb[j][c]);
                }
            }
        }
    }
    let bearings = BEARINGS
        .iter()
        .zip(bearing)
        .map(|(name, force_n)| BearingForceHistory {
            name: name.to_string(),
            force_n,
        })
        .collect();
    let forces = BearingForces {
        time_s: s.time.clone(),
        bearings,
    };
    Ok((s, forces))
}
