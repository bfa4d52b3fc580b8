//! Developer tool: trace the BDF step by step for a case (step size, order,
//! rejections), to diagnose step-size collapse. `cargo run -p herringbone-multibody
//! --example trace -- CASE [t_from] [t_to]`.
use herringbone_ode::bdf::Bdf;
use herringbone_ode::OdeSystem;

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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).unwrap();
    let from: f64 = args.get(2).map_or(0.0, |s| s.parse().unwrap());
    let to: f64 = args.get(3).map_or(f64::INFINITY, |s| s.parse().unwrap());
    let (pair, cfg) = inputs(&text, &args[1]).unwrap();
    let mut su = herringbone_multibody::setup(&pair, &cfg).unwrap();
    let n = su.model.dim();
    let mut bdf = Bdf::new(n, su.options.clone()).unwrap();
    let y0 = su.model.initial_state();
    bdf.init(&mut su.model, 0.0, &y0).unwrap();
    let end = cfg.end_time.min(to);
    let mut last = bdf.stats();
    let mut i = 0u64;
    while bdf.t() < end {
        if let Err(e) = bdf.step(&mut su.model, end) {
            println!("error: {e}");
            break;
        }
        let s = bdf.stats();
        i += 1;
        if bdf.t() >= from {
            let y = bdf.y();
            let (bs, f) = su.model.contact_forces(bdf.t(), y, None);
            println!(
                "{i} t={:.7e} h={:.3e} k={} rej={} nf={} jac={} e={:.4e} T2={:.3e} F2=({:.2e},{:.2e}) d1=({:.2e},{:.2e}) w2={:.4}",
                bdf.t(), bdf.step_size(), bdf.order(),
                s.error_rejections - last.error_rejections,
                s.newton_failures - last.newton_failures,
                s.jacobian_evaluations - last.jacobian_evaluations,
                y[0], f.torque[1], f.force[1][0], f.force[1][1], bs.disp[0][0], bs.disp[0][1], bs.speed[1]
            );
        }
        last = s;
        if i > 300000 {
            break;
        }
    }
    println!("{:?}", bdf.stats());
}
