//! `herringbone simulate [CASE] [--json] [--out DIR]`: the lumped dynamic response.
//!
//! Without CASE it runs the built-in example (paper 000's 17/44 marine pair).

use crate::common::{CaseArgs, Output};
use herringbone::case::Case;
use herringbone::{Analysis, Error, Inputs};

/// Flags of this command.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    pub common: CaseArgs,
}

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    analyse(case, &args.common, &Analysis::Simulate)
}

/// `Inputs` → [`herringbone::run`] → output, files and warnings (shared with
/// `modal` of lumped cases).
pub fn analyse(case: &Case, common: &CaseArgs, analysis: &Analysis) -> Result<Output, Error> {
    let inputs = Inputs::from_case(case)?;
    let outcome = herringbone::run(&inputs, analysis)?;
    for w in outcome.warnings() {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &common.out {
        outcome.write(dir)?;
    }
    Ok(Output {
        json: outcome.to_json()?,
        text: outcome.text(),
    })
}
