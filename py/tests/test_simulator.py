"""iw.Simulator and iw.VectorSimulator: the plant stepped from Python.

Pinned, one step from a random state under a random torque equals Pinocchio's
forward dynamics (ABA) integrated by the same RK4 step; on the ground, the
logged torques of walk_pd stepped through a Simulator reproduce its log bit for
bit, impacts and relabelling included; the vector simulator's robots are the
single simulator's, independent of each other; bad input is a clear error.
"""

import numpy as np
import pytest

import icub_walk as iw
from conftest import random_states


def rk4(f, q, qd, h):
    """One classical RK4 step of qdd = f(q, qd), in the engine's stage order."""
    k1 = f(q, qd)
    q2, v2 = q + 0.5 * h * qd, qd + 0.5 * h * k1
    k2 = f(q2, v2)
    q3, v3 = q + 0.5 * h * v2, qd + 0.5 * h * k2
    k3 = f(q3, v3)
    q4, v4 = q + h * v3, qd + h * k3
    k4 = f(q4, v4)
    return q + (h / 6.0) * (qd + 2 * v2 + 2 * v3 + v4), qd + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)


def test_a_pinned_step_is_pinocchios_dynamics_under_rk4(model, rng):
    pin = pytest.importorskip("pinocchio")
    from pin_model import build_pinocchio

    pm, _ = build_pinocchio(model)
    pd = pm.createData()
    h = 1e-3
    worst = 0.0
    for q, qd, _ in random_states(model, rng, 200):
        tau = rng.uniform(-30.0, 30.0, 6)  # within every joint's limit: no clipping
        sim = iw.Simulator(model, ground=False, dt_s=h, q0=q, qd0=qd)
        info = sim.step(tau)
        assert info["outcome"] is None and not info["impact"] and not info["saturated"].any()
        q_pin, qd_pin = rk4(lambda a, b: pin.aba(pm, pd, a, b, tau).copy(), q, qd, h)
        np.testing.assert_allclose(info["q"], q_pin, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(info["qd"], qd_pin, rtol=1e-12, atol=1e-12)
        worst = max(worst, np.abs(info["qd"] - qd_pin).max())
        assert sim.t_s == pytest.approx(h) and sim.steps == 0
    print(f"largest rate difference against Pinocchio + RK4 over 200 steps: {worst:.2e} rad/s")


def test_walk_pds_logged_torques_replay_its_log_bit_for_bit():
    r = iw.simulate("walk_pd")
    sim = iw.Simulator(q0=r.q[0], qd0=r.qd[0])
    impacts = iter(r.impacts)
    next_impact = next(impacts, None)
    for k in range(r.n):
        np.testing.assert_array_equal(sim.q, r.q[k], err_msg=f"q at sample {k}")
        np.testing.assert_array_equal(sim.qd, r.qd[k], err_msg=f"qd at sample {k}")
        assert sim.steps == r.step[k] and sim.stance_ankle_x_m == r.stance_ankle_x[k]
        # The torque the closed loop held after a touchdown in this period, as logged.
        lands = next_impact is not None and next_impact["t"] < r.t[k] + 1e-3 and r.step[k] == next_impact["step"]
        after = next_impact["tau_after"] if lands else None
        info = sim.step(r.tau[k], tau_after_impact=after)
        np.testing.assert_array_equal(sim.ground_reaction, r.ground_reaction[k], err_msg=f"grf at sample {k}")
        assert info["outcome"] is None, info
        assert info["impact"] == lands, f"sample {k}"
        if lands:
            next_impact = next(impacts, None)
    assert next_impact is None and sim.steps == 12


def test_stepping_a_finished_run_raises_until_reset():
    sim = iw.Simulator()
    for _ in range(3000):
        info = sim.step(np.zeros(6))  # limp: the robot falls
        if info["outcome"] is not None:
            break
    assert info["outcome"] in ("fell", "foot_tipped", "foot_lifted", "slipped"), info
    assert sim.outcome == info["outcome"] and sim.outcome_text
    with pytest.raises(RuntimeError, match="reset"):
        sim.step(np.zeros(6))
    state = sim.reset()
    assert state["t_s"] == 0.0 and state["outcome"] is None and sim.steps == 0
    sim.step(np.zeros(6))
    assert sim.t_s == pytest.approx(1e-3)


def test_bad_input_names_the_argument():
    sim = iw.Simulator(ground=False)
    with pytest.raises(ValueError, match="tau"):
        sim.step(np.array([0.0, np.nan, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match="tau"):
        sim.step(np.zeros(5))
    with pytest.raises(ValueError, match="dt_s"):
        iw.Simulator(dt_s=0.0)
    with pytest.raises(ValueError, match="substeps"):
        iw.Simulator(substeps=0)
    with pytest.raises(ValueError, match="integrator"):
        iw.Simulator(integrator="rk45")
    with pytest.raises(ValueError, match="q0"):
        iw.Simulator(q0=[0.0] * 5)
    with pytest.raises(ValueError, match="model"):
        iw.Simulator(model="icub")
    with pytest.raises(ValueError, match="tau_after_impact"):
        sim.step(np.zeros(6), tau_after_impact=np.full(6, np.inf))


def test_properties_on_the_ground():
    m = iw.Model()
    sim = iw.Simulator(m)
    q = sim.q
    info = sim.step(m.gravity(q))
    assert info["outcome"] is None
    fx, fz = sim.ground_reaction
    assert fz > 0.9 * 9.81 * m.params["foot"]["mass_kg"]  # the whole robot stands on the stance foot
    assert sim.cop_m is not None and sim.ground and sim.dt_s == 1e-3
    assert sim.torque_limit_nm.shape == (6,) and np.isinf(sim.torque_limit_nm[3])
    assert "Simulator" in repr(sim)


def test_the_vector_simulator_steps_independent_robots_like_single_ones(rng):
    n = 8
    q0 = np.array([iw.Simulator(ground=False).q + rng.normal(0, 0.05, 6) for _ in range(n)])
    vs = iw.VectorSimulator(n, ground=False, q0=q0)
    singles = [iw.Simulator(ground=False, q0=q) for q in q0]
    for _ in range(50):
        tau = rng.uniform(-20.0, 20.0, (n, 6))
        out = vs.step(tau)
        for i, s in enumerate(singles):
            info = s.step(tau[i])
            np.testing.assert_array_equal(out["q"][i], info["q"])
            np.testing.assert_array_equal(out["qd"][i], info["qd"])
    assert out["q"].shape == (n, 6) and out["done"].shape == (n,) and len(out["outcome"]) == n


def test_one_robot_falling_leaves_the_others_alone():
    m = iw.Model()
    vs = iw.VectorSimulator(3, m)
    q = vs.q[0]
    hold = m.gravity(q)
    fallen = None
    for _ in range(2000):
        tau = np.array([hold, np.zeros(6), hold])  # robot 1 is limp
        out = vs.step(tau)
        if out["done"][1]:
            fallen = out["outcome"][1]
            break
    assert fallen is not None, "the limp robot falls"
    assert not out["done"][0] and not out["done"][2]
    with pytest.raises(RuntimeError, match="robot 1"):
        vs.step(np.array([hold, np.zeros(6), hold]))
    auto = iw.VectorSimulator(2, m, auto_reset=True)
    calls = 0
    for _ in range(2000):
        out = auto.step(np.array([hold, np.zeros(6)]))
        calls += 1
        if out["done"][1]:
            break
    out = auto.step(np.array([hold, np.zeros(6)]))
    assert out["t_s"][1] == pytest.approx(1e-3), "reset, then stepped once"
    assert out["t_s"][0] == pytest.approx(1e-3 * (calls + 1)), "the held robot went on"


def test_vector_simulator_bad_input():
    with pytest.raises(ValueError, match="n"):
        iw.VectorSimulator(0)
    vs = iw.VectorSimulator(2, ground=False)
    with pytest.raises(ValueError, match="tau"):
        vs.step(np.zeros((3, 6)))
    tau = np.zeros((2, 6))
    tau[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"tau\[1, 2\]"):
        vs.step(tau)


def walk_pd_torques():
    """walk_pd's log as a replay: the initial state and, per sample, the torque held
    and the torque held after a touchdown in that period (the same if none)."""
    r = iw.simulate("walk_pd")
    after = np.array(r.tau, dtype=np.float64)
    impacts = iter(r.impacts)
    e = next(impacts, None)
    for k in range(r.n):
        if e is not None and e["t"] < r.t[k] + 1e-3 and r.step[k] == e["step"]:
            after[k] = e["tau_after"]
            e = next(impacts, None)
    return r, np.asarray(r.tau, dtype=np.float64), after


def test_resetting_some_robots_leaves_the_others_bit_for_bit():
    """Three robots replay walk_pd's logged torques (tau_after_impact included) on the
    ground; robot 1 is reset alone after the first touchdown (an index), robots 0
    and 2 later (a mask, with q0/qd0 given). Every period each robot equals a single
    Simulator stepped the same way (a fresh one for a reset robot): state, impact,
    outcome, time, steps, stance ankle and time since touchdown, bit for bit. At
    each reset the other robots' state and properties do not change at all."""
    r, tau, after = walk_pd_torques()
    q0, qd0 = np.asarray(r.q[0]), np.asarray(r.qd[0])
    n = 3
    vs = iw.VectorSimulator(n, q0=q0, qd0=qd0)
    singles = [iw.Simulator(q0=q0, qd0=qd0) for _ in range(n)]
    clock = np.zeros(n, dtype=int)  # the logged sample each robot replays next
    touchdowns = 0

    def props():
        return [vs.q, vs.qd, vs.t_s, vs.steps, vs.stance_ankle_x_m, vs.t_step_s, np.array(vs.outcome)]

    for t in range(2200):
        if t in (900, 1300):
            picked = [1] if t == 900 else np.array([True, False, True])
            idx = [1] if t == 900 else [0, 2]
            others = np.setdiff1d(np.arange(n), idx)
            before = props()
            if t == 900:
                out = vs.reset(robots=picked)
            else:
                out = vs.reset(np.tile(q0, (2, 1)), qd0, robots=picked)
            for b, a in zip(before, props()):
                np.testing.assert_array_equal(a[others], b[others])
            np.testing.assert_array_equal(out["q"], vs.q)
            assert (out["t_s"][idx] == 0.0).all() and not out["impact"].any() and not out["done"].any()
            for i in idx:
                singles[i] = iw.Simulator(q0=q0, qd0=qd0)
                clock[i] = 0
        k = clock
        out = vs.step(tau[k], tau_after_impact=after[k])
        for i, s in enumerate(singles):
            info = s.step(tau[k[i]], tau_after_impact=after[k[i]])
            np.testing.assert_array_equal(out["q"][i], info["q"], err_msg=f"robot {i}, period {t}")
            np.testing.assert_array_equal(out["qd"][i], info["qd"], err_msg=f"robot {i}, period {t}")
            assert out["impact"][i] == info["impact"] and out["outcome"][i] == info["outcome"] is None
            assert out["t_s"][i] == s.t_s and out["steps"][i] == s.steps
            assert vs.stance_ankle_x_m[i] == s.stance_ankle_x_m and vs.t_step_s[i] == s.t_step_s
            touchdowns += info["impact"]
        clock += 1
    # Every robot landed 0.8 s after its start and 0.8 s after its reset.
    assert touchdowns == 6 and (vs.stance_ankle_x_m > 0.07).all() and (vs.steps == 1).all()
    np.testing.assert_array_equal(vs.stance_ankle_x_m[1], r.stance_ankle_x[clock[1]])
    # The time since the touchdown: the rest of the touchdown's period, then 1 ms a period.
    td = r.impacts[0]["t"]
    assert vs.t_step_s[1] == pytest.approx(clock[1] * 1e-3 - td, abs=1e-12)


def test_vector_reset_keeps_the_old_signature_and_the_new_initial_state():
    vs = iw.VectorSimulator(3, ground=False, auto_reset=True)
    vs.step(np.ones((3, 6)))
    q = np.arange(18.0).reshape(3, 6) * 0.01
    out = vs.reset(q)  # (n, 6), every robot
    np.testing.assert_array_equal(out["q"], q)
    np.testing.assert_array_equal(vs.t_s, 0.0)
    vs.step(np.ones((3, 6)))
    out = vs.reset()  # the initial state set by the last reset
    np.testing.assert_array_equal(out["q"], q)
    out = vs.reset(np.full(6, 0.1), robots=[2])
    np.testing.assert_array_equal(out["q"][:2], q[:2])
    np.testing.assert_array_equal(out["q"][2], np.full(6, 0.1))
    out = vs.reset(robots=[])  # nothing selected: nothing changes
    np.testing.assert_array_equal(out["q"][2], np.full(6, 0.1))


def test_vector_reset_and_step_bad_input_names_the_argument_and_changes_nothing():
    vs = iw.VectorSimulator(4, ground=False)
    vs.step(np.ones((4, 6)))
    before = vs.q, vs.t_s
    bad = [
        ({"robots": [4]}, r"robots\[0\] = 4 is out of range: expected 0 to 3 \(4 robots\)"),
        ({"robots": [0, -1]}, r"robots\[1\] = -1 is out of range"),
        ({"robots": [1, 1]}, r"robots\[1\] = 1 selects robot 1 a second time"),
        ({"robots": np.array([True, False])}, r"robots: a boolean mask must have shape \(4,\), got \(2,\)"),
        ({"robots": [0.5]}, "robots: expected an index array or a boolean mask of shape \\(4,\\), got dtype float64"),
        ({"robots": 1}, r"robots: .* got shape \(\)"),
        ({"robots": "x"}, "robots: .* got a string"),
        ({"robots": [2**70]}, "robots: .* got dtype object"),
        ({"q0": np.zeros((3, 6)), "robots": [0, 1]}, r"q0: expected shape \(2, 6\), got \(3, 6\)"),
        ({"q0": np.zeros(5), "robots": [0]}, r"q0: expected shape \(6,\), got \(5,\)"),
        ({"q0": np.zeros((4, 6)), "qd0": np.full((4, 6), np.nan)}, r"qd0\[0, 0\] is not finite \(nan\)"),
        ({"q0": [[0.0] * 6, [np.inf] + [0.0] * 5], "robots": [3, 1]}, r"q0\[1, 0\] is not finite \(inf\)"),
        ({"q0": [[0.0, 1.0], [2.0]]}, "q0: cannot convert"),
    ]
    for kwargs, match in bad:
        with pytest.raises(ValueError, match=match):
            vs.reset(**kwargs)
        np.testing.assert_array_equal(vs.q, before[0])
        np.testing.assert_array_equal(vs.t_s, before[1])
    with pytest.raises(ValueError, match=r"tau_after_impact: expected shape \(4, 6\), got \(6,\)"):
        vs.step(np.zeros((4, 6)), tau_after_impact=np.zeros(6))
    after = np.zeros((4, 6))
    after[2, 5] = np.nan
    with pytest.raises(ValueError, match=r"tau_after_impact\[2, 5\] is not finite \(nan\)"):
        vs.step(np.zeros((4, 6)), tau_after_impact=after)
    np.testing.assert_array_equal(vs.t_s, before[1])
