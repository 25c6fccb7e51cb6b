"""Built-in studies: ``python -m icub_walk.studies robustness --out DIR [--samples N]``.

``robustness`` runs the two built-in Monte Carlo sweeps (``builtin_sweeps()``, the
TOML texts embedded in the engine): ``static_walk_lqr`` (report section 7) and
``human_pd_rc`` (section 8), each designed on the nominal iCub and run on a plant
whose link masses and inertias are off by up to +-20 %, with a constant torque
bias at the stance ankle and hip and white torque noise, 1000 samples each. It
prints the success rate and the RMS tracking error statistics of the completed
runs per study, and writes to DIR one CSV per study (the CLI's columns) and
``robustness.png`` (matplotlib, Agg): success rate per study, histograms of the
RMS error of completed runs, outcome against the plant's mass scale.

``--workers N`` runs the chunks on a local process pool of N workers, ``--dask
ADDRESS`` on a Dask cluster (``tcp://scheduler:8786``); by default one native
call per study on every core.
"""

from __future__ import annotations

import argparse
import csv
import math
import multiprocessing
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from pathlib import Path
from typing import Any, Optional

import numpy as np

from ._native import Model
from ._sweep import sweep, sweep_spec

__all__ = ["ROBUSTNESS", "main", "mass_scale", "statistics", "write_csv"]

#: The robustness studies: (built-in sweep, label).
ROBUSTNESS = (
    ("robustness_static_walk_lqr", "static_walk_lqr (observer + integral LQR)"),
    ("robustness_human_pd_rc", "human_pd_rc (PD + repetitive control)"),
)

#: Links of the model and how many of each the robot has (legs twice).
_LINK_COUNT = {"shank": 2, "thigh": 2, "foot": 2, "pelvis": 1, "trunk": 1}


def mass_scale(rows: Mapping[str, Any]) -> np.ndarray:
    """Plant mass / nominal mass of every row: the link masses (legs twice) times
    ``perturbation.mass_scale`` and each ``perturbation.link_mass_scale.<link>`` the
    sweep varies (1 for the others)."""
    params = Model().params
    n = len(rows["index"])
    total = 0.0
    scaled = np.zeros(n)
    for link, count in _LINK_COUNT.items():
        m = count * params[link]["mass_kg"]
        key = f"perturbation.link_mass_scale.{link}"
        s = np.asarray(rows[key], dtype=float) if key in rows else np.ones(n)
        scaled += m * s
        total += m
    overall = np.asarray(rows["perturbation.mass_scale"], dtype=float) if "perturbation.mass_scale" in rows else 1.0
    out: np.ndarray = overall * scaled / total
    return out


def statistics(rows: Mapping[str, Any]) -> dict[str, Any]:
    """Success rate, outcome counts and RMS error statistics (completed runs) of a table."""
    outcome = np.asarray(rows["outcome"], dtype=object)
    done = outcome == "completed"
    rms = np.asarray(rows["rms_error_rad"], dtype=float)[done]
    last = np.asarray(rows["last_period_rms_rad"], dtype=float)[done]
    last = last[np.isfinite(last)]
    names, counts = np.unique(outcome.astype(str), return_counts=True)

    def summary(x: np.ndarray) -> dict[str, float]:
        if x.size == 0:
            return {k: math.nan for k in ("mean", "median", "p95", "max")}
        return {
            "mean": float(x.mean()),
            "median": float(np.median(x)),
            "p95": float(np.percentile(x, 95)),
            "max": float(x.max()),
        }

    return {
        "samples": int(outcome.size),
        "completed": int(done.sum()),
        "success_rate": float(done.mean()) if outcome.size else math.nan,
        "outcomes": {str(k): int(c) for k, c in zip(names, counts)},
        "rms_error_rad": summary(rms),
        "last_period_rms_rad": summary(last),
    }


def write_csv(rows: Mapping[str, Any], path: Path) -> None:
    """The table as CSV with the CLI's columns (floats round-trip, empty = NaN)."""
    keys = list(rows)
    n = len(rows["index"])

    def cell(v: Any) -> str:
        if isinstance(v, (float, np.floating)):
            return "" if math.isnan(v) else repr(float(v))
        if isinstance(v, (np.integer,)):
            return str(int(v))
        return str(v)

    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for i in range(n):
            w.writerow([cell(rows[k][i]) for k in keys])


def plot(results: Sequence[tuple[str, str, Mapping[str, Any]]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    ax = axes[0]
    labels = [name.replace("robustness_", "") for name, _, _ in results]
    rates = [100.0 * float(np.mean(np.asarray(r["outcome"]) == "completed")) for _, _, r in results]
    bars = ax.bar(labels, rates, color=["tab:blue", "tab:orange"][: len(results)])
    for b, v in zip(bars, rates):
        ax.text(b.get_x() + b.get_width() / 2, v + 1, f"{v:.1f} %", ha="center")
    ax.set_ylim(0, 110)
    ax.set_ylabel("completed runs (%)")
    ax.set_title("Success rate under +-20 % mass/inertia, torque bias, noise", fontsize=10)

    ax = axes[1]
    done_rms = [np.asarray(r["rms_error_rad"], dtype=float)[np.asarray(r["outcome"]) == "completed"] for _, _, r in results]
    every = np.concatenate(done_rms) if done_rms else np.zeros(0)
    every = every[np.isfinite(every) & (every > 0)]
    bins = np.logspace(np.log10(every.min() * 0.9), np.log10(every.max() * 1.1), 50) if every.size else 10
    for (name, _, r), color, rms in zip(results, ["tab:blue", "tab:orange"], done_rms):
        if rms.size:
            ax.hist(rms, bins=bins, alpha=0.6, color=color, label=f"{name.replace('robustness_', '')} (n={rms.size})")
    ax.set_xscale("log")
    ax.set_xlabel("RMS tracking error over the run (rad)")
    ax.set_ylabel("completed runs")
    ax.set_title("RMS error of completed runs")
    ax.legend(fontsize=8)

    ax = axes[2]
    for k, ((name, _, r), color) in enumerate(zip(results, ["tab:blue", "tab:orange"])):
        ms = mass_scale(r)
        outcome = np.asarray(r["outcome"]).astype(str)
        kinds = sorted(set(outcome), key=lambda o: (o != "completed", o))
        for j, o in enumerate(kinds):
            sel = outcome == o
            y = k + (0.15 if o == "completed" else -0.15 - 0.1 * j) + np.random.default_rng(k).uniform(-0.04, 0.04, sel.sum())
            ax.scatter(ms[sel], y, s=6, color=color if o == "completed" else "tab:red", alpha=0.5,
                       marker="o" if o == "completed" else "x", label=f"{name.replace('robustness_', '')}: {o}")
    ax.set_yticks(range(len(results)), labels)
    ax.set_xlabel("plant mass / nominal mass")
    ax.set_title("Outcome vs plant mass scale (x: failed)")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def robustness(out: Path, samples: Optional[int], executor: Optional[Executor], threads: Optional[int]) -> int:
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for name, label in ROBUSTNESS:
        spec = sweep_spec(name)
        if samples is not None:
            spec["samples"] = samples
        t0 = time.perf_counter()
        rows = sweep(spec, executor, threads=threads, table=False)
        dt = time.perf_counter() - t0
        st = statistics(rows)
        write_csv(rows, out / f"{name}.csv")
        r, lp = st["rms_error_rad"], st["last_period_rms_rad"]
        print(f"{name}: {label}")
        print(f"  {st['samples']} samples in {dt:.1f} s ({st['samples'] / dt:.1f} sims/s)")
        print(f"  success rate {100 * st['success_rate']:.1f} % ({st['completed']} completed); outcomes {st['outcomes']}")
        print(
            f"  RMS error of completed runs (rad): mean {r['mean']:.3g}, median {r['median']:.3g}, "
            f"95th percentile {r['p95']:.3g}, max {r['max']:.3g}"
        )
        if not math.isnan(lp["median"]):
            print(f"  last-period RMS error (rad): median {lp['median']:.3g}, 95th percentile {lp['p95']:.3g}")
        print(f"  wrote {out / (name + '.csv')}")
        results.append((name, label, rows))
    plot(results, out / "robustness.png")
    print(f"wrote {out / 'robustness.png'}")
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m icub_walk.studies",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("study", choices=["robustness"])
    ap.add_argument("--out", type=Path, default=Path("out/studies"), help="output folder (default out/studies)")
    ap.add_argument("--samples", type=int, default=None, help="samples per sweep (default: the study's 1000)")
    ap.add_argument("--threads", type=int, default=None, help="threads per native call")
    ap.add_argument("--workers", type=int, default=None, help="run on a local process pool of this many workers")
    ap.add_argument("--dask", metavar="ADDRESS", default=None, help="run on this Dask scheduler")
    args = ap.parse_args(argv)
    if args.samples is not None and args.samples < 1:
        ap.error("--samples: at least 1")
    if args.workers is not None and args.dask is not None:
        ap.error("--workers and --dask: one or the other")
    if args.dask is not None:
        from distributed import Client

        with Client(args.dask) as client:
            return robustness(args.out, args.samples, client.get_executor(), args.threads)
    if args.workers is not None:
        with ProcessPoolExecutor(args.workers, mp_context=multiprocessing.get_context("spawn")) as pool:
            return robustness(args.out, args.samples, pool, args.threads)
    return robustness(args.out, args.samples, None, args.threads)


if __name__ == "__main__":
    sys.exit(main())
