"""``IcubWalkEnv``: the sagittal iCub walking on the ground as a Gymnasium environment."""

from __future__ import annotations

from typing import Any, Optional, cast

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from .._native import Simulator
from ._walker import (
    DT_S,
    TORQUE_BOUND_NM,
    RewardWeights,
    Walker,
    check_action,
    check_options,
    initial_state,
    observation_bounds,
)

__all__ = ["IcubWalkEnv", "observation_space", "action_space"]


def observation_space() -> spaces.Box[np.float64]:
    """The observation (18,) float64 (``OBS_NAMES``, bounds ``observation_bounds``)."""
    low, high = observation_bounds()
    return cast("spaces.Box[np.float64]", spaces.Box(low, high, dtype=np.float64))


def action_space(normalized: bool) -> spaces.Box[np.float64]:
    """The action (6,) float64: in [-1, 1] (fractions of ``TORQUE_BOUND_NM``) or in
    N m within +-``TORQUE_BOUND_NM``."""
    if normalized:
        box = spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float64)
    else:
        box = spaces.Box(-TORQUE_BOUND_NM, TORQUE_BOUND_NM.copy(), dtype=np.float64)
    return cast("spaces.Box[np.float64]", box)


def action_scale(normalized: bool) -> NDArray[np.float64]:
    """N m per unit of action."""
    return TORQUE_BOUND_NM.copy() if normalized else np.ones(6)


class IcubWalkEnv(gym.Env[NDArray[np.float64], NDArray[np.float64]]):
    """The sagittal iCub on flat ground (``iw.Simulator``: ground, 1 ms control
    period, RK4, impacts with leg relabelling), one control period per ``step``.
    Gymnasium id ``"icub_walk/IcubWalk-v0"`` (docs/envs.md).

    **Action** (6,) float64, the joint torques as fractions of ``b =
    TORQUE_BOUND_NM`` = (37, 37, 55.5, 55.5, 55.5, 37) N m, ``Box(-1, 1)``: the
    iCub's torque limits (ankle, knee 37 N m; hip 55.5 N m), the trunk (no limit
    in the model) bounded at 55.5 N m. ``normalized=False``: in N m,
    ``Box(-b, b)`` (gymnasium's ``check_env`` then warns that the Box is not
    normalised). ``action="torque"``: the joint torques. ``action="residual"``: a
    residual added to the built-in controller's torque (``base_torque``):
    walk_pd's computed-torque PD (wn 30 rad/s, zeta 1, re-implemented on
    ``Model.inverse_dynamics``) tracking walk_pd's logged reference step by step,
    blended from the measured state at each step's start; zero residual walks.
    Either way the applied torque is clipped at ``+-b`` and held for the whole
    period, a touchdown included (the relabelled state is seen at the next step).
    Wrong shapes, NaN or inf raise ``ValueError`` naming ``action``.

    **Observation** (18,) float64 (``OBS_NAMES``): ``q`` (6) rad and ``qd`` (6)
    rad/s in the current stance-leg labelling; ``t_step_s``, the time since the
    last touchdown (or the reset), s (the simulator's ``t_step_s``: the rest of
    the period after the touchdown instant, then 1 ms a period); ``stance_parity``,
    steps % 2 (0: the leg that stood at the reset is the stance leg); the
    whole-robot COM ``[x, z]`` (m) and the swing ankle ``[x, z]`` (m) relative to
    the stance ankle. Bounds: ``observation_bounds`` (q, qd and t_step within
    the simulator's runaway threshold 1e6, positions within 1 m).

    **Reward** per period: ``progress_weight * dx_com - torque_weight *
    sum((tau / b)**2) - fall_penalty * terminated``, with ``dx_com`` (m) the
    forward motion of the whole-robot COM in the world over the period and
    ``tau`` the applied torque (N m); defaults ``progress_weight = 100`` /m,
    ``torque_weight = 0.005``, ``fall_penalty = 10``.

    **Episode end**: terminated when the simulator reports an outcome, always a
    failure (``FAILURE_OUTCOMES``: fell, slipped, foot_tipped, foot_lifted,
    impact_invalid, diverged), named in ``info["outcome"]``; truncated after
    ``max_episode_steps`` periods (default 5000, 5 s; None: never). Through
    ``gymnasium.make`` the registered ``TimeLimit`` (5000, or make's
    ``max_episode_steps=``) truncates instead. Stepping an ended episode raises
    ``RuntimeError`` until ``reset``.

    **Reset**: walk_pd's first state (hip over the stance ankle, rear foot one
    step behind on the ground, at rest); ``reset_noise_scale`` (rad, default 0.005)
    adds uniform noise from ``np_random`` to the stance ankle, knee, hip and trunk
    angles, the swing leg re-solved to keep the rear foot on the ground.
    ``reset(options={"q0": ..., "qd0": ...})`` starts from a given state instead.

    **Info**: ``t_s`` (s), ``steps`` (touchdowns), ``stance_ankle_x_m`` (world x of
    the stance ankle, m: the simulator's, the sum of the step lengths at the
    touchdowns), ``com_x_m`` (world COM x, m),
    ``distance_m`` (COM x since the reset, m), ``tau_nm`` (applied torque (6,),
    N m), ``outcome`` (None or the failure's name).
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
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
        weights = RewardWeights(progress_weight, torque_weight, fall_penalty)
        check_options(action, normalized, max_episode_steps, reset_noise_scale, weights)
        if render_mode is not None:
            raise ValueError(f"render_mode: this environment does not render, got {render_mode!r}")
        self.render_mode = None
        self.action_mode = action
        self.max_episode_steps = max_episode_steps
        self.reset_noise_scale = float(reset_noise_scale)
        self.weights = weights
        self.observation_space = observation_space()
        self.action_space = action_space(bool(normalized))
        self.normalized = bool(normalized)
        self.dt_s = DT_S
        self._sim = Simulator(ground=True, dt_s=DT_S, integrator="rk4")
        self._walker = Walker(action == "residual", max_episode_steps, weights, action_scale(self.normalized))
        self._ready = False

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[dict[str, Any]] = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        super().reset(seed=seed)
        options = options or {}
        unknown = set(options) - {"q0", "qd0"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)}; expected 'q0', 'qd0'")
        q0, qd0 = initial_state(self.np_random, self.reset_noise_scale)
        if "q0" in options:
            q0 = options["q0"]
        if "qd0" in options:
            qd0 = options["qd0"]
        state = self._sim.reset(q0, qd0)
        self._ready = True
        return self._walker.start(np.asarray(state["q"]), np.asarray(state["qd"]))

    def step(self, action: NDArray[np.float64]) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]:
        a = check_action(action, (6,))
        if not self._ready:
            raise RuntimeError("step() before reset(): call reset() first")
        if self._walker.outcome is not None:
            raise RuntimeError(f"step() after the episode ended ({self._walker.outcome}): call reset()")
        tau = self._walker.torque(a)
        e = self._sim.step(tau)
        sim = self._sim
        return self._walker.advance(
            np.asarray(e["q"]), np.asarray(e["qd"]), bool(e["impact"]), e["outcome"], tau,
            sim.stance_ankle_x_m, sim.t_step_s,
        )

    def base_torque(self) -> NDArray[np.float64]:
        """The residual mode's built-in torque (6,) N m at the current state, before the
        residual and the clipping (see ``Walker.base_torque``)."""
        return self._walker.base_torque()

    @property
    def outcome_text(self) -> Optional[str]:
        """How the episode ended, in words (the simulator's), or None."""
        return self._sim.outcome_text
