"""A camera path made elsewhere: keyed poses and field of view, sampled at any times.

Pure numpy. A :class:`CameraPath` holds the keys as they were read (a glTF node's chain
of keyed local transforms, a USD camera's time samples, a CSV's rows: all as a
:class:`~shotkit.geometry.animation.Chain`, positions interpolated linearly, rotations
by slerp, ``STEP`` keys held) and the two fixed matrices that turn its source's
conventions into shotkit's (``shotkit.geometry.interchange``):

``T_wc(t) = W @ M(t - time_offset) @ C``, its rotation re-orthonormalized (a scale in the
source's transforms is dropped),

with ``M`` the chain's world matrix, ``W`` the source world's axes in shotkit's z-up
world (glTF's y-up: ``A^-1``) and ``C`` the source camera's frame in shotkit's
x right / y down / z forward one (an OpenGL-style camera looking down -z: ``F``).
Before the first key the path holds the first one, after the last key the last one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shotkit.geometry import se3
from shotkit.geometry.animation import Chain, Interpolation
from shotkit.geometry.types import Array

__all__ = ["CameraPath", "ScalarKeys", "orthonormal", "step_twists"]


@dataclass(frozen=True)
class ScalarKeys:
    """A keyed number: ``times`` (k,) s, not decreasing; ``values`` (k,)."""

    times: Array
    values: Array
    interpolation: Interpolation = "LINEAR"

    def __post_init__(self) -> None:
        times = np.asarray(self.times, dtype=np.float64).reshape(-1)
        values = np.asarray(self.values, dtype=np.float64).reshape(-1)
        if times.size == 0 or times.size != values.size:
            raise ValueError("scalar keys need as many values as times, at least one")
        if np.any(np.diff(times) < 0.0):
            raise ValueError("key times must not decrease")
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "values", values)

    def sample(self, ts: Array) -> Array:
        """Values (n,) at times ``ts`` (n,): linear between keys (or held, ``STEP``),
        held before the first key and after the last."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        if self.times.size == 1:
            return np.full(ts.size, self.values[0])
        if self.interpolation == "STEP":
            i = np.clip(np.searchsorted(self.times, ts, side="right") - 1, 0, self.times.size - 1)
            return self.values[i]
        return np.interp(ts, self.times, self.values)


def orthonormal(T: Array) -> Array:
    """Rigid poses (n, 4, 4) of affine ones (n, 4, 4): the nearest rotation (SVD) of
    each 3x3 block, the translation kept."""
    T = np.array(T, dtype=np.float64)
    U, _, Vt = np.linalg.svd(T[:, :3, :3])
    R = U @ Vt
    flip = np.linalg.det(R) < 0.0  # a mirroring scale: keep a proper rotation
    if np.any(flip):
        U[flip, :, 2] *= -1.0
        R = U @ Vt
    T[:, :3, :3] = R
    T[:, 3, :] = (0.0, 0.0, 0.0, 1.0)
    return T


def step_twists(t: Array, T_wc: Array) -> Array:
    """Camera-frame twists (n, 6) that carry each pose to the next over its step:
    ``T_wc[i + 1] = T_wc[i] @ exp(v[i] (t[i + 1] - t[i]))`` (the Trajectory's rule); the
    last row repeats the one before (zeros for a single pose)."""
    n = t.shape[0]
    v = np.zeros((n, 6))
    for i in range(n - 1):
        v[i] = se3.log(se3.inv(T_wc[i]) @ T_wc[i + 1]) / (t[i + 1] - t[i])
    if n > 1:
        v[-1] = v[-2]
    return v


@dataclass(frozen=True)
class CameraPath:
    """A keyed camera path in its source's conventions, and how to read it in shotkit's.

    Attributes
    ----------
    chain : Chain
        The keyed transforms from the source's root down to the camera (one node for a
        USD camera or a CSV).
    world_from_source : (4, 4)
        ``W``: the source's world axes in shotkit's z-up world (module docstring).
    camera_from_node : (4, 4)
        ``C``: the source camera's frame to shotkit's (x right, y down, z forward).
    fov : ScalarKeys or None
        The vertical field of view (degrees) keyed; None: not given by the source.
    units : float
        Metres per unit of the source's translations.
    time_offset : float
        Added to the source's key times to place them on the shot's clock (s).
    source : str
        What was read (``camera.glb: node 'cam'``), for messages and the summary.
    aspect : float or None
        Width / height of the source camera's frame when it says.
    """

    chain: Chain
    world_from_source: Array = field(default_factory=lambda: np.eye(4))
    camera_from_node: Array = field(default_factory=lambda: np.eye(4))
    fov: ScalarKeys | None = None
    units: float = 1.0
    time_offset: float = 0.0
    source: str = ""
    aspect: float | None = None

    @property
    def start(self) -> float:
        """Shot time (s) of the path's first key."""
        return self.chain.start + self.time_offset

    @property
    def end(self) -> float:
        """Shot time (s) of the path's last key (its fov's included)."""
        end = self.chain.end
        if self.fov is not None:
            end = max(end, float(self.fov.times[-1]))
        return end + self.time_offset

    def poses(self, ts: Array) -> Array:
        """Camera poses ``T_wc`` (n, 4, 4) in shotkit's world at shot times ``ts`` (n,) s."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        M = np.array(self.chain.matrices(ts - self.time_offset))
        M[:, :3, 3] *= self.units
        return orthonormal(self.world_from_source @ M @ self.camera_from_node)

    def vfov(self, ts: Array) -> Array | None:
        """Vertical field of view (n,) degrees at shot times ``ts`` (n,); None when the
        source gives none."""
        if self.fov is None:
            return None
        return self.fov.sample(np.asarray(ts, dtype=np.float64) - self.time_offset)
