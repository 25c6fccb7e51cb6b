//! Toy plants and seeded random systems shared by the integration tests.
#![allow(dead_code)]

use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Standard normal by Box-Muller (keeps the dependency list to rand + rand_chacha).
pub fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

pub fn randn(rng: &mut ChaCha8Rng, r: usize, c: usize) -> DMatrix<f64> {
    DMatrix::from_fn(r, c, |_, _| normal(rng))
}

/// A random symmetric positive definite matrix `L L^T + eps I`.
pub fn spd(rng: &mut ChaCha8Rng, n: usize, eps: f64) -> DMatrix<f64> {
    let l = randn(rng, n, n);
    &l * l.transpose() + DMatrix::identity(n, n) * eps
}

/// n joints of unit inertia, `q̈ = u`: continuous `(A, B)` with x = (q, q̇).
pub fn double_integrators(n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut b = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        b[(n + i, i)] = 1.0;
    }
    (a, b)
}

/// A plausible joint-space plant `M q̈ + G q = u` (random SPD mass matrix,
/// symmetric gravity stiffness `G` with negative directions, like an inverted
/// pendulum): continuous `(A, B)` with x = (q, q̇).
pub fn mechanical(rng: &mut ChaCha8Rng, n: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let mass = spd(rng, n, 0.1) * 0.2;
    let s = randn(rng, n, n);
    let stiffness = -(&s * s.transpose()) * 5.0 + DMatrix::identity(n, n) * 2.0;
    let minv = mass.clone().try_inverse().unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).copy_from(&DMatrix::identity(n, n));
    a.view_mut((n, 0), (n, n)).copy_from(&(-&minv * stiffness));
    let mut b = DMatrix::zeros(2 * n, n);
    b.view_mut((n, 0), (n, n)).copy_from(&minv);
    (a, b)
}

/// Spectral radius from faer's eigenvalues (independent of the crate's certificate).
pub fn spectral_radius(m: &DMatrix<f64>) -> f64 {
    let f = faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    f.eigenvalues().unwrap().iter().map(|c| c.norm()).fold(0.0, f64::max)
}

pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}
