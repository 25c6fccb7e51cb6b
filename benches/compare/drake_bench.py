"""Drake's DARE (pydrake.math.DiscreteAlgebraicRiccatiEquation) on the plant of
dare.json, for benches/compare/run.sh. Prints `drake_dare <median ns> <min ns>`."""

import json
import os
import sys
import timeit

import numpy as np
from pydrake.math import DiscreteAlgebraicRiccatiEquation

d = json.load(open(os.path.join(sys.argv[1], "dare.json")))
A, B, Q, R, S = (np.array(d[k]) for k in ("A", "B", "Q", "R", "S"))


def f():
    return DiscreteAlgebraicRiccatiEquation(A, B, Q, R)


x = f()
print(f"check drake_dare relative |S - S_ours|_F {np.linalg.norm(x - S) / np.linalg.norm(S):.2e}")
t = timeit.Timer(f)
n, _ = t.autorange()
n = max(1, n // 4)
runs = sorted(v / n for v in t.repeat(repeat=15, number=n))
print(f"drake_dare {runs[len(runs) // 2] * 1e9:.0f} {runs[0] * 1e9:.0f}")
