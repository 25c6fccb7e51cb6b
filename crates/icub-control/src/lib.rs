//! Discrete-time control building blocks (report sections 7-8): zero-order-hold
//! discretisation, discrete LQR with integral action, the reduced-order
//! observer, the second-order PD design and adjoint repetitive control.
//!
//! This crate takes plain state-space matrices and knows nothing about robots.
//! Its contents arrive with issue 4 (section 7) and issue 5 (section 8); for
//! now it is an empty member of the workspace so the layout is fixed.
