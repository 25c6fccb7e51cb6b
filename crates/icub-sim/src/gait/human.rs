//! The human walking gait of report section 8.5: one stride of Winter's
//! sagittal hip, knee and ankle angles (Winter 2009, Table A.4, right leg),
//! mapped to the model's six joints, resampled to the control rate,
//! zero-phase low-pass filtered and repeated. Any other record of one leg's
//! three sagittal angles goes through the same steps ([`super::record`],
//! docs/gait-data.md: `data = "file.csv"` in the scenario's `[gait]`).
//!
//! # Mapping (docs/conventions.md, "The sagittal model")
//!
//! Winter measures relative angles of the right leg, flexion positive:
//! `hip = θ_thigh − θ_HAT`, `knee = θ_thigh − θ_shank`, `ankle = θ_foot −
//! θ_shank + 90°` (dorsiflexion positive), with segment angles counter-clockwise
//! from the forward axis, viewed from the right (file header of
//! `data/human_gait.csv`). A model link's absolute angle from the vertical,
//! positive leaning forward, is `90° − θ_segment` for the links pointing up
//! from the stance ankle, and that plus 180° for the swing leg (hip down to
//! the ankle). With `τ` the time since the stance leg's heel strike and `T`
//! the stride period, the stance leg is the right leg at `τ` and the swing
//! leg is the left leg, which is the same data half a stride later:
//!
//! $$ \theta_2 = -\mathrm{knee}(\tau),\quad \theta_3 = \mathrm{hip}(\tau),\quad
//!    \theta_4 = 0,\quad \theta_5 = \mathrm{hip}(\tau + T/2),\quad
//!    \theta_6 = -\mathrm{knee}(\tau + T/2) $$
//!
//! Both hips map with a plus sign: `θ3 = α3 − α2` is the pelvis against the
//! stance thigh and `θ5 = α3 + π − α5` the pelvis against the swing thigh, so
//! flexion is positive on both legs, as in Winter's data. The knees change
//! sign (flexion negative, the report's Table 1). The trunk is held at zero (`θ4 = 0`,
//! as in the report), so pelvis and trunk move as one body: Winter's HAT
//! (head, arms and trunk).
//!
//! The stance ankle needs an assumption. The model's `θ1 = α1` is the stance
//! *shank's* angle to the vertical, i.e. the shank against a foot fixed flat
//! on the ground. Winter's ankle is the shank against the foot, which pitches:
//! `θ1 = ankle − p`, with `p` the foot's pitch to the ground (toe up positive,
//! taking Winter's ankle zero as the flat foot). [`AnkleMapping`] selects one
//! of two assumptions:
//!
//! - [`AnkleMapping::UprightTrunk`] (default): the HAT stays vertical, `α3 =
//!   θ1 + θ2 + θ3 = 0`, so `θ1 = knee(τ) − hip(τ)`. Each model link then has the
//!   human's absolute angle, up to the HAT's own pitch (small in walking,
//!   but not in this file). The pose is consistent with the impact map's
//!   relabelling: `relabel(q(T/2)) = q(0)` holds exactly, because the stance
//!   leg at mid-stride is the next step's swing leg at its start. Winter's
//!   ankle angle is not used by the joints. It yields the implied foot pitch
//!   `p = ankle − θ1` ([`HumanGait::stance_foot_pitch_rad`]): 11.6° toe up at
//!   heel strike, within ±9° while the human foot is flat (5-45 % of the
//!   stride), then -19° at 50 % as the heel rises. That residual is the HAT's
//!   pitch plus the offset of Winter's foot markers.
//! - [`AnkleMapping::FootFlat`]: `θ1 = ankle(τ)`, the report's reading (it fed
//!   hip, knee and ankle data to the relative joints). It is exact only while
//!   the stance foot is flat. Elsewhere the error goes into the pelvis pitch
//!   `α3 = ankle − knee + hip`: 11.6° forward at heel strike and -73° just
//!   after toe-off. The relabelled end of a step is then 0.54 rad away from
//!   the start of the next, in `θ1`.
//!
//! With the iCub's leg lengths and the upright trunk, the swing ankle is 3.5 mm
//! above the ground and 195 mm behind the stance ankle at the stance heel
//! strike (`τ = 0`, the trailing foot on its toes). It is 3.5 mm below the
//! ground and 195 mm ahead at the swing heel strike (`τ = T/2`), and clears the
//! ground by up to 85 mm (18 % of the stride). The human's proportions are
//! not the iCub's, so the feet do not meet the ground exactly. With the foot
//! flat instead, the swing ankle is 43 mm and 62 mm up at the two heel
//! strikes.
//!
//! One stride (heel strike to the next heel strike of the same foot) is the
//! reference period. In pinned runs (no ground, report 8.5) it repeats as is,
//! and the right leg stays the stance leg. In the second half of the stride,
//! while the human right foot swings, the model's swing ankle therefore goes
//! below the ground, down to -85 mm at 68 %. With the ground on, the
//! simulator restarts the reference at every touchdown, and `relabel(q(T/2)) =
//! q(0)` keeps that consistent.
//!
//! # Processing
//!
//! 1. A not-a-knot cubic spline through every row of the record gives each
//!    channel `x(t)`: Winter's ankle, knee and hip, and the stance-ankle source
//!    (`knee − hip` or `ankle`). Because the spline spans the whole record, the
//!    stride's ends see the neighbouring strides' samples wherever the file
//!    has them. With [`FilterStage::Record`], the record is resampled and
//!    low-pass filtered here.
//! 2. The stride is `s(τ) = a x(t_first + κ τ)` for `τ ∈ [0, T]`, with
//!    `κ = T_data / T` and `a` the amplitude scale. `T = N / f_s` is the data's
//!    stride duration (or `period_s`) rounded to whole control samples, so the
//!    reference is exactly `N`-periodic, as repetitive control needs:
//!    Winter's 0.9867 s becomes 987 ms.
//! 3. Boundary smoothing ([`BoundarySmoothing`]): repeating `s` leaves jumps
//!    `J_k = s^{(k)}(T) − s^{(k)}(0)`, `k = 0, 1, 2`, in value, rate and
//!    acceleration. A quintic correction `δ(σ) = σ³ (c0 + c1 σ + c2 σ²)` over a
//!    window of width `w` removes them. It is flat to second order where it
//!    meets the data, and it reaches the end values `D_k = δ^{(k)}(1)` with
//!    `c0 = 10 D0 − 4 D1 + D2/2`, `c1 = −15 D0 + 7 D1 − D2`,
//!    `c2 = 6 D0 − 3 D1 + D2/2`.
//! 4. `N` samples are taken at `f_s`. With [`FilterStage::Periodic`], a
//!    forward-backward Butterworth is applied periodically
//!    ([`crate::gait::signal::Butterworth::filtfilt_periodic`]). A periodic cubic
//!    spline through the result gives `q`, `q̇` and `q̈` as its exact
//!    derivatives: C2 and periodic.
//!
//! Winter's stride as cut has jumps (value rad, rate rad/s, acceleration
//! rad/s²) of hip (-0.0087, -0.04, -30), knee (-0.0035, +0.28, -25) and
//! ankle (-0.0244, -0.22, -6.5) when taken from the unfiltered samples. The
//! accelerations there are dominated by the 0.1° rounding of the table.
//! Filtered before the cut (6 Hz) the jumps are hip (-0.0082, -0.11, -0.7),
//! knee (-0.0030, +0.30, +1.2) and ankle (-0.0229, -0.14, +2.9); Winter's own
//! OMEGA columns give rate jumps of -0.11, +0.29 and -0.29. Both smoothings
//! bring the jumps they address to rounding (below 1e-13). What the jump
//! does to the reference depends on the filter. Unfiltered, or filtered
//! before the cut, the stride jumps within one millisecond, and the peak
//! `|q̈|` near the boundary is 1.1e4 rad/s² in `θ1` (5.4e4 with the foot flat)
//! and 1.9e4 in the hips. The periodic smoothing brings every joint to
//! 17-104 rad/s², and the ankle fix does the same for `θ1` alone. Filtered periodically, the 6 Hz filter already spreads the jump
//! over about ±0.1 s, and the smoothing changes the peaks by a few percent.
//!
//! The 99 % power bandwidth (mean excluded) of the default reference is
//! 2.0 Hz for `θ1` and 3.0 Hz for the hips and knees (99.9 %: 4-5 Hz; 4.1 and
//! 6.1 Hz for `θ1` with the foot flat), against `ωn = 50 rad/s = 7.96 Hz`
//! (report Figure 16; [`HumanGait::spectrum`]).
//!
//! Source: D. A. Winter, *Biomechanics and Motor Control of Human Movement*,
//! 4th ed., Wiley 2009, Appendix A, Table A.4 (provenance in
//! `data/human_gait_source.txt`).

use icub_dynamics::{Model, nalgebra::Vector6};

pub use super::error::HumanGaitError;
use super::record::MIN_ROWS;
pub use super::record::{
    AngleUnit, AnkleSign, FlexionSign, GaitColumns, GaitRecord, TimeUnit, WINTER_CSV, WINTER_STRIDE_FIRST_ROW,
    WINTER_STRIDE_LAST_ROW,
};
use super::signal::{Butterworth, CubicSpline, PeriodicSpline, Spectrum, energy_bandwidth_hz};
use super::{GaitError, GaitStart, RefSample, Reference};

/// How the model's stance-ankle angle `θ1` is obtained (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AnkleMapping {
    /// `θ1 = knee − hip`: pelvis and trunk vertical (`α3 = 0`); consistent with the relabelling.
    #[default]
    UprightTrunk,
    /// `θ1 = Winter's ankle`: the stance foot assumed flat throughout (the report's reading).
    FootFlat,
}

/// The zero-phase low-pass filter applied to the resampled stride.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LowPass {
    /// No filtering: the reference passes through the data.
    Off,
    /// Butterworth of `order` (per pass, 1..=8) with its -3 dB point at
    /// `cutoff_hz`, run forward and backward: gain `|H|²`, -6 dB at the
    /// cutoff, roll-off `12 × order` dB/octave, no phase shift.
    Butterworth { cutoff_hz: f64, order: usize },
}

impl Default for LowPass {
    /// 6 Hz, order 2 (a 4th-order zero-lag Butterworth, as usual for Winter's data).
    fn default() -> Self {
        LowPass::Butterworth { cutoff_hz: 6.0, order: 2 }
    }
}

/// Where in the processing the low-pass filter runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterStage {
    /// On the repeated stride, after the boundary smoothing (periodic, no
    /// transients; the filter itself spreads an unsmoothed jump over about
    /// ±0.1 s at 6 Hz).
    #[default]
    Periodic,
    /// On the whole record, before the stride is cut ([`Butterworth::filtfilt`],
    /// odd-reflection padding at the record's ends): the report's order
    /// (filtered, then one stride cut and duplicated), which keeps the jump at
    /// the cut for the boundary smoothing to remove, and gives derivative
    /// jumps free of the data's 0.1° quantisation noise.
    Record,
}

/// What to do about the jump where the repeated stride meets itself.
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BoundarySmoothing {
    /// Repeat the stride as cut, as in the report's section 8.5 experiments.
    Off,
    /// The report's fix (section 8.6, Figures 22-23): only the ankle is
    /// modified, over the last `window_s` of the stride, so that it arrives at
    /// the next stride's start with its value, rate and acceleration. Applies
    /// to the stance ankle `θ1` (and to Winter's ankle channel); the other
    /// joints keep their jumps. Under the upright trunk the pelvis then pitches
    /// over the window by up to `θ1`'s jump (0.3° for Winter's stride).
    AnkleEnd { window_s: f64 },
    /// Every channel made C2-periodic: half of each jump is removed over the
    /// last `window_s` of the stride and half over the first `window_s`.
    Periodic { window_s: f64 },
}

impl Default for BoundarySmoothing {
    fn default() -> Self {
        BoundarySmoothing::Periodic { window_s: 0.1 }
    }
}

/// Options of [`HumanGait`] (SI units). `HumanGaitOptions::default()` is
/// Winter's stride, upright trunk, 1 kHz, 6 Hz order-2 zero-phase Butterworth,
/// periodic boundary smoothing over 0.1 s.
#[derive(Clone, Debug, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct HumanGaitOptions {
    /// A gait CSV of one's own (docs/gait-data.md), relative to the scenario
    /// file; `None` (default): Winter's record, embedded.
    pub data: Option<String>,
    /// How the data file names, scales and signs its columns (overrides the
    /// file's `#!` directives).
    pub columns: GaitColumns,
    /// Data row (0-based; comment and header lines not counted) of the heel
    /// strike that starts the stride; `None`: the file's `#! stride_first_row`
    /// (Winter's: 27, frame 28).
    pub stride_first_row: Option<usize>,
    /// Data row of the next heel strike of the same foot (Winter's: 96, frame 97).
    pub stride_last_row: Option<usize>,
    pub ankle: AnkleMapping,
    /// Rate of the resampled reference (Hz). Default 1000 (the control rate, report 7.2).
    pub sample_rate_hz: f64,
    /// Stride period after time scaling (s), rounded to whole samples; `None`
    /// (default): the data's, 0.9867 s for Winter's stride, which becomes 0.987 s.
    pub period_s: Option<f64>,
    pub filter: LowPass,
    pub filter_stage: FilterStage,
    pub boundary: BoundarySmoothing,
    /// Multiplies every joint angle (the pose `q = 0` is kept). Default 1.
    pub amplitude_scale: f64,
}

impl HumanGaitOptions {
    /// The record these options name: Winter's, or `data` read from
    /// `base_dir` (the scenario file's folder; the working directory if `None`).
    pub fn record(&self, base_dir: Option<&std::path::Path>) -> Result<GaitRecord, HumanGaitError> {
        let Some(shown) = self.data_path(base_dir) else {
            if self.columns != GaitColumns::default() {
                return Err(HumanGaitError::ColumnsWithoutData);
            }
            return Ok(GaitRecord::winter());
        };
        let text = std::fs::read_to_string(&shown)
            .map_err(|e| HumanGaitError::Io { path: shown.clone(), message: e.to_string() })?;
        GaitRecord::from_csv(&text, &self.columns).map_err(|e| in_file(&shown, e))
    }

    /// The data file as read from `base_dir`; `None` for Winter's record.
    fn data_path(&self, base_dir: Option<&std::path::Path>) -> Option<String> {
        let file = self.data.as_deref()?;
        Some(base_dir.map_or_else(|| std::path::PathBuf::from(file), |d| d.join(file)).display().to_string())
    }

    /// The stride these options make of the record, starting at its first sample's state.
    pub fn build(&self, base_dir: Option<&std::path::Path>) -> Result<GaitStart, GaitError> {
        let record = self.record(base_dir)?;
        let g = HumanGait::from_record(&record, self.clone()).map_err(|e| match self.data_path(base_dir) {
            Some(p) => in_file(&p, e),
            None => e,
        })?;
        let (q0, qd0) = g.initial_state();
        Ok(GaitStart { reference: Box::new(g), q0, qd0 })
    }

    /// The stride's first and last rows: the options', else the record's own.
    pub fn stride_rows(&self, record: &GaitRecord) -> Result<(usize, usize), HumanGaitError> {
        let (first, last) = record.stride_rows.unzip();
        match (self.stride_first_row.or(first), self.stride_last_row.or(last)) {
            (Some(a), Some(b)) => Ok((a, b)),
            _ => Err(HumanGaitError::NoStrideRows),
        }
    }
}

/// A data file's error, with the file's path in front.
fn in_file(path: &str, source: HumanGaitError) -> HumanGaitError {
    HumanGaitError::File { path: path.to_string(), source: Box::new(source) }
}

impl Default for HumanGaitOptions {
    fn default() -> Self {
        HumanGaitOptions {
            data: None,
            columns: GaitColumns::default(),
            stride_first_row: None,
            stride_last_row: None,
            ankle: AnkleMapping::default(),
            sample_rate_hz: 1000.0,
            period_s: None,
            filter: LowPass::default(),
            filter_stage: FilterStage::default(),
            boundary: BoundarySmoothing::default(),
            amplitude_scale: 1.0,
        }
    }
}

/// Jump of a repeated signal where one period ends and the next begins:
/// `end − start` of the value (rad), rate (rad/s) and acceleration (rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Jump {
    pub value_rad: f64,
    pub rate_rad_s: f64,
    pub accel_rad_s2: f64,
}

impl Jump {
    fn from_diff(d: [f64; 3], sign: f64) -> Jump {
        Jump { value_rad: sign * d[0], rate_rad_s: sign * d[1], accel_rad_s2: sign * d[2] }
    }
}

/// The period-boundary jumps of each joint before and after the boundary
/// smoothing, measured on the stride before resampling and filtering
/// (processing step 3 in the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryJumps {
    /// Joints 1-6 as cut from the data.
    pub joints_before: [Jump; 6],
    /// Joints 1-6 after the smoothing (zero where it applies, to rounding).
    pub joints_after: [Jump; 6],
    /// Where in the reference each joint's boundary lies (s): 0 for the stance
    /// leg, `T/2` for the swing leg (the other leg's stride boundary); trunk 0.
    pub location_s: [f64; 6],
    /// Winter's hip, knee and ankle (Winter's signs) before and after.
    pub winter_before: [Jump; 3],
    pub winter_after: [Jump; 3],
}

/// Amplitude spectra of the six joint references over one period.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpectrum {
    /// `k f_s / N`, `k = 0..=N/2` (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Single-sided amplitude per joint and frequency (rad).
    pub amplitudes_rad: [Vec<f64>; 6],
    /// `N`, samples per period.
    pub n_samples: usize,
}

impl JointSpectrum {
    /// Frequency below which `fraction` of joint `joint`'s (0-based) power
    /// lies, its mean excluded ([`Spectrum::energy_bandwidth_hz`]).
    pub fn energy_bandwidth_hz(&self, joint: usize, fraction: f64) -> f64 {
        energy_bandwidth_hz(&self.frequencies_hz, &self.amplitudes_rad[joint], self.n_samples, fraction)
    }
}

// Channels: Winter's ankle, knee, hip, and the source of θ1.
const ANKLE: usize = 0;
const KNEE: usize = 1;
const HIP: usize = 2;
const THETA1: usize = 3;
const NCH: usize = 4;

/// A quintic blend `δ(τ) = P(σ)`, `σ = (τ − origin) scale ∈ [0, 1]`,
/// `P(σ) = σ³ (c0 + c1 σ + c2 σ²)`: flat to second order at `σ = 0` and with
/// prescribed value and derivatives at `σ = 1`; zero outside the window.
#[derive(Clone, Copy, Debug)]
struct Blend {
    origin_s: f64,
    /// dσ/dτ (1/s): `1/w` for a window ending at `origin + w`, `−1/w` for one starting at `origin − w`.
    scale: f64,
    c: [f64; 3],
}

impl Blend {
    /// The blend whose τ-derivatives at `σ = 1` are `d = [δ, δ', δ'']`.
    fn new(origin_s: f64, scale: f64, d: [f64; 3]) -> Blend {
        let (d0, d1, d2) = (d[0], d[1] / scale, d[2] / (scale * scale));
        Blend {
            origin_s,
            scale,
            c: [10.0 * d0 - 4.0 * d1 + 0.5 * d2, -15.0 * d0 + 7.0 * d1 - d2, 6.0 * d0 - 3.0 * d1 + 0.5 * d2],
        }
    }

    fn eval(&self, tau: f64) -> [f64; 3] {
        let s = (tau - self.origin_s) * self.scale;
        if !(0.0..=1.0).contains(&s) {
            return [0.0; 3];
        }
        let [c0, c1, c2] = self.c;
        let p = s * s * s * (c0 + s * (c1 + s * c2));
        let dp = s * s * (3.0 * c0 + s * (4.0 * c1 + s * 5.0 * c2));
        let ddp = s * (6.0 * c0 + s * (12.0 * c1 + s * 20.0 * c2));
        [p, dp * self.scale, ddp * self.scale * self.scale]
    }
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// The human gait reference; implements [`Reference`].
#[derive(Clone, Debug)]
pub struct HumanGait {
    options: HumanGaitOptions,
    period_s: f64,
    n_samples: usize,
    /// Filtered periodic channels (rad), Winter's signs, amplitude-scaled.
    channels: [PeriodicSpline; NCH],
    jumps: BoundaryJumps,
}

/// What the options make of a record, checked: the reference's samples per
/// period, its period, the time scaling `κ` (data time per reference time) and the filter.
struct Plan {
    n: usize,
    period_s: f64,
    kappa: f64,
    filter: Option<Butterworth>,
    /// The stride's first and last data rows.
    stride: (usize, usize),
}

impl Plan {
    fn new(record: &GaitRecord, o: &HumanGaitOptions) -> Result<Plan, HumanGaitError> {
        let bad = |field, value, expected| Err(HumanGaitError::InvalidOption { field, value, expected });
        let (dt, fs) = (record.frame_interval_s, o.sample_rate_hz);
        let stride = check_record(record, o)?;
        if !(fs.is_finite() && fs > 0.0 && fs <= 1e6) {
            return bad("sample_rate_hz", fs, "0 < rate <= 1e6 Hz");
        }
        let t_data = (stride.1 - stride.0) as f64 * dt;
        let t_target = o.period_s.unwrap_or(t_data);
        if !(t_target.is_finite() && t_target > 0.0) {
            return bad("period_s", t_target, "finite and > 0");
        }
        let n = (t_target * fs).round();
        if !(8.0..=1e7).contains(&n) {
            return bad("period_s", t_target, "8 to 1e7 samples per period at sample_rate_hz");
        }
        let n = n as usize;
        let period_s = n as f64 / fs;
        let kappa = t_data / period_s;
        let a = o.amplitude_scale;
        if !(a.is_finite() && a > 0.0) {
            return bad("amplitude_scale", a, "finite and > 0");
        }
        let filter = match o.filter {
            LowPass::Off => None,
            LowPass::Butterworth { cutoff_hz, order } => {
                if !(1..=8).contains(&order) {
                    return bad("filter.order", order as f64, "1..=8");
                }
                if !(cutoff_hz.is_finite() && cutoff_hz > 0.0 && cutoff_hz < 0.5 * fs) {
                    return bad("filter.cutoff_hz", cutoff_hz, "0 < cutoff < sample_rate_hz / 2");
                }
                Some(Butterworth::lowpass(order, cutoff_hz, fs)?)
            }
        };
        let window_ok = match o.boundary {
            BoundarySmoothing::Off => None,
            BoundarySmoothing::AnkleEnd { window_s: w } => {
                Some((w, w.is_finite() && w > 0.0 && w <= period_s, "0 < window <= period"))
            }
            BoundarySmoothing::Periodic { window_s: w } => {
                Some((w, w.is_finite() && w > 0.0 && 2.0 * w <= period_s, "0 < window <= period / 2"))
            }
        };
        if let Some((w, false, expected)) = window_ok {
            return bad("boundary.window_s", w, expected);
        }
        Ok(Plan { n, period_s, kappa, filter, stride })
    }
}

/// The record's own shape: enough rows, equal columns, a time base, the stride inside it.
fn check_record(record: &GaitRecord, o: &HumanGaitOptions) -> Result<(usize, usize), HumanGaitError> {
    let rows = record.len();
    if rows < MIN_ROWS {
        return Err(HumanGaitError::TooFewRows { rows, needed: MIN_ROWS });
    }
    for (name, len) in
        [("hip_rad", record.hip_rad.len()), ("knee_rad", record.knee_rad.len()), ("ankle_rad", record.ankle_rad.len())]
    {
        if len != rows {
            return Err(HumanGaitError::ColumnLength { column: name, len, rows });
        }
    }
    let dt = record.frame_interval_s;
    if !(dt.is_finite() && dt > 0.0 && record.time_s[0].is_finite()) {
        return Err(HumanGaitError::BadTimeBase { frame_interval_s: dt, t0_s: record.time_s[0] });
    }
    let (first, last) = o.stride_rows(record)?;
    if first + 4 > last || last >= rows {
        return Err(HumanGaitError::StrideRows { first, last, rows });
    }
    Ok((first, last))
}

/// Step 1: splines of the four channels over the record's time, filtered there
/// when the filter acts on the record.
fn record_splines(record: &GaitRecord, o: &HumanGaitOptions, plan: &Plan) -> Result<Vec<CubicSpline>, HumanGaitError> {
    let theta1_src: Vec<f64> = match o.ankle {
        AnkleMapping::FootFlat => record.ankle_rad.clone(),
        AnkleMapping::UprightTrunk => record.knee_rad.iter().zip(&record.hip_rad).map(|(k, h)| k - h).collect(),
    };
    let (t0, dt, rows) = (record.time_s[0], record.frame_interval_s, record.len());
    let data = [&record.ankle_rad, &record.knee_rad, &record.hip_rad, &theta1_src];
    let mut splines = Vec::with_capacity(NCH);
    for d in data {
        let s = CubicSpline::not_a_knot(t0, dt, d)?;
        splines.push(match (&plan.filter, o.filter_stage) {
            (Some(f), FilterStage::Record) => {
                // Resampled so that one record sample is one reference sample
                // (spacing κ/f_s in the data's time): the cutoff is in the reference's time.
                let hd = plan.kappa / o.sample_rate_hz;
                let m = ((record.time_s[rows - 1] - t0) / hd + 1e-9).floor() as usize;
                let y: Vec<f64> = (0..=m).map(|i| s.eval(t0 + i as f64 * hd)[0]).collect();
                CubicSpline::not_a_knot(t0, hd, &f.filtfilt(&y))?
            }
            _ => s,
        });
    }
    Ok(splines)
}

/// Step 3: the blends that smooth each channel's jump `jump_of(c)` at the stride boundary.
fn boundary_blends(
    boundary: BoundarySmoothing,
    period_s: f64,
    jump_of: impl Fn(usize) -> [f64; 3],
) -> [Vec<Blend>; NCH] {
    let mut blends: [Vec<Blend>; NCH] = Default::default();
    for (c, b) in blends.iter_mut().enumerate() {
        let j = jump_of(c);
        match boundary {
            BoundarySmoothing::Off => {}
            BoundarySmoothing::AnkleEnd { window_s: w } => {
                if c == ANKLE || c == THETA1 {
                    b.push(Blend::new(period_s - w, 1.0 / w, [-j[0], -j[1], -j[2]]));
                }
            }
            BoundarySmoothing::Periodic { window_s: w } => {
                b.push(Blend::new(period_s - w, 1.0 / w, [-0.5 * j[0], -0.5 * j[1], -0.5 * j[2]]));
                b.push(Blend::new(w, -1.0 / w, [0.5 * j[0], 0.5 * j[1], 0.5 * j[2]]));
            }
        }
    }
    blends
}

impl BoundaryJumps {
    /// The jumps per channel before and after the smoothing, as joint and Winter jumps.
    fn new(before: &[[f64; 3]], after: &[[f64; 3]], period_s: f64) -> BoundaryJumps {
        let per_joint = |j: &[[f64; 3]]| {
            [
                Jump::from_diff(j[THETA1], 1.0),
                Jump::from_diff(j[KNEE], -1.0),
                Jump::from_diff(j[HIP], 1.0),
                Jump::default(),
                Jump::from_diff(j[HIP], 1.0),
                Jump::from_diff(j[KNEE], -1.0),
            ]
        };
        let winter = |j: &[[f64; 3]]| [j[HIP], j[KNEE], j[ANKLE]].map(|d| Jump::from_diff(d, 1.0));
        let half = 0.5 * period_s;
        BoundaryJumps {
            joints_before: per_joint(before),
            joints_after: per_joint(after),
            location_s: [0.0, 0.0, 0.0, 0.0, half, half],
            winter_before: winter(before),
            winter_after: winter(after),
        }
    }
}

impl HumanGait {
    /// Winter's stride from the embedded `data/human_gait.csv`.
    pub fn winter(options: HumanGaitOptions) -> Result<HumanGait, HumanGaitError> {
        HumanGait::from_record(&GaitRecord::winter(), options)
    }

    /// A gait from CSV text in the format of `data/human_gait.csv` ([`GaitRecord::from_csv_str`]).
    pub fn from_csv_str(text: &str, options: HumanGaitOptions) -> Result<HumanGait, HumanGaitError> {
        HumanGait::from_record(&GaitRecord::from_csv_str(text)?, options)
    }

    /// Builds the reference from a record (processing steps 1-4 of the module docs).
    pub fn from_record(record: &GaitRecord, options: HumanGaitOptions) -> Result<HumanGait, HumanGaitError> {
        let plan = Plan::new(record, &options)?;
        let splines = record_splines(record, &options, &plan)?;
        let o = &options;
        let (a, kappa, period_s) = (o.amplitude_scale, plan.kappa, plan.period_s);
        // 2. The stride as a function of the reference time τ ∈ [0, T].
        let t_first = record.time_s[0] + plan.stride.0 as f64 * record.frame_interval_s;
        let segment = |c: usize, tau: f64| {
            let v = splines[c].eval(t_first + kappa * tau);
            [a * v[0], a * kappa * v[1], a * kappa * kappa * v[2]]
        };
        // 3. Jumps and blends.
        let jump_of = |c: usize| sub3(segment(c, period_s), segment(c, 0.0));
        let blends = boundary_blends(o.boundary, period_s, jump_of);
        let smoothed = |c: usize, tau: f64| blends[c].iter().fold(segment(c, tau), |acc, b| add3(acc, b.eval(tau)));
        let before: Vec<[f64; 3]> = (0..NCH).map(jump_of).collect();
        let after: Vec<[f64; 3]> = (0..NCH).map(|c| sub3(smoothed(c, period_s), smoothed(c, 0.0))).collect();
        let jumps = BoundaryJumps::new(&before, &after, period_s);
        // 4. Resample, filter, periodic splines.
        let h = 1.0 / o.sample_rate_hz;
        let mut channels = Vec::with_capacity(NCH);
        for c in 0..NCH {
            let mut y: Vec<f64> = (0..plan.n).map(|i| smoothed(c, i as f64 * h)[0]).collect();
            if let (Some(f), FilterStage::Periodic) = (&plan.filter, o.filter_stage) {
                y = f.filtfilt_periodic(&y);
            }
            channels.push(PeriodicSpline::new(h, &y)?);
        }
        let channels: [PeriodicSpline; NCH] = channels.try_into().expect("four channels");
        Ok(HumanGait { options, period_s, n_samples: plan.n, channels, jumps })
    }

    pub fn options(&self) -> &HumanGaitOptions {
        &self.options
    }

    /// Stride period `T` (s): one repetition of the reference, `N / f_s`.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// `N`, reference samples per stride at `sample_rate_hz`.
    pub fn period_samples(&self) -> usize {
        self.n_samples
    }

    /// Duration of one step, half a stride (s): the swing leg lands at `T/2`.
    pub fn step_duration_s(&self) -> f64 {
        0.5 * self.period_s
    }

    /// The reference at `t_s` (periodic, any real `t_s`): `q` (rad), `q̇`
    /// (rad/s), `q̈` (rad/s²), exact derivatives of the periodic splines.
    pub fn at(&self, t_s: f64) -> RefSample {
        let tau = t_s.rem_euclid(self.period_s);
        let swing = tau + 0.5 * self.period_s;
        let th1 = self.channels[THETA1].eval(tau);
        let knee = self.channels[KNEE].eval(tau);
        let hip = self.channels[HIP].eval(tau);
        let knee_s = self.channels[KNEE].eval(swing);
        let hip_s = self.channels[HIP].eval(swing);
        let q = |d: usize| Vector6::new(th1[d], -knee[d], hip[d], 0.0, hip_s[d], -knee_s[d]);
        RefSample { q: q(0), qd: q(1), qdd: q(2) }
    }

    /// Where a pinned run should start: `(q(0), q̇(0))`, the stance-leg heel strike.
    pub fn initial_state(&self) -> (Vector6<f64>, Vector6<f64>) {
        let r = self.at(0.0);
        (r.q, r.qd)
    }

    /// The stance foot's pitch to the ground implied by the mapping, `ankle − θ1`
    /// (rad, toe up positive; Winter's ankle zero taken as the flat foot).
    /// Zero under [`AnkleMapping::FootFlat`].
    pub fn stance_foot_pitch_rad(&self, t_s: f64) -> f64 {
        let tau = t_s.rem_euclid(self.period_s);
        self.channels[ANKLE].eval(tau)[0] - self.channels[THETA1].eval(tau)[0]
    }

    /// The period-boundary jumps before and after the smoothing.
    pub fn boundary_jumps(&self) -> &BoundaryJumps {
        &self.jumps
    }

    /// One period of the joint reference at the sample rate, `q(i / f_s)`, `i = 0..N`.
    pub fn joint_samples(&self) -> Vec<Vector6<f64>> {
        let h = 1.0 / self.options.sample_rate_hz;
        (0..self.n_samples).map(|i| self.at(i as f64 * h).q).collect()
    }

    /// Amplitude spectrum of each joint reference: the DFT of one period at the
    /// sample rate (report Figure 16). Harmonics of `1/T`; the swing joints
    /// have the stance hip's and knee's amplitudes (a half-period shift).
    pub fn spectrum(&self) -> JointSpectrum {
        let samples = self.joint_samples();
        let fs = self.options.sample_rate_hz;
        let mut frequencies_hz = Vec::new();
        let amplitudes_rad: [Vec<f64>; 6] = std::array::from_fn(|j| {
            let x: Vec<f64> = samples.iter().map(|q| q[j]).collect();
            let s = Spectrum::of(&x, fs);
            frequencies_hz = s.frequencies_hz;
            s.amplitudes
        });
        JointSpectrum { frequencies_hz, amplitudes_rad, n_samples: self.n_samples }
    }
}

impl Reference for HumanGait {
    /// Nothing to plan: the reference is a fixed periodic function of the time
    /// since the step began (in pinned runs, the time since the start).
    fn begin_step(&mut self, _: &Model, _: usize, _: &Vector6<f64>, _: &Vector6<f64>) -> Result<(), GaitError> {
        Ok(())
    }

    fn sample(&self, t_step_s: f64) -> Result<RefSample, GaitError> {
        if !t_step_s.is_finite() {
            return Err(GaitError::InvalidParameter { field: "t_step_s", value: t_step_s, expected: "finite" });
        }
        Ok(self.at(t_step_s))
    }

    fn period_s(&self) -> Option<f64> {
        Some(self.period_s)
    }
}
