"""The visual-feature protocol and the registry keyed by ``kind``.

A feature turns a primitive seen by the camera into a vector ``s`` (k,) of image
measurements in normalized coordinates, and gives the interaction matrix ``L`` (k, 6)
with ``ds/dt = L @ v`` for a camera twist ``v`` expressed in the camera frame
(x right, y down, z forward; the scene is static).

Measuring and building ``L`` are split in two so that ``L`` can be evaluated at the
desired features too: ``depth(T_cw, prim)`` returns whatever 3-D information the
interaction matrix needs beyond ``s`` (point depths, a plane, a radius), and
``interaction(s, depth)`` uses only that.
"""

from __future__ import annotations

from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from shotkit.geometry.primitives import Primitive
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose


def wrap_angle(a: Array | float) -> Array:
    """Wrap angles (radians) to (-pi, pi]."""
    out = np.pi - np.mod(np.pi - np.asarray(a, dtype=np.float64), 2.0 * np.pi)
    return out


@runtime_checkable
class Feature(Protocol):
    """What every visual feature provides.

    Attributes
    ----------
    kind : str
        Registry key, the ``kind`` of the feature in a shot file.
    dim : int
        Number of rows ``k`` of ``s`` and ``L``.
    labels : tuple[str, ...]
        One short name per row (``x0``, ``y0``, ``rho``, ...), used in trajectory columns.
    """

    kind: ClassVar[str]

    @property
    def dim(self) -> int: ...

    @property
    def labels(self) -> tuple[str, ...]: ...

    def measure(self, T_cw: Pose, prim: Primitive) -> FeatureVec:
        """Features ``s`` (k,) of primitive ``prim`` (world frame) seen from ``T_cw``."""
        ...

    def depth(self, T_cw: Pose, prim: Primitive) -> Array:
        """The 3-D information ``interaction`` needs (depths, plane, radius...)."""
        ...

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Interaction matrix ``L`` (k, 6) at features ``s``."""
        ...

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        """Task error ``e`` (k,) = ``s - s_star``, angles wrapped to (-pi, pi]."""
        ...

    def in_front(self, T_cw: Pose, prim: Primitive) -> bool:
        """True when the primitive is measurable (in front of the camera)."""
        ...

    def image_points(self, s: FeatureVec) -> Array:
        """Representative image points (m, 2), normalized coords, for plots (may be m=0)."""
        ...


def why_unmeasurable(feature: Feature, T_cw: Pose, prim: Primitive) -> str:
    """Why ``feature.in_front`` is False, in words (a feature may define ``why_not``)."""
    why = getattr(feature, "why_not", None)
    reason = why(T_cw, prim) if why is not None else None
    return reason or f"the {feature.kind} is behind the camera"


def observe(feature: Feature, T_cw: Pose, prim: Primitive) -> tuple[FeatureVec, Array, bool]:
    """``(s, depth, in_front)`` in one call.

    A feature may define ``observe`` to compute the three from one pass (the control
    loop calls this every step); otherwise the three methods are called.
    """
    fast = getattr(feature, "observe", None)
    if fast is not None:
        return fast(T_cw, prim)
    ok = feature.in_front(T_cw, prim)
    if not ok:
        return np.zeros(feature.dim), np.zeros(0), False
    return feature.measure(T_cw, prim), feature.depth(T_cw, prim), True
