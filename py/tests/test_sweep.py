"""Sweeps and Monte Carlo studies from Python (``iw.sweep``, ``iw.replay``): the same
rows serially, on a rayon pool, on a process pool and on a Dask LocalCluster (its
``Client`` as it is, and its ``get_executor()``); replay of one sample; failures as
rows; a dead worker's chunk retried; the CLI's CSV; executors it cannot use refused;
progress on stderr on every path."""

import csv
import functools
import io
import math
import multiprocessing
import os
import re
import subprocess
import sys
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import icub_walk as iw
from icub_walk import _sweep

# A cheap study: 0.4 s of the fast static gait, a stance-ankle bias that makes the
# robot diverge on half the grid, and random plant mass and torque noise.
SPEC = {
    "name": "py_mc",
    "base": "fast_static_pd",
    "seed": 17,
    "samples": 5,
    "grid": {"sim.duration_s": [0.4], "perturbation.torque_bias_nm.0": [0.0, 300.0]},
    "random": {
        "perturbation.mass_scale": {"kind": "uniform", "low": 0.8, "high": 1.2},
        "perturbation.torque_noise_std_nm": {"kind": "uniform", "low": 0.0, "high": 1.0},
        "controller.structure": {"kind": "choice", "values": ["a", "c"]},
    },
}
N = 10

SPEC_TOML = """
name = "py_mc"
base = "fast_static_pd"
seed = 17
samples = 5

[grid]
"sim.duration_s" = [0.4]
"perturbation.torque_bias_nm.0" = [0.0, 300.0]

[random]
"perturbation.mass_scale" = { kind = "uniform", low = 0.8, high = 1.2 }
"perturbation.torque_noise_std_nm" = { kind = "uniform", low = 0.0, high = 1.0 }
"controller.structure" = { kind = "choice", values = ["a", "c"] }
"""

METRICS = [
    "outcome",
    "steps",
    "duration_s",
    "distance_m",
    "rms_error_rad",
    *[f"rms_error_{j}_rad" for j in iw.JOINT_NAMES],
    "max_error_rad",
    "peak_torque_ratio",
    "saturated_samples",
    "min_balance_margin_m",
    "last_period_rms_rad",
    "message",
]
COLUMNS = [
    "index",
    "seed",
    "perturbation.torque_bias_nm.0",
    "sim.duration_s",
    "controller.structure",
    "perturbation.mass_scale",
    "perturbation.torque_noise_std_nm",
    *METRICS,
]


def assert_same(a, b):
    """Two tables (dicts of arrays) are equal cell by cell, NaN equal to NaN."""
    assert list(a) == list(b)
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        assert x.shape == y.shape, k
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y, err_msg=k)  # NaNs in the same places are equal
        else:
            assert x.tolist() == y.tolist(), k


def read_cli_csv(path, like):
    """The CLI's CSV as a table with the column types of ``like`` (an ``iw.sweep``
    table): floats parsed (empty = NaN; shortest round-trip, so exact), ints, strings."""
    with Path(path).open(newline="") as f:
        rows = list(csv.reader(f))
    out = {}
    for k, name in enumerate(rows[0]):
        cells = [r[k] for r in rows[1:]]
        kind = np.asarray(like[name]).dtype.kind
        if kind == "f":
            out[name] = np.array([float(c) if c else math.nan for c in cells])
        elif kind in "iu":
            out[name] = np.array([int(c) for c in cells], dtype=np.asarray(like[name]).dtype)
        else:
            out[name] = np.array(cells, dtype=object)
    return out


def spawn_pool(n=2):
    # spawn: the test process has threads (rayon, Dask), which fork does not copy.
    return ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"))


@pytest.fixture(scope="module")
def serial():
    return iw.sweep(SPEC, threads=1, table=False)


def test_columns_types_and_order(serial):
    assert list(serial) == COLUMNS
    assert serial["index"].tolist() == list(range(N))
    assert serial["index"].dtype == np.int64 and serial["seed"].dtype == np.uint64
    assert len(set(serial["seed"].tolist())) == N
    assert serial["perturbation.mass_scale"].dtype == np.float64
    assert serial["controller.structure"].dtype == object
    assert set(serial["controller.structure"]) <= {"a", "c"}
    assert serial["outcome"].dtype == object and serial["message"].dtype == object
    # Grid: the draw index runs fastest.
    assert serial["perturbation.torque_bias_nm.0"].tolist() == [0.0] * 5 + [300.0] * 5
    assert np.all(serial["rms_error_rad"][:5] > 0)


def test_failures_are_rows_and_the_sweep_goes_on(serial):
    assert serial["outcome"][:5].tolist() == ["completed"] * 5
    bad = serial["outcome"][5:]
    assert all(o not in ("completed", "error") for o in bad), bad
    assert all(m for m in serial["message"][5:])
    # A sample whose controller cannot be designed is an `error` row naming the field.
    spec = {"name": "bad", "base": "fast_static_pd", "grid": {"sim.duration_s": [0.2], "controller.zeta": [0.9, -1.0]}}
    t = iw.sweep(spec, table=False)
    assert t["outcome"].tolist() == ["completed", "error"]
    assert "zeta" in t["message"][1]
    assert math.isnan(t["rms_error_rad"][1]) and t["steps"][1] == 0
    # A field the scenario does not have is an error row too, naming the path.
    t = iw.sweep({"name": "x", "base": "hold_pinned", "grid": {"controller.zetta": [0.9]}}, table=False)
    assert t["outcome"][0] == "error" and "zetta" in t["message"][0]


def test_same_results_on_threads_and_process_pool(serial):
    assert_same(iw.sweep(SPEC, threads=2, table=False), serial)
    with spawn_pool(2) as pool:
        assert_same(iw.sweep(SPEC, pool, chunk_size=3, table=False), serial)
        # Chunks of one, a subset, in the order asked.
        part = iw.sweep(SPEC, pool, chunk_size=1, indices=[7, 2, 9], table=False)
    assert part["index"].tolist() == [7, 2, 9]
    assert part["rms_error_rad"][1] == serial["rms_error_rad"][2]


def test_dataframe_when_pandas_is_installed(serial):
    pd = pytest.importorskip("pandas")
    df = iw.sweep(SPEC, threads=1)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == COLUMNS and len(df) == N
    assert_same({k: df[k].to_numpy() for k in df.columns}, serial)


def test_dict_of_arrays_without_pandas(monkeypatch, serial):
    monkeypatch.setattr(_sweep, "_pandas", lambda: None)
    t = iw.sweep(SPEC, threads=1)
    assert isinstance(t, dict)
    assert_same(t, serial)
    with pytest.raises(ImportError):
        iw.sweep(SPEC, table=True)


def test_replay_reproduces_a_sample_exactly(serial):
    for i in (0, 3, 6):
        sc = iw.replay(SPEC, i)
        assert sc["perturbation"]["seed"] == int(serial["seed"][i])
        assert sc["perturbation"]["mass_scale"] == serial["perturbation.mass_scale"][i]
        r = iw.simulate(sc)
        s = r.summary
        assert s["outcome"] == serial["outcome"][i]
        assert s["steps"] == serial["steps"][i]
        assert s["duration_s"] == serial["duration_s"][i]
        assert s["distance_m"] == serial["distance_m"][i]
        assert s["max_error_rad"].max() == serial["max_error_rad"][i]
        for j, name in enumerate(iw.JOINT_NAMES):
            assert s["rms_error_rad"][j] == serial[f"rms_error_{name}_rad"][i]
        # The run alone through the sweep gives the same row.
        assert_same(iw.sweep(SPEC, indices=[i], table=False), {k: v[i : i + 1] for k, v in serial.items()})


def test_toml_file_builtin_and_cli_csv(tmp_path, serial, icub_sim):
    path = tmp_path / "mc.toml"
    path.write_text(SPEC_TOML)
    assert_same(iw.sweep(path, table=False), serial)
    assert iw.sweep_spec(path)["random"] == iw.sweep_spec(SPEC)["random"]
    out = tmp_path / "mc.csv"
    subprocess.run([str(icub_sim), "sweep", str(path), "--out", str(out), "--threads", "2", "--quiet"], check=True)
    cli = read_cli_csv(out, serial)
    assert list(cli) == COLUMNS and len(cli["index"]) == N
    assert_same(cli, serial)


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory, icub_sim, serial):
    """``icub-sim sweep`` on SPEC_TOML as a batch job runs it (stderr a pipe, not a
    terminal; no --quiet): its rows (typed like ``serial``) and its stderr."""
    d = tmp_path_factory.mktemp("cli")
    (d / "mc.toml").write_text(SPEC_TOML)
    proc = subprocess.run(
        [str(icub_sim), "sweep", str(d / "mc.toml"), "--out", str(d / "mc.csv"), "--threads", "2"],
        capture_output=True, text=True, timeout=300, check=True,
    )
    return read_cli_csv(d / "mc.csv", serial), proc.stderr


def test_cli_without_a_terminal_prints_a_progress_line(cli_run, serial):
    rows, err = cli_run
    assert_same(rows, serial)
    # A 10-sample sweep is shorter than the 5 s between two lines: only the complete one.
    assert re.fullmatch(r"sweep py_mc: 10/10 samples in \d+\.\d s\n", err), err


def test_builtin_studies():
    assert iw.builtin_sweeps() == ["robustness_static_walk_lqr", "robustness_human_pd_rc"]
    s = iw.sweep_spec("robustness_human_pd_rc")
    assert s["samples"] == 1000 and s["base"] == "human_pd_rc"
    assert "perturbation.inertia_scale" in s["random"]
    sc = iw.replay("robustness_static_walk_lqr", 999)
    assert 0.8 <= sc["perturbation"]["inertia_scale"] <= 1.2


def test_bad_specs_name_the_problem(tmp_path):
    with pytest.raises(iw.ScenarioError, match="sampels"):
        iw.sweep({"name": "x", "base": "hold_pinned", "sampels": 3})
    with pytest.raises(iw.ScenarioError, match="nope"):
        iw.sweep({"name": "x", "base": "nope"})
    with pytest.raises(iw.ScenarioError, match="0 samples"):
        iw.sweep({"name": "x", "base": "hold_pinned", "samples": 0})
    with pytest.raises(iw.ScenarioError, match="invalid distribution"):
        iw.sweep({"name": "x", "base": "hold_pinned", "random": {"sim.duration_s": {"kind": "normal", "mean": 1, "std": -1}}})
    with pytest.raises(ValueError, match="index 10"):
        iw.sweep(SPEC, indices=[10])
    with pytest.raises(ValueError, match="index 10"):
        iw.replay(SPEC, 10)
    with pytest.raises(ValueError, match="threads"):
        iw.sweep(SPEC, threads=0)
    with pytest.raises(TypeError):
        iw.sweep(42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="JSON"):
        iw.sweep({"name": "x", "base": "hold_pinned", "seed": object()})
    with pytest.raises(OSError, match="built-in studies"):
        iw.sweep(tmp_path / "missing.toml")
    (tmp_path / "bad.toml").write_text("name = 'x'\nbase = 'hold_pinned'\nsamples = 'many'\n")
    with pytest.raises(iw.ScenarioError, match="samples"):
        iw.sweep(tmp_path / "bad.toml")
    # Native entry points with odd input raise ordinary errors (no panic).
    from icub_walk import _native

    for args in [("{", None, [0], 1), ("{}", None, [0], 1), ('{"name":"x","base":"hold_pinned"}', None, [2**40], 1)]:
        with pytest.raises(ValueError):
            _native.sweep_run(*args)


# --- A worker that dies mid-sweep --------------------------------------------------


def crash_once(marker, spec_json, base_dir, indices, threads=1, attempt=0):
    """``run_chunk``, except that the first call holding sample 4 kills its process
    (``os._exit``, as a segfault or the OOM killer would), leaving the file ``marker``."""
    marker = Path(marker)
    if 4 in indices and not marker.exists():
        marker.write_text("crashed")
        os._exit(1)
    return _sweep.run_chunk(spec_json, base_dir, indices, threads, attempt)


def fail_always(spec_json, base_dir, indices, threads=1, attempt=0):
    if 4 in indices:
        raise MemoryError(f"chunk {list(indices)} attempt {attempt}")
    return _sweep.run_chunk(spec_json, base_dir, indices, threads, attempt)


def test_a_dead_worker_loses_only_its_chunk_which_is_retried(tmp_path, serial):
    marker = tmp_path / "crashed"
    seen = []
    crash = functools.partial(crash_once, str(marker))
    with spawn_pool(2) as pool:
        t = iw.sweep(SPEC, pool, chunk_size=2, table=False, _chunk_fn=crash, progress=lambda d, n: seen.append((d, n)))
    assert marker.exists(), "the worker did die"
    assert_same(t, serial)
    assert seen[-1] == (N, N)


def test_a_chunk_that_keeps_failing_is_lost_rows(serial):
    # (A worker that dies breaks a ProcessPoolExecutor: every chunk in flight on it fails
    # and is retried; an exception fails only its own chunk.)
    with spawn_pool(2) as pool, pytest.warns(RuntimeWarning, match="2 samples lost"):
        t = iw.sweep(SPEC, pool, chunk_size=2, retries=1, table=False, _chunk_fn=fail_always)
    lost = t["outcome"] == "lost"
    assert t["index"][lost].tolist() == [4, 5]
    assert t["message"][4] == "chunk failed 2 times: MemoryError: chunk [4, 5] attempt 1"
    # Identity kept, so the lost samples can be run again; the other rows are intact.
    assert t["seed"].tolist() == serial["seed"].tolist()
    assert t["perturbation.mass_scale"].tolist() == serial["perturbation.mass_scale"].tolist()
    keep = ~lost
    assert_same({k: v[keep] for k, v in t.items()}, {k: v[keep] for k, v in serial.items()})
    assert_same(iw.sweep(SPEC, indices=[4, 5], table=False), {k: v[4:6] for k, v in serial.items()})


# --- Dask ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
    )
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_same_results_on_a_dask_local_cluster(dask_client, serial):
    assert len(dask_client.scheduler_info()["workers"]) == 2
    ex = dask_client.get_executor()
    assert_same(iw.sweep(SPEC, ex, chunk_size=3, table=False), serial)


def test_a_dask_client_as_it_is(dask_client, serial, cli_run, capfd):
    # The Client itself (its futures are not concurrent.futures ones: iw.sweep waits on
    # them with distributed.as_completed): the local rows and the CLI's, cell for cell.
    t = iw.sweep(SPEC, executor=dask_client, chunk_size=3, table=False, progress=True)
    assert_same(t, serial)
    assert_same(t, cli_run[0])
    out, err = capfd.readouterr()
    assert out == "" and re.fullmatch(r"sweep py_mc: 10/10 samples in \d+\.\d s\n", err), err
    # A sample asked for twice: two identical chunks (one Dask task, two futures), two rows.
    part = iw.sweep(SPEC, dask_client, chunk_size=1, indices=[3, 3, 1], table=False)
    assert part["index"].tolist() == [3, 3, 1]
    assert part["rms_error_rad"].tolist() == serial["rms_error_rad"][[3, 3, 1]].tolist()


def test_a_dask_client_retries_a_failing_chunk_then_keeps_its_rows_as_lost(dask_client, serial):
    with pytest.warns(RuntimeWarning, match="2 samples lost"):
        t = iw.sweep(SPEC, dask_client, chunk_size=2, retries=1, table=False, _chunk_fn=fail_always)
    assert t["index"][t["outcome"] == "lost"].tolist() == [4, 5]
    # The retry was a new task (attempt 1) that ran and raised again on a worker.
    assert t["message"][4] == "chunk failed 2 times: MemoryError: chunk [4, 5] attempt 1"
    keep = t["outcome"] != "lost"
    assert_same({k: v[keep] for k, v in t.items()}, {k: v[keep] for k, v in serial.items()})


@pytest.mark.parametrize("how", ["executor", "client"])
def test_a_dead_dask_worker_loses_only_its_chunk(dask_client, tmp_path, serial, how):
    # The worker process exits; its nanny starts a new one and the scheduler runs the
    # chunk again (Dask's own retry, before iw.sweep's). The others are untouched.
    marker = tmp_path / "crashed"
    crash = functools.partial(crash_once, str(marker))
    ex = dask_client.get_executor() if how == "executor" else dask_client
    t = iw.sweep(SPEC, ex, chunk_size=2, table=False, _chunk_fn=crash)
    assert marker.exists(), "the worker did die"
    assert_same(t, serial)
    dask_client.wait_for_workers(2, timeout=60)


# --- Executors it cannot use --------------------------------------------------------


class DoneFuture:
    """A future-like object that is not a concurrent.futures.Future: result() and
    add_done_callback() only."""

    def __init__(self, value):
        self.value = value

    def result(self):
        return self.value

    def add_done_callback(self, fn):
        fn(self)


class InlineSubmitter:
    """Not an Executor: runs each call at submit and returns a finished future."""

    def __init__(self, wrap):
        self.wrap = wrap
        self.calls = 0

    def submit(self, fn, *args):
        self.calls += 1
        if self.wrap:
            return DoneFuture(fn(*args))
        f = Future()
        f.set_result(fn(*args))
        return f


def test_any_object_whose_submit_returns_futures(serial):
    for wrap in (False, True):
        sub = InlineSubmitter(wrap)
        assert_same(iw.sweep(SPEC, sub, chunk_size=4, table=False), serial)
        assert sub.calls == 3


class NotAFuture:
    def submit(self, fn, *args):
        return fn(*args)  # the result itself, not a future


def test_an_executor_it_cannot_use_is_refused_with_what_to_pass():
    what = r"concurrent\.futures\.Executor.*distributed\.Client.*submit\(fn, \*args\)"
    with pytest.raises(TypeError, match=r"got int \(for N local threads pass threads=N\)"):
        iw.sweep(SPEC, 4)
    with pytest.raises(TypeError, match="executor: expected None .*" + what + ".*; got object$"):
        iw.sweep(SPEC, object())
    with pytest.raises(TypeError, match="got the class ProcessPoolExecutor, not an instance"):
        iw.sweep(SPEC, ProcessPoolExecutor)
    with pytest.raises(TypeError, match="executor: submit returned a dict, not a future; expected None .*" + what):
        iw.sweep(SPEC, NotAFuture())
    from multiprocessing.pool import ThreadPool

    with ThreadPool(1) as pool, pytest.raises(TypeError, match="; got ThreadPool$"):  # apply_async, no submit
        iw.sweep(SPEC, pool)
    with pytest.raises(TypeError, match="progress: expected None, True, False or a callable"):
        iw.sweep(SPEC, progress="yes")


# --- Progress -----------------------------------------------------------------------


def test_progress_callable_on_the_native_path_keeps_rows_and_order(serial):
    seen = []
    t = iw.sweep(SPEC, threads=2, table=False, progress=lambda d, n: seen.append((d, n)))
    assert_same(t, serial)
    # In chunks: the first of one sample per thread, then bigger ones.
    assert seen[0] == (2, N) and seen[-1] == (N, N) and len(seen) >= 2
    assert all(a[0] < b[0] for a, b in zip(seen, seen[1:]))
    order = [7, 2, 9, 0, 5, 1]
    seen.clear()
    part = iw.sweep(SPEC, threads=1, indices=order, table=False, progress=lambda d, n: seen.append((d, n)))
    assert part["index"].tolist() == order
    assert_same(part, {k: v[order] for k, v in serial.items()})
    assert seen[0] == (1, 6) and seen[-1] == (6, 6)


def test_progress_true_prints_a_line_on_the_native_path(serial, capfd):
    t = iw.sweep(SPEC, table=False, progress=True)
    assert_same(t, serial)
    out, err = capfd.readouterr()
    # Not a terminal, a short sweep: the complete line only.
    assert out == "" and re.fullmatch(r"sweep py_mc: 10/10 samples in \d+\.\d s\n", err), err
    iw.sweep(SPEC, table=False)
    assert capfd.readouterr() == ("", ""), "silent by default"


def test_progress_true_prints_lines_on_the_executor_path(serial, capfd, monkeypatch):
    monkeypatch.setattr(_sweep, "_LINE_EVERY_S", 0.0)  # a line after every chunk
    with ThreadPoolExecutor(2) as pool:
        t = iw.sweep(SPEC, pool, chunk_size=3, table=False, progress=True)
    assert_same(t, serial)
    lines = capfd.readouterr().err.splitlines()
    assert len(lines) == 4, lines  # chunks of 3, 3, 3, 1
    done = [int(re.match(r"sweep py_mc: (\d+)/10 samples", x).group(1)) for x in lines]
    assert done[-1] == 10 and sorted(done) == done and done[0] in (1, 3)
    assert all(re.fullmatch(r"sweep py_mc: \d/10 samples, \d+\.\d s elapsed, ~\d+\.\d s left", x) for x in lines[:-1])
    assert re.fullmatch(r"sweep py_mc: 10/10 samples in \d+\.\d s", lines[-1])


class FakeTerminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_is_redrawn_in_place_on_a_terminal(serial, monkeypatch):
    term = FakeTerminal()
    monkeypatch.setattr(sys, "stderr", term)
    monkeypatch.setattr(_sweep, "_REDRAW_EVERY_S", 0.0)
    t = iw.sweep(SPEC, threads=2, table=False, progress=True)
    assert_same(t, serial)
    text = term.getvalue()
    assert text.startswith("\r[######......") and text.endswith("\n") and text.count("\n") == 1, repr(text)
    draws = text.split("\r")[1:]
    assert len(draws) >= 2  # the first chunk, then the last
    assert draws[-1].startswith("[" + "#" * 30 + "] sweep py_mc: 10/10 samples in ")
    # An exception mid-sweep ends the line it left open.
    bar = _sweep._TextBar("sweep x", FakeTerminal())
    bar(3, 10)
    bar.close()
    assert bar.stream.getvalue().endswith(" left\n")


def test_progress_durations():
    assert [_sweep._duration(s) for s in (0.04, 9.94, 35.2, 125, 7199.4, 11220)] == [
        "0.0 s", "9.9 s", "35 s", "2 min 05 s", "119 min 59 s", "3 h 07 min"
    ]
    assert _sweep._progress_text("sweep x", 120, 400, 35.0) == "sweep x: 120/400 samples, 35 s elapsed, ~82 s left"


# --- The built-in robustness study --------------------------------------------------


def test_robustness_study_command(tmp_path):
    pytest.importorskip("matplotlib")
    import sys

    out = tmp_path / "study"
    proc = subprocess.run(
        [sys.executable, "-m", "icub_walk.studies", "robustness", "--out", str(out), "--samples", "6"],
        capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in iw.builtin_sweeps():
        assert f"{name}:" in proc.stdout
        rows = list(csv.reader((out / f"{name}.csv").read_text().splitlines()))
        assert len(rows) == 7 and rows[0][:2] == ["index", "seed"]
    assert proc.stdout.count("success rate") == 2 and "RMS error of completed runs" in proc.stdout
    assert (out / "robustness.png").stat().st_size > 20_000
    # The CSV rows are the sweep's rows.
    from icub_walk import studies

    spec = iw.sweep_spec("robustness_human_pd_rc")
    spec["samples"] = 6
    t = iw.sweep(spec, table=False)
    st = studies.statistics(t)
    assert st["samples"] == 6 and 0.0 <= st["success_rate"] <= 1.0
    rows = list(csv.reader((out / "robustness_human_pd_rc.csv").read_text().splitlines()))
    assert [float(r[rows[0].index("rms_error_rad")] or "nan") for r in rows[1:]] == pytest.approx(
        t["rms_error_rad"].tolist(), rel=0, abs=0, nan_ok=True
    )
    ms = studies.mass_scale(t)
    assert np.all((ms > 0.8) & (ms < 1.2))


def test_run_chunk_is_one_native_call_on_a_chunk(serial):
    import json

    cols = iw.run_chunk(json.dumps(SPEC), None, [3, 1], 1, 0)
    assert list(cols) == COLUMNS
    assert cols["index"] == [3, 1]
    assert cols["rms_error_rad"] == [serial["rms_error_rad"][3], serial["rms_error_rad"][1]]
