//! [`StartupOutcome`]: everything a multibody start-up run produces — the
//! `simulate --json` object ([`StartupSummary`]), the time histories
//! ([`StartupSeries`]), the bearing forces on the housing ([`BearingForces`], read
//! back by the housing response) and the steady-part spectra ([`SteadySpectrum`]).
//!
//! Every derived number (steady RMS, dynamic factor, force errors against the
//! helical-gear formulas, stage times, means) is computed when the outcome is built
//! ([`crate::post`]); renderers only format.

use serde::{Deserialize, Serialize};

/// Bearing names in output order: a = left-half side, b = right-half side.
pub const BEARINGS: [&str; 4] = ["pinion_a", "pinion_b", "gear_a", "gear_b"];

/// A finished multibody start-up run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartupOutcome {
    /// The `simulate --json` object.
    pub summary: StartupSummary,
    /// End times of stages 1 and 2 (`None`: not reached in the run).
    pub stages: StageEnds,
    /// Time histories at the output times.
    pub series: StartupSeries,
    /// Loads on the housing at the output times.
    pub bearing_forces: BearingForces,
    /// One-sided amplitude spectrum of the driven gear's speed over the steady part (°/s).
    pub speed_spectrum: SteadySpectrum,
    /// One-sided amplitude spectrum of the total normal mesh force over the steady part (N).
    pub force_spectrum: SteadySpectrum,
    /// Warnings of the stages (e.g. interference within rounding), for stderr.
    pub warnings: Vec<String>,
}

/// End times of the start-up stages (papers 002/003, see [`crate::post::stages`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StageEnds {
    pub stage1_end_s: Option<f64>,
    pub stage2_end_s: Option<f64>,
}

/// Time histories at the output times (SI unless the name says otherwise).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StartupSeries {
    pub time: Vec<f64>,
    pub pinion_speed_deg_s: Vec<f64>,
    pub gear_speed_deg_s: Vec<f64>,
    /// The kinematic gear speed, pinion speed × z₁/z₂ (°/s).
    pub kinematic_gear_speed_deg_s: Vec<f64>,
    pub gear_acceleration_rad_s2: Vec<f64>,
    /// Axial acceleration of the pinion centre (m/s²; 0 on revolute joints, which hold it).
    pub pinion_axial_acceleration_m_s2: Vec<f64>,
    /// Acceleration of the drive-flank approach along the transverse line of action
    /// (m/s²): r_b2 ω̇₂ − r_b1 ω̇₁ + n · (a_gear − a_pinion), n the line of action at the
    /// assembled centre distance (the centre terms are 0 on revolute joints).
    pub mesh_acceleration_m_s2: Vec<f64>,
    /// r_b2 θ₂ − r_b1 θ₁ (µm).
    pub transmission_error_um: Vec<f64>,
    /// Per half [left, right], force on the gear: tangential (y), radial (x), axial (z).
    pub tangential: [Vec<f64>; 2],
    pub radial: [Vec<f64>; 2],
    pub axial: [Vec<f64>; 2],
    /// Σ normal contact forces per half.
    pub normal: [Vec<f64>; 2],
    /// Tooth pairs in contact per half.
    pub pairs: [Vec<f64>; 2],
    /// Smallest drive / back flank gap (µm, transverse) of the left half.
    pub drive_gap_um: Vec<f64>,
    pub back_gap_um: Vec<f64>,
    pub total_tangential: Vec<f64>,
    pub total_radial: Vec<f64>,
    pub axial_resultant: Vec<f64>,
    pub total_normal: Vec<f64>,
}

/// Bearing forces on the housing (N) at the output times, lever-rule split of each
/// body's load ([`crate::split_bearings`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BearingForces {
    pub time_s: Vec<f64>,
    /// In the order of [`BEARINGS`].
    pub bearings: Vec<BearingForceHistory>,
}

/// One bearing's force on the housing.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct BearingForceHistory {
    /// `pinion_a`, `pinion_b`, `gear_a`, `gear_b`.
    pub name: String,
    /// [x, y, z] components (N).
    pub force_n: [Vec<f64>; 3],
}

impl BearingForceHistory {
    /// √(F_x² + F_y²) at each output time (N).
    pub fn transverse_magnitude_n(&self) -> Vec<f64> {
        self.force_n[0]
            .iter()
            .zip(&self.force_n[1])
            .map(|(x, y)| x.hypot(*y))
            .collect()
    }
}

/// A one-sided amplitude spectrum of the steady part (from
/// [`herringbone_analysis::spectrum`]: periodic Hann window, mean removed).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SteadySpectrum {
    pub frequency_hz: Vec<f64>,
    pub amplitude: Vec<f64>,
}

/// The `simulate --json` object of the multibody model: the keys of
/// docs/interface.md (the `simulate` keys and the multibody block), step
/// statistics, the theory comparison and spectral peaks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct StartupSummary {
    /// Always `"multibody"`.
    pub model: String,
    /// Always `"bdf"`.
    pub integrator: String,
    pub steps: u64,
    pub rhs_evaluations: u64,
    pub error_rejections: u64,
    pub newton_failures: u64,
    pub jacobian_evaluations: u64,
    pub lu_decompositions: u64,
    pub wall_time_s: f64,
    /// f_m = z₁ n₁ / 60 at the reference pinion speed.
    pub mesh_frequency_hz: f64,
    /// RMS over the steady part of r_b2 ω̇₂ − r_b1 ω̇₁ + n·(a₂ − a₁) along the line of action.
    pub rms_mesh_acceleration_m_s2: f64,
    /// RMS over the steady part of the pinion centre's axial acceleration (0 on
    /// revolute joints, which hold it axially).
    pub rms_axial_acceleration_m_s2: f64,
    /// The steady part's largest total normal mesh force.
    pub max_dynamic_mesh_force_n: f64,
    /// max / mean of the steady total normal mesh force (0 if the mean is not positive).
    pub dynamic_factor: f64,
    /// Fraction of the steady samples without any tooth contact.
    pub contact_loss_fraction: f64,
    pub mean_tangential_force_n: f64,
    pub mean_radial_force_n: f64,
    pub mean_axial_force_per_half_n: f64,
    pub mean_normal_force_n: f64,
    pub mean_axial_resultant_n: f64,
    /// Largest total normal mesh force during the start-up (the ramps and stage 2).
    pub startup_peak_mesh_force_n: f64,
    /// End of stage 1 (the run's end time if not reached).
    pub stage1_end_s: f64,
    /// End of stage 2 (the run's end time if not reached, see `stage2_ended`).
    pub stage2_end_s: f64,
    pub stage2_ended: bool,
    pub steady_speed_min_deg_s: f64,
    pub steady_speed_max_deg_s: f64,
    pub steady_mesh_force_min_n: f64,
    pub steady_mesh_force_max_n: f64,
    pub steady_start_s: f64,
    pub steady_speed_mean_deg_s: f64,
    pub steady_speed_range_deg_s: f64,
    pub steady_speed_largest_jump_deg_s: f64,
    pub steady_mesh_force_fluctuation_n: f64,
    pub separated_fraction: f64,
    pub mean_pairs_in_contact: f64,
    pub peak_axial_force_per_half_n: f64,
    /// |mean axial resultant| / one half's peak axial force, in %.
    pub axial_resultant_percent_of_half_peak: f64,
    pub center_distance_mm: f64,
    pub normal_backlash_mm: f64,
    /// Transverse backlash j_bt at the assembled centre distance.
    pub transverse_backlash_mm: f64,
    pub theoretical_forces: TheoreticalForces,
    pub force_error_percent: ForceErrorPercent,
    pub mean_bearing_force_n: BearingForceMeans,
    /// Peaks of the gear-speed spectrum near k f_m, k = 1…5.
    pub speed_spectrum_peaks: Vec<SpeedPeak>,
    /// Peaks of the mesh-force spectrum near k f_m, k = 1…5.
    pub force_spectrum_peaks: Vec<ForcePeak>,
    /// Frequency of the largest gear-speed amplitude above f_m / 2 (0: none).
    pub speed_dominant_frequency_hz: f64,
    /// Frequency of the largest mesh-force amplitude above f_m / 2 (0: none).
    pub force_dominant_frequency_hz: f64,
}

/// Theoretical forces of papers 002/003 (helical gear formulas at the reference
/// circle, whole pair): F_t = 2T₁/d₁, F_r = F_t tan α_n / cos β, F_a = F_t tan β,
/// F_n = F_t/(cos α_n cos β).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct TheoreticalForces {
    pub tangential_n: f64,
    pub radial_n: f64,
    /// Per half: each half carries half the load.
    pub axial_per_half_n: f64,
    pub normal_n: f64,
}

/// 100 (simulation − theory) / theory of the steady mean forces (0 where the
/// theory is 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ForceErrorPercent {
    pub tangential: f64,
    pub radial: f64,
    pub axial_per_half: f64,
    pub normal: f64,
}

/// Mean magnitude of each bearing's force over the steady part (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BearingForceMeans {
    pub pinion_a: f64,
    pub pinion_b: f64,
    pub gear_a: f64,
    pub gear_b: f64,
}

impl BearingForceMeans {
    /// In the order of [`BEARINGS`].
    pub fn as_array(&self) -> [f64; 4] {
        [self.pinion_a, self.pinion_b, self.gear_a, self.gear_b]
    }
}

/// A gear-speed spectrum peak near a mesh harmonic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SpeedPeak {
    pub harmonic: usize,
    pub frequency_hz: f64,
    pub amplitude_deg_s: f64,
}

/// A mesh-force spectrum peak near a mesh harmonic.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct ForcePeak {
    pub harmonic: usize,
    pub frequency_hz: f64,
    pub amplitude_n: f64,
}
