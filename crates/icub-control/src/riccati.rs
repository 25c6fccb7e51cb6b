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
//! arithmetic (`G_k, H_k >= 0`). One step is one Gauss-Jordan elimination
//! with partial pivoting of `[W_k | A_k | G_k]` (n × 3n, written here: rank-one
//! updates by column blocks, AVX2 + FMA when the CPU has them) and six
//! n × n products (faer); about 17 n^3 flops. The iteration stops when the
//! relative change of `H` is below [`DareOptions::tolerance`], or when the
//! quadratic error model `e_{k+1} ≈ c e_k^2` (with `c` estimated from the last
//! two changes) puts the next change a thousand times below it.
//! On the report's 18-state integral plant at 1 ms (closed-loop poles within
//! 3e-4 of the unit circle) that takes 16 steps.
//!
//! # Failure detection (never an endless loop)
//!
//! - `R` must be symmetric positive definite, `Q` symmetric positive
//!   semi-definite (checked first, [`ControlError::NotPositiveDefinite`],
//!   [`ControlError::NotPositiveSemidefinite`], [`ControlError::NotSymmetric`]).
//! - A mode outside the unit circle that `B` cannot reach makes `H_k` grow
//!   doubly exponentially: detected within a few steps as
//!   [`ControlError::NotStabilisable`]. (When round-off leaks a trace of `B`
//!   into such a mode, the iteration may instead settle on a huge `S` whose
//!   closed loop is unstable: the certificate below rejects it.)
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

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};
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
    check::shape("b", b, n, b.ncols())?;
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
///
/// `A_k` is kept transposed (`at = A_k^T`). The solve `W^{-1} [A_k | G_k]`
/// runs as Gauss-Jordan elimination with partial pivoting on the row-major
/// augmented matrix `[W | A_k | G_k]` (n × 3n, row stride `stride`), which
/// faer sees as the column-major `[W^T; A_k^T; G_k]` (3n × n): `W^T = I + H G`
/// and `A_k^T` are written there directly, and after the elimination the
/// same memory holds `X1^T = (W^{-1} A_k)^T` and `Y = W^{-1} G_k` (symmetric).
struct Doubling {
    n: usize,
    stride: usize,
    g: Mat<f64>,
    h: Mat<f64>,
    at: Mat<f64>,
    /// Backing store of the augmented matrix; it starts at `aug_offset` (64-byte aligned).
    aug_buf: Vec<f64>,
    aug_offset: usize,
    pivot_row: Vec<f64>,
    mult: Vec<(usize, f64)>,
    t: Mat<f64>,
    tmp: Mat<f64>,
}

enum DoublingEnd {
    Converged { iterations: usize },
    Diverged { iterations: usize },
    MaxIterations { iterations: usize, relative_change: f64 },
}

/// Column `j` of a column-major faer matrix as a slice.
fn col(m: MatRef<'_, f64>, j: usize) -> &[f64] {
    m.col(j).try_as_col_major().expect("contiguous column").as_slice()
}

/// Frobenius norm without scaling (overflow shows as infinity, which the caller treats as divergence).
fn fro(m: MatRef<'_, f64>) -> f64 {
    let mut acc = [0.0f64; 4];
    for j in 0..m.ncols() {
        let c = col(m, j);
        let mut chunks = c.chunks_exact(4);
        for ch in &mut chunks {
            for (a, v) in acc.iter_mut().zip(ch) {
                *a += v * v;
            }
        }
        for (a, v) in acc.iter_mut().zip(chunks.remainder()) {
            *a += v * v;
        }
    }
    (acc[0] + acc[1] + acc[2] + acc[3]).sqrt()
}

/// `h += d`; returns `(||d||_F, ||h||_F)` of the update and the result.
fn add_and_norms(h: &mut Mat<f64>, d: MatRef<'_, f64>) -> (f64, f64) {
    let (mut sd, mut sh) = (0.0, 0.0);
    for j in 0..h.ncols() {
        let dc = col(d, j);
        let hc = h.as_mut().col_mut(j).try_as_col_major_mut().expect("contiguous column").as_slice_mut();
        for (hv, dv) in hc.iter_mut().zip(dc) {
            *hv += dv;
            sd += dv * dv;
            sh += *hv * *hv;
        }
    }
    (sd.sqrt(), sh.sqrt())
}

/// Gauss-Jordan elimination with partial pivoting of the row-major matrix in
/// `aug` (n rows of `stride` entries; the first n columns square, the rest of
/// the first `width` right-hand sides, zeros beyond). On return the
/// right-hand-side columns hold the solution. `false` if a pivot is zero or not
/// finite. `mult` is scratch of n entries.
///
/// Each rank-one update runs by 8- (then 4-) wide column blocks from the block
/// holding column k + 1, over all rows with a non-zero multiplier: the
/// columns below k + 1 of the pivot row are zero (eliminated earlier), so the
/// extended range changes nothing there and the loops have no remainders.
#[inline(always)]
fn gauss_jordan_body<const FMA: bool>(
    aug: &mut [f64],
    pivot_row: &mut [f64],
    mult: &mut [(usize, f64)],
    n: usize,
    width: usize,
    stride: usize,
) -> bool {
    let width = width.div_ceil(4) * 4;
    debug_assert!(width <= stride && pivot_row.len() >= width && mult.len() >= n);
    for k in 0..n {
        let mut p = k;
        let mut best = aug[k * stride + k].abs();
        for i in (k + 1)..n {
            let v = aug[i * stride + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return false;
        }
        let start = (k + 1) & !3;
        if p != k {
            let (upper, lower) = aug.split_at_mut(p * stride);
            upper[k * stride + k..k * stride + width].swap_with_slice(&mut lower[k..width]);
        }
        let inv = 1.0 / aug[k * stride + k];
        {
            let row = &mut aug[k * stride..k * stride + width];
            for v in &mut row[k + 1..] {
                *v *= inv;
            }
            row[k] = 1.0;
            pivot_row[start..width].copy_from_slice(&row[start..width]);
            pivot_row[k] = 0.0;
        }
        // Negated multipliers of the other rows (column k), which becomes e_k.
        let mut count = 0;
        for i in 0..n {
            let f = aug[i * stride + k];
            if i != k && f != 0.0 {
                aug[i * stride + k] = 0.0;
                mult[count] = (i * stride, -f);
                count += 1;
            }
        }
        let mult = &mult[..count];
        let mut jb = start;
        while jb < width {
            if jb + 8 <= width {
                let pv: [f64; 8] = pivot_row[jb..jb + 8].try_into().expect("8 entries");
                for &(off, f) in mult {
                    let r: &mut [f64; 8] = (&mut aug[off + jb..off + jb + 8]).try_into().expect("8 entries");
                    for (x, y) in r.iter_mut().zip(pv) {
                        *x = if FMA { f.mul_add(y, *x) } else { *x + f * y };
                    }
                }
                jb += 8;
            } else {
                let pv: [f64; 4] = pivot_row[jb..jb + 4].try_into().expect("4 entries");
                for &(off, f) in mult {
                    let r: &mut [f64; 4] = (&mut aug[off + jb..off + jb + 4]).try_into().expect("4 entries");
                    for (x, y) in r.iter_mut().zip(pv) {
                        *x = if FMA { f.mul_add(y, *x) } else { *x + f * y };
                    }
                }
                jb += 4;
            }
        }
    }
    true
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn gauss_jordan_avx2(
    aug: &mut [f64],
    pivot_row: &mut [f64],
    mult: &mut [(usize, f64)],
    n: usize,
    width: usize,
    stride: usize,
) -> bool {
    gauss_jordan_body::<true>(aug, pivot_row, mult, n, width, stride)
}

/// [`gauss_jordan_body`] with AVX2 + FMA when the CPU has them.
fn gauss_jordan(
    aug: &mut [f64],
    pivot_row: &mut [f64],
    mult: &mut [(usize, f64)],
    n: usize,
    width: usize,
    stride: usize,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    if crate::check::avx2_fma() {
        // SAFETY: the CPU supports the features the function is compiled for.
        return unsafe { gauss_jordan_avx2(aug, pivot_row, mult, n, width, stride) };
    }
    gauss_jordan_body::<false>(aug, pivot_row, mult, n, width, stride)
}

impl Doubling {
    fn new(a: MatRef<'_, f64>, g: Mat<f64>, q: MatRef<'_, f64>) -> Self {
        let n = a.nrows();
        let stride = (3 * n).div_ceil(8) * 8;
        let mut d = Self {
            n,
            stride,
            g,
            h: q.to_owned(),
            at: a.transpose().to_owned(),
            aug_buf: vec![0.0; n * stride + 8],
            aug_offset: 0,
            pivot_row: vec![0.0; stride],
            mult: vec![(0, 0.0); n],
            t: Mat::zeros(n, n),
            tmp: Mat::zeros(n, n),
        };
        // Rows of `stride` (a multiple of 8) entries from a 64-byte boundary: the 4-wide
        // updates of the elimination then never straddle a cache line.
        d.aug_offset = d.aug_buf.as_ptr().align_offset(64).min(8);
        d
    }

    fn run(&mut self, options: &DareOptions) -> DoublingEnd {
        let n = self.n;
        let stride = self.stride;
        if n == 0 {
            return DoublingEnd::Converged { iterations: 0 };
        }
        // Column-major n × n views over `aug` need (n - 1) * stride + n entries from their offset.
        let len = (n - 1) * stride + n;
        let mut last_change = f64::INFINITY;
        let aug = &mut self.aug_buf[self.aug_offset..self.aug_offset + n * stride];
        for k in 0..options.max_iterations {
            let iterations = k + 1;
            {
                let mut wt = MatMut::from_column_major_slice_with_stride_mut(&mut aug[..len], n, n, stride);
                wt.fill(0.0);
                for i in 0..n {
                    wt[(i, i)] = 1.0;
                }
                matmul(wt, Accum::Add, self.h.as_ref(), self.g.as_ref(), 1.0, Par::Seq);
                MatMut::from_column_major_slice_with_stride_mut(&mut aug[n..n + len], n, n, stride).copy_from(&self.at);
                MatMut::from_column_major_slice_with_stride_mut(&mut aug[2 * n..2 * n + len], n, n, stride)
                    .copy_from(&self.g);
            }
            if !gauss_jordan(aug, &mut self.pivot_row, &mut self.mult, n, 3 * n, stride) {
                return DoublingEnd::Diverged { iterations };
            }
            let x1t = MatRef::from_column_major_slice_with_stride(&aug[n..n + len], n, n, stride);
            let y = MatRef::from_column_major_slice_with_stride(&aug[2 * n..2 * n + len], n, n, stride);
            // H += A_k^T H X1 = at (H X1) = at (X1^T H)^T   (H symmetric)
            matmul(self.t.as_mut(), Accum::Replace, x1t, self.h.as_ref(), 1.0, Par::Seq);
            matmul(self.tmp.as_mut(), Accum::Replace, self.at.as_ref(), self.t.transpose(), 1.0, Par::Seq);
            let (change, h_norm) = add_and_norms(&mut self.h, self.tmp.as_ref());
            // Doubly-exponential growth reaches 1e150 long before overflow would hide it.
            if !h_norm.is_finite() || h_norm > 1e150 {
                return DoublingEnd::Diverged { iterations };
            }
            let relative = if h_norm > 0.0 { change / h_norm } else { 0.0 };
            // Converged when the change is below the tolerance, or when the quadratic model
            // e_{k+1} ≈ c e_k^2 (c estimated from the last two changes) puts the next change
            // far below it, or on stagnation at the round-off floor.
            let predicted =
                if last_change < 1e-2 { relative * relative * (relative / (last_change * last_change)) } else { 1.0 };
            if relative <= options.tolerance
                || (relative <= 1e-6 && predicted <= 1e-3 * options.tolerance)
                || (relative <= 1e-9 && relative >= 0.5 * last_change)
            {
                return DoublingEnd::Converged { iterations };
            }
            last_change = relative;
            // G += A_k Y A_k^T = at^T (Y at)
            matmul(self.t.as_mut(), Accum::Replace, y, self.at.as_ref(), 1.0, Par::Seq);
            matmul(self.g.as_mut(), Accum::Add, self.at.transpose(), self.t.as_ref(), 1.0, Par::Seq);
            // A_{k+1}^T = (A_k X1)^T = X1^T A_k^T
            matmul(self.tmp.as_mut(), Accum::Replace, x1t, self.at.as_ref(), 1.0, Par::Seq);
            std::mem::swap(&mut self.at, &mut self.tmp);
            // An overflow in G or A_k shows up in the next W (a non-finite pivot) or H.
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
    let norm0 = fro(a_cl);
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
        let nu = fro(tmp.as_ref());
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
    let mut s = sda.h;
    symmetrise(s.as_mut());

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
