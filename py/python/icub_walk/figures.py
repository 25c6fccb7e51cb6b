"""Our versions of the report's Figures 7 and 11-23, and a stick-figure walk (GIF).

Run ``python -m icub_walk.figures --out DIR`` (``--help`` for the options). Every
figure comes from a built-in scenario run with :func:`icub_walk.simulate`
(matplotlib, Agg backend; needs ``matplotlib`` and, for the GIF, ``pillow``):

======  ====================  ===============================================================
figure  scenario              content
======  ====================  ===============================================================
7       static_step_lqr       LQR + observer tracking one static-gait step (q and q_ref)
7b      static_walk_lqr       the same controller walking three static steps on the ground
11      static_step_lqr       the static gait of Table 1 with the Table 2 timing (q_ref)
12      fast_static_pd        the fast static gait, 0.1 s per transition (q_ref)
13, 14  fast_static_pd        second-order PD: tracking error and joint torques
15      human_pd              the human-gait references (ankle, knee, hip)
16      human_pd              their amplitude spectrum (FFT over the run) against wn
17, 18  human_pd              second-order PD: tracking error and torques
19      human_pd              actual gait shifted by its lag against the reference
20, 21  human_pd_rc           PD + repetitive control: tracking error and torques; 20b the
                              RMS error per stride against human_pd's
22      human_pd_smoothed     original against modified (smoothed) ankle reference
23      human_pd_smoothed     torques with the smoothed reference (against human_pd's)
walk    walk_pd               stick-figure animation of the multi-step walk (GIF)
======  ====================  ===============================================================

A figure whose scenario is not built in (or fails to run) is skipped with a
message naming it; the command then exits with status 3 after writing the others.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np

from . import JOINT_NAMES, IcubWalkError, Model, SimResult, scenario, simulate

__all__ = ["FIGURES", "Runs", "main", "make_figures"]

# Report Table 2 (s per transition between the 13 set points). The printed
# "70.18" for 10-11 is 0.18: the row then sums to the stated 12.57 s.
TABLE2_S = (1.19, 1.38, 1.29, 0.84, 1.25, 1.27, 1.28, 1.27, 1.26, 0.18, 0.71, 0.65)
JOINT_LABELS = ("stance ankle θ1", "stance knee θ2", "stance hip θ3", "trunk θ4", "swing hip θ5", "swing knee θ6")


class ScenarioMissing(Exception):
    """A figure's scenario is not built in or does not run."""


class Runs:
    """Runs each scenario once, on demand; ``max_duration_s`` caps the simulated time."""

    def __init__(self, max_duration_s: Optional[float] = None) -> None:
        self.max_duration_s = max_duration_s
        self._cache: dict[str, SimResult] = {}
        self._dicts: dict[str, dict[str, Any]] = {}

    def spec(self, name: str) -> dict[str, Any]:
        if name not in self._dicts:
            try:
                self._dicts[name] = scenario(name)
            except IcubWalkError as e:
                raise ScenarioMissing(f"scenario `{name}` is not available: {e}") from e
        return self._dicts[name]

    def __call__(self, name: str) -> SimResult:
        if name not in self._cache:
            sc = dict(self.spec(name))
            if self.max_duration_s is not None:
                sim = dict(sc.get("sim", {}))
                sim["duration_s"] = min(float(sim.get("duration_s", 10.0)), self.max_duration_s)
                sc["sim"] = sim
            try:
                self._cache[name] = simulate(sc)
            except IcubWalkError as e:
                raise ScenarioMissing(f"scenario `{name}` does not run: {e}") from e
        return self._cache[name]


# ---------------------------------------------------------------------------
# Helpers


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _grid(title: str, joints: Sequence[int] = range(6), ncols: int = 2) -> tuple[Any, list[Any]]:
    plt = _plt()
    joints = list(joints)
    nrows = math.ceil(len(joints) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(11, 2.6 * nrows + 0.6), sharex=True, squeeze=False)
    fig.suptitle(title)
    flat = list(axes.flat)
    for ax in flat[len(joints):]:
        ax.set_visible(False)
    for i, ax in enumerate(flat[: len(joints)]):
        ax.grid(True, alpha=0.3)
        ax.set_title(JOINT_LABELS[joints[i]], fontsize=10)
    for ax in flat[max(0, len(joints) - ncols): len(joints)]:
        ax.set_xlabel("time (s)")
    return fig, flat[: len(joints)]


def _title(text: str, *runs: SimResult) -> str:
    """The title, with a warning for each run that did not complete (diverged, fell, ...)."""
    for r in runs:
        sm = r.summary or {}
        if not sm.get("completed", False):
            what = sm.get("outcome_text") or r.problem or "incomplete"
            text += f"\n[{sm.get('scenario') or 'run'} did not complete: {what}, at t = {r.t[-1]:.2f} s]"
    return text


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)
    return path


def _mark_impacts(ax: Any, r: SimResult) -> None:
    for i, t in enumerate(r.impact_times):
        ax.axvline(t, color="0.6", lw=0.8, ls=":", label="touchdown" if i == 0 else None)


def _tracking(r: SimResult, title: str, path: Path) -> Path:
    fig, axes = _grid(_title(title, r))
    for j, ax in enumerate(axes):
        ax.plot(r.t, r.q_ref[:, j], "r:", lw=1.6, label="reference")
        ax.plot(r.t, r.q[:, j], "b-", lw=1.0, label="actual")
        _mark_impacts(ax, r)
        ax.set_ylabel("angle (rad)")
    axes[0].legend(loc="best", fontsize=8)
    return _save(fig, path)


def _references(r: SimResult, title: str, path: Path, set_points: Optional[np.ndarray] = None) -> Path:
    fig, axes = _grid(_title(title, r))
    for j, ax in enumerate(axes):
        ax.plot(r.t, r.q_ref[:, j], "b-", lw=1.2, label="reference q_ref")
        if set_points is not None:
            k = np.searchsorted(r.t, set_points).clip(0, r.n - 1)
            ax.plot(r.t[k], r.q_ref[k, j], "ko", ms=3, label="set points (Table 1)")
        ax.set_ylabel("angle (rad)")
    axes[0].legend(loc="best", fontsize=8)
    return _save(fig, path)


def _errors(r: SimResult, title: str, path: Path) -> Path:
    fig, axes = _grid(_title(title, r))
    e = r.error
    for j, ax in enumerate(axes):
        ax.plot(r.t, e[:, j], "b-", lw=1.0, label="q_ref − q")
        ax.axhline(0.0, color="k", lw=0.5)
        _mark_impacts(ax, r)
        ax.set_ylabel("error (rad)")
    axes[0].legend(loc="best", fontsize=8)
    return _save(fig, path)


def _torques(r: SimResult, title: str, path: Path, other: Optional[tuple[SimResult, str]] = None) -> Path:
    fig, axes = _grid(_title(title, r, *([other[0]] if other else [])))
    limits = r.summary["torque_limit_nm"] if r.summary else [float("nan")] * 6
    for j, ax in enumerate(axes):
        if other is not None:
            ax.plot(other[0].t, other[0].tau[:, j], color="0.65", lw=0.9, label=other[1])
        ax.plot(r.t, r.tau[:, j], "b-", lw=1.0, label="applied torque τ")
        if np.isfinite(limits[j]):
            ax.axhline(limits[j], color="r", lw=0.8, ls="--", label="iCub torque limit")
            ax.axhline(-limits[j], color="r", lw=0.8, ls="--")
        _mark_impacts(ax, r)
        ax.set_ylabel("torque (N m)")
    axes[0].legend(loc="best", fontsize=8)
    return _save(fig, path)


def _lag_samples(ref: np.ndarray, act: np.ndarray, max_lag: int) -> int:
    """The delay d (samples, >= 0) maximising the correlation of act[k + d] with ref[k]."""
    ref = ref - ref.mean()
    act = act - act.mean()
    best, best_c = 0, -np.inf
    n = len(ref)
    for d in range(0, min(max_lag, n // 2) + 1):
        c = float(np.dot(ref[: n - d], act[d:])) / (n - d)
        if c > best_c:
            best, best_c = d, c
    return best


# ---------------------------------------------------------------------------
# The figures. Each takes (runs, out_dir) and returns the paths it wrote.

HUMAN_JOINTS = (0, 1, 2)  # the report's ankle, knee and hip (stance leg)


def fig07(runs: Runs, out: Path) -> list[Path]:
    r = runs("static_step_lqr")
    p = [_tracking(r, "Figure 7: one static-gait step, pinned, observer + integral LQR (static_step_lqr)",
                   out / "fig07_static_lqr_tracking.png")]
    w = runs("static_walk_lqr")
    p.append(_tracking(w, "Figure 7 (ground): three static steps with impacts, observer + integral LQR "
                          "(static_walk_lqr)", out / "fig07b_static_walk_lqr_tracking.png"))
    return p


def fig11(runs: Runs, out: Path) -> list[Path]:
    r = runs("static_step_lqr")
    sp = np.concatenate([[0.0], np.cumsum(TABLE2_S)])
    return [_references(r, "Figure 11: static gait, Table 1 set points with Table 2 timing (12.57 s a step)",
                        out / "fig11_static_gait.png", sp[sp <= r.t[-1] + 1e-9])]


def fig12(runs: Runs, out: Path) -> list[Path]:
    r = runs("fast_static_pd")
    sp = np.arange(13) * 0.1
    return [_references(r, "Figure 12: fast static gait, 0.1 s per transition (fast_static_pd)",
                        out / "fig12_fast_static_gait.png", sp[sp <= r.t[-1] + 1e-9])]


def fig13(runs: Runs, out: Path) -> list[Path]:
    return [_errors(runs("fast_static_pd"), "Figure 13: tracking error, fast static gait, second-order PD "
                    "(wn 50 rad/s, ζ 0.9)", out / "fig13_fast_static_pd_error.png")]


def fig14(runs: Runs, out: Path) -> list[Path]:
    return [_torques(runs("fast_static_pd"), "Figure 14: joint torques, fast static gait, second-order PD "
                     "(ideal motors: not clipped)", out / "fig14_fast_static_pd_torques.png")]


def fig15(runs: Runs, out: Path) -> list[Path]:
    r = runs("human_pd")
    fig, axes = _grid("Figure 15: human-gait references (Winter), filtered and repeated (human_pd)",
                      HUMAN_JOINTS, ncols=1)  # the reference is plotted whatever the outcome
    pair = {1: 5, 2: 4}  # the swing leg's knee and hip: the same joint half a stride later
    for ax, j in zip(axes, HUMAN_JOINTS):
        ax.plot(r.t, r.q_ref[:, j], "b-", lw=1.2, label=f"{JOINT_NAMES[j]} (stance leg)")
        if j in pair:
            ax.plot(r.t, r.q_ref[:, pair[j]], "g--", lw=1.0, label=f"{JOINT_NAMES[pair[j]]} (swing leg)")
        ax.set_ylabel("angle (rad)")
        ax.legend(loc="upper right", fontsize=8)
    return [_save(fig, out / "fig15_human_gait_references.png")]


def fig16(runs: Runs, out: Path) -> list[Path]:
    r = runs("human_pd")
    wn = runs.spec("human_pd").get("controller", {}).get("wn_rad_s")
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    fig.suptitle("Figure 16: amplitude spectrum of the filtered human-gait references (human_pd)")
    dt = float(np.median(np.diff(r.t)))
    n = r.n
    w = np.hanning(n)
    omega = 2.0 * np.pi * np.fft.rfftfreq(n, dt)
    for ax, j in zip(axes, HUMAN_JOINTS):
        x = r.q_ref[:, j] - r.q_ref[:, j].mean()
        amp = 2.0 * np.abs(np.fft.rfft(x * w)) / w.sum()
        ax.semilogy(omega, np.maximum(amp, 1e-12), "b-", lw=1.0, label=f"|FFT| of {JOINT_NAMES[j]} reference")
        if wn:
            ax.axvline(float(wn), color="r", ls="--", lw=1.0, label=f"controller wn = {float(wn):g} rad/s")
        ax.set_xlim(0.0, 120.0)
        ax.set_ylim(1e-7, None)
        ax.set_ylabel("amplitude (rad)")
        ax.set_title(JOINT_LABELS[j], fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("frequency ω (rad/s)")
    return [_save(fig, out / "fig16_human_gait_spectrum.png")]


def fig17(runs: Runs, out: Path) -> list[Path]:
    return [_errors(runs("human_pd"), "Figure 17: tracking error, human gait, second-order PD",
                    out / "fig17_human_pd_error.png")]


def fig18(runs: Runs, out: Path) -> list[Path]:
    return [_torques(runs("human_pd"), "Figure 18: joint torques, human gait, second-order PD",
                     out / "fig18_human_pd_torques.png")]


def fig19(runs: Runs, out: Path) -> list[Path]:
    r = runs("human_pd")
    dt = float(np.median(np.diff(r.t)))
    half = r.n // 2  # the second half: past the start-up transient
    lags = (r.tracking or {}).get("phase_lag_s")  # the engine's, over the last complete stride
    fig, axes = _grid(_title("Figure 19: actual gait shifted back by its lag against the reference (human_pd)", r),
                      HUMAN_JOINTS, ncols=1)
    for ax, j in zip(axes, HUMAN_JOINTS):
        if lags is not None:
            d = int(round(float(lags[j]) / dt))
        else:
            d = _lag_samples(r.q_ref[half:, j], r.q[half:, j], int(0.2 / dt))
        ax.plot(r.t, r.q_ref[:, j], "r:", lw=1.6, label="reference")
        ax.plot(r.t, r.q[:, j], "b-", lw=0.8, alpha=0.5, label="actual")
        shift = f"actual shifted back by {d * dt * 1e3:.0f} ms (its lag)" if d else "actual (lag 0 ms)"
        if d >= 0:
            ax.plot(r.t[: r.n - d], r.q[d:, j], "k-", lw=1.0, label=shift)
        else:
            ax.plot(r.t[-d:], r.q[: r.n + d, j], "k-", lw=1.0, label=shift)
        removed = (r.tracking or {}).get("rms_error_lag_removed_rad")
        if removed is not None and r.summary is not None:
            ax.set_title(f"{JOINT_LABELS[j]}: RMS error {r.summary['rms_error_rad'][j]:.3f} rad, "
                         f"with the lag removed {removed[j]:.3f} rad (last stride)", fontsize=10)
        ax.set_ylabel("angle (rad)")
        ax.legend(loc="upper right", fontsize=8)
    return [_save(fig, out / "fig19_human_pd_phase_shift.png")]


def fig20(runs: Runs, out: Path) -> list[Path]:
    rc = runs("human_pd_rc")
    paths = [_errors(rc, "Figure 20: tracking error, human gait, second-order PD + repetitive control",
                     out / "fig20_human_pd_rc_error.png")]
    pd = runs("human_pd")
    if rc.tracking and pd.tracking and rc.tracking.get("period_s"):
        plt = _plt()
        fig, ax = plt.subplots(figsize=(8, 4))
        for tr, style, label in ((pd.tracking, "rs-", "PD (human_pd)"),
                                 (rc.tracking, "bo-", "PD + repetitive control (human_pd_rc)")):
            k = np.arange(1, len(tr["t_start_s"]) + 1)
            ax.semilogy(k, tr["rms_error_total_rad"], style, label=label)
        ax.set_xlabel("stride (period of the reference)")
        ax.set_ylabel("RMS error over the stride, all joints (rad)")
        ax.set_title(_title("Figure 20 (per stride): RMS tracking error, PD against PD + RC", rc, pd), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        paths.append(_save(fig, out / "fig20b_human_rc_rms_per_stride.png"))
    return paths


def fig21(runs: Runs, out: Path) -> list[Path]:
    return [_torques(runs("human_pd_rc"), "Figure 21: joint torques, human gait, second-order PD + repetitive control",
                     out / "fig21_human_pd_rc_torques.png")]


def fig22(runs: Runs, out: Path) -> list[Path]:
    a, b = runs("human_pd"), runs("human_pd_smoothed")
    plt = _plt()
    fig = plt.figure(figsize=(11, 7))
    top = fig.add_subplot(2, 1, 1)
    za = fig.add_subplot(2, 2, 3)
    zr = fig.add_subplot(2, 2, 4)
    fig.suptitle("Figure 22: original and modified (smoothed) stance-ankle reference θ1")
    top.plot(a.t, a.q_ref[:, 0], "r-", lw=1.2, label="original ankle reference (human_pd)")
    top.plot(b.t, b.q_ref[:, 0], "b--", lw=1.2, label="modified ankle reference (human_pd_smoothed)")
    top.set_ylabel("angle (rad)")
    # Zoom on the first stride boundary: where the two references first differ.
    n = min(a.n, b.n)
    diff = np.nonzero(np.abs(a.q_ref[:n, 0] - b.q_ref[:n, 0]) > 1e-12)[0]
    if diff.size:
        i0 = int(diff[0])
        gap = np.nonzero(np.diff(diff) > 1)[0]
        i1 = int(diff[gap[0]]) if gap.size else int(diff[-1])
        pad = max(20, (i1 - i0) // 2)
        k = slice(max(0, i0 - pad), min(n, i1 + pad))
        top.axvspan(a.t[i0], a.t[i1], color="0.85", label="modified window (zoomed below)")
    else:
        k = slice(0, n)
    za.plot(a.t[k], a.q_ref[k, 0], "r-", lw=1.4, label="original")
    za.plot(b.t[k], b.q_ref[k, 0], "b--", lw=1.4, label="modified")
    za.set_ylabel("angle (rad)")
    za.set_title("angle at the stride boundary", fontsize=10)
    zr.plot(a.t[k], a.qd_ref[k, 0], "r-", lw=1.4, label="original")
    zr.plot(b.t[k], b.qd_ref[k, 0], "b--", lw=1.4, label="modified")
    zr.set_ylabel("rate (rad/s)")
    zr.set_title("reference rate at the stride boundary", fontsize=10)
    for ax in (top, za, zr):
        ax.set_xlabel("time (s)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    return [_save(fig, out / "fig22_ankle_reference_smoothed.png")]


def fig23(runs: Runs, out: Path) -> list[Path]:
    b, a = runs("human_pd_smoothed"), runs("human_pd")
    return [_torques(b, "Figure 23: joint torques with the modified ankle reference (human_pd_smoothed)",
                     out / "fig23_human_pd_smoothed_torques.png", other=(a, "original reference (human_pd)"))]


def walk_animation(runs: Runs, out: Path, fps: float = 20.0, max_frames: Optional[int] = None) -> list[Path]:
    """Stick figure of walk_pd on the ground, with the COM, its ground projection and the support foot."""
    r = runs("walk_pd")
    model = Model()
    p = model.params
    foot = p["foot"]
    h, front, back = foot["ankle_height_m"], foot["sole_front_m"], foot["sole_back_m"]
    trunk_len = 2.0 * p["trunk"]["com_from_waist_m"]  # drawn to twice its CoM distance (the model has no length)
    dt = float(np.median(np.diff(r.t)))
    every = max(1, int(round(1.0 / (fps * dt))))
    frames = list(range(0, r.n, every))
    if max_frames is not None:
        frames = frames[:max_frames]
    plt = _plt()
    from matplotlib.animation import FuncAnimation, PillowWriter

    x_lo = float(np.min(r.stance_ankle_x)) - 0.3
    x_hi = float(np.max(r.stance_ankle_x)) + 0.35
    fig, ax = plt.subplots(figsize=(8, 4.6))
    ax.set_xlim(x_lo, x_hi)
    ax.set_ylim(-h - 0.03, 0.85)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.axhspan(-h - 0.03, -h, color="0.85")
    ax.axhline(-h, color="k", lw=1.0)
    (stance,) = ax.plot([], [], "-o", color="tab:blue", lw=3, ms=4, label="stance leg")
    (swing,) = ax.plot([], [], "-o", color="tab:green", lw=3, ms=4, label="swing leg")
    (body,) = ax.plot([], [], "-", color="0.3", lw=5, label="pelvis and trunk")
    (support,) = ax.plot([], [], "-", color="tab:orange", lw=5, solid_capstyle="butt", label="support foot")
    (swing_foot,) = ax.plot([], [], "-", color="tab:green", lw=3, solid_capstyle="butt")
    (com,) = ax.plot([], [], "o", color="tab:red", ms=8, label="COM")
    (com_proj,) = ax.plot([], [], ":", color="tab:red", lw=1.0)
    (trail,) = ax.plot([], [], "-", color="tab:red", lw=0.8, alpha=0.5)
    text = ax.text(0.01, 0.95, "", transform=ax.transAxes, va="top", fontsize=9)
    fig.legend(loc="lower center", fontsize=8, ncol=6, frameon=False)
    ax.set_title("walk_pd: 8 cm steps, computed-torque PD, on the ground (trunk drawn to twice its COM height)",
                 fontsize=9)
    fig.subplots_adjust(left=0.08, right=0.99, top=0.93, bottom=0.16)

    def draw(k: int) -> tuple[Any, ...]:
        q = r.q[k]
        x0 = float(r.stance_ankle_x[k])
        pts = model.joint_positions(q) + np.array([x0, 0.0])
        a4 = float(q[0] + q[1] + q[2] + q[3])
        head = pts[3] + trunk_len * np.array([math.sin(a4), math.cos(a4)])
        stance.set_data(pts[[0, 1, 2], 0], pts[[0, 1, 2], 1])
        swing.set_data(pts[[2, 4, 5], 0], pts[[2, 4, 5], 1])
        body.set_data([pts[2, 0], pts[3, 0], head[0]], [pts[2, 1], pts[3, 1], head[1]])
        support.set_data([x0 - back, x0 + front], [-h, -h])
        sa = pts[5]
        swing_foot.set_data([sa[0] - back, sa[0] + front], [sa[1] - h, sa[1] - h])
        c = r.com[k]
        com.set_data([c[0]], [c[1]])
        com_proj.set_data([c[0], c[0]], [c[1], -h])
        trail.set_data(r.com[: k + 1, 0], r.com[: k + 1, 1])
        text.set_text(f"t = {r.t[k]:5.2f} s   step {int(r.step[k])}")
        return stance, swing, body, support, swing_foot, com, com_proj, trail, text

    anim = FuncAnimation(fig, draw, frames=frames, blit=True)
    path = out / "walk_pd.gif"
    anim.save(path, writer=PillowWriter(fps=max(1, round(fps))), dpi=90)
    plt.close(fig)
    return [path]


#: Figure id -> (function, scenarios it needs).
LATERAL_LABELS = ("stance ankle roll φ1", "stance hip roll φ2", "torso roll φ3", "swing hip roll φ4")


def fig_planes(runs: Runs, out: Path) -> list[Path]:
    """The static walk in both planes (static_walk_both_planes): the lateral loop's
    tracking and torques, and the COM over the support polygon seen from above."""
    r = runs("static_walk_both_planes")
    lat = r.lateral
    if lat is None:
        raise ScenarioMissing("static_walk_both_planes has no lateral plane")
    plt = _plt()
    sm = lat["summary"]
    limits = sm["torque_limit_nm"]
    fig, axes = plt.subplots(4, 2, figsize=(11, 10), sharex=True)
    fig.suptitle(_title("Lateral plane of the static walk: weight shift tracked by the observer + integral LQR\n"
                        "(static_walk_both_planes; shaded: double support, dotted: touchdowns)", r))
    ds = lat["double_support"]
    edges = np.flatnonzero(np.diff(np.r_[0, ds.astype(int), 0]))
    for j in range(4):
        a, b = axes[j, 0], axes[j, 1]
        a.plot(lat["t"], lat["phi_ref"][:, j], "r:", lw=1.6, label="reference")
        a.plot(lat["t"], lat["phi"][:, j], "b-", lw=1.0, label="actual")
        a.set_ylabel("angle (rad)")
        a.set_title(LATERAL_LABELS[j] + " (current lateral labelling)", fontsize=10)
        b.plot(lat["t"], lat["tau"][:, j], "b-", lw=1.0, label="applied torque")
        if np.isfinite(limits[j]):
            b.axhline(limits[j], color="r", lw=0.8, ls="--", label="iCub limit")
            b.axhline(-limits[j], color="r", lw=0.8, ls="--")
        b.set_ylabel("torque (N m)")
        b.set_title(f"{LATERAL_LABELS[j]}: peak {sm['peak_torque_nm'][j]:.1f} N m", fontsize=10)
        for ax in (a, b):
            ax.grid(True, alpha=0.3)
            for k0, k1 in zip(edges[::2], edges[1::2]):
                ax.axvspan(lat["t"][k0], lat["t"][k1 - 1], color="0.9", lw=0)
            _mark_impacts(ax, r)
    axes[0, 0].legend(loc="best", fontsize=8)
    axes[0, 1].legend(loc="best", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    paths = [_save(fig, out / "planes_lateral_tracking.png")]

    fig, (top, mar) = plt.subplots(2, 1, figsize=(11, 9), gridspec_kw={"height_ratios": [1.3, 1]})
    fig.suptitle(_title("COM over the support polygon in both planes (static_walk_both_planes)", r))
    com = lat["com"]
    params = Model().params
    foot = params["foot"]
    from . import LateralModel

    lfoot = LateralModel().params["foot"]
    # Every foot placement: where each ankle rests when the step (sagittal) begins.
    feet = lat["feet"]
    starts = np.r_[0, np.flatnonzero(np.diff(r.step)) + 1, r.n - 1]
    drawn: list[tuple[float, float]] = []
    for k in starts:
        for f in (0, 1):
            x0, y0 = feet[k, f]
            if any(abs(x0 - a) < 1e-3 and abs(y0 - b) < 1e-3 for a, b in drawn):
                continue
            drawn.append((x0, y0))
            out_sign = 1.0 if y0 >= feet[k, 1 - f, 1] else -1.0
            xs = [x0 - foot["sole_back_m"], x0 + foot["sole_front_m"]]
            ys = sorted([y0 - out_sign * lfoot["sole_inner_m"], y0 + out_sign * lfoot["sole_outer_m"]])
            top.fill([xs[0], xs[1], xs[1], xs[0]], [ys[0], ys[0], ys[1], ys[1]], color="0.85", ec="0.4", lw=0.8)
            top.plot([x0], [y0], "k+", ms=6)
    top.plot(com[:, 0], com[:, 1], "b-", lw=1.2, label="COM ground projection")
    top.plot(com[ds, 0], com[ds, 1], "m.", ms=1.5, label="in double support")
    top.set_xlabel("x forward (m)")
    top.set_ylabel("y lateral (m)")
    top.set_aspect("equal")
    top.grid(True, alpha=0.3)
    top.legend(loc="best", fontsize=8)
    mar.plot(lat["t"], 1e3 * lat["margin_x"], label=f"x (sagittal), min {1e3 * sm['min_margin_x_m']:.1f} mm")
    mar.plot(lat["t"], 1e3 * lat["margin_y"], label=f"y (lateral), min {1e3 * sm['min_margin_y_m']:.1f} mm")
    mar.plot(lat["t"], 1e3 * lat["margin"], "k-", lw=1.2, label=f"polygon, min {1e3 * sm['min_margin_m']:.1f} mm")
    mar.axhline(0.0, color="r", lw=0.8, ls="--")
    for k0, k1 in zip(edges[::2], edges[1::2]):
        mar.axvspan(lat["t"][k0], lat["t"][k1 - 1], color="0.9", lw=0)
    _mark_impacts(mar, r)
    mar.set_xlabel("time (s)")
    mar.set_ylabel("static-balance margin (mm)")
    mar.grid(True, alpha=0.3)
    mar.legend(loc="best", fontsize=8)
    paths.append(_save(fig, out / "planes_support.png"))
    return paths


FIGURES: dict[str, tuple[Callable[..., list[Path]], tuple[str, ...]]] = {
    "7": (fig07, ("static_step_lqr", "static_walk_lqr")),
    "11": (fig11, ("static_step_lqr",)),
    "12": (fig12, ("fast_static_pd",)),
    "13": (fig13, ("fast_static_pd",)),
    "14": (fig14, ("fast_static_pd",)),
    "15": (fig15, ("human_pd",)),
    "16": (fig16, ("human_pd",)),
    "17": (fig17, ("human_pd",)),
    "18": (fig18, ("human_pd",)),
    "19": (fig19, ("human_pd",)),
    "20": (fig20, ("human_pd_rc", "human_pd")),
    "21": (fig21, ("human_pd_rc",)),
    "22": (fig22, ("human_pd", "human_pd_smoothed")),
    "23": (fig23, ("human_pd_smoothed", "human_pd")),
    "planes": (fig_planes, ("static_walk_both_planes",)),
    "walk": (walk_animation, ("walk_pd",)),
}


def make_figures(
    out: Path,
    only: Optional[Sequence[str]] = None,
    *,
    max_duration_s: Optional[float] = None,
    fps: float = 20.0,
    max_frames: Optional[int] = None,
    log: Callable[[str], None] = print,
) -> tuple[list[Path], dict[str, str]]:
    """Writes the figures ``only`` (ids of :data:`FIGURES`; all by default) into ``out``.

    Returns the paths written and, per skipped figure, why. ``max_duration_s``
    caps every scenario's simulated time (for quick checks)."""
    out.mkdir(parents=True, exist_ok=True)
    ids = list(FIGURES) if not only else list(only)
    unknown = [i for i in ids if i not in FIGURES]
    if unknown:
        raise ValueError(f"unknown figure id(s) {unknown}; known: {list(FIGURES)}")
    runs = Runs(max_duration_s)
    written: list[Path] = []
    skipped: dict[str, str] = {}
    for fid in ids:
        fn, _ = FIGURES[fid]
        t0 = time.perf_counter()
        try:
            if fid == "walk":
                paths = fn(runs, out, fps=fps, max_frames=max_frames)
            else:
                paths = fn(runs, out)
        except ScenarioMissing as e:
            skipped[fid] = str(e)
            log(f"figure {fid:>4}: SKIPPED: {e}")
            continue
        written += paths
        names = ", ".join(p.name for p in paths)
        log(f"figure {fid:>4}: wrote {names} ({time.perf_counter() - t0:.1f} s)")
    return written, skipped


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m icub_walk.figures",
        description="Regenerate our versions of the report's Figures 7 and 11-23 and the walk animation.",
    )
    ap.add_argument("--out", type=Path, default=Path("out/figures"), help="output folder (default out/figures)")
    ap.add_argument("--only", default="", help=f"comma-separated figure ids, of {','.join(FIGURES)} (default all)")
    ap.add_argument("--max-duration", type=float, default=None, metavar="S",
                    help="cap every scenario's simulated time at S seconds (quick checks)")
    ap.add_argument("--fps", type=int, default=20, help="frames per second of the walk GIF (default 20)")
    ap.add_argument("--max-frames", type=int, default=None, help="at most this many GIF frames")
    args = ap.parse_args(argv)
    only = [s.strip() for s in args.only.split(",") if s.strip()]
    try:
        written, skipped = make_figures(args.out, only, max_duration_s=args.max_duration, fps=args.fps,
                                        max_frames=args.max_frames)
    except ValueError as e:
        ap.error(str(e))
    print(f"{len(written)} files written to {args.out}")
    if skipped:
        print(f"{len(skipped)} figure(s) skipped (their scenarios are missing or fail): {', '.join(skipped)}")
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
