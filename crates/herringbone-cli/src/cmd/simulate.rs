//! `herringbone simulate [CASE] [--json] [--out DIR]`: the dynamic response — the
//! lumped models, or the multibody start-up with `[model] kind = "multibody"`
//! (the facade decides). Without CASE it runs the built-in example (paper 000's
//! 17/44 marine pair).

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
        &Analysis::Simulate,
        args.common.out.as_deref(),
    )
}
