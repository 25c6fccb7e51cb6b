//! Discrete-time control building blocks (report sections 7-8): zero-order-hold
//! discretisation, the discrete algebraic Riccati equation and LQR, LQR with
//! integral action, the reduced-order observer, a fixed-size runtime
//! controller, the second-order PD design of section 8.2 ([`second_order`]) and
//! the adjoint repetitive controller of section 8.3 ([`repetitive`]).
//!
//! This crate takes plain state-space matrices (nalgebra `DMatrix<f64>` at
//! design time, `SMatrix` at run time) and knows nothing about robots; it is
//! tested on toy plants. Report = Dodd, Owens, Zhang, Huq, *iCub robot
//! modelling and control of its biped locomotion*, Sheffield ACSE Research
//! Report 1007; equation numbers are the report's.
//!
//! # Design flow (report section 7)
//!
//! ```
//! use icub_control::{c2d, integral_lqr, reduced_observer_default, IntegralLqrController, IntegralWeights};
//! use nalgebra::{DMatrix, DVector, SVector};
//!
//! // Continuous plant x = (q, qd): two unit-inertia joints, qdd = u.
//! let mut a = DMatrix::zeros(4, 4);
//! a[(0, 2)] = 1.0;
//! a[(1, 3)] = 1.0;
//! let mut b = DMatrix::zeros(4, 2);
//! b[(2, 0)] = 1.0;
//! b[(3, 1)] = 1.0;
//! let (phi, gamma) = c2d(&a, &b, 1e-3).unwrap(); // eq. 234, Ts = 1 ms
//!
//! let weights = IntegralWeights {
//!     qp: DVector::from_element(2, 1e4),
//!     qv: DVector::from_element(2, 1.0),
//!     qi: DVector::from_element(2, 1e-1),
//!     r: DMatrix::identity(2, 2),
//! };
//! let lqr = integral_lqr(&phi, &gamma, 2, &weights).unwrap(); // eq. 236-239
//! let obs = reduced_observer_default(&phi, &gamma, 2).unwrap(); // eq. 235, F = 0.9 I
//! let mut ctl = IntegralLqrController::<2, 2>::new(&lqr, &obs).unwrap();
//! let u = ctl.step(&SVector::zeros(), &SVector::from([0.1, 0.0]), &SVector::zeros());
//! assert!(u[0] > 0.0);
//! ```
//!
//! # Conventions
//!
//! - Discrete time: `x(k+1) = Φ x(k) + Γ u(k)`; `u = -K x` for state feedback
//!   (python-control's sign).
//! - States are ordered `x = (x1, x2)` with `x1` the measured positions and
//!   `x2` the rates; integrators `x_a` follow: `x_d = (x1, x2, x_a)`.
//! - Units are the caller's (SI, rad); the sampling time is `dt_s` in seconds.
//! - Shapes are given as (rows × cols); errors name the argument.

mod check;
pub mod error;
pub mod integral;
pub mod observer;
pub mod repetitive;
pub mod riccati;
pub mod runtime;
pub mod second_order;
pub mod zoh;

pub use error::{ControlError, Result};
pub use integral::{IntegralLqr, IntegralWeights, augment, integral_lqr};
pub use observer::{
    MAX_PHI12_CONDITION, ReducedObserver, observer_f_from_poles, reduced_observer, reduced_observer_default,
};
pub use repetitive::{AdjointRc, Convergence, MAX_SIGNAL_VALUES, lifted_norm, markov_parameters, truncation_taps};
pub use riccati::{Dare, DareMethod, DareOptions, Dlqr, dare, dare_with, dlqr};
pub use runtime::IntegralLqrController;
pub use second_order::{PdStructure, SecondOrderDesign, SecondOrderPlant, second_order_pd};
pub use zoh::{c2d, expm};

pub use nalgebra;
