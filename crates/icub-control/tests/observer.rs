//! The reduced-order observer (report eq. 235): the estimation error obeys
//! e(k+1) = F e(k) exactly on the linear plant, for any input.

mod common;

use icub_control::{ControlError, c2d, observer_f_from_poles, reduced_observer, reduced_observer_default};
use nalgebra::{Complex, DMatrix, dmatrix};

/// Runs plant and observer `steps` samples from x(0) with z(0) = 0 under random
/// inputs; returns the estimation errors e(k) = x2(k) - x̂2(k).
fn run(
    phi: &DMatrix<f64>,
    gamma: &DMatrix<f64>,
    obs: &icub_control::ReducedObserver,
    x0: DMatrix<f64>,
    steps: usize,
    seed: u64,
) -> Vec<DMatrix<f64>> {
    let n1 = obs.n1;
    let mut rng = common::rng(seed);
    let mut x = x0;
    let mut z = DMatrix::zeros(n1, 1);
    let mut errors = Vec::new();
    for _ in 0..steps {
        let x1 = x.rows(0, n1).into_owned();
        let x2 = x.rows(n1, n1).into_owned();
        errors.push(&x2 - obs.estimate(&z, &x1));
        let u = common::randn(&mut rng, gamma.ncols(), 1) * 5.0;
        z = obs.update(&z, &x1, &u);
        x = phi * &x + gamma * &u;
    }
    errors
}

#[test]
fn default_error_decays_as_0_9_pow_k() {
    let mut rng = common::rng(11);
    let (a, b) = common::mechanical(&mut rng, 6);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let obs = reduced_observer_default(&phi, &gamma, 6).unwrap();
    assert!(obs.phi12_condition < 10.0, "Φ12 ≈ Ts I: {}", obs.phi12_condition);
    let x0 = common::randn(&mut rng, 12, 1) * 0.1;
    let errors = run(&phi, &gamma, &obs, x0, 200, 5);
    let e0 = errors[0].clone();
    for (k, e) in errors.iter().enumerate() {
        let expected = &e0 * 0.9f64.powi(k as i32);
        // Round-off: x̂2 = z + K x1 with |K| ~ 0.1/Ts, so errors of ~1e-12 |x1|/Ts.
        assert!((e - &expected).norm() <= 1e-10 * e0.norm(), "k {k}: {} vs {}", e.norm(), expected.norm());
    }
    assert!(errors[199].norm() < 1e-8 * e0.norm());
}

#[test]
fn error_follows_any_f() {
    let mut rng = common::rng(12);
    let (a, b) = common::mechanical(&mut rng, 3);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let f = observer_f_from_poles(&[Complex::new(0.5, 0.3), Complex::new(0.5, -0.3), Complex::new(-0.2, 0.0)]).unwrap();
    let obs = reduced_observer(&phi, &gamma, 3, &f).unwrap();
    let errors = run(&phi, &gamma, &obs, common::randn(&mut rng, 6, 1), 60, 6);
    let mut fk = DMatrix::identity(3, 3);
    for e in &errors {
        let expected = &fk * &errors[0];
        assert!((e - expected).norm() <= 1e-10 * errors[0].norm());
        fk = &f * fk;
    }
    // The error poles are those asked for.
    let ev = faer::Mat::from_fn(3, 3, |i, j| obs.f[(i, j)]).eigenvalues().unwrap();
    let mut mods: Vec<f64> = ev.iter().map(|c| c.norm()).collect();
    mods.sort_by(f64::total_cmp);
    assert!((mods[0] - 0.2).abs() < 1e-14 && (mods[2] - 0.34f64.sqrt()).abs() < 1e-14);
}

#[test]
fn pole_placement_validates() {
    assert!(observer_f_from_poles(&[Complex::new(1.0, 0.0)]).is_err());
    assert!(observer_f_from_poles(&[Complex::new(0.5, 0.2)]).is_err());
    assert!(observer_f_from_poles(&[Complex::new(0.5, 0.2), Complex::new(0.5, 0.2)]).is_err());
    let err = observer_f_from_poles(&[Complex::new(f64::NAN, 0.0)]).unwrap_err();
    assert!(matches!(err, ControlError::InvalidArgument { arg: "poles", .. }));
    let f = observer_f_from_poles(&[Complex::new(0.9, 0.0), Complex::new(0.8, 0.0)]).unwrap();
    assert_eq!(f, dmatrix![0.9, 0.0; 0.0, 0.8]);
}

#[test]
fn singular_phi12_reports_its_condition() {
    // x2 does not drive x1 at all: Φ12 = 0.
    let phi = dmatrix![1.0, 0.0; 0.0, 0.9];
    let gamma = dmatrix![0.0; 1.0];
    let err = reduced_observer_default(&phi, &gamma, 1).unwrap_err();
    assert!(
        matches!(err, ControlError::IllConditioned { what: "Phi12", condition, .. } if condition.is_infinite()),
        "{err}"
    );
    // Nearly singular.
    let phi = dmatrix![1.0, 0.0, 1e-3, 0.0; 0.0, 1.0, 1e-3, 1e-18; 0.0, 0.0, 1.0, 0.0; 0.0, 0.0, 0.0, 1.0];
    let err = reduced_observer_default(&phi, &DMatrix::zeros(4, 2), 2).unwrap_err();
    match err {
        ControlError::IllConditioned { condition, limit, .. } => assert!(condition > limit && condition.is_finite()),
        other => panic!("{other}"),
    }
}

#[test]
fn argument_errors() {
    let (a, b) = common::double_integrators(2);
    let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap();
    let err = reduced_observer_default(&phi, &gamma, 1).unwrap_err();
    assert!(matches!(err, ControlError::InvalidArgument { arg: "n1", .. }));
    let err = reduced_observer(&phi, &gamma, 2, &(DMatrix::identity(2, 2) * 1.01)).unwrap_err();
    assert!(matches!(err, ControlError::InvalidArgument { arg: "f", .. }), "{err}");
    let err = reduced_observer(&phi, &gamma, 2, &DMatrix::identity(3, 3)).unwrap_err();
    assert!(matches!(err, ControlError::DimensionMismatch { arg: "f", .. }));
    let err = reduced_observer_default(&phi, &DMatrix::zeros(3, 2), 2).unwrap_err();
    assert!(matches!(err, ControlError::DimensionMismatch { arg: "gamma", .. }));
}
