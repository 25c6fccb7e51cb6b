"""Sweeps and Monte Carlo studies from Python (``iw.sweep``, ``iw.replay``): the same
rows serially, on a rayon pool, on a process pool and on a Dask LocalCluster; replay of
one sample; failures as rows; a dead worker's chunk retried; the CLI's CSV."""

import csv
import functools
import math
import multiprocessing
import os
import subprocess
from concurrent.futures import ProcessPoolExecutor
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
    with out.open(newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == COLUMNS
    assert len(rows) == N + 1
    for k, name in enumerate(rows[0]):
        cells = [r[k] for r in rows[1:]]
        col = serial[name]
        if col.dtype.kind == "f":
            parsed = np.array([float(c) if c else math.nan for c in cells])
            np.testing.assert_array_equal(parsed, col, err_msg=name)  # shortest round-trip floats: exact
        elif col.dtype.kind in "iu":
            assert [int(c) for c in cells] == col.tolist(), name
        else:
            assert cells == col.tolist(), name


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


def test_a_dead_dask_worker_loses_only_its_chunk(dask_client, tmp_path, serial):
    # The worker process exits; its nanny starts a new one and the scheduler runs the
    # chunk again (Dask's own retry, before iw.sweep's). The others are untouched.
    marker = tmp_path / "crashed"
    crash = functools.partial(crash_once, str(marker))
    t = iw.sweep(SPEC, dask_client.get_executor(), chunk_size=2, table=False, _chunk_fn=crash)
    assert marker.exists(), "the worker did die"
    assert_same(t, serial)
    dask_client.wait_for_workers(2, timeout=60)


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
