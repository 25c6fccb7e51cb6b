//! LQR with integral action (report eq. 236-239) and the runtime controller.

mod common;

use icub_control::{
    ControlError, IntegralLqrController, IntegralWeights, augment, c2d, integral_lqr, reduced_observer_default,
};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

fn toy_weights(n: usize) -> IntegralWeights {
    IntegralWeights {
        qp: DVector::from_element(n, 100.0),
        qv: DVector::from_element(n, 1.0),
        qi: DVector::from_element(n, 1.0),
        r: DMatrix::identity(n, n) * 0.01,
    }
}

#[test]
fn augmentation_has_the_report_structure() {
    let mut rng = common::rng(1);
    let (a, b) = common::mechanical(&mut rng, 3);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let (pd, gd) = augment(&phi, &gamma, 3).unwrap();
    assert_eq!(pd.shape(), (9, 9));
    assert_eq!(gd.shape(), (9, 3));
    assert_eq!(pd.view((0, 0), (6, 6)), phi.view((0, 0), (6, 6)));
    assert_eq!(pd.view((0, 6), (6, 3)), DMatrix::<f64>::zeros(6, 3));
    assert_eq!(pd.view((6, 0), (3, 3)), -DMatrix::<f64>::identity(3, 3));
    assert_eq!(pd.view((6, 3), (3, 3)), DMatrix::<f64>::zeros(3, 3));
    assert_eq!(pd.view((6, 6), (3, 3)), DMatrix::<f64>::identity(3, 3));
    assert_eq!(gd.view((6, 0), (3, 3)), DMatrix::<f64>::zeros(3, 3));
}

#[test]
fn report_weights_on_a_six_joint_plant() {
    let w = IntegralWeights::report();
    let q = w.q();
    assert_eq!(q.shape(), (18, 18));
    assert_eq!(q[(2, 2)], 1e4);
    assert_eq!(q[(3, 3)], 1e6);
    assert_eq!(q[(6, 6)], 1e-4);
    assert_eq!(q[(17, 17)], 1e-1);
    let mut rng = common::rng(2);
    let (a, b) = common::mechanical(&mut rng, 6);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 6, &w).unwrap();
    assert!(lqr.residual < 1e-10, "{}", lqr.residual);
    assert!(lqr.spectral_radius_bound < 1.0);
    let rho = common::spectral_radius(&(&lqr.phi_d - &lqr.gamma_d * &lqr.k));
    assert!(rho < 1.0 && rho <= lqr.spectral_radius_bound + 1e-12, "{rho} {}", lqr.spectral_radius_bound);
    assert_eq!(lqr.lff, lqr.l11);
    assert_eq!((lqr.l11.shape(), lqr.l12.shape(), lqr.l2.shape()), ((6, 6), (6, 6), (6, 6)));
    // The split reassembles K.
    let mut k = DMatrix::zeros(6, 18);
    k.view_mut((0, 0), (6, 6)).copy_from(&lqr.l11);
    k.view_mut((0, 6), (6, 6)).copy_from(&lqr.l12);
    k.view_mut((0, 12), (6, 6)).copy_from(&lqr.l2);
    assert_eq!(k, lqr.k);
}

/// Closed loop of the linear plant with a constant input disturbance `d`,
/// the runtime controller (observer + integral LQR) and a constant reference.
fn simulate<const N: usize>(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    ctl: &mut IntegralLqrController<N, N>,
    r: SVector<f64, N>,
    d: &DMatrix<f64>,
    steps: usize,
) -> DMatrix<f64> {
    let mut x = DMatrix::zeros(2 * N, 1);
    for _ in 0..steps {
        let x1 = SVector::<f64, N>::from_fn(|i, _| x[(i, 0)]);
        let u = ctl.step(&x1, &r, &SVector::zeros());
        let u = DMatrix::from_column_slice(N, 1, u.as_slice());
        x = phi * &x + gamma * (u + d);
    }
    x
}

#[test]
fn integral_action_rejects_a_constant_disturbance() {
    let mut rng = common::rng(3);
    let (a, b) = common::mechanical(&mut rng, 2);
    let dt = 0.01;
    let (phi, gamma) = c2d(&a, &b, dt).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 2, &toy_weights(2)).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 2).unwrap();
    let rho = lqr.spectral_radius_bound.max(0.9);
    let steps = ((1e-13f64).ln() / rho.ln()).ceil() as usize + 100;
    assert!(steps < 200_000, "{steps}");
    let r = SVector::<f64, 2>::new(0.2, -0.1);
    let d = DMatrix::from_column_slice(2, 1, &[3.0, -5.0]);
    let mut ctl = IntegralLqrController::<2, 2>::new(&lqr, &obs).unwrap();
    let x = simulate(&phi, &gamma, &mut ctl, r, &d, steps);
    for i in 0..2 {
        assert!((x[(i, 0)] - r[i]).abs() < 1e-9, "joint {i}: {} vs {}", x[(i, 0)], r[i]);
        assert!(x[(2 + i, 0)].abs() < 1e-9);
    }
    // At rest the integrators hold the input that, with d, keeps the plant at the
    // reference: x = Φ x + Γ (u + d). (The observer does not model d, so its rate
    // estimate is biased and u is not -L2 x_a alone: report section 7.2.)
    let x1 = SVector::<f64, 2>::new(x[(0, 0)], x[(1, 0)]);
    let u = ctl.control(&x1, &r, &SVector::zeros());
    let u = DMatrix::from_column_slice(2, 1, u.as_slice());
    let at_rest = &phi * &x + &gamma * (u + &d) - &x;
    assert!(at_rest.norm() < 1e-10, "{at_rest}");
    assert!(ctl.integrator().norm() > 1e-3);

    // Without the integrators (L2 = 0) the same disturbance leaves an offset.
    let mut lqr_p = lqr.clone();
    lqr_p.l2.fill(0.0);
    let mut ctl = IntegralLqrController::<2, 2>::new(&lqr_p, &obs).unwrap();
    let x = simulate(&phi, &gamma, &mut ctl, r, &d, 5000);
    assert!((x[(0, 0)] - r[0]).abs() > 1e-4, "{}", x[(0, 0)]);
}

#[test]
fn runtime_matches_the_design_equations() {
    let mut rng = common::rng(4);
    let (a, b) = common::mechanical(&mut rng, 6);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 6, &IntegralWeights::report()).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 6).unwrap();
    let mut ctl = IntegralLqrController::<6, 6>::new(&lqr, &obs).unwrap();
    let mut z = DMatrix::zeros(6, 1);
    let mut xa = DMatrix::zeros(6, 1);
    for _ in 0..50 {
        let x1 = common::randn(&mut rng, 6, 1) * 0.1;
        let r = common::randn(&mut rng, 6, 1) * 0.1;
        let uff = common::randn(&mut rng, 6, 1);
        let x2_hat = &z + &obs.k * &x1;
        let u_ref = -&lqr.l2 * &xa - &lqr.l11 * &x1 - &lqr.l12 * &x2_hat + &lqr.lff * &r + &uff;
        let u_fb = &u_ref - &uff;
        xa += &r - &x1;
        z = &obs.f * &z + &obs.e * &x1 + &obs.h * &u_fb;
        let v = |m: &DMatrix<f64>| SVector::<f64, 6>::from_column_slice(m.as_slice());
        let u = ctl.step(&v(&x1), &v(&r), &v(&uff));
        assert!((u - v(&u_ref)).norm() <= 1e-12 * u_ref.norm().max(1.0));
        assert!((ctl.integrator() - v(&xa)).norm() <= 1e-13 * xa.norm().max(1.0));
        assert!((ctl.observer_state() - v(&z)).norm() <= 1e-12 * z.norm().max(1.0));
    }
}

#[test]
fn remap_commutes_with_a_symmetric_relabelling() {
    // Two identical joints: swapping them is a symmetry of plant and controller, so a
    // run relabelled half-way must equal the swapped run that never relabelled.
    let (a, b) = common::double_integrators(2);
    let dt = 0.01;
    let (phi, gamma) = c2d(&a, &b, dt).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 2, &toy_weights(2)).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 2).unwrap();
    let t = SMatrix::<f64, 2, 2>::new(0.0, 1.0, 1.0, 0.0);
    let t4 = DMatrix::from_row_slice(4, 4, &[0., 1., 0., 0., 1., 0., 0., 0., 0., 0., 0., 1., 0., 0., 1., 0.]);
    let r = SVector::<f64, 2>::new(0.3, -0.2);
    let mut plain = IntegralLqrController::<2, 2>::new(&lqr, &obs)
        .unwrap()
        .with_prefilter(&SVector::from([0.05, 0.1]), dt)
        .unwrap();
    let mut relabelled = plain.clone();
    let mut x_plain = DMatrix::zeros(4, 1);
    let mut x_rel = DMatrix::zeros(4, 1);
    let x1_of = |x: &DMatrix<f64>| SVector::<f64, 2>::new(x[(0, 0)], x[(1, 0)]);
    for k in 0..400 {
        if k == 150 {
            let before = x1_of(&x_rel);
            x_rel = &t4 * &x_rel;
            relabelled.remap(&t, &before, &x1_of(&x_rel));
        }
        let r_rel = if k >= 150 { t * r } else { r };
        let u = plain.step(&x1_of(&x_plain), &r, &SVector::zeros());
        x_plain = &phi * &x_plain + &gamma * DMatrix::from_column_slice(2, 1, u.as_slice());
        let u = relabelled.step(&x1_of(&x_rel), &r_rel, &SVector::zeros());
        x_rel = &phi * &x_rel + &gamma * DMatrix::from_column_slice(2, 1, u.as_slice());
        if k >= 150 {
            assert!((&t4 * &x_plain - &x_rel).norm() < 1e-12, "k {k}");
        }
    }
}

#[test]
fn prefilter_is_a_first_order_lag() {
    let (a, b) = common::double_integrators(1);
    let dt = 1e-3;
    let (phi, gamma) = c2d(&a, &b, dt).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 1, &toy_weights(1)).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 1).unwrap();
    let tau = 0.05;
    let mut ctl =
        IntegralLqrController::<1, 1>::new(&lqr, &obs).unwrap().with_prefilter(&SVector::from([tau]), dt).unwrap();
    ctl.step(&SVector::zeros(), &SVector::from([0.0]), &SVector::zeros());
    for k in 1..200 {
        ctl.step(&SVector::zeros(), &SVector::from([1.0]), &SVector::zeros());
        let expected = 1.0 - (-(k as f64) * dt / tau).exp();
        assert!((ctl.filtered_reference()[0] - expected).abs() < 1e-12, "k {k}");
    }
    assert!(ctl.clone().with_prefilter(&SVector::from([-1.0]), dt).is_err());
}

#[test]
fn design_argument_errors() {
    let (a, b) = common::double_integrators(2);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let mut w = toy_weights(2);
    w.qv = DVector::from_element(3, 1.0);
    assert!(matches!(
        integral_lqr(&phi, &gamma, 2, &w).unwrap_err(),
        ControlError::DimensionMismatch { arg: "weights.qv", .. }
    ));
    let mut w = toy_weights(2);
    w.qi[1] = -1.0;
    assert!(matches!(
        integral_lqr(&phi, &gamma, 2, &w).unwrap_err(),
        ControlError::NotPositiveSemidefinite { arg: "weights.qi", .. }
    ));
    let mut w = toy_weights(2);
    w.r[(0, 0)] = 0.0;
    assert!(matches!(
        integral_lqr(&phi, &gamma, 2, &w).unwrap_err(),
        ControlError::NotPositiveDefinite { arg: "weights.r", .. }
    ));
    assert!(matches!(
        integral_lqr(&phi, &gamma, 0, &toy_weights(2)).unwrap_err(),
        ControlError::InvalidArgument { arg: "n1", .. }
    ));
    let lqr = integral_lqr(&phi, &gamma, 2, &toy_weights(2)).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 2).unwrap();
    assert!(matches!(
        IntegralLqrController::<3, 2>::new(&lqr, &obs).unwrap_err(),
        ControlError::DimensionMismatch { arg: "observer.f", .. }
    ));
}

#[test]
fn control_is_repeatable_until_advance() {
    let (a, b) = common::double_integrators(2);
    let dt = 1e-3;
    let (phi, gamma) = c2d(&a, &b, dt).unwrap();
    let lqr = integral_lqr(&phi, &gamma, 2, &toy_weights(2)).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 2).unwrap();
    let mut ctl = IntegralLqrController::<2, 2>::new(&lqr, &obs)
        .unwrap()
        .with_prefilter(&SVector::from([0.02, 0.0]), dt)
        .unwrap();
    let mut stepped = ctl.clone();
    let uff = SVector::from([0.5, -0.5]);
    for k in 0..20 {
        let x1 = SVector::from([0.01 * k as f64, -0.02]);
        let r = SVector::from([0.3, 0.1 * (k % 3) as f64]);
        let u1 = ctl.control(&x1, &r, &uff);
        let u2 = ctl.control(&x1, &r, &uff);
        assert_eq!(u1, u2);
        // Clipping: the observer is advanced with what was applied.
        let applied = u1.map(|v| v.clamp(-50.0, 50.0));
        ctl.advance(&applied);
        let u3 = stepped.step(&x1, &r, &uff);
        assert_eq!(u1, u3);
        if applied == u1 {
            assert_eq!(ctl, stepped);
        } else {
            stepped = ctl.clone();
        }
    }
}
