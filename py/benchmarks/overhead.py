"""Python call overhead of one ``Model.forward_dynamics`` call, next to Pinocchio's
``pin.aba`` on the same planar model through its Python bindings, in one run.

    python py/benchmarks/overhead.py [--repeats 201] [--number 2000] [--json]

Both are timed the same way: ``timeit`` of ``number`` back-to-back calls on a
fixed state (float64 arrays made once), ``repeats`` times, interleaved
(iw, pin, iw, pin, ...) so drifts in the machine's load hit both alike; the
median over the repeats of the time per call is printed in ns, with the ratio.
Both results are checked equal first (to 1e-9). Needs ``pin`` (Pinocchio).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import pinocchio as pin  # noqa: E402
from pin_model import build_pinocchio  # noqa: E402

import icub_walk as iw  # noqa: E402


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=201)
    ap.add_argument("--number", type=int, default=2000, help="calls per timing")
    ap.add_argument("--json", action="store_true", help="print one JSON line instead of the table")
    args = ap.parse_args(argv)

    model = iw.Model()
    pm, _ = build_pinocchio(model)
    pd = pm.createData()
    q = np.array([0.05, -0.2, 0.15, 0.02, 0.1, -0.3])
    qd = np.array([0.3, -0.5, 0.2, 0.1, -0.4, 0.6])
    tau = np.array([5.0, -3.0, 2.0, 1.0, -1.5, 0.5])
    np.testing.assert_allclose(model.forward_dynamics(q, qd, tau), pin.aba(pm, pd, q, qd, tau), rtol=1e-9, atol=1e-9)

    fd = model.forward_dynamics
    aba = pin.aba
    t_iw = timeit.Timer(lambda: fd(q, qd, tau))
    t_pin = timeit.Timer(lambda: aba(pm, pd, q, qd, tau))
    t_nop = timeit.Timer(lambda: None)  # the lambda and loop themselves
    for t in (t_iw, t_pin, t_nop):
        t.timeit(args.number)  # warm up
    iw_ns, pin_ns, nop_ns = [], [], []
    for _ in range(args.repeats):
        iw_ns.append(t_iw.timeit(args.number) / args.number * 1e9)
        pin_ns.append(t_pin.timeit(args.number) / args.number * 1e9)
        nop_ns.append(t_nop.timeit(args.number) / args.number * 1e9)
    res = {
        "iw_forward_dynamics_ns": statistics.median(iw_ns),
        "pin_aba_ns": statistics.median(pin_ns),
        "empty_call_ns": statistics.median(nop_ns),
        "repeats": args.repeats,
        "number": args.number,
        "python": platform.python_version(),
        "pinocchio": pin.__version__,
        "icub_walk": iw.__version__,
        "machine": platform.machine(),
    }
    res["ratio_iw_over_pin"] = res["iw_forward_dynamics_ns"] / res["pin_aba_ns"]
    if args.json:
        print(json.dumps(res))
    else:
        print(f"one call from Python, median of {args.repeats} x {args.number} calls "
              f"(Python {res['python']}, Pinocchio {res['pinocchio']}, {res['machine']}):")
        print(f"  iw.Model.forward_dynamics  {res['iw_forward_dynamics_ns']:8.0f} ns")
        print(f"  pin.aba                    {res['pin_aba_ns']:8.0f} ns")
        print(f"  ratio iw / pin             {res['ratio_iw_over_pin']:8.2f}")
        print(f"  (an empty lambda call      {res['empty_call_ns']:8.0f} ns, included in both)")
    return res


if __name__ == "__main__":
    main()
