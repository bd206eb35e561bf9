"""Helpers shared by the camera-move costs: scene-point kinematics, cost results.

Object twists follow ``World.twist``: the spatial twist ``xi = (v, w)`` of the object in
the world, under which a world point ``p`` attached to the object moves at
``v + w x p`` (the convention of ``sim/simulate.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shotkit.geometry.types import Twist, Vec3
from shotkit.scene.world import World
from shotkit.shotfile.common import AnchorRef
from shotkit.tasks.secondary import CostEval


def point_velocity(xi: Twist, p: Vec3) -> Vec3:
    """Velocity (3,) m/s of the world point ``p`` (3,) carried by spatial twist ``xi`` (6,)."""
    return xi[:3] + np.cross(xi[3:], p)


@dataclass(frozen=True)
class ScenePoint:
    """A point on a scene object: its origin, or one of its anchors.

    Attributes
    ----------
    object : str
        Object name.
    anchor : str or None
        Anchor name on that object (None: the object's origin).
    """

    object: str
    anchor: str | None = None

    @classmethod
    def parse(cls, ref: str | AnchorRef) -> ScenePoint:
        """From a reference ``'object'`` or ``'object.anchor'`` (text or parsed)."""
        r = ref if isinstance(ref, AnchorRef) else AnchorRef.parse(ref)
        return cls(r.object, r.anchor)

    def position(self, world: World, t: float) -> Vec3:
        """World position (3,) m at time ``t`` (s)."""
        if self.anchor is None:
            return world.pose(self.object, t)[:3, 3].copy()
        return world.anchor(self.object, self.anchor, t)

    def motion(self, world: World, t: float) -> tuple[Vec3, Vec3]:
        """World position (3,) m and velocity (3,) m/s at time ``t``."""
        p = self.position(world, t)
        return p, point_velocity(world.twist(self.object, t), p)


def cost_eval(
    value: float, gradient: Twist, metrics: dict[str, float] | None, rate: Twist | None
) -> CostEval:
    """A ``CostEval``, carrying ``rate`` (the explicit ``d e2 / dt``) when it has the field.

    ``CostEval`` has no ``rate`` field yet (the proposed control-law change adds one as
    an optional field); until then the rate is dropped here and is available from
    the costs' own ``rate(ctx)`` method.
    """
    given = {"value": value, "gradient": gradient, "metrics": metrics, "rate": rate}
    return CostEval._make(given.get(f) for f in CostEval._fields)
