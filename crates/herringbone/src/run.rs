//! [`run`]: one entry point for every analysis.
//!
//! `run(&Inputs, &Analysis) -> Outcome` owns the dispatch the CLI and the Python
//! package share: which model a `simulate` runs (lumped or multibody), which
//! structure a `modal` analyses, and the order of the stages. Each stage runs once
//! per case: the LTCA's [`herringbone_contact::MeshCycle`] is computed once and handed
//! to the impact stage and the dynamics ([`crate::stages`]).
//!
//! Every [`Outcome`] derives `Serialize`/`Deserialize`; its JSON is what the CLI
//! prints for `--json` and writes as `summary.json`, with
//! [`SCHEMA_VERSION`]; `herringbone-report` renders its text, CSV and SVG.

use crate::inputs::Inputs;
use herringbone_core::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Version of the JSON layout of every outcome (`schema_version` in each JSON
/// object). Raised when a key is renamed or removed; adding keys keeps it.
pub const SCHEMA_VERSION: u32 = 1;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub enum Analysis {
    /// Geometry, contact ratios, backlash, nominal forces.
    Geometry,
    /// TCA/LTCA over one mesh cycle, beside ISO 6336-1.
    Stiffness,
    /// Mesh-in (corner-contact) impact; with `impact.study_coefficients`, paper 000's
    /// contact-ratio study.
    Impact,
    /// Dynamic response: the lumped models, or the multibody start-up with
    /// `model.kind = "multibody"`.
    Simulate,
    /// Natural frequencies and modes: lumped model, or shafts/housing when the case
    /// has `[[shaft]]`/`[housing]`.
    Modal,
    /// Forced response of the housing or a shaft by modal superposition.
    Response {
        /// Bearing forces from a CSV instead of a simulation.
        forces: Option<PathBuf>,
    },
    /// A study over case keys.
    Sweep(crate::sweep::SweepSpec),
}

/// The result of one analysis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "analysis", content = "outcome", rename_all = "snake_case")]
pub enum Outcome {
    // ---- variants: geometry, stiffness, impact (stage helper A) ----
    // ---- variants: lumped simulate, lumped modal (helper B) ----
    // ---- variants: multibody start-up, sweep (helper C) ----
    // ---- variants: structure modal, response (helper D) ----
    /// Shaft and housing modes (`modal` on a case with `[[shaft]]`/`[housing]`).
    StructureModal(herringbone_structure::StructureModalOutcome),
    /// Forced response of the housing or a shaft.
    Response(herringbone_structure::ResponseOutcome),
}

/// Progress of a long run: `(what, done, total)`.
pub type Progress<'a> = &'a mut dyn FnMut(&str, f64, f64);

/// Run `analysis` on `inputs`.
pub fn run(inputs: &Inputs, analysis: &Analysis) -> Result<Outcome> {
    run_with(inputs, analysis, &mut |_, _, _| {})
}

/// [`run`] with a progress callback (multibody integration, sweep points).
pub fn run_with(inputs: &Inputs, analysis: &Analysis, progress: Progress) -> Result<Outcome> {
    let _ = (inputs, progress);
    match analysis {
        // ---- arms: each helper replaces its own ----
        // helper D: structure modal (before the lumped `Analysis::Modal` arm), response
        Analysis::Modal if inputs.structure.has_structure() => structure_modal(inputs),
        Analysis::Response { forces } => response(inputs, forces.as_deref()),
        other => Err(Error::input(
            "<command>",
            format!("{other:?}"),
            "not available in this build",
        )),
    }
}

/// `modal` on a case with `[[shaft]]` or `[housing]`: FE modes of the shafts and
/// the housing.
fn structure_modal(inputs: &Inputs) -> Result<Outcome> {
    herringbone_structure::study::modal(&inputs.structure).map(Outcome::StructureModal)
}

/// `response`: the housing's (or a shaft's) forced response; `forces` replaces
/// `response.forces_csv`.
fn response(inputs: &Inputs, forces: Option<&Path>) -> Result<Outcome> {
    herringbone_structure::study::response(&inputs.structure, forces).map(Outcome::Response)
}

/// The JSON value of a summary.
fn summary_json<T: Serialize>(summary: &T) -> Result<serde_json::Value> {
    serde_json::to_value(summary).map_err(|e| Error::io("<summary>", e))
}

impl Outcome {
    /// The JSON object of this outcome (what `--json` prints), with `schema_version`.
    #[allow(unreachable_code, unused_variables)] // until the variants land
    pub fn to_json(&self) -> Result<serde_json::Value> {
        let v: Result<serde_json::Value> = match self {
            Outcome::StructureModal(o) => summary_json(&o.summary),
            Outcome::Response(o) => summary_json(&o.summary),
        };
        let mut v = v?;
        if let serde_json::Value::Object(m) = &mut v {
            m.insert("schema_version".into(), SCHEMA_VERSION.into());
        }
        herringbone_report::check_finite_json(&v, "")?;
        Ok(v)
    }

    /// The human-readable summary.
    pub fn text(&self) -> String {
        match self {
            Outcome::StructureModal(o) => herringbone_report::structure_modal::text(o),
            Outcome::Response(o) => herringbone_report::response::text(o),
        }
    }

    /// Write every file of this outcome (CSV, SVG, `summary.json`) into `dir`.
    pub fn write(&self, dir: &Path) -> Result<()> {
        match self {
            Outcome::StructureModal(o) => herringbone_report::structure_modal::write(dir, o),
            Outcome::Response(o) => herringbone_report::response::write(dir, o),
        }
    }

    /// Warnings for stderr.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            Outcome::StructureModal(_) | Outcome::Response(_) => Vec::new(),
        }
    }
}
