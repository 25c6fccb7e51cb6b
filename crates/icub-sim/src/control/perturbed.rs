//! Perturbations of a run (`[perturbation]` in a scenario), all seeded and
//! reproducible: the same scenario and seed give the same run.
//!
//! - **Model mismatch**: the plant's link masses and inertias are scaled
//!   (`mass_scale`, `inertia_scale`, each link's from `link_mass_scale`); the
//!   controller is designed on, and keeps, the nominal model.
//! - **Torque disturbance** at the joints: a constant bias, a sinusoid and
//!   white noise (one draw per control period, held), added to the torque the
//!   actuator delivers: the command is clipped at the limits first, then the
//!   disturbance acts. [`Perturbed`] applies the limits itself, and the
//!   scenario turns the simulator's own clipping off for such a run; the
//!   summary's `saturated_samples` then counts delivered torques (command
//!   plus disturbance) beyond the limits, and its peaks include the disturbance.
//! - **Encoders**: Gaussian noise on the measured angles, then quantisation
//!   to `encoder_resolution_rad` (the rates the controller may read are not
//!   perturbed: the report's controllers estimate them from the angles).
//! - **Initial state**: Gaussian offsets on `q0` and `q̇0`.
//!
//! Random numbers come from ChaCha8 seeded with `seed`: one stream for the
//! initial state, one for the run (encoder noise then torque noise, per
//! sample), so changing one perturbation's size does not move the others' draws.

use icub_dynamics::nalgebra::Vector6;
use icub_dynamics::{Model, Params};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::control::{Controller, Measurement};
use crate::gait::RefSample;

/// Scales of each link's mass and inertia (plant only), 1 = nominal.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinkScales {
    pub shank: f64,
    pub thigh: f64,
    pub foot: f64,
    pub pelvis: f64,
    pub trunk: f64,
}

impl Default for LinkScales {
    fn default() -> Self {
        LinkScales { shank: 1.0, thigh: 1.0, foot: 1.0, pelvis: 1.0, trunk: 1.0 }
    }
}

/// What a run is perturbed by (SI units, rad); the default perturbs nothing.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Perturbation {
    pub seed: u64,
    /// Every plant link's mass × this (and × `link_mass_scale`).
    pub mass_scale: f64,
    /// Every plant link's pitch inertia × this.
    pub inertia_scale: f64,
    pub link_mass_scale: LinkScales,
    /// Constant joint torque disturbance (N m).
    pub torque_bias_nm: [f64; 6],
    /// Amplitude (N m) of a sinusoidal joint torque disturbance at `torque_sine_hz`.
    pub torque_sine_nm: [f64; 6],
    pub torque_sine_hz: f64,
    /// Standard deviation of white joint torque noise, one draw per control period (N m).
    pub torque_noise_std_nm: f64,
    /// Standard deviation of the encoder noise on each measured angle (rad).
    pub encoder_noise_std_rad: f64,
    /// Encoder quantisation step (rad); 0 = none.
    pub encoder_resolution_rad: f64,
    /// Standard deviations of the initial-state offsets (rad, rad/s).
    pub initial_q_std_rad: f64,
    pub initial_qd_std_rad_s: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            seed: 0,
            mass_scale: 1.0,
            inertia_scale: 1.0,
            link_mass_scale: LinkScales::default(),
            torque_bias_nm: [0.0; 6],
            torque_sine_nm: [0.0; 6],
            torque_sine_hz: 0.0,
            torque_noise_std_nm: 0.0,
            encoder_noise_std_rad: 0.0,
            encoder_resolution_rad: 0.0,
            initial_q_std_rad: 0.0,
            initial_qd_std_rad_s: 0.0,
        }
    }
}

/// A perturbation field that cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`perturbation.{field}` = {value} is invalid ({expected})")]
pub struct PerturbationError {
    pub field: &'static str,
    pub value: f64,
    pub expected: &'static str,
}

impl Perturbation {
    /// Whether the run needs the [`Perturbed`] controller wrapper.
    pub fn acts_on_the_loop(&self) -> bool {
        self.torque_bias_nm.iter().chain(&self.torque_sine_nm).any(|v| *v != 0.0)
            || self.torque_noise_std_nm > 0.0
            || self.encoder_noise_std_rad > 0.0
            || self.encoder_resolution_rad > 0.0
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), PerturbationError> {
        let err = |field, value, expected| Err(PerturbationError { field, value, expected });
        let s = &self.link_mass_scale;
        for (field, v) in [
            ("mass_scale", self.mass_scale),
            ("inertia_scale", self.inertia_scale),
            ("link_mass_scale.shank", s.shank),
            ("link_mass_scale.thigh", s.thigh),
            ("link_mass_scale.foot", s.foot),
            ("link_mass_scale.pelvis", s.pelvis),
            ("link_mass_scale.trunk", s.trunk),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return err(field, v, "> 0");
            }
        }
        for v in self.torque_bias_nm {
            if !v.is_finite() {
                return err("torque_bias_nm", v, "finite");
            }
        }
        for v in self.torque_sine_nm {
            if !v.is_finite() {
                return err("torque_sine_nm", v, "finite");
            }
        }
        for (field, v) in [
            ("torque_sine_hz", self.torque_sine_hz),
            ("torque_noise_std_nm", self.torque_noise_std_nm),
            ("encoder_noise_std_rad", self.encoder_noise_std_rad),
            ("encoder_resolution_rad", self.encoder_resolution_rad),
            ("initial_q_std_rad", self.initial_q_std_rad),
            ("initial_qd_std_rad_s", self.initial_qd_std_rad_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return err(field, v, ">= 0");
            }
        }
        Ok(())
    }

    /// The plant's parameters: `nominal` with the masses and inertias scaled.
    pub fn plant_params(&self, nominal: &Params) -> Params {
        let mut p = nominal.clone();
        let s = &self.link_mass_scale;
        let (m, i) = (self.mass_scale, self.inertia_scale);
        p.shank.mass_kg *= m * s.shank;
        p.shank.inertia_kgm2 *= i;
        p.thigh.mass_kg *= m * s.thigh;
        p.thigh.inertia_kgm2 *= i;
        p.foot.mass_kg *= m * s.foot;
        p.foot.inertia_kgm2 *= i;
        p.pelvis.mass_kg *= m * s.pelvis;
        p.pelvis.inertia_kgm2 *= i;
        p.trunk.mass_kg *= m * s.trunk;
        p.trunk.inertia_kgm2 *= i;
        p
    }

    /// The initial state with its seeded offsets.
    pub fn initial_state(&self, q0: Vector6<f64>, qd0: Vector6<f64>) -> (Vector6<f64>, Vector6<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(1);
        let dq = Vector6::from_fn(|_, _| normal(&mut rng) * self.initial_q_std_rad);
        let dqd = Vector6::from_fn(|_, _| normal(&mut rng) * self.initial_qd_std_rad_s);
        (q0 + dq, qd0 + dqd)
    }
}

/// Standard normal draw (Box-Muller, one value per call).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// A controller seen through noisy, quantised encoders, driving actuators
/// whose delivered torque carries a disturbance (module docs).
pub struct Perturbed {
    inner: Box<dyn Controller>,
    p: Perturbation,
    limits: [Option<f64>; 6],
    clip: bool,
    rng: ChaCha8Rng,
    /// This period's torque disturbance, drawn at the regular sample and held through a touchdown.
    disturbance: Vector6<f64>,
    /// This period's encoder noise, drawn with it.
    noise: Vector6<f64>,
    /// Set by a touchdown: the next `update` re-samples the same period.
    resample: bool,
}

impl Perturbed {
    /// Wraps `inner` for the plant `plant` (its torque limits; `clip`: the scenario's `saturate_torques`).
    pub fn new(inner: Box<dyn Controller>, p: Perturbation, plant: &Model, clip: bool) -> Perturbed {
        let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
        rng.set_stream(2);
        Perturbed {
            inner,
            p,
            limits: plant.params().joints.torque_limit_nm.as_array(),
            clip,
            rng,
            disturbance: Vector6::zeros(),
            noise: Vector6::zeros(),
            resample: false,
        }
    }

    fn measured(&self, y: &Measurement) -> Measurement {
        let mut q = y.q + self.noise;
        let step = self.p.encoder_resolution_rad;
        if step > 0.0 {
            q = q.map(|v| (v / step).round() * step);
        }
        Measurement { q, qd: y.qd }
    }

    fn deliver(&self, cmd: Vector6<f64>) -> Vector6<f64> {
        let mut tau = cmd;
        if self.clip {
            for i in 0..6 {
                if let Some(l) = self.limits[i] {
                    tau[i] = tau[i].clamp(-l, l);
                }
            }
        }
        tau + self.disturbance
    }
}

impl Controller for Perturbed {
    fn update(&mut self, t_s: f64, y: &Measurement, r: &RefSample) -> Vector6<f64> {
        if !std::mem::take(&mut self.resample) {
            self.noise = Vector6::from_fn(|_, _| normal(&mut self.rng) * self.p.encoder_noise_std_rad);
            let white = Vector6::from_fn(|_, _| normal(&mut self.rng) * self.p.torque_noise_std_nm);
            let phase = (2.0 * std::f64::consts::PI * self.p.torque_sine_hz * t_s).sin();
            self.disturbance =
                Vector6::from(self.p.torque_bias_nm) + Vector6::from(self.p.torque_sine_nm) * phase + white;
        }
        let m = self.measured(y);
        let cmd = self.inner.update(t_s, &m, r);
        self.deliver(cmd)
    }

    fn applied(&mut self, tau: &Vector6<f64>) {
        // The inner controller sees the torque its actuators delivered, without the disturbance.
        self.inner.applied(&(tau - self.disturbance));
    }

    fn on_impact(&mut self, before: &Measurement, after: &Measurement) {
        let (b, a) = (self.measured(before), self.measured(after));
        self.inner.on_impact(&b, &a);
        self.resample = true;
    }

    fn failure(&self) -> Option<&str> {
        self.inner.failure()
    }
}
