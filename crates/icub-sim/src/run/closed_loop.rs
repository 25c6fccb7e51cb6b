//! The closed loop of a run: every control period the gait gives the
//! reference, the controller its torque (clipped at the limits), the
//! [`Simulator`] steps the plant, and the recorder takes the sample; at a
//! touchdown the controller hears of the relabelling and is sampled again in
//! the new labelling (see [`crate::engine::simulator`]). Another plane can step
//! on the same clock ([`CoupledPlane`]: the frontal plane of a two-plane run).

use icub_dynamics::nalgebra::{Vector2, Vector6};
use icub_dynamics::{ImpactValidity, Model};

use crate::analysis::balance;
use crate::control::{Controller, Measurement};
use crate::engine::{Advance, Instant, Plant, SimError, SimOptions, Simulator, Start};
use crate::gait::{RefSample, Reference};
use crate::record::{Contact, ImpactEvent, JointStats, LogError, Outcome, Recorder, Sample, Summary};

/// Another plane of the robot stepped on the walking plane's clock: once per
/// control period, right after the walking plane's sample is recorded, and told
/// of every touchdown ([`crate::run::frontal`], the report's independent planes).
pub trait CoupledPlane {
    /// Advances one control period from the walking plane's sample `s`, recording
    /// its own; an outcome ends the whole run.
    fn tick(&mut self, s: &Sample, recorder: &mut dyn Recorder) -> Result<Option<Outcome>, SimError>;
    /// The walking plane's swing foot has landed; `e` is the recorded event.
    fn touchdown(&mut self, e: &ImpactEvent);
    /// The run is over at `t_s` (s), before the summary is recorded.
    fn finish(&mut self, t_s: f64, recorder: &mut dyn Recorder) -> Result<(), SimError>;
}

/// Runs one simulation of `plant_model` from `(q0, qd0)` (the first step's
/// stance-leg coordinates, rad and rad/s) and returns its summary. The run
/// ends cleanly on any [`Outcome`]; only invalid options or a failing recorder
/// are errors.
pub fn simulate(
    plant_model: &Model,
    options: &SimOptions,
    reference: &mut dyn Reference,
    controller: &mut dyn Controller,
    q0: Vector6<f64>,
    qd0: Vector6<f64>,
    recorder: &mut dyn Recorder,
) -> Result<Summary, SimError> {
    let sim = Simulator::new(plant_model.clone(), *options, q0, qd0)?;
    ClosedLoop::new(sim, reference, controller).run(recorder)
}

/// A gait, a controller and the plant, with the run's statistics.
pub struct ClosedLoop<'a> {
    sim: Simulator,
    reference: &'a mut dyn Reference,
    controller: &'a mut dyn Controller,
    coupled: Option<&'a mut dyn CoupledPlane>,
    stats: JointStats<6>,
    min_margin: Option<f64>,
    /// Both feet's CoMs at their true offsets shift the whole-robot COG by this (m).
    feet_offset_x_m: f64,
    impacts: Vec<ImpactEvent>,
}

fn recorded(t_s: f64) -> impl FnOnce(LogError) -> SimError {
    move |source| SimError::Recorder { t_s, source }
}

impl<'a> ClosedLoop<'a> {
    /// The loop of `reference` and `controller` around `sim`.
    pub fn new(sim: Simulator, reference: &'a mut dyn Reference, controller: &'a mut dyn Controller) -> Self {
        let foot = &sim.model().params().foot;
        let feet_offset_x_m = 2.0 * foot.mass_kg * foot.com_forward_m / sim.model().total_mass_kg();
        ClosedLoop {
            sim,
            reference,
            controller,
            coupled: None,
            stats: JointStats::default(),
            min_margin: None,
            feet_offset_x_m,
            impacts: Vec::new(),
        }
    }

    /// Steps `plane` on this loop's clock.
    pub fn with_coupled(mut self, plane: &'a mut dyn CoupledPlane) -> Self {
        self.coupled = Some(plane);
        self
    }

    /// Runs to the options' duration (or step count, or an outcome), feeding `recorder`.
    pub fn run(mut self, recorder: &mut dyn Recorder) -> Result<Summary, SimError> {
        let periods = self.sim.options().control_periods();
        let sim = &self.sim;
        let mut outcome = match self.reference.begin_step(sim.model(), 0, &sim.state().q, &sim.state().qd) {
            Ok(()) => None,
            Err(e) => Some(Outcome::ReferenceFailed { message: e.to_string() }),
        };
        while outcome.is_none() && self.sim.periods() < periods {
            outcome = self.period(recorder)?;
        }
        self.finish(outcome.unwrap_or(Outcome::Completed), recorder)
    }

    /// One control period: reference, command, the plant's instant, the sample, the
    /// coupled plane, the statistics, then the integration. An outcome ends the run.
    fn period(&mut self, recorder: &mut dyn Recorder) -> Result<Option<Outcome>, SimError> {
        let (t, t_step) = (self.sim.t_s(), self.sim.t_step_s());
        let r = match self.reference.sample_at(t, t_step) {
            Ok(r) => r,
            Err(e) => return Ok(Some(Outcome::ReferenceFailed { message: e.to_string() })),
        };
        let y = Measurement { q: self.sim.state().q, qd: self.sim.state().qd };
        let cmd = self.controller.update(t, &y, &r);
        if let Some(failed) = self.controller_failed() {
            return Ok(Some(failed));
        }
        let (tau, saturated) = self.sim.saturate(&cmd);
        self.controller.applied(&tau);
        self.stats.add_torque(&cmd);
        self.stats.add_saturation(&saturated);
        self.sim.set_double_support(self.reference.double_support(t_step));
        let (instant, failure) = match self.sim.begin_period(&tau)? {
            Start::Ready(i) => (i, None),
            Start::Fails(i, outcome) => (i, Some(outcome)),
            Start::Diverged => return Ok(Some(Outcome::Diverged)),
        };
        let sample = self.sample(&y, &r, tau, saturated, &instant);
        recorder.sample(&sample).map_err(recorded(t))?;
        self.stats.count();
        if let Some(plane) = self.coupled.as_deref_mut()
            && let Some(outcome) = plane.tick(&sample, recorder)?
        {
            return Ok(Some(outcome));
        }
        self.stats.add_error(&(r.q - y.q));
        if self.sim.options().ground {
            let (m, _) = balance::margin(self.sim.model(), instant.posture.com_m.x + self.feet_offset_x_m);
            self.min_margin = Some(self.min_margin.map_or(m, |old: f64| old.min(m)));
        }
        if failure.is_some() {
            return Ok(failure);
        }
        self.integrate(tau, recorder)
    }

    /// The sample of the period's start.
    fn sample(
        &self,
        y: &Measurement,
        r: &RefSample,
        tau: Vector6<f64>,
        saturated: [bool; 6],
        instant: &Instant,
    ) -> Sample {
        let stance_x = self.sim.stance_ankle_x_m();
        Sample {
            t_s: instant.t_s,
            step: self.sim.steps(),
            q: y.q,
            qd: y.qd,
            q_ref: r.q,
            qd_ref: r.qd,
            qdd_ref: r.qdd,
            tau,
            saturated,
            plane: Contact {
                t_step_s: self.sim.t_step_s(),
                com_world_m: instant.posture.com_m + Vector2::new(stance_x, 0.0),
                ground_reaction_n: instant.ground_reaction_n,
                cop_m: instant.cop_m,
                stance_ankle_x_m: stance_x,
            },
        }
    }

    /// Integrates the period to its end, sampling the controller again at a touchdown.
    fn integrate(&mut self, mut tau: Vector6<f64>, recorder: &mut dyn Recorder) -> Result<Option<Outcome>, SimError> {
        loop {
            let mut e = match self.sim.advance(&tau)? {
                Advance::PeriodEnd => return Ok(None),
                Advance::Ended(outcome) => return Ok(Some(outcome)),
                Advance::Touchdown(e) => e,
            };
            // The controller and the gait in the new labelling first: the event records
            // the torque held after it.
            let next = if e.validity == ImpactValidity::Valid { Some(self.touchdown(&e)) } else { None };
            if let Some(Ok((new_tau, r))) = next {
                (e.tau_after_nm, e.q_ref_after_rad, e.qd_ref_after_rad_s, e.qdd_ref_after_rad_s2) =
                    (new_tau, r.q, r.qd, r.qdd);
            }
            recorder.impact(&e).map_err(recorded(e.t_s))?;
            self.impacts.push(e);
            match next {
                None => return Ok(Some(Outcome::ImpactInvalid { validity: e.validity })),
                Some(Err(outcome)) => return Ok(Some(outcome)),
                Some(Ok((new_tau, _))) => tau = new_tau,
            }
            if let Some(plane) = self.coupled.as_deref_mut() {
                plane.touchdown(&e);
            }
            let max_steps = self.sim.options().max_steps;
            if max_steps > 0 && self.sim.steps() >= max_steps {
                return Ok(Some(Outcome::Completed));
            }
        }
    }

    /// The controller and the gait in the new labelling; the torque for the rest of the period.
    fn touchdown(&mut self, e: &ImpactEvent) -> Result<(Vector6<f64>, RefSample), Outcome> {
        let before = Measurement { q: e.q_minus, qd: e.qd_minus };
        let after = Measurement { q: e.q_plus, qd: e.qd_plus };
        self.controller.on_impact(&before, &after);
        let r = self
            .reference
            .begin_step(self.sim.model(), self.sim.steps(), &e.q_plus, &e.qd_plus)
            .and_then(|_| self.reference.sample_at(e.t_s, 0.0))
            .map_err(|err| Outcome::ReferenceFailed { message: err.to_string() })?;
        let cmd = self.controller.update(e.t_s, &after, &r);
        self.controller_failed().map_or(Ok((self.sim.saturate(&cmd).0, r)), Err)
    }

    /// The outcome of a controller that failed in its last call.
    fn controller_failed(&self) -> Option<Outcome> {
        self.controller.failure().map(|m| Outcome::ControllerFailed { message: m.to_string() })
    }

    /// The summary, recorded after the coupled plane's totals.
    fn finish(mut self, outcome: Outcome, recorder: &mut dyn Recorder) -> Result<Summary, SimError> {
        let t = self.sim.time_reached_s();
        let s = &self.stats;
        let summary = Summary {
            outcome,
            duration_s: t,
            steps: self.sim.steps(),
            impacts: std::mem::take(&mut self.impacts),
            joints: s.totals(self.sim.model().torque_limits()),
            min_balance_margin_m: self.min_margin,
            distance_m: self.sim.stance_ankle_x_m(),
        };
        if let Some(plane) = self.coupled {
            plane.finish(t, recorder)?;
        }
        recorder.finish(&summary).map_err(recorded(t))?;
        Ok(summary)
    }
}
