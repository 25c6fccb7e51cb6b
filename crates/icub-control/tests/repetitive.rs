//! Adjoint repetitive control (report eq. 248) on random stable MIMO plants
//! (not the robot): the per-period error norm falls monotonically for
//! 0 < β < 2/‖G‖² and tends to zero; outside the bound the warning fires.

mod common;

use icub_control::{AdjointRc, lifted_norm, markov_parameters};
use nalgebra::{DMatrix, DVector};

/// A random stable plant `x(k+1) = A x + B u`, `y = C x` with spectral radius `rho`.
fn random_plant(seed: u64, n: usize, m: usize, p: usize, rho: f64) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let mut rng = common::rng(seed);
    let a = common::randn(&mut rng, n, n);
    let a = &a * (rho / common::spectral_radius(&a));
    let b = common::randn(&mut rng, n, m);
    let c = common::randn(&mut rng, p, n);
    (a, b, c)
}

/// A random stable plant with a well-conditioned gain at every frequency:
/// `G(z) = Σ_i b_i b_iᵀ / (z − a_i)`, poles `a_i` in (0.1, 0.5), `4m` random `b_i` (rows of a matrix with orthonormal columns)
/// (a sum of positive definite first-order lags), so every reference can be learnt at a good rate.
fn random_lag_sum(seed: u64, m: usize) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    use rand::Rng;
    let mut rng = common::rng(seed);
    let n = 4 * m;
    let a = DMatrix::from_diagonal(&DVector::from_fn(n, |_, _| rng.random_range(0.1..0.5)));
    // Orthonormal columns: the lags' residues b_i b_iᵀ add up to a well-conditioned gain.
    let b = common::randn(&mut rng, n, m).qr().q();
    let c = b.transpose();
    (a, b, c)
}

/// Runs the plant under repetitive control for `periods` periods of `n`
/// samples, continuously (no reset between periods), tracking a smooth random
/// `n`-periodic reference; returns the 2-norm of the error over each period.
fn run(
    plant: &(DMatrix<f64>, DMatrix<f64>, DMatrix<f64>),
    rc: &mut AdjointRc,
    n: usize,
    periods: usize,
    seed: u64,
) -> Vec<f64> {
    let (a, b, c) = plant;
    let (m, p) = (b.ncols(), c.nrows());
    let mut rng = common::rng(seed);
    // A few harmonics per output channel.
    let coef = common::randn(&mut rng, p, 6);
    let reference = |t: usize| -> DVector<f64> {
        let w = 2.0 * std::f64::consts::PI * (t % n) as f64 / n as f64;
        DVector::from_fn(p, |i, _| {
            (0..3)
                .map(|h| coef[(i, 2 * h)] * ((h + 1) as f64 * w).sin() + coef[(i, 2 * h + 1)] * (h as f64 * w).cos())
                .sum()
        })
    };
    let mut x = DVector::zeros(a.nrows());
    let mut u = vec![0.0; m];
    let mut norms = Vec::with_capacity(periods);
    for period in 0..periods {
        let mut sq = 0.0;
        for t in 0..n {
            let k = period * n + t;
            let e = reference(k) - c * &x;
            sq += e.norm_squared();
            rc.step(e.as_slice(), &mut u);
            x = a * &x + b * DVector::from_column_slice(&u);
        }
        norms.push(sq.sqrt());
    }
    norms
}

fn check_monotone(norms: &[f64], what: &str) {
    // Period 0 runs without correction; from then on every period improves
    // (down to rounding, 1e-12 of the first period's error).
    let floor = 1e-12 * norms[0];
    for w in norms[1..].windows(2) {
        assert!(w[1] <= w[0] * (1.0 + 1e-9) + floor, "{what}: {} -> {}", w[0], w[1]);
    }
}

#[test]
fn error_norm_falls_monotonically_inside_the_bound_and_tends_to_zero() {
    let period = 60;
    for (seed, m) in [(1_u64, 2), (2, 3), (3, 6)] {
        let plant = random_lag_sum(seed, m);
        let markov = markov_parameters(&plant.0, &plant.1, &plant.2, period - 1).unwrap();
        let norm = lifted_norm(&markov, period).unwrap();
        let bound = 2.0 / (norm * norm);
        for fraction in [0.3, 0.6, 0.95] {
            let beta = fraction * bound;
            let mut rc = AdjointRc::new(&markov, period, beta).unwrap();
            assert!(rc.convergence().is_monotone() && rc.convergence().warning().is_none());
            assert!((rc.convergence().beta_max - bound).abs() < 1e-12 * bound);
            let norms = run(&plant, &mut rc, period, 300, seed + 10);
            check_monotone(&norms, &format!("lag sum {seed}, beta {beta}"));
            let last = *norms.last().unwrap();
            assert!(last < 1e-10 * norms[0], "seed {seed}, beta {beta}: {} -> {last}", norms[0]);
            println!(
                "lag sum {seed} ({m}x{m}), ||G|| = {norm:.3}, beta = {beta:.4} ({fraction} of the bound): \
                 error {:.3e} -> {:.3e} (period 10) -> {last:.3e} (period 300)",
                norms[0], norms[10]
            );
        }
    }
}

#[test]
fn general_random_plants_improve_monotonically() {
    // Dense random A, B, C (non-minimum-phase and ill-conditioned directions
    // included): monotone, though the slow directions learn slowly.
    let period = 60;
    for (seed, (n_states, m, p)) in [(1_u64, (4, 2, 2)), (2, (6, 3, 3)), (3, (5, 2, 2)), (4, (8, 3, 2))] {
        let plant = random_plant(seed, n_states, m, p, 0.7);
        let markov = markov_parameters(&plant.0, &plant.1, &plant.2, period - 1).unwrap();
        let norm = lifted_norm(&markov, period).unwrap();
        let beta = 0.9 * 2.0 / (norm * norm);
        let mut rc = AdjointRc::new(&markov, period, beta).unwrap();
        let norms = run(&plant, &mut rc, period, 200, seed + 20);
        check_monotone(&norms, &format!("random plant {seed}"));
        assert!(norms[199] < norms[1]);
        println!("random plant {seed}: error {:.3e} -> {:.3e} (period 200)", norms[0], norms[199]);
    }
}

#[test]
fn outside_the_bound_the_warning_fires_and_learning_fails() {
    let plant = random_plant(1, 4, 2, 2, 0.7);
    let period = 60;
    let markov = markov_parameters(&plant.0, &plant.1, &plant.2, period - 1).unwrap();
    let norm = lifted_norm(&markov, period).unwrap();
    let bound = 2.0 / (norm * norm);
    for beta in [-0.1, 0.0, 1.5 * bound, 3.0 * bound] {
        let rc = AdjointRc::new(&markov, period, beta).unwrap();
        let msg = rc.convergence().warning().expect("warning outside the bound");
        assert!(msg.contains("beta") && msg.contains(&format!("{:.4}", bound)), "{msg}");
    }
    // Well past the bound the error grows: the bound is not just a formality.
    let mut rc = AdjointRc::new(&markov, period, 3.0 * bound).unwrap();
    let norms = run(&plant, &mut rc, period, 60, 11);
    assert!(norms.last().unwrap() > &norms[0], "{norms:?}");
}

#[test]
fn lifted_norm_matches_the_dense_lifted_matrix() {
    // Build the block Toeplitz matrix explicitly and take its largest singular value.
    let plant = random_plant(4, 3, 2, 2, 0.6);
    let n = 25;
    let markov = markov_parameters(&plant.0, &plant.1, &plant.2, n - 1).unwrap();
    let (p, m) = (2, 2);
    let mut g = DMatrix::zeros(n * p, n * m);
    for t in 0..n {
        for s in 0..t {
            g.view_mut((t * p, s * m), (p, m)).copy_from(&markov[t - s - 1]);
        }
    }
    let dense = g.singular_values().max();
    let ours = lifted_norm(&markov, n).unwrap();
    assert!((ours - dense).abs() < 1e-6 * dense, "{ours} vs {dense}");
}
