//! One 12-DOF run over paper 000's hunting period (benches/common/hunting.rs), for
//! instruction counts on a shared machine, where wall times mean little:
//!
//! ```sh
//! cargo build --release -p herringbone-dynamics --example hunting_period_run
//! valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*one_run*' \
//!     target/release/examples/hunting_period_run dp54
//! ```
//!
//! `dp54` (default) or `rk4`; prints the steps, samples and wall time of the run
//! (the setup, the LTCA over the window, is outside `one_run`).

#[path = "../benches/common/hunting.rs"]
mod hunting;

use herringbone_dynamics::sim::{run_record, RunSettings};
use herringbone_dynamics::twelve::Model12;

/// The measured part: a fresh model integrated over the window, every channel
/// recorded (as `simulate` does).
#[inline(never)]
fn one_run(m: &Model12, s: &RunSettings) -> (usize, u64) {
    let mut m = m.clone();
    let (rec, c) = run_record(&mut m, s).unwrap_or_else(|e| panic!("run failed: {e}"));
    (rec.time_s.len(), c.steps)
}

fn main() {
    let method = std::env::args().nth(1).unwrap_or_else(|| "dp54".into());
    let h = hunting::setup();
    let s = match method.as_str() {
        "dp54" => &h.dp54,
        "rk4" => &h.rk4,
        other => {
            eprintln!("method {other:?}: must be dp54 or rk4");
            std::process::exit(2);
        }
    };
    let t0 = std::time::Instant::now();
    let (samples, steps) = one_run(&h.m12, s);
    println!(
        "{method}: {} cycles, {samples} samples, {steps} steps, {:.3} s",
        hunting::CYCLES,
        t0.elapsed().as_secs_f64()
    );
}
