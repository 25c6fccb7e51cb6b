//! The crate's one error type. Variants carry the numbers that explain them.

/// Every failure of `icub-control`.
///
/// Argument problems (`NonFinite`, `NotSquare`, `DimensionMismatch`,
/// `NotPositive`, `NotSymmetric`, `NotPositiveDefinite`,
/// `NotPositiveSemidefinite`, `InvalidArgument`) name the argument as it is
/// spelt in the function signature. The others are numerical outcomes of valid
/// input (no stabilising Riccati solution, an ill-conditioned block).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// An entry of a matrix argument is NaN or infinite.
    #[error("argument `{arg}` has a non-finite entry at ({row}, {col}): {value}")]
    NonFinite { arg: &'static str, row: usize, col: usize, value: f64 },
    /// A matrix argument that must be square is not.
    #[error("argument `{arg}` must be square, got {rows}x{cols}")]
    NotSquare { arg: &'static str, rows: usize, cols: usize },
    /// A matrix argument has the wrong shape for the others.
    #[error("argument `{arg}` has shape {got_rows}x{got_cols}, expected {expected_rows}x{expected_cols}")]
    DimensionMismatch {
        arg: &'static str,
        expected_rows: usize,
        expected_cols: usize,
        got_rows: usize,
        got_cols: usize,
    },
    /// A scalar argument (e.g. `dt_s`) must be positive and finite.
    #[error("argument `{arg}` = {value} must be positive and finite")]
    NotPositive { arg: &'static str, value: f64 },
    /// A weight matrix is not symmetric within `tolerance` (max |X - X^T|).
    #[error("argument `{arg}` is not symmetric: max |X - X^T| = {asymmetry:e} > {tolerance:e}")]
    NotSymmetric { arg: &'static str, asymmetry: f64, tolerance: f64 },
    /// The input weight `R` must be symmetric positive definite.
    #[error("argument `{arg}` is not positive definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveDefinite { arg: &'static str, min_eigenvalue: f64 },
    /// The state weight `Q` must be symmetric positive semi-definite.
    #[error("argument `{arg}` is not positive semi-definite (smallest eigenvalue {min_eigenvalue:e})")]
    NotPositiveSemidefinite { arg: &'static str, min_eigenvalue: f64 },
    /// Any other invalid argument (a pole outside the unit circle, `n1` larger than the state, ...).
    #[error("argument `{arg}`: {reason}")]
    InvalidArgument { arg: &'static str, reason: String },
    /// The doubling iteration blew up: a mode with |λ| > 1 is not stabilisable
    /// through `B` (and is seen by `Q`), so no stabilising solution exists.
    #[error(
        "no stabilising solution: the Riccati iteration diverged after {iterations} doubling steps \
         (a mode outside the unit circle is not stabilisable through B)"
    )]
    NotStabilisable { iterations: usize },
    /// The doubling iteration did not settle within its iteration bound
    /// (typically a mode on the unit circle that `B` cannot move).
    #[error(
        "no stabilising solution: the Riccati iteration did not converge in {iterations} doubling steps \
         (last relative change {relative_change:e}; a mode on the unit circle is not stabilisable \
         through B, or is undetectable through Q)"
    )]
    RiccatiNotConverged { iterations: usize, relative_change: f64 },
    /// The iteration settled on a solution whose closed loop `A - B K` is not
    /// Schur stable: a mode on the unit circle undetectable through `Q`, or an
    /// unstabilisable mode that round-off made look weakly controllable.
    #[error(
        "no stabilising solution: the closed loop A - B K of the computed solution is not stable \
         (spectral radius >= {spectral_radius_lower:.15}); a mode on or outside the unit circle is \
         not stabilisable through B or not detectable through Q"
    )]
    NotStabilising { spectral_radius_lower: f64 },
    /// The Riccati residual of the computed solution is above the accepted level.
    #[error("the Riccati solution is inaccurate: relative residual {residual:e} > {tolerance:e}")]
    ResidualTooLarge { residual: f64, tolerance: f64 },
    /// A block that must be inverted is singular or too ill-conditioned
    /// (`condition` = σ_max / σ_min in the 2-norm, infinite when singular).
    #[error("`{what}` is singular or ill-conditioned: condition number {condition:e} > {limit:e}")]
    IllConditioned { what: &'static str, condition: f64, limit: f64 },
    /// A dense kernel failed numerically (an eigenvalue iteration without convergence,
    /// a singular Padé denominator).
    #[error("numerical failure in {what}")]
    Numerical { what: &'static str },
}

/// `Result` with [`ControlError`] as the default error.
pub type Result<T, E = ControlError> = std::result::Result<T, E>;
