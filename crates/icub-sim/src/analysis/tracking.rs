//! Tracking statistics of a run against a periodic reference (report section
//! 8.5): the RMS error of every period, the mean and peak torque per joint, and
//! the phase lag of the actual angles behind the reference (Figure 19).
//!
//! [`TrackingStats`] is a [`Recorder`]: run it beside the log and call
//! [`TrackingStats::report`] at the end. It keeps one period of samples for
//! the lag (none for a reference without a period), so its memory does not
//! grow with the run.

use icub_dynamics::nalgebra::Vector6;

use crate::record::{JointStats, LogError, Recorder, Sample};

/// One period of the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct PeriodStats {
    /// Start of the period (s).
    pub t_start_s: f64,
    /// RMS of `q_ref − q` per joint over the period (rad).
    pub rms_error_rad: Vector6<f64>,
    /// RMS over the period and all joints, `sqrt(mean_k ‖e(k)‖² / 6)` (rad).
    pub rms_error_total_rad: f64,
    /// Largest |applied torque| per joint in the period (N m).
    pub peak_torque_nm: Vector6<f64>,
    /// Whether the period ran to its end (the last one may be cut short).
    pub complete: bool,
}

/// What [`TrackingStats`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingReport {
    /// The period the statistics are cut at (s); `None`: the whole run is one period.
    pub period_s: Option<f64>,
    pub periods: Vec<PeriodStats>,
    /// Mean |applied torque| per joint over the run (N m).
    pub mean_abs_torque_nm: Vector6<f64>,
    /// Largest |applied torque| per joint over the run (N m).
    pub peak_torque_nm: Vector6<f64>,
    /// Delay of each joint's actual angle behind its reference over the last
    /// complete period (s): the shift in `[−T/4, T/4]` (at most ±0.25 s) that
    /// maximises their circular cross-correlation (zero mean), at the sample
    /// period. `None` for a reference without a period, or before a period is complete.
    pub phase_lag_s: Option<Vector6<f64>>,
    /// RMS error per joint over the last complete period after removing the
    /// lag, `q(t + lag)` against `q_ref(t)` (rad): what is left when a phase
    /// shift is acceptable.
    pub rms_error_lag_removed_rad: Option<Vector6<f64>>,
}

/// Accumulates [`TrackingReport`] sample by sample.
#[derive(Clone, Debug)]
pub struct TrackingStats {
    period_s: Option<f64>,
    dt_s: f64,
    periods: Vec<PeriodStats>,
    /// The period in progress and the whole run.
    current_stats: JointStats<6>,
    run: JointStats<6>,
    /// This period's samples (q, q_ref) and the last complete period's.
    current: Vec<(Vector6<f64>, Vector6<f64>)>,
    last_complete: Vec<(Vector6<f64>, Vector6<f64>)>,
}

impl TrackingStats {
    /// Statistics cut at `period_s` (s; `None`: one period), sampled every `dt_s` (s).
    pub fn new(period_s: Option<f64>, dt_s: f64) -> TrackingStats {
        TrackingStats {
            period_s: period_s.filter(|p| p.is_finite() && *p > 0.0),
            dt_s,
            periods: Vec::new(),
            current_stats: JointStats::default(),
            run: JointStats::default(),
            current: Vec::new(),
            last_complete: Vec::new(),
        }
    }

    fn samples_per_period(&self) -> Option<usize> {
        self.period_s.map(|p| ((p / self.dt_s).round() as usize).max(1))
    }

    fn close_period(&mut self, complete: bool) {
        let c = &self.current_stats;
        if c.samples() == 0 {
            return;
        }
        let per = self.samples_per_period().unwrap_or(usize::MAX);
        let index = self.periods.len();
        let t_start_s = index as f64 * self.period_s.unwrap_or(0.0);
        self.periods.push(PeriodStats {
            t_start_s: if per == usize::MAX { 0.0 } else { t_start_s },
            rms_error_rad: c.rms_error(),
            rms_error_total_rad: c.rms_error_total(),
            peak_torque_nm: c.peak_torque(),
            complete,
        });
        if complete {
            // Keep both buffers' capacity: no allocation per period.
            std::mem::swap(&mut self.last_complete, &mut self.current);
        }
        self.current.clear();
        self.current_stats = JointStats::default();
    }

    /// The statistics so far (the period in progress included, as incomplete).
    pub fn report(&self) -> TrackingReport {
        let mut s = self.clone();
        s.close_period(s.period_s.is_none());
        let lag = lag_analysis(&s.last_complete, s.dt_s);
        TrackingReport {
            period_s: s.period_s,
            periods: s.periods,
            mean_abs_torque_nm: s.run.mean_abs_torque(),
            peak_torque_nm: s.run.peak_torque(),
            phase_lag_s: lag.map(|l| l.0),
            rms_error_lag_removed_rad: lag.map(|l| l.1),
        }
    }
}

impl Recorder for TrackingStats {
    fn sample(&mut self, s: &Sample) -> Result<(), LogError> {
        let e = s.q_ref - s.q;
        for stats in [&mut self.current_stats, &mut self.run] {
            stats.count();
            stats.add_error(&e);
            stats.add_torque(&s.tau);
        }
        if self.period_s.is_some() {
            // One period is kept for the lag; without a period there is no lag to find.
            self.current.push((s.q, s.q_ref));
        }
        if self.samples_per_period().is_some_and(|per| self.current_stats.samples() >= per) {
            self.close_period(true);
        }
        Ok(())
    }
}

/// Per joint: the delay (s) of `q` behind `q_ref` that maximises their circular
/// cross-correlation over one period, and the RMS error once it is removed.
fn lag_analysis(period: &[(Vector6<f64>, Vector6<f64>)], dt_s: f64) -> Option<(Vector6<f64>, Vector6<f64>)> {
    let n = period.len();
    if n < 8 {
        return None;
    }
    let mut lag = Vector6::zeros();
    let mut rms = Vector6::zeros();
    for j in 0..6 {
        let q: Vec<f64> = period.iter().map(|s| s.0[j]).collect();
        let r: Vec<f64> = period.iter().map(|s| s.1[j]).collect();
        let (mq, mr) = (q.iter().sum::<f64>() / n as f64, r.iter().sum::<f64>() / n as f64);
        let max_shift = (n / 4).min((0.25 / dt_s).round() as usize);
        let (mut best, mut best_corr) = (0_usize, f64::NEG_INFINITY);
        for d in 0..=max_shift.min(n - 1) {
            for shift in [d, (n - d) % n] {
                // corr(d) = Σ_t (r(t) − mr)(q(t + d) − mq): q lags r by d samples.
                let c: f64 = (0..n).map(|t| (r[t] - mr) * (q[(t + shift) % n] - mq)).sum();
                if c > best_corr {
                    best_corr = c;
                    best = shift;
                }
            }
        }
        let signed = if best > n / 2 { best as f64 - n as f64 } else { best as f64 };
        lag[j] = signed * dt_s;
        rms[j] = ((0..n).map(|t| (r[t] - q[(t + best) % n]).powi(2)).sum::<f64>() / n as f64).sqrt();
    }
    Some((lag, rms))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Contact;

    fn sample(t: f64, q: Vector6<f64>, q_ref: Vector6<f64>, tau: f64) -> Sample {
        Sample {
            t_s: t,
            step: 0,
            q,
            qd: Vector6::zeros(),
            q_ref,
            qd_ref: Vector6::zeros(),
            qdd_ref: Vector6::zeros(),
            tau: Vector6::from_element(tau),
            saturated: [false; 6],
            plane: Contact {
                t_step_s: t,
                com_world_m: Default::default(),
                ground_reaction_n: Default::default(),
                cop_m: None,
                stance_ankle_x_m: 0.0,
            },
        }
    }

    #[test]
    fn finds_a_known_delay_and_the_period_errors() {
        let dt = 1e-3;
        let period = 0.5;
        let delay = 0.023;
        let mut stats = TrackingStats::new(Some(period), dt);
        for k in 0..1250 {
            let t = k as f64 * dt;
            let w = 2.0 * std::f64::consts::PI / period;
            let r = Vector6::from_fn(|j, _| (w * t + j as f64).sin() * 0.3 + 0.1 * (2.0 * w * t).cos());
            let q =
                Vector6::from_fn(|j, _| (w * (t - delay) + j as f64).sin() * 0.3 + 0.1 * (2.0 * w * (t - delay)).cos());
            stats.sample(&sample(t, q, r, if k == 700 { -9.0 } else { 1.0 })).unwrap();
        }
        let rep = stats.report();
        assert_eq!(rep.periods.len(), 3);
        assert!(rep.periods[0].complete && rep.periods[1].complete && !rep.periods[2].complete);
        assert!((rep.periods[1].t_start_s - 0.5).abs() < 1e-12);
        let lag = rep.phase_lag_s.unwrap();
        assert!(lag.iter().all(|l| (l - delay).abs() < 0.6e-3), "{lag}");
        assert!(rep.rms_error_lag_removed_rad.unwrap().max() < 1e-2);
        assert!(rep.periods[1].rms_error_total_rad > 0.05);
        assert_eq!(rep.periods[1].peak_torque_nm[0], 9.0);
        assert_eq!(rep.peak_torque_nm[3], 9.0);
        assert!((rep.mean_abs_torque_nm[0] - (1249.0 + 9.0) / 1250.0).abs() < 1e-12);
    }
}
