"""Stepping the plant from Python, in one run: ``iw.Simulator.step`` against MuJoCo's
``mj_step`` (RK4, 1 ms) on the same planar 6-DOF model, ``iw.VectorSimulator``
throughput on 1 and 2 threads, and the per-period cost of a Python controller
in ``iw.simulate``.

    OPENBLAS_NUM_THREADS=1 python py/benchmarks/simulator_step.py [--trials 21] [--quick] [--json]

1. **One robot, a Python loop.** ``steps`` back-to-back calls from a fixed state
   under a fixed torque (float64 arrays made once), ``trials`` times, the
   contenders interleaved in every trial so drifts in the machine's load hit all
   alike; the median over the trials of the time per step. Ours:
   ``iw.Simulator(ground=False, dt_s=1e-3, substeps=1, integrator="rk4")``, the
   stance ankle pinned, ``sim.step(tau)`` (which converts ``tau``, releases the
   GIL, steps, and returns a dict with new ``q``, ``qd``); and the same on the
   ground (``ground=True``: contact, fall and touchdown checks every period; the
   default pose under its gravity torque, standing). MuJoCo: the MJCF below
   (the tree of ``benches/compare/export.rs``: hinges about +-y, the stance
   ankle fixed to the world, no contacts, constraints, limits or damping:
   MuJoCo has no ground here, so only the pinned run is like for like),
   ``opt.integrator = mjINT_RK4``, ``opt.timestep = 1e-3``, torque in
   ``qfrc_applied``; bare ``mj_step(m, d)``, and ``mj_step`` with what our step
   also does (set the torque, copy ``qpos``, ``qvel`` out). Both plants are
   checked first: one step from the same state agrees to 1e-9.
2. **Many robots.** ``iw.VectorSimulator(n)`` on the ground (the Gymnasium
   env's setting: default pose, gravity torque, ``auto_reset``) for n in 1, 64,
   256, 1024: robot-steps per second, median over trials. The rayon pool reads
   ``RAYON_NUM_THREADS`` once, at its start, so each thread count runs in its
   own subprocess of this script (``--vector-worker``), 1 and 2 threads
   alternating; each worker also reports its CPU time over wall time (the
   cores it really had).
3. **A Python controller in iw.simulate.** ``walk_pd`` (10 s, 10 000 periods,
   on the ground) with its built-in computed-torque PD against the same
   controller in Python (``Model.inverse_dynamics``, as
   ``py/tests/test_user_control.py``; it walks the same 12 steps); and
   ``walk_pd`` pinned (``sim.ground = False``: the step gait's IK gives up at
   1.483 s without touchdowns, at the same period whatever the controller) with
   the built-in controller against a Python one returning a constant array.
   Per-period overhead: (time with Python - time built-in) / periods, medians.

Nothing here is a test: timings depend on the machine (docs/performance.md).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from typing import Any

import numpy as np

import icub_walk as iw

Q0 = np.array([0.05, -0.2, 0.15, 0.02, 0.1, -0.3])
NS = (1, 64, 256, 1024)


# ---------------------------------------------------------------------------
# The MJCF


def mjcf(model: iw.Model) -> str:
    """The planar tree of ``model`` as MJCF, as ``benches/compare/export.rs`` writes it:
    body frames are joint frames (+z along the link, +x its perpendicular), the swing
    thigh hangs from the pelvis rotated by pi about y with its hinges about -y; each
    link's lumped mass at ``(com_perp_m, 0, com_along_m)`` with ``inertia_kgm2`` about y
    (the out-of-plane moments set equal: MuJoCo needs a valid 3-D inertia and they do
    not enter planar motion). Stance ankle fixed to the world; contacts, constraints,
    limits and damping off."""
    links = model.links
    params = model.params
    arm = params["joints"]["armature_kgm2"]
    expected = [(None, None, 1.0), (0, 0, 1.0), (1, 1, 1.0), (2, 2, 1.0), (1, 2, -1.0), (4, 4, -1.0)]
    got = [(k["parent"], k["angle_parent"], k["sign"]) for k in links]
    assert got == expected, f"the MJCF hard-codes the iCub's tree, got {got}"

    def body(i: int, name: str, pos: float, extra: str, axis: str) -> str:
        k = links[i]
        iy = k["inertia_kgm2"]
        return (
            f'<body name="{name}" pos="0 0 {pos!r}"{extra}>\n'
            f'<joint name="{name}_j" type="hinge" axis="{axis}" armature="{arm[i]!r}" damping="0"/>\n'
            f'<inertial pos="{k["com_perp_m"]!r} 0 {k["com_along_m"]!r}" mass="{k["mass_kg"]!r}" '
            f'diaginertia="{iy!r} {iy!r} {iy!r}"/>\n'
        )

    L = [k["length_m"] for k in links]
    g = params["gravity_m_s2"]
    return (
        '<mujoco model="icub_sagittal">\n<compiler angle="radian" autolimits="true"/>\n'
        f'<option timestep="0.001" gravity="0 0 {-g!r}" integrator="RK4">\n'
        '<flag contact="disable" constraint="disable" frictionloss="disable" limit="disable"/>\n</option>\n'
        "<worldbody>\n"
        + body(0, "stance_shank", 0.0, "", "0 1 0")
        + body(1, "stance_thigh", L[0], "", "0 1 0")
        + body(2, "pelvis", L[1], "", "0 1 0")
        + body(3, "trunk", L[2], "", "0 1 0")
        + "</body>\n"
        + body(4, "swing_thigh", 0.0, ' quat="0 0 1 0"', "0 -1 0")
        + body(5, "swing_shank", L[4], "", "0 -1 0")
        + "</body>\n</body>\n</body>\n</body>\n</body>\n</worldbody>\n</mujoco>\n"
    )


# ---------------------------------------------------------------------------
# 1. One robot


def single(trials: int, steps: int) -> dict[str, Any]:
    import mujoco

    model = iw.Model()
    tau = model.gravity(Q0)
    qd0 = np.zeros(6)
    mm = mujoco.MjModel.from_xml_string(mjcf(model))
    mm.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    mm.opt.timestep = 1e-3
    md = mujoco.MjData(mm)

    def mj_start() -> None:
        md.qpos[:] = Q0
        md.qvel[:] = qd0
        md.qfrc_applied[:] = tau
        md.time = 0.0

    # The same plant: the accelerations and one RK4 step from the same state agree.
    mj_start()
    mujoco.mj_forward(mm, md)
    acc_diff = float(np.abs(md.qacc - model.forward_dynamics(Q0, qd0, tau)).max())
    pinned = iw.Simulator(model, ground=False, dt_s=1e-3, substeps=1, integrator="rk4", q0=Q0, qd0=qd0)
    info = pinned.step(tau)
    assert not info["saturated"].any() and info["outcome"] is None
    mj_start()
    mujoco.mj_step(mm, md)
    step_diff = float(max(np.abs(md.qpos - info["q"]).max(), np.abs(md.qvel - info["qd"]).max()))
    assert acc_diff < 1e-9 and step_diff < 1e-9, (acc_diff, step_diff)

    ground = iw.Simulator(model, dt_s=1e-3, substeps=1, integrator="rk4")
    hold = model.gravity(ground.q)
    mj_step, qfrc, qpos, qvel = mujoco.mj_step, md.qfrc_applied, md.qpos, md.qvel
    r = range(steps)

    def ours_pinned() -> float:
        pinned.reset()
        step = pinned.step
        t = time.perf_counter()
        for _ in r:
            step(tau)
        dt = time.perf_counter() - t
        assert pinned.outcome is None
        return dt

    def ours_ground() -> float:
        ground.reset()
        step = ground.step
        t = time.perf_counter()
        for _ in r:
            step(hold)
        dt = time.perf_counter() - t
        assert ground.outcome is None, ground.outcome_text  # stood through the trial
        return dt

    def mj_bare() -> float:
        mj_start()
        t = time.perf_counter()
        for _ in r:
            mj_step(mm, md)
        return time.perf_counter() - t

    def mj_io() -> float:
        mj_start()
        t = time.perf_counter()
        for _ in r:
            qfrc[:] = tau
            mj_step(mm, md)
            qpos.copy()
            qvel.copy()
        return time.perf_counter() - t

    def empty() -> float:
        f = _nothing
        t = time.perf_counter()
        for _ in r:
            f(tau)
        return time.perf_counter() - t

    cases = {"ours_pinned": ours_pinned, "ours_ground": ours_ground, "mj_step": mj_bare, "mj_step_io": mj_io,
             "empty_call": empty}
    for f in cases.values():
        f()  # warm up
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(trials):
        for k, f in cases.items():
            times[k].append(f() / steps * 1e9)
    med = {k: statistics.median(v) for k, v in times.items()}
    low = {k: min(v) for k, v in times.items()}
    return {
        "median_ns": med,
        "fastest_ns": low,
        "ratio_ours_pinned_over_mj_step": med["ours_pinned"] / med["mj_step"],
        "ratio_ours_ground_over_mj_step": med["ours_ground"] / med["mj_step"],
        "ratio_ours_pinned_over_mj_step_io": med["ours_pinned"] / med["mj_step_io"],
        "check_qacc_diff": acc_diff,
        "check_step_diff": step_diff,
        "trials": trials,
        "steps": steps,
        "mujoco": mujoco.__version__,
    }


def _nothing(x: Any) -> None:
    return None


# ---------------------------------------------------------------------------
# 2. Many robots (one subprocess per thread count)


def vector_worker(trials: int, budget: int) -> dict[str, Any]:
    """Robot-steps per second for each n (this process's rayon pool), per trial."""
    model = iw.Model()
    out: dict[str, Any] = {"rayon_num_threads": os.environ.get("RAYON_NUM_THREADS"), "n": {}}
    for n in NS:
        vs = iw.VectorSimulator(n, model, dt_s=1e-3, substeps=1, integrator="rk4", auto_reset=True)
        tau = np.tile(model.gravity(vs.q[0]), (n, 1))
        calls = max(40, budget // n)
        step = vs.step
        for _ in range(max(2, calls // 10)):
            step(tau)  # warm up (the pool's threads start at the first parallel call)
        rates, loads = [], []
        for _ in range(trials):
            vs.reset()
            c, t = time.process_time(), time.perf_counter()
            for _ in range(calls):
                step(tau)
            wall = time.perf_counter() - t
            rates.append(n * calls / wall)
            loads.append((time.process_time() - c) / wall)
            assert all(o is None for o in vs.outcome), vs.outcome  # every robot stood
        out["n"][str(n)] = {"rates": rates, "cpu_over_wall": loads, "calls": calls}
    return out


def vector(trials: int, budget: int, rounds: int) -> dict[str, Any]:
    per: dict[int, dict[str, Any]] = {1: {}, 2: {}}
    for _ in range(rounds):
        for threads in (1, 2):
            env = {**os.environ, "RAYON_NUM_THREADS": str(threads)}
            cmd = [sys.executable, __file__, "--vector-worker", "--trials", str(trials), "--budget", str(budget)]
            res = json.loads(subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout)
            for n, v in res["n"].items():
                d = per[threads].setdefault(n, {"rates": [], "cpu_over_wall": []})
                d["rates"] += v["rates"]
                d["cpu_over_wall"] += v["cpu_over_wall"]
    table = {}
    for n in map(str, NS):
        one = statistics.median(per[1][n]["rates"])
        two = statistics.median(per[2][n]["rates"])
        table[n] = {
            "threads_1_robot_steps_per_s": one,
            "threads_2_robot_steps_per_s": two,
            "scaling_2_over_1": two / one,
            "threads_1_cpu_over_wall": statistics.median(per[1][n]["cpu_over_wall"]),
            "threads_2_cpu_over_wall": statistics.median(per[2][n]["cpu_over_wall"]),
            "threads_2_fastest_trial": max(per[2][n]["rates"]),
            "threads_1_fastest_trial": max(per[1][n]["rates"]),
        }
    return {"by_n": table, "trials": trials * rounds, "budget_robot_steps_per_trial": budget}


# ---------------------------------------------------------------------------
# 3. A Python controller in iw.simulate


class ComputedTorque:
    """walk_pd's controller in numpy (py/tests/test_user_control.py)."""

    WN, ZETA = 30.0, 1.0

    def __init__(self, model: iw.Model) -> None:
        self.id = model.inverse_dynamics

    def update(self, t_s, q, qd, q_ref, qd_ref, qdd_ref):  # type: ignore[no-untyped-def]
        wn, z = self.WN, self.ZETA
        return self.id(q, qd, qdd_ref + wn * wn * (q_ref - q) + 2.0 * z * wn * (qd_ref - qd))


class Constant:
    """A trivial controller: the same array every period."""

    def __init__(self) -> None:
        self.tau = np.zeros(6)

    def update(self, t_s, q, qd, q_ref, qd_ref):  # type: ignore[no-untyped-def]
        return self.tau


def controllers(trials: int) -> dict[str, Any]:
    model = iw.Model()
    walk = iw.scenario("walk_pd")
    pinned = {**walk, "sim": {**walk["sim"], "ground": False}}
    cases = {
        "walk_builtin": lambda: iw.simulate(walk),
        "walk_python_computed_torque": lambda: iw.simulate(walk, controller=ComputedTorque(model)),
        "pinned_builtin": lambda: iw.simulate(pinned),
        "pinned_python_constant": lambda: iw.simulate(pinned, controller=Constant()),
    }
    periods = {}
    for k, f in cases.items():
        r = f()  # warm up, and the run's length
        periods[k] = r.n
    assert periods["walk_builtin"] == periods["walk_python_computed_torque"] == 10_000, periods
    assert periods["pinned_builtin"] == periods["pinned_python_constant"], periods
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(trials):
        for k, f in cases.items():
            t = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t)
    med = {k: statistics.median(v) for k, v in times.items()}
    return {
        "median_s": med,
        "periods": periods,
        "python_computed_torque_overhead_ns_per_period": (med["walk_python_computed_torque"] - med["walk_builtin"])
        / periods["walk_builtin"] * 1e9,
        "python_constant_overhead_ns_per_period": (med["pinned_python_constant"] - med["pinned_builtin"])
        / periods["pinned_builtin"] * 1e9,
        "builtin_walk_ns_per_period": med["walk_builtin"] / periods["walk_builtin"] * 1e9,
        "builtin_pinned_ns_per_period": med["pinned_builtin"] / periods["pinned_builtin"] * 1e9,
        "trials": trials,
    }


# ---------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> dict[str, Any]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--trials", type=int, default=21, help="trials per contender (vector: per worker and round)")
    ap.add_argument("--steps", type=int, default=2000, help="steps per single-robot trial")
    ap.add_argument("--budget", type=int, default=100_000, help="robot-steps per vector trial")
    ap.add_argument("--rounds", type=int, default=3, help="vector workers per thread count, alternating")
    ap.add_argument("--quick", action="store_true", help="a short run (5 trials, 1 round)")
    ap.add_argument("--json", action="store_true", help="print one JSON line instead of the tables")
    ap.add_argument("--vector-worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.vector_worker:
        worker = vector_worker(args.trials, args.budget)
        print(json.dumps(worker))
        return worker
    if args.quick:
        args.trials, args.rounds = 5, 1
    load0 = os.getloadavg()
    res: dict[str, Any] = {
        "single": single(args.trials, args.steps),
        "vector": vector(max(3, args.trials // 3), args.budget, args.rounds),
        "controllers": controllers(max(3, args.trials // 2)),
        "python": platform.python_version(),
        "icub_walk": iw.__version__,
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "loadavg_before": load0,
        "loadavg_after": os.getloadavg(),
        "openblas_num_threads": os.environ.get("OPENBLAS_NUM_THREADS"),
    }
    if args.json:
        print(json.dumps(res))
    else:
        report(res)
    return res


def report(res: dict[str, Any]) -> None:
    s = res["single"]
    m, lo = s["median_ns"], s["fastest_ns"]
    print(f"Python {res['python']}, MuJoCo {s['mujoco']}, {res['machine']}, {res['cpus']} CPUs, load average "
          f"{res['loadavg_before'][0]:.2f} before, {res['loadavg_after'][0]:.2f} after")
    print(f"\n1. one robot, a Python loop: median (fastest) of {s['trials']} trials x {s['steps']} steps, per step")
    print(f"   check: qacc vs forward_dynamics {s['check_qacc_diff']:.1e}, one RK4 step {s['check_step_diff']:.1e}")
    rows = [
        ("iw.Simulator.step, pinned (ground=False), RK4 1 ms", "ours_pinned"),
        ("iw.Simulator.step, on the ground (ground=True)", "ours_ground"),
        ("mujoco.mj_step, RK4 1 ms (pinned; no contact)", "mj_step"),
        ("  + set qfrc_applied, copy qpos and qvel out", "mj_step_io"),
        ("an empty Python call f(tau)", "empty_call"),
    ]
    for label, k in rows:
        print(f"   {label:54s} {m[k]:8.0f} ns  ({lo[k]:.0f})")
    print(f"   ours pinned / mj_step        {s['ratio_ours_pinned_over_mj_step']:.2f}  (target <= 0.5)")
    print(f"   ours on ground / mj_step     {s['ratio_ours_ground_over_mj_step']:.2f}")
    print(f"   ours pinned / mj_step + I/O  {s['ratio_ours_pinned_over_mj_step_io']:.2f}")
    v = res["vector"]
    print(f"\n2. iw.VectorSimulator on the ground, robot-steps/s, median of {v['trials']} trials "
          f"(~{v['budget_robot_steps_per_trial']} robot-steps each); CPU time / wall time in brackets")
    print("       n    1 thread            2 threads           2 / 1")
    for n, d in v["by_n"].items():
        print(f"   {n:>5s}  {d['threads_1_robot_steps_per_s'] / 1e6:6.3f} M/s ({d['threads_1_cpu_over_wall']:.2f})"
              f"   {d['threads_2_robot_steps_per_s'] / 1e6:6.3f} M/s ({d['threads_2_cpu_over_wall']:.2f})"
              f"   {d['scaling_2_over_1']:.2f}x")
    print("   targets: >= 2 M robot-steps/s, >= 1.8x from 1 to 2 threads")
    c = res["controllers"]
    print(f"\n3. iw.simulate, median of {c['trials']} runs")
    for k, t in c["median_s"].items():
        print(f"   {k:32s} {t * 1e3:8.2f} ms  ({c['periods'][k]} periods)")
    print(f"   Python computed torque: +{c['python_computed_torque_overhead_ns_per_period']:.0f} ns per period "
          f"(the built-in walk: {c['builtin_walk_ns_per_period']:.0f} ns per period)")
    print(f"   Python constant array:  +{c['python_constant_overhead_ns_per_period']:.0f} ns per period "
          f"(the built-in, pinned: {c['builtin_pinned_ns_per_period']:.0f} ns per period)")


if __name__ == "__main__":
    main()
