//! `herringbone simulate` with `[model] kind = "multibody"`: start-up with geometric
//! tooth contact and backlash (papers 001–003's Adams model), see
//! `herringbone_multibody`.
//!
//! `--json`: the keys of docs/interface.md (the `simulate` keys and the multibody
//! block) plus step statistics, theory comparison and spectral peaks
//! (`herringbone_multibody::StartupSummary`). `--out DIR`: `time_series.csv`,
//! `bearing_forces.csv` (for the housing response), `spectra.csv`, one SVG per
//! result and `summary.json` (`herringbone_report::startup`).

use crate::cmd::simulate::Args;
use crate::common::Output;
use herringbone::case::Case;
use herringbone::{Analysis, Error, Inputs};

pub fn run(case: &Case, args: &Args) -> Result<Output, Error> {
    let inputs = Inputs::from_case(case)?;
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "multibody {bar:40} {percent:>3}% t = {msg} s  ({elapsed})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut last = 0u64;
    let outcome = herringbone::run_with(&inputs, &Analysis::Simulate, &mut |_, t, end| {
        let p = ((t / end) * 1000.0) as u64;
        if p > last {
            last = p;
            bar.set_position(p);
            bar.set_message(format!("{t:.4}"));
        }
    });
    bar.finish_and_clear();
    let outcome = outcome?;
    for w in outcome.warnings() {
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
