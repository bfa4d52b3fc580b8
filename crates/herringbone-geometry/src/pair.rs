//! The validated gear pair: both gears' circles, the working centre distance and
//! pressure angle, backlash, contact ratios, the path of contact and the nominal forces.
//!
//! Equations (ISO 21771:2007, normal system; sign conventions of DIN 3960):
//!
//! | quantity | equation |
//! |---|---|
//! | transverse module | m_t = m_n / cos β |
//! | transverse pressure angle | tan α_t = tan α_n / cos β |
//! | base helix angle | sin β_b = sin β cos α_n  (⇔ tan β_b = tan β cos α_t) |
//! | reference / base radius | r = z m_t / 2, r_b = r cos α_t |
//! | tip / root radius | r_a = r + m_n (h_a* + x), r_f = r − m_n (h_f* − x) |
//! | working pressure angle | inv α_wt = inv α_t + 2 (x₁ + x₂) tan α_n / (z₁ + z₂) |
//! | working centre distance | a_w = (r_b1 + r_b2) / cos α_wt |
//! | working pitch radius | r_w = r_b / cos α_wt |
//! | base pitches | p_bt = π m_t cos α_t, p_bn = π m_n cos α_n = p_bt cos β_b |
//! | transverse contact ratio | ε_α = [√(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_wt] / p_bt |
//! | overlap ratio | ε_β = b sin β / (π m_n) |
//! | tooth thickness at r_y | s_yt = 2 r_y [π/(2z) + 2 x tan α_n / z + inv α_t − inv α_yt], cos α_yt = r_b / r_y |
//! | normal thickness at r_y | s_yn = s_yt cos β_y, tan β_y = tan β r_y / r |
//!
//! Profile shift x is in the normal system: the rack is moved by x m_n (never x m_t),
//! which is why tan α_n (not tan α_t) appears in the thickness and inv α_wt.
//! Backlash is in [`crate::backlash`]; the rack-generated profiles in [`crate::profile`].

use crate::backlash;
use herringbone_core::involute::{inv, inv_inverse};
use herringbone_core::{input::fmt_num, Error, Result};
use std::f64::consts::PI;

/// Elastic and mass properties of a gear's material (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Poisson's ratio ν.
    pub poisson_ratio: f64,
    /// Density ρ (kg/m³).
    pub density: f64,
}

/// Alias used by the input specs.
pub type MaterialSpec = Material;

/// How the working centre distance is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CenterDistanceSpec {
    /// From the profile shifts, with zero backlash.
    FromProfileShifts,
    /// Given working centre distance a_w (m).
    Given(f64),
    /// The centre distance that gives this normal backlash j_bn (m).
    NormalBacklash(f64),
}

/// One gear as given (SI units, coefficients in multiples of m_n).
#[derive(Debug, Clone, PartialEq)]
pub struct GearSpec {
    pub teeth: u32,
    /// x (normal system).
    pub profile_shift: f64,
    /// h_a*.
    pub addendum_coefficient: f64,
    /// Given tip diameter d_a (m); overrides h_a* for the tip circle.
    pub tip_diameter: Option<f64>,
    /// h_f* (the rack's addendum, which cuts the root).
    pub dedendum_coefficient: f64,
    /// ρ_f* of the generating rack's tip.
    pub root_radius_coefficient: f64,
    /// Bore diameter (m), 0 for a solid blank.
    pub bore_diameter: f64,
    /// Polar moment of inertia (kg m²), else from geometry and density.
    pub polar_inertia: Option<f64>,
    /// Mass (kg), else from geometry and density.
    pub mass: Option<f64>,
    pub material: Material,
}

/// Operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingSpec {
    /// Pinion speed (rad/s).
    pub pinion_speed: f64,
    /// Load torque on the driven gear (N m).
    pub load_torque: f64,
}

/// Operating point of a validated pair (SI).
pub type Operating = OperatingSpec;

/// A gear pair as given (SI units); [`GearPair::new`] validates it.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSpec {
    /// m_n (m).
    pub normal_module: f64,
    /// α_n (rad).
    pub normal_pressure_angle: f64,
    /// β at the reference circle (rad), of each half.
    pub helix_angle: f64,
    /// Face width of each helical half (m).
    pub face_width: f64,
    /// Gap between the halves (m).
    pub groove_width: f64,
    pub center_distance: CenterDistanceSpec,
    pub pinion: GearSpec,
    pub gear: GearSpec,
    pub operating: OperatingSpec,
}

/// Which member of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Member {
    Pinion,
    Gear,
}

impl Member {
    /// The case-file section name.
    pub fn section(self) -> &'static str {
        match self {
            Member::Pinion => "pinion",
            Member::Gear => "gear",
        }
    }
}

/// One validated gear. Radii in m, angles in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    pub teeth: u32,
    /// x (normal system).
    pub profile_shift: f64,
    pub addendum_coefficient: f64,
    pub dedendum_coefficient: f64,
    pub root_radius_coefficient: f64,
    /// True if the tip circle was given (`tip_diameter_mm`) instead of from h_a*.
    pub tip_diameter_given: bool,
    /// m_n (m), copied so that a gear answers thickness questions on its own.
    pub normal_module: f64,
    /// α_n (rad).
    pub normal_pressure_angle: f64,
    /// α_t (rad).
    pub transverse_pressure_angle: f64,
    /// β (rad).
    pub helix_angle: f64,
    /// r = z m_t / 2.
    pub reference_radius: f64,
    /// r_b = r cos α_t.
    pub base_radius: f64,
    /// r_a.
    pub tip_radius: f64,
    /// r_f.
    pub root_radius: f64,
    /// r_w = r_b / cos α_wt.
    pub working_pitch_radius: f64,
    /// r_F: where the rack-generated fillet meets the involute (start of the usable
    /// involute; above ISO 21771's d_Ff/2 when the tooth is undercut).
    pub form_radius: f64,
    pub bore_radius: f64,
    /// kg (given or from geometry and density).
    pub mass: f64,
    /// kg m² about the axis (given or from geometry and density).
    pub polar_inertia: f64,
    /// True if mass / inertia came from the geometry.
    pub mass_from_geometry: bool,
    pub inertia_from_geometry: bool,
    pub material: Material,
}

impl Gear {
    /// d = 2 r.
    pub fn reference_diameter(&self) -> f64 {
        2.0 * self.reference_radius
    }
    pub fn base_diameter(&self) -> f64 {
        2.0 * self.base_radius
    }
    pub fn tip_diameter(&self) -> f64 {
        2.0 * self.tip_radius
    }
    pub fn root_diameter(&self) -> f64 {
        2.0 * self.root_radius
    }
    pub fn working_pitch_diameter(&self) -> f64 {
        2.0 * self.working_pitch_radius
    }
    /// m_t = m_n / cos β.
    pub fn transverse_module(&self) -> f64 {
        self.normal_module / self.helix_angle.cos()
    }

    /// Half the angle the tooth subtends at radius `r` on its involute (rad), measured
    /// from the tooth centreline: ψ = π/(2z) + 2 x tan α_n / z + inv α_t − inv α_y.
    /// Valid for r ≥ r_b (below the base circle the involute does not exist; r is
    /// clamped to r_b there).
    pub fn involute_half_angle(&self, r: f64) -> f64 {
        let z = self.teeth as f64;
        PI / (2.0 * z)
            + 2.0 * self.profile_shift * self.normal_pressure_angle.tan() / z
            + inv(self.transverse_pressure_angle)
            - involute_polar_angle(self.base_radius, r)
    }

    /// Transverse arc tooth thickness at radius `r` (m), on the involute.
    pub fn transverse_thickness_at_radius(&self, r: f64) -> f64 {
        2.0 * r * self.involute_half_angle(r)
    }

    /// Normal arc tooth thickness at radius `r` (m): s_yn = s_yt cos β_y,
    /// tan β_y = tan β r / r_ref.
    pub fn normal_thickness_at_radius(&self, r: f64) -> f64 {
        let beta_y = (self.helix_angle.tan() * r / self.reference_radius).atan();
        self.transverse_thickness_at_radius(r) * beta_y.cos()
    }

    /// Transverse thickness at the reference circle s_t = m_t (π/2 + 2 x tan α_n).
    pub fn transverse_reference_thickness(&self) -> f64 {
        self.transverse_module()
            * (PI / 2.0 + 2.0 * self.profile_shift * self.normal_pressure_angle.tan())
    }

    /// Normal thickness at the reference circle s_n = m_n (π/2 + 2 x tan α_n).
    pub fn normal_reference_thickness(&self) -> f64 {
        self.normal_module
            * (PI / 2.0 + 2.0 * self.profile_shift * self.normal_pressure_angle.tan())
    }

    /// Transverse base thickness s_bt = d_b (s_t / d + inv α_t) (arc on the base circle).
    pub fn transverse_base_thickness(&self) -> f64 {
        self.transverse_thickness_at_radius(self.base_radius)
    }

    /// Normal base thickness s_bn = s_bt cos β_b.
    pub fn normal_base_thickness(&self) -> f64 {
        let beta_b = (self.helix_angle.sin() * self.normal_pressure_angle.cos()).asin();
        self.transverse_base_thickness() * beta_b.cos()
    }

    /// Normal arc tooth thickness at the tip circle (m).
    pub fn tip_normal_thickness(&self) -> f64 {
        self.normal_thickness_at_radius(self.tip_radius)
    }

    /// The radius where the two involutes of a tooth meet (pointed tip).
    pub fn pointed_tip_radius(&self) -> f64 {
        let z = self.teeth as f64;
        let y = PI / (2.0 * z)
            + 2.0 * self.profile_shift * self.normal_pressure_angle.tan() / z
            + inv(self.transverse_pressure_angle);
        self.base_radius / inv_inverse(y.max(0.0)).cos()
    }

    /// Height of the generating rack's straight flank below its datum line,
    /// h_FfP = h_fP − ρ_fP (1 − sin α_n) (m).
    pub fn rack_form_height(&self) -> f64 {
        self.normal_module
            * (self.dedendum_coefficient
                - self.root_radius_coefficient * (1.0 - self.normal_pressure_angle.sin()))
    }

    /// Distance, along the line of action from this gear's tangent point, of the
    /// lowest involute point the rack's straight flank generates:
    /// r sin α_t − (h_FfP − x m_n) / sin α_t. Negative means undercut.
    pub fn generated_form_roll_length(&self) -> f64 {
        let sa = self.transverse_pressure_angle.sin();
        self.reference_radius * sa
            - (self.rack_form_height() - self.profile_shift * self.normal_module) / sa
    }

    /// True if the rack's tip undercuts the involute (the straight flank reaches
    /// below the interference point).
    pub fn is_undercut(&self) -> bool {
        self.generated_form_roll_length() < 0.0
    }

    /// Smallest profile shift without undercut:
    /// x_min = h_FfP / m_n − z sin² α_t / (2 cos β).
    pub fn min_profile_shift_without_undercut(&self) -> f64 {
        let z = self.teeth as f64;
        self.rack_form_height() / self.normal_module
            - z * self.transverse_pressure_angle.sin().powi(2) / (2.0 * self.helix_angle.cos())
    }

    /// Generated form radius r_Ff: where the involute the rack generates starts
    /// (ISO 21771 d_Ff/2 = √(r_b² + (r sin α_t − (h_FfP − x m_n)/sin α_t)²)). For an
    /// undercut gear the usable involute starts higher, where the trochoid cuts it:
    /// see [`crate::profile::ToothProfile::form_radius`].
    pub fn generated_form_radius(&self) -> f64 {
        let g = self.generated_form_roll_length().max(0.0);
        (self.base_radius * self.base_radius + g * g).sqrt()
    }
}

/// The involute polar angle inv α_y at radius r of an involute with base radius r_b:
/// the angle between the involute's start on the base circle and its point at r
/// (rad). Clamped to 0 for r ≤ r_b.
pub fn involute_polar_angle(base_radius: f64, r: f64) -> f64 {
    if r <= base_radius {
        return 0.0;
    }
    // tan α_y = √(r² − r_b²)/r_b, written without acos to keep precision near r_b.
    let t = ((r - base_radius) * (r + base_radius)).sqrt() / base_radius;
    t - t.atan()
}

/// Limit points of the path of contact on the line of action, as distances from
/// the pinion's tangent point T₁ towards T₂ (m), for the pinion driving.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PathOfContact {
    /// T₁T₂ = a_w sin α_wt.
    pub line_of_action_length: f64,
    /// A: start of contact (the gear's tip circle), T₁A = T₁T₂ − √(r_a2² − r_b2²).
    pub start: f64,
    /// B: start of single contact in the transverse plane, T₁B = T₁E − p_bt.
    pub inner_single_point: f64,
    /// C: pitch point, T₁C = r_b1 tan α_wt.
    pub pitch_point: f64,
    /// D: end of single contact in the transverse plane, T₁D = T₁A + p_bt.
    pub outer_single_point: f64,
    /// E: end of contact (the pinion's tip circle), T₁E = √(r_a1² − r_b1²).
    pub end: f64,
}

impl PathOfContact {
    /// g_α = AE.
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
}

/// Nominal forces of the whole herringbone pair at the reference circle (ISO 6336).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalForces {
    /// F_t = 2 T₂ / d₂ (= 2 T₁ / d₁), both halves together (N).
    pub tangential: f64,
    /// F_r = F_t tan α_n / cos β (N).
    pub radial: f64,
    /// Axial force of one half, carrying F_t / 2: F_a = (F_t / 2) tan β (N).
    pub axial_per_half: f64,
    /// F_t tan β: the axial force a single helical gear carrying the whole F_t would
    /// have (paper 002's Table 3 "F_a").
    pub axial_single_helical: f64,
    /// F_n = F_t / (cos α_n cos β), both halves together (N).
    pub normal: f64,
}

/// A contact line on the plane of action of one helical half, clipped to the
/// rectangle g_α × b: from (s₀, z₀) to (s₁, z₁), s along the path of contact from A
/// (transverse, m), z across the face from the mesh-in side (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLine {
    /// Index of the tooth pair, 0 = the one that entered last.
    pub pair_index: usize,
    pub s0: f64,
    pub z0: f64,
    pub s1: f64,
    pub z1: f64,
    /// Length on the plane of action (m).
    pub length: f64,
}

/// A validated external involute helical gear pair, and the herringbone pair of
/// two opposite-hand halves made of it. SI units, angles in rad.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPair {
    pub pinion: Gear,
    pub gear: Gear,
    /// m_n.
    pub normal_module: f64,
    /// α_n.
    pub normal_pressure_angle: f64,
    /// α_t.
    pub transverse_pressure_angle: f64,
    /// β (reference circle).
    pub helix_angle: f64,
    /// β_b.
    pub base_helix_angle: f64,
    /// Face width of each half b.
    pub face_width: f64,
    /// Gap between the halves.
    pub groove_width: f64,
    /// a = (d₁ + d₂) / 2.
    pub reference_center_distance: f64,
    /// Working centre distance a_w.
    pub center_distance: f64,
    /// α_wt.
    pub working_transverse_pressure_angle: f64,
    /// Normal backlash j_bn at a_w (exact; ≥ 0).
    pub normal_backlash: f64,
    pub operating: Operating,
    /// Warnings found in validation (the CLI prints them on stderr).
    pub warnings: Vec<String>,
    /// The spec the pair was built from (studies modify it and rebuild the pair).
    pub spec: PairSpec,
}

/// Printed profile shifts are rounded, so a handbook pair given with its centre
/// distance may sit a hair inside the zero-backlash centre distance; up to this
/// many m_n of centre-distance shortfall is accepted (interface.md).
pub const CENTER_DISTANCE_TOLERANCE_MODULES: f64 = 1e-4;

/// Tip thickness below this many m_n gives a warning.
pub const THIN_TIP_MODULES: f64 = 0.2;

impl GearPair {
    /// Validate a pair spec: circles, working centre distance, backlash and every
    /// check that involves more than one key (errors name the responsible key).
    pub fn new(spec: &PairSpec) -> Result<GearPair> {
        let m_n = spec.normal_module;
        let alpha_n = spec.normal_pressure_angle;
        let beta = spec.helix_angle;
        for (k, v) in [
            ("pair.normal_module_mm", m_n),
            ("pair.face_width_mm", spec.face_width),
        ] {
            herringbone_core::check(k, v * 1e3).positive()?;
        }
        herringbone_core::check("pair.helix_angle_deg", beta.to_degrees())
            .in_closed_open(0.0, 45.0)?;
        herringbone_core::check("pair.normal_pressure_angle_deg", alpha_n.to_degrees())
            .in_closed(5.0, 40.0)?;
        herringbone_core::check("pair.groove_width_mm", spec.groove_width * 1e3).non_negative()?;
        let alpha_t = (alpha_n.tan() / beta.cos()).atan();
        let beta_b = (beta.sin() * alpha_n.cos()).asin();
        let mut warnings = Vec::new();

        let mut pinion = build_gear(Member::Pinion, &spec.pinion, spec, alpha_t)?;
        let mut gear = build_gear(Member::Gear, &spec.gear, spec, alpha_t)?;
        let z1 = pinion.teeth as f64;
        let z2 = gear.teeth as f64;
        let rb_sum = pinion.base_radius + gear.base_radius;
        let reference_center_distance = (pinion.reference_radius + gear.reference_radius).max(0.0);

        // Zero-backlash working pressure angle from the shifts (ISO 21771 eq. for inv α_wt).
        let inv_wt0 = inv(alpha_t)
            + 2.0 * (pinion.profile_shift + gear.profile_shift) * alpha_n.tan() / (z1 + z2);
        if inv_wt0 <= 0.0 {
            return Err(Error::input(
                "pinion.profile_shift",
                fmt_num(pinion.profile_shift),
                format!(
                    "with gear.profile_shift = {} the shift sum {} is so negative that no \
                     working pressure angle exists (inv α_wt = {:.3e} <= 0); raise the shifts",
                    fmt_num(gear.profile_shift),
                    fmt_num(pinion.profile_shift + gear.profile_shift),
                    inv_wt0
                ),
            ));
        }
        let a_w0 = rb_sum / inv_inverse(inv_wt0).cos();

        let (a_w, j_bn) = match spec.center_distance {
            CenterDistanceSpec::FromProfileShifts => (a_w0, 0.0),
            CenterDistanceSpec::Given(a) => {
                if !(a.is_finite() && a > rb_sum) {
                    return Err(Error::input(
                        "pair.center_distance_mm",
                        fmt_num(a * 1e3),
                        format!(
                            "must be greater than the sum of the base radii, {} mm (the gears \
                             cannot mesh closer); the zero-backlash centre distance of these \
                             profile shifts is {} mm",
                            fmt_num(round_to(rb_sum * 1e3, 6)),
                            fmt_num(round_to(a_w0 * 1e3, 6))
                        ),
                    ));
                }
                let j = backlash::normal_backlash(&pinion, &gear, beta_b, a);
                if j >= 0.0 {
                    (a, j)
                } else {
                    let shortfall = a_w0 - a;
                    if shortfall <= CENTER_DISTANCE_TOLERANCE_MODULES * m_n {
                        warnings.push(format!(
                            "pair.center_distance_mm = {} is {:.3e} mm ({:.2e} m_n) inside the \
                             zero-backlash centre distance {} mm of the given (rounded) profile \
                             shifts; accepted as zero backlash (tolerance {:.0e} m_n)",
                            fmt_num(a * 1e3),
                            shortfall * 1e3,
                            shortfall / m_n,
                            fmt_num(round_to(a_w0 * 1e3, 6)),
                            CENTER_DISTANCE_TOLERANCE_MODULES
                        ));
                        (a, 0.0)
                    } else {
                        return Err(Error::input(
                            "pair.center_distance_mm",
                            fmt_num(a * 1e3),
                            format!(
                                "the teeth interfere (normal backlash {:.6} mm < 0): it must be \
                                 at least the zero-backlash centre distance {} mm of these \
                                 profile shifts (shift sum needed for this centre distance: {:.6})",
                                j * 1e3,
                                fmt_num(round_to(a_w0 * 1e3, 6)),
                                backlash::profile_shift_sum_for_center_distance(
                                    pinion.teeth,
                                    gear.teeth,
                                    m_n,
                                    alpha_n,
                                    beta,
                                    a
                                )
                                .unwrap_or(f64::NAN)
                            ),
                        ));
                    }
                }
            }
            CenterDistanceSpec::NormalBacklash(j) => {
                if !(j.is_finite() && j >= 0.0) {
                    return Err(Error::input(
                        "pair.normal_backlash_mm",
                        fmt_num(j * 1e3),
                        "must be >= 0 (negative backlash means the teeth interfere)",
                    ));
                }
                let a = backlash::center_distance_for_normal_backlash(&pinion, &gear, beta_b, j);
                if !a.is_finite() {
                    return Err(Error::input(
                        "pair.normal_backlash_mm",
                        fmt_num(j * 1e3),
                        "is larger than any centre distance these gears can mesh at allows",
                    ));
                }
                (a, j)
            }
        };
        let cos_wt = (rb_sum / a_w).min(1.0);
        let alpha_wt = cos_wt.acos();
        pinion.working_pitch_radius = pinion.base_radius / cos_wt;
        gear.working_pitch_radius = gear.base_radius / cos_wt;

        let pair = GearPair {
            pinion,
            gear,
            normal_module: m_n,
            normal_pressure_angle: alpha_n,
            transverse_pressure_angle: alpha_t,
            helix_angle: beta,
            base_helix_angle: beta_b,
            face_width: spec.face_width,
            groove_width: spec.groove_width,
            reference_center_distance,
            center_distance: a_w,
            working_transverse_pressure_angle: alpha_wt,
            normal_backlash: j_bn,
            operating: spec.operating,
            warnings,
            spec: spec.clone(),
        };
        crate::checks::check_pair(pair, spec)
    }

    /// Transverse module m_t = m_n / cos β.
    pub fn transverse_module(&self) -> f64 {
        self.normal_module / self.helix_angle.cos()
    }

    /// Gear ratio u = z₂ / z₁.
    pub fn gear_ratio(&self) -> f64 {
        self.gear.teeth as f64 / self.pinion.teeth as f64
    }

    /// Transverse base pitch p_bt = π m_t cos α_t = 2π r_b / z.
    pub fn transverse_base_pitch(&self) -> f64 {
        PI * self.transverse_module() * self.transverse_pressure_angle.cos()
    }

    /// Normal base pitch p_bn = π m_n cos α_n.
    pub fn normal_base_pitch(&self) -> f64 {
        PI * self.normal_module * self.normal_pressure_angle.cos()
    }

    /// Transverse pitch at the reference circle p_t = π m_t.
    pub fn transverse_pitch(&self) -> f64 {
        PI * self.transverse_module()
    }

    /// Axial pitch p_x = π m_n / sin β (infinite for spur gears).
    pub fn axial_pitch(&self) -> f64 {
        PI * self.normal_module / self.helix_angle.sin()
    }

    /// Limit points of the path of contact (pinion driving).
    pub fn path_of_contact(&self) -> PathOfContact {
        let t1t2 = self.center_distance * self.working_transverse_pressure_angle.sin();
        let g1 = roll_length(self.pinion.tip_radius, self.pinion.base_radius);
        let g2 = roll_length(self.gear.tip_radius, self.gear.base_radius);
        let start = t1t2 - g2;
        let end = g1;
        let p_bt = self.transverse_base_pitch();
        PathOfContact {
            line_of_action_length: t1t2,
            start,
            inner_single_point: end - p_bt,
            pitch_point: self.pinion.base_radius * self.working_transverse_pressure_angle.tan(),
            outer_single_point: start + p_bt,
            end,
        }
    }

    /// ε_α from the actual tip circles and the working centre distance.
    pub fn transverse_contact_ratio(&self) -> f64 {
        self.path_of_contact().length() / self.transverse_base_pitch()
    }

    /// ε_β = b sin β / (π m_n), of one half.
    pub fn overlap_ratio(&self) -> f64 {
        self.face_width * self.helix_angle.sin() / (PI * self.normal_module)
    }

    /// ε_γ = ε_α + ε_β, of one half.
    pub fn total_contact_ratio(&self) -> f64 {
        self.transverse_contact_ratio() + self.overlap_ratio()
    }

    /// Mesh frequency f_z = n₁ z₁ / 60 (Hz).
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.operating.pinion_speed * self.pinion.teeth as f64 / (2.0 * PI)
    }

    /// Gear speed (rad/s).
    pub fn gear_speed(&self) -> f64 {
        self.operating.pinion_speed / self.gear_ratio()
    }

    /// Pinion torque T₁ = T₂ z₁ / z₂ (N m), lossless.
    pub fn pinion_torque(&self) -> f64 {
        self.operating.load_torque / self.gear_ratio()
    }

    /// Nominal forces under the load torque, at the reference circle (ISO 6336-1).
    pub fn nominal_forces(&self) -> NominalForces {
        self.nominal_forces_at_torque(self.operating.load_torque)
    }

    /// Nominal forces for a gear torque `t2` (N m).
    pub fn nominal_forces_at_torque(&self, t2: f64) -> NominalForces {
        let ft = 2.0 * t2 / self.gear.reference_diameter();
        let (an, b) = (self.normal_pressure_angle, self.helix_angle);
        NominalForces {
            tangential: ft,
            radial: ft * an.tan() / b.cos(),
            axial_per_half: 0.5 * ft * b.tan(),
            axial_single_helical: ft * b.tan(),
            normal: ft / (an.cos() * b.cos()),
        }
    }

    /// Normal backlash j_bn at working centre distance `a_w` (m), exact (paper 002,
    /// ISO/TR 10064-2): j_bn = p_bn − (s_bn1 + s_bn2) + 2 (r_b1 + r_b2) inv α_wt cos β_b.
    /// Negative means the teeth interfere.
    pub fn normal_backlash_at(&self, a_w: f64) -> f64 {
        backlash::normal_backlash(&self.pinion, &self.gear, self.base_helix_angle, a_w)
    }

    /// The working centre distance that gives normal backlash `j_bn` (m), exact.
    pub fn center_distance_for_normal_backlash(&self, j_bn: f64) -> f64 {
        backlash::center_distance_for_normal_backlash(
            &self.pinion,
            &self.gear,
            self.base_helix_angle,
            j_bn,
        )
    }

    /// Zero-backlash centre distance of the profile shifts.
    pub fn zero_backlash_center_distance(&self) -> f64 {
        self.center_distance_for_normal_backlash(0.0)
    }

    /// Transverse backlash along the line of action j_bt = j_bn / cos β_b (m).
    pub fn transverse_base_backlash(&self) -> f64 {
        self.normal_backlash / self.base_helix_angle.cos()
    }

    /// Circumferential backlash at the working pitch circle j_wt = j_bt / cos α_wt (m).
    pub fn circumferential_backlash(&self) -> f64 {
        self.transverse_base_backlash() / self.working_transverse_pressure_angle.cos()
    }

    /// The gear by member.
    pub fn member(&self, m: Member) -> &Gear {
        match m {
            Member::Pinion => &self.pinion,
            Member::Gear => &self.gear,
        }
    }

    /// Contact lines of one half on its plane of action at mesh phase `phase`
    /// (0..1 per base pitch; 0 when a pair enters at the corner s = 0, z = 0). The
    /// lines are inclined at β_b: s = (phase + k) p_bt − z tan β_b. Writes into `out`
    /// (cleared first; no allocation once it has capacity).
    pub fn contact_lines(&self, phase: f64, out: &mut Vec<ContactLine>) {
        out.clear();
        let g = self.path_of_contact().length();
        let b = self.face_width;
        let p = self.transverse_base_pitch();
        let t = self.base_helix_angle.tan();
        let ph = phase - phase.floor();
        let mut k = 0usize;
        loop {
            let c = (ph + k as f64) * p;
            // Line s = c − z t intersected with [0, g] × [0, b].
            let (z_lo, z_hi) = if t > 0.0 {
                (((c - g) / t).max(0.0), (c / t).min(b))
            } else if c <= g {
                (0.0, b)
            } else {
                (1.0, 0.0)
            };
            if c - b * t > g {
                break;
            }
            if z_hi > z_lo || (t == 0.0 && c <= g && c >= 0.0) {
                let (s0, s1) = (c - z_lo * t, c - z_hi * t);
                let len = ((s0 - s1).powi(2) + (z_hi - z_lo).powi(2)).sqrt();
                out.push(ContactLine {
                    pair_index: k,
                    s0,
                    z0: z_lo,
                    s1,
                    z1: z_hi,
                    length: len,
                });
            }
            k += 1;
            if k > 10_000 {
                break;
            }
        }
    }

    /// Total width of the herringbone gear: 2 b + groove.
    pub fn total_width(&self) -> f64 {
        2.0 * self.face_width + self.groove_width
    }
}

/// √(r² − r_b²), 0 below the base circle.
pub fn roll_length(r: f64, r_b: f64) -> f64 {
    if r <= r_b {
        0.0
    } else {
        ((r - r_b) * (r + r_b)).sqrt()
    }
}

fn round_to(v: f64, digits: i32) -> f64 {
    let f = 10f64.powi(digits);
    (v * f).round() / f
}

fn build_gear(member: Member, g: &GearSpec, spec: &PairSpec, alpha_t: f64) -> Result<Gear> {
    let sec = member.section();
    let key = |k: &str| format!("{sec}.{k}");
    herringbone_core::check(&key("teeth"), g.teeth as f64).integer_in(5, 10_000)?;
    herringbone_core::check(&key("profile_shift"), g.profile_shift).in_closed(-3.0, 3.0)?;
    herringbone_core::check(&key("addendum_coefficient"), g.addendum_coefficient)
        .in_closed(0.0, 3.0)?;
    herringbone_core::check(&key("dedendum_coefficient"), g.dedendum_coefficient)
        .in_closed(0.0, 3.0)?;
    herringbone_core::check(&key("root_radius_coefficient"), g.root_radius_coefficient)
        .in_closed(0.0, 1.0)?;
    herringbone_core::check(&key("bore_diameter_mm"), g.bore_diameter * 1e3).non_negative()?;
    let m_n = spec.normal_module;
    let beta = spec.helix_angle;
    let alpha_n = spec.normal_pressure_angle;
    let z = g.teeth as f64;
    let r = 0.5 * z * m_n / beta.cos();
    let r_b = r * alpha_t.cos();
    let x = g.profile_shift;
    let r_f = r - m_n * (g.dedendum_coefficient - x);
    let (r_a, given) = match g.tip_diameter {
        Some(d) => {
            herringbone_core::check(&key("tip_diameter_mm"), d * 1e3).positive()?;
            (0.5 * d, true)
        }
        None => (r + m_n * (g.addendum_coefficient + x), false),
    };
    let tip_key = if given {
        key("tip_diameter_mm")
    } else {
        key("addendum_coefficient")
    };
    let tip_val = if given {
        fmt_num(r_a * 2e3)
    } else {
        fmt_num(g.addendum_coefficient)
    };
    if r_f <= 0.0 {
        return Err(Error::input(
            key("dedendum_coefficient"),
            fmt_num(g.dedendum_coefficient),
            format!(
                "gives a root diameter {:.4} mm <= 0 with {} teeth and profile shift {}",
                2e3 * r_f,
                g.teeth,
                fmt_num(x)
            ),
        ));
    }
    if r_a <= r_b || r_a <= r_f {
        return Err(Error::input(
            tip_key,
            tip_val,
            format!(
                "gives a tip diameter {:.4} mm that must exceed the base diameter {:.4} mm and \
                 the root diameter {:.4} mm",
                2e3 * r_a,
                2e3 * r_b,
                2e3 * r_f
            ),
        ));
    }
    if g.bore_diameter >= 2.0 * r_f {
        return Err(Error::input(
            key("bore_diameter_mm"),
            fmt_num(g.bore_diameter * 1e3),
            format!("must be smaller than the root diameter {:.4} mm", 2e3 * r_f),
        ));
    }
    let bore = 0.5 * g.bore_diameter;
    // The rack's tip roundings must fit on its tooth tip (they may meet: full radius).
    let rho_max =
        (PI / 4.0 - g.dedendum_coefficient * alpha_n.tan()) * alpha_n.cos() / (1.0 - alpha_n.sin());
    if rho_max < 0.0 {
        return Err(Error::input(
            key("dedendum_coefficient"),
            fmt_num(g.dedendum_coefficient),
            format!(
                "the generating rack's tooth (addendum = this dedendum) is pointed at normal \
                 pressure angle {:.4} deg: must be <= {:.4}",
                alpha_n.to_degrees(),
                PI / 4.0 / alpha_n.tan()
            ),
        ));
    }
    if g.root_radius_coefficient > rho_max + 1e-12 {
        return Err(Error::input(
            key("root_radius_coefficient"),
            fmt_num(g.root_radius_coefficient),
            format!(
                "the generating rack's tip roundings do not fit on its tip with dedendum coefficient {}: must be <= {:.4} (full tip radius)",
                fmt_num(g.dedendum_coefficient),
                rho_max.max(0.0)
            ),
        ));
    }
    Ok(Gear {
        teeth: g.teeth,
        profile_shift: x,
        addendum_coefficient: g.addendum_coefficient,
        dedendum_coefficient: g.dedendum_coefficient,
        root_radius_coefficient: g.root_radius_coefficient,
        tip_diameter_given: given,
        normal_module: m_n,
        normal_pressure_angle: alpha_n,
        transverse_pressure_angle: alpha_t,
        helix_angle: beta,
        reference_radius: r,
        base_radius: r_b,
        tip_radius: r_a,
        root_radius: r_f,
        working_pitch_radius: r,
        form_radius: r_b,
        bore_radius: bore,
        mass: 0.0,
        polar_inertia: 0.0,
        mass_from_geometry: g.mass.is_none(),
        inertia_from_geometry: g.polar_inertia.is_none(),
        material: g.material,
    })
    .map(|mut gear| {
        // Blank: the toothed halves with their exact rack-generated transverse section,
        // the groove (if any) turned down to the root diameter; minus the bore.
        let profile = gear.tooth_profile();
        gear.form_radius = profile.form_radius();
        let (area, polar) = profile.section_area_and_polar_moment();
        let rho = g.material.density;
        let (bw, gw) = (2.0 * spec.face_width, spec.groove_width);
        let bore_a = PI * bore * bore;
        let bore_j = 0.5 * PI * bore.powi(4);
        let mass_geo = rho * ((area - bore_a) * bw + (PI * r_f * r_f - bore_a) * gw);
        let inertia_geo = rho * ((polar - bore_j) * bw + (0.5 * PI * r_f.powi(4) - bore_j) * gw);
        gear.mass = g.mass.unwrap_or(mass_geo);
        gear.polar_inertia = g.polar_inertia.unwrap_or(inertia_geo);
        gear
    })
}
