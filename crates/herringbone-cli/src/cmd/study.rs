//! What the two studies over many points (`sweep`, `tolerance`) share: their
//! output flags and the loading of their case. A study runs its points in
//! parallel with its own bar of points and without [`crate::common::finish`], so
//! the case's warnings and `--strict` are handled here, once, before any point
//! runs.

use herringbone::case::Case;
use herringbone::sweep::Shard;
use herringbone::{Error, Inputs};
use std::path::{Path, PathBuf};

/// The flags of a study's output (flattened into `sweep` and `tolerance`).
#[derive(clap::Args, Debug, Clone)]
pub struct StudyFlags {
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Directory for the per-point results, the tables and the plots.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Run shard I of N of the points (0 ≤ I < N; `slurm/N` takes I from
    /// SLURM_ARRAY_TASK_ID) into `--out DIR`, merged afterwards (`sweep --merge DIR`,
    /// or the same `tolerance` command without `--shard`).
    #[arg(long, value_name = "I/N", requires = "out")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub files: crate::common::FileFlags,
    /// Treat implausible values (docs/config.md, "Plausibility") of the case or of
    /// any point as errors (exit 2, before any point runs).
    #[arg(long)]
    pub strict: bool,
}

impl StudyFlags {
    /// The points' bar of points is drawn: stderr a terminal, no `--json`, no `--quiet`.
    pub fn progress_bar(&self) -> bool {
        crate::progress::wanted(self.json, self.files.quiet)
    }

    /// `--shard`, parsed.
    pub fn shard(&self) -> Result<Option<Shard>, Error> {
        self.shard.as_deref().map(Shard::parse).transpose()
    }
}

/// The study's case, validated: with `--strict` an implausible value is the
/// error; otherwise every warning of the case (plausibility and geometry) is
/// printed on stderr, as a single run prints them.
pub fn load(path: &Path, strict: bool) -> Result<(Case, Inputs), Error> {
    let case = Case::load(path)?;
    let inputs = Inputs::from_case(&case)?;
    if strict {
        inputs.check_strict()?;
    }
    for w in &inputs.warnings {
        eprintln!("warning: {w}");
    }
    Ok((case, inputs))
}
