//! Periodic excitations over one mesh period: the mesh stiffness k_m(φ) and the
//! mesh-in impact pulse F_s(φ), with φ = t/T_m − ⌊t/T_m⌋ the mesh phase (0 at the
//! instant a new tooth pair meshes in).
//!
//! Sources of k_m: a sampled table (read by linear interpolation in the phase,
//! wrapping from the last sample to the first, as ../shared/bench/README.md
//! specifies), a Fourier series (sampled into a table), or the contact-line length
//! of one helical half from the contact ratios (a spur-type rectangular wave, two
//! pairs for ε_α − 1 of the period, averaged over the overlap ε_β by a box filter —
//! the construction of ../shared/bench/make_params.py), scaled to a mean and a
//! fluctuation.

use crate::half_sine::half_wave_sin;
use herringbone_core::{check, Error, Result};

/// A periodic function of the mesh phase, sampled at φ_j = j/n and read by linear
/// interpolation (periodic wrap). Stores n + 1 values (the first repeated at the
/// end) so the hot-loop read has no modulo.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseTable {
    n: usize,
    values: Vec<f64>,
    /// n as f64 and n − 1 as i32, so the hot-loop read needs no integer
    /// conversion of n and only the cheap f64 → i32 one of the position.
    nf: f64,
    last: i32,
}

impl PhaseTable {
    /// From samples at phases j/n, j = 0..n. `key` names the source in errors.
    pub fn new(samples: &[f64], key: &str) -> Result<Self> {
        if samples.len() < 2 {
            return Err(Error::input(
                key,
                format!("<{} values>", samples.len()),
                "needs at least 2 samples over one mesh period",
            ));
        }
        for (i, v) in samples.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::input(
                    format!("{key}[{i}]"),
                    v,
                    "must be a finite number",
                ));
            }
        }
        let mut values = samples.to_vec();
        values.push(samples[0]);
        if samples.len() > i32::MAX as usize {
            return Err(Error::input(
                key,
                format!("<{} values>", samples.len()),
                "at most 2^31 - 1 samples",
            ));
        }
        Ok(PhaseTable {
            n: samples.len(),
            values,
            nf: samples.len() as f64,
            last: samples.len() as i32 - 1,
        })
    }

    /// Number of samples over one period.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (a table has at least 2 samples).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The samples (without the repeated first one).
    pub fn samples(&self) -> &[f64] {
        &self.values[..self.n]
    }

    /// Mean of the samples (= the time mean of the piecewise-linear function).
    pub fn mean(&self) -> f64 {
        self.samples().iter().sum::<f64>() / self.n as f64
    }

    /// Smallest and largest sample.
    pub fn min_max(&self) -> (f64, f64) {
        self.samples()
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            })
    }

    /// Value at phase fraction `fr` in [0, 1) — exactly the C reference's formula
    /// `tab[i] + w (tab[i+1] − tab[i])`.
    #[inline(always)]
    pub fn at_fraction(&self, fr: f64) -> f64 {
        self.at_fraction_fma::<false>(fr)
    }

    /// [`PhaseTable::at_fraction`], with the interpolation as one fused
    /// multiply-add if `FMA` (only from code running on FMA hardware: see
    /// `herringbone_ode::mul_add_if`).
    #[inline(always)]
    pub fn at_fraction_fma<const FMA: bool>(&self, fr: f64) -> f64 {
        let xt = fr * self.nf;
        // C's `(int) xt` (truncation; `as` saturates, NaN → 0) clamped to the
        // last interval.
        let i = (xt as i32).clamp(0, self.last);
        let w = xt - i as f64;
        let ab = &self.values[i as usize..i as usize + 2];
        herringbone_ode::mul_add_if(FMA, w, ab[1] - ab[0], ab[0])
    }

    /// Value and slope d/dfr at phase fraction `fr` in [0, 1) (the slope of the
    /// interval `fr` lies in).
    #[inline(always)]
    pub fn value_and_slope_fma<const FMA: bool>(&self, fr: f64) -> (f64, f64) {
        let xt = fr * self.nf;
        let i = (xt as i32).clamp(0, self.last);
        let w = xt - i as f64;
        let ab = &self.values[i as usize..i as usize + 2];
        let d = ab[1] - ab[0];
        (herringbone_ode::mul_add_if(FMA, w, d, ab[0]), d * self.nf)
    }

    /// Multiply every sample by `s`.
    pub fn scaled(&self, s: f64) -> Self {
        PhaseTable {
            n: self.n,
            values: self.values.iter().map(|v| v * s).collect(),
            nf: self.nf,
            last: self.last,
        }
    }
}

/// The fractional mesh phase of time `t` for mesh period with inverse `inv_tm`,
/// shifted by `offset` periods.
#[inline(always)]
pub fn phase_fraction(t: f64, inv_tm: f64, offset: f64) -> f64 {
    let ph = t * inv_tm + offset;
    ph - ph.floor()
}

/// [`phase_fraction`] with no offset: the same value as with offset 0 (adding
/// 0.0 only turns a −0 phase into +0, and both give the fraction +0), one
/// addition fewer.
#[inline(always)]
pub fn phase_fraction0(t: f64, inv_tm: f64) -> f64 {
    let ph = t * inv_tm;
    ph - ph.floor()
}

/// Number of pairs in contact in one transverse slice of a spur-type mesh with
/// contact ratio `eps_a` (1 < ε_α < 2 gives the classic 2–1 wave; in general
/// ⌈ε_α⌉ pairs for frac(ε_α) of the period, else ⌊ε_α⌋), integrated from 0 to `x`.
fn cum_pairs(x: f64, eps_a: f64) -> f64 {
    let fl = x.floor();
    let r = x - fl;
    let lo = eps_a.floor();
    let d = eps_a - lo; // fraction of the period with lo + 1 pairs
    let part = if r < d {
        (lo + 1.0) * r
    } else {
        (lo + 1.0) * d + lo * (r - d)
    };
    fl * eps_a + part
}

/// The contact-line length of one helical half over one mesh period, sampled at
/// `n` phases, normalised to mean 1: the spur-type wave averaged over the overlap
/// ratio ε_β (box filter). For ε_β = 0 it is the spur wave itself.
pub fn contact_line_shape(eps_a: f64, eps_b: f64, n: usize) -> Vec<f64> {
    let raw: Vec<f64> = (0..n)
        .map(|j| {
            let x = j as f64 / n as f64;
            if eps_b > 1e-12 {
                (cum_pairs(x, eps_a) - cum_pairs(x - eps_b, eps_a)) / eps_b
            } else {
                let r = x - x.floor();
                let lo = eps_a.floor();
                if r < eps_a - lo {
                    lo + 1.0
                } else {
                    lo
                }
            }
        })
        .collect();
    let mean = raw.iter().sum::<f64>() / n as f64;
    raw.iter().map(|v| v / mean).collect()
}

/// Mesh stiffness table from the contact-line shape, scaled as make_params.py
/// does: mean `k_mean`, and ±`fluctuation` (half the peak-to-peak over the mean).
/// A shape without fluctuation (ε_α and ε_β both integers) gives a constant table.
pub fn stiffness_from_contact_ratios(
    eps_a: f64,
    eps_b: f64,
    k_mean: f64,
    fluctuation: f64,
    n: usize,
) -> Vec<f64> {
    let raw = contact_line_shape(eps_a, eps_b, n);
    let mean = raw.iter().sum::<f64>() / n as f64;
    let (lo, hi) = raw
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let half_pp = 0.5 * (hi - lo);
    if half_pp <= 1e-12 * mean.abs() {
        return vec![k_mean; n];
    }
    raw.iter()
        .map(|v| k_mean * (1.0 + fluctuation * (v - mean) / half_pp))
        .collect()
}

/// The largest `fluctuation` of [`stiffness_from_contact_ratios`] that keeps every
/// stiffness ≥ 0: the shape's half peak-to-peak over (mean − minimum). It is 1 for
/// a shape symmetric about its mean and above or below 1 otherwise; infinite for a
/// constant shape.
pub fn max_contact_ratio_fluctuation(eps_a: f64, eps_b: f64, n: usize) -> f64 {
    let raw = contact_line_shape(eps_a, eps_b, n);
    let mean = raw.iter().sum::<f64>() / n as f64;
    let (lo, hi) = raw
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let half_pp = 0.5 * (hi - lo);
    if half_pp <= 1e-12 * mean.abs() || mean - lo <= 0.0 {
        return f64::INFINITY;
    }
    half_pp / (mean - lo)
}

/// A Fourier series k(φ) = k_mean [1 + Σ_h (a_h cos 2πhφ + b_h sin 2πhφ)] sampled
/// at `n` phases (a_h, b_h relative to the mean).
pub fn stiffness_from_fourier(k_mean: f64, cos: &[f64], sin: &[f64], n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| {
            let phi = j as f64 / n as f64;
            let mut s = 1.0;
            for (h, a) in cos.iter().enumerate() {
                s += a * (2.0 * std::f64::consts::PI * (h + 1) as f64 * phi).cos();
            }
            for (h, b) in sin.iter().enumerate() {
                s += b * (2.0 * std::f64::consts::PI * (h + 1) as f64 * phi).sin();
            }
            k_mean * s
        })
        .collect()
}

/// Resample a table given at arbitrary phases (ascending in [0, 1), periodic) to
/// `n` equal steps by periodic linear interpolation.
pub fn resample_periodic(phase: &[f64], value: &[f64], n: usize, key: &str) -> Result<Vec<f64>> {
    if phase.len() != value.len() || phase.len() < 2 {
        return Err(Error::input(
            key,
            format!("<{} phases, {} values>", phase.len(), value.len()),
            "needs at least 2 (phase, value) rows of equal length",
        ));
    }
    for w in phase.windows(2) {
        if !(w[1] > w[0]) {
            return Err(Error::input(
                format!("{key}.phase"),
                w[1],
                "phases must increase strictly",
            ));
        }
    }
    let last = phase[phase.len() - 1];
    if phase[0] < 0.0 || last >= 1.0 {
        return Err(Error::input(
            format!("{key}.phase"),
            if phase[0] < 0.0 { phase[0] } else { last },
            "phases must lie in [0, 1) (one mesh period)",
        ));
    }
    let m = phase.len();
    Ok((0..n)
        .map(|j| {
            let x = j as f64 / n as f64;
            // Find the interval [p_i, p_{i+1}) containing x, wrapping.
            let i = match phase.iter().rposition(|&p| p <= x) {
                Some(i) => i,
                None => m - 1,
            };
            let (p0, v0) = (phase[i], value[i]);
            let (p1, v1) = if i + 1 < m {
                (phase[i + 1], value[i + 1])
            } else {
                (phase[0] + 1.0, value[0])
            };
            let xx = if x < p0 { x + 1.0 } else { x };
            v0 + (v1 - v0) * (xx - p0) / (p1 - p0)
        })
        .collect())
}

/// The mesh-in impact force F_s(φ) of one helical half.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshInPulse {
    /// No impact force.
    None,
    /// F_peak sin(π φ / w) for φ < w (paper 000's pulse as the bench models it).
    HalfSine {
        /// Peak force (N).
        peak_n: f64,
        /// Duration as a fraction of the mesh period.
        width_fraction: f64,
    },
    /// A force history over [0, w) of the mesh period (e.g. from the impact stage),
    /// sampled at equal steps, linearly interpolated, zero after w.
    Table {
        /// Samples over [0, w), the value at w taken as 0.
        force_n: Vec<f64>,
        /// Duration as a fraction of the mesh period.
        width_fraction: f64,
    },
}

impl MeshInPulse {
    /// Check the parameters; `key` names the section in errors.
    pub fn validate(&self, key: &str) -> Result<()> {
        match self {
            MeshInPulse::None => Ok(()),
            MeshInPulse::HalfSine {
                peak_n,
                width_fraction,
            } => {
                check(&format!("{key}.impact_peak_n"), *peak_n).non_negative()?;
                check(&format!("{key}.impact_width_fraction"), *width_fraction)
                    .in_open(0.0, 1.0)?;
                Ok(())
            }
            MeshInPulse::Table {
                force_n,
                width_fraction,
            } => {
                // Up to a whole period: overlapping pulses come as one periodic table.
                if !(*width_fraction > 0.0 && *width_fraction <= 1.0) {
                    return Err(Error::input(
                        format!("{key}.impact_width_fraction"),
                        width_fraction,
                        "must be in (0, 1]",
                    ));
                }
                if force_n.is_empty() || force_n.iter().any(|f| !f.is_finite()) {
                    return Err(Error::input(
                        format!("{key}.impact_force_n"),
                        "<table>",
                        "needs at least one finite value",
                    ));
                }
                Ok(())
            }
        }
    }

    /// Time mean over one mesh period (N).
    pub fn mean(&self) -> f64 {
        match self {
            MeshInPulse::None => 0.0,
            MeshInPulse::HalfSine {
                peak_n,
                width_fraction,
            } => peak_n * 2.0 / std::f64::consts::PI * width_fraction,
            MeshInPulse::Table {
                force_n,
                width_fraction,
            } => {
                // Trapezoid over the samples with F(w) = 0.
                let m = force_n.len();
                let mut s = 0.0;
                for i in 0..m {
                    let b = if i + 1 < m { force_n[i + 1] } else { 0.0 };
                    s += 0.5 * (force_n[i] + b);
                }
                s / m as f64 * width_fraction
            }
        }
    }

    /// Peak value (N).
    pub fn peak(&self) -> f64 {
        match self {
            MeshInPulse::None => 0.0,
            MeshInPulse::HalfSine { peak_n, .. } => *peak_n,
            MeshInPulse::Table { force_n, .. } => force_n.iter().cloned().fold(0.0, f64::max),
        }
    }
}

/// The hot-loop form of [`MeshInPulse`]: precomputed constants, laid out so
/// that the common case (outside the pulse, φ ≥ w) is a single comparison.
#[derive(Debug, Clone)]
pub(crate) struct Pulse {
    /// Pulse width as a fraction of the period (0 for no pulse: φ < 0 never holds).
    wfrac: f64,
    kind: PulseKind,
    /// Half-sine: peak and π/w.
    peak: f64,
    pi_over_w: f64,
    /// Table: samples with the end value appended, and samples per unit phase.
    f: Vec<f64>,
    scale: f64,
    /// Largest interval index of the table (len − 2), as i32.
    last: i32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PulseKind {
    None,
    HalfSine,
    Table,
}

impl Pulse {
    pub(crate) fn new(p: &MeshInPulse) -> Self {
        let none = Pulse {
            wfrac: 0.0,
            kind: PulseKind::None,
            peak: 0.0,
            pi_over_w: 0.0,
            f: Vec::new(),
            scale: 0.0,
            last: 0,
        };
        match p {
            MeshInPulse::None => none,
            MeshInPulse::HalfSine {
                peak_n,
                width_fraction,
            } => Pulse {
                wfrac: *width_fraction,
                kind: PulseKind::HalfSine,
                peak: *peak_n,
                pi_over_w: std::f64::consts::PI / width_fraction,
                ..none
            },
            MeshInPulse::Table {
                force_n,
                width_fraction,
            } => {
                let mut f = force_n.clone();
                // A pulse ends at zero; a whole-period table wraps to its start.
                f.push(if *width_fraction >= 1.0 {
                    force_n[0]
                } else {
                    0.0
                });
                Pulse {
                    wfrac: *width_fraction,
                    kind: PulseKind::Table,
                    scale: force_n.len() as f64 / width_fraction,
                    last: (f.len() - 2).min(i32::MAX as usize) as i32,
                    f,
                    ..none
                }
            }
        }
    }

    /// (width fraction, peak, π/w) of a half-sine pulse, and of no pulse
    /// (0, 0, 0: no φ ≥ 0 is inside); `None` for a force table.
    pub(crate) fn half_sine(&self) -> Option<(f64, f64, f64)> {
        match self.kind {
            PulseKind::HalfSine => Some((self.wfrac, self.peak, self.pi_over_w)),
            PulseKind::None => Some((0.0, 0.0, 0.0)),
            PulseKind::Table => None,
        }
    }

    /// True for a force table (a whole-period one: overlapping pulses).
    pub(crate) fn is_table(&self) -> bool {
        self.kind == PulseKind::Table
    }

    /// Start and end of the pulse as phase fractions (`None` without a pulse):
    /// the instants where F_s has a kink or a jump.
    pub(crate) fn window(&self) -> Option<(f64, f64)> {
        (self.kind != PulseKind::None).then_some((0.0, self.wfrac))
    }

    /// The first start or end of this pulse strictly after `t`, for a mesh period
    /// `tm` and a phase offset (the pulse starts where t/T_m + offset is an
    /// integer); ∞ without a pulse.
    pub(crate) fn next_edge(&self, t: f64, tm: f64, offset: f64) -> f64 {
        let Some((start, end)) = self.window() else {
            return f64::INFINITY;
        };
        let k = (t / tm).floor();
        let mut best = f64::INFINITY;
        for ph in [start - offset, end - offset] {
            for j in [-1.0, 0.0, 1.0, 2.0] {
                let te = (k + j + ph) * tm;
                if te > t && te < best {
                    best = te;
                }
            }
        }
        best
    }

    #[inline(always)]
    pub(crate) fn at(&self, fr: f64) -> f64 {
        if fr < self.wfrac {
            match self.kind {
                PulseKind::HalfSine => self.peak * half_wave_sin(self.pi_over_w * fr),
                PulseKind::Table => {
                    let x = fr * self.scale;
                    let i = (x as i32).clamp(0, self.last);
                    let w = x - i as f64;
                    let ab = &self.f[i as usize..i as usize + 2];
                    ab[0] + w * (ab[1] - ab[0])
                }
                PulseKind::None => 0.0,
            }
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_wraps() {
        let t = PhaseTable::new(&[0.0, 1.0, 2.0, 3.0], "k").unwrap();
        assert_eq!(t.at_fraction(0.0), 0.0);
        assert!((t.at_fraction(0.125) - 0.5).abs() < 1e-15);
        // Between the last sample (phase 0.75) and the wrapped first one.
        assert!((t.at_fraction(0.875) - 1.5).abs() < 1e-15);
        assert_eq!(t.mean(), 1.5);
    }

    #[test]
    fn contact_line_shape_matches_bench_table() {
        // make_params.py: ε_α = 1.4967936750235185, ε_β = 1.6455873327198502,
        // mean 1.5e9, ±10 %: the bench's table, sample 0 = 1349038728.2003143 and
        // sample 128 (phase 0.5) = 1649038728.2003143.
        let k =
            stiffness_from_contact_ratios(1.4967936750235185, 1.6455873327198502, 1.5e9, 0.1, 256);
        assert!((k[0] - 1349038728.2003143).abs() < 1e-3, "{}", k[0]);
        assert!((k[128] - 1649038728.2003143).abs() < 1e-3, "{}", k[128]);
        assert!((k[40] - 1360778426.1883113).abs() < 1e-3, "{}", k[40]);
        let mean = k.iter().sum::<f64>() / 256.0;
        assert!((mean / 1.5e9 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fourier_and_resample() {
        let k = stiffness_from_fourier(2.0, &[0.1], &[], 8);
        assert!((k[0] - 2.2).abs() < 1e-12 && (k[4] - 1.8).abs() < 1e-12);
        let r = resample_periodic(&[0.0, 0.5], &[1.0, 3.0], 4, "t").unwrap();
        assert_eq!(r, vec![1.0, 2.0, 3.0, 2.0]);
        assert!(resample_periodic(&[0.0, 1.2], &[1.0, 3.0], 4, "t").is_err());
    }

    #[test]
    fn half_sine_mean_is_2_over_pi_peak_width() {
        let p = MeshInPulse::HalfSine {
            peak_n: 6000.0,
            width_fraction: 0.1,
        };
        assert!((p.mean() - 6000.0 * 0.2 / std::f64::consts::PI).abs() < 1e-9);
        let q = Pulse::new(&p);
        assert!((q.at(0.05) - 6000.0).abs() < 1e-9);
        assert_eq!(q.at(0.1), 0.0);
        // The same pulse as a table of 2000 samples has nearly the same mean.
        let f: Vec<f64> = (0..2000)
            .map(|i| 6000.0 * (std::f64::consts::PI * i as f64 / 2000.0).sin())
            .collect();
        let tp = MeshInPulse::Table {
            force_n: f,
            width_fraction: 0.1,
        };
        assert!((tp.mean() / p.mean() - 1.0).abs() < 1e-5);
        assert!((Pulse::new(&tp).at(0.05) - 6000.0).abs() < 1e-6);
    }
}
