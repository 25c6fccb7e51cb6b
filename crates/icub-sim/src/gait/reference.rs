//! What the closed loop asks of a gait: a joint-space reference, re-planned at
//! the start of every step from the state the robot is actually in.

use icub_dynamics::Model;
use icub_dynamics::nalgebra::{SVector, Vector6};

/// The reference of a plane's `N` joints at one instant: positions (rad),
/// rates (rad/s), accelerations (rad/s^2), (N × 1) each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample<const N: usize = 6> {
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
    pub qdd: SVector<f64, N>,
}

impl<const N: usize> Default for RefSample<N> {
    fn default() -> Self {
        RefSample { q: SVector::zeros(), qd: SVector::zeros(), qdd: SVector::zeros() }
    }
}

pub use super::error::GaitError;

/// A joint-space reference for the single-support model.
pub trait Reference {
    /// Plans step `step` (0-based) from the actual state just after the impact
    /// that began it (or the initial state), in that step's stance-leg coordinates.
    fn begin_step(&mut self, model: &Model, step: usize, q: &Vector6<f64>, qd: &Vector6<f64>) -> Result<(), GaitError>;

    /// The reference `t_step_s` seconds after the current step began.
    fn sample(&self, t_step_s: f64) -> Result<RefSample, GaitError>;

    /// The reference at run time `t_s`, `t_step_s` into the current step: what the
    /// closed loop asks. By default the step's clock ([`Reference::sample`]); a
    /// table on the run's clock ([`super::table`]) reads `t_s`.
    fn sample_at(&self, _t_s: f64, t_step_s: f64) -> Result<RefSample, GaitError> {
        self.sample(t_step_s)
    }

    /// The period (s) of a periodic reference (a repeated stride), `None` otherwise.
    fn period_s(&self) -> Option<f64> {
        None
    }

    /// Both feet are meant to be on the ground `t_step_s` into the step (a double
    /// support): the swing foot rests behind the stance foot, unloaded (the
    /// single-support model carries no load on it), and may touch the ground there
    /// without counting as a fall (the simulator's `DOUBLE_SUPPORT_DEPTH_M`).
    fn double_support(&self, _t_step_s: f64) -> bool {
        false
    }
}

/// A constant pose: the reference of pure regulation experiments.
#[derive(Clone, Copy, Debug)]
pub struct HoldPose(pub Vector6<f64>);

impl Reference for HoldPose {
    fn begin_step(&mut self, _: &Model, _: usize, _: &Vector6<f64>, _: &Vector6<f64>) -> Result<(), GaitError> {
        Ok(())
    }
    fn sample(&self, _: f64) -> Result<RefSample, GaitError> {
        Ok(RefSample { q: self.0, ..RefSample::default() })
    }
}

/// A gait built from its scenario table: the reference and the state the run starts from.
pub struct GaitStart {
    pub reference: Box<dyn Reference>,
    /// Initial joint angles (rad) and rates (rad/s).
    pub q0: Vector6<f64>,
    pub qd0: Vector6<f64>,
}

impl GaitStart {
    /// `reference`, starting at rest at `q0`.
    pub fn at_rest(reference: impl Reference + 'static, q0: Vector6<f64>) -> GaitStart {
        GaitStart { reference: Box::new(reference), q0, qd0: Vector6::zeros() }
    }
}

/// `[gait] kind = "hold"`: hold a constant pose.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoldParams {
    /// The pose (rad).
    pub q_rad: [f64; 6],
}

impl HoldParams {
    /// The held pose, from rest there.
    pub fn build(&self) -> GaitStart {
        let q = Vector6::from(self.q_rad);
        GaitStart::at_rest(HoldPose(q), q)
    }
}
