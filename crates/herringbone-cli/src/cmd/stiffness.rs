//! `herringbone stiffness`: TCA/LTCA of both helical halves over one mesh cycle —
//! mesh stiffness, loaded TE, load sharing, contact pattern — beside ISO 6336-1.

use crate::common::{CaseArgs, Output};
use herringbone::core::check;
use herringbone::{Analysis, Case, Error, Inputs};

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Mesh positions per mesh cycle (overrides `stiffness.positions`; 4..=4096).
    #[arg(long, value_name = "N")]
    pub positions: Option<i64>,
    /// Slices per face width of one half (overrides `stiffness.slices`; 1..=1000).
    #[arg(long, value_name = "N")]
    pub slices: Option<i64>,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let mut inputs = Inputs::from_case(case)?;
    if let Some(n) = args.positions {
        inputs.stiffness.positions = check("--positions", n as f64).integer_in(4, 4096)? as usize;
    }
    if let Some(n) = args.slices {
        inputs.stiffness.slices = check("--slices", n as f64).integer_in(1, 1000)? as usize;
    }
    crate::common::finish(&inputs, &Analysis::Stiffness, args.common.out.as_deref())
}
