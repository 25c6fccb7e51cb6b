//! The hybrid walking plant you can hold and step (report section 6,
//! Figure 5): single support, an instantaneous impact when the swing foot
//! lands, relabelling.
//!
//! A [`Simulator`] owns the changing state of one run of a constant
//! [`Model`] (MuJoCo's model/data split): the joint state, the time, the
//! steps taken, the stance ankle's place in the world, the outcome.
//! [`Simulator::step`] advances one control period under a held torque
//! (zero-order hold): at the period's start it computes `q̈`, the ground
//! reaction and the posture from one trigonometry pass ([`Instant`]) and
//! checks the contact and the falls; it then integrates `substeps` steps of
//! RK4 or semi-implicit Euler. Within a step the switching surface (swing-ankle
//! height crossing zero downward, in front of the stance ankle) is located
//! by root finding on the step fraction to within `event_tolerance_s`; the
//! impact map is applied there and the step finishes from the relabelled
//! state. Contact is checked at every control instant: the stance foot must
//! be pressed down, inside its friction cone, with its centre of pressure on
//! the sole ([`super::contact`]).
//!
//! A closed loop that samples its controller again at a touchdown, in the new
//! labelling (as [`crate::run`] does: the torque commanded for the old stance
//! leg means nothing to the relabelled one, and holding it for the rest of the
//! period pulls the barely lifting rear foot back onto the ground; robots do
//! the same with a foot-contact switch) drives the two halves of a period
//! itself: [`Simulator::begin_period`], then [`Simulator::advance`] until the
//! period ends, with a new torque after each [`Advance::Touchdown`].
//!
//! Nothing allocates per period.

use icub_dynamics::nalgebra::{Vector2, Vector6};
use icub_dynamics::{ImpactInfo, ImpactValidity, Model, Posture};

use super::contact::{Guard, contact_outcome, fallen, guard};
use super::{Plant, SimError, SimOptions, State, integrate, saturate};
use crate::record::{ImpactEvent, Outcome};

/// The plant at the start of a control period, under the period's torque:
/// what a recorder samples at that instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    /// Time of the instant (s).
    pub t_s: f64,
    /// Joint accelerations under the period's torque (rad/s^2), (6 × 1).
    pub qdd: Vector6<f64>,
    /// Ground reaction on the stance foot, `(x, z)` (N); zero in pinned runs.
    pub ground_reaction_n: Vector2<f64>,
    /// Centre of pressure forward of the stance ankle (m); `None` if unloaded or pinned.
    pub cop_m: Option<f64>,
    /// Joint positions and whole-robot COM in the stance-ankle frame (m).
    pub posture: Posture,
}

/// What [`Simulator::begin_period`] found at the period's start.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// The period can run; the instant is worth recording.
    Ready(Instant),
    /// The contact failed or the robot fell at this instant: record it, the run is over.
    Fails(Instant, Outcome),
    /// The state or the torque ran away: nothing to record, the run is over.
    Diverged,
}

/// How far [`Simulator::advance`] got. Returned by value, once per call: the
/// touchdown's event stays on the stack.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Advance {
    /// The control period is over.
    PeriodEnd,
    /// The swing foot landed. If [`ImpactEvent::validity`] is valid the legs are
    /// relabelled and the period goes on at the next `advance` (with a new torque
    /// if the caller likes); otherwise the run is over.
    Touchdown(ImpactEvent),
    /// The run is over inside the period (diverged, or a fall).
    Ended(Outcome),
}

/// What one [`Simulator::step`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct StepEvent {
    /// Time at the end of the step (s): one control period later, or where the run ended.
    pub t_s: f64,
    /// The touchdown inside the period, if the swing foot landed.
    pub impact: Option<ImpactEvent>,
    /// Which joints' commands exceeded their torque limits.
    pub saturated: [bool; 6],
    /// `None` while the run goes on; how it ended otherwise.
    pub outcome: Option<Outcome>,
}

/// The control period in progress between `begin_period` and its end.
#[derive(Clone, Copy, Debug)]
struct Period {
    /// Substeps done.
    substep: u32,
    /// `q̈` at the period's start, RK4's first stage of the first substep.
    first_stage: Option<Vector6<f64>>,
    /// Swing-ankle position at the start of the next substep.
    swing_start: Vector2<f64>,
    /// After a touchdown: what is left of its substep (s).
    resume_s: Option<f64>,
}

/// Why integration stopped inside a control period.
enum Stop {
    Diverged,
    Fell(String),
}

/// One substep's result, on the stack (no allocation at a touchdown).
#[allow(clippy::large_enum_variant)]
enum Substep {
    /// The state after the substep and its swing-ankle position.
    Free(State<6>, Vector2<f64>),
    Impact(Touchdown),
}

struct Touchdown {
    minus: State<6>,
    plus: State<6>,
    info: ImpactInfo,
    frac: f64,
}

/// The hybrid plant of one run: see the module docs.
#[derive(Clone, Debug)]
pub struct Simulator {
    model: Model,
    options: SimOptions,
    limits: [Option<f64>; 6],
    /// Heel and toe of the sole, forward of the ankle (m).
    sole: (f64, f64),
    /// Height of the sole below the ankle (m, negative).
    ground_z: f64,
    x: State<6>,
    /// Control periods completed.
    periods: u64,
    steps: usize,
    t_step_s: f64,
    stance_x_m: f64,
    rear_contact: bool,
    outcome: Option<Outcome>,
    instant: Option<Instant>,
    period: Option<Period>,
}

impl Simulator {
    /// A run of `model` from `(q0, qd0)` (the first step's stance-leg
    /// coordinates, rad and rad/s) with `options` (validated here).
    pub fn new(model: Model, options: SimOptions, q0: Vector6<f64>, qd0: Vector6<f64>) -> Result<Self, SimError> {
        options.validate()?;
        let foot = &model.params().foot;
        let mut sim = Simulator {
            limits: model.torque_limits(),
            sole: (-foot.sole_back_m, foot.sole_front_m),
            ground_z: -foot.ankle_height_m,
            model,
            options,
            x: State { q: q0, qd: qd0 },
            periods: 0,
            steps: 0,
            t_step_s: 0.0,
            stance_x_m: 0.0,
            rear_contact: false,
            outcome: None,
            instant: None,
            period: None,
        };
        sim.reset(q0, qd0)?;
        Ok(sim)
    }

    /// Back to time 0 at `(q0, qd0)` (rad, rad/s): no steps, the stance ankle at the world origin.
    pub fn reset(&mut self, q0: Vector6<f64>, qd0: Vector6<f64>) -> Result<(), SimError> {
        if q0.iter().any(|x| !x.is_finite()) {
            return Err(SimError::NonFiniteInitialState { field: "q0" });
        }
        if qd0.iter().any(|x| !x.is_finite()) {
            return Err(SimError::NonFiniteInitialState { field: "qd0" });
        }
        self.x = State { q: q0, qd: qd0 };
        self.periods = 0;
        self.steps = 0;
        self.t_step_s = 0.0;
        self.stance_x_m = 0.0;
        self.rear_contact = false;
        self.outcome = None;
        self.instant = None;
        self.period = None;
        Ok(())
    }

    /// One control period under the command `cmd` (N m), clipped at the torque
    /// limits if the options say so and held through the period, a touchdown
    /// included. An error only for a run that is already over ([`Simulator::reset`] it).
    pub fn step(&mut self, cmd: &Vector6<f64>) -> Result<StepEvent, SimError> {
        self.step_switching(cmd, cmd)
    }

    /// [`Simulator::step`] with `cmd` held until a touchdown and `after_touchdown`
    /// (N m, also clipped) for the rest of the period: what a closed loop that
    /// samples its controller again at the touchdown applies (the logged
    /// [`ImpactEvent::tau_after_nm`] replays it).
    pub fn step_switching(
        &mut self,
        cmd: &Vector6<f64>,
        after_touchdown: &Vector6<f64>,
    ) -> Result<StepEvent, SimError> {
        let (mut tau, saturated) = self.saturate(cmd);
        let mut event = StepEvent { t_s: self.t_s(), impact: None, saturated, outcome: None };
        match self.begin_period(&tau)? {
            Start::Ready(_) => {}
            Start::Fails(_, outcome) => return Ok(StepEvent { outcome: Some(outcome), ..event }),
            Start::Diverged => return Ok(StepEvent { outcome: Some(Outcome::Diverged), ..event }),
        }
        loop {
            match self.advance(&tau)? {
                Advance::PeriodEnd => break,
                Advance::Ended(outcome) => {
                    event.outcome = Some(outcome);
                    break;
                }
                Advance::Touchdown(mut e) => {
                    if e.validity != ImpactValidity::Valid {
                        e.tau_after_nm = Vector6::repeat(f64::NAN);
                        event.impact = Some(e);
                        event.outcome = self.outcome.clone();
                        break;
                    }
                    tau = self.saturate(after_touchdown).0;
                    e.tau_after_nm = tau;
                    event.impact = Some(e);
                }
            }
        }
        event.t_s = self.t_s();
        Ok(event)
    }

    /// The command clipped at the joints' torque limits (when the options clip)
    /// and which joints exceeded them.
    pub fn saturate(&self, cmd: &Vector6<f64>) -> (Vector6<f64>, [bool; 6]) {
        saturate(cmd, &self.limits, self.options.saturate_torques)
    }

    /// The gait says both feet are meant to be on the ground now (a double
    /// support): the rear foot may rest on the ground behind the stance foot
    /// without counting as a fall, to [`super::contact::DOUBLE_SUPPORT_DEPTH_M`].
    pub fn set_double_support(&mut self, rear_foot_rests: bool) {
        self.rear_contact = rear_foot_rests;
    }

    /// Starts a control period under the applied torque `tau` (N m): the
    /// runaway check, then `q̈`, the ground reaction and the posture at this
    /// instant, then the contact and fall checks. An error if the run is over or
    /// a period is already in progress.
    pub fn begin_period(&mut self, tau: &Vector6<f64>) -> Result<Start, SimError> {
        self.check_running()?;
        if self.period.is_some() {
            return Err(SimError::PeriodInProgress { t_s: self.t_s() });
        }
        if tau.iter().any(|v| !v.is_finite()) || self.x.is_runaway() {
            return Ok(self.diverged_at_start());
        }
        // q̈ (also RK4's first stage), the ground reaction and the posture share one trigonometry.
        let Ok((qdd, grf, posture)) = self.model.sample_terms(&self.x.q, &self.x.qd, tau) else {
            return Ok(self.diverged_at_start());
        };
        let ground = self.options.ground;
        let (ground_reaction_n, cop_m) =
            if ground { (grf, self.model.centre_of_pressure(tau[0], &grf)) } else { (Vector2::zeros(), None) };
        let instant = Instant { t_s: self.t_s(), qdd, ground_reaction_n, cop_m, posture };
        self.instant = Some(instant);
        let failure = if ground {
            contact_outcome(ground_reaction_n, cop_m, self.sole, self.options.friction_coefficient).or_else(|| {
                fallen(&posture, self.options.min_com_height_m, self.ground_z, self.rear_contact)
                    .map(|reason| Outcome::Fell { reason })
            })
        } else {
            None
        };
        if let Some(outcome) = failure {
            self.outcome = Some(outcome.clone());
            return Ok(Start::Fails(instant, outcome));
        }
        self.period =
            Some(Period { substep: 0, first_stage: Some(qdd), swing_start: posture.joints[5], resume_s: None });
        Ok(Start::Ready(instant))
    }

    /// Integrates the period begun by [`Simulator::begin_period`] under `tau`
    /// (N m) until it ends or the swing foot lands. After a valid touchdown, call
    /// again (with the same or a new torque) to finish the period.
    pub fn advance(&mut self, tau: &Vector6<f64>) -> Result<Advance, SimError> {
        self.check_running()?;
        let Some(mut p) = self.period.take() else {
            return Err(SimError::NoPeriod { t_s: self.t_s() });
        };
        if let Some(rest) = p.resume_s.take() {
            // Finish the touchdown's substep from the relabelled state.
            if rest > 0.0 {
                let next = integrate(&self.model, self.options.integrator, &self.x, tau, rest, None);
                self.t_step_s = rest;
                match next {
                    Some(next) => self.x = next,
                    None => return Ok(self.end(Outcome::Diverged)),
                }
                p.swing_start = self.model.swing_ankle(&self.x.q);
            }
            p.substep += 1;
        }
        let h = self.options.substep_s();
        while p.substep < self.options.substeps {
            match self.substep(tau, h, p.first_stage.take(), p.swing_start) {
                Err(Stop::Diverged) => return Ok(self.end(Outcome::Diverged)),
                Err(Stop::Fell(reason)) => return Ok(self.end(Outcome::Fell { reason })),
                Ok(Substep::Free(next, swing_end)) => {
                    self.x = next;
                    p.swing_start = swing_end;
                    self.t_step_s += h;
                    p.substep += 1;
                }
                Ok(Substep::Impact(td)) => return Ok(self.touchdown(td, p, h)),
            }
        }
        self.periods += 1;
        Ok(Advance::PeriodEnd)
    }

    /// Applies a located touchdown: the event, then the relabelled state (valid) or the end (not).
    fn touchdown(&mut self, td: Touchdown, mut p: Period, h: f64) -> Advance {
        let Touchdown { minus, plus, info, frac } = td;
        let validity = info.validity(self.options.friction_coefficient);
        let event = ImpactEvent {
            // The period's start, the substeps before this one, and the fraction of this one.
            t_s: self.t_s() + (p.substep as f64 + frac) * h,
            step: self.steps,
            q_minus: minus.q,
            qd_minus: minus.qd,
            q_plus: plus.q,
            qd_plus: plus.qd,
            impulse_ns: info.impulse_ns,
            step_length_m: info.step_m.x,
            kinetic_before_j: info.kinetic_before_j,
            kinetic_after_j: info.kinetic_after_j,
            validity,
            tau_after_nm: Vector6::repeat(f64::NAN),
            q_ref_after_rad: Vector6::repeat(f64::NAN),
            qd_ref_after_rad_s: Vector6::repeat(f64::NAN),
            qdd_ref_after_rad_s2: Vector6::repeat(f64::NAN),
        };
        if validity != ImpactValidity::Valid {
            self.x = minus;
            self.outcome = Some(Outcome::ImpactInvalid { validity });
            // The period is over, cut short.
            self.periods += 1;
            return Advance::Touchdown(event);
        }
        self.stance_x_m += info.step_m.x;
        self.steps += 1;
        self.x = plus;
        self.t_step_s = 0.0;
        p.resume_s = Some((1.0 - frac) * h);
        self.period = Some(p);
        Advance::Touchdown(event)
    }

    fn check_running(&self) -> Result<(), SimError> {
        match &self.outcome {
            None => Ok(()),
            Some(o) => Err(SimError::RunEnded { t_s: self.t_s(), outcome: o.name() }),
        }
    }

    /// The run ends inside the period, which is over, cut short.
    fn end(&mut self, outcome: Outcome) -> Advance {
        self.outcome = Some(outcome.clone());
        self.periods += 1;
        Advance::Ended(outcome)
    }

    /// The run ends at the period's start: the period never ran.
    fn diverged_at_start(&mut self) -> Start {
        self.outcome = Some(Outcome::Diverged);
        Start::Diverged
    }

    /// Integrates one substep of length `h` from the current state (swing ankle at
    /// `p0`), stopping at the switching surface if it is crossed; `first_stage` is
    /// `q̈` at the start when already known.
    fn substep(
        &self,
        tau: &Vector6<f64>,
        h: f64,
        first_stage: Option<Vector6<f64>>,
        p0: Vector2<f64>,
    ) -> Result<Substep, Stop> {
        let (model, o, x0) = (&self.model, &self.options, &self.x);
        let x1 = integrate(model, o.integrator, x0, tau, h, first_stage).ok_or(Stop::Diverged)?;
        let p1 = model.swing_ankle(&x1.q);
        if !o.ground {
            return Ok(Substep::Free(x1, p1));
        }
        match guard(p0, p1) {
            Guard::Clear => Ok(Substep::Free(x1, p1)),
            // The rear foot resting on the ground in a double support.
            Guard::BehindStance if self.rear_contact => Ok(Substep::Free(x1, p1)),
            Guard::BehindStance => Err(Stop::Fell(format!(
                "swing ankle reached the ground at x = {:.4} m, not in front of the stance ankle",
                p1.x
            ))),
            Guard::Touchdown => {
                let frac = self.locate_touchdown(tau, h, (p0.y, p1.y), first_stage)?;
                let minus = integrate(model, o.integrator, x0, tau, frac * h, first_stage).ok_or(Stop::Diverged)?;
                let (q_plus, qd_plus, info) = model.impact(&minus.q, &minus.qd).map_err(|_| Stop::Diverged)?;
                Ok(Substep::Impact(Touchdown { minus, plus: State { q: q_plus, qd: qd_plus }, info, frac }))
            }
        }
    }

    /// Finds the step fraction at which the swing ankle height crosses zero, by the
    /// Illinois variant of regula falsi on `z(frac)`, each evaluation an integration
    /// from the substep start. Stops when the bracket is below the time tolerance.
    fn locate_touchdown(
        &self,
        tau: &Vector6<f64>,
        h: f64,
        (z0, z1): (f64, f64),
        first_stage: Option<Vector6<f64>>,
    ) -> Result<f64, Stop> {
        let (mut a, mut b, mut za, mut zb) = (0.0, 1.0, z0, z1);
        if zb == 0.0 {
            return Ok(1.0);
        }
        let tol = self.options.event_tolerance_s / h;
        let mut side = 0i8;
        for _ in 0..200 {
            if (b - a) <= tol {
                break;
            }
            let c = (a * zb - b * za) / (zb - za);
            let c = if c.is_finite() && c > a && c < b { c } else { 0.5 * (a + b) };
            let xc = integrate(&self.model, self.options.integrator, &self.x, tau, c * h, first_stage)
                .ok_or(Stop::Diverged)?;
            let zc = self.model.swing_ankle(&xc.q).y;
            if zc > 0.0 {
                a = c;
                za = zc;
                if side == 1 {
                    zb *= 0.5;
                }
                side = 1;
            } else {
                b = c;
                zb = zc;
                if side == -1 {
                    za *= 0.5;
                }
                side = -1;
            }
            if zc == 0.0 {
                return Ok(c);
            }
        }
        // b is always on or below the surface: the impact happens there.
        Ok(b)
    }

    /// The constant model of the run.
    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn options(&self) -> &SimOptions {
        &self.options
    }

    /// Time (s): the start of the current control period, `periods · dt_control_s`.
    /// A run that ended inside a period counts that period.
    pub fn t_s(&self) -> f64 {
        self.periods as f64 * self.options.dt_control_s
    }

    /// Control periods completed (a period the run ended in counts).
    pub fn periods(&self) -> u64 {
        self.periods
    }

    /// The time the run has reached (s): [`Simulator::t_s`], or the end of the
    /// period in progress if a caller stops inside one (after a touchdown).
    pub fn time_reached_s(&self) -> f64 {
        (self.periods + self.period.is_some() as u64) as f64 * self.options.dt_control_s
    }

    /// Joint angles (rad) and rates (rad/s) in the current stance-leg labelling.
    pub fn state(&self) -> &State<6> {
        &self.x
    }

    /// Steps taken: valid impacts so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Time since the current step began (s).
    pub fn t_step_s(&self) -> f64 {
        self.t_step_s
    }

    /// World x of the stance ankle (m): the distance walked.
    pub fn stance_ankle_x_m(&self) -> f64 {
        self.stance_x_m
    }

    /// The start of the current (or last) control period, once one has begun.
    pub fn instant(&self) -> Option<&Instant> {
        self.instant.as_ref()
    }

    /// The ground reaction on the stance foot at the start of the last period
    /// (N, `(x, z)`; zero before the first period and in pinned runs).
    pub fn ground_reaction_n(&self) -> Vector2<f64> {
        self.instant.map_or(Vector2::zeros(), |i| i.ground_reaction_n)
    }

    /// The centre of pressure at the start of the last period (m forward of the
    /// stance ankle; `None` if unloaded, pinned, or before the first period).
    pub fn cop_m(&self) -> Option<f64> {
        self.instant.and_then(|i| i.cop_m)
    }

    /// `None` while the run goes on; how it ended otherwise.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.outcome.as_ref()
    }
}
