//! Errors of the dynamics crate. Each variant names the offending field or quantity.

use thiserror::Error;

/// Invalid or unreadable parameters.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    #[error("parameter `{field}` = {value} is not finite")]
    NotFinite { field: String, value: f64 },
    #[error("parameter `{field}` = {value} is out of range (expected {expected})")]
    OutOfRange { field: String, value: f64, expected: &'static str },
    #[error("joint `{joint}`: position_min_rad = {min} is not below position_max_rad = {max}")]
    LimitsOrder { joint: &'static str, min: f64, max: f64 },
    #[error("parameter `{field}`: {reason}")]
    Degenerate { field: &'static str, reason: &'static str },
    #[error("cannot parse {format} parameters: {message}")]
    Parse { format: &'static str, message: String },
    #[error("cannot read parameter file `{path}`: {message}")]
    Io { path: String, message: String },
    #[error("parameter file `{path}`: unknown format (expected a .json or .toml extension)")]
    UnknownFormat { path: String },
}

/// Numerical failures of model evaluations.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicsError {
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The Cholesky factorisation of M(q) failed: M is not positive definite at this
    /// state (only possible for non-finite inputs or extreme parameters).
    #[error("mass matrix is not positive definite at this state (input `{input}` may be non-finite)")]
    MassMatrixNotSpd { input: &'static str },
    #[error("input `{what}` has a non-finite entry at index {index}: {value}")]
    NonFiniteInput { what: &'static str, index: usize, value: f64 },
    /// Finite inputs whose result overflowed (e.g. joint rates of 1e300 rad/s in the impact map).
    #[error("{what}: the result is not finite (input `{input}` too large)")]
    Overflow { what: &'static str, input: &'static str },
}

pub type ParamResult<T> = std::result::Result<T, ParamError>;
pub type Result<T, E = DynamicsError> = std::result::Result<T, E>;
