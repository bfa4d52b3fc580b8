//! Manufacturing deviations per tooth (ISO 1328-1:2013 terms), for each gear and each
//! helical half, and the accuracy-grade tolerances they are drawn from.
//!
//! All values are SI (m, rad). Sign conventions (ISO 1328-1:2013 §3):
//! * `f_pt` of tooth i is the single pitch deviation between the working flanks of
//!   teeth i − 1 and i on the reference circle (positive: the pitch is longer than
//!   the ideal), so the position of flank i is Σ_{j ≤ i} f_pt,j − its mean; the f_pt of
//!   one gear sum to zero (the pitches close the circle) and the cumulative pitch
//!   deviation F_p is the range of those positions;
//! * `f_ha` (f_Hα) profile slope deviation over the profile evaluation range,
//!   positive = more material at the tip;
//! * `f_fa` (f_fα) profile form deviation amplitude (shape: see [`ToothDeviation`]);
//! * `f_hb` (f_Hβ) helix slope deviation over the half's face width, positive = more
//!   material at the outer end of the half (away from the groove);
//! * runout F_r: eccentricity e = F_r / 2 of the toothing to the axis, with its phase
//!   (the angle of tooth 0's flank from the direction of maximum radial offset).
//!
//! Modules: `iso1328` (tolerance formulas and random draws of a grade), `measured`
//! (the CSV a gear measuring machine exports), `case` (the `[deviations]` section).

pub mod case;
pub mod iso1328;
pub mod measured;

use serde::{Deserialize, Serialize};

/// The deviations of one working flank of one tooth of one helical half (m).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ToothDeviation {
    /// Single pitch deviation f_pt,i (m).
    pub f_pt: f64,
    /// Profile slope deviation f_Hα,i (m).
    pub f_ha: f64,
    /// Profile form deviation f_fα,i (m).
    pub f_fa: f64,
    /// Helix slope deviation f_Hβ,i (m).
    pub f_hb: f64,
}

/// Runout of one gear's toothing.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Runout {
    /// Eccentricity e = F_r / 2 (m).
    pub eccentricity: f64,
    /// Phase of the eccentricity relative to tooth 0 (rad).
    pub phase: f64,
}

/// Deviations of one gear: per tooth for each half, [left, right], indexed by tooth
/// number 0..z, and the runout of the gear (both halves share one body).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearDeviations {
    pub halves: [Vec<ToothDeviation>; 2],
    pub runout: Runout,
}

impl GearDeviations {
    /// An ideal gear of `teeth` teeth.
    pub fn zero(teeth: usize) -> Self {
        GearDeviations {
            halves: [
                vec![ToothDeviation::default(); teeth],
                vec![ToothDeviation::default(); teeth],
            ],
            runout: Runout::default(),
        }
    }

    /// True when every deviation is exactly zero (the ideal gear: results must then
    /// equal the run without deviations bit for bit).
    pub fn is_zero(&self) -> bool {
        self.runout == Runout::default()
            && self
                .halves
                .iter()
                .all(|h| h.iter().all(|t| *t == ToothDeviation::default()))
    }

    /// Position deviation of each tooth's flank of half `h` (m): the running sum of
    /// f_pt minus its mean.
    pub fn pitch_positions(&self, h: usize) -> Vec<f64> {
        let mut acc = 0.0;
        let mut p: Vec<f64> = self.halves[h]
            .iter()
            .map(|t| {
                acc += t.f_pt;
                acc
            })
            .collect();
        let mean = p.iter().sum::<f64>() / p.len().max(1) as f64;
        p.iter_mut().for_each(|x| *x -= mean);
        p
    }

    /// Cumulative pitch deviation F_p of half `h` (m): the range of the flank
    /// positions.
    pub fn cumulative_pitch(&self, h: usize) -> f64 {
        let p = self.pitch_positions(h);
        let (lo, hi) = p
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        if p.is_empty() {
            0.0
        } else {
            hi - lo
        }
    }
}

/// Deviations of a pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairDeviations {
    pub pinion: GearDeviations,
    pub gear: GearDeviations,
}

impl PairDeviations {
    /// Refuse deviations drawn or read for other tooth counts than the pair's
    /// `[z1, z2]` (each half of each gear lists one entry per tooth).
    pub fn check_teeth(&self, [z1, z2]: [usize; 2]) -> herringbone_core::Result<()> {
        if self.pinion.halves.iter().any(|h| h.len() != z1)
            || self.gear.halves.iter().any(|h| h.len() != z2)
        {
            return Err(herringbone_core::Error::input(
                "deviations",
                "<per-tooth lists>",
                format!("need {z1} pinion and {z2} gear teeth per half"),
            ));
        }
        Ok(())
    }

    /// An ideal pair.
    pub fn zero(pinion_teeth: usize, gear_teeth: usize) -> Self {
        PairDeviations {
            pinion: GearDeviations::zero(pinion_teeth),
            gear: GearDeviations::zero(gear_teeth),
        }
    }

    pub fn is_zero(&self) -> bool {
        self.pinion.is_zero() && self.gear.is_zero()
    }
}

/// Size of one gear as the ISO 1328-1 tolerance formulas take it (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GearSize {
    pub teeth: u32,
    /// Reference diameter d (m).
    pub reference_diameter: f64,
    /// Normal module m_n (m).
    pub normal_module: f64,
    /// Face width of one helical half b (m).
    pub half_face_width: f64,
}
