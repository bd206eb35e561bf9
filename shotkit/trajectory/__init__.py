"""The Trajectory: per-step arrays of a simulated shot, and its save/load.

Rows are control steps: row i is the state at ``t[i]`` and the twist ``v[i]`` applied
from ``t[i]`` to ``t[i+1]`` (for the last row, the twist the law asks for there).
Plotting and reporting read only a Trajectory.
"""

from __future__ import annotations

import io
import json
import zipfile
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from shotkit.geometry.types import Array

_FORMAT = "shotkit-trajectory/3"
_READS = ("shotkit-trajectory/2", _FORMAT)
#: Codes of the ``<array>.nonfinite.npy`` companions: where the array had NaN, +inf, -inf.
_NAN, _POSINF, _NEGINF = 1, 2, 3
_ZIP_DATE = (2000, 1, 1, 0, 0, 0)
#: Key in ``Trajectory.metrics`` of an object's measured visible fraction (``measure``).
VISIBILITY_METRIC = "visibility:{}"


@dataclass(frozen=True)
class ObjectTrack:
    """An object seen from above: its footprint at t = 0 (m, 2) and its path (N, 3).

    ``ground`` marks a horizontal plane (a floor): plots draw it as a backdrop and do
    not fit their view to it.
    """

    footprint: Array
    path: Array
    moving: bool
    color: tuple[float, float, float, float] = (0.5, 0.5, 0.5, 1.0)
    ground: bool = False


@dataclass(frozen=True)
class Trajectory:
    """A simulated shot.

    Attributes
    ----------
    name : str
    dt : float
        Control step (s).
    t : (N,)
        Times (s).
    T_wc : (N, 4, 4)
        Camera poses in the world.
    s, s_star, e : (N, k)
        Features, desired features, errors of the primary task.
    v : (N, 6)
        Camera twists (camera frame): vx vy vz (m/s) wx wy wz (rad/s).
    lam, cond : (N,)
        Gain used and condition number of L at each step.
    rank : (N,) int
        Rank of L (free axes only).
    labels : tuple[str, ...]
        One name per primary-task row.
    costs : dict[str, (N,)]
        Value of each secondary cost per step.
    metrics : dict[str, (N,)]
        Further per-step measurements (distance to a curve...), including those of the
        measure phase (``shotkit.measure``): ``clearance`` (m) and
        ``visibility:<object>`` (visible fraction, NaN at steps without a frame).
    image_points, image_points_star : (N, m, 2)
        Representative image points of the features and of their desired values,
        normalized coordinates.
    image_labels : tuple[str, ...]
        One name per image point.
    intrinsics : (6,)
        fx, fy, cx, cy, width, height of the camera.
    objects : dict[str, ObjectTrack]
    lights : (n, 3)
        Light positions (world), for plots.
    converged : bool
        ``||e||`` under the shot's convergence threshold at the last step.
    fov : (N,) or None
        Vertical field of view (degrees) at each step when the shot zooms (None: the
        fixed one of ``intrinsics``). The one source of a frame's intrinsics: see
        ``camera_at``; ``intrinsics`` is then the camera at the start.
    """

    name: str
    dt: float
    t: Array
    T_wc: Array
    s: Array
    s_star: Array
    e: Array
    v: Array
    lam: Array
    rank: NDArray[np.int64]
    cond: Array
    labels: tuple[str, ...]
    costs: dict[str, Array]
    metrics: dict[str, Array]
    image_points: Array
    image_points_star: Array
    image_labels: tuple[str, ...]
    intrinsics: Array
    objects: dict[str, ObjectTrack] = field(default_factory=dict)
    lights: Array = field(default_factory=lambda: np.zeros((0, 3)))
    converged: bool = False
    fov: Array | None = None

    @property
    def n(self) -> int:
        return int(self.t.shape[0])

    @property
    def error_norm(self) -> Array:
        """``||e||`` per step (N,)."""
        return np.sqrt(np.einsum("ij,ij->i", self.e, self.e))

    @property
    def positions(self) -> Array:
        """Camera centres in the world (N, 3)."""
        return self.T_wc[:, :3, 3]

    # ------------------------------------------------------------------ save / load
    def save(self, path: str | Path) -> None:
        """Write to a ``.npz``-style zip; the same trajectory gives the same bytes.

        No array in the file holds NaN or infinity: a float array that has them is
        stored with 0 in their place and an int8 companion ``<name>.nonfinite`` (1 NaN,
        2 +inf, 3 -inf); ``load`` puts them back, so the round trip is exact.
        """
        arrays: dict[str, Array] = {}
        meta: dict[str, object] = {"format": _FORMAT}
        for f in fields(self):
            val = getattr(self, f.name)
            if isinstance(val, np.ndarray):
                arrays[f.name] = val
            elif f.name in ("costs", "metrics"):
                meta[f.name] = sorted(val)
                for k, a in val.items():
                    arrays[f"{f.name}/{k}"] = a
            elif f.name == "objects":
                # a list, not a mapping: meta.json is written with sorted keys, and the
                # scene's order (the legend's) must survive
                meta["objects"] = [
                    {"name": k, "moving": o.moving, "color": list(o.color), "ground": o.ground}
                    for k, o in val.items()
                ]
                for k, o in val.items():
                    arrays[f"objects/{k}/footprint"] = o.footprint
                    arrays[f"objects/{k}/path"] = o.path
            elif val is not None:  # an absent optional array (fov) leaves the bytes as they were
                meta[f.name] = list(val) if isinstance(val, tuple) else val
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            info = zipfile.ZipInfo("meta.json", date_time=_ZIP_DATE)
            zf.writestr(info, json.dumps(meta, sort_keys=True, indent=1, allow_nan=False))
            for key in sorted(arrays):
                a = np.ascontiguousarray(arrays[key])
                parts = {key: a}
                if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
                    # the file holds no NaN or inf: 0 there, and where they were beside it
                    codes = np.zeros(a.shape, dtype=np.int8)
                    codes[np.isnan(a)] = _NAN
                    codes[np.isposinf(a)] = _POSINF
                    codes[np.isneginf(a)] = _NEGINF
                    parts = {key: np.where(codes == 0, a, 0.0), f"{key}.nonfinite": codes}
                for name, arr in parts.items():
                    buf = io.BytesIO()
                    np.lib.format.write_array(buf, arr, allow_pickle=False)
                    info = zipfile.ZipInfo(name + ".npy", date_time=_ZIP_DATE)
                    zf.writestr(info, buf.getvalue())

    @classmethod
    def load(cls, path: str | Path) -> Trajectory:
        """Read a trajectory written by ``save``."""
        with zipfile.ZipFile(path) as zf:
            meta = json.loads(zf.read("meta.json"))
            if meta.get("format") not in _READS:
                raise ValueError(f"{path}: not a shotkit trajectory")
            arrays = {
                n[:-4]: np.lib.format.read_array(io.BytesIO(zf.read(n)), allow_pickle=False)
                for n in zf.namelist()
                if n.endswith(".npy")
            }
        for key in [k for k in arrays if k.endswith(".nonfinite")]:
            codes, base = arrays.pop(key), key[: -len(".nonfinite")]
            a = arrays[base].copy()
            a[codes == _NAN] = np.nan
            a[codes == _POSINF] = np.inf
            a[codes == _NEGINF] = -np.inf
            arrays[base] = a
        kw: dict[str, object] = {}
        for f in fields(cls):
            if f.name in arrays:
                kw[f.name] = arrays[f.name]
            elif f.name in ("costs", "metrics"):
                kw[f.name] = {k: arrays[f"{f.name}/{k}"] for k in meta[f.name]}
            elif f.name == "objects":
                kw[f.name] = {
                    o["name"]: ObjectTrack(
                        arrays[f"objects/{o['name']}/footprint"],
                        arrays[f"objects/{o['name']}/path"],
                        bool(o["moving"]),
                        tuple(o["color"]),
                        bool(o["ground"]),
                    )
                    for o in meta["objects"]
                }
            elif f.name in meta:
                val = meta[f.name]
                kw[f.name] = tuple(val) if isinstance(val, list) else val
        return cls(**kw)  # type: ignore[arg-type]
