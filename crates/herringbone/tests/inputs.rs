//! `Inputs::from_case`: one validation of the whole case.

use herringbone::{Case, Inputs};

const MARINE: &str = include_str!("../../../examples/paper000_marine_17x44.toml");

fn case(text: String) -> Case {
    Case {
        text,
        file: "case.toml".into(),
    }
}

#[test]
fn the_built_in_example_validates_with_a_pair() {
    let i = Inputs::from_case(&Case::builtin()).unwrap();
    let p = i.pair().unwrap();
    assert_eq!((p.pinion.teeth, p.gear.teeth), (17, 44));
    assert!(i.multibody.is_none());
}

#[test]
fn independent_problems_are_reported_together() {
    // One bad key in [pair] and one in [stiffness]: independent sections, so both
    // are reported, one per line, and the error is still an input error (exit 2).
    let text = MARINE.replace("helix_angle_deg = 24.43", "helix_angle_deg = 95.0")
        + "\n[stiffness]\nslices = 0\n";
    assert!(
        text.contains("helix_angle_deg = 95.0"),
        "the example changed"
    );
    let e = Inputs::from_case(&case(text)).unwrap_err();
    assert!(e.is_input());
    let msg = e.to_string();
    assert_eq!(msg.lines().count(), 2, "{msg}");
    assert!(msg.contains("pair.helix_angle_deg = 95"), "{msg}");
    assert!(msg.contains("stiffness.slices = 0"), "{msg}");
}

#[test]
fn a_misspelt_key_keeps_its_position_and_suggestion() {
    let text = MARINE.replace("[operating]", "[operating]\npinion_sped_rpm = 1.0");
    let msg = Inputs::from_case(&case(text)).unwrap_err().to_string();
    assert!(msg.starts_with("case.toml:"), "{msg}");
    assert!(msg.contains("did you mean `pinion_speed_rpm`"), "{msg}");
}

#[test]
fn a_case_without_a_pair_fails_only_where_a_pair_is_needed() {
    let lumped = include_str!("../../../examples/bench_12dof_lumped.toml");
    let i = Inputs::from_case(&case(lumped.to_string())).unwrap();
    assert!(i.pair.is_none());
    let e = i.pair().unwrap_err().to_string();
    assert_eq!(e, "pair = <missing>: the case needs a [pair] section");
}
