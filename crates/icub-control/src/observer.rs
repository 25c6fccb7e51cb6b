//! Reduced-order observer of the unmeasured states (report eq. 234-235, section 7.2).
//!
//! For `x(k+1) = Φ x(k) + Γ u(k)` with `x = (x1, x2)`, `x1` measured (n1) and
//! `x2` (n2 = n1) to estimate, partition
//! `Φ = [[Φ11, Φ12], [Φ21, Φ22]]`, `Γ = [[Γ1], [Γ2]]` and choose a stable `F`
//! (n2 × n2; the report uses `F = 0.9 I`). With
//!
//! $$K = (\Phi_{22} - F)\,\Phi_{12}^{-1},\quad H = \Gamma_2 - K\Gamma_1,\quad
//!   E = (\Phi_{21} - K\Phi_{11}) + F K,$$
//!
//! the observer
//!
//! $$z(k+1) = F z(k) + E x_1(k) + H u(k),\qquad \hat x_2(k) = z(k) + K x_1(k)$$
//!
//! has the estimation error `e = x2 - x̂2` obeying `e(k+1) = F e(k)` exactly on
//! the linear plant, whatever `u`: `e(k) = F^k e(0)`, i.e. `0.9^k e(0)` for the
//! report's `F`. This needs `Φ12` square and invertible (for `x2 = q̇`,
//! `Φ12 ≈ T_s I`).

use nalgebra::{Complex, DMatrix};

use crate::check;
use crate::error::{ControlError, Result};

/// Largest accepted 2-norm condition number of `Φ12`.
pub const MAX_PHI12_CONDITION: f64 = 1e12;

/// The observer matrices of eq. 235 (shapes for n1 = n2 measured and estimated states, m inputs).
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedObserver {
    /// Number of measured states `x1` (= number of estimated states `x2`).
    pub n1: usize,
    /// `F` (n2 × n2): the error dynamics `e(k+1) = F e(k)`.
    pub f: DMatrix<f64>,
    /// `K` (n2 × n1): `x̂2 = z + K x1`.
    pub k: DMatrix<f64>,
    /// `H` (n2 × m): input injection.
    pub h: DMatrix<f64>,
    /// `E` (n2 × n1): measurement injection.
    pub e: DMatrix<f64>,
    /// 2-norm condition number of `Φ12` (σ_max / σ_min).
    pub phi12_condition: f64,
}

impl ReducedObserver {
    /// One observer update: returns `z(k+1) = F z + E x1 + H u` (allocating; the
    /// runtime controller [`crate::IntegralLqrController`] does this without allocation).
    pub fn update(&self, z: &DMatrix<f64>, x1: &DMatrix<f64>, u: &DMatrix<f64>) -> DMatrix<f64> {
        &self.f * z + &self.e * x1 + &self.h * u
    }

    /// The estimate `x̂2 = z + K x1`.
    pub fn estimate(&self, z: &DMatrix<f64>, x1: &DMatrix<f64>) -> DMatrix<f64> {
        z + &self.k * x1
    }
}

fn spectral_radius(m: &DMatrix<f64>) -> Result<f64> {
    let f = faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    let ev = f.eigenvalues().map_err(|_| ControlError::Numerical { what: "eigenvalues of F" })?;
    Ok(ev.iter().map(|c| c.norm()).fold(0.0, f64::max))
}

/// Designs the reduced-order observer (eq. 235) of `x2` = states `n1..2 n1` from `x1` = states `0..n1`.
///
/// - `phi` (n × n) and `gamma` (n × m): the discrete plant, n = 2 n1.
/// - `n1`: number of measured states.
/// - `f` (n1 × n1): the error dynamics, finite with spectral radius < 1
///   (e.g. `0.9 I`, or [`observer_f_from_poles`]).
///
/// Errors: shapes, non-finite entries, `n != 2 n1`, `f` not stable
/// ([`ControlError::InvalidArgument`]), `Φ12` singular or with condition number
/// above [`MAX_PHI12_CONDITION`] ([`ControlError::IllConditioned`], which reports it).
pub fn reduced_observer(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    n1: usize,
    f: &DMatrix<f64>,
) -> Result<ReducedObserver> {
    let n = check::square("phi", phi)?;
    check::shape("gamma", gamma, n, gamma.ncols())?;
    check::finite("phi", phi)?;
    check::finite("gamma", gamma)?;
    if n1 == 0 || 2 * n1 != n {
        return Err(ControlError::InvalidArgument {
            arg: "n1",
            reason: format!(
                "the reduced-order observer needs as many estimated as measured states (n = 2 n1); n = {n}, n1 = {n1}"
            ),
        });
    }
    check::matrix("f", f, n1, n1)?;
    let rho = spectral_radius(f)?;
    if rho >= 1.0 {
        return Err(ControlError::InvalidArgument {
            arg: "f",
            reason: format!("the observer dynamics must be stable, spectral radius of F = {rho} >= 1"),
        });
    }
    let m = gamma.ncols();
    let phi11 = phi.view((0, 0), (n1, n1));
    let phi12 = phi.view((0, n1), (n1, n1)).into_owned();
    let phi21 = phi.view((n1, 0), (n1, n1));
    let phi22 = phi.view((n1, n1), (n1, n1));
    let gamma1 = gamma.view((0, 0), (n1, m));
    let gamma2 = gamma.view((n1, 0), (n1, m));

    let sv = nalgebra::SVD::try_new(phi12.clone(), false, false, f64::EPSILON, 1000)
        .ok_or(ControlError::Numerical { what: "singular values of Phi12" })?
        .singular_values;
    let smax = sv.max();
    let smin = sv.min();
    let condition = if smin > 0.0 { smax / smin } else { f64::INFINITY };
    if condition.is_nan() || condition > MAX_PHI12_CONDITION {
        return Err(ControlError::IllConditioned { what: "Phi12", condition, limit: MAX_PHI12_CONDITION });
    }
    // K Φ12 = Φ22 - F  <=>  Φ12^T K^T = (Φ22 - F)^T
    let rhs = (phi22 - f).transpose();
    let k = phi12
        .transpose()
        .lu()
        .solve(&rhs)
        .ok_or(ControlError::IllConditioned { what: "Phi12", condition: f64::INFINITY, limit: MAX_PHI12_CONDITION })?
        .transpose();
    let h = gamma2 - &k * gamma1;
    let e = (phi21 - &k * phi11) + f * &k;
    Ok(ReducedObserver { n1, f: f.clone(), k, h, e, phi12_condition: condition })
}

/// [`reduced_observer`] with the report's `F = 0.9 I` (section 7.2).
pub fn reduced_observer_default(phi: &DMatrix<f64>, gamma: &DMatrix<f64>, n1: usize) -> Result<ReducedObserver> {
    reduced_observer(phi, gamma, n1, &(DMatrix::identity(n1, n1) * 0.9))
}

/// Observer pole placement: a real block-diagonal `F` with the given discrete-time poles.
///
/// A real pole `p` becomes the 1 × 1 block `[p]`; a complex pole `a + ib`
/// (b != 0) must be followed by its conjugate and becomes the 2 × 2 block
/// `[[a, b], [-b, a]]`. Because the reduced-order observer's error obeys
/// `e(k+1) = F e(k)` for any `F`, these are exactly the observer's error
/// poles (one per estimated state, in order). Each pole must satisfy |p| < 1.
/// Choosing poles `p = exp(-T_s / τ)` gives error time constants τ (s).
pub fn observer_f_from_poles(poles: &[Complex<f64>]) -> Result<DMatrix<f64>> {
    let n = poles.len();
    let mut f = DMatrix::<f64>::zeros(n, n);
    let mut i = 0;
    while i < n {
        let p = poles[i];
        if !(p.re.is_finite() && p.im.is_finite()) || p.norm() >= 1.0 {
            return Err(ControlError::InvalidArgument {
                arg: "poles",
                reason: format!("pole {i} = {p} must be finite and strictly inside the unit circle"),
            });
        }
        if p.im == 0.0 {
            f[(i, i)] = p.re;
            i += 1;
        } else {
            let conj_ok = i + 1 < n && poles[i + 1] == p.conj();
            if !conj_ok {
                return Err(ControlError::InvalidArgument {
                    arg: "poles",
                    reason: format!("complex pole {i} = {p} must be followed by its conjugate"),
                });
            }
            f[(i, i)] = p.re;
            f[(i, i + 1)] = p.im;
            f[(i + 1, i)] = -p.im;
            f[(i + 1, i + 1)] = p.re;
            i += 2;
        }
    }
    Ok(f)
}
