//! The unit of docs/performance.md's "SIMD batches" measurements, as a plain
//! binary for callgrind and wall-clock repeats: `batch_sweep MODE N [REPEATS [THREADS]]`
//! simulates the bench's 12-DOF case (examples/bench_12dof_lumped.toml, RK4, 200
//! steps per period, 100 + 200 cycles) at N speeds from 1500 rpm in steps of
//! 200 rpm, MODE `scalar` (one `simulate` per speed) or `batch` (4 speeds per
//! `simulate_batch`), the speeds split into THREADS contiguous parts run on as
//! many threads (default 1), and prints one JSON line: the minimum and median
//! wall time per repeat, the integration's share and a checksum of the RMS values
//! (equal for both modes). Like the CLI, it keeps freed memory for reuse
//! (`herringbone_core::heap`).
//!
//! `cargo run --release -p herringbone-dynamics --example batch_sweep -- batch 8 5`

use herringbone_dynamics::batch::{simulate_batch, BatchCase, LANES};
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::{simulate, Upstream};

const CASE: &str = include_str!("../../../examples/bench_12dof_lumped.toml");

fn main() {
    // As the CLI does (herringbone_core::heap): the records' pages are reused
    // from point to point instead of faulted in again.
    herringbone_core::heap::keep_freed_memory();
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("batch");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(8);
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let threads: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(1).max(1);
    let cases: Vec<DynamicsSettings> = (0..n)
        .map(|i| {
            let rpm = 1500.0 + 200.0 * i as f64;
            let text = CASE
                .replace("method = \"dp54\"", "method = \"rk4\"")
                .replace(
                    "mesh_period_s = 0.0017647058823529412",
                    &format!("mesh_period_s = {}", 0.0017647058823529412 * 2000.0 / rpm),
                );
            match DynamicsSettings::from_case(&text, "bench.toml") {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(2);
                }
            }
        })
        .collect();
    let up = Upstream::default();
    let mut times = Vec::new();
    let mut sum = 0.0;
    let mut integ: Vec<f64> = Vec::new();
    for _ in 0..repeats.max(1) {
        let t0 = std::time::Instant::now();
        // Contiguous parts, a multiple of LANES each (the batches stay full).
        let per = cases.len().div_ceil(threads).div_ceil(LANES) * LANES;
        let rms: Vec<_> = std::thread::scope(|sc| {
            let handles: Vec<_> = cases
                .chunks(per.max(1))
                .map(|part| {
                    let up = &up;
                    sc.spawn(move || run(mode, part, up))
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_default())
                .collect()
        });
        times.push(t0.elapsed().as_secs_f64());
        sum = 0.0;
        integ.push(0.0);
        for r in rms {
            match r {
                Ok((v, w)) => {
                    sum += v;
                    *integ.last_mut().unwrap_or(&mut 0.0) += w;
                }
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            }
        }
    }
    times.sort_by(f64::total_cmp);
    integ.sort_by(f64::total_cmp);
    println!(
        "{{\"mode\": \"{mode}\", \"cases\": {n}, \"threads\": {threads}, \"repeats\": {}, \"wall_s_min\": {:.6}, \"wall_s_median\": {:.6}, \"integration_s_min\": {:.6}, \"rms_mesh_sum\": {sum:.10}}}",
        times.len(),
        times[0],
        times[times.len() / 2],
        integ[0]
    );
}

/// Simulate `cases` one by one (`scalar`) or in batches of LANES.
fn run(
    mode: &str,
    cases: &[DynamicsSettings],
    up: &Upstream,
) -> Vec<herringbone_core::Result<(f64, f64)>> {
    let mut rms = Vec::new();
    if mode == "scalar" {
        for s in cases {
            rms.push(
                simulate(None, up, s)
                    .map(|o| (o.summary.rms_mesh_acceleration_m_s2, o.summary.wall_time_s)),
            );
        }
    } else {
        for chunk in cases.chunks(LANES) {
            let bc: Vec<BatchCase> = chunk
                .iter()
                .map(|s| BatchCase {
                    pair: None,
                    up,
                    settings: s,
                })
                .collect();
            for r in simulate_batch(&bc) {
                rms.push(r.map(|o| (o.summary.rms_mesh_acceleration_m_s2, o.summary.wall_time_s)));
            }
        }
    }
    rms
}
