//! The end-of-run messages: the walking plane's [`SummaryMsg`] (MCAP
//! `/summary`, CSV `summary.json`) and the frontal plane's
//! [`LateralSummaryMsg`] (`/lateral/summary`). Their JSON Schemas are derived
//! from the types ([`schemars`]); the same structs serialise (writer) and
//! deserialise (reader), so the two cannot drift apart.

use icub_dynamics::nalgebra::Vector6;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::record::tables::{VALIDITY_NAMES, validity_at, validity_index};
use crate::record::{ImpactEvent, JointTotals, LateralSummary, Outcome, Summary};

/// How the run ended: `name` is [`Outcome::name`], `text` its description,
/// and the variant's own fields follow when it has them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct OutcomeMsg {
    /// `completed`, `fell`, `slipped`, `foot_tipped`, `foot_lifted`, `impact_invalid`,
    /// `diverged`, `reference_failed`, `lateral_failed`, `controller_failed`.
    pub name: String,
    /// Human-readable description.
    pub text: String,
    /// fell, lateral_failed: what happened.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// reference_failed, controller_failed: the gait's or the controller's error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// slipped: tangential ground force (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tangential_n: Option<f64>,
    /// slipped, foot_lifted: normal ground force (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normal_n: Option<f64>,
    /// foot_tipped: centre of pressure (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cop_m: Option<f64>,
    /// impact_invalid: `pulls`, `slips` or `no_lift_off`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validity: Option<String>,
}

/// Totals of the run, written once at its end. Arrays of six are in joint order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "icub_walk.Summary")]
pub struct SummaryMsg {
    /// Simulated time reached (s).
    pub t_s: f64,
    pub outcome: OutcomeMsg,
    /// outcome.name == completed.
    pub completed: bool,
    /// Simulated time reached (s).
    pub duration_s: f64,
    /// Completed steps (touchdowns).
    pub steps: usize,
    /// Control samples recorded.
    pub samples: usize,
    /// World x of the stance ankle at the end: distance walked (m).
    pub distance_m: f64,
    /// RMS of q_ref - q over all samples (rad).
    pub rms_error_rad: [f64; 6],
    /// Largest |q_ref - q| over all samples (rad).
    pub max_error_rad: [f64; 6],
    /// Smallest static-balance margin, COG projection to the nearer sole edge (m); null if pinned.
    pub min_balance_margin_m: Option<f64>,
    /// Largest |commanded torque| before saturation (N m); null where not finite (a diverging command).
    #[serde(deserialize_with = "nullable_f64s")]
    #[schemars(with = "[Option<f64>; 6]")]
    pub peak_torque_nm: [f64; 6],
    /// Joint torque limits (N m); null if none.
    pub torque_limit_nm: [Option<f64>; 6],
    /// Whether each joint's peak command exceeded its limit.
    pub over_limit: [bool; 6],
    /// Samples at which the command exceeded the limit.
    pub saturated_samples: [usize; 6],
    /// Touchdown times (s), as on /events.
    pub impact_times_s: Vec<f64>,
}

fn nullable_f64s<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 6], D::Error> {
    let v = <[Option<f64>; 6]>::deserialize(d)?;
    Ok(v.map(|x| x.unwrap_or(f64::NAN)))
}

/// The validity as written in logs (`valid`, `pulls`, `slips`, `no_lift_off`).
pub fn validity_name(v: icub_dynamics::ImpactValidity) -> &'static str {
    VALIDITY_NAMES[validity_index(v)]
}

/// Inverse of [`validity_name`].
pub fn parse_validity(s: &str) -> Option<icub_dynamics::ImpactValidity> {
    VALIDITY_NAMES.iter().position(|n| *n == s).and_then(validity_at)
}

impl OutcomeMsg {
    pub fn new(o: &Outcome) -> Self {
        let mut m = OutcomeMsg {
            name: o.name().to_string(),
            text: o.to_string(),
            reason: None,
            message: None,
            tangential_n: None,
            normal_n: None,
            cop_m: None,
            validity: None,
        };
        match o {
            Outcome::Completed | Outcome::Diverged => {}
            Outcome::Fell { reason } => m.reason = Some(reason.clone()),
            Outcome::Slipped { tangential_n, normal_n } => {
                m.tangential_n = Some(*tangential_n);
                m.normal_n = Some(*normal_n);
            }
            Outcome::FootTipped { cop_m } => m.cop_m = Some(*cop_m),
            Outcome::FootLifted { normal_n } => m.normal_n = Some(*normal_n),
            Outcome::ImpactInvalid { validity } => m.validity = Some(validity_name(*validity).to_string()),
            Outcome::ReferenceFailed { message } => m.message = Some(message.clone()),
            Outcome::LateralFailed { reason } => m.reason = Some(reason.clone()),
            Outcome::ControllerFailed { message } => m.message = Some(message.clone()),
        }
        m
    }

    /// The outcome back, or `None` if the name is unknown or a field it needs is missing.
    pub fn to_outcome(&self) -> Option<Outcome> {
        Some(match self.name.as_str() {
            "completed" => Outcome::Completed,
            "diverged" => Outcome::Diverged,
            "fell" => Outcome::Fell { reason: self.reason.clone()? },
            "slipped" => Outcome::Slipped { tangential_n: self.tangential_n?, normal_n: self.normal_n? },
            "foot_tipped" => Outcome::FootTipped { cop_m: self.cop_m? },
            "foot_lifted" => Outcome::FootLifted { normal_n: self.normal_n? },
            "impact_invalid" => Outcome::ImpactInvalid { validity: parse_validity(self.validity.as_deref()?)? },
            "reference_failed" => Outcome::ReferenceFailed { message: self.message.clone()? },
            "lateral_failed" => Outcome::LateralFailed { reason: self.reason.clone()? },
            "controller_failed" => Outcome::ControllerFailed { message: self.message.clone()? },
            _ => return None,
        })
    }
}

impl SummaryMsg {
    pub fn new(s: &Summary) -> Self {
        let j = &s.joints;
        let mut over_limit = [false; 6];
        for (i, over) in over_limit.iter_mut().enumerate() {
            *over = j.torque_limit_nm[i].is_some_and(|lim| j.peak_torque_nm[i] > lim);
        }
        SummaryMsg {
            t_s: s.duration_s,
            outcome: OutcomeMsg::new(&s.outcome),
            completed: s.outcome == Outcome::Completed,
            duration_s: s.duration_s,
            steps: s.steps,
            samples: j.samples,
            distance_m: s.distance_m,
            rms_error_rad: j.rms_error_rad.into(),
            max_error_rad: j.max_error_rad.into(),
            min_balance_margin_m: s.min_balance_margin_m,
            peak_torque_nm: j.peak_torque_nm.into(),
            torque_limit_nm: j.torque_limit_nm,
            over_limit,
            saturated_samples: j.saturated_samples,
            impact_times_s: s.impacts.iter().map(|e| e.t_s).collect(),
        }
    }

    /// The summary back, with the given impacts (those of the `/events` topic).
    pub fn to_summary(&self, impacts: Vec<ImpactEvent>) -> Option<Summary> {
        Some(Summary {
            outcome: self.outcome.to_outcome()?,
            duration_s: self.duration_s,
            steps: self.steps,
            impacts,
            joints: JointTotals {
                samples: self.samples,
                rms_error_rad: Vector6::from(self.rms_error_rad),
                max_error_rad: Vector6::from(self.max_error_rad),
                peak_torque_nm: Vector6::from(self.peak_torque_nm),
                torque_limit_nm: self.torque_limit_nm,
                saturated_samples: self.saturated_samples,
            },
            min_balance_margin_m: self.min_balance_margin_m,
            distance_m: self.distance_m,
        })
    }
}

/// Totals of the lateral plane: errors, torques against the limits, margins,
/// swing foot, decoupling. Arrays of four are in lateral joint order;
/// non-finite numbers are `null`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[schemars(title = "icub_walk.LateralSummary")]
pub struct LateralSummaryMsg {
    /// Why the lateral plane stopped; null if it ran to the end.
    pub failure: Option<String>,
    pub samples: usize,
    pub relabellings: usize,
    /// RMS tracking error (rad).
    pub rms_error_rad: [f64; 4],
    /// Largest tracking error (rad).
    pub max_error_rad: [f64; 4],
    /// Largest |command| (N m).
    pub peak_torque_nm: [Option<f64>; 4],
    /// Limits (N m; null: none).
    pub torque_limit_nm: [Option<f64>; 4],
    /// Samples beyond the limit.
    pub saturated_samples: [usize; 4],
    /// Smallest x margin (m).
    pub min_margin_x_m: f64,
    /// Smallest y margin (m).
    pub min_margin_y_m: f64,
    /// Smallest polygon margin (m).
    pub min_margin_m: f64,
    pub min_margin_single_m: Option<f64>,
    pub min_margin_double_m: Option<f64>,
    /// Largest |swing foot pitch| off the ground (rad).
    pub max_foot_pitch_rad: f64,
    /// Largest |swing foot roll| off the ground (rad).
    pub max_foot_roll_rad: f64,
    pub peak_ankle_torque_nm: [f64; 2],
    pub ankle_torque_limit_nm: Option<f64>,
    pub max_leg_shortening_m: [f64; 2],
    /// Largest first-order lateral COM error of the decoupling (m).
    pub max_com_y_error_m: f64,
    /// Lowest and highest rear ankle over the ground in the double supports (m).
    pub rear_ankle_height_m: [Option<f64>; 2],
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl LateralSummaryMsg {
    pub fn new(s: &LateralSummary) -> Self {
        LateralSummaryMsg {
            failure: s.failure.clone(),
            samples: s.joints.samples,
            relabellings: s.relabellings,
            rms_error_rad: s.joints.rms_error_rad.into(),
            max_error_rad: s.joints.max_error_rad.into(),
            peak_torque_nm: s.joints.peak_torque_nm.map(finite).into(),
            torque_limit_nm: s.joints.torque_limit_nm,
            saturated_samples: s.joints.saturated_samples,
            min_margin_x_m: s.min_margin_x_m,
            min_margin_y_m: s.min_margin_y_m,
            min_margin_m: s.min_margin_m,
            min_margin_single_m: finite(s.min_margin_single_m),
            min_margin_double_m: finite(s.min_margin_double_m),
            max_foot_pitch_rad: s.max_foot_pitch_rad,
            max_foot_roll_rad: s.max_foot_roll_rad,
            peak_ankle_torque_nm: s.peak_ankle_torque_nm,
            ankle_torque_limit_nm: s.ankle_torque_limit_nm,
            max_leg_shortening_m: s.max_leg_shortening_m,
            max_com_y_error_m: s.max_com_y_error_m,
            rear_ankle_height_m: s.rear_ankle_height_m.map(finite),
        }
    }
}

/// The JSON Schema of a summary message type, as a value.
pub fn summary_schema<T: JsonSchema>() -> serde_json::Value {
    serde_json::to_value(schemars::schema_for!(T)).expect("a schema is JSON")
}
