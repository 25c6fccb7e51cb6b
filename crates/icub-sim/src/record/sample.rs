//! The per-instant records of a run: a [`Sample`] of each plane per control
//! period, an [`ImpactEvent`] per touchdown.
//!
//! A sample is the same for every plane: time, step, the `N` joints' angles,
//! rates, reference and applied torque. What a plane adds rides in
//! [`Sample::plane`]: the ground contact of the walking (sagittal) plane
//! ([`Contact`]), or the support polygon and swing foot of the frontal plane
//! ([`Support`]). World quantities are in a fixed frame whose origin is the
//! first stance ankle (x forward, y toward the first swing leg, z up;
//! docs/conventions.md, "Log conventions").

use icub_dynamics::ImpactValidity;
use icub_dynamics::nalgebra::{SVector, Vector2, Vector6};

/// One plane at one control instant: `N` joints in the plane's current
/// stance-leg labelling, and what the plane adds (`X`).
///
/// `Sample` alone is the walking plane's (`N = 6`, [`Contact`]); the frontal
/// plane's is [`LateralSample`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize = 6, X = Contact> {
    /// Time since the start (s).
    pub t_s: f64,
    /// Stance-leg changes so far: the walking plane's steps (0-based, +1 at each
    /// impact), the frontal plane's relabellings (in mid double support).
    pub step: usize,
    /// Joint angles (rad) and rates (rad/s), (N × 1).
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
    /// The reference the controller tracks (rad, rad/s, rad/s²).
    pub q_ref: SVector<f64, N>,
    pub qd_ref: SVector<f64, N>,
    pub qdd_ref: SVector<f64, N>,
    /// Applied torque after saturation (N m) and whether each joint's command exceeded its limit.
    pub tau: SVector<f64, N>,
    pub saturated: [bool; N],
    /// What this plane adds.
    pub plane: X,
}

impl<const N: usize, X: Default> Default for Sample<N, X> {
    /// All zero (a record a reader fills in).
    fn default() -> Self {
        Sample {
            t_s: 0.0,
            step: 0,
            q: SVector::zeros(),
            qd: SVector::zeros(),
            q_ref: SVector::zeros(),
            qd_ref: SVector::zeros(),
            qdd_ref: SVector::zeros(),
            tau: SVector::zeros(),
            saturated: [false; N],
            plane: X::default(),
        }
    }
}

/// The walking plane's ground contact at a control instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Contact {
    /// Time since the current step began (s).
    pub t_step_s: f64,
    /// Whole-robot COM in the world frame, `(x, z)` (m).
    pub com_world_m: Vector2<f64>,
    /// Ground reaction on the stance foot, `(x, z)` (N); zero in pinned runs.
    pub ground_reaction_n: Vector2<f64>,
    /// Centre of pressure forward of the stance ankle (m); `None` if the foot is not loaded.
    pub cop_m: Option<f64>,
    /// World x of the stance ankle (m).
    pub stance_ankle_x_m: f64,
}

/// The frontal plane of a two-plane run at a control instant: the support
/// polygon, the whole-robot COM over it, the swing foot and the decoupling
/// error ([`crate::run::frontal`]). Recorded right after the walking plane's
/// sample of the same instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Support {
    /// Whole-robot COM: x from the sagittal plane, y and z from the lateral one, world frame (m).
    pub com_world_m: [f64; 3],
    /// Both feet flat on the ground (the double support of the gait).
    pub double_support: bool,
    /// World `(x, y)` of the two ankles (m), foot 0 being the first stance foot.
    pub feet_m: [[f64; 2]; 2],
    /// Static-balance margins (m, positive inside): the COM's distance to the edges of
    /// the support polygon's projection on x and on y, and its signed distance to the
    /// polygon itself (2-D).
    pub margin_x_m: f64,
    pub margin_y_m: f64,
    pub margin_m: f64,
    /// Swing-foot angles from level (rad), pitch (sagittal) and roll (lateral), and the
    /// swing-ankle torques of their loops (N m).
    pub foot_pitch_rad: f64,
    pub foot_roll_rad: f64,
    pub ankle_pitch_torque_nm: f64,
    pub ankle_roll_torque_nm: f64,
    /// The decoupling error: lateral leg length minus the sagittal vertical extent of
    /// the stance and swing legs (m; the lateral model's legs are straight).
    pub leg_shortening_m: [f64; 2],
}

/// The frontal plane's sample: the four roll joints (docs/conventions.md,
/// "The frontal-plane model") and the [`Support`].
pub type LateralSample = Sample<4, Support>;

/// One touchdown of the swing foot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactEvent {
    /// Time of the touchdown (s), located to within the event tolerance.
    pub t_s: f64,
    /// The step that this impact ended (0-based).
    pub step: usize,
    pub q_minus: Vector6<f64>,
    pub qd_minus: Vector6<f64>,
    /// Relabelled post-impact state (the new stance leg's coordinates).
    pub q_plus: Vector6<f64>,
    pub qd_plus: Vector6<f64>,
    /// Impulse of the ground on the landing foot (N s, x and z).
    pub impulse_ns: Vector2<f64>,
    /// Step length: landing ankle forward of the old stance ankle (m).
    pub step_length_m: f64,
    pub kinetic_before_j: f64,
    pub kinetic_after_j: f64,
    pub validity: ImpactValidity,
    /// The torque held for the rest of the control period after the touchdown
    /// (N m, after clipping): the closed loop's controller sampled again in the new
    /// labelling, or the period's own torque when it is held through. NaN if the run
    /// ended at the touchdown.
    pub tau_after_nm: Vector6<f64>,
    /// The reference the controller was given at the touchdown, the new step's
    /// start (rad, rad/s, rad/s², new labelling): with the samples' reference,
    /// what a log needs to replay its reference exactly. NaN where the
    /// controller was not sampled again.
    pub q_ref_after_rad: Vector6<f64>,
    pub qd_ref_after_rad_s: Vector6<f64>,
    pub qdd_ref_after_rad_s2: Vector6<f64>,
}

impl Default for ImpactEvent {
    /// All zero and valid (a record a reader fills in).
    fn default() -> Self {
        ImpactEvent {
            t_s: 0.0,
            step: 0,
            q_minus: Vector6::zeros(),
            qd_minus: Vector6::zeros(),
            q_plus: Vector6::zeros(),
            qd_plus: Vector6::zeros(),
            impulse_ns: Vector2::zeros(),
            step_length_m: 0.0,
            kinetic_before_j: 0.0,
            kinetic_after_j: 0.0,
            validity: ImpactValidity::Valid,
            tau_after_nm: Vector6::zeros(),
            q_ref_after_rad: Vector6::zeros(),
            qd_ref_after_rad_s: Vector6::zeros(),
            qdd_ref_after_rad_s2: Vector6::zeros(),
        }
    }
}
