//! Controllers: what the closed loop asks of one ([`Controller`]) and the
//! designs of the report and beyond, one file each.
//!
//! | file | controller |
//! |---|---|
//! | [`joint_pd`] | joint PD with gravity compensation, computed torque |
//! | [`observer_lqr`] | report section 7: reduced-order observer + LQR with integral action, either plane |
//! | [`second_order_pd`] | report section 8.2: the second-order PD, structures of Figure 9 |
//! | [`repetitive_pd`] | report section 8.3: the adjoint repetitive outer loop (eq. 248) |
//! | [`swing_foot`] | the swing-foot level loops (report 7.1, 7.4) |
//! | [`perturbed`] | a controller seen through noisy encoders, driving disturbed actuators |

pub mod joint_pd;
pub mod observer_lqr;
pub mod perturbed;
pub mod repetitive_pd;
pub mod second_order_pd;
pub mod swing_foot;

use icub_dynamics::Model;
use icub_dynamics::nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::gait::RefSample;

pub use joint_pd::{ComputedTorqueParams, Feedforward, JointPd, PdGravityParams};
pub use repetitive_pd::RcInfo;

/// Why a controller could not be designed (every controller of this module).
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error("design: linearisation: {0}")]
    Linearize(#[from] icub_dynamics::DynamicsError),
    #[error("design: {0}")]
    Control(#[from] icub_control::ControlError),
    #[error("design: `{field}` = {value} is invalid ({expected})")]
    Invalid { field: &'static str, value: f64, expected: &'static str },
}

/// What a controller measures at a sampling instant: a plane's `N` joint
/// angles (rad) and rates (rad/s), (N × 1) each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<const N: usize = 6> {
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
}

impl<const N: usize> Default for Measurement<N> {
    fn default() -> Self {
        Measurement { q: SVector::zeros(), qd: SVector::zeros() }
    }
}

/// A discrete-time controller of a plane's `N` joints, sampled every control
/// period, its output held (zero-order hold) until the next sample.
///
/// Per regular sample the closed loop ([`crate::run`]) calls [`Controller::update`], clips the
/// command at the torque limits, then [`Controller::applied`] with the torque
/// actually applied: a controller with internal states (observer,
/// integrators) advances them there, once per period. At a touchdown it calls
/// [`Controller::on_impact`] and then `update` once more in the new labelling
/// (not followed by `applied`), so the torque held for the rest of the period
/// suits the relabelled legs.
pub trait Controller<const N: usize = 6> {
    /// Torque command (N m) at time `t_s` for measurement `y` and reference `r`.
    fn update(&mut self, t_s: f64, y: &Measurement<N>, r: &RefSample<N>) -> SVector<f64, N>;
    /// The torque applied after this period's `update` (clipped at the limits), N m.
    fn applied(&mut self, _tau: &SVector<f64, N>) {}
    /// The stance leg changed (an impact, or the frontal plane's relabelling in mid
    /// double support); `before` and `after` are the states either side (old and new
    /// labelling). Joint-indexed states must follow.
    fn on_impact(&mut self, _before: &Measurement<N>, _after: &Measurement<N>) {}
    /// Why the controller cannot go on, once it cannot (one written in Python
    /// raised, say): the loop checks after every call and ends the run with
    /// [`crate::record::Outcome::ControllerFailed`]. Built-in controllers never fail.
    fn failure(&self) -> Option<&str> {
        None
    }
}

/// What a controller's design needs to know of the run.
#[derive(Clone, Copy, Debug)]
pub struct DesignContext<'a> {
    /// The nominal model the design is made on (the plant may differ).
    pub model: &'a Model,
    /// Control period (s).
    pub dt_s: f64,
    /// The gait's period (s), if it repeats.
    pub reference_period_s: Option<f64>,
}

/// A designed controller and what its design reports.
pub struct Designed {
    pub controller: Box<dyn Controller>,
    /// The repetitive loop's design, when there is one.
    pub repetitive: Option<RcInfo>,
    /// Things the user should know (e.g. a learning gain outside its bound).
    pub warnings: Vec<String>,
}

impl Designed {
    /// `controller`, with nothing to report.
    pub fn new(controller: impl Controller + 'static) -> Designed {
        Designed { controller: Box::new(controller), repetitive: None, warnings: Vec::new() }
    }
}

/// The `[controller]` table of a scenario: which controller, and its design
/// parameters. Each payload designs its own controller; a new controller is
/// one file and one variant here.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// Computed torque with every joint's error poles at `-wn` (rad/s), damping `zeta` ([`JointPd`]).
    ComputedTorque(ComputedTorqueParams),
    /// PD plus gravity compensation, gains per joint (N m/rad, N m s/rad; [`JointPd`]).
    PdGravity(PdGravityParams),
    /// Report section 7: reduced-order observer + LQR with integral action ([`observer_lqr::LqrController`]).
    Lqr(Box<observer_lqr::LqrParams>),
    /// Report section 8.2: the second-order PD design, structures of Figure 9
    /// ([`second_order_pd::SecondOrderPd`]); with `[controller.repetitive]`, the adjoint
    /// repetitive outer loop of 8.3 ([`repetitive_pd::RepetitivePd`]).
    SecondOrderPd(Box<second_order_pd::Pd2Params>),
}

impl ControllerSpec {
    /// The controller designed for `ctx`.
    pub fn build(&self, ctx: &DesignContext<'_>) -> Result<Designed, DesignError> {
        match self {
            ControllerSpec::ComputedTorque(p) => p.build(ctx),
            ControllerSpec::PdGravity(p) => p.build(ctx),
            ControllerSpec::Lqr(p) => p.build(ctx),
            ControllerSpec::SecondOrderPd(p) => p.build(ctx),
        }
    }
}
