//! `icub_walk._native`: the PyO3 bindings behind the `icub_walk` Python package.
//!
//! This crate only converts arguments ([`conv`]), dispatches to
//! `icub-dynamics` and maps errors ([`errors`]); it holds no physics
//! (STYLE section 6). The public Python API is re-exported by
//! `python/icub_walk/__init__.py` and typed in `_native.pyi`.
//!
//! The dynamics calls take well under a microsecond, less than releasing and
//! re-acquiring the GIL would cost, so they keep it; only file I/O
//! (`Model.from_file`) runs detached.

use std::path::PathBuf;

use icub_dynamics::{JOINT_NAMES, Model as RsModel, Params};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

mod control;
mod conv;
mod design;
mod errors;
mod lateral;
mod sim;
mod simulator;
mod sweep;
mod user;
mod vector;

use conv::{out_mat6, out_points, out_vec2, out_vec6, vec6};

/// The sagittal iCub in single support (docs/conventions.md, "The sagittal model"): six joints, SI units, radians.
///
/// ``Model()`` is the iCub 2.5 with its default parameters (armature and
/// friction off); ``Model(armature=True)`` switches on the motors' reflected
/// inertia (ankle and knee 0.1367, hip 0.3045 kg m^2). Use
/// ``Model.from_file(path)`` for a ``.json`` or ``.toml`` parameter file and
/// ``Model.from_params(dict)`` for a parameter dict (as ``Model.params``).
///
/// Coordinates ``q = [θ1..θ6]`` (rad): stance ankle, stance knee, stance hip,
/// trunk, swing hip, swing knee. Frame: x forward, z up, origin at the stance
/// ankle. Equation of motion ``M(q) qdd + B(q, qd) qd + F(qd) + g(q) = tau``.
///
/// Every array argument is an array-like of 6 finite real numbers (a float64
/// ndarray or a list of floats is read directly, anything else through
/// ``numpy.asarray``); every result is a new float64 ndarray.
/// Bad input raises ``ValueError``; bad parameters raise
/// ``icub_walk.ParameterError``. Instances are immutable.
#[pyclass(frozen, module = "icub_walk", name = "Model")]
pub(crate) struct Model {
    pub(crate) inner: RsModel,
}

fn build(py: Python<'_>, params: Params) -> PyResult<Model> {
    RsModel::new(params).map(|inner| Model { inner }).map_err(|e| errors::param_error(py, &e))
}

#[pymethods]
impl Model {
    #[new]
    #[pyo3(signature = (*, armature = false))]
    fn py_new(py: Python<'_>, armature: bool) -> PyResult<Self> {
        let params = if armature { Params::icub_with_armature() } else { Params::icub() };
        build(py, params)
    }

    /// Loads, validates and builds a model from a ``.json`` or ``.toml`` parameter file.
    ///
    /// Raises ``icub_walk.ParameterError`` (also a ``ValueError``) for a missing or
    /// unreadable file, an unknown extension, a parse error, an unknown key or an
    /// invalid value; the message names the file or the field (e.g. ``shank.mass_kg``).
    #[classmethod]
    fn from_file(_cls: &Bound<'_, pyo3::types::PyType>, py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let params = py.detach(|| Params::from_file(&path)).map_err(|e| errors::param_error(py, &e))?;
        build(py, params)
    }

    /// Builds a model from a parameter dict with the layout of ``Model.params``
    /// (the JSON file format). Validated like ``from_file``.
    #[classmethod]
    fn from_params(_cls: &Bound<'_, pyo3::types::PyType>, py: Python<'_>, params: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = crate::conv::params_json_text(py, params)?;
        let params = Params::from_json_str(&text).map_err(|e| errors::param_error(py, &e))?;
        build(py, params)
    }

    /// The validated parameters as a new dict (the JSON file layout; SI units, radians).
    ///
    /// Changing the dict does not change the model; pass it to ``Model.from_params``.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::conv::json_loads(py, self.inner.params().to_json_string())
    }

    /// The six lumped links of the dynamics, as a list of dicts in coordinate order.
    ///
    /// Keys: ``name``; ``mass_kg``; ``length_m`` (proximal to distal joint);
    /// ``com_along_m`` (CoM along the link axis ``e(a) = (sin a, cos a)`` from the
    /// proximal joint); ``com_perp_m`` (CoM along ``e_perp(a) = (cos a, -sin a)``);
    /// ``inertia_kgm2`` (pitch inertia about the CoM); ``parent`` (index of the link
    /// whose distal end is the proximal joint, or None); ``angle_parent`` (index of the
    /// link the joint angle is measured from, or None); ``sign`` and ``offset_rad``
    /// (``a_k = a_angle_parent + sign * q_k + offset_rad``). The swing foot is a point
    /// mass lumped into the swing shank (last link).
    #[getter]
    fn links<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        const NAMES: [&str; 6] = ["stance_shank", "stance_thigh", "pelvis", "trunk", "swing_thigh", "swing_shank"];
        let list = PyList::empty(py);
        for (name, l) in NAMES.iter().zip(self.inner.links().iter()) {
            let d = PyDict::new(py);
            d.set_item("name", name)?;
            d.set_item("mass_kg", l.mass_kg)?;
            d.set_item("length_m", l.length_m)?;
            d.set_item("com_along_m", l.com_along_m)?;
            d.set_item("com_perp_m", l.com_perp_m)?;
            d.set_item("inertia_kgm2", l.inertia_kgm2)?;
            d.set_item("parent", l.parent)?;
            d.set_item("angle_parent", l.angle_parent)?;
            d.set_item("sign", l.sign)?;
            d.set_item("offset_rad", l.offset_rad)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// Mass of the whole robot (kg): the six links and the stance foot.
    #[getter]
    fn total_mass_kg(&self) -> f64 {
        self.inner.total_mass_kg()
    }

    /// Joint-space mass matrix ``M(q)``, shape (6, 6), kg m^2; symmetric positive
    /// definite, armature on the diagonal.
    ///
    /// ``q``: joint angles, shape (6,), rad.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vec6(q, "q")?;
        out_mat6(py, &self.inner.mass_matrix(&q))
    }

    /// Coriolis matrix ``B(q, qd)``, shape (6, 6), kg m^2/s, with ``dM/dt - 2B``
    /// skew-symmetric; ``B(q, qd) @ qd`` are the Coriolis and centrifugal torques (N m).
    ///
    /// ``q``: joint angles, shape (6,), rad. ``qd``: joint velocities, shape (6,), rad/s.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vec6(q, "q")?;
        let qd = vec6(qd, "qd")?;
        out_mat6(py, &self.inner.coriolis_matrix(&q, &qd))
    }

    /// Gravity torques ``g(q) = dV/dq``, shape (6,), N m: the torques that hold pose ``q``.
    ///
    /// ``q``: joint angles, shape (6,), rad.
    fn gravity<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vec6(q, "q")?;
        Ok(out_vec6(py, &self.inner.gravity(&q)))
    }

    /// Joint friction ``F(qd)``, shape (6,), N m: viscous plus Coulomb (zero by default).
    ///
    /// ``qd``: joint velocities, shape (6,), rad/s.
    fn friction<'py>(&self, py: Python<'py>, qd: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let qd = vec6(qd, "qd")?;
        Ok(out_vec6(py, &self.inner.friction(&qd)))
    }

    /// Forward dynamics ``qdd = M^-1 (tau - B qd - F - g)``, shape (6,), rad/s^2.
    ///
    /// ``q``: rad, ``qd``: rad/s, ``tau``: joint torques, N m; each shape (6,).
    /// Raises ``icub_walk.DynamicsError`` if ``M(q)`` is numerically not positive definite.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vec6(q, "q")?;
        let qd = vec6(qd, "qd")?;
        let tau = vec6(tau, "tau")?;
        let qdd = self.inner.forward_dynamics(&q, &qd, &tau).map_err(|e| errors::dynamics_error(py, &e))?;
        Ok(out_vec6(py, &qdd))
    }

    /// Inverse dynamics ``tau = M qdd + B qd + F + g``, shape (6,), N m.
    ///
    /// ``q``: rad, ``qd``: rad/s, ``qdd``: rad/s^2; each shape (6,).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vec6(q, "q")?;
        let qd = vec6(qd, "qd")?;
        let qdd = vec6(qdd, "qdd")?;
        Ok(out_vec6(py, &self.inner.inverse_dynamics(&q, &qd, &qdd)))
    }

    /// Energy ``(kinetic, potential)`` in J, a tuple of floats.
    ///
    /// Kinetic ``qd @ M(q) @ qd / 2`` (armature included); potential zero with every
    /// mass at the stance ankle's height. ``q``: rad, ``qd``: rad/s; each shape (6,).
    fn energy(&self, q: &Bound<'_, PyAny>, qd: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
        let q = vec6(q, "q")?;
        let qd = vec6(qd, "qd")?;
        let e = self.inner.energy(&q, &qd);
        Ok((e.kinetic_j, e.potential_j))
    }

    /// Whole-robot centre of mass ``[x, z]``, shape (2,), m, in the stance-ankle frame.
    ///
    /// The six links plus the stance foot, both feet as point masses at their ankles.
    /// ``q``: rad, shape (6,).
    fn com<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vec6(q, "q")?;
        Ok(out_vec2(py, &self.inner.com(&q)))
    }

    /// Swing-ankle position ``[x, z]``, shape (2,), m, in the stance-ankle frame.
    ///
    /// ``q``: rad, shape (6,).
    fn swing_ankle<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = vec6(q, "q")?;
        Ok(out_vec2(py, &self.inner.swing_ankle(&q)))
    }

    /// Joint positions, shape (6, 2), m, one ``[x, z]`` row each: stance ankle,
    /// stance knee, hip, waist, swing knee, swing ankle.
    ///
    /// ``q``: rad, shape (6,).
    fn joint_positions<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = vec6(q, "q")?;
        out_points(py, &self.inner.joint_positions(&q))
    }

    /// Rigid impact of the swing foot with leg relabelling (report eq. 194-196).
    ///
    /// ``q``: configuration at touchdown, rad; ``qd``: rates just before, rad/s;
    /// each shape (6,). Returns ``(q_plus, qd_plus, impulse)``: the relabelled
    /// post-impact state (the old swing leg is the new stance leg), shapes (6,),
    /// and the impulse of the ground on the robot at the swing ankle, ``[x, z]``,
    /// shape (2,), N s. Whether the touchdown is physical (upward impulse inside
    /// the friction cone, rear foot lifting off) is up to the caller to judge.
    #[allow(clippy::type_complexity)]
    fn impact<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        let q = vec6(q, "q")?;
        let qd = vec6(qd, "qd")?;
        let (q_plus, qd_plus, info) = self.inner.impact(&q, &qd).map_err(|e| errors::dynamics_error(py, &e))?;
        Ok((out_vec6(py, &q_plus), out_vec6(py, &qd_plus), out_vec2(py, &info.impulse_ns)))
    }

    /// Continuous-time linearisation about the pose ``q0`` at rest (report eq. 189).
    ///
    /// ``q0``: joint angles, shape (6,), rad. Returns ``(A, B)``, shapes (12, 12) and
    /// (12, 6), for ``x = (q - q0, qd)`` (rad, rad/s) and ``u = tau - g(q0)`` (N m):
    /// ``A = [[0, I], [-M^-1 dg/dq, -M^-1 dF/dqd]]``, ``B = [[0], [M^-1]]``, with the
    /// armature inside ``M`` and friction slopes at rest (unsmoothed Coulomb friction
    /// has none and is left out). The holding torque is ``Model.gravity(q0)``.
    /// Raises ``icub_walk.DynamicsError`` if ``M(q0)`` is numerically not positive definite.
    #[allow(clippy::type_complexity)]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        q0: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>)> {
        let q0 = vec6(q0, "q0")?;
        let lin = self.inner.linearize(&q0).map_err(|e| errors::dynamics_error(py, &e))?;
        Ok((conv::out_smatrix(py, &lin.a)?, conv::out_smatrix(py, &lin.b)?))
    }

    fn __repr__(&self) -> String {
        let p = self.inner.params();
        let armature = p.joints.armature_kgm2.iter().any(|&a| a != 0.0);
        format!(
            "icub_walk.Model(name={:?}, total_mass_kg={:.4}, use_com_offsets={}, armature={})",
            p.name,
            self.inner.total_mass_kg(),
            if p.use_com_offsets { "True" } else { "False" },
            if armature { "True" } else { "False" },
        )
    }
}

/// Native core of ``icub_walk`` (import ``icub_walk``, not this module).
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("JOINT_NAMES", PyTuple::new(m.py(), JOINT_NAMES)?)?;
    m.add_class::<Model>()?;
    sim::register(m)?;
    simulator::register(m)?;
    vector::register(m)?;
    sweep::register(m)?;
    control::register(m)?;
    design::register(m)?;
    lateral::register(m)?;
    Ok(())
}
