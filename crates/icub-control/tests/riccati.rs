//! DARE / DLQR: residuals, stability, agreement with an independent Riccati
//! recursion, and the typed failures of systems without a stabilising solution.

mod common;

use std::time::{Duration, Instant};

use icub_control::{ControlError, c2d, dare, dlqr};
use nalgebra::{DMatrix, dmatrix};

/// The Riccati difference equation run to its fixed point (linear convergence):
/// an independent, slow reference for well-damped problems.
fn riccati_recursion(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> DMatrix<f64> {
    let mut s = q.clone();
    for _ in 0..200_000 {
        let bsa = b.transpose() * &s * a;
        let k = (r + b.transpose() * &s * b).lu().solve(&bsa).unwrap();
        let next = a.transpose() * &s * a - bsa.transpose() * k + q;
        let done = (&next - &s).norm() <= 1e-15 * next.norm();
        s = (&next + next.transpose()) * 0.5;
        if done {
            break;
        }
    }
    s
}

#[test]
fn scalar_dare_has_the_closed_form() {
    // a^2 s - s - a^2 b^2 s^2/(r + b^2 s) + q = 0  <=>  b^2 s^2 + (r - a^2 r - q b^2) s - q r = 0.
    for (a, b, q, r) in [(1.0, 1.0, 1.0, 1.0), (2.0, 0.5, 3.0, 0.1), (0.5, 1.0, 0.0, 1.0), (-1.5, 2.0, 1e-3, 10.0)] {
        let sol = dare(&dmatrix![a], &dmatrix![b], &dmatrix![q], &dmatrix![r]).unwrap();
        let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
        let s = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        assert!((sol.s[(0, 0)] - s).abs() <= 1e-13 * s.max(1.0), "{a} {b} {q} {r}: {} vs {s}", sol.s[(0, 0)]);
        let k = a * b * s / (r + b * b * s);
        assert!((sol.k[(0, 0)] - k).abs() <= 1e-13 * k.abs().max(1.0));
        assert!(sol.residual < 1e-14, "{}", sol.residual);
    }
}

#[test]
fn double_integrator_lqr() {
    let (a, b) = common::double_integrators(1);
    let (phi, gamma) = c2d(&a, &b, 0.01).unwrap();
    let q = DMatrix::identity(2, 2);
    let r = dmatrix![0.1];
    let lq = dlqr(&phi, &gamma, &q, &r).unwrap();
    assert!(lq.residual < 1e-12);
    let reference = riccati_recursion(&phi, &gamma, &q, &r);
    assert!(common::rel(&lq.s, &reference) < 1e-9, "{}", common::rel(&lq.s, &reference));
    let a_cl = &phi - &gamma * &lq.k;
    let rho = common::spectral_radius(&a_cl);
    assert!(rho < 1.0);
    let e_max = lq.e.iter().map(|c| c.norm()).fold(0.0, f64::max);
    assert!((e_max - rho).abs() < 1e-12);
}

#[test]
fn random_stabilisable_systems() {
    let mut rng = common::rng(42);
    for trial in 0..60 {
        let n = 1 + trial % 18;
        let m = 1 + (trial / 3) % n.min(6);
        // Random A with some eigenvalues outside the unit circle; random B makes it controllable.
        let a = common::randn(&mut rng, n, n) * (1.3 / (n as f64).sqrt());
        let b = common::randn(&mut rng, n, m);
        let c = common::randn(&mut rng, n, n);
        let q = &c * c.transpose();
        let r = common::spd(&mut rng, m, 0.5);
        let lq = dlqr(&a, &b, &q, &r).unwrap_or_else(|e| panic!("trial {trial} (n {n}, m {m}): {e}"));
        assert!(lq.residual < 1e-10, "trial {trial}: residual {}", lq.residual);
        let rho = common::spectral_radius(&(&a - &b * &lq.k));
        assert!(rho < 1.0, "trial {trial}: rho {rho}");
        assert!(lq.e.iter().all(|e| e.norm() < 1.0));
        assert_eq!(lq.e.len(), n);
        // S symmetric positive semi-definite.
        assert!((&lq.s - lq.s.transpose()).norm() <= 1e-14 * lq.s.norm());
        assert!(lq.s.clone().symmetric_eigenvalues().min() > -1e-10 * lq.s.norm());
        if n <= 8 && rho < 0.98 {
            let reference = riccati_recursion(&a, &b, &q, &r);
            assert!(common::rel(&lq.s, &reference) < 1e-8, "trial {trial}: {}", common::rel(&lq.s, &reference));
        }
    }
}

#[test]
fn singular_q_and_stable_a() {
    // Q = 0 with a stable A: S = 0, K = 0.
    let a = dmatrix![0.5, 0.1; 0.0, -0.3];
    let b = dmatrix![1.0; 0.0];
    let sol = dare(&a, &b, &DMatrix::zeros(2, 2), &dmatrix![1.0]).unwrap();
    assert_eq!(sol.s, DMatrix::zeros(2, 2));
    assert!(sol.spectral_radius_bound < 1.0);
    // Rank-one Q on an unstable but controllable plant.
    let a = dmatrix![1.2, 1.0; 0.0, 0.9];
    let b = dmatrix![0.0; 1.0];
    let q = dmatrix![1.0, 0.0; 0.0, 0.0];
    let sol = dare(&a, &b, &q, &dmatrix![1.0]).unwrap();
    assert!(sol.residual < 1e-13);
    assert!(common::spectral_radius(&(&a - &b * &sol.k)) < 1.0);
}

fn assert_quick<T>(f: impl FnOnce() -> T) -> T {
    let t0 = Instant::now();
    let out = f();
    assert!(t0.elapsed() < Duration::from_millis(200), "took {:?}", t0.elapsed());
    out
}

#[test]
fn unstabilisable_unstable_mode_fails_fast() {
    // Mode 1.5 is not reached by B.
    let a = dmatrix![1.5, 0.0; 0.0, 0.5];
    let b = dmatrix![0.0; 1.0];
    let err = assert_quick(|| dare(&a, &b, &DMatrix::identity(2, 2), &dmatrix![1.0]).unwrap_err());
    assert!(matches!(err, ControlError::NotStabilisable { iterations } if iterations < 15), "{err}");
    assert!(err.to_string().contains("no stabilising solution"));

    // The same in an 18-state system: an uncontrollable unstable block hidden by a rotation.
    let mut rng = common::rng(3);
    let n = 18;
    let mut a = common::randn(&mut rng, n, n) * 0.2;
    for j in 0..n {
        a[(n - 1, j)] = 0.0;
    }
    a[(n - 1, n - 1)] = 1.05;
    let mut b = common::randn(&mut rng, n, 6);
    for j in 0..6 {
        b[(n - 1, j)] = 0.0;
    }
    let t = common::randn(&mut rng, n, n) + DMatrix::identity(n, n) * 3.0;
    let ti = t.clone().try_inverse().unwrap();
    let (a, b) = (&ti * &a * &t, &ti * &b);
    // Round-off leaks a little of B into the hidden mode, so the doubling may settle on a
    // huge, non-stabilising S instead of overflowing: either way a typed error, quickly.
    let err = assert_quick(|| dare(&a, &b, &DMatrix::identity(n, n), &DMatrix::identity(6, 6)).unwrap_err());
    assert!(matches!(err, ControlError::NotStabilisable { .. } | ControlError::NotStabilising { .. }), "{err}");
}

#[test]
fn uncontrollable_mode_on_the_unit_circle_fails_fast() {
    // An integrator that B cannot reach, weighted by Q: the cost grows without bound.
    let a = dmatrix![1.0, 0.0; 0.0, 0.5];
    let b = dmatrix![0.0; 1.0];
    let err = assert_quick(|| dare(&a, &b, &DMatrix::identity(2, 2), &dmatrix![1.0]).unwrap_err());
    assert!(matches!(err, ControlError::RiccatiNotConverged { .. } | ControlError::NotStabilisable { .. }), "{err}");
}

#[test]
fn undetectable_mode_on_the_unit_circle_is_not_stabilising() {
    // Double integrator with Q = 0: the maximal solution S = 0 leaves both poles at 1.
    let (a, b) = common::double_integrators(1);
    let (phi, gamma) = c2d(&a, &b, 0.1).unwrap();
    let err = assert_quick(|| dare(&phi, &gamma, &DMatrix::zeros(2, 2), &dmatrix![1.0]).unwrap_err());
    assert!(matches!(err, ControlError::NotStabilising { .. }), "{err}");
    // Rotation (|λ| = 1) unobserved by Q.
    let (s, c) = 0.3f64.sin_cos();
    let a = dmatrix![c, s; -s, c];
    let err = assert_quick(|| dare(&a, &dmatrix![0.0; 1.0], &DMatrix::zeros(2, 2), &dmatrix![1.0]).unwrap_err());
    assert!(matches!(err, ControlError::NotStabilising { .. }), "{err}");
}

#[test]
fn weight_errors_are_typed_and_named() {
    let a = dmatrix![1.1, 0.2; 0.0, 0.9];
    let b = dmatrix![0.0; 1.0];
    let q = DMatrix::identity(2, 2);
    let err = dare(&a, &b, &q, &dmatrix![0.0]).unwrap_err();
    assert!(matches!(err, ControlError::NotPositiveDefinite { arg: "r", .. }), "{err}");
    let err = dare(&a, &b, &q, &dmatrix![-2.0]).unwrap_err();
    assert!(matches!(err, ControlError::NotPositiveDefinite { arg: "r", min_eigenvalue } if min_eigenvalue == -2.0));
    let err = dare(&a, &b, &dmatrix![1.0, 0.0; 0.0, -1e-3], &dmatrix![1.0]).unwrap_err();
    assert!(matches!(err, ControlError::NotPositiveSemidefinite { arg: "q", .. }), "{err}");
    // Indefinite, not diagonal.
    let err = dare(&a, &b, &dmatrix![1.0, 2.0; 2.0, 1.0], &dmatrix![1.0]).unwrap_err();
    assert!(
        matches!(err, ControlError::NotPositiveSemidefinite { arg: "q", min_eigenvalue } if (min_eigenvalue + 1.0).abs() < 1e-12)
    );
    let err = dare(&a, &b, &dmatrix![1.0, 0.5; 0.0, 1.0], &dmatrix![1.0]).unwrap_err();
    assert!(matches!(err, ControlError::NotSymmetric { arg: "q", .. }), "{err}");
    // PSD but singular, not diagonal: accepted.
    assert!(dare(&a, &b, &dmatrix![1.0, 1.0; 1.0, 1.0], &dmatrix![1.0]).is_ok());
}

#[test]
fn shape_and_finiteness_errors_are_named() {
    let a = dmatrix![1.1, 0.2; 0.0, 0.9];
    let b = dmatrix![0.0; 1.0];
    let q = DMatrix::identity(2, 2);
    let r = dmatrix![1.0];
    let e = dare(&DMatrix::zeros(2, 3), &b, &q, &r).unwrap_err();
    assert!(matches!(e, ControlError::NotSquare { arg: "a", .. }));
    let e = dare(&a, &DMatrix::zeros(3, 1), &q, &r).unwrap_err();
    assert!(matches!(e, ControlError::DimensionMismatch { arg: "b", .. }));
    let e = dare(&a, &b, &DMatrix::identity(3, 3), &r).unwrap_err();
    assert!(matches!(e, ControlError::DimensionMismatch { arg: "q", expected_rows: 2, .. }));
    let e = dare(&a, &b, &q, &DMatrix::identity(2, 2)).unwrap_err();
    assert!(matches!(e, ControlError::DimensionMismatch { arg: "r", expected_rows: 1, .. }));
    let mut qn = q.clone();
    qn[(0, 1)] = f64::NAN;
    assert!(matches!(dare(&a, &b, &qn, &r).unwrap_err(), ControlError::NonFinite { arg: "q", row: 0, col: 1, .. }));
    assert!(matches!(
        dare(&a, &b, &q, &dmatrix![f64::INFINITY]).unwrap_err(),
        ControlError::NonFinite { arg: "r", .. }
    ));
}
