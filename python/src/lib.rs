//! `herringbone._native`: the Python binding of the herringbone library (not of the
//! CLI). It wraps [`herringbone::Case`], [`herringbone::run`] with the analyses of
//! [`herringbone::Analysis::from_name`], and [`herringbone::Outcome`]; the pure-Python
//! package `herringbone` (python/herringbone/) adds pandas, matplotlib and Dask on
//! top.
//!
//! Every computation runs with the GIL released ([`Python::detach`]), so Python
//! threads run cases in parallel. Library errors become Python exceptions:
//! bad input → `InputError` (a `ValueError` with `.key`, `.value`, `.allowed`), a
//! failed solver → `SolverError` (a `RuntimeError`), a file → `OSError`.

use herringbone::{Analysis, Case, Error, Inputs, Outcome};
use numpy::PyArray1;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

pyo3::create_exception!(
    herringbone,
    InputError,
    PyValueError,
    "A value of the case (or of a call) is not allowed: `.key` names the case key, \
     `.value` the value as given, `.allowed` what is allowed."
);
pyo3::create_exception!(
    herringbone,
    SolverError,
    PyRuntimeError,
    "A numerical method failed (the message gives the time and the state)."
);

/// The Python exception of a library error.
fn to_py(py: Python<'_>, e: Error) -> PyErr {
    let message = e.to_string();
    let input = |key: &str, value: &str, allowed: &str| -> PyErr {
        let err = InputError::new_err(message.clone());
        let v = err.value(py);
        // Setting attributes on a fresh exception object cannot fail short of
        // memory exhaustion; the message carries the same text regardless.
        let _ = v.setattr("key", key);
        let _ = v.setattr("value", value);
        let _ = v.setattr("allowed", allowed);
        err
    };
    match &e {
        Error::Input {
            key,
            value,
            allowed,
        } => input(key.strip_prefix("--set ").unwrap_or(key), value, allowed),
        Error::Many(errors) => {
            // The first input problem names the key; the message lists them all.
            match errors.iter().find_map(|x| match x {
                Error::Input {
                    key,
                    value,
                    allowed,
                } => Some((key.clone(), value.clone(), allowed.clone())),
                _ => None,
            }) {
                Some((k, v, a)) => input(&k, &v, &a),
                None => InputError::new_err(message),
            }
        }
        Error::Syntax {
            file,
            line,
            column,
            message: m,
        } => input(&format!("{file}:{line}:{column}"), "<toml>", m),
        Error::Solver { .. } => SolverError::new_err(message),
        Error::Io { .. } => PyOSError::new_err(message),
    }
}

/// A JSON value as the Python object `json.loads` makes of it.
fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let s = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (s,))
}

/// A Python object as JSON (through `json.dumps`, so NaN is refused).
fn py_to_json(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<serde_json::Value> {
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    let s: String = py
        .import("json")?
        .call_method("dumps", (obj,), Some(&kwargs))?
        .extract()?;
    serde_json::from_str(&s).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// A case: the TOML text of a herringbone case file and where it came from.
///
/// Build one with `Case.load(path)`, `Case.from_dict(d)`, `Case.from_toml(text)` or
/// `Case.builtin()`; `case.with_values({"pair.helix_angle_deg": 20})` returns an
/// edited copy. A case is immutable and cheap to copy.
#[pyclass(name = "Case", module = "herringbone", frozen, from_py_object)]
#[derive(Clone)]
struct PyCase {
    inner: Case,
}

/// Set `path` (dotted) in `table` to `value`, creating tables on the way.
fn set_path(table: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), Error> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = table;
    for (i, part) in parts.iter().enumerate() {
        if i + 1 == parts.len() {
            cur.insert(part.to_string(), value);
            return Ok(());
        }
        let e = cur
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = match e {
            toml::Value::Table(t) => t,
            _ => return Err(Error::input(path, part, "is not a table in the case")),
        };
    }
    Ok(())
}

#[pymethods]
impl PyCase {
    /// Read a case file (TOML) and check its section names.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Case::load(&path)
            .map(|inner| PyCase { inner })
            .map_err(|e| to_py(py, e))
    }

    /// A case from TOML text; `source` names it in messages and provenance.
    #[staticmethod]
    #[pyo3(signature = (text, source = "<python>"))]
    fn from_toml(py: Python<'_>, text: String, source: &str) -> PyResult<Self> {
        Case::from_text(text, source)
            .map(|inner| PyCase { inner })
            .map_err(|e| to_py(py, e))
    }

    /// A case from a dict of sections, as the TOML file would read
    /// (`{"pair": {"normal_module_mm": 4, ...}, "pinion": {...}}`).
    #[staticmethod]
    #[pyo3(signature = (d, source = "<dict>"))]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyAny>, source: &str) -> PyResult<Self> {
        let v = py_to_json(py, d)?;
        if !v.is_object() {
            return Err(to_py(
                py,
                Error::input("<case>", "<not a dict>", "a case is a dict of sections"),
            ));
        }
        let t = toml::Value::try_from(v).map_err(|e| {
            to_py(
                py,
                Error::input("<case>", "<dict>", format!("not a TOML table: {e}")),
            )
        })?;
        let text = toml::to_string(&t).map_err(|e| {
            to_py(
                py,
                Error::input("<case>", "<dict>", format!("not a TOML table: {e}")),
            )
        })?;
        Self::from_toml(py, text, source)
    }

    /// The built-in example: paper 000's 17/44 marine pair.
    #[staticmethod]
    fn builtin() -> Self {
        PyCase {
            inner: Case::builtin(),
        }
    }

    /// A copy with `values` set: `{"dotted.key": value}`. Numbers are set as a sweep
    /// sets them (an integer key stays an integer); strings and booleans as given.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut numeric: Vec<(String, f64)> = Vec::new();
        let mut other: Vec<(String, toml::Value)> = Vec::new();
        for (k, v) in values.iter() {
            let key: String = k.extract()?;
            if v.is_instance_of::<pyo3::types::PyBool>() {
                other.push((key, toml::Value::Boolean(v.extract()?)));
            } else if let Ok(x) = v.extract::<f64>() {
                if !x.is_finite() {
                    return Err(to_py(
                        py,
                        Error::input(&key, x, "values must be finite numbers"),
                    ));
                }
                numeric.push((key, x));
            } else if let Ok(s) = v.extract::<String>() {
                other.push((key, toml::Value::String(s)));
            } else {
                let shown = v.repr().map(|r| r.to_string()).unwrap_or_default();
                return Err(to_py(
                    py,
                    Error::input(&key, shown, "must be a number, a string or a boolean"),
                ));
            }
        }
        let mut text =
            herringbone::sweep::apply(&self.inner, &numeric).map_err(|e| to_py(py, e))?;
        if !other.is_empty() {
            let mut table: toml::Table = text
                .parse()
                .map_err(|e: toml::de::Error| to_py(py, Error::io("<edited case>", e)))?;
            for (k, v) in other {
                set_path(&mut table, &k, v).map_err(|e| to_py(py, e))?;
            }
            text = toml::to_string(&table).map_err(|e| to_py(py, Error::io("<edited case>", e)))?;
        }
        Self::from_toml(py, text, &self.inner.file)
    }

    /// The case as a dict of sections.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let table = self.inner.table().map_err(|e| to_py(py, e))?;
        let v = serde_json::to_value(&table).map_err(|e| PyValueError::new_err(e.to_string()))?;
        json_to_py(py, &v)
    }

    /// The TOML text.
    #[getter]
    fn text(&self) -> &str {
        &self.inner.text
    }

    /// Where the case came from (a path, `<dict>`, or the built-in example's name).
    #[getter]
    fn source(&self) -> &str {
        &self.inner.file
    }

    /// The key of this case as a sweep point of `analysis`: its file in a sweep
    /// directory is `points/<key>.json` (`herringbone::sweep::point_key`: SHA-256 of
    /// the build, the analysis and the case text, the key the CLI's `sweep` uses).
    #[pyo3(signature = (analysis = "simulate", forces = None))]
    fn point_key(
        &self,
        py: Python<'_>,
        analysis: &str,
        forces: Option<PathBuf>,
    ) -> PyResult<String> {
        let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
        Ok(herringbone::sweep::point_key(&a, &self.inner.text))
    }

    fn __repr__(&self) -> String {
        format!(
            "Case(source={:?}, {} bytes)",
            self.inner.file,
            self.inner.text.len()
        )
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner.text == other.inner.text
    }

    fn __getnewargs__(&self) -> (String, String) {
        (self.inner.text.clone(), self.inner.file.clone())
    }

    #[new]
    #[pyo3(signature = (text, source = "<python>"))]
    fn new(py: Python<'_>, text: String, source: &str) -> PyResult<Self> {
        Self::from_toml(py, text, source)
    }
}

/// The outcome of one run: results, assumptions and provenance.
#[pyclass(name = "Outcome", module = "herringbone._native", frozen, subclass)]
struct PyOutcome {
    inner: Outcome,
    /// Warnings of the validation and of the run, in the CLI's order.
    warnings: Vec<String>,
}

#[pymethods]
impl PyOutcome {
    /// The kind of the outcome (`simulate`, `lumped_modal`, …; the `analysis` tag).
    #[getter]
    fn kind(&self) -> &'static str {
        self.inner.kind()
    }

    /// The JSON object the CLI prints for `--json`, as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = self.inner.to_json().map_err(|e| to_py(py, e))?;
        json_to_py(py, &v)
    }

    /// The JSON text, exactly as `herringbone <command> --json` prints it (pretty,
    /// with a final newline).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let v = self.inner.to_json().map_err(|e| to_py(py, e))?;
        let mut s =
            serde_json::to_string_pretty(&v).map_err(|e| PyValueError::new_err(e.to_string()))?;
        s.push('\n');
        Ok(s)
    }

    /// The numeric tables as `{"<table>.<column>": numpy.ndarray(float64)}`; the
    /// column names carry the unit (`time_series.delta_1_um`).
    #[getter]
    fn series<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, v) in self.inner.results.series() {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        Ok(d)
    }

    /// Write the CLI's files (CSV, SVG, `summary.json`) into `out_dir`.
    fn write(&self, py: Python<'_>, out_dir: PathBuf) -> PyResult<()> {
        let o = &self.inner;
        py.detach(|| o.write(&out_dir)).map_err(|e| to_py(py, e))
    }

    /// The human-readable summary the CLI prints without `--json`.
    #[getter]
    fn text(&self) -> String {
        self.inner.text()
    }

    /// Warnings of the validation and of the run.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// What the code assumed, as `key = value (assumed: why)` lines.
    #[getter]
    fn assumptions(&self) -> Vec<String> {
        self.inner
            .assumptions
            .iter()
            .map(|a| a.to_string())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!("Outcome(kind={:?})", self.inner.kind())
    }
}

/// Run the analysis `analysis` on `case` with the GIL released.
///
/// `forces` is the bearing-forces CSV of a `response`; `command_line` is recorded
/// as `provenance.command_line`.
#[pyfunction]
#[pyo3(signature = (case, analysis = "simulate", forces = None, command_line = None))]
fn run(
    py: Python<'_>,
    case: &PyCase,
    analysis: &str,
    forces: Option<PathBuf>,
    command_line: Option<Vec<String>>,
) -> PyResult<PyOutcome> {
    let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
    let c = case.inner.clone();
    let result = py.detach(move || -> Result<PyOutcome, Error> {
        let inputs = Inputs::from_case(&c)?;
        let mut outcome = herringbone::run(&inputs, &a)?;
        outcome.provenance.command_line = command_line.unwrap_or_default();
        let mut warnings = inputs.warnings.clone();
        warnings.extend(outcome.warnings());
        Ok(PyOutcome {
            inner: outcome,
            warnings,
        })
    });
    result.map_err(|e| to_py(py, e))
}

/// Run one point of a sweep as `herringbone sweep` does, with the GIL released:
/// `case` edited with `values` (`{"dotted.key": number}`), keyed by the CLI's point
/// key and, with `out`, resumed from or written to `out/points/<key>.json`
/// (checksummed; locked while it is computed, so a point another process or thread
/// is computing is waited for and read). Returns
/// `{"key", "kind", "set", "result", "error", "error_kind", "resumed", "warnings"}`:
/// `result` is the outcome's JSON object (without `schema_version`) or None for a
/// failed point, whose message is `error` (`error_kind`: input, solver or io).
/// Raises `InputError` when a value cannot be set (not a number, a key through a
/// non-table) and `OSError` when the point file cannot be written.
#[pyfunction]
#[pyo3(signature = (case, values, analysis = "simulate", out = None, command_line = None, forces = None))]
fn run_point<'py>(
    py: Python<'py>,
    case: &PyCase,
    values: &Bound<'py, PyDict>,
    analysis: &str,
    out: Option<PathBuf>,
    command_line: Option<Vec<String>>,
    forces: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
    let mut assignments: Vec<(String, f64)> = Vec::with_capacity(values.len());
    for (k, v) in values.iter() {
        let key: String = k.extract()?;
        let x = if v.is_instance_of::<pyo3::types::PyBool>() {
            None
        } else {
            v.extract::<f64>().ok()
        };
        match x {
            Some(x) if x.is_finite() => assignments.push((key, x)),
            _ => {
                let shown = v.repr().map(|r| r.to_string()).unwrap_or_default();
                return Err(to_py(
                    py,
                    Error::input(&key, shown, "sweep values must be finite numbers"),
                ));
            }
        }
    }
    let c = case.inner.clone();
    let cmd = command_line.unwrap_or_default();
    let r = py
        .detach(move || herringbone::sweep::run_point(&c, &assignments, &a, out.as_deref(), &cmd))
        .map_err(|e| to_py(py, e))?;
    let p = &r.point;
    let d = PyDict::new(py);
    d.set_item("key", &p.key)?;
    d.set_item("kind", &p.kind)?;
    let set = PyDict::new(py);
    for (k, v) in &p.assignments {
        set.set_item(k, *v)?;
    }
    d.set_item("set", set)?;
    match p.error() {
        Some(msg) => {
            d.set_item("result", py.None())?;
            d.set_item("error", msg)?;
            d.set_item(
                "error_kind",
                p.result.get("error_kind").and_then(|x| x.as_str()),
            )?;
        }
        None => {
            d.set_item("result", json_to_py(py, &p.result)?)?;
            d.set_item("error", py.None())?;
            d.set_item("error_kind", py.None())?;
        }
    }
    d.set_item("resumed", p.resumed)?;
    d.set_item("warnings", r.warnings.clone())?;
    Ok(d)
}

/// An output directory held by a sweep driven from Python (`open_sweep_dir`):
/// locked with the sweep's identity until `close()` (or the end of a `with` block).
#[pyclass(name = "SweepDir", module = "herringbone._native")]
struct PySweepDir {
    held: Option<herringbone::outdir::OutDir>,
}

#[pymethods]
impl PySweepDir {
    /// Release the directory's lock.
    fn close(&mut self) {
        self.held = None;
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    fn __exit__(
        &mut self,
        _ty: &Bound<'_, PyAny>,
        _value: &Bound<'_, PyAny>,
        _tb: &Bound<'_, PyAny>,
    ) -> bool {
        self.close();
        false
    }
}

/// Take `out` for a sweep of `grid` (`[(key, [values])]`, first key slowest) with
/// `analysis` over `case`, as `herringbone sweep --out` takes its directory: checked,
/// created and locked with the sweep's identity (an identical CLI sweep may share it,
/// a different run is refused), `points/` created, dead writers' leftovers removed.
#[pyfunction]
#[pyo3(signature = (case, grid, out, analysis = "simulate", command_line = None, forces = None))]
fn open_sweep_dir(
    py: Python<'_>,
    case: &PyCase,
    grid: Vec<(String, Vec<f64>)>,
    out: PathBuf,
    analysis: &str,
    command_line: Option<Vec<String>>,
    forces: Option<PathBuf>,
) -> PyResult<PySweepDir> {
    let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
    let keys = sweep_keys(grid);
    let c = case.inner.clone();
    let cmd = command_line.unwrap_or_default();
    let held = py
        .detach(move || herringbone::sweep::open_out_dir(&c, &keys, &a, &out, &cmd))
        .map_err(|e| to_py(py, e))?;
    Ok(PySweepDir { held: Some(held) })
}

/// The grid `[(key, [values])]` as the facade's sweep keys.
fn sweep_keys(grid: Vec<(String, Vec<f64>)>) -> Vec<herringbone::sweep::SweepKey> {
    grid.into_iter()
        .map(|(key, values)| herringbone::sweep::SweepKey { key, values })
        .collect()
}

/// Refuse a sweep of `grid` (`[(key, [values])]`) with `analysis` over `case` as
/// `herringbone sweep` refuses it before any point runs, with its message
/// (`herringbone::sweep::check_grid`): a case that does not validate, a key the case
/// has no place for or the analysis never reads, more points than the limit, a key
/// that cannot be set. Returns the number of points.
#[pyfunction]
#[pyo3(signature = (case, grid, analysis = "simulate", forces = None))]
fn check_sweep(
    py: Python<'_>,
    case: &PyCase,
    grid: Vec<(String, Vec<f64>)>,
    analysis: &str,
    forces: Option<PathBuf>,
) -> PyResult<usize> {
    let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
    let keys = sweep_keys(grid);
    let c = case.inner.clone();
    py.detach(move || {
        let inputs = Inputs::from_case(&c)?;
        herringbone::sweep::check_grid(&inputs, &keys, &a)
    })
    .map_err(|e| to_py(py, e))
}

/// End a sweep driven from Python in the directory `held` holds, as `herringbone
/// sweep --out` ends (`herringbone::sweep::commit_driven`): `sweep.csv`, the plots,
/// `summary.json`, `case.toml`, then `manifest.json`, committed as one run beside
/// `points/`, with `files` (`[(name, bytes)]`, plain file names such as
/// `sweep.parquet`) in the same run. `resumed` is one flag per point (grid order).
/// Returns the sweep's `summary.json` object.
#[pyfunction]
#[pyo3(signature = (held, case, grid, resumed, analysis = "simulate", command_line = None, forces = None, files = None))]
#[allow(clippy::too_many_arguments)]
fn commit_sweep<'py>(
    py: Python<'py>,
    held: &PySweepDir,
    case: &PyCase,
    grid: Vec<(String, Vec<f64>)>,
    resumed: Vec<bool>,
    analysis: &str,
    command_line: Option<Vec<String>>,
    forces: Option<PathBuf>,
    files: Option<Vec<(String, Vec<u8>)>>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = Analysis::from_name(analysis, forces).map_err(|e| to_py(py, e))?;
    let out = held.held.clone().ok_or_else(|| {
        to_py(
            py,
            Error::input(
                "held",
                "<closed>",
                "the sweep directory must still be held (commit before close())",
            ),
        )
    })?;
    let files = files.unwrap_or_default();
    for (name, _) in &files {
        let plain = !name.is_empty()
            && !name.starts_with('.')
            && !name.contains(['/', '\\'])
            && ![
                "points",
                "shards",
                "manifest.json",
                "summary.json",
                "sweep.csv",
                "case.toml",
            ]
            .contains(&name.as_str());
        if !plain {
            return Err(to_py(
                py,
                Error::input(
                    "files",
                    name,
                    "a plain file name (no directory, not hidden, not one of the sweep's own files)",
                ),
            ));
        }
    }
    let keys = sweep_keys(grid);
    let c = case.inner.clone();
    let cmd = command_line.unwrap_or_default();
    let v = py
        .detach(move || -> Result<serde_json::Value, Error> {
            let inputs = Inputs::from_case(&c)?;
            let extra = |stage: &std::path::Path| -> Result<(), Error> {
                for (name, bytes) in &files {
                    herringbone::report::write_atomic(&stage.join(name), bytes)?;
                }
                Ok(())
            };
            herringbone::sweep::commit_driven(&inputs, &keys, &a, &out, &resumed, &cmd, &extra)?
                .to_json()
        })
        .map_err(|e| to_py(py, e))?;
    json_to_py(py, &v)
}

/// Remove the temporary files dead writers left in `out/points/`; returns how many.
#[pyfunction]
fn clean_points(py: Python<'_>, out: PathBuf) -> usize {
    py.detach(move || herringbone::sweep::clean_points(&out))
}

/// The Rust call alone, `n` times: `Inputs::from_case` + `run` of `analysis` on
/// `case` (what `run` does inside, and what the criterion bench `run_simulate`
/// times), with the GIL released and no Python object built. For
/// python/benches/overhead.py, which times it against `hb.run` in the same process,
/// interleaved (process CPU time), so the ratio holds on a loaded machine.
#[pyfunction]
#[pyo3(signature = (case, analysis = "simulate", n = 1))]
fn rust_call_loop(py: Python<'_>, case: &PyCase, analysis: &str, n: usize) -> PyResult<()> {
    let a = Analysis::from_name(analysis, None).map_err(|e| to_py(py, e))?;
    let c = case.inner.clone();
    py.detach(move || -> Result<(), Error> {
        for _ in 0..n {
            let inputs = Inputs::from_case(&c)?;
            std::hint::black_box(herringbone::run(&inputs, &a)?);
        }
        Ok(())
    })
    .map_err(|e| to_py(py, e))
}

/// The analysis names `run` takes.
#[pyfunction]
fn analyses() -> Vec<&'static str> {
    Analysis::names()
}

/// The statistics of a tolerance study (herringbone::tolerance::summarize_study: each
/// sample's outcome completed with its peak root stress and bearing forces) as JSON:
/// `points_json` is a list of `{"sample": i, "result": {...} | null, "error": str | null}`
/// from the sweep over `deviations.sample` of `case` with its grade and seed set.
#[pyfunction]
fn tolerance_summary(
    py: Python<'_>,
    case: &PyCase,
    grade: u8,
    seed: u64,
    points_json: &str,
) -> PyResult<String> {
    let c = case.inner.clone();
    let text = points_json.to_string();
    let result = py.detach(move || -> Result<String, Error> {
        herringbone::tolerance::validate(grade, 1, seed)?;
        let inputs = Inputs::from_case(&c)?;
        let pts: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| Error::input("points_json", "<text>", format!("is not JSON: {e}")))?;
        let list = pts
            .as_array()
            .ok_or_else(|| Error::input("points_json", "<text>", "must be a JSON list"))?;
        let mut points = Vec::with_capacity(list.len());
        for p in list {
            let sample = p["sample"].as_u64().ok_or_else(|| {
                Error::input(
                    "points_json",
                    p.to_string(),
                    "each needs an integer `sample`",
                )
            })?;
            match p["error"].as_str() {
                Some(e) => points.push((sample, Err(e.to_string()))),
                None => points.push((sample, Ok(p["result"].clone()))),
            }
        }
        let s = herringbone::tolerance::summarize_study(&inputs, grade, seed, points)?;
        let v = herringbone::tolerance::report::json(&s)?;
        serde_json::to_string(&v).map_err(|e| Error::io("<json>", e))
    });
    result.map_err(|e| to_py(py, e))
}

/// The compiled extension of the `herringbone` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCase>()?;
    m.add_class::<PyOutcome>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(analyses, m)?)?;
    m.add_function(wrap_pyfunction!(run_point, m)?)?;
    m.add_function(wrap_pyfunction!(clean_points, m)?)?;
    m.add_function(wrap_pyfunction!(open_sweep_dir, m)?)?;
    m.add_function(wrap_pyfunction!(check_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(commit_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(rust_call_loop, m)?)?;
    m.add_class::<PySweepDir>()?;
    m.add_function(wrap_pyfunction!(tolerance_summary, m)?)?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // Which profile built the extension: timings (python/benches) refuse a dev build.
    m.add(
        "build_profile",
        if cfg!(debug_assertions) {
            "dev"
        } else {
            "release"
        },
    )?;
    Ok(())
}
