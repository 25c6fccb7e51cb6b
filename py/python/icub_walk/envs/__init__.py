"""Gymnasium environments of the sagittal iCub walking (docs/envs.md).

``import icub_walk.envs`` registers ``"icub_walk/IcubWalk-v0"``::

    import gymnasium as gym
    import icub_walk.envs

    env = gym.make("icub_walk/IcubWalk-v0")                      # action = joint torques (N m)
    env = gym.make("icub_walk/IcubWalk-v0", action="residual")   # torques added to the built-in walker's
    envs = gym.make_vec("icub_walk/IcubWalk-v0", num_envs=8)     # IcubWalkVectorEnv on iw.VectorSimulator

Needs gymnasium (``pip install icub-walk[rl]``); ``import icub_walk`` does not.
"""

try:
    import gymnasium as _gym
except ImportError as _e:  # pragma: no cover - exercised in an environment without gymnasium
    raise ImportError(
        "icub_walk.envs needs gymnasium, which is not installed: pip install icub-walk[rl]"
    ) from _e

from ._single import IcubWalkEnv
from ._vector import IcubWalkVectorEnv, make_vector_env
from ._walker import ACTION_MODES, DT_S, FAILURE_OUTCOMES, OBS_NAMES, TORQUE_BOUND_NM, RewardWeights, nominal_state

__all__ = [
    "ACTION_MODES",
    "DT_S",
    "ENV_ID",
    "FAILURE_OUTCOMES",
    "IcubWalkEnv",
    "IcubWalkVectorEnv",
    "MAX_EPISODE_STEPS",
    "OBS_NAMES",
    "RewardWeights",
    "TORQUE_BOUND_NM",
    "make_vector_env",
    "nominal_state",
]

#: The Gymnasium id registered on import.
ENV_ID = "icub_walk/IcubWalk-v0"
#: The registered episode length (control periods): 5 s.
MAX_EPISODE_STEPS = 5000

if ENV_ID not in _gym.registry:
    # make() truncates through TimeLimit (the env's own limit off), make_vec()'s
    # vector entry point through the vector env's max_episode_steps.
    _gym.register(
        id=ENV_ID,
        entry_point="icub_walk.envs._single:IcubWalkEnv",
        vector_entry_point="icub_walk.envs._vector:make_vector_env",
        max_episode_steps=MAX_EPISODE_STEPS,
        kwargs={"max_episode_steps": None},
    )
