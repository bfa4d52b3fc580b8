//! Tolerance study: K random gearboxes of one ISO 1328-1:2013 accuracy grade.
//!
//! `herringbone tolerance CASE --grade N --samples K [--seed S]` is a sweep
//! ([`crate::sweep::run`]) over `deviations.sample = 0..K` of the case with
//! `deviations.grade = N` and `deviations.seed = S` set, so every sample is a sweep
//! point: written to `DIR/points/` as it finishes, resumed when rerun, shardable
//! (`--shard I/N`; a run without `--shard` over the same directory then resumes every
//! point and gives the statistics of all of them). The deviations of sample i are
//! `iso1328::draw(sizes, N, S, i)` (the case's `[deviations]` stage draws them; this
//! module re-draws them for the rank correlations).
//!
//! ## Statistics ([`summarize`])
//! For each output (RMS mesh and axial acceleration, dynamic factor, peak dynamic
//! mesh force, DTE peak to peak, and every bearing-force or root-stress key the
//! analysis reports) over the n samples that ran:
//! * mean, sample standard deviation, extremes;
//! * the 5th, 50th and 95th percentiles, estimated by Hyndman & Fan's type 7
//!   (linear between order statistics: Q(p) = x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋)),
//!   h = (n − 1)p + 1), each with a **distribution-free 95 % confidence interval from
//!   order statistics**: the number of samples below the true quantile ξ_p is
//!   B ~ Binomial(n, p), so [x_(l), x_(u)] with l the largest index having
//!   P(B ≤ l − 1) ≤ 2.5 % and u the smallest with P(B ≤ u − 1) ≥ 97.5 % covers ξ_p
//!   with probability P(l ≤ B ≤ u − 1) ≥ 95 % whatever the distribution (Hahn &
//!   Meeker, *Statistical Intervals*, 1991, §5.2). When n is too small, the interval
//!   is clipped to the sample's extremes and the achieved coverage is reported. Its
//!   width shrinks as 1/√n: (u − l) ≈ 2·1.96·√(n p (1 − p)) order statistics spaced
//!   1/(n f(ξ_p)) apart;
//! * convergence: the same estimates from the first k samples, k = 10, 20, 50, 100, …, n;
//! * Spearman's rank correlation ρ (Pearson's correlation of the ranks, ties given
//!   their mean rank) of each output with each deviation feature
//!   ([`herringbone_geometry::deviation::iso1328::features`]), with the 5 % threshold
//!   1.96/√(n − 1) of ρ under independence.
//!
//! ## Peak root stress and bearing forces ([`Derivation`])
//! The 12-DOF run reports the dynamic factor K_v = W_max / W_static, the peak
//! dynamic mesh force W_max of a half and its bearing forces, but no root stress,
//! so each sample's outcome is completed before the statistics:
//! * **peak root stress** σ_F of the pinion and of the gear (the larger of the two
//!   halves): the ISO 6336-3 tooth-root stress σ_F = σ_F0 K_A K_v K_Fβ K_Fα of the
//!   case's `[rating]` ([`herringbone_stress::rating::rate`]) with K_v from the run
//!   (`max(1, dynamic_factor)`, as the `stress` analysis takes it) and the sample's
//!   own drawn deviations where ISO 6336-1 uses deviations: f_pb = max|f_pt,i| cos α_t
//!   over both gears (K_Hα, K_Fα), f_fα = max f_fα,i (K_Hα via y_α), and per half the
//!   mesh misalignment f_ma = |mean f_Hβ,pinion + mean f_Hβ,gear| (the systematic
//!   helix slopes of the two flanks add, as in the LTCA; K_Hβ, K_Fβ); the rating's
//!   accuracy grade is the study's (its ISO 1328-1:1995 tolerances are only used where
//!   no drawn value replaces them);
//! * **peak bearing forces**: the 12-DOF run's own, dynamic: each half-body's
//!   support force F_b = k_b x + c_b ẋ over the kept cycles
//!   ([`herringbone_dynamics::bearing`]; `peak_bearing_force_n` along the line of
//!   action and `peak_axial_bearing_force_n` axially, the largest over the bearings,
//!   and per body `peak_bearing_force_pinion_n`, `peak_bearing_force_gear_n`,
//!   `peak_axial_bearing_force_gear_n`, `peak_net_axial_bearing_force_gear_n`;
//!   with the pinion floating axially the gear's are the only axial bearings, so
//!   `peak_axial_bearing_force_n` is `peak_axial_bearing_force_gear_n` by
//!   construction and the study lists it once, saying so in its notes).
//!   Only an outcome without them (the 6-DOF and torsional models) gets the
//!   **quasi-static estimate**, stated as an assumption in the notes: a half's mesh
//!   force W acts on each body along the line of action with cos β W and axially
//!   with sin β W, so the peaks are cos β W_max (`peak_bearing_force_n`) and
//!   |sin β| W_max (`peak_axial_bearing_force_n`). It neglects the bodies' inertia
//!   m ẍ (exact below the bearing resonances) and, axially, the shaft between the
//!   halves, which takes the share 2 k_gz12 / (k_gz + 2 k_gz12) of it (an upper
//!   bound); both are W_max times a constant, so their rank correlations equal those
//!   of `max_dynamic_mesh_force_n`.
//!
//! An analysis that reports its own root stress or bearing force keys keeps them (a
//! key the outcome has is never replaced), and each is stated in the study's notes.

use crate::case::Case;
use crate::inputs::Inputs;
use crate::run::Analysis;
use crate::sweep::{self, Shard, SweepKey, SweepOutcome, SweepSpec};
use herringbone_core::{Error, Result};
use herringbone_geometry::deviation::iso1328::{self, Tolerances};
use herringbone_geometry::deviation::{GearDeviations, GearSize, ToothDeviation};
use herringbone_geometry::GearPair;
use herringbone_report::tolerance::{
    ConvergencePoint, Correlation, FailedSample, OutputStats, Quantile, SampleRow, ToleranceSummary,
};
use herringbone_stress::rating::{self, HalfRating, KvSource, RatingSettings};
use serde_json::Value;
use std::path::PathBuf;

pub use herringbone_report::tolerance as report;

/// Largest number of samples of one study (each is a full analysis).
pub const MAX_SAMPLES: usize = 100_000;
/// Largest seed: sweep values are f64, exact for integers up to 2^53.
pub const MAX_SEED: u64 = 1 << 53;
/// The percentiles reported.
pub const PERCENTILES: [f64; 3] = [0.05, 0.5, 0.95];
/// Confidence level of the percentile intervals.
pub const CONFIDENCE: f64 = 0.95;
/// The case key swept.
pub const SAMPLE_KEY: &str = "deviations.sample";

/// Outcome keys taken as outputs when the analysis reports them, in this order;
/// then every numeric key naming a bearing force or a root stress.
pub const OUTPUT_KEYS: &[&str] = &[
    "rms_mesh_acceleration_m_s2",
    "rms_axial_acceleration_m_s2",
    "dynamic_factor",
    "max_dynamic_mesh_force_n",
    "dte_peak_to_peak_um",
    ROOT_STRESS_KEYS[0],
    ROOT_STRESS_KEYS[1],
    BEARING_KEYS[0],
    BEARING_KEYS[1],
    // The multibody start-up's own (papers 002/003: the start-up peak and the steady
    // fluctuation); absent from a lumped outcome, so left out there.
    "startup_peak_mesh_force_n",
    "steady_mesh_force_fluctuation_n",
    "steady_speed_range_deg_s",
];

/// The peak root stresses [`Derivation`] adds (pinion, gear).
pub const ROOT_STRESS_KEYS: [&str; 2] =
    ["peak_root_stress_pinion_mpa", "peak_root_stress_gear_mpa"];
/// The peak bearing forces of the 12-DOF run, which [`Derivation`] estimates
/// quasi-statically for an outcome without them (line of action, axial).
pub const BEARING_KEYS: [&str; 2] = ["peak_bearing_force_n", "peak_axial_bearing_force_n"];

/// (all-bearings key, a body's key, the other body's key in that direction, why): the
/// first is the second by construction when the outcome lacks the third
/// ([`output_keys`] then lists only the first). Only the axial direction: a
/// 12-DOF run has line-of-action bearings on both bodies (so
/// `peak_bearing_force_n` is the larger of the pinion's and the gear's, equal to
/// one of them only as the case makes it), and the gear always has axial ones.
const SAME_BY_CONSTRUCTION: [(&str, &str, &str, &str); 1] = [(
    BEARING_KEYS[1],
    "peak_axial_bearing_force_gear_n",
    "peak_axial_bearing_force_pinion_n",
    "the pinion floats axially, so the gear's half-bearings are the only axial ones",
)];

/// What completes each sample's outcome with a peak root stress and bearing forces
/// (module docs).
#[derive(Debug, Clone)]
pub struct Derivation {
    pair: GearPair,
    rating: RatingSettings,
    sizes: [GearSize; 2],
    grade: u8,
    seed: u64,
}

impl Derivation {
    /// From the study's inputs (the case with its grade and seed set).
    pub fn new(inputs: &Inputs, grade: u8, seed: u64) -> Result<Derivation> {
        let pair = inputs.pair()?.clone();
        let mut rating = inputs.rating.clone();
        rating.accuracy_grade = grade as f64;
        Ok(Derivation {
            sizes: gear_sizes(inputs)?,
            pair,
            rating,
            grade,
            seed,
        })
    }

    /// The rating settings of `sample`: the study's with the sample's drawn f_pb, f_fα
    /// and f_ma.
    pub fn rating_of(&self, sample: u64) -> RatingSettings {
        let dev = iso1328::draw(self.sizes, self.grade, self.seed, sample);
        let teeth = || {
            [&dev.pinion, &dev.gear]
                .into_iter()
                .flat_map(|g| g.halves.iter().flatten())
        };
        let max_abs =
            |f: fn(&ToothDeviation) -> f64| teeth().fold(0.0f64, |a, t| a.max(f(t).abs()));
        let mut rs = self.rating.clone();
        let cos_at = self.pair.transverse_pressure_angle.cos();
        rs.base_pitch_deviation_um = Some(max_abs(|t| t.f_pt) * cos_at * 1e6);
        rs.profile_form_deviation_um = Some(max_abs(|t| t.f_fa) * 1e6);
        for (h, f_ma) in rs.f_ma_um.iter_mut().enumerate() {
            let mean = |g: &GearDeviations| {
                let t = &g.halves[h];
                t.iter().map(|x| x.f_hb).sum::<f64>() / t.len().max(1) as f64
            };
            *f_ma = Some((mean(&dev.pinion) + mean(&dev.gear)).abs() * 1e6);
        }
        rs
    }

    /// Add the peak root stresses and, to an outcome without its own, the
    /// quasi-static bearing forces to a sample's outcome object (keys it already
    /// has are kept); the error of the rating, if it failed.
    pub fn apply(&self, sample: u64, v: &mut Value) -> std::result::Result<(), String> {
        let Some(obj) = v.as_object_mut() else {
            return Ok(());
        };
        if let Some(w) = obj.get("max_dynamic_mesh_force_n").and_then(Value::as_f64) {
            let (sb, cb) = self.pair.helix_angle.sin_cos();
            for (k, x) in BEARING_KEYS.iter().zip([cb.abs() * w, sb.abs() * w]) {
                obj.entry(k.to_string()).or_insert(Value::from(x));
            }
        }
        if ROOT_STRESS_KEYS.iter().all(|k| obj.contains_key(*k)) {
            return Ok(());
        }
        let Some(df) = obj.get("dynamic_factor").and_then(Value::as_f64) else {
            return Ok(());
        };
        let r = rating::rate(
            &self.pair,
            &self.rating_of(sample),
            KvSource::FromRun(df.max(1.0)),
        )
        .map_err(|e| e.to_string())?;
        let peak =
            |f: fn(&HalfRating) -> f64| r.halves.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let stresses = [peak(|h| h.pinion.sigma_f_mpa), peak(|h| h.gear.sigma_f_mpa)];
        for (k, x) in ROOT_STRESS_KEYS.iter().zip(stresses) {
            obj.entry(k.to_string()).or_insert(Value::from(x));
        }
        Ok(())
    }
}

/// The statistics of a study from each sample's outcome (or error), each outcome
/// first completed by [`Derivation::apply`]: what the CLI and the Python package call.
pub fn summarize_study(
    inputs: &Inputs,
    grade: u8,
    seed: u64,
    mut points: Vec<(u64, std::result::Result<Value, String>)>,
) -> Result<ToleranceSummary> {
    let sizes = gear_sizes(inputs)?;
    let mut notes = Vec::new();
    // Samples whose outcome had its own bearing forces, and those estimated.
    let (mut from_run, mut quasi) = (0usize, 0usize);
    match Derivation::new(inputs, grade, seed) {
        Ok(d) => {
            let mut first_err: Option<(u64, String)> = None;
            for (s, r) in points.iter_mut() {
                if let Ok(v) = r {
                    match v.get(BEARING_KEYS[0]) {
                        Some(_) => from_run += 1,
                        None if v.get("max_dynamic_mesh_force_n").is_some() => quasi += 1,
                        None => {}
                    }
                    if let Err(e) = d.apply(*s, v) {
                        first_err.get_or_insert((*s, e));
                    }
                }
            }
            if let Some((s, e)) = first_err {
                notes.push(format!(
                    "ISO 6336 rating of sample {s} failed (no peak root stress for it): {e}"
                ));
            }
        }
        Err(e) => notes.push(format!(
            "no peak root stress (nor a quasi-static bearing force): {e}"
        )),
    }
    let mut summary = summarize(&inputs.case.file, grade, seed, sizes, &points);
    let has = |k: &str| summary.outputs.iter().any(|o| o.key == k);
    if has(ROOT_STRESS_KEYS[0]) {
        notes.push(format!(
            "peak root stress: ISO 6336-3 sigma_F of the case's [rating] with K_v = max(1, dynamic_factor) of each sample and its drawn f_pb = max|f_pt| cos(alpha_t), f_falpha, f_ma per half (rating.accuracy_grade = {grade} where no drawn value replaces it; a given rating.base_pitch_deviation_um, profile_form_deviation_um or f_ma_um is replaced by the draw)"
        ));
    }
    if has(BEARING_KEYS[0]) && from_run > 0 {
        notes.push(format!(
            "peak bearing forces: from the run ({from_run} samples), k_b x + c_b xdot of each half-body's bearing over the kept cycles (dynamic: inertia, damping and the shaft between the halves included)"
        ));
    }
    if has(BEARING_KEYS[0]) && quasi > 0 {
        notes.push(format!(
            "peak bearing forces: quasi-static for {quasi} samples whose analysis reports none (assumed): cos(beta) W_max along the line of action (each body, per half) and |sin(beta)| W_max axial (the gear, per half); the bodies' inertia and the shaft between the halves are neglected, so they rank as max_dynamic_mesh_force_n does"
        ));
    }
    summary.notes.extend(notes);
    Ok(summary)
}

/// A tolerance study to run.
#[derive(Debug, Clone, PartialEq)]
pub struct ToleranceSpec {
    pub grade: u8,
    pub samples: usize,
    pub seed: u64,
    /// The analysis of every sample ([`Analysis::Simulate`] by default).
    pub analysis: Analysis,
    pub out_dir: Option<PathBuf>,
    pub shard: Option<Shard>,
    pub progress_bar: bool,
    pub command_line: Vec<String>,
}

impl Default for ToleranceSpec {
    fn default() -> Self {
        ToleranceSpec {
            grade: 6,
            samples: 100,
            seed: 0,
            analysis: Analysis::Simulate,
            out_dir: None,
            shard: None,
            progress_bar: false,
            command_line: Vec::new(),
        }
    }
}

/// The study's statistics and the sweep that ran it.
#[derive(Debug, Clone)]
pub struct ToleranceOutcome {
    pub summary: ToleranceSummary,
    pub sweep: SweepOutcome,
}

/// Check grade, samples and seed (exit 2 naming the option).
pub fn validate(grade: u8, samples: usize, seed: u64) -> Result<()> {
    if !iso1328::GRADES.contains(&grade) {
        return Err(Error::input(
            "--grade",
            grade.to_string(),
            "must be an ISO 1328-1:2013 flank tolerance class, an integer in [1, 11]",
        ));
    }
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(Error::input(
            "--samples",
            samples.to_string(),
            format!("must be an integer in [1, {MAX_SAMPLES}]"),
        ));
    }
    if seed > MAX_SEED {
        return Err(Error::input(
            "--seed",
            seed.to_string(),
            format!("must be an integer in [0, {MAX_SEED}] (2^53)"),
        ));
    }
    Ok(())
}

/// The case with `deviations.grade` and `deviations.seed` set (edited in place).
pub fn study_case(case: &Case, grade: u8, seed: u64) -> Result<Case> {
    let text = sweep::apply(
        case,
        &[
            ("deviations.grade".to_string(), grade as f64),
            ("deviations.seed".to_string(), seed as f64),
        ],
    )?;
    Case::from_text(text, &case.file)
}

/// The sweep of a study: `deviations.sample = 0..K`.
pub fn sweep_spec(spec: &ToleranceSpec) -> SweepSpec {
    SweepSpec {
        keys: vec![SweepKey {
            key: SAMPLE_KEY.to_string(),
            values: (0..spec.samples).map(|i| i as f64).collect(),
        }],
        analysis: Box::new(spec.analysis.clone()),
        out_dir: spec.out_dir.clone(),
        progress_bar: spec.progress_bar,
        shard: spec.shard,
        command_line: spec.command_line.clone(),
    }
}

/// The ISO 1328 sizes of the pair's pinion and gear (reference diameter, normal
/// module, face width of one helical half), as the `[deviations]` stage takes them.
pub fn gear_sizes(inputs: &Inputs) -> Result<[GearSize; 2]> {
    Ok(herringbone_geometry::deviation::case::sizes(inputs.pair()?))
}

/// Run the study of `spec` on the case of `inputs`.
pub fn run(inputs: &Inputs, spec: &ToleranceSpec) -> Result<ToleranceOutcome> {
    validate(spec.grade, spec.samples, spec.seed)?;
    let case = study_case(&inputs.case, spec.grade, spec.seed)?;
    let study = Inputs::from_case(&case)?;
    let sizes = gear_sizes(&study)?;
    let sw = sweep::run(&study, &sweep_spec(spec))?;
    let mut points: Vec<(u64, std::result::Result<Value, String>)> = Vec::new();
    for p in &sw.summary.points {
        let Some(sample) = p
            .assignments
            .iter()
            .find(|(k, _)| k == SAMPLE_KEY)
            .map(|(_, v)| *v as u64)
        else {
            continue;
        };
        if p.kind == "error" {
            let msg = p
                .result
                .get("error")
                .and_then(Value::as_str)
                .unwrap_or("failed")
                .to_string();
            points.push((sample, Err(msg)));
        } else {
            points.push((sample, Ok(p.result.clone())));
        }
    }
    let n_points = points.len();
    let mut summary = summarize_study(&study, spec.grade, spec.seed, points)?;
    summary.samples = spec.samples;
    summary.resumed = sw.summary.resumed_points;
    if let Some(s) = spec.shard {
        summary.notes.push(format!(
            "shard {}/{}: statistics over this shard's {} samples only; rerun without --shard on the same --out to resume every point and get the whole study",
            s.index,
            s.count,
            n_points
        ));
    }
    for (q, v, allowed) in sizes.iter().flat_map(iso1328::validity) {
        summary.notes.push(format!(
            "ISO 1328-1:2013 formulas are given for {q} {allowed}; this gear has {v}: tolerances extrapolated"
        ));
    }
    Ok(ToleranceOutcome { summary, sweep: sw })
}

/// The statistics of a study from each sample's outcome JSON (or its error): the
/// function the CLI and the Python package share.
pub fn summarize(
    case_file: &str,
    grade: u8,
    seed: u64,
    sizes: [GearSize; 2],
    points: &[(u64, std::result::Result<Value, String>)],
) -> ToleranceSummary {
    let mut ok: Vec<(u64, &Value)> = Vec::new();
    let mut failed = Vec::new();
    for (s, r) in points {
        match r {
            Ok(v) => ok.push((*s, v)),
            Err(e) => failed.push(FailedSample {
                sample: *s,
                error: e.clone(),
            }),
        }
    }
    ok.sort_by_key(|(s, _)| *s);
    failed.sort_by_key(|f| f.sample);
    let mut notes = Vec::new();
    let keys = output_keys(&ok, &mut notes);
    let mut rows: Vec<SampleRow> = Vec::with_capacity(ok.len());
    let mut feature_names: Vec<String> = Vec::new();
    for (s, v) in &ok {
        let feats = iso1328::features(&iso1328::draw(sizes, grade, seed, *s));
        if feature_names.is_empty() {
            feature_names = feats.iter().map(|(n, _)| n.clone()).collect();
        }
        rows.push(SampleRow {
            sample: *s,
            outputs: keys
                .iter()
                .map(|k| v.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN))
                .collect(),
            features: feats.into_iter().map(|(_, x)| x).collect(),
        });
    }
    if feature_names.is_empty() {
        feature_names = iso1328::features(&iso1328::draw(sizes, grade, seed, 0))
            .into_iter()
            .map(|(n, _)| n)
            .collect();
    }
    let outputs: Vec<OutputStats> = keys
        .iter()
        .enumerate()
        .map(|(j, k)| {
            let v: Vec<f64> = rows.iter().map(|r| r.outputs[j]).collect();
            output_stats(k, &v)
        })
        .collect();
    let mut correlations = Vec::new();
    for (j, k) in keys.iter().enumerate() {
        let y: Vec<f64> = rows.iter().map(|r| r.outputs[j]).collect();
        for (i, f) in feature_names.iter().enumerate() {
            let x: Vec<f64> = rows.iter().map(|r| r.features[i]).collect();
            correlations.push(Correlation {
                output: k.clone(),
                feature: f.clone(),
                spearman: spearman(&x, &y),
            });
        }
    }
    let n = rows.len();
    if outputs.iter().all(|o| o.sd == 0.0) && n > 1 {
        notes.push(
            "every output is the same in every sample: the analysis does not see these deviations"
                .to_string(),
        );
    }
    ToleranceSummary {
        case_file: case_file.to_string(),
        grade,
        seed,
        samples: points.len(),
        resumed: 0,
        failed,
        tolerances: [Tolerances::of(&sizes[0], grade), Tolerances::of(&sizes[1], grade)],
        outputs,
        features: feature_names,
        correlations,
        significance_5pct: if n > 1 {
            1.96 / ((n - 1) as f64).sqrt()
        } else {
            1.0
        },
        method: format!(
            "percentiles: Hyndman-Fan type 7; {:.0} % intervals: distribution-free, from order statistics (binomial)",
            CONFIDENCE * 100.0
        ),
        rows,
        notes,
    }
}

/// The outputs present as finite numbers in every sample that ran.
fn output_keys(ok: &[(u64, &Value)], notes: &mut Vec<String>) -> Vec<String> {
    let Some((_, first)) = ok.first() else {
        return Vec::new();
    };
    let mut keys: Vec<String> = OUTPUT_KEYS
        .iter()
        .filter(|k| first.get(**k).is_some())
        .map(|k| k.to_string())
        .collect();
    if let Some(obj) = first.as_object() {
        let mut extra: Vec<String> = obj
            .iter()
            .filter(|(k, v)| {
                (k.contains("bearing") || k.contains("root_stress"))
                    && v.as_f64().is_some()
                    && !OUTPUT_KEYS.contains(&k.as_str())
            })
            .map(|(k, _)| k.clone())
            .collect();
        extra.sort();
        keys.extend(extra);
    }
    keys.retain(|k| {
        let all = ok
            .iter()
            .all(|(_, v)| v.get(k).and_then(Value::as_f64).is_some_and(f64::is_finite));
        if !all {
            notes.push(format!(
                "`{k}` is missing or not finite in some samples: left out"
            ));
        }
        all
    });
    // An all-bearings peak is the largest over every body's half-bearings
    // (`with_bearing_forces` of herringbone_dynamics::simulate); with no channel of
    // the other body in that direction (the axially floating pinion has no axial
    // bearing, so no `peak_axial_bearing_force_pinion_n`) it is the one body's peak
    // by construction: the study lists it once.
    for (all, body, other, why) in SAME_BY_CONSTRUCTION {
        if keys.iter().any(|k| k == all)
            && keys.iter().any(|k| k == body)
            && first.get(other).is_none()
        {
            keys.retain(|k| k != body);
            notes.push(format!(
                "`{all}` stands for `{body}` too, listed once: equal by construction ({why}; the outcome has no `{other}`); each sample's own summary keeps both keys"
            ));
        }
    }
    // Along the line of action both bodies have bearings: the all-bearings peak
    // equals one body's only as the case makes it, so both stay, with a note when
    // they coincide in every sample (a reader would take them for a duplicate).
    for body in ["peak_bearing_force_gear_n", "peak_bearing_force_pinion_n"] {
        let all = BEARING_KEYS[0];
        let listed = |k: &str| keys.iter().any(|x| x == k);
        let same = ok.iter().all(|(_, v)| {
            v.get(all).and_then(Value::as_f64) == v.get(body).and_then(Value::as_f64)
        });
        if listed(all) && listed(body) && same {
            notes.push(format!(
                "`{all}` equals `{body}` in every sample: that body's bearings carry the larger line-of-action force in this case (not by construction: both bodies have line-of-action bearings, so both keys are listed)"
            ));
        }
    }
    if !keys.iter().any(|k| k.contains("bearing")) {
        notes.push(
            "this analysis's outcome reports no bearing force: none in the study".to_string(),
        );
    }
    if !keys.iter().any(|k| k.contains("root_stress")) {
        notes.push(
            "this analysis's outcome reports no peak root stress: none in the study".to_string(),
        );
    }
    keys
}

fn output_stats(key: &str, v: &[f64]) -> OutputStats {
    let n = v.len();
    let mean = v.iter().sum::<f64>() / n.max(1) as f64;
    let sd = if n > 1 {
        (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let mut sorted = v.to_vec();
    sorted.sort_by(f64::total_cmp);
    OutputStats {
        key: key.to_string(),
        n,
        mean,
        sd,
        min: sorted.first().copied().unwrap_or(0.0),
        max: sorted.last().copied().unwrap_or(0.0),
        quantiles: quantiles_of_sorted(&sorted),
        convergence: convergence_ks(n)
            .into_iter()
            .map(|k| {
                let mut s = v[..k].to_vec();
                s.sort_by(f64::total_cmp);
                ConvergencePoint {
                    k,
                    mean: s.iter().sum::<f64>() / k as f64,
                    quantiles: quantiles_of_sorted(&s),
                }
            })
            .collect(),
    }
}

fn quantiles_of_sorted(sorted: &[f64]) -> Vec<Quantile> {
    PERCENTILES
        .iter()
        .map(|&p| quantile_with_ci(sorted, p, CONFIDENCE))
        .collect()
}

/// The prefix sizes of the convergence plot: 10, 20, 50, 100, 200, 500, … below n, then n.
pub fn convergence_ks(n: usize) -> Vec<usize> {
    let mut ks = Vec::new();
    let mut decade = 10usize;
    'outer: while decade < n {
        for m in [1, 2, 5] {
            let k = decade * m;
            if k >= n {
                break 'outer;
            }
            ks.push(k);
        }
        decade = decade.saturating_mul(10);
    }
    if n > 0 {
        ks.push(n);
    }
    ks
}

/// Hyndman–Fan type 7 quantile of sorted values (0 for none).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return 0.0;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// CDF of Binomial(n, p) at 0..=n, summed from log-space terms (no underflow of
/// (1 − p)^n for large n).
pub fn binomial_cdf(n: usize, p: f64) -> Vec<f64> {
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    let (lp, lq) = (p.ln(), (1.0 - p).ln());
    let mut logpmf = n as f64 * lq;
    let mut cdf = Vec::with_capacity(n + 1);
    let mut acc = 0.0;
    for k in 0..=n {
        acc += logpmf.exp();
        cdf.push(acc.min(1.0));
        if k < n {
            logpmf += ((n - k) as f64 / (k + 1) as f64).ln() + lp - lq;
        }
    }
    cdf
}

/// The order statistics (1-based `l`, `u`) of the distribution-free interval for the
/// p-quantile at `confidence`, and its exact coverage P(l ≤ B ≤ u − 1),
/// B ~ Binomial(n, p); clipped to [1, n].
pub fn order_statistic_interval(n: usize, p: f64, confidence: f64) -> (usize, usize, f64) {
    if n == 0 {
        return (0, 0, 0.0);
    }
    let a = (1.0 - confidence) / 2.0;
    let cdf = binomial_cdf(n, p);
    let f = |k: isize| -> f64 {
        if k < 0 {
            0.0
        } else {
            cdf[(k as usize).min(n)]
        }
    };
    // Largest l with P(B ≤ l − 1) ≤ a.
    let mut l = 0usize;
    while l < n && f(l as isize) <= a {
        l += 1;
    }
    // Smallest u with P(B ≤ u − 1) ≥ 1 − a.
    let mut u = l.max(1);
    while u <= n && f(u as isize - 1) < 1.0 - a {
        u += 1;
    }
    let l = l.max(1);
    let u = u.min(n);
    let coverage = (f(u as isize - 1) - f(l as isize - 1)).clamp(0.0, 1.0);
    (l, u, coverage)
}

/// The p-quantile of sorted values with its distribution-free interval.
pub fn quantile_with_ci(sorted: &[f64], p: f64, confidence: f64) -> Quantile {
    let n = sorted.len();
    let (l, u, coverage) = order_statistic_interval(n, p, confidence);
    let at = |i: usize| sorted.get(i.saturating_sub(1)).copied().unwrap_or(0.0);
    Quantile {
        p,
        estimate: quantile(sorted, p),
        ci_low: at(l),
        ci_high: at(u),
        coverage,
    }
}

/// Ranks 1..n, ties given their mean rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for k in &idx[i..=j] {
            r[*k] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's ρ: Pearson's correlation of the ranks; `None` when either is constant
/// or there are fewer than 3 pairs.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len().min(y.len());
    if n < 3 {
        return None;
    }
    let (rx, ry) = (ranks(&x[..n]), ranks(&y[..n]));
    let m = (n as f64 + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        let (a, b) = (a - m, b - m);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    if sxx == 0.0 || syy == 0.0 {
        return None;
    }
    Some((sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}
