//! Argument checks shared by the public functions (done once, at entry).

use nalgebra::DMatrix;

use crate::error::{ControlError, Result};

pub(crate) fn finite(arg: &'static str, m: &DMatrix<f64>) -> Result<()> {
    // Column-major scan; report (row, col) of the first offender.
    for (idx, &v) in m.iter().enumerate() {
        if !v.is_finite() {
            let rows = m.nrows().max(1);
            return Err(ControlError::NonFinite { arg, row: idx % rows, col: idx / rows, value: v });
        }
    }
    Ok(())
}

pub(crate) fn square(arg: &'static str, m: &DMatrix<f64>) -> Result<usize> {
    if m.nrows() != m.ncols() {
        return Err(ControlError::NotSquare { arg, rows: m.nrows(), cols: m.ncols() });
    }
    Ok(m.nrows())
}

pub(crate) fn shape(arg: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(ControlError::DimensionMismatch {
            arg,
            expected_rows: rows,
            expected_cols: cols,
            got_rows: m.nrows(),
            got_cols: m.ncols(),
        });
    }
    Ok(())
}

/// Finite and of the given shape.
pub(crate) fn matrix(arg: &'static str, m: &DMatrix<f64>, rows: usize, cols: usize) -> Result<()> {
    shape(arg, m, rows, cols)?;
    finite(arg, m)
}

/// Relative symmetry tolerance of the weight matrices: `1e-10 * max(1, max |x_ij|)`.
pub(crate) const SYMMETRY_RTOL: f64 = 1e-10;

pub(crate) fn symmetric(arg: &'static str, m: &DMatrix<f64>) -> Result<()> {
    let n = m.nrows();
    let scale = m.iter().fold(1.0_f64, |acc, v| acc.max(v.abs()));
    let mut asym = 0.0_f64;
    for j in 0..n {
        for i in (j + 1)..n {
            asym = asym.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    let tolerance = SYMMETRY_RTOL * scale;
    if asym > tolerance {
        return Err(ControlError::NotSymmetric { arg, asymmetry: asym, tolerance });
    }
    Ok(())
}

pub(crate) fn positive_scalar(arg: &'static str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(ControlError::NotPositive { arg, value: v });
    }
    Ok(())
}

/// Whether this x86-64 CPU has AVX2 and FMA, for the kernels built twice
/// (portable and `#[target_feature(enable = "avx2,fma")]`); always false elsewhere.
pub(crate) fn avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
