//! Binding of the simulator: `simulate(scenario)` (docs/conventions.md, Python names) and the
//! records' field tables. Conversion, dispatch and error mapping only; the run itself
//! releases the GIL.

use icub_sim::analysis::tracking::TrackingReport;
use icub_sim::io::log::{LateralSummaryMsg, McapOptions, McapRecorder, SummaryMsg};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use icub_sim::control::Controller;
use icub_sim::gait::{GaitStart, TableReference};
use icub_sim::io::scenario::{BUILTIN, Overrides, RunReport, Scenario, ScenarioError};
use icub_sim::record::fields::{Json, Kind, Shape, Table, Topics};
use icub_sim::record::tables::{impact_table, sample_table};
use icub_sim::record::{Contact, MemoryRecorder, Support};
use numpy::PyArray1;
use numpy::prelude::*;
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyList, PyString};

use crate::errors::scenario_error;
use crate::user::{PyController, table_reference};

/// The per-record arrays of `records` by the fields of `table`, into `d`: one array per
/// field, the record count first, then the field's shape (float64, or int64 for
/// counts, bool for flags; absent values NaN).
fn record_arrays<'py, R>(py: Python<'py>, table: &Table<R>, records: &[R], d: &Bound<'py, PyDict>) -> PyResult<()> {
    let mut v = vec![0.0; table.max_len()];
    for f in &table.fields {
        let k = f.shape.len();
        let mut data = Vec::with_capacity(records.len() * k);
        for r in records {
            (f.get)(r, &mut v[..k]);
            data.extend_from_slice(&v[..k]);
        }
        let mut dims = vec![records.len()];
        dims.extend(f.shape.dims());
        let array = PyArray1::from_vec(py, data);
        let value: Bound<'py, PyAny> = match f.kind {
            Kind::Real | Kind::Optional => array.reshape(dims)?.into_any(),
            Kind::Count | Kind::Choice(_) => {
                array.call_method1("astype", ("int64",))?.call_method1("reshape", (dims,))?
            }
            Kind::Flag => array.call_method1("astype", ("bool",))?.call_method1("reshape", (dims,))?,
        };
        d.set_item(f.name, value)?;
    }
    Ok(())
}

/// One record as a dict by the fields of `table`: scalars as Python numbers
/// (bool for flags, str for choices), vectors as arrays.
fn record_dict<'py, R>(py: Python<'py>, table: &Table<R>, r: &R) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let mut v = vec![0.0; table.max_len()];
    for f in &table.fields {
        let k = f.shape.len();
        (f.get)(r, &mut v[..k]);
        let x = v[0];
        match (f.shape, f.kind) {
            (Shape::Scalar, Kind::Count) => d.set_item(f.name, x as u64)?,
            (Shape::Scalar, Kind::Flag) => d.set_item(f.name, x != 0.0)?,
            (Shape::Scalar, Kind::Choice(names)) => d.set_item(f.name, names.get(x as usize).copied().unwrap_or(""))?,
            (Shape::Scalar, _) => d.set_item(f.name, x)?,
            _ => d.set_item(f.name, PyArray1::from_vec(py, v[..k].to_vec()).reshape(f.shape.dims())?)?,
        }
    }
    Ok(d)
}

/// A summary message as the dict `json.loads` makes of it (Python turns it into
/// the result's `summary`, as it does the one read from a log).
fn message_dict<'py, T: serde::Serialize>(py: Python<'py>, msg: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(msg).map_err(|e| PyValueError::new_err(format!("summary: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A scenario argument as the scenario and the folder its relative paths start from.
fn load_scenario(py: Python<'_>, scenario: &Bound<'_, PyAny>) -> PyResult<(Scenario, Option<PathBuf>)> {
    let from_file = |name: String| {
        let (sc, path) = py.detach(|| Scenario::load(&name)).map_err(|e| scenario_error(py, &e))?;
        Ok((sc, path.and_then(|p| p.parent().map(|d| d.to_path_buf()))))
    };
    if let Ok(s) = scenario.cast::<PyString>() {
        from_file(s.extract()?)
    } else if scenario.is_instance_of::<PyDict>() {
        let json = py.import("json")?.call_method1("dumps", (scenario,))?;
        let text: String = json.extract()?;
        Ok((Scenario::from_json_str(&text, "scenario dict").map_err(|e| scenario_error(py, &e))?, None))
    } else if let Ok(p) = scenario.extract::<PathBuf>() {
        from_file(p.to_string_lossy().into_owned())
    } else {
        Err(PyTypeError::new_err(format!(
            "scenario: expected a built-in name, a path or a dict, got {}",
            scenario.get_type().name()?
        )))
    }
}

/// Builds the scenario with the caller's reference and controller in place of its
/// own, and runs it into memory (and the log).
fn run(
    sc: &Scenario,
    base: Option<&Path>,
    log: Option<McapRecorder<BufWriter<File>>>,
    table: Option<TableReference>,
    controller: Option<Box<dyn Controller>>,
) -> Result<(RunReport, MemoryRecorder), ScenarioError> {
    let gait = table.map(|t| {
        let (q0, qd0) = t.start();
        GaitStart { reference: Box::new(t), q0, qd0 }
    });
    let built = sc.build_with(base, Overrides { controller, gait })?;
    let mut rec = MemoryRecorder::default();
    let report = match log {
        Some(log) => Scenario::run_built(built, &mut (&mut rec, log)),
        None => Scenario::run_built(built, &mut rec),
    }?;
    Ok((report, rec))
}

/// Runs a scenario and returns its record: the raw form of ``icub_walk.simulate``
/// (which makes a ``SimResult`` of it).
///
/// ``scenario``: a built-in name (see ``icub-sim scenarios``), a path to a
/// scenario ``.toml`` file, or a dict with the same layout as the TOML
/// (``name``, ``sim``, ``gait``, ``controller``, ...). Returns a dict with one
/// array per field of the sample table (``record_layout()["sample"]``: ``t``,
/// ``step``, ``t_step``, ``q``, ``qd``, ``q_ref``, ``qd_ref``, ``tau``,
/// ``saturated``, ``com``, ``ground_reaction``, ``cop``, ``stance_ankle_x``;
/// the sample count first, then the field's shape); ``impacts``, a list of dicts
/// by the impact table's fields; ``summary``, the ``/summary`` message as a
/// dict; ``scenario``, the scenario's name; ``tracking``, the statistics cut at
/// the gait's period; ``warnings``; and ``lateral``: None, or for a two-plane
/// run the lateral table's arrays with ``summary``, the ``/lateral/summary``
/// message as a dict.
///
/// ``mcap``: also write the run's MCAP log to this path, as the ``icub-sim`` CLI
/// does (``OSError`` if it cannot be created). ``log_start``: the log's time
/// base, ``"now"`` (the wall clock at the run's start) or seconds since the
/// Unix epoch; default None, the simulated time from 0.
///
/// Raises ``icub_walk.ScenarioError`` (a ``ValueError``) naming the key for a bad scenario.
#[pyfunction]
#[pyo3(signature = (scenario, *, mcap = None, controller = None, controller_qdd = false, reference = None, log_start = None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    mcap: Option<std::path::PathBuf>,
    controller: Option<&Bound<'py, PyAny>>,
    controller_qdd: bool,
    reference: Option<&Bound<'py, PyAny>>,
    log_start: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let log_start_unix_ns = log_start.map(log_start_ns).transpose()?;
    if log_start_unix_ns.is_some() && mcap.is_none() {
        return Err(PyValueError::new_err("log_start: given without mcap (it is the MCAP log's time base)"));
    }
    let (sc, base) = load_scenario(py, scenario)?;
    let table = reference.map(table_reference).transpose()?;
    let user = controller.map(|c| PyController::new(c, controller_qdd)).transpose()?;
    let log = match mcap {
        Some(path) => {
            let options = McapOptions { log_start_unix_ns, ..Default::default() };
            let log = py.detach(|| McapRecorder::create_with(&path, options));
            Some(log.map_err(|e| PyOSError::new_err(format!("mcap: {e}")))?)
        }
        None => None,
    };
    let mut raised = None;
    let result = match user {
        // A Python controller needs the GIL at every period: the run keeps it.
        Some((c, r)) => {
            raised = Some(r);
            run(&sc, base.as_deref(), log, table, Some(Box::new(c)))
        }
        None => py.detach(|| run(&sc, base.as_deref(), log, table, None)),
    };
    let (report, rec) = result.map_err(|e: ScenarioError| scenario_error(py, &e))?;
    let out = PyDict::new(py);
    record_arrays(py, &sample_table::<6, Contact>(), &rec.samples, &out)?;
    let impacts = impact_table();
    let list = PyList::empty(py);
    for e in &rec.impacts {
        list.append(record_dict(py, &impacts, e)?)?;
    }
    out.set_item("impacts", list)?;
    out.set_item("scenario", &sc.name)?;
    out.set_item("summary", message_dict(py, &SummaryMsg::new(&report.summary))?)?;
    out.set_item("tracking", tracking_dict(py, &report.tracking)?)?;
    out.set_item("warnings", report.warnings.clone())?;
    match &report.lateral {
        Some(l) => {
            let d = PyDict::new(py);
            record_arrays(py, &sample_table::<4, Support>(), &rec.lateral, &d)?;
            d.set_item("summary", message_dict(py, &LateralSummaryMsg::new(l))?)?;
            out.set_item("lateral", d)?;
        }
        None => out.set_item("lateral", py.None())?,
    }
    let err = raised.and_then(|r| r.borrow_mut().take()).map(|e| e.into_value(py).into_any());
    out.set_item("controller_error", err)?;
    Ok(out)
}

/// A table's fields as the Python MCAP reader needs them.
fn layout<'py, R>(py: Python<'py>, table: &Table<R>) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for f in &table.fields {
        let d = PyDict::new(py);
        d.set_item("name", f.name)?;
        match f.topics {
            Topics::One(t) => d.set_item("topic", t)?,
            Topics::All => d.set_item("topic", py.None())?,
        }
        match f.json {
            Json::Key(k) => d.set_item("key", k)?,
            Json::Keys(ks) => d.set_item("keys", ks.to_vec())?,
            Json::Object(k, m) => {
                d.set_item("key", k)?;
                d.set_item("members", m.to_vec())?;
            }
        }
        let (kind, choices): (&str, &[&str]) = match f.kind {
            Kind::Real => ("real", &[]),
            Kind::Optional => ("optional", &[]),
            Kind::Count => ("count", &[]),
            Kind::Flag => ("flag", &[]),
            Kind::Choice(names) => ("choice", names),
        };
        d.set_item("kind", kind)?;
        d.set_item("choices", choices.to_vec())?;
        d.set_item("shape", f.shape.dims())?;
        d.set_item("unit", f.unit)?;
        d.set_item("doc", f.doc)?;
        list.append(d)?;
    }
    Ok(list)
}

/// The records' field tables: ``{"sample": [...], "lateral": [...], "impact": [...]}``,
/// each field a dict with ``name`` (the Python result's), ``topic`` (None: every
/// topic of the record), ``key`` / ``keys`` / ``members`` (its place in the topic's
/// JSON message), ``kind`` (``real``, ``optional``, ``count``, ``flag``, ``choice``),
/// ``choices``, ``shape`` (per record), ``unit`` and ``doc``. The MCAP reader and
/// the result object are made from these, as the Rust logs are.
#[pyfunction]
pub fn record_layout(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("sample", layout(py, &sample_table::<6, Contact>())?)?;
    d.set_item("lateral", layout(py, &sample_table::<4, Support>())?)?;
    d.set_item("impact", layout(py, &impact_table())?)?;
    Ok(d)
}

fn six(v: &icub_dynamics::nalgebra::Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// The tracking statistics of a run as a dict of floats and arrays (see `simulate`).
fn tracking_dict<'py>(py: Python<'py>, t: &TrackingReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let k = t.periods.len();
    d.set_item("period_s", t.period_s)?;
    d.set_item("t_start_s", PyArray1::from_vec(py, t.periods.iter().map(|p| p.t_start_s).collect()))?;
    let per: Vec<f64> = t.periods.iter().flat_map(|p| six(&p.rms_error_rad)).collect();
    d.set_item("rms_error_rad", PyArray1::from_vec(py, per).reshape([k, 6])?)?;
    d.set_item(
        "rms_error_total_rad",
        PyArray1::from_vec(py, t.periods.iter().map(|p| p.rms_error_total_rad).collect()),
    )?;
    let peak: Vec<f64> = t.periods.iter().flat_map(|p| six(&p.peak_torque_nm)).collect();
    d.set_item("peak_torque_nm", PyArray1::from_vec(py, peak).reshape([k, 6])?)?;
    d.set_item("complete", PyArray1::from_vec(py, t.periods.iter().map(|p| p.complete).collect()))?;
    d.set_item("mean_abs_torque_nm", PyArray1::from_vec(py, six(&t.mean_abs_torque_nm).to_vec()))?;
    d.set_item("phase_lag_s", t.phase_lag_s.map(|v| PyArray1::from_vec(py, six(&v).to_vec())))?;
    d.set_item(
        "rms_error_lag_removed_rad",
        t.rms_error_lag_removed_rad.map(|v| PyArray1::from_vec(py, six(&v).to_vec())),
    )?;
    Ok(d)
}

/// The built-in scenarios as ``(name, description)`` pairs, in the order ``icub-sim scenarios`` lists them.
///
/// Raises ``icub_walk.ScenarioError`` if a built-in scenario does not parse.
#[pyfunction]
pub fn scenarios(py: Python<'_>) -> PyResult<Vec<(String, String)>> {
    BUILTIN
        .iter()
        .map(|(name, _)| Scenario::builtin(name).map(|s| (s.name, s.description)).map_err(|e| scenario_error(py, &e)))
        .collect()
}

/// A scenario (a built-in name or a path to a ``.toml`` file) as a new dict with
/// the layout ``simulate`` takes, every default filled in: change a field and
/// pass the dict to ``simulate``.
///
/// Raises ``icub_walk.ScenarioError`` (a ``ValueError``) for an unknown name or a bad file.
#[pyfunction]
pub fn scenario<'py>(py: Python<'py>, name: std::path::PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let name = name.to_string_lossy().into_owned();
    let (sc, _) = py.detach(|| Scenario::load(&name)).map_err(|e| scenario_error(py, &e))?;
    let text = serde_json::to_string(&sc).map_err(|e| PyValueError::new_err(format!("scenario `{name}`: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(record_layout, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(scenario, m)?)
}

/// ``log_start``: ``"now"``, or seconds since the Unix epoch (a finite number >= 0), in ns.
fn log_start_ns(v: &Bound<'_, PyAny>) -> PyResult<u64> {
    if let Ok(s) = v.extract::<String>() {
        if s == "now" {
            return Ok(icub_sim::io::log::unix_now_ns());
        }
        return Err(PyValueError::new_err(format!(
            "log_start: expected \"now\" or seconds since the Unix epoch, got {s:?}"
        )));
    }
    match v.extract::<f64>() {
        Ok(s) if !v.is_instance_of::<PyBool>() && s.is_finite() && s >= 0.0 && s * 1e9 < u64::MAX as f64 / 2.0 => {
            Ok((s * 1e9).round() as u64)
        }
        _ => Err(PyValueError::new_err(format!(
            "log_start: expected \"now\" or seconds since the Unix epoch (a finite number >= 0), got {}",
            v.repr()?
        ))),
    }
}
