"""python-control interop: linearisations and discrete designs as ``control.StateSpace``.

python-control is optional (``pip install control``); these functions import it
when called and raise ``ImportError`` naming the package if it is missing.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["to_statespace", "closed_loop"]


def _control() -> Any:
    try:
        import control
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("this icub_walk function needs python-control: pip install control") from e
    return control


def _matrices(system: Any) -> tuple[np.ndarray, np.ndarray]:
    try:
        a, b = system
    except (TypeError, ValueError):
        raise ValueError("system: expected a pair (A, B), e.g. Model.linearize(q0) or c2d(A, B, dt)") from None
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"A: expected a square matrix, got shape {a.shape}")
    if b.ndim != 2 or b.shape[0] != a.shape[0]:
        raise ValueError(f"B: expected shape ({a.shape[0]}, m), got {b.shape}")
    _finite("A", a)
    _finite("B", b)
    return a, b


def _finite(name: str, x: np.ndarray) -> None:
    """NaN or infinity (also what ``None`` entries of an object array become) is refused by name."""
    bad = np.argwhere(~np.isfinite(x))
    if bad.size:
        at = tuple(int(i) for i in bad[0])
        raise ValueError(f"{name}{list(at)} is not finite ({x[at]})")


def _dt(dt: Optional[float]) -> float:
    if dt is None:
        return 0.0
    dt = float(dt)
    if not (np.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt: expected None (continuous time) or a sample period > 0 s, got {dt}")
    return dt


def to_statespace(
    system: tuple[ArrayLike, ArrayLike],
    dt: Optional[float] = None,
    *,
    C: Optional[ArrayLike] = None,
    D: Optional[ArrayLike] = None,
) -> Any:
    """A python-control ``StateSpace`` of ``system = (A, B)``.

    ``system``: the pair of ``Model.linearize(q0)`` (continuous time: leave
    ``dt=None``) or of ``c2d(A, B, dt)`` (discrete: pass the same ``dt`` in s).
    ``C`` defaults to the identity (the full state is the output: ``q - q0``
    then ``qd``) and ``D`` to zeros. Units follow the system: for the iCub
    linearisation, inputs are ``tau - g(q0)`` in N m, states rad and rad/s.
    """
    control = _control()
    a, b = _matrices(system)
    n, m = b.shape
    c = np.eye(n) if C is None else np.atleast_2d(np.asarray(C, dtype=float))
    d = np.zeros((c.shape[0], m)) if D is None else np.atleast_2d(np.asarray(D, dtype=float))
    if c.shape[1] != n:
        raise ValueError(f"C: expected shape (p, {n}), got {c.shape}")
    if d.shape != (c.shape[0], m):
        raise ValueError(f"D: expected shape ({c.shape[0]}, {m}), got {d.shape}")
    _finite("C", c)
    _finite("D", d)
    return control.StateSpace(a, b, c, d, _dt(dt))


def closed_loop(
    system: tuple[ArrayLike, ArrayLike],
    K: ArrayLike,
    dt: Optional[float] = None,
) -> Any:
    """The state-feedback loop ``u = -K x + v`` around ``system = (A, B)`` as a ``StateSpace``.

    ``x' = (A - B K) x + B v`` (or ``x[k+1]`` = the same with ``dt``), output the
    full state. ``K``: (m, n), e.g. from ``dlqr(Phi, Gamma, Q, R)`` with
    ``(Phi, Gamma) = c2d(A, B, dt)``; the closed-loop poles are then ``dlqr``'s ``E``.
    """
    a, b = _matrices(system)
    k = np.atleast_2d(np.asarray(K, dtype=float))
    if k.shape != (b.shape[1], a.shape[0]):
        raise ValueError(f"K: expected shape ({b.shape[1]}, {a.shape[0]}), got {k.shape}")
    _finite("K", k)
    return to_statespace((a - b @ k, b), dt)
