"""SciPy and python-control DARE timings on the 18-state, 6-input plant of our
`dare_18x6` bench (dare.json from `compare-export`), for benches/compare/run.sh.

Checks each solution against ours (relative Frobenius difference), then times
`scipy.linalg.solve_discrete_are` and `control.dare` (slycot's SB02OD when
slycot is installed). Prints `<name> <median ns> <min ns>` per solver, from
timeit medians of repeated batches. Run with OPENBLAS_NUM_THREADS=1 and with
OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE unset (run.sh does this).
"""

import json
import os
import sys
import timeit

import numpy as np
import scipy
import scipy.linalg

d = json.load(open(os.path.join(sys.argv[1], "dare.json")))
A, B, Q, R, S = (np.array(d[k]) for k in ("A", "B", "Q", "R", "S"))
assert A.shape == (18, 18) and B.shape == (18, 6)
print(
    f"env OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')} "
    f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')} "
    f"OPENBLAS_L2_SIZE={os.environ.get('OPENBLAS_L2_SIZE', '(unset)')} "
    f"numpy {np.__version__} scipy {scipy.__version__}"
)


def rel(x):
    return np.linalg.norm(x - S) / np.linalg.norm(S)


solvers = {"scipy_solve_discrete_are": lambda: scipy.linalg.solve_discrete_are(A, B, Q, R)}
try:
    import control

    def ctl():
        return control.dare(A, B, Q, R)[0]

    solvers["control_dare"] = ctl
    try:
        import slycot  # noqa: F401

        via = "slycot"
    except ImportError:
        via = "scipy"
    print(f"python-control {control.__version__} (dare via {via})")
except ImportError:
    print("python-control not installed: skipped")

for name, f in solvers.items():
    x = f()
    print(f"check {name} relative |S - S_ours|_F {rel(np.asarray(x)):.2e}")
    t = timeit.Timer(f)
    n, _ = t.autorange()
    n = max(1, n // 4)
    runs = sorted(v / n for v in t.repeat(repeat=15, number=n))
    print(f"{name} {runs[len(runs) // 2] * 1e9:.0f} {runs[0] * 1e9:.0f}")
