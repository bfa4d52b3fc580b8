//! What the multibody tests share: the validated pair and `[multibody]` settings of a
//! case text.

use herringbone_core::Doc;
use herringbone_geometry::GearPair;
use herringbone_multibody::config::MultibodyConfig;

/// The validated pair and `[multibody]` settings of a case text.
pub fn inputs(text: &str) -> (GearPair, MultibodyConfig) {
    let doc = Doc::parse(text, "test.toml").unwrap();
    let pair = herringbone_geometry::case::from_doc(&doc).unwrap();
    let cfg = MultibodyConfig::from_doc(
        &doc,
        pair.operating.pinion_speed,
        pair.operating.load_torque,
        2.0 * pair.face_width + pair.groove_width,
    )
    .unwrap();
    (pair, cfg)
}
