//! Simulation of the walking iCub: integrators now; gaits, the hybrid
//! single-support/impact loop, scenarios and logging as they land (issue 3 on).

pub mod integrator;
pub mod summary;
