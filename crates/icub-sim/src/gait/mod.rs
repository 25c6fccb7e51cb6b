//! Gaits: joint-space references the simulator tracks.

pub mod step;

pub use step::{StepGait, StepParams};
