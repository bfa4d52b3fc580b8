//! `herringbone tolerance CASE --grade N --samples K [--seed S] [--out DIR]
//! [--shard I/N] [--json] [--strict]`: K gearboxes of ISO 1328-1:2013 grade N, each a point of
//! the sweep `deviations.sample = 0..K` (resumable, shardable: a run without
//! `--shard` over the shards' `--out` resumes every point and writes the study),
//! then the statistics of `herringbone::tolerance`, rendered by
//! `herringbone_report::tolerance`.
//!
//! Exit status: 0 when every sample ran; with failed samples the statistics are over
//! the others, the failures are listed, and the status is 2 if each was a bad input
//! value, 1 otherwise.

use crate::common::Output;
use herringbone::sweep;
use herringbone::tolerance::{self, ToleranceSpec};
use herringbone::Error;
use std::path::PathBuf;

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// The case file (TOML).
    pub case: PathBuf,
    /// ISO 1328-1:2013 flank tolerance class, 1 (finest) to 11.
    #[arg(long, value_name = "N")]
    pub grade: u8,
    /// Number of random gearboxes K (samples 0..K).
    #[arg(long, value_name = "K")]
    pub samples: usize,
    /// Seed of the draws (sample i of seed S is the same gearbox on every machine).
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub seed: u64,
    /// The analysis run for every sample (simulate by default).
    #[arg(long, value_name = "ANALYSIS", default_value = "simulate")]
    pub analysis: String,
    #[command(flatten)]
    pub study: super::study::StudyFlags,
}

pub fn run(args: &Args) -> Result<Output, Error> {
    let f = &args.study;
    crate::common::check_file_flags(f.out.as_deref())?;
    tolerance::validate(args.grade, args.samples, args.seed)?;
    let argv: Vec<String> = std::env::args().collect();
    // The samples differ from the case only in [deviations], which no plausibility
    // rule reads: the case's check covers every sample.
    let (case, inputs) = super::study::load(&args.case, f.strict)?;
    let shard = f.shard()?;
    let spec = ToleranceSpec {
        grade: args.grade,
        samples: args.samples,
        seed: args.seed,
        analysis: sweep::analysis_named(&args.analysis)?,
        out_dir: f.out.clone(),
        shard,
        progress_bar: f.progress_bar(),
        command_line: argv.clone(),
    };
    // `--out` checked and locked (as the study's sweep) before any sample runs.
    let prepared = match &f.out {
        Some(d) => {
            let study = tolerance::study_case(&case, args.grade, args.seed)?;
            Some(herringbone::outdir::prepare(
                d,
                Some(&sweep::identity(&study, &tolerance::sweep_spec(&spec))),
                &argv,
            )?)
        }
        None => None,
    };
    let outcome = tolerance::run(&inputs, &spec)?;
    for w in &outcome.sweep.warnings {
        eprintln!("warning: {w}");
    }
    let s = &outcome.summary;
    if let (Some(p), None) = (&prepared, shard) {
        p.commit(
            |dir| {
                tolerance::report::write(dir, s)?;
                crate::common::write_extras(dir, &case.text)
            },
            &["points", "shards"],
            |dir| sweep::prune_points(dir, &outcome.sweep),
        )?;
    }
    if !s.failed.is_empty() {
        let all_input = outcome
            .sweep
            .failed()
            .iter()
            .all(|p| p.result.get("error_kind").and_then(|k| k.as_str()) == Some("input"));
        eprintln!(
            "error: {} of {} samples failed (listed with their errors); first: sample {}: {}",
            s.failed.len(),
            s.samples,
            s.failed[0].sample,
            s.failed[0].error
        );
        crate::common::defer_exit(if all_input { 2 } else { 1 });
    }
    Ok(Output {
        json: tolerance::report::json(s)?,
        text: tolerance::report::text(s),
    })
}
