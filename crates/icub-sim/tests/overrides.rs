//! A caller's controller and reference in a scenario run
//! ([`Scenario::build_with`]): the built-in computed torque given from outside
//! reproduces `walk_pd`; `walk_pd`'s recorded reference as per-step tables walks
//! its twelve steps again; a controller that fails ends the run with
//! `ControllerFailed`, its samples up to there kept.

use icub_dynamics::nalgebra::Vector6;
use icub_sim::Measurement;
use icub_sim::control::{Controller, JointPd};
use icub_sim::gait::{GaitStart, RefSample, Table, TableReference};
use icub_sim::io::scenario::{Overrides, Scenario};
use icub_sim::record::{MemoryRecorder, Outcome};

fn run(name: &str, overrides: Overrides) -> MemoryRecorder {
    let sc = Scenario::builtin(name).unwrap();
    let mut rec = MemoryRecorder::default();
    Scenario::run_built(sc.build_with(None, overrides).unwrap(), &mut rec).unwrap();
    rec
}

#[test]
fn a_controller_given_from_outside_is_the_one_run() {
    let own = run("walk_pd", Overrides::default());
    let model = Scenario::builtin("walk_pd").unwrap().model(None).unwrap();
    let controller: Box<dyn Controller> = Box::new(JointPd::computed_torque(model, 30.0, 1.0));
    let given = run("walk_pd", Overrides { controller: Some(controller), gait: None });
    assert_eq!(own.samples, given.samples);
    assert_eq!(own.impacts.len(), 12);
    assert_eq!(own.summary, given.summary);
}

/// `walk_pd`'s recorded reference (angles, rates and accelerations at each
/// period, and at each touchdown from its event) as one table per step on the
/// step clock: the quintic Hermite meets every recorded sample, so the walk is the same. With the accelerations
/// differenced instead (second order, as numpy's gradient) it is close, not equal.
#[test]
fn walk_pds_recorded_reference_per_step_walks_its_steps_again() {
    let own = run("walk_pd", Overrides::default());
    for differenced in [false, true] {
        let mut tables = Vec::new();
        for k in 0..=own.impacts.len() {
            let rows: Vec<_> = own.samples.iter().filter(|s| s.step == k).collect();
            let mut t: Vec<f64> = rows.iter().map(|s| s.plane.t_step_s).collect();
            let mut q: Vec<Vector6<f64>> = rows.iter().map(|s| s.q_ref).collect();
            let mut qd: Vec<Vector6<f64>> = rows.iter().map(|s| s.qd_ref).collect();
            let mut qdd = if differenced { gradient(&t, &qd) } else { rows.iter().map(|s| s.qdd_ref).collect() };
            // The reference at the step's start, given to the controller at the touchdown.
            if let Some(e) = k.checked_sub(1).map(|i| &own.impacts[i])
                && !differenced
            {
                t.insert(0, 0.0);
                q.insert(0, e.q_ref_after_rad);
                qd.insert(0, e.qd_ref_after_rad_s);
                qdd.insert(0, e.qdd_ref_after_rad_s2);
            }
            tables.push(Table { t_s: t, q, qd: Some(qd), qdd: Some(qdd), periodic: false });
        }
        let reference = TableReference::per_step(tables).unwrap();
        let (q0, qd0) = (own.samples[0].q, own.samples[0].qd);
        let gait = GaitStart { reference: Box::new(reference), q0, qd0 };
        let mut sc = Scenario::builtin("walk_pd").unwrap();
        (sc.initial.q0, sc.initial.qd0) = (Some(q0.into()), Some(qd0.into()));
        let mut rec = MemoryRecorder::default();
        Scenario::run_built(sc.build_with(None, Overrides { controller: None, gait: Some(gait) }).unwrap(), &mut rec)
            .unwrap();
        assert_eq!(rec.summary.as_ref().unwrap().outcome, Outcome::Completed);
        assert_eq!((rec.samples.len(), rec.impacts.len()), (own.samples.len(), 12));
        let dq = rec.samples.iter().zip(&own.samples).map(|(a, b)| (a.q - b.q).amax()).fold(0.0, f64::max);
        let dt = rec.impacts.iter().zip(&own.impacts).map(|(a, b)| (a.t_s - b.t_s).abs()).fold(0.0, f64::max);
        println!("recorded reference, differenced accelerations {differenced}: angles {dq:e} rad, touchdowns {dt:e} s");
        if differenced {
            assert!(dq < 2e-5 && dt < 1e-5, "angles {dq:e} rad, touchdowns {dt:e} s");
        } else {
            assert!(dq < 1e-11 && dt < 1e-11, "angles {dq:e} rad, touchdowns {dt:e} s");
        }
    }
}

/// Second-order finite differences on any grid, one-sided at the ends (numpy.gradient, edge_order=2).
fn gradient(t: &[f64], y: &[Vector6<f64>]) -> Vec<Vector6<f64>> {
    let n = t.len();
    let three = |i: usize, a: usize| {
        // The derivative at t[i] of the parabola through rows a, a+1, a+2.
        let (x0, x1, x2) = (t[a] - t[i], t[a + 1] - t[i], t[a + 2] - t[i]);
        let w0 = (x1 + x2) / ((x0 - x1) * (x0 - x2));
        let w1 = (x0 + x2) / ((x1 - x0) * (x1 - x2));
        let w2 = (x0 + x1) / ((x2 - x0) * (x2 - x1));
        -(y[a] * w0 + y[a + 1] * w1 + y[a + 2] * w2)
    };
    (0..n).map(|i| three(i, i.saturating_sub(1).min(n - 3))).collect()
}

/// Fails in the period at `fail_at_s`, like a Python controller that raised.
struct FailsAt {
    fail_at_s: f64,
    failure: Option<String>,
}

impl Controller for FailsAt {
    fn update(&mut self, t_s: f64, _: &Measurement, _: &RefSample) -> Vector6<f64> {
        if t_s >= self.fail_at_s {
            self.failure = Some(format!("gave up at {t_s} s"));
        }
        Vector6::zeros()
    }
    fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }
}

#[test]
fn a_failing_controller_ends_the_run_keeping_what_came_before() {
    let controller = Box::new(FailsAt { fail_at_s: 0.1, failure: None });
    let rec = run("hold_pinned", Overrides { controller: Some(controller), gait: None });
    let summary = rec.summary.unwrap();
    assert_eq!(summary.outcome, Outcome::ControllerFailed { message: "gave up at 0.1 s".into() });
    assert_eq!(summary.outcome.name(), "controller_failed");
    assert_eq!(rec.samples.len(), 100);
    assert!((summary.duration_s - 0.1).abs() < 1e-12);
}
