"""Your own controller and reference in a scenario run: iw.simulate(..., controller=, reference=).

A Python controller that re-implements the built-in computed-torque PD
reproduces walk_pd bit for bit; walk_pd's own logged reference, given back as
per-step tables, walks the same twelve steps; a pinned run's logged reference
on the run's clock, and one human stride as a periodic table under the
report's repetitive controller, reproduce their built-in runs. A controller
that raises or returns a malformed torque ends the run with a ControllerError
that carries the result so far, and the MCAP log keeps every period before it.
"""

import numpy as np
import pytest

import icub_walk as iw

WN, ZETA = 30.0, 1.0  # walk_pd's [controller]


class ComputedTorque:
    """walk_pd's controller in numpy: tau = M (qdd_r + Kd e' + Kp e) + B qd + F + g."""

    def __init__(self, model):
        self.model = model
        self.impacts = []
        self.applied_torques = []

    def update(self, t_s, q, qd, q_ref, qd_ref, qdd_ref):
        # The same sums in the same order as the engine's JointPd, so the floats agree.
        pd = WN * WN * (q_ref - q) + 2.0 * ZETA * WN * (qd_ref - qd)
        return self.model.inverse_dynamics(q, qd, qdd_ref + pd)

    def on_impact(self, q_before, qd_before, q_after, qd_after):
        self.impacts.append((q_before, q_after, qd_after))

    def applied(self, tau):
        self.applied_torques.append(tau)


@pytest.fixture(scope="module")
def walk_pd():
    return iw.simulate("walk_pd")


def with_initial(name, r):
    """The built-in scenario starting from its logged first state (a table starts
    from its first reference row otherwise)."""
    sc = iw.scenario(name)
    sc["initial"] = {"q0": r.q[0].tolist(), "qd0": r.qd[0].tolist()}
    return sc


def test_a_python_computed_torque_reproduces_walk_pd(model, walk_pd):
    c = ComputedTorque(model)
    r = iw.simulate("walk_pd", controller=c)
    assert r.summary["outcome"] == "completed" and len(r.impacts) == len(walk_pd.impacts) == 12
    for k in ("q", "qd", "tau"):
        diff = np.abs(getattr(r, k) - getattr(walk_pd, k)).max()
        assert diff <= 1e-9, f"{k}: {diff:.3e}"
    # on_impact saw every touchdown, relabelled; applied() the torques the plant got.
    assert len(c.impacts) == 12
    for (q_before, q_after, qd_after), e in zip(c.impacts, r.impacts):
        np.testing.assert_array_equal(q_before, e["q_minus"])
        np.testing.assert_array_equal(q_after, e["q_plus"])
        np.testing.assert_array_equal(qd_after, e["qd_plus"])
    # One applied() per period, with the torque the period began with.
    np.testing.assert_array_equal(np.array(c.applied_torques), r.tau)


def test_a_plain_function_with_five_arguments_is_a_controller(model):
    """A gravity-compensated PD as a function of (t, q, qd, q_ref, qd_ref), pinned,
    against the built-in pd_gravity with the same gains."""
    kp, kd = 400.0, 40.0
    sc = iw.scenario("hold_pinned")
    sc["controller"] = {"kind": "pd_gravity", "kp": [kp] * 6, "kd": [kd] * 6}
    sc["sim"]["duration_s"] = 0.5
    sc["initial"] = {"q0": [0.1, -0.2, 0.1, 0.0, 0.05, -0.1], "qd0": [0.0] * 6}
    builtin = iw.simulate(sc)
    mine = iw.simulate(sc, controller=lambda t, q, qd, qr, qdr: kp * (qr - q) + kd * (qdr - qd) + model.gravity(q))
    assert np.abs(builtin.q).max() > 0.05  # it moved
    np.testing.assert_allclose(mine.q, builtin.q, rtol=0, atol=1e-12)


def logged_reference_per_step(r0, differenced=False):
    """One table per step on the step clock from a run's logged reference: the
    samples' q_ref, qd_ref, qdd_ref, and at each touchdown the reference the
    controller was given there (the impact's q_ref_after, ...). Differenced: the
    acceleration from qd_ref (second order) instead, as from a log without it."""
    steps = np.asarray(r0.step)
    tables = []
    for k in range(steps.max() + 1):
        m = steps == k
        t, q, qd = r0.t_step[m], r0.q_ref[m], r0.qd_ref[m]
        if differenced:
            tables.append({"t_s": t, "q": q, "qd": qd, "qdd": np.gradient(qd, t, axis=0, edge_order=2)})
            continue
        qdd = r0.qdd_ref[m]
        if k > 0:
            e = r0.impacts[k - 1]
            t, q = np.r_[0.0, t], np.vstack([e["q_ref_after"], q])
            qd, qdd = np.vstack([e["qd_ref_after"], qd]), np.vstack([e["qdd_ref_after"], qdd])
        tables.append({"t_s": t, "q": q, "qd": qd, "qdd": qdd})
    return tables


def test_walk_pds_logged_reference_as_per_step_tables_walks_the_same_steps(walk_pd):
    """The result (and the log) holds the reference's angles, rates and
    accelerations at every period and at every touchdown: as quintic Hermite
    tables they give the controller the same reference, and the walk repeats."""
    r0 = walk_pd
    r = iw.simulate(with_initial("walk_pd", r0), reference=logged_reference_per_step(r0))
    assert r.summary["outcome"] == "completed" and len(r.impacts) == 12 and r.n == r0.n
    dq = np.abs(r.q - r0.q).max()
    dt = max(abs(a["t"] - b["t"]) for a, b in zip(r.impacts, r0.impacts))
    print(f"walk_pd from its logged reference: largest angle difference {dq:.2e} rad, touchdowns within {dt:.2e} s")
    assert dq < 1e-11 and dt < 1e-11
    np.testing.assert_allclose(r.tau, r0.tau, rtol=0, atol=1e-9)
    # Without the logged acceleration (differenced from the rates) it is close, not equal.
    r = iw.simulate(with_initial("walk_pd", r0), reference=logged_reference_per_step(r0, differenced=True))
    assert len(r.impacts) == 12
    assert 1e-9 < np.abs(r.q - r0.q).max() < 2e-5
    # And without any acceleration (cubic Hermite, acceleration O(h) off) it still walks them.
    rough = [{k: v for k, v in t.items() if k != "qdd"} for t in logged_reference_per_step(r0)]
    r = iw.simulate(with_initial("walk_pd", r0), reference=rough)
    assert len(r.impacts) == 12 and np.abs(r.q - r0.q).max() < 2e-4


def test_the_logged_reference_read_back_from_mcap_replays_the_walk(walk_pd, tmp_path):
    log = tmp_path / "walk_pd.mcap"
    r0 = iw.simulate("walk_pd", mcap=log)
    back = iw.read_mcap(log)
    np.testing.assert_array_equal(back.qdd_ref, r0.qdd_ref)
    np.testing.assert_array_equal(back.impacts[3]["qdd_ref_after"], r0.impacts[3]["qdd_ref_after"])
    r = iw.simulate(with_initial("walk_pd", r0), reference=logged_reference_per_step(back))
    assert np.abs(r.q - r0.q).max() < 1e-11


def test_a_pinned_runs_logged_reference_on_the_run_clock_reproduces_it():
    r0 = iw.simulate("human_pd")
    table = {"t_s": r0.t, "q": r0.q_ref, "qd": r0.qd_ref, "qdd": r0.qdd_ref}
    r = iw.simulate(with_initial("human_pd", r0), reference=table)
    np.testing.assert_allclose(r.q_ref, r0.q_ref, rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.q, r0.q, rtol=0, atol=1e-12)


def test_one_stride_as_a_periodic_table_is_learned_by_the_repetitive_controller():
    """The report's repetitive PD (section 8.3) on a periodic Python reference:
    the stride's period reaches the design, and the learning matches the built-in run."""
    r0 = iw.simulate("human_pd_rc")
    period = r0.tracking["period_s"]
    k = int(round(period / 1e-3))
    t = r0.t[: k + 1].copy()
    q = r0.q_ref[: k + 1].copy()
    assert abs(t[-1] - period) < 1e-12 and np.abs(q[-1] - q[0]).max() < 1e-12
    q[-1] = q[0]
    r = iw.simulate(with_initial("human_pd_rc", r0), reference={"t_s": t, "q": q, "periodic": True})
    np.testing.assert_allclose(r.q_ref, r0.q_ref, rtol=0, atol=1e-10)
    last, last0 = r.tracking["rms_error_rad"], r0.tracking["rms_error_rad"]
    assert r.tracking["period_s"] == pytest.approx(period)
    np.testing.assert_allclose(last[-1], last0[-1], rtol=1e-3)
    assert (last[-1] < 0.5 * last[0]).all(), "it learned across strides"


# --- errors -------------------------------------------------------------------------


class RaisesAt:
    def __init__(self, t_fail, value=None):
        self.t_fail, self.value = t_fail, value

    def update(self, t, q, qd, qr, qdr):
        if t >= self.t_fail:
            if self.value is None:
                raise ZeroDivisionError("my controller broke")
            return self.value
        return np.zeros(6)


def test_a_controller_that_raises_ends_the_run_and_keeps_the_log(tmp_path):
    log = tmp_path / "broken.mcap"
    sc = iw.scenario("hold_pinned")
    with pytest.raises(iw.ControllerError, match=r"controller.update at t = 0.2500 s raised ZeroDivisionError") as ei:
        iw.simulate(sc, controller=RaisesAt(0.25), mcap=log)
    err = ei.value
    assert isinstance(err.__cause__, ZeroDivisionError) and "my controller broke" in str(err.__cause__)
    assert err.result.summary["outcome"] == "controller_failed" and err.result.n == 250
    back = iw.read_mcap(log)
    assert back.n == 250 and back.summary["outcome"] == "controller_failed"
    np.testing.assert_array_equal(back.q, err.result.q)


@pytest.mark.parametrize(
    "value, message",
    [
        (np.zeros(5), r"controller.update's return value: expected shape \(6,\), got \(5,\)"),
        (np.array([0, 0, np.nan, 0, 0, 0.0]), r"controller.update's return value\[2\] is not finite \(nan\)"),
        ("torques", r"controller.update's return value: expected an array of shape \(6,\), got a string"),
        (None, r"ZeroDivisionError"),
    ],
)
def test_a_malformed_torque_is_named(value, message):
    c = RaisesAt(0.0, value) if value is not None else RaisesAt(0.0)
    with pytest.raises(iw.ControllerError, match=message) as ei:
        iw.simulate("walk_pd", controller=c)
    assert ei.value.result.n == 0


def test_bad_controllers_and_references_are_refused_before_the_run():
    with pytest.raises(TypeError, match=r"controller: expected an object with an update"):
        iw.simulate("walk_pd", controller=42)
    ok = {"t_s": [0.0, 1.0, 2.0], "q": np.zeros((3, 6))}
    cases = [
        ({"q": np.zeros((3, 6))}, r'reference: missing "t_s"'),
        (dict(ok, qdot=np.zeros((3, 6))), r'reference: unknown key "qdot"'),
        (dict(ok, t_s=[0.0, 1.0, 1.0]), r"`t_s` row 2: 1 s does not come after the row before it \(1 s\)"),
        (dict(ok, q=np.zeros((2, 6))), r"reference\['q'\]: expected shape \(3, 6\), got \(2, 6\)"),
        (dict(ok, q=np.where(np.eye(3, 6) > 0, np.nan, 0.0)), r"reference\['q'\]\[0, 0\] is not finite"),
        (dict(ok, qdd=np.zeros((3, 6))), r"`qdd` needs `qd`"),
        (dict(ok, q=np.arange(18.0).reshape(3, 6), periodic=True), r"periodic, but the last row of `q`"),
        (dict(ok, time="wall"), r"reference\['time'\]: expected \"run\" or \"step\""),
        ([ok, dict(ok, t_s=[0.0, 0.5, 0.2])], r"reference table 1: `t_s` row 2"),
        ([ok, dict(ok, time="run")], r"reference\[1\]\['time'\]: per-step tables are on the step's clock"),
        ([], r"reference: no tables"),
        ("walk", r"reference: expected a dict"),
    ]
    for ref, message in cases:
        with pytest.raises((ValueError, TypeError), match=message):
            iw.simulate("hold_pinned", reference=ref)


def test_a_reference_past_its_table_fails_the_run_naming_the_time():
    sc = iw.scenario("hold_pinned")
    sc["sim"]["duration_s"] = 1.0
    r = iw.simulate(sc, reference={"t_s": [0.0, 0.25, 0.5], "q": np.zeros((3, 6))})
    assert r.summary["outcome"] == "reference_failed"
    assert "0.751" in r.summary["outcome_text"] and "outside" in r.summary["outcome_text"]
    # The end interval continues up to its own length past the last row.
    assert r.t[-1] == pytest.approx(0.75)


def test_a_reference_cannot_drive_a_two_plane_run():
    with pytest.raises(iw.ScenarioError, match=r"a reference given by the caller needs a scenario without a \[lateral\]"):
        iw.simulate("static_walk_both_planes", reference={"t_s": [0.0, 1.0], "q": np.zeros((2, 6))})
