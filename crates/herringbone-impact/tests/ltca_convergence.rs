//! q_s from the load sharing averaged over the impact converges with the LTCA's
//! resolution (the first-loaded-position reading does not; see sharing.rs).

use herringbone_impact::*;

const CASE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

fn run(positions: usize, slices: usize, definition: &str) -> ImpactAnalysis {
    let text = format!(
        "{CASE}\n[stiffness]\npositions = {positions}\nslices = {slices}\n\
         [impact]\ncompliance_definition = \"{definition}\"\n"
    );
    let doc = herringbone_core::Doc::parse(&text, "paper000").unwrap();
    let pair = herringbone_geometry::from_doc(&doc).unwrap();
    let st = herringbone_contact::StiffnessSettings::from_doc(&doc).unwrap();
    let opts = options_from_doc(&doc).unwrap();
    let cycle = herringbone_contact::mesh_cycle(&pair, &st).unwrap();
    analyse_cycle(&pair, Some(&cycle), &st, &opts).unwrap()
}

fn force(a: &ImpactAnalysis) -> f64 {
    a.halves[a.governing_half()].result.force
}

#[test]
fn impact_mean_force_converges_64x32_to_128x64_first_loaded_does_not() {
    let mut rows = Vec::new();
    for (n, m) in [(64, 24), (64, 32), (64, 48), (128, 64), (256, 48)] {
        let a = run(n, m, "impact_mean");
        let b = run(n, m, "first_loaded");
        let w = a.halves[0].state.impact_window.unwrap();
        eprintln!(
            "{n}x{m}: impact_mean F {:.1} N F_lit {:.1} N L {:.5} w {:.4} it {} | first_loaded F {:.1} N",
            force(&a),
            a.halves[a.governing_half()].result.force_literature,
            w.mean_share,
            w.width,
            w.iterations,
            force(&b)
        );
        rows.push((force(&a), force(&b)));
    }
    let (coarse, fine) = (rows[1].0, rows[3].0);
    // 2 %: the brief's convergence tolerance; measured 0.7 %: L̄_s agrees to 0.2 %, the rest is
    // δ_n, read at the first loaded position, which moves with the position step).
    assert!((coarse - fine).abs() < 0.02 * fine, "{coarse} vs {fine}");
    // The old reading moves by far more between the same resolutions (its L_s is one
    // corner slice's share): shown so the reason for the default stays checked.
    let (oc, of) = (rows[1].1, rows[3].1);
    assert!((oc - of).abs() > 0.1 * of, "{oc} vs {of}");
}
