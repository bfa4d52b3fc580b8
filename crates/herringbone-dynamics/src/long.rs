//! The excitation over a window of many mesh cycles (manufacturing deviations per
//! tooth, [`herringbone_contact::MeshPeriod`]): per half a mesh stiffness k(t) and
//! a displacement excitation e(t) over the whole window, read by allocation-free
//! linear interpolation on the window's phase t/T_w − ⌊t/T_w⌋, T_w = N T_m.
//!
//! The models' mesh force becomes W = c_m (Δ̇ − ė) + k(t) f(Δ − e(t)) (the mesh
//! spring and damper act on the teeth's deformation Δ − e). With the model's
//! own one-cycle table k_m(φ) (contact ratios, a CSV, the LTCA, …) the long tables
//! are, at window sample (c, k) (φ = k/n the mesh phase):
//!
//! ```text
//! k(c, k) = k_m(φ) · K′(c, k) / K_ideal(k)
//! e(c, k) = F/k_m(φ) − F/k(c, k) + δ′(c, k) − δ_ideal(k)
//! ```
//!
//! with F the LTCA's normal load per half, δ′ the loaded TE with the deviations,
//! δ_ideal that of the ideal cycle, and K′, K_ideal the **tangent** stiffness
//! Σ_loaded k_j of the LTCA's linear tooth-pair springs (F = Σ k_j max(0, δ − g_j′),
//! [`herringbone_contact::PeriodHalf::tangent_stiffness`]) with and without the
//! deviations. Then the static deflection under F, e + F/k, is F/k_m + (δ′ − δ_ideal):
//! the model's own ideal deflection plus exactly the change of loaded TE the LTCA
//! computed for the deviations, and a small change of Δ about it changes the force
//! by the slope of the load–approach law, k ≈ K′.
//!
//! Why the tangent and not the LTCA's secant k′ = F/(δ′ − δ₀′) (session 5): the
//! unloaded TE δ₀′ is the least separation over the pairs, so a tooth standing out
//! by a sets it the moment its pair enters the zone (with a contact line of almost
//! no length and almost no load): k′ and e = δ₀′ − δ₀ then jump by O(a) within one
//! LTCA step although the loaded TE does not, and the damper c_m(Δ̇ − ė) turns the
//! jump into a one-sample force spike. The dynamic factor then grew with the LTCA
//! resolution (grade 6, paper 000, positions 32/64/128: K_v 2.39/3.10/3.29,
//! docs/validation.md "Deviations: the dynamic-factor check"). K′ changes only when
//! a loaded pair leaves or joins the load (then at zero load on it), so e jumps only
//! by F (1/k_before − 1/k_after) there and the force at the static point not at all.
//!
//! **The excitation rate for the damper**, ė, is not the slope of the e table: at a
//! sample where the set of load-carrying pairs changes
//! ([`herringbone_contact::PeriodHalf::active_pairs`]; the labels shift by one at a
//! cycle boundary) e changes branch, which is a change of the linearisation, not a
//! motion of the flanks. Per interval the slope (e_{i+1} − e_i)/h is kept where both
//! ends carry the same pairs; a branch change takes the mean of the nearest kept
//! slopes before and after it; each sample's rate is the mean of its two intervals'
//! and is read by linear interpolation. Without any branch change this is the
//! central difference of e. Memory: three tables of N n + 1 f64 per half (N cycles,
//! n LTCA positions), e.g. 748 × 64 → 2.3 MB in all.

use crate::cycle_pulse::CyclePulse;
use crate::excitation::{phase_fraction0, PhaseTable, Pulse};
use herringbone_contact::{MeshCycle, MeshPeriod};
use herringbone_core::{Error, Result};

/// Stiffness and displacement excitation of both halves over the window.
#[derive(Debug, Clone, PartialEq)]
pub struct LongExcitation {
    /// Mesh cycles in the window.
    pub cycles: usize,
    /// [left, right] mesh stiffness (N/m), on the common time axis.
    pub stiffness: [PhaseTable; 2],
    /// [left, right] displacement excitation e (normal, m).
    pub te: [PhaseTable; 2],
    /// [left, right] excitation rate ė for the mesh damper (m/s), without the
    /// changes of linearisation branch (module docs).
    pub rate: [PhaseTable; 2],
    /// 1 / T_w (1/s).
    pub inv_window: f64,
    /// Per-cycle factors on the mesh-in pulses (the impact stage's pulse with
    /// deviations, [`crate::cycle_pulse`]); `None`: the same pulse every cycle.
    pub pulse: Option<CyclePulse>,
}

impl LongExcitation {
    /// Scale each cycle's mesh-in pulse by `pulse` (see [`crate::cycle_pulse`]).
    pub fn with_pulse(mut self, pulse: CyclePulse) -> Self {
        self.pulse = Some(pulse);
        self
    }

    /// From the LTCA's window `period` and its ideal `cycle`, for a model whose
    /// one-cycle stiffness of half h at common mesh phase φ is `model_k(h, φ)`,
    /// with mesh period `mesh_period_s`.
    pub fn new(
        period: &MeshPeriod,
        cycle: &MeshCycle,
        model_k: impl Fn(usize, f64) -> f64,
        mesh_period_s: f64,
    ) -> Result<Self> {
        let (nc, n) = (period.cycles, period.positions);
        if n != cycle.positions || nc == 0 {
            return Err(Error::input(
                "stiffness.positions",
                n,
                "the deviation window and the mesh cycle must have the same positions",
            ));
        }
        let f = period.normal_load_per_half;
        let total = nc * n;
        for h in 0..2 {
            let ph = &period.halves[h];
            if ph.tangent_stiffness.len() != total
                || ph.active_pairs.len() != total
                || period.ideal_tangent_stiffness[h].len() != n
            {
                return Err(Error::input(
                    "deviations",
                    "<window tables>",
                    "the deviation window has no tangent stiffness (made by PeriodModel::evaluate)",
                ));
            }
        }
        let mut k_tab = [Vec::new(), Vec::new()];
        let mut e_tab = [Vec::new(), Vec::new()];
        let mut r_tab = [Vec::new(), Vec::new()];
        // Time between samples.
        let step = mesh_period_s / n as f64;
        for h in 0..2 {
            let ph = &period.halves[h];
            let ideal = &cycle.halves[h];
            let kt_ideal = &period.ideal_tangent_stiffness[h];
            let km: Vec<f64> = (0..n).map(|k| model_k(h, k as f64 / n as f64)).collect();
            let (kt, et) = (&mut k_tab[h], &mut e_tab[h]);
            kt.reserve_exact(total);
            et.reserve_exact(total);
            for c in 0..nc {
                for k in 0..n {
                    let i = c * n + k;
                    let kk = if kt_ideal[k] > 0.0 {
                        km[k] * ph.tangent_stiffness[i] / kt_ideal[k]
                    } else {
                        km[k]
                    };
                    let e = if km[k] > 0.0 && kk > 0.0 {
                        f / km[k] - f / kk + (ph.loaded_te[i] - ideal.loaded_te[k])
                    } else {
                        ph.loaded_te[i] - ideal.loaded_te[k]
                    };
                    kt.push(kk);
                    et.push(e);
                }
            }
            r_tab[h] = branch_free_rate(et, &ph.active_pairs, n, step);
        }
        let [kl, kr] = k_tab;
        let [el, er] = e_tab;
        let [rl, rr] = r_tab;
        Ok(LongExcitation {
            cycles: nc,
            stiffness: [
                PhaseTable::new(&kl, "deviations.stiffness_left")?,
                PhaseTable::new(&kr, "deviations.stiffness_right")?,
            ],
            te: [
                PhaseTable::new(&el, "deviations.te_left")?,
                PhaseTable::new(&er, "deviations.te_right")?,
            ],
            rate: [
                PhaseTable::new(&rl, "deviations.te_rate_left")?,
                PhaseTable::new(&rr, "deviations.te_rate_right")?,
            ],
            inv_window: 1.0 / (nc as f64 * mesh_period_s),
            pulse: None,
        })
    }

    /// (k₁, e₁, ė₁, k₂, e₂, ė₂) at time t.
    #[inline(always)]
    pub fn at<const FMA: bool>(&self, t: f64) -> [f64; 6] {
        let fr = phase_fraction0(t, self.inv_window);
        [
            self.stiffness[0].at_fraction_fma::<FMA>(fr),
            self.te[0].at_fraction_fma::<FMA>(fr),
            self.rate[0].at_fraction_fma::<FMA>(fr),
            self.stiffness[1].at_fraction_fma::<FMA>(fr),
            self.te[1].at_fraction_fma::<FMA>(fr),
            self.rate[1].at_fraction_fma::<FMA>(fr),
        ]
    }

    /// Memory of the tables (bytes).
    pub fn bytes(&self) -> usize {
        8 * (self
            .stiffness
            .iter()
            .chain(&self.te)
            .chain(&self.rate)
            .map(|t| t.len() + 1)
            .sum::<usize>())
    }

    /// The herringbone pair merged (6-DOF, torsional): the mean of the halves'
    /// stiffness and of their excitation at each sample.
    pub fn merged(&self) -> Result<MergedExcitation> {
        let mean = |a: &PhaseTable, b: &PhaseTable| -> Vec<f64> {
            a.samples()
                .iter()
                .zip(b.samples())
                .map(|(x, y)| 0.5 * (x + y))
                .collect()
        };
        Ok(MergedExcitation {
            stiffness: PhaseTable::new(
                &mean(&self.stiffness[0], &self.stiffness[1]),
                "deviations.stiffness",
            )?,
            te: PhaseTable::new(&mean(&self.te[0], &self.te[1]), "deviations.te")?,
            rate: PhaseTable::new(&mean(&self.rate[0], &self.rate[1]), "deviations.te_rate")?,
            inv_window: self.inv_window,
            pulse: self.pulse.as_ref().map(CyclePulse::left),
        })
    }
}

/// Both halves merged: the mean per-half stiffness and excitation (normal).
#[derive(Debug, Clone, PartialEq)]
pub struct MergedExcitation {
    pub stiffness: PhaseTable,
    pub te: PhaseTable,
    pub rate: PhaseTable,
    pub inv_window: f64,
    /// The left half's per-cycle pulse factors (the merged models apply the left
    /// half's pulse, doubled in the 6-DOF).
    pub pulse: Option<CyclePulse>,
}

impl MergedExcitation {
    /// (k, e, ė) at time t.
    #[inline(always)]
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let fr = phase_fraction0(t, self.inv_window);
        (
            self.stiffness.at_fraction(fr),
            self.te.at_fraction(fr),
            self.rate.at_fraction(fr),
        )
    }
}

/// The merged models' mesh-in pulse `p` at phase fraction `fr` (time t, 1/T_m
/// `inv_tm`), times the window's factor for its cycle when `long` has them.
#[inline(always)]
pub(crate) fn pulse_with_window(
    p: &Pulse,
    long: Option<&MergedExcitation>,
    t: f64,
    inv_tm: f64,
    fr: f64,
) -> f64 {
    match long.and_then(|l| l.pulse.as_ref()) {
        Some(cp) => cp.force(0, p, t * inv_tm, fr),
        None => p.at(fr),
    }
}

/// True if samples i and i + 1 (periodic; `n` per cycle) carry the same tooth
/// pairs: the same labels, or at a cycle boundary the labels one higher.
fn same_branch(active: &[u64], n: usize, i: usize) -> bool {
    let len = active.len();
    let (a, b) = (active[i], active[(i + 1) % len]);
    a == b || ((i + 1) % n == 0 && b == a << 1)
}

/// The rate of `e` (samples `step` s apart, periodic) without its changes of
/// branch (module docs): kept interval slopes where both ends carry the same
/// pairs, a branch change the mean of the nearest kept slopes on either side
/// (searched at most one cycle, else 0), each sample the mean of its intervals.
fn branch_free_rate(e: &[f64], active: &[u64], n: usize, step: f64) -> Vec<f64> {
    let len = e.len();
    let slope: Vec<Option<f64>> = (0..len)
        .map(|i| same_branch(active, n, i).then(|| (e[(i + 1) % len] - e[i]) / step))
        .collect();
    let reach = n.min(len);
    let nearest = |i: usize, forward: bool| -> Option<f64> {
        (1..=reach).find_map(|d| {
            let j = if forward {
                (i + d) % len
            } else {
                (i + len - d % len) % len
            };
            slope[j]
        })
    };
    let filled: Vec<f64> = (0..len)
        .map(|i| match slope[i] {
            Some(s) => s,
            None => match (nearest(i, false), nearest(i, true)) {
                (Some(a), Some(b)) => 0.5 * (a + b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            },
        })
        .collect();
    (0..len)
        .map(|i| 0.5 * (filled[(i + len - 1) % len] + filled[i]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_is_the_central_difference_without_branch_changes() {
        // e = sin over 8 samples, one branch throughout.
        let e: Vec<f64> = (0..8).map(|i| (i as f64 * 0.7).sin()).collect();
        let r = branch_free_rate(&e, &[1; 8], 4, 0.5);
        for i in 0..8 {
            let want = (e[(i + 1) % 8] - e[(i + 7) % 8]) / (2.0 * 0.5);
            assert!((r[i] - want).abs() < 1e-15, "{i}");
        }
    }

    #[test]
    fn a_branch_change_is_not_a_rate() {
        // A ramp of slope 1 with a step of 5 between samples 3 and 4, where the
        // loaded pairs change: the rate stays 1 everywhere except at the wrap.
        let e: Vec<f64> = (0..8)
            .map(|i| i as f64 + if i >= 4 { 5.0 } else { 0.0 })
            .collect();
        let mut active = [0b01u64; 8];
        active[4..].iter_mut().for_each(|a| *a = 0b11);
        // Samples 7 → 0 (the periodic wrap, also a cycle boundary with n = 4):
        // labels 0b11 → 0b01 is another change.
        let r = branch_free_rate(&e, &active, 4, 1.0);
        for (i, v) in r.iter().enumerate() {
            assert!((v - 1.0).abs() < 1e-15, "{i}: {v}");
        }
        // At a cycle boundary the labels one higher are the same pairs.
        assert!(same_branch(&[0b01, 0b10], 1, 0));
        assert!(!same_branch(&[0b01, 0b10], 2, 0));
    }
}
