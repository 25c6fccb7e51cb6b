//! numpy <-> nalgebra conversion and argument checks. No physics here.
//!
//! Inputs: any array-like of real numbers (float64 ndarray, other real dtypes,
//! lists, tuples) of exactly the expected shape with finite entries. A float64
//! ndarray is read directly (any strides); anything else goes through
//! `numpy.asarray` first. Booleans, complex numbers, strings and objects are
//! rejected rather than silently converted. Every failure is a `ValueError`
//! that names the argument and gives the expected and actual shape, dtype or
//! offending entry.
//!
//! Outputs: fresh, writeable, C-ordered float64 ndarrays.

use icub_dynamics::nalgebra::{Matrix6, SMatrix, SVector, Vector2, Vector6};
use numpy::prelude::*;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyUntypedArray};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyFloat, PyList, PyString, PyTuple};

use crate::errors::bad_array;

/// `(6,)`, `(5, 2)`, `()` in numpy's notation.
fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

/// Python's spelling of a non-finite float (`nan`, `inf`, `-inf`).
fn float_str(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        v.to_string()
    }
}

static NP_ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// Converts `obj` to a float64 ndarray of shape `expected`, or explains why not.
fn to_f64_array<'py>(obj: &Bound<'py, PyAny>, name: &str, expected: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    let want = shape_str(expected);
    if obj.is_none() {
        return Err(bad_array(format!("{name}: expected an array of shape {want}, got None")));
    }
    if obj.is_instance_of::<PyString>() {
        return Err(bad_array(format!("{name}: expected an array of shape {want}, got a string")));
    }
    let asarray = NP_ASARRAY.import(py, "numpy", "asarray")?;
    // numpy's TypeError/ValueError (ragged lists, failing __array__) become our
    // ValueError naming the argument; anything else (KeyboardInterrupt, MemoryError) passes.
    let arr = asarray.call1((obj,)).map_err(|e| {
        if e.is_instance_of::<PyTypeError>(py) || e.is_instance_of::<PyValueError>(py) {
            let err = bad_array(format!("{name}: cannot convert to an array of shape {want}: {}", e.value(py)));
            err.set_cause(py, Some(e));
            err
        } else {
            e
        }
    })?;
    let arr = arr
        .cast_into::<PyUntypedArray>()
        .map_err(|_| bad_array(format!("{name}: numpy.asarray did not return an ndarray")))?;
    let dtype = arr.dtype();
    let kind = dtype.kind();
    if !matches!(kind, b'f' | b'i' | b'u') {
        let type_name = obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
        return Err(bad_array(if arr.ndim() == 0 {
            format!("{name}: expected an array of shape {want}, got {type_name}")
        } else {
            format!(
                "{name}: expected real numbers (float64), got dtype {} with shape {}",
                dtype,
                shape_str(arr.shape())
            )
        }));
    }
    if arr.shape() != expected {
        return Err(bad_array(format!("{name}: expected shape {want}, got {}", shape_str(arr.shape()))));
    }
    let arr = if dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
        arr.into_any()
    } else {
        arr.call_method1("astype", (numpy::dtype::<f64>(py),))?
    };
    arr.cast_into::<PyArrayDyn<f64>>().map_err(|_| bad_array(format!("{name}: could not be converted to float64")))
}

/// Checks every entry is finite; the error names the first offending index.
fn check_finite(name: &str, v: &[f64], index: impl Fn(usize) -> String) -> PyResult<()> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(bad_array(format!("{name}{} is not finite ({})", index(i), float_str(v[i])))),
    }
}

/// Copies the entries of a 1-D float64 array into `out` (any strides, any alignment).
fn copy_1d(a: &Bound<'_, PyArray1<f64>>, out: &mut [f64]) {
    let n = a.len().min(out.len());
    let base = a.data().cast::<u8>().cast_const();
    let stride = a.strides().first().copied().unwrap_or(0);
    for (i, o) in out.iter_mut().take(n).enumerate() {
        // SAFETY: `a` is a 1-D float64 array with at least `n` entries, so entry `i` lies at
        // `data + i * stride` bytes. It is read by value (no Rust reference is formed, so no
        // aliasing with any outstanding numpy-crate borrow) while this thread holds the GIL
        // (abi3 builds never run free-threaded), and unaligned reads are allowed.
        *o = unsafe { base.offset(i as isize * stride).cast::<f64>().read_unaligned() };
    }
}

/// A list or tuple of exactly `N` Python floats, read without numpy; `None` for
/// anything else (ints, numpy scalars, other lengths go through `numpy.asarray`,
/// which gives the same values for floats).
fn float_sequence<const N: usize>(obj: &Bound<'_, PyAny>) -> Option<[f64; N]> {
    let mut out = [0.0; N];
    let mut read = |items: &mut dyn Iterator<Item = Bound<'_, PyAny>>| -> Option<()> {
        for (o, item) in out.iter_mut().zip(items) {
            *o = item.cast_exact::<PyFloat>().ok()?.value();
        }
        Some(())
    };
    if let Ok(list) = obj.cast_exact::<PyList>() {
        if list.len() != N {
            return None;
        }
        read(&mut list.iter())?;
    } else if let Ok(tuple) = obj.cast_exact::<PyTuple>() {
        if tuple.len() != N {
            return None;
        }
        read(&mut tuple.iter())?;
    } else {
        return None;
    }
    Some(out)
}

/// A `(6,)` argument as a `Vector6` (finite entries).
pub fn vec6(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector6<f64>> {
    vecn::<6>(obj, name)
}

/// A `(N,)` argument as an `SVector` (finite entries).
///
/// Reads the array in place rather than through the numpy crate's borrow tracking,
/// which would double the per-argument cost; the values are copied at once.
pub fn vecn<const N: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<SVector<f64, N>> {
    let mut out = SVector::<f64, N>::zeros();
    if let Some(v) = float_sequence::<N>(obj) {
        out.copy_from_slice(&v);
        check_finite(name, out.as_slice(), |i| format!("[{i}]"))?;
        return Ok(out);
    }
    // Fast path: a 1-D float64 ndarray. Otherwise convert (or explain why not).
    let converted;
    let a = match obj.cast::<PyArray1<f64>>() {
        Ok(a) if a.len() == N => a,
        Ok(a) => {
            return Err(bad_array(format!("{name}: expected shape ({N},), got ({},)", a.len())));
        }
        Err(_) => {
            converted = to_f64_array(obj, name, &[N])?;
            converted.cast::<PyArray1<f64>>().map_err(|_| bad_array(format!("{name}: expected shape ({N},)")))?
        }
    };
    copy_1d(a, out.as_mut_slice());
    check_finite(name, out.as_slice(), |i| format!("[{i}]"))?;
    Ok(out)
}

/// A `(rows, N)` argument as its rows (finite entries; the error names the first bad one).
pub fn rows_n<const N: usize>(obj: &Bound<'_, PyAny>, name: &str, rows: usize) -> PyResult<Vec<SVector<f64, N>>> {
    let a = to_f64_array(obj, name, &[rows, N])?;
    let ro = a.readonly();
    let v: Vec<f64> = ro.as_array().iter().copied().collect();
    check_finite(name, &v, |i| format!("[{}, {}]", i / N, i % N))?;
    Ok(v.chunks_exact(N).map(SVector::from_column_slice).collect())
}

/// An `SVector` as a new `(N,)` float64 array.
pub fn out_vecn<'py, const N: usize>(py: Python<'py>, v: &SVector<f64, N>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A `Vector6` as a new `(6,)` float64 array.
pub fn out_vec6<'py>(py: Python<'py>, v: &Vector6<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A `Vector2` as a new `(2,)` float64 array.
pub fn out_vec2<'py>(py: Python<'py>, v: &Vector2<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A new C-ordered `(rows, cols)` float64 array with `out[i, j] = f(i, j)`, owned by numpy.
fn out_matrix<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let arr = PyArray2::<f64>::zeros(py, [rows, cols], false);
    // SAFETY: the array was just created here and no other reference to it exists.
    let data = unsafe { arr.as_slice_mut() }.map_err(|e| PyRuntimeError::new_err(format!("new output array: {e}")))?;
    for i in 0..rows {
        for j in 0..cols {
            data[i * cols + j] = f(i, j);
        }
    }
    Ok(arr)
}

/// A `Matrix6` as a new C-ordered `(6, 6)` float64 array (`out[i, j] = m[(i, j)]`).
pub fn out_mat6<'py>(py: Python<'py>, m: &Matrix6<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    out_matrix(py, 6, 6, |i, j| m[(i, j)])
}

/// A fixed-size matrix as a new C-ordered `(R, C)` float64 array (`out[i, j] = m[(i, j)]`).
pub fn out_smatrix<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    out_matrix(py, R, C, |i, j| m[(i, j)])
}

/// Planar points as a new `(k, 2)` float64 array, one `[x, z]` row per point.
pub fn out_points<'py>(py: Python<'py>, pts: &[Vector2<f64>]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    out_matrix(py, pts.len(), 2, |i, j| pts[i][j])
}

static JSON_LOADS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static JSON_DUMPS: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// A parameter dict as JSON text (`json.dumps`, no NaN), for the parsers of
/// `Model.from_params` and `LateralModel.from_params`; a dict that is not JSON
/// raises `icub_walk.ParameterError`.
pub fn params_json_text(py: Python<'_>, params: &Bound<'_, PyAny>) -> PyResult<String> {
    let dumps = JSON_DUMPS.import(py, "json", "dumps")?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    dumps.call((params,), Some(&kwargs)).and_then(|s| s.extract()).map_err(|e| {
        crate::errors::parameter_error_msg(py, format!("parameters are not JSON-serialisable: {}", e.value(py)))
    })
}

/// JSON text as a new Python object (`json.loads`): the `params` getters.
pub fn json_loads<'py>(py: Python<'py>, text: String) -> PyResult<Bound<'py, PyAny>> {
    JSON_LOADS.import(py, "json", "loads")?.call1((text,))
}

/// A 1-D argument of any length as its entries (finite; the error names the first bad one).
pub fn reals(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let shape: Vec<usize> = match NP_ASARRAY.import(py, "numpy", "asarray")?.call1((obj,)) {
        Ok(a) if !obj.is_instance_of::<PyString>() => a.getattr("shape")?.extract()?,
        // Not an array at all: the converter says why.
        _ => return to_f64_array(obj, name, &[1]).map(|_| Vec::new()),
    };
    let [n] = shape[..] else {
        return Err(bad_array(format!("{name}: expected a 1-D array, got shape {}", shape_str(&shape))));
    };
    let a = to_f64_array(obj, name, &[n])?;
    let v: Vec<f64> = a.readonly().as_array().iter().copied().collect();
    check_finite(name, &v, |i| format!("[{i}]"))?;
    Ok(v)
}
