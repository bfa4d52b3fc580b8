//! The lumped `modal` analysis of a case: the model linearised at the mean mesh
//! stiffness ([`crate::modal`]: K φ = ω² M φ), the damped state-matrix modes of the
//! 12-DOF model, and the crossings of the first three mesh harmonics with every
//! mode (Campbell: speed ratio f_mode / (h f_m)).
//!
//! [`LumpedModalOutcome`] holds the summary (its serialisation is `modal --json`)
//! and what the text needs.

use crate::modal;
use crate::params::{self, Upstream};
use crate::settings::{DynamicsSettings, ImpactSource, ModelKind, ModelSource};
use herringbone_core::Result;
use herringbone_geometry::GearPair;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The `modal --json` object of a lumped case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct LumpedModalSummary {
    /// `"12dof"`, `"6dof"` or `"torsional"`.
    pub model: String,
    /// Undamped natural frequencies, ascending (Hz).
    pub natural_frequencies_hz: Vec<f64>,
    /// The modes, ascending.
    pub modes: Vec<LumpedMode>,
    /// f_m at the case speed (Hz).
    pub mesh_frequency_hz: f64,
    /// Crossings of h f_m (h = 1, 2, 3) with every non-rigid mode.
    pub campbell: Vec<CampbellCrossing>,
    /// The damped state matrix's roots (12-DOF).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damped_modes: Option<Vec<DampedModeSummary>>,
}

/// One undamped mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct LumpedMode {
    pub frequency_hz: f64,
    /// `"lateral"`, `"axial"` or `"torsional"`: where most kinetic energy is.
    pub kind: String,
    /// Mass-normalised shape per DOF name, largest component +1.
    pub shape: BTreeMap<String, f64>,
    pub energy_fractions: EnergyFractions,
}

/// Kinetic-energy fractions of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct EnergyFractions {
    pub lateral: f64,
    pub axial: f64,
    pub torsional: f64,
}

/// A Campbell-table row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CampbellCrossing {
    /// Mode index (0-based).
    pub mode: usize,
    pub harmonic: u32,
    pub frequency_hz: f64,
    /// Multiple of the case's speed at which h f_m = f_mode.
    pub speed_ratio: f64,
    /// The pinion speed of the crossing (rpm), when the case has a gear pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pinion_speed_rpm: Option<f64>,
}

/// A damped mode: |λ|/2π, Im λ/2π and −Re λ/|λ|.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct DampedModeSummary {
    pub frequency_hz: f64,
    pub damped_frequency_hz: f64,
    pub damping_ratio: f64,
}

/// The lumped modal analysis of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LumpedModalOutcome {
    /// The `modal --json` object.
    pub summary: LumpedModalSummary,
    /// The case's source name.
    pub source: String,
    /// k̄: the mean mesh stiffness of one half the model is linearised at (N/m).
    pub mean_mesh_stiffness_n_per_m: f64,
    /// Where the inputs came from.
    pub notes: Vec<String>,
    /// Warnings (the pair's).
    pub warnings: Vec<String>,
}

/// Modes of the case's lumped model. `pair` is ignored with `[lumped]`; with
/// `[mesh] stiffness = "ltca"` `up.cycle` gives the stiffness. The impact does not
/// enter the linearised model, so `up.impact` is not needed.
///
/// ```
/// use herringbone_dynamics::{lumped_modal, settings::DynamicsSettings, params::Upstream};
/// let text = include_str!("../../../examples/bench_12dof_lumped.toml");
/// let s = DynamicsSettings::from_case(text, "bench.toml").unwrap();
/// let out = lumped_modal::lumped_modal(None, &Upstream::default(), &s).unwrap();
/// assert_eq!(out.summary.natural_frequencies_hz.len(), 12);
/// ```
pub fn lumped_modal(
    pair: Option<&GearPair>,
    up: &Upstream,
    s: &DynamicsSettings,
) -> Result<LumpedModalOutcome> {
    if s.kind == ModelKind::Multibody {
        return Err(crate::simulate::multibody_error("modal analysis"));
    }
    let pair = if s.is_lumped() { None } else { pair };
    // The modes do not depend on the impact: without the impact stage's result,
    // linearise the model with no pulse.
    let no_impact;
    let s = match &s.model {
        ModelSource::Geometry(g) if g.impact == ImpactSource::Stage && up.impact.is_none() => {
            let mut t = s.clone();
            if let ModelSource::Geometry(g) = &mut t.model {
                g.impact = ImpactSource::Given(crate::excitation::MeshInPulse::None);
            }
            no_impact = t;
            &no_impact
        }
        _ => s,
    };
    let (p, notes) = params::params12(pair, up, s)?;
    let lin = match s.kind {
        ModelKind::SixDof => modal::linearize6(&p),
        ModelKind::Torsional => modal::linearize_torsional(&p),
        _ => modal::linearize12(&p),
    };
    let modes = modal::modes(&lin)?;
    // The damped state matrix's roots (12-DOF: the bench README lists |λ|/2π of
    // these; the damping couples close modes and moves them apart).
    let damped = match s.kind {
        ModelKind::TwelveDof => Some(modal::damped_modes(&lin, &modal::damping12(&p))?),
        _ => None,
    };
    let f_m = 1.0 / p.mesh_period_s;
    let rpm = pair.map(|g| g.operating.pinion_speed * 60.0 / (2.0 * std::f64::consts::PI));
    let summary = LumpedModalSummary {
        model: s.kind.name().to_string(),
        natural_frequencies_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        modes: modes
            .iter()
            .map(|m| LumpedMode {
                frequency_hz: m.frequency_hz,
                kind: m.kind.name().to_string(),
                shape: lin
                    .names
                    .iter()
                    .zip(&m.shape)
                    .map(|(n, v)| ((*n).to_string(), *v))
                    .collect(),
                energy_fractions: EnergyFractions {
                    lateral: m.energy_fractions[0],
                    axial: m.energy_fractions[1],
                    torsional: m.energy_fractions[2],
                },
            })
            .collect(),
        mesh_frequency_hz: f_m,
        campbell: modal::campbell(&modes, f_m, 3)
            .into_iter()
            .map(|c| CampbellCrossing {
                mode: c.mode,
                harmonic: c.harmonic,
                frequency_hz: c.frequency_hz,
                speed_ratio: c.speed_ratio,
                pinion_speed_rpm: rpm.map(|n| n * c.speed_ratio),
            })
            .collect(),
        damped_modes: damped.map(|d| {
            d.iter()
                .map(|m| DampedModeSummary {
                    frequency_hz: m.frequency_hz,
                    damped_frequency_hz: m.damped_frequency_hz,
                    damping_ratio: m.damping_ratio,
                })
                .collect()
        }),
    };
    Ok(LumpedModalOutcome {
        summary,
        source: s.source.clone(),
        mean_mesh_stiffness_n_per_m: p.k_mean(),
        notes,
        warnings: pair.map(|p| p.warnings.clone()).unwrap_or_default(),
    })
}
