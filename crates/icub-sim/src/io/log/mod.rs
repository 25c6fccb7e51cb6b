//! Run logs as [`Recorder`](crate::Recorder)s: MCAP for Foxglove and the
//! official readers ([`McapRecorder`], read back with [`read_mcap`]) and CSV
//! for spreadsheets and pandas ([`CsvRecorder`]).
//!
//! # MCAP layout
//!
//! Every message is JSON (message encoding `json`) described by a JSON Schema
//! (schema encoding `jsonschema`, draft 2020-12), so Foxglove can plot any field.
//! The per-sample and per-touchdown messages and their schemas are made from
//! the records' field tables ([`crate::record::tables`]); the summaries'
//! from their types ([`summary`]). Log time and publish time are the
//! **simulation time** in nanoseconds, `round(t_s * 1e9)`; nothing in a file
//! depends on the wall clock, so the same run always gives the same bytes.
//!
//! | topic | one message per | fields |
//! |---|---|---|
//! | [`TOPIC_JOINT_STATE`] | sample | `t_s`, `step`, `t_step_s`, `q_rad[6]`, `qd_rad_s[6]`; optionally `joints.<name>.{q_rad, qd_rad_s}` |
//! | [`TOPIC_REFERENCE`] | sample | `t_s`, `q_ref_rad[6]`, `qd_ref_rad_s[6]` |
//! | [`TOPIC_TORQUE`] | sample | `t_s`, `tau_nm[6]` (after saturation), `saturated[6]` |
//! | [`TOPIC_COM`] | sample | `t_s`, `x_m`, `z_m` (world frame), `stance_ankle_x_m` |
//! | [`TOPIC_GROUND_REACTION`] | sample | `t_s`, `fx_n`, `fz_n`, `cop_m` (or `null`) |
//! | [`TOPIC_EVENTS`] | touchdown | `t_s`, `step`, impulse, step length, states before and after, validity, kinetic energies |
//! | [`TOPIC_SUMMARY`] | run (at the end) | outcome, steps, RMS errors, peak torques against the limits, saturation counts, distance |
//!
//! A two-plane run adds the frontal plane's topics, from its first sample on:
//!
//! | topic | fields |
//! |---|---|
//! | [`TOPIC_LATERAL_JOINT_STATE`] | `t_s`, `step` (lateral relabellings), `phi_rad[4]`, `phid_rad_s[4]` |
//! | [`TOPIC_LATERAL_REFERENCE`] | `t_s`, `phi_ref_rad[4]`, `phid_ref_rad_s[4]` |
//! | [`TOPIC_LATERAL_TORQUE`] | `t_s`, `tau_nm[4]`, `saturated[4]` |
//! | [`TOPIC_SUPPORT`] | `t_s`, `double_support`, `feet_m[2][2]` (ankles, world), `com_m{x,y,z}` (world), `margin_x_m`, `margin_y_m`, `margin_m`, `leg_shortening_m[2]` |
//! | [`TOPIC_SWING_FOOT`] | `t_s`, `pitch_rad`, `roll_rad` (from level), `pitch_torque_nm`, `roll_torque_nm` |
//! | [`TOPIC_LATERAL_SUMMARY`] | the [`LateralSummaryMsg`] |
//!
//! Arrays of six are in joint order [`icub_dynamics::JOINT_NAMES`], of four in
//! [`icub_dynamics::LATERAL_JOINT_NAMES`] (docs/conventions.md), in the current
//! stance-leg labelling. The per-sample messages of sample `k` carry MCAP
//! sequence number `k`; the frontal plane's, events and the summary count on
//! their own. Non-finite numbers (only a diverging command's peak torque can be
//! one) are written as `null`.
//!
//! The writer ends a chunk at every whole simulated second (and at 8 MiB), and
//! flushes it to the file, so a process killed at any point leaves a file whose
//! complete chunks (every message up to the last flush) a streaming reader
//! recovers; [`Recorder::finish`](crate::Recorder::finish) writes the summary
//! section, which makes the file a complete, indexed MCAP.

use crate::record::tables::{impact_table, sample_table};
use crate::record::{Contact, ImpactEvent, LateralSample, Sample, Summary, Support};

pub mod csv;
pub mod json;
pub mod mcap;
pub mod summary;

pub use self::csv::{CsvRecorder, read_csv_impacts, read_csv_samples};
pub use self::mcap::{McapOptions, McapRecorder, read_mcap, unix_now_ns};
pub use self::summary::{LateralSummaryMsg, OutcomeMsg, SummaryMsg, parse_validity, validity_name};
pub use crate::record::LogError;
pub use crate::record::tables::{
    TOPIC_COM, TOPIC_EVENTS, TOPIC_GROUND_REACTION, TOPIC_JOINT_STATE, TOPIC_LATERAL_JOINT_STATE,
    TOPIC_LATERAL_REFERENCE, TOPIC_LATERAL_SUMMARY, TOPIC_LATERAL_TORQUE, TOPIC_REFERENCE, TOPIC_SUMMARY,
    TOPIC_SUPPORT, TOPIC_SWING_FOOT, TOPIC_TORQUE,
};

/// The walking plane's topics, in the order their channels are added to a file.
pub const TOPICS: [&str; 7] =
    [TOPIC_JOINT_STATE, TOPIC_REFERENCE, TOPIC_TORQUE, TOPIC_COM, TOPIC_GROUND_REACTION, TOPIC_EVENTS, TOPIC_SUMMARY];

/// The frontal plane's topics, in the order their channels are added (at the first lateral sample).
pub const LATERAL_TOPICS: [&str; 6] = [
    TOPIC_LATERAL_JOINT_STATE,
    TOPIC_LATERAL_REFERENCE,
    TOPIC_LATERAL_TORQUE,
    TOPIC_SUPPORT,
    TOPIC_SWING_FOOT,
    TOPIC_LATERAL_SUMMARY,
];

/// Version of the message layout above; stored in the file's `icub_walk` metadata record.
pub const LOG_FORMAT_VERSION: &str = "1";

/// The logs flush (end an MCAP chunk, flush CSV buffers) at least this often
/// in simulated time (s), unless told otherwise.
pub const DEFAULT_FLUSH_INTERVAL_S: f64 = 1.0;

/// Result of the log functions.
pub type Result<T, E = LogError> = std::result::Result<T, E>;

/// A run as read back from a log.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunLog {
    /// Every complete sample, in order.
    pub samples: Vec<Sample>,
    /// Every complete sample of the frontal plane (a two-plane run), in order.
    pub lateral: Vec<LateralSample>,
    /// Every touchdown, in order.
    pub impacts: Vec<ImpactEvent>,
    /// The summary, if the run finished and the file holds it. Its `impacts` are [`Self::impacts`].
    pub summary: Option<Summary>,
    /// Times of the touchdowns as the summary message lists them (s).
    pub summary_impact_times_s: Vec<f64>,
    /// The frontal plane's totals, if the file holds them.
    pub lateral_summary: Option<LateralSummaryMsg>,
    /// Why reading stopped before the end of a complete file (truncation,
    /// corruption, a message that does not parse); `None` if the file was read to its end.
    pub problem: Option<String>,
}

impl RunLog {
    /// True if the file was read to its end without a problem and holds the summary.
    pub fn is_complete(&self) -> bool {
        self.problem.is_none() && self.summary.is_some()
    }
}

/// Simulation time (s) to MCAP log time (ns), rounded; negative and NaN map to 0.
pub fn log_time_ns(t_s: f64) -> u64 {
    (t_s * 1e9).round() as u64
}

/// The JSON Schema of a topic's messages, or `None` for an unknown topic.
pub fn schema(topic: &str) -> Option<serde_json::Value> {
    match topic {
        TOPIC_SUMMARY => Some(summary::summary_schema::<SummaryMsg>()),
        TOPIC_LATERAL_SUMMARY => Some(summary::summary_schema::<LateralSummaryMsg>()),
        _ => json::schema(&sample_table::<6, Contact>(), topic)
            .or_else(|| json::schema(&sample_table::<4, Support>(), topic))
            .or_else(|| json::schema(&impact_table(), topic)),
    }
}

/// The schema name of a topic (`icub_walk.JointState`, ...).
pub fn schema_name(topic: &str) -> Option<&'static str> {
    match topic {
        TOPIC_SUMMARY => Some("icub_walk.Summary"),
        TOPIC_LATERAL_SUMMARY => Some("icub_walk.LateralSummary"),
        _ => [sample_table::<6, Contact>().topics, sample_table::<4, Support>().topics, impact_table().topics]
            .concat()
            .into_iter()
            .find(|t| t.name == topic)
            .map(|t| t.title),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Outcome;
    use icub_dynamics::ImpactValidity;

    #[test]
    fn every_topic_has_a_schema_whose_title_is_its_name() {
        for topic in TOPICS {
            let s = schema(topic).unwrap();
            assert_eq!(s["title"], schema_name(topic).unwrap());
            assert_eq!(s["type"], "object");
            for field in s["required"].as_array().unwrap() {
                assert!(s["properties"].get(field.as_str().unwrap()).is_some(), "{topic}: {field}");
            }
        }
        assert!(schema("/nope").is_none());
    }

    #[test]
    fn outcomes_and_validities_round_trip() {
        let all = [
            Outcome::Completed,
            Outcome::Fell { reason: "COM low".into() },
            Outcome::Slipped { tangential_n: 1.5, normal_n: 2.0 },
            Outcome::FootTipped { cop_m: 0.2 },
            Outcome::FootLifted { normal_n: -1.0 },
            Outcome::ImpactInvalid { validity: ImpactValidity::NoLiftOff },
            Outcome::Diverged,
            Outcome::ReferenceFailed { message: "out of reach".into() },
        ];
        for o in all {
            let m = OutcomeMsg::new(&o);
            let back: OutcomeMsg = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
            assert_eq!(back.to_outcome(), Some(o));
        }
        for v in [ImpactValidity::Valid, ImpactValidity::Pulls, ImpactValidity::Slips, ImpactValidity::NoLiftOff] {
            assert_eq!(parse_validity(validity_name(v)), Some(v));
        }
    }

    #[test]
    fn log_time_rounds_to_nanoseconds() {
        assert_eq!(log_time_ns(0.0), 0);
        assert_eq!(log_time_ns(1e-3 * 7.0), 7_000_000);
        assert_eq!(log_time_ns(1.0000000004), 1_000_000_000);
        assert_eq!(log_time_ns(-1.0), 0);
        assert_eq!(log_time_ns(f64::NAN), 0);
    }
}
