//! Why a gait cannot be built or cannot produce its reference.

use super::signal::SignalError;

/// Why a gait cannot produce a reference.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GaitError {
    #[error("{what} is out of reach: distance {distance_m:.4} m exceeds the leg length {reach_m:.4} m")]
    Unreachable { what: &'static str, distance_m: f64, reach_m: f64 },
    #[error("gait parameter `{field}` = {value} is invalid ({expected})")]
    InvalidParameter { field: &'static str, value: f64, expected: &'static str },
    /// A reference table ([`super::table`]) that cannot be splined or sampled.
    #[error(transparent)]
    Table(#[from] TableError),
    /// The human gait's data or options ([`super::human`]).
    #[error(transparent)]
    Human(#[from] HumanGaitError),
}

/// Why a reference table cannot be splined ([`super::table`]), or a time it
/// cannot be sampled at. `table` is the table's index in a per-step list.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    #[error("reference{}: {rows} rows, at least {needed} are needed", at(.table))]
    TooFewRows { table: Option<usize>, rows: usize, needed: usize },
    #[error("reference{}: `{field}` has {rows} rows, `t_s` has {expected}", at(.table))]
    RowCount { table: Option<usize>, field: &'static str, rows: usize, expected: usize },
    #[error("reference{}: `{field}` row {row}, column {column}: {value} is not finite", at(.table))]
    NonFinite { table: Option<usize>, field: &'static str, row: usize, column: usize, value: f64 },
    #[error("reference{}: `t_s` row {row}: {time_s} s does not come after the row before it ({previous_s} s)", at(.table))]
    NotIncreasing { table: Option<usize>, row: usize, time_s: f64, previous_s: f64 },
    #[error("reference{}: periodic, but the last row of `{field}` is {gap:.3e} from the first (it must repeat it)", at(.table))]
    NotClosed { table: Option<usize>, field: &'static str, gap: f64 },
    #[error("reference{}: `qdd` needs `qd` too (the quintic Hermite meets both)", at(.table))]
    AccelerationWithoutRate { table: Option<usize> },
    #[error("reference: no tables")]
    Empty,
    #[error(
        "reference sampled at {time_s} s, outside its table's {first_s}..{last_s} s (by more than its end interval)"
    )]
    Outside { time_s: f64, first_s: f64, last_s: f64 },
    #[error("reference: step {step} began, but the per-step tables cover steps 0..{tables}")]
    NoTableForStep { step: usize, tables: usize },
}

/// ` table 3` for a table of a per-step list, nothing for a single one.
fn at(table: &Option<usize>) -> String {
    table.map_or_else(String::new, |i| format!(" table {i}"))
}

/// Why a gait file or the options cannot make a human gait.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HumanGaitError {
    #[error("gait CSV: no header line (expected one naming time_s and hip/knee/ankle in _rad or _deg)")]
    MissingHeader,
    #[error("gait CSV line {line}: column `{column}` is given twice")]
    DuplicateColumn { line: usize, column: String },
    #[error("gait CSV line {line}: the header has no `{column}` column")]
    MissingColumn { line: usize, column: String },
    #[error("gait CSV line {line}: column `{column}` has no unit: name it with a unit suffix or state `{key}`")]
    NoUnit { line: usize, column: String, key: &'static str },
    #[error("gait CSV line {line}: column `{column}`'s suffix contradicts angle_unit = {stated}")]
    ConflictingUnit { line: usize, column: String, stated: &'static str },
    #[error("gait CSV line {line}: directive: {message}")]
    Directive { line: usize, message: String },
    #[error("gait CSV line {line} (data row {row}): {got} fields, but the header names {expected}")]
    FieldCount { line: usize, row: usize, expected: usize, got: usize },
    #[error("gait CSV line {line} (data row {row}), column `{column}`: `{text}` is not a number")]
    BadNumber { line: usize, row: usize, column: String, text: String },
    #[error("gait CSV line {line} (data row {row}), column `{column}`: {value} is not finite")]
    NonFinite { line: usize, row: usize, column: String, value: f64 },
    #[error(
        "gait CSV line {line} (data row {row}), column `{column}`: {value_rad} rad is outside [-pi, pi] (degrees in a _rad column?)"
    )]
    AngleOutOfRange { line: usize, row: usize, column: String, value_rad: f64 },
    #[error(
        "gait CSV line {line} (data row {row}), column `{column}`: {time_s} s does not come after the previous row's {previous_s} s"
    )]
    TimeNotIncreasing { line: usize, row: usize, column: String, time_s: f64, previous_s: f64 },
    #[error(
        "gait CSV line {line} (data row {row}), column `{column}`: {time_s} s is off the uniform grid (expected {expected_s} s, frame interval {dt_s} s)"
    )]
    NonUniformTime { line: usize, row: usize, column: String, time_s: f64, expected_s: f64, dt_s: f64 },
    #[error("gait CSV has {rows} data rows; at least {needed} are needed")]
    TooFewRows { rows: usize, needed: usize },
    #[error(
        "stride_first_row = {first}, stride_last_row = {last} do not fit the data ({rows} data rows, 0..={}; need first + 4 <= last < rows)", .rows.saturating_sub(1)
    )]
    StrideRows { first: usize, last: usize, rows: usize },
    #[error(
        "the stride's rows are not given: set stride_first_row and stride_last_row in [gait], or state them in the file (`#! stride_first_row = N`)"
    )]
    NoStrideRows,
    #[error("human gait: `columns` is given but `data` is not (the columns describe a data file of one's own)")]
    ColumnsWithoutData,
    #[error("gait data `{path}`: {source}")]
    File { path: String, source: Box<HumanGaitError> },
    #[error("gait data `{path}`: cannot read it: {message}")]
    Io { path: String, message: String },
    #[error("gait record: {column} has {len} samples, time_s has {rows}")]
    ColumnLength { column: &'static str, len: usize, rows: usize },
    #[error(
        "gait record: frame_interval_s = {frame_interval_s} and time_s[0] = {t0_s} must be finite, the interval > 0"
    )]
    BadTimeBase { frame_interval_s: f64, t0_s: f64 },
    #[error("human gait option `{field}` = {value} is invalid ({expected})")]
    InvalidOption { field: &'static str, value: f64, expected: &'static str },
    #[error(transparent)]
    Signal(#[from] SignalError),
}
