//! Scenarios: a model, a gait, a controller and simulation options in one
//! TOML file, validated strictly (an unknown key is an error naming the key
//! path and line). Built-in scenarios are embedded in the binary.

pub mod lateral;

use std::path::{Path, PathBuf};

use icub_dynamics::{Model, ParamError, Params, nalgebra::Vector6};
use serde::{Deserialize, Serialize};

use crate::analysis::tracking::{TrackingReport, TrackingStats};
use crate::control::perturbed::{Perturbation, PerturbationError, Perturbed};
use crate::control::{Controller, DesignContext, DesignError, Designed, RcInfo};
use crate::engine::{SimError, SimOptions, Simulator};
use crate::gait::{GaitError, GaitStart, Reference};
use crate::io::parse::ParseError;
use crate::record::{LateralSummary, Recorder, Summary};
use crate::run::{ClosedLoop, CoupledPlane, LateralPlane};
use lateral::{LateralError, LateralSpec};

pub use crate::control::ControllerSpec;
pub use crate::gait::GaitSpec;

/// The built-in scenarios: (name, TOML text); [`DEFAULT_SCENARIO`] is the default.
pub const BUILTIN: [(&str, &str); 12] = [
    ("walk_pd", include_str!("../../../scenarios/walk_pd.toml")),
    ("static_walk_lqr", include_str!("../../../scenarios/static_walk_lqr.toml")),
    ("static_step_lqr", include_str!("../../../scenarios/static_step_lqr.toml")),
    ("walk_fast", include_str!("../../../scenarios/walk_fast.toml")),
    ("walk_tipping", include_str!("../../../scenarios/walk_tipping.toml")),
    ("hold_pinned", include_str!("../../../scenarios/hold_pinned.toml")),
    ("fast_static_pd", include_str!("../../../scenarios/fast_static_pd.toml")),
    ("human_pd", include_str!("../../../scenarios/human_pd.toml")),
    ("human_pd_rc", include_str!("../../../scenarios/human_pd_rc.toml")),
    ("human_pd_smoothed", include_str!("../../../scenarios/human_pd_smoothed.toml")),
    ("human_icub_rc", include_str!("../../../scenarios/human_icub_rc.toml")),
    ("static_walk_both_planes", include_str!("../../../scenarios/static_walk_both_planes.toml")),
];

/// Name of the scenario `cargo run --release` runs.
pub const DEFAULT_SCENARIO: &str = "human_icub_rc";

/// A scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub model: ModelSpec,
    #[serde(default)]
    pub sim: SimOptions,
    pub gait: GaitSpec,
    pub controller: ControllerSpec,
    #[serde(default)]
    pub initial: InitialSpec,
    /// Model mismatch, disturbances, sensor noise, initial offsets ([`crate::control::perturbed`]).
    #[serde(default)]
    pub perturbation: Perturbation,
    /// The frontal plane, simulated beside the sagittal one ([`crate::io::scenario::lateral`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<LateralSpec>,
}

/// Which parameters the plant uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// `"icub"`, `"icub_with_armature"`, or a path to a .json/.toml parameter
    /// file (relative paths are taken from the scenario file's folder).
    #[serde(default = "default_params")]
    pub params: String,
    /// Overrides the parameter set's `use_com_offsets` when given.
    #[serde(default)]
    pub use_com_offsets: Option<bool>,
}

fn default_params() -> String {
    "icub".into()
}

impl Default for ModelSpec {
    fn default() -> Self {
        ModelSpec { params: default_params(), use_com_offsets: None }
    }
}

/// The initial state; by default the gait's starting pose at rest.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    pub q0: Option<[f64; 6]>,
    pub qd0: Option<[f64; 6]>,
}

/// Everything a run of a scenario reports.
#[derive(Clone, Debug, PartialEq)]
pub struct RunReport {
    pub summary: Summary,
    /// Per-period errors, mean torques and phase lag ([`crate::analysis::tracking`]), cut
    /// at the gait's period (human gait) or over the whole run.
    pub tracking: TrackingReport,
    /// The repetitive loop's design, when there is one.
    pub repetitive: Option<RcInfo>,
    /// Things the user should know (e.g. a learning gain outside its bound).
    pub warnings: Vec<String>,
    /// The lateral plane's totals, in a two-plane run.
    pub lateral: Option<LateralSummary>,
}

/// A scenario's plant model, reference, controller and initial state ([`Scenario::build`]).
pub struct Built {
    /// The nominal model the controller is designed on.
    pub model: Model,
    /// The simulated robot: the nominal model, or its perturbed masses and inertias.
    pub plant: Model,
    /// The simulation options the run uses (the scenario's; clipping moves into
    /// [`Perturbed`] when a torque disturbance acts).
    pub sim: SimOptions,
    pub reference: Box<dyn Reference>,
    pub controller: Box<dyn Controller>,
    /// Initial joint angles (rad) and rates (rad/s).
    pub q0: Vector6<f64>,
    pub qd0: Vector6<f64>,
    pub repetitive: Option<RcInfo>,
    pub warnings: Vec<String>,
    /// The lateral plane of a two-plane run.
    pub lateral: Option<LateralPlane>,
}

/// What a caller supplies in place of a scenario's own tables ([`Scenario::build_with`]).
#[derive(Default)]
pub struct Overrides {
    /// A controller in place of `[controller]` (one written in Python, say).
    pub controller: Option<Box<dyn Controller>>,
    /// A gait and its initial state in place of `[gait]` (a table reference, say);
    /// `[initial]` still overrides the state.
    pub gait: Option<GaitStart>,
}

/// Why a scenario cannot run. Every variant names the scenario (or its file).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("scenario {source_name}: {source}")]
    Parse { source_name: String, source: ParseError },
    #[error("unknown built-in scenario `{0}` (see `icub-sim scenarios`)")]
    UnknownBuiltin(String),
    #[error("cannot read scenario `{path}`: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("scenario `{scenario}`: parameters: {source}")]
    Params { scenario: String, source: ParamError },
    #[error("scenario `{scenario}`: controller: {source}")]
    Design { scenario: String, source: DesignError },
    #[error("scenario `{scenario}`: gait: {source}")]
    Gait { scenario: String, source: GaitError },
    #[error("scenario `{scenario}`: {source}")]
    Perturbation { scenario: String, source: PerturbationError },
    #[error("scenario `{scenario}`: lateral: {source}")]
    Lateral { scenario: String, source: LateralError },
    /// A caller that changes a built-in scenario found it not as built (the gait search).
    #[error("scenario `{scenario}`: {user} needs {needs}")]
    NotAsBuilt { scenario: String, user: &'static str, needs: &'static str },
    #[error(transparent)]
    Sim(#[from] SimError),
}

impl Scenario {
    /// Parses TOML; `source_name` (a path or built-in name) appears in errors.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Scenario, ScenarioError> {
        crate::io::parse::from_toml(text)
            .map_err(|source| ScenarioError::Parse { source_name: source_name.to_string(), source })
    }

    /// Parses the same layout from JSON (e.g. a Python dict); `source_name` appears in errors.
    pub fn from_json_str(text: &str, source_name: &str) -> Result<Scenario, ScenarioError> {
        crate::io::parse::from_json(text)
            .map_err(|source| ScenarioError::Parse { source_name: source_name.to_string(), source })
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
        let (_, text) =
            BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| ScenarioError::UnknownBuiltin(name.into()))?;
        Scenario::from_toml_str(text, name)
    }

    /// A scenario file, or a built-in name when no such file exists.
    pub fn load(name_or_path: &str) -> Result<(Scenario, Option<PathBuf>), ScenarioError> {
        let path = Path::new(name_or_path);
        let io = |source| ScenarioError::Io { path: path.to_path_buf(), source };
        if path.exists() {
            let text = std::fs::read_to_string(path).map_err(io)?;
            Ok((Scenario::from_toml_str(&text, name_or_path)?, Some(path.to_path_buf())))
        } else if name_or_path.ends_with(".toml") {
            Err(io(std::io::ErrorKind::NotFound.into()))
        } else {
            Ok((Scenario::builtin(name_or_path)?, None))
        }
    }

    /// Builds the plant model (relative parameter paths from `base_dir`).
    pub fn model(&self, base_dir: Option<&Path>) -> Result<Model, ScenarioError> {
        let scenario = self.name.clone();
        let mut params = match self.model.params.as_str() {
            "icub" => Params::icub(),
            "icub_with_armature" => Params::icub_with_armature(),
            file => {
                let p = base_dir.map_or_else(|| PathBuf::from(file), |d| d.join(file));
                Params::from_file(p).map_err(|source| ScenarioError::Params { scenario: scenario.clone(), source })?
            }
        };
        if let Some(u) = self.model.use_com_offsets {
            params.use_com_offsets = u;
        }
        Model::new(params).map_err(|source| ScenarioError::Params { scenario, source })
    }

    /// Builds everything and runs it, feeding `recorder`.
    pub fn run(&self, base_dir: Option<&Path>, recorder: &mut dyn Recorder) -> Result<Summary, ScenarioError> {
        self.run_report(base_dir, recorder).map(|r| r.summary)
    }

    /// [`Scenario::run`] with the tracking statistics, the repetitive design and warnings.
    pub fn run_report(&self, base_dir: Option<&Path>, recorder: &mut dyn Recorder) -> Result<RunReport, ScenarioError> {
        Scenario::run_built(self.build(base_dir)?, recorder)
    }

    /// Runs what [`Scenario::build`] made: a caller that must validate the
    /// scenario before opening its logs builds first, then runs.
    pub fn run_built(built: Built, recorder: &mut dyn Recorder) -> Result<RunReport, ScenarioError> {
        let Built { plant, sim, mut reference, mut controller, q0, qd0, repetitive, warnings, mut lateral, .. } = built;
        let mut stats = TrackingStats::new(reference.period_s(), sim.dt_control_s);
        let plant = Simulator::new(plant, sim, q0, qd0)?;
        let mut run = ClosedLoop::new(plant, reference.as_mut(), controller.as_mut());
        if let Some(l) = lateral.as_mut() {
            run = run.with_coupled(l as &mut dyn CoupledPlane);
        }
        let summary = run.run(&mut (&mut stats, recorder))?;
        let lateral = lateral.map(|l| l.summary());
        Ok(RunReport { summary, tracking: stats.report(), repetitive, warnings, lateral })
    }

    /// The pieces [`Scenario::run`] simulates, built and validated: for
    /// callers that drive the loop themselves (benchmarks, latency harness).
    /// Each table builds its own part: [`GaitSpec::build`], [`ControllerSpec::build`],
    /// [`Perturbation`], [`LateralSpec::build`].
    pub fn build(&self, base_dir: Option<&Path>) -> Result<Built, ScenarioError> {
        self.build_with(base_dir, Overrides::default())
    }

    /// [`Scenario::build`] with a caller's controller or gait in place of the
    /// scenario's own; the rest (model, `[initial]`, perturbation, options) as
    /// written. A gait override cannot drive a `[lateral]` plane, whose weight
    /// shift is timed by the scenario's own gait.
    pub fn build_with(&self, base_dir: Option<&Path>, overrides: Overrides) -> Result<Built, ScenarioError> {
        let scenario = || self.name.clone();
        let model = self.model(base_dir)?;
        if overrides.gait.is_some() && self.lateral.is_some() {
            return Err(ScenarioError::NotAsBuilt {
                scenario: scenario(),
                user: "a reference given by the caller",
                needs: "a scenario without a [lateral] plane",
            });
        }
        let GaitStart { reference, q0, qd0 } = match overrides.gait {
            Some(g) => g,
            None => self
                .gait
                .build(&model, base_dir)
                .map_err(|source| ScenarioError::Gait { scenario: scenario(), source })?,
        };
        let Designed { controller, repetitive, warnings } = match overrides.controller {
            Some(controller) => Designed { controller, repetitive: None, warnings: Vec::new() },
            None => {
                let dt_s = self.sim.dt_control_s;
                let ctx = DesignContext { model: &model, dt_s, reference_period_s: reference.period_s() };
                self.controller.build(&ctx).map_err(|source| ScenarioError::Design { scenario: scenario(), source })?
            }
        };
        let q0 = self.initial.q0.map_or(q0, Vector6::from);
        let qd0 = self.initial.qd0.map_or(qd0, Vector6::from);
        let p = &self.perturbation;
        p.validate().map_err(|source| ScenarioError::Perturbation { scenario: scenario(), source })?;
        let (q0, qd0) = p.initial_state(q0, qd0);
        let plant = if *p == (Perturbation { seed: p.seed, ..Perturbation::default() }) {
            model.clone()
        } else {
            Model::new(p.plant_params(model.params()))
                .map_err(|source| ScenarioError::Params { scenario: scenario(), source })?
        };
        let mut sim = self.sim;
        let controller: Box<dyn Controller> = if p.acts_on_the_loop() {
            // The wrapper clips the command and then adds the disturbance (crate::control::perturbed).
            let clip = std::mem::replace(&mut sim.saturate_torques, false);
            Box::new(Perturbed::new(controller, *p, &plant, clip))
        } else {
            controller
        };
        let lateral = match &self.lateral {
            Some(spec) => Some(
                spec.build(base_dir, &self.gait, &model, &sim)
                    .map_err(|source| ScenarioError::Lateral { scenario: scenario(), source })?,
            ),
            None => None,
        };
        Ok(Built { model, plant, sim, reference, controller, q0, qd0, repetitive, warnings, lateral })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::NullRecorder;

    #[test]
    fn builtins_parse() {
        for (name, _) in BUILTIN {
            let s = Scenario::builtin(name).unwrap();
            assert_eq!(s.name, name);
        }
        assert!(matches!(Scenario::builtin("nope"), Err(ScenarioError::UnknownBuiltin(_))));
    }

    #[test]
    fn unknown_keys_name_the_key_path_and_line() {
        let text = BUILTIN[0].1.replace("step_height_m = 0.025", "step_height_m = 0.025\nstep_hieght_m = 0.02");
        let msg = Scenario::from_toml_str(&text, "x.toml").unwrap_err().to_string();
        assert!(msg.contains("step_hieght_m") && msg.contains("x.toml"), "{msg}");
        assert!(msg.contains("line"), "{msg}");
        let text = BUILTIN[0].1.replace("duration_s = 10.0", "duration_s = 10.0\ndt = 0.1");
        let msg = Scenario::from_toml_str(&text, "y").unwrap_err().to_string();
        assert!(msg.contains("dt") && msg.contains("sim"), "{msg}");
        let text = BUILTIN[0].1.replace("kind = \"computed_torque\"", "kind = \"magic\"");
        let msg = Scenario::from_toml_str(&text, "z").unwrap_err().to_string();
        assert!(msg.contains("magic"), "{msg}");
    }

    #[test]
    fn invalid_values_are_named() {
        let mut s = Scenario::builtin("walk_pd").unwrap();
        s.controller =
            ControllerSpec::ComputedTorque(crate::control::ComputedTorqueParams { wn_rad_s: -1.0, zeta: 1.0 });
        let msg = s.run(None, &mut NullRecorder).unwrap_err().to_string();
        assert!(msg.contains("wn_rad_s"), "{msg}");
        let mut s = Scenario::builtin("walk_pd").unwrap();
        s.model.params = "missing_params.toml".into();
        let msg = s.run(None, &mut NullRecorder).unwrap_err().to_string();
        assert!(msg.contains("missing_params.toml"), "{msg}");
    }
}
