//! Impact physics (report section 6) on random pre-impact states at touchdown:
//! the swing ankle stops, angular momentum about the impact point is conserved,
//! kinetic energy does not increase, relabelling is an involution, and the
//! impulse satisfies eq. 195. Also the single-support ground reaction.

use icub_dynamics::nalgebra::{Vector2, Vector6};
use icub_dynamics::{ImpactValidity, Model, Params, impact::Vector8, relabel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn models() -> Vec<Model> {
    let mut p = Params::icub_with_armature();
    p.use_com_offsets = true;
    vec![Model::icub(), Model::new(p).unwrap()]
}

/// A random double-support posture: legs apart with the swing ankle on the
/// ground in front (solved by Newton on θ1 for z = 0), and random rates.
fn touchdown_state(model: &Model, rng: &mut ChaCha8Rng) -> (Vector6<f64>, Vector6<f64>) {
    loop {
        let spread = rng.random_range(0.15..0.5);
        let mut q = Vector6::new(
            rng.random_range(-0.1..0.1),
            rng.random_range(-0.6..0.0),
            rng.random_range(0.0..0.4) + spread / 2.0,
            rng.random_range(-0.2..0.2),
            rng.random_range(0.0..0.4) + spread / 2.0,
            rng.random_range(-0.6..0.0),
        );
        // Swing ankle height zero: Newton on the swing knee angle.
        for _ in 0..50 {
            let z = model.swing_ankle(&q).y;
            let dz = model.swing_ankle_jacobian(&q)[(1, 5)];
            q[5] -= z / dz;
        }
        let p = model.swing_ankle(&q);
        if p.y.abs() < 1e-12 && p.x > 0.05 && q[5] < 0.05 && q[5] > -2.0 {
            let qd = Vector6::from_fn(|_, _| rng.random_range(-2.0..2.0));
            return (q, qd);
        }
    }
}

/// Angular momentum of the whole robot about `o` (kg m^2/s, positive in the
/// sense of increasing angle), from link CoM velocities by central differences.
fn angular_momentum(model: &Model, q: &Vector6<f64>, qd: &Vector6<f64>, pd: Vector2<f64>, o: Vector2<f64>) -> f64 {
    let h = 1e-6;
    let (cp, cm) = (model.link_coms(&(q + h * qd)), model.link_coms(&(q - h * qd)));
    let (ap, am) = (model.absolute_angles(&(q + h * qd)), model.absolute_angles(&(q - h * qd)));
    let c = model.link_coms(q);
    let mut l = 0.0;
    for (k, link) in model.links().iter().enumerate() {
        let v = (cp[k] - cm[k]) / (2.0 * h) + pd;
        let r = c[k] - o;
        l += link.mass_kg * (r.y * v.x - r.x * v.y) + link.inertia_kgm2 * (ap[k] - am[k]) / (2.0 * h);
    }
    // The stance foot point mass at the origin moves with pd after the impact.
    let r = -o;
    l += model.params().foot.mass_kg * (r.y * pd.x - r.x * pd.y);
    // Rotor inertias spin with the joints; they carry angular momentum too.
    let arm = Vector6::from(model.params().joints.armature_kgm2);
    l + arm.dot(&qd.component_mul(&Vector6::new(1.0, 1.0, 1.0, 1.0, -1.0, -1.0)))
}

#[test]
fn impact_physics_on_random_touchdowns() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    for model in models() {
        let has_armature = model.params().joints.armature_kgm2.iter().any(|&a| a > 0.0);
        for _ in 0..300 {
            let (q, qd) = touchdown_state(&model, &mut rng);
            let (q_plus, qd_plus, info) = model.impact(&q, &qd).unwrap();
            // Configuration does not jump; relabelling is an involution.
            assert!((relabel(&q_plus) - q).amax() < 1e-15);
            let involution_err = (relabel(&qd_plus) - info.qd_plus_unrelabelled).amax();
            assert!(
                involution_err <= 8.0 * f64::EPSILON * info.qd_plus_unrelabelled.amax().max(1.0),
                "{involution_err:e}"
            );
            assert!(
                (model.swing_ankle(&q_plus) + info.step_m).amax() < 1e-12,
                "new swing ankle is the old stance ankle"
            );
            // Swing ankle at rest after the impact (before relabelling): J q̇⁺ + ṗ⁺ = 0.
            let pd = info.old_stance_ankle_velocity_m_s;
            let v_ankle = model.swing_ankle_jacobian(&q) * info.qd_plus_unrelabelled + pd;
            assert!(v_ankle.amax() < 1e-10, "swing ankle velocity after impact {v_ankle}");
            // Kinetic energy does not increase.
            assert!(info.kinetic_after_j <= info.kinetic_before_j * (1.0 + 1e-12));
            // Post-impact energy in the relabelled coordinates equals the unpinned energy
            // (new stance ankle at rest), when no armature breaks the leg symmetry of M.
            if !has_armature {
                let ke_new = model.energy(&q_plus, &qd_plus).kinetic_j;
                assert!(
                    (ke_new - info.kinetic_after_j).abs() < 1e-9 * (1.0 + ke_new),
                    "{ke_new} vs {}",
                    info.kinetic_after_j
                );
            }
            // Angular momentum about the impact point (the swing ankle) is conserved:
            // the impulse acts there and gravity and torques are finite.
            if !has_armature {
                let o = info.step_m;
                let before = angular_momentum(&model, &q, &qd, Vector2::zeros(), o);
                let after = angular_momentum(&model, &q, &info.qd_plus_unrelabelled, pd, o);
                assert!((before - after).abs() < 1e-7 * (1.0 + before.abs()), "H {before} -> {after}");
            }
            // Eq. 195: F2 = -(E2 Me⁻¹ E2ᵀ)⁻¹ E2 q̇⁻, checked with an explicit inverse.
            let me = model.unpinned_mass_matrix(&q);
            let e2 = model.unpinned_swing_ankle_jacobian(&q);
            let mut qd_e = Vector8::zeros();
            qd_e.fixed_rows_mut::<6>(0).copy_from(&qd);
            let minv = me.try_inverse().unwrap();
            let f2 = -(e2 * minv * e2.transpose()).try_inverse().unwrap() * (e2 * qd_e);
            assert!((f2 - info.impulse_ns).amax() < 1e-9 * (1.0 + f2.amax()));
            // Impulse-momentum: the change of linear momentum equals the impulse.
            let js = model.com_jacobian(&q) * model.total_mass_kg();
            let dp = js * (info.qd_plus_unrelabelled - qd) + model.total_mass_kg() * pd;
            assert!((dp - info.impulse_ns).amax() < 1e-9 * (1.0 + f2.amax()), "momentum change {dp} vs impulse {f2}");
        }
    }
}

/// A foot swinging down and forward onto the ground gives a valid impact:
/// upward impulse inside a reasonable cone and the rear foot lifting off.
#[test]
fn falling_forward_touchdown_is_valid() {
    let model = Model::icub();
    let q = {
        let mut q = Vector6::new(0.2, 0.0, 0.0, -0.2, 0.4, 0.0);
        for _ in 0..50 {
            let z = model.swing_ankle(&q).y;
            q[0] -= z / model.swing_ankle_jacobian(&q)[(1, 0)];
        }
        q
    };
    assert!(model.swing_ankle(&q).y.abs() < 1e-12 && model.swing_ankle(&q).x > 0.1);
    // The whole robot rotating forward about the stance ankle.
    let qd = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let (_, _, info) = model.impact(&q, &qd).unwrap();
    assert!(info.impulse_ns.y > 0.0, "{}", info.impulse_ns);
    assert_eq!(info.validity(1.0), ImpactValidity::Valid, "{info:?}");
    // A swing foot moving up at contact would need the ground to pull.
    let (_, _, up) = model.impact(&q, &-qd).unwrap();
    assert_eq!(up.validity(1.0), ImpactValidity::Pulls);
}

/// In a static pose the ground carries the weight, and the centre of pressure
/// sits under the COM; the reaction equals the rate of momentum along a motion.
#[test]
fn ground_reaction_and_centre_of_pressure() {
    let model = Model::icub();
    let q = Vector6::new(0.03, -0.2, 0.2, -0.1, 0.1, -0.3);
    let tau = model.gravity(&q);
    let r = model.ground_reaction(&q, &Vector6::zeros(), &Vector6::zeros());
    let w = model.total_mass_kg() * 9.81;
    assert!((r - Vector2::new(0.0, w)).amax() < 1e-9);
    let cop = model.centre_of_pressure(tau[0], &r).unwrap();
    // Static: the CoP is under the COM of the robot with the foot at its true CoM.
    let f = &model.params().foot;
    let com_x = (model.com(&q).x * model.total_mass_kg() + f.mass_kg * f.com_forward_m) / model.total_mass_kg();
    assert!((cop - com_x).abs() < 1e-9, "cop {cop} vs com {com_x}");

    // Dynamic: R - m g = d/dt (m v_com), with the COM velocity differenced along a trajectory.
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    for _ in 0..100 {
        let q = Vector6::from_fn(|_, _| rng.random_range(-0.5..0.5));
        let qd = Vector6::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let qdd = Vector6::from_fn(|_, _| rng.random_range(-10.0..10.0));
        let h = 1e-5;
        let v = |t: f64| {
            let qt = q + t * qd + 0.5 * t * t * qdd;
            let qdt = qd + t * qdd;
            model.com_jacobian(&qt) * qdt * model.total_mass_kg()
        };
        let dpdt = (v(h) - v(-h)) / (2.0 * h);
        let want = dpdt + Vector2::new(0.0, w);
        let got = model.ground_reaction(&q, &qd, &qdd);
        assert!((got - want).amax() < 1e-5 * (1.0 + want.amax()), "{got} vs {want}");
    }
}
