"""Linearise the iCub about a pose, design a discrete LQR, and check it with python-control.

    python py/examples/linearize_lqr.py

iw.c2d and iw.dlqr are the Rust designs; iw.to_statespace and iw.closed_loop hand
them to python-control (pip install control) for analysis.
"""

import numpy as np

import icub_walk as iw

m = iw.Model()
q0 = np.array([0.0, -0.1, 0.1, 0.0, 0.1, -0.1])  # rad: a slight crouch
A, B = m.linearize(q0)  # x = (q - q0, qd), u = tau - g(q0)
print("open-loop poles (1/s):", np.round(np.sort(np.linalg.eigvals(A).real), 2))

dt = 1e-3  # s: the 1 kHz control period
Phi, Gamma = iw.c2d(A, B, dt)  # zero-order hold
Q = np.diag([1e4] * 6 + [1.0] * 6)  # weight the angles
R = 1e-2 * np.eye(6)
K, S, E = iw.dlqr(Phi, Gamma, Q, R)  # u = -K x
print(f"LQR gain K {K.shape}; largest closed-loop |pole| {np.abs(E).max():.5f} (< 1: stable)")

try:
    import control
except ImportError:
    raise SystemExit("python-control is not installed: pip install control")

plant = iw.to_statespace((A, B))  # continuous control.StateSpace
plant_d = control.c2d(plant, dt, method="zoh")
assert np.allclose(plant_d.A, Phi) and np.allclose(plant_d.B, Gamma)
K_ctl, _, _ = control.dlqr(plant_d, Q, R)
print(f"python-control's dlqr agrees: |K - K_ctl| / |K| = {np.linalg.norm(K - K_ctl) / np.linalg.norm(K):.1e}")

loop = iw.closed_loop((Phi, Gamma), K, dt)  # x[k+1] = (Phi - Gamma K) x[k] + Gamma v[k]
assert np.allclose(np.sort_complex(loop.poles()), np.sort_complex(E))
# Response of the joint angles to a 0.05 rad initial error at the stance knee.
x0 = np.zeros(12)
x0[1] = 0.05
resp = control.initial_response(loop, T=np.arange(300) * dt, X0=x0)
knee = resp.outputs[1]
print(f"stance-knee error: {knee[0]:.3f} rad -> {knee[100]:.4f} rad after 0.1 s -> {knee[-1]:.5f} rad after 0.3 s")
