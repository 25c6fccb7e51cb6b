"""Writes docs/examples/gait/synthetic_gait.csv: an example gait file in a
motion-capture export's conventions (not Winter's), for docs/gait-data.md and
the tests of the gait-data pipeline.

The curves are SYNTHETIC: smooth periodic curves through approximate key
points of normal adult sagittal walking as textbooks describe them (hip about
30 deg flexed at heel strike and 10 deg extended late in stance; knee about
5 deg at heel strike, a 15-20 deg loading bump, about 60 deg flexed in swing;
ankle near neutral at heel strike, about 10 deg plantarflexed in loading
response, 10 deg dorsiflexed late in stance, about 20 deg plantarflexed after
toe-off; cf. J. Perry and J. M. Burnfield, Gait Analysis, 2nd ed., 2010,
ch. 4-6). They are no subject's measurement. The file differs from Winter's
table on purpose: 120 Hz, time in milliseconds from 250 ms, degrees, knee
extension positive, ankle plantarflexion positive, Plug-in-Gait-like column
names and an extra frame column, a 1.10 s stride.

    python3 tools/make_example_gait.py    # rewrites the file (deterministic)
"""

import math
from pathlib import Path

RATE_HZ = 120.0
STRIDE_S = 1.10
FIRST_ROW = 12  # the heel strike that starts the stride
ROWS = 12 + 132 + 40  # a lead-in, one stride (132 intervals), part of the next
T0_MS = 250.0

# (percent of the stride from heel strike, angle in deg), flexion / dorsiflexion positive.
KEY_POINTS = {
    "hip": [(0, 30), (15, 25), (35, 5), (50, -10), (60, -5), (75, 20), (87, 32), (100, 30)],
    "knee": [(0, 5), (15, 18), (40, 4), (50, 8), (62, 38), (73, 60), (87, 25), (97, 3), (100, 5)],
    "ankle": [(0, 0), (7, -8), (20, 3), (45, 10), (55, 0), (64, -20), (75, -5), (90, 1), (100, 0)],
}
HARMONICS = 6


def fourier_fit(points):
    """Least-squares Fourier series (HARMONICS terms) through periodic key points,
    by normal equations on a dense piecewise-linear resampling (stdlib only)."""
    n = 400
    xs = [i / n for i in range(n)]
    pts = points

    def lin(x):
        p = 100.0 * x
        for (a, ya), (b, yb) in zip(pts, pts[1:]):
            if a <= p <= b:
                return ya + (yb - ya) * (p - a) / (b - a)
        return pts[-1][1]

    ys = [lin(x) for x in xs]
    # Orthogonal basis on a uniform periodic grid: coefficients are plain projections.
    a0 = sum(ys) / n
    coeffs = []
    for k in range(1, HARMONICS + 1):
        ak = 2.0 / n * sum(y * math.cos(2 * math.pi * k * x) for x, y in zip(xs, ys))
        bk = 2.0 / n * sum(y * math.sin(2 * math.pi * k * x) for x, y in zip(xs, ys))
        coeffs.append((ak, bk))
    return lambda phase: a0 + sum(
        ak * math.cos(2 * math.pi * k * phase) + bk * math.sin(2 * math.pi * k * phase)
        for k, (ak, bk) in enumerate(coeffs, start=1)
    )


def main():
    curves = {j: fourier_fit(p) for j, p in KEY_POINTS.items()}
    out = Path(__file__).resolve().parents[1] / "docs/examples/gait/synthetic_gait.csv"
    lines = [
        "# synthetic_gait.csv -- an EXAMPLE gait file for icub-walk (docs/gait-data.md). SYNTHETIC:",
        "# smooth curves through textbook key points of normal adult walking, made by",
        "# tools/make_example_gait.py; no subject's measurement and not Winter's data.",
        "# Right leg, sagittal plane, 120 Hz, one stride of 1.10 s from row 12 (heel strike)",
        "# to row 144 (the next heel strike of the same foot), with a lead-in and part of the next stride.",
        "# Conventions of this file, stated for icub-walk by the directive lines below:",
        "#! time = t_ms",
        "#! hip = RHipAngles_X",
        "#! knee = RKneeAngles_X",
        "#! ankle = RAnkleAngles_X",
        "#! angle_unit = deg",
        "#! hip_positive = flexion",
        "#! knee_positive = extension",
        "#! ankle_positive = plantarflexion",
        f"#! stride_first_row = {FIRST_ROW}",
        f"#! stride_last_row = {FIRST_ROW + round(STRIDE_S * RATE_HZ)}",
        "frame,t_ms,RHipAngles_X,RKneeAngles_X,RAnkleAngles_X",
    ]
    for row in range(ROWS):
        t_s = row / RATE_HZ
        phase = ((t_s - FIRST_ROW / RATE_HZ) / STRIDE_S) % 1.0
        hip = curves["hip"](phase)
        knee_ext = -curves["knee"](phase)  # this file: extension positive
        ankle_pf = -curves["ankle"](phase)  # this file: plantarflexion positive
        lines.append(f"{row + 1},{T0_MS + 1000.0 * t_s:.3f},{hip:.3f},{knee_ext:.3f},{ankle_pf:.3f}")
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out} ({ROWS} rows)")


if __name__ == "__main__":
    main()
