//! `herringbone modal` on a case with `[[shaft]]` or `[housing]`: FE modal
//! analysis of the shafts (Timoshenko beams) and of the housing (tetrahedra).

use crate::cmd::modal::Args;
use crate::common::Output;
use herringbone::{Analysis, Case, Error, Inputs};

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let inputs = Inputs::from_case(case)?;
    let outcome = herringbone::run(&inputs, &Analysis::Modal)?;
    for w in inputs.warnings.iter().chain(&outcome.warnings()) {
        eprintln!("warning: {w}");
    }
    if let Some(dir) = &args.common.out {
        outcome.write(dir)?;
    }
    Ok(Output {
        json: outcome.to_json()?,
        text: outcome.text(),
    })
}
