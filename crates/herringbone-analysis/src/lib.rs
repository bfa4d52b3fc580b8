//! Signal analysis of simulation results: RMS and peak-to-peak, windowed spectra
//! with physical amplitude, mesh-harmonic labels, phase planes, Poincaré sections,
//! steady-state (periodic orbit) detection, bifurcation data, and the gear
//! quantities derived from a mesh deflection/force history (dynamic factor,
//! contact-loss and back-side-contact fractions).
//!
//! # Spectra
//!
//! [`spectrum`] is the one amplitude spectrum of herringbone (the lumped
//! simulation, the multibody start-up and the structural response all use it).
//! For N samples x_n at rate f_s:
//!
//! 1. the mean x̄ is removed (a constant offset would otherwise leak into bin 1
//!    through the window's side lobe);
//! 2. the periodic Hann window w_n = sin²(πn/N) = ½ (1 − cos 2πn/N),
//!    n = 0 … N − 1 (the DFT-even form: its coherent gain Σ w_n = N/2 exactly,
//!    and a bin-centred sine leaks into its two neighbours only);
//! 3. the real DFT X_k = Σ_n (x_n − x̄) w_n e^{−2πikn/N}, k = 0 … ⌊N/2⌋, at the
//!    frequencies f_k = k f_s / N;
//! 4. the one-sided amplitude, corrected by the window's coherent gain:
//!
//!    A_k = c_k |X_k| / Σ_n w_n,  c_k = 1 for k = 0 and, for even N,
//!    k = N/2 (DC and Nyquist have no negative-frequency twin), c_k = 2
//!    otherwise.
//!
//! So x_n = a cos(2π k₀ n/N + φ) with 0 < k₀ < N/2 reads exactly a at bin k₀
//! (and a/2 at k₀ ± 1, the Hann main lobe, for 1 < k₀ < N/2 − 1; for odd N
//! the last bin k₀ = (N − 1)/2 is not exact: its mirror image leaks into it); a
//! (−1)ⁿ at Nyquist reads a at k = N/2; the DC bin reads the window-weighted
//! mean of x − x̄, which is 0 for a constant signal or any sum of bin-centred
//! sines above bin 1. Off-bin tones lose up to
//! 15 % (Hann scalloping); [`mesh_harmonics`] therefore takes the largest
//! amplitude within ±2 bins. Tested against exact values in this module's
//! tests.

use herringbone_core::{Error, Result};

pub mod orders;
pub use orders::{shaft_orders, ShaftOrderPeak};

/// Root mean square, √(Σ x²/n); 0 for an empty slice.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Arithmetic mean; 0 for an empty slice.
pub fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    x.iter().sum::<f64>() / x.len() as f64
}

/// max − min; 0 for an empty slice.
pub fn peak_to_peak(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let (lo, hi) = min_max(x);
    hi - lo
}

/// (min, max).
pub fn min_max(x: &[f64]) -> (f64, f64) {
    x.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        })
}

/// A single-sided amplitude spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies (Hz), k fs / N.
    pub frequency_hz: Vec<f64>,
    /// Physical amplitude at each bin (signal unit).
    pub amplitude: Vec<f64>,
}

/// The amplitude spectrum of `x` sampled at `fs` Hz: mean removed, periodic
/// Hann window, one-sided and amplitude-corrected (the definition is in the
/// [module docs](crate#spectra)). Needs at least 4 samples and a finite
/// `fs > 0` (input errors that say so; the caller knows which case keys set
/// the record's length and rate).
pub fn spectrum(x: &[f64], fs: f64) -> Result<Spectrum> {
    let n = x.len();
    if n < 4 {
        return Err(Error::input(
            "number of samples of the spectrum",
            n,
            "must be at least 4: the record is too short (a lumped simulation keeps run.keep_cycles × run.samples_per_period samples)",
        ));
    }
    if !(fs.is_finite() && fs > 0.0) {
        return Err(Error::input(
            "sample rate of the spectrum (Hz)",
            fs,
            "must be finite and > 0",
        ));
    }
    let m = mean(x);
    let plan = SpectrumPlan::of(n);
    let (fft, wsum) = (&plan.fft, plan.wsum);
    let mut input = fft.make_input_vec();
    for ((inp, v), w) in input.iter_mut().zip(x).zip(&plan.window) {
        *inp = (v - m) * w;
    }
    let mut out = fft.make_output_vec();
    fft.process(&mut input, &mut out)
        .map_err(|e| Error::solver(0.0, &[], format!("FFT failed: {e}")))?;
    let amplitude = out
        .iter()
        .enumerate()
        .map(|(k, c)| {
            // √(re² + im²) rather than `norm` (libm hypot, a tenth of the
            // statistics of a simulation); `norm` only where the square
            // overflows (|X| > 1e154).
            let s = c.norm_sqr();
            let a = if s.is_finite() { s.sqrt() } else { c.norm() } / wsum;
            // DC and Nyquist appear once; every other bin is folded (×2).
            if k == 0 || (n.is_multiple_of(2) && k == n / 2) {
                a
            } else {
                2.0 * a
            }
        })
        .collect();
    let frequency_hz = (0..out.len()).map(|k| k as f64 * fs / n as f64).collect();
    Ok(Spectrum {
        frequency_hz,
        amplitude,
    })
}

/// The FFT plan, Hann window w_n = sin²(πn/N) and Σ w_n of one length N.
/// Building them (the planner's twiddle factors, N sines) cost as much as the
/// transform itself, and a simulation takes several spectra of one length (a
/// sweep: every point), so each thread keeps the last length's plan
/// ([`SpectrumPlan::of`]). The values are computed exactly as before, so a
/// spectrum is the same bit for bit whether its plan was cached or not.
struct SpectrumPlan {
    n: usize,
    fft: std::sync::Arc<dyn realfft::RealToComplex<f64>>,
    window: Vec<f64>,
    wsum: f64,
}

thread_local! {
    static LAST_PLAN: std::cell::RefCell<Option<std::rc::Rc<SpectrumPlan>>> =
        const { std::cell::RefCell::new(None) };
}

impl SpectrumPlan {
    /// The plan of length `n` (this thread's last one if it has that length).
    fn of(n: usize) -> std::rc::Rc<SpectrumPlan> {
        let cached = LAST_PLAN.with(|c| c.borrow().as_ref().filter(|p| p.n == n).cloned());
        if let Some(p) = cached {
            return p;
        }
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut wsum = 0.0;
        let window: Vec<f64> = (0..n)
            .map(|i| {
                let w = (std::f64::consts::PI * i as f64 / n as f64).sin().powi(2);
                wsum += w;
                w
            })
            .collect();
        let p = std::rc::Rc::new(SpectrumPlan {
            n,
            fft,
            window,
            wsum,
        });
        LAST_PLAN.with(|c| *c.borrow_mut() = Some(std::rc::Rc::clone(&p)));
        p
    }
}

/// A labelled spectral line at a mesh-frequency harmonic.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicPeak {
    /// Harmonic number h (h f_m).
    pub harmonic: u32,
    /// "1×f_m", "2×f_m", …
    pub label: String,
    pub frequency_hz: f64,
    /// Largest amplitude within ±2 bins of h f_m (the Hann main lobe).
    pub amplitude: f64,
}

/// The amplitudes at the first `n` mesh harmonics.
pub fn mesh_harmonics(s: &Spectrum, f_mesh: f64, n: u32) -> Vec<HarmonicPeak> {
    let df = if s.frequency_hz.len() > 1 {
        s.frequency_hz[1]
    } else {
        return Vec::new();
    };
    (1..=n)
        .filter_map(|h| {
            let f = h as f64 * f_mesh;
            let k = (f / df).round() as isize;
            if k < 0 || k as usize >= s.amplitude.len() {
                return None;
            }
            let lo = (k - 2).max(0) as usize;
            let hi = ((k + 2) as usize).min(s.amplitude.len() - 1);
            let amplitude = s.amplitude[lo..=hi].iter().cloned().fold(0.0, f64::max);
            Some(HarmonicPeak {
                harmonic: h,
                label: format!("{h}×f_m"),
                frequency_hz: f,
                amplitude,
            })
        })
        .collect()
}

/// A spectral peak with its order of the mesh frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderPeak {
    pub frequency_hz: f64,
    /// f / f_m.
    pub mesh_order: f64,
    pub amplitude: f64,
}

/// A spectral line (amplitude, bin) ordered by amplitude (`total_cmp`), then
/// by the lower bin first.
#[derive(Debug, Clone, Copy)]
struct Peak(f64, usize);

impl PartialEq for Peak {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o).is_eq()
    }
}

impl Eq for Peak {}

impl PartialOrd for Peak {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Peak {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(o.1.cmp(&self.1))
    }
}

/// The `n` largest peaks of `s` above DC, largest first, each with its mesh order
/// f / f_m. A peak is a local maximum of the amplitude; a smaller one within 3 bins
/// of a larger (the Hann main lobe is ±2 bins wide) is part of it and not listed.
pub fn largest_peaks(s: &Spectrum, f_mesh: f64, n: usize) -> Vec<OrderPeak> {
    let a = &s.amplitude;
    if a.len() < 3 || n == 0 {
        return Vec::new();
    }
    // Largest first, ties in bin order: a heap of the local maxima, popped only
    // as far as the n kept need (a record's spectrum has thousands of them; sorting
    // them all was a fifth of a simulation's statistics).
    let mut cand: std::collections::BinaryHeap<Peak> = (1..a.len())
        .filter(|&k| a[k] > a[k - 1] && (k + 1 == a.len() || a[k] >= a[k + 1]) && a[k] > 0.0)
        .map(|k| Peak(a[k], k))
        .collect();
    let mut kept: Vec<usize> = Vec::with_capacity(n);
    while let Some(Peak(_, k)) = cand.pop() {
        if kept.len() == n {
            break;
        }
        if kept.iter().all(|&q| q.abs_diff(k) > 3) {
            kept.push(k);
        }
    }
    kept.into_iter()
        .map(|k| OrderPeak {
            frequency_hz: s.frequency_hz[k],
            mesh_order: if f_mesh > 0.0 {
                s.frequency_hz[k] / f_mesh
            } else {
                0.0
            },
            amplitude: a[k],
        })
        .collect()
}

/// What the Poincaré section of a run shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitKind {
    /// The points repeat every `period` cycles within the tolerance.
    Periodic,
    /// Not periodic; the points lie on a closed curve (a torus in the section).
    QuasiPeriodic,
    /// Not periodic; the points scatter over the orbit's area.
    Chaotic,
    /// Not periodic; the points still approach each other (the run has not settled).
    Transient,
}

impl OrbitKind {
    /// The name used in the JSON and the text.
    pub fn name(self) -> &'static str {
        match self {
            OrbitKind::Periodic => "periodic",
            OrbitKind::QuasiPeriodic => "quasi_periodic",
            OrbitKind::Chaotic => "chaotic",
            OrbitKind::Transient => "transient",
        }
    }
}

/// The classification of a Poincaré section with its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitClass {
    pub kind: OrbitKind,
    /// The smallest k with return distance d_k ≤ tolerance (periodic only).
    pub period: Option<usize>,
    /// d_k, k = 1..=max_period: the largest |x(r) − x(r − k)| over the section's
    /// rows and channels, each channel over its orbit size.
    pub return_distances: Vec<f64>,
}

/// Classify the Poincaré section `channels` (each one value per cycle, equally
/// long) against the orbit's size `size` (one per channel, e.g. each channel's
/// peak-to-peak over the whole time history: a tolerance relative to the orbit,
/// not to the value's magnitude, so a static offset does not loosen it).
///
/// Periodic with period k if d_k ≤ `tol`. Otherwise: transient if the first-return
/// distances of the second half of the rows are below half those of the first half
/// (still converging); else quasi-periodic if the points, in the plane of the
/// first two channels (normalised by their sizes), lie on a curve — the
/// nearest-neighbour dimension estimate D = ln 2 / ln(nn(N/2) / nn(N)) below 1.5
/// (1 on a curve, 2 on an area) — and chaotic if they fill an area. The last two
/// are a heuristic on ≤ 50 points; the return distances are the evidence.
pub fn classify_orbit(
    channels: &[&[f64]],
    size: &[f64],
    max_period: usize,
    tol: f64,
) -> OrbitClass {
    let rows = channels.iter().map(|c| c.len()).min().unwrap_or(0);
    let scale: Vec<f64> = size
        .iter()
        .map(|&s| if s > 0.0 { s } else { f64::MIN_POSITIVE })
        .collect();
    let dist = |r: usize, q: usize| -> f64 {
        channels
            .iter()
            .zip(&scale)
            .map(|(c, s)| (c[r] - c[q]).abs() / s)
            .fold(0.0, f64::max)
    };
    let return_distances: Vec<f64> = (1..=max_period.min(rows.saturating_sub(1)))
        .map(|k| (k..rows).map(|r| dist(r, r - k)).fold(0.0, f64::max))
        .collect();
    if let Some(k) = return_distances.iter().position(|&d| d <= tol) {
        return OrbitClass {
            kind: OrbitKind::Periodic,
            period: Some(k + 1),
            return_distances,
        };
    }
    let first: Vec<f64> = (1..rows).map(|r| dist(r, r - 1)).collect();
    let h = first.len() / 2;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let kind = if h >= 2 && mean(&first[h..]) < 0.5 * mean(&first[..h]) {
        OrbitKind::Transient
    } else if channels.len() >= 2 && rows >= 8 {
        let pts: Vec<(f64, f64)> = (0..rows)
            .map(|r| (channels[0][r] / scale[0], channels[1][r] / scale[1]))
            .collect();
        // Mean nearest-neighbour distance ∝ N^(−1/D) for points on a set of
        // dimension D: halving N multiplies it by 2^(1/D) (2 on a curve, √2 on an
        // area).
        let nn = |p: &[(f64, f64)]| -> f64 {
            p.iter()
                .enumerate()
                .map(|(i, a)| {
                    p.iter()
                        .enumerate()
                        .filter(|(j, _)| *j != i)
                        .map(|(_, b)| (a.0 - b.0).hypot(a.1 - b.1))
                        .fold(f64::INFINITY, f64::min)
                })
                .sum::<f64>()
                / p.len() as f64
        };
        let (all, half) = (nn(&pts), nn(&pts[..rows / 2]));
        if all > 0.0 && half / all > 2f64.powf(1.0 / 1.5) {
            OrbitKind::QuasiPeriodic
        } else {
            OrbitKind::Chaotic
        }
    } else {
        OrbitKind::Chaotic
    };
    OrbitClass {
        kind,
        period: None,
        return_distances,
    }
}

/// Every `period`-th sample starting at `offset`: the Poincaré section of a
/// signal sampled `period` times per forcing period.
pub fn poincare(x: &[f64], period: usize, offset: usize) -> Vec<f64> {
    if period == 0 {
        return Vec::new();
    }
    x.iter().skip(offset).step_by(period).cloned().collect()
}

/// Per-component scales of Poincaré points (rows of `dim`): each component's
/// largest magnitude, floored at 1e-3 of the largest magnitude in its half of the
/// state (positions | velocities), so near-zero components do not turn rounding
/// into "change".
fn point_scales(points: &[f64], dim: usize) -> Vec<f64> {
    let rows = points.len() / dim;
    let mut mag = vec![0.0f64; dim];
    for r in 0..rows {
        for d in 0..dim {
            mag[d] = mag[d].max(points[r * dim + d].abs());
        }
    }
    let half = (dim / 2).max(1);
    let block_max = |d: usize| {
        let (lo, hi) = if dim >= 2 && d >= half {
            (half, dim)
        } else {
            (0, half.min(dim))
        };
        mag[lo..hi].iter().cloned().fold(0.0, f64::max)
    };
    (0..dim)
        .map(|d| mag[d].max(1e-3 * block_max(d)).max(1e-300))
        .collect()
}

/// The smallest k ≤ `max_period` for which the Poincaré points (rows of `dim`
/// values, e.g. the full state at every mesh period) repeat every k cycles, within
/// `tol` relative to each component's scale (its largest magnitude, see above).
/// None: not periodic (transient, quasi-periodic or chaotic) within the tolerance.
pub fn detect_period(points: &[f64], dim: usize, max_period: usize, tol: f64) -> Option<usize> {
    if dim == 0 {
        return None;
    }
    let rows = points.len() / dim;
    if rows < 2 {
        return None;
    }
    let scale = point_scales(points, dim);
    for k in 1..=max_period.min(rows - 1) {
        let mut ok = true;
        'rows: for r in k..rows {
            for d in 0..dim {
                let a = points[r * dim + d];
                let b = points[(r - k) * dim + d];
                if (a - b).abs() > tol * scale[d] {
                    ok = false;
                    break 'rows;
                }
            }
        }
        if ok {
            return Some(k);
        }
    }
    None
}

/// Largest cycle-to-cycle change of the Poincaré points relative to each
/// component's scale (0 for an exactly period-1 orbit); infinite with < 2 rows.
pub fn cycle_to_cycle_change(points: &[f64], dim: usize) -> f64 {
    let rows = points.len().checked_div(dim).unwrap_or(0);
    if rows < 2 {
        return f64::INFINITY;
    }
    let scale = point_scales(points, dim);
    let mut worst = 0.0f64;
    for r in 1..rows {
        for d in 0..dim {
            worst = worst.max((points[r * dim + d] - points[(r - 1) * dim + d]).abs() / scale[d]);
        }
    }
    worst
}

/// Fractions of samples without contact (|Δ| ≤ b) and in back-side contact (Δ < −b).
pub fn contact_fractions(delta: &[f64], half_backlash: f64) -> (f64, f64) {
    if delta.is_empty() {
        return (0.0, 0.0);
    }
    let n = delta.len() as f64;
    let loss = delta.iter().filter(|d| d.abs() <= half_backlash).count() as f64 / n;
    let back = delta.iter().filter(|&&d| d < -half_backlash).count() as f64 / n;
    (loss, back)
}

/// Dynamic factor K_v = max dynamic mesh force / static mesh force.
pub fn dynamic_factor(force: &[f64], static_force: f64) -> f64 {
    if force.is_empty() || static_force == 0.0 {
        return 0.0;
    }
    force.iter().cloned().fold(f64::NEG_INFINITY, f64::max) / static_force
}

/// Distinct Poincaré values of one variable for a bifurcation diagram: the last
/// `cycles` section points, rounded to `rel_tol` of their range and deduplicated.
pub fn bifurcation_points(section: &[f64], cycles: usize, rel_tol: f64) -> Vec<f64> {
    let tail = &section[section.len().saturating_sub(cycles)..];
    if tail.is_empty() {
        return Vec::new();
    }
    let (lo, hi) = min_max(tail);
    let q = ((hi - lo) * rel_tol).max(1e-300);
    let mut v: Vec<f64> = tail.to_vec();
    v.sort_by(f64::total_cmp);
    let mut out: Vec<f64> = Vec::new();
    for x in v {
        if out.last().is_none_or(|l| x - l > q) {
            out.push(x);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn rms_of_sine_is_amplitude_over_sqrt2() {
        let x: Vec<f64> = (0..1000)
            .map(|i| 3.0 * (2.0 * PI * i as f64 / 100.0).sin())
            .collect();
        assert!((rms(&x) - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((peak_to_peak(&x) - 6.0).abs() < 1e-3);
    }

    #[test]
    fn a_cached_plan_gives_the_fresh_plans_spectrum_bit_for_bit() {
        // Each thread keeps its last length's plan: a spectrum after one of
        // another length (a fresh plan) and right after one of its own length
        // (the cached plan) must be identical, on a thread whose cache starts
        // empty (tolerance 0: the same operations on the same values).
        std::thread::spawn(|| {
            let x: Vec<f64> = (0..1000)
                .map(|i| (0.37 * i as f64).sin() + 0.01 * i as f64)
                .collect();
            let y: Vec<f64> = (0..999).map(|i| (0.11 * i as f64).cos()).collect();
            let fresh = spectrum(&x, 1e4).unwrap();
            let cached = spectrum(&x, 1e4).unwrap();
            let other = spectrum(&y, 1e4).unwrap();
            let again = spectrum(&x, 1e4).unwrap();
            assert_eq!(fresh, cached);
            assert_eq!(fresh, again);
            assert_eq!(other.amplitude.len(), 500);
            assert_ne!(other, fresh);
        })
        .join()
        .unwrap();
    }

    #[test]
    fn spectrum_reads_physical_amplitude_at_harmonics() {
        // 2.0 at 500 Hz and 0.5 at 1000 Hz, fs = 50 kHz, 100 periods of 500 Hz:
        // both lines fall on bins, so the Hann-windowed amplitudes are exact.
        let fs = 50_000.0;
        let x: Vec<f64> = (0..10_000)
            .map(|i| {
                let t = i as f64 / fs;
                1.0 + 2.0 * (2.0 * PI * 500.0 * t).sin() + 0.5 * (2.0 * PI * 1000.0 * t + 0.3).cos()
            })
            .collect();
        let s = spectrum(&x, fs).unwrap();
        let h = mesh_harmonics(&s, 500.0, 3);
        assert!((h[0].amplitude - 2.0).abs() < 1e-9, "{:?}", h[0]);
        assert!((h[1].amplitude - 0.5).abs() < 1e-9, "{:?}", h[1]);
        assert!(h[2].amplitude < 1e-9);
        assert_eq!(h[1].label, "2×f_m");
    }

    /// Exact values of the definition (module docs): a cosine on every kind of
    /// bin, DC, Nyquist, odd N.
    #[test]
    fn spectrum_definition_exact_at_bins_dc_and_nyquist() {
        let n = 64;
        let fs = 1000.0;
        let tone = |a: f64, k: f64, phi: f64| -> Vec<f64> {
            (0..n)
                .map(|i| a * (2.0 * PI * k * i as f64 / n as f64 + phi).cos())
                .collect()
        };
        // A sine of known amplitude on interior bins, including the first and
        // the last before Nyquist: exactly A there.
        for k0 in [1usize, 2, 5, 30, 31] {
            let s = spectrum(&tone(3.5, k0 as f64, 0.7), fs).unwrap();
            assert_eq!(s.amplitude.len(), n / 2 + 1);
            assert!((s.frequency_hz[k0] - k0 as f64 * fs / n as f64).abs() < 1e-12);
            assert!(
                (s.amplitude[k0] - 3.5).abs() < 1e-12,
                "k0 {k0}: {}",
                s.amplitude[k0]
            );
        }
        // Away from DC and Nyquist the whole line is A/2, A, A/2 (the Hann main
        // lobe) and 0 elsewhere.
        for k0 in [2usize, 5, 30] {
            let s = spectrum(&tone(3.5, k0 as f64, 0.7), fs).unwrap();
            for (k, a) in s.amplitude.iter().enumerate() {
                let want = match k.abs_diff(k0) {
                    0 => 3.5,
                    1 => 1.75,
                    _ => 0.0,
                };
                assert!((a - want).abs() < 1e-12, "k0 {k0} bin {k}: {a} vs {want}");
            }
        }
        // Nyquist: a (−1)^n reads a at N/2 (not doubled).
        let s = spectrum(&tone(2.0, (n / 2) as f64, 0.0), fs).unwrap();
        assert!(
            (s.amplitude[n / 2] - 2.0).abs() < 1e-12,
            "{}",
            s.amplitude[n / 2]
        );
        assert!((s.frequency_hz[n / 2] - fs / 2.0).abs() < 1e-12);
        // DC: the mean is removed, so a constant reads 0 everywhere, and an
        // offset does not change a tone's bins.
        let s = spectrum(&vec![4.25; n], fs).unwrap();
        assert!(
            s.amplitude.iter().all(|a| a.abs() < 1e-12),
            "{:?}",
            s.amplitude
        );
        let x: Vec<f64> = tone(1.5, 7.0, 0.2).iter().map(|v| v + 10.0).collect();
        let s = spectrum(&x, fs).unwrap();
        assert!(s.amplitude[0].abs() < 1e-12 && s.amplitude[1].abs() < 1e-12);
        assert!((s.amplitude[7] - 1.5).abs() < 1e-12);
        // Odd N has no Nyquist bin: every bin but DC is doubled.
        let m = 63;
        let x: Vec<f64> = (0..m)
            .map(|i| (2.0 * PI * 20.0 * i as f64 / m as f64).sin())
            .collect();
        let s = spectrum(&x, fs).unwrap();
        assert_eq!(s.amplitude.len(), 32);
        assert!((s.amplitude[20] - 1.0).abs() < 1e-12, "{}", s.amplitude[20]);
    }

    #[test]
    fn spectrum_errors_say_what_is_wrong() {
        let e = spectrum(&[1.0, 2.0, 3.0], 10.0).unwrap_err();
        assert!(e.is_input());
        let m = e.to_string();
        assert!(
            m.contains("number of samples") && m.contains("at least 4"),
            "{m}"
        );
        let e = spectrum(&[0.0; 8], f64::NAN).unwrap_err();
        assert!(e.to_string().contains("sample rate"), "{e}");
    }

    #[test]
    fn orbit_classes_and_their_evidence() {
        // Period 2 around a large static offset: the tolerance is relative to the
        // orbit's size (2), so the 1e6 offset does not loosen it.
        let x: Vec<f64> = (0..40)
            .map(|i| 1e6 + if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let y: Vec<f64> = (0..40)
            .map(|i| if i % 2 == 0 { 0.5 } else { -0.5 })
            .collect();
        let c = classify_orbit(&[&x, &y], &[2.0, 1.0], 8, 1e-3);
        assert_eq!(c.kind, OrbitKind::Periodic);
        assert_eq!(c.period, Some(2));
        assert_eq!(c.return_distances.len(), 8);
        assert!((c.return_distances[0] - 1.0).abs() < 1e-12); // |1 − (−1)| / 2
        assert_eq!(c.return_distances[1], 0.0);
        // A fixed point with rounding-level scatter (1e-10 of the orbit) is period 1:
        // the old magnitude-relative floor could call this "not repeating".
        let f: Vec<f64> = (0..40)
            .map(|i| 3.0 + 1e-10 * ((i * 7919) % 13) as f64)
            .collect();
        let c = classify_orbit(&[&f, &f], &[1.0, 1.0], 8, 1e-3);
        assert_eq!(c.period, Some(1));
        // Quasi-periodic: rotation by an irrational angle on a circle.
        let w = 2.0 * std::f64::consts::PI * (5f64.sqrt() - 1.0) / 2.0;
        let qx: Vec<f64> = (0..50).map(|i| (w * i as f64).cos()).collect();
        let qy: Vec<f64> = (0..50).map(|i| (w * i as f64).sin()).collect();
        let c = classify_orbit(&[&qx, &qy], &[2.0, 2.0], 8, 1e-3);
        assert_eq!(c.kind, OrbitKind::QuasiPeriodic);
        assert_eq!(c.period, None);
        // Chaotic: two logistic maps at r = 4 from different seeds fill the square.
        let logistic = |x0: f64| {
            let mut l = vec![x0];
            for i in 1..50 {
                let p: f64 = l[i - 1];
                l.push(4.0 * p * (1.0 - p));
            }
            l
        };
        let (la, lb) = (logistic(0.3), logistic(0.7123));
        let c = classify_orbit(&[&la, &lb], &[1.0, 1.0], 8, 1e-3);
        assert_eq!(c.kind, OrbitKind::Chaotic);
        // Transient: a decaying spiral.
        let tx: Vec<f64> = (0..40)
            .map(|i| 0.8f64.powi(i) * (1.3 * i as f64).cos())
            .collect();
        let ty: Vec<f64> = (0..40)
            .map(|i| 0.8f64.powi(i) * (1.3 * i as f64).sin())
            .collect();
        let c = classify_orbit(&[&tx, &ty], &[2.0, 2.0], 8, 1e-3);
        assert_eq!(c.kind, OrbitKind::Transient);
    }

    #[test]
    fn largest_peaks_name_their_mesh_orders() {
        // Lines at 1, 7 and 8 f_m (f_m = 100 Hz), 7× the largest: all three are
        // listed, largest first, with orders exact at bin frequencies.
        let fs = 10_000.0;
        let n = 10_000;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                let w = 2.0 * std::f64::consts::PI * 100.0 * t;
                1.0 * w.sin() + 3.0 * (7.0 * w).sin() + 2.0 * (8.0 * w).sin()
            })
            .collect();
        let s = spectrum(&x, fs).unwrap();
        let p = largest_peaks(&s, 100.0, 3);
        let orders: Vec<f64> = p.iter().map(|p| p.mesh_order).collect();
        assert_eq!(orders, vec![7.0, 8.0, 1.0]);
        // Amplitudes read exactly at bin frequencies (coherent gain removed).
        assert!((p[0].amplitude - 3.0).abs() < 1e-9);
    }

    proptest::proptest! {
        /// The heap gives the peaks a full sort of the local maxima gives
        /// (largest first, ties in bin order, neighbours within 3 bins left out),
        /// on spectra of few distinct levels so that ties are common.
        #[test]
        fn largest_peaks_equal_a_full_sort(levels in proptest::collection::vec(0u8..6, 3..400), n in 0usize..12) {
            let s = Spectrum {
                frequency_hz: (0..levels.len()).map(|k| k as f64).collect(),
                amplitude: levels.iter().map(|&v| f64::from(v) * 0.5).collect(),
            };
            let a = &s.amplitude;
            let mut cand: Vec<usize> = (1..a.len())
                .filter(|&k| a[k] > a[k - 1] && (k + 1 == a.len() || a[k] >= a[k + 1]) && a[k] > 0.0)
                .collect();
            cand.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
            let mut want: Vec<usize> = Vec::new();
            for k in cand {
                if want.len() == n {
                    break;
                }
                if want.iter().all(|&q| q.abs_diff(k) > 3) {
                    want.push(k);
                }
            }
            let got: Vec<usize> = largest_peaks(&s, 1.0, n).iter().map(|p| p.frequency_hz as usize).collect();
            proptest::prop_assert_eq!(got, want);
        }
    }

    #[test]
    fn period_detection() {
        // Period-2 orbit in 2 dims.
        let mut p = Vec::new();
        for r in 0..20 {
            if r % 2 == 0 {
                p.extend_from_slice(&[1.0, 5.0]);
            } else {
                p.extend_from_slice(&[2.0, 4.0]);
            }
        }
        assert_eq!(detect_period(&p, 2, 8, 1e-6), Some(2));
        let q: Vec<f64> = (0..40).map(|i| (i as f64 * 0.7).sin()).collect();
        assert_eq!(detect_period(&q, 1, 8, 1e-6), None);
        let c: Vec<f64> = vec![1.0; 10];
        assert_eq!(detect_period(&c, 1, 8, 1e-6), Some(1));
        assert_eq!(
            bifurcation_points(&[1.0, 2.0, 1.0, 2.0], 4, 1e-3),
            vec![1.0, 2.0]
        );
    }

    #[test]
    fn contact_fractions_count_dead_zone_and_back_side() {
        let d = [2.0, 0.5, -0.5, -2.0];
        assert_eq!(contact_fractions(&d, 1.0), (0.5, 0.25));
        assert_eq!(dynamic_factor(&[1.0, 3.0, 2.0], 2.0), 1.5);
    }
}
