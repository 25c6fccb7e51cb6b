//! Discrete algebraic Riccati equation (DARE) and discrete LQR (report eq. 238-239).
//!
//! $$A^T S A - S - A^T S B\,(R + B^T S B)^{-1} B^T S A + Q = 0,\qquad
//!   K = (R + B^T S B)^{-1} B^T S A,$$
//!
//! the stabilising solution `S = S^T >= 0` making `A - B K` Schur stable; the
//! control `u(k) = -K x(k)` minimises `Σ x^T Q x + u^T R u` (report eq. 238).
//!
//! # Method
//!
//! Structure-preserving doubling (SDA-1; Chu, Fan, Lin, Wang, "Structure-preserving
//! algorithms for periodic discrete-time algebraic Riccati equations", Int. J.
//! Control 77(8), 2004, and Lin & Xu, SIAM J. Matrix Anal. Appl. 28(1), 2006).
//! With `G_0 = B R^{-1} B^T`, `H_0 = Q`, `A_0 = A` and `W_k = I + G_k H_k`:
//!
//! $$A_{k+1} = A_k W_k^{-1} A_k,\quad G_{k+1} = G_k + A_k W_k^{-1} G_k A_k^T,\quad
//!   H_{k+1} = H_k + A_k^T H_k W_k^{-1} A_k .$$
//!
//! `H_k` is the cost of the `2^k`-step horizon and converges quadratically to
//! `S`, at the rate `ρ(A - B K)^{2^{k+1}}`; `W_k` is never singular in exact
//! arithmetic (`G_k, H_k >= 0`). One step is one LU of an n × n matrix, one
//! solve with 2n right-hand sides and six n × n products (faer).
//!
//! # Failure detection (never an endless loop)
//!
//! - `R` must be symmetric positive definite, `Q` symmetric positive
//!   semi-definite (checked first, [`ControlError::NotPositiveDefinite`],
//!   [`ControlError::NotPositiveSemidefinite`], [`ControlError::NotSymmetric`]).
//! - A mode outside the unit circle that `B` cannot reach makes `H_k` grow
//!   doubly exponentially: detected within a few steps as
//!   [`ControlError::NotStabilisable`].
//! - A mode on the unit circle that `B` cannot reach makes `H_k` grow without
//!   settling: the iteration stops at [`DareOptions::max_iterations`]
//!   ([`ControlError::RiccatiNotConverged`]).
//! - A converged `S` whose closed loop is not stable (a unit-circle mode that
//!   `Q` does not see) is rejected by a certificate computed by repeated
//!   squaring of `A - B K`: `S` is accepted only when
//!   `||(A - B K)^{2^j}||_F <= 1/2` for some `j <= 48`, which proves
//!   `ρ(A - B K) <= 2^{-1/2^j} < 1` ([`ControlError::NotStabilising`]).
//! - The relative residual (below) must be at most [`DareOptions::max_residual`]
//!   ([`ControlError::ResidualTooLarge`]).

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::lu::partial_pivoting::{factor as lu_factor, solve as lu_solve};
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par, Side};
use nalgebra::{Complex, DMatrix};

use crate::check;
use crate::error::{ControlError, Result};

/// Options of [`dare_with`]. `Default` gives the values documented per field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DareOptions {
    /// Upper bound on doubling steps (default 64: a horizon of 2^64 samples).
    /// Each step costs ~17 n^3 flops.
    pub max_iterations: usize,
    /// Stop when `||H_{k+1} - H_k||_F <= tolerance * ||H_{k+1}||_F` (default 1e-13).
    pub tolerance: f64,
    /// Reject solutions whose relative residual exceeds this (default 1e-8).
    pub max_residual: f64,
}

impl Default for DareOptions {
    fn default() -> Self {
        Self { max_iterations: 64, tolerance: 1e-13, max_residual: 1e-8 }
    }
}

/// How the Riccati solution was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DareMethod {
    /// Structure-preserving doubling (SDA-1), see the module docs.
    Doubling,
}

/// The stabilising solution of the DARE and what it took.
#[derive(Debug, Clone, PartialEq)]
pub struct Dare {
    /// `S` (n × n), symmetric positive semi-definite; units of `Q` times state^2.
    pub s: DMatrix<f64>,
    /// The LQR gain `K = (R + B^T S B)^{-1} B^T S A` (m × n), for `u = -K x`.
    pub k: DMatrix<f64>,
    /// Relative Frobenius residual
    /// `||A'SA - S - A'SB(R+B'SB)^{-1}B'SA + Q||_F / (||A'SA||_F + ||S||_F + ||A'SB(R+B'SB)^{-1}B'SA||_F + ||Q||_F)`.
    pub residual: f64,
    /// Doubling steps taken.
    pub iterations: usize,
    /// An upper bound on the spectral radius of `A - B K` (< 1), from the
    /// stability certificate: `||(A - BK)^{2^j}||_F^{1/2^j}` at the first `j`
    /// where the norm fell to 1/2 or below. Use [`dlqr`] for the eigenvalues.
    pub spectral_radius_bound: f64,
    /// The method used.
    pub method: DareMethod,
}

/// Discrete LQR in python-control's meaning (`control.dlqr`).
#[derive(Debug, Clone, PartialEq)]
pub struct Dlqr {
    /// Gain `K` (m × n): `u(k) = -K x(k)`.
    pub k: DMatrix<f64>,
    /// Riccati solution `S` (n × n).
    pub s: DMatrix<f64>,
    /// Closed-loop eigenvalues, the eigenvalues of `A - B K` (n, unordered), all inside the unit circle.
    pub e: Vec<Complex<f64>>,
    /// Relative residual of `S` (see [`Dare::residual`]).
    pub residual: f64,
    /// Doubling steps taken.
    pub iterations: usize,
}

/// Solves the DARE with default [`DareOptions`]. Report eq. 238-239.
///
/// - `a`: (n × n) state matrix (discrete time).
/// - `b`: (n × m) input matrix.
/// - `q`: (n × n) state weight, symmetric positive semi-definite.
/// - `r`: (m × m) input weight, symmetric positive definite.
///
/// `q` and `r` may be asymmetric by at most `1e-10 * max(1, max |entry|)`; they
/// are symmetrised. Returns the stabilising solution, or a typed error naming
/// why none exists (see the module docs).
pub fn dare(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Dare> {
    dare_with(a, b, q, r, &DareOptions::default())
}

/// [`dare`] with explicit options.
pub fn dare_with(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: &DareOptions,
) -> Result<Dare> {
    let (sol, _) = solve(a, b, q, r, options)?;
    Ok(sol)
}

/// Discrete LQR (python-control's `dlqr(A, B, Q, R) -> K, S, E`). Report eq. 238-239.
///
/// Arguments as [`dare`]. `K` gives `u = -K x`; `E` are the eigenvalues of `A - B K`.
pub fn dlqr(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Dlqr> {
    let (sol, a_cl) = solve(a, b, q, r, &DareOptions::default())?;
    let e = a_cl.eigenvalues().map_err(|_| ControlError::Numerical { what: "closed-loop eigenvalues" })?;
    Ok(Dlqr { k: sol.k, s: sol.s, e, residual: sol.residual, iterations: sol.iterations })
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn to_nalgebra(m: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn symmetrise(mut m: MatMut<'_, f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in (j + 1)..n {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}

fn min_sym_eigenvalue(m: MatRef<'_, f64>) -> Result<f64> {
    let ev =
        m.self_adjoint_eigenvalues(Side::Lower).map_err(|_| ControlError::Numerical { what: "weight eigenvalues" })?;
    Ok(ev.first().copied().unwrap_or(0.0))
}

/// Validates the arguments of the DARE; returns (n, m).
fn validate(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<(usize, usize)> {
    let n = check::square("a", a)?;
    if b.nrows() != n {
        return Err(ControlError::DimensionMismatch {
            arg: "b",
            expected_rows: n,
            expected_cols: b.ncols(),
            got_rows: b.nrows(),
            got_cols: b.ncols(),
        });
    }
    let m = b.ncols();
    check::shape("q", q, n, n)?;
    check::shape("r", r, m, m)?;
    check::finite("a", a)?;
    check::finite("b", b)?;
    check::finite("q", q)?;
    check::finite("r", r)?;
    check::symmetric("q", q)?;
    check::symmetric("r", r)?;
    Ok((n, m))
}

/// Is the symmetric matrix `m` positive semi-definite? Diagonal and Cholesky fast paths, then eigenvalues.
fn check_psd(arg: &'static str, m: MatRef<'_, f64>) -> Result<()> {
    let n = m.nrows();
    let diagonal = (0..n).all(|j| (0..n).all(|i| i == j || m[(i, j)] == 0.0));
    if diagonal {
        if let Some(j) = (0..n).find(|&j| m[(j, j)] < 0.0) {
            let min = (0..n).map(|i| m[(i, i)]).fold(m[(j, j)], f64::min);
            return Err(ControlError::NotPositiveSemidefinite { arg, min_eigenvalue: min });
        }
        return Ok(());
    }
    if m.llt(Side::Lower).is_ok() {
        return Ok(());
    }
    let ev =
        m.self_adjoint_eigenvalues(Side::Lower).map_err(|_| ControlError::Numerical { what: "weight eigenvalues" })?;
    let scale = ev.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
    let min = ev.first().copied().unwrap_or(0.0);
    if min < -(100.0 * f64::EPSILON * n as f64 * scale) {
        return Err(ControlError::NotPositiveSemidefinite { arg, min_eigenvalue: min });
    }
    Ok(())
}

/// Scratch of the doubling iteration, allocated once per solve.
struct Doubling {
    g: Mat<f64>,
    h: Mat<f64>,
    ak: Mat<f64>,
    w: Mat<f64>,
    rhs: Mat<f64>,
    t: Mat<f64>,
    tmp: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    buf: MemBuffer,
}

enum DoublingEnd {
    Converged { iterations: usize },
    Diverged { iterations: usize },
    MaxIterations { iterations: usize, relative_change: f64 },
}

impl Doubling {
    fn new(a: MatRef<'_, f64>, g: Mat<f64>, q: MatRef<'_, f64>) -> Self {
        let n = a.nrows();
        let req = StackReq::any_of(&[
            lu_factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default()),
            lu_solve::solve_in_place_scratch::<usize, f64>(n, 2 * n, Par::Seq),
        ]);
        Self {
            g,
            h: q.to_owned(),
            ak: a.to_owned(),
            w: Mat::zeros(n, n),
            rhs: Mat::zeros(n, 2 * n),
            t: Mat::zeros(n, n),
            tmp: Mat::zeros(n, n),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            buf: MemBuffer::new(req),
        }
    }

    fn run(&mut self, options: &DareOptions) -> DoublingEnd {
        let n = self.h.nrows();
        let mut last_change = f64::INFINITY;
        for k in 0..options.max_iterations {
            let iterations = k + 1;
            // W = I + G H, LU-factored in place.
            for j in 0..n {
                for i in 0..n {
                    self.w[(i, j)] = if i == j { 1.0 } else { 0.0 };
                }
            }
            matmul(self.w.as_mut(), Accum::Add, self.g.as_ref(), self.h.as_ref(), 1.0, Par::Seq);
            let stack = MemStack::new(&mut self.buf);
            let (_, perm) = lu_factor::lu_in_place(
                self.w.as_mut(),
                &mut self.perm,
                &mut self.perm_inv,
                Par::Seq,
                stack,
                Default::default(),
            );
            // [X1 | Y] = W^{-1} [A_k | G_k]
            self.rhs.as_mut().subcols_mut(0, n).copy_from(&self.ak);
            self.rhs.as_mut().subcols_mut(n, n).copy_from(&self.g);
            lu_solve::solve_in_place_with_conj(
                self.w.as_ref(),
                self.w.as_ref(),
                perm,
                Conj::No,
                self.rhs.as_mut(),
                Par::Seq,
                stack,
            );
            let x1 = self.rhs.as_ref().subcols(0, n);
            let y = self.rhs.as_ref().subcols(n, n);
            // H += A_k^T (H X1)
            matmul(self.t.as_mut(), Accum::Replace, self.h.as_ref(), x1, 1.0, Par::Seq);
            matmul(self.tmp.as_mut(), Accum::Replace, self.ak.transpose(), self.t.as_ref(), 1.0, Par::Seq);
            let change = self.tmp.norm_l2();
            self.h += &self.tmp;
            symmetrise(self.h.as_mut());
            // G += A_k (Y A_k^T)   (Y = W^{-1} G is symmetric)
            matmul(self.t.as_mut(), Accum::Replace, y, self.ak.transpose(), 1.0, Par::Seq);
            matmul(self.g.as_mut(), Accum::Add, self.ak.as_ref(), self.t.as_ref(), 1.0, Par::Seq);
            symmetrise(self.g.as_mut());
            // A_k <- A_k X1
            matmul(self.tmp.as_mut(), Accum::Replace, self.ak.as_ref(), x1, 1.0, Par::Seq);
            std::mem::swap(&mut self.ak, &mut self.tmp);

            let h_norm = self.h.norm_l2();
            let g_norm = self.g.norm_l2();
            let a_norm = self.ak.norm_l2();
            // Doubly-exponential growth reaches 1e150 long before overflow would hide it.
            if !(h_norm.is_finite() && g_norm.is_finite() && a_norm.is_finite())
                || h_norm > 1e150
                || g_norm > 1e150
                || a_norm > 1e150
            {
                return DoublingEnd::Diverged { iterations };
            }
            let relative = if h_norm > 0.0 { change / h_norm } else { 0.0 };
            // Quadratic convergence: once the change is tiny the next one is at round-off.
            // Also stop on stagnation at the round-off floor.
            if relative <= options.tolerance || (relative <= 1e-9 && relative >= 0.5 * last_change) {
                return DoublingEnd::Converged { iterations };
            }
            last_change = relative;
        }
        DoublingEnd::MaxIterations { iterations: options.max_iterations, relative_change: last_change }
    }
}

/// Stability certificate for `a_cl` by repeated squaring (see the module docs).
/// Returns `Ok(bound)` with `ρ(a_cl) <= bound < 1`, or `Err(lower)` with a lower
/// bound on ρ when the certificate fails.
fn stability_certificate(a_cl: MatRef<'_, f64>) -> std::result::Result<f64, f64> {
    const MAX_SQUARINGS: i32 = 48;
    let n = a_cl.nrows();
    if n == 0 {
        return Ok(0.0);
    }
    let norm0 = a_cl.norm_l2();
    if norm0 == 0.0 {
        return Ok(0.0);
    }
    // P_j = A^{2^j} / c_j with ln c_j + ln ||P_j|| = ln ||A^{2^j}||, ||P_j|| = 1.
    let mut p = a_cl.to_owned();
    p *= faer::Scale(1.0 / norm0);
    let mut log_norm = norm0.ln();
    let mut tmp = Mat::<f64>::zeros(n, n);
    let half = 0.5f64.ln();
    for j in 0..=MAX_SQUARINGS {
        if log_norm <= half {
            return Ok((log_norm / 2f64.powi(j)).exp());
        }
        if j == MAX_SQUARINGS {
            break;
        }
        matmul(tmp.as_mut(), Accum::Replace, p.as_ref(), p.as_ref(), 1.0, Par::Seq);
        let nu = tmp.norm_l2();
        if nu == 0.0 {
            return Ok(0.0);
        }
        tmp *= faer::Scale(1.0 / nu);
        std::mem::swap(&mut p, &mut tmp);
        log_norm = 2.0 * log_norm + nu.ln();
    }
    // ||A^{2^j}||_F > 1/2 for every j: the Frobenius norm is at most sqrt(n) times
    // the 2-norm, and ||A^p||_2^{1/p} -> ρ from above, so ρ >= (1/(2 sqrt n))^{1/2^j}.
    let p = 2f64.powi(MAX_SQUARINGS);
    Err(((0.5 / (n as f64).sqrt()).ln() / p).exp())
}

/// Validates, runs the doubling, computes K, the residual and the certificate.
/// Also returns the closed loop `A - B K` (faer) for the eigenvalues of [`dlqr`].
pub(crate) fn solve(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    options: &DareOptions,
) -> Result<(Dare, Mat<f64>)> {
    let (n, m) = validate(a, b, q, r)?;
    let mut qf = to_faer(q);
    symmetrise(qf.as_mut());
    let mut rf = to_faer(r);
    symmetrise(rf.as_mut());
    let af = to_faer(a);
    let bf = to_faer(b);

    let r_llt = match rf.llt(Side::Lower) {
        Ok(llt) => llt,
        Err(_) => {
            return Err(ControlError::NotPositiveDefinite {
                arg: "r",
                min_eigenvalue: min_sym_eigenvalue(rf.as_ref())?,
            });
        }
    };
    check_psd("q", qf.as_ref())?;

    // G = B R^{-1} B^T
    let rinv_bt = r_llt.solve(bf.transpose());
    let mut g = Mat::<f64>::zeros(n, n);
    matmul(g.as_mut(), Accum::Replace, bf.as_ref(), rinv_bt.as_ref(), 1.0, Par::Seq);
    symmetrise(g.as_mut());

    let mut sda = Doubling::new(af.as_ref(), g, qf.as_ref());
    let iterations = match sda.run(options) {
        DoublingEnd::Converged { iterations } => iterations,
        DoublingEnd::Diverged { iterations } => return Err(ControlError::NotStabilisable { iterations }),
        DoublingEnd::MaxIterations { iterations, relative_change } => {
            return Err(ControlError::RiccatiNotConverged { iterations, relative_change });
        }
    };
    let s = sda.h;

    // K = (R + B'SB)^{-1} B'SA
    let mut sb = Mat::<f64>::zeros(n, m);
    matmul(sb.as_mut(), Accum::Replace, s.as_ref(), bf.as_ref(), 1.0, Par::Seq);
    let mut rbsb = rf.clone();
    matmul(rbsb.as_mut(), Accum::Add, bf.transpose(), sb.as_ref(), 1.0, Par::Seq);
    symmetrise(rbsb.as_mut());
    let mut sa = Mat::<f64>::zeros(n, n);
    matmul(sa.as_mut(), Accum::Replace, s.as_ref(), af.as_ref(), 1.0, Par::Seq);
    let mut bsa = Mat::<f64>::zeros(m, n);
    matmul(bsa.as_mut(), Accum::Replace, bf.transpose(), sa.as_ref(), 1.0, Par::Seq);
    let k = match rbsb.llt(Side::Lower) {
        Ok(llt) => llt.solve(bsa.as_ref()),
        Err(_) => return Err(ControlError::Numerical { what: "R + B'SB not positive definite" }),
    };

    // Residual terms.
    let mut asa = Mat::<f64>::zeros(n, n);
    matmul(asa.as_mut(), Accum::Replace, af.transpose(), sa.as_ref(), 1.0, Par::Seq);
    let mut t = Mat::<f64>::zeros(n, n);
    matmul(t.as_mut(), Accum::Replace, bsa.transpose(), k.as_ref(), 1.0, Par::Seq);
    let res = &asa - &s - &t + &qf;
    let denom = asa.norm_l2() + s.norm_l2() + t.norm_l2() + qf.norm_l2();
    let residual = if denom > 0.0 { res.norm_l2() / denom } else { 0.0 };

    // Closed loop and its certificate.
    let mut a_cl = af.clone();
    matmul(a_cl.as_mut(), Accum::Add, bf.as_ref(), k.as_ref(), -1.0, Par::Seq);
    let spectral_radius_bound = match stability_certificate(a_cl.as_ref()) {
        Ok(bound) => bound,
        Err(lower) => return Err(ControlError::NotStabilising { spectral_radius_lower: lower }),
    };
    if residual.is_nan() || residual > options.max_residual {
        return Err(ControlError::ResidualTooLarge { residual, tolerance: options.max_residual });
    }
    let dare = Dare {
        s: to_nalgebra(s.as_ref()),
        k: to_nalgebra(k.as_ref()),
        residual,
        iterations,
        spectral_radius_bound,
        method: DareMethod::Doubling,
    };
    Ok((dare, a_cl))
}
