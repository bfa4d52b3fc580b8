//! Lumped-parameter dynamics of herringbone gear pairs: the torsional model, paper
//! 001's 6-DOF bending–torsion model and paper 000's 12-DOF bending–torsion–axial
//! model with backlash, time-varying mesh stiffness and mesh-in impact.
//!
//! Models implement [`sim::GearModel`] (an [`herringbone_ode::OdeSystem`] with
//! outputs); [`sim::run_rms`] / [`sim::run_record`] integrate them from the static
//! equilibrium and sample the kept cycles. Stiffness and impact tables come in as
//! plain data ([`excitation`]); the CLI wires the LTCA and impact stages into them.

// `!(x > 0.0)` is deliberate: it also rejects NaN. Stage and matrix loops index
// several arrays in lockstep as the equations read.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]
#![allow(clippy::manual_is_multiple_of, clippy::collapsible_if)]

pub mod case;
pub mod excitation;
pub mod modal;
pub mod nondim;
pub mod sim;
pub mod six;
pub mod twelve;

/// Top-level case-file sections this stage reads.
pub const SECTIONS: &[&str] = &["model", "lumped", "run", "bearings", "damping", "mesh"];
