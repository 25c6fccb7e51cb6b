//! What a user brings to a scenario run from Python (``simulate(...,
//! controller=, reference=)``): a controller object called every control
//! period, and a reference from arrays. Conversion and error capture only; the
//! spline is `icub_sim::gait::TableReference`.

use std::cell::RefCell;
use std::rc::Rc;

use icub_dynamics::nalgebra::Vector6;
use icub_sim::control::{Controller, Measurement};
use icub_sim::gait::{RefSample, Table, TableReference, TimeBase};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::conv::{out_vec6, reals, rows_n, vec6};

/// The first exception a Python controller raised, kept for the caller to raise
/// after the run (whose log ends at the period before it).
pub type Raised = Rc<RefCell<Option<PyErr>>>;

/// A Python object as the loop's controller. Its `update(t_s, q, qd, q_ref,
/// qd_ref[, qdd_ref])` returns the torque (6,) in N m; `on_impact(q_before,
/// qd_before, q_after, qd_after)` and `applied(tau)` are called when it has them.
/// The run holds the GIL (every call needs it).
pub struct PyController {
    obj: Py<PyAny>,
    with_qdd: bool,
    has_on_impact: bool,
    has_applied: bool,
    raised: Raised,
    failure: Option<String>,
}

impl PyController {
    /// `obj` checked for an `update` method; `with_qdd`: pass the reference's accelerations too.
    pub fn new(obj: &Bound<'_, PyAny>, with_qdd: bool) -> PyResult<(PyController, Raised)> {
        let update = obj.getattr("update").ok().filter(|u| u.is_callable());
        if update.is_none() {
            return Err(PyTypeError::new_err(format!(
                "controller: expected an object with an update(t_s, q, qd, q_ref, qd_ref) method, got {}",
                obj.get_type().name()?
            )));
        }
        let has = |name: &str| obj.getattr(name).is_ok_and(|m| m.is_callable());
        let raised = Raised::default();
        let c = PyController {
            obj: obj.clone().unbind(),
            with_qdd,
            has_on_impact: has("on_impact"),
            has_applied: has("applied"),
            raised: raised.clone(),
            failure: None,
        };
        Ok((c, raised))
    }

    /// Keeps the first failure: the message for the run's outcome, the exception for the caller.
    fn fail(&mut self, py: Python<'_>, what: &str, t_s: f64, err: PyErr) {
        if self.failure.is_none() {
            let name = err.get_type(py).name().map(|n| n.to_string()).unwrap_or_else(|_| "Exception".into());
            self.failure = Some(format!("controller.{what} at t = {t_s:.4} s raised {name}: {}", err.value(py)));
            *self.raised.borrow_mut() = Some(err);
        }
    }

    fn call_update(&self, py: Python<'_>, t_s: f64, y: &Measurement, r: &RefSample) -> PyResult<Vector6<f64>> {
        let (q, qd, q_ref, qd_ref) = (out_vec6(py, &y.q), out_vec6(py, &y.qd), out_vec6(py, &r.q), out_vec6(py, &r.qd));
        let obj = self.obj.bind(py);
        let tau = if self.with_qdd {
            obj.call_method1("update", (t_s, q, qd, q_ref, qd_ref, out_vec6(py, &r.qdd)))?
        } else {
            obj.call_method1("update", (t_s, q, qd, q_ref, qd_ref))?
        };
        vec6(&tau, "controller.update's return value")
    }
}

impl Controller for PyController {
    fn update(&mut self, t_s: f64, y: &Measurement, r: &RefSample) -> Vector6<f64> {
        if self.failure.is_some() {
            return Vector6::zeros();
        }
        Python::attach(|py| match self.call_update(py, t_s, y, r) {
            Ok(tau) => tau,
            Err(e) => {
                self.fail(py, "update", t_s, e);
                Vector6::zeros()
            }
        })
    }

    fn applied(&mut self, tau: &Vector6<f64>) {
        if self.has_applied && self.failure.is_none() {
            Python::attach(|py| {
                if let Err(e) = self.obj.bind(py).call_method1("applied", (out_vec6(py, tau),)) {
                    self.fail(py, "applied", f64::NAN, e);
                }
            });
        }
    }

    fn on_impact(&mut self, before: &Measurement, after: &Measurement) {
        if self.has_on_impact && self.failure.is_none() {
            Python::attach(|py| {
                let args = (
                    out_vec6(py, &before.q),
                    out_vec6(py, &before.qd),
                    out_vec6(py, &after.q),
                    out_vec6(py, &after.qd),
                );
                if let Err(e) = self.obj.bind(py).call_method1("on_impact", args) {
                    self.fail(py, "on_impact", f64::NAN, e);
                }
            });
        }
    }

    fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }
}

const REFERENCE_KEYS: [&str; 6] = ["t_s", "q", "qd", "qdd", "periodic", "time"];

/// A reference from arrays: a dict (one table) or a list of dicts (one table per
/// step, on the step's clock). A table: ``t_s`` (n,) s strictly increasing,
/// ``q`` (n, 6) rad, optional ``qd`` (n, 6) rad/s and ``qdd`` (n, 6) rad/s^2,
/// ``periodic`` (bool: the last row repeats the first), and for a single table
/// ``time`` (``"run"``: the run's clock, the default; ``"step"``: restarting at
/// every touchdown).
pub fn table_reference(obj: &Bound<'_, PyAny>) -> PyResult<TableReference> {
    let gait_error = |e: icub_sim::gait::GaitError| PyValueError::new_err(e.to_string());
    if let Ok(d) = obj.cast::<PyDict>() {
        let (table, time) = table(d, "reference")?;
        return TableReference::new(table, time.unwrap_or(TimeBase::Run)).map_err(gait_error);
    }
    let items: Vec<Bound<'_, PyAny>> = match obj.cast::<PyList>() {
        Ok(l) => l.iter().collect(),
        Err(_) => {
            return Err(PyTypeError::new_err(format!(
                "reference: expected a dict (t_s, q, and optionally qd, qdd, periodic, time) or a list of them \
                 (one per step), got {}",
                obj.get_type().name()?
            )));
        }
    };
    let mut tables = Vec::with_capacity(items.len());
    for (k, item) in items.iter().enumerate() {
        let name = format!("reference[{k}]");
        let d = item.cast::<PyDict>().map_err(|_| PyTypeError::new_err(format!("{name}: expected a dict")))?;
        let (table, time) = table(d, &name)?;
        if time == Some(TimeBase::Run) {
            return Err(PyValueError::new_err(format!(
                "{name}['time']: per-step tables are on the step's clock; \"run\" needs a single table"
            )));
        }
        tables.push(table);
    }
    TableReference::per_step(tables).map_err(gait_error)
}

/// One table's dict, checked key by key (`name` prefixes the errors), and its `time` if given.
fn table(d: &Bound<'_, PyDict>, name: &str) -> PyResult<(Table, Option<TimeBase>)> {
    for key in d.keys() {
        let k: String = key.extract().unwrap_or_else(|_| key.to_string());
        if !REFERENCE_KEYS.contains(&k.as_str()) {
            return Err(PyValueError::new_err(format!(
                "{name}: unknown key {k:?} (expected one of {})",
                REFERENCE_KEYS.join(", ")
            )));
        }
    }
    let need = |k: &str| d.get_item(k)?.ok_or_else(|| PyValueError::new_err(format!("{name}: missing {k:?}")));
    let t_s = reals(&need("t_s")?, &format!("{name}['t_s']"))?;
    let n = t_s.len();
    let q = rows_n::<6>(&need("q")?, &format!("{name}['q']"), n)?;
    let rows = |k: &str| -> PyResult<Option<Vec<Vector6<f64>>>> {
        match d.get_item(k)? {
            Some(v) if !v.is_none() => rows_n::<6>(&v, &format!("{name}['{k}']"), n).map(Some),
            _ => Ok(None),
        }
    };
    let (qd, qdd) = (rows("qd")?, rows("qdd")?);
    let periodic = match d.get_item("periodic")? {
        Some(v) => {
            v.extract::<bool>().map_err(|_| PyTypeError::new_err(format!("{name}['periodic']: expected a bool")))?
        }
        None => false,
    };
    let time = match d.get_item("time")? {
        None => None,
        Some(v) => Some(match v.extract::<String>().as_deref() {
            Ok("run") => TimeBase::Run,
            Ok("step") => TimeBase::Step,
            _ => return Err(PyValueError::new_err(format!("{name}['time']: expected \"run\" or \"step\", got {v}"))),
        }),
    };
    Ok((Table { t_s, q, qd, qdd, periodic }, time))
}
