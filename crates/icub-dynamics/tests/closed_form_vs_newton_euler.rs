//! The closed form (Lagrange, absolute angles) against recursive Newton-Euler,
//! two independent derivations of the same model (the report derives it twice,
//! with Kane's and Lagrange's equations, sections 4-5).

use icub_dynamics::nalgebra::{Matrix6, Vector6};
use icub_dynamics::{Model, Params, newton_euler};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
    let j = &model.params().joints;
    let q = Vector6::from_fn(|i, _| rng.random_range(j.position_min_rad[i]..j.position_max_rad[i]));
    let qd = Vector6::from_fn(|_, _| rng.random_range(-3.0..3.0));
    let qdd = Vector6::from_fn(|_, _| rng.random_range(-20.0..20.0));
    (q, qd, qdd)
}

fn models() -> Vec<(&'static str, Model)> {
    let mut offsets = Params::icub();
    offsets.use_com_offsets = true;
    vec![("report model (on-axis CoMs)", Model::icub()), ("with CoM offsets", Model::new(offsets).unwrap())]
}

/// Tolerance: entries of M are O(1) kg m^2 and torques O(100) N m; both
/// algorithms sum O(100) products, so agreement to 1e-12 relative is roundoff.
#[test]
fn inverse_dynamics_agrees_to_1e12() {
    for (name, model) in models() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..1000 {
            let (q, qd, qdd) = random_state(&model, &mut rng);
            let closed = model.inverse_dynamics(&q, &qd, &qdd);
            let ne = newton_euler::inverse_dynamics(model.links(), model.params().gravity_m_s2, &q, &qd, &qdd);
            let err = (closed - ne).amax() / (1.0 + ne.amax());
            assert!(err < 1e-12, "{name}: closed form vs Newton-Euler {err:e} at q = {q}");
        }
    }
}

#[test]
fn mass_matrix_agrees_with_newton_euler_columns() {
    for (name, model) in models() {
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        for _ in 0..500 {
            let (q, _, _) = random_state(&model, &mut rng);
            let m: Matrix6<f64> = model.mass_matrix(&q);
            let m_ne = newton_euler::mass_matrix(model.links(), model.params().gravity_m_s2, &q);
            let err = (m - m_ne).amax();
            assert!(err < 1e-12, "{name}: M closed form vs NE {err:e}");
            let g_err = (model.gravity(&q)
                - newton_euler::inverse_dynamics(
                    model.links(),
                    model.params().gravity_m_s2,
                    &q,
                    &Vector6::zeros(),
                    &Vector6::zeros(),
                ))
            .amax();
            assert!(g_err < 1e-11, "{name}: g closed form vs NE {g_err:e}");
        }
    }
}
