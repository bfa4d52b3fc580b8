//! The parameter study ([`SweepOutcome`]): its result types, the text table,
//! `sweep.csv`, `rms_vs_<key>.svg` and `bifurcation_<key>.svg`.
//!
//! The sweep runs in the facade (`herringbone::sweep`), above every stage; its
//! result types live here, below the facade, so that this crate can render them.
//! A point's `result` is the JSON object of that point's outcome (whatever the
//! analysis: a lumped simulation, a multibody start-up, …), so the table's columns
//! are the top-level numbers of those objects.

use crate::plot::LinePlot;
use crate::write_csv;
use herringbone_core::Result;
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
    /// True if taken from a previous run's `points/<hash>.json`.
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
    /// Where the per-point files were written (`DIR/points/<hash>.json`).
    pub out_dir: Option<PathBuf>,
}

/// The interface columns, first in `sweep.csv` whatever the points hold.
pub const COLUMNS: &[&str] = &[
    "rms_mesh_acceleration_m_s2",
    "rms_axial_acceleration_m_s2",
    "max_dynamic_mesh_force_n",
    "dynamic_factor",
    "contact_loss_fraction",
    "back_side_contact_fraction",
];

impl SweepOutcome {
    /// The points that did not fail.
    pub fn finished(&self) -> Vec<&SweepPoint> {
        self.summary
            .points
            .iter()
            .filter(|p| p.error().is_none())
            .collect()
    }

    /// The result columns of `sweep.csv`: [`COLUMNS`], then every other top-level
    /// number all finished points share, in key order (the multibody model's
    /// start-up and steady statistics, for example).
    pub fn columns(&self) -> Vec<String> {
        let ok = self.finished();
        let mut columns: Vec<String> = COLUMNS.iter().map(|s| s.to_string()).collect();
        if let Some(Value::Object(first)) = ok.first().map(|p| &p.result) {
            let mut extra: Vec<String> = first
                .iter()
                .filter(|(k, v)| {
                    v.is_number()
                        && !COLUMNS.contains(&k.as_str())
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

/// The text table.
pub fn text(o: &SweepOutcome) -> String {
    let s = &o.summary;
    let mut text = format!(
        "herringbone sweep: {} ({} points",
        o.case_file,
        s.points.len()
    );
    if s.resumed_points > 0 {
        text.push_str(&format!(
            ", {} resumed from a previous run",
            s.resumed_points
        ));
    }
    text.push_str(")\n");
    let names: Vec<&str> = s.keys.iter().map(|k| k.key.as_str()).collect();
    text.push_str(&format!(
        "  {}  rms_mesh_m_s2  rms_axial_m_s2  dynamic_factor  contact_loss\n",
        names.join("  ")
    ));
    for p in &s.points {
        let vals: Vec<String> = p.assignments.iter().map(|(_, v)| format!("{v}")).collect();
        match p.error() {
            Some(e) => text.push_str(&format!("  {}  failed: {e}\n", vals.join("  "))),
            None => {
                let g = |k: &str| p.number(k).unwrap_or(0.0);
                text.push_str(&format!(
                    "  {}  {:.4}  {:.4}  {:.4}  {:.4}\n",
                    vals.join("  "),
                    g("rms_mesh_acceleration_m_s2"),
                    g("rms_axial_acceleration_m_s2"),
                    g("dynamic_factor"),
                    g("contact_loss_fraction")
                ));
            }
        }
    }
    if let Some(d) = &o.out_dir {
        text.push_str(&format!(
            "  wrote {}/sweep.csv, points/*.json and SVG plots\n",
            d.display()
        ));
    }
    text
}

/// Write `sweep.csv`, `rms_vs_<key>.svg` and `bifurcation_<key>.svg` into `dir`.
pub fn write(dir: &Path, o: &SweepOutcome) -> Result<()> {
    let keys = &o.summary.keys;
    let ok = o.finished();
    let columns = o.columns();
    let mut headers: Vec<String> = keys.iter().map(|k| k.key.clone()).collect();
    headers.extend(columns.iter().cloned());
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); headers.len()];
    for p in &ok {
        for (i, (_, v)) in p.assignments.iter().enumerate() {
            cols[i].push(*v);
        }
        for (j, c) in columns.iter().enumerate() {
            cols[keys.len() + j].push(p.number(c).unwrap_or(0.0));
        }
    }
    let h: Vec<&str> = headers.iter().map(|s| s.as_str()).collect();
    let c: Vec<&[f64]> = cols.iter().map(|v| v.as_slice()).collect();
    write_csv(&dir.join("sweep.csv"), &h, &c)?;
    let Some(first) = keys.first() else {
        return Ok(());
    };
    let key = &first.key;
    let safe = key.replace('.', "_");
    // RMS vs the first key, one series per combination of the other keys.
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
    let mut plot = LinePlot::new(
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
            let y: Vec<f64> = g.iter().map(|p| p.number(col).unwrap_or(0.0)).collect();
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
    let mut plot = LinePlot::new(
        "Bifurcation diagram: Poincaré section of the left mesh deflection",
        key,
        "Δ₁ at the mesh period (µm)",
    );
    plot.points("Poincaré points (last 50 cycles)", &bx, &by);
    plot.write_svg(&dir.join(format!("bifurcation_{safe}.svg")))?;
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
                        assignments: vec![("z.b".into(), 1.0), ("a.c".into(), 0.1)],
                        result: serde_json::json!({"rms_mesh_acceleration_m_s2": 1.5, "model": "12dof"}),
                        poincare_delta_um: vec![0.1, 0.2 / 3.0],
                        resumed: true,
                    },
                    SweepPoint {
                        assignments: vec![("z.b".into(), 2.0), ("a.c".into(), 0.1)],
                        result: serde_json::json!({"error": "lumped.m_p = -1: must be > 0"}),
                        poincare_delta_um: vec![],
                        resumed: false,
                    },
                ],
                resumed_points: 1,
                failed_points: 1,
            },
            case_file: "case.toml".into(),
            out_dir: Some("out".into()),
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
        let cols = o.columns();
        assert_eq!(cols.len(), COLUMNS.len());
    }
}
