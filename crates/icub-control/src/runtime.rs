//! The runtime controller: observer + LQR with integral action, fixed size,
//! allocation-free (report eq. 235-237, Figure 6).
//!
//! Per sample `k`, [`IntegralLqrController::step`] does, with `N` positions,
//! `N` rates and `M` inputs (all deviations from the operating point, below):
//!
//! 1. reference prefilter (optional): `r_f(k) = r_f(k-1) + α ⊙ (r(k) - r_f(k-1))`, else `r_f = r`;
//! 2. rate estimate (eq. 235): `x̂2(k) = z(k) + K x1(k)`;
//! 3. control law (eq. 236): `u(k) = -L2 x_a(k) - L11 x1(k) - L12 x̂2(k) + Lff r_f(k) + u_ff(k)`;
//! 4. integrator (eq. 237): `x_a(k+1) = x_a(k) + (r_f(k) - x1(k))`;
//! 5. observer (eq. 235): `z(k+1) = F z(k) + E x1(k) + H u_obs(k)`,
//!
//! where `u_ff` is the caller's feedforward (e.g. a gravity torque) and
//! `u_obs = u - u_ff` by default (the observer models the plant of the design,
//! whose input is the feedback part), or `u_obs = u` with
//! [`IntegralLqrController::set_observer_sees_feedforward`].
//!
//! # Units and coordinates
//!
//! The linear design holds about an operating point `(x1_op, u_op)`: pass
//! measurements and references in the design's units (rad for joint angles),
//! and set `x1_op` with [`IntegralLqrController::set_operating_point`] (default
//! 0): the controller subtracts it from `x1` and `r`. `u` is the deviation
//! from `u_op` plus `u_ff`: to apply the linearisation's static torque, pass it
//! as `u_ff`.
//!
//! # Saturation
//!
//! [`IntegralLqrController::step`] feeds the observer with the unsaturated `u`.
//! When the actuator clips, call [`IntegralLqrController::control`], clip, and
//! call [`IntegralLqrController::advance`] with the applied input.
//!
//! # Prefilter
//!
//! [`IntegralLqrController::with_prefilter`] adds a first-order low-pass per
//! channel, the zero-order-hold discretisation of `τ ṙ_f = r - r_f`:
//! `α_i = 1 - exp(-T_s/τ_i)` (`τ_i = 0`: no filtering). It starts at the first
//! reference after construction or [`IntegralLqrController::reset`] (no
//! initial transient).

use nalgebra::{DMatrix, SMatrix, SVector};

use crate::error::{ControlError, Result};
use crate::integral::IntegralLqr;
use crate::observer::ReducedObserver;

/// Fixed-size observer + integral-action LQR controller (`N` positions and rates, `M` inputs).
///
/// The state is the observer's `z` (N) and the integrators' `x_a` (N) (plus
/// the prefilter's `r_f`). `N = 6, M = 6` is the sagittal iCub.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegralLqrController<const N: usize, const M: usize> {
    f: SMatrix<f64, N, N>,
    e: SMatrix<f64, N, N>,
    h: SMatrix<f64, N, M>,
    k_obs: SMatrix<f64, N, N>,
    l11: SMatrix<f64, M, N>,
    l12: SMatrix<f64, M, N>,
    l2: SMatrix<f64, M, N>,
    lff: SMatrix<f64, M, N>,
    alpha: SVector<f64, N>,
    prefilter: bool,
    observer_sees_feedforward: bool,
    x1_op: SVector<f64, N>,
    z: SVector<f64, N>,
    xa: SVector<f64, N>,
    rf: SVector<f64, N>,
    rf_started: bool,
    // Latched by `control` for `advance` (deviation coordinates).
    last_x1: SVector<f64, N>,
    last_rf: SVector<f64, N>,
    last_uff: SVector<f64, M>,
}

fn fixed<const R: usize, const C: usize>(arg: &'static str, m: &DMatrix<f64>) -> Result<SMatrix<f64, R, C>> {
    if m.nrows() != R || m.ncols() != C {
        return Err(ControlError::DimensionMismatch {
            arg,
            expected_rows: R,
            expected_cols: C,
            got_rows: m.nrows(),
            got_cols: m.ncols(),
        });
    }
    crate::check::finite(arg, m)?;
    Ok(SMatrix::from_fn(|i, j| m[(i, j)]))
}

impl<const N: usize, const M: usize> IntegralLqrController<N, M> {
    /// Builds the controller from a design ([`crate::integral_lqr`] with `n1 = N`
    /// and [`crate::reduced_observer`]); copies the gains into fixed-size matrices.
    ///
    /// Errors: a gain whose shape does not fit `N`, `M` ([`ControlError::DimensionMismatch`]
    /// naming it, e.g. `lqr.l12`).
    pub fn new(lqr: &IntegralLqr, observer: &ReducedObserver) -> Result<Self> {
        Ok(Self {
            f: fixed("observer.f", &observer.f)?,
            e: fixed("observer.e", &observer.e)?,
            h: fixed("observer.h", &observer.h)?,
            k_obs: fixed("observer.k", &observer.k)?,
            l11: fixed("lqr.l11", &lqr.l11)?,
            l12: fixed("lqr.l12", &lqr.l12)?,
            l2: fixed("lqr.l2", &lqr.l2)?,
            lff: fixed("lqr.lff", &lqr.lff)?,
            alpha: SVector::repeat(1.0),
            prefilter: false,
            observer_sees_feedforward: false,
            x1_op: SVector::zeros(),
            z: SVector::zeros(),
            xa: SVector::zeros(),
            rf: SVector::zeros(),
            rf_started: false,
            last_x1: SVector::zeros(),
            last_rf: SVector::zeros(),
            last_uff: SVector::zeros(),
        })
    }

    /// Adds the first-order reference prefilter (module docs): time constants
    /// `tau_s` (N, s, each >= 0 and finite) at the sampling time `dt_s` (s, > 0).
    pub fn with_prefilter(mut self, tau_s: &SVector<f64, N>, dt_s: f64) -> Result<Self> {
        crate::check::positive_scalar("dt_s", dt_s)?;
        for (i, &tau) in tau_s.iter().enumerate() {
            if !(tau.is_finite() && tau >= 0.0) {
                return Err(ControlError::InvalidArgument {
                    arg: "tau_s",
                    reason: format!("time constant {i} = {tau} must be finite and >= 0"),
                });
            }
            self.alpha[i] = if tau == 0.0 { 1.0 } else { 1.0 - (-dt_s / tau).exp() };
        }
        self.prefilter = true;
        self.rf_started = false;
        Ok(self)
    }

    /// Sets the operating point `x1_op` (N) subtracted from `x1` and `r` (default 0).
    pub fn set_operating_point(&mut self, x1_op: &SVector<f64, N>) {
        self.x1_op = *x1_op;
    }

    /// Whether the observer is fed with `u` including `u_ff` (default false: `u - u_ff`).
    pub fn set_observer_sees_feedforward(&mut self, yes: bool) {
        self.observer_sees_feedforward = yes;
    }

    /// Zeroes the observer state `z`, the integrators `x_a` and restarts the prefilter.
    pub fn reset(&mut self) {
        self.z = SVector::zeros();
        self.xa = SVector::zeros();
        self.rf_started = false;
    }

    /// Like [`Self::reset`] but starts the rate estimate at `x2_hat` given the
    /// measured `x1` (so that `x̂2 = z + K x1 = x2_hat`); avoids the start-up
    /// transient `x̂2 = K x1` of a zero `z`.
    pub fn reset_to(&mut self, x1: &SVector<f64, N>, x2_hat: &SVector<f64, N>) {
        self.reset();
        self.set_rate_estimate(x1, x2_hat);
    }

    /// The current rate estimate `x̂2 = z + K (x1 - x1_op)`.
    pub fn rate_estimate(&self, x1: &SVector<f64, N>) -> SVector<f64, N> {
        self.z + self.k_obs * (x1 - self.x1_op)
    }

    /// Sets `z` so that the rate estimate at `x1` is `x2_hat` (e.g. after an impact's velocity jump).
    pub fn set_rate_estimate(&mut self, x1: &SVector<f64, N>, x2_hat: &SVector<f64, N>) {
        self.z = x2_hat - self.k_obs * (x1 - self.x1_op);
    }

    /// The integrator state `x_a` (N; rad·sample for angles).
    pub fn integrator(&self) -> &SVector<f64, N> {
        &self.xa
    }

    /// Overwrites the integrator state `x_a`.
    pub fn set_integrator(&mut self, xa: &SVector<f64, N>) {
        self.xa = *xa;
    }

    /// The observer state `z` (N).
    pub fn observer_state(&self) -> &SVector<f64, N> {
        &self.z
    }

    /// The filtered reference `r_f` (N) of the last advanced sample, in the caller's
    /// coordinates (operating point added back).
    pub fn filtered_reference(&self) -> SVector<f64, N> {
        self.rf + self.x1_op
    }

    /// Relabels the controller's state when the caller's coordinates change by
    /// `x1' = T x1 + c`, `x2' = T x2` (e.g. the stance/swing swap at an impact):
    /// `x_a' = T x_a`, `x̂2' = T x̂2`, `r_f' = T r_f + c`, with the offset `c`
    /// taken as `x1_after - T x1_before` from the measurements either side.
    ///
    /// - `t`: (N × N), the linear part of the relabelling (a signed permutation for leg swaps).
    /// - `x1_before`, `x1_after`: the measured positions before and after.
    ///
    /// The operating point is not changed. Follow with [`Self::set_rate_estimate`]
    /// if the rates also jump (an impact map).
    pub fn remap(&mut self, t: &SMatrix<f64, N, N>, x1_before: &SVector<f64, N>, x1_after: &SVector<f64, N>) {
        let x2_hat = self.rate_estimate(x1_before);
        self.xa = t * self.xa;
        let x2_new = t * x2_hat;
        self.set_rate_estimate(x1_after, &x2_new);
        if self.rf_started {
            // r_f is stored relative to x1_op; relabel it in the caller's coordinates.
            let rf_abs = self.rf + self.x1_op;
            let c = x1_after - t * x1_before;
            self.rf = t * rf_abs + c - self.x1_op;
        }
    }

    /// Computes `u(k)` (M) from the measured positions `x1` (N), the reference `r` (N)
    /// and the feedforward `u_ff` (M; zeros for none), without advancing the state
    /// (calling it again for the same sample gives the same `u`); follow with
    /// [`Self::advance`]. Allocation-free.
    #[inline]
    pub fn control(&mut self, x1: &SVector<f64, N>, r: &SVector<f64, N>, u_ff: &SVector<f64, M>) -> SVector<f64, M> {
        let x1d = x1 - self.x1_op;
        let rd = r - self.x1_op;
        // The prefilter state is committed by `advance`, so `control` can be called again
        // for the same sample with the same result.
        let rf =
            if self.prefilter && self.rf_started { self.rf + self.alpha.component_mul(&(rd - self.rf)) } else { rd };
        let x2_hat = self.z + self.k_obs * x1d;
        let u = self.lff * rf - self.l2 * self.xa - self.l11 * x1d - self.l12 * x2_hat + u_ff;
        self.last_x1 = x1d;
        self.last_rf = rf;
        self.last_uff = *u_ff;
        u
    }

    /// Advances the integrators and the observer with the input actually applied
    /// (`u_applied`, M: the value from [`Self::control`], possibly clipped).
    #[inline]
    pub fn advance(&mut self, u_applied: &SVector<f64, M>) {
        let u_obs = if self.observer_sees_feedforward { *u_applied } else { u_applied - self.last_uff };
        if self.prefilter {
            self.rf = self.last_rf;
            self.rf_started = true;
        }
        self.xa += self.last_rf - self.last_x1;
        self.z = self.f * self.z + self.e * self.last_x1 + self.h * u_obs;
    }

    /// One control period: [`Self::control`] then [`Self::advance`] with the
    /// returned `u`. Allocation-free (≈ 8 fixed-size matrix-vector products).
    #[inline]
    pub fn step(&mut self, x1: &SVector<f64, N>, r: &SVector<f64, N>, u_ff: &SVector<f64, M>) -> SVector<f64, M> {
        let u = self.control(x1, r, u_ff);
        self.advance(&u);
        u
    }
}
