"""Run a built-in scenario, look at its numbers and plot them.

    python py/examples/simulate_and_plot.py [--scenario walk_pd] [--duration 3] [--out walk.png]

Also writes the run's MCAP log next to the figure (open it in Foxglove) and reads it back.
"""

import argparse
from pathlib import Path

import numpy as np

import icub_walk as iw

ap = argparse.ArgumentParser()
ap.add_argument("--scenario", default="walk_pd", help="a built-in name (see below) or a .toml file")
ap.add_argument("--duration", type=float, default=3.0, help="simulated time, s")
ap.add_argument("--out", type=Path, default=Path("walk.png"), help="the figure to write")
args = ap.parse_args()

print("built-in scenarios:")
for name, description in iw.scenarios():
    print(f"  {name:16s} {description}")

sc = iw.scenario(args.scenario)  # a plain dict: change what you like
sc["sim"]["duration_s"] = args.duration
log = args.out.with_suffix(".mcap")
r = iw.simulate(sc, mcap=log)  # a SimResult of numpy arrays
s = r.summary
print(f"\n{s['scenario']}: {s['outcome_text']}, {s['steps']} steps, {s['distance_m']:.3f} m in {s['duration_s']} s")
for j, name in enumerate(iw.JOINT_NAMES):
    print(f"  {name:13s} RMS error {s['rms_error_rad'][j]:.2e} rad   peak |tau| {s['peak_torque_nm'][j]:6.2f} N m")
for e in r.impacts[:3]:
    print(f"  touchdown at {e['t']:.3f} s: step {e['step_length']:.3f} m, impulse {np.round(e['impulse'], 3)} N s")

back = iw.read_mcap(log)  # the log holds the same numbers, exactly
assert np.array_equal(back.q, r.q) and back.summary["steps"] == s["steps"]
print(f"\nMCAP log {log} ({log.stat().st_size / 1e6:.1f} MB) read back: equal arrays")

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
for j in (0, 1, 2):
    ax[0].plot(r.t, r.q[:, j], label=iw.JOINT_NAMES[j])
    ax[0].plot(r.t, r.q_ref[:, j], "k:", lw=0.8)
ax[0].set_ylabel("angle (rad)")
ax[0].legend(fontsize=8)
ax[0].set_title(f"{s['scenario']}: stance-leg joints (dotted: reference)")
for j in (0, 1, 2):
    ax[1].plot(r.t, r.tau[:, j], label=iw.JOINT_NAMES[j])
ax[1].set_ylabel("torque (N m)")
ax[1].legend(fontsize=8)
ax[2].plot(r.t, r.com[:, 0], label="COM x")
ax[2].plot(r.t, r.stance_ankle_x, label="stance ankle x")
ax[2].plot(r.t, r.stance_ankle_x + np.nan_to_num(r.cop, nan=0.0), ",", label="centre of pressure x")
ax[2].set_ylabel("x (m)")
ax[2].set_xlabel("time (s)")
ax[2].legend(fontsize=8)
fig.tight_layout()
fig.savefig(args.out, dpi=100)
print(f"wrote {args.out}")
