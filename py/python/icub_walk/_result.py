"""The result of a run: :class:`SimResult`, returned by :func:`simulate` and :func:`read_mcap`."""

from __future__ import annotations

import inspect
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, fields
from typing import Any, Callable, Optional, Union

import numpy as np
from numpy.typing import NDArray

from . import _native
from ._errors import ControllerError

__all__ = ["SimResult", "simulate"]

#: The per-sample array fields of :class:`SimResult`, in order: the fields of the
#: native sample table (``_native.record_layout()["sample"]``), the one list the
#: MCAP and CSV logs are also made from.
ARRAY_FIELDS = tuple(f["name"] for f in _native.record_layout()["sample"])


def _numbers(v: list[Any]) -> Any:
    """A JSON list as the result holds it: ints stay a list of int, flags a list of
    bool, anything else a float array (``null`` as NaN)."""
    if v and all(isinstance(x, bool) for x in v):
        return [bool(x) for x in v]
    if v and all(isinstance(x, int) and not isinstance(x, bool) for x in v):
        return [int(x) for x in v]
    return np.array([float("nan") if x is None else x for x in v], dtype=float)


def summary_from_message(m: Mapping[str, Any], scenario: Optional[str] = None) -> dict[str, Any]:
    """A ``/summary`` (or ``/lateral/summary``) message as a result's ``summary``:
    every key of the message, lists of numbers as arrays (ints and flags as
    lists), the outcome as its name (``outcome``) and text (``outcome_text``), and
    the scenario's name when known. The same for a run in memory and one read
    from its log, so a field added to the message is in both."""
    out: dict[str, Any] = {}
    if "outcome" in m:
        out = {"scenario": scenario, "outcome": m["outcome"]["name"], "outcome_text": m["outcome"]["text"]}
    for k, v in m.items():
        if k != "outcome":
            out[k] = _numbers(v) if isinstance(v, list) else v
    return out


@dataclass(frozen=True, eq=False)
class SimResult:
    """One run of the simulator as numpy arrays (SI units, radians).

    ``n`` is the number of control samples (one per control period, from
    ``t = 0``). Joint arrays have six columns in the order of
    :data:`icub_walk.JOINT_NAMES`, in the stance-leg labelling current at that
    sample (the legs swap names at every touchdown).

    Attributes:
        t: (n,) simulation time, s.
        step: (n,) int, index of the current step (0-based; +1 at each touchdown).
        t_step: (n,) time since the current step began, s.
        q, qd: (n, 6) joint angles (rad) and rates (rad/s).
        q_ref, qd_ref, qdd_ref: (n, 6) the reference the controller tracks, rad,
            rad/s and rad/s^2 (with the acceleration a logged reference replays exactly).
        tau: (n, 6) joint torques applied to the plant (after clipping), N m.
        saturated: (n, 6) bool, the command exceeded the joint's torque limit.
        com: (n, 2) whole-robot centre of mass ``[x, z]`` in the world frame
            (origin at the first stance ankle), m.
        ground_reaction: (n, 2) ground force on the stance foot ``[fx, fz]``, N
            (zero in pinned runs).
        cop: (n,) centre of pressure forward of the stance ankle, m (NaN if unloaded).
        stance_ankle_x: (n,) world x of the current stance ankle, m.
        impacts: one dict per touchdown: ``t`` (s), ``step``, ``impulse`` (2,) N s,
            ``step_length`` (m), ``q_minus``, ``qd_minus``, ``q_plus``, ``qd_plus`` (6,),
            ``validity`` (``valid``, ``pulls``, ``slips``, ``no_lift_off``),
            ``kinetic_before_j``, ``kinetic_after_j``.
        summary: a dict: ``scenario`` (name, or None when read from a log),
            ``outcome`` (``completed``, ``fell``, ...), ``outcome_text``, ``completed``,
            ``steps``, ``samples``, ``duration_s``, ``distance_m``, ``rms_error_rad``,
            ``max_error_rad``, ``peak_torque_nm``, ``torque_limit_nm`` (6,) arrays
            (NaN = no limit), ``saturated_samples`` (list of 6 ints),
            ``min_balance_margin_m`` (float, or None in pinned runs). ``None`` if
            the log ends before the run's end (see ``problem``).
        tracking: statistics cut at the gait's period (the human gait's stride;
            otherwise the whole run is one period), or None when read from a log:
            ``period_s`` (float or None); per period ``t_start_s`` (k,),
            ``rms_error_rad`` (k, 6), ``rms_error_total_rad`` (k,),
            ``peak_torque_nm`` (k, 6), ``complete`` (k,) bool; ``mean_abs_torque_nm``
            (6,); ``phase_lag_s`` (6,), the delay of ``q`` behind ``q_ref`` over the
            last complete period, and ``rms_error_lag_removed_rad`` (6,), or None.
        warnings: things the run reported (e.g. a learning gain outside its bound).
        lateral: for a two-plane run (a scenario with a ``[lateral]`` table, e.g.
            ``static_walk_both_planes``), a dict of the lateral plane, one row per
            sample: ``phi``, ``phid``, ``phi_ref``, ``phid_ref``, ``phidd_ref``, ``tau`` (n, 4) in the
            order of :data:`icub_walk.LATERAL_JOINT_NAMES`, ``saturated`` (n, 4),
            ``com`` (n, 3) world ``[x, y, z]`` m, ``double_support`` (n,) bool,
            ``feet`` (n, 2, 2) world ``(x, y)`` of both ankles (foot 0: the first stance foot),
            ``margin_x``, ``margin_y``, ``margin`` (n,) COM margins over the support
            polygon m, ``foot_pitch``, ``foot_roll`` (n,) swing foot from level rad,
            ``ankle_torque`` (n, 2) N m, ``leg_shortening`` (n, 2) m, ``step`` (n,)
            lateral relabellings, ``summary`` (the totals); None for a one-plane run.
            Read from a log, the summary is the ``/lateral/summary`` message.
        problem: why reading a log stopped early (a truncated or corrupt file);
            None for a complete run.

    Dict-style access (``result["q"]``, ``"q" in result``, ``result.keys()``)
    reads the same attributes.
    """

    t: NDArray[np.float64]
    step: NDArray[np.int64]
    t_step: NDArray[np.float64]
    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    q_ref: NDArray[np.float64]
    qd_ref: NDArray[np.float64]
    qdd_ref: NDArray[np.float64]
    tau: NDArray[np.float64]
    saturated: NDArray[np.bool_]
    com: NDArray[np.float64]
    ground_reaction: NDArray[np.float64]
    cop: NDArray[np.float64]
    stance_ankle_x: NDArray[np.float64]
    impacts: list[dict[str, Any]] = field(default_factory=list)
    summary: Optional[dict[str, Any]] = None
    tracking: Optional[dict[str, Any]] = None
    warnings: list[str] = field(default_factory=list)
    lateral: Optional[dict[str, Any]] = None
    problem: Optional[str] = None
    #: Per-sample arrays of sample-table fields this class does not declare (a field
    #: added to the native table shows up here, by key and as an attribute).
    extra: dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SimResult:
        """Builds a result from a dict with the attribute names as keys; sample
        fields it does not declare go to ``extra``."""
        declared = {f.name for f in fields(cls)}
        extra = {k: d[k] for k in ARRAY_FIELDS if k in d and k not in declared}
        return cls(**{f.name: d[f.name] for f in fields(cls) if f.name in d}, extra=extra)

    def __getattr__(self, name: str) -> Any:
        # Only called for names that are not attributes: the undeclared sample fields.
        extra = self.__dict__.get("extra", {})
        if name in extra:
            return extra[name]
        raise AttributeError(name)

    @classmethod
    def from_native(cls, d: Mapping[str, Any]) -> SimResult:
        """Builds a result from the native ``_native.simulate`` output (its
        summaries still the messages a log holds)."""
        d = dict(d)
        d["summary"] = summary_from_message(d["summary"], d.get("scenario"))
        if d.get("lateral") is not None:
            d["lateral"] = dict(d["lateral"], summary=summary_from_message(d["lateral"]["summary"]))
        return cls.from_dict(d)

    @property
    def n(self) -> int:
        """Number of samples."""
        return int(self.t.shape[0])

    @property
    def error(self) -> NDArray[np.float64]:
        """Tracking error ``q_ref - q``, (n, 6), rad."""
        return self.q_ref - self.q

    @property
    def impact_times(self) -> NDArray[np.float64]:
        """Touchdown times, (number of impacts,), s."""
        return np.array([e["t"] for e in self.impacts], dtype=float)

    def keys(self) -> list[str]:
        """The attribute names usable as keys, as a list (the undeclared sample fields included)."""
        return [f.name for f in fields(self) if f.name != "extra"] + list(self.extra)

    def __getitem__(self, key: str) -> Any:
        if key not in self.keys():
            raise KeyError(key)
        return getattr(self, key)

    def __contains__(self, key: object) -> bool:
        return key in self.keys()

    def __iter__(self) -> Iterator[str]:
        return iter(self.keys())

    def __len__(self) -> int:
        return len(self.keys())

    def __repr__(self) -> str:
        s = self.summary or {}
        return (
            f"SimResult(scenario={s.get('scenario')!r}, outcome={s.get('outcome')!r}, "
            f"samples={self.n}, steps={len(self.impacts)}"
            + (f", problem={self.problem!r}" if self.problem else "")
            + ")"
        )


def _takes_qdd(update: Any) -> bool:
    """Whether ``update`` accepts a sixth positional argument (``qdd_ref``)."""
    try:
        params = inspect.signature(update).parameters.values()
    except (TypeError, ValueError):  # a builtin without a signature: the five arguments
        return False
    positional = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    return any(p.kind == p.VAR_POSITIONAL for p in params) or len(positional) >= 6


class _Function:
    """A plain function ``f(t_s, q, qd, q_ref, qd_ref[, qdd_ref]) -> tau`` as a controller."""

    def __init__(self, f: Callable[..., Any]) -> None:
        self.update = f


def simulate(
    scenario: Union[str, os.PathLike[str], Mapping[str, Any]],
    *,
    mcap: Union[str, os.PathLike[str], None] = None,
    controller: Any = None,
    reference: Optional[Mapping[str, Any]] = None,
    log_start: Union[str, float, None] = None,
) -> SimResult:
    """Runs a scenario and returns its record as a :class:`SimResult`.

    ``scenario``: a built-in name (:func:`scenarios`), a path to a scenario
    ``.toml`` file, or a dict with the same layout as the TOML (``name``,
    ``sim``, ``gait``, ``controller``, ``initial``; :func:`scenario` gives the
    dict of a built-in one to edit). ``mcap``: also write the MCAP log there,
    as the ``icub-sim`` CLI does (read it back with :func:`read_mcap`).
    ``log_start``: the log's time base, ``"now"`` (the wall clock at the run's
    start) or seconds since the Unix epoch, so that viewers such as Foxglove show
    real dates; default None: the simulated time from 0 (1970 in a viewer). The
    messages keep the simulated time in ``t_s`` either way.

    ``controller``: your own controller in place of the scenario's
    ``[controller]``: an object whose ``update(t_s, q, qd, q_ref, qd_ref)``
    returns the joint torques (6,) in N m for the measured angles ``q`` (rad) and
    rates ``qd`` (rad/s) and the reference; if ``update`` takes a sixth argument
    it also gets the reference's accelerations ``qdd_ref`` (rad/s^2). Optional
    methods: ``on_impact(q_before, qd_before, q_after, qd_after)`` at a
    touchdown (after: relabelled, the new stance leg first) and
    ``applied(tau)``, the torque the plant got at the period's start (clipped at
    the limits; after a touchdown inside the period, ``update`` is called again
    and its torque held for the rest of the period). A plain
    function is taken as ``update``. It is called every control period with the
    GIL held.

    ``reference``: a reference from arrays in place of the scenario's
    ``[gait]``: a dict with ``t_s`` (n,) s strictly increasing, ``q`` (n, 6)
    rad, optionally ``qd`` (n, 6) rad/s and ``qdd`` (n, 6) rad/s^2, ``periodic``
    (bool: the last row equals the first, and the reference repeats) and
    ``time`` (``"run"``, the default: the run's clock; ``"step"``: restarting at
    every touchdown). Splined: angles only, a C2 cubic spline (natural or
    periodic); with rates, the cubic Hermite; with accelerations too, the
    quintic Hermite. The run starts from its first row unless the scenario's
    ``[initial]`` says otherwise. The scenario's own controller (PD, LQR,
    repetitive) tracks it unless ``controller`` is given too.

    Without a Python controller the run releases the GIL. Raises
    :class:`ScenarioError` (a ``ValueError``) naming the key for a bad scenario,
    ``ValueError`` naming the key or row for a bad reference, ``TypeError`` for
    another argument type, ``OSError`` if the log cannot be created, and
    :class:`ControllerError` if the controller raised or returned a malformed
    torque: the run ended there (outcome ``controller_failed``), its log keeps
    every period before, the result so far is the error's ``result`` and the
    controller's own exception its ``__cause__``.
    """
    if controller is not None and not hasattr(controller, "update") and callable(controller):
        controller = _Function(controller)
    with_qdd = controller is not None and _takes_qdd(getattr(controller, "update", None))
    raw = dict(
        _native.simulate(
            scenario,
            mcap=mcap,
            controller=controller,
            controller_qdd=with_qdd,
            reference=reference,
            log_start=log_start,
        )
    )
    raised = raw.pop("controller_error", None)
    result = SimResult.from_native(raw)
    if raised is not None:
        summary = result.summary or {}
        err = ControllerError(str(summary.get("outcome_text", "the controller raised")), result=result)
        raise err from raised
    return result
