//! Beyond the report (section 8.6 leaves it open): a human-like gait the iCub
//! can actually track. Winter's stride asks for several times the iCub's joint
//! torques (`human_pd_rc` peaks at 2.6 kN m at the stance ankle against a 37 N m
//! limit), so the reference is slowed down (time scaling: stride period `T`)
//! and shrunk (amplitude scaling `a` of every joint angle) until the
//! second-order PD with repetitive control tracks it within the limits.
//!
//! A trial runs `human_icub_rc` (periodic boundary smoothing, no jump where
//! the stride repeats; PD structure (c) with the pre-compensator, linearised
//! at the scaled stride's mean pose; repetitive control with beta = 1; start at
//! rest) with amplitude `a` and period `T`, and ideal motors (no clipping, so
//! the peaks are the commands), for `strides` strides. It is *feasible* when,
//! after the first `warmup` strides, every joint's peak torque is within its
//! limit and the last stride's RMS tracking error is below `max_rms_error_rad`.
//! [`fastest_feasible_period`] bisects on `T` at fixed `a`, assuming that a
//! slower stride never needs more torque (the inertial part falls as `1/T²`,
//! the gravity part does not change).

use crate::gait::human::{BoundarySmoothing, HumanGait};
use crate::io::scenario::{ControllerSpec, GaitSpec, Scenario, ScenarioError};
use crate::record::NullRecorder;

/// Why a gait search cannot run.
#[derive(Debug, thiserror::Error)]
pub enum GaitSearchError {
    #[error("gait search: `{field}` = {value} is invalid ({expected})")]
    Criteria { field: &'static str, value: f64, expected: &'static str },
    #[error("gait search: {0}")]
    Scenario(#[from] ScenarioError),
}

/// What a trial must meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criteria {
    pub strides: usize,
    /// Strides excluded from the torque check.
    pub warmup: usize,
    /// Largest RMS tracking error over the last stride, all joints (rad).
    pub max_rms_error_rad: f64,
}

impl Default for Criteria {
    /// 6 strides, none of warm-up (the start from rest included), 1 mrad RMS.
    fn default() -> Self {
        Criteria { strides: 6, warmup: 0, max_rms_error_rad: 0.001 }
    }
}

/// One trial of a scaled gait.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitTrial {
    pub amplitude: f64,
    pub period_s: f64,
    /// Peak |torque| per joint after the warm-up (N m).
    pub peak_torque_nm: [f64; 6],
    /// Largest peak / limit over the joints with a limit.
    pub worst_torque_ratio: f64,
    /// RMS error of the last stride, all joints (rad).
    pub last_rms_error_rad: f64,
    pub completed: bool,
    pub feasible: bool,
}

/// The scenario of a trial: `human_icub_rc` with the gait scaled, ideal motors.
pub fn scaled_scenario(amplitude: f64, period_s: f64, strides: usize) -> Result<Scenario, ScenarioError> {
    let mut s = Scenario::builtin("human_icub_rc")?;
    s.name = format!("human_scaled_a{amplitude}_T{period_s}");
    s.sim.duration_s = period_s * strides as f64;
    s.sim.saturate_torques = false;
    let options = match &mut s.gait {
        GaitSpec::Human(o) => {
            o.amplitude_scale = amplitude;
            o.period_s = Some(period_s);
            o.boundary = BoundarySmoothing::Periodic { window_s: 0.1 };
            o.clone()
        }
        _ => return Err(not_as_built("a human gait")),
    };
    // The PD's linearisation pose: the scaled stride's mean.
    let gait =
        HumanGait::winter(options).map_err(|e| ScenarioError::Gait { scenario: s.name.clone(), source: e.into() })?;
    let samples = gait.joint_samples();
    let mean = samples.iter().fold(icub_dynamics::nalgebra::Vector6::zeros(), |a, q| a + q) / samples.len() as f64;
    match &mut s.controller {
        ControllerSpec::SecondOrderPd(p) => p.q0_rad = mean.into(),
        _ => return Err(not_as_built("a second-order PD")),
    }
    Ok(s)
}

fn not_as_built(needs: &'static str) -> ScenarioError {
    ScenarioError::NotAsBuilt { scenario: "human_icub_rc".into(), user: "the gait search", needs }
}

/// Runs one trial.
pub fn try_gait(amplitude: f64, period_s: f64, c: &Criteria) -> Result<GaitTrial, GaitSearchError> {
    if c.strides <= c.warmup {
        return Err(GaitSearchError::Criteria {
            field: "strides",
            value: c.strides as f64,
            expected: "more strides than warm-up strides",
        });
    }
    let s = scaled_scenario(amplitude, period_s, c.strides)?;
    let r = s.run_report(None, &mut NullRecorder)?;
    let periods = &r.tracking.periods;
    let mut peak = [0.0_f64; 6];
    for p in periods.iter().skip(c.warmup) {
        for (j, v) in peak.iter_mut().enumerate() {
            *v = v.max(p.peak_torque_nm[j]);
        }
    }
    let limits = r.summary.joints.torque_limit_nm;
    let worst = (0..6).filter_map(|j| limits[j].map(|l| peak[j] / l)).fold(0.0, f64::max);
    let last_rms = periods.iter().rev().find(|p| p.complete).map_or(f64::INFINITY, |p| p.rms_error_total_rad);
    let completed = r.summary.outcome == crate::record::Outcome::Completed;
    let feasible = completed && periods.len() > c.warmup && worst <= 1.0 && last_rms <= c.max_rms_error_rad;
    Ok(GaitTrial {
        amplitude,
        period_s,
        peak_torque_nm: peak,
        worst_torque_ratio: worst,
        last_rms_error_rad: last_rms,
        completed,
        feasible,
    })
}

/// The shortest feasible stride period in `[t_min_s, t_max_s]` at `amplitude`,
/// to within `tol_s` (bisection), with every trial made; `None` when even
/// `t_max_s` is infeasible.
pub fn fastest_feasible_period(
    amplitude: f64,
    t_min_s: f64,
    t_max_s: f64,
    tol_s: f64,
    c: &Criteria,
) -> Result<(Option<GaitTrial>, Vec<GaitTrial>), GaitSearchError> {
    let mut trials = Vec::new();
    let slow = try_gait(amplitude, t_max_s, c)?;
    trials.push(slow.clone());
    if !slow.feasible {
        return Ok((None, trials));
    }
    let fast = try_gait(amplitude, t_min_s, c)?;
    trials.push(fast.clone());
    if fast.feasible {
        return Ok((Some(fast), trials));
    }
    let (mut lo, mut hi, mut best) = (t_min_s, t_max_s, slow);
    while hi - lo > tol_s {
        // Whole milliseconds: the stride is resampled at the 1 kHz control rate.
        let mid = (0.5 * (lo + hi) * 1000.0).round() / 1000.0;
        if mid <= lo || mid >= hi {
            break;
        }
        let t = try_gait(amplitude, mid, c)?;
        trials.push(t.clone());
        if t.feasible {
            hi = mid;
            best = t;
        } else {
            lo = mid;
        }
    }
    Ok((Some(best), trials))
}
