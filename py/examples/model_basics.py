"""The iCub model from Python: parameters, dynamics, kinematics, energy and impacts.

    python py/examples/model_basics.py

Units are SI and angles radians; q = [stance ankle, stance knee, stance hip,
trunk, swing hip, swing knee] (iw.JOINT_NAMES), x forward, z up, origin at the
stance ankle.
"""

import numpy as np

import icub_walk as iw

m = iw.Model()  # the iCub 2.5 defaults; iw.Model.from_file("params.json") for your own
print(m)
print(f"total mass {m.total_mass_kg:.2f} kg; links:")
for link in m.links:
    print(f"  {link['name']:13s} {link['mass_kg']:7.3f} kg  length {link['length_m']:.4f} m")

q = np.array([0.05, -0.2, 0.15, 0.0, 0.1, -0.3])  # rad
qd = np.zeros(6)  # rad/s

M = m.mass_matrix(q)  # (6, 6), kg m^2, symmetric positive definite
g = m.gravity(q)  # (6,), N m: the torques that hold this pose
qdd = m.forward_dynamics(q, qd, g)  # (6,), rad/s^2: ~0, gravity is held
print("eigenvalues of M(q):", np.round(np.linalg.eigvalsh(M), 4))
print("holding torques g(q) [N m]:", np.round(g, 3))
print("qdd with tau = g(q) [rad/s^2]:", np.round(qdd, 12))

# Released with no torque the robot falls: the accelerations are those of gravity alone.
print("qdd with tau = 0:", np.round(m.forward_dynamics(q, qd, np.zeros(6)), 3))
# Inverse dynamics undoes forward dynamics.
tau = np.array([1.0, -2.0, 0.5, 0.0, 0.3, -0.1])
assert np.allclose(m.inverse_dynamics(q, qd, m.forward_dynamics(q, qd, tau)), tau)

print("joint positions [x, z] (m):")
for name, (x, z) in zip(["stance ankle", "stance knee", "hip", "waist", "swing knee", "swing ankle"],
                        m.joint_positions(q)):
    print(f"  {name:12s} {x:+.4f} {z:+.4f}")
print("COM [x, z] (m):", np.round(m.com(q), 4))
kinetic, potential = m.energy(q, np.full(6, 0.5))
print(f"energy at qd = 0.5 rad/s: kinetic {kinetic:.3f} J, potential {potential:.3f} J")

# A touchdown: the impact map and the leg relabelling.
q_minus = np.array([0.3, -0.1, -0.25, 0.0, 0.25, -0.1])
q_plus, qd_plus, impulse = m.impact(q_minus, np.array([0.8, 0.0, -0.5, 0.0, 0.6, 0.0]))
print("after the impact: q+ =", np.round(q_plus, 3), " impulse [N s] =", np.round(impulse, 3))

# Bad input names the field.
try:
    m.gravity([0.0] * 5)
except ValueError as e:
    print("ValueError:", e)
