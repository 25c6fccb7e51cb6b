//! Run logs: an MCAP log read back equals the in-memory record of the same
//! run, is byte-identical across runs, survives a fall, a crash (the bytes on
//! disk mid-run) and truncation or corruption without panicking; bad paths are
//! named in errors; the CSV log parses back to the same samples.

use std::cell::RefCell;
use std::io::{BufWriter, Cursor, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::rc::Rc;

use icub_dynamics::{Model, nalgebra::Vector6};
use icub_sim::gait::{StepGait, StepParams};
use icub_sim::io::log::{self, CsvRecorder, McapOptions, McapRecorder, RunLog, TOPICS, read_mcap};
use icub_sim::{Controller, JointPd, MemoryRecorder, Outcome, Recorder, Sample, SimOptions, Summary, simulate};

/// A fresh directory for one test under cargo's per-target temporary directory,
/// per process, so concurrent test runs on one machine cannot clobber each other.
fn tmp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("icub-sim-log-tests-{}", std::process::id()))
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The step gait from its initial pose (tests/walk.rs) for `duration_s`, under `ctl`.
fn run(duration_s: f64, ctl: &mut dyn Controller, rec: &mut dyn Recorder) -> Summary {
    let model = Model::icub();
    let mut gait = StepGait::new(&model, StepParams::default()).unwrap();
    let q0 = gait.initial_pose().unwrap();
    let opts = SimOptions { duration_s, ..SimOptions::default() };
    simulate(&model, &opts, &mut gait, ctl, q0, Vector6::zeros(), rec).unwrap()
}

fn walk(duration_s: f64, rec: &mut dyn Recorder) -> Summary {
    let mut ctl = JointPd::computed_torque(Model::icub(), 30.0, 1.0);
    run(duration_s, &mut ctl, rec)
}

/// No torques: the robot collapses (tests/walk.rs).
struct Limp;
impl Controller for Limp {
    fn update(&mut self, _: f64, _: &icub_sim::Measurement, _: &icub_sim::RefSample) -> Vector6<f64> {
        Vector6::zeros()
    }
}

/// Writes a `duration_s` walk to `path`; returns the summary and the in-memory record.
fn logged_walk(path: &std::path::Path, duration_s: f64) -> (Summary, MemoryRecorder) {
    let mut rec = (McapRecorder::create(path).unwrap(), MemoryRecorder::default());
    let s = walk(duration_s, &mut rec);
    assert!(rec.0.is_finished());
    (s, rec.1)
}

fn assert_prefix(got: &RunLog, full: &MemoryRecorder, what: &str) {
    assert!(got.samples.len() <= full.samples.len(), "{what}");
    assert_eq!(got.samples[..], full.samples[..got.samples.len()], "{what}: samples are a prefix");
    assert!(got.impacts.len() <= full.impacts.len(), "{what}");
    assert_eq!(got.impacts[..], full.impacts[..got.impacts.len()], "{what}: impacts are a prefix");
}

/// (a) A ten-step walk logged to MCAP reads back to exactly the in-memory record.
#[test]
fn ten_step_walk_round_trips_through_mcap() {
    let path = tmp_dir("round_trip").join("walk.mcap");
    let (s, mem) = logged_walk(&path, 9.0);
    assert_eq!(s.outcome, Outcome::Completed, "{}", s.outcome);
    assert!(s.steps >= 10, "only {} steps", s.steps);

    let log = read_mcap(&path).unwrap();
    assert!(log.is_complete(), "{:?}", log.problem);
    assert_eq!(log.samples.len(), s.joints.samples);
    assert_eq!(log.samples, mem.samples, "every sample, bit for bit");
    assert_eq!(log.impacts, mem.impacts, "every impact, bit for bit");
    assert_eq!(log.summary.as_ref(), Some(&s), "the summary, with its outcome and impacts");
    let event_times: Vec<f64> = log.impacts.iter().map(|e| e.t_s).collect();
    let summary_times: Vec<f64> = s.impacts.iter().map(|e| e.t_s).collect();
    assert_eq!(event_times, summary_times);
    assert_eq!(log.summary_impact_times_s, summary_times, "the /summary message lists the same times");

    // The mcap crate's own reader: a complete file whose statistics count
    // five messages per sample, one per impact and the summary, and one
    // chunk per simulated second (plus the one of the schemas and channels).
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("summary section");
    let stats = summary.stats.as_ref().unwrap();
    assert_eq!(stats.message_count as usize, 5 * s.joints.samples + s.steps + 1);
    assert_eq!(stats.channel_count, 7);
    assert_eq!(stats.schema_count, 7);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 9_000_000_000, "the summary, at the end of the run");
    assert!(summary.chunk_indexes.len() >= 9, "{} chunks", summary.chunk_indexes.len());
    for c in &summary.chunk_indexes {
        assert!(c.message_end_time - c.message_start_time <= 1_000_000_000, "a chunk spans at most a second");
    }
    let mut topics: Vec<_> = summary.channels.values().map(|c| c.topic.clone()).collect();
    topics.sort();
    let mut want: Vec<_> = TOPICS.iter().map(|t| t.to_string()).collect();
    want.sort();
    assert_eq!(topics, want);
    for c in summary.channels.values() {
        assert_eq!(c.message_encoding, "json");
        let schema = c.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        let js: serde_json::Value = serde_json::from_slice(&schema.data).unwrap();
        assert_eq!(js["type"], "object", "{}", c.topic);
    }
}

/// (b) The same run twice gives the same bytes.
#[test]
fn same_run_gives_byte_identical_mcap() {
    let dir = tmp_dir("determinism");
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    logged_walk(&a, 3.0);
    logged_walk(&b, 3.0);
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 100_000);
    assert!(a == b, "logs differ ({} and {} bytes)", a.len(), b.len());
}

/// (c) A run that falls still leaves a complete log with every sample and the fall.
#[test]
fn a_fall_is_logged_with_its_outcome() {
    let path = tmp_dir("fall").join("fall.mcap");
    let mut rec = (McapRecorder::create(&path).unwrap(), MemoryRecorder::default());
    let s = run(5.0, &mut Limp, &mut rec);
    assert!(matches!(s.outcome, Outcome::FootTipped { .. } | Outcome::Fell { .. }), "{}", s.outcome);
    assert!(s.duration_s < 5.0);
    let log = read_mcap(&path).unwrap();
    assert!(log.is_complete(), "{:?}", log.problem);
    assert_eq!(log.samples, rec.1.samples);
    assert_eq!(log.samples.len(), s.joints.samples);
    assert_eq!(log.summary.as_ref(), Some(&s));
    assert_ne!(log.summary.unwrap().outcome, Outcome::Completed);
}

/// A `Write + Seek` whose bytes stay readable while the writer owns it: what
/// the operating system holds of a file whose writer is killed.
#[derive(Clone, Default)]
struct Shared(Rc<RefCell<Cursor<Vec<u8>>>>);
impl Write for Shared {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}
impl Seek for Shared {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.0.borrow_mut().seek(pos)
    }
}

/// Takes a copy of the shared bytes when the run reaches `at_s`.
struct Snapshot {
    bytes: Shared,
    at_s: f64,
    taken: Option<Vec<u8>>,
}
impl Recorder for Snapshot {
    fn sample(&mut self, s: &Sample) -> Result<(), icub_sim::record::LogError> {
        if self.taken.is_none() && s.t_s >= self.at_s {
            self.taken = Some(self.bytes.0.borrow().get_ref().clone());
        }
        Ok(())
    }
}

/// A crash mid-run (the file as the writer has left it, behind a `BufWriter`
/// like [`McapRecorder::create`]'s) keeps every sample of the whole seconds before it.
#[test]
fn a_crash_loses_at_most_the_current_second() {
    let shared = Shared::default();
    let mcap = McapRecorder::new(BufWriter::new(shared.clone())).unwrap();
    let mut rec = (Snapshot { bytes: shared, at_s: 2.5, taken: None }, (mcap, MemoryRecorder::default()));
    walk(4.0, &mut rec);
    let cut = rec.0.taken.unwrap();
    let log = log::mcap::read_stream(&cut[..]);
    assert!(log.problem.is_some(), "an unfinished file reads as one");
    assert!(log.summary.is_none());
    let mem = &rec.1.1;
    let before_2s = mem.samples.iter().filter(|s| s.t_s < 2.0).count();
    assert_eq!(log.samples.len(), before_2s, "the chunks up to 2 s are on disk, the rest is not");
    assert_prefix(&log, mem, "crash at 2.5 s");
    // An impact is written after the sample before it, so one at up to 2 s is in the chunk that ends there.
    let impacts_before = mem.impacts.iter().filter(|e| e.t_s <= 2.0).count();
    assert_eq!(log.impacts.len(), impacts_before);
}

/// (d) Truncated and corrupted copies are recovered as prefixes or rejected, never a panic.
#[test]
fn truncated_or_corrupted_logs_never_panic() {
    let dir = tmp_dir("truncated");
    let path = dir.join("walk.mcap");
    let (_, mem) = logged_walk(&path, 3.0);
    let bytes = std::fs::read(&path).unwrap();
    let n = bytes.len();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();

    // Cuts at fixed offsets, at and around every chunk's end, and at seeded pseudo-random places.
    let mut cuts = vec![0, 1, 7, 8, 9, 20, 60, 200, 1000, 5000, n / 3, n / 2, n - 100, n - 9, n - 8, n - 1];
    let mut chunk_ends = Vec::new();
    for c in &summary.chunk_indexes {
        let end = (c.chunk_start_offset + c.chunk_length) as usize;
        let index_end = end + c.message_index_length as usize;
        if !c.message_index_offsets.is_empty() {
            chunk_ends.push((index_end, c.message_end_time));
        }
        cuts.extend([end - 1, end, end + 1, index_end - 1, index_end, index_end + 1]);
    }
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..40 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        cuts.push((x % n as u64) as usize);
    }
    let cut_path = dir.join("cut.mcap");
    for &cut in &cuts {
        std::fs::write(&cut_path, &bytes[..cut]).unwrap();
        match read_mcap(&cut_path) {
            Err(e) => assert!(cut < 8, "cut at {cut}: rejected only without the magic ({e})"),
            Ok(log) => {
                assert!(!log.is_complete(), "cut at {cut} of {n} read as complete");
                assert_prefix(&log, &mem, &format!("cut at {cut}"));
                // Everything in chunks (and their indexes) wholly before the cut is recovered.
                if let Some(&(_, end_ns)) = chunk_ends.iter().rev().find(|(end, _)| *end <= cut) {
                    let want = mem.samples.iter().filter(|s| log::log_time_ns(s.t_s) <= end_ns).count();
                    assert!(log.samples.len() >= want, "cut at {cut}: {} samples, want {want}", log.samples.len());
                }
            }
        }
    }

    // Single-byte corruption anywhere: a prefix of the truth or an error.
    for _ in 0..60 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let at = (x % n as u64) as usize;
        let mut bad = bytes.clone();
        bad[at] ^= 1 << (x % 8);
        std::fs::write(&cut_path, &bad).unwrap();
        if let Ok(log) = read_mcap(&cut_path) {
            assert_prefix(&log, &mem, &format!("bit flipped at {at}"));
        }
    }
    // Not an MCAP at all.
    std::fs::write(&cut_path, b"samples.csv is not an mcap file").unwrap();
    assert!(read_mcap(&cut_path).unwrap_err().to_string().contains("cut.mcap"));
}

/// (e) Unwritable locations fail at creation, naming the path.
#[test]
fn unwritable_paths_are_named_in_errors() {
    let dir = tmp_dir("unwritable");
    let missing = dir.join("no_such_dir").join("walk.mcap");
    let e = McapRecorder::create(&missing).err().expect("no parent directory");
    assert!(e.to_string().contains(missing.to_str().unwrap()), "{e}");
    let e = McapRecorder::create(&dir).err().expect("a directory");
    assert!(e.to_string().contains(dir.to_str().unwrap()), "{e}");
    let e = read_mcap(&missing).unwrap_err();
    assert!(e.to_string().contains(missing.to_str().unwrap()), "{e}");
    // A CSV log under a regular file.
    let file = dir.join("plain_file");
    std::fs::write(&file, b"x").unwrap();
    let e = CsvRecorder::create(file.join("logs")).err().expect("parent is a file");
    assert!(e.to_string().contains(file.to_str().unwrap()), "{e}");
}

/// (f) The CSV log has one row per sample and per impact and parses back exactly.
#[test]
fn csv_log_round_trips() {
    let dir = tmp_dir("csv").join("run");
    let mut rec = (CsvRecorder::create(&dir).unwrap(), MemoryRecorder::default());
    let s = walk(3.0, &mut rec);
    assert!(s.steps >= 2);
    let text = std::fs::read_to_string(dir.join("samples.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    assert!(header.starts_with("t_s,step,t_step_s,q1_rad,q2_rad"), "{header}");
    assert!(header.contains("tau6_nm") && header.contains("grf_z_n") && header.contains("cop_m"));
    assert_eq!(lines.count(), s.joints.samples, "one row per sample");
    assert_eq!(log::read_csv_samples(&dir).unwrap(), rec.1.samples);
    assert_eq!(log::read_csv_impacts(&dir).unwrap(), rec.1.impacts);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"]["name"], "completed");
    assert_eq!(summary["steps"], s.steps);
    assert_eq!(summary["samples"], s.joints.samples);
    assert_eq!(summary["impact_times_s"].as_array().unwrap().len(), s.steps);
}

/// Recording after `finish` is an error, not a panic or a corrupt file.
#[test]
fn writing_after_finish_is_an_error() {
    let mut pair = (McapRecorder::new(Cursor::new(Vec::new())).unwrap(), MemoryRecorder::default());
    let s = walk(0.01, &mut pair);
    let (mut rec, mem) = pair;
    assert!(rec.finish(&s).is_err());
    assert!(rec.sample(&mem.samples[0]).is_err());
    let bytes = rec.into_inner().unwrap().into_inner();
    let log = log::mcap::read_stream(&bytes[..]);
    assert!(log.is_complete(), "{:?}", log.problem);
    assert_eq!(log.samples, mem.samples);
    let bad = McapOptions { flush_interval_s: 0.0, ..McapOptions::default() };
    assert!(McapRecorder::with_options(Cursor::new(Vec::new()), bad).is_err());
}

/// With named joints, `/joint_state` also carries each joint by name; it reads back the same.
#[test]
fn named_joints_are_the_indexed_ones() {
    let path = tmp_dir("named").join("named.mcap");
    let opts = McapOptions { named_joints: true, ..McapOptions::default() };
    let mut rec = (McapRecorder::create_with(&path, opts).unwrap(), MemoryRecorder::default());
    walk(1.5, &mut rec);
    let log = read_mcap(&path).unwrap();
    assert!(log.is_complete(), "{:?}", log.problem);
    assert_eq!(log.samples, rec.1.samples);
    let bytes = std::fs::read(&path).unwrap();
    let mut n = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == log::TOPIC_JOINT_STATE {
            let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            for (i, name) in icub_dynamics::JOINT_NAMES.iter().enumerate() {
                assert_eq!(v["joints"][name]["q_rad"], v["q_rad"][i]);
                assert_eq!(v["joints"][name]["qd_rad_s"], v["qd_rad_s"][i]);
            }
            n += 1;
        }
    }
    assert_eq!(n, 1500);
}

/// A time base (`McapOptions::log_start_unix_ns`) shifts every message's log
/// and publish time by the start and changes nothing else: the same messages,
/// the simulated time in each, the same run read back.
#[test]
fn a_log_start_shifts_every_log_time_and_nothing_else() {
    let dir = tmp_dir("log_start");
    let (plain, dated) = (dir.join("plain.mcap"), dir.join("dated.mcap"));
    let start_ns = 1_766_620_800_123_456_789u64; // 2025-12-25 00:00:00.123456789 UTC
    logged_walk(&plain, 1.5);
    let opts = McapOptions { log_start_unix_ns: Some(start_ns), ..McapOptions::default() };
    let mut rec = (McapRecorder::create_with(&dated, opts).unwrap(), MemoryRecorder::default());
    walk(1.5, &mut rec);
    let (a, b) = (std::fs::read(&plain).unwrap(), std::fs::read(&dated).unwrap());
    let a: Vec<_> = mcap::MessageStream::new(&a).unwrap().map(Result::unwrap).collect();
    let b: Vec<_> = mcap::MessageStream::new(&b).unwrap().map(Result::unwrap).collect();
    assert_eq!(a.len(), b.len());
    assert!(a.len() > 5 * 1500);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!((&x.channel.topic, x.sequence, &x.data), (&y.channel.topic, y.sequence, &y.data));
        assert_eq!(y.log_time, start_ns + x.log_time, "{}", x.channel.topic);
        assert_eq!(y.publish_time, y.log_time);
        let v: serde_json::Value = serde_json::from_slice(&y.data).unwrap();
        if let Some(t) = v.get("t_s").and_then(serde_json::Value::as_f64) {
            assert_eq!(y.log_time - start_ns, (t * 1e9).round() as u64, "the simulated time stays in t_s");
        }
    }
    assert_eq!(read_mcap(&dated).unwrap().samples, read_mcap(&plain).unwrap().samples);
    // The file says which time base it has.
    let summary = mcap::Summary::read(&std::fs::read(&dated).unwrap()).unwrap().unwrap();
    assert!(summary.stats.is_some());
    let text = String::from_utf8_lossy(&std::fs::read(&dated).unwrap()).into_owned();
    assert!(text.contains(&format!("log_start_unix_ns = {start_ns}")));
}
