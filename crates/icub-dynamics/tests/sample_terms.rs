//! `Model::sample_terms` (the simulator's shared-trigonometry path) equals the
//! separate functions exactly, and the iCub's mass matrix path with the constant
//! angle tree equals the generic tree's.

use icub_dynamics::Model;
use icub_dynamics::nalgebra::Vector6;

#[test]
fn sample_terms_equal_the_separate_functions_exactly() {
    let model = Model::icub();
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..500 {
        let q = Vector6::from_fn(|_, _| 1.5 * rnd());
        let qd = Vector6::from_fn(|_, _| 3.0 * rnd());
        let tau = Vector6::from_fn(|_, _| 30.0 * rnd());
        let (qdd, grf, posture) = model.sample_terms(&q, &qd, &tau).unwrap();
        assert_eq!(qdd, model.forward_dynamics(&q, &qd, &tau).unwrap());
        assert_eq!(grf, model.ground_reaction(&q, &qd, &qdd));
        assert_eq!(posture, model.posture(&q));
        let tree = model.tree();
        let mut m = tree.mass_matrix(&tree.trig(&q));
        for i in 0..6 {
            m[(i, i)] += model.params().joints.armature_kgm2[i];
        }
        assert_eq!(m, model.mass_matrix(&q));
    }
    assert!(model.sample_terms(&Vector6::repeat(f64::NAN), &Vector6::zeros(), &Vector6::zeros()).is_err());
}
