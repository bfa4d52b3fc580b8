//! The impacting pair's compliance q_s as the LTCA's load sharing averaged over the
//! impact, solved self-consistently with the contact time.
//!
//! # Why not the first loaded position
//! Paper 000 defines q_s from "the integrated mesh stiffness divided by the load sharing
//! ratio" of the impacting pair. Read at the first LTCA position where a helical pair
//! carries load, L_s is the share of one corner slice: it falls with every refinement of
//! the LTCA (base case 6.49 kN at 64 × 24, 5.32 kN at 64 × 48, 1.89 kN at 256 × 48) and
//! tends to zero, since a point contact has no stiffness.
//!
//! # Definition used (default, `impact.compliance_definition = "impact_mean"`)
//! The impact is a collision of m_eq on a spring whose stiffness is that of the entering
//! pair *while the impact lasts*, and that stiffness grows as the pair rolls in. We
//! replace the time-varying spring by a constant one with the same mean stiffness share
//! over the contact (an equivalent-linear reading of the linear-spring collision,
//! Goldsmith, *Impact*, 1960, whose half-sine and t_c [`crate::mechanics`] already
//! uses). The averaging is our choice, not paper 000's; it keeps the paper's definition
//! (k_m divided by L_s, both from the LTCA) and makes it a property of the pair rather
//! than of the LTCA's grid. With the pair's phase ψ advancing at the mesh rate
//! (ψ = t / T_m), the impact lasts ψ ∈ [ψ₀, ψ₀ + w], w = t_c / T_m, and
//!
//! ```text
//!   L̄_s = (1/w) ∫_{ψ₀}^{ψ₀+w} L_s(ψ) dψ,   k̄_m = (1/w) ∫ k_m(ψ) dψ,
//!   q_s = 1 / (L̄_s k̄_m),   q_r = 1 / ((1 − L̄_s) k̄_m),
//!   t_c = π √(m_eq (q_s + q_r cos²θ)),   w = min(1, t_c / T_m)
//! ```
//!
//! (trapezoidal rule over the LTCA positions, linear interpolation at the window ends).
//! The window and the compliances depend on each other; w is the fixed point of
//! w ↦ min(1, t_c(w)/T_m), found by (damped) fixed-point iteration to |Δw| < 1e-10,
//! capped at one mesh cycle (a longer pulse would see the next pair enter). L_s(ψ) of a
//! pair is assembled from all pair columns of the LTCA (pair j at position k has phase
//! ψ = k/n + stagger + j), so the window may extend past the LTCA's cycle.
//! The integral of L_s converges with the LTCA's resolution where the single first
//! sample does not; the convergence test is `tests/ltca_convergence.rs`.
//!
//! The old reading (`"first_loaded"`) stays available.

use herringbone_core::{Error, Result};

/// The load share of one pair and the half's mesh stiffness against the pair's own
/// phase ψ (fraction of the transverse base pitch, 0 at its theoretical mesh-in).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnteringPair {
    /// ψ, strictly increasing.
    pub phase: Vec<f64>,
    /// L_s(ψ).
    pub share: Vec<f64>,
    /// k_m(ψ) of the half (N/m).
    pub mesh_stiffness: Vec<f64>,
}

/// The self-consistent impact window and the means over it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpactWindow {
    /// ψ₀, start of the impact.
    pub start: f64,
    /// w = t_c / T_m (≤ 1).
    pub width: f64,
    /// L̄_s.
    pub mean_share: f64,
    /// k̄_m (N/m).
    pub mean_stiffness: f64,
    /// Fixed-point iterations used.
    pub iterations: usize,
    /// Whether t_c / T_m ≥ 1 so the window is one mesh cycle.
    pub capped: bool,
}

impl EnteringPair {
    /// From samples in any order (duplicated phases are merged to the first).
    pub fn new(phase: &[f64], share: &[f64], mesh_stiffness: &[f64]) -> Result<Self> {
        let n = phase.len();
        if n < 2 || share.len() != n || mesh_stiffness.len() != n {
            return Err(Error::input(
                "phase",
                format!("{n} samples"),
                "phase, load-share and stiffness tables must be equally long, ≥ 2 samples",
            ));
        }
        let mut idx: Vec<usize> = (0..n).collect();
        idx.sort_by(|&a, &b| phase[a].total_cmp(&phase[b]));
        let mut out = EnteringPair {
            phase: Vec::with_capacity(n),
            share: Vec::with_capacity(n),
            mesh_stiffness: Vec::with_capacity(n),
        };
        for i in idx {
            if out.phase.last().is_some_and(|&p| phase[i] - p < 1e-12) {
                continue;
            }
            out.phase.push(phase[i]);
            out.share.push(share[i]);
            out.mesh_stiffness.push(mesh_stiffness[i]);
        }
        Ok(out)
    }

    /// From one half of the LTCA: every pair column, ψ = k/n + stagger + j.
    pub fn from_half_cycle(h: &herringbone_contact::HalfCycle, stagger: f64) -> Result<Self> {
        let n = h.stiffness.len();
        let m = h.pair_labels.len();
        let mut ph = Vec::with_capacity(n * m);
        let mut sh = Vec::with_capacity(n * m);
        let mut km = Vec::with_capacity(n * m);
        for (c, &j) in h.pair_labels.iter().enumerate() {
            for k in 0..n {
                ph.push(k as f64 / n as f64 + stagger + j as f64);
                sh.push(h.load_share[k][c]);
                km.push(h.stiffness[k]);
            }
        }
        Self::new(&ph, &sh, &km)
    }

    /// ψ₀: where the pair's load starts, to the LTCA's resolution: the unloaded sample
    /// before the first loaded one at ψ ≥ 0 (the interpolated share rises from 0 there),
    /// but not before 0; 0 if the pair is loaded there already (early engagement).
    pub fn onset(&self) -> Result<f64> {
        let i = self
            .phase
            .iter()
            .zip(&self.share)
            .position(|(&p, &s)| p >= -1e-12 && s > 1e-9)
            .ok_or_else(|| {
                Error::input(
                    "stiffness",
                    "<LTCA: entering pair never loaded>",
                    "the corner-contact impact model needs the entering pair to carry load over \
                     the mesh cycle: change the pair or [stiffness], or give \
                     impact.mesh_in_deflection_um and both compliances",
                )
            })?;
        let before = if i > 0 && self.share[i - 1] <= 1e-9 {
            self.phase[i - 1]
        } else {
            self.phase[i]
        };
        Ok(before.max(0.0))
    }

    /// The load share and mesh stiffness at ψ (linear interpolation, 0 share outside).
    fn at(&self, psi: f64) -> (f64, f64) {
        let p = &self.phase;
        let n = p.len();
        if psi < p[0] {
            return (0.0, self.mesh_stiffness[0]);
        }
        if psi > p[n - 1] {
            return (0.0, self.mesh_stiffness[n - 1]);
        }
        let k = (p.partition_point(|&x| x <= psi).max(1) - 1).min(n - 2);
        let f = (psi - p[k]) / (p[k + 1] - p[k]);
        (
            self.share[k] + f * (self.share[k + 1] - self.share[k]),
            self.mesh_stiffness[k] + f * (self.mesh_stiffness[k + 1] - self.mesh_stiffness[k]),
        )
    }

    /// (L̄_s, k̄_m) over [a, a + w]: trapezoidal rule over the samples inside, linear
    /// interpolation at both ends. w > 0.
    pub fn window_means(&self, a: f64, w: f64) -> (f64, f64) {
        let b = a + w;
        let (mut s_int, mut k_int) = (0.0, 0.0);
        let (mut x0, (mut s0, mut k0)) = (a, self.at(a));
        let first = self.phase.partition_point(|&x| x <= a);
        for i in first..self.phase.len() {
            let x1 = self.phase[i];
            if x1 >= b {
                break;
            }
            let (s1, k1) = (self.share[i], self.mesh_stiffness[i]);
            s_int += 0.5 * (s0 + s1) * (x1 - x0);
            k_int += 0.5 * (k0 + k1) * (x1 - x0);
            (x0, s0, k0) = (x1, s1, k1);
        }
        let (s1, k1) = self.at(b);
        s_int += 0.5 * (s0 + s1) * (b - x0);
        k_int += 0.5 * (k0 + k1) * (b - x0);
        (s_int / w, k_int / w)
    }

    /// The self-consistent window: `width_of(q_s, q_r)` returns t_c / T_m for given
    /// compliances; w is its fixed point, capped at 1.
    pub fn impact_window<F>(&self, mut width_of: F) -> Result<ImpactWindow>
    where
        F: FnMut(f64, f64) -> Result<f64>,
    {
        const TOL: f64 = 1e-10;
        const MAX_ITER: usize = 500;
        let a = self.onset()?;
        let mut eval = |w: f64| -> Result<(f64, f64, f64)> {
            let (l, k) = self.window_means(a, w);
            if !(l > 0.0 && l < 1.0 && k > 0.0) {
                return Err(Error::input(
                    "stiffness",
                    format!("<LTCA: mean load share {l} over an impact window {w} T_m wide>"),
                    "the corner-contact impact model needs the entering pair's mean load share \
                     over the impact in (0, 1), with pairs already in contact: change the pair or \
                     [stiffness], or give impact.mesh_in_deflection_um and both compliances",
                ));
            }
            let t = width_of(1.0 / (l * k), 1.0 / ((1.0 - l) * k))?.min(1.0);
            Ok((t, l, k))
        };
        // Start at the cap: the map is decreasing in w (a longer window sees the entering
        // pair more loaded, so stiffer, so a shorter pulse); damping halves the step
        // whenever the residual stops shrinking (oscillation about the fixed point).
        let mut w = 1.0;
        let (mut t, mut l, mut k) = eval(w)?;
        let mut lambda = 1.0;
        for it in 1..=MAX_ITER {
            let r = t - w;
            if r.abs() < TOL {
                return Ok(ImpactWindow {
                    start: a,
                    width: w,
                    mean_share: l,
                    mean_stiffness: k,
                    iterations: it - 1,
                    capped: w >= 1.0 - TOL,
                });
            }
            let w_new = (w + lambda * r).clamp(1e-6, 1.0);
            let (t_new, l_new, k_new) = eval(w_new)?;
            if (t_new - w_new).abs() >= r.abs() {
                lambda *= 0.5;
            }
            (w, t, l, k) = (w_new, t_new, l_new, k_new);
        }
        Err(Error::input(
            "impact.compliance_definition",
            "\"impact_mean\"",
            format!(
                "the impact window's fixed-point iteration of t_c / T_m did not converge in \
                 {MAX_ITER} steps (w = {w}, t_c / T_m = {t}, mean share {l}, mean stiffness {k} N/m); \
                 \"first_loaded\" reads q_s, q_r without it"
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> EnteringPair {
        // L_s = 0.5 ψ on [0, 1], k_m constant.
        let ph: Vec<f64> = (0..=10).map(|i| i as f64 / 10.0).collect();
        let sh: Vec<f64> = ph.iter().map(|&p| 0.5 * p).collect();
        EnteringPair::new(&ph, &sh, &[2e9; 11]).unwrap()
    }

    #[test]
    fn trapezoid_is_exact_for_a_linear_share_including_interpolated_ends() {
        let e = ramp();
        let (l, k) = e.window_means(0.13, 0.51);
        // Mean of 0.5 ψ over [0.13, 0.64] = 0.25 (0.13 + 0.64); rounding only.
        assert!((l - 0.25 * 0.77).abs() < 1e-14, "{l}");
        assert!((k - 2e9).abs() < 1e-3);
    }

    #[test]
    fn fixed_point_satisfies_its_equation_and_caps_at_one_cycle() {
        let e = ramp();
        // t_c/T_m = c √(q_s) with q_s = 1/(L̄ k): the solution w satisfies w = c √q_s(w).
        let c = 0.5 / (1.0 / (0.5 * 0.25 * 2e9_f64)).sqrt(); // w = 0.5 exactly
        let win = e.impact_window(|qs, _| Ok(c * qs.sqrt())).unwrap();
        assert!((win.width - 0.5).abs() < 1e-9, "{win:?}");
        assert!(!win.capped && win.iterations > 0);
        let big = e.impact_window(|qs, _| Ok(1e3 * c * qs.sqrt())).unwrap();
        assert!(big.capped && big.width == 1.0 && big.iterations == 0);
        assert!((big.mean_share - 0.25).abs() < 1e-14);
    }

    #[test]
    fn onset_skips_unloaded_positions_and_errors_without_load() {
        let e =
            EnteringPair::new(&[-0.1, 0.0, 0.1, 0.2], &[0.1, 0.0, 0.0, 0.2], &[1.0; 4]).unwrap();
        assert_eq!(e.onset().unwrap(), 0.1);
        let z = EnteringPair::new(&[0.0, 0.5], &[0.0, 0.0], &[1.0; 2]).unwrap();
        assert!(z.onset().is_err());
    }
}
