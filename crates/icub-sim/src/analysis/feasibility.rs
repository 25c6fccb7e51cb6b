//! Would a pinned run be possible with the ground on? The tracking
//! experiments of report section 8 pin the stance ankle and have no ground;
//! this checks their recorded samples against what the ground would impose.
//!
//! - **Swing foot.** Its ankle must stay above the ground,
//!   `swing_ankle(q).z > 0`. The ankles sit at the same height above their
//!   soles, so the ankle height is the foot's clearance.
//! - **Stance foot.** With `q̈` from the forward dynamics at the applied torque,
//!   the ground reaction `R` ([`Model::ground_reaction`]) must push
//!   (`R_z > 0`), stay in the friction cone (`|R_x| <= μ R_z`), and keep its
//!   centre of pressure ([`Model::centre_of_pressure`]) on the sole. These are
//!   the simulator's own contact checks.

use icub_dynamics::Model;

use crate::record::Sample;

/// What the ground would have objected to in a pinned run (SI units).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundFeasibility {
    pub samples: usize,
    /// Lowest swing-ankle height over the ground (m) and when (s).
    pub min_swing_ankle_m: f64,
    pub t_min_swing_ankle_s: f64,
    /// Samples with the swing ankle below the ground, and the time intervals (s, first to last sample).
    pub swing_below_ground_samples: usize,
    pub swing_below_ground_intervals_s: Vec<(f64, f64)>,
    /// Range of the centre of pressure forward of the stance ankle (m) over the loaded samples.
    pub cop_min_m: f64,
    pub cop_max_m: f64,
    /// The sole, from heel to toe (m, forward of the ankle).
    pub sole_m: (f64, f64),
    /// Samples with the centre of pressure off the sole (the stance foot would tip).
    pub cop_outside_samples: usize,
    /// Samples in which the ground would have to pull (`R_z <= 0`).
    pub unloaded_samples: usize,
    /// Samples with `|R_x| > μ R_z` (the stance foot would slip).
    pub slip_samples: usize,
}

impl GroundFeasibility {
    /// Nothing the ground would object to.
    pub fn feasible(&self) -> bool {
        self.swing_below_ground_samples == 0
            && self.cop_outside_samples == 0
            && self.unloaded_samples == 0
            && self.slip_samples == 0
    }
}

/// Checks the samples of a pinned run of `model` against the ground, with friction coefficient `mu`.
pub fn ground_feasibility(model: &Model, samples: &[Sample], mu: f64) -> GroundFeasibility {
    let foot = &model.params().foot;
    let sole_m = (-foot.sole_back_m, foot.sole_front_m);
    let mut out = GroundFeasibility {
        samples: samples.len(),
        min_swing_ankle_m: f64::INFINITY,
        t_min_swing_ankle_s: 0.0,
        swing_below_ground_samples: 0,
        swing_below_ground_intervals_s: Vec::new(),
        cop_min_m: f64::INFINITY,
        cop_max_m: f64::NEG_INFINITY,
        sole_m,
        cop_outside_samples: 0,
        unloaded_samples: 0,
        slip_samples: 0,
    };
    let mut below_since: Option<(f64, f64)> = None;
    for s in samples {
        let z = model.swing_ankle(&s.q).y;
        if z < out.min_swing_ankle_m {
            out.min_swing_ankle_m = z;
            out.t_min_swing_ankle_s = s.t_s;
        }
        if z < 0.0 {
            out.swing_below_ground_samples += 1;
            below_since = Some(below_since.map_or((s.t_s, s.t_s), |(a, _)| (a, s.t_s)));
        } else if let Some(iv) = below_since.take() {
            out.swing_below_ground_intervals_s.push(iv);
        }
        let Ok(qdd) = model.forward_dynamics(&s.q, &s.qd, &s.tau) else {
            out.unloaded_samples += 1;
            continue;
        };
        let r = model.ground_reaction(&s.q, &s.qd, &qdd);
        match model.centre_of_pressure(s.tau[0], &r) {
            None => out.unloaded_samples += 1,
            Some(c) => {
                out.cop_min_m = out.cop_min_m.min(c);
                out.cop_max_m = out.cop_max_m.max(c);
                out.cop_outside_samples += (c < sole_m.0 || c > sole_m.1) as usize;
                out.slip_samples += (r.x.abs() > mu * r.y) as usize;
            }
        }
    }
    if let Some(iv) = below_since {
        out.swing_below_ground_intervals_s.push(iv);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Contact;
    use icub_dynamics::nalgebra::{Vector2, Vector6};

    fn sample(t_s: f64, q: Vector6<f64>, tau: Vector6<f64>) -> Sample {
        Sample {
            t_s,
            step: 0,
            q,
            qd: Vector6::zeros(),
            q_ref: q,
            qd_ref: Vector6::zeros(),
            qdd_ref: Vector6::zeros(),
            tau,
            saturated: [false; 6],
            plane: Contact {
                t_step_s: t_s,
                com_world_m: Vector2::zeros(),
                ground_reaction_n: Vector2::zeros(),
                cop_m: None,
                stance_ankle_x_m: 0.0,
            },
        }
    }

    #[test]
    fn standing_still_is_feasible_and_a_low_swing_foot_is_not() {
        let model = Model::icub();
        // Upright at rest, held by gravity torques: pushed down, centre of pressure on the sole.
        let q = Vector6::zeros();
        let still = vec![sample(0.0, q, model.gravity(&q)); 3];
        let g = ground_feasibility(&model, &still, 0.8);
        assert!(g.feasible(), "{g:?}");
        assert!(g.cop_min_m > g.sole_m.0 && g.cop_max_m < g.sole_m.1);
        // A bent stance knee and a straight swing leg put the swing foot under the ground.
        let low = Vector6::from([0.0, -0.4, 0.4, 0.0, 0.0, 0.0]);
        let mut run = still.clone();
        run.push(sample(0.003, low, model.gravity(&low)));
        run.push(sample(0.004, q, model.gravity(&q)));
        let g = ground_feasibility(&model, &run, 0.8);
        assert!(!g.feasible() && g.swing_below_ground_samples == 1, "{g:?}");
        assert_eq!(g.swing_below_ground_intervals_s, vec![(0.003, 0.003)]);
        // A large ankle torque moves the centre of pressure off the sole.
        let mut tau = model.gravity(&q);
        tau[0] += 200.0;
        let g = ground_feasibility(&model, &[sample(0.0, q, tau)], 0.8);
        assert!(g.cop_outside_samples + g.slip_samples > 0, "{g:?}");
    }
}
