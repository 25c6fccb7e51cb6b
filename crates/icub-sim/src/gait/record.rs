//! Gait data: one leg's sagittal hip, knee and ankle angles over one or more
//! strides, read from a CSV file into a [`GaitRecord`] in Winter's conventions
//! (docs/gait-data.md has the format and an example).
//!
//! A record holds Winter's signs whatever the file used: hip and knee flexion
//! positive, ankle dorsiflexion positive, radians and seconds. The file's own
//! column names, units and signs are stated by [`GaitColumns`], either in the
//! scenario (`[gait.columns]`) or in the file's header as directive lines
//! (`#! knee_positive = "extension"`); the scenario's word wins.

use serde::{Deserialize, Serialize};

use super::error::HumanGaitError;

/// Winter's Table A.4 as shipped in `data/human_gait.csv` (header comments included).
pub const WINTER_CSV: &str = include_str!("../../../../data/human_gait.csv");

/// Winter's first right heel strike (data row, 0-based).
pub const WINTER_STRIDE_FIRST_ROW: usize = 27;
/// Winter's next right heel strike: the stride is rows 27..=96 (69 intervals).
pub const WINTER_STRIDE_LAST_ROW: usize = 96;

/// Fewest rows a record may have (a not-a-knot spline needs 4; a stride 4 intervals).
pub(crate) const MIN_ROWS: usize = 5;

/// A sagittal gait record: three relative angles of one leg on a uniform time
/// grid (rad; Winter's signs: hip and knee flexion positive, ankle dorsiflexion
/// positive).
#[derive(Clone, Debug, PartialEq)]
pub struct GaitRecord {
    /// Sample times (s), uniform.
    pub time_s: Vec<f64>,
    /// Frame interval (s): `(t_last − t_first) / (rows − 1)`.
    pub frame_interval_s: f64,
    pub hip_rad: Vec<f64>,
    pub knee_rad: Vec<f64>,
    pub ankle_rad: Vec<f64>,
    /// The stride's first and last data rows (two heel strikes of the same
    /// foot) when the file states them (`#! stride_first_row = N`).
    pub stride_rows: Option<(usize, usize)>,
}

/// Which way a hip or knee column counts positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlexionSign {
    Flexion,
    Extension,
}

/// Which way the ankle column counts positive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnkleSign {
    Dorsiflexion,
    Plantarflexion,
}

/// Unit of the angle columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AngleUnit {
    Rad,
    Deg,
}

/// Unit of the time column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeUnit {
    S,
    Ms,
}

/// How a gait CSV names and signs its columns. Every field is optional; what
/// is not given comes from the file's directives, then from the defaults:
/// columns `time_s` and `hip`, `knee`, `ankle` with a `_rad` or `_deg` suffix
/// (the unit read from the suffix), Winter's signs.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitColumns {
    /// Name of the time column.
    pub time: Option<String>,
    pub hip: Option<String>,
    pub knee: Option<String>,
    pub ankle: Option<String>,
    /// Unit of the time column; default from its name's `_s` / `_ms` suffix.
    pub time_unit: Option<TimeUnit>,
    /// Unit of the three angle columns; default from their `_rad` / `_deg` suffix.
    pub angle_unit: Option<AngleUnit>,
    pub hip_positive: Option<FlexionSign>,
    pub knee_positive: Option<FlexionSign>,
    pub ankle_positive: Option<AnkleSign>,
}

impl GaitColumns {
    /// Each field of `self`, or `other`'s where `self` has none.
    pub fn or(&self, other: &GaitColumns) -> GaitColumns {
        fn pick<T: Clone>(a: &Option<T>, b: &Option<T>) -> Option<T> {
            a.clone().or_else(|| b.clone())
        }
        GaitColumns {
            time: pick(&self.time, &other.time),
            hip: pick(&self.hip, &other.hip),
            knee: pick(&self.knee, &other.knee),
            ankle: pick(&self.ankle, &other.ankle),
            time_unit: pick(&self.time_unit, &other.time_unit),
            angle_unit: pick(&self.angle_unit, &other.angle_unit),
            hip_positive: pick(&self.hip_positive, &other.hip_positive),
            knee_positive: pick(&self.knee_positive, &other.knee_positive),
            ankle_positive: pick(&self.ankle_positive, &other.ankle_positive),
        }
    }
}

/// Keys a `#!` directive line may set: the [`GaitColumns`] fields and the stride rows.
const DIRECTIVE_KEYS: [&str; 11] = [
    "time",
    "hip",
    "knee",
    "ankle",
    "time_unit",
    "angle_unit",
    "hip_positive",
    "knee_positive",
    "ankle_positive",
    "stride_first_row",
    "stride_last_row",
];

/// What the file's `#!` lines state.
#[derive(Default)]
struct Directives {
    columns: GaitColumns,
    stride_first_row: Option<usize>,
    stride_last_row: Option<usize>,
}

impl Directives {
    /// Parses `key = value` (`line` is the 1-based file line); a bare word is taken as a string.
    fn add(&mut self, table: &mut toml::Table, line: usize, text: &str) -> Result<(), HumanGaitError> {
        let bad = |message: String| HumanGaitError::Directive { line, message };
        let (key, value) = text.split_once('=').ok_or_else(|| bad(format!("`{text}` is not `key = value`")))?;
        let key = key.trim();
        if !DIRECTIVE_KEYS.contains(&key) {
            return Err(bad(format!("unknown key `{key}` (known: {})", DIRECTIVE_KEYS.join(", "))));
        }
        let value = value.trim();
        let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_string()));
        match key {
            "stride_first_row" | "stride_last_row" => {
                let row = parsed
                    .as_integer()
                    .and_then(|i| usize::try_from(i).ok())
                    .ok_or_else(|| bad(format!("`{key}` = {value} is not a row number (0, 1, ...)")))?;
                *(if key == "stride_first_row" { &mut self.stride_first_row } else { &mut self.stride_last_row }) =
                    Some(row);
            }
            _ => {
                let one = toml::Table::from_iter([(key.to_string(), parsed.clone())]);
                GaitColumns::deserialize(one).map_err(|e| bad(format!("`{key}` = {value}: {}", e.message())))?;
                table.insert(key.to_string(), parsed);
            }
        }
        Ok(())
    }
}

/// A located column: index, scale to SI (rad or s) including the sign, and its name.
#[derive(Clone, Copy)]
struct Column<'a> {
    index: usize,
    scale: f64,
    name: &'a str,
}

/// The header line resolved against the conventions: time, hip, knee, ankle.
struct Header<'a> {
    names: Vec<&'a str>,
    time: Column<'a>,
    angles: [Column<'a>; 3],
}

impl<'a> Header<'a> {
    fn parse(line: usize, header: &'a str, c: &GaitColumns) -> Result<Self, HumanGaitError> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return Err(HumanGaitError::DuplicateColumn { line, column: n.to_string() });
            }
        }
        let find = |n: &str| names.iter().position(|x| *x == n);
        let missing = |column: &str| HumanGaitError::MissingColumn { line, column: column.to_string() };
        let time_name = c.time.as_deref().unwrap_or("time_s");
        let time_index = find(time_name).ok_or_else(|| missing(time_name))?;
        let time_scale =
            match c.time_unit.or_else(|| unit_suffix(time_name, &[("_s", TimeUnit::S), ("_ms", TimeUnit::Ms)])) {
                Some(TimeUnit::S) => 1.0,
                Some(TimeUnit::Ms) => 1e-3,
                None => return Err(HumanGaitError::NoUnit { line, column: time_name.to_string(), key: "time_unit" }),
            };
        let time = Column { index: time_index, scale: time_scale, name: names[time_index] };
        let signs = [
            sign_of(c.hip_positive == Some(FlexionSign::Extension)),
            sign_of(c.knee_positive == Some(FlexionSign::Extension)),
            sign_of(c.ankle_positive == Some(AnkleSign::Plantarflexion)),
        ];
        let given = [&c.hip, &c.knee, &c.ankle];
        let mut angles = [time; 3];
        for (j, joint) in ["hip", "knee", "ankle"].into_iter().enumerate() {
            let index = match given[j] {
                Some(name) => find(name).ok_or_else(|| missing(name))?,
                None => match (find(&format!("{joint}_rad")), find(&format!("{joint}_deg"))) {
                    (Some(i), None) | (None, Some(i)) => i,
                    (Some(_), Some(_)) => {
                        return Err(HumanGaitError::DuplicateColumn {
                            line,
                            column: format!("{joint}_rad and {joint}_deg"),
                        });
                    }
                    (None, None) => return Err(missing(&format!("{joint}_rad"))),
                },
            };
            let name = names[index];
            let suffix = unit_suffix(name, &[("_rad", AngleUnit::Rad), ("_deg", AngleUnit::Deg)]);
            let unit = match (c.angle_unit, suffix) {
                (Some(u), Some(s)) if u != s => {
                    let stated = if u == AngleUnit::Deg { "deg" } else { "rad" };
                    return Err(HumanGaitError::ConflictingUnit { line, column: name.to_string(), stated });
                }
                (Some(u), _) | (None, Some(u)) => u,
                (None, None) => {
                    return Err(HumanGaitError::NoUnit { line, column: name.to_string(), key: "angle_unit" });
                }
            };
            let to_rad = if unit == AngleUnit::Deg { std::f64::consts::PI / 180.0 } else { 1.0 };
            angles[j] = Column { index, scale: to_rad * signs[j], name };
        }
        Ok(Header { names, time, angles })
    }
}

fn sign_of(flipped: bool) -> f64 {
    if flipped { -1.0 } else { 1.0 }
}

/// The unit a column name's suffix states, if any.
fn unit_suffix<U: Copy>(name: &str, suffixes: &[(&str, U)]) -> Option<U> {
    suffixes.iter().find(|(s, _)| name.ends_with(s)).map(|&(_, u)| u)
}

/// A file's data lines: (1-based line, text).
type DataLines<'a> = Vec<(usize, &'a str)>;

/// The data lines of a file, comments and blanks skipped; `#!` directive
/// lines are collected on the way.
fn split_lines(text: &str) -> Result<(Directives, DataLines<'_>), HumanGaitError> {
    let mut directives = Directives::default();
    let mut table = toml::Table::new();
    let mut data = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if let Some(d) = l.strip_prefix("#!") {
            directives.add(&mut table, i + 1, d.trim())?;
        } else if !l.is_empty() && !l.starts_with('#') {
            data.push((i + 1, l));
        }
    }
    directives.columns = GaitColumns::deserialize(table)
        .map_err(|e| HumanGaitError::Directive { line: 0, message: e.message().to_string() })?;
    Ok((directives, data))
}

impl GaitRecord {
    /// Winter's record, embedded from `data/human_gait.csv`, with its stride rows 27..=96.
    pub fn winter() -> GaitRecord {
        let mut r = GaitRecord::from_csv_str(WINTER_CSV).expect("the embedded Winter CSV is valid");
        r.stride_rows = Some((WINTER_STRIDE_FIRST_ROW, WINTER_STRIDE_LAST_ROW));
        r
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// [`GaitRecord::from_csv`] with the file's own conventions only.
    pub fn from_csv_str(text: &str) -> Result<GaitRecord, HumanGaitError> {
        GaitRecord::from_csv(text, &GaitColumns::default())
    }

    /// Parses a gait CSV. Lines starting with `#!` are directives (`key =
    /// value`, the [`GaitColumns`] fields and `stride_first_row`,
    /// `stride_last_row`); other `#` lines and blank lines are skipped; the
    /// first other line is the header. `columns` overrides the directives.
    /// Other columns are ignored. Times must increase on a uniform grid (within
    /// 5 % of the frame interval, so times rounded to 1 ms at 70 Hz pass);
    /// angles must lie in [-π, π] rad. Errors name the line (1-based), the data
    /// row (0-based, as the stride rows count) and the column.
    pub fn from_csv(text: &str, columns: &GaitColumns) -> Result<GaitRecord, HumanGaitError> {
        let (directives, lines) = split_lines(text)?;
        let conventions = columns.or(&directives.columns);
        let mut lines = lines.into_iter();
        let (header_line, header) = lines.next().ok_or(HumanGaitError::MissingHeader)?;
        let Header { names, time, angles } = Header::parse(header_line, header, &conventions)?;
        let stride_rows = match (directives.stride_first_row, directives.stride_last_row) {
            (Some(a), Some(b)) => Some((a, b)),
            (None, None) => None,
            _ => {
                return Err(HumanGaitError::Directive {
                    line: header_line,
                    message: "the file states one of stride_first_row and stride_last_row: state both".into(),
                });
            }
        };
        let mut rec = GaitRecord {
            time_s: vec![],
            frame_interval_s: 0.0,
            hip_rad: vec![],
            knee_rad: vec![],
            ankle_rad: vec![],
            stride_rows,
        };
        let mut lines_of_rows = Vec::new();
        for (row, (line, text)) in lines.enumerate() {
            let [t, hip, knee, ankle] = read_row(&names, time, &angles, line, row, text)?;
            if let Some(&previous_s) = rec.time_s.last()
                && t <= previous_s
            {
                return Err(HumanGaitError::TimeNotIncreasing {
                    line,
                    row,
                    column: time.name.into(),
                    time_s: t,
                    previous_s,
                });
            }
            rec.time_s.push(t);
            rec.hip_rad.push(hip);
            rec.knee_rad.push(knee);
            rec.ankle_rad.push(ankle);
            lines_of_rows.push(line);
        }
        rec.frame_interval_s = uniform_interval(&rec.time_s, &lines_of_rows, time.name)?;
        Ok(rec)
    }
}

/// One data row: time (s) and hip, knee, ankle (rad, Winter's signs).
fn read_row(
    names: &[&str],
    time: Column,
    angles: &[Column; 3],
    line: usize,
    row: usize,
    text: &str,
) -> Result<[f64; 4], HumanGaitError> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.len() != names.len() {
        return Err(HumanGaitError::FieldCount { line, row, expected: names.len(), got: fields.len() });
    }
    let number = |c: Column| -> Result<f64, HumanGaitError> {
        let column = c.name.to_string();
        let value: f64 = fields[c.index].parse().map_err(|_| HumanGaitError::BadNumber {
            line,
            row,
            column: column.clone(),
            text: fields[c.index].into(),
        })?;
        if !value.is_finite() {
            return Err(HumanGaitError::NonFinite { line, row, column, value });
        }
        Ok(value * c.scale)
    };
    let mut out = [number(time)?, 0.0, 0.0, 0.0];
    for (o, &c) in out[1..].iter_mut().zip(angles) {
        *o = number(c)?;
        if o.abs() > std::f64::consts::PI {
            return Err(HumanGaitError::AngleOutOfRange { line, row, column: c.name.into(), value_rad: *o });
        }
    }
    Ok(out)
}

/// The frame interval of increasing times, each within 5 % of its uniform-grid time.
fn uniform_interval(time_s: &[f64], lines: &[usize], column: &str) -> Result<f64, HumanGaitError> {
    let n = time_s.len();
    if n < MIN_ROWS {
        return Err(HumanGaitError::TooFewRows { rows: n, needed: MIN_ROWS });
    }
    let dt = (time_s[n - 1] - time_s[0]) / (n - 1) as f64;
    for (row, (&t, &line)) in time_s.iter().zip(lines).enumerate() {
        let expected_s = time_s[0] + row as f64 * dt;
        if (t - expected_s).abs() > 0.05 * dt {
            return Err(HumanGaitError::NonUniformTime {
                line,
                row,
                column: column.into(),
                time_s: t,
                expected_s,
                dt_s: dt,
            });
        }
    }
    Ok(dt)
}
