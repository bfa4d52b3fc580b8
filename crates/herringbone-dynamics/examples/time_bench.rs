//! Times the 12-DOF bench case like c_12dof.c does and prints one JSON line per
//! variant in the same format (min and median over in-process repeats).
//!
//! `cargo run --release -p herringbone-dynamics --example time_bench -- [repeats] [variant]`
//! (`variant`: `rust_rk4`, `rust_dp54`, `rust_rk4_located`, `rust_dp54_located`;
//! default all — one variant alone is what
//! `valgrind --tool=callgrind` is run on to count instructions per solve).

use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{run_rms, Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;
use std::time::Instant;

const CASE: &str = include_str!("../../../examples/bench_12dof_lumped.toml");

fn main() {
    let repeats: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(30)
        .max(1);
    let only = std::env::args().nth(2);
    let p = DynamicsSettings::from_case(CASE, "bench_12dof_lumped.toml")
        .and_then(|c| c.params12(None, &Default::default()))
        .expect("bench case");
    let model = Model12::new(p).expect("model");
    let rk4 = Method::Rk4 {
        steps_per_period: 200,
    };
    let dp54 = Method::Dp54 {
        rtol: 1e-6,
        atol: Atol::Scale(1e-12),
    };
    // The first two are the bench's algorithms (what C and SciPy run); the
    // `_located` ones land on the switching instants (run.locate_switching).
    for (name, method, locate) in [
        ("rust_rk4", rk4.clone(), false),
        ("rust_dp54", dp54.clone(), false),
        ("rust_rk4_located", rk4, true),
        ("rust_dp54_located", dp54, true),
    ] {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let s = RunSettings {
            method,
            locate_switching: locate,
            ..RunSettings::default()
        };
        let mut walls = Vec::with_capacity(repeats);
        let mut last = None;
        for _ in 0..repeats {
            let mut m = model.clone();
            let t0 = Instant::now();
            let r = run_rms(&mut m, &s).expect("run");
            walls.push(t0.elapsed().as_secs_f64());
            last = Some(r);
        }
        walls.sort_by(f64::total_cmp);
        let r = last.unwrap();
        println!(
            "{{\"variant\": \"{name}\", \"steps\": {}, \"rejected\": {}, \"nfev\": {}, \"n_samples\": {}, \"wall_s_min\": {:.6e}, \"wall_s_median\": {:.6e}, \"repeats\": {repeats}, \"rms_mesh_acc\": {:.10}, \"rms_axial_acc\": {:.10}}}",
            r.counters.steps, r.counters.rejected, r.counters.rhs_evaluations, r.samples, walls[0], walls[repeats / 2],
            r.rms_mesh_acceleration, r.rms_axial_acceleration
        );
    }
}
