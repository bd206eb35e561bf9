"""Sphere: centre and apparent size, or the moments of its image ellipse.

In the camera frame the sphere has centre ``O = (X0, Y0, Z0)``, distance
``d = |O|`` and radius ``R`` (metres). Two representations (normalized coordinates):

``centre_size`` (the paper's "focusing" features)
    ``s = (x, y, a)`` with ``x = X0 / Z0``, ``y = Y0 / Z0`` the image of the centre and
    ``a = R / d`` the apparent size (the sine of the half-angle of the sphere's cone
    of view). The centre rows are the point rows at depth ``Z0`` (see ``point.py``).
    The camera moving with twist ``(v, w)``, ``dO/dt = -v - w x O`` and
    ``dd/dt = O . dO/dt / d = -O . v / d``, so ``da/dt = (R / d^3) O . v``::

        L_a = R/d^3 [X0, Y0, Z0, 0, 0, 0] = a / (Z0 (1 + x^2 + y^2)) [x, y, 1, 0, 0, 0]

    using ``d = Z0 sqrt(1 + x^2 + y^2)``. ``depth`` returns ``(Z0,)``. Rank 3.
``moments``
    ``s = (xg, yg, n20, n11, n02)``, the moments of the image ellipse (see ``circle.py``),
    measured from the cone of view ``(O . X)^2 = (d^2 - R^2) |X|^2``, i.e. the conic
    ``Q = O O^T - (d^2 - R^2) I``. The contour is the image of the limb circle, which
    lies in the plane ``O . X = d^2 - R^2``, i.e. ``1 / Z = A x + B y + C`` with
    ``(A, B, C) = (X0, Y0, Z0) / (X0^2 + Y0^2 + Z0^2 - R^2)``; ``L`` is Chaumette's ellipse
    interaction with that plane (exact to first order although the limb slides on the
    sphere: the contour is stationary with respect to that sliding). ``depth`` returns
    ``(A, B, C)``. Five rows, rank 3 (a sphere has 3 degrees of freedom).

Both need the whole sphere in front of the camera plane (``Z0 > R``); that is also
exactly when the image of the sphere is a bounded ellipse.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np

from shotkit.features.circle import ELLIPSE_LABELS, ellipse_from_conic, ellipse_interaction
from shotkit.features.sources import FeatureBuild
from shotkit.geometry.primitives import Sphere
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.scene.shapes import geometric
from shotkit.scene.world import Source, SphereShape

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import SphereFeatureSpec


_REPRESENTATIONS = ("centre_size", "moments")


def camera_centre(T_cw: Pose, prim: Sphere) -> Array:
    """Centre ``O`` (3,) of the sphere in the camera frame (metres)."""
    return T_cw[:3, :3] @ prim.c + T_cw[:3, 3]


@dataclass(frozen=True)
class SphereFeature:
    """A Sphere seen by the camera.

    Attributes
    ----------
    representation : {"centre_size", "moments"}
        ``centre_size``: ``(x, y, a)``; ``moments``: ``(xg, yg, n20, n11, n02)``.
    """

    kind: ClassVar[str] = "sphere"
    representation: Literal["centre_size", "moments"] = "centre_size"

    def __post_init__(self) -> None:
        if self.representation not in _REPRESENTATIONS:
            raise ValueError(
                f"sphere representation must be one of {_REPRESENTATIONS},"
                f" got {self.representation!r}"
            )

    @property
    def dim(self) -> int:
        return 3 if self.representation == "centre_size" else 5

    @property
    def labels(self) -> tuple[str, ...]:
        return ("x", "y", "a") if self.representation == "centre_size" else ELLIPSE_LABELS

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents ``p`` (k,): ``s(z) = z**p s(1)`` at zoom ``z`` (docs/zoom.md).

        Centre and size 1; moments: centre 1, second moments 2.
        """
        return (1, 1, 1) if self.representation == "centre_size" else (1, 1, 2, 2, 2)

    def measure(self, T_cw: Pose, prim: Sphere) -> FeatureVec:
        """Features (3,) or (5,) of ``prim`` (world frame) seen from ``T_cw``."""
        O = camera_centre(T_cw, prim)
        d2 = float(O @ O)
        if self.representation == "centre_size":
            return np.array([O[0] / O[2], O[1] / O[2], prim.r / np.sqrt(d2)])
        return ellipse_from_conic(np.outer(O, O) - (d2 - prim.r**2) * np.eye(3))

    def depth(self, T_cw: Pose, prim: Sphere) -> Array:
        """``(Z0,)`` metres (``centre_size``) or the limb plane ``(A, B, C)`` 1/metres.

        Raises
        ------
        ValueError
            ``moments`` only: when the camera is on or inside the sphere.
        """
        O = camera_centre(T_cw, prim)
        if self.representation == "centre_size":
            return O[2:3].copy()
        k = float(O @ O) - prim.r**2
        if k <= 0.0:
            raise ValueError("the camera is inside the sphere")
        return O / k

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix (3, 6) or (5, 6) at ``s`` (``depth`` as returned above)."""
        if self.representation == "moments":
            return ellipse_interaction(s, depth)
        x, y, a = np.asarray(s, dtype=np.float64).tolist()
        Z0 = float(depth[0])
        # the point rows (``point_interaction``'s, in the same float operations) and the
        # size row, built at once from Python floats: a few microseconds a step
        iz = 1.0 / Z0
        xy = x * y
        c = a / (Z0 * (1.0 + x * x + y * y))
        return np.array(
            [
                (-iz, 0.0, x * iz, xy, -1.0 - x * x, y),
                (0.0, -iz, y * iz, 1.0 + y * y, -xy, -x),
                (c * x, c * y, c, 0.0, 0.0, 0.0),
            ]
        )

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def observe(self, T_cw: Pose, prim: Sphere) -> tuple[FeatureVec, Array, bool]:
        """``(measure, depth, in_front)`` from one placement of the centre (the loop's
        call; the same numbers as the three methods)."""
        O = camera_centre(T_cw, prim)
        if not O[2] > prim.r + 1e-6:
            return np.zeros(self.dim), np.zeros(0), False
        d2 = float(O @ O)
        if self.representation == "centre_size":
            return np.array([O[0] / O[2], O[1] / O[2], prim.r / np.sqrt(d2)]), O[2:3].copy(), True
        s = ellipse_from_conic(np.outer(O, O) - (d2 - prim.r**2) * np.eye(3))
        k = d2 - prim.r**2
        if k <= 0.0:
            raise ValueError("the camera is inside the sphere")
        return s, O / k, True

    def in_front(self, T_cw: Pose, prim: Sphere) -> bool:
        """The whole sphere in front of the camera plane: ``Z0 > R + 1e-6`` (metres)."""
        return bool(camera_centre(T_cw, prim)[2] > prim.r + 1e-6)

    def why_not(self, T_cw: Pose, prim: Sphere) -> str | None:
        """What ``in_front`` found wrong, in words."""
        if self.in_front(T_cw, prim):
            return None
        if float(np.linalg.norm(camera_centre(T_cw, prim))) <= prim.r:
            return "the camera is inside the sphere"
        return "the sphere is not wholly in front of the camera"

    def image_points(self, s: FeatureVec) -> Array:
        """Image of the centre (``centre_size``) or ellipse centre (``moments``), (1, 2)."""
        return np.asarray(s[:2], dtype=np.float64).reshape(1, 2)


def build(entry: SphereFeatureSpec, world: World) -> FeatureBuild:
    """A ``sphere`` entry: an object whose shape is a sphere, about its origin."""
    shape = geometric(world.obj(entry.object.object).shape)  # a glTF node: its proxy
    assert isinstance(shape, SphereShape)  # checked at load (SphereFeatureSpec.check)
    prim = Sphere(np.zeros(3), shape.radius)
    return FeatureBuild(SphereFeature(), Source(((entry.object.object, prim),)))
