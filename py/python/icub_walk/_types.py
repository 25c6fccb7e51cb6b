"""Typed shapes of the dicts that icub_walk returns (for type checkers; no behaviour)."""

from typing import Optional, TypedDict

__all__ = ["Link"]


class Link(TypedDict):
    """One lumped link of ``Model.links`` (SI units, radians)."""

    name: str
    mass_kg: float
    length_m: float
    com_along_m: float
    com_perp_m: float
    inertia_kgm2: float
    parent: Optional[int]
    angle_parent: Optional[int]
    sign: float
    offset_rad: float


class LateralLink(Link):
    """One lumped link of ``LateralModel.links``: a ``Link`` plus where its proximal
    joint sits on the parent, ``[along, perp]`` (m) in the parent's frame, or None
    for the parent's distal end."""

    attach_m: Optional[tuple[float, float]]
