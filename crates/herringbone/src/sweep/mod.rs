//! Parameter studies: one or more case keys swept over values, any per-point
//! analysis, points run in parallel, each result written atomically with its
//! checksum, interrupted sweeps resumed, identical points computed once, and the
//! grid split into shards (Slurm job arrays) merged afterwards.
//!
//! A key is a dotted case key (`pinion.addendum_coefficient`, `operating.pinion_speed_rpm`);
//! values are `V1,V2,…` or `start:stop:count` (count values, ends included). Every
//! combination of the keys' values is one point: the case text is edited in place
//! (the file's other lines, and so the line numbers of messages, are kept),
//! validated ([`Inputs::from_case`]) and run with the sweep's analysis
//! ([`SweepSpec::analysis`], [`Analysis::Simulate`] by default). A point's result is
//! its outcome's JSON object (with its `provenance`), so a multibody point brings
//! its start-up peak and steady fluctuation as columns.
//!
//! ## Points on disk
//! With an output directory each point's result is written to
//! `DIR/points/<key>.json` as soon as it finishes. `<key>` is the SHA-256 of the
//! tool version, the git revision, the analysis and the edited case text, so a
//! rerun by the same build skips finished points and another build recomputes
//! them. Each file carries the SHA-256 of its content (`checksum_sha256`): a file
//! that was edited or damaged is recomputed, with a warning. A point that another
//! process (an identical sweep, another shard) is computing is locked
//! (`points/<key>.lock`, an advisory lock): this process waits for it and reads the
//! result instead of computing it twice.
//!
//! ## Shards
//! [`Shard`] `I/N` runs the unique points whose index in the grid is `I` modulo `N`,
//! writes them into `DIR/points/` and lists them in `DIR/shards/I-of-N.json`
//! (case text, grid, analysis, version); [`merge`] checks that all `N` shards ran
//! the same sweep and that every point is present exactly once, and gives the
//! sweep's outcome.
//!
//! ## Failed points
//! A point that fails (a bad value, no contact, a solver failure) is recorded with
//! its error (`result = {"error": …, "error_kind": "input" | "solver" | "io"}`) and
//! the others go on; [`SweepOutcome::failed`] lists them and the CLI exits non-zero
//! when any failed.
//!
//! ## Files
//! This file holds the grid (keys, points, the edited case texts, identities) and
//! [`run`]; `keys.rs` the check of the swept keys, `point.rs` one point (computed
//! or resumed, its file and lock; the runner [`run_point`] of sweeps driven point by
//! point), `shard.rs` shards and [`merge`].

use crate::case::{sha256_hex, Case};
use crate::inputs::Inputs;
use crate::run::Analysis;
use herringbone_core::{Error, Result};
use rayon::prelude::*;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::PathBuf;

pub use herringbone_report::sweep::{SweepKey, SweepOutcome, SweepPoint, SweepSummary};

mod driven;
mod keys;
mod point;
mod shard;

pub use driven::{check_grid, commit_driven};
use keys::check_keys;
pub use point::{clean_points, open_out_dir, poincare_tail, prune_points, run_point, PointRun};
use point::{do_job, Job};
use shard::write_shard_file;
pub use shard::{merge, Shard, MAX_SHARDS};

/// A sweep to run: the keys and their values, the analysis of every point, where
/// to write, which shard, and whether to draw a progress bar.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub keys: Vec<SweepKey>,
    /// The analysis run at every point ([`Analysis::Simulate`] by default; a sweep
    /// of sweeps is refused).
    pub analysis: Box<Analysis>,
    pub out_dir: Option<PathBuf>,
    pub progress_bar: bool,
    /// Run only this shard of the grid (needs `out_dir`).
    pub shard: Option<Shard>,
    /// The command line recorded in every point's provenance.
    pub command_line: Vec<String>,
}

impl Default for SweepSpec {
    fn default() -> Self {
        SweepSpec {
            keys: Vec::new(),
            analysis: Box::new(Analysis::Simulate),
            out_dir: None,
            progress_bar: false,
            shard: None,
            command_line: Vec::new(),
        }
    }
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

/// Largest number of points of one sweep (each is a full analysis; the grid and
/// its edited case texts are held in memory).
pub const MAX_POINTS: usize = 1_000_000;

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

/// The case text with `assignments` applied, edited in place: every other line of
/// the file stays where it was, with its comments; an existing integer key stays an
/// integer for an integral value; a key the file does not have is added to its
/// table.
pub fn apply(case: &Case, assignments: &[(String, f64)]) -> Result<String> {
    let mut doc = match case.text.parse::<toml_edit::DocumentMut>() {
        Ok(d) => d,
        // The case's own parser gives the message with line and column.
        Err(e) => {
            return Err(case
                .table()
                .err()
                .unwrap_or_else(|| Error::io(&case.file, e)))
        }
    };
    for (key, v) in assignments {
        let parts: Vec<&str> = key.split('.').collect();
        let (last, path) = parts
            .split_last()
            .ok_or_else(|| Error::input("--set", key, "KEY must be a dotted case key"))?;
        let mut cur: &mut dyn toml_edit::TableLike = doc.as_table_mut();
        for part in path {
            let item = cur.entry(part).or_insert(toml_edit::table());
            cur = item.as_table_like_mut().ok_or_else(|| {
                Error::input(
                    format!("--set {key}"),
                    part,
                    "is not a table in the case (only keys of a [section] or inline table can be swept)",
                )
            })?;
        }
        let integral = v.fract() == 0.0 && v.abs() < 9.0e15;
        match cur.get_mut(last) {
            Some(toml_edit::Item::Value(old)) => {
                let mut new = match old {
                    toml_edit::Value::Integer(_) if integral => toml_edit::Value::from(*v as i64),
                    // A real key written as `0` in the file takes fractions; a key
                    // that must be an integer (`teeth`) is refused by its stage
                    // with its own message.
                    toml_edit::Value::Integer(_) | toml_edit::Value::Float(_) => {
                        toml_edit::Value::from(*v)
                    }
                    other => {
                        return Err(Error::input(
                            format!("--set {key}"),
                            other.to_string().trim(),
                            "only numeric case keys can be swept",
                        ))
                    }
                };
                *new.decor_mut() = old.decor().clone();
                *old = new;
            }
            Some(_) => {
                return Err(Error::input(
                    format!("--set {key}"),
                    "<table>",
                    "only numeric case keys can be swept",
                ))
            }
            None => {
                cur.insert(last, toml_edit::value(*v));
            }
        }
    }
    Ok(doc.to_string())
}

/// The analysis's name in messages and tables (`simulate`, `stiffness`, …).
pub fn analysis_label(a: &Analysis) -> String {
    let d = format!("{a:?}");
    let head: String = d
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let mut out = String::new();
    for (i, c) in head.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// The analysis a sweep runs at every point, by its CLI name (`--analysis`).
pub fn analysis_named(name: &str) -> Result<Analysis> {
    Analysis::from_name(name, None).map_err(|_| {
        Error::input(
            "--analysis",
            name,
            format!("must be one of {}", Analysis::names().join(", ")),
        )
    })
}

/// The version part of every point key and sweep identity: a point computed by
/// another build is never reused.
fn build_id() -> Value {
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "git_revision": option_env!("HERRINGBONE_GIT_REVISION").unwrap_or(""),
    })
}

/// The cache key of a point: SHA-256 of the build, the analysis and the edited
/// case text.
pub fn point_key(analysis: &Analysis, text: &str) -> String {
    let id = json!({ "build": build_id(), "analysis": format!("{analysis:?}"), "case": text });
    sha256_hex(id.to_string().as_bytes())
}

/// The identity of a sweep (shards excluded): the build, the analysis, the case
/// text and the grid. Processes with the same identity may share an output
/// directory (identical sweeps, shards of one sweep).
pub fn identity(case: &Case, spec: &SweepSpec) -> String {
    let keys: Vec<Value> = spec
        .keys
        .iter()
        .map(|k| json!({ "key": k.key, "values": k.values }))
        .collect();
    let id = json!({
        "build": build_id(),
        "analysis": format!("{:?}", spec.analysis),
        "case_sha256": sha256_hex(case.text.as_bytes()),
        "keys": keys,
    });
    sha256_hex(id.to_string().as_bytes())
}

/// What [`run`] refuses before any point runs, with the CLI's messages: no key, a
/// sweep of sweeps, a grid of more than [`MAX_POINTS`] points, a shard without an
/// output directory, a key the case has no place for or the analysis never reads.
/// Returns the number of points.
pub fn check(inputs: &Inputs, spec: &SweepSpec) -> Result<usize> {
    let keys = &spec.keys;
    if keys.is_empty() {
        return Err(Error::input(
            "--set",
            "<none>",
            "give at least one --set KEY=VALUES",
        ));
    }
    if matches!(*spec.analysis, Analysis::Sweep(_)) {
        return Err(Error::input(
            "--analysis",
            "sweep",
            "a sweep's points run one analysis each, not a sweep",
        ));
    }
    let n_points = keys
        .iter()
        .try_fold(1usize, |n, k| n.checked_mul(k.values.len()))
        .filter(|n| *n <= MAX_POINTS)
        .ok_or_else(|| {
            Error::input(
                "--set",
                keys.iter()
                    .map(|k| k.values.len().to_string())
                    .collect::<Vec<_>>()
                    .join(" x "),
                format!("the grid may have at most {MAX_POINTS} points"),
            )
        })?;
    if spec.shard.is_some() && spec.out_dir.is_none() {
        return Err(Error::input(
            "--shard",
            "without --out",
            "a shard writes its points into --out DIR for `sweep --merge DIR`",
        ));
    }
    check_keys(&inputs.case, inputs, spec)?;
    Ok(n_points)
}

/// Run the sweep `spec` over the case of `inputs`: every point in parallel, each
/// written to `spec.out_dir/points/<key>.json` as it finishes; points with a valid
/// file from a previous run are taken from it; identical points are run once. A
/// failing point is recorded with its error, not fatal. With [`SweepSpec::shard`]
/// only that shard's points run, and `shards/I-of-N.json` lists them.
pub fn run(inputs: &Inputs, spec: &SweepSpec) -> Result<SweepOutcome> {
    let case = &inputs.case;
    let keys = spec.keys.clone();
    let n_points = check(inputs, spec)?;
    let grid = points(&keys);
    debug_assert_eq!(grid.len(), n_points);
    // Edit every point up front so a bad key fails before any work; identical
    // points (the same edited text) are one job.
    let mut jobs: Vec<Job> = Vec::new();
    let mut index_of: BTreeMap<String, usize> = BTreeMap::new();
    let mut job_of_point: Vec<usize> = Vec::with_capacity(grid.len());
    for a in &grid {
        let text = apply(case, a)?;
        let key = point_key(&spec.analysis, &text);
        let j = *index_of.entry(key.clone()).or_insert_with(|| {
            jobs.push(Job {
                key,
                text,
                assignments: a.clone(),
            });
            jobs.len() - 1
        });
        job_of_point.push(j);
    }
    let mine: Vec<usize> = match spec.shard {
        Some(s) => (0..jobs.len()).filter(|j| j % s.count == s.index).collect(),
        None => (0..jobs.len()).collect(),
    };
    let out = match &spec.out_dir {
        Some(d) => Some(crate::outdir::prepare(
            d,
            Some(&identity(case, spec)),
            &spec.command_line,
        )?),
        None => None,
    };
    let point_dir = spec.out_dir.as_ref().map(|d| d.join("points"));
    if let Some(d) = &point_dir {
        std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
        herringbone_report::clean_stale_temps(d);
    }
    // 12-DOF fixed-step RK4 points go 4 at a time through SIMD lanes
    // (crate::sweep_batch); run_point takes their outcomes from the plan.
    let _plan = crate::sweep_batch::plan(
        case,
        &spec.analysis,
        point_dir.as_deref(),
        mine.iter()
            .map(|&j| (jobs[j].key.as_str(), jobs[j].text.as_str())),
    );
    // A tolerance study is a sweep over its deviation samples: it counts samples.
    let samples = matches!(&spec.keys[..], [k] if k.key == crate::tolerance::SAMPLE_KEY);
    let bar = progress_bar(spec.progress_bar, mine.len(), samples);
    let warnings = std::sync::Mutex::new(Vec::new());
    let run_jobs = |list: &[usize], wait: bool| -> Result<Vec<(usize, Option<SweepPoint>)>> {
        list.par_iter()
            .map(|&j| {
                let how = (&*spec.analysis, spec.command_line.as_slice());
                let p = do_job(case, how, point_dir.as_deref(), &jobs[j], wait, &warnings)?;
                if p.is_some() {
                    bar.inc(1);
                }
                Ok((j, p))
            })
            .collect()
    };
    let mut done: BTreeMap<usize, SweepPoint> = BTreeMap::new();
    let mut deferred = Vec::new();
    for (j, p) in run_jobs(&mine, false)? {
        match p {
            Some(p) => {
                done.insert(j, p);
            }
            None => deferred.push(j),
        }
    }
    // Points another process is computing: wait for each, then read it (or compute
    // it, if that process died).
    for (j, p) in run_jobs(&deferred, true)? {
        if let Some(p) = p {
            done.insert(j, p);
        }
    }
    bar.finish_and_clear();
    let mut warnings = warnings.into_inner().unwrap_or_default();
    warnings.sort();
    let points: Vec<SweepPoint> = match spec.shard {
        Some(_) => mine.iter().filter_map(|j| done.get(j).cloned()).collect(),
        None => job_of_point
            .iter()
            .zip(&grid)
            .filter_map(|(j, a)| {
                done.get(j).map(|p| SweepPoint {
                    assignments: a.clone(),
                    ..p.clone()
                })
            })
            .collect(),
    };
    let outcome = outcome_of(case, spec, points, warnings);
    if let (Some(shard), Some(dir)) = (spec.shard, &spec.out_dir) {
        write_shard_file(dir, case, spec, shard, &outcome)?;
    }
    drop(out);
    Ok(outcome)
}

fn progress_bar(show: bool, n: usize, samples: bool) -> indicatif::ProgressBar {
    if !show {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(n as u64);
    b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
    let template = if samples {
        "tolerance study {bar:40} {pos}/{len} samples, {elapsed} elapsed, eta {eta}"
    } else {
        "sweep {bar:40} {pos}/{len} points, {elapsed} elapsed, eta {eta}"
    };
    if let Ok(st) = indicatif::ProgressStyle::with_template(template) {
        b.set_style(st);
    }
    b
}

fn outcome_of(
    case: &Case,
    spec: &SweepSpec,
    points: Vec<SweepPoint>,
    warnings: Vec<String>,
) -> SweepOutcome {
    SweepOutcome {
        summary: SweepSummary {
            keys: spec.keys.clone(),
            analysis: analysis_label(&spec.analysis),
            shard: spec.shard.map(|s| format!("{}/{}", s.index, s.count)),
            resumed_points: points.iter().filter(|p| p.resumed).count(),
            failed_points: points.iter().filter(|p| p.error().is_some()).count(),
            points,
        },
        case_file: case.file.clone(),
        out_dir: spec.out_dir.clone(),
        identity: identity(case, spec),
        warnings,
    }
}
