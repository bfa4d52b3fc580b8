//! The LTCA over many mesh cycles with manufacturing deviations per tooth: every
//! tooth pair with its own deviations, over the hunting-tooth period (or a stated
//! shorter window).
//!
//! **Tooth numbering.** Pair label j at mesh cycle c (contact line s = s_A +
//! (φ + j) p_bt − z tan β_b, see [`super`]) entered the mesh at cycle c − j, so it
//! is pinion tooth (c − j) mod z₁ and gear tooth (c − j) mod z₂: tooth 0 of each
//! gear meshes in at cycle 0, and the teeth are numbered in the order they enter.
//!
//! **Deviations as separations** (normal, m; ISO 1328-1:2013 terms, every
//! deviation positive = more material, i.e. a smaller gap). Along the transverse
//! line of action a deviation d becomes the normal separation −d cos β_b; for pair
//! j at cycle c and position k (ξ the roll fraction along the path A → E, z the
//! coordinate across the half's face from its outer end z = 0):
//!
//! ```text
//! Δe = −cos β_b [ cos α_t (p₁,i + p₂,l)                  pitch: flank positions on the
//!                                                        reference circle → base tangent
//!               + (f_Hα1,i − f_Hα2,l)(ξ − ½)             profile slope (tips: ξ = 1 pinion, 0 gear)
//!               + (f_fα1,i + f_fα2,l)(1/3 − (2ξ − 1)²)   profile form (barrelled, range f_fα)
//!               + (f_Hβ1,i + f_Hβ2,l)(½ − z/b)           helix slope
//!               + e₁ cos(2π τ/z₁ + φ₁) + e₂ cos(2π τ/z₂ + φ₂) ]   runout, τ = c + k/n
//! ```
//!
//! p the flank position (running sum of f_pt minus its mean,
//! [`herringbone_geometry::deviation::GearDeviations::pitch_positions`]); runout as
//! a translation e of the toothing's centre moves every flank along its normal (the
//! line of action) by the projection of e on it, the same for all pairs in mesh,
//! once per revolution of that gear.
//!
//! **Solution.** The tooth pairs are coupled only through the common approach δ
//! ([`crate::solver`]). The LTCA of the ideal cycle gives each pair at each
//! position as a linear spring on its final active set A: F_j = k_j (δ − g_j),
//! k_j = 1ᵀ C_A⁻¹ 1, g_j = 1ᵀ C_A⁻¹ e / k_j (tangent contact law; a pair without
//! load: its first-touching point). A separation Δe on its points moves g_j by
//! wᵀΔe / k_j, w = C_A⁻¹ 1 — the weighted means of the deviation shapes above,
//! stored per pair ([`PairSpring`]). Each (cycle, position) then solves
//! Σ_j k_j max(0, δ − g_j′) = F exactly (pairs sorted by g′, the active ones a
//! prefix): pitch and runout errors that unload a pair, or load it early, are
//! exact for the linear pair model; changes of the active set within a pair (its
//! contact line) from slope deviations, and the load dependence of the contact
//! compliance, are first order (the assumptions say so). Per sample the cost is
//! O(cycles × positions × pairs) with no factorisation: the compliance of each
//! position is factored once, in the ideal LTCA.
//!
//! Outputs per half and sample (cycle c, position k, index c n + k): loaded TE
//! δ′, unloaded TE δ₀′ = min_j (least separation_j + Δe_j), mesh stiffness
//! k′ = F/(δ′ − δ₀′) (the definition of [`super`]), and per cycle the mesh-in
//! deflection of the entering pair (pair label 0) at the ideal mesh-in position:
//! the ideal one plus the change of δ_r, the approach of the other pairs alone
//! (what the unloaded entering pair has to close; with its own load in it, δ′
//! would hide its share of its own stand-out), minus the entering pair's own Δe:
//! δ_in = δ_in,ideal + (δ_r − δ_r,ideal) − Δe_0. A flank standing out by a
//! (Δe_0 = −a_n) meets the mesh with a_n more to close; see
//! herringbone-dynamics' cycle_pulse for the derivation and the test.

use super::cycle::{mesh_cycle_with, MeshCycle};
use super::half::{CycleWorkspace, PairSpring};
use crate::settings::StiffnessSettings;
use herringbone_core::{Error, Result};
use herringbone_geometry::deviation::PairDeviations;
use herringbone_geometry::GearPair;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Most samples (cycles × positions) of one table.
pub const MAX_PERIOD_SAMPLES: usize = 1 << 23;

/// The ideal LTCA's tooth pairs as springs, ready to evaluate any deviations.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodModel {
    pub positions: usize,
    /// Normal load per half (N).
    pub normal_load: f64,
    springs: [Vec<PairSpring>; 2],
    start: [Vec<usize>; 2],
    ideal_te: [Vec<f64>; 2],
    mesh_in_position: [usize; 2],
    mesh_in_te: [f64; 2],
    /// The approach of the pairs other than the entering one at the mesh-in
    /// position, without deviations (the reference of δ_in's change).
    mesh_in_others: [f64; 2],
    cos_bb: f64,
    cos_at: f64,
    teeth: [usize; 2],
}

/// One half over the window.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PeriodHalf {
    /// Loaded TE δ′ (normal, m), index c n + k.
    pub loaded_te: Vec<f64>,
    /// Unloaded TE δ₀′ (m).
    pub unloaded_te: Vec<f64>,
    /// Mesh stiffness k′ = F / (δ′ − δ₀′) (N/m).
    pub stiffness: Vec<f64>,
    /// Mesh-in deflection of the pair entering at each cycle (m).
    pub mesh_in_deflection: Vec<f64>,
    /// Tangent stiffness K′ = Σ_active k_j (N/m): the slope of the load–approach
    /// law Σ k_j max(0, δ − g_j′) at the load, continuous while no loaded pair
    /// leaves the contact (unlike k′, which follows the first-touching pair).
    #[serde(default)]
    pub tangent_stiffness: Vec<f64>,
    /// The labels of the load-carrying pairs (bit j: pair label j mod 64); two
    /// neighbouring samples with the same set (shifted by one at a cycle
    /// boundary) lie on one linear branch of the load–approach law.
    #[serde(default)]
    pub active_pairs: Vec<u64>,
}

/// Both halves over the window.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MeshPeriod {
    pub cycles: usize,
    /// LTCA positions per mesh cycle n.
    pub positions: usize,
    pub teeth: [usize; 2],
    pub normal_load_per_half: f64,
    /// [left, right], on the common time axis (position k of cycle c at
    /// t = (c + k/n) T_m from the left half's mesh-in of cycle 0).
    pub halves: [PeriodHalf; 2],
    /// [left, right] tangent stiffness Σ_active k_j of the ideal cycle per
    /// position (the same springs without deviations).
    #[serde(default)]
    pub ideal_tangent_stiffness: [Vec<f64>; 2],
}

impl MeshPeriod {
    /// Memory of the tables (bytes).
    pub fn bytes(&self) -> usize {
        self.halves
            .iter()
            .map(|h| {
                8 * (h.loaded_te.len()
                    + h.unloaded_te.len()
                    + h.stiffness.len()
                    + h.mesh_in_deflection.len()
                    + h.tangent_stiffness.len()
                    + h.active_pairs.len())
            })
            .sum()
    }
}

/// The ideal mesh cycle and the LTCA over `cycles` mesh cycles with `dev`.
pub fn mesh_period(
    pair: &GearPair,
    st: &StiffnessSettings,
    dev: &PairDeviations,
    cycles: usize,
) -> Result<(MeshCycle, MeshPeriod)> {
    let (cycle, model) = PeriodModel::new(pair, st)?;
    let period = model.evaluate(dev, cycles)?;
    Ok((cycle, period))
}

impl PeriodModel {
    /// Run the ideal LTCA once (the same numbers as [`super::mesh_cycle`]) and keep
    /// its tooth pairs as springs.
    pub fn new(pair: &GearPair, st: &StiffnessSettings) -> Result<(MeshCycle, PeriodModel)> {
        let mut ws = CycleWorkspace::default();
        ws.record = true;
        let cycle = mesh_cycle_with(pair, st, &mut ws)?;
        Ok((cycle.clone(), Self::from_recorded(pair, &cycle, ws)))
    }

    fn from_recorded(pair: &GearPair, cycle: &MeshCycle, ws: CycleWorkspace) -> PeriodModel {
        let n = cycle.positions;
        let [(sl, kl), (sr, kr)] = ws.half_springs;
        let mesh_in_position =
            [0, 1].map(|h| ((cycle.mesh_in[h].phase * n as f64).round() as usize).min(n - 1));
        let load = cycle.normal_load_per_half;
        let mesh_in_others = [0, 1].map(|h| {
            let (springs, start) = if h == 0 { (&sl, &kl) } else { (&sr, &kr) };
            let k = mesh_in_position[h];
            let mut buf: Vec<(f64, f64, i32)> = springs[start[k]..start[k + 1]]
                .iter()
                .map(|sp| (sp.gap, sp.stiffness, sp.pair))
                .collect();
            // In the order `evaluate` sees them (sorted by its own approach first), so
            // that zero deviations give the same sums to the last bit.
            let _ = approach(&mut buf, load);
            others_approach(&mut buf, load).unwrap_or(cycle.halves[h].loaded_te[k])
        });
        PeriodModel {
            positions: n,
            normal_load: cycle.normal_load_per_half,
            springs: [sl, sr],
            start: [kl, kr],
            ideal_te: [
                cycle.halves[0].loaded_te.clone(),
                cycle.halves[1].loaded_te.clone(),
            ],
            mesh_in_position,
            mesh_in_te: [cycle.mesh_in[0].loaded_te, cycle.mesh_in[1].loaded_te],
            mesh_in_others,
            cos_bb: pair.base_helix_angle.cos(),
            cos_at: pair.pinion.transverse_pressure_angle.cos(),
            teeth: [pair.pinion.teeth as usize, pair.gear.teeth as usize],
        }
    }

    /// The tables over `cycles` mesh cycles for the deviations `dev`.
    pub fn evaluate(&self, dev: &PairDeviations, cycles: usize) -> Result<MeshPeriod> {
        let mut out = MeshPeriod::default();
        self.evaluate_into(dev, cycles, &mut out)?;
        Ok(out)
    }

    /// [`PeriodModel::evaluate`] into `out`, reusing its memory.
    pub fn evaluate_into(
        &self,
        dev: &PairDeviations,
        cycles: usize,
        out: &mut MeshPeriod,
    ) -> Result<()> {
        let n = self.positions;
        let total = cycles.saturating_mul(n);
        if cycles == 0 || total > MAX_PERIOD_SAMPLES {
            return Err(Error::input(
                "deviations.window",
                cycles,
                format!(
                    "mesh cycles x stiffness.positions ({n}) must be 1..={MAX_PERIOD_SAMPLES} samples"
                ),
            ));
        }
        let [z1, z2] = self.teeth;
        dev.check_teeth([z1, z2])?;
        out.cycles = cycles;
        out.positions = n;
        out.teeth = self.teeth;
        out.normal_load_per_half = self.normal_load;
        let load = self.normal_load;
        let (cb, ca) = (self.cos_bb, self.cos_at);
        let rp = dev.pinion.runout;
        let rg = dev.gear.runout;
        let mut buf: Vec<(f64, f64, i32)> = Vec::with_capacity(16);
        for h in 0..2 {
            // The ideal cycle's tangent stiffness (the springs without deviations).
            let it = &mut out.ideal_tangent_stiffness[h];
            it.clear();
            for k in 0..n {
                buf.clear();
                buf.extend(
                    self.springs[h][self.start[h][k]..self.start[h][k + 1]]
                        .iter()
                        .map(|sp| (sp.gap, sp.stiffness, sp.pair)),
                );
                let (_, kt, _) = approach(&mut buf, load).ok_or_else(|| {
                    Error::solver(k as f64, &[load], "no tooth pair carries the load")
                })?;
                it.push(kt);
            }
            let pp = dev.pinion.pitch_positions(h);
            let pg = dev.gear.pitch_positions(h);
            let tp = &dev.pinion.halves[h];
            let tg = &dev.gear.halves[h];
            let o = &mut out.halves[h];
            for v in [&mut o.loaded_te, &mut o.unloaded_te, &mut o.stiffness] {
                v.clear();
                v.resize(total, 0.0);
            }
            o.mesh_in_deflection.clear();
            o.mesh_in_deflection.resize(cycles, 0.0);
            o.tangent_stiffness.clear();
            o.tangent_stiffness.resize(total, 0.0);
            o.active_pairs.clear();
            o.active_pairs.resize(total, 0);
            let springs = &self.springs[h];
            let start = &self.start[h];
            for c in 0..cycles {
                for k in 0..n {
                    let tau = c as f64 + k as f64 / n as f64;
                    let runout = rp.eccentricity * (2.0 * PI * tau / z1 as f64 + rp.phase).cos()
                        + rg.eccentricity * (2.0 * PI * tau / z2 as f64 + rg.phase).cos();
                    buf.clear();
                    let mut least = f64::INFINITY;
                    let mut entering = 0.0;
                    for sp in &springs[start[k]..start[k + 1]] {
                        let t = c as i64 - sp.pair as i64;
                        let i = t.rem_euclid(z1 as i64) as usize;
                        let l = t.rem_euclid(z2 as i64) as usize;
                        let material = ca * (pp[i] + pg[l])
                            + (tp[i].f_ha - tg[l].f_ha) * sp.profile
                            + (tp[i].f_fa + tg[l].f_fa) * sp.form
                            + (tp[i].f_hb + tg[l].f_hb) * sp.helix
                            + runout;
                        let de = -cb * material;
                        least = least.min(sp.least_separation + de);
                        if sp.pair == 0 {
                            entering = de;
                        }
                        buf.push((sp.gap + de, sp.stiffness, sp.pair));
                    }
                    let (delta, kt, active) = approach(&mut buf, load).ok_or_else(|| {
                        Error::solver(
                            tau,
                            &[load],
                            "no tooth pair carries the load with the deviations",
                        )
                    })?;
                    let dn = delta - least;
                    if !(dn > 0.0 && dn.is_finite()) {
                        return Err(Error::solver(
                            tau,
                            &[delta, least],
                            "non-positive elastic approach with the deviations",
                        ));
                    }
                    let idx = c * n + k;
                    o.loaded_te[idx] = delta;
                    o.unloaded_te[idx] = least;
                    o.stiffness[idx] = load / dn;
                    o.tangent_stiffness[idx] = kt;
                    o.active_pairs[idx] = active;
                    if k == self.mesh_in_position[h] {
                        // The approach the loaded pairs have taken before the entering
                        // one touches: without it (its own load would pull δ′ towards
                        // its gap and hide part of its stand-out).
                        let others = match others_approach(&mut buf, load) {
                            Some(d) => d - self.mesh_in_others[h],
                            None => delta - self.ideal_te[h][k],
                        };
                        o.mesh_in_deflection[c] = self.mesh_in_te[h] + others - entering;
                    }
                }
            }
        }
        Ok(())
    }
}

/// [`approach`] of the springs other than the entering pair (label 0), whose
/// order it keeps apart from moving that pair to the end; `None` if no other
/// spring has stiffness.
fn others_approach(springs: &mut [(f64, f64, i32)], load: f64) -> Option<f64> {
    let mut m = springs.len();
    let mut i = 0;
    while i < m {
        if springs[i].2 == 0 {
            springs[i..m].rotate_left(1);
            m -= 1;
        } else {
            i += 1;
        }
    }
    approach(&mut springs[..m], load).map(|(d, _, _)| d)
}

/// The approach δ with Σ k_j max(0, δ − g_j) = F for springs (g_j, k_j, label):
/// sort by g, the loaded ones are a prefix. Returns (δ, Σ_loaded k_j, the loaded
/// labels as bits j mod 64); `None` if no spring has stiffness.
fn approach(springs: &mut [(f64, f64, i32)], load: f64) -> Option<(f64, f64, u64)> {
    springs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let (mut sk, mut skg, mut mask) = (0.0, 0.0, 0u64);
    let mut delta = None;
    for (m, &(g, k, j)) in springs.iter().enumerate() {
        if k > 0.0 {
            sk += k;
            skg += k * g;
            mask |= 1u64 << j.rem_euclid(64);
        }
        if sk <= 0.0 {
            continue;
        }
        let d = (load + skg) / sk;
        delta = Some((d, sk, mask));
        match springs.get(m + 1) {
            Some(&(g_next, _, _)) if g_next < d => continue,
            _ => break,
        }
    }
    delta
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approach_of_parallel_springs() {
        // Two springs 1e9 N/m with gaps 0 and 2 µm under 3000 N: both loaded,
        // δ = (3000 + 1e9·2e-6)/2e9 = 2.5 µm.
        let mut s = [(2e-6, 1e9, 1), (0.0, 1e9, 0)];
        let (d, kt, active) = approach(&mut s, 3000.0).unwrap();
        assert!((d - 2.5e-6).abs() < 1e-18);
        assert_eq!((kt, active), (2e9, 0b11));
        // 1000 N: the second stays open, δ = 1 µm, only pair 0 carries.
        let mut s = [(2e-6, 1e9, 1), (0.0, 1e9, 0)];
        let (d, kt, active) = approach(&mut s, 1000.0).unwrap();
        assert!((d - 1e-6).abs() < 1e-18);
        assert_eq!((kt, active), (1e9, 0b01));
    }
}
