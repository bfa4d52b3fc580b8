//! Every example gives the numbers it gave before the typed pipeline.
//!
//! `tests/golden/<example>__<command>.json` is the `--json` output of the
//! pre-pipeline binary (commit 43265be) for every example and command that
//! succeeded there, except the three Gmsh housing modal runs (a minute each in a
//! debug build; `structure_cli.rs` covers the housing). Each is recomputed here
//! through `Inputs::from_case` → `run` → `Outcome::to_json` and compared number
//! by number.
//!
//! Tolerance: relative 1e-12 (with an absolute floor of 1e-12 × the largest
//! magnitude of the same array or object, for values that cross zero). The
//! pipeline runs the same arithmetic in the same order, so the numbers agree to
//! the last bit on one machine; 1e-12 leaves room only for a different FMA
//! contraction (herringbone-ode picks the AVX2/FMA copy at run time: the two paths
//! differ by ~2e-14, tests/fma_paths.rs). Keys may be added (the new JSON is a
//! superset); none may disappear. Exceptions, each with its reason:
//! * `wall_time_s`: a measurement;
//! * the amplitudes of the multibody start-up's spectral peaks
//!   (`speed_spectrum_peaks[*].amplitude_deg_s`, `force_spectrum_peaks[*].amplitude_n`):
//!   the one spectrum (herringbone-analysis) uses the periodic Hann window where the
//!   multibody stage had its own symmetric one. The two windows' coherent gains
//!   differ by O(1/N) for the N ≈ 2 500–9 000 steady samples, so these are compared
//!   at relative 1e-3 (the largest change over the examples is 4.2e-4); peak
//!   frequencies are unchanged (docs/validation.md, "One spectrum").
//!
//! Regenerated, with the reason: the eight 12-DOF and 6-DOF `*__simulate` files
//! (bench_12dof_lumped, paper000_contact_ratio_{272,330,407,study},
//! paper000_marine_17x44, paper001_31x102, paper001_stiffness_hub) were written
//! anew by this tree's `herringbone simulate --json` when the mesh-in pulse's
//! sine became `half_sine::half_wave_sin` (≤ 2 ulp from libm's `sin`, computed
//! across the SIMD batch's lanes). That last-bit change of the excitation moved
//! the adaptive DP54 runs onto other step sequences (0.04–0.7 % more or fewer
//! steps), and with them every result by the integration's own accuracy: at most
//! 4.8e-4 relative (a 5th mesh harmonic), typically 1e-5–2e-4, while the orbit
//! statistics that measure non-periodicity (`cycle_to_cycle_change`,
//! `orbit.return_distances`) moved by up to 50 % of their small values. Those are
//! the numbers' reproducibility under a perturbation at rounding level, recorded
//! in docs/validation.md ("Reproducibility of the lumped runs"). Two
//! consequences: these files pin at 1e-12 keys the old ones did not have
//! (`bearing_forces`, `orbit`, `largest_spectrum_peaks`, `assumptions`, …, the
//! later summary), and they hold for the x86-64 AVX2/FMA copy the CI machines run:
//! on a CPU without FMA the portable copy's last-bit differences would move the
//! DP54 runs by the same ≤ 5e-4, beyond the 1e-12 above (which covers only the
//! fixed-step and non-integrating outputs there).

use herringbone::{run, Analysis, Case, Inputs};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The multibody spectral-peak amplitudes moved by the window fix, and the
/// tolerance that bounds the move.
fn spectrum_fix_tolerance(path: &str) -> Option<f64> {
    let key = path.rsplit('.').next().unwrap_or(path);
    let in_peaks = path.contains("speed_spectrum_peaks[") || path.contains("force_spectrum_peaks[");
    (in_peaks && key.starts_with("amplitude_")).then_some(1e-3)
}

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn analysis(command: &str) -> Analysis {
    match command {
        "geometry" => Analysis::Geometry,
        "stiffness" => Analysis::Stiffness,
        "impact" => Analysis::Impact,
        "simulate" => Analysis::Simulate,
        "modal" => Analysis::Modal,
        "response" => Analysis::Response { forces: None },
        other => panic!("unknown command {other}"),
    }
}

fn case_path(example: &str) -> PathBuf {
    let top = examples_dir().join(format!("{example}.toml"));
    if top.exists() {
        top
    } else {
        examples_dir()
            .join("housing")
            .join(format!("{example}.toml"))
    }
}

/// Largest magnitude among the numbers directly in `v` (an array or object).
fn scale_of(v: &Value) -> f64 {
    let nums: Vec<f64> = match v {
        Value::Array(a) => a.iter().filter_map(Value::as_f64).collect(),
        Value::Object(m) => m.values().filter_map(Value::as_f64).collect(),
        _ => vec![],
    };
    nums.iter().fold(0.0f64, |a, &b| a.max(b.abs()))
}

fn compare(path: &str, want: &Value, got: &Value, scale: f64, diffs: &mut Vec<String>) {
    let key = path.rsplit('.').next().unwrap_or(path);
    if key == "wall_time_s" {
        return;
    }
    let rel = spectrum_fix_tolerance(path).unwrap_or(1e-12);
    match (want, got) {
        (Value::Object(a), Value::Object(b)) => {
            let s = scale_of(want);
            for (k, va) in a {
                match b.get(k) {
                    Some(vb) => compare(&format!("{path}.{k}"), va, vb, s, diffs),
                    None => diffs.push(format!("{path}.{k}: missing")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                diffs.push(format!("{path}: length {} -> {}", a.len(), b.len()));
                return;
            }
            let s = scale_of(want);
            for (i, (va, vb)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), va, vb, s, diffs);
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let tol = rel * x.abs().max(y.abs()) + 1e-12 * scale;
            if (x - y).abs() > tol {
                diffs.push(format!("{path}: {x:e} -> {y:e}"));
            }
        }
        (a, b) if a == b => {}
        (a, b) => diffs.push(format!("{path}: {a} -> {b}")),
    }
}

#[test]
fn every_example_reproduces_its_pre_pipeline_numbers() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 50, "golden files missing: {}", files.len());
    let mut failures = Vec::new();
    for f in &files {
        let stem = f.file_stem().unwrap().to_str().unwrap();
        let (example, command) = stem.split_once("__").unwrap();
        let want: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        let case = Case::load(&case_path(example)).unwrap();
        let got = Inputs::from_case(&case)
            .and_then(|i| run(&i, &analysis(command)))
            .and_then(|o| o.to_json());
        match got {
            Ok(got) => {
                let mut diffs = Vec::new();
                compare(stem, &want, &got, 0.0, &mut diffs);
                if !diffs.is_empty() {
                    let n = diffs.len();
                    diffs.truncate(8);
                    failures.push(format!("{stem}: {n} differences: {}", diffs.join("; ")));
                }
            }
            Err(e) => failures.push(format!("{stem}: failed: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
