//! Manufacturing deviations over paper 000's hunting period (17/44 teeth, 748
//! mesh cycles, examples/paper000_marine_17x44.toml, default LTCA 64 positions ×
//! 48 slices): the per-sample LTCA over the window (`PeriodModel::evaluate`,
//! the ideal cycle factored once) and one 12-DOF run over the whole window
//! (748 kept cycles, the example's DP54 rtol 1e-6, and fixed-step RK4).
//!
//! `cargo bench -p herringbone-dynamics --bench deviations`; numbers in
//! docs/performance.md ("Deviations over the hunting period").

use criterion::{criterion_group, criterion_main, Criterion};
use herringbone_dynamics::sim::run_record;
use std::hint::black_box;

#[path = "common/hunting.rs"]
mod hunting;

fn bench(c: &mut Criterion) {
    let hunting::Hunting {
        model,
        dev,
        period,
        m12,
        dp54,
        rk4,
    } = hunting::setup();
    let mut g = c.benchmark_group("deviations_paper000_748");
    g.sample_size(10);
    let mut out = period.clone();
    g.bench_function("ltca_window_evaluate", |b| {
        b.iter(|| {
            model.evaluate_into(black_box(&dev), 748, &mut out).unwrap();
            black_box(out.halves[0].loaded_te[0])
        })
    });
    g.bench_function("twelve_dof_window_dp54", |b| {
        b.iter(|| {
            let mut m = m12.clone();
            black_box(run_record(&mut m, black_box(&dp54)).unwrap().0.time_s.len())
        })
    });
    g.bench_function("twelve_dof_window_rk4", |b| {
        b.iter(|| {
            let mut m = m12.clone();
            black_box(run_record(&mut m, black_box(&rk4)).unwrap().0.time_s.len())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
