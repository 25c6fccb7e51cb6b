//! `icub-sim sweep` as a batch job sees it: stderr is not a terminal (a pipe
//! here), so progress is plain lines, not the indicatif bar; the rows do not
//! depend on how progress is shown.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn icub_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_icub-sim"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("icub-cli-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Ten cheap samples (0.4 s of the fast static gait; half of them diverge).
const SPEC: &str = r#"
name = "cli_mc"
base = "fast_static_pd"
seed = 17
samples = 5

[grid]
"sim.duration_s" = [0.4]
"perturbation.torque_bias_nm.0" = [0.0, 300.0]

[random]
"perturbation.mass_scale" = { kind = "uniform", low = 0.8, high = 1.2 }
"controller.structure" = { kind = "choice", values = ["a", "c"] }
"#;

fn spec(dir: &Path) -> PathBuf {
    let p = dir.join("mc.toml");
    std::fs::write(&p, SPEC).unwrap();
    p
}

/// Runs the sweep with stdout and stderr piped; returns the output and the CSV text.
fn run(dir: &Path, name: &str, extra: &[&str]) -> (Output, String) {
    let out = dir.join(format!("{name}.csv"));
    let o = icub_sim().arg("sweep").arg(spec(dir)).arg("--out").arg(&out).args(extra).output().unwrap();
    assert!(o.status.success(), "{}\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    (o, std::fs::read_to_string(&out).unwrap())
}

/// `sweep cli_mc: 3/10 samples, 0.0 s elapsed, ~0.0 s left` -> 3; the complete line
/// `sweep cli_mc: 10/10 samples in 0.0 s` -> 10.
fn count_of(line: &str) -> (usize, bool) {
    let rest = line.strip_prefix("sweep cli_mc: ").unwrap_or_else(|| panic!("not a progress line: {line:?}"));
    let (done, rest) = rest.split_once("/10 samples").unwrap_or_else(|| panic!("no count: {line:?}"));
    let complete = rest.starts_with(" in ") && rest.ends_with(" s");
    assert!(
        complete || (rest.starts_with(", ") && rest.contains(" elapsed, ~") && rest.ends_with(" left")),
        "{line:?}"
    );
    (done.parse().unwrap(), complete)
}

#[test]
fn a_sweep_without_a_terminal_prints_progress_lines_and_the_same_rows() {
    let dir = tmp("lines");
    let (quiet, rows) = run(&dir, "quiet", &["--threads", "2", "--quiet"]);
    assert!(quiet.stderr.is_empty(), "--quiet: {}", String::from_utf8_lossy(&quiet.stderr));
    assert_eq!(rows.lines().count(), 11, "{rows}");

    // A line after every sample (--progress-every 0), and the complete one last: one
    // worker writes every line.
    let (every, rows_every) = run(&dir, "every", &["--threads", "1", "--progress-every", "0"]);
    assert_eq!(rows_every, rows, "progress lines change no row");
    let err = String::from_utf8(every.stderr).unwrap();
    let lines: Vec<_> = err.lines().map(count_of).collect();
    let want: Vec<_> = (1..10).map(|n| (n, false)).chain([(10, true)]).collect();
    assert_eq!(lines, want, "{err}");
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "no bar drawn: {err:?}");
    // Two workers may skip a line when they finish together (neither waits for the
    // other to write); the counts still only go up and the complete line comes last.
    let (two, rows_two) = run(&dir, "two", &["--threads", "2", "--progress-every", "0"]);
    assert_eq!(rows_two, rows);
    let err = String::from_utf8(two.stderr).unwrap();
    let lines: Vec<_> = err.lines().map(count_of).collect();
    assert_eq!(lines.last(), Some(&(10, true)), "{err}");
    assert!(lines[..lines.len() - 1].iter().all(|&(n, complete)| !complete && (1..10).contains(&n)), "{err}");
    assert!(lines.windows(2).all(|w| w[0].0 < w[1].0), "counts go up: {err}");

    // Default: a line every 5 s, so this short sweep writes only the complete line.
    let (default, rows_default) = run(&dir, "default", &["--threads", "1"]);
    assert_eq!(rows_default, rows);
    let err = String::from_utf8(default.stderr).unwrap();
    assert_eq!(err.lines().map(count_of).collect::<Vec<_>>(), [(10, true)], "{err}");
    let out = String::from_utf8(default.stdout).unwrap();
    assert!(out.contains("sweep: cli_mc (10 samples, 1 threads)"), "the summary stays on stdout: {out}");

    // --only: the count is of the samples asked for.
    let (only, _) = run(&dir, "only", &["--only", "7,2"]);
    let err = String::from_utf8(only.stderr).unwrap();
    assert!(err.starts_with("sweep cli_mc: 2/2 samples in "), "{err}");
}

#[test]
fn a_bad_progress_interval_is_an_error_that_names_it() {
    let dir = tmp("bad");
    let o = icub_sim()
        .arg("sweep")
        .arg(spec(&dir))
        .arg("--out")
        .arg(dir.join("x.csv"))
        .arg("--progress-every=-1")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--progress-every: expected a number of seconds >= 0, got -1"), "{err}");
}
