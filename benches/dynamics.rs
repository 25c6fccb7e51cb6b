//! Criterion benchmarks of the closed-form model, named for their Pinocchio
//! equivalents: `mass_matrix` (CRBA), `bias_forces` (nonLinearEffects),
//! `forward_dynamics` (ABA), `inverse_dynamics` (RNEA), plus one RK4 plant
//! step of 1 ms. Inputs are seeded random states within the joint limits;
//! each iteration evaluates one of 256 pre-drawn states so branch predictors
//! and caches see varied data.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use icub_dynamics::{Model, nalgebra::Vector6, newton_euler};
use icub_sim::integrator::rk4_step;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type State = (Vector6<f64>, Vector6<f64>, Vector6<f64>);

fn states(model: &Model) -> Vec<State> {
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

fn bench_dynamics(c: &mut Criterion) {
    let model = Model::icub();
    let xs = states(&model);
    let mut g = c.benchmark_group("sagittal_6dof");
    macro_rules! bench {
        ($name:literal, |$q:ident, $qd:ident, $u:ident| $body:expr) => {{
            let mut k = 0usize;
            g.bench_function($name, |b| {
                b.iter(|| {
                    k = (k + 1) & 255;
                    let ($q, $qd, $u) = black_box(&xs[k]);
                    black_box($body)
                })
            });
        }};
    }
    bench!("mass_matrix", |q, _qd, _u| model.mass_matrix(q));
    bench!("bias_forces", |q, qd, _u| model.bias_forces(q, qd));
    bench!("gravity", |q, _qd, _u| model.gravity(q));
    bench!("coriolis_matrix", |q, qd, _u| model.coriolis_matrix(q, qd));
    bench!("forward_dynamics", |q, qd, u| model.forward_dynamics(q, qd, u).unwrap());
    bench!("inverse_dynamics", |q, qd, u| model.inverse_dynamics(q, qd, u));
    bench!("inverse_dynamics_newton_euler", |q, qd, u| {
        newton_euler::inverse_dynamics(model.links(), 9.81, q, qd, u)
    });
    bench!("step_rk4_1ms", |q, qd, u| rk4_step(q, qd, 1e-3, |q, qd| { model.forward_dynamics(q, qd, u) }).unwrap());
    g.finish();
}

criterion_group!(benches, bench_dynamics);
criterion_main!(benches);
