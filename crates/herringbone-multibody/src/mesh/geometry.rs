//! The flank geometry of the pair ([`super`]): radii, base tooth thicknesses, helix,
//! widths and the centre distance, and the backlash they give.

use std::f64::consts::PI;

/// The flank geometry of a pair of rigid involute helical gears (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactGeometry {
    pub pinion_teeth: u32,
    pub gear_teeth: u32,
    pub pinion_base_radius: f64,
    pub gear_base_radius: f64,
    pub pinion_tip_radius: f64,
    pub gear_tip_radius: f64,
    /// Lowest radius of the usable involute (form circle), ≥ the base radius.
    pub pinion_form_radius: f64,
    pub gear_form_radius: f64,
    /// Half the angle a tooth subtends at the base circle, s_bt / (2 r_b).
    pub pinion_base_half_angle: f64,
    pub gear_base_half_angle: f64,
    /// β_b.
    pub base_helix_angle: f64,
    /// Face width of one half (m).
    pub face_width: f64,
    /// Gap between the halves (m).
    pub groove_width: f64,
    /// Working centre distance of the assembled pair (m).
    pub center_distance: f64,
}

impl ContactGeometry {
    /// From the validated pair of the geometry stage.
    pub fn from_pair(p: &herringbone_geometry::GearPair) -> Self {
        let form = |g: &herringbone_geometry::Gear| g.generated_form_radius().max(g.base_radius);
        ContactGeometry {
            pinion_teeth: p.pinion.teeth,
            gear_teeth: p.gear.teeth,
            pinion_base_radius: p.pinion.base_radius,
            gear_base_radius: p.gear.base_radius,
            pinion_tip_radius: p.pinion.tip_radius,
            gear_tip_radius: p.gear.tip_radius,
            pinion_form_radius: form(&p.pinion),
            gear_form_radius: form(&p.gear),
            pinion_base_half_angle: p.pinion.transverse_base_thickness()
                / (2.0 * p.pinion.base_radius),
            gear_base_half_angle: p.gear.transverse_base_thickness() / (2.0 * p.gear.base_radius),
            base_helix_angle: p.base_helix_angle,
            face_width: p.face_width,
            groove_width: p.groove_width,
            center_distance: p.center_distance,
        }
    }

    /// Transverse base pitch p_bt.
    pub fn base_pitch(&self) -> f64 {
        2.0 * PI * self.pinion_base_radius / self.pinion_teeth as f64
    }

    /// j_bt at centre distance `a`: p_bt − s_bt1 − s_bt2 + 2 (r_b1 + r_b2) inv α_w.
    pub fn transverse_backlash_at(&self, a: f64) -> f64 {
        let rs = self.pinion_base_radius + self.gear_base_radius;
        let inv_w = inv_at(rs, a);
        self.base_pitch()
            - 2.0 * self.pinion_base_radius * self.pinion_base_half_angle
            - 2.0 * self.gear_base_radius * self.gear_base_half_angle
            + 2.0 * rs * inv_w
    }

    /// Axial position of the centre of half `h` (0 = left / bearing-a side, 1 = right).
    pub fn half_center(&self, h: usize) -> f64 {
        let off = 0.5 * (self.face_width + self.groove_width);
        if h == 0 {
            -off
        } else {
            off
        }
    }
}

/// inv α_w for base-radius sum `rs` and centre distance `a` (0 if a ≤ rs).
#[inline]
pub(super) fn inv_at(rs: f64, a: f64) -> f64 {
    if a <= rs {
        return 0.0;
    }
    let t = ((a - rs) * (a + rs)).sqrt() / rs;
    t - t.atan()
}
