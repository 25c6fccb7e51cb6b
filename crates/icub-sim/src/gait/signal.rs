//! Signal tools for the gait references: uniform cubic splines (not-a-knot and
//! periodic), Butterworth low-pass filters run forward and backward over a
//! periodic signal, and the discrete Fourier transform.
//!
//! $$ X_k = \sum_{n=0}^{N-1} x_n\, e^{-2\pi i k n / N},\qquad
//!    |H(e^{i\omega})|^2 \approx \frac{1}{1 + (f / f_c)^{2n}} $$
//!
//! The filter is the digital Butterworth of order `n` by the bilinear
//! transform with a prewarped cutoff, so `|H| = 1/√2` exactly at `f_c`
//! (Oppenheim and Schafer, *Discrete-Time Signal Processing*, 3rd ed., 2010,
//! section 7.1). Run forward and then backward, its phase cancels and the
//! gain is `|H|²`: -6 dB at `f_c`, the "zero-lag" Butterworth of gait analysis
//! (Winter 2009, section 3.4). [`Butterworth::filtfilt_periodic`] does this
//! on the infinitely repeated signal, starting each pass from its exact
//! periodic steady state, so there are no start-up transients and each
//! harmonic `k` of the period is scaled by exactly `|H(e^{2πik/N})|²`.

use std::f64::consts::PI;

use nalgebra::Complex;

/// Why a signal operation cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SignalError {
    #[error("{what} needs at least {needed} samples, got {got}")]
    TooShort { what: &'static str, needed: usize, got: usize },
    #[error("`{field}` = {value} is invalid ({expected})")]
    InvalidParameter { field: &'static str, value: f64, expected: &'static str },
    #[error("{what} has a non-finite sample at index {index}")]
    NonFinite { what: &'static str, index: usize },
}

/// `Result` with [`SignalError`].
pub type Result<T, E = SignalError> = std::result::Result<T, E>;

fn check_samples(what: &'static str, y: &[f64], needed: usize) -> Result<()> {
    if y.len() < needed {
        return Err(SignalError::TooShort { what, needed, got: y.len() });
    }
    match y.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SignalError::NonFinite { what, index }),
        None => Ok(()),
    }
}

fn check_step(h_s: f64) -> Result<()> {
    if h_s.is_finite() && h_s > 0.0 {
        Ok(())
    } else {
        Err(SignalError::InvalidParameter { field: "h_s", value: h_s, expected: "finite and > 0" })
    }
}

/// Value and derivatives of a cubic on `[y_i, y_{i+1}]` with second
/// derivatives `m_i, m_{i+1}` at its ends, at `u = (t − t_i)/h ∈ [0, 1]`.
#[inline]
fn cubic_segment(h: f64, y0: f64, y1: f64, m0: f64, m1: f64, u: f64) -> [f64; 3] {
    let v = 1.0 - u;
    let value = v * y0 + u * y1 + h * h / 6.0 * ((v * v * v - v) * m0 + (u * u * u - u) * m1);
    let d1 = (y1 - y0) / h + h / 6.0 * ((1.0 - 3.0 * v * v) * m0 + (3.0 * u * u - 1.0) * m1);
    let d2 = v * m0 + u * m1;
    [value, d1, d2]
}

/// Solves a tridiagonal system in place (Thomas algorithm): `sub[i] x[i−1] +
/// diag[i] x[i] + sup[i] x[i+1] = rhs[i]`; `rhs` becomes `x`. The systems here
/// are strictly diagonally dominant, so no pivoting is needed.
pub(crate) fn thomas(sub: &[f64], diag: &[f64], sup: &[f64], rhs: &mut [f64]) {
    let n = rhs.len();
    if n == 0 {
        return;
    }
    let mut c = vec![0.0; n];
    let mut beta = diag[0];
    rhs[0] /= beta;
    for i in 1..n {
        c[i] = sup[i - 1] / beta;
        beta = diag[i] - sub[i] * c[i];
        rhs[i] = (rhs[i] - sub[i] * rhs[i - 1]) / beta;
    }
    for i in (0..n - 1).rev() {
        let next = rhs[i + 1];
        rhs[i] -= c[i + 1] * next;
    }
}

/// Interpolating cubic spline on a uniform grid `t_i = t0 + i h` with
/// not-a-knot ends (the third derivative is continuous at the second and the
/// last-but-one knot), so its end derivatives are those of the cubic through
/// the four end samples. C2.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    t0_s: f64,
    h_s: f64,
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl CubicSpline {
    /// The not-a-knot spline through `y` (at least 4 finite samples) at `t0_s + i h_s`.
    ///
    /// With `M_i = s''(t_i)`: `M_{i−1} + 4 M_i + M_{i+1} = 6 (y_{i−1} − 2 y_i + y_{i+1}) / h²`
    /// for the interior knots, and `M_0 = 2 M_1 − M_2`, `M_{n−1} = 2 M_{n−2} − M_{n−3}`.
    pub fn not_a_knot(t0_s: f64, h_s: f64, y: &[f64]) -> Result<CubicSpline> {
        check_samples("a not-a-knot cubic spline", y, 4)?;
        check_step(h_s)?;
        if !t0_s.is_finite() {
            return Err(SignalError::InvalidParameter { field: "t0_s", value: t0_s, expected: "finite" });
        }
        let n = y.len();
        let r = |i: usize| 6.0 * (y[i - 1] - 2.0 * y[i] + y[i + 1]) / (h_s * h_s);
        let mut m = vec![0.0; n];
        // Substituting the end conditions into rows 1 and n−2 decouples them: 6 M_1 = r_1.
        m[1] = r(1) / 6.0;
        m[n - 2] = r(n - 2) / 6.0;
        if n > 5 {
            // Rows 2..=n−3 in the unknowns M_2..=M_{n−3}.
            let k = n - 4;
            let mut rhs: Vec<f64> = (2..n - 2).map(r).collect();
            rhs[0] -= m[1];
            rhs[k - 1] -= m[n - 2];
            thomas(&vec![1.0; k], &vec![4.0; k], &vec![1.0; k], &mut rhs);
            m[2..n - 2].copy_from_slice(&rhs);
        } else if n == 5 {
            m[2] = (r(2) - m[1] - m[3]) / 4.0;
        }
        m[0] = 2.0 * m[1] - m[2];
        m[n - 1] = 2.0 * m[n - 2] - m[n - 3];
        Ok(CubicSpline { t0_s, h_s, y: y.to_vec(), m })
    }

    /// Value, first and second derivative at `t_s`. Outside the knots the end
    /// cubics are continued.
    pub fn eval(&self, t_s: f64) -> [f64; 3] {
        let n = self.y.len();
        let x = (t_s - self.t0_s) / self.h_s;
        let i = if x.is_nan() { 0 } else { (x.floor().max(0.0) as usize).min(n - 2) };
        let u = x - i as f64;
        cubic_segment(self.h_s, self.y[i], self.y[i + 1], self.m[i], self.m[i + 1], u)
    }

    /// Number of knots.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// Always false (a spline has at least 4 knots).
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }
}

/// Periodic interpolating cubic spline on a uniform grid: the samples
/// `y_0..y_{N−1}` at `t_i = i h`, period `N h`, `y_N = y_0`. C2 everywhere,
/// including across the period boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodicSpline {
    h_s: f64,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl PeriodicSpline {
    /// The periodic spline through `y` (at least 3 finite samples) with knot spacing `h_s`.
    ///
    /// `M_{i−1} + 4 M_i + M_{i+1} = 6 (y_{i−1} − 2 y_i + y_{i+1}) / h²`, indices
    /// modulo `N`: a cyclic tridiagonal system, solved by Sherman-Morrison.
    pub fn new(h_s: f64, y: &[f64]) -> Result<PeriodicSpline> {
        check_samples("a periodic cubic spline", y, 3)?;
        check_step(h_s)?;
        let n = y.len();
        let mut rhs: Vec<f64> =
            (0..n).map(|i| 6.0 * (y[(i + n - 1) % n] - 2.0 * y[i] + y[(i + 1) % n]) / (h_s * h_s)).collect();
        // Cyclic system A x = r with corners A[0][n−1] = A[n−1][0] = 1:
        // A = T + u vᵀ, u = (γ, 0.., 1), v = (1, 0.., 1/γ), γ = −4.
        let gamma = -4.0;
        let mut diag = vec![4.0; n];
        diag[0] -= gamma;
        diag[n - 1] -= 1.0 / gamma;
        let ones = vec![1.0; n];
        thomas(&ones, &diag, &ones, &mut rhs);
        let mut z = vec![0.0; n];
        z[0] = gamma;
        z[n - 1] = 1.0;
        thomas(&ones, &diag, &ones, &mut z);
        let fact = (rhs[0] + rhs[n - 1] / gamma) / (1.0 + z[0] + z[n - 1] / gamma);
        let m = rhs.iter().zip(&z).map(|(x, zi)| x - fact * zi).collect();
        Ok(PeriodicSpline { h_s, y: y.to_vec(), m })
    }

    /// The period `N h` (s).
    pub fn period_s(&self) -> f64 {
        self.y.len() as f64 * self.h_s
    }

    /// Knot spacing `h` (s).
    pub fn h_s(&self) -> f64 {
        self.h_s
    }

    /// The samples through which the spline passes.
    pub fn samples(&self) -> &[f64] {
        &self.y
    }

    /// Value, first and second derivative at `t_s` (any real time; periodic).
    #[inline]
    pub fn eval(&self, t_s: f64) -> [f64; 3] {
        let n = self.y.len();
        let x = (t_s / self.h_s).rem_euclid(n as f64);
        // `rem_euclid` may round up to `n` for tiny negative inputs.
        let i = if x.is_nan() { 0 } else { (x as usize).min(n - 1) };
        let u = (x - i as f64).min(1.0);
        let j = if i + 1 == n { 0 } else { i + 1 };
        cubic_segment(self.h_s, self.y[i], self.y[j], self.m[i], self.m[j], u)
    }
}

/// One second-order section `(b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`
/// (a first-order one has `b2 = a2 = 0`), run in transposed direct form II.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    pub b: [f64; 3],
    pub a: [f64; 2],
}

impl Biquad {
    #[inline]
    fn step(&self, s: &mut [f64; 2], x: f64) -> f64 {
        let y = self.b[0] * x + s[0];
        s[0] = self.b[1] * x - self.a[0] * y + s[1];
        s[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Largest pole magnitude: the roots of `z² + a1 z + a2`.
    fn pole_radius(&self) -> f64 {
        let [a1, a2] = self.a;
        let disc = a1 * a1 - 4.0 * a2;
        if disc < 0.0 { a2.sqrt() } else { 0.5 * (a1.abs() + disc.sqrt()) }
    }

    /// A pass started in the steady state of a constant input `x[0]` (unit DC
    /// gain: `s = x0 (1 − b0, b2 − a2)`).
    fn run_from_steady_state(&self, x: &[f64]) -> Vec<f64> {
        let c = x.first().copied().unwrap_or(0.0);
        let mut s = [c * (1.0 - self.b[0]), c * (self.b[2] - self.a[1])];
        x.iter().map(|&v| self.step(&mut s, v)).collect()
    }

    fn response(&self, z_inv: Complex<f64>) -> Complex<f64> {
        let num = self.b[0] + z_inv * (self.b[1] + z_inv * self.b[2]);
        let den = 1.0 + z_inv * (self.a[0] + z_inv * self.a[1]);
        num / den
    }

    /// The section's periodic steady-state response to `x` repeated forever.
    ///
    /// The state after one period is affine in the initial state,
    /// `s_N = Φ s_0 + f` with `Φ = A^N` (`A` the zero-input state map) and `f`
    /// the state reached from rest; the periodic state solves `(I − Φ) s_0 = f`.
    fn periodic(&self, x: &[f64]) -> Vec<f64> {
        let mut f = [0.0; 2];
        for &v in x {
            self.step(&mut f, v);
        }
        // A = [[−a1, 1], [−a2, 0]]; Φ = A^N by repeated squaring.
        let mul = |p: [[f64; 2]; 2], q: [[f64; 2]; 2]| {
            [
                [p[0][0] * q[0][0] + p[0][1] * q[1][0], p[0][0] * q[0][1] + p[0][1] * q[1][1]],
                [p[1][0] * q[0][0] + p[1][1] * q[1][0], p[1][0] * q[0][1] + p[1][1] * q[1][1]],
            ]
        };
        let mut base = [[-self.a[0], 1.0], [-self.a[1], 0.0]];
        let mut phi = [[1.0, 0.0], [0.0, 1.0]];
        let mut e = x.len();
        while e > 0 {
            if e & 1 == 1 {
                phi = mul(phi, base);
            }
            base = mul(base, base);
            e >>= 1;
        }
        let (p, q, r, t) = (1.0 - phi[0][0], -phi[0][1], -phi[1][0], 1.0 - phi[1][1]);
        let det = p * t - q * r;
        let mut s = [(t * f[0] - q * f[1]) / det, (p * f[1] - r * f[0]) / det];
        x.iter().map(|&v| self.step(&mut s, v)).collect()
    }
}

/// A digital Butterworth low-pass filter as a cascade of second-order sections.
#[derive(Clone, Debug, PartialEq)]
pub struct Butterworth {
    order: usize,
    cutoff_hz: f64,
    sample_rate_hz: f64,
    sections: Vec<Biquad>,
}

impl Butterworth {
    /// Order-`order` low-pass (1..=16) with -3 dB at `cutoff_hz` (0 < f_c < f_s/2).
    ///
    /// Analog prototype pole pairs `s² + 2 sin((2k+1)π/(2n)) Ω_c s + Ω_c²`
    /// (and `s + Ω_c` for odd `n`), prewarped `Ω_c = 2 f_s tan(π f_c / f_s)`,
    /// mapped by `s = 2 f_s (1 − z⁻¹)/(1 + z⁻¹)`. Unit DC gain.
    pub fn lowpass(order: usize, cutoff_hz: f64, sample_rate_hz: f64) -> Result<Butterworth> {
        if !(1..=16).contains(&order) {
            return Err(SignalError::InvalidParameter { field: "order", value: order as f64, expected: "1..=16" });
        }
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(SignalError::InvalidParameter {
                field: "sample_rate_hz",
                value: sample_rate_hz,
                expected: "finite and > 0",
            });
        }
        if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz) {
            return Err(SignalError::InvalidParameter {
                field: "cutoff_hz",
                value: cutoff_hz,
                expected: "0 < cutoff < sample_rate / 2",
            });
        }
        let k = 2.0 * sample_rate_hz;
        let wc = k * (PI * cutoff_hz / sample_rate_hz).tan();
        let mut sections = Vec::with_capacity(order.div_ceil(2));
        for i in 0..order / 2 {
            let zeta = ((2 * i + 1) as f64 * PI / (2 * order) as f64).sin();
            let a0 = k * k + 2.0 * zeta * wc * k + wc * wc;
            let b0 = wc * wc / a0;
            sections.push(Biquad {
                b: [b0, 2.0 * b0, b0],
                a: [2.0 * (wc * wc - k * k) / a0, (k * k - 2.0 * zeta * wc * k + wc * wc) / a0],
            });
        }
        if order % 2 == 1 {
            let a0 = k + wc;
            sections.push(Biquad { b: [wc / a0, wc / a0, 0.0], a: [(wc - k) / a0, 0.0] });
        }
        Ok(Butterworth { order, cutoff_hz, sample_rate_hz, sections })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    /// Design cutoff (Hz): `|H| = 1/√2` there (one pass).
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    pub fn sections(&self) -> &[Biquad] {
        &self.sections
    }

    /// Gain `|H(e^{iω})|` of one pass at `f_hz` (`ω = 2π f / f_s`).
    pub fn gain(&self, f_hz: f64) -> f64 {
        let (s, c) = (-2.0 * PI * f_hz / self.sample_rate_hz).sin_cos();
        let z_inv = Complex::new(c, s);
        self.sections.iter().map(|b| b.response(z_inv)).product::<Complex<f64>>().norm()
    }

    /// One causal pass from rest.
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for sec in &self.sections {
            let mut s = [0.0; 2];
            for v in y.iter_mut() {
                *v = sec.step(&mut s, *v);
            }
        }
        y
    }

    /// One causal pass in periodic steady state: the output over one period
    /// when `x` (one period) repeats forever.
    pub fn filter_periodic(&self, x: &[f64]) -> Vec<f64> {
        self.sections.iter().fold(x.to_vec(), |y, sec| sec.periodic(&y))
    }

    /// Zero-phase filtering of a finite record: a forward then a backward pass,
    /// the record extended at both ends by its odd reflection (`2 x_0 − x_k`,
    /// which keeps the value and slope at the ends) over enough samples for the
    /// slowest pole to decay by 10⁶ (at most the record's length), and each pass
    /// started in the steady state of its first input value. The same idea as
    /// `scipy.signal.filtfilt` with odd padding, with a longer pad.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let r = self.sections.iter().map(Biquad::pole_radius).fold(0.0, f64::max);
        let settle = if r > 0.0 { (1e-6f64.ln() / r.ln()).ceil() as usize } else { 1 };
        let pad = settle.clamp(1, n - 1);
        let mut y = Vec::with_capacity(n + 2 * pad);
        y.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
        y.extend_from_slice(x);
        y.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
        let pass = |v: Vec<f64>| self.sections.iter().fold(v, |v, sec| sec.run_from_steady_state(&v));
        let mut y = pass(y);
        y.reverse();
        let mut y = pass(y);
        y.reverse();
        y[pad..pad + n].to_vec()
    }

    /// Zero-phase filtering of a periodic signal: a forward then a backward
    /// periodic pass. Harmonic `k` of the `N`-sample period is scaled by
    /// `|H(e^{2πik/N})|²` and not shifted.
    pub fn filtfilt_periodic(&self, x: &[f64]) -> Vec<f64> {
        let mut y = self.filter_periodic(x);
        y.reverse();
        let mut y = self.filter_periodic(&y);
        y.reverse();
        y
    }
}

fn smallest_factor(n: usize) -> usize {
    if n.is_multiple_of(2) {
        return 2;
    }
    let mut p = 3;
    while p * p <= n {
        if n.is_multiple_of(p) {
            return p;
        }
        p += 2;
    }
    n
}

/// Discrete Fourier transform `X_k = Σ_n x_n e^{−2πikn/N}` of any length, by
/// mixed-radix decimation in time (`O(N Σ p)` over the prime factors `p` of
/// `N`; prime lengths fall back to the direct sum).
pub fn dft(x: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let n = x.len();
    let mut out = vec![Complex::new(0.0, 0.0); n];
    if n == 0 {
        return out;
    }
    let table: Vec<Complex<f64>> = (0..n)
        .map(|j| {
            let (s, c) = (-2.0 * PI * j as f64 / n as f64).sin_cos();
            Complex::new(c, s)
        })
        .collect();
    dft_rec(x, 0, 1, n, &table, &mut out);
    out
}

/// DFT of the `n` samples `x[offset + j stride]` into `out` (length `n`);
/// `table[j] = e^{−2πij/N}` for the top-level length `N`.
fn dft_rec(
    x: &[Complex<f64>],
    offset: usize,
    stride: usize,
    n: usize,
    table: &[Complex<f64>],
    out: &mut [Complex<f64>],
) {
    let big_n = table.len();
    let w = |e: usize| table[(e % n) * (big_n / n)];
    if n == 1 {
        out[0] = x[offset];
        return;
    }
    let p = smallest_factor(n);
    if p == n {
        for (k, o) in out.iter_mut().enumerate() {
            *o = (0..n).map(|j| x[offset + j * stride] * w(j * k)).sum();
        }
        return;
    }
    let m = n / p;
    let mut sub = vec![Complex::new(0.0, 0.0); n];
    for (r, chunk) in sub.chunks_mut(m).enumerate() {
        dft_rec(x, offset + r * stride, stride * p, m, table, chunk);
    }
    for q in 0..p {
        for k in 0..m {
            let kk = k + m * q;
            out[kk] = (0..p).map(|r| sub[r * m + k] * w(r * kk)).sum();
        }
    }
}

/// Single-sided amplitude spectrum of a real signal sampled at `sample_rate_hz`.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// `f_k = k f_s / N`, `k = 0..=N/2` (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Amplitude at `f_k`, in the signal's unit: a sinusoid `A sin(2π f_k t + φ)`
    /// on a bin shows as `A`; `amplitudes[0]` is the mean's magnitude.
    pub amplitudes: Vec<f64>,
    /// `N`, the number of samples transformed.
    pub n_samples: usize,
}

impl Spectrum {
    /// The spectrum of `x` (one period of a periodic signal, or a window).
    pub fn of(x: &[f64], sample_rate_hz: f64) -> Spectrum {
        let n = x.len();
        let xc: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
        let big_x = dft(&xc);
        let frequencies_hz = (0..=n / 2).map(|k| k as f64 * sample_rate_hz / n as f64).collect();
        let amplitudes = (0..=n / 2)
            .map(|k| {
                let scale = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
                scale * big_x[k].norm() / n as f64
            })
            .collect();
        Spectrum { frequencies_hz, amplitudes, n_samples: n }
    }

    /// Mean-square power of bin `k` (Parseval): `A²/2`, or `A²` at DC and Nyquist.
    pub fn power(&self, k: usize) -> f64 {
        let a = self.amplitudes[k];
        if k == 0 || 2 * k == self.n_samples { a * a } else { 0.5 * a * a }
    }

    /// Lowest frequency below which `fraction` (e.g. 0.99) of the power of the
    /// signal's varying part lies (the mean excluded): the smallest `f_K` with
    /// `Σ_{k=1..K} P_k ≥ fraction Σ_{k≥1} P_k`. 0 for a constant signal.
    pub fn energy_bandwidth_hz(&self, fraction: f64) -> f64 {
        energy_bandwidth_hz(&self.frequencies_hz, &self.amplitudes, self.n_samples, fraction)
    }
}

/// [`Spectrum::energy_bandwidth_hz`] for single-sided `amplitudes` at
/// `frequencies_hz` from an `n_samples`-point transform.
pub fn energy_bandwidth_hz(frequencies_hz: &[f64], amplitudes: &[f64], n_samples: usize, fraction: f64) -> f64 {
    let power = |k: usize| {
        let a = amplitudes[k];
        if 2 * k == n_samples { a * a } else { 0.5 * a * a }
    };
    let total: f64 = (1..amplitudes.len()).map(power).sum();
    if total <= 0.0 {
        return 0.0;
    }
    let mut acc = 0.0;
    for (k, f) in frequencies_hz.iter().enumerate().take(amplitudes.len()).skip(1) {
        acc += power(k);
        if acc >= fraction * total {
            return *f;
        }
    }
    *frequencies_hz.last().unwrap_or(&0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive_dft(x: &[Complex<f64>]) -> Vec<Complex<f64>> {
        let n = x.len();
        (0..n)
            .map(|k| {
                (0..n)
                    .map(|j| {
                        let (s, c) = (-2.0 * PI * ((j * k) % n) as f64 / n as f64).sin_cos();
                        x[j] * Complex::new(c, s)
                    })
                    .sum()
            })
            .collect()
    }

    #[test]
    fn dft_matches_the_direct_sum() {
        // A fixed pseudo-random sequence (LCG), every length shape: prime, powers, mixed.
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for n in [1, 2, 3, 4, 5, 6, 8, 12, 47, 60, 97, 128, 987] {
            let x: Vec<Complex<f64>> = (0..n).map(|_| Complex::new(next(), next())).collect();
            let (a, b) = (dft(&x), naive_dft(&x));
            let err = a.iter().zip(&b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max);
            // Rounding grows like ε N for the direct sum.
            assert!(err < 1e-13 * n as f64, "N = {n}: max error {err}");
        }
    }

    #[test]
    fn not_a_knot_spline_reproduces_cubics() {
        let f = |t: f64| [1.0 - 2.0 * t + 0.5 * t * t - 0.3 * t * t * t, -2.0 + t - 0.9 * t * t, 1.0 - 1.8 * t];
        for n in [4, 5, 6, 11] {
            let y: Vec<f64> = (0..n).map(|i| f(0.2 + 0.1 * i as f64)[0]).collect();
            let s = CubicSpline::not_a_knot(0.2, 0.1, &y).unwrap();
            for t in [0.2, 0.23, 0.4, 0.2 + 0.1 * (n - 1) as f64] {
                let (got, want) = (s.eval(t), f(t));
                for d in 0..3 {
                    assert!((got[d] - want[d]).abs() < 1e-10, "n {n} t {t} d{d}: {} vs {}", got[d], want[d]);
                }
            }
        }
    }

    #[test]
    fn periodic_spline_is_c2_and_interpolates() {
        let n = 40;
        let h = 0.025;
        let y: Vec<f64> = (0..n).map(|i| (2.0 * PI * i as f64 / n as f64).sin() + 0.1 * (i % 3) as f64).collect();
        let s = PeriodicSpline::new(h, &y).unwrap();
        for (i, yi) in y.iter().enumerate() {
            assert!((s.eval(i as f64 * h)[0] - yi).abs() < 1e-12);
            // Continuity of value, slope and curvature at each knot.
            let (l, r) = (s.eval(i as f64 * h - 1e-12), s.eval(i as f64 * h + 1e-12));
            assert!((l[1] - r[1]).abs() < 1e-7 && (l[2] - r[2]).abs() < 1e-6, "knot {i}: {l:?} {r:?}");
        }
        let p = s.period_s();
        assert!((s.eval(-0.3)[0] - s.eval(p - 0.3)[0]).abs() < 1e-12);
        assert!((s.eval(0.0)[1] - s.eval(p)[1]).abs() < 1e-12);
        // A sampled sinusoid is reproduced to O(h^4).
        let y: Vec<f64> = (0..n).map(|i| (2.0 * PI * i as f64 / n as f64).sin()).collect();
        let s = PeriodicSpline::new(h, &y).unwrap();
        let w = 2.0 * PI / p;
        for t in [0.0113, 0.3, 0.77] {
            let v = s.eval(t);
            assert!((v[0] - (w * t).sin()).abs() < 2e-5 && (v[1] - w * (w * t).cos()).abs() < 2e-3, "{v:?}");
        }
    }

    #[test]
    fn butterworth_gain_is_the_prototypes() {
        for order in 1..=6 {
            let f = Butterworth::lowpass(order, 6.0, 1000.0).unwrap();
            assert!((f.gain(0.0) - 1.0).abs() < 1e-12, "DC gain");
            assert!((f.gain(6.0) - 0.5f64.sqrt()).abs() < 1e-12, "prewarped cutoff");
            // The prototype |H|² = 1 / (1 + (Ω/Ω_c)^{2n}) at the prewarped frequency Ω ∝ tan(π f / f_s).
            for fr in [1.0, 3.0, 12.0, 30.0, 200.0] {
                let ratio = (PI * fr / 1000.0).tan() / (PI * 6.0 / 1000.0).tan();
                let want = (1.0 / (1.0 + ratio.powi(2 * order as i32))).sqrt();
                assert!((f.gain(fr) - want).abs() < 1e-12 * want.max(1e-6).recip().min(1e3), "order {order} f {fr}");
            }
        }
        assert!(Butterworth::lowpass(2, 600.0, 1000.0).is_err());
        assert!(Butterworth::lowpass(0, 6.0, 1000.0).is_err());
    }

    #[test]
    fn periodic_filtering_is_the_steady_state_of_the_repeated_signal() {
        let n = 250;
        let x: Vec<f64> = (0..n).map(|i| if i < 40 { 1.0 } else { (i as f64 * 0.1).sin() }).collect();
        let f = Butterworth::lowpass(3, 8.0, 1000.0).unwrap();
        let periodic = f.filter_periodic(&x);
        // Run the causal filter over many repetitions; the last period is the steady state.
        let long: Vec<f64> = x.iter().cycle().take(n * 40).copied().collect();
        let y = f.filter(&long);
        let tail = &y[n * 39..];
        let err = tail.iter().zip(&periodic).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(err < 1e-12, "{err}");
        // Zero phase: each harmonic is scaled by |H|² and not shifted.
        let zp = f.filtfilt_periodic(&x);
        let (xs, ys) = (Spectrum::of(&x, 1000.0), Spectrum::of(&zp, 1000.0));
        for k in 1..20 {
            let g = f.gain(xs.frequencies_hz[k]).powi(2);
            assert!((ys.amplitudes[k] - g * xs.amplitudes[k]).abs() < 1e-12, "harmonic {k}");
        }
        let xc: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
        let yc: Vec<Complex<f64>> = zp.iter().map(|&v| Complex::new(v, 0.0)).collect();
        let (bx, by) = (dft(&xc), dft(&yc));
        for k in 1..10 {
            let phase = (by[k] / bx[k]).arg();
            assert!(phase.abs() < 1e-7, "harmonic {k} phase {phase}");
        }
    }

    #[test]
    fn record_filtering_has_no_end_transients() {
        let f = Butterworth::lowpass(2, 6.0, 1000.0).unwrap();
        // Constants and ramps pass a zero-phase low-pass unchanged, ends included.
        let ramp: Vec<f64> = (0..1500).map(|i| 0.3 - 2e-3 * i as f64).collect();
        let y = f.filtfilt(&ramp);
        let err = y.iter().zip(&ramp).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        // The start-up lag of each pass (group delay × slope, 0.075 rad) decays by 1e-6 in the pad.
        assert!(err < 1e-6, "ramp: {err}");
        // A slow sinusoid is scaled by |H|², as in steady state, away from the ends too.
        let w = 2.0 * PI * 1.5 / 1000.0;
        let x: Vec<f64> = (0..1500).map(|i| (w * i as f64 + 0.4).sin()).collect();
        let y = f.filtfilt(&x);
        let g = f.gain(1.5).powi(2);
        let err = |r: std::ops::Range<usize>| r.map(|i| (y[i] - g * x[i]).abs()).fold(0.0, f64::max);
        // The reflection keeps value and slope but flips the curvature at the ends:
        // a small transient there (2 % of the amplitude), 0.02 % 0.2 s inside, 1e-6 at 0.4 s.
        let (ends, inside, deep) = (err(0..1500), err(200..1300), err(400..1100));
        assert!(ends < 0.03 && inside < 5e-4 && deep < 1e-5, "sine: {ends} at the ends, {inside} inside, {deep} deep");
        assert_eq!(f.filtfilt(&[2.0]), vec![2.0]);
    }

    #[test]
    fn spectrum_amplitudes_and_bandwidth() {
        let fs = 1000.0;
        let n = 1000;
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                0.5 + 2.0 * (2.0 * PI * 3.0 * t).sin() + 0.2 * (2.0 * PI * 40.0 * t + 0.3).cos()
            })
            .collect();
        let s = Spectrum::of(&x, fs);
        assert!((s.amplitudes[0] - 0.5).abs() < 1e-12);
        assert!((s.amplitudes[3] - 2.0).abs() < 1e-12 && (s.amplitudes[40] - 0.2).abs() < 1e-12);
        // 2²/2 = 2 of 2 + 0.02 lies at 3 Hz: 99.0% of the power.
        assert_eq!(s.energy_bandwidth_hz(0.99), 3.0);
        assert_eq!(s.energy_bandwidth_hz(0.995), 40.0);
    }
}
