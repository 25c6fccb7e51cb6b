//! Bindings of the report's designs: the reduced-order observer and LQR with
//! integral action of section 7 (`reduced_observer`, `integral_lqr`), the
//! second-order PD of section 8.2 (`second_order_pd`) and the adjoint
//! repetitive controller of 8.3 (`RepetitiveController`, `markov_parameters`,
//! `lifted_norm`). Conversion, dispatch and error mapping only.

use icub_control::nalgebra::DMatrix;
use icub_control::{AdjointRc, SecondOrderPlant};
use numpy::prelude::*;
use numpy::{Complex64, PyArray1, PyArray3, PyUntypedArray};
use pyo3::exceptions::{PyRuntimeWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::Model;
use crate::control::{matrix, out};
use crate::conv::vec6;
use crate::errors::{bad_array, control_error, dynamics_error};

fn dm6(m: &icub_dynamics::nalgebra::Matrix6<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(6, 6, m.as_slice())
}

fn complex<'py>(py: Python<'py>, v: &[icub_control::nalgebra::Complex<f64>]) -> Bound<'py, PyArray1<Complex64>> {
    PyArray1::from_vec(py, v.iter().map(|c| Complex64::new(c.re, c.im)).collect())
}

/// The second-order PD design of report section 8.2 (eq. 241-244) for
/// ``model`` linearised at ``q0`` (rad; default upright).
///
/// ``G⁻¹ = A0 s² + A1 s + A2`` with ``A0 = M(q0)``; ``Kp = wn² A0 − A2`` (N m/rad),
/// ``Kd = 2 zeta wn A0 − A1`` (N m s/rad); ``P = Kp⁻¹ A0 wn²`` the decoupling
/// pre-compensator. With ``gravity_feedforward=True`` the plant is the
/// gravity-compensated one (``A2 = 0``). Returns a dict: ``A0``, ``A1``, ``A2``,
/// ``Kp``, ``Kd``, ``P`` (6, 6); ``poles`` (12,) complex, the closed loop's
/// (all at ``designed_poles``, (2,) complex, ``−zeta wn ± j wn √(1 − zeta²)``).
#[pyfunction]
#[pyo3(signature = (model, wn_rad_s = 50.0, zeta = 0.9, q0 = None, gravity_feedforward = false))]
pub fn second_order_pd<'py>(
    py: Python<'py>,
    model: PyRef<'py, Model>,
    wn_rad_s: f64,
    zeta: f64,
    q0: Option<&Bound<'py, PyAny>>,
    gravity_feedforward: bool,
) -> PyResult<Bound<'py, PyDict>> {
    for (name, v) in [("wn_rad_s", wn_rad_s), ("zeta", zeta)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(PyValueError::new_err(format!("{name} = {v}: expected finite and > 0")));
        }
    }
    let q0 = match q0 {
        Some(q) => vec6(q, "q0")?,
        None => icub_dynamics::nalgebra::Vector6::zeros(),
    };
    let lin = model.inner.linearize(&q0).map_err(|e| dynamics_error(py, &e))?;
    let a21 = if gravity_feedforward { DMatrix::zeros(6, 6) } else { dm6(&lin.a21()) };
    let plant = SecondOrderPlant::from_state_space(&a21, &dm6(&lin.a22()), &dm6(&lin.b2()))
        .map_err(|e| control_error(py, &e))?;
    let d = icub_control::second_order_pd(&plant, wn_rad_s, zeta).map_err(|e| control_error(py, &e))?;
    let p = d.precompensator().map_err(|e| control_error(py, &e))?;
    let poles = d.closed_loop_poles().map_err(|e| control_error(py, &e))?;
    let out_d = PyDict::new(py);
    out_d.set_item("A0", out(py, &plant.a0))?;
    out_d.set_item("A1", out(py, &plant.a1))?;
    out_d.set_item("A2", out(py, &plant.a2))?;
    out_d.set_item("Kp", out(py, &d.kp))?;
    out_d.set_item("Kd", out(py, &d.kd))?;
    out_d.set_item("P", out(py, &p))?;
    out_d.set_item("poles", complex(py, &poles))?;
    out_d.set_item("designed_poles", complex(py, &d.designed_poles()))?;
    Ok(out_d)
}

/// A (L, p, m) array-like of finite reals as L Markov parameters.
fn markov_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<DMatrix<f64>>> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| bad_array(format!("{name}: cannot convert to a (L, p, m) array: {}", e.value(py))))?;
    let arr = arr.cast_into::<PyUntypedArray>().map_err(|_| bad_array(format!("{name}: not an ndarray")))?;
    if arr.ndim() != 3 || !matches!(arr.dtype().kind(), b'f' | b'i' | b'u') {
        return Err(bad_array(format!(
            "{name}: expected a (L, p, m) array of real numbers, got shape {:?} dtype {}",
            arr.shape(),
            arr.dtype()
        )));
    }
    let arr = np.call_method1("ascontiguousarray", (arr, numpy::dtype::<f64>(py)))?;
    let arr = arr.cast_into::<PyArray3<f64>>().map_err(|_| bad_array(format!("{name}: not convertible to float64")))?;
    let ro = arr.try_readonly().map_err(|e| bad_array(format!("{name}: {e}")))?;
    let v = ro.as_array();
    let (l, p, m) = v.dim();
    let mut blocks = Vec::with_capacity(l);
    for j in 0..l {
        let g = DMatrix::from_fn(p, m, |r, c| v[[j, r, c]]);
        if let Some(bad) = g.iter().find(|x| !x.is_finite()) {
            return Err(bad_array(format!("{name}[{j}] has a non-finite entry ({bad})")));
        }
        blocks.push(g);
    }
    Ok(blocks)
}

fn vector(obj: &Bound<'_, PyAny>, name: &str, len: usize) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let arr = py
        .import("numpy")?
        .call_method1("asarray", (obj, numpy::dtype::<f64>(py)))
        .map_err(|e| bad_array(format!("{name}: cannot convert to a ({len},) float array: {}", e.value(py))))?;
    let arr = arr.cast_into::<PyArray1<f64>>().map_err(|_| bad_array(format!("{name}: expected shape ({len},)")))?;
    let v = arr.to_vec().map_err(|e| bad_array(format!("{name}: {e}")))?;
    if v.len() != len {
        return Err(bad_array(format!("{name}: expected shape ({len},), got ({},)", v.len())));
    }
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(bad_array(format!("{name} has a non-finite entry ({bad})")));
    }
    Ok(v)
}

/// Markov parameters ``G_j = C A^(j-1) B``, ``j = 1..taps``, of ``x[k+1] = A x + B u``,
/// ``y = C x``: a (taps, p, m) array.
#[pyfunction]
#[pyo3(signature = (A, B, C, taps))]
#[allow(non_snake_case)]
pub fn markov_parameters<'py>(
    py: Python<'py>,
    A: &Bound<'py, PyAny>,
    B: &Bound<'py, PyAny>,
    C: &Bound<'py, PyAny>,
    taps: usize,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    if taps == 0 {
        return Err(PyValueError::new_err("taps: at least 1 Markov parameter, got 0"));
    }
    let (a, b, c) = (matrix(A, "A")?, matrix(B, "B")?, matrix(C, "C")?);
    let g = icub_control::markov_parameters(&a, &b, &c, taps).map_err(|e| control_error(py, &e))?;
    let (p, m) = (c.nrows(), b.ncols());
    let arr = PyArray3::<f64>::zeros(py, [taps, p, m], false);
    {
        let mut rw = arr.readwrite();
        let mut view = rw.as_array_mut();
        for ((j, r, col), v) in view.indexed_iter_mut() {
            *v = g[j][(r, col)];
        }
    }
    Ok(arr)
}

/// ``‖G‖₂`` of the lifted plant over ``n`` samples (block Toeplitz of the
/// (L, p, m) Markov parameters ``markov``; Lanczos on ``G* G``).
#[pyfunction]
pub fn lifted_norm(py: Python<'_>, markov: &Bound<'_, PyAny>, n: usize) -> PyResult<f64> {
    let g = markov_arg(markov, "markov")?;
    py.detach(|| icub_control::lifted_norm(&g, n)).map_err(|e| control_error(py, &e))
}

/// The adjoint repetitive controller of report eq. 248:
/// ``u(k) = u(k − N) + beta Σ_j G_jᵀ e(k − N + j)``.
///
/// ``markov``: the plant's impulse response, a (L, p, m) array (``L < period``);
/// ``taps``: use only the first ``taps`` in the adjoint (the rest still bound
/// ``‖G‖``). Construction checks ``0 < beta < 2/‖G‖²`` and emits a
/// ``RuntimeWarning`` outside it. Per sample: ``u = rc.correction()``, apply
/// it, then ``rc.commit(e, u)``; or ``u = rc.step(e)`` when the error of the
/// sample is known before its input (a strictly proper plant).
#[pyclass(module = "icub_walk", name = "RepetitiveController")]
pub struct RepetitiveController {
    inner: AdjointRc,
}

#[pymethods]
impl RepetitiveController {
    #[new]
    #[pyo3(signature = (markov, period, beta = 1.0, taps = None))]
    fn new(py: Python<'_>, markov: &Bound<'_, PyAny>, period: usize, beta: f64, taps: Option<usize>) -> PyResult<Self> {
        let g = markov_arg(markov, "markov")?;
        let taps = taps.unwrap_or(g.len());
        let inner = py.detach(|| AdjointRc::truncated(&g, taps, period, beta)).map_err(|e| control_error(py, &e))?;
        if let Some(w) = inner.convergence().warning() {
            PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &std::ffi::CString::new(w).unwrap_or_default(), 1)?;
        }
        Ok(RepetitiveController { inner })
    }

    /// ``u(k)`` for the next sample (m,).
    fn correction<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let mut u = vec![0.0; self.inner.inputs()];
        self.inner.correction(&mut u);
        PyArray1::from_vec(py, u)
    }

    /// Records the sample: its error ``e`` (p,) and the correction ``u`` (m,) used.
    fn commit(&mut self, e: &Bound<'_, PyAny>, u: &Bound<'_, PyAny>) -> PyResult<()> {
        let e = vector(e, "e", self.inner.outputs())?;
        let u = vector(u, "u", self.inner.inputs())?;
        self.inner.commit(&e, &u);
        Ok(())
    }

    /// ``correction()`` then ``commit(e, u)``; returns ``u`` (m,).
    fn step<'py>(&mut self, py: Python<'py>, e: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let e = vector(e, "e", self.inner.outputs())?;
        let mut u = vec![0.0; self.inner.inputs()];
        self.inner.step(&e, &mut u);
        Ok(PyArray1::from_vec(py, u))
    }

    /// Forgets the histories.
    fn reset(&mut self) {
        self.inner.reset();
    }

    #[getter]
    fn period(&self) -> usize {
        self.inner.period()
    }
    #[getter]
    fn taps(&self) -> usize {
        self.inner.taps()
    }
    #[getter]
    fn beta(&self) -> f64 {
        self.inner.convergence().beta
    }
    /// ``‖G‖₂`` of the lifted plant (an upper bound when ``taps`` cut the response).
    #[getter]
    fn lifted_norm(&self) -> f64 {
        self.inner.convergence().lifted_norm
    }
    /// ``2 / ‖G‖²``.
    #[getter]
    fn beta_max(&self) -> f64 {
        self.inner.convergence().beta_max
    }
    /// ``0 < beta < beta_max``.
    #[getter]
    fn is_monotone(&self) -> bool {
        self.inner.convergence().is_monotone()
    }

    fn __repr__(&self) -> String {
        let c = self.inner.convergence();
        format!(
            "icub_walk.RepetitiveController(period={}, taps={}, beta={}, lifted_norm={:.4}, beta_max={:.4})",
            self.inner.period(),
            self.inner.taps(),
            c.beta,
            c.lifted_norm,
            c.beta_max
        )
    }
}

/// The reduced-order observer of report eq. 235 for the discrete plant
/// ``x[k+1] = Phi x + Gamma u`` with ``x = (x1, x2)``, the first ``n1`` states
/// measured, and error dynamics ``e[k+1] = F e[k]`` (``F`` (n2, n2), default
/// ``0.9 I``, the report's). Returns a dict ``F``, ``E``, ``H``, ``K`` with
/// ``z[k+1] = F z + E x1 + H u`` and ``x2_hat = z + K x1``, and ``phi12_condition``.
#[pyfunction]
#[pyo3(signature = (Phi, Gamma, n1, F = None))]
#[allow(non_snake_case)]
pub fn reduced_observer<'py>(
    py: Python<'py>,
    Phi: &Bound<'py, PyAny>,
    Gamma: &Bound<'py, PyAny>,
    n1: usize,
    F: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (phi, gamma) = (matrix(Phi, "Phi")?, matrix(Gamma, "Gamma")?);
    let f = match F {
        Some(f) => matrix(f, "F")?,
        None => DMatrix::identity(phi.nrows().saturating_sub(n1), phi.nrows().saturating_sub(n1)) * 0.9,
    };
    let o = icub_control::reduced_observer(&phi, &gamma, n1, &f).map_err(|e| control_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("F", out(py, &o.f))?;
    d.set_item("E", out(py, &o.e))?;
    d.set_item("H", out(py, &o.h))?;
    d.set_item("K", out(py, &o.k))?;
    d.set_item("phi12_condition", o.phi12_condition)?;
    Ok(d)
}

/// LQR with integral action (report eq. 236-239) on the discrete plant
/// ``(Phi, Gamma)``, the first ``n1`` states the measured positions: weights
/// ``Qp`` (n1,), ``Qv`` (n - n1,), ``Qi`` (n1,) (diagonals) and ``R`` (m, m);
/// by default the report's (section 7.3, six joints). Returns a dict: ``K``
/// (m, n + n1) with ``u = -K x_d``, ``x_d = (x1, x2, x_a)``, its blocks ``L11``,
/// ``L12``, ``L2``, the augmented ``Phi_d``, ``Gamma_d``, the Riccati solution
/// ``S``, ``residual`` and ``iterations``.
#[pyfunction]
#[pyo3(signature = (Phi, Gamma, n1, Qp = None, Qv = None, Qi = None, R = None))]
#[allow(non_snake_case, clippy::too_many_arguments)]
pub fn integral_lqr<'py>(
    py: Python<'py>,
    Phi: &Bound<'py, PyAny>,
    Gamma: &Bound<'py, PyAny>,
    n1: usize,
    Qp: Option<&Bound<'py, PyAny>>,
    Qv: Option<&Bound<'py, PyAny>>,
    Qi: Option<&Bound<'py, PyAny>>,
    R: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    use icub_control::nalgebra::DVector;
    let (phi, gamma) = (matrix(Phi, "Phi")?, matrix(Gamma, "Gamma")?);
    let report = icub_control::IntegralWeights::report();
    let diag =
        |o: Option<&Bound<'py, PyAny>>, name: &str, default: &DVector<f64>, len: usize| -> PyResult<DVector<f64>> {
            match o {
                Some(v) => Ok(DVector::from_vec(vector(v, name, len)?)),
                None if default.len() == len => Ok(default.clone()),
                None => Err(PyValueError::new_err(format!(
                    "{name}: the report's default has {} entries, this plant needs {len}; give {name}",
                    default.len()
                ))),
            }
        };
    let n = phi.nrows();
    let w = icub_control::IntegralWeights {
        qp: diag(Qp, "Qp", &report.qp, n1)?,
        qv: diag(Qv, "Qv", &report.qv, n.saturating_sub(n1))?,
        qi: diag(Qi, "Qi", &report.qi, n1)?,
        r: match R {
            Some(r) => matrix(r, "R")?,
            None if gamma.ncols() == report.r.nrows() => report.r.clone(),
            None => return Err(PyValueError::new_err("R: the report's default is 6 x 6; give R for this plant")),
        },
    };
    let l = py.detach(|| icub_control::integral_lqr(&phi, &gamma, n1, &w)).map_err(|e| control_error(py, &e))?;
    let d = PyDict::new(py);
    for (k, m) in [
        ("K", &l.k),
        ("L11", &l.l11),
        ("L12", &l.l12),
        ("L2", &l.l2),
        ("Phi_d", &l.phi_d),
        ("Gamma_d", &l.gamma_d),
        ("S", &l.s),
    ] {
        d.set_item(k, out(py, m))?;
    }
    d.set_item("residual", l.residual)?;
    d.set_item("iterations", l.iterations)?;
    Ok(d)
}

/// Adds the section 7-8 designs to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(reduced_observer, m)?)?;
    m.add_function(wrap_pyfunction!(integral_lqr, m)?)?;
    m.add_function(wrap_pyfunction!(second_order_pd, m)?)?;
    m.add_function(wrap_pyfunction!(markov_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(lifted_norm, m)?)?;
    m.add_class::<RepetitiveController>()?;
    Ok(())
}
