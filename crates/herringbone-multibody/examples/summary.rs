//! Developer tool: run a case and print the summary on one line (for studies).
//! `cargo run -p herringbone-multibody --example summary -- CASE...`
//! A `[deviations]` section (grade or measured files) goes into the contact.
/// The validated pair and `[multibody]` settings of a case file's text.
fn inputs(
    text: &str,
    file: &str,
) -> herringbone_core::Result<(
    herringbone_geometry::GearPair,
    herringbone_multibody::config::MultibodyConfig,
    Option<herringbone_geometry::deviation::PairDeviations>,
)> {
    let doc = herringbone_core::Doc::parse(text, file)?;
    let pair = herringbone_geometry::case::from_doc(&doc)?;
    let cfg = herringbone_multibody::config::MultibodyConfig::from_doc(
        &doc,
        pair.operating.pinion_speed,
        pair.operating.load_torque,
        2.0 * pair.face_width + pair.groove_width,
    )?;
    let dev = herringbone_geometry::deviation::case::resolve_doc(&doc, Some(&pair))?
        .map(|d| d.deviations);
    Ok((pair, cfg, dev))
}

fn main() {
    for path in std::env::args().skip(1) {
        let text = std::fs::read_to_string(&path).unwrap();
        let run = inputs(&text, &path).and_then(|(pair, cfg, dev)| {
            herringbone_multibody::simulate_with(&pair, &cfg, dev.as_ref(), |_, _| {})
        });
        match run {
            Ok(sim) => {
                let s = &sim.summary;
                println!(
                    "{path}: peak {:.1} N | st1 {:?} st2 {:?} | speed {:.2}..{:.2} (range {:.2}) | force {:.1}..{:.1} (range {:.1}) sep {:.4} | Fa half mean {:.3} peak {:.3} resultant {:.4} ({:.3} %) | Ft {:.2} Fn {:.2} | steps {} wall {:.2} s",
                    s.startup_peak_mesh_force_n, sim.stages.stage1_end_s, sim.stages.stage2_end_s,
                    s.steady_speed_min_deg_s, s.steady_speed_max_deg_s,
                    s.steady_speed_max_deg_s - s.steady_speed_min_deg_s,
                    s.steady_mesh_force_min_n, s.steady_mesh_force_max_n,
                    s.steady_mesh_force_max_n - s.steady_mesh_force_min_n,
                    s.separated_fraction,
                    s.mean_axial_force_per_half_n, s.peak_axial_force_per_half_n,
                    s.mean_axial_resultant_n,
                    100.0 * s.mean_axial_resultant_n.abs() / s.peak_axial_force_per_half_n.max(1e-300),
                    s.mean_tangential_force_n, s.mean_normal_force_n,
                    s.steps, s.wall_time_s
                );
            }
            Err(e) => println!("{path}: error {e}"),
        }
    }
}
