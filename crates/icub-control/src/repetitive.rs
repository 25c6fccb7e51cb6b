//! Adjoint-based multivariable repetitive control (report section 8.3, eq. 248;
//! Hätönen, Owens and Feng, "Basis functions and parameter optimisation in
//! high-order iterative learning control", and the adjoint algorithm of
//! Owens' norm-optimal ILC family).
//!
//! For a plant with `m` inputs, `p` outputs and impulse response (Markov
//! parameters) `G_j` (`p × m`, `j ≥ 1`; the plant is strictly proper), and a
//! reference of period `N` samples, the control law of eq. 248 is
//!
//! $$ u(k) = u(k-N) + \beta\,(G^{*} e)(k-N),\qquad
//!    (G^{*} e)(t) = \sum_{j=1}^{L} G_j^{\mathsf T} e(t+j) $$
//!
//! with `G*` the adjoint of the plant (its impulse response transposed and
//! run backwards in time) and `e = r − y` the tracking error. `(G*e)(k−N)` uses
//! the errors `e(k−N+1) … e(k−N+L)`, all in the past when `L < N`, so the law
//! is causal; its cost is one `m × (L p)` matrix-vector product per sample,
//! done at every sample (no per-period batch). `L` is where the impulse response
//! has decayed ([`truncation_taps`]); `L ≤ N − 1`.
//!
//! Over one period the plant is the lifted (block lower-triangular Toeplitz)
//! operator `G`. With `β G* ` as the learning operator, the error of the lifted
//! (trial-to-trial) iteration obeys `e_{p+1} = (I − β G G*) e_p`, which
//! decreases in norm every period when `0 < β < 2 / ‖G‖²` ([`lifted_norm`],
//! [`Convergence`]); components in the kernel of `G*` are left unchanged.

use nalgebra::DMatrix;

use crate::check;
use crate::error::{ControlError, Result};

/// The impulse response of `x(k+1) = A x + B u`, `y = C x`: `G_j = C A^{j−1} B`, `j = 1..=taps`.
pub fn markov_parameters(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    taps: usize,
) -> Result<Vec<DMatrix<f64>>> {
    let n = check::square("a", a)?;
    check::finite("a", a)?;
    check::matrix("b", b, n, b.ncols())?;
    check::matrix("c", c, c.nrows(), n)?;
    check_samples("taps", taps, c.nrows() * b.ncols())?;
    let mut out = Vec::with_capacity(taps);
    let mut ajb = b.clone();
    for _ in 0..taps {
        out.push(c * &ajb);
        ajb = a * &ajb;
    }
    Ok(out)
}

/// Most values (samples × channels) one period-long signal may hold: 1e8
/// (800 MB). A period, a tap count or a lifted length beyond it is refused by
/// name instead of allocated (the repetitive law keeps a period of history).
pub const MAX_SIGNAL_VALUES: usize = 100_000_000;

fn check_samples(arg: &'static str, samples: usize, channels: usize) -> Result<()> {
    match samples.checked_mul(channels.max(1)) {
        Some(v) if v <= MAX_SIGNAL_VALUES => Ok(()),
        _ => Err(ControlError::InvalidArgument {
            arg,
            reason: format!("{samples} samples of {channels} channels exceed the bound of {MAX_SIGNAL_VALUES} values"),
        }),
    }
}

/// The number of leading Markov parameters that carry all but `tail_fraction`
/// of the impulse response's energy `Σ ‖G_j‖_F²` (at least 1).
pub fn truncation_taps(markov: &[DMatrix<f64>], tail_fraction: f64) -> usize {
    let energy: Vec<f64> = markov.iter().map(|g| g.norm_squared()).collect();
    let total: f64 = energy.iter().sum();
    let mut tail = total;
    for (j, e) in energy.iter().enumerate() {
        tail -= e;
        if tail <= tail_fraction * total {
            return j + 1;
        }
    }
    markov.len().max(1)
}

/// The Markov parameters flattened for the lifted products, as dot products
/// over contiguous windows of stacked signals.
struct FlatMarkov {
    m: usize,
    p: usize,
    taps: usize,
    /// Row `r` of `[G_L … G_2 G_1]`: `p × (L m)` row-major (oldest input first).
    forward: Vec<f64>,
    /// Row `c` of `[G_1ᵀ G_2ᵀ … G_Lᵀ]`: `m × (L p)` row-major (nearest error first).
    adjoint: Vec<f64>,
}

impl FlatMarkov {
    fn new(markov: &[DMatrix<f64>], p: usize, m: usize) -> FlatMarkov {
        let taps = markov.len();
        let mut forward = vec![0.0; p * taps * m];
        let mut adjoint = vec![0.0; m * taps * p];
        for (j, g) in markov.iter().enumerate() {
            for r in 0..p {
                for c in 0..m {
                    forward[r * taps * m + (taps - 1 - j) * m + c] = g[(r, c)];
                    adjoint[c * taps * p + j * p + r] = g[(r, c)];
                }
            }
        }
        FlatMarkov { m, p, taps, forward, adjoint }
    }

    /// `y(t) = Σ_{j=1}^{min(t, L)} G_j u(t−j)` over `n` samples (zero initial state).
    fn apply(&self, u: &[f64], y: &mut [f64], n: usize) {
        let (m, p, l) = (self.m, self.p, self.taps);
        for t in 0..n {
            // Inputs u(t−L) … u(t−1), cut at u(0).
            let first = t.saturating_sub(l);
            let window = &u[first * m..t * m];
            let skip = (l - (t - first)) * m;
            for r in 0..p {
                let row = &self.forward[r * l * m + skip..(r + 1) * l * m];
                y[t * p + r] = dot(row, window);
            }
        }
    }

    /// `w(t) = Σ_{j=1}^{min(L, n−1−t)} G_jᵀ e(t+j)` over `n` samples.
    fn adjoint(&self, e: &[f64], w: &mut [f64], n: usize) {
        let (m, p, l) = (self.m, self.p, self.taps);
        for t in 0..n {
            let last = (t + l).min(n - 1);
            let window = &e[(t + 1).min(n) * p..(last + 1) * p];
            let len = window.len();
            for c in 0..m {
                let row = &self.adjoint[c * l * p..c * l * p + len];
                w[t * m + c] = dot(row, window);
            }
        }
    }
}

/// `‖G‖₂` of the lifted plant over `n` samples (largest singular value of the
/// block Toeplitz matrix): Lanczos on `G* G` with full reorthogonalisation
/// from a fixed start, until the top Ritz value settles to 1e-10 relative (at
/// most 120 steps; the Ritz value increases towards the norm). The top
/// singular values of a long Toeplitz operator cluster near its peak gain,
/// which stalls a plain power iteration.
pub fn lifted_norm(markov: &[DMatrix<f64>], n: usize) -> Result<f64> {
    let (p, m) = dims(markov)?;
    if n < 2 {
        return Err(ControlError::InvalidArgument {
            arg: "n",
            reason: format!("a period of {n} samples is too short"),
        });
    }
    check_samples("n", n, m)?;
    let flat = FlatMarkov::new(&markov[..markov.len().min(n - 1)], p, m);
    let dim = n * m;
    let max_steps = 120.min(dim);
    // A deterministic start with energy at every sample and channel.
    let mut v: Vec<f64> = (0..dim).map(|i| 1.0 + 0.5 * ((i as f64) * 0.618_034).sin()).collect();
    normalise(&mut v);
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(max_steps);
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    let mut y = vec![0.0; n * p];
    let mut w = vec![0.0; dim];
    let mut top = 0.0_f64;
    for step in 0..max_steps {
        flat.apply(&v, &mut y, n);
        flat.adjoint(&y, &mut w, n);
        alpha.push(dot(&w, &v));
        basis.push(v.clone());
        // Full reorthogonalisation (twice is enough).
        for _ in 0..2 {
            for b in &basis {
                let c = dot(&w, b);
                w.iter_mut().zip(b).for_each(|(x, bi)| *x -= c * bi);
            }
        }
        let t = DMatrix::from_fn(step + 1, step + 1, |i, j| {
            if i == j {
                alpha[i]
            } else if i == j + 1 || j == i + 1 {
                beta[i.min(j)]
            } else {
                0.0
            }
        });
        let next = t.symmetric_eigenvalues().max();
        let settled = (next - top).abs() <= 1e-10 * next.abs();
        top = next;
        let b = dot(&w, &w).sqrt();
        if settled || b <= 1e-14 * top.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        beta.push(b);
        v.iter_mut().zip(&w).for_each(|(x, wi)| *x = wi / b);
    }
    Ok(top.max(0.0).sqrt())
}

fn normalise(v: &mut [f64]) {
    let n = dot(v, v).sqrt();
    if n > 0.0 {
        v.iter_mut().for_each(|x| *x /= n);
    }
}

fn dims(markov: &[DMatrix<f64>]) -> Result<(usize, usize)> {
    let first = markov.first().ok_or_else(|| ControlError::InvalidArgument {
        arg: "markov",
        reason: "the impulse response needs at least one Markov parameter".into(),
    })?;
    let (p, m) = first.shape();
    if p == 0 || m == 0 {
        return Err(ControlError::InvalidArgument { arg: "markov", reason: format!("empty {p}x{m} blocks") });
    }
    for g in markov {
        check::matrix("markov", g, p, m)?;
    }
    Ok((p, m))
}

/// The monotone-convergence check of the learning gain: `0 < β < 2 / ‖G‖²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// `‖G‖₂` of the lifted plant over one period (an upper bound when the
    /// impulse response was truncated: [`AdjointRc::truncated`]).
    pub lifted_norm: f64,
    pub beta: f64,
    /// `2 / ‖G‖²`: the supremum of the gains with monotone convergence.
    pub beta_max: f64,
}

impl Convergence {
    /// `0 < β < 2 / ‖G‖²`.
    pub fn is_monotone(&self) -> bool {
        self.beta > 0.0 && self.beta < self.beta_max
    }

    /// A sentence for the user when the gain is outside the bound, else `None`.
    pub fn warning(&self) -> Option<String> {
        (!self.is_monotone()).then(|| {
            format!(
                "repetitive control: learning gain beta = {} is outside (0, 2/||G||^2) = (0, {:.4}) \
                 (||G|| = {:.4}): the per-period error is not guaranteed to decrease",
                self.beta, self.beta_max, self.lifted_norm
            )
        })
    }
}

/// The adjoint repetitive controller of eq. 248, allocation-free per sample.
///
/// Call [`AdjointRc::correction`] at sample `k` for `u(k)`, then
/// [`AdjointRc::commit`] with the error `e(k)` measured at that sample and the
/// `u(k)` actually used. Before the first period has passed, the histories are
/// zero (`u = 0`).
#[derive(Clone, Debug)]
pub struct AdjointRc {
    m: usize,
    p: usize,
    period: usize,
    taps: usize,
    beta: f64,
    /// Row `c` of `[G_1ᵀ G_2ᵀ … G_Lᵀ]`, stacked: `m × (L p)` row-major.
    gt: Vec<f64>,
    /// Errors of the last `N` samples, each slot stored twice (`slot` and
    /// `slot + N`) so that any `L ≤ N` consecutive ones are contiguous.
    e_hist: Vec<f64>,
    /// Corrections of the last `N` samples, slot `k mod N`.
    u_hist: Vec<f64>,
    /// Samples committed so far.
    k: u64,
    convergence: Convergence,
}

impl AdjointRc {
    /// The controller for period `period` (samples) and learning gain `beta`,
    /// from the plant's Markov parameters `G_1..G_L` (`L ≤ period − 1`).
    /// Computes the lifted norm for the convergence check (does not fail on a
    /// large `beta`: see [`AdjointRc::convergence`]).
    pub fn new(markov: &[DMatrix<f64>], period: usize, beta: f64) -> Result<AdjointRc> {
        Self::truncated(markov, markov.len(), period, beta)
    }

    /// As [`AdjointRc::new`] with only the first `taps` Markov parameters in
    /// the adjoint (see [`truncation_taps`]); the rest still count in the
    /// convergence check, through `‖G‖ ≤ ‖G_{1..L}‖ + Σ_{j>L} ‖G_j‖_F`.
    pub fn truncated(markov: &[DMatrix<f64>], taps: usize, period: usize, beta: f64) -> Result<AdjointRc> {
        let (p, m) = dims(markov)?;
        if taps == 0 || taps > markov.len() {
            return Err(ControlError::InvalidArgument {
                arg: "taps",
                reason: format!("{taps} taps of {} Markov parameters", markov.len()),
            });
        }
        if period < 2 {
            return Err(ControlError::InvalidArgument {
                arg: "period",
                reason: format!("a period of {period} samples is too short (>= 2)"),
            });
        }
        check_samples("period", period, m.max(p))?;
        if taps >= period {
            return Err(ControlError::InvalidArgument {
                arg: "markov",
                reason: format!(
                    "{taps} Markov parameters in the adjoint for a period of {period} samples: at most period - 1 keep the law causal"
                ),
            });
        }
        if !beta.is_finite() {
            return Err(ControlError::NonFinite { arg: "beta", row: 0, col: 0, value: beta });
        }
        let tail: f64 = markov[taps..].iter().map(|g| g.norm()).sum();
        let markov = &markov[..taps];
        let taps = markov.len();
        let gt = FlatMarkov::new(markov, p, m).adjoint;
        let norm = lifted_norm(markov, period)? + tail;
        let beta_max = if norm > 0.0 { 2.0 / (norm * norm) } else { f64::INFINITY };
        Ok(AdjointRc {
            m,
            p,
            period,
            taps,
            beta,
            gt,
            e_hist: vec![0.0; 2 * period * p],
            u_hist: vec![0.0; period * m],
            k: 0,
            convergence: Convergence { lifted_norm: norm, beta, beta_max },
        })
    }

    pub fn inputs(&self) -> usize {
        self.m
    }

    pub fn outputs(&self) -> usize {
        self.p
    }

    pub fn period(&self) -> usize {
        self.period
    }

    /// `L`, the Markov parameters in the adjoint.
    pub fn taps(&self) -> usize {
        self.taps
    }

    pub fn convergence(&self) -> &Convergence {
        &self.convergence
    }

    /// `u(k) = u(k−N) + β Σ_j G_jᵀ e(k−N+j)` for the next sample `k` (the
    /// number of commits so far), written to `out` (`m` entries).
    ///
    /// # Panics
    /// If `out.len() != m` (a programming error of the caller).
    pub fn correction(&self, out: &mut [f64]) {
        assert_eq!(out.len(), self.m, "AdjointRc::correction: `out` has {} entries, expected {}", out.len(), self.m);
        let n = self.period as u64;
        let slot = (self.k % n) as usize;
        out.copy_from_slice(&self.u_hist[slot * self.m..(slot + 1) * self.m]);
        if self.k + (self.taps as u64) < n {
            // e(k−N+1) … e(k−N+L) are all before the first sample: zero.
            return;
        }
        // e(k−N+1) sits in slot (k+1) mod N; the window runs L samples on (mirrored, contiguous).
        let start = ((self.k + 1) % n) as usize * self.p;
        let len = self.taps * self.p;
        let window = &self.e_hist[start..start + len];
        for (c, o) in out.iter_mut().enumerate() {
            let row = &self.gt[c * len..(c + 1) * len];
            *o += self.beta * dot(row, window);
        }
    }

    /// Records sample `k`: the error `e(k) = r(k) − y(k)` (`p` entries) and the
    /// correction `u(k)` used (`m` entries).
    ///
    /// # Panics
    /// On wrong lengths (a programming error of the caller).
    pub fn commit(&mut self, e: &[f64], u: &[f64]) {
        assert_eq!(e.len(), self.p, "AdjointRc::commit: `e` has {} entries, expected {}", e.len(), self.p);
        assert_eq!(u.len(), self.m, "AdjointRc::commit: `u` has {} entries, expected {}", u.len(), self.m);
        let n = self.period;
        let slot = (self.k % n as u64) as usize;
        self.e_hist[slot * self.p..(slot + 1) * self.p].copy_from_slice(e);
        self.e_hist[(slot + n) * self.p..(slot + n + 1) * self.p].copy_from_slice(e);
        self.u_hist[slot * self.m..(slot + 1) * self.m].copy_from_slice(u);
        self.k += 1;
    }

    /// [`AdjointRc::correction`] then [`AdjointRc::commit`] with the error of
    /// the sample: for loops where `e(k)` is known before `u(k)` is applied
    /// (a strictly proper plant, as here).
    pub fn step(&mut self, e: &[f64], out: &mut [f64]) {
        self.correction(out);
        self.commit(e, out);
    }

    /// Forgets the histories (back to `u = 0`).
    pub fn reset(&mut self) {
        self.e_hist.fill(0.0);
        self.u_hist.fill(0.0);
        self.k = 0;
    }
}

/// `Σ a_i b_i` over the shorter of the two slices: the kernel of every product
/// here. On x86-64 CPUs with AVX2 and FMA (detected at run time) it runs a
/// build of the same loop with those instructions, about 3x faster for the
/// adjoint's ~1000-long rows; results then differ from the portable build in
/// the last bits (fused multiply-add rounds once).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if crate::check::avx2_fma() {
            // SAFETY: the CPU supports the features `dot_avx2_fma` is compiled for (checked just above).
            return unsafe { dot_avx2_fma(a, b) };
        }
    }
    dot_lanes::<false>(a, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dot_avx2_fma(a: &[f64], b: &[f64]) -> f64 {
    dot_lanes::<true>(a, b)
}

/// Sixteen independent accumulators, enough to keep the multiply-add units
/// busy (four AVX2 registers, or eight SSE2 ones); `FMA` selects `mul_add`,
/// which is only fast where the instruction exists.
#[inline(always)]
fn dot_lanes<const FMA: bool>(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 16];
    let (ca, ra) = a.as_chunks::<16>();
    let (cb, rb) = b.as_chunks::<16>();
    for (x, y) in ca.iter().zip(cb) {
        for i in 0..16 {
            acc[i] = if FMA { x[i].mul_add(y[i], acc[i]) } else { acc[i] + x[i] * y[i] };
        }
    }
    let mut s = 0.0;
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    for pair in acc.as_chunks::<2>().0 {
        s += pair[0] + pair[1];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first_order(a: f64, taps: usize) -> Vec<DMatrix<f64>> {
        // y(k+1) = a y(k) + u(k): G_j = a^{j-1}.
        (0..taps).map(|j| DMatrix::from_element(1, 1, a.powi(j as i32))).collect()
    }

    #[test]
    fn lifted_norm_of_a_first_order_lag_approaches_its_peak_gain() {
        // ‖G‖ → sup |1/(z − a)| = 1/(1 − a) on the unit circle as N grows.
        let g = first_order(0.5, 60);
        let n = lifted_norm(&g, 400).unwrap();
        assert!(n < 2.0 && n > 1.99, "{n}");
        // A single delay: every singular value is 1.
        let n = lifted_norm(&first_order(0.0, 1), 50).unwrap();
        assert!((n - 1.0).abs() < 1e-9, "{n}");
    }

    #[test]
    fn the_window_is_the_adjoint_of_the_previous_period() {
        // Compare one correction with the explicit sum of eq. 248.
        let g = first_order(0.7, 5);
        let mut rc = AdjointRc::new(&g, 8, 0.3).unwrap();
        let errs: Vec<f64> = (0..20).map(|k| ((k * 7 % 11) as f64) - 5.0).collect();
        let mut used = Vec::new();
        for &e in &errs {
            let mut u = [0.0];
            rc.step(&[e], &mut u);
            used.push(u[0]);
        }
        for k in 0..20usize {
            let prev = if k >= 8 { used[k - 8] } else { 0.0 };
            let mut adj = 0.0;
            for j in 1..=5 {
                let t = k as i64 - 8 + j as i64;
                if t >= 0 {
                    adj += 0.7_f64.powi(j - 1) * errs[t as usize];
                }
            }
            assert!((used[k] - (prev + 0.3 * adj)).abs() < 1e-12, "k = {k}");
        }
    }

    #[test]
    fn bad_arguments_are_named() {
        let g = first_order(0.5, 10);
        let e = AdjointRc::new(&g, 10, 1.0).unwrap_err().to_string();
        assert!(e.contains("markov") && e.contains("period"), "{e}");
        let e = AdjointRc::new(&[], 10, 1.0).unwrap_err().to_string();
        assert!(e.contains("markov"), "{e}");
        let e = AdjointRc::new(&g, 100, f64::NAN).unwrap_err().to_string();
        assert!(e.contains("beta"), "{e}");
        let mut bad = g.clone();
        bad[3] = DMatrix::zeros(2, 1);
        let e = AdjointRc::new(&bad, 100, 1.0).unwrap_err().to_string();
        assert!(e.contains("markov") && e.contains("2x1"), "{e}");
    }

    #[test]
    fn dot_kernels_agree() {
        let a: Vec<f64> = (0..1059).map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0).collect();
        let b: Vec<f64> = (0..1059).map(|i| ((i * 53 % 97) as f64 - 48.0) / 3.0).collect();
        let exact: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
        for len in [0, 1, 15, 16, 17, 1000, 1059] {
            let e: f64 = a[..len].iter().zip(&b[..len]).map(|(x, y)| x * y).sum();
            assert!((dot(&a[..len], &b[..len]) - e).abs() <= 1e-12 * (1.0 + e.abs()), "len {len}");
            assert!((dot_lanes::<false>(&a[..len], &b[..len]) - e).abs() <= 1e-12 * (1.0 + e.abs()));
        }
        assert!((dot(&a, &b) - exact).abs() < 1e-9);
    }

    #[test]
    fn truncation_keeps_the_energy() {
        let g = first_order(0.9, 400);
        let l = truncation_taps(&g, 1e-6);
        // Tail energy 0.81^L: 1e-6 at L ≈ 65.6.
        assert!((65..=67).contains(&l), "{l}");
    }
}
