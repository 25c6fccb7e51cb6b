//! The `icub-sim` process under faults (docs/reliability.md): killed with
//! SIGKILL in the middle of a run, pointed at a full device or a read-only
//! location, and built in debug and release mode.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use icub_sim::io::log::read_mcap;
use icub_sim::io::scenario::Scenario;
use icub_sim::record::MemoryRecorder;

fn icub_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_icub-sim"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("icub-reliability-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `hold_pinned` (pinned, no ground: nothing ends the run early) for `duration_s`.
fn long_hold(dir: &Path, duration_s: f64) -> PathBuf {
    let text = Scenario::builtin("hold_pinned").unwrap();
    let mut s = text;
    s.name = "long_hold".into();
    s.sim.duration_s = duration_s;
    let path = dir.join("long_hold.toml");
    std::fs::write(&path, toml::to_string(&s).unwrap()).unwrap();
    path
}

/// A real run, killed with SIGKILL once its log holds a few simulated seconds:
/// the file is readable up to its last flush, in whole simulated seconds
/// (the writer flushes at every one), and what it holds is exactly the start
/// of the same run left alone.
#[test]
fn a_run_killed_with_sigkill_leaves_its_log_up_to_the_last_flush() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tmp("sigkill");
    // 20 simulated hours: far longer than the test waits.
    let scenario = long_hold(&dir, 72_000.0);
    let log = dir.join("killed.mcap");
    let mut child = icub_sim()
        .args(["run", "-q", "--out"])
        .arg(&log)
        .arg(&scenario)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // About 1.1 MB per simulated second: wait for more than three seconds on disk.
    let start = Instant::now();
    while std::fs::metadata(&log).map_or(0, |m| m.len()) < 4_000_000 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it was killed");
        assert!(start.elapsed() < Duration::from_secs(600), "the log did not grow");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on Unix
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(9), "{status:?}");

    let got = read_mcap(&log).unwrap();
    assert!(got.problem.is_some(), "a killed log has no end: the reader says where it stopped");
    assert!(got.summary.is_none());
    let n = got.samples.len();
    assert!(n >= 3000, "only {n} samples recovered from {} bytes", std::fs::metadata(&log).unwrap().len());
    assert_eq!(n % 1000, 0, "{n} samples: the log is flushed at whole simulated seconds");
    eprintln!("killed after {n} samples were recovered ({} bytes on disk)", std::fs::metadata(&log).unwrap().len());
    for (k, s) in got.samples.iter().enumerate() {
        assert_eq!(s.t_s, k as f64 * 1e-3, "sample {k}");
    }

    // The same run, undisturbed and as long as what was recovered: the same samples, bit for bit.
    let mut s = Scenario::load(scenario.to_str().unwrap()).unwrap().0;
    s.sim.duration_s = n as f64 * 1e-3;
    let mut full = MemoryRecorder::default();
    s.run(None, &mut full).unwrap();
    assert_eq!(full.samples.len(), n);
    for (a, b) in got.samples.iter().zip(&full.samples) {
        assert_eq!((a.q, a.qd, a.tau, a.q_ref), (b.q, b.qd, b.tau, b.q_ref), "t = {}", a.t_s);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `icub-sim run hold_pinned --out <out>`; returns (exit code, stdout, stderr).
fn run_to(out: &Path) -> (Option<i32>, String, String) {
    let o = icub_sim().args(["run", "hold_pinned", "-q", "--out"]).arg(out).output().unwrap();
    (o.status.code(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

/// A full device and read-only locations fail at once, before the run, with
/// the path and the operating system's reason; so does a sweep's results file.
#[test]
fn full_and_read_only_locations_fail_before_the_run() {
    // Linux's /dev/full accepts the open and fails every write with ENOSPC.
    let (code, out, err) = run_to(Path::new("/dev/full"));
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(err.contains("/dev/full") && err.contains("No space left on device"), "{err}");
    assert!(!out.contains("outcome:"), "the run must not start: {out}");

    // sysfs refuses new files whoever asks (a read-only location even for root).
    let (code, out, err) = run_to(Path::new("/sys/icub-walk-test.mcap"));
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(err.contains("/sys/icub-walk-test.mcap"), "{err}");
    assert!(!out.contains("outcome:"), "{out}");

    // A directory without write permission (not a restriction for root, who skips this case).
    let dir = tmp("readonly");
    let ro = dir.join("ro");
    std::fs::create_dir(&ro).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    let privileged = std::fs::write(ro.join("probe"), b"x").is_ok();
    if !privileged {
        let target = ro.join("x.mcap");
        let (code, out, err) = run_to(&target);
        assert_eq!(code, Some(2), "{out}{err}");
        assert!(err.contains(target.to_str().unwrap()) && err.contains("Permission denied"), "{err}");
        assert!(!out.contains("outcome:"), "{out}");
    }
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();

    // A sweep writes its CSV header before the first sample runs.
    for (out, reason) in [("/dev/full", "No space left on device"), ("/sys/icub-walk-test.csv", "")] {
        let started = Instant::now();
        let o = icub_sim()
            .args(["sweep", "robustness_human_pd_rc", "-q", "--threads", "1", "--out", out])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(out) && err.contains(reason), "{err}");
        // 1000 samples of 15 s would take minutes; failing first takes no time.
        assert!(!String::from_utf8_lossy(&o.stdout).contains("completed:"), "{}", started.elapsed().as_secs_f64());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A device that fills up after `room` bytes: a write that does not fit writes what
/// fits and then fails with ENOSPC, as a real disk does. The bytes stay readable.
#[derive(Clone)]
struct Filling {
    bytes: std::rc::Rc<std::cell::RefCell<std::io::Cursor<Vec<u8>>>>,
    room: u64,
}

impl std::io::Write for Filling {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut c = self.bytes.borrow_mut();
        let free = self.room.saturating_sub(c.position()) as usize;
        if free == 0 {
            return Err(std::io::Error::from_raw_os_error(28));
        }
        let n = buf.len().min(free);
        std::io::Write::write_all(&mut *c, &buf[..n])?;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl std::io::Seek for Filling {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        self.bytes.borrow_mut().seek(pos)
    }
}

/// The disk fills up in the middle of a run: the run stops with an error naming
/// the simulated time and the reason, dropping the half-written log does not
/// panic, and the bytes on the device read back up to the last flushed second.
#[test]
fn a_disk_filling_up_mid_run_is_an_error_and_the_log_keeps_its_flushed_seconds() {
    let dev = Filling { bytes: Default::default(), room: 3_500_000 };
    let mut s = Scenario::builtin("hold_pinned").unwrap();
    s.sim.duration_s = 10.0;
    let mut log =
        icub_sim::io::log::McapRecorder::new(std::io::BufWriter::with_capacity(1 << 16, dev.clone())).unwrap();
    let err = s.run(None, &mut log).unwrap_err();
    drop(log);
    let msg = err.to_string();
    assert!(msg.contains("writing the log failed at t = ") && msg.contains("No space left on device"), "{msg}");
    match err {
        icub_sim::io::scenario::ScenarioError::Sim(icub_sim::SimError::Recorder { t_s, .. }) => {
            assert!(t_s > 1.0 && t_s < 5.0, "{t_s}")
        }
        other => panic!("{other}"),
    }
    let bytes = dev.bytes.borrow().get_ref().clone();
    assert_eq!(bytes.len() as u64, dev.room, "the device is full");
    let got = icub_sim::io::log::mcap::read_stream(&bytes[..]);
    assert!(got.problem.is_some() && got.summary.is_none());
    let n = got.samples.len();
    assert!(n >= 1000 && n.is_multiple_of(1000), "{n} samples: the flushed seconds");
    assert!(got.samples.iter().enumerate().all(|(k, x)| x.t_s == k as f64 * 1e-3));
}

/// The executable of the other build profile than this test's (debug when the
/// tests run in release mode), built by a nested cargo.
fn other_profile_binary() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.args(["build", "-p", "icub-sim-cli", "--bin", "icub-sim", "--message-format=json"]);
    if cfg!(debug_assertions) {
        cmd.arg("--release");
    }
    let o = cmd.current_dir(env!("CARGO_MANIFEST_DIR")).stderr(Stdio::inherit()).output().unwrap();
    assert!(o.status.success(), "nested cargo build failed");
    let stdout = String::from_utf8(o.stdout).unwrap();
    stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == "icub-sim")
        .find_map(|m| m["executable"].as_str().map(PathBuf::from))
        .expect("cargo reports the icub-sim executable")
}

/// Same scenario and seed: byte-identical MCAP logs from two runs of this
/// build and from the debug and release builds. The scenarios cover the step
/// gait with impacts and relabelling, the observer + integral LQR, the
/// second-order PD with the repetitive loop, and seeded plant mismatch, torque
/// and encoder noise.
#[test]
fn logs_are_byte_identical_across_runs_and_build_profiles() {
    let dir = tmp("determinism");
    let other = other_profile_binary();
    let this = PathBuf::from(env!("CARGO_BIN_EXE_icub-sim"));
    assert_ne!(other, this);
    let mut noisy = Scenario::builtin("static_walk_lqr").unwrap();
    noisy.name = "noisy_lqr".into();
    noisy.sim.duration_s = 1.5;
    noisy.perturbation.seed = 7;
    noisy.perturbation.mass_scale = 1.05;
    noisy.perturbation.torque_noise_std_nm = 0.05;
    noisy.perturbation.encoder_noise_std_rad = 1e-4;
    noisy.perturbation.initial_q_std_rad = 1e-3;
    let mut cases = Vec::new();
    // human_pd_rc past its first period (0.987 s), so the repetitive update acts. (The
    // default human_icub_rc designs its loop over a 3 s period: over a minute unoptimised.)
    for (name, duration_s) in [("walk_pd", 2.0), ("static_walk_lqr", 1.0), ("human_pd_rc", 1.2)] {
        let mut s = Scenario::builtin(name).unwrap();
        s.sim.duration_s = duration_s;
        cases.push(s);
    }
    cases.push(noisy);
    for s in &cases {
        let path = dir.join(format!("{}.toml", s.name));
        std::fs::write(&path, toml::to_string(s).unwrap()).unwrap();
        let mut logs = Vec::new();
        for (k, exe) in [&this, &this, &other].into_iter().enumerate() {
            let out = dir.join(format!("{}-{k}.mcap", s.name));
            let o = Command::new(exe).args(["run", "-q", "--out"]).arg(&out).arg(&path).output().unwrap();
            assert!(o.status.success(), "{}: {}", s.name, String::from_utf8_lossy(&o.stderr));
            logs.push(std::fs::read(&out).unwrap());
        }
        assert!(read_mcap(dir.join(format!("{}-0.mcap", s.name))).unwrap().is_complete());
        assert!(logs[0] == logs[1], "{}: two runs of one build differ", s.name);
        assert!(logs[0] == logs[2], "{}: the debug and release builds' logs differ", s.name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `icub-sim sweep` writes its rows batch by batch (4096 samples each, so that
/// memory does not grow with the sweep): 5000 samples give every row once, in
/// index order across the batch boundary, and the same rows as running
/// samples on either side of the boundary alone.
#[test]
fn a_sweep_longer_than_a_batch_writes_every_row_in_order() {
    let dir = tmp("batches");
    let mut base = Scenario::builtin("hold_pinned").unwrap();
    base.name = "tiny_hold".into();
    base.sim.duration_s = 0.002;
    std::fs::write(dir.join("tiny_hold.toml"), toml::to_string(&base).unwrap()).unwrap();
    let spec = dir.join("batches.toml");
    std::fs::write(
        &spec,
        "name = \"batches\"\nbase = \"tiny_hold.toml\"\nseed = 3\nsamples = 5000\n\n[random]\n\
         \"perturbation.mass_scale\" = { kind = \"uniform\", low = 0.9, high = 1.1 }\n",
    )
    .unwrap();
    let run = |out: &Path, only: Option<&str>| {
        let mut cmd = icub_sim();
        cmd.args(["sweep", "-q", "--threads", "2", "--out"]).arg(out).arg(&spec);
        if let Some(o) = only {
            cmd.args(["--only", o]);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out).unwrap()
    };
    let all = run(&dir.join("all.csv"), None);
    let lines: Vec<&str> = all.lines().collect();
    assert_eq!(lines.len(), 5001, "a header and 5000 rows");
    for (i, line) in lines[1..].iter().enumerate() {
        assert!(line.starts_with(&format!("{i},")), "row {i}: {line}");
        assert!(line.contains(",completed,"), "row {i}: {line}");
    }
    let some = run(&dir.join("some.csv"), Some("4095,4096,4999"));
    let some: Vec<&str> = some.lines().collect();
    assert_eq!(some[0], lines[0]);
    assert_eq!(&some[1..], &[lines[4096], lines[4097], lines[5000]]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--log-start`: a bad value exits 2 naming the option; `now` dates the log.
#[test]
fn log_start_is_checked_and_dates_the_log() {
    let o = icub_sim().args(["run", "hold_pinned", "-q", "--no-log", "--log-start", "soon"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--log-start: expected `now` or seconds since the Unix epoch (>= 0), got `soon`"), "{err}");
    let out = std::env::temp_dir().join(format!("icub_log_start_{}.mcap", std::process::id()));
    let o =
        icub_sim().args(["run", "hold_pinned", "-q", "--log-start", "1766620800", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).unwrap();
    let first = mcap::MessageStream::new(&bytes).unwrap().next().unwrap().unwrap();
    assert_eq!(first.log_time, 1_766_620_800_000_000_000);
    std::fs::remove_file(&out).unwrap();
}
