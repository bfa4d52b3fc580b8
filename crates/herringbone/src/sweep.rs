//! Parameter studies: one or more case keys swept over values, points run in
//! parallel, each result written atomically, interrupted sweeps resumed.
//!
//! A key is a dotted case key (`pinion.addendum_coefficient`, `operating.pinion_speed_rpm`);
//! values are `V1,V2,…` or `start:stop:count` (count values, ends included). Every
//! combination of the keys' values is one point: the case's TOML table is edited
//! and the simulate pipeline run. With an output directory each point's result is
//! written to `DIR/points/<hash>.json` (hash of the edited case text) as soon as
//! it finishes, so a rerun skips finished points; at the end `DIR/sweep.csv`,
//! `DIR/rms_vs_<key>.svg` and `DIR/bifurcation_<key>.svg` are written.

use crate::case::Case;
use crate::pipeline;
use herringbone_core::{Error, Result};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// A sweep to run: the keys and their values, where to write, and whether to draw
/// a progress bar.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub keys: Vec<SweepKey>,
    pub out_dir: Option<PathBuf>,
    pub progress_bar: bool,
}

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepKey {
    pub key: String,
    pub values: Vec<f64>,
}

/// Parse `KEY=V1,V2,…` or `KEY=start:stop:count`.
pub fn parse_set(s: &str) -> Result<SweepKey> {
    let (key, vals) = s
        .split_once('=')
        .ok_or_else(|| Error::input("--set", s, "must be KEY=V1,V2,... or KEY=start:stop:count"))?;
    let key = key.trim().to_string();
    if key.is_empty() || !key.contains('.') {
        return Err(Error::input(
            "--set",
            s,
            "KEY must be a dotted case key such as pinion.addendum_coefficient",
        ));
    }
    let num = |t: &str| -> Result<f64> {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| Error::input(format!("--set {key}"), t, "values must be finite numbers"))
    };
    let values = if vals.contains(':') {
        let parts: Vec<&str> = vals.split(':').collect();
        if parts.len() != 3 {
            return Err(Error::input(
                format!("--set {key}"),
                vals,
                "a range is start:stop:count",
            ));
        }
        let (a, b) = (num(parts[0])?, num(parts[1])?);
        let n = num(parts[2])?;
        if !(n >= 1.0 && n.fract() == 0.0 && n <= 100_000.0) {
            return Err(Error::input(
                format!("--set {key}"),
                parts[2],
                "count must be an integer in [1, 100000]",
            ));
        }
        let n = n as usize;
        if n == 1 {
            vec![a]
        } else {
            (0..n)
                .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
                .collect()
        }
    } else {
        vals.split(',').map(num).collect::<Result<Vec<f64>>>()?
    };
    if values.is_empty() {
        return Err(Error::input(
            format!("--set {key}"),
            vals,
            "needs at least one value",
        ));
    }
    Ok(SweepKey { key, values })
}

/// Every combination of the keys' values (the first key varies slowest).
pub fn points(keys: &[SweepKey]) -> Vec<Vec<(String, f64)>> {
    let mut out: Vec<Vec<(String, f64)>> = vec![Vec::new()];
    for k in keys {
        let mut next = Vec::with_capacity(out.len() * k.values.len());
        for p in &out {
            for &v in &k.values {
                let mut q = p.clone();
                q.push((k.key.clone(), v));
                next.push(q);
            }
        }
        out = next;
    }
    out
}

/// The case text with `assignments` applied (existing integer keys stay integers).
pub fn apply(case: &Case, assignments: &[(String, f64)]) -> Result<String> {
    let mut table = case.table()?;
    for (key, v) in assignments {
        let parts: Vec<&str> = key.split('.').collect();
        let mut cur = &mut table;
        for (i, part) in parts.iter().enumerate() {
            if i + 1 == parts.len() {
                let val = match cur.get(*part) {
                    Some(toml::Value::Integer(_)) if v.fract() == 0.0 => {
                        toml::Value::Integer(*v as i64)
                    }
                    // A real key written as `0` in the file takes fractions; a
                    // key that must be an integer (`teeth`) is refused by its
                    // stage with its own message.
                    Some(toml::Value::Integer(_)) | Some(toml::Value::Float(_)) | None => {
                        toml::Value::Float(*v)
                    }
                    Some(other) => {
                        return Err(Error::input(
                            format!("--set {key}"),
                            other,
                            "only numeric case keys can be swept",
                        ))
                    }
                };
                cur.insert(part.to_string(), val);
            } else {
                let e = cur
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                cur = match e {
                    toml::Value::Table(t) => t,
                    _ => {
                        return Err(Error::input(
                            format!("--set {key}"),
                            part,
                            "is not a table in the case",
                        ))
                    }
                };
            }
        }
    }
    toml::to_string(&table).map_err(|e| Error::io("<sweep case>", e))
}

/// FNV-1a 64-bit hash (stable across runs and platforms) as 16 hex digits.
pub fn hash(text: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

/// One point's outcome.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub assignments: Vec<(String, f64)>,
    /// The simulate summary (interface keys), or an `error` message.
    pub result: Value,
    /// Poincaré section of Δ₁ (µm) over the last kept cycles, for the bifurcation diagram.
    pub poincare_delta_um: Vec<f64>,
    /// True if taken from a previous run's file.
    pub resumed: bool,
}

impl PointResult {
    fn to_json(&self) -> Value {
        let set: serde_json::Map<String, Value> = self
            .assignments
            .iter()
            .map(|(k, v)| (k.clone(), json!(v)))
            .collect();
        json!({ "set": set, "result": self.result, "poincare_delta_1_um": self.poincare_delta_um })
    }
}

/// Runs one point of a model the facade does not run itself (the contact
/// multibody model, whose summary the CLI builds) and returns its summary.
pub type PointRunner = dyn Fn(&Case) -> Result<Value> + Sync;

/// Run one point.
fn run_point(
    case: &Case,
    a: &[(String, f64)],
    runner: Option<&PointRunner>,
) -> Result<(Value, Vec<f64>)> {
    let text = apply(case, a)?;
    let c = Case::from_text(text, &case.file)?;
    if c.get_str("model.kind")?.as_deref() == Some("multibody") {
        let run = runner.ok_or_else(|| {
            Error::input(
                "model.kind",
                "multibody",
                "this sweep runner has no multibody model; use the herringbone CLI",
            )
        })?;
        return Ok((run(&c)?, Vec::new()));
    }
    let out = pipeline::simulate(&c)?;
    let spp = out.settings.samples_per_period as usize;
    let d: Vec<f64> = herringbone_analysis::poincare(&out.record.delta[0], spp, 0)
        .iter()
        .map(|x| x * 1e6)
        .collect();
    let tail = d[d.len().saturating_sub(50)..].to_vec();
    Ok((out.to_json()?, tail))
}

/// The whole sweep's outcome.
#[derive(Debug, Clone)]
pub struct SweepOutcome {
    pub keys: Vec<SweepKey>,
    pub points: Vec<PointResult>,
    pub out_dir: Option<PathBuf>,
}

impl SweepOutcome {
    /// JSON summary: keys and every point.
    pub fn to_json(&self) -> Value {
        json!({
            "keys": self.keys.iter().map(|k| json!({"key": k.key, "values": k.values})).collect::<Vec<_>>(),
            "points": self.points.iter().map(|p| p.to_json()).collect::<Vec<_>>(),
            "resumed_points": self.points.iter().filter(|p| p.resumed).count(),
            "failed_points": self.points.iter().filter(|p| p.result.get("error").is_some()).count(),
        })
    }
}

/// Run a sweep. `progress` draws a bar on stderr.
pub fn run(
    case: &Case,
    keys: Vec<SweepKey>,
    out_dir: Option<&Path>,
    progress: bool,
) -> Result<SweepOutcome> {
    run_with(case, keys, out_dir, progress, None)
}

/// [`run`], with `runner` for the models the facade does not run itself
/// (`[model] kind = "multibody"`).
pub fn run_with(
    case: &Case,
    keys: Vec<SweepKey>,
    out_dir: Option<&Path>,
    progress: bool,
    runner: Option<&PointRunner>,
) -> Result<SweepOutcome> {
    if keys.is_empty() {
        return Err(Error::input(
            "--set",
            "<none>",
            "give at least one --set KEY=VALUES",
        ));
    }
    let pts = points(&keys);
    // Check every assignment up front so bad keys fail before any work.
    for p in &pts {
        let text = apply(case, p)?;
        Case::from_text(text, &case.file)?;
    }
    let bar = if progress {
        let b = indicatif::ProgressBar::new(pts.len() as u64);
        b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
        if let Ok(st) = indicatif::ProgressStyle::with_template(
            "sweep {bar:40} {pos}/{len} points, {elapsed} elapsed, eta {eta}",
        ) {
            b.set_style(st);
        }
        b
    } else {
        indicatif::ProgressBar::hidden()
    };
    let point_dir = out_dir.map(|d| d.join("points"));
    let results: Vec<Result<PointResult>> = pts
        .par_iter()
        .map(|a| {
            let text = apply(case, a)?;
            let file = point_dir
                .as_ref()
                .map(|d| d.join(format!("{}.json", hash(&text))));
            if let Some(f) = &file {
                if let Ok(s) = std::fs::read_to_string(f) {
                    if let Ok(v) = serde_json::from_str::<Value>(&s) {
                        if let Some(r) = v.get("result") {
                            let pd = v
                                .get("poincare_delta_1_um")
                                .and_then(|x| x.as_array())
                                .map(|a| a.iter().filter_map(|x| x.as_f64()).collect())
                                .unwrap_or_default();
                            bar.inc(1);
                            return Ok(PointResult {
                                assignments: a.clone(),
                                result: r.clone(),
                                poincare_delta_um: pd,
                                resumed: true,
                            });
                        }
                    }
                }
            }
            let (result, pd) = match run_point(case, a, runner) {
                Ok(x) => x,
                // A failing point (no contact, solver failure) is recorded, not fatal.
                Err(e) => (json!({ "error": e.to_string() }), Vec::new()),
            };
            let pr = PointResult {
                assignments: a.clone(),
                result,
                poincare_delta_um: pd,
                resumed: false,
            };
            if let Some(f) = &file {
                herringbone_report::write_json(f, &pr.to_json())?;
            }
            bar.inc(1);
            Ok(pr)
        })
        .collect();
    bar.finish_and_clear();
    let points = results.into_iter().collect::<Result<Vec<_>>>()?;
    let outcome = SweepOutcome {
        keys,
        points,
        out_dir: out_dir.map(|d| d.to_path_buf()),
    };
    if let Some(d) = out_dir {
        write_tables(d, &outcome)?;
    }
    Ok(outcome)
}

const COLUMNS: &[&str] = &[
    "rms_mesh_acceleration_m_s2",
    "rms_axial_acceleration_m_s2",
    "max_dynamic_mesh_force_n",
    "dynamic_factor",
    "contact_loss_fraction",
    "back_side_contact_fraction",
];

fn write_tables(dir: &Path, o: &SweepOutcome) -> Result<()> {
    let ok: Vec<&PointResult> = o
        .points
        .iter()
        .filter(|p| p.result.get("error").is_none())
        .collect();
    // The interface columns first, then every other number the points share
    // (the multibody model's start-up and steady statistics, for example).
    let mut columns: Vec<String> = COLUMNS.iter().map(|s| s.to_string()).collect();
    if let Some(Value::Object(first)) = ok.first().map(|p| &p.result) {
        let mut extra: Vec<String> = first
            .iter()
            .filter(|(k, v)| {
                v.is_number()
                    && !COLUMNS.contains(&k.as_str())
                    && ok
                        .iter()
                        .all(|p| p.result.get(k.as_str()).is_some_and(Value::is_number))
            })
            .map(|(k, _)| k.clone())
            .collect();
        extra.sort();
        columns.extend(extra);
    }
    let mut headers: Vec<String> = o.keys.iter().map(|k| k.key.clone()).collect();
    headers.extend(columns.iter().cloned());
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
    for p in &ok {
        for (i, (_, v)) in p.assignments.iter().enumerate() {
            cols[i].push(*v);
        }
        for (j, c) in columns.iter().enumerate() {
            cols[o.keys.len() + j].push(
                p.result
                    .get(c.as_str())
                    .and_then(|x| x.as_f64())
                    .unwrap_or(0.0),
            );
        }
    }
    let h: Vec<&str> = headers.iter().map(|s| s.as_str()).collect();
    let c: Vec<&[f64]> = cols.iter().map(|v| v.as_slice()).collect();
    herringbone_report::write_csv(&dir.join("sweep.csv"), &h, &c)?;
    let key = &o.keys[0].key;
    let safe = key.replace('.', "_");
    // RMS vs the first key, one series per combination of the other keys.
    let mut groups: Vec<(String, Vec<&PointResult>)> = Vec::new();
    for p in &ok {
        let label = if p.assignments.len() > 1 {
            p.assignments[1..]
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(", ")
        } else {
            String::new()
        };
        match groups.iter_mut().find(|g| g.0 == label) {
            Some(g) => g.1.push(p),
            None => groups.push((label, vec![p])),
        }
    }
    let mut plot = herringbone_report::plot::LinePlot::new(
        "RMS accelerations over the sweep",
        key,
        "RMS acceleration (m/s²)",
    );
    for (label, g) in &groups {
        let x: Vec<f64> = g.iter().map(|p| p.assignments[0].1).collect();
        for (col, name) in [
            ("rms_mesh_acceleration_m_s2", "mesh"),
            ("rms_axial_acceleration_m_s2", "axial"),
        ] {
            let y: Vec<f64> = g
                .iter()
                .map(|p| p.result.get(col).and_then(|v| v.as_f64()).unwrap_or(0.0))
                .collect();
            let n = if label.is_empty() {
                name.to_string()
            } else {
                format!("{name} ({label})")
            };
            plot.line(&n, &x, &y);
        }
    }
    plot.write_svg(&dir.join(format!("rms_vs_{safe}.svg")))?;
    let mut bx = Vec::new();
    let mut by = Vec::new();
    for p in &ok {
        for v in herringbone_analysis::bifurcation_points(&p.poincare_delta_um, 50, 1e-4) {
            bx.push(p.assignments[0].1);
            by.push(v);
        }
    }
    let mut plot = herringbone_report::plot::LinePlot::new(
        "Bifurcation diagram: Poincaré section of the left mesh deflection",
        key,
        "Δ₁ at the mesh period (µm)",
    );
    plot.points("Poincaré points (last 50 cycles)", &bx, &by);
    plot.write_svg(&dir.join(format!("bifurcation_{safe}.svg")))?;
    Ok(())
}
