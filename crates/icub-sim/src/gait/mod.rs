//! Gaits: joint-space references the simulator tracks.

pub mod human;
pub mod static_gait;
pub mod step;

pub use human::{HumanGait, HumanGaitError, HumanGaitOptions};
pub use static_gait::{Interpolation, StaticGait, StaticGaitParams, Timing};
pub use step::{StepGait, StepParams};
