"""Where a subject faces or goes: the one function every composition measure reads.

Convention (issue 27): an object's *facing* is its local +x axis, ``R_wo(t) @ (1, 0, 0)``
with ``R_wo(t)`` the rotation of ``World.pose(name, t)`` (today the fixed rotation of the
object's pose, through its parents when attached; a subject that turns, ``turn:``,
changes it there, and this function follows). Its *travel* is
``World.velocity(name, t)``, the velocity of its origin in the world (m/s; not the
spatial twist's linear part, which differs from it on a turning object).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from shotkit.geometry.types import Vec3
from shotkit.scene.world import World

__all__ = ["FACING_AXIS", "MIN_TRAVEL_SPEED", "heading"]

#: An object's facing axis in its own frame.
FACING_AXIS = np.array([1.0, 0.0, 0.0])
#: Speed (m/s) under which ``by="auto"`` takes the facing, not the travel.
MIN_TRAVEL_SPEED = 0.05


def heading(
    world: World,
    name: str,
    t: float,
    by: Literal["auto", "facing", "travel"] = "auto",
    min_speed: float = MIN_TRAVEL_SPEED,
) -> Vec3:
    """The unit world direction (3,) subject ``name`` faces or travels at time ``t`` (s).

    Parameters
    ----------
    world : World
    name : str
        An object of ``world``.
    t : float
        Time (s).
    by : {"auto", "facing", "travel"}
        ``facing``: ``R_wo(t) @ (1, 0, 0)``; ``travel``: the direction of the object's
        velocity (zero vector when it is still); ``auto``: the travel when the object
        moves faster than ``min_speed``, else the facing (lead room for a walker, look
        room for one who stands).
    min_speed : float
        Speed (m/s) of ``auto``'s choice.

    Returns
    -------
    (3,)
        Unit vector, world frame (zeros for ``travel`` of a still object).
    """
    if by != "facing":
        v = np.asarray(world.velocity(name, t), dtype=np.float64)
        speed = float(np.linalg.norm(v))
        if by == "travel":
            return v / speed if speed > 0 else np.zeros(3)
        if speed > min_speed:
            return v / speed
    d = world.pose(name, t)[:3, :3] @ FACING_AXIS
    return np.asarray(d / np.linalg.norm(d), dtype=np.float64)
