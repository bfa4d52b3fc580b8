//! `herringbone sweep CASE --set KEY=V1,V2,... [--set ...] [--analysis A] [--out DIR]
//! [--shard I/N]` and `herringbone sweep --merge DIR`: the study of
//! `herringbone::sweep`, rendered by `herringbone_report::sweep`.
//!
//! Exit status: 0 when every point finished. When some points failed, the table,
//! the JSON and the files still hold every point (failed ones with their error,
//! also in `sweep.csv`), a line on stderr counts them, and the status is 2 if every
//! failure was a bad input value (the message names the key), 1 otherwise.

use crate::common::Output;
use herringbone::case::Case;
use herringbone::sweep::{self, SweepSpec};
use herringbone::{Analysis, Error, Inputs};
use std::path::PathBuf;

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// The case file (TOML).
    #[arg(required_unless_present = "merge")]
    pub case: Option<PathBuf>,
    /// `KEY=V1,V2,...` or `KEY=start:stop:count`; repeat for more keys.
    #[arg(
        long = "set",
        value_name = "KEY=VALUES",
        required_unless_present = "merge"
    )]
    pub set: Vec<String>,
    /// The analysis run at every point: geometry, stiffness, impact, simulate,
    /// modal or response.
    #[arg(long, value_name = "ANALYSIS", default_value = "simulate")]
    pub analysis: String,
    /// Merge the shards in DIR (every point present exactly once, all shards of one
    /// case, grid and version) and write the sweep's table and plots there.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["case", "set", "shard", "out"])]
    pub merge: Option<PathBuf>,
    #[command(flatten)]
    pub study: super::study::StudyFlags,
}

pub fn run(args: &Args) -> Result<Output, Error> {
    let f = &args.study;
    crate::common::check_file_flags(f.out.as_deref())?;
    let argv: Vec<String> = std::env::args().collect();
    let outcome = match (&args.merge, &args.case) {
        (Some(dir), _) => {
            // Locked as a sweep of the shards' identity once known.
            let merged = sweep::merge(dir, &argv)?;
            let mut outcome = herringbone::Outcome {
                results: herringbone::Results::Sweep(Box::new(merged)),
                assumptions: Vec::new(),
                provenance: herringbone::Provenance::default(),
            };
            outcome.provenance = provenance_of_merge(&outcome, dir, &argv);
            outcome.write(dir)?;
            outcome
        }
        (None, Some(path)) => {
            let (case, inputs) = super::study::load(path, f.strict)?;
            let keys = args
                .set
                .iter()
                .map(|s| sweep::parse_set(s))
                .collect::<Result<Vec<_>, _>>()?;
            let shard = f.shard()?;
            let spec = SweepSpec {
                keys,
                analysis: Box::new(sweep::analysis_named(&args.analysis)?),
                out_dir: f.out.clone(),
                progress_bar: f.progress_bar(),
                shard,
                command_line: argv.clone(),
            };
            if f.strict {
                check_strict(&case, &spec.keys)?;
            }
            // `--out` checked and locked before any point runs.
            let prepared = match &f.out {
                Some(d) => Some(herringbone::outdir::prepare(
                    d,
                    Some(&sweep::identity(&case, &spec)),
                    &argv,
                )?),
                None => None,
            };
            let mut outcome = herringbone::run(&inputs, &Analysis::Sweep(spec))?;
            outcome.provenance.command_line = argv;
            // A shard writes its points only; `--merge` writes the table.
            if let (Some(p), None) = (&prepared, shard) {
                outcome.commit_with(p, &|stage| crate::common::write_extras(stage, &case.text))?;
            }
            outcome
        }
        (None, None) => {
            return Err(Error::input(
                "CASE",
                "<none>",
                "give a case file, or --merge DIR",
            ))
        }
    };
    for w in outcome.warnings() {
        eprintln!("warning: {w}");
    }
    if let herringbone::Results::Sweep(s) = &outcome.results {
        report_failures(s);
    }
    Ok(Output {
        json: outcome.to_json()?,
        text: outcome.text(),
    })
}

/// The provenance of a merged sweep: the shards' case (its SHA-256 from the shard
/// files, which `merge` checked to agree) and build (from the points).
fn provenance_of_merge(
    o: &herringbone::Outcome,
    dir: &std::path::Path,
    argv: &[String],
) -> herringbone::Provenance {
    let mut p = herringbone::Provenance {
        version: env!("CARGO_PKG_VERSION").to_string(),
        command_line: argv.to_vec(),
        ..Default::default()
    };
    if let herringbone::Results::Sweep(s) = &o.results {
        p.case_source = s.case_file.clone();
        let shard0 = std::fs::read_dir(dir.join("shards"))
            .into_iter()
            .flatten()
            .flatten()
            .find_map(|e| std::fs::read_to_string(e.path()).ok())
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
        if let Some(sh) = shard0 {
            p.case_sha256 = sh["case_sha256"].as_str().unwrap_or_default().to_string();
        }
        if let Some(first) = s.summary.points.first() {
            if let Some(pr) = first.result.get("provenance") {
                p.git_revision = pr["git_revision"].as_str().map(str::to_string);
            }
        }
    }
    p
}

/// `--strict`: every point of the grid free of plausibility warnings (the case
/// itself was checked by [`super::study::load`]), checked before any point runs;
/// the first one found is the error, naming the key and the point. (A point that
/// does not validate at all is left to the sweep, which lists it as failed.)
fn check_strict(case: &Case, keys: &[sweep::SweepKey]) -> Result<(), Error> {
    for point in sweep::points(keys) {
        let text = sweep::apply(case, &point)?;
        let Ok(p) = Inputs::from_case(&Case::from_text(text, &case.file)?) else {
            continue;
        };
        if let Some(w) = p.plausibility.first() {
            let at: Vec<String> = point
                .iter()
                .map(|(k, v)| format!("{k}={}", herringbone::core::input::fmt_num(*v)))
                .collect();
            return Err(match w.to_error() {
                Error::Input {
                    key,
                    value,
                    allowed,
                } => Error::input(
                    key,
                    value,
                    format!("{allowed}, at sweep point {}", at.join(", ")),
                ),
                other => other,
            });
        }
    }
    Ok(())
}

/// A line on stderr counting the failed points, and the exit status they give.
fn report_failures(s: &herringbone::sweep::SweepOutcome) {
    let failed = s.failed();
    if failed.is_empty() {
        return;
    }
    let all_input = failed
        .iter()
        .all(|p| p.result.get("error_kind").and_then(|k| k.as_str()) == Some("input"));
    let first = failed[0].error().unwrap_or_default();
    eprintln!(
        "error: {} of {} sweep points failed (listed with their errors in the table{}); first: {first}",
        failed.len(),
        s.summary.points.len(),
        if s.out_dir.is_some() { " and sweep.csv" } else { "" }
    );
    crate::common::defer_exit(if all_input { 2 } else { 1 });
}
