//! The mesh-in impact of each tooth pair over a deviation window: per mesh cycle
//! and half, the impact stage's half-sine for that cycle's mesh-in deflection.
//!
//! **The deflection to close** (paper 000's corner-contact model, herringbone-impact
//! `corner`: Li & Wang; Zhou & Tang). Under load the pairs already in mesh have
//! approached by δ_r (their loaded TE, normal): the gear lags its rigid conjugate
//! position by δ_r, so the unloaded entering pair, whose flanks have the gap g_in at
//! the mesh-in point, interferes by
//!
//! ```text
//! δ_in = δ_r − g_in                                   (corner contact D before B₂ iff > 0)
//! ```
//!
//! A deviation moves a pair's gap by Δg = −a_n (a_n = cos β_b cos α_t a for a flank
//! standing out by a, more material; herringbone_contact's period module gives the
//! other deviation shapes). So, relative to the ideal cycle:
//! - the entering flank standing out by a: δ_r unchanged, Δδ_in = +a_n (it meets the
//!   mesh earlier, further outside the path, and hits harder); standing in: −a_n;
//! - the pairs entering while that flank carries load: it takes more of the load and
//!   the gear runs ahead, δ_r falls by the flank's stiffness share of a_n (all of a_n
//!   less its own elastic approach once it carries alone), and they hit softer.
//!
//! δ_in(c) is [`herringbone_contact::PeriodHalf::mesh_in_deflection`]: the ideal
//! cycle's loaded TE at mesh-in plus the change of δ_r (the approach of the window's
//! springs without the entering pair at the ideal mesh-in position) minus the
//! entering pair's own Δg. The stage's deflection δ₀ (the LTCA's, or
//! `impact.mesh_in_deflection_um` when given) moves by the same amount:
//!
//! ```text
//! δ(c) = max(0, δ₀ + δ_in(c) − δ_in,ideal)
//! F(c, φ) = F_s(δ(c)) sin(π φ / w(c))  for φ < w(c),   w(c) = t_p(δ(c)) / T_m
//! ```
//!
//! Checked in crates/herringbone/tests/mesh_in_sign.rs on paper 000's 17/44 pair (one
//! pinion flank displaced by a = ±1, 3 µm at 800 and 100 N m): Δδ_in of its own entry
//! equals +a_n to 1e-15 m; the next pair's moves against a (−0.36 µm for a_n = +0.86
//! µm at 800 N m) and, at 100 N m with a = 5 µm, by −a_n + 0.38 µm.
//!
//! F_s(δ) and t_p(δ) (the corner-contact time t_D = Δφ₂/ω₂ by default, longer for a
//! larger δ: D lies further before B₂) are paper 000's cushioned impact
//! ([`herringbone_impact::analyse`]: corner contact D, v_s(δ), energy balance) with
//! the ideal cycle's compliances q_s, q_r, evaluated on a grid of [`GRID`] deflections
//! spanning the window's δ(c) plus δ₀ and read by linear interpolation (a study sample
//! costs GRID impact evaluations instead of one per cycle). A cycle at δ₀ exactly takes
//! the stage's own pulse, so it is the ideal pulse to the last bit. A pulse longer than
//! a mesh period is cut at one period (the note counts them; the overlap with the next
//! cycle's pulse is not modelled); a whole-period force table (the stage's contact
//! longer than T_m) is scaled by s(c) = F_s(δ(c))/F_s(δ₀) instead.
//!
//! **Late entry.** A flank standing in by more than δ_r (δ(c) = 0) has no corner
//! contact: the pair first touches after the ideal mesh-in point, inside the path of
//! contact, on its involute, where both flanks move along the line of action at the
//! same base speed (ω₁ r_b1 = ω₂ r_b2): no impact velocity, so no pulse (F_s(0) = 0,
//! t_p(0) = 0). Its load take-up is the window's loaded TE and tangent stiffness (the
//! pair joins the load-carrying set there, herringbone-dynamics' long.rs). The pulse
//! of every cycle starts at its mesh-in phase, as the ideal one (paper 000's
//! convention), whatever its width.
//!
//! In the models the pulse m (the m-th start of a half's pulse, m = ⌊t/T_m + φ_h⌋
//! with φ_h the half's phase offset) belongs to window cycle (m + o_h) mod N, o_h
//! the integer that puts the half's mesh-in of that pulse on the window's cycle
//! (the window's time axis starts at the left half's mesh-in of cycle 0).

use crate::excitation::Pulse;
use herringbone_contact::{MeshCycle, MeshPeriod};
use herringbone_core::{Error, Result};
use herringbone_geometry::GearPair;
use herringbone_impact::ImpactAnalysis;

/// Deflections on which F_s(δ) is evaluated (plus δ₀).
pub const GRID: usize = 33;

/// Per-cycle factors on each half's pulse.
#[derive(Debug, Clone, PartialEq)]
pub struct CyclePulse {
    /// [left, right] factor s(c) per window cycle.
    pub scale: [Vec<f64>; 2],
    /// [left, right] deflection δ(c) per window cycle (m).
    pub deflection: [Vec<f64>; 2],
    /// [left, right] o_h: pulse m belongs to cycle (m + o_h) mod N.
    pub offset: [i64; 2],
    /// [left, right] peak F_s(δ(c)) of the cycle's half-sine (N).
    pub peak: [Vec<f64>; 2],
    /// [left, right] the cycle's pulse width t_p(δ(c)) / T_m (0: no impact).
    pub width: [Vec<f64>; 2],
}

impl CyclePulse {
    /// From the impact stage's result `ia` (computed from `cycle`), the window
    /// `period` and the right half's phase offset `stagger` (mesh periods: the
    /// right pulse starts where t/T_m + stagger is an integer). Also returns the
    /// note for the run.
    pub fn new(
        pair: &GearPair,
        ia: &ImpactAnalysis,
        cycle: &MeshCycle,
        period: &MeshPeriod,
        stagger: f64,
    ) -> Result<(Self, String)> {
        let nc = period.cycles;
        let mut deflection = [Vec::new(), Vec::new()];
        for h in 0..2 {
            let din = &period.halves[h].mesh_in_deflection;
            if din.len() != nc || nc == 0 {
                return Err(Error::input(
                    "deviations",
                    "<window tables>",
                    "the deviation window has no mesh-in deflection per cycle",
                ));
            }
            let d0 = ia.halves[h].state.normal_deflection;
            let ideal = cycle.mesh_in[h].loaded_te;
            deflection[h] = din.iter().map(|&d| (d0 + (d - ideal)).max(0.0)).collect();
        }
        // Grids per half: GRID nodes over [min, max] of δ(c), and δ₀.
        let grids: [Vec<f64>; 2] = std::array::from_fn(|h| {
            let d0 = ia.halves[h].state.normal_deflection;
            let (lo, hi) = deflection[h]
                .iter()
                .fold((d0, d0), |(a, b), &x| (a.min(x), b.max(x)));
            let mut g: Vec<f64> = if hi > lo {
                (0..GRID)
                    .map(|i| lo + (hi - lo) * i as f64 / (GRID - 1) as f64)
                    .collect()
            } else {
                vec![lo]
            };
            g.push(d0);
            g.sort_by(f64::total_cmp);
            g.dedup();
            g
        });
        let len = grids[0].len().max(grids[1].len());
        let mut force = [Vec::new(), Vec::new()];
        let mut duration = [Vec::new(), Vec::new()];
        for i in 0..len {
            let states = std::array::from_fn(|h| {
                let g = &grids[h];
                let mut s = ia.halves[h].state;
                s.normal_deflection = g[i.min(g.len() - 1)];
                s
            });
            let a = herringbone_impact::analyse(pair, states, &ia.options).map_err(|e| {
                Error::input(
                    "deviations",
                    "<mesh-in deflection per cycle>",
                    format!("the impact stage fails for a cycle's mesh-in deflection: {e}"),
                )
            })?;
            for h in 0..2 {
                if i < grids[h].len() {
                    force[h].push(a.halves[h].pulse.peak_force);
                    duration[h].push(a.halves[h].pulse.duration);
                }
            }
        }
        let mut scale = [Vec::new(), Vec::new()];
        let mut peak = [Vec::new(), Vec::new()];
        let mut wfrac = [Vec::new(), Vec::new()];
        let mut clamped = 0usize;
        let mut late = [0usize; 2];
        for h in 0..2 {
            let f0 = ia.halves[h].pulse.peak_force;
            let w0 = ia.halves[h].width_fraction();
            let d0 = ia.halves[h].state.normal_deflection;
            for &d in &deflection[h] {
                // At δ₀ itself the stage's own pulse, so that a cycle without change
                // is the ideal one to the last bit.
                let (f, mut w) = if d == d0 {
                    (f0, w0)
                } else {
                    (
                        interpolate(&grids[h], &force[h], d),
                        interpolate(&grids[h], &duration[h], d) / ia.mesh_period,
                    )
                };
                if d <= 0.0 {
                    late[h] += 1;
                }
                // A longer pulse would overlap the next cycle's (not modelled).
                if w > 1.0 {
                    w = 1.0;
                    clamped += 1;
                }
                let f = if w > 0.0 { f } else { 0.0 };
                scale[h].push(if f0 > 0.0 { f / f0 } else { 1.0 });
                peak[h].push(f);
                wfrac[h].push(w);
            }
        }
        // Pulse m of half h starts at t/T_m = m − φ_h (φ = 0 left, stagger right);
        // its mesh-in on the window lies at cycle c + p_h (p_h the LTCA's mesh-in
        // phase of the half): c = m − φ_h − p_h, rounded.
        let offset = std::array::from_fn(|h| {
            let phi = if h == 0 { 0.0 } else { stagger };
            (-phi - cycle.mesh_in[h].phase).round() as i64
        });
        let range = |v: &[f64]| {
            v.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                })
        };
        let (s0, s1) = (range(&scale[0]), range(&scale[1]));
        let (w0, w1) = (range(&wfrac[0]), range(&wfrac[1]));
        let tm_us = 1e6 * ia.mesh_period;
        let mut note = format!(
            "deviations: mesh-in impact per tooth pair: each cycle's half-sine is the impact stage's pulse at that cycle's mesh-in deflection, peak F_s(δ_in) and width t_p(δ_in) (q_s, q_r of the ideal cycle; {} deflections interpolated); peak / ideal left {:.3}–{:.3}, right {:.3}–{:.3}; width left {:.1}–{:.1} µs, right {:.1}–{:.1} µs; cycles entering late (flank standing in by more than the loaded approach: no corner contact, no impact, its load take-up is the window tables') left {} / right {} of {}",
            GRID,
            s0.0,
            s0.1,
            s1.0,
            s1.1,
            w0.0 * tm_us,
            w0.1 * tm_us,
            w1.0 * tm_us,
            w1.1 * tm_us,
            late[0],
            late[1],
            nc
        );
        if clamped > 0 {
            note.push_str(&format!(
                "; {clamped} pulses longer than a mesh period cut at one period"
            ));
        }
        Ok((
            CyclePulse {
                scale,
                deflection,
                offset,
                peak,
                width: wfrac,
            },
            note,
        ))
    }

    /// The factor of half `h` at the half's own mesh phase `ph` = t/T_m + φ_h
    /// (not reduced): allocation-free, one floor and one index.
    #[inline(always)]
    pub fn at(&self, h: usize, ph: f64) -> f64 {
        self.scale[h][self.cycle(h, ph)]
    }

    /// The window cycle of half `h`'s pulse at its own mesh phase `ph`.
    #[inline(always)]
    fn cycle(&self, h: usize, ph: f64) -> usize {
        let n = self.scale[h].len() as i64;
        (ph.floor() as i64 + self.offset[h]).rem_euclid(n) as usize
    }

    /// The mesh-in force of half `h` at its own mesh phase `ph` (not reduced)
    /// and phase fraction `fr` = ph − ⌊ph⌋: the cycle's own half-sine
    /// F_s(δ(c)) sin(π fr / w(c)) for fr < w(c). `base` is the ideal cycle's
    /// pulse; a whole-period table (a contact longer than T_m, overlapping
    /// pulses) has no per-cycle width and is scaled by s(c) instead.
    #[inline(always)]
    pub(crate) fn force(&self, h: usize, base: &Pulse, ph: f64, fr: f64) -> f64 {
        let c = self.cycle(h, ph);
        if base.is_table() {
            let f = base.at(fr);
            return if f != 0.0 { f * self.scale[h][c] } else { f };
        }
        let w = self.width[h][c];
        if fr < w {
            // π / w first and the same sine, as the ideal pulse does
            // (bit-identical at δ₀).
            self.peak[h][c] * crate::half_sine::half_wave_sin((std::f64::consts::PI / w) * fr)
        } else {
            0.0
        }
    }

    /// The first start or end of half `h`'s pulses strictly after `t` (mesh
    /// period `tm`, phase offset `phi`: the half's pulse m starts at
    /// t/T_m = m − φ): the instants where F_s has a kink, for the step control.
    pub fn next_edge(&self, h: usize, t: f64, tm: f64, phi: f64) -> f64 {
        let ph = t / tm + phi;
        let m = ph.floor();
        let mut best = f64::INFINITY;
        for j in [-1.0, 0.0, 1.0, 2.0] {
            let c = self.cycle(h, m + j);
            let w = self.width[h][c];
            if w <= 0.0 {
                continue;
            }
            for e in [m + j, m + j + w] {
                let te = (e - phi) * tm;
                if te > t && te < best {
                    best = te;
                }
            }
        }
        best
    }

    /// The left half's factors only (the merged 6-DOF and torsional models apply
    /// the left half's pulse).
    pub fn left(&self) -> CyclePulse {
        let both = |v: &[Vec<f64>; 2]| [v[0].clone(), v[0].clone()];
        CyclePulse {
            scale: both(&self.scale),
            deflection: both(&self.deflection),
            offset: [self.offset[0]; 2],
            peak: both(&self.peak),
            width: both(&self.width),
        }
    }
}

/// Linear interpolation of (x, y) (x ascending, non-empty) at `x0`, clamped.
fn interpolate(x: &[f64], y: &[f64], x0: f64) -> f64 {
    let n = x.len();
    if n == 1 || x0 <= x[0] {
        return y[0];
    }
    if x0 >= x[n - 1] {
        return y[n - 1];
    }
    let j = x.partition_point(|&v| v <= x0);
    let (a, b) = (j - 1, j);
    if x0 == x[a] {
        return y[a];
    }
    y[a] + (x0 - x[a]) / (x[b] - x[a]) * (y[b] - y[a])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_hits_nodes_and_is_linear_between() {
        let x = [0.0, 1.0, 3.0];
        let y = [2.0, 4.0, 0.0];
        assert_eq!(interpolate(&x, &y, 1.0), 4.0);
        assert_eq!(interpolate(&x, &y, 0.5), 3.0);
        assert_eq!(interpolate(&x, &y, 2.0), 2.0);
        assert_eq!(interpolate(&x, &y, -1.0), 2.0);
        assert_eq!(interpolate(&x, &y, 9.0), 0.0);
    }

    #[test]
    fn factor_follows_the_cycle_index_with_offset() {
        let p = CyclePulse {
            scale: [vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]],
            deflection: [vec![0.0; 3], vec![0.0; 3]],
            offset: [0, -1],
            peak: [vec![0.0; 3], vec![0.0; 3]],
            width: [vec![0.0; 3], vec![0.0; 3]],
        };
        assert_eq!(p.at(0, 0.05), 1.0);
        assert_eq!(p.at(0, 2.5), 3.0);
        assert_eq!(p.at(0, 3.01), 1.0);
        assert_eq!(p.at(0, -0.5), 3.0);
        // The right half's pulse m = 1 (t/T_m + 0.5 ∈ [1, 2)) is cycle 0.
        assert_eq!(p.at(1, 1.2), 4.0);
        assert_eq!(p.at(1, 0.2), 6.0);
    }

    /// Each cycle's half-sine has its own peak and width (peak at w(c)/2, zero
    /// from w(c) on, also past the ideal width), a zero-width cycle no force,
    /// and a cycle at the ideal pulse's values gives the ideal pulse exactly.
    #[test]
    fn each_cycle_has_its_own_peak_and_width() {
        use crate::excitation::MeshInPulse;
        let base = Pulse::new(&MeshInPulse::HalfSine {
            peak_n: 100.0,
            width_fraction: 0.1,
        });
        let p = CyclePulse {
            scale: [vec![1.0, 2.0, 0.0], vec![1.0; 3]],
            deflection: [vec![0.0; 3], vec![0.0; 3]],
            offset: [0, 0],
            peak: [vec![100.0, 200.0, 0.0], vec![100.0; 3]],
            width: [vec![0.1, 0.25, 0.0], vec![0.1; 3]],
        };
        for fr in [0.0, 0.013, 0.05, 0.0999, 0.1, 0.2, 0.7] {
            assert_eq!(p.force(0, &base, 3.0 + fr, fr), base.at(fr), "fr {fr}");
            assert_eq!(p.force(0, &base, 5.0 + fr, fr), 0.0);
        }
        assert!((p.force(0, &base, 1.125, 0.125) - 200.0).abs() < 1e-12);
        assert!(p.force(0, &base, 1.2, 0.2) > 0.0 && base.at(0.2) == 0.0);
        assert_eq!(p.force(0, &base, 1.25, 0.25), 0.0);
        // Edges: cycle 1's pulse ends at 1.25 T_m, cycle 2 has none.
        assert_eq!(p.next_edge(0, 1.1, 1.0, 0.0), 1.25);
        assert_eq!(p.next_edge(0, 1.3, 1.0, 0.0), 3.0);
    }
}
