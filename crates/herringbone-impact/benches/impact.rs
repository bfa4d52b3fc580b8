//! Cost of one half's mesh-in impact (corner contact + energy balance) and of filling
//! the 256-point excitation table. The LTCA that supplies the mesh-in state is
//! benchmarked in herringbone-contact.

use criterion::{criterion_group, criterion_main, Criterion};
use herringbone_impact::{corner_contact, impact, CornerGeometry, HalfSinePulse, ImpactInputs};
use std::hint::black_box;

fn paper_geometry() -> CornerGeometry {
    let mt = 6.0e-3 / 24.43f64.to_radians().cos();
    let at = 20f64.to_radians();
    CornerGeometry::new(
        17.0 * mt / 2.0 * at.cos(),
        44.0 * mt / 2.0 * at.cos(),
        44.0 * mt / 2.0 + 6.0e-3,
        61.0 * mt / 2.0,
        at,
    )
    .expect("paper 000 geometry is valid")
}

fn bench(c: &mut Criterion) {
    let g = paper_geometry();
    c.bench_function("corner_contact_and_impact", |b| {
        b.iter(|| {
            let cc = corner_contact(&g, black_box(2.3e-6)).expect("valid deflection");
            let v = cc.impact_velocity(&g, 209.44);
            impact(&ImpactInputs {
                inertia_pinion: 0.065,
                inertia_gear: 3.70,
                base_radius_pinion: g.base_radius_pinion,
                instantaneous_base_radius_gear: cc.instantaneous_base_radius_gear,
                impact_velocity: v,
                compliance_impacting_pair: 2.35e-8,
                compliance_other_pairs: 6.8e-10,
                theta: cc.theta,
            })
            .expect("valid inputs")
        })
    });
    let p = HalfSinePulse::new(5321.0, 2.24e-3, 1.765e-3).expect("valid pulse");
    let mut out = vec![0.0; 256];
    c.bench_function("fill_table_256", |b| {
        b.iter(|| p.fill_table(black_box(&mut out)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
