//! `herringbone geometry`: gear pair geometry, contact ratios, backlash, forces.

use crate::common::{CaseArgs, Output};
use herringbone::{Analysis, Case, Error, Inputs};

pub fn run(case: &Case, args: &CaseArgs) -> Result<Output, Error> {
    let inputs = Inputs::from_case(case)?;
    crate::common::finish(&inputs, &Analysis::Geometry, args.out.as_deref())
}
