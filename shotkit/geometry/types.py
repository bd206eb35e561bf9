"""Shape-documented array aliases used across shotkit.

All are ``numpy.ndarray`` of ``float64``; the alias names say the shape and meaning.

Pose     (4, 4)  homogeneous rigid transform; ``T_ab`` maps frame-b coordinates to frame a.
Rotation (3, 3)  rotation matrix.
Twist    (6,)    (vx, vy, vz, wx, wy, wz): linear (m/s) then angular (rad/s) velocity.
Vec3     (3,)    3-D vector or point (metres).
Points   (n, 3)  3-D points, one per row.
Interaction (k, 6) interaction matrix: d s / dt = L @ v for a camera twist v.
FeatureVec (k,)  feature values (normalized image coordinates, radians, ...).
"""

from __future__ import annotations

from typing import Any, TypeAlias

import numpy as np
from numpy.typing import NDArray

Array: TypeAlias = NDArray[np.float64]
Pose: TypeAlias = NDArray[np.float64]
Rotation: TypeAlias = NDArray[np.float64]
Twist: TypeAlias = NDArray[np.float64]
Vec3: TypeAlias = NDArray[np.float64]
Points: TypeAlias = NDArray[np.float64]
Interaction: TypeAlias = NDArray[np.float64]
FeatureVec: TypeAlias = NDArray[np.float64]

#: Integer or boolean arrays (indices, masks).
Index: TypeAlias = NDArray[Any]
