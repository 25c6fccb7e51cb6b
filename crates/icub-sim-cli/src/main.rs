//! `icub-sim`: run walking scenarios of the sagittal iCub and log them.
//!
//! With no arguments it runs the default scenario (`human_icub_rc`: the human
//! gait scaled to the iCub, tracked by the second-order PD with repetitive
//! control), prints the summary tables and writes `out/human_icub_rc.mcap`
//! (open it in Foxglove).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use icub_dynamics::{Model, Params};
use icub_sim::io::scenario::{BUILTIN, DEFAULT_SCENARIO, Scenario};
use icub_sim::record::{LogError, Recorder, Sample, Summary};
use indicatif::{ProgressBar, ProgressStyle};

#[derive(Parser)]
#[command(name = "icub-sim", version, about = "Simulate the iCub walking in the sagittal plane")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (a TOML file or a built-in name; default: human_icub_rc).
    Run {
        scenario: Option<String>,
        /// MCAP log to write (default: out/<scenario>.mcap).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write CSV files (samples.csv, impacts.csv, summary.json) into this folder.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Write no MCAP log.
        #[arg(long)]
        no_log: bool,
        /// The MCAP log's time base: `now` (the wall clock at the run's start) or
        /// seconds since the Unix epoch; default: the simulated time from 0.
        #[arg(long, value_name = "now|UNIX_SECONDS")]
        log_start: Option<String>,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
    },
    /// Run a sweep or Monte Carlo study (a sweep TOML file, or a built-in study:
    /// robustness_static_walk_lqr, robustness_human_pd_rc) in parallel; one CSV row per sample.
    Sweep {
        spec: PathBuf,
        /// Results table (CSV).
        #[arg(long, default_value = "out/sweep.csv")]
        out: PathBuf,
        /// Run only these samples (comma-separated indices), e.g. to replay one.
        #[arg(long, value_delimiter = ',')]
        only: Option<Vec<usize>>,
        /// Print sample N's scenario as TOML (to run or log it alone) and exit.
        #[arg(long)]
        dump: Option<usize>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// When stderr is not a terminal (a log file, a pipe, CI): seconds between two
        /// progress lines. On a terminal a progress bar is drawn instead.
        #[arg(long, default_value_t = 5.0, value_name = "SECONDS")]
        progress_every: f64,
        /// No progress bar or lines.
        #[arg(long, short)]
        quiet: bool,
    },
    /// List the built-in scenarios.
    Scenarios,
    /// Print the model summary: masses, lengths, COM height, linear COG row (report eq. 240).
    Model {
        /// A .json or .toml parameter file (default: the embedded iCub 2.5).
        params: Option<PathBuf>,
        /// The frontal-plane model (docs/conventions.md, "The frontal-plane model") instead: `params` is then a lateral parameter file.
        #[arg(long)]
        lateral: bool,
    },
}

/// Samples per batch of `icub-sim sweep`: rows are written after each batch.
const SWEEP_BATCH: usize = 4096;

/// Advances a progress bar with simulated time.
struct Progress(ProgressBar);

impl Recorder for Progress {
    fn sample(&mut self, s: &Sample) -> Result<(), LogError> {
        if ((s.t_s * 1000.0).round() as u64).is_multiple_of(100) {
            self.0.set_position((s.t_s * 1000.0) as u64);
        }
        Ok(())
    }
    fn finish(&mut self, _: &Summary) -> Result<(), LogError> {
        self.0.finish_and_clear();
        Ok(())
    }
}

/// `0.4 s`, `35 s`, `2 min 05 s`, `3 h 07 min` (as `iw.sweep(progress=True)` writes them).
fn duration(seconds: f64) -> String {
    if seconds < 10.0 {
        return format!("{seconds:.1} s");
    }
    if seconds < 120.0 {
        return format!("{seconds:.0} s");
    }
    let s = seconds.round() as u64;
    if s < 7200 {
        format!("{} min {:02} s", s / 60, s % 60)
    } else {
        format!("{} h {:02} min", s / 3600, s % 3600 / 60)
    }
}

/// Progress of `icub-sim sweep` when stderr is not a terminal: a plain line every
/// `every` (`sweep NAME: 120/400 samples, 35 s elapsed, ~80 s left`), none for a
/// sweep shorter than that, and the complete line at the end.
struct ProgressLines {
    name: String,
    total: usize,
    every: Duration,
    started: Instant,
    done: AtomicUsize,
    last: Mutex<Instant>,
}

impl ProgressLines {
    fn new(name: &str, total: usize, every: Duration) -> Self {
        let started = Instant::now();
        Self { name: name.to_string(), total, every, started, done: AtomicUsize::new(0), last: Mutex::new(started) }
    }

    /// One sample done (from any worker thread).
    fn inc(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        // A worker that finds another one writing does not wait for it.
        let Ok(mut last) = self.last.try_lock() else { return };
        let now = Instant::now();
        // Read under the lock, so the lines' counts never go back.
        let done = self.done.load(Ordering::Relaxed);
        if done < self.total && now.duration_since(*last) >= self.every {
            *last = now;
            let elapsed = now.duration_since(self.started).as_secs_f64();
            let left = elapsed / done as f64 * (self.total - done) as f64;
            eprintln!(
                "sweep {}: {done}/{} samples, {} elapsed, ~{} left",
                self.name,
                self.total,
                duration(elapsed),
                duration(left)
            );
        }
    }

    fn finish(&self) {
        let done = self.done.load(Ordering::Relaxed);
        eprintln!(
            "sweep {}: {done}/{} samples in {}",
            self.name,
            self.total,
            duration(self.started.elapsed().as_secs_f64())
        );
    }
}

/// How `icub-sim sweep` shows progress on stderr.
enum SweepProgress {
    Quiet,
    /// A terminal: indicatif's bar, redrawn in place.
    Bar(ProgressBar),
    /// Not a terminal: plain lines.
    Lines(ProgressLines),
}

impl SweepProgress {
    /// Nothing (`--quiet`), a bar on a terminal, else a line every `every`.
    fn new(quiet: bool, name: &str, count: usize, every: Duration) -> Self {
        if quiet {
            SweepProgress::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new(count as u64);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} samples ({elapsed}, eta {eta})")
                    .expect("valid template"),
            );
            SweepProgress::Bar(bar)
        } else {
            SweepProgress::Lines(ProgressLines::new(name, count, every))
        }
    }

    fn inc(&self) {
        match self {
            Self::Quiet => {}
            Self::Bar(b) => b.inc(1),
            Self::Lines(l) => l.inc(),
        }
    }

    fn finish(&self) {
        match self {
            Self::Quiet => {}
            Self::Bar(b) => b.finish_and_clear(),
            Self::Lines(l) => l.finish(),
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        None => run(DEFAULT_SCENARIO, LogOptions { out: None, csv: None, no_log: false, log_start: None }, false),
        Some(Command::Run { scenario, out, csv, no_log, log_start, quiet }) => {
            let log = LogOptions { out, csv, no_log, log_start };
            run(scenario.as_deref().unwrap_or(DEFAULT_SCENARIO), log, quiet)
        }
        Some(Command::Sweep { spec, out, only, dump, threads, progress_every, quiet }) => {
            sweep(&spec, &out, only, dump, threads, progress_every, quiet)
        }
        Some(Command::Scenarios) => {
            for (name, _) in BUILTIN {
                let s = Scenario::builtin(name).expect("built-in scenarios parse");
                println!("{name:<16} {}", s.description);
            }
            Ok(())
        }
        Some(Command::Model { params, lateral: false }) => model_summary(params),
        Some(Command::Model { params, lateral: true }) => lateral_model_summary(params),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("icub-sim: {e}");
            ExitCode::from(2)
        }
    }
}

fn model_summary(params: Option<PathBuf>) -> Result<(), String> {
    let p = match params {
        Some(path) => Params::from_file(path).map_err(|e| e.to_string())?,
        None => Params::icub(),
    };
    let model = Model::new(p).map_err(|e| e.to_string())?;
    print!("{}", icub_sim::io::report::model_summary(&model));
    Ok(())
}

fn lateral_model_summary(params: Option<PathBuf>) -> Result<(), String> {
    let p = match params {
        Some(path) => icub_dynamics::LateralParams::from_file(path).map_err(|e| e.to_string())?,
        None => icub_dynamics::LateralParams::icub(),
    };
    let model = icub_dynamics::LateralModel::new(p).map_err(|e| e.to_string())?;
    print!("{}", icub_sim::io::report::lateral_model_summary(&model));
    Ok(())
}

/// Where `icub-sim run` writes its logs.
struct LogOptions {
    out: Option<PathBuf>,
    csv: Option<PathBuf>,
    no_log: bool,
    log_start: Option<String>,
}

/// `--log-start`: `now`, or seconds since the Unix epoch, in ns.
fn log_start_ns(text: &str) -> Result<u64, String> {
    if text == "now" {
        return Ok(icub_sim::io::log::unix_now_ns());
    }
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && s >= 0.0 && s * 1e9 < u64::MAX as f64 / 2.0 => Ok((s * 1e9).round() as u64),
        _ => Err(format!("--log-start: expected `now` or seconds since the Unix epoch (>= 0), got `{text}`")),
    }
}

fn run(name: &str, log: LogOptions, quiet: bool) -> Result<(), String> {
    let LogOptions { out, csv, no_log, log_start } = log;
    let log_start_unix_ns = log_start.as_deref().map(log_start_ns).transpose()?;
    let (scenario, path) = Scenario::load(name).map_err(|e| e.to_string())?;
    let base = path.as_deref().and_then(|p| p.parent()).map(|p| p.to_path_buf());
    // Build (and so validate) everything before any log is opened: a scenario that
    // cannot run leaves an existing log of the same name untouched.
    let built = scenario.build(base.as_deref()).map_err(|e| e.to_string())?;
    let bar = if quiet { ProgressBar::hidden() } else { ProgressBar::new((scenario.sim.duration_s * 1000.0) as u64) };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} ms simulated ({elapsed})").expect("valid template"),
    );
    let mut all: Vec<Box<dyn Recorder>> = vec![Box::new(Progress(bar))];
    let mcap_path = (!no_log).then(|| out.unwrap_or_else(|| PathBuf::from(format!("out/{}.mcap", scenario.name))));
    if let Some(p) = &mcap_path {
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
        }
        let options = icub_sim::io::log::McapOptions { log_start_unix_ns, ..Default::default() };
        all.push(Box::new(icub_sim::io::log::McapRecorder::create_with(p, options).map_err(|e| e.to_string())?));
    }
    if let Some(dir) = &csv {
        all.push(Box::new(icub_sim::io::log::CsvRecorder::create(dir).map_err(|e| e.to_string())?));
    }
    let started = std::time::Instant::now();
    let report = Scenario::run_built(built, &mut all).map_err(|e| e.to_string())?;
    let wall = started.elapsed().as_secs_f64();
    print!("{}", icub_sim::io::report::run_summary(&scenario.name, &report.summary, wall));
    print!("{}", icub_sim::io::report::tracking_summary(&report));
    if let Some(l) = &report.lateral {
        print!("{}", icub_sim::io::report::lateral_summary(l));
    }
    for w in &report.warnings {
        eprintln!("icub-sim: warning: {w}");
    }
    if let Some(p) = mcap_path {
        println!("log: {}", p.display());
    }
    if let Some(d) = csv {
        println!("csv: {}", d.display());
    }
    Ok(())
}

fn sweep(
    spec_path: &std::path::Path,
    out: &std::path::Path,
    only: Option<Vec<usize>>,
    dump: Option<usize>,
    threads: Option<usize>,
    progress_every: f64,
    quiet: bool,
) -> Result<(), String> {
    use icub_sim::study::sweep::{SweepSpec, run_sweep, write_csv_header, write_csv_rows};
    let every = Duration::try_from_secs_f64(progress_every)
        .map_err(|_| format!("--progress-every: expected a number of seconds >= 0, got {progress_every}"))?;
    let name = spec_path.to_string_lossy();
    let (spec, dir) = if !spec_path.exists() && !name.ends_with(".toml") {
        (SweepSpec::builtin(&name).map_err(|e| e.to_string())?, PathBuf::new())
    } else {
        SweepSpec::load(spec_path).map_err(|e| e.to_string())?
    };
    let n = spec.validate().map_err(|e| e.to_string())?;
    if let Some(i) = dump {
        if i >= n {
            return Err(format!("sweep `{}`: sample {i} is past the {n} samples", spec.name));
        }
        let (base, _) = spec.base_scenario(Some(&dir)).map_err(|e| e.to_string())?;
        let (_, s) = spec.sample_scenario(&base, i).map_err(|e| e.to_string())?;
        print!("{}", toml::to_string(&s).map_err(|e| format!("cannot write the scenario as TOML: {e}"))?);
        return Ok(());
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    }
    // Open the output and write its header before the work, so a bad path or a full
    // device fails at once.
    let cannot_write = |e: std::io::Error| format!("cannot write `{}`: {e}", out.display());
    let mut file = std::io::BufWriter::new(std::fs::File::create(out).map_err(cannot_write)?);
    write_csv_header(&spec, &mut file).and_then(|_| std::io::Write::flush(&mut file)).map_err(cannot_write)?;
    if let Some(bad) = only.iter().flatten().find(|&&i| i >= n) {
        return Err(format!("sweep `{}`: sample index {bad} is past the {n} samples", spec.name));
    }
    let count = only.as_ref().map_or(n, Vec::len);
    let progress = SweepProgress::new(quiet, &spec.name, count, every);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))?;
    let started = std::time::Instant::now();
    // Batches of samples, each written (and flushed) as soon as it is done: the results
    // held in memory are bounded by the batch, whatever the number of samples.
    let (mut done, mut ok) = (0usize, 0usize);
    let mut outcomes = std::collections::BTreeMap::<String, usize>::new();
    for start in (0..count).step_by(SWEEP_BATCH) {
        let end = (start + SWEEP_BATCH).min(count);
        let batch: Vec<usize> = only.as_ref().map_or_else(|| (start..end).collect(), |v| v[start..end].to_vec());
        let rows = pool
            .install(|| run_sweep(&spec, Some(&dir), Some(&batch), &|| progress.inc()))
            .map_err(|e| e.to_string())?;
        write_csv_rows(&rows, &mut file).and_then(|_| std::io::Write::flush(&mut file)).map_err(cannot_write)?;
        done += rows.len();
        ok += rows.iter().filter(|r| r.succeeded()).count();
        for r in &rows {
            *outcomes.entry(r.outcome.clone()).or_default() += 1;
        }
    }
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    println!("sweep: {} ({done} samples, {} threads)", spec.name, pool.current_num_threads());
    println!("completed: {ok} of {done} ({:.1} %); outcomes: {outcomes:?}", 100.0 * ok as f64 / done.max(1) as f64);
    println!("wall: {wall:.2} s ({:.1} simulations/s)", done as f64 / wall.max(1e-9));
    println!("results: {}", out.display());
    Ok(())
}
