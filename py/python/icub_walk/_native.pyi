"""Type stubs of the native core (``py/src/lib.rs``). Shapes and units are in the docstrings."""

import os
from collections.abc import Mapping, Sequence
from typing import Any, Final, Optional, Union, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._types import LateralLink, Link

__all__ = [
    "__version__",
    "JOINT_NAMES",
    "LATERAL_JOINT_NAMES",
    "LateralModel",
    "Model",
    "RepetitiveController",
    "builtin_sweeps",
    "c2d",
    "dlqr",
    "integral_lqr",
    "lifted_norm",
    "markov_parameters",
    "reduced_observer",
    "scenario",
    "Simulator",
    "VectorSimulator",
    "record_layout",
    "scenarios",
    "second_order_pd",
    "simulate",
    "sweep_count",
    "sweep_from_toml",
    "sweep_lost_rows",
    "sweep_run",
    "sweep_sample_scenario",
]

__version__: Final[str]
JOINT_NAMES: Final[tuple[str, str, str, str, str, str]]
LATERAL_JOINT_NAMES: Final[tuple[str, str, str, str]]

@final
class Model:
    """The sagittal iCub in single support: six joints, SI units, radians."""

    def __new__(cls, *, armature: bool = False) -> Model: ...
    @classmethod
    def from_file(cls, path: Union[str, os.PathLike[str]]) -> Model:
        """Loads a ``.json`` or ``.toml`` parameter file; raises ParameterError."""
    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> Model:
        """Builds a model from a dict laid out like ``Model.params``."""
    @property
    def params(self) -> dict[str, Any]:
        """The validated parameters (JSON layout; SI units, radians)."""
    @property
    def links(self) -> list[Link]:
        """The six lumped links of the dynamics, in coordinate order."""
    @property
    def total_mass_kg(self) -> float:
        """Six links plus the stance foot (kg)."""
    def mass_matrix(self, q: ArrayLike) -> NDArray[np.float64]:
        """M(q), (6, 6), kg m^2. q: (6,), rad."""
    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
        """B(q, qd), (6, 6), kg m^2/s. q: (6,), rad; qd: (6,), rad/s."""
    def gravity(self, q: ArrayLike) -> NDArray[np.float64]:
        """g(q), (6,), N m. q: (6,), rad."""
    def friction(self, qd: ArrayLike) -> NDArray[np.float64]:
        """F(qd), (6,), N m. qd: (6,), rad/s."""
    def forward_dynamics(
        self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike
    ) -> NDArray[np.float64]:
        """qdd, (6,), rad/s^2. q: rad; qd: rad/s; tau: N m; each (6,)."""
    def inverse_dynamics(
        self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike
    ) -> NDArray[np.float64]:
        """tau, (6,), N m. q: rad; qd: rad/s; qdd: rad/s^2; each (6,)."""
    def energy(self, q: ArrayLike, qd: ArrayLike) -> tuple[float, float]:
        """(kinetic, potential), J."""
    def com(self, q: ArrayLike) -> NDArray[np.float64]:
        """Whole-robot CoM [x, z], (2,), m."""
    def swing_ankle(self, q: ArrayLike) -> NDArray[np.float64]:
        """Swing-ankle [x, z], (2,), m."""
    def joint_positions(self, q: ArrayLike) -> NDArray[np.float64]:
        """(6, 2), m: stance ankle, stance knee, hip, waist, swing knee, swing ankle."""
    def impact(
        self, q: ArrayLike, qd: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """(q_plus (6,), qd_plus (6,), impulse [x, z] (2,) N s), relabelled."""
    def linearize(
        self, q0: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(A (12, 12), B (12, 6)) about q0 (6,) at rest; x = (q - q0, qd), u = tau - g(q0)."""

@final
class LateralModel:
    """The frontal-plane iCub in single support (docs/conventions.md, "The frontal-plane model"): four joints, SI units, radians."""

    def __new__(cls) -> LateralModel: ...
    @classmethod
    def from_file(cls, path: Union[str, os.PathLike[str]]) -> LateralModel:
        """Loads a ``.json`` or ``.toml`` lateral parameter file; raises ParameterError."""
    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> LateralModel:
        """Builds a model from a dict laid out like ``LateralModel.params``."""
    @property
    def params(self) -> dict[str, Any]:
        """The validated parameters (JSON layout; SI units, radians)."""
    @property
    def links(self) -> list[LateralLink]:
        """The four lumped links, in coordinate order."""
    @property
    def total_mass_kg(self) -> float:
        """Four links plus the stance foot (kg)."""
    def mass_matrix(self, phi: ArrayLike) -> NDArray[np.float64]:
        """M(phi), (4, 4), kg m^2. phi: (4,), rad."""
    def coriolis_matrix(self, phi: ArrayLike, phid: ArrayLike) -> NDArray[np.float64]:
        """B(phi, phid), (4, 4), kg m^2/s."""
    def gravity(self, phi: ArrayLike) -> NDArray[np.float64]:
        """g(phi), (4,), N m."""
    def forward_dynamics(
        self, phi: ArrayLike, phid: ArrayLike, tau: ArrayLike
    ) -> NDArray[np.float64]:
        """phidd, (4,), rad/s^2."""
    def inverse_dynamics(
        self, phi: ArrayLike, phid: ArrayLike, phidd: ArrayLike
    ) -> NDArray[np.float64]:
        """tau, (4,), N m."""
    def energy(self, phi: ArrayLike, phid: ArrayLike) -> tuple[float, float]:
        """(kinetic, potential), J."""
    def com(self, phi: ArrayLike) -> NDArray[np.float64]:
        """Whole-robot CoM [y, z], (2,), m."""
    def swing_ankle(self, phi: ArrayLike) -> NDArray[np.float64]:
        """Swing ankle [y, z], (2,), m."""
    def joint_positions(self, phi: ArrayLike) -> NDArray[np.float64]:
        """(5, 2), m: stance ankle, stance hip, swing hip, torso roll axis, swing ankle."""
    def linearize(
        self, phi0: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(A (8, 8), B (8, 4)) about phi0 (4,) at rest."""
    @staticmethod
    def relabel(phi: ArrayLike) -> NDArray[np.float64]:
        """Coordinates after the swing foot lands, (4,)."""

def c2d(
    A: ArrayLike, B: ArrayLike, dt: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Zero-order hold: (Phi (n, n), Gamma (n, m)). A: (n, n); B: (n, m); dt: s > 0."""

def dlqr(
    A: ArrayLike, B: ArrayLike, Q: ArrayLike, R: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.complex128]]:
    """Discrete LQR: (K (m, n), S (n, n), E (n,) complex); u = -K x."""

def simulate(
    scenario: Union[str, os.PathLike[str], Mapping[str, Any]],
    *,
    mcap: Union[str, os.PathLike[str], None] = None,
    controller: Any = None,
    controller_qdd: bool = False,
    reference: Optional[Mapping[str, Any]] = None,
    log_start: Union[str, float, None] = None,
) -> dict[str, Any]:
    """Runs a scenario (built-in name, TOML path or dict); returns arrays and a summary.

    ``mcap``: also write the MCAP run log there (``log_start``: its time base,
    ``"now"`` or seconds since the Unix epoch). ``controller``: an object with
    ``update(t_s, q, qd, q_ref, qd_ref[, qdd_ref])`` (``controller_qdd``: pass
    ``qdd_ref``); ``reference``: a dict of arrays. ``controller_error`` in the
    result holds what the controller raised, or None. ``icub_walk.simulate``
    wraps this in a ``SimResult``.
    """

def record_layout() -> dict[str, list[dict[str, Any]]]:
    """The records' field tables (``sample``, ``lateral``, ``impact``): name, topic, JSON
    key(s), kind, choices, shape, unit and doc of every field, in order."""

def scenarios() -> list[tuple[str, str]]:
    """The built-in scenarios as (name, description), in the order ``icub-sim scenarios`` lists them."""

def scenario(name: Union[str, os.PathLike[str]]) -> dict[str, Any]:
    """A built-in scenario or a TOML file as a dict in ``simulate``'s layout, defaults filled in."""

def sweep_count(
    spec_json: str, base_dir: Union[str, os.PathLike[str], None] = None
) -> int:
    """Validates a sweep spec (JSON text) and its base scenario; the number of samples."""

def sweep_run(
    spec_json: str,
    base_dir: Union[str, os.PathLike[str], None],
    indices: Sequence[int],
    threads: Optional[int] = None,
) -> dict[str, list[Any]]:
    """Runs the samples ``indices`` on a rayon pool (GIL released); columns as the CLI's CSV."""

def sweep_lost_rows(
    spec_json: str, indices: Sequence[int], message: str
) -> dict[str, list[Any]]:
    """Rows with outcome ``lost`` (identity filled in, metrics missing), as ``sweep_run``."""

def sweep_sample_scenario(
    spec_json: str, base_dir: Union[str, os.PathLike[str], None], index: int
) -> str:
    """The scenario of sample ``index`` as JSON text (``simulate`` reruns it exactly)."""

def sweep_from_toml(text: str, source_name: str) -> str:
    """A sweep TOML text as JSON text, defaults filled in."""

def builtin_sweeps() -> list[tuple[str, str]]:
    """The built-in studies as (name, TOML text)."""

def second_order_pd(
    model: Model,
    wn_rad_s: float = 50.0,
    zeta: float = 0.9,
    q0: Optional[ArrayLike] = None,
    gravity_feedforward: bool = False,
) -> dict[str, NDArray[Any]]: ...
def reduced_observer(Phi: ArrayLike, Gamma: ArrayLike, n1: int, F: Optional[ArrayLike] = None) -> dict[str, Any]: ...
def integral_lqr(
    Phi: ArrayLike,
    Gamma: ArrayLike,
    n1: int,
    Qp: Optional[ArrayLike] = None,
    Qv: Optional[ArrayLike] = None,
    Qi: Optional[ArrayLike] = None,
    R: Optional[ArrayLike] = None,
) -> dict[str, Any]: ...
def markov_parameters(A: ArrayLike, B: ArrayLike, C: ArrayLike, taps: int) -> NDArray[np.float64]: ...
def lifted_norm(markov: ArrayLike, n: int) -> float: ...

@final
class RepetitiveController:
    def __new__(
        cls, markov: ArrayLike, period: int, beta: float = 1.0, taps: Optional[int] = None
    ) -> RepetitiveController: ...
    def correction(self) -> NDArray[np.float64]: ...
    def commit(self, e: ArrayLike, u: ArrayLike) -> None: ...
    def step(self, e: ArrayLike) -> NDArray[np.float64]: ...
    def reset(self) -> None: ...
    @property
    def period(self) -> int: ...
    @property
    def taps(self) -> int: ...
    @property
    def beta(self) -> float: ...
    @property
    def lifted_norm(self) -> float: ...
    @property
    def beta_max(self) -> float: ...
    @property
    def is_monotone(self) -> bool: ...

@final
class Simulator:
    """The sagittal iCub as a plant you step: one control period per ``step(tau)``."""

    def __new__(
        cls,
        model: Optional[Model] = None,
        *,
        ground: bool = True,
        dt_s: float = 1e-3,
        substeps: int = 1,
        integrator: str = "rk4",
        friction_coefficient: float = 0.8,
        q0: Optional[ArrayLike] = None,
        qd0: Optional[ArrayLike] = None,
    ) -> Simulator: ...
    def reset(self, q0: Optional[ArrayLike] = None, qd0: Optional[ArrayLike] = None) -> dict[str, Any]: ...
    def step(self, tau: ArrayLike, tau_after_impact: Optional[ArrayLike] = None) -> dict[str, Any]:
        """One control period under ``tau`` (6,) N m, held: ``t_s``, ``q``, ``qd``, ``impact``, ``outcome``, ``saturated``."""
    @property
    def t_s(self) -> float: ...
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def qd(self) -> NDArray[np.float64]: ...
    @property
    def steps(self) -> int: ...
    @property
    def stance_ankle_x_m(self) -> float: ...
    @property
    def ground_reaction(self) -> NDArray[np.float64]: ...
    @property
    def cop_m(self) -> Optional[float]: ...
    @property
    def outcome(self) -> Optional[str]: ...
    @property
    def outcome_text(self) -> Optional[str]: ...
    @property
    def t_step_s(self) -> float: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def ground(self) -> bool: ...
    @property
    def torque_limit_nm(self) -> NDArray[np.float64]: ...

@final
class VectorSimulator:
    """``n`` independent robots stepped in one call, in parallel: ``step(tau (n, 6))``."""

    def __new__(
        cls,
        n: int,
        model: Optional[Model] = None,
        *,
        ground: bool = True,
        dt_s: float = 1e-3,
        substeps: int = 1,
        integrator: str = "rk4",
        friction_coefficient: float = 0.8,
        q0: Optional[ArrayLike] = None,
        qd0: Optional[ArrayLike] = None,
        auto_reset: bool = False,
    ) -> VectorSimulator: ...
    @property
    def n(self) -> int: ...
    def reset(
        self,
        q0: Optional[ArrayLike] = None,
        qd0: Optional[ArrayLike] = None,
        *,
        robots: Optional[ArrayLike] = None,
    ) -> dict[str, Any]:
        """Every robot, or only ``robots`` (indices, or a bool mask (n,)), back to time 0; ``q0``, ``qd0`` (6,) or (k, 6)."""
    def step(self, tau: ArrayLike, tau_after_impact: Optional[ArrayLike] = None) -> dict[str, Any]:
        """One period of every robot: ``t_s`` (n,), ``q``, ``qd`` (n, 6), ``impact``, ``done`` (n,), ``outcome`` (list), ``steps``."""
    @property
    def t_s(self) -> NDArray[np.float64]: ...
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def qd(self) -> NDArray[np.float64]: ...
    @property
    def steps(self) -> NDArray[np.int64]: ...
    @property
    def stance_ankle_x_m(self) -> NDArray[np.float64]: ...
    @property
    def t_step_s(self) -> NDArray[np.float64]: ...
    @property
    def outcome(self) -> list[Optional[str]]: ...
