//! The 12-DOF timing case of ../shared/bench (params.json via
//! examples/bench_12dof_lumped.toml): one solve = static initial state,
//! integration over 300 mesh cycles, 20 000 samples, RMS — what c_12dof.c times.
//!
//! `cargo bench -p herringbone-dynamics --bench bench_12dof`; the ratios against
//! C and SciPy come from scripts/bench_vs_reference.sh (same run, same machine).

use criterion::{criterion_group, criterion_main, Criterion};
use herringbone_dynamics::settings::DynamicsSettings;
use herringbone_dynamics::sim::{run_rms, Atol, Method, RunSettings};
use herringbone_dynamics::twelve::Model12;
use std::hint::black_box;

const CASE: &str = include_str!("../../../examples/bench_12dof_lumped.toml");

fn bench(c: &mut Criterion) {
    let p = DynamicsSettings::from_case(CASE, "bench_12dof_lumped.toml")
        .unwrap()
        .params12(None, &Default::default())
        .unwrap();
    let model = Model12::new(p).unwrap();
    let rk4 = RunSettings {
        method: Method::Rk4 {
            steps_per_period: 200,
        },
        ..RunSettings::default()
    };
    let dp54 = RunSettings {
        method: Method::Dp54 {
            rtol: 1e-6,
            atol: Atol::Scale(1e-12),
        },
        ..RunSettings::default()
    };
    let mut g = c.benchmark_group("bench_12dof");
    g.sample_size(20);
    g.bench_function("rust_rk4", |b| {
        b.iter(|| {
            let mut m = model.clone();
            black_box(run_rms(&mut m, black_box(&rk4)).unwrap())
        })
    });
    g.bench_function("rust_dp54", |b| {
        b.iter(|| {
            let mut m = model.clone();
            black_box(run_rms(&mut m, black_box(&dp54)).unwrap())
        })
    });
    // The same solves landing on the switching instants (run.locate_switching).
    for (name, base) in [("rust_rk4_located", &rk4), ("rust_dp54_located", &dp54)] {
        let s = RunSettings {
            locate_switching: true,
            ..base.clone()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut m = model.clone();
                black_box(run_rms(&mut m, black_box(&s)).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
