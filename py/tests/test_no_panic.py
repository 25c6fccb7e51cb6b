"""No Rust panic reaches Python: odd but well-typed input to every native entry point
raises an ordinary exception (ValueError, TypeError, IcubWalkError, OSError) or works.
A panic would surface as pyo3's PanicException, a BaseException that is not an Exception."""

import math

import numpy as np
import pytest

import icub_walk as iw
import icub_walk._native as native


def call(f, *args, **kwargs):
    try:
        return f(*args, **kwargs)
    except Exception:  # ordinary errors are fine; PanicException is not an Exception and propagates
        return None


ODD_FLOATS = [0.0, -0.0, 1e-300, -1e-300, 1e300, -1e300, math.inf, -math.inf, math.nan, 5e-324]


def test_model_functions(rng):
    m = iw.Model()
    vectors = [np.full(6, v) for v in ODD_FLOATS] + [rng.uniform(-1e6, 1e6, 6) for _ in range(20)]
    for v in vectors:
        for f in (m.mass_matrix, m.gravity, m.friction, m.com, m.swing_ankle, m.joint_positions, m.linearize):
            call(f, v)
        for f in (m.coriolis_matrix, m.energy, m.impact):
            call(f, v, v)
        call(m.forward_dynamics, v, v, v)
        call(m.inverse_dynamics, v, v, v)


def test_control_functions():
    for a in (np.zeros((0, 0)), np.zeros((1, 1)), np.full((2, 2), np.inf), np.eye(3) * 1e300, np.eye(2) * 2.0):
        n = a.shape[0]
        b = np.ones((n, 1))
        for dt in (1e-3, 0.0, -1.0, math.nan, 1e300):
            call(iw.c2d, a, b, dt)
        for q in (np.eye(n), np.zeros((n, n)), -np.eye(n)):
            for r in (np.eye(1), np.zeros((1, 1)), -np.eye(1)):
                call(iw.dlqr, a, b, q, r)
    # Finite entries whose product with dt overflows: refused at once (the exponential's
    # scaling loop would otherwise run for minutes).
    with pytest.raises(ValueError, match="overflow"):
        iw.c2d(np.eye(3) * 1e300, np.ones((3, 1)), 1e300)


def test_scenario_functions(tmp_path):
    base = iw.scenario("fast_static_pd")
    base["sim"]["duration_s"] = 0.05
    odd_sims = [
        {"dt_control_s": 1e-300}, {"dt_control_s": 10.0}, {"dt_control_s": -1.0}, {"substeps": 0},
        {"substeps": 2**40}, {"duration_s": 0.0}, {"duration_s": 1e-12}, {"friction_coefficient": -1.0},
        {"event_tolerance_s": 0.0}, {"max_steps": 2**63}, {"integrator": "nope"},
    ]
    for extra in odd_sims:
        sc = {**base, "sim": {**base["sim"], **extra}}
        call(iw.simulate, sc)
    for ctl in ({"kind": "second_order_pd", "structure": "z", "wn_rad_s": 50.0, "zeta": 0.9},
                {"kind": "second_order_pd", "structure": "a", "wn_rad_s": 1e300, "zeta": 0.9},
                {"kind": "computed_torque", "wn_rad_s": 0.0, "zeta": 1.0},
                {"kind": "pd_gravity", "kp": [1e308] * 6, "kd": [0.0] * 6},
                {"kind": "lqr", "q_weights": "x"}):
        call(iw.simulate, {**base, "controller": ctl})
    for gait in ({"kind": "hold", "q_rad": [10.0] * 6}, {"kind": "hold", "q_rad": [0.0] * 5},
                 {"kind": "static", "timing": "table", "clearance_rad": 2.0}):
        call(iw.simulate, {**base, "gait": gait})
    for arg in ("", "/", str(tmp_path), str(tmp_path / "x.toml"), "\x00", {}, {"name": 1}, [], None):
        call(iw.simulate, arg)
        call(native.scenario, arg)
    (tmp_path / "bad.toml").write_bytes(b"\xff\xfe not toml [[[")
    call(iw.simulate, tmp_path / "bad.toml")
    call(iw.simulate, "fast_static_pd", mcap=str(tmp_path))


def test_read_mcap_of_damaged_logs(tmp_path, rng):
    path = tmp_path / "ok.mcap"
    iw.simulate({**iw.scenario("fast_static_pd"), "sim": {"duration_s": 0.2, "ground": False}}, mcap=path)
    data = bytearray(path.read_bytes())
    for i in range(20):
        d = bytearray(data)
        for k in rng.integers(8, len(d), 5):
            d[k] = int(rng.integers(0, 256))
        p = tmp_path / f"bad{i}.mcap"
        p.write_bytes(bytes(d[: int(rng.integers(8, len(d)))]))
        r = call(iw.read_mcap, p)
        assert r is None or isinstance(r, iw.SimResult)


@pytest.mark.parametrize("name", [n for n, _ in iw.scenarios()])
def test_every_builtin_scenario_runs_briefly(name):
    sc = iw.scenario(name)
    sc["sim"]["duration_s"] = min(sc["sim"]["duration_s"], 0.3)
    r = iw.simulate(sc)
    assert r.n >= 1 and r.summary["scenario"] == name
