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
    /// `geometry`.
    Geometry(Box<herringbone_geometry::GeometryOutcome>),
    /// `stiffness`.
    Stiffness(Box<herringbone_contact::StiffnessOutcome>),
    /// `impact`.
    Impact(Box<herringbone_impact::ImpactOutcome>),
    /// `simulate` of a lumped model (12-DOF, 6-DOF, torsional).
    Simulate(Box<herringbone_dynamics::SimulateOutcome>),
    /// `modal` of a lumped model.
    LumpedModal(Box<herringbone_dynamics::LumpedModalOutcome>),
    /// `simulate` with `model.kind = "multibody"`: the start-up with tooth contact.
    Startup(Box<herringbone_multibody::StartupOutcome>),
    /// `sweep`: a study over case keys.
    Sweep(Box<crate::sweep::SweepOutcome>),
    /// Shaft and housing modes (`modal` on a case with `[[shaft]]`/`[housing]`).
    StructureModal(Box<herringbone_structure::StructureModalOutcome>),
    /// Forced response of the housing or a shaft.
    Response(Box<herringbone_structure::ResponseOutcome>),
}

/// Progress of a long run: `(what, done, total)`.
pub type Progress<'a> = &'a mut dyn FnMut(&str, f64, f64);

/// Run `analysis` on `inputs`.
///
/// ```
/// use herringbone::{run, Analysis, Case, Inputs, Outcome};
/// let inputs = Inputs::from_case(&Case::builtin())?;
/// let outcome = run(&inputs, &Analysis::Geometry)?;
/// let Outcome::Geometry(g) = &outcome else {
///     unreachable!("a geometry analysis gives a geometry outcome")
/// };
/// assert!(g.summary.total_contact_ratio > 1.0);
/// let json = outcome.to_json()?;
/// assert_eq!(json["schema_version"], herringbone::SCHEMA_VERSION);
/// assert_eq!(json["pinion"]["tip_diameter_mm"], g.summary.pinion.tip_diameter_mm);
/// # Ok::<(), herringbone::Error>(())
/// ```
pub fn run(inputs: &Inputs, analysis: &Analysis) -> Result<Outcome> {
    run_with(inputs, analysis, &mut |_, _, _| {})
}

/// [`run`] with a progress callback (multibody integration, sweep points).
pub fn run_with(inputs: &Inputs, analysis: &Analysis, progress: Progress) -> Result<Outcome> {
    match analysis {
        Analysis::Geometry => Ok(Outcome::Geometry(Box::new(
            herringbone_geometry::GeometryOutcome::new(inputs.pair()?),
        ))),
        Analysis::Stiffness => {
            let cycle = crate::stages::mesh_cycle(inputs)?;
            Ok(Outcome::Stiffness(Box::new(
                herringbone_contact::StiffnessOutcome::new(
                    inputs.pair()?,
                    &inputs.stiffness,
                    cycle,
                )?,
            )))
        }
        Analysis::Impact => {
            // The LTCA once (unless [impact] gives the whole mesh-in state); the study
            // re-runs it per modified pair.
            let cycle = if crate::stages::impact_needs_cycle(inputs) {
                Some(crate::stages::mesh_cycle(inputs)?)
            } else {
                None
            };
            let a = crate::stages::impact(inputs, cycle.as_ref())?;
            Ok(Outcome::Impact(Box::new(
                herringbone_impact::ImpactOutcome::new(
                    inputs.pair()?,
                    a,
                    &inputs.stiffness,
                    &inputs.impact,
                )?,
            )))
        }
        Analysis::Simulate => match &inputs.multibody {
            Some(cfg) => {
                let o = herringbone_multibody::simulate(inputs.pair()?, cfg, |t, end| {
                    progress("multibody", t, end)
                })?;
                Ok(Outcome::Startup(Box::new(o)))
            }
            None => {
                crate::pipeline::simulate_inputs(inputs).map(|o| Outcome::Simulate(Box::new(o)))
            }
        },
        Analysis::Modal if inputs.structure.has_structure() => {
            herringbone_structure::study::modal(&inputs.structure)
                .map(|o| Outcome::StructureModal(Box::new(o)))
        }
        Analysis::Modal => {
            crate::pipeline::lumped_modal_inputs(inputs).map(|o| Outcome::LumpedModal(Box::new(o)))
        }
        Analysis::Response { forces } => {
            herringbone_structure::study::response(&inputs.structure, forces.as_deref())
                .map(|o| Outcome::Response(Box::new(o)))
        }
        Analysis::Sweep(spec) => Ok(Outcome::Sweep(Box::new(crate::sweep::run(inputs, spec)?))),
    }
}

/// The JSON value of a summary.
fn summary_json<T: Serialize>(summary: &T) -> Result<serde_json::Value> {
    serde_json::to_value(summary).map_err(|e| Error::io("<summary>", e))
}

impl Outcome {
    /// The JSON object of this outcome (what `--json` prints), with `schema_version`.
    pub fn to_json(&self) -> Result<serde_json::Value> {
        let v: Result<serde_json::Value> = match self {
            Outcome::Geometry(o) => summary_json(&o.summary),
            Outcome::Stiffness(o) => summary_json(&o.summary),
            Outcome::Impact(o) => summary_json(&o.summary),
            Outcome::Simulate(o) => o.to_json(),
            Outcome::LumpedModal(o) => summary_json(&o.summary),
            Outcome::Startup(o) => summary_json(&o.summary),
            Outcome::Sweep(o) => summary_json(&o.summary),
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
            Outcome::Geometry(o) => herringbone_report::geometry::text(o),
            Outcome::Stiffness(o) => herringbone_report::stiffness::text(o),
            Outcome::Impact(o) => herringbone_report::impact::text(o),
            Outcome::Simulate(o) => herringbone_report::simulate::text(o),
            Outcome::LumpedModal(o) => herringbone_report::lumped_modal::text(o),
            Outcome::Startup(o) => herringbone_report::startup::text(o),
            Outcome::Sweep(o) => herringbone_report::sweep::text(o),
            Outcome::StructureModal(o) => herringbone_report::structure_modal::text(o),
            Outcome::Response(o) => herringbone_report::response::text(o),
        }
    }

    /// Write every file of this outcome (CSV, SVG, `summary.json`) into `dir`;
    /// `summary.json` is [`Outcome::to_json`] (with `schema_version`), the same
    /// object `--json` prints.
    pub fn write(&self, dir: &Path) -> Result<()> {
        self.write_files(dir)?;
        herringbone_report::write_json(&dir.join("summary.json"), &self.to_json()?)
    }

    fn write_files(&self, dir: &Path) -> Result<()> {
        match self {
            Outcome::Geometry(o) => herringbone_report::geometry::write(dir, o),
            Outcome::Stiffness(o) => herringbone_report::stiffness::write(dir, o),
            Outcome::Impact(o) => herringbone_report::impact::write(dir, o),
            Outcome::Simulate(o) => herringbone_report::simulate::write(dir, o),
            Outcome::LumpedModal(o) => herringbone_report::lumped_modal::write(dir, o),
            Outcome::Startup(o) => herringbone_report::startup::write(dir, o),
            Outcome::Sweep(o) => herringbone_report::sweep::write(dir, o),
            Outcome::StructureModal(o) => herringbone_report::structure_modal::write(dir, o),
            Outcome::Response(o) => herringbone_report::response::write(dir, o),
        }
    }

    /// Warnings for stderr.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            // The pair's warnings are the inputs' (`Inputs::warnings`).
            Outcome::Geometry(_) | Outcome::Stiffness(_) | Outcome::Impact(_) => Vec::new(),
            Outcome::Simulate(o) => o.warnings.clone(),
            Outcome::LumpedModal(o) => o.warnings.clone(),
            Outcome::Startup(o) => o.warnings.clone(),
            Outcome::Sweep(_) => Vec::new(),
            Outcome::StructureModal(_) | Outcome::Response(_) => Vec::new(),
        }
    }
}

/// What a JSON object carries besides its summary: the layout version.
#[derive(schemars::JsonSchema)]
#[allow(dead_code)] // only its schema is used
struct Versioned<T> {
    /// [`SCHEMA_VERSION`].
    schema_version: u32,
    #[serde(flatten)]
    summary: T,
}

fn schema_of<T: schemars::JsonSchema>() -> schemars::Schema {
    schemars::schema_for!(Versioned<T>)
}

/// The JSON Schema of each outcome's JSON, by [`Outcome::kind`] (published in
/// docs/schema/ and checked against every command's output by the tests).
pub fn json_schemas() -> Vec<(&'static str, schemars::Schema)> {
    use herringbone_structure::outcome::{ResponseSummary, StructureModalSummary};
    vec![
        (
            "geometry",
            schema_of::<herringbone_geometry::GeometrySummary>(),
        ),
        (
            "stiffness",
            schema_of::<herringbone_contact::StiffnessSummary>(),
        ),
        ("impact", schema_of::<herringbone_impact::ImpactSummary>()),
        (
            "simulate",
            schema_of::<herringbone_dynamics::SimulateSummary>(),
        ),
        (
            "lumped_modal",
            schema_of::<herringbone_dynamics::LumpedModalSummary>(),
        ),
        (
            "startup",
            schema_of::<herringbone_multibody::StartupSummary>(),
        ),
        ("structure_modal", schema_of::<StructureModalSummary>()),
        ("response", schema_of::<ResponseSummary>()),
        ("sweep", schema_of::<crate::sweep::SweepSummary>()),
    ]
}

impl Outcome {
    /// The outcome's kind: the `analysis` tag of its serialisation and the name of
    /// its schema in docs/schema/.
    pub fn kind(&self) -> &'static str {
        match self {
            Outcome::Geometry(_) => "geometry",
            Outcome::Stiffness(_) => "stiffness",
            Outcome::Impact(_) => "impact",
            Outcome::Simulate(_) => "simulate",
            Outcome::LumpedModal(_) => "lumped_modal",
            Outcome::Startup(_) => "startup",
            Outcome::StructureModal(_) => "structure_modal",
            Outcome::Response(_) => "response",
            Outcome::Sweep(_) => "sweep",
        }
    }
}
