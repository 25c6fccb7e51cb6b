"""SimResult, read_mcap and the round trips: scenario -> simulate -> MCAP -> read back,
and iw.simulate against the icub-sim CLI on the same built-in scenarios."""

import dataclasses
import json
import subprocess

import numpy as np
import pytest

import icub_walk as iw

ARRAYS = ("t", "step", "t_step", "q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "saturated", "com",
          "ground_reaction", "cop", "stance_ankle_x")


def assert_same_run(a: iw.SimResult, b: iw.SimResult, *, same_scenario_name: bool = True):
    """Every array, impact and summary entry equal (NaN equal to NaN), bit for bit."""
    for key in ARRAYS:
        x, y = a[key], b[key]
        assert x.shape == y.shape and x.dtype == y.dtype, key
        np.testing.assert_array_equal(x, y, err_msg=key, strict=True)
    assert len(a.impacts) == len(b.impacts)
    for ea, eb in zip(a.impacts, b.impacts):
        assert ea.keys() == eb.keys()
        for k in ea:
            np.testing.assert_array_equal(ea[k], eb[k], err_msg=f"impact {k}")
    assert (a.summary is None) == (b.summary is None)
    if a.summary is not None:
        assert a.summary.keys() == b.summary.keys()
        for k in a.summary:
            if k == "scenario" and not same_scenario_name:
                continue
            np.testing.assert_array_equal(a.summary[k], b.summary[k], err_msg=f"summary {k}")


def test_result_object_fields_and_dict_access():
    r = iw.simulate("fast_static_pd")
    assert isinstance(r, iw.SimResult)
    assert dataclasses.is_dataclass(r)
    n = r.n
    assert n == r.summary["samples"] == 1500
    for key in ARRAYS:
        assert r[key] is getattr(r, key)
        assert key in r and r[key].shape[0] == n
    assert r["q"].shape == (n, 6) and r.step.dtype == np.int64 and r.saturated.dtype == np.bool_
    assert set(r.keys()) == set(ARRAYS) | {"impacts", "summary", "tracking", "warnings", "lateral", "problem"}
    assert r.lateral is None, "a one-plane run"
    assert list(r) == r.keys() and len(r) == len(r.keys())
    np.testing.assert_array_equal(r.error, r.q_ref - r.q)
    assert r.impact_times.shape == (0,) and r.problem is None
    assert np.all(np.isnan(r.cop)), "pinned: the foot carries no load, so no COP"
    with pytest.raises(KeyError):
        r["nope"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.q = None  # type: ignore[misc]
    assert "fast_static_pd" in repr(r) and "completed" in repr(r)


def test_scenarios_and_scenario_dicts():
    names = [n for n, _ in iw.scenarios()]
    assert {"walk_pd", "static_step_lqr", "fast_static_pd", "static_walk_lqr"} <= set(names)
    assert all(isinstance(d, str) and d for _, d in iw.scenarios())
    sc = iw.scenario("walk_pd")
    assert sc["name"] == "walk_pd" and sc["gait"]["kind"] == "step" and sc["sim"]["duration_s"] == 10.0
    json.dumps(sc)  # plain JSON types
    sc["sim"]["duration_s"] = 1.0
    r = iw.simulate(sc)
    full = iw.simulate("walk_pd")
    assert r.n == 1000
    np.testing.assert_array_equal(r.q, full.q[:1000])
    with pytest.raises(iw.ScenarioError, match="no_such"):
        iw.scenario("no_such")


def test_round_trip_simulate_mcap_read_back(tmp_path):
    """The same run in memory and through its MCAP log: equal arrays (JSON floats round-trip exactly)."""
    path = tmp_path / "walk.mcap"
    r = iw.simulate("walk_pd", mcap=path)
    back = iw.read_mcap(path)
    assert back.summary["scenario"] is None and back.problem is None
    assert back.tracking is None and back.warnings == [] and r.tracking is not None
    assert back.summary["completed"] and len(back.impacts) == 12
    assert_same_run(r, back, same_scenario_name=False)
    # Logging does not change the run.
    assert_same_run(r, iw.simulate("walk_pd"))


def test_round_trip_pinned_run_with_saturation(tmp_path):
    """A pinned run (COP null in the log) whose commands exceed the limits (non-trivial flags)."""
    path = tmp_path / "hold.mcap"
    r = iw.simulate("hold_pinned", mcap=str(path))
    assert r.saturated.any()
    assert_same_run(r, iw.read_mcap(str(path)), same_scenario_name=False)


@pytest.mark.parametrize("name", ["walk_pd", "fast_static_pd", "static_step_lqr", "hold_pinned"])
def test_simulate_equals_the_cli_run(icub_sim, tmp_path, name):
    """`icub-sim run NAME --out F` and iw.simulate(NAME): the same numbers, bit for bit."""
    out = tmp_path / f"{name}.mcap"
    text = subprocess.run([str(icub_sim), "run", name, "-q", "--out", str(out)],
                          check=True, capture_output=True, text=True).stdout
    assert "outcome: completed" in text
    assert_same_run(iw.simulate(name), iw.read_mcap(out), same_scenario_name=False)


def test_truncated_log_reads_up_to_the_cut(tmp_path):
    path = tmp_path / "walk.mcap"
    iw.simulate("walk_pd", mcap=path)
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    r = iw.read_mcap(cut)
    assert r.summary is None and r.problem
    assert 1000 <= r.n < 10_000 and r.n % 1000 == 0, "whole simulated seconds (one chunk each)"
    np.testing.assert_array_equal(r.t, np.arange(r.n) * 1e-3)
    assert "problem=" in repr(r)


def test_read_mcap_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        iw.read_mcap(tmp_path / "missing.mcap")
    bad = tmp_path / "bad.mcap"
    bad.write_text("not an mcap file")
    with pytest.raises(iw.LogError, match="not an MCAP file"):
        iw.read_mcap(bad)
    assert issubclass(iw.LogError, iw.IcubWalkError) and issubclass(iw.LogError, ValueError)
    with pytest.raises(OSError, match="mcap"):
        iw.simulate("fast_static_pd", mcap=tmp_path / "no_such_dir" / "x.mcap")


def test_tracking_statistics_per_period():
    """human_pd_rc: the repetitive loop shrinks the error period by period (report 8.5)."""
    names = {n for n, _ in iw.scenarios()}
    if not {"human_pd", "human_pd_rc"} <= names:
        pytest.skip("the human-gait scenarios are not built in")
    pd, rc = iw.simulate("human_pd"), iw.simulate("human_pd_rc")
    for r in (pd, rc):
        tr = r.tracking
        k = len(tr["t_start_s"])
        assert tr["period_s"] > 0 and k >= 5
        assert tr["rms_error_rad"].shape == (k, 6) and tr["peak_torque_nm"].shape == (k, 6)
        assert tr["complete"].dtype == np.bool_ and tr["complete"][:-1].all()
        assert tr["phase_lag_s"].shape == (6,) and tr["rms_error_lag_removed_rad"].shape == (6,)
        np.testing.assert_allclose(tr["mean_abs_torque_nm"], np.mean(np.abs(r.tau), axis=0), rtol=1e-9)
        # Per-period RMS from the arrays equals the engine's.
        per = int(round(tr["period_s"] / 1e-3))
        e = r.error[:per]
        np.testing.assert_allclose(tr["rms_error_rad"][0], np.sqrt(np.mean(e**2, axis=0)), rtol=1e-9)
    last_pd = pd.tracking["rms_error_total_rad"][pd.tracking["complete"]][-1]
    last_rc = rc.tracking["rms_error_total_rad"][rc.tracking["complete"]][-1]
    assert last_rc < 0.2 * last_pd, (last_rc, last_pd)
    # A run without a period: one period, the whole run.
    st = iw.simulate("fast_static_pd").tracking
    assert st["period_s"] is None and len(st["t_start_s"]) == 1


def test_controllers_and_gaits_composed_from_dicts():
    """Any gait with any controller, from a dict: Figure 9 structures, LQR, PD + RC."""
    base = {"name": "composed", "sim": {"duration_s": 0.6, "ground": False, "saturate_torques": False},
            "gait": {"kind": "static", "timing": "fast"}}
    controllers = [{"kind": "second_order_pd", "structure": s, "wn_rad_s": 50.0, "zeta": 0.9} for s in "abc"]
    controllers += [{"kind": "lqr"}, {"kind": "computed_torque", "wn_rad_s": 30.0, "zeta": 1.0}]
    if "human_pd_rc" in {n for n, _ in iw.scenarios()}:
        rc = iw.scenario("human_pd_rc")["controller"]
        rc["repetitive"]["period_s"] = 0.3  # the static gait has no period of its own: give one
        controllers.append(rc)
    for ctl in controllers:
        r = iw.simulate({**base, "controller": ctl})
        assert r.summary["completed"] and r.n == 600, ctl
        assert np.max(np.abs(r.error)) < 0.2, ctl
    with pytest.raises(iw.ScenarioError, match="structur"):
        iw.simulate({**base, "controller": {"kind": "second_order_pd", "structur": "a", "wn_rad_s": 50.0,
                                            "zeta": 0.9}})


def test_simulate_releases_the_gil():
    """While a long run is inside the engine, other Python threads keep running."""
    import threading
    import time

    sc = iw.scenario("walk_pd")
    sc["sim"]["duration_s"] = 12.0
    start = time.perf_counter()
    iw.simulate(sc)
    serial_s = time.perf_counter() - start
    done = threading.Event()
    worker = threading.Thread(target=lambda: (iw.simulate(sc), done.set()))
    stamps = []
    worker.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    gaps = np.diff(stamps)
    assert len(stamps) > 10, f"the main thread hardly ran during a {serial_s:.2f} s simulation"
    assert gaps.max() < 0.5 * serial_s, (gaps.max(), serial_s)
