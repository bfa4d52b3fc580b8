//! Bearing forces of a lumped model, accumulated while the run samples.
//!
//! A body whose translation x (along the line of action, or axial) sits on a
//! bearing spring k_b and damper c_b is held by the support force
//!
//! ```text
//! F_b = k_b x + c_b ẋ                      (paper 000, section 2: the k_py, c_py, k_gy, …
//!                                           terms of the equations of motion)
//! ```
//!
//! which is exactly what the bearing carries (its reaction on the housing); a
//! body's two halves on their own bearings carry F_b1 + F_b2 together. The
//! shafts' couplings between the halves (k_pz12, k_gz12) are internal to a body
//! and carry no bearing force. Taking the time mean of m ẍ + F_b = F_mesh over a
//! periodic orbit gives mean(F_b) = mean(F_mesh): the bearings carry the mean
//! mesh-force projection (cos β W along the line of action, ± sin β W axially).
//!
//! [`BearingStats`] holds each channel's coefficients and running extremes, sum and
//! sum of squares over the kept samples: no series is stored and [`BearingStats::push`]
//! does not allocate.

use serde::{Deserialize, Serialize};

/// Most terms k q + c q̇ summed in one channel (a body's two halves).
pub const MAX_TERMS: usize = 2;

/// What a channel's force acts along.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Along the transverse line of action (the y DOFs).
    LineOfAction,
    /// Along the axis (the z DOFs).
    Axial,
}

impl Direction {
    /// `"line_of_action"` or `"axial"`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::LineOfAction => "line_of_action",
            Direction::Axial => "axial",
        }
    }
}

/// One bearing (or one body's bearings together) and its statistics so far.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingChannel {
    /// `pinion_1`, `gear_2` (one half's bearing) or `pinion`, `gear` (both halves).
    pub bearing: String,
    pub direction: Direction,
    /// Whether this is one half's bearing (false: the sum over the body's halves).
    pub per_half: bool,
    /// (position index in the state, k_b, c_b); the velocity is at index + `dofs`.
    /// Unused terms have k_b = c_b = 0.
    pub terms: [(usize, f64, f64); MAX_TERMS],
    /// Largest |F_b| (N).
    pub peak: f64,
    pub min: f64,
    pub max: f64,
    pub sum: f64,
    pub sum_sq: f64,
}

impl BearingChannel {
    /// A channel summing `terms` (position index, k_b, c_b).
    pub fn new(bearing: &str, direction: Direction, terms: &[(usize, f64, f64)]) -> Self {
        let mut t = [(0, 0.0, 0.0); MAX_TERMS];
        for (slot, term) in t.iter_mut().zip(terms) {
            *slot = *term;
        }
        BearingChannel {
            bearing: bearing.to_string(),
            direction,
            per_half: terms.len() == 1,
            terms: t,
            peak: 0.0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            sum: 0.0,
            sum_sq: 0.0,
        }
    }

    /// F_b = Σ (k_b q + c_b q̇) at state `y` = [q, q̇] with `dofs` positions.
    #[inline(always)]
    pub fn force(&self, y: &[f64], dofs: usize) -> f64 {
        let mut f = 0.0;
        for &(i, k, c) in &self.terms {
            if k != 0.0 || c != 0.0 {
                f += k * y[i] + c * y[i + dofs];
            }
        }
        f
    }
}

/// The bearing channels of a run and the number of samples pushed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BearingStats {
    pub channels: Vec<BearingChannel>,
    /// Positions in the state (its first half).
    pub dofs: usize,
    /// Samples pushed.
    pub n: usize,
}

impl BearingStats {
    /// Channels of a model with `dofs` positions.
    pub fn new(dofs: usize, channels: Vec<BearingChannel>) -> Self {
        BearingStats {
            channels,
            dofs,
            n: 0,
        }
    }

    /// Whether the model has no bearing DOFs.
    pub fn is_empty(&self) -> bool {
        self.channels.is_empty()
    }

    /// Add the sample at state `y`.
    #[inline]
    pub fn push(&mut self, y: &[f64]) {
        if self.channels.is_empty() || y.len() < 2 * self.dofs {
            return;
        }
        for ch in &mut self.channels {
            let f = ch.force(y, self.dofs);
            ch.peak = ch.peak.max(f.abs());
            ch.min = ch.min.min(f);
            ch.max = ch.max.max(f);
            ch.sum += f;
            ch.sum_sq += f * f;
        }
        self.n += 1;
    }

    /// Each channel's statistics over the samples pushed (none before a sample).
    pub fn summary(&self) -> Vec<BearingForce> {
        if self.n == 0 {
            return Vec::new();
        }
        let n = self.n as f64;
        self.channels
            .iter()
            .map(|c| BearingForce {
                bearing: c.bearing.clone(),
                direction: c.direction.name().to_string(),
                per_half: c.per_half,
                peak_n: c.peak,
                mean_n: c.sum / n,
                rms_n: (c.sum_sq / n).sqrt(),
                min_n: c.min,
                max_n: c.max,
            })
            .collect()
    }

    /// The largest peak among the channels `keep` selects (None: no such channel
    /// or no sample).
    pub fn peak_of(&self, keep: impl Fn(&BearingChannel) -> bool) -> Option<f64> {
        if self.n == 0 {
            return None;
        }
        self.channels
            .iter()
            .filter(|c| keep(c))
            .map(|c| c.peak)
            .reduce(f64::max)
    }

    /// The same channels with each coefficient scaled for a state `y = D ȳ`:
    /// k_b D_i and c_b D_{dofs+i}, so that the force of ȳ is the force of y.
    pub fn scaled(mut self, d: &[f64]) -> Self {
        let dofs = self.dofs;
        if d.len() < 2 * dofs {
            return BearingStats::default();
        }
        for ch in &mut self.channels {
            for t in &mut ch.terms {
                t.1 *= d[t.0];
                t.2 *= d[t.0 + dofs];
            }
        }
        self
    }
}

/// A bearing's force over the kept samples (the `simulate` summary's
/// `bearing_forces`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct BearingForce {
    /// `pinion_1`, `gear_2` (one half's bearing), or `pinion`, `gear` (the body's
    /// two halves together).
    pub bearing: String,
    /// `"line_of_action"` or `"axial"`.
    pub direction: String,
    /// One half's bearing (false: both halves of the body).
    pub per_half: bool,
    /// Largest |k_b x + c_b ẋ| (N).
    pub peak_n: f64,
    /// Time mean (signed, N).
    pub mean_n: f64,
    /// RMS (N).
    pub rms_n: f64,
    pub min_n: f64,
    pub max_n: f64,
}
