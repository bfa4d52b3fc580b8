//! `herringbone modal CASE [--json] [--out DIR]`: natural frequencies and modes —
//! of the linearised lumped model (with the mesh-harmonic crossings), or of the
//! shafts and housing when the case has `[[shaft]]`/`[housing]` (the facade
//! decides).

use crate::common::{finish, CaseArgs, Output};
use herringbone::{Analysis, Case, Error, Inputs};

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    finish(
        &Inputs::from_case(case)?,
        &Analysis::Modal,
        args.common.out.as_deref(),
    )
}
