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
