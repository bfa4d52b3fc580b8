//! `herringbone modal CASE [--json] [--out DIR]`: modes of the linearised lumped
//! model at the mean mesh stiffness, and the mesh-harmonic crossings (Campbell).

use crate::common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::{Analysis, Error};

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    super::simulate::analyse(case, &args.common, &Analysis::Modal)
}
