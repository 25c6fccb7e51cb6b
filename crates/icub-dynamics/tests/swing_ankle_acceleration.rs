//! The sagittal swing-ankle acceleration ([`Model::swing_ankle_acceleration`],
//! the base motion of the swing-foot pitch loop, report 7.1) against finite
//! differences of [`Model::swing_ankle`] along smooth joint trajectories.

use icub_dynamics::Model;
use icub_dynamics::nalgebra::Vector6;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn swing_ankle_acceleration_is_the_second_derivative_of_its_position() {
    let model = Model::icub();
    let mut rng = ChaCha8Rng::seed_from_u64(7_1);
    let h = 1e-3;
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let q0 = Vector6::from_fn(|_, _| rng.random_range(-0.5..0.5));
        let amp = Vector6::from_fn(|_, _| rng.random_range(0.05..0.5));
        let w = Vector6::from_fn(|_, _| rng.random_range(1.0..8.0));
        let ph = Vector6::from_fn(|_, _| rng.random_range(0.0..6.0));
        let t = rng.random_range(0.0..2.0);
        let at = |t: f64| Vector6::from_fn(|i, _| q0[i] + amp[i] * (w[i] * t + ph[i]).sin());
        let qd = Vector6::from_fn(|i, _| amp[i] * w[i] * (w[i] * t + ph[i]).cos());
        let qdd = Vector6::from_fn(|i, _| -amp[i] * w[i] * w[i] * (w[i] * t + ph[i]).sin());
        // Second central difference at h and h/2, Richardson-extrapolated (error O(h^4)).
        let d2 = |h: f64| {
            (model.swing_ankle(&at(t + h)) - 2.0 * model.swing_ankle(&at(t)) + model.swing_ankle(&at(t - h))) / (h * h)
        };
        let fd = (4.0 * d2(0.5 * h) - d2(h)) / 3.0;
        let acc = model.swing_ankle_acceleration(&at(t), &qd, &qdd);
        let err = (acc - fd).norm() / (1.0 + fd.norm());
        worst = worst.max(err);
        assert!(err < 1e-7, "acc {acc:?} vs finite difference {fd:?}");
        // The velocity part: J q̇ equals the first central difference.
        let vel_fd = (model.swing_ankle(&at(t + h)) - model.swing_ankle(&at(t - h))) / (2.0 * h);
        let vel = model.swing_ankle_jacobian(&at(t)) * qd;
        assert!((vel - vel_fd).norm() < 1e-4 * (1.0 + vel_fd.norm()));
    }
    // At rest the acceleration is J q̈ alone; with q̈ = 0 it is the centripetal term alone.
    let q = Vector6::new(0.1, -0.3, 0.2, 0.0, 0.3, -0.5);
    let qdd = Vector6::new(1.0, -2.0, 0.5, 0.3, 2.0, -1.0);
    let a0 = model.swing_ankle_acceleration(&q, &Vector6::zeros(), &qdd);
    assert!((a0 - model.swing_ankle_jacobian(&q) * qdd).norm() < 1e-14);
    println!("sagittal swing-ankle acceleration vs second difference: worst relative error {worst:.2e}");
}
