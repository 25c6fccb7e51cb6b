//! The frontal plane of a two-plane run, a [`CoupledPlane`] of the walking
//! plane's loop: its own plant, loop and reference, stepping on one clock
//! (report 7.1: independent MIMO loops per plane), made of the same parts as
//! the walking plane: a [`PinnedPlant`] of the lateral model, the section 7
//! [`LateralLqr`] (a [`Controller<4>`]), torque [`saturate`], [`JointStats`],
//! and a [`LateralSample`].
//!
//! At every control instant, after the sagittal sample: the lateral stance leg
//! changes if the weight shift has crossed mid double support
//! ([`WeightShift`]), the lateral loop computes its torque (clipped at the
//! limits, counted), the support polygon and the COM margins are evaluated
//! (COM x from the sagittal plane, y from the lateral one), the swing-foot
//! loops advance, and the lateral model is integrated over the period by RK4
//! under the held torque. Nothing flows back to the sagittal plane: the two
//! models are the report's independent projections, and the coupling they
//! ignore (knee flexion shortening the frontal projection of the legs) is
//! measured as [`Support::leg_shortening_m`] and its first-order effect on
//! the lateral COM.

use icub_dynamics::nalgebra::{SVector, Vector2, Vector4};
use icub_dynamics::planar_tree::PlanarTree;
use icub_dynamics::{LateralModel, Model, lateral_relabel};

use super::closed_loop::CoupledPlane;
use crate::analysis::support::{Footprint, Margins, Sole, margins};
use crate::control::observer_lqr::LateralLqr;
use crate::control::swing_foot::{
    BaseMotion, FootBody, FootSample, FootState, SwingFootDesign, SwingFootError, SwingFootLoop,
};
use crate::control::{Controller, Measurement};
use crate::engine::{PinnedPlant, Plant, SimError, State, saturate};
use crate::gait::WeightShift;
use crate::record::{ImpactEvent, JointStats, LateralSample, LateralSummary, Outcome, Recorder, Sample, Support};

/// The lateral co-simulation; build with [`LateralPlane::new`].
pub struct LateralPlane {
    plant: PinnedPlant<4, LateralModel>,
    sagittal: Model,
    /// The lateral model with legs 1 mm shorter, for the decoupling sensitivity.
    short_legs: LateralModel,
    shift: WeightShift,
    ctrl: LateralLqr,
    saturate: bool,
    limits: [Option<f64>; 4],
    sole: Sole,
    /// Both feet's true CoM offsets shift the sagittal COM by this (m).
    feet_offset_x_m: f64,
    /// World y of the lateral stance ankle (m) and the sign of lateral +y in the world.
    stance_y_m: f64,
    y_sign: f64,
    lateral_step: usize,
    relabelled_in: Option<usize>,
    /// The swing foot's pitch (sagittal) and roll (lateral) level loops.
    pitch_loop: SwingFootLoop,
    roll_loop: SwingFootLoop,
    joints: JointStats<4>,
    support: SupportStats,
    failure: Option<String>,
}

/// The frontal plane's totals besides its joints'.
struct SupportStats {
    min_x: f64,
    min_y: f64,
    min_polygon: f64,
    min_single: f64,
    min_double: f64,
    max_shortening: [f64; 2],
    max_com_y_error: f64,
    rear_ankle: [f64; 2],
    max_foot: [f64; 2],
    peak_ankle: [f64; 2],
}

impl Default for SupportStats {
    fn default() -> Self {
        SupportStats {
            min_x: f64::INFINITY,
            min_y: f64::INFINITY,
            min_polygon: f64::INFINITY,
            min_single: f64::INFINITY,
            min_double: f64::INFINITY,
            max_shortening: [0.0; 2],
            max_com_y_error: 0.0,
            rear_ankle: [f64::INFINITY, f64::NEG_INFINITY],
            max_foot: [0.0; 2],
            peak_ankle: [0.0; 2],
        }
    }
}

const LEG_DELTA_M: f64 = 1e-3;

/// Why the frontal plane cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum FrontalError {
    #[error("parameters: {0}")]
    Params(#[from] icub_dynamics::ParamError),
    #[error("swing foot: {0}")]
    SwingFoot(#[from] SwingFootError),
}

impl LateralPlane {
    /// The lateral plane of a walk on the sagittal `sagittal` model, starting upright
    /// at rest (`phi = 0`, COM midway between the feet), at control period `dt_s`,
    /// with the swing-foot loops of `foot` (its `dt_s` and torque limits are set here).
    pub fn new(
        model: LateralModel,
        sagittal: &Model,
        shift: WeightShift,
        ctrl: LateralLqr,
        foot: SwingFootDesign,
        dt_s: f64,
        saturate: bool,
    ) -> Result<Self, FrontalError> {
        let mut short = model.params().clone();
        short.leg.length_m -= LEG_DELTA_M;
        let short_legs = LateralModel::new(short)?;
        let design =
            |limit: Option<f64>| SwingFootDesign { dt_s, torque_limit_nm: limit.unwrap_or(f64::INFINITY), ..foot };
        let pitch_design = design(sagittal.params().joints.torque_limit_nm.stance_ankle);
        let roll_design = design(model.params().joints.torque_limit_nm.swing_ankle_roll);
        let pitch_loop = SwingFootLoop::new(FootBody::sagittal(sagittal.params())?, pitch_design)?;
        let roll_loop = SwingFootLoop::new(FootBody::lateral_swing(model.params())?, roll_design)?;
        let (p, sf) = (model.params(), &sagittal.params().foot);
        let sole = Sole {
            front_m: sf.sole_front_m,
            back_m: sf.sole_back_m,
            inner_m: p.foot.sole_inner_m,
            outer_m: p.foot.sole_outer_m,
        };
        Ok(LateralPlane {
            limits: model.torque_limits(),
            feet_offset_x_m: 2.0 * sf.mass_kg * sf.com_forward_m / sagittal.total_mass_kg(),
            plant: PinnedPlant::new(model, dt_s, Vector4::zeros()),
            sagittal: sagittal.clone(),
            short_legs,
            shift,
            ctrl,
            saturate,
            sole,
            stance_y_m: 0.0,
            y_sign: 1.0,
            lateral_step: 0,
            relabelled_in: None,
            pitch_loop,
            roll_loop,
            joints: JointStats::default(),
            support: SupportStats::default(),
            failure: None,
        })
    }

    /// The lateral totals so far.
    pub fn summary(&self) -> LateralSummary {
        let (j, s) = (&self.joints, &self.support);
        LateralSummary {
            failure: self.failure.clone(),
            joints: j.totals(self.limits),
            relabellings: self.lateral_step,
            min_margin_x_m: s.min_x,
            min_margin_y_m: s.min_y,
            min_margin_m: s.min_polygon,
            min_margin_single_m: s.min_single,
            min_margin_double_m: s.min_double,
            max_foot_pitch_rad: s.max_foot[0],
            max_foot_roll_rad: s.max_foot[1],
            peak_ankle_torque_nm: s.peak_ankle,
            ankle_torque_limit_nm: self.plant.model().params().joints.torque_limit_nm.swing_ankle_roll,
            max_leg_shortening_m: s.max_shortening,
            max_com_y_error_m: s.max_com_y_error,
            rear_ankle_height_m: s.rear_ankle,
        }
    }

    /// The weight shift this plane follows.
    pub fn weight_shift(&self) -> &WeightShift {
        &self.shift
    }

    /// One period of both swing-foot loops from the two planes' swing-ankle motion.
    fn feet(&mut self, s: &Sample, tau: &Vector4<f64>) -> Result<(FootSample, FootSample), String> {
        let sag = &self.sagittal;
        let qdd = sag.forward_dynamics(&s.q, &s.qd, &s.tau).map_err(|e| format!("swing foot pitch: {e}"))?;
        let pitch = shank_motion(sag.tree(), &s.q, &s.qd, &qdd, 5, sag.swing_ankle_acceleration(&s.q, &s.qd, &qdd));
        let (lat, x) = (self.plant.model(), self.plant.state());
        let phidd = lat.forward_dynamics(&x.q, &x.qd, tau).map_err(|e| format!("swing foot roll: {e}"))?;
        let roll = shank_motion(lat.tree(), &x.q, &x.qd, &phidd, 3, lat.swing_ankle_acceleration(&x.q, &x.qd, &phidd));
        let fp = self.pitch_loop.step(&pitch).map_err(|e| format!("swing foot pitch: {e}"))?;
        let fr = self.roll_loop.step(&roll).map_err(|e| format!("swing foot roll: {e}"))?;
        Ok((fp, fr))
    }

    /// Changes the lateral stance leg (mid double support).
    fn relabel(&mut self) {
        let before = *self.plant.state();
        let ankle = self.plant.model().swing_ankle(&before.q);
        self.stance_y_m += self.y_sign * ankle.x;
        self.y_sign = -self.y_sign;
        let after = State { q: lateral_relabel(&before.q), qd: lateral_relabel(&before.qd) };
        self.plant.set_state(after);
        self.ctrl.on_impact(&Measurement { q: before.q, qd: before.qd }, &Measurement { q: after.q, qd: after.qd });
        self.lateral_step += 1;
    }

    /// The two ankles in the world (foot 0 first) and the COM margins over the feet on the ground.
    fn footprints(
        &self,
        s: &Sample,
        lateral_swing_y: f64,
        com_xy: Vector2<f64>,
        double: bool,
    ) -> ([Vector2<f64>; 2], Margins) {
        // Feet by identity: foot 0 is the first stance foot of both planes.
        let sag_stance = s.step % 2;
        let lat_stance = self.lateral_step % 2;
        let swing_x = self.sagittal.swing_ankle(&s.q).x;
        let stance_x = s.plane.stance_ankle_x_m;
        let pos = |id: usize| {
            let x = if id == sag_stance { stance_x } else { stance_x + swing_x };
            let y = if id == lat_stance { self.stance_y_m } else { self.stance_y_m + self.y_sign * lateral_swing_y };
            Vector2::new(x, y)
        };
        let (p0, p1) = (pos(0), pos(1));
        let out0 = if p0.y >= p1.y { 1.0 } else { -1.0 };
        let f0 = Footprint { ankle_m: p0, outward_y: out0 };
        let f1 = Footprint { ankle_m: p1, outward_y: -out0 };
        let stance = if sag_stance == 0 { f0 } else { f1 };
        let m = if double { margins(&[f0, f1], &self.sole, com_xy) } else { margins(&[stance], &self.sole, com_xy) };
        ([p0, p1], m)
    }

    /// The support, decoupling and swing-foot part of this instant's sample
    /// (the swing-foot loops advance) with the decoupling's lateral COM error (m) and
    /// the rear ankle's height (m), or why the swing foot failed.
    fn support_sample(&mut self, s: &Sample, tau: &Vector4<f64>) -> Result<(Support, [f64; 2]), String> {
        let phi = self.plant.state().q;
        let posture = self.plant.model().posture(&phi);
        let com_lat = posture.com_m;
        let com_world =
            [s.plane.com_world_m.x + self.feet_offset_x_m, self.stance_y_m + self.y_sign * com_lat.x, com_lat.y];
        let double = self.shift.in_double_support(s.plane.t_step_s);
        let (feet, m) = self.footprints(s, posture.joints[4].x, Vector2::new(com_world[0], com_world[1]), double);

        // The decoupling: the legs' vertical extent in the sagittal plane against the
        // lateral model's straight legs, and the first-order lateral COM shift it causes.
        let joints = self.sagittal.joint_positions(&s.q);
        let leg = self.plant.model().params().leg.length_m;
        let shortening = [leg - joints[2].y, leg - (joints[2].y - joints[5].y)];
        let sensitivity = (self.short_legs.com(&phi).x - com_lat.x) / LEG_DELTA_M;
        let com_y_error = (sensitivity * shortening[0]).abs();

        // The swing-foot loops, on each plane's swing-ankle motion. On the ground (double
        // support) the sole is flat: the foot is held level and the loop starts from there.
        let (pitch, roll) = if double {
            let level = FootState::default();
            self.pitch_loop.reset(level).and_then(|_| self.roll_loop.reset(level)).map_err(|e| e.to_string())?;
            (None, None)
        } else {
            let (p, r) = self.feet(s, tau)?;
            (Some(p), Some(r))
        };
        let support = Support {
            com_world_m: com_world,
            double_support: double,
            feet_m: [[feet[0].x, feet[0].y], [feet[1].x, feet[1].y]],
            margin_x_m: m.x_m,
            margin_y_m: m.y_m,
            margin_m: m.polygon_m,
            foot_pitch_rad: pitch.map_or(0.0, |f| f.angle_from_level_rad),
            foot_roll_rad: roll.map_or(0.0, |f| f.angle_from_level_rad),
            ankle_pitch_torque_nm: pitch.map_or(0.0, |f| f.torque_nm),
            ankle_roll_torque_nm: roll.map_or(0.0, |f| f.torque_nm),
            leg_shortening_m: shortening,
        };
        Ok((support, [com_y_error, joints[5].y]))
    }

    /// A failure of the frontal plane: remembered, and the run's outcome.
    fn fail(&mut self, reason: String) -> Option<Outcome> {
        self.failure = Some(reason.clone());
        Some(Outcome::LateralFailed { reason })
    }
}

/// The motion of a plane's swing shank (link `link` of its tree), the base a
/// swing-foot loop stands on, from the joints' state and accelerations.
fn shank_motion<const N: usize>(
    tree: &PlanarTree<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
    link: usize,
    ankle_acc_m_s2: Vector2<f64>,
) -> BaseMotion {
    BaseMotion {
        ankle_acc_m_s2,
        shank_angle_rad: tree.trig(q).a[link],
        shank_rate_rad_s: tree.abs_rates(qd)[link],
        shank_acc_rad_s2: tree.map(qdd)[link],
    }
}

impl SupportStats {
    fn add(&mut self, s: &Support, com_y_error: f64, rear_ankle_z: f64) {
        self.min_x = self.min_x.min(s.margin_x_m);
        self.min_y = self.min_y.min(s.margin_y_m);
        self.min_polygon = self.min_polygon.min(s.margin_m);
        if s.double_support {
            self.min_double = self.min_double.min(s.margin_m);
            self.rear_ankle = [self.rear_ankle[0].min(rear_ankle_z), self.rear_ankle[1].max(rear_ankle_z)];
        } else {
            self.min_single = self.min_single.min(s.margin_m);
            // Off the ground the swing foot's loops ran.
            self.max_foot = [self.max_foot[0].max(s.foot_pitch_rad.abs()), self.max_foot[1].max(s.foot_roll_rad.abs())];
            self.peak_ankle = [
                self.peak_ankle[0].max(s.ankle_pitch_torque_nm.abs()),
                self.peak_ankle[1].max(s.ankle_roll_torque_nm.abs()),
            ];
        }
        for (m, v) in self.max_shortening.iter_mut().zip(s.leg_shortening_m) {
            *m = m.max(v);
        }
        self.max_com_y_error = self.max_com_y_error.max(com_y_error);
    }
}

impl CoupledPlane for LateralPlane {
    fn tick(&mut self, s: &Sample, recorder: &mut dyn Recorder) -> Result<Option<Outcome>, SimError> {
        if self.failure.is_some() {
            return Ok(None);
        }
        if let Some(t) = self.shift.relabel_time_s(s.step)
            && s.plane.t_step_s >= t
            && self.relabelled_in != Some(s.step)
        {
            self.relabel();
            self.relabelled_in = Some(s.step);
        }
        let r = self.shift.sample(s.step, s.plane.t_step_s, self.relabelled_in == Some(s.step));
        let x = *self.plant.state();
        let y = Measurement { q: x.q, qd: x.qd };
        let cmd = self.ctrl.update(s.t_s, &y, &r);
        let (tau, saturated) = saturate(&cmd, &self.limits, self.saturate);
        self.ctrl.applied(&tau);
        let (support, [com_y_error, rear_ankle_z]) = match self.support_sample(s, &tau) {
            Ok(v) => v,
            Err(reason) => return Ok(self.fail(reason)),
        };
        let sample = LateralSample {
            t_s: s.t_s,
            step: self.lateral_step,
            q: x.q,
            qd: x.qd,
            q_ref: r.q,
            qd_ref: r.qd,
            qdd_ref: r.qdd,
            tau,
            saturated,
            plane: support,
        };
        recorder.lateral(&sample).map_err(|source| SimError::Recorder { t_s: s.t_s, source })?;
        self.joints.count();
        self.joints.add_error(&(r.q - x.q));
        self.joints.add_torque(&cmd);
        self.joints.add_saturation(&saturated);
        self.support.add(&support, com_y_error, rear_ankle_z);

        // Integrate the lateral plant over the period under the held torque.
        if self.plant.step(&tau) {
            Ok(None)
        } else {
            Ok(self.fail(format!("the lateral state diverged at t = {:.3} s", s.t_s)))
        }
    }

    fn touchdown(&mut self, _e: &ImpactEvent) {
        // The lateral stance leg changes later, in mid double support (module docs).
    }

    fn finish(&mut self, t_s: f64, recorder: &mut dyn Recorder) -> Result<(), SimError> {
        recorder.lateral_finish(&self.summary()).map_err(|source| SimError::Recorder { t_s, source })
    }
}
