"""The planar iCub of ``icub_walk.Model`` built in Pinocchio (shared by
``test_pinocchio.py`` and ``py/benchmarks/overhead.py``).

In 3-D with every joint axis along +-y (see ``test_pinocchio.py`` for the
frame conventions): joints 1-4 are ``JointModelRY`` at the distal end of their
parent link, the swing hip hangs from the pelvis frame rotated by pi about y
with axis -y, the swing knee has axis -y; each link's CoM is at
``(com_perp_m, 0, com_along_m)`` in its frame with ``Iyy = inertia_kgm2``.
"""

import math

import numpy as np
import pinocchio as pin

import icub_walk as iw

__all__ = ["EXPECTED_TREE", "ry", "build_pinocchio"]

# Topology of the lumped links that the Pinocchio model below hard-codes:
# (parent, angle_parent, sign, offset_rad) per link.
EXPECTED_TREE = [
    (None, None, 1.0, 0.0),
    (0, 0, 1.0, 0.0),
    (1, 1, 1.0, 0.0),
    (2, 2, 1.0, 0.0),
    (1, 2, -1.0, math.pi),
    (4, 4, -1.0, 0.0),
]


def ry(a: float) -> np.ndarray:
    """Rotation by ``a`` about +y: maps +z to (sin a, 0, cos a)."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def build_pinocchio(model: iw.Model):
    """The planar tree of ``model`` as a Pinocchio model, plus the swing-ankle frame id."""
    links = model.links
    for link, (parent, angle_parent, sign, offset) in zip(links, EXPECTED_TREE):
        assert (link["parent"], link["angle_parent"], link["sign"]) == (parent, angle_parent, sign)
        assert abs(link["offset_rad"] - offset) <= 1e-15, (link["name"], link["offset_rad"])
    params = model.params

    pm = pin.Model()
    pm.name = "icub_sagittal"
    pm.gravity = pin.Motion(np.array([0.0, 0.0, -params["gravity_m_s2"]]), np.zeros(3))

    def along(length):  # a placement at the distal end of a link of this length
        return pin.SE3(np.eye(3), np.array([0.0, 0.0, length]))

    ry_pi = pin.SE3(ry(math.pi), np.zeros(3))
    minus_y = np.array([0.0, -1.0, 0.0])
    L = [link["length_m"] for link in links]
    # (parent joint id, placement in the parent joint frame, joint model, name)
    joints = [
        (0, pin.SE3.Identity(), pin.JointModelRY(), "stance_ankle"),
        (1, along(L[0]), pin.JointModelRY(), "stance_knee"),
        (2, along(L[1]), pin.JointModelRY(), "stance_hip"),
        (3, along(L[2]), pin.JointModelRY(), "trunk"),
        (3, ry_pi, pin.JointModelRevoluteUnaligned(minus_y), "swing_hip"),
        (5, along(L[4]), pin.JointModelRevoluteUnaligned(minus_y), "swing_knee"),
    ]
    lo = np.asarray(params["joints"]["position_min_rad"])
    hi = np.asarray(params["joints"]["position_max_rad"])
    for i, ((parent, placement, jmodel, name), link) in enumerate(zip(joints, links)):
        jid = pm.addJoint(
            parent,
            jmodel,
            placement,
            name,
            np.array([1e3]),  # effort limit: unused here
            np.array([1e3]),  # velocity limit: unused here
            lo[i : i + 1],
            hi[i : i + 1],
        )
        assert jid == i + 1
        iyy = link["inertia_kgm2"]
        inertia = pin.Inertia(
            link["mass_kg"],
            np.array([link["com_perp_m"], 0.0, link["com_along_m"]]),
            np.diag([iyy + 0.01, iyy, iyy + 0.02]),
        )
        pm.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
    # The swing ankle: the distal end of the swing shank.
    ankle = pm.addFrame(
        pin.Frame("swing_ankle", 6, 0, along(L[5]), pin.FrameType.OP_FRAME)
    )
    pm.armature = np.asarray(params["joints"]["armature_kgm2"], dtype=float)
    return pm, ankle
