"""What the single and the vector environment share: one robot's bookkeeping.

Both environments compute every observation, torque and reward of a robot with
the functions here, one robot at a time, from what the simulators give after
a period (``q``, ``qd``, ``impact``, ``outcome``, ``stance_ankle_x_m``,
``t_step_s``): that is why a robot of ``IcubWalkVectorEnv`` and the same robot
in ``IcubWalkEnv`` agree bit for bit.
No gymnasium here. Units: SI and radians (docs/conventions.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np
from numpy.typing import NDArray

from .._native import Model, simulate

__all__ = [
    "ACTION_MODES",
    "DT_S",
    "FAILURE_OUTCOMES",
    "OBS_NAMES",
    "REACH_M",
    "RUNAWAY",
    "RewardWeights",
    "TORQUE_BOUND_NM",
    "Walker",
    "check_action",
    "check_options",
    "initial_state",
    "nominal_state",
    "observation_bounds",
]

#: The control period (s): one ``step()`` is one period of the simulator.
DT_S = 1e-3

#: What ``Simulator.step`` can end a run with (docs/simulator.md, "Outcomes"):
#: all failures, so any of them terminates an episode.
FAILURE_OUTCOMES = ("fell", "slipped", "foot_tipped", "foot_lifted", "impact_invalid", "diverged")

#: The action modes: the action is the joint torque, or a residual added to the
#: built-in walking controller's torque.
ACTION_MODES = ("torque", "residual")

#: The observation, in order (18 entries).
OBS_NAMES = (
    "q_stance_ankle_rad", "q_stance_knee_rad", "q_stance_hip_rad",
    "q_trunk_rad", "q_swing_hip_rad", "q_swing_knee_rad",
    "qd_stance_ankle_rad_s", "qd_stance_knee_rad_s", "qd_stance_hip_rad_s",
    "qd_trunk_rad_s", "qd_swing_hip_rad_s", "qd_swing_knee_rad_s",
    "t_step_s", "stance_parity", "com_x_m", "com_z_m", "swing_ankle_x_m", "swing_ankle_z_m",
)

#: Joint torque bounds of the action (N m): the iCub's limits (docs/conventions.md,
#: "Default parameters": ankle and knee 37, hip 55.5). The trunk has no limit in
#: the model; the environment bounds it at 55.5 N m (walking needs under 1 N m).
TORQUE_BOUND_NM = np.array([37.0, 37.0, 55.5, 55.5, 55.5, 37.0])

#: The runaway threshold of the simulator (docs/simulator.md, "Outcomes"): an angle or
#: rate above it ends the run as diverged. It bounds the joint part of the observation.
RUNAWAY = 1e6
#: Every joint and the COM lie within the links' reach of the stance ankle (under 0.9 m).
REACH_M = 1.0


def observation_bounds() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """``(low, high)`` of the observation (18,): q and qd +-1e6 (the runaway
    threshold), ``t_step_s`` in [0, 1e6] s, ``stance_parity`` in [0, 1], the COM
    and swing ankle +-1 m."""
    high = np.concatenate([np.full(12, RUNAWAY), [RUNAWAY, 1.0], np.full(4, REACH_M)])
    low = -high
    low[12] = low[13] = 0.0
    return low, high


# The built-in controller of the residual mode: walk_pd's computed-torque PD.
_WN_RAD_S = 30.0
_ZETA = 1.0
# walk_pd's reference: steps 0..11 are whole (800 periods each); later steps replay step 11.
_LAST_STEP = 11
# Each step's reference starts on the measured state and blends onto the logged one over
# this time (s), as the step gait does after an impact (walk_pd's blend_s).
_BLEND_S = 0.15


@dataclass(frozen=True)
class RewardWeights:
    """The reward's weights (see ``IcubWalkEnv``): per period,
    ``progress_weight * dx_com - torque_weight * sum((tau / TORQUE_BOUND_NM)**2)``,
    and ``- fall_penalty`` on the period that terminates the episode."""

    #: Per metre of forward motion of the whole-robot COM (world x), 1/m.
    progress_weight: float = 100.0
    #: Per period, per unit of squared normalised torque.
    torque_weight: float = 0.005
    #: Once, when a failure outcome ends the episode.
    fall_penalty: float = 10.0


def check_options(
    action: str, normalized: bool, max_episode_steps: Optional[int], reset_noise_scale: float, w: RewardWeights
) -> None:
    """Raises ValueError naming the first bad constructor argument."""
    if action not in ACTION_MODES:
        raise ValueError(f"action: expected one of {ACTION_MODES}, got {action!r}")
    if not isinstance(normalized, (bool, np.bool_)):
        raise ValueError(f"normalized: expected True or False, got {normalized!r}")
    if max_episode_steps is not None and (
        isinstance(max_episode_steps, bool) or not isinstance(max_episode_steps, (int, np.integer)) or max_episode_steps < 1
    ):
        raise ValueError(f"max_episode_steps: expected a positive int or None, got {max_episode_steps!r}")
    if not (isinstance(reset_noise_scale, (int, float)) and 0.0 <= reset_noise_scale <= 0.1):
        raise ValueError(f"reset_noise_scale: expected a number in [0, 0.1] rad, got {reset_noise_scale!r}")
    for name in ("progress_weight", "torque_weight", "fall_penalty"):
        v = getattr(w, name)
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise ValueError(f"{name}: expected a finite number, got {v!r}")


def check_action(action: Any, shape: tuple[int, ...]) -> NDArray[np.float64]:
    """The action as float64 of ``shape``, finite, or a ValueError naming it."""
    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"action: expected joint torques as numbers, got {type(action).__name__}: {e}") from None
    if a.shape != shape:
        raise ValueError(f"action: expected shape {shape}, got {a.shape}")
    bad = ~np.isfinite(a)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        where = idx[0] if len(idx) == 1 else idx
        raise ValueError(f"action: expected finite torques, got {a[idx]} at index {where}")
    return a


def _model() -> Model:
    global _MODEL
    if _MODEL is None:
        _MODEL = Model()
    return _MODEL


_MODEL: Optional[Model] = None
_REFERENCE: Optional[list[tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]] = None
_NOMINAL: Optional[tuple[NDArray[np.float64], NDArray[np.float64]]] = None


def _reference() -> list[tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]:
    """walk_pd's logged reference cut into steps: per step ``(q_ref, qd_ref, qdd_ref)``,
    each (periods, 6), one row per control period from the step's first period.
    The log has no acceleration: it is ``qd_ref`` differenced (second order) over the
    step's sample times. Run once (about 50 ms) and kept."""
    global _REFERENCE, _NOMINAL
    if _REFERENCE is None:
        r = simulate("walk_pd")
        step = np.asarray(r["step"])
        t_step = np.asarray(r["t_step"])
        q_ref = np.asarray(r["q_ref"], dtype=np.float64)
        qd_ref = np.asarray(r["qd_ref"], dtype=np.float64)
        tables = []
        for k in range(_LAST_STEP + 1):
            m = step == k
            qdd = np.gradient(qd_ref[m], t_step[m], axis=0, edge_order=2)
            tables.append((q_ref[m].copy(), qd_ref[m].copy(), np.ascontiguousarray(qdd)))
        _REFERENCE = tables
        q = np.asarray(r["q"], dtype=np.float64)
        qd = np.asarray(r["qd"], dtype=np.float64)
        _NOMINAL = (q[0].copy(), qd[0].copy())
    return _REFERENCE


def nominal_state() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """walk_pd's first state (the step gait's start, ``iw.Simulator``'s default pose):
    the hip over the stance ankle, the rear foot one step (8 cm) behind on the
    ground, at rest. Copies: ``(q0 (6,) rad, qd0 (6,) rad/s)``."""
    _reference()
    assert _NOMINAL is not None
    return _NOMINAL[0].copy(), _NOMINAL[1].copy()


def initial_state(rng: np.random.Generator, noise_rad: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The nominal state with uniform noise in ``[-noise_rad, noise_rad]`` on the stance
    ankle, stance knee, stance hip and trunk angles; the swing leg (hip and knee) is
    then solved by inverse kinematics so that the rear ankle stays where it was, on
    the ground one step behind. Rates zero. No noise: the nominal state, no draw."""
    q0, qd0 = nominal_state()
    if noise_rad == 0.0:
        return q0, qd0
    for _ in range(100):
        q = q0.copy()
        q[:4] += rng.uniform(-noise_rad, noise_rad, 4)
        solved = _place_swing_leg(q, q0)
        if solved is not None:
            return solved, qd0
    return q0, qd0  # (unreachable for noise <= 0.1 rad)


def _place_swing_leg(q: NDArray[np.float64], q_nominal: NDArray[np.float64]) -> Optional[NDArray[np.float64]]:
    """``q`` with the swing hip and knee solved so the swing ankle is at the nominal
    pose's (two-link leg, the knee on the nominal side); None if out of reach."""
    m = _model()
    p0 = m.joint_positions(q_nominal)
    hip0, knee0, ankle = p0[2], p0[4], p0[5]
    l_thigh = math.hypot(*(knee0 - hip0))
    l_shank = math.hypot(*(ankle - knee0))
    p = m.joint_positions(q)
    hx, hz = float(p[2][0]), float(p[2][1])
    ax, az = float(ankle[0]), float(ankle[1])
    dx, dz = ax - hx, az - hz
    d = math.hypot(dx, dz)
    if not (abs(l_thigh - l_shank) < d < l_thigh + l_shank):
        return None
    a = (l_thigh * l_thigh - l_shank * l_shank + d * d) / (2.0 * d)
    h = math.sqrt(max(l_thigh * l_thigh - a * a, 0.0))
    cx, cz = hx + a * dx / d, hz + a * dz / d
    # The two knees; keep the one on the nominal knee's side of the hip-ankle line.
    side0 = (float(knee0[0]) - float(hip0[0])) * (az - float(hip0[1])) - (float(knee0[1]) - float(hip0[1])) * (ax - float(hip0[0]))
    best = None
    for s in (1.0, -1.0):
        kx, kz = cx - s * h * dz / d, cz + s * h * dx / d
        side = (kx - hx) * dz - (kz - hz) * dx
        if side * side0 >= 0.0:
            best = (kx, kz)
    if best is None:
        return None
    kx, kz = best
    # Absolute link angles: e(a) = (sin a, cos a) (docs/conventions.md, "Sagittal frame").
    alpha3 = float(q[0] + q[1] + q[2])
    alpha5 = math.atan2(kx - hx, kz - hz)
    alpha6 = math.atan2(ax - kx, az - kz)
    out = q.copy()
    out[4] = _near(alpha3 + math.pi - alpha5, float(q_nominal[4]))
    out[5] = _near(alpha5 - alpha6, float(q_nominal[5]))
    return out


def _near(angle: float, target: float) -> float:
    """``angle`` plus a multiple of 2 pi, within pi of ``target``."""
    return angle - 2.0 * math.pi * round((angle - target) / (2.0 * math.pi))


@dataclass
class Walker:
    """One robot's episode: step count, COM, the reference index.

    ``start`` at a reset, then after every period ``advance`` with what the
    simulator returned and its ``stance_ankle_x_m`` and ``t_step_s``. ``torque``
    turns an action into the applied torque."""

    residual: bool
    max_episode_steps: Optional[int]
    weights: RewardWeights
    #: N m per unit of action: TORQUE_BOUND_NM (normalised actions) or ones.
    action_scale: Any = None
    periods: int = 0
    steps: int = 0
    # Control periods since the step's first period: the row of the logged reference.
    periods_in_step: int = 0
    # The simulator's: world x of the stance ankle (m), time since the touchdown (s).
    stance_x_m: float = 0.0
    t_step_s: float = 0.0
    com_x0_m: float = 0.0
    com_x_m: float = 0.0
    q: Any = None
    qd: Any = None
    outcome: Optional[str] = None
    # The measured state minus the logged reference at the step's first period.
    blend_dq: Any = None
    blend_dqd: Any = None

    def start(self, q: NDArray[np.float64], qd: NDArray[np.float64]) -> tuple[NDArray[np.float64], dict[str, Any]]:
        self.periods = self.steps = self.periods_in_step = 0
        self.stance_x_m = self.t_step_s = 0.0
        self.q, self.qd = q, qd
        self.com_x0_m = self.com_x_m = float(_model().com(q)[0])
        self.outcome = None
        self._begin_step()
        return self.observe(), self.info(np.zeros(6))

    def torque(self, action: NDArray[np.float64]) -> NDArray[np.float64]:
        """The applied torque (N m): the action times ``action_scale`` (torque mode), or
        that added to the built-in controller's torque (residual mode), clipped at
        ``TORQUE_BOUND_NM``."""
        a_nm = action * self.action_scale
        tau = self.base_torque() + a_nm if self.residual else a_nm
        return np.clip(tau, -TORQUE_BOUND_NM, TORQUE_BOUND_NM)

    def base_torque(self) -> NDArray[np.float64]:
        """The residual mode's controller at the current state: walk_pd's computed-torque
        PD, ``tau = M(q) (qdd_r + 2 zeta wn (qd_r - qd) + wn^2 (q_r - q)) + B qd + F + g``
        (wn 30 rad/s, zeta 1), on the reference ``_step_reference``."""
        q_r, qd_r, qdd_r = self._step_reference()
        q, qd = self.q, self.qd
        pd = _WN_RAD_S * _WN_RAD_S * (q_r - q) + 2.0 * _ZETA * _WN_RAD_S * (qd_r - qd)
        return _model().inverse_dynamics(q, qd, qdd_r + pd)

    def _logged(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """walk_pd's logged reference at this period of this step: its step
        ``min(steps, 11)``, its last row held past its end."""
        q_ref, qd_ref, qdd_ref = _reference()[min(self.steps, _LAST_STEP)]
        j = min(self.periods_in_step, len(q_ref) - 1)
        return q_ref[j], qd_ref[j], qdd_ref[j]

    def _begin_step(self) -> None:
        if self.residual:
            q_r, qd_r, _ = self._logged()
            self.blend_dq = self.q - q_r
            self.blend_dqd = self.qd - qd_r

    def _step_reference(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """The logged reference plus an offset that starts at the measured state's
        (position and rate) at the step's first period and fades out over 0.15 s:
        ``o(t) = (dq + dqd t) (1 - S(t / 0.15 s))``, S the quintic smoothstep, so
        the reference is C2 and equals the logged one after 0.15 s."""
        q_r, qd_r, qdd_r = self._logged()
        t = self.periods_in_step * DT_S
        if t >= _BLEND_S:
            return q_r, qd_r, qdd_r
        x = t / _BLEND_S
        s = x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
        s1 = 30.0 * x * x * (1.0 + x * (-2.0 + x)) / _BLEND_S
        s2 = 60.0 * x * (1.0 + x * (-3.0 + 2.0 * x)) / (_BLEND_S * _BLEND_S)
        p = self.blend_dq + self.blend_dqd * t
        o = p * (1.0 - s)
        o1 = self.blend_dqd * (1.0 - s) - p * s1
        o2 = -2.0 * self.blend_dqd * s1 - p * s2
        return q_r + o, qd_r + o1, qdd_r + o2

    def advance(
        self,
        q: NDArray[np.float64],
        qd: NDArray[np.float64],
        impact: bool,
        outcome: Optional[str],
        tau: NDArray[np.float64],
        stance_ankle_x_m: float,
        t_step_s: float,
    ) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]:
        """After one period under ``tau``: the observation, reward, terminated, truncated,
        info. ``stance_ankle_x_m`` and ``t_step_s`` are the simulator's after the period."""
        m = _model()
        self.periods += 1
        self.periods_in_step += 1
        if impact:
            self.steps += 1
            self.periods_in_step = 0
        self.q, self.qd = q, qd
        self.stance_x_m, self.t_step_s = stance_ankle_x_m, t_step_s
        if impact:
            self._begin_step()
        com_x = self.stance_x_m + float(m.com(q)[0])
        w = self.weights
        u = tau / TORQUE_BOUND_NM
        reward = w.progress_weight * (com_x - self.com_x_m) - w.torque_weight * float(np.dot(u, u))
        self.com_x_m = com_x
        terminated = outcome is not None
        self.outcome = outcome
        if terminated:
            reward -= w.fall_penalty
        truncated = self.max_episode_steps is not None and self.periods >= self.max_episode_steps
        return self.observe(), reward, terminated, bool(truncated), self.info(tau)

    def observe(self) -> NDArray[np.float64]:
        m = _model()
        obs = np.empty(18, dtype=np.float64)
        obs[0:6] = self.q
        obs[6:12] = self.qd
        obs[12] = self.t_step_s
        obs[13] = float(self.steps % 2)
        obs[14:16] = m.com(self.q)
        obs[16:18] = m.swing_ankle(self.q)
        return obs

    def info(self, tau: NDArray[np.float64]) -> dict[str, Any]:
        return {
            "t_s": self.periods * DT_S,
            "steps": self.steps,
            "stance_ankle_x_m": self.stance_x_m,
            "com_x_m": self.com_x_m,
            "distance_m": self.com_x_m - self.com_x0_m,
            "tau_nm": np.array(tau, dtype=np.float64),
            "outcome": self.outcome,
        }
