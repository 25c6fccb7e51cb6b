//! The checks the fuzz targets (`fuzz/fuzz_targets/*.rs`, cargo-fuzz) run on
//! one input, shared with the stable regression test that replays the saved
//! corpora and crash reproducers (`tests/fuzz_corpus.rs`).
//!
//! Each function takes arbitrary bytes and must return normally: a parser may
//! refuse the input with an error, but whatever it accepts must be usable. A
//! panic here (an explicit `assert!` below or one inside the product code) is
//! a bug, and libFuzzer also reports hangs and allocations above its limit.
//! See `docs/reliability.md`.

use icub_dynamics::nalgebra::Vector6;
use icub_dynamics::{Model, Params};

use crate::gait::human::GaitRecord;
use crate::gait::{HumanGait, HumanGaitOptions};
use crate::io::scenario::{BUILTIN, Scenario};
use crate::record::{NullRecorder, Summary};
use crate::study::sweep::{SampleResult, SweepSpec, write_csv};

/// Longest simulated time a fuzzed scenario runs (s): the parser and the
/// design are under test, not the length of a valid run.
pub const MAX_FUZZ_RUN_S: f64 = 0.02;

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A few poses to evaluate an accepted model at, from the input's bytes (rad, within ±π).
fn poses(data: &[u8]) -> Vec<Vector6<f64>> {
    let mut out = vec![Vector6::zeros()];
    for chunk in data.chunks(6).take(3) {
        out.push(Vector6::from_fn(|i, _| {
            let b = chunk.get(i).copied().unwrap_or(0) as f64;
            (b / 255.0 - 0.5) * std::f64::consts::TAU * 0.99
        }));
    }
    out
}

/// Accepted parameters must give a usable model: [`Model::new`] succeeds, M(q)
/// is finite, symmetric and positive definite, gravity finite, the forward
/// dynamics of the gravity torque (a static pose) finite; and they round-trip
/// through both file formats.
fn check_params(p: &Params, data: &[u8]) {
    let model = match Model::new(p.clone()) {
        Ok(m) => m,
        Err(e) => panic!("parameters that parse must build a model: {e}"),
    };
    for q in poses(data) {
        let m = model.mass_matrix(&q);
        assert!(m.iter().all(|v| v.is_finite()), "M(q) not finite at {q:?} for accepted parameters");
        assert!(m == m.transpose(), "M(q) not symmetric at {q:?}");
        assert!(m.cholesky().is_some(), "M(q) not positive definite at {q:?} for accepted parameters");
        let g = model.gravity(&q);
        assert!(g.iter().all(|v| v.is_finite()), "g(q) not finite at {q:?}");
        match model.forward_dynamics(&q, &Vector6::zeros(), &g) {
            Ok(qdd) => assert!(qdd.iter().all(|v| v.is_finite()), "q̈ not finite at {q:?}"),
            Err(e) => panic!("forward dynamics failed on an accepted model at {q:?}: {e}"),
        }
    }
    let json = p.to_json_string();
    match Params::from_json_str(&json) {
        Ok(back) => assert_eq!(&back, p, "JSON round trip changed the parameters"),
        Err(e) => panic!("the JSON the parameters write does not parse back: {e}\n{json}"),
    }
    let toml = p.to_toml_string();
    match Params::from_toml_str(&toml) {
        Ok(back) => assert_eq!(&back, p, "TOML round trip changed the parameters"),
        Err(e) => panic!("the TOML the parameters write does not parse back: {e}\n{toml}"),
    }
}

/// Parameter JSON ([`Params::from_json_str`]).
pub fn params_json(data: &[u8]) {
    if let Some(s) = text(data)
        && let Ok(p) = Params::from_json_str(s)
    {
        check_params(&p, data);
    }
}

/// Parameter TOML ([`Params::from_toml_str`]).
pub fn params_toml(data: &[u8]) {
    if let Some(s) = text(data)
        && let Ok(p) = Params::from_toml_str(s)
    {
        check_params(&p, data);
    }
}

/// What a finished run reports must be finite (no NaN leaks into results).
fn check_summary(s: &Summary) {
    assert!(s.duration_s.is_finite(), "duration_s = {}", s.duration_s);
    assert!(s.distance_m.is_finite(), "distance_m = {}", s.distance_m);
    for (what, v) in [("rms_error_rad", &s.joints.rms_error_rad), ("max_error_rad", &s.joints.max_error_rad)] {
        assert!(v.iter().all(|x| x.is_finite()), "{what} = {v:?} (outcome {})", s.outcome.name());
    }
    assert!(s.joints.peak_torque_nm.iter().all(|x| !x.is_nan()), "peak_torque_nm = {:?}", s.joints.peak_torque_nm);
}

/// Builds and briefly runs a parsed scenario. Parameter files named by the
/// input are replaced by the embedded iCub (the fuzzer is not to read files).
fn check_scenario(mut s: Scenario) {
    if !matches!(s.model.params.as_str(), "icub" | "icub_with_armature") {
        s.model.params = "icub".into();
    }
    if s.sim.duration_s.is_finite() && s.sim.duration_s > MAX_FUZZ_RUN_S {
        s.sim.duration_s = MAX_FUZZ_RUN_S;
    }
    if let Ok(summary) = s.run(None, &mut NullRecorder) {
        check_summary(&summary);
    }
}

/// Scenario TOML ([`Scenario::from_toml_str`]): parse, write back as TOML and
/// parse again (the round trip `icub-sim sweep --dump` relies on), then build
/// and run [`MAX_FUZZ_RUN_S`] of it.
pub fn scenario_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(s) = Scenario::from_toml_str(text, "fuzz") else { return };
    if let Ok(out) = toml::to_string(&s) {
        match Scenario::from_toml_str(&out, "fuzz round trip") {
            Ok(back) => {
                let again = toml::to_string(&back).expect("a scenario that serialised once serialises again");
                assert_eq!(out, again, "the TOML round trip is not stable");
            }
            Err(e) => panic!("a scenario written as TOML does not parse back: {e}\n{out}"),
        }
    }
    check_scenario(s);
}

/// Sweep TOML ([`SweepSpec::from_toml_str`]): parse, validate, build the
/// first, middle and last samples' scenarios, run the first briefly, and write
/// their rows as CSV. A `base` that is not a built-in scenario is replaced by
/// `hold_pinned` (the fuzzer is not to read files).
pub fn sweep_toml(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(mut spec) = SweepSpec::from_toml_str(text, "fuzz") else { return };
    if !BUILTIN.iter().any(|(n, _)| *n == spec.base) {
        spec.base = "hold_pinned".into();
    }
    let Ok(n) = spec.validate() else { return };
    assert!((1..=crate::study::sweep::MAX_SAMPLES).contains(&n), "validate accepted {n} samples");
    let (base, _) = spec.base_scenario(None).expect("built-in base scenarios load");
    let mut rows = Vec::new();
    for (k, i) in [0, n / 2, n - 1].into_iter().enumerate() {
        let sample = spec.sample(i);
        assert_eq!(sample.index, i);
        assert_eq!(sample.values.len(), spec.grid.len() + spec.random.len());
        assert_eq!(spec.sample(i), sample, "sample {i} is not reproducible");
        if let Ok((_, s)) = spec.sample_scenario(&base, i)
            && k == 0
        {
            check_scenario(s);
        }
        rows.push(SampleResult::without_run(sample, "error", "fuzz, \"quoted\"\nline".into()));
    }
    let mut csv = Vec::new();
    write_csv(&spec, &rows, &mut csv).expect("CSV into memory");
}

/// Gait CSV ([`GaitRecord::from_csv_str`]), then the human gait built from an
/// accepted record, with Winter's stride rows and with the whole record as the
/// stride; every accepted gait's reference is sampled and must be finite.
pub fn gait_csv(data: &[u8]) {
    let Some(text) = text(data) else { return };
    let Ok(record) = GaitRecord::from_csv_str(text) else { return };
    assert!(record.len() >= 5 && record.frame_interval_s > 0.0 && record.frame_interval_s.is_finite());
    let whole =
        HumanGaitOptions { stride_first_row: Some(0), stride_last_row: Some(record.len() - 1), ..Default::default() };
    let winters = HumanGaitOptions { stride_first_row: Some(27), stride_last_row: Some(96), ..Default::default() };
    for options in [HumanGaitOptions::default(), winters, whole] {
        if let Ok(g) = HumanGait::from_record(&record, options) {
            let period = g.period_s();
            assert!(period.is_finite() && period > 0.0, "period_s = {period}");
            for t in [0.0, 0.25 * period, 0.5 * period, period, 1.5 * period] {
                let r = g.at(t);
                assert!(r.q.iter().chain(r.qd.iter()).chain(r.qdd.iter()).all(|v| v.is_finite()), "at {t}: {r:?}");
            }
        }
    }
}

/// MCAP read-back ([`crate::io::log::mcap::read_stream`], the Rust reader of run logs,
/// built on the `mcap` crate): any bytes give a [`crate::io::log::RunLog`]; one
/// read to its end without a problem is complete only with its summary.
pub fn mcap_read(data: &[u8]) {
    let log = crate::io::log::mcap::read_stream(data);
    assert!(log.samples.len() <= data.len() / 5, "{} samples from {} bytes", log.samples.len(), data.len());
    // Reading is a pure function of the bytes.
    let again = crate::io::log::mcap::read_stream(data);
    assert_eq!(
        (again.samples.len(), again.impacts.len(), &again.problem),
        (log.samples.len(), log.impacts.len(), &log.problem)
    );
}
