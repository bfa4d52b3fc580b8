//! [`StiffnessOutcome`]: the result of the `stiffness` analysis — the
//! `stiffness --json` summary (LTCA of both halves beside ISO 6336-1) and the whole
//! [`MeshCycle`] for the tables and plots.
//!
//! Derived quantities are computed here, once:
//! * per-width stiffness in ISO's terms, transverse plane, N/(mm μm):
//!   c = k_n cos² β_b / b (k_n the LTCA's normal mesh stiffness of one half, b its
//!   face width);
//! * the loaded TE's peak-to-peak max δ − min δ and its mean over the cycle;
//! * the herringbone table's extremes.

use crate::iso6336::{self, IsoStiffness};
use crate::ltca::{HalfCycle, MeshCycle};
use crate::settings::StiffnessSettings;
use herringbone_core::Result;
use herringbone_geometry::GearPair;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The `stiffness --json` object. Mesh stiffness in the normal direction of one half
/// unless the key says `herringbone`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StiffnessSummary {
    /// Left half: mean k over the cycle (N/m).
    pub mean_mesh_stiffness_n_per_m: f64,
    /// Left half: min k (N/m).
    pub min_mesh_stiffness_n_per_m: f64,
    /// Left half: max k (N/m).
    pub max_mesh_stiffness_n_per_m: f64,
    /// Left half: 100 (max − min) / mean (%).
    pub fluctuation_percent: f64,
    /// Mean of k_left + k_right (N/m).
    pub herringbone_mean_mesh_stiffness_n_per_m: f64,
    /// Left half, per width, transverse: k cos² β_b / b (N/(mm μm)).
    pub mesh_stiffness_per_width_n_per_mm_um: f64,
    /// ε_γ of the unloaded half.
    pub unloaded_contact_ratio: f64,
    /// ε_γ under load (extent of the loaded contact).
    pub loaded_contact_ratio: f64,
    /// Left half: max − min loaded TE (μm).
    pub peak_to_peak_lte_um: f64,
    /// Min of k_left + k_right (N/m).
    pub herringbone_min_mesh_stiffness_n_per_m: f64,
    /// Max of k_left + k_right (N/m).
    pub herringbone_max_mesh_stiffness_n_per_m: f64,
    /// T₂ used (N m).
    pub load_torque_nm: f64,
    /// F_n / 2 (N).
    pub normal_load_per_half_n: f64,
    /// Slices per face width of one half.
    pub slices: usize,
    /// Mesh positions per cycle.
    pub number_of_positions: usize,
    /// ISO 6336-1 Method B, one half.
    pub iso6336: Iso6336Summary,
    /// The tables over the cycle.
    pub positions: StiffnessTables,
    /// Left half.
    pub left: HalfStiffnessSummary,
    /// Right half.
    pub right: HalfStiffnessSummary,
    /// The left half's mesh-in state (impact model input).
    pub mesh_in: MeshInSummary,
}

/// ISO 6336-1 Method B stiffness of one half (N/(mm μm)) and its factors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Iso6336Summary {
    /// c′.
    pub c_prime_n_per_mm_um: f64,
    /// c_γα.
    pub c_gamma_alpha_n_per_mm_um: f64,
    /// c_γβ.
    pub c_gamma_beta_n_per_mm_um: f64,
    /// c′_th.
    pub c_prime_theoretical_n_per_mm_um: f64,
    /// C_M.
    pub c_m: f64,
    /// C_R.
    pub c_r: f64,
    /// C_B.
    pub c_b: f64,
}

/// Tables over the mesh cycle (left half unless named).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct StiffnessTables {
    /// Mesh phase, fraction of p_bt.
    pub phase: Vec<f64>,
    /// k of the left half (N/m).
    pub mesh_stiffness_n_per_m: Vec<f64>,
    /// Loaded TE of the left half (μm).
    pub lte_um: Vec<f64>,
    /// k of the right half (N/m).
    pub right_mesh_stiffness_n_per_m: Vec<f64>,
    /// k_left + k_right (N/m).
    pub herringbone_mesh_stiffness_n_per_m: Vec<f64>,
}

/// One half's LTCA over the cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct HalfStiffnessSummary {
    /// Mean k (N/m).
    pub mean_mesh_stiffness_n_per_m: f64,
    /// Min k (N/m).
    pub min_mesh_stiffness_n_per_m: f64,
    /// Max k (N/m).
    pub max_mesh_stiffness_n_per_m: f64,
    /// 100 (max − min) / mean (%).
    pub fluctuation_percent: f64,
    /// Loaded contact ratio.
    pub loaded_contact_ratio: f64,
    /// max − min loaded TE (μm).
    pub peak_to_peak_lte_um: f64,
    /// Normal load carried (N).
    pub normal_load_n: f64,
    /// Peak Hertzian pressure over the cycle (MPa).
    pub max_hertz_pressure_mpa: f64,
}

/// The mesh-in state of the left half (paper 000's q_s, q_r).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct MeshInSummary {
    /// Phase where it was taken (fraction of p_bt).
    pub phase: f64,
    /// Loaded TE there (μm).
    pub loaded_te_um: f64,
    /// Elastic normal approach δ_n (μm).
    pub elastic_approach_um: f64,
    /// Load sharing ratio of the entering pair.
    pub load_sharing_ratio: f64,
    /// q_s (m/N).
    pub compliance_impacting_pair_m_per_n: f64,
    /// q_r (m/N).
    pub compliance_other_pairs_m_per_n: f64,
    /// k there (N/m).
    pub mesh_stiffness_n_per_m: f64,
}

/// The result of the `stiffness` analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StiffnessOutcome {
    /// What `stiffness --json` prints.
    pub summary: StiffnessSummary,
    /// Mean loaded TE of the left half over the cycle (μm), for the text.
    pub mean_lte_um: f64,
    /// Face width of one half (m): the contact pattern's z range.
    pub face_width: f64,
    /// The LTCA of both halves over one mesh cycle.
    pub cycle: MeshCycle,
}

/// max − min of `v` (0 for an empty slice).
pub fn peak_to_peak(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    hi - lo
}

/// Normal mesh stiffness `k` (N/m) of one half as ISO's per-width transverse
/// stiffness, N/(mm μm): k cos² β_b / b.
pub fn per_width(pair: &GearPair, k: f64) -> f64 {
    let cb = pair.base_helix_angle.cos();
    k * cb * cb / (pair.face_width * 1e3) / 1e6
}

fn half_summary(h: &HalfCycle) -> HalfStiffnessSummary {
    HalfStiffnessSummary {
        mean_mesh_stiffness_n_per_m: h.mean_stiffness,
        min_mesh_stiffness_n_per_m: h.min_stiffness,
        max_mesh_stiffness_n_per_m: h.max_stiffness,
        fluctuation_percent: h.fluctuation_percent,
        loaded_contact_ratio: h.loaded_contact_ratio,
        peak_to_peak_lte_um: peak_to_peak(&h.loaded_te) * 1e6,
        normal_load_n: h.normal_load,
        max_hertz_pressure_mpa: h.max_pressure.iter().cloned().fold(0.0, f64::max) * 1e-6,
    }
}

fn iso_summary(iso: &IsoStiffness) -> Iso6336Summary {
    Iso6336Summary {
        c_prime_n_per_mm_um: iso.c_prime,
        c_gamma_alpha_n_per_mm_um: iso.c_gamma_alpha,
        c_gamma_beta_n_per_mm_um: iso.c_gamma_beta,
        c_prime_theoretical_n_per_mm_um: iso.c_prime_theoretical,
        c_m: iso.c_m,
        c_r: iso.c_r,
        c_b: iso.c_b,
    }
}

impl StiffnessOutcome {
    /// The stiffness analysis of `pair` from its LTCA `cycle` (computed with
    /// `settings`), with ISO 6336-1 at the cycle's load torque.
    pub fn new(
        pair: &GearPair,
        settings: &StiffnessSettings,
        cycle: MeshCycle,
    ) -> Result<StiffnessOutcome> {
        let iso = iso6336::stiffness(pair, settings, cycle.load_torque);
        let c = &cycle;
        let h = &c.halves[0];
        let mi = &c.mesh_in[0];
        let summary = StiffnessSummary {
            mean_mesh_stiffness_n_per_m: h.mean_stiffness,
            min_mesh_stiffness_n_per_m: h.min_stiffness,
            max_mesh_stiffness_n_per_m: h.max_stiffness,
            fluctuation_percent: h.fluctuation_percent,
            herringbone_mean_mesh_stiffness_n_per_m: c.herringbone_mean_stiffness,
            mesh_stiffness_per_width_n_per_mm_um: per_width(pair, h.mean_stiffness),
            unloaded_contact_ratio: h.unloaded_contact_ratio,
            loaded_contact_ratio: h.loaded_contact_ratio,
            peak_to_peak_lte_um: peak_to_peak(&h.loaded_te) * 1e6,
            herringbone_min_mesh_stiffness_n_per_m: c
                .herringbone_stiffness
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min),
            herringbone_max_mesh_stiffness_n_per_m: c
                .herringbone_stiffness
                .iter()
                .cloned()
                .fold(f64::NEG_INFINITY, f64::max),
            load_torque_nm: c.load_torque,
            normal_load_per_half_n: c.normal_load_per_half,
            slices: c.slices,
            number_of_positions: c.positions,
            iso6336: iso_summary(&iso),
            positions: StiffnessTables {
                phase: c.phase.clone(),
                mesh_stiffness_n_per_m: h.stiffness.clone(),
                lte_um: h.loaded_te.iter().map(|v| v * 1e6).collect(),
                right_mesh_stiffness_n_per_m: c.halves[1].stiffness.clone(),
                herringbone_mesh_stiffness_n_per_m: c.herringbone_stiffness.clone(),
            },
            left: half_summary(&c.halves[0]),
            right: half_summary(&c.halves[1]),
            mesh_in: MeshInSummary {
                phase: mi.phase,
                loaded_te_um: mi.loaded_te * 1e6,
                elastic_approach_um: mi.elastic_approach * 1e6,
                load_sharing_ratio: mi.load_sharing_ratio,
                compliance_impacting_pair_m_per_n: mi.compliance_single_pair,
                compliance_other_pairs_m_per_n: mi.compliance_other_pairs,
                mesh_stiffness_n_per_m: mi.mesh_stiffness,
            },
        };
        let mean_lte_um = h.loaded_te.iter().sum::<f64>() / h.loaded_te.len() as f64 * 1e6;
        Ok(StiffnessOutcome {
            summary,
            mean_lte_um,
            face_width: pair.face_width,
            cycle,
        })
    }
}
