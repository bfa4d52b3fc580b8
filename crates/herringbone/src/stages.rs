//! The stages shared by several analyses, each run once per case: the LTCA's mesh
//! cycle and the mesh-in impact from it.

use crate::inputs::Inputs;
use herringbone_contact::MeshCycle;
use herringbone_core::Result;
use herringbone_impact::ImpactAnalysis;

/// The LTCA over one mesh cycle of the case's pair with its `[stiffness]` settings.
pub fn mesh_cycle(inputs: &Inputs) -> Result<MeshCycle> {
    herringbone_contact::mesh_cycle(inputs.pair()?, &inputs.stiffness)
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
