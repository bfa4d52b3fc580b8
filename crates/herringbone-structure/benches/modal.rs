//! Housing-stage kernels on a generated solid (no Gmsh needed): a steel
//! cantilever beam 0.6 × 0.1 × 0.1 m of 12 × 3 × 3 cubes split into tet10
//! elements (1225 nodes; clamped at x = 0, a distributing bearing reference on
//! the x = 0.6 face), i.e. 3 459 free DOFs plus the reference point.
//!
//! * `assemble_k_m`: DOF map, couplings and the parallel assembly of K and M
//!   (`Housing::build`);
//! * `lanczos_20_modes`: factorisation of K − σM and shift-invert Lanczos for
//!   the lowest 20 modes (`eigen::lowest_modes`, tol 1e-10);
//! * `superposition_5_modes_4000_steps`: the exact-discretisation (ZOH/FOH
//!   propagator) modal response of 5 modes to three force channels sampled at
//!   20 kHz for 0.2 s, with one output channel per direction.

use criterion::{criterion_group, criterion_main, Criterion};
use herringbone_structure::eigen::{lowest_modes, EigenOptions};
use herringbone_structure::housing::{box_mesh, Coupling, Housing};
use herringbone_structure::response::ModalBasis;
use herringbone_structure::tet::{Material, TetKind};
use std::hint::black_box;

const STEEL: Material = Material {
    youngs_modulus: 210e9,
    poisson_ratio: 0.3,
    density: 7850.0,
};

fn build() -> Housing {
    let mesh = box_mesh(TetKind::Tet10, [0.6, 0.1, 0.1], 12, 3, 3);
    Housing::build(
        mesh,
        STEEL,
        &["x0".to_string()],
        &[("x1".to_string(), Coupling::Distributing)],
    )
    .expect("box mesh is valid")
}

fn bench(c: &mut Criterion) {
    let housing = build();
    eprintln!(
        "bench model: {} nodes, {} elements, {} DOFs, nnz(K) = {}",
        housing.mesh.nodes.len(),
        housing.mesh.element_count(),
        housing.map.n,
        housing.k.nnz()
    );
    let opts = EigenOptions {
        modes: 20,
        ..Default::default()
    };
    let modes = lowest_modes(&housing.k, &housing.m, &opts).expect("modes");
    eprintln!(
        "f1 = {:.1} Hz, f20 = {:.1} Hz, {} Lanczos steps",
        modes.frequency_hz(0),
        modes.frequency_hz(19),
        modes.lanczos_steps
    );

    let mut g = c.benchmark_group("structure");
    g.sample_size(10);
    g.bench_function("assemble_k_m", |b| b.iter(|| black_box(build()).map.n));
    g.bench_function("lanczos_20_modes", |b| {
        b.iter(|| {
            lowest_modes(black_box(&housing.k), black_box(&housing.m), &opts)
                .expect("modes")
                .eigenvalues[19]
        })
    });

    // Reduced model of the first 5 modes: force in x, y, z at the bearing
    // reference, displacement observed there.
    let nm = 5;
    let row_dot = |rows: &[herringbone_structure::sparse::Term], k: usize| -> f64 {
        let phi = modes.vector(k);
        rows.iter().map(|t| t.coef * phi[t.dof as usize]).sum()
    };
    let rows = &housing.bearings[0].rows;
    let chan: Vec<Vec<f64>> = (0..3)
        .map(|d| (0..nm).map(|k| row_dot(&rows[d], k)).collect())
        .collect();
    let basis = ModalBasis {
        omega: (0..nm).map(|k| modes.eigenvalues[k].sqrt()).collect(),
        zeta: vec![0.02; nm],
        inputs: chan.clone(),
        outputs: chan,
        residual: Vec::new(),
    };
    let dt = 5e-5;
    let nt = 4000;
    let fm = 516.7;
    let forces: Vec<Vec<f64>> = (0..3)
        .map(|d| {
            (0..nt)
                .map(|j| {
                    let t = j as f64 * dt;
                    1000.0 * (1.0 + 0.1 * (2.0 * std::f64::consts::PI * fm * t + d as f64).sin())
                })
                .collect()
        })
        .collect();
    g.bench_function("superposition_5_modes_4000_steps", |b| {
        b.iter(|| basis.time_response(black_box(&forces), dt).u[0][nt - 1])
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
