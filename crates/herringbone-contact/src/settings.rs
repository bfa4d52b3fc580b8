//! The `[stiffness]` section of a case file: resolution, contact and coupling
//! models, gear-body model, stagger, misalignment per half and micro-geometry.
//! Every key is documented in docs/config.md.

use crate::compliance::ContactLaw;
use herringbone_core::{check, Doc, Error, Result};
use serde::Deserialize;

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct HalfRaw {
    lead_slope_deviation_um: Option<f64>,
    axis_misalignment_urad: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct ModRaw {
    pinion_tip_relief_um: Option<f64>,
    pinion_tip_relief_start_diameter_mm: Option<f64>,
    gear_tip_relief_um: Option<f64>,
    gear_tip_relief_start_diameter_mm: Option<f64>,
    lead_crowning_um: Option<f64>,
    profile_slope_um: Option<f64>,
    lead_slope_um: Option<f64>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct StiffnessRaw {
    positions: Option<f64>,
    slices: Option<f64>,
    contact_law: Option<String>,
    face_coupling: Option<String>,
    coupling_length_mm: Option<f64>,
    engagement_outside_path: Option<bool>,
    plane_strain: Option<bool>,
    stagger: Option<f64>,
    load_torque_nm: Option<f64>,
    pinion_rim_thickness_mm: Option<f64>,
    gear_rim_thickness_mm: Option<f64>,
    pinion_web_thickness_mm: Option<f64>,
    gear_web_thickness_mm: Option<f64>,
    left: Option<HalfRaw>,
    right: Option<HalfRaw>,
    modification: Option<ModRaw>,
}

#[derive(Debug, Deserialize)]
struct View {
    stiffness: Option<StiffnessRaw>,
}

/// How adjacent slices of a tooth are coupled along the face width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaceCoupling {
    /// Independent slices (the classical uncoupled slicing method).
    None,
    /// Winkler foundation with a Pasternak shear layer (Ajmi & Velex 2005); the
    /// coupling length λ (m) per gear, `None` = the default from the tooth depth.
    Pasternak { length: Option<f64> },
}

/// Misalignment of one helical half, in its plane of action.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HalfMisalignment {
    /// Lead slope deviation f_Hβ over the face width (m); positive opens the gap
    /// towards the groove-side end (z = b).
    pub lead_slope_deviation: f64,
    /// Axis misalignment in the plane of action (rad), same sign convention.
    pub axis_misalignment: f64,
}

/// Flank modifications (both halves alike), amounts normal to the flank (m).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Modification {
    pub pinion_tip_relief: f64,
    /// Radius where the pinion tip relief starts (m); `None`: default.
    pub pinion_tip_relief_start_radius: Option<f64>,
    pub gear_tip_relief: f64,
    pub gear_tip_relief_start_radius: Option<f64>,
    /// Lead crowning C_β, both gears together (m), parabolic across the face.
    pub lead_crowning: f64,
    /// Profile slope f_Hα over the path of contact (m), positive relieves the pinion tip.
    pub profile_slope: f64,
    /// Lead slope f_Hβ over the face width (m).
    pub lead_slope: f64,
}

/// Everything the LTCA needs besides the gear pair.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessSettings {
    /// Mesh positions per mesh cycle.
    pub positions: usize,
    /// Slices per face width of one half.
    pub slices: usize,
    pub contact_law: ContactLaw,
    pub face_coupling: FaceCoupling,
    /// Loaded teeth may touch outside the theoretical path (corner contact).
    pub engagement_outside_path: bool,
    /// Plane strain (E/(1 − ν²)) in the beam terms.
    pub plane_strain: bool,
    /// Phase shift of the right half, fraction of a transverse base pitch.
    pub stagger: f64,
    /// Load torque on the driven gear (N m); `None` = `operating.load_torque_nm`.
    pub load_torque: Option<f64>,
    /// Rim thickness s_R (m) of [pinion, gear]: the body is a rim clamped at its
    /// inner surface (paper 001's model without hub); `None`: the body reaches the bore.
    pub rim_thickness: [Option<f64>; 2],
    /// Web thickness b_s (m) of [pinion, gear], for ISO 6336's C_R.
    pub web_thickness: [Option<f64>; 2],
    /// [left, right].
    pub misalignment: [HalfMisalignment; 2],
    pub modification: Modification,
}

impl Default for StiffnessSettings {
    fn default() -> Self {
        StiffnessSettings {
            positions: 64,
            slices: 48,
            contact_law: ContactLaw::Weber,
            face_coupling: FaceCoupling::Pasternak { length: None },
            engagement_outside_path: true,
            plane_strain: true,
            stagger: 0.0,
            load_torque: None,
            rim_thickness: [None, None],
            web_thickness: [None, None],
            misalignment: [HalfMisalignment::default(); 2],
            modification: Modification::default(),
        }
    }
}

fn um(key: &str, v: Option<f64>) -> Result<f64> {
    match v {
        Some(x) => Ok(check(key, x).finite()? * 1e-6),
        None => Ok(0.0),
    }
}

fn amount(key: &str, v: Option<f64>) -> Result<f64> {
    match v {
        Some(x) => Ok(check(key, x).non_negative()? * 1e-6),
        None => Ok(0.0),
    }
}

impl StiffnessSettings {
    /// Read `[stiffness]` from the whole case text (absent: defaults).
    pub fn from_case(text: &str, file: &str) -> Result<Self> {
        Self::from_doc(&Doc::parse(text, file)?)
    }

    /// Read `[stiffness]` from a parsed case (absent: defaults).
    pub fn from_doc(doc: &Doc) -> Result<Self> {
        let view: View = doc.view()?;
        let raw = view.stiffness.unwrap_or_default();
        let mut s = StiffnessSettings::default();
        if let Some(v) = raw.positions {
            s.positions = check("stiffness.positions", v).integer_in(4, 4096)? as usize;
        }
        if let Some(v) = raw.slices {
            s.slices = check("stiffness.slices", v).integer_in(1, 1000)? as usize;
        }
        if let Some(law) = raw.contact_law.as_deref() {
            s.contact_law = match law {
                "weber" => ContactLaw::Weber,
                "linear" => ContactLaw::Linear,
                other => {
                    return Err(Error::input(
                        "stiffness.contact_law",
                        format!("\"{other}\""),
                        "must be \"weber\" or \"linear\"",
                    ))
                }
            };
        }
        let length = match raw.coupling_length_mm {
            Some(v) => Some(check("stiffness.coupling_length_mm", v).positive()? * 1e-3),
            None => None,
        };
        s.face_coupling = match raw.face_coupling.as_deref() {
            None | Some("pasternak") => FaceCoupling::Pasternak { length },
            Some("none") => FaceCoupling::None,
            Some(other) => {
                return Err(Error::input(
                    "stiffness.face_coupling",
                    format!("\"{other}\""),
                    "must be \"pasternak\" or \"none\"",
                ))
            }
        };
        if let Some(b) = raw.engagement_outside_path {
            s.engagement_outside_path = b;
        }
        if let Some(b) = raw.plane_strain {
            s.plane_strain = b;
        }
        if let Some(v) = raw.stagger {
            s.stagger = check("stiffness.stagger", v).in_closed_open(-1.0, 1.0)?;
        }
        if let Some(v) = raw.load_torque_nm {
            s.load_torque = Some(check("stiffness.load_torque_nm", v).positive()?);
        }
        for (i, (rim, web, name)) in [
            (
                raw.pinion_rim_thickness_mm,
                raw.pinion_web_thickness_mm,
                "pinion",
            ),
            (raw.gear_rim_thickness_mm, raw.gear_web_thickness_mm, "gear"),
        ]
        .into_iter()
        .enumerate()
        {
            if let Some(v) = rim {
                s.rim_thickness[i] = Some(
                    check(&format!("stiffness.{name}_rim_thickness_mm"), v).positive()? * 1e-3,
                );
            }
            if let Some(v) = web {
                s.web_thickness[i] = Some(
                    check(&format!("stiffness.{name}_web_thickness_mm"), v).positive()? * 1e-3,
                );
            }
        }
        for (i, (half, name)) in [(raw.left, "left"), (raw.right, "right")]
            .into_iter()
            .enumerate()
        {
            if let Some(h) = half {
                s.misalignment[i] = HalfMisalignment {
                    lead_slope_deviation: um(
                        &format!("stiffness.{name}.lead_slope_deviation_um"),
                        h.lead_slope_deviation_um,
                    )?,
                    axis_misalignment: um(
                        &format!("stiffness.{name}.axis_misalignment_urad"),
                        h.axis_misalignment_urad,
                    )?,
                };
            }
        }
        if let Some(m) = raw.modification {
            let radius = |key: &str, v: Option<f64>| -> Result<Option<f64>> {
                match v {
                    Some(d) => Ok(Some(check(key, d).positive()? * 0.5e-3)),
                    None => Ok(None),
                }
            };
            s.modification = Modification {
                pinion_tip_relief: amount(
                    "stiffness.modification.pinion_tip_relief_um",
                    m.pinion_tip_relief_um,
                )?,
                pinion_tip_relief_start_radius: radius(
                    "stiffness.modification.pinion_tip_relief_start_diameter_mm",
                    m.pinion_tip_relief_start_diameter_mm,
                )?,
                gear_tip_relief: amount(
                    "stiffness.modification.gear_tip_relief_um",
                    m.gear_tip_relief_um,
                )?,
                gear_tip_relief_start_radius: radius(
                    "stiffness.modification.gear_tip_relief_start_diameter_mm",
                    m.gear_tip_relief_start_diameter_mm,
                )?,
                lead_crowning: amount(
                    "stiffness.modification.lead_crowning_um",
                    m.lead_crowning_um,
                )?,
                profile_slope: um(
                    "stiffness.modification.profile_slope_um",
                    m.profile_slope_um,
                )?,
                lead_slope: um("stiffness.modification.lead_slope_um", m.lead_slope_um)?,
            };
        }
        Ok(s)
    }

    /// Check the resolution (also used for command-line overrides).
    pub fn validate(&self) -> Result<()> {
        check("stiffness.positions", self.positions as f64).integer_in(4, 4096)?;
        check("stiffness.slices", self.slices as f64).integer_in(1, 1000)?;
        Ok(())
    }
}
