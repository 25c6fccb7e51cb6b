"""Prints the ratio table of benches/compare/run.sh from the peers' outputs
(`<name> <median ns> <min ns>` lines in build/*.out) and our criterion
medians (target/criterion/<group>/<bench>/new/estimates.json)."""

import json
import os
import sys

build, crit = sys.argv[1], sys.argv[2]


def peers():
    """name -> (median ns, min ns)."""
    out = {}
    for f in ("pinocchio.out", "mujoco.out", "dare.out", "drake.out"):
        p = os.path.join(build, f)
        if not os.path.exists(p):
            continue
        for line in open(p):
            w = line.split()
            if len(w) == 3 and not w[0].startswith(("check", "env")):
                try:
                    out[w[0]] = (float(w[1]), float(w[2]))
                except ValueError:
                    pass
    return out


def ours(group, name):
    """(median ns, min ns): criterion's median estimate and the fastest of its samples."""
    d = os.path.join(crit, group, name, "new")
    if not os.path.exists(os.path.join(d, "estimates.json")):
        return None
    med = json.load(open(os.path.join(d, "estimates.json")))["median"]["point_estimate"]
    smp = json.load(open(os.path.join(d, "sample.json")))
    low = min(t / n for t, n in zip(smp["times"], smp["iters"]))
    return med, low


P = peers()
quoted_drake = "drake_dare" not in P
if quoted_drake:
    P["drake_dare"] = (370e3, 370e3)  # the figure quoted for this machine type, not measured here

D, C, S = "sagittal_6dof", "control", "hybrid_walk_10s"
rows = [
    # (ours label, group, bench, peer label, peer key, target ratio)
    ("mass_matrix", D, "mass_matrix", "Pinocchio crba", "crba", 3.0),
    ("forward_dynamics", D, "forward_dynamics", "Pinocchio aba", "aba", 5.0),
    ("bias_forces", D, "bias_forces", "Pinocchio nonLinearEffects", "nle", None),
    ("inverse_dynamics", D, "inverse_dynamics", "Pinocchio rnea", "rnea", None),
    ("linearize", D, "linearize", "Pinocchio computeABADerivatives", "aba_derivatives", None),
    ("forward_dynamics", D, "forward_dynamics", "MuJoCo mj_forward", "mj_forward", None),
    ("step_euler_1ms", D, "step_euler_1ms", "MuJoCo mj_step (Euler)", "mj_step_euler", None),
    ("step_rk4_1ms", D, "step_rk4_1ms", "MuJoCo mj_step (RK4)", "mj_step_rk4", 8.0),
    ("dare_18x6", C, "dare_18x6", "SciPy solve_discrete_are", "scipy_solve_discrete_are", 2.5),
    ("dare_18x6", C, "dare_18x6", "python-control dare (slycot)", "control_dare", None),
    ("dare_18x6", C, "dare_18x6", "Drake DARE" + (" (quoted 370 us)" if quoted_drake else ""), "drake_dare", 2.5),
]


def fmt(ns):
    if ns is None:
        return "-"
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e4:
        return f"{ns / 1e3:.1f} us"
    if ns >= 1e3:
        return f"{ns / 1e3:.2f} us"
    return f"{ns:.0f} ns"


print("| ours | median | peer | median | peer / ours (medians) | target | holds | peer / ours (fastest samples) |")
print("|---|---|---|---|---|---|---|---|")
for label, g, b, peer, key, target in rows:
    o, p = ours(g, b), P.get(key)
    ratio = p[0] / o[0] if (o and p) else None
    ratio_min = p[1] / o[1] if (o and p) else None
    holds = "-" if target is None or ratio is None else ("yes" if ratio >= target else "NO")
    t = f">= {target:g}x" if target else ""
    r = f"{ratio:.1f}x" if ratio else "-"
    rm = f"{ratio_min:.1f}x" if ratio_min else "-"
    print(f"| {label} | {fmt(o and o[0])} | {peer} | {fmt(p and p[0])} | {r} | {t} | {holds} | {rm} |")

w = ours(S, "logging_off")
wm = ours(S, "logging_mcap")
if w:
    rt = 10e9 / w[0]
    print(f"| hybrid_walk_10s (logging off) | {fmt(w[0])} | real time | 10 s | {rt:.0f}x | >= 1000x | {'yes' if rt >= 1000 else 'NO'} | {10e9 / w[1]:.0f}x |")
if wm:
    print(f"| hybrid_walk_10s (MCAP to memory) | {fmt(wm[0])} | real time | 10 s | {10e9 / wm[0]:.0f}x | | | {10e9 / wm[1]:.0f}x |")
for name in ("control_step_lqr", "control_step_pd", "control_step_pd_rc"):
    v = ours(C, name)
    if v:
        print(f"| {name} | {fmt(v[0])} | control period | 1 ms | {1e6 / v[0]:.0f}x | | | {1e6 / v[1]:.0f}x |")
print()
print("Ours: criterion medians. Peers: medians of 31 batch means (C/C++), timeit medians of 15 batches (Python).")
print("Last column: the same ratio from the fastest sample on each side (criterion's fastest sample, the peers' fastest")
print("batch): interference from other processes only ever adds time, so it is the less disturbed comparison.")
print("SciPy / python-control / Drake ran with OPENBLAS_NUM_THREADS=1 and OPENBLAS_CORETYPE, OPENBLAS_L2_SIZE unset.")
if quoted_drake:
    print("Drake was not installed (set DRAKE_PYTHON to a python with pydrake): its 370 us is the figure quoted for this machine type.")
