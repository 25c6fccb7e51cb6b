"""The Gymnasium environments (icub_walk.envs, docs/envs.md).

check_env passes on both action modes without a warning (pytest turns warnings
into errors); gymnasium.make and make_vec build them. The zero torque falls at
once (the rear foot, unsupported in the single-support model, sinks in 2 ms);
the residual mode with zero residual (the built-in computed-torque walker)
walks the whole 5 s episode. The vector env's robots are independent: one
driven to fall and reset again and again beside one that walks, the walker's
observations and rewards equal the same robot's alone in IcubWalkEnv bit for
bit, each robot's time, steps, stance ankle and time since touchdown are its
simulator's (reset alone), and the autoreset follows gymnasium's next-step mode. Seeds reproduce;
bad actions raise ValueError naming the action.
"""

import subprocess
import sys

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

import icub_walk as iw  # noqa: E402
import icub_walk.envs as E  # noqa: E402
from gymnasium.utils.env_checker import check_env  # noqa: E402


def run(env, policy, max_steps=100_000):
    """One episode from the current state: (steps, return, last info, terminated, truncated)."""
    ret, k = 0.0, 0
    obs = None
    while k < max_steps:
        obs, r, term, trunc, info = env.step(policy(obs))
        ret += r
        k += 1
        if term or trunc:
            return k, ret, info, term, trunc
    raise AssertionError("the episode did not end")


ZERO = lambda obs: np.zeros(6)  # noqa: E731


@pytest.mark.parametrize("action", ["torque", "residual"])
def test_check_env_passes_without_warnings(action):
    check_env(gym.make(E.ENV_ID, action=action).unwrapped)


def test_spaces_and_observation():
    env = E.IcubWalkEnv()
    assert env.action_space.shape == (6,) and env.action_space.dtype == np.float64
    np.testing.assert_array_equal(env.action_space.high, np.ones(6))
    np.testing.assert_array_equal(E.TORQUE_BOUND_NM, [37.0, 37.0, 55.5, 55.5, 55.5, 37.0])
    assert np.array_equal(E.TORQUE_BOUND_NM[[0, 1, 2, 4, 5]], iw.Simulator().torque_limit_nm[[0, 1, 2, 4, 5]])
    nm = E.IcubWalkEnv(normalized=False)
    np.testing.assert_array_equal(nm.action_space.high, E.TORQUE_BOUND_NM)
    assert env.observation_space.shape == (18,) == (len(E.OBS_NAMES),)
    obs, info = env.reset(seed=3)
    q0, qd0 = E.nominal_state()
    m = iw.Model()
    assert obs in env.observation_space
    np.testing.assert_array_equal(obs[12:14], [0.0, 0.0])  # t_step, parity
    np.testing.assert_array_equal(obs[14:16], m.com(obs[:6]))
    np.testing.assert_array_equal(obs[16:18], m.swing_ankle(obs[:6]))
    assert np.abs(obs[:6] - q0).max() > 0 and np.abs(obs[:4] - q0[:4]).max() <= 0.005
    # The noise keeps the rear foot where it was, on the ground one step behind.
    np.testing.assert_allclose(obs[16:18], m.swing_ankle(q0), atol=1e-12)
    np.testing.assert_array_equal(obs[6:12], qd0)
    assert info["t_s"] == 0.0 and info["steps"] == 0 and info["outcome"] is None
    # Without noise: walk_pd's first state, the simulator's default pose.
    obs, _ = E.IcubWalkEnv(reset_noise_scale=0.0).reset(seed=3)
    np.testing.assert_array_equal(obs[:6], iw.Simulator().q)
    np.testing.assert_array_equal(obs[:6], iw.simulate("walk_pd").q[0])


def test_zero_torque_falls_at_once():
    env = E.IcubWalkEnv(reset_noise_scale=0.0)
    env.reset(seed=0)
    n, ret, info, term, trunc = run(env, ZERO)
    assert term and not trunc
    assert info["outcome"] == "fell" and info["outcome"] in E.FAILURE_OUTCOMES
    assert "swing ankle" in env.outcome_text and "below the ground" in env.outcome_text
    # The rear foot has no ground force in single support: it sinks past 1 um within 2 ms.
    assert n == 2 and info["t_s"] == pytest.approx(0.002)
    assert ret == pytest.approx(-10.0, abs=0.01)  # the fall penalty, nothing walked
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(6))


def test_residual_zero_walks_the_whole_episode():
    env = E.IcubWalkEnv("residual")
    env.reset(seed=1)
    n, ret, info, term, trunc = run(env, ZERO)
    assert trunc and not term and info["outcome"] is None
    assert n == 5000 and info["t_s"] == pytest.approx(5.0)
    # walk_pd's steps: 8 cm every 0.8 s.
    assert info["steps"] == 6 and 0.44 < info["distance_m"] < 0.50
    assert info["stance_ankle_x_m"] == pytest.approx(0.48, abs=0.002)
    # The simulator's stance ankle and time since the touchdown, not estimates.
    sim = env.unwrapped._sim
    assert info["stance_ankle_x_m"] == sim.stance_ankle_x_m and info["steps"] == sim.steps
    assert ret > 30.0
    print(f"residual, zero residual: {n} periods, {info['steps']} steps, {info['distance_m']:.3f} m, return {ret:.2f}")


def test_residual_zero_without_noise_is_walk_pd():
    """From walk_pd's first state the built-in controller is walk_pd's: all 12
    touchdowns of its 10 s fall in the same control periods as walk_pd's (here
    the torque is held through the touchdown period, walk_pd samples again), and
    the observation's time since the touchdown dates each within 1 us of walk_pd's."""
    env = E.IcubWalkEnv("residual", reset_noise_scale=0.0, max_episode_steps=10_000)
    env.reset(seed=0)
    period_ends, instants = [], []
    for _ in range(10_000):
        obs, _, term, trunc, info = env.step(np.zeros(6))
        assert obs[12] == env.unwrapped._sim.t_step_s
        if len(period_ends) < info["steps"]:
            period_ends.append(info["t_s"])  # the end of the touchdown's period
            instants.append(info["t_s"] - obs[12])
            assert 0.0 < obs[12] <= 1e-3  # the rest of that period after the touchdown
        assert not term
    walk = iw.simulate("walk_pd")
    logged = np.array([e["t"] for e in walk.impacts])
    late = np.array(period_ends) - logged
    assert len(late) == 12 and (late > 0).all() and (late < 1e-3).all()
    assert np.abs(np.array(instants) - logged).max() < 1e-6
    assert info["stance_ankle_x_m"] == pytest.approx(walk.stance_ankle_x[-1], abs=1e-5)


def test_make_and_time_limit():
    env = gym.make(E.ENV_ID, action="residual")
    assert env.spec.max_episode_steps == 5000 and env.unwrapped.max_episode_steps is None
    env = gym.make(E.ENV_ID, action="residual", max_episode_steps=300)
    env.reset(seed=0)
    n, _, info, term, trunc = run(env, ZERO)
    assert (n, trunc, term) == (300, True, False)


def test_make_vec():
    v = gym.make_vec(E.ENV_ID, num_envs=3, action="residual")
    assert isinstance(v, E.IcubWalkVectorEnv) and v.max_episode_steps == 5000
    modes = getattr(gym.vector, "AutoresetMode", None)  # gymnasium >= 1.1
    assert v.metadata["autoreset_mode"] == (modes.NEXT_STEP if modes else "NextStep")
    assert v.observation_space.shape == (3, 18) and v.action_space.shape == (3, 6)
    v = gym.make_vec(E.ENV_ID, num_envs=2, max_episode_steps=7)
    assert v.max_episode_steps == 7
    s = gym.make_vec(E.ENV_ID, num_envs=2, vectorization_mode="sync")
    obs, _ = s.reset(seed=0)
    assert obs.shape == (2, 18)


def test_vector_robots_are_independent_and_autoreset():
    """Residual mode, one vector of three robots: robot 0 is pushed over by a
    residual ankle torque, again after every reset; robot 1 walks on zero
    residual through two truncations; robot 2 falls under a -1 residual on every
    joint. Each equals an IcubWalkEnv seeded s + i, stepped alone with the same
    actions and reset when its episode ends, bit for bit (robot 1 through the
    others' resets); a reset comes one step after the end (next-step mode)."""
    seed, T, limit = 40, 2200, 1000
    venv = E.IcubWalkVectorEnv(3, "residual", max_episode_steps=limit)
    actions = np.zeros((3, 6))
    actions[0, 0] = 0.5
    actions[2] = -1.0
    obs, info = venv.reset(seed=seed)
    singles = []
    for i in range(3):
        env = E.IcubWalkEnv("residual", max_episode_steps=limit)
        o, _ = env.reset(seed=seed + i)
        np.testing.assert_array_equal(obs[i], o)
        singles.append([env, False])
    ends = [0, 0, 0]
    most_steps = 0
    prev_ended = np.zeros(3, dtype=bool)
    for t in range(T):
        obs, rew, term, trunc, info = venv.step(actions)
        assert obs.shape == (3, 18) and rew.shape == term.shape == trunc.shape == (3,)
        # Time, steps, stance ankle and time since touchdown are each robot's simulator's:
        # a reset of one robot leaves the others' simulators alone. (A run that fails
        # at a period's start does not count that period; the episode does.)
        sim = venv._sim
        np.testing.assert_array_equal(info["t_s"][~term], sim.t_s[~term])
        np.testing.assert_array_equal(info["steps"], sim.steps)
        np.testing.assert_array_equal(info["stance_ankle_x_m"], sim.stance_ankle_x_m)
        np.testing.assert_array_equal(obs[:, 12], sim.t_step_s)
        assert set(info) >= {"outcome", "_outcome", "t_s", "steps", "distance_m"}
        for i, (env, pending) in enumerate(singles):
            if pending:
                # Next-step autoreset: the reset obs, reward 0, not done, the reset's info.
                o, inf = env.reset()
                r, te, tr = 0.0, False, False
                assert prev_ended[i] and info["t_s"][i] == 0.0 and info["outcome"][i] is None
            else:
                o, r, te, tr, inf = env.step(actions[i])
            np.testing.assert_array_equal(obs[i], o, err_msg=f"robot {i} at step {t}")
            assert rew[i] == r and term[i] == te and trunc[i] == tr, (i, t)
            assert info["outcome"][i] == inf["outcome"] and info["steps"][i] == inf["steps"]
            singles[i][1] = te or tr
            ends[i] += te or tr
        prev_ended = term | trunc
        most_steps = max(most_steps, info["steps"][1])
    # Robot 1 walked (a touchdown in each episode) through two truncations; 0 and 2 fell often.
    assert ends[1] == 2 and most_steps == 1 and ends[0] > 5 and ends[2] > 5


def test_vector_terminal_outcomes_are_failures():
    venv = E.IcubWalkVectorEnv(2, reset_noise_scale=0.0)
    venv.reset(seed=0)
    obs, rew, term, trunc, info = venv.step(np.zeros((2, 6)))
    obs, rew, term, trunc, info = venv.step(np.zeros((2, 6)))
    assert term.all() and not trunc.any() and list(info["outcome"]) == ["fell", "fell"]
    np.testing.assert_allclose(info["t_s"], 0.002)
    obs, rew, term, trunc, info = venv.step(np.zeros((2, 6)))
    np.testing.assert_array_equal(rew, 0.0)
    assert not term.any() and list(info["outcome"]) == [None, None]
    np.testing.assert_array_equal(obs[:, :6], np.tile(E.nominal_state()[0], (2, 1)))


def test_seeds_reproduce():
    a, b = E.IcubWalkEnv(), E.IcubWalkEnv()
    o1, _ = a.reset(seed=123)
    o2, _ = b.reset(seed=123)
    np.testing.assert_array_equal(o1, o2)
    o3, _ = b.reset(seed=124)
    assert not np.array_equal(o1, o3)
    # Later resets continue the seeded generator, the same in both.
    a.reset(seed=7)
    b.reset(seed=7)
    np.testing.assert_array_equal(a.reset()[0], b.reset()[0])
    # The same steps from the same seed.
    for env in (a, b):
        env.reset(seed=5)
    act = np.full(6, 0.01)
    for _ in range(2):  # the second falls
        np.testing.assert_array_equal(a.step(act)[0], b.step(act)[0])
    v1, v2 = E.IcubWalkVectorEnv(4), E.IcubWalkVectorEnv(4)
    np.testing.assert_array_equal(v1.reset(seed=9)[0], v2.reset(seed=9)[0])
    np.testing.assert_array_equal(v1.reset(seed=[9, 10, 11, 12])[0], v2.reset(seed=9)[0])
    assert not np.array_equal(v1.reset(seed=9)[0][0], v1.reset(seed=9)[0][1])


def test_normalized_and_newton_metre_actions_agree():
    a, b = E.IcubWalkEnv("residual"), E.IcubWalkEnv("residual", normalized=False)
    a.reset(seed=2)
    b.reset(seed=2)
    act = np.array([0.01, -0.02, 0.03, 0.0, 0.01, -0.01])
    for _ in range(50):
        oa, ra, *_ = a.step(act)
        ob, rb, *_ = b.step(act * E.TORQUE_BOUND_NM)
        np.testing.assert_array_equal(oa, ob)
        assert ra == rb


@pytest.mark.parametrize(
    "action, match",
    [
        (np.zeros(5), r"action: expected shape \(6,\), got \(5,\)"),
        (np.zeros((1, 6)), r"action: expected shape \(6,\), got \(1, 6\)"),
        (np.array([0, 0, np.nan, 0, 0, 0]), "action: expected finite torques, got nan at index 2"),
        (np.array([0, 0, 0, np.inf, 0, 0]), "action: expected finite torques, got inf at index 3"),
        (["a"] * 6, "action: expected joint torques as numbers"),
        (None, r"action: expected shape \(6,\), got \(\)"),
    ],
)
def test_bad_actions_are_named(action, match):
    env = E.IcubWalkEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=match):
        env.step(action)
    env.step(np.zeros(6))  # the env is untouched


def test_bad_vector_actions_are_named():
    v = E.IcubWalkVectorEnv(2)
    v.reset(seed=0)
    with pytest.raises(ValueError, match=r"action: expected shape \(2, 6\), got \(6,\)"):
        v.step(np.zeros(6))
    with pytest.raises(ValueError, match=r"action: expected shape \(2, 6\), got \(3, 6\)"):
        v.step(np.zeros((3, 6)))
    bad = np.zeros((2, 6))
    bad[1, 4] = np.nan
    with pytest.raises(ValueError, match=r"action: expected finite torques, got nan at index \(1, 4\)"):
        v.step(bad)
    v.step(np.zeros((2, 6)))


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="action: expected one of"):
        E.IcubWalkEnv("position")
    with pytest.raises(ValueError, match="max_episode_steps"):
        E.IcubWalkEnv(max_episode_steps=0)
    with pytest.raises(ValueError, match="reset_noise_scale"):
        E.IcubWalkEnv(reset_noise_scale=-1.0)
    with pytest.raises(ValueError, match="torque_weight"):
        E.IcubWalkEnv(torque_weight=float("nan"))
    with pytest.raises(ValueError, match="normalized"):
        E.IcubWalkEnv(normalized="yes")
    with pytest.raises(ValueError, match="num_envs"):
        E.IcubWalkVectorEnv(0)
    with pytest.raises(ValueError, match="seed: expected an int or 3 ints"):
        E.IcubWalkVectorEnv(3).reset(seed=[1, 2])
    env = E.IcubWalkEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(6))
    with pytest.raises(ValueError, match="options: unknown keys"):
        env.reset(options={"q": 0})
    with pytest.raises(ValueError, match="q0"):
        env.reset(options={"q0": np.zeros(5)})
    obs, _ = env.reset(options={"q0": np.zeros(6)})
    np.testing.assert_array_equal(obs[:6], np.zeros(6))


def test_icub_walk_does_not_need_gymnasium():
    code = (
        "import sys; import icub_walk; assert 'gymnasium' not in sys.modules\n"
        "sys.modules['gymnasium'] = None\n"
        "try:\n    import icub_walk.envs\nexcept ImportError as e:\n    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "pip install icub-walk[rl]" in out
