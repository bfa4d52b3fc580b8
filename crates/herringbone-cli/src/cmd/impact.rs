//! `herringbone impact`: mesh-in (corner contact) impact of each helical half, with and
//! without the cushioning of the pairs already in contact (paper 000); with `--out`,
//! the force table over a mesh cycle and, if the case lists
//! `impact.study_pinion_height_coefficients`, paper 000's contact-ratio study.

use crate::common::{CaseArgs, Output};
use herringbone::{Analysis, Case, Error, Inputs};

pub fn run(case: &Case, args: &CaseArgs) -> Result<Output, Error> {
    let inputs = Inputs::from_case(case)?;
    crate::common::finish(&inputs, &Analysis::Impact, args.out.as_deref())
}
