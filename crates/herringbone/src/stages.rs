//! The stages shared by several analyses, each run once per case: the LTCA's mesh
//! cycle and the mesh-in impact from it.

use crate::inputs::Inputs;
use herringbone_contact::{MeshCycle, MeshPeriod};
use herringbone_core::Result;
use herringbone_impact::ImpactAnalysis;

/// The LTCA over one mesh cycle of the case's pair with its `[stiffness]` settings.
pub fn mesh_cycle(inputs: &Inputs) -> Result<MeshCycle> {
    herringbone_contact::mesh_cycle(inputs.pair()?, &inputs.stiffness)
}

/// The LTCA over the `[deviations]` window: the ideal mesh cycle (the same
/// numbers as [`mesh_cycle`]) and the tables with every tooth pair's own
/// deviations. `None` without the section or when every deviation is exactly
/// zero (then every analysis is today's ideal run, bit for bit).
pub fn mesh_period(inputs: &Inputs) -> Result<Option<(MeshCycle, MeshPeriod)>> {
    let Some(d) = &inputs.deviations else {
        return Ok(None);
    };
    if d.deviations.is_zero() {
        return Ok(None);
    }
    let (cycle, model) = herringbone_contact::PeriodModel::new(inputs.pair()?, &inputs.stiffness)?;
    let period = model.evaluate(&d.deviations, d.cycles)?;
    Ok(Some((cycle, period)))
}

/// True if the case has non-zero deviations (the LTCA then runs over their window).
pub fn has_deviations(inputs: &Inputs) -> bool {
    inputs
        .deviations
        .as_ref()
        .is_some_and(|d| !d.deviations.is_zero())
}

/// The mesh-in impact of both halves from the LTCA's `cycle` (`None` only when
/// `[impact]` gives the deflection and both compliances).
pub fn impact(inputs: &Inputs, cycle: Option<&MeshCycle>) -> Result<ImpactAnalysis> {
    herringbone_impact::analyse_cycle(inputs.pair()?, cycle, &inputs.stiffness, &inputs.impact)
}

/// True if the impact stage needs the LTCA.
pub fn impact_needs_cycle(inputs: &Inputs) -> bool {
    herringbone_impact::needs_cycle(&inputs.impact)
}

/// With `[deviations]` and the impact stage's pulse, the lumped `simulate` scales
/// each cycle's mesh-in pulse by its pair's impact force
/// (herringbone_dynamics::cycle_pulse): the assumption it makes, for
/// `Outcome::assumptions`. `None` otherwise.
pub fn deviation_impact_assumption(
    inputs: &Inputs,
    analysis: &crate::Analysis,
) -> Option<herringbone_core::Assumption> {
    let simulate = matches!(analysis, crate::Analysis::Simulate) && inputs.multibody.is_none();
    if !(simulate && has_deviations(inputs) && inputs.dynamics.needs_impact()) {
        return None;
    }
    Some(herringbone_core::Assumption::new(
        "deviations.mesh_in_impact",
        format!(
            "per tooth pair: the impact stage's peak F_s and width t_p at each cycle's delta_in(c), on {} interpolated deflections, with the ideal cycle's q_s, q_r; no impact for a pair entering late (delta_in(c) <= 0)",
            herringbone_dynamics::cycle_pulse::GRID
        ),
        "each cycle's incoming pair closes its own mesh-in gap (the window LTCA's mesh-in \
         deflection: the approach of the loaded pairs less its own gap); the compliances \
         of the ideal cycle are kept; a pair standing in by more than that approach first \
         touches inside the path of contact, on its involute, with no impact velocity, and \
         its load take-up is in the window tables; every pulse starts at its cycle's \
         mesh-in phase",
    ))
}

/// With `[deviations]`, the multibody start-up's contact takes each tooth's
/// deviations as normal offsets of its flanks, slice by slice
/// (herringbone-multibody `flank`): said, with how.
pub fn multibody_deviation_assumption(
    inputs: &Inputs,
    analysis: &crate::Analysis,
) -> Option<herringbone_core::Assumption> {
    if !(matches!(analysis, crate::Analysis::Simulate)
        && inputs.multibody.is_some()
        && has_deviations(inputs))
    {
        return None;
    }
    Some(herringbone_core::Assumption::new(
        "deviations.multibody",
        "each tooth's pitch, profile, helix and runout deviations in the contact",
        "every slice of every tooth pair gets the two drive flanks' material offset \
         (cos alpha_t x flank position, f_Halpha (x - 1/2), f_falpha (1/3 - (2x - 1)^2), \
         f_Hbeta (1/2 - z/b), runout projected on the line of action; the LTCA window's \
         convention) subtracted from its gap, penetration cos beta_b times it; teeth \
         numbered in the order they enter, tooth 0 with tooth 0 at t = 0; back flanks \
         take the runout only (the data are per working flank); force direction and \
         lever arms of the ideal flank; the gear starts at the ideal teeth's tooth phase \
         (multibody.initial_backlash_fraction of the ideal backlash), so the first pairs' \
         drive gap at t = 0 is that less their material (series drive_gap_um at t = 0)",
    ))
}

/// Said, not silent: the analyses that do not take the `[deviations]` (every one
/// but the lumped models' `simulate` and the studies made of it) get an
/// assumption, printed as a note, that they ran the ideal mesh. `None` without
/// non-zero deviations or when `analysis` uses them.
pub fn deviations_ignored(
    inputs: &Inputs,
    analysis: &crate::Analysis,
) -> Option<herringbone_core::Assumption> {
    use crate::Analysis as A;
    if !has_deviations(inputs) {
        return None;
    }
    let (what, why) = match analysis {
        // The lumped models take the window tables, the multibody start-up each
        // tooth's deviations on its flanks (`multibody_deviation_assumption`).
        A::Simulate | A::Sweep(_) => return None,
        A::Modal => (
            "modal",
            "the linearised model uses the ideal cycle's mean mesh stiffness (the \
             deviations change the mean by the window's mean only, and modes do not \
             see the excitation)",
        ),
        A::Stress { .. } => (
            "stress",
            "the tooth contact and root stress, and a dynamic history this analysis \
             simulates itself, use the ideal mesh cycle",
        ),
        A::Impact => (
            "impact",
            "the mesh-in impact of the ideal cycle (the deviations change each \
             cycle's mesh-in deflection, MeshPeriod::halves[h].mesh_in_deflection, \
             which this analysis does not use)",
        ),
        A::Stiffness => ("stiffness", "the LTCA of one ideal mesh cycle"),
        _ => (
            "this analysis",
            "it does not use the tooth mesh's excitation",
        ),
    };
    Some(herringbone_core::Assumption::new(
        "deviations",
        format!("ignored by {what}"),
        why,
    ))
}
