"""Write glTF cameras animated by keyframes, as another tool would: good ones and bad ones.

    python tools/camera_glb.py OUT.glb [smooth|pop|jitter|wall|all]

A camera dollies along world x at 1 m/s, 4 m in front of the scene's origin (y = -4),
1.2 m up, looking along +y at the horizon, keyed at 25 fps for 4 s (:func:`dolly`); the
bad ones add, on the keys (:data:`POP_AT`, :data:`JITTER_FRAMES`, :data:`WALL_AT`):

- ``pop``: from 1.0 s on the camera is 0.3 m further along x (a jump between two keys);
- ``jitter``: 10 frames from 2.4 s alternate 1 cm up and down;
- ``wall``: the camera 0.5 m further back (and 0.3 m on), through the scene's pillar
  (:data:`PILLAR`, 0.3 m behind the path of the others) at 3.2 s;
- ``all``: the three at once (the example of ``shots/imported/``).

The camera node hangs under a ``Rig`` empty lifted 0.2 m (its parent's transform counts),
its ``yfov`` is keyed through ``KHR_animation_pointer`` (a slow zoom from 50 to 46
degrees), in glTF's own frame (y up, the camera looking down its -z): shotkit's pose
``T_wc`` is the node ``A T_wc F`` (``shotkit.geometry.interchange``). Deterministic: the
same bytes every run. :func:`camera_glb` writes any keyed camera (the tests' files).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pygltflib as g

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gltf_layout import GlbWriter

from shotkit.geometry.interchange import camera_to_gltf, continuous_quats, pose_to_trs

FPS = 25.0
DURATION = 4.0
#: Time (s) from which the ``pop`` camera is 0.3 m further on.
POP_AT, POP = 1.0, 0.3
#: Frames (indices at 25 fps) the ``jitter`` camera shakes on, and by how much (m).
JITTER_FRAMES, JITTER = range(60, 70), 0.01
#: When the ``wall`` camera is inside the pillar, and the pillar (centre, size), m.
WALL_AT = 3.2
PILLAR = ((1.5, -4.5, 1.0), (0.4, 0.4, 2.0))
#: The ``Rig`` parent's lift (m, shotkit's z).
RIG_LIFT = 0.2
#: Looking along world +y at the horizon (x right = +x, y down = -z, z forward = +y).
LOOK_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])


def dolly(kind: str = "smooth") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Key times (k,), camera poses ``T_wc`` (k, 4, 4) (shotkit's world) and vertical
    fields of view (k,) degrees of the camera ``kind`` (module docstring)."""
    t = np.arange(round(DURATION * FPS) + 1) / FPS
    p = np.zeros((t.size, 3))
    p[:, 0] = -2.0 + t
    p[:, 1] = -4.0
    p[:, 2] = 1.2
    if kind in ("pop", "all"):
        p[t >= POP_AT - 1e-9, 0] += POP
    if kind in ("jitter", "all"):
        for k in JITTER_FRAMES:
            p[k, 2] += JITTER * (1 if k % 2 else -1)
    if kind in ("wall", "all"):  # 0.5 m further back, through the pillar at WALL_AT
        p[:, 1] -= 0.5
    if kind == "wall":
        p[:, 0] += POP
    T = np.tile(np.eye(4), (t.size, 1, 1))
    T[:, :3, :3] = LOOK_Y
    T[:, :3, 3] = p
    vfov = 50.0 - 4.0 * t / DURATION
    return t, T, vfov


def camera_glb(
    times: np.ndarray,
    T_wc: np.ndarray,
    vfov_deg: np.ndarray | None = None,
    *,
    lift: float = RIG_LIFT,
    name: str = "Camera",
    interpolation: str = "LINEAR",
) -> GlbWriter:
    """A GLB of one perspective camera node ``name`` under a ``Rig`` empty lifted by
    ``lift`` (m), keyed at ``times`` (k,) s to the shotkit poses ``T_wc`` (k, 4, 4), its
    yfov keyed by ``vfov_deg`` (k,) degrees through ``KHR_animation_pointer`` (None:
    50 degrees, fixed)."""
    w = GlbWriter()
    w.gltf.asset.generator = "shotkit tools/camera_glb.py"
    first = 50.0 if vfov_deg is None else float(vfov_deg[0])
    w.gltf.cameras.append(
        g.Camera(
            name=name,
            type="perspective",
            perspective=g.Perspective(
                aspectRatio=4.0 / 3.0, yfov=math.radians(first), znear=0.05, zfar=500.0
            ),
        )
    )
    rig = w.node("Rig", translation=[0.0, lift, 0.0])  # glTF's y is shotkit's z
    local = camera_to_gltf(T_wc)
    local[:, 1, 3] -= lift
    t, q = pose_to_trs(local)
    cam = w.node(name, parent=rig, camera=0, translation=[float(x) for x in t[0]])
    w.animation(
        "dolly",
        [
            (cam, "translation", times, t.astype(np.float32), interpolation),
            (cam, "rotation", times, continuous_quats(q).astype(np.float32), interpolation),
        ],
    )
    if vfov_deg is not None:
        anim = w.gltf.animations[-1]
        s_in = w.accessor(np.asarray(times, dtype=np.float32), "SCALAR")
        s_out = w.accessor(np.radians(vfov_deg).astype(np.float32), "SCALAR")
        anim.samplers.append(g.AnimationSampler(input=s_in, output=s_out, interpolation="LINEAR"))
        anim.channels.append(
            g.AnimationChannel(
                sampler=len(anim.samplers) - 1,
                target=g.AnimationChannelTarget(
                    path="pointer",
                    extensions={
                        "KHR_animation_pointer": {"pointer": "/cameras/0/perspective/yfov"}
                    },
                ),
            )
        )
        w.gltf.extensionsUsed = ["KHR_animation_pointer"]
    return w


def main(argv: list[str]) -> int:
    if len(argv) not in (1, 2):
        print(__doc__.splitlines()[2].strip(), file=sys.stderr)
        return 2
    kind = argv[1] if len(argv) == 2 else "all"
    times, T, vfov = dolly(kind)
    camera_glb(times, T, vfov).save(argv[0])
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
