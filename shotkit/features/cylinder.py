"""Cylinder seen by its two limb lines: ``s = (rho1, theta1, rho2, theta2)``.

Each limb is an image line ``x cos(theta_i) + y sin(theta_i) = rho_i`` (see ``line.py``;
normalized units, radians). In the camera frame the axis passes through ``p`` with unit
direction ``d``; the radius is ``r`` (metres). Let ``p0 = p - (p . d) d`` be the foot of
the perpendicular from the camera centre to the axis, ``delta = |p0| > r``,
``e1 = p0 / delta`` and ``e2 = d x e1``. The two planes through the camera centre tangent
to the cylinder contain ``d`` and are at distance ``r`` from the axis; their normals are::

    n_1,2 = (r / delta) e1 +- sqrt(1 - r^2 / delta^2) e2        (n_i . p0 = r)

and each limb line is read from its plane as in ``line.py``. Swapping the sign of the
axis direction ``d`` swaps the two limbs.

Interaction: the line rows of ``line.py`` for each limb, with the plane that contains
both contour generators, ``p0 . X = delta^2 - r^2`` (ViSP's ``vpFeatureBuilder`` for a
``vpCylinder``), written ``(A, B, C, D) = (e1, -(delta^2 - r^2) / delta)``; ``depth``
returns it (4,). Using the current generators is exact to first order although they slide
on the surface as the camera moves: the tangent plane is stationary with respect to that
sliding. A cylinder has 4 degrees of freedom: rank 4 in general.

``error`` resolves the ``(rho, theta) / (-rho, theta + pi)`` ambiguity of each limb and
wraps the angles, as for a line.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.line import line_error, line_feet, line_from_normal, line_interaction
from shotkit.features.sources import FeatureBuild
from shotkit.geometry.primitives import Cylinder
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.scene.shapes import geometric
from shotkit.scene.world import CylinderShape, Source

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import CylinderFeatureSpec


_TOL = 1e-6


def camera_axis(T_cw: Pose, prim: Cylinder) -> tuple[Array, Array]:
    """Foot ``p0`` (3,) of the perpendicular from the camera centre to the axis, and the
    unit axis direction ``d`` (3,), camera frame."""
    R = T_cw[:3, :3]
    p = R @ prim.p + T_cw[:3, 3]
    d = R @ prim.d
    return p - (p @ d) * d, d


def limb_normals(p0: Array, d: Array, r: float) -> tuple[Array, Array]:
    """Unit normals (3,), (3,) of the two tangent planes through the camera centre.

    Raises
    ------
    ValueError
        When the camera is on or inside the cylinder (``|p0| <= r``).
    """
    delta = float(np.linalg.norm(p0))
    if delta <= r:
        raise ValueError("the camera is inside the cylinder: it has no limbs")
    e1 = p0 / delta
    e2 = np.cross(d, e1)
    c = r / delta
    si = np.sqrt(1.0 - c * c)
    return c * e1 + si * e2, c * e1 - si * e2


@dataclass(frozen=True)
class CylinderFeature:
    """The two limb lines ``(rho1, theta1, rho2, theta2)`` of an infinite Cylinder."""

    kind: ClassVar[str] = "cylinder"

    @property
    def dim(self) -> int:
        return 4

    @property
    def labels(self) -> tuple[str, ...]:
        return ("rho1", "theta1", "rho2", "theta2")

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Each limb's rho scales, its theta does not.
        """
        return (1, 0, 1, 0)

    def measure(self, T_cw: Pose, prim: Cylinder) -> FeatureVec:
        """Limb lines (4,) of ``prim`` (world frame) seen from ``T_cw``.

        Raises
        ------
        ValueError
            When the camera is inside the cylinder or a limb has no image line.
        """
        p0, d = camera_axis(T_cw, prim)
        n1, n2 = limb_normals(p0, d, float(prim.r))
        return np.concatenate([line_from_normal(n1), line_from_normal(n2)])

    def depth(self, T_cw: Pose, prim: Cylinder) -> Array:
        """Plane ``(A, B, C, D)`` (4,) of the two contour generators, camera frame."""
        p0, _ = camera_axis(T_cw, prim)
        delta = float(np.linalg.norm(p0))
        if delta <= prim.r:
            raise ValueError("the camera is inside the cylinder: it has no limbs")
        return np.concatenate([p0 / delta, [-(delta * delta - prim.r**2) / delta]])

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (4, 6) at ``s``, ``depth`` the plane of the generators (4,)."""
        return np.vstack(
            [
                line_interaction(float(s[0]), float(s[1]), depth),
                line_interaction(float(s[2]), float(s[3]), depth),
            ]
        )

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return line_error(s, s_star)

    def in_front(self, T_cw: Pose, prim: Cylinder) -> bool:
        """Camera outside the cylinder (by 1e-6 m), both limbs with an image line, and not
        entirely behind the camera (an axis parallel to the image plane must be ahead)."""
        return self.why_not(T_cw, prim) is None

    def why_not(self, T_cw: Pose, prim: Cylinder) -> str | None:
        """What makes ``in_front`` False, in words (None: the cylinder is measurable)."""
        p0, d = camera_axis(T_cw, prim)
        if float(np.linalg.norm(p0)) <= prim.r + _TOL:
            return "the camera is inside the cylinder (or on its surface)"
        for n in limb_normals(p0, d, float(prim.r)):
            if float(np.hypot(n[0], n[1])) < _TOL:
                return "a limb of the cylinder lies in the focal plane (no image line)"
        if not (abs(d[2]) > _TOL or p0[2] > prim.r + _TOL):
            return "the cylinder is behind the camera"
        return None

    def image_points(self, s: FeatureVec) -> Array:
        """Feet of the perpendiculars from the image origin to the two limbs, (2, 2)."""
        return line_feet(s)


def build(entry: CylinderFeatureSpec, world: World) -> FeatureBuild:
    """A ``cylinder`` entry: an object whose shape is a cylinder, along its z axis."""
    shape = geometric(world.obj(entry.object.object).shape)  # a glTF node: its proxy
    assert isinstance(shape, CylinderShape)  # checked at load (CylinderFeatureSpec.check)
    prim = Cylinder(np.zeros(3), np.array([0.0, 0.0, 1.0]), shape.radius)
    return FeatureBuild(CylinderFeature(), Source(((entry.object.object, prim),)))
