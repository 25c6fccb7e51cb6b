"""``IcubWalkVectorEnv``: ``n`` robots of ``IcubWalkEnv`` on one ``iw.VectorSimulator``."""

from __future__ import annotations

from typing import Any, Optional, Union

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from .._native import VectorSimulator
from ._single import action_scale, action_space, observation_space
from ._walker import DT_S, RewardWeights, Walker, check_action, check_options, initial_state

__all__ = ["IcubWalkVectorEnv", "make_vector_env"]

try:
    from gymnasium.vector import AutoresetMode

    _NEXT_STEP: Any = AutoresetMode.NEXT_STEP
except ImportError:  # gymnasium 1.0: next-step autoreset is the only mode, not yet named
    _NEXT_STEP = "NextStep"

_INFO_KEYS = ("t_s", "steps", "stance_ankle_x_m", "com_x_m", "distance_m", "tau_nm", "outcome")


class IcubWalkVectorEnv(gym.vector.VectorEnv[NDArray[np.float64], NDArray[np.float64], NDArray[Any]]):
    """``num_envs`` independent robots of ``IcubWalkEnv`` (the same action,
    observation, reward, termination and reset; docs/envs.md), stepped together
    on one ``iw.VectorSimulator`` (in parallel across the cores, the GIL released).

    ``step(actions)`` takes (num_envs, 6) (fractions of the torque bounds, or N m
    with ``normalized=False``) and returns observations
    (num_envs, 18), rewards, terminations and truncations (num_envs,) and an info
    dict of arrays (num_envs, ...), each with its ``"_key"`` mask (all True: every
    robot reports every key; ``outcome`` is an object array of None or names).

    **Autoreset: next step** (``AutoresetMode.NEXT_STEP``, gymnasium's default,
    ``metadata["autoreset_mode"]``): a robot whose episode ended (terminated or
    truncated) at one ``step`` is reset at the next: that step ignores its action
    and returns its first observation, reward 0, terminated and truncated False,
    and the reset's info. The other robots are not disturbed: each robot's
    trajectory is the one it has alone in ``IcubWalkEnv``, bit for bit.

    **Seeding**: ``reset(seed=s)`` seeds robot ``i`` with ``s + i`` (a list seeds
    each robot), so robot ``i`` draws the same reset noise as an ``IcubWalkEnv``
    reset with seed ``s + i``, at its first and at every later reset.

    A robot is reset alone (``iw.VectorSimulator.reset(..., robots=...)``), the
    others' simulators untouched. The simulator steps every robot every call: a
    robot being reset is stepped under zero torque first (``auto_reset`` lets one
    that ended run), and that period is discarded by its reset.
    """

    metadata: dict[str, Any] = {"autoreset_mode": _NEXT_STEP, "render_modes": []}

    def __init__(
        self,
        num_envs: int,
        action: str = "torque",
        *,
        normalized: bool = True,
        max_episode_steps: Optional[int] = 5000,
        reset_noise_scale: float = 0.005,
        progress_weight: float = 100.0,
        torque_weight: float = 0.005,
        fall_penalty: float = 10.0,
        render_mode: Optional[str] = None,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or not 1 <= num_envs <= 100_000:
            raise ValueError(f"num_envs: expected an int from 1 to 100000, got {num_envs!r}")
        weights = RewardWeights(progress_weight, torque_weight, fall_penalty)
        check_options(action, normalized, max_episode_steps, reset_noise_scale, weights)
        if render_mode is not None:
            raise ValueError(f"render_mode: this environment does not render, got {render_mode!r}")
        n = int(num_envs)
        self.num_envs = n
        self.render_mode = None
        self.action_mode = action
        self.max_episode_steps = max_episode_steps
        self.reset_noise_scale = float(reset_noise_scale)
        self.weights = weights
        self.dt_s = DT_S
        self.single_observation_space = observation_space()
        self.normalized = bool(normalized)
        self.single_action_space = action_space(self.normalized)
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self._sim = VectorSimulator(n, ground=True, dt_s=DT_S, integrator="rk4", auto_reset=True)
        scale = action_scale(self.normalized)
        self._walkers = [Walker(action == "residual", max_episode_steps, weights, scale) for _ in range(n)]
        self._rngs: list[np.random.Generator] = []
        self._pending = np.zeros(n, dtype=bool)  # to be reset at the next step
        self._ready = False

    def reset(
        self,
        *,
        seed: Union[int, list[int], None] = None,
        options: Optional[dict[str, Any]] = None,
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        """Resets every robot; ``seed`` an int (robot ``i`` gets ``seed + i``), a list
        of ``num_envs`` ints, or None (keep the generators; fresh ones the first time)."""
        n = self.num_envs
        if options:
            raise ValueError(f"options: this environment takes none, got {sorted(options)}")
        if seed is None:
            if not self._rngs:
                self._rngs = [seeding.np_random()[0] for _ in range(n)]
        else:
            seeds = [int(seed) + i for i in range(n)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != n:
                raise ValueError(f"seed: expected an int or {n} ints, got {len(seeds)}")
            self._rngs = [seeding.np_random(s)[0] for s in seeds]
            self._np_random, self._np_random_seed = seeding.np_random(seeds[0])
        starts = [initial_state(rng, self.reset_noise_scale) for rng in self._rngs]
        state = self._sim.reset(np.array([s[0] for s in starts]), np.array([s[1] for s in starts]))
        q, qd = np.asarray(state["q"]), np.asarray(state["qd"])
        obs = np.empty((n, 18), dtype=np.float64)
        infos = []
        for i, w in enumerate(self._walkers):
            obs[i], info = w.start(q[i].copy(), qd[i].copy())
            infos.append(info)
        self._pending[:] = False
        self._ready = True
        return obs, _batch_infos(infos)

    def step(
        self, actions: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_], dict[str, Any]]:
        n = self.num_envs
        a = check_action(actions, (n, 6))
        if not self._ready:
            raise RuntimeError("step() before reset(): call reset() first")
        pending = self._pending.copy()
        tau = np.zeros((n, 6))
        for i, w in enumerate(self._walkers):
            if not pending[i]:
                tau[i] = w.torque(a[i])
        # A pending robot is stepped too (auto_reset: from its last start if its run
        # ended) under zero torque; the period is discarded, it is reset below.
        e = self._sim.step(tau)
        q, qd = np.asarray(e["q"]), np.asarray(e["qd"])
        impact, outcome = np.asarray(e["impact"]), list(e["outcome"])
        stance_x, t_step = self._sim.stance_ankle_x_m, self._sim.t_step_s
        obs = np.empty((n, 18), dtype=np.float64)
        rewards = np.zeros(n)
        terminated = np.zeros(n, dtype=bool)
        truncated = np.zeros(n, dtype=bool)
        infos = []
        starts_q, starts_qd = [], []
        for i, w in enumerate(self._walkers):
            if pending[i]:
                q0, qd0 = initial_state(self._rngs[i], self.reset_noise_scale)
                starts_q.append(q0)
                starts_qd.append(qd0)
                obs[i], info = w.start(q0, qd0)
            else:
                obs[i], r, term, trunc, info = w.advance(
                    q[i].copy(), qd[i].copy(), bool(impact[i]), outcome[i], tau[i], float(stance_x[i]), float(t_step[i])
                )
                rewards[i], terminated[i], truncated[i] = r, term, trunc
            infos.append(info)
        if pending.any():
            self._sim.reset(np.array(starts_q), np.array(starts_qd), robots=pending)
        self._pending = terminated | truncated
        return obs, rewards, terminated, truncated, _batch_infos(infos)


def _batch_infos(infos: list[dict[str, Any]]) -> dict[str, Any]:
    """Per-robot info dicts as gymnasium's vector info: an array per key, and its mask."""
    out: dict[str, Any] = {}
    n = len(infos)
    for k in _INFO_KEYS:
        if k == "outcome":
            arr = np.empty(n, dtype=object)
            arr[:] = [d[k] for d in infos]
        else:
            arr = np.array([d[k] for d in infos])
        out[k] = arr
        out["_" + k] = np.ones(n, dtype=bool)
    return out


def make_vector_env(num_envs: int = 1, max_episode_steps: Optional[int] = None, **kwargs: Any) -> IcubWalkVectorEnv:
    """``gymnasium.make_vec``'s entry point: ``IcubWalkVectorEnv`` truncating at
    ``max_episode_steps`` (make_vec's, else the registered 5000)."""
    from . import MAX_EPISODE_STEPS

    steps = MAX_EPISODE_STEPS if max_episode_steps is None else max_episode_steps
    return IcubWalkVectorEnv(num_envs, max_episode_steps=steps, **kwargs)
