//! Shared helpers of the cross-crate tests: seeded random states within the joint limits.

use icub_dynamics::{Model, nalgebra::Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator, so every test run sees the same states.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random configuration inside the model's position limits (rad).
pub fn random_q(model: &Model, rng: &mut impl Rng) -> Vector6<f64> {
    let j = &model.params().joints;
    Vector6::from_fn(|i, _| rng.random_range(j.position_min_rad[i]..j.position_max_rad[i]))
}

/// Random joint rates in `[-max, max]` (rad/s).
pub fn random_qd(max: f64, rng: &mut impl Rng) -> Vector6<f64> {
    Vector6::from_fn(|_, _| rng.random_range(-max..max))
}
