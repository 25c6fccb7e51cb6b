"""Reading MCAP run logs (written by ``icub-sim run`` or ``simulate(..., mcap=path)``)
back into a :class:`SimResult`, with the official ``mcap`` reader.

The log layout (topics, JSON fields) is documented in ``crates/icub-sim/src/log/mod.rs``
and ``docs/python.md``. Every number is written by ``serde_json`` with exact float
round-tripping, so the arrays read back equal the simulated ones bit for bit.
"""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Union

import numpy as np

from ._errors import LogError
from ._result import SimResult

__all__ = ["read_mcap"]

_PER_SAMPLE = ("/joint_state", "/reference", "/torque", "/com", "/ground_reaction")
_MAGIC = b"\x89MCAP0\r\n"


def _nan(v: Optional[float]) -> float:
    return float("nan") if v is None else float(v)


def _summary(m: dict[str, Any]) -> dict[str, Any]:
    return {
        "scenario": None,
        "outcome": m["outcome"]["name"],
        "outcome_text": m["outcome"]["text"],
        "completed": bool(m["completed"]),
        "steps": int(m["steps"]),
        "samples": int(m["samples"]),
        "duration_s": float(m["duration_s"]),
        "distance_m": float(m["distance_m"]),
        "rms_error_rad": np.array(m["rms_error_rad"], dtype=float),
        "max_error_rad": np.array(m["max_error_rad"], dtype=float),
        "peak_torque_nm": np.array([_nan(v) for v in m["peak_torque_nm"]], dtype=float),
        "torque_limit_nm": np.array([_nan(v) for v in m["torque_limit_nm"]], dtype=float),
        "saturated_samples": [int(v) for v in m["saturated_samples"]],
        "min_balance_margin_m": m["min_balance_margin_m"],
    }


def _impact(m: dict[str, Any]) -> dict[str, Any]:
    return {
        "t": float(m["t_s"]),
        "step": int(m["step"]),
        "impulse": np.array([m["impulse_x_ns"], m["impulse_z_ns"]], dtype=float),
        "step_length": float(m["step_length_m"]),
        "q_minus": np.array(m["q_minus_rad"], dtype=float),
        "qd_minus": np.array(m["qd_minus_rad_s"], dtype=float),
        "q_plus": np.array(m["q_plus_rad"], dtype=float),
        "qd_plus": np.array(m["qd_plus_rad_s"], dtype=float),
        "validity": m["validity"],
        "kinetic_before_j": float(m["kinetic_before_j"]),
        "kinetic_after_j": float(m["kinetic_after_j"]),
    }


def _rows(msgs: list[dict[str, Any]], key: str, n: int, cols: int) -> np.ndarray:
    a = np.array([m[key] for m in msgs[:n]], dtype=float)
    return a.reshape(n, cols)


_LATERAL = ("/lateral/joint_state", "/lateral/reference", "/lateral/torque", "/support", "/swing_foot")


def _lateral(by_topic: dict[str, list[dict[str, Any]]], n: int) -> Optional[dict[str, Any]]:
    """The lateral arrays of a two-plane log (``SimResult.lateral``), cut at the sagittal
    sample count ``n``; None for a one-plane log."""
    if not by_topic["/lateral/joint_state"]:
        return None
    n = min([n] + [len(by_topic[t]) for t in _LATERAL])
    js, ref, tq, sup, foot = (by_topic[t] for t in _LATERAL)
    summary = by_topic["/lateral/summary"][-1] if by_topic["/lateral/summary"] else None
    if summary is not None:
        summary = dict(summary)
        for key in ("rms_error_rad", "max_error_rad", "peak_torque_nm", "torque_limit_nm"):
            summary[key] = np.array([_nan(v) for v in summary[key]], dtype=float)
    return {
        "t": np.array([m["t_s"] for m in js[:n]], dtype=float),
        "step": np.array([m["step"] for m in js[:n]], dtype=np.int64),
        "phi": _rows(js, "phi_rad", n, 4),
        "phid": _rows(js, "phid_rad_s", n, 4),
        "phi_ref": _rows(ref, "phi_ref_rad", n, 4),
        "phid_ref": _rows(ref, "phid_ref_rad_s", n, 4),
        "tau": _rows(tq, "tau_nm", n, 4),
        "saturated": np.array([m["saturated"] for m in tq[:n]], dtype=bool).reshape(n, 4),
        "com": np.array([[m["com_m"]["x"], m["com_m"]["y"], m["com_m"]["z"]] for m in sup[:n]], dtype=float).reshape(
            n, 3
        ),
        "double_support": np.array([m["double_support"] for m in sup[:n]], dtype=bool),
        "feet": np.array([m["feet_m"] for m in sup[:n]], dtype=float).reshape(n, 2, 2),
        "margin_x": np.array([m["margin_x_m"] for m in sup[:n]], dtype=float),
        "margin_y": np.array([m["margin_y_m"] for m in sup[:n]], dtype=float),
        "margin": np.array([m["margin_m"] for m in sup[:n]], dtype=float),
        "foot_pitch": np.array([m["pitch_rad"] for m in foot[:n]], dtype=float),
        "foot_roll": np.array([m["roll_rad"] for m in foot[:n]], dtype=float),
        "ankle_torque": np.array([[m["pitch_torque_nm"], m["roll_torque_nm"]] for m in foot[:n]], dtype=float).reshape(
            n, 2
        ),
        "leg_shortening": _rows(sup, "leg_shortening_m", n, 2),
        "summary": summary,
    }


def read_mcap(path: Union[str, os.PathLike[str]]) -> SimResult:
    """Reads an MCAP run log back into a :class:`SimResult`.

    The arrays hold every complete sample (all five per-sample topics present),
    ``impacts`` every ``/events`` message, and ``summary`` the ``/summary``
    message in the layout of :func:`simulate`'s (``scenario`` is None: logs do
    not store it; nor do they store ``tracking``, which is None, or ``warnings``);
    a two-plane log's lateral topics fill ``lateral`` (its ``summary`` is the
    ``/lateral/summary`` message, or None for a cut log). A log whose writer was killed is read up to its last flushed
    chunk: then ``summary`` is None and ``problem`` says where reading stopped.

    Needs the ``mcap`` package (``pip install mcap``). Raises ``OSError`` if the
    file cannot be opened and :class:`LogError` (a ``ValueError``) if it is not
    an MCAP file or holds messages that are not a run log's.
    """
    try:
        from mcap.exceptions import McapError
        from mcap.reader import NonSeekingReader
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("icub_walk.read_mcap needs the `mcap` package: pip install mcap") from e

    by_topic: dict[str, list[dict[str, Any]]] = {
        t: [] for t in _PER_SAMPLE + ("/events", "/summary") + _LATERAL + ("/lateral/summary",)
    }
    problem: Optional[str] = None
    with open(path, "rb") as f:
        if f.read(len(_MAGIC)) != _MAGIC:
            raise LogError(f"`{os.fspath(path)}` is not an MCAP file (no MCAP magic at its start)")
        f.seek(0)
        try:
            # log_time_order=False: messages as stored, so a cut file keeps what came before the cut.
            for _, channel, message in NonSeekingReader(f, validate_crcs=True).iter_messages(
                log_time_order=False
            ):
                if channel.topic in by_topic:
                    by_topic[channel.topic].append(json.loads(message.data))
        except (McapError, EOFError, ValueError) as e:
            problem = f"{type(e).__name__}: {e}"

    n = min(len(by_topic[t]) for t in _PER_SAMPLE)
    js, ref, tq, com, gr = (by_topic[t] for t in _PER_SAMPLE)
    try:
        d: dict[str, Any] = {
            "t": np.array([m["t_s"] for m in js[:n]], dtype=float),
            "step": np.array([m["step"] for m in js[:n]], dtype=np.int64),
            "t_step": np.array([m["t_step_s"] for m in js[:n]], dtype=float),
            "q": _rows(js, "q_rad", n, 6),
            "qd": _rows(js, "qd_rad_s", n, 6),
            "q_ref": _rows(ref, "q_ref_rad", n, 6),
            "qd_ref": _rows(ref, "qd_ref_rad_s", n, 6),
            "tau": _rows(tq, "tau_nm", n, 6),
            "saturated": np.array([m["saturated"] for m in tq[:n]], dtype=bool).reshape(n, 6),
            "com": np.array([[m["x_m"], m["z_m"]] for m in com[:n]], dtype=float).reshape(n, 2),
            "ground_reaction": np.array([[m["fx_n"], m["fz_n"]] for m in gr[:n]], dtype=float).reshape(n, 2),
            "cop": np.array([_nan(m["cop_m"]) for m in gr[:n]], dtype=float),
            "stance_ankle_x": np.array([m["stance_ankle_x_m"] for m in com[:n]], dtype=float),
            "impacts": [_impact(m) for m in by_topic["/events"]],
            "summary": _summary(by_topic["/summary"][-1]) if by_topic["/summary"] else None,
            "lateral": _lateral(by_topic, n),
            "problem": problem,
        }
    except (KeyError, TypeError, ValueError) as e:
        raise LogError(f"`{os.fspath(path)}` is not an icub-walk run log: bad message ({type(e).__name__}: {e})") from e
    if d["summary"] is None and problem is None:
        d["problem"] = "the log has no /summary message (the run did not finish)"
    return SimResult.from_dict(d)
