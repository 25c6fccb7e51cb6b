//! How a run ended ([`Outcome`]) and its totals: the walking plane's
//! [`Summary`], the frontal plane's [`LateralSummary`].

use icub_dynamics::ImpactValidity;
use icub_dynamics::nalgebra::SVector;

use super::ImpactEvent;

/// How a run ended. Every run ends in exactly one of these.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Ran its full duration (or its step count) without failing.
    Completed,
    /// The COM fell below the limit height, or a body point went below the ground.
    Fell { reason: String },
    /// The stance foot's ground reaction left the friction cone.
    Slipped { tangential_n: f64, normal_n: f64 },
    /// The centre of pressure left the sole: the stance foot would tip.
    FootTipped { cop_m: f64 },
    /// The ground no longer pushes on the stance foot: it would lift off.
    FootLifted { normal_n: f64 },
    /// A touchdown whose impulse pulls, slips, or leaves the rear foot on the ground.
    ImpactInvalid { validity: ImpactValidity },
    /// The state became non-finite or ran away (a joint angle or rate above
    /// [`crate::engine::RUNAWAY_STATE`]), or the mass matrix lost definiteness.
    Diverged,
    /// The gait could not produce a reference (for example out of reach).
    ReferenceFailed { message: String },
    /// The lateral plane of a two-plane run failed ([`crate::run::frontal`]): it
    /// diverged or its reference could not be built.
    LateralFailed { reason: String },
    /// The controller failed ([`crate::control::Controller::failure`]): a
    /// user's controller raised or returned a malformed torque.
    ControllerFailed { message: String },
}

impl Outcome {
    /// A short machine-readable name (`completed`, `fell`, ...).
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Completed => "completed",
            Outcome::Fell { .. } => "fell",
            Outcome::Slipped { .. } => "slipped",
            Outcome::FootTipped { .. } => "foot_tipped",
            Outcome::FootLifted { .. } => "foot_lifted",
            Outcome::ImpactInvalid { .. } => "impact_invalid",
            Outcome::Diverged => "diverged",
            Outcome::ReferenceFailed { .. } => "reference_failed",
            Outcome::LateralFailed { .. } => "lateral_failed",
            Outcome::ControllerFailed { .. } => "controller_failed",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Completed => write!(f, "completed"),
            Outcome::Fell { reason } => write!(f, "fell: {reason}"),
            Outcome::Slipped { tangential_n, normal_n } => {
                write!(f, "slipped: tangential {tangential_n:.2} N against normal {normal_n:.2} N")
            }
            Outcome::FootTipped { cop_m } => write!(f, "foot tipped: centre of pressure at {cop_m:.4} m, off the sole"),
            Outcome::FootLifted { normal_n } => {
                write!(f, "stance foot lifted: normal force {normal_n:.2} N")
            }
            Outcome::ImpactInvalid { validity } => write!(f, "invalid impact: {validity:?}"),
            Outcome::Diverged => write!(f, "diverged: non-finite or runaway state (|q|, |qd| above 1e6)"),
            Outcome::ReferenceFailed { message } => write!(f, "reference failed: {message}"),
            Outcome::LateralFailed { reason } => write!(f, "lateral plane failed: {reason}"),
            Outcome::ControllerFailed { message } => write!(f, "controller failed: {message}"),
        }
    }
}

/// A plane's joints over a run: the same totals for every plane ([`super::JointStats::totals`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTotals<const N: usize> {
    /// Control samples counted.
    pub samples: usize,
    /// RMS of `q_ref − q` per joint over all samples (rad).
    pub rms_error_rad: SVector<f64, N>,
    /// Largest |q_ref − q| per joint over all samples (rad).
    pub max_error_rad: SVector<f64, N>,
    /// Largest |commanded torque| per joint, before saturation (N m).
    pub peak_torque_nm: SVector<f64, N>,
    /// Each joint's torque limit (N m; `None`: unlimited).
    pub torque_limit_nm: [Option<f64>; N],
    /// Samples at which each joint's command exceeded its limit.
    pub saturated_samples: [usize; N],
}

/// Totals of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub outcome: Outcome,
    /// Simulated time reached (s).
    pub duration_s: f64,
    /// Completed steps (impacts).
    pub steps: usize,
    pub impacts: Vec<ImpactEvent>,
    /// The walking plane's joints.
    pub joints: JointTotals<6>,
    /// Smallest static-balance margin over the samples (m; [`crate::analysis::balance`],
    /// foot CoM offsets included), positive with the COG projection inside the
    /// stance sole; `None` in pinned runs (no ground, no support foot).
    pub min_balance_margin_m: Option<f64>,
    /// World x of the stance ankle at the end (m): the distance walked.
    pub distance_m: f64,
}

/// Totals of the lateral plane of a two-plane run.
#[derive(Clone, Debug, PartialEq)]
pub struct LateralSummary {
    /// `None` if the lateral plane ran to the end.
    pub failure: Option<String>,
    /// The roll joints.
    pub joints: JointTotals<4>,
    pub relabellings: usize,
    /// Smallest margins over the run (m): x, y, 2-D, and the 2-D margin in single and in double support.
    pub min_margin_x_m: f64,
    pub min_margin_y_m: f64,
    pub min_margin_m: f64,
    pub min_margin_single_m: f64,
    pub min_margin_double_m: f64,
    /// Largest |swing foot angle from level| (rad) while the foot is off the ground, pitch and roll.
    pub max_foot_pitch_rad: f64,
    pub max_foot_roll_rad: f64,
    /// Peak swing-ankle loop torques (N m), pitch and roll; the ankle limit.
    pub peak_ankle_torque_nm: [f64; 2],
    pub ankle_torque_limit_nm: Option<f64>,
    /// Largest leg shortening (m), stance and swing ([`super::Support::leg_shortening_m`]),
    /// and the largest lateral COM shift it would cause (m).
    pub max_leg_shortening_m: [f64; 2],
    pub max_com_y_error_m: f64,
    /// Lowest and highest rear (swing) ankle over the ground in the double supports (m):
    /// how well the unloaded rear foot rests on the ground.
    pub rear_ankle_height_m: [f64; 2],
}
