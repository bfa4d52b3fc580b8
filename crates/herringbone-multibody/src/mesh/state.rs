//! The bodies' state the contact reads and the forces it returns ([`super`]).

/// Positions and velocities of the two bodies (SI; pinion angle counter-clockwise,
/// gear angle clockwise = its direction of rotation when driven; centres relative
/// to their assembled positions (0, 0, 0) and (a, 0, 0)).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BodyState {
    /// θ₁, θ₂.
    pub angle: [f64; 2],
    /// ω₁, ω₂.
    pub speed: [f64; 2],
    /// Centre displacements [pinion, gear] × [x, y, z].
    pub disp: [[f64; 3]; 2],
    pub vel: [[f64; 3]; 2],
}

/// Generalised forces on the bodies: torques (pinion ccw, gear in its direction
/// of rotation) and forces on the centres.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GeneralizedForces {
    pub torque: [f64; 2],
    pub force: [[f64; 3]; 2],
}

/// Per-half detail of the mesh force on the gear, for output.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HalfForces {
    /// Force on the gear (x = centre line towards the gear, y, z).
    pub force_on_gear: [f64; 3],
    /// Σ of the normal contact forces (magnitudes).
    pub normal: f64,
    /// Moments about x and y of the force on the gear, about the gear centre.
    pub gear_moment: [f64; 2],
    /// Moments about x and y of the force on the pinion, about the pinion centre.
    pub pinion_moment: [f64; 2],
    /// Tooth pairs with at least one slice in contact (drive + back flanks).
    pub pairs_in_contact: u32,
    /// Smallest drive-flank gap over the slices (m; negative = penetration).
    pub min_drive_gap: f64,
    /// Smallest back-flank gap over the slices (m).
    pub min_back_gap: f64,
}
