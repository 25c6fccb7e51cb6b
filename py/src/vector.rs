//! `icub_walk.VectorSimulator`: `n` independent robots stepped in one call, in
//! parallel across the cores with the GIL released. Conversion only; each robot
//! is an `icub_sim::engine::Simulator`.

use icub_dynamics::nalgebra::Vector6;
use icub_sim::engine::{SimError, Simulator as RsSimulator};
use numpy::PyArray1;
use numpy::prelude::*;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::conv::{rows_n, vec6};
use crate::simulator::{default_pose, model_of, options, relabelled};

/// Below this many robots `step` runs them on the calling thread (the GIL released).
const PARALLEL_MIN_ROBOTS: usize = 8;

/// ``n`` independent sagittal iCubs stepped together (``Simulator``'s physics,
/// one robot per row), in parallel across the cores with the GIL released.
///
/// ``VectorSimulator(n, model=None, *, ground=True, dt_s=1e-3, substeps=1,
/// integrator="rk4", friction_coefficient=0.8, q0=None, qd0=None,
/// auto_reset=False)``: ``q0``/``qd0`` one state (6,) for every robot or one
/// per robot (n, 6). ``step(tau, tau_after_impact=None)`` takes ``tau`` (n, 6)
/// N m (and, as ``Simulator.step``, ``tau_after_impact`` (n, 6) N m for the
/// rest of a period after a touchdown) and returns a dict of arrays: ``t_s``
/// (n,), ``q``, ``qd`` (n, 6), ``impact`` (n,) bool, ``done`` (n,) bool,
/// ``outcome`` (a list of n: None or the outcome's name), ``steps`` (n,) int.
/// ``reset(q0=None, qd0=None, *, robots=None)`` resets every robot, or only
/// the ``robots`` selected (an index array or a boolean mask (n,)), the others
/// untouched. With ``auto_reset``, a robot whose run ended is reset to its
/// initial state at the next ``step`` (which then steps it from there);
/// without it, stepping an ended robot raises ``RuntimeError`` naming it.
#[pyclass(module = "icub_walk", name = "VectorSimulator")]
pub struct VectorSimulator {
    sims: Vec<RsSimulator>,
    q0: Vec<Vector6<f64>>,
    qd0: Vec<Vector6<f64>>,
    auto_reset: bool,
}

/// One state for every robot (6,) or one each (rows, 6).
fn states(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    rows: usize,
    default: Vector6<f64>,
) -> PyResult<Vec<Vector6<f64>>> {
    let Some(obj) = obj else { return Ok(vec![default; rows]) };
    // Not an array at all (ragged lists, ...): `rows_n` says why, naming the argument.
    let ndim = match obj.py().import("numpy")?.call_method1("asarray", (obj,)) {
        Ok(arr) => arr.getattr("ndim")?.extract::<usize>()?,
        Err(_) => 2,
    };
    if ndim == 1 { Ok(vec![vec6(obj, name)?; rows]) } else { rows_n::<6>(obj, name, rows) }
}

/// The robots ``robots`` selects, in its order: an index array (each in
/// `0..n`, none twice) or a boolean mask of shape (n,); None: all.
fn selection(obj: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<Vec<usize>> {
    let Some(obj) = obj else { return Ok((0..n).collect()) };
    let bad = |msg: String| PyValueError::new_err(format!("robots: {msg}"));
    let expected = format!("expected an index array or a boolean mask of shape ({n},)");
    if obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(bad(format!("{expected}, got a string")));
    }
    let arr = obj.py().import("numpy")?.call_method1("asarray", (obj,)).map_err(|e| {
        bad(format!("{expected}, got {}: {}", obj.get_type().name().map(|s| s.to_string()).unwrap_or_default(), e))
    })?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    let kind: String = arr.getattr("dtype")?.getattr("kind")?.extract()?;
    let [len] = shape[..] else {
        let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
        return Err(bad(format!("{expected}, got shape ({})", dims.join(", "))));
    };
    if len == 0 {
        return Ok(Vec::new());
    }
    match kind.as_str() {
        "b" => {
            if len != n {
                return Err(bad(format!("a boolean mask must have shape ({n},), got ({len},)")));
            }
            let mask: Vec<bool> = arr.call_method0("tolist")?.extract()?;
            Ok(mask.iter().enumerate().filter(|(_, m)| **m).map(|(i, _)| i).collect())
        }
        "i" | "u" => {
            let items = arr.call_method0("tolist")?;
            let mut seen = vec![false; n];
            let mut out = Vec::with_capacity(len);
            for (j, item) in items.try_iter()?.enumerate() {
                let item = item?;
                let i = item.extract::<i64>().ok().filter(|i| (0..n as i64).contains(i)).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "robots[{j}] = {item} is out of range: expected 0 to {} ({n} robots)",
                        n - 1
                    ))
                })? as usize;
                if std::mem::replace(&mut seen[i], true) {
                    return Err(PyValueError::new_err(format!("robots[{j}] = {i} selects robot {i} a second time")));
                }
                out.push(i);
            }
            Ok(out)
        }
        _ => Err(bad(format!("{expected}, got dtype {}", arr.getattr("dtype")?))),
    }
}

#[pymethods]
impl VectorSimulator {
    #[new]
    #[pyo3(signature = (n, model=None, *, ground=true, dt_s=1e-3, substeps=1, integrator="rk4", friction_coefficient=0.8, q0=None, qd0=None, auto_reset=false))]
    #[allow(clippy::too_many_arguments)]
    fn py_new(
        n: usize,
        model: Option<&Bound<'_, PyAny>>,
        ground: bool,
        dt_s: f64,
        substeps: u32,
        integrator: &str,
        friction_coefficient: f64,
        q0: Option<&Bound<'_, PyAny>>,
        qd0: Option<&Bound<'_, PyAny>>,
        auto_reset: bool,
    ) -> PyResult<Self> {
        if n == 0 || n > 1_000_000 {
            return Err(PyValueError::new_err(format!("n: expected 1 to 1000000 robots, got {n}")));
        }
        let model = model_of(model)?;
        let opts = options(ground, dt_s, substeps, integrator, friction_coefficient)?;
        let q0 = states(q0, "q0", n, default_pose(&model, ground)?)?;
        let qd0 = states(qd0, "qd0", n, Vector6::zeros())?;
        let sims = q0
            .iter()
            .zip(&qd0)
            .map(|(q, qd)| RsSimulator::new(model.clone(), opts, *q, *qd))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(VectorSimulator { sims, q0, qd0, auto_reset })
    }

    /// The number of robots.
    #[getter]
    fn n(&self) -> usize {
        self.sims.len()
    }

    /// Back to time 0 (no steps, the stance ankle at the world origin) at
    /// ``(q0, qd0)``: every robot, or with ``robots`` (an index array, or a
    /// boolean mask (n,)) only those, the others untouched. ``q0``/``qd0``: one
    /// state (6,) for all the robots reset, or one per robot reset ((n, 6), or
    /// (k, 6) in the order of ``robots``); given, they become those robots'
    /// initial state (later resets and ``auto_reset`` use them); default the
    /// robots' current initial state (the constructor's unless a reset set it).
    /// Nothing changes if an argument is bad. Returns the state of every robot
    /// as ``step`` does (``impact`` False, ``done``/``outcome`` each robot's
    /// current outcome).
    #[pyo3(signature = (q0=None, qd0=None, *, robots=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        q0: Option<&Bound<'py, PyAny>>,
        qd0: Option<&Bound<'py, PyAny>>,
        robots: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let picked = selection(robots, self.sims.len())?;
        let k = picked.len();
        let q = q0.map(|q| states(Some(q), "q0", k, Vector6::zeros())).transpose()?;
        let qd = qd0.map(|q| states(Some(q), "qd0", k, Vector6::zeros())).transpose()?;
        for (j, &i) in picked.iter().enumerate() {
            if let Some(q) = &q {
                self.q0[i] = q[j];
            }
            if let Some(qd) = &qd {
                self.qd0[i] = qd[j];
            }
            // Cannot fail: the states are finite (checked above or at construction).
            self.sims[i].reset(self.q0[i], self.qd0[i]).map_err(|e| PyValueError::new_err(e.to_string()))?;
        }
        let events: Vec<Brief> =
            self.sims.iter().map(|s| Brief { impact: false, outcome: s.outcome().map(|o| o.name()) }).collect();
        self.dict(py, &events)
    }

    /// One control period of every robot under ``tau`` (n, 6) N m; with
    /// ``tau_after_impact`` (n, 6) N m, a robot whose swing foot lands in the
    /// period gets its row for the rest of the period (``Simulator.step``'s).
    #[pyo3(signature = (tau, tau_after_impact=None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        tau_after_impact: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.sims.len();
        let tau = rows_n::<6>(tau, "tau", n)?;
        let after = tau_after_impact.map(|t| rows_n::<6>(t, "tau_after_impact", n)).transpose()?;
        let after = after.as_deref().unwrap_or(&tau);
        let auto_reset = self.auto_reset;
        let (sims, q0, qd0) = (&mut self.sims, &self.q0, &self.qd0);
        // Handing a few robots, or all on a one-thread pool, to rayon's workers costs
        // more (waking a worker, waiting on it: a few us a call) than it saves.
        let serial = n < PARALLEL_MIN_ROBOTS || rayon::current_num_threads() == 1;
        let events: Vec<Result<Brief, SimError>> = py.detach(|| {
            if serial {
                let it = sims.iter_mut().zip(tau.iter().zip(after)).zip(q0.iter().zip(qd0));
                it.map(|((s, (tau, after)), (q, qd))| step_robot(s, tau, after, auto_reset.then_some((q, qd))))
                    .collect()
            } else {
                sims.par_iter_mut()
                    .zip(tau.par_iter().zip(after.par_iter()))
                    .zip(q0.par_iter().zip(qd0.par_iter()))
                    .map(|((s, (tau, after)), (q, qd))| step_robot(s, tau, after, auto_reset.then_some((q, qd))))
                    .collect()
            }
        });
        let mut out = Vec::with_capacity(events.len());
        for (i, e) in events.into_iter().enumerate() {
            out.push(e.map_err(|e| PyRuntimeError::new_err(format!("robot {i}: {e}")))?);
        }
        self.dict(py, &out)
    }

    /// Time of each robot (n,) s.
    #[getter]
    fn t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.sims.iter().map(|s| s.t_s()).collect())
    }

    /// Joint angles (n, 6) rad.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows(py, self.sims.iter().map(|s| s.state().q))
    }

    /// Joint rates (n, 6) rad/s.
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows(py, self.sims.iter().map(|s| s.state().qd))
    }

    /// Steps taken by each robot (n,).
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        PyArray1::from_vec(py, self.sims.iter().map(|s| s.steps() as i64).collect())
    }

    /// World x of each robot's stance ankle (n,) m: the distance it walked.
    #[getter]
    fn stance_ankle_x_m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.sims.iter().map(|s| s.stance_ankle_x_m()).collect())
    }

    /// Time since each robot's current step began (n,) s: since its last
    /// touchdown (to the touchdown instant inside its period), or its reset.
    #[getter]
    fn t_step_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.sims.iter().map(|s| s.t_step_s()).collect())
    }

    /// Each robot's outcome: None while it runs, else the outcome's name.
    #[getter]
    fn outcome(&self) -> Vec<Option<&'static str>> {
        self.sims.iter().map(|s| s.outcome().map(|o| o.name())).collect()
    }
}

/// One robot's period (`Simulator::step_switching`), reset first to `reset_to`
/// if given and its run has ended.
fn step_robot(
    s: &mut RsSimulator,
    tau: &Vector6<f64>,
    after: &Vector6<f64>,
    reset_to: Option<(&Vector6<f64>, &Vector6<f64>)>,
) -> Result<Brief, SimError> {
    if let Some((q, qd)) = reset_to
        && s.outcome().is_some()
    {
        s.reset(*q, *qd)?;
    }
    let e = s.step_switching(tau, after)?;
    Ok(Brief { impact: relabelled(&e), outcome: e.outcome.as_ref().map(|o| o.name()) })
}

fn rows<'py>(py: Python<'py>, it: impl ExactSizeIterator<Item = Vector6<f64>>) -> PyResult<Bound<'py, PyAny>> {
    let n = it.len();
    let data: Vec<f64> = it.flat_map(|v| v.data.0[0]).collect();
    Ok(PyArray1::from_vec(py, data).reshape([n, 6])?.into_any())
}

/// What a robot's period gives the step's dict: a few bytes, not the engine's
/// `StepEvent` (an impact's states and more, ~0.4 kB), so that the per-call
/// buffer of `n` of them stays small (a fresh 0.4 MB one per call for 1024
/// robots cost ~10 % in page faults and copies).
#[derive(Clone, Copy)]
struct Brief {
    /// The swing foot landed validly and the legs were relabelled.
    impact: bool,
    outcome: Option<&'static str>,
}

impl VectorSimulator {
    fn dict<'py>(&self, py: Python<'py>, events: &[Brief]) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("t_s", self.t_s(py))?;
        d.set_item("q", self.q(py)?)?;
        d.set_item("qd", self.qd(py)?)?;
        let impact: Vec<bool> = events.iter().map(|e| e.impact).collect();
        d.set_item("impact", PyArray1::from_vec(py, impact))?;
        let done: Vec<bool> = events.iter().map(|e| e.outcome.is_some()).collect();
        d.set_item("done", PyArray1::from_vec(py, done))?;
        d.set_item("outcome", events.iter().map(|e| e.outcome).collect::<Vec<_>>())?;
        d.set_item("steps", self.steps(py))?;
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<VectorSimulator>()
}
