"""icub_walk: planar (sagittal) walking dynamics of the iCub humanoid.

A thin numpy front over the Rust engine ``icub-dynamics``::

    import numpy as np
    import icub_walk as iw

    m = iw.Model()                       # iCub 2.5 defaults
    q = np.array([0.05, -0.2, 0.15, 0.0, 0.1, -0.3])    # rad
    tau = m.gravity(q)                   # N m, holds the pose
    qdd = m.forward_dynamics(q, np.zeros(6), tau)       # rad/s^2, ~0

Conventions (docs/conventions.md, "The sagittal model"): SI units and radians; x forward, z up, origin at
the stance ankle; ``q = [θ1..θ6]`` = stance ankle, stance knee, stance hip,
trunk, swing hip, swing knee (``JOINT_NAMES``); knee flexion negative, hip
flexion positive; ``q = 0`` is upright with the legs together.

The frontal plane (docs/conventions.md, "The frontal-plane model"): ``LateralModel()`` has the same method
names over ``phi = [φ1..φ4]`` = stance ankle roll, stance hip roll, torso roll,
swing hip roll (``LATERAL_JOINT_NAMES``); y lateral toward the swing leg, z up,
origin at the stance ankle roll axis; ``phi = 0`` is upright, feet 0.1402 m apart.

Control design (``icub-control``): ``c2d(A, B, dt) -> (Phi, Gamma)``
(zero-order hold) and ``dlqr(A, B, Q, R) -> (K, S, E)`` (discrete LQR,
python-control's meaning: ``u = -K x``, ``E`` the closed-loop eigenvalues).
With python-control installed, ``to_statespace((A, B), dt=None)`` turns a
linearisation or a ``c2d`` pair into a ``control.StateSpace`` and
``closed_loop((Phi, Gamma), K, dt)`` the loop ``u = -K x + v``.

Simulation (``icub-sim``): ``simulate(scenario)`` runs a built-in scenario
(``scenarios()`` lists them, ``scenario(name)`` gives one as an editable dict),
a scenario TOML file or a dict of the same layout, and returns a
:class:`SimResult`: numpy arrays (``t``, ``q``, ``qd``, ``q_ref``, ``tau``,
``com``, ``ground_reaction``, ``cop``, ...), the impacts and a summary.
``simulate(s, mcap=path)`` also writes the MCAP log, and ``read_mcap(path)``
reads any run log (also the CLI's) back into the same object.

Stepping (``icub_sim::engine``, docs/simulator.md): ``Simulator(model=None,
ground=True, dt_s=1e-3, ...)`` is the hybrid plant you step from your own loop,
``step(tau)`` one control period with the torque held, impacts and leg
relabelling included, returning ``t_s``, ``q``, ``qd``, ``impact`` and
``outcome``; ``VectorSimulator(n, ...)`` steps ``n`` robots in one call,
in parallel, ``tau`` of shape (n, 6).

Sweeps and Monte Carlo studies (``icub_sim::study::sweep``, docs/sweeps.md):
``sweep(spec, executor=None)`` runs a grid and/or random samples over scenario
fields (a dict, a sweep TOML or a built-in study, ``builtin_sweeps()``) in Rust,
on a rayon pool or on any ``concurrent.futures.Executor`` (a process pool, a
Dask client's ``get_executor()``), and returns one row per sample (a pandas
DataFrame, or a dict of numpy arrays without pandas); ``replay(spec, i)`` is
sample ``i``'s scenario dict, ``simulate`` reruns it exactly.

Bad arrays raise :class:`ValueError`; bad parameters raise
:class:`ParameterError` (a :class:`ValueError` and an :class:`IcubWalkError`);
a control problem without a stabilising solution raises :class:`ControlError`
(also both); a bad scenario raises :class:`ScenarioError` and a file that is
not a run log :class:`LogError` (both ``ValueError`` too). Every one of them is
an :class:`IcubWalkError`.
"""

from ._errors import ControlError, ControllerError, DynamicsError, IcubWalkError, LogError, ParameterError, ScenarioError
from ._interop import closed_loop, to_statespace
from ._mcap import read_mcap
from ._native import (
    JOINT_NAMES,
    LATERAL_JOINT_NAMES,
    LateralModel,
    Model,
    RepetitiveController,
    Simulator,
    VectorSimulator,
    __version__,
    c2d,
    dlqr,
    integral_lqr,
    lifted_norm,
    markov_parameters,
    reduced_observer,
    scenario,
    scenarios,
    second_order_pd,
)
from ._result import SimResult, simulate
from ._sweep import builtin_sweeps, replay, run_chunk, sweep, sweep_spec

__all__ = [
    "JOINT_NAMES",
    "LATERAL_JOINT_NAMES",
    "ControlError",
    "ControllerError",
    "DynamicsError",
    "IcubWalkError",
    "LateralModel",
    "LogError",
    "Model",
    "ParameterError",
    "RepetitiveController",
    "ScenarioError",
    "SimResult",
    "Simulator",
    "VectorSimulator",
    "__version__",
    "builtin_sweeps",
    "c2d",
    "closed_loop",
    "dlqr",
    "integral_lqr",
    "lifted_norm",
    "markov_parameters",
    "reduced_observer",
    "read_mcap",
    "replay",
    "run_chunk",
    "scenario",
    "scenarios",
    "second_order_pd",
    "simulate",
    "sweep",
    "sweep_spec",
    "to_statespace",
]
