//! Start-up run of paper 002's pair with 0.2 mm backlash (the hardest of the study:
//! longest bouncing). `short`: the first 0.1 s (ramps, impacts); `full`: the whole
//! 0.5 s at 10,000 output steps, the figure the issue asks to be under 10 s;
//! `bushing_full_0.5s`: the same on bushing bearings (14 states); `paper001_0.2s`:
//! paper 001's bearing-force run (examples/paper001_multibody.toml).
//! Run: cargo bench -p herringbone-multibody -- --quick

use criterion::{criterion_group, criterion_main, Criterion};

fn case(end: f64, steps: usize) -> String {
    let path = format!(
        "{}/../../examples/paper002_startup_backlash_0.2.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path)
        .unwrap()
        .replace("end_time_s = 0.5", &format!("end_time_s = {end}"))
        .replace("output_steps = 10000", &format!("output_steps = {steps}"))
}

/// The validated pair and `[multibody]` settings of a case file's text.
fn inputs(
    text: &str,
    file: &str,
) -> herringbone_core::Result<(
    herringbone_geometry::GearPair,
    herringbone_multibody::config::MultibodyConfig,
)> {
    let doc = herringbone_core::Doc::parse(text, file)?;
    let pair = herringbone_geometry::case::from_doc(&doc)?;
    let cfg = herringbone_multibody::config::MultibodyConfig::from_doc(
        &doc,
        pair.operating.pinion_speed,
        pair.operating.load_torque,
        2.0 * pair.face_width + pair.groove_width,
    )?;
    Ok((pair, cfg))
}

fn bench(c: &mut Criterion) {
    let short = inputs(&case(0.1, 2000), "bench").unwrap();
    let full_text = case(0.5, 10_000);
    let full = inputs(&full_text, "bench").unwrap();
    let bushing = inputs(
        &full_text.replace("support = \"revolute\"", "support = \"bushing\""),
        "bench",
    )
    .unwrap();
    let p001 = std::fs::read_to_string(format!(
        "{}/../../examples/paper001_multibody.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let p001 = inputs(&p001, "bench").unwrap();
    let mut g = c.benchmark_group("multibody_startup_backlash_0.2mm");
    g.sample_size(10);
    g.bench_function("short_0.1s", |b| {
        b.iter(|| {
            herringbone_multibody::simulate(&short.0, &short.1, |_, _| {})
                .unwrap()
                .summary
                .steps
        })
    });
    g.bench_function("full_0.5s", |b| {
        b.iter(|| {
            herringbone_multibody::simulate(&full.0, &full.1, |_, _| {})
                .unwrap()
                .summary
                .steps
        })
    });
    for (name, text) in [("bushing_full_0.5s", &bushing), ("paper001_0.2s", &p001)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                herringbone_multibody::simulate(&text.0, &text.1, |_, _| {})
                    .unwrap()
                    .summary
                    .steps
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
