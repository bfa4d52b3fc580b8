//! Lumped-parameter dynamics of herringbone gear pairs: the torsional model, paper
//! 001's 6-DOF bending–torsion model and paper 000's 12-DOF bending–torsion–axial
//! model with backlash, time-varying mesh stiffness and mesh-in impact.
//!
//! The stage's flow:
//!
//! ```text
//! case sections ──settings::DynamicsSettings::from_doc──▶ DynamicsSettings (validated, SI)
//! (&GearPair, Upstream { MeshCycle?, ImpactAnalysis?, stagger }, &DynamicsSettings)
//!     ──params::params12──▶ Params12 ──Model12 / Model6 / ModelTorsional──▶ sim::run_record
//!     ──▶ simulate::SimulateOutcome (summary = `simulate --json`, record, spectra)
//!     ──modal──▶ lumped_modal::LumpedModalOutcome (summary = `modal --json`)
//! ```
//!
//! Models implement [`sim::GearModel`] (an [`herringbone_ode::OdeSystem`] with
//! outputs); [`sim::run_rms`] / [`sim::run_record`] integrate them from the static
//! equilibrium and sample the kept cycles. Stiffness and impact tables come in as
//! plain data ([`excitation`]); [`params::External`] turns the LTCA's mesh cycle
//! and the impact stage's pulses into them.

// `!(x > 0.0)` is deliberate: it also rejects NaN. Stage and matrix loops index
// several arrays in lockstep as the equations read.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![allow(clippy::manual_is_multiple_of, clippy::collapsible_if)]

pub mod batch;
pub mod bearing;
pub mod cycle_pulse;
pub mod excitation;
mod half_sine;
pub mod long;
pub mod lumped_modal;
pub mod modal;
pub mod nondim;
pub mod params;
pub mod progress;
pub mod settings;
pub mod sim;
pub mod simulate;
pub mod six;
pub mod twelve;

pub use lumped_modal::{lumped_modal, LumpedModalOutcome, LumpedModalSummary};
pub use params::Upstream;
pub use settings::DynamicsSettings;
pub use simulate::{simulate, SimulateOutcome, SimulateSummary};

/// Top-level case-file sections this stage reads.
pub const SECTIONS: &[&str] = &["model", "lumped", "run", "bearings", "damping", "mesh"];
