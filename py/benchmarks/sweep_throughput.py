"""Throughput of the built-in robustness studies (1000 samples each): simulations per second
run serially (one thread), on the rayon pool (2 threads), on a local ProcessPoolExecutor
with 2 workers (1 thread each) and on a Dask LocalCluster with 2 worker processes (1
thread each). Each mode's rows are checked equal to the serial ones.

    python py/benchmarks/sweep_throughput.py                 # both studies, 1000 samples
    python py/benchmarks/sweep_throughput.py --samples 100   # a quick look

The pools are started and warmed up (icub_walk imported in every worker) before the
clock starts; the time covers submitting, running and gathering every chunk.
"""

from __future__ import annotations

import argparse
import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import icub_walk as iw


def same(a: dict, b: dict) -> bool:
    for k in a:
        x, y = np.asarray(a[k]), np.asarray(b[k])
        if x.dtype.kind == "f":
            if not np.array_equal(x, y, equal_nan=True):
                return False
        elif x.tolist() != y.tolist():
            return False
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=None, help="samples per study (default: the study's 1000)")
    ap.add_argument("--studies", nargs="*", default=["robustness_static_walk_lqr", "robustness_human_pd_rc"])
    ap.add_argument("--no-dask", action="store_true")
    args = ap.parse_args()

    pool = ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn"))
    list(pool.map(abs, [1, 2]))  # workers up
    warm = {"name": "warm", "base": "hold_pinned", "grid": {"sim.duration_s": [0.05, 0.05]}}
    iw.sweep(warm, pool, chunk_size=1)
    client = cluster = None
    if not args.no_dask:
        import distributed

        cluster = distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
        )
        client = distributed.Client(cluster)
        iw.sweep(warm, client.get_executor(), chunk_size=1)

    print(f"{'study':30s} {'mode':34s} {'samples':>7s} {'time s':>8s} {'sims/s':>8s}  same")
    try:
        for name in args.studies:
            spec = iw.sweep_spec(name)
            if args.samples:
                spec["samples"] = args.samples
            n = spec["samples"]
            modes = [
                ("serial (threads=1)", None, 1),
                ("rayon (threads=2)", None, 2),
                ("ProcessPoolExecutor(2), threads=1", pool, 1),
            ]
            if client is not None:
                modes.append(("Dask LocalCluster(2x1), threads=1", client.get_executor(), 1))
            ref = None
            for label, ex, threads in modes:
                t0 = time.perf_counter()
                rows = iw.sweep(spec, ex, threads=threads, table=False)
                dt = time.perf_counter() - t0
                ok = "ref" if ref is None else ("yes" if same(rows, ref) else "NO")
                ref = ref if ref is not None else rows
                print(f"{name:30s} {label:34s} {n:7d} {dt:8.2f} {n / dt:8.1f}  {ok}", flush=True)
            done = ref["outcome"] == "completed"
            print(f"{name:30s} success {done.mean():.1%}", flush=True)
    finally:
        pool.shutdown()
        if client is not None:
            client.close()
            cluster.close()


if __name__ == "__main__":
    main()
