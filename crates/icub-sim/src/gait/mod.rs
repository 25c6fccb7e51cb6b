//! Gaits: the joint-space references the closed loop tracks ([`Reference`]),
//! and the signal tools they are built with.
//!
//! | file | gait |
//! |---|---|
//! | [`reference`](mod@reference) | what the closed loop asks of a gait; a held pose |
//! | [`step`] | the IK step generator (the ground walks) |
//! | [`static_gait`] | the report's static gait, Tables 1 and 2 |
//! | [`human`] | Winter's human stride, filtered and scaled (report 8.5-8.6) |
//! | [`record`] | gait data files: columns, units and signs of one's own CSV |
//! | [`table`] | a reference from a table of times and joint angles (splined) |
//! | [`weight_shift`] | the frontal plane's weight shift, synchronised with the static gait |
//! | [`signal`] | filters, splines and spectra for gait data |
//! | [`error`] | why a gait cannot be built or sampled |

pub mod error;
pub mod human;
pub mod record;
pub mod reference;
pub mod signal;
pub mod static_gait;
pub mod step;
pub mod table;
pub mod weight_shift;

use std::path::Path;

use icub_dynamics::Model;
use serde::{Deserialize, Serialize};

pub use error::TableError;
pub use human::{HumanGait, HumanGaitError, HumanGaitOptions};
pub use reference::{GaitError, GaitStart, HoldParams, HoldPose, RefSample, Reference};
pub use static_gait::{Interpolation, StaticGait, StaticGaitParams, Timing};
pub use step::{StepGait, StepParams};
pub use table::{Table, TableReference, TimeBase};
pub use weight_shift::{WeightShift, WeightShiftError, parallel_legs};

/// The `[gait]` table of a scenario: which gait, and its parameters. Each
/// payload builds its own gait; a new gait is one file and one variant here.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum GaitSpec {
    /// The IK step generator ([`StepGait`]).
    Step(StepParams),
    /// The report's static gait, Table 1 and 2 ([`StaticGait`]).
    Static(StaticGaitParams),
    /// Hold a constant pose ([`HoldPose`]).
    Hold(HoldParams),
    /// Winter's human stride, repeated (report section 8.5, [`HumanGait`]).
    Human(HumanGaitOptions),
}

impl GaitSpec {
    /// The gait on `model` and the state it starts from; a data file named
    /// by the gait is read from `base_dir` (the scenario file's folder).
    pub fn build(&self, model: &Model, base_dir: Option<&Path>) -> Result<GaitStart, GaitError> {
        match self {
            GaitSpec::Step(p) => p.build(model),
            GaitSpec::Static(p) => p.build(model),
            GaitSpec::Hold(p) => Ok(p.build()),
            GaitSpec::Human(o) => o.build(base_dir),
        }
    }
}
