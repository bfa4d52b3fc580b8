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
    /// Tooth contact and root stress: static over the mesh cycle, or dynamic from a
    /// finished run's directory (`from`) or, with `stress.dynamic = "simulate"`,
    /// from the case's own simulation.
    Stress {
        /// A finished `simulate` run's output directory.
        from: Option<PathBuf>,
    },
}

/// A constructor of an [`Analysis`] from its optional file argument (`--forces` of
/// `response`, `--from` of `stress`).
type NamedAnalysis = fn(Option<PathBuf>) -> Analysis;

/// The analyses a case command or the Python package names, with how each is built:
/// the one place a name maps to an [`Analysis`] (a new analysis adds one line).
/// A sweep is not here: it needs its keys ([`crate::sweep::SweepSpec`]).
const NAMED: &[(&str, NamedAnalysis)] = &[
    ("geometry", |_| Analysis::Geometry),
    ("stiffness", |_| Analysis::Stiffness),
    ("impact", |_| Analysis::Impact),
    ("simulate", |_| Analysis::Simulate),
    ("modal", |_| Analysis::Modal),
    ("response", |forces| Analysis::Response { forces }),
    ("stress", |from| Analysis::Stress { from }),
];

impl Analysis {
    /// Every name [`Analysis::from_name`] takes.
    pub fn names() -> Vec<&'static str> {
        NAMED.iter().map(|(n, _)| *n).collect()
    }

    /// The analysis called `name` (`"simulate"`, `"response"`, …); `file` is the
    /// analysis' input file where it takes one (the bearing forces CSV of
    /// `response`), ignored otherwise.
    pub fn from_name(name: &str, file: Option<PathBuf>) -> Result<Analysis> {
        match NAMED.iter().find(|(n, _)| *n == name) {
            Some((_, make)) => Ok(make(file)),
            None => Err(Error::input(
                "analysis",
                name,
                format!("must be one of: {}", Analysis::names().join(", ")),
            )),
        }
    }
}

/// The results of one analysis, by kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "analysis", content = "outcome", rename_all = "snake_case")]
pub enum Results {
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
    /// `stress`: contact and root stress from the LTCA (and a run's force).
    Stress(Box<herringbone_stress::StressOutcome>),
}

/// The outcome of one run: the results, what the code assumed, and where they came
/// from. Its JSON ([`Outcome::to_json`]) is the results' summary with
/// `schema_version`, `assumptions` and `provenance` beside it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The results of the analysis.
    #[serde(flatten)]
    pub results: Results,
    /// Every physics value the case did not give and the code assumed
    /// ([`Inputs::assumptions`] and those of the stages that ran).
    pub assumptions: Vec<herringbone_core::Assumption>,
    /// Tool version, build revision, case hash and command line.
    pub provenance: Provenance,
}

/// Where a result came from.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Provenance {
    /// The herringbone version (`CARGO_PKG_VERSION`).
    pub version: String,
    /// The git revision the tool was built from, when built from a git checkout
    /// (absent otherwise: JSON has no null, which would read as a NaN).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub git_revision: Option<String>,
    /// SHA-256 of the case text as given (hex).
    pub case_sha256: String,
    /// The case's source (file path or `<builtin>`).
    pub case_source: String,
    /// The command line (set by the caller: the CLI's argv, or the Python call).
    pub command_line: Vec<String>,
}

impl Provenance {
    /// The provenance of a run of `inputs` (command line empty: the caller sets it).
    pub fn of(inputs: &Inputs) -> Provenance {
        Provenance {
            version: env!("CARGO_PKG_VERSION").to_string(),
            git_revision: option_env!("HERRINGBONE_GIT_REVISION").map(str::to_string),
            case_sha256: crate::case::sha256_hex(inputs.case.text.as_bytes()),
            case_source: inputs.case.file.clone(),
            command_line: Vec::new(),
        }
    }
}

/// Progress of a long run: `(what, done, total)`; `total` 0 announces a stage
/// that has no measure of its progress (a spinner), called as it starts.
pub type Progress<'a> = &'a mut dyn FnMut(&str, f64, f64);

/// The progress name of the loaded tooth contact analysis.
pub const STAGE_LTCA: &str = "LTCA (loaded tooth contact)";

/// Run `analysis` on `inputs`.
///
/// ```
/// use herringbone::{run, Analysis, Case, Inputs, Results};
/// let inputs = Inputs::from_case(&Case::builtin())?;
/// let outcome = run(&inputs, &Analysis::Geometry)?;
/// let Results::Geometry(g) = &outcome.results else {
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
    let estimate = crate::estimate::announce(inputs, analysis);
    let results = run_results(inputs, analysis, progress)?;
    let mut assumptions = inputs.assumptions.clone();
    assumptions.extend(estimate);
    assumptions.extend(crate::assumed::for_analysis(inputs, analysis));
    assumptions.extend(results.assumptions());
    assumptions.extend(crate::stages::deviations_ignored(inputs, analysis));
    assumptions.extend(crate::stages::multibody_deviation_assumption(
        inputs, analysis,
    ));
    assumptions.extend(crate::stages::deviation_impact_assumption(inputs, analysis));
    Ok(Outcome {
        results,
        assumptions,
        provenance: Provenance::of(inputs),
    })
}

/// The dispatch: which stages run for `analysis`.
fn run_results(inputs: &Inputs, analysis: &Analysis, progress: Progress) -> Result<Results> {
    match analysis {
        Analysis::Geometry => {
            let (pair, operating) = inputs.geometry_pair()?;
            Ok(Results::Geometry(Box::new(
                herringbone_geometry::GeometryOutcome::with_operating(pair, operating),
            )))
        }
        Analysis::Stiffness => {
            progress(STAGE_LTCA, 0.0, 0.0);
            let cycle = crate::stages::mesh_cycle(inputs)?;
            Ok(Results::Stiffness(Box::new(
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
                progress(STAGE_LTCA, 0.0, 0.0);
                Some(crate::stages::mesh_cycle(inputs)?)
            } else {
                None
            };
            progress("impact", 0.0, 0.0);
            let a = crate::stages::impact(inputs, cycle.as_ref())?;
            Ok(Results::Impact(Box::new(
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
                let o = herringbone_multibody::simulate_with(
                    inputs.pair()?,
                    cfg,
                    inputs.deviations.as_ref().map(|d| &d.deviations),
                    |t, end| progress("multibody", t, end),
                )?;
                Ok(Results::Startup(Box::new(o)))
            }
            None => crate::pipeline::simulate_inputs_with(inputs, progress)
                .map(|o| Results::Simulate(Box::new(o))),
        },
        Analysis::Modal if inputs.structure.has_structure() => {
            progress("structure modes (meshing, eigen solve)", 0.0, 0.0);
            herringbone_structure::study::modal(&inputs.structure)
                .map(|o| Results::StructureModal(Box::new(o)))
        }
        Analysis::Modal => {
            crate::pipeline::lumped_modal_inputs(inputs).map(|o| Results::LumpedModal(Box::new(o)))
        }
        Analysis::Response { forces } => {
            progress("forced response (modes, modal superposition)", 0.0, 0.0);
            herringbone_structure::study::response(&inputs.structure, forces.as_deref())
                .map(|o| Results::Response(Box::new(o)))
        }
        Analysis::Sweep(spec) => Ok(Results::Sweep(Box::new(crate::sweep::run(inputs, spec)?))),
        Analysis::Stress { from } => Ok(Results::Stress(Box::new(crate::stress_stage::stress(
            inputs,
            from.as_deref(),
            progress,
        )?))),
    }
}

/// The JSON value of a summary.
fn summary_json<T: Serialize>(summary: &T) -> Result<serde_json::Value> {
    serde_json::to_value(summary).map_err(|e| Error::io("<summary>", e))
}

impl Outcome {
    /// The JSON object of this outcome (what `--json` prints): the results' summary
    /// with `schema_version`, `assumptions` and `provenance`.
    pub fn to_json(&self) -> Result<serde_json::Value> {
        let mut v = self.results.summary_json()?;
        if let serde_json::Value::Object(m) = &mut v {
            m.insert("schema_version".into(), SCHEMA_VERSION.into());
            m.insert("assumptions".into(), summary_json(&self.assumptions)?);
            m.insert("provenance".into(), summary_json(&self.provenance)?);
        }
        herringbone_report::check_finite_json(&v, "")?;
        Ok(v)
    }

    /// The human-readable summary.
    pub fn text(&self) -> String {
        self.results.text()
    }

    /// Write every file of this outcome (CSV, SVG, `summary.json`) into `dir` as
    /// one run ([`crate::outdir`]): staged, the directory locked, the earlier run's
    /// files replaced, `manifest.json` last. `summary.json` is
    /// [`Outcome::to_json`], the same object `--json` prints.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let identity = match &self.results {
            Results::Sweep(s) => Some(s.identity.as_str()),
            _ => None,
        };
        let out = crate::outdir::prepare(dir, identity, &self.provenance.command_line)?;
        self.commit_to(&out)
    }

    /// [`Outcome::write`] into a directory already prepared (checked and locked
    /// before the computation, as the CLI does).
    pub fn commit_to(&self, out: &crate::outdir::OutDir) -> Result<()> {
        self.commit_with(out, &|_| Ok(()))
    }

    /// [`Outcome::commit_to`], with `extra` writing more files into the staging
    /// directory after the outcome's own (the CLI's `case.toml`, PNGs, report), so
    /// they are part of the one committed run.
    pub fn commit_with(
        &self,
        out: &crate::outdir::OutDir,
        extra: &dyn Fn(&Path) -> Result<()>,
    ) -> Result<()> {
        let write = |stage: &Path| {
            self.write_into(stage)?;
            extra(stage)
        };
        match &self.results {
            // A sweep keeps its points (pruned to its own) and its shards' lists.
            Results::Sweep(s) => out.commit(write, &["points", "shards"], |dir| {
                crate::sweep::prune_points(dir, s)
            }),
            _ => out.commit(write, &[], |_| Ok(())),
        }
    }

    /// Write the files into `dir` as they are (no staging, no lock, no manifest).
    pub fn write_into(&self, dir: &Path) -> Result<()> {
        self.results.write_files(dir)?;
        herringbone_report::write_json(&dir.join("summary.json"), &self.to_json()?)
    }

    /// Warnings for stderr.
    pub fn warnings(&self) -> Vec<String> {
        self.results.warnings()
    }

    /// The outcome's kind: the `analysis` tag of its serialisation and the name of
    /// its schema in docs/schema/.
    pub fn kind(&self) -> &'static str {
        self.results.kind()
    }
}

impl Results {
    /// The results' own summary as JSON (without the run's metadata).
    pub fn summary_json(&self) -> Result<serde_json::Value> {
        match self {
            Results::Geometry(o) => summary_json(&o.summary),
            Results::Stiffness(o) => summary_json(&o.summary),
            Results::Impact(o) => summary_json(&o.summary),
            Results::Simulate(o) => o.to_json(),
            Results::LumpedModal(o) => summary_json(&o.summary),
            Results::Startup(o) => summary_json(&o.summary),
            Results::Sweep(o) => summary_json(&o.summary),
            Results::StructureModal(o) => summary_json(&o.summary),
            Results::Response(o) => summary_json(&o.summary),
            Results::Stress(o) => summary_json(&o.summary),
        }
    }

    /// Assumptions made by the stages that ran (beyond [`Inputs::assumptions`]).
    pub fn assumptions(&self) -> Vec<herringbone_core::Assumption> {
        match self {
            Results::Stress(o) => o.assumptions.clone(),
            Results::StructureModal(o) => o.assumptions.clone(),
            Results::Response(o) => o.assumptions.clone(),
            _ => Vec::new(),
        }
    }

    /// The human-readable summary.
    pub fn text(&self) -> String {
        match self {
            Results::Geometry(o) => herringbone_report::geometry::text(o),
            Results::Stiffness(o) => herringbone_report::stiffness::text(o),
            Results::Impact(o) => herringbone_report::impact::text(o),
            Results::Simulate(o) => herringbone_report::simulate::text(o),
            Results::LumpedModal(o) => herringbone_report::lumped_modal::text(o),
            Results::Startup(o) => herringbone_report::startup::text(o),
            Results::Sweep(o) => herringbone_report::sweep::text(o),
            Results::StructureModal(o) => herringbone_report::structure_modal::text(o),
            Results::Response(o) => herringbone_report::response::text(o),
            Results::Stress(o) => herringbone_report::stress::text(o),
        }
    }

    /// Write the results' files (CSV, SVG) into `dir` (not `summary.json`: that is
    /// [`Results::write`]'s).
    pub fn write_files(&self, dir: &Path) -> Result<()> {
        match self {
            Results::Geometry(o) => herringbone_report::geometry::write(dir, o),
            Results::Stiffness(o) => herringbone_report::stiffness::write(dir, o),
            Results::Impact(o) => herringbone_report::impact::write(dir, o),
            Results::Simulate(o) => herringbone_report::simulate::write(dir, o),
            Results::LumpedModal(o) => herringbone_report::lumped_modal::write(dir, o),
            Results::Startup(o) => herringbone_report::startup::write(dir, o),
            Results::Sweep(o) => herringbone_report::sweep::write(dir, o),
            Results::StructureModal(o) => herringbone_report::structure_modal::write(dir, o),
            Results::Response(o) => herringbone_report::response::write(dir, o),
            Results::Stress(o) => herringbone_report::stress::write(dir, o),
        }
    }

    /// Warnings for stderr.
    pub fn warnings(&self) -> Vec<String> {
        match self {
            // The pair's warnings are the inputs' (`Inputs::warnings`).
            Results::Geometry(_) | Results::Stiffness(_) | Results::Impact(_) => Vec::new(),
            Results::Simulate(o) => o.warnings.clone(),
            Results::LumpedModal(o) => o.warnings.clone(),
            Results::Startup(o) => o.warnings.clone(),
            Results::Sweep(o) => o.warnings.clone(),
            Results::StructureModal(_) | Results::Response(_) => Vec::new(),
            Results::Stress(o) => o.notes.clone(),
        }
    }
}

/// What a JSON object carries besides its summary: the layout version.
#[derive(schemars::JsonSchema)]
#[allow(dead_code)] // only its schema is used
struct Versioned<T> {
    /// [`SCHEMA_VERSION`].
    schema_version: u32,
    /// What the code assumed.
    assumptions: Vec<herringbone_core::Assumption>,
    /// Where the result came from.
    provenance: Provenance,
    #[serde(flatten)]
    summary: T,
}

fn schema_of<T: schemars::JsonSchema>() -> schemars::Schema {
    schemars::schema_for!(Versioned<T>)
}

/// The JSON Schema of each outcome's JSON, by [`Results::kind`] (published in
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
        ("stress", schema_of::<herringbone_stress::StressSummary>()),
    ]
}

impl Results {
    /// The outcome's kind: the `analysis` tag of its serialisation and the name of
    /// its schema in docs/schema/.
    pub fn kind(&self) -> &'static str {
        match self {
            Results::Geometry(_) => "geometry",
            Results::Stiffness(_) => "stiffness",
            Results::Impact(_) => "impact",
            Results::Simulate(_) => "simulate",
            Results::LumpedModal(_) => "lumped_modal",
            Results::Startup(_) => "startup",
            Results::StructureModal(_) => "structure_modal",
            Results::Response(_) => "response",
            Results::Sweep(_) => "sweep",
            Results::Stress(_) => "stress",
        }
    }
}
