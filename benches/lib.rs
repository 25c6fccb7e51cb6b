//! Shared inputs of the criterion benches, the latency harness and the peer
//! comparison (`benches/compare/`), so every figure is measured on the same data.

use icub_control::{IntegralWeights, augment, c2d};
use icub_dynamics::{
    Model,
    nalgebra::{DMatrix, Vector6},
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `(q, q̇, τ)`: rad, rad/s, N m.
pub type State = (Vector6<f64>, Vector6<f64>, Vector6<f64>);

/// 256 seeded random states: `q` within the joint limits, `|q̇| < 3 rad/s`,
/// `|τ| < 30 N m`. Benches cycle through them so branch predictors and caches see varied data.
pub fn bench_states(model: &Model) -> Vec<State> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let j = &model.params().joints;
    (0..256)
        .map(|_| {
            let q = Vector6::from_fn(|i, _| rng.random_range(j.position_min_rad[i]..j.position_max_rad[i]));
            let qd = Vector6::from_fn(|_, _| rng.random_range(-3.0..3.0));
            let u = Vector6::from_fn(|_, _| rng.random_range(-30.0..30.0));
            (q, qd, u)
        })
        .collect()
}

/// The 12-state, 6-input plant of the iCub linearised upright (`Model::linearize`), continuous time.
pub fn linear_plant() -> (DMatrix<f64>, DMatrix<f64>) {
    let model = Model::icub();
    let lin = model.linearize(&Vector6::zeros()).expect("linearisation upright");
    let a = DMatrix::from_fn(12, 12, |i, j| lin.a[(i, j)]);
    let b = DMatrix::from_fn(12, 6, |i, j| lin.b[(i, j)]);
    (a, b)
}

/// The DARE of `dare_18x6`: the integral-action plant (report eq. 239) of
/// [`linear_plant`] discretised at 1 ms, with the report's weights: `(A, B, Q, R)`.
pub fn dare_plant() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (a, b) = linear_plant();
    let (phi, gamma) = c2d(&a, &b, 1e-3).expect("ZOH of the upright plant");
    let w = IntegralWeights::report();
    let (phi_d, gamma_d) = augment(&phi, &gamma, 6).expect("integral augmentation");
    (phi_d, gamma_d, w.q(), w.r.clone())
}
