"""What counts as ground: the floor the camera flies over and looks down at.

Two predicates, one built on the other:

- :func:`is_floor_plane`: a plane rectangle whose normal is vertical (``|n_z| > 0.99``,
  world z up). The bird's-eye plots draw such a plane as a backdrop
  (``ObjectTrack.ground``), moving or not.
- :func:`is_ground`: a *static* floor plane, or a static object lying flat on the floor
  (the top of its world bounding points at most ``GROUND_HEIGHT`` above z = 0: a lane,
  a rug, a road marking). The reactive constraints leave ground out of their default
  obstacles and occluders: it neither blocks nor hides anything in their sense.
"""

from __future__ import annotations

from shotkit.geometry.types import Pose
from shotkit.scene.shapes import PlaneShape, Shape
from shotkit.scene.world import World

#: Height (m, world z) under which a flat static object counts as ground.
GROUND_HEIGHT = 0.05


def is_floor_plane(shape: Shape, T_wo: Pose) -> bool:
    """True for a plane rectangle placed at ``T_wo`` (4, 4) with a vertical normal."""
    return isinstance(shape, PlaneShape) and abs(float(T_wo[2, 2])) > 0.99


def is_ground(world: World, name: str) -> bool:
    """True for a static floor plane or a static object lying flat on z = 0."""
    if world.is_moving(name):
        return False
    shape = world.obj(name).shape
    T = world.pose(name, 0.0)
    if is_floor_plane(shape, T):
        return True
    P = shape.hull_points(n_circle=16) @ T[:3, :3].T + T[:3, 3]
    return bool(P[:, 2].max() <= GROUND_HEIGHT)
