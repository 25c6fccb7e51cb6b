//! The stepping engine from the outside: a [`Simulator`] driven by a
//! hand-written loop (the public API only) reproduces the built-in runs bit
//! for bit, a plain `step` loop reproduces the pinned runs, misuse is an error
//! that says what to do, and a step allocates nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use icub_dynamics::ImpactValidity;
use icub_dynamics::nalgebra::{Vector2, Vector6};
use icub_sim::engine::{Advance, SimError, Simulator, Start};
use icub_sim::io::scenario::{Built, Scenario};
use icub_sim::record::{Contact, ImpactEvent, LateralSample, MemoryRecorder, Recorder, Sample};
use icub_sim::run::CoupledPlane;
use icub_sim::{Measurement, SimOptions};

/// Counts the allocations of each thread (tests run on threads of their own).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn built(name: &str) -> Built {
    Scenario::builtin(name).unwrap().build(None).unwrap()
}

/// What the scenario's own run records.
fn reference_run(name: &str) -> MemoryRecorder {
    let mut rec = MemoryRecorder::default();
    Scenario::builtin(name).unwrap().run(None, &mut rec).unwrap();
    rec
}

/// A user's loop: sample the gait, command, clip, step the plant's period in two
/// halves so the controller is sampled again at a touchdown, record. Returns the
/// samples, lateral samples and impacts it saw.
fn hand_loop(b: Built) -> (Vec<Sample>, Vec<LateralSample>, Vec<ImpactEvent>) {
    let Built { plant, sim: options, mut reference, mut controller, q0, qd0, mut lateral, .. } = b;
    let mut sim = Simulator::new(plant, options, q0, qd0).unwrap();
    let mut rec = MemoryRecorder::default();
    let mut impacts = Vec::new();
    let periods = options.control_periods();
    reference.begin_step(sim.model(), 0, &q0, &qd0).unwrap();
    'run: while sim.periods() < periods {
        let (t, t_step) = (sim.t_s(), sim.t_step_s());
        let r = reference.sample(t_step).unwrap();
        let y = Measurement { q: sim.state().q, qd: sim.state().qd };
        let (mut tau, saturated) = sim.saturate(&controller.update(t, &y, &r));
        controller.applied(&tau);
        sim.set_double_support(reference.double_support(t_step));
        let (instant, failed) = match sim.begin_period(&tau).unwrap() {
            Start::Ready(i) => (i, false),
            Start::Fails(i, _) => (i, true),
            Start::Diverged => break,
        };
        let x = sim.stance_ankle_x_m();
        let s = Sample {
            t_s: t,
            step: sim.steps(),
            q: y.q,
            qd: y.qd,
            q_ref: r.q,
            qd_ref: r.qd,
            qdd_ref: r.qdd,
            tau,
            saturated,
            plane: Contact {
                t_step_s: t_step,
                com_world_m: instant.posture.com_m + Vector2::new(x, 0.0),
                ground_reaction_n: instant.ground_reaction_n,
                cop_m: instant.cop_m,
                stance_ankle_x_m: x,
            },
        };
        rec.sample(&s).unwrap();
        if let Some(l) = lateral.as_mut() {
            assert!(l.tick(&s, &mut rec).unwrap().is_none(), "the lateral plane runs to the end");
        }
        if failed {
            break;
        }
        loop {
            match sim.advance(&tau).unwrap() {
                Advance::PeriodEnd => break,
                Advance::Ended(_) => break 'run,
                Advance::Touchdown(mut e) => {
                    if e.validity != ImpactValidity::Valid {
                        impacts.push(e);
                        break 'run;
                    }
                    let after = Measurement { q: e.q_plus, qd: e.qd_plus };
                    controller.on_impact(&Measurement { q: e.q_minus, qd: e.qd_minus }, &after);
                    reference.begin_step(sim.model(), sim.steps(), &e.q_plus, &e.qd_plus).unwrap();
                    let r = reference.sample(0.0).unwrap();
                    tau = sim.saturate(&controller.update(e.t_s, &after, &r)).0;
                    e.tau_after_nm = tau;
                    (e.q_ref_after_rad, e.qd_ref_after_rad_s, e.qdd_ref_after_rad_s2) = (r.q, r.qd, r.qdd);
                    impacts.push(e);
                    if options.max_steps > 0 && sim.steps() >= options.max_steps {
                        break 'run;
                    }
                }
            }
        }
    }
    (rec.samples, rec.lateral, impacts)
}

#[test]
fn a_hand_written_loop_reproduces_walk_pd_bit_for_bit() {
    let want = reference_run("walk_pd");
    let (samples, lateral, impacts) = hand_loop(built("walk_pd"));
    assert_eq!(samples.len(), 10_000);
    assert_eq!(impacts.len(), 12, "twelve steps");
    assert!(lateral.is_empty());
    assert!(samples == want.samples, "every sample equal, bit for bit");
    assert!(impacts == want.impacts, "every impact equal, bit for bit");
}

#[test]
fn a_hand_written_loop_reproduces_static_walk_both_planes_bit_for_bit() {
    let want = reference_run("static_walk_both_planes");
    let (samples, lateral, impacts) = hand_loop(built("static_walk_both_planes"));
    assert!(samples.len() > 40_000);
    assert_eq!(impacts.len(), 3);
    assert_eq!(samples.len(), want.samples.len());
    if let Some(k) = (0..samples.len()).find(|&k| samples[k] != want.samples[k]) {
        panic!("sample {k} differs:\n{:?}\n{:?}", samples[k], want.samples[k]);
    }
    assert!(samples == want.samples, "every sagittal sample equal, bit for bit");
    assert!(lateral == want.lateral, "every lateral sample equal, bit for bit");
    assert!(impacts == want.impacts);
}

/// Pinned runs have no touchdown: the plain `step` holding the controller's torque
/// through the period is the whole loop.
#[test]
fn plain_steps_reproduce_the_pinned_human_gait_run() {
    let want = reference_run("human_pd");
    let Built { plant, sim: options, mut reference, mut controller, q0, qd0, .. } = built("human_pd");
    let mut sim = Simulator::new(plant, options, q0, qd0).unwrap();
    reference.begin_step(sim.model(), 0, &q0, &qd0).unwrap();
    let mut n = 0;
    while sim.periods() < options.control_periods() {
        let r = reference.sample(sim.t_step_s()).unwrap();
        let y = Measurement { q: sim.state().q, qd: sim.state().qd };
        let cmd = controller.update(sim.t_s(), &y, &r);
        let w = &want.samples[n];
        let (tau, saturated) = sim.saturate(&cmd);
        assert_eq!((w.q, w.qd, w.tau, w.saturated), (y.q, y.qd, tau, saturated), "sample {n}");
        controller.applied(&tau);
        let e = sim.step(&cmd).unwrap();
        assert!(e.outcome.is_none() && e.impact.is_none());
        assert_eq!(sim.ground_reaction_n(), Vector2::zeros(), "pinned: no ground");
        n += 1;
    }
    assert_eq!(n, want.samples.len());
}

#[test]
fn stepping_a_finished_run_is_an_error_until_reset() {
    // Limp on the ground: the robot falls within a second.
    let model = icub_dynamics::Model::icub();
    let q0 = Vector6::new(0.05, -0.1, 0.05, 0.0, 0.2, -0.3);
    let mut sim = Simulator::new(model, SimOptions::default(), q0, Vector6::zeros()).unwrap();
    let mut ended = None;
    for _ in 0..2000 {
        let e = sim.step(&Vector6::zeros()).unwrap();
        if let Some(o) = e.outcome {
            ended = Some(o);
            break;
        }
    }
    let outcome = ended.expect("a limp robot does not stand");
    assert_eq!(sim.outcome(), Some(&outcome));
    let err = sim.step(&Vector6::zeros()).unwrap_err();
    assert!(matches!(err, SimError::RunEnded { .. }), "{err}");
    assert!(err.to_string().contains("reset"), "the error says what to do: {err}");
    sim.reset(q0, Vector6::zeros()).unwrap();
    assert_eq!((sim.t_s(), sim.steps(), sim.stance_ankle_x_m()), (0.0, 0, 0.0));
    assert!(sim.step(&Vector6::zeros()).unwrap().outcome.is_none());
}

#[test]
fn misuse_of_the_period_calls_and_bad_states_are_named() {
    let model = icub_dynamics::Model::icub();
    let mut sim = Simulator::new(model.clone(), SimOptions::default(), Vector6::zeros(), Vector6::zeros()).unwrap();
    assert!(matches!(sim.advance(&Vector6::zeros()), Err(SimError::NoPeriod { .. })));
    let g = model.gravity(&Vector6::zeros());
    assert!(matches!(sim.begin_period(&g), Ok(Start::Ready(_))));
    assert!(matches!(sim.begin_period(&g), Err(SimError::PeriodInProgress { .. })));
    assert!(matches!(sim.advance(&g), Ok(Advance::PeriodEnd)));
    let mut q = Vector6::zeros();
    q[2] = f64::NAN;
    let err = sim.reset(q, Vector6::zeros()).unwrap_err();
    assert!(err.to_string().contains("q0"), "{err}");
    let bad = SimOptions { substeps: 0, ..SimOptions::default() };
    let err = Simulator::new(model, bad, Vector6::zeros(), Vector6::zeros()).unwrap_err();
    assert!(err.to_string().contains("substeps"), "{err}");
}

#[test]
fn a_control_period_allocates_nothing() {
    // Walking on the ground with its touchdowns: walk_pd's controller and gait, the plain
    // step after the first period (the gait re-plans at each touchdown, not per period).
    let Built { plant, sim: options, mut reference, mut controller, q0, qd0, .. } = built("walk_pd");
    let mut sim = Simulator::new(plant, options, q0, qd0).unwrap();
    reference.begin_step(sim.model(), 0, &q0, &qd0).unwrap();
    let mut impacts = 0;
    let before = ALLOCATIONS.with(Cell::get);
    for _ in 0..3000 {
        let r = reference.sample(sim.t_step_s()).unwrap();
        let y = Measurement { q: sim.state().q, qd: sim.state().qd };
        let cmd = controller.update(sim.t_s(), &y, &r);
        let e = sim.step(&cmd).unwrap();
        assert!(e.outcome.is_none());
        if let Some(e) = e.impact {
            impacts += 1;
            let after = Measurement { q: e.q_plus, qd: e.qd_plus };
            controller.on_impact(&Measurement { q: e.q_minus, qd: e.qd_minus }, &after);
            reference.begin_step(sim.model(), sim.steps(), &e.q_plus, &e.qd_plus).unwrap();
        }
    }
    let allocated = ALLOCATIONS.with(Cell::get) - before;
    assert!(impacts >= 3, "{impacts} touchdowns in 3 s");
    assert_eq!(allocated, 0, "allocations in 3000 control periods with {impacts} touchdowns");
}
