//! Manufacturing deviations of each tooth (ISO 1328-1:2013, from
//! [`herringbone_geometry::deviation`]) as material offsets on the flanks of the
//! geometric contact ([`crate::mesh`]).
//!
//! ## Convention (the LTCA window's, herringbone-contact `ltca::period`)
//!
//! Every deviation is a transverse offset d along the line of action, positive =
//! more material, so it closes the gap: g′ = g − d, and the penetration along the
//! helicoid's normal grows by d cos β_b (δ = −g′ cos β_b). For the drive flanks of
//! pinion tooth i and gear tooth l at roll fraction x along the path of contact
//! (x = (ξ − ξ_A)/(ξ_E − ξ_A), ξ the roll distance from T₁: x = 1 at the pinion's
//! tip, 0 at the gear's) and helix factor h_z = ½ − z/b (z across the half from its
//! outer end):
//!
//! ```text
//! d = cos α_t (p₁,i + p₂,l) + (f_Hα1,i − f_Hα2,l)(x − ½)
//!   + (f_fα1,i + f_fα2,l)(1/3 − (2x − 1)²) + (f_Hβ1,i + f_Hβ2,l) h_z + runout
//! ```
//!
//! with p the flank positions (running sum of f_pt minus its mean) — the same
//! expression the LTCA window evaluates per pair.
//!
//! **Tooth numbers.** mesh/forces.rs numbers the pinion teeth geometrically, k counter-
//! clockwise from the tooth centred on the centre line at θ₁ = 0, and finds the
//! tooth whose flank crosses the line of action at ξ_k = (u + k) p_bt from the
//! unreduced angle (u = r_b1 (ψ₁ + α_w)/p_bt, ψ₁ the flank's polar angle). Teeth
//! with larger k are ahead and entered the mesh earlier, so the number in the order
//! of entry (the LTCA's) is t = −k: pinion tooth t mod z₁ meshes with gear tooth
//! (t + n) mod z₂, n the number of base pitches the wrap of the gap removed (0 as
//! assembled, for any initial gap in [0, j_bt]; it changes only if the gear jumps
//! a tooth). So tooth 0 of each gear mesh together at t = 0 and the teeth follow
//! in the order they enter, as in the LTCA window (pair (c − j) mod z₁,
//! (c − j) mod z₂).
//!
//! **Runout** is the eccentricity e of the toothing, fixed in the body, projected
//! on the current line of action of each side (the same for every pair of that
//! side): drive e₁ cos(θ₁ + φ₁ + α_w − α_w0 − γ) + e₂ cos(θ₂ + φ₂ + α_w0 − α_w + γ),
//! back −e₁ cos(θ₁ + φ₁ − α_w − α_w0 − γ) − e₂ cos(θ₂ + φ₂ + α_w0 + α_w + γ)
//! (γ the centre line's turn, α_w0 the assembled working pressure angle; at
//! γ = 0, α_w = α_w0 the drive term is the LTCA's e cos(rotation + φ)). The phase
//! is referred to θ = 0 (tooth 0 on the centre line) where the LTCA refers it to
//! tooth 0's mesh-in: they differ by the roll from mesh-in to the pitch point, a
//! fraction of one angular pitch.
//!
//! **Back flanks** (the non-working flanks, which touch in backlash impacts) take
//! the runout only: the deviation data are per working flank.
//!
//! The force keeps the ideal flank normal and lever arms: the deviations' slopes
//! (f_Hα over the path, ~1e-3 rad) tilt them by a negligible angle. The offset's
//! rate enters the damping: runout d/dt at ω₁, ω₂, and profile/form terms at
//! ẋ = r_b1 ω₁ / (ξ_E − ξ_A) (the bodies' centre motion, which moves x too, is
//! left out of that rate: second order).

use herringbone_core::Result;
use herringbone_geometry::deviation::{PairDeviations, Runout};

/// One drive flank's per-tooth coefficients (m, transverse, + = more material).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlankCoefficients {
    /// cos α_t × the flank position deviation (pitch).
    pub offset: f64,
    /// f_Hα.
    pub profile: f64,
    /// f_fα.
    pub form: f64,
    /// f_Hβ.
    pub helix: f64,
}

impl FlankCoefficients {
    /// Largest material over x ∈ [0, 1], h_z ∈ [−½, ½], for either gear's sign of
    /// the profile slope.
    fn bound(&self) -> f64 {
        self.offset
            + 0.5 * self.profile.abs()
            + (self.form / 3.0).max(-2.0 * self.form / 3.0)
            + 0.5 * self.helix.abs()
    }
}

/// The pair's deviations, ready for the right-hand side (allocation-free lookup).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshDeviations {
    /// [half][0 pinion, 1 gear][tooth number in entry order].
    teeth: [[Vec<FlankCoefficients>; 2]; 2],
    runout: [Runout; 2],
    /// α_w at the assembled centre distance (the runout phase reference).
    alpha_w0: f64,
    /// Upper bound of the drive-flank material per half (runout included): a slice
    /// whose ideal gap exceeds it cannot touch.
    bound: [f64; 2],
    runout_bound: f64,
}

/// The drive-flank runout terms and their rates, and the back flanks'.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunoutTerms {
    /// [drive, back] material (m).
    pub material: [f64; 2],
    /// [drive, back] d/dt (m/s).
    pub rate: [f64; 2],
}

impl MeshDeviations {
    /// From the per-tooth deviations; `cos_at` = cos α_t (reference transverse
    /// pressure angle), `alpha_w0` the assembled working pressure angle.
    pub fn from_pair(
        dev: &PairDeviations,
        teeth: [usize; 2],
        cos_at: f64,
        alpha_w0: f64,
    ) -> Result<Self> {
        let [z1, z2] = teeth;
        dev.check_teeth([z1, z2])?;
        let table = |g: &herringbone_geometry::deviation::GearDeviations, h: usize| {
            let pos = g.pitch_positions(h);
            g.halves[h]
                .iter()
                .zip(pos)
                .map(|(t, p)| FlankCoefficients {
                    offset: cos_at * p,
                    profile: t.f_ha,
                    form: t.f_fa,
                    helix: t.f_hb,
                })
                .collect::<Vec<_>>()
        };
        let t = [0, 1].map(|h| [table(&dev.pinion, h), table(&dev.gear, h)]);
        Ok(Self::from_coefficients(
            t,
            [dev.pinion.runout, dev.gear.runout],
            alpha_w0,
        ))
    }

    /// From the coefficients themselves (`[half][pinion, gear][tooth]`).
    pub fn from_coefficients(
        teeth: [[Vec<FlankCoefficients>; 2]; 2],
        runout: [Runout; 2],
        alpha_w0: f64,
    ) -> Self {
        let runout_bound = runout[0].eccentricity.abs() + runout[1].eccentricity.abs();
        let most = |v: &[FlankCoefficients]| {
            v.iter()
                .map(|c| c.bound())
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let bound = [0, 1].map(|h| {
            let b = most(&teeth[h][0]) + most(&teeth[h][1]);
            // Tooth lists may be empty (no teeth): nothing to add.
            if b.is_finite() {
                b + runout_bound
            } else {
                runout_bound
            }
        });
        MeshDeviations {
            teeth,
            runout,
            alpha_w0,
            bound,
            runout_bound,
        }
    }

    /// Upper bound of the drive-flank material of half `h` (m).
    #[inline]
    pub fn drive_bound(&self, h: usize) -> f64 {
        self.bound[h]
    }

    /// Runout projected on each side's line of action (see the module docs).
    #[inline]
    pub fn runout_terms(
        &self,
        angle: [f64; 2],
        speed: [f64; 2],
        alpha_w: f64,
        gamma: f64,
    ) -> RunoutTerms {
        if self.runout_bound == 0.0 {
            return RunoutTerms::default();
        }
        let [r1, r2] = self.runout;
        let a0 = self.alpha_w0;
        let (e1, e2) = (r1.eccentricity, r2.eccentricity);
        let ad1 = angle[0] + r1.phase + alpha_w - a0 - gamma;
        let ad2 = angle[1] + r2.phase + a0 - alpha_w + gamma;
        let ab1 = angle[0] + r1.phase - alpha_w - a0 - gamma;
        let ab2 = angle[1] + r2.phase + a0 + alpha_w + gamma;
        let (s_d1, c_d1) = ad1.sin_cos();
        let (s_d2, c_d2) = ad2.sin_cos();
        let (s_b1, c_b1) = ab1.sin_cos();
        let (s_b2, c_b2) = ab2.sin_cos();
        RunoutTerms {
            material: [e1 * c_d1 + e2 * c_d2, -e1 * c_b1 - e2 * c_b2],
            rate: [
                -e1 * speed[0] * s_d1 - e2 * speed[1] * s_d2,
                e1 * speed[0] * s_b1 + e2 * speed[1] * s_b2,
            ],
        }
    }

    /// Material of the drive flanks of pinion tooth `t` (entry order, any integer)
    /// and its gear mate (`t + wraps`) in half `h`, at roll fraction `x` and helix
    /// factor `hz`, without runout; and its derivative in x.
    #[inline]
    pub fn drive_material(&self, h: usize, t: i64, wraps: i64, x: f64, hz: f64) -> (f64, f64) {
        let [tp, tg] = &self.teeth[h];
        if tp.is_empty() || tg.is_empty() {
            return (0.0, 0.0);
        }
        let p = &tp[t.rem_euclid(tp.len() as i64) as usize];
        let g = &tg[(t + wraps).rem_euclid(tg.len() as i64) as usize];
        let slope = p.profile - g.profile;
        let form = p.form + g.form;
        let w = 2.0 * x - 1.0;
        let m = p.offset
            + g.offset
            + slope * (x - 0.5)
            + form * (1.0 / 3.0 - w * w)
            + (p.helix + g.helix) * hz;
        (m, slope - 4.0 * form * w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::tests::contact;
    use crate::mesh::{BodyState, HalfForces};

    fn uniform(z1: usize, z2: usize, pinion_offset: f64) -> MeshDeviations {
        let p = FlankCoefficients {
            offset: pinion_offset,
            ..Default::default()
        };
        let half = || [vec![p; z1], vec![FlankCoefficients::default(); z2]];
        MeshDeviations::from_coefficients([half(), half()], [Runout::default(); 2], 0.0)
    }

    /// All pinion drive flanks standing out by e: the transverse drive gap of every
    /// slice is e smaller, the back gap unchanged, and the normal force is the
    /// ideal contact's at the penetration δ + e cos β_b (the gap's projection).
    #[test]
    fn uniform_drive_flank_offset_closes_the_gap_by_e() {
        let a = 67.4393e-3;
        let c0 = contact(a, 5);
        let mut c1 = contact(a, 5);
        let e = 4e-6;
        c1.set_deviations(Some(uniform(48, 80, e)));
        let rb2 = c0.geom.gear_base_radius;
        for i in 0..12 {
            // Rotate the gear back into contact: 2 µm of penetration before the offset.
            let th1 = i as f64 * 0.0131;
            let mut probe = [HalfForces::default(); 2];
            c0.forces(
                &BodyState {
                    angle: [th1, 0.0],
                    ..Default::default()
                },
                Some(&mut probe),
            );
            let th2 = -(probe[0].min_drive_gap + 2e-6) / rb2;
            let s = BodyState {
                angle: [th1, th2],
                ..Default::default()
            };
            let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
            c0.forces(&s, Some(&mut d0));
            c1.forces(&s, Some(&mut d1));
            for h in 0..2 {
                // 1e-15 m: round-off of gaps of ~1e-6 m.
                assert!(
                    (d0[h].min_drive_gap - e - d1[h].min_drive_gap).abs() < 1e-15,
                    "{} {}",
                    d0[h].min_drive_gap,
                    d1[h].min_drive_gap
                );
                assert_eq!(d0[h].min_back_gap, d1[h].min_back_gap);
            }
            // The ideal contact with the gear turned e further in has the same
            // penetration δ + e cos β_b on every pair: the same force.
            let s2 = BodyState {
                angle: [th1, th2 - e / rb2],
                ..Default::default()
            };
            let mut d2 = [HalfForces::default(); 2];
            c0.forces(&s2, Some(&mut d2));
            let (n1, n2) = (d1[0].normal + d1[1].normal, d2[0].normal + d2[1].normal);
            assert!(n1 > 0.0);
            // 1e-9 relative: the two states round the gap differently (θ₂ r_b2 vs e).
            assert!((n1 - n2).abs() < 1e-9 * n2, "{n1} vs {n2}");
        }
    }

    /// Zero coefficients through the per-tooth path give the ideal forces bit for bit.
    #[test]
    fn zero_coefficients_are_bit_identical() {
        for a in [67.2942e-3, 67.4393e-3] {
            let c0 = contact(a, 7);
            let mut c1 = contact(a, 7);
            c1.set_deviations(Some(uniform(48, 80, 0.0)));
            let (rb1, rb2) = (c0.geom.pinion_base_radius, c0.geom.gear_base_radius);
            let g0 = c0.initial_drive_gap;
            for i in 0..200 {
                let th1 = i as f64 * 0.0173;
                // Penetrations −2 … 10 µm (some slices open, most loaded).
                let pen = 3e-6 * (i % 5) as f64 - 2e-6;
                let s = BodyState {
                    angle: [th1, (rb1 * th1 - g0 - pen) / rb2],
                    speed: [100.0, 60.0],
                    disp: [[1e-6, -2e-6, 3e-6], [-1e-6, 0.5e-6, -2e-6]],
                    vel: [[1e-3, 0.0, -1e-3], [0.0, 2e-3, 0.0]],
                };
                let (mut d0, mut d1) = ([HalfForces::default(); 2], [HalfForces::default(); 2]);
                let f0 = c0.forces(&s, Some(&mut d0));
                let f1 = c1.forces(&s, Some(&mut d1));
                assert_eq!(f0, f1);
                assert_eq!(d0, d1);
                assert_eq!(c0.forces(&s, None), c1.forces(&s, None));
            }
        }
    }
}
