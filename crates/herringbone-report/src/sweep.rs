//! The parameter study ([`SweepOutcome`]): its result types, the text table,
//! `sweep.csv`, `rms_vs_<key>.svg` and `bifurcation_<key>.svg`.
//!
//! The sweep runs in the facade (`herringbone::sweep`), above every stage; its
//! result types live here, below the facade, so that this crate can render them.
//! A point's `result` is the JSON object of that point's outcome (whatever the
//! analysis: a lumped simulation, a multibody start-up, …), so the table's columns
//! are the top-level numbers of those objects.

use crate::plot::LinePlot;
use herringbone_core::{Error, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SweepKey {
    pub key: String,
    pub values: Vec<f64>,
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SweepPoint {
    /// The point's cache key: SHA-256 of the build, the analysis and the edited
    /// case text (its file is `points/<key>.json`).
    #[serde(default)]
    pub key: String,
    /// The kind of the point's outcome (`simulate`, `startup`, …; `error` for a
    /// failed point).
    #[serde(default)]
    pub kind: String,
    /// The point's values of the swept keys, in the order of the keys (a JSON object).
    #[serde(rename = "set", with = "assignments")]
    #[schemars(with = "std::collections::BTreeMap<String, f64>")]
    pub assignments: Vec<(String, f64)>,
    /// The JSON object of the point's outcome (without `schema_version`), or
    /// `{"error": message}` for a point that failed (not fatal for the sweep).
    pub result: Value,
    /// Poincaré section of Δ₁ (µm) over the last kept cycles of a lumped simulation,
    /// for the bifurcation diagram (empty for other outcomes).
    #[serde(rename = "poincare_delta_1_um")]
    pub poincare_delta_um: Vec<f64>,
    /// True if taken from a previous run's `points/<key>.json` (reused, not
    /// recomputed).
    #[serde(default)]
    pub resumed: bool,
}

impl SweepPoint {
    /// The error message of a failed point.
    pub fn error(&self) -> Option<&str> {
        self.result
            .get("error")
            .map(|e| e.as_str().unwrap_or_default())
    }

    /// A top-level number of the point's result.
    pub fn number(&self, key: &str) -> Option<f64> {
        self.result.get(key).and_then(Value::as_f64)
    }
}

/// The `sweep --json` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SweepSummary {
    pub keys: Vec<SweepKey>,
    /// The analysis run at every point (`simulate`, `stiffness`, …).
    #[serde(default)]
    pub analysis: String,
    /// `I/N` for one shard of a sweep (its points only), absent for a whole sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Every combination of the keys' values (the first key varies slowest).
    pub points: Vec<SweepPoint>,
    pub resumed_points: usize,
    pub failed_points: usize,
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepOutcome {
    /// The `sweep --json` object.
    pub summary: SweepSummary,
    /// The case's source name.
    pub case_file: String,
    /// Where the per-point files were written (`DIR/points/<key>.json`).
    pub out_dir: Option<PathBuf>,
    /// The sweep's identity (build, analysis, case, grid; SHA-256 hex).
    #[serde(default)]
    pub identity: String,
    /// Point files that were edited or damaged and so recomputed.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// The headline quantities of each kind of point outcome: first in `sweep.csv`,
/// the columns of the text table and one plot each (the lumped simulation's RMS
/// accelerations share one plot, with the bifurcation diagram beside it).
pub fn headline(kind: &str) -> &'static [&'static str] {
    match kind {
        "simulate" => &[
            "rms_mesh_acceleration_m_s2",
            "rms_axial_acceleration_m_s2",
            "max_dynamic_mesh_force_n",
            "dynamic_factor",
            "contact_loss_fraction",
            "back_side_contact_fraction",
        ],
        // The multibody start-up: papers 002/003 study its peak force and the
        // steady speed fluctuation.
        "startup" => &[
            "startup_peak_mesh_force_n",
            "steady_speed_range_deg_s",
            "steady_mesh_force_fluctuation_n",
            "dynamic_factor",
            "separated_fraction",
        ],
        _ => &[],
    }
}

/// Numbers of a point's result that are not results of the physics (they differ
/// between two runs of one point) and so stay out of `sweep.csv`.
pub const NOT_RESULTS: &[&str] = &["wall_time_s"];

impl SweepOutcome {
    /// The points that did not fail.
    pub fn finished(&self) -> Vec<&SweepPoint> {
        self.summary
            .points
            .iter()
            .filter(|p| p.error().is_none())
            .collect()
    }

    /// The points that failed.
    pub fn failed(&self) -> Vec<&SweepPoint> {
        self.summary
            .points
            .iter()
            .filter(|p| p.error().is_some())
            .collect()
    }

    /// The kind of the finished points' outcomes (empty if none finished).
    pub fn kind(&self) -> &str {
        self.finished().first().map_or("", |p| p.kind.as_str())
    }

    /// The headline columns present in every finished point.
    pub fn headline(&self) -> Vec<String> {
        let ok = self.finished();
        headline(self.kind())
            .iter()
            .filter(|c| ok.iter().all(|p| p.number(c).is_some()))
            .map(|c| c.to_string())
            .collect()
    }

    /// The result columns of `sweep.csv`: the headline quantities of the points'
    /// analysis, then every other top-level number all finished points share, in
    /// key order (but not [`NOT_RESULTS`]).
    pub fn columns(&self) -> Vec<String> {
        let ok = self.finished();
        let mut columns = self.headline();
        if let Some(Value::Object(first)) = ok.first().map(|p| &p.result) {
            let mut extra: Vec<String> = first
                .iter()
                .filter(|(k, v)| {
                    v.is_number()
                        && !columns.contains(k)
                        && !NOT_RESULTS.contains(&k.as_str())
                        && ok.iter().all(|p| p.number(k).is_some())
                })
                .map(|(k, _)| k.clone())
                .collect();
            extra.sort();
            columns.extend(extra);
        }
        columns
    }
}

/// The text table: the swept values and the headline quantities of the points'
/// analysis (or its first numbers), failed points with their error.
pub fn text(o: &SweepOutcome) -> String {
    let s = &o.summary;
    let mut text = format!(
        "herringbone sweep ({}): {} ({} points",
        if s.analysis.is_empty() {
            "simulate"
        } else {
            &s.analysis
        },
        o.case_file,
        s.points.len()
    );
    if let Some(sh) = &s.shard {
        text.push_str(&format!(" of shard {sh}"));
    }
    if s.resumed_points > 0 {
        text.push_str(&format!(
            ", {} reused from a previous run",
            s.resumed_points
        ));
    }
    if s.failed_points > 0 {
        text.push_str(&format!(", {} failed", s.failed_points));
    }
    text.push_str(")\n");
    let names: Vec<&str> = s.keys.iter().map(|k| k.key.as_str()).collect();
    let mut cols = o.headline();
    if cols.is_empty() {
        cols = o.columns().into_iter().take(5).collect();
    }
    cols.truncate(5);
    text.push_str(&format!("  {}  {}\n", names.join("  "), cols.join("  ")));
    for p in &s.points {
        let vals: Vec<String> = p.assignments.iter().map(|(_, v)| format!("{v}")).collect();
        match p.error() {
            Some(e) => text.push_str(&format!("  {}  failed: {e}\n", vals.join("  "))),
            None => {
                let nums: Vec<String> = cols
                    .iter()
                    .map(|c| p.number(c).map_or("-".into(), |x| format!("{x:.6}")))
                    .collect();
                text.push_str(&format!(
                    "  {}  {}{}\n",
                    vals.join("  "),
                    nums.join("  "),
                    if p.resumed { "  (reused)" } else { "" }
                ));
            }
        }
    }
    if let Some(d) = &o.out_dir {
        if s.shard.is_some() {
            text.push_str(&format!(
                "  wrote {}/points/*.json; merge the shards with `herringbone sweep --merge {}`\n",
                d.display(),
                d.display()
            ));
        } else {
            text.push_str(&format!(
                "  wrote {}/sweep.csv, points/*.json and SVG plots\n",
                d.display()
            ));
        }
    }
    text
}

/// `sweep.csv`: one row per point of the grid in order, the swept values, the
/// result columns ([`SweepOutcome::columns`]) and `error` (empty for a finished
/// point; for a failed one its message, its result cells empty).
pub fn csv_text(o: &SweepOutcome) -> Result<Vec<u8>> {
    let path = Path::new("sweep.csv");
    let columns = o.columns();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut headers: Vec<String> = o.summary.keys.iter().map(|k| k.key.clone()).collect();
    headers.extend(columns.iter().cloned());
    headers.push("error".into());
    w.write_record(&headers).map_err(|e| Error::io(path, e))?;
    for p in &o.summary.points {
        let mut row: Vec<String> = p
            .assignments
            .iter()
            .map(|(_, v)| format!("{v:.10e}"))
            .collect();
        match p.error() {
            Some(e) => {
                row.extend(columns.iter().map(|_| String::new()));
                row.push(e.to_string());
            }
            None => {
                for c in &columns {
                    let v = p.number(c).ok_or_else(|| {
                        Error::io(path, format!("internal: point without column {c}"))
                    })?;
                    if !v.is_finite() {
                        return Err(Error::solver(
                            0.0,
                            &[],
                            format!("result `{c}` = {v} is not finite"),
                        ));
                    }
                    row.push(format!("{v:.10e}"));
                }
                row.push(String::new());
            }
        }
        w.write_record(&row).map_err(|e| Error::io(path, e))?;
    }
    w.into_inner().map_err(|e| Error::io(path, e))
}

/// Write `sweep.csv` and the plots of the points' analysis into `dir`: for a lumped
/// simulation `rms_vs_<key>.svg` and `bifurcation_<key>.svg`, otherwise
/// `<quantity>_vs_<key>.svg` for each headline quantity; one series per
/// combination of the other keys.
pub fn write(dir: &Path, o: &SweepOutcome) -> Result<()> {
    crate::write_atomic(&dir.join("sweep.csv"), &csv_text(o)?)?;
    let keys = &o.summary.keys;
    let ok = o.finished();
    let Some(first) = keys.first() else {
        return Ok(());
    };
    let key = &first.key;
    let safe = key.replace('.', "_");
    // One series per combination of the other keys.
    let mut groups: Vec<(String, Vec<&SweepPoint>)> = Vec::new();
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
    let series = |plot: &mut LinePlot, col: &str, name: &str| {
        for (label, g) in &groups {
            let x: Vec<f64> = g.iter().map(|p| p.assignments[0].1).collect();
            let y: Vec<f64> = g.iter().map(|p| p.number(col).unwrap_or(0.0)).collect();
            let n = match (name.is_empty(), label.is_empty()) {
                (_, true) => name.to_string(),
                (true, false) => label.clone(),
                (false, false) => format!("{name} ({label})"),
            };
            plot.line(&n, &x, &y);
        }
    };
    if o.kind() == "simulate" {
        let mut plot = LinePlot::new(
            "RMS accelerations over the sweep",
            key,
            "RMS acceleration (m/s²)",
        );
        series(&mut plot, "rms_mesh_acceleration_m_s2", "mesh");
        series(&mut plot, "rms_axial_acceleration_m_s2", "axial");
        plot.write_svg(&dir.join(format!("rms_vs_{safe}.svg")))?;
        let mut bx = Vec::new();
        let mut by = Vec::new();
        for p in &ok {
            for v in herringbone_analysis::bifurcation_points(&p.poincare_delta_um, 50, 1e-4) {
                bx.push(p.assignments[0].1);
                by.push(v);
            }
        }
        let mut plot = LinePlot::new(
            "Bifurcation diagram: Poincaré section of the left mesh deflection",
            key,
            "Δ₁ at the mesh period (µm)",
        );
        plot.points("Poincaré points (last 50 cycles)", &bx, &by);
        plot.write_svg(&dir.join(format!("bifurcation_{safe}.svg")))?;
        return Ok(());
    }
    let mut cols = o.headline();
    if cols.is_empty() {
        cols = o.columns().into_iter().take(3).collect();
    }
    for col in &cols {
        // The column as words with its unit (`startup_peak_mesh_force_n` →
        // "startup peak mesh force (N)"); the x axis keeps the user's key.
        let (words, unit) = crate::html::format::key_and_unit(col);
        let quantity = match unit {
            "" => words.clone(),
            u => format!("{words} ({u})"),
        };
        let mut plot = LinePlot::new(&format!("{words} over the sweep"), key, &quantity);
        series(&mut plot, col, if groups.len() > 1 { "" } else { &words });
        plot.write_svg(&dir.join(format!("{col}_vs_{safe}.svg")))?;
    }
    Ok(())
}

/// `Vec<(key, value)>` as a JSON object, keeping the order.
mod assignments {
    use serde::de::{MapAccess, Visitor};
    use serde::ser::SerializeMap;
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &[(String, f64)], s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(v.len()))?;
        for (k, x) in v {
            m.serialize_entry(k, x)?;
        }
        m.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, f64)>, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Vec<(String, f64)>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of swept keys and their values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, f64>()? {
                    out.push((k, v));
                }
                Ok(out)
            }
        }
        d.deserialize_map(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_round_trips_through_json_keeping_the_key_order() {
        let o = SweepOutcome {
            summary: SweepSummary {
                keys: vec![
                    SweepKey {
                        key: "z.b".into(),
                        values: vec![1.0, 2.0],
                    },
                    SweepKey {
                        key: "a.c".into(),
                        values: vec![0.1],
                    },
                ],
                points: vec![
                    SweepPoint {
                        key: "k1".into(),
                        kind: "simulate".into(),
                        assignments: vec![("z.b".into(), 1.0), ("a.c".into(), 0.1)],
                        result: serde_json::json!({"rms_mesh_acceleration_m_s2": 1.5, "model": "12dof"}),
                        poincare_delta_um: vec![0.1, 0.2 / 3.0],
                        resumed: true,
                    },
                    SweepPoint {
                        key: "k2".into(),
                        kind: "error".into(),
                        assignments: vec![("z.b".into(), 2.0), ("a.c".into(), 0.1)],
                        result: serde_json::json!({"error": "lumped.m_p = -1: must be > 0"}),
                        poincare_delta_um: vec![],
                        resumed: false,
                    },
                ],
                analysis: "simulate".into(),
                shard: None,
                resumed_points: 1,
                failed_points: 1,
            },
            case_file: "case.toml".into(),
            out_dir: Some("out".into()),
            identity: "id".into(),
            warnings: vec![],
        };
        let s = serde_json::to_string(&o).unwrap();
        let back: SweepOutcome = serde_json::from_str(&s).unwrap();
        assert_eq!(back, o);
        let v = serde_json::to_value(&o.summary).unwrap();
        assert_eq!(v["points"][0]["set"]["z.b"], 1.0);
        assert_eq!(v["points"][0]["poincare_delta_1_um"][1], 0.2 / 3.0);
        assert_eq!(o.finished().len(), 1);
        assert_eq!(
            o.summary.points[1].error(),
            Some("lumped.m_p = -1: must be > 0")
        );
        // Only the headline column the finished point has.
        assert_eq!(o.columns(), vec!["rms_mesh_acceleration_m_s2".to_string()]);
        // Every grid point is a row; the failed one has its error and no numbers.
        let csv = String::from_utf8(csv_text(&o).unwrap()).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "z.b,a.c,rms_mesh_acceleration_m_s2,error");
        assert_eq!(lines[1], "1.0000000000e0,1.0000000000e-1,1.5000000000e0,");
        assert_eq!(
            lines[2],
            "2.0000000000e0,1.0000000000e-1,,lumped.m_p = -1: must be > 0"
        );
    }
}
