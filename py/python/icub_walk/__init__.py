"""icub_walk: planar (sagittal) walking dynamics of the iCub humanoid.

A thin numpy front over the Rust engine ``icub-dynamics``::

    import numpy as np
    import icub_walk as iw

    m = iw.Model()                       # iCub 2.5 defaults
    q = np.array([0.05, -0.2, 0.15, 0.0, 0.1, -0.3])    # rad
    tau = m.gravity(q)                   # N m, holds the pose
    qdd = m.forward_dynamics(q, np.zeros(6), tau)       # rad/s^2, ~0

Conventions (SPEC section 2): SI units and radians; x forward, z up, origin at
the stance ankle; ``q = [θ1..θ6]`` = stance ankle, stance knee, stance hip,
trunk, swing hip, swing knee (``JOINT_NAMES``); knee flexion negative, hip
flexion positive; ``q = 0`` is upright with the legs together.

Bad arrays raise :class:`ValueError`; bad parameters raise
:class:`ParameterError` (a :class:`ValueError` and an :class:`IcubWalkError`).
"""

from ._errors import DynamicsError, IcubWalkError, ParameterError
from ._native import JOINT_NAMES, Model, __version__

__all__ = [
    "JOINT_NAMES",
    "DynamicsError",
    "IcubWalkError",
    "Model",
    "ParameterError",
    "__version__",
]
