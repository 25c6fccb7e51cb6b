//! Simulation of the walking iCub: gaits, the fixed-step hybrid simulator
//! (single support, impact, relabelling; report section 6), run records and
//! the `icub-sim` CLI.
//!
//! Data flow: parameters → [`icub_dynamics::Model`] → a [`controller::Controller`]
//! tracking a [`reference::Reference`] → [`sim::simulate`] → a [`record::Recorder`].

pub mod balance;
pub mod controller;
pub mod feasibility;
pub mod gait;
pub mod gait_search;
pub mod harness;
pub mod integrator;
pub mod lateral;
pub mod log;
pub mod lqr;
pub mod pd2;
pub mod perturb;
pub mod rc;
pub mod record;
pub mod reference;
pub mod scenario;
pub mod signal;
pub mod sim;
pub mod strict;
pub mod summary;
pub mod sweep;
pub mod swing_foot;
pub mod tracking;

pub use controller::{Controller, JointPd, Measurement};
pub use record::{
    ImpactEvent, LateralSample, LateralSummary, MemoryRecorder, NullRecorder, Outcome, Recorder, Sample, Summary,
};
pub use reference::{GaitError, RefSample, Reference};
pub use sim::{Companion, Integrator, SimError, SimOptions, simulate, simulate_with};
