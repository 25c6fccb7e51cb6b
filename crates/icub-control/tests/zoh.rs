//! `c2d` and `expm` against closed-form solutions.

mod common;

use icub_control::{ControlError, c2d, expm};
use nalgebra::{DMatrix, dmatrix};

const TOL: f64 = 1e-14;

#[test]
fn double_integrator_is_exact() {
    let (a, b) = common::double_integrators(1);
    for dt in [1e-3, 0.1, 1.0, 10.0] {
        let (phi, gamma) = c2d(&a, &b, dt).unwrap();
        let phi_exact = dmatrix![1.0, dt; 0.0, 1.0];
        let gamma_exact = dmatrix![dt * dt / 2.0; dt];
        assert!(common::rel(&phi, &phi_exact) < TOL, "dt {dt}: {phi}");
        assert!(common::rel(&gamma, &gamma_exact) < TOL, "dt {dt}: {gamma}");
    }
}

#[test]
fn first_order_lag_is_exact() {
    for (a, dt) in [(-3.0, 1e-3), (-3.0, 0.5), (2.0, 0.2), (-50.0, 1.0), (-0.01, 100.0)] {
        let (phi, gamma) = c2d(&dmatrix![a], &dmatrix![2.0], dt).unwrap();
        let e = (a * dt).exp();
        assert!((phi[(0, 0)] - e).abs() <= 1e-14 * e.max(1.0), "a {a} dt {dt}");
        let g = 2.0 * (e - 1.0) / a;
        assert!((gamma[(0, 0)] - g).abs() <= 1e-13 * g.abs(), "a {a} dt {dt}: {} vs {g}", gamma[(0, 0)]);
    }
}

#[test]
fn harmonic_oscillator_is_a_rotation() {
    // x' = [[0, w], [-w, 0]] x + [0; 1] u.
    let w = 7.0;
    let a = dmatrix![0.0, w; -w, 0.0];
    let b = dmatrix![0.0; 1.0];
    for dt in [1e-3, 0.3, 2.0, 25.0] {
        let (phi, gamma) = c2d(&a, &b, dt).unwrap();
        let (s, c) = (w * dt).sin_cos();
        let phi_exact = dmatrix![c, s; -s, c];
        // Γ = ∫_0^dt e^{Aτ} dτ b = [(1 - cos wdt)/w; sin(w dt)/w]
        let gamma_exact = dmatrix![(1.0 - c) / w; s / w];
        assert!((&phi - &phi_exact).norm() < 1e-13 * (1.0 + w * dt), "dt {dt}");
        assert!((&gamma - &gamma_exact).norm() < 1e-13 * (1.0 + w * dt), "dt {dt}");
    }
}

#[test]
fn expm_of_diagonal_and_nilpotent() {
    let d = DMatrix::from_diagonal(&nalgebra::dvector![-20.0, 0.0, 1.5, 12.0]);
    let e = expm(&d).unwrap();
    for i in 0..4 {
        let x = d[(i, i)].exp();
        assert!((e[(i, i)] - x).abs() <= 1e-13 * x, "{i}: {} vs {x}", e[(i, i)]);
    }
    // Nilpotent Jordan block: e^N = I + N + N^2/2.
    let n = dmatrix![0.0, 3.0, 0.0; 0.0, 0.0, 4.0; 0.0, 0.0, 0.0];
    let exact = dmatrix![1.0, 3.0, 6.0; 0.0, 1.0, 4.0; 0.0, 0.0, 1.0];
    assert!((expm(&n).unwrap() - exact).norm() < 1e-14 * 8.0);
    assert_eq!(expm(&DMatrix::zeros(3, 3)).unwrap(), DMatrix::identity(3, 3));
}

#[test]
fn expm_group_property_on_random_matrices() {
    // e^{A} e^{A} = e^{2A} with norms that exercise every Padé degree and scaling.
    let mut rng = common::rng(7);
    for scale in [1e-3, 0.1, 0.5, 1.5, 4.0, 30.0] {
        let a = common::randn(&mut rng, 6, 6) * (scale / 6.0);
        let e1 = expm(&a).unwrap();
        let e2 = expm(&(&a * 2.0)).unwrap();
        assert!(common::rel(&(&e1 * &e1), &e2) < 1e-12, "scale {scale}");
    }
}

#[test]
fn any_sizes() {
    let (phi, gamma) = c2d(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 2), 1e-3).unwrap();
    assert_eq!((phi.shape(), gamma.shape()), ((0, 0), (0, 2)));
    let (a, _) = common::double_integrators(3);
    let (phi, gamma) = c2d(&a, &DMatrix::zeros(6, 0), 1e-3).unwrap();
    assert_eq!((phi.shape(), gamma.shape()), ((6, 6), (6, 0)));
}

#[test]
fn bad_arguments_are_named() {
    let (a, b) = common::double_integrators(2);
    let err = c2d(&DMatrix::zeros(3, 4), &DMatrix::zeros(3, 1), 1e-3).unwrap_err();
    assert!(matches!(err, ControlError::NotSquare { arg: "a", rows: 3, cols: 4 }), "{err}");
    let err = c2d(&a, &DMatrix::zeros(3, 2), 1e-3).unwrap_err();
    assert!(matches!(err, ControlError::DimensionMismatch { arg: "b", got_rows: 3, .. }), "{err}");
    let mut an = a.clone();
    an[(1, 2)] = f64::NAN;
    let err = c2d(&an, &b, 1e-3).unwrap_err();
    assert!(matches!(err, ControlError::NonFinite { arg: "a", row: 1, col: 2, .. }), "{err}");
    let mut bn = b.clone();
    bn[(3, 1)] = f64::INFINITY;
    assert!(matches!(c2d(&a, &bn, 1e-3).unwrap_err(), ControlError::NonFinite { arg: "b", row: 3, col: 1, .. }));
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = c2d(&a, &b, dt).unwrap_err();
        assert!(matches!(err, ControlError::NotPositive { arg: "dt_s", .. }), "{err}");
        assert!(err.to_string().contains("dt_s"));
    }
    assert!(matches!(expm(&DMatrix::zeros(2, 3)).unwrap_err(), ControlError::NotSquare { arg: "a", .. }));
}
