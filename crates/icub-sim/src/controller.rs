//! What the simulator asks of a controller, and the joint-space PD used to
//! make the robot walk until the designs of report sections 7-8 arrive.

use icub_dynamics::{Model, nalgebra::Vector6};

use crate::reference::RefSample;

/// What the controller measures at a sampling instant: joint angles (rad) and rates (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    pub q: Vector6<f64>,
    pub qd: Vector6<f64>,
}

/// A discrete-time controller sampled every control period, its output held
/// (zero-order hold) until the next sample.
///
/// Per regular sample the simulator calls [`Controller::update`], clips the
/// command at the torque limits, then [`Controller::applied`] with the torque
/// actually applied: a controller with internal states (observer,
/// integrators) advances them there, once per period. At a touchdown it calls
/// [`Controller::on_impact`] and then `update` once more in the new labelling
/// (not followed by `applied`), so the torque held for the rest of the period
/// suits the relabelled legs.
pub trait Controller {
    /// Torque command (N m) at time `t_s` for measurement `y` and reference `r`.
    fn update(&mut self, t_s: f64, y: &Measurement, r: &RefSample) -> Vector6<f64>;
    /// The torque applied after this period's `update` (clipped at the limits), N m.
    fn applied(&mut self, _tau: &Vector6<f64>) {}
    /// The legs were relabelled by an impact; `before` and `after` are the
    /// states either side (old and new labelling). Joint-indexed states must follow.
    fn on_impact(&mut self, _before: &Measurement, _after: &Measurement) {}
}

/// Feedforward added to the PD law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// `τ = Kp e + Kd ė + g(q)`.
    Gravity,
    /// Computed torque: `τ = M(q)(q̈_r + Kd ė + Kp e) + B q̇ + F + g`; `Kp`, `Kd` are then in 1/s^2, 1/s.
    InverseDynamics,
}

/// Joint-space PD with gravity compensation or computed-torque feedforward,
/// on the controller's own copy of the model (which may differ from the plant).
#[derive(Clone, Debug)]
pub struct JointPd {
    model: Model,
    kp: Vector6<f64>,
    kd: Vector6<f64>,
    feedforward: Feedforward,
}

impl JointPd {
    /// `kp`, `kd` per joint: N m/rad and N m s/rad with gravity feedforward;
    /// 1/s^2 and 1/s with computed torque.
    pub fn new(model: Model, kp: Vector6<f64>, kd: Vector6<f64>, feedforward: Feedforward) -> Self {
        JointPd { model, kp, kd, feedforward }
    }

    /// Computed torque placing every joint's error poles at `-wn` with damping `zeta`.
    pub fn computed_torque(model: Model, wn_rad_s: f64, zeta: f64) -> Self {
        let kp = Vector6::repeat(wn_rad_s * wn_rad_s);
        let kd = Vector6::repeat(2.0 * zeta * wn_rad_s);
        JointPd::new(model, kp, kd, Feedforward::InverseDynamics)
    }
}

impl Controller for JointPd {
    fn update(&mut self, _t_s: f64, y: &Measurement, r: &RefSample) -> Vector6<f64> {
        let e = r.q - y.q;
        let ed = r.qd - y.qd;
        let pd = self.kp.component_mul(&e) + self.kd.component_mul(&ed);
        match self.feedforward {
            Feedforward::Gravity => pd + self.model.gravity(&y.q),
            Feedforward::InverseDynamics => self.model.inverse_dynamics(&y.q, &y.qd, &(r.qdd + pd)),
        }
    }
}
