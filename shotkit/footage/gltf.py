"""A glTF 2.0 camera node and its animation as a :class:`CameraPath` (pygltflib).

The node is chosen by name (default: the file's only node with a camera). Its chain of
parents counts: every node from the scene root down to it, each with its rest TRS (or
matrix) and the ``translation``/``rotation``/``scale`` channels of every animation that
targets it (the first animation's, when several target the same property), LINEAR or
STEP (CUBICSPLINE is refused). The vertical field of view is the camera's ``yfov``
(radians), keyed by a ``KHR_animation_pointer`` channel on
``/cameras/N/perspective/yfov`` when it has one (the channel shotkit's own export
writes). glTF's world is y up and its camera looks down -z: the pose is
``A^-1 M(t) F`` (``shotkit.geometry.interchange``).
"""

from __future__ import annotations

import base64
import binascii
from pathlib import Path
from typing import Any

import numpy as np

from shotkit.footage.keys import PathProblem, checked_times, checked_values
from shotkit.geometry.animation import Chain, Channel, NodeTransform
from shotkit.geometry.camerapath import CameraPath, ScalarKeys
from shotkit.geometry.interchange import CV_TO_GL, Z_UP_TO_Y_UP
from shotkit.geometry.types import Array

__all__ = ["read_gltf_path"]

_FLOAT = 5126
_WIDTH = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}
_POINTER = "KHR_animation_pointer"


def _document(data: bytes) -> Any:
    """The pygltflib document of a .glb or .gltf file's bytes."""
    import pygltflib as g  # optional: shotkit[export]

    try:
        if data[:4] == b"glTF":
            return g.GLTF2.load_from_bytes(data)
        return g.GLTF2.from_json(data.decode("utf-8"))
    except Exception as exc:  # a corrupt file raises anything from struct to json
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise PathProblem(f"not a readable glTF file ({why[:200]})") from None


class _Buffers:
    """The bytes of each buffer: the GLB's binary chunk, a data URI, or a file beside."""

    def __init__(self, gltf: Any, base: Path, read: Any) -> None:
        self.gltf, self.base, self.read = gltf, base, read
        self.cache: dict[int, bytes] = {}

    def get(self, i: int) -> bytes:
        if i in self.cache:
            return self.cache[i]
        buffers = self.gltf.buffers or []
        if not 0 <= i < len(buffers):
            raise PathProblem(f"buffer {i} does not exist")
        uri = buffers[i].uri
        if uri is None:
            blob = self.gltf.binary_blob()
            if blob is None:
                raise PathProblem(f"buffer {i} has no data")
            data = bytes(blob)
        elif uri.startswith("data:"):
            try:
                data = base64.b64decode(uri.split(",", 1)[1], validate=True)
            except (IndexError, binascii.Error):
                raise PathProblem(f"buffer {i}: a data URI that is not base64") from None
        else:
            data = self.read(self.base / uri, f"buffer {i} ({uri})")
        self.cache[i] = data
        return data


def _accessor(gltf: Any, buffers: _Buffers, index: Any, what: str) -> Array:
    """The floats of accessor ``index`` (count, width), or :class:`PathProblem`."""
    accessors = gltf.accessors or []
    if not isinstance(index, int) or not 0 <= index < len(accessors):
        raise PathProblem(f"{what}: accessor {index} does not exist")
    acc = accessors[index]
    if acc.componentType != _FLOAT or acc.type not in _WIDTH or acc.sparse is not None:
        raise PathProblem(
            f"{what}: accessor {index} is not of floats (SCALAR, VEC3 or VEC4, not sparse)"
        )
    width, count = _WIDTH[acc.type], int(acc.count)
    views = gltf.bufferViews or []
    if acc.bufferView is None or not 0 <= acc.bufferView < len(views):
        raise PathProblem(f"{what}: accessor {index} has no buffer view")
    view = views[acc.bufferView]
    data = buffers.get(view.buffer)
    stride = view.byteStride or 4 * width
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    need = start + stride * (count - 1) + 4 * width if count else start
    if count < 1 or need > len(data) or need > (view.byteOffset or 0) + view.byteLength:
        raise PathProblem(f"{what}: accessor {index} reaches past its data")
    raw = np.frombuffer(data, dtype="<f4", count=(stride // 4) * (count - 1) + width, offset=start)
    return raw.reshape(-1)[np.arange(count)[:, None] * (stride // 4) + np.arange(width)]


def _camera_node(gltf: Any, node: str | None) -> int:
    """The index of the camera node named ``node`` (None: the only one)."""
    nodes = gltf.nodes or []
    cams = [i for i, n in enumerate(nodes) if n.camera is not None]
    names = [nodes[i].name or f"#{i}" for i in cams]
    if node is not None:
        found = [i for i in cams if nodes[i].name == node]
        if not found:
            others = [i for i, n in enumerate(nodes) if n.name == node]
            if others:
                raise PathProblem(f"node {node!r} has no camera (camera nodes: {_listed(names)})")
            raise PathProblem(f"no node {node!r} (camera nodes: {_listed(names)})")
        return found[0]
    if not cams:
        raise PathProblem("has no camera node")
    if len(cams) > 1:
        raise PathProblem(f"has {len(cams)} camera nodes: choose one with node: {_listed(names)}")
    return cams[0]


def _listed(names: list[str]) -> str:
    return ", ".join(repr(n) for n in names) if names else "none"


def _chain_indices(gltf: Any, index: int) -> list[int]:
    """Node indices from the root down to ``index``."""
    parent: dict[int, int] = {}
    for i, n in enumerate(gltf.nodes or []):
        for c in n.children or []:
            parent.setdefault(c, i)
    out = [index]
    while out[-1] in parent:
        if parent[out[-1]] in out:
            raise PathProblem("its nodes' children make a loop")
        out.append(parent[out[-1]])
    return out[::-1]


def _sampler(gltf: Any, buffers: _Buffers, a: int, s: int) -> tuple[Array, Array, str]:
    """Key times (k,), values (k, width) and interpolation of sampler ``s`` of animation ``a``."""
    anim = gltf.animations[a]
    what = f"animation {anim.name or a!r}, sampler {s}"
    if not 0 <= s < len(anim.samplers or []):
        raise PathProblem(f"{what} does not exist")
    smp = anim.samplers[s]
    interp = smp.interpolation or "LINEAR"
    if interp not in ("LINEAR", "STEP"):
        raise PathProblem(f"{what}: {interp} interpolation is not supported (LINEAR or STEP)")
    times = checked_times(_accessor(gltf, buffers, smp.input, what), what)
    values = _accessor(gltf, buffers, smp.output, what)
    return times, values, interp


def _channels(
    gltf: Any, buffers: _Buffers, camera: int
) -> tuple[dict[tuple[int, str], Channel], ScalarKeys | None]:
    """Every TRS channel by (node, path), and the yfov keys (degrees) of ``camera``."""
    trs: dict[tuple[int, str], Channel] = {}
    fov: ScalarKeys | None = None
    pointer = f"/cameras/{camera}/perspective/yfov"
    for a, anim in enumerate(gltf.animations or []):
        for ch in anim.channels or []:
            target = ch.target
            if target is None:
                continue
            ext = (target.extensions or {}).get(_POINTER) if target.path == "pointer" else None
            if ext is not None and ext.get("pointer") == pointer and fov is None:
                times, values, interp = _sampler(gltf, buffers, a, ch.sampler)
                what = f"animation {anim.name or a!r}: yfov"
                v = checked_values(values, 1, times.size, what)[:, 0]
                if np.any(v <= 0.0) or np.any(v >= np.pi):
                    raise PathProblem(f"{what}: a yfov outside (0, pi) radians")
                fov = ScalarKeys(times, np.degrees(v), interp)  # type: ignore[arg-type]
            elif target.path in ("translation", "rotation", "scale") and target.node is not None:
                key = (int(target.node), str(target.path))
                if key in trs:
                    continue
                times, values, interp = _sampler(gltf, buffers, a, ch.sampler)
                width = 4 if target.path == "rotation" else 3
                what = f"animation {anim.name or a!r}: node {target.node} {target.path}"
                v = checked_values(values, width, times.size, what)
                trs[key] = Channel(target.path, times, v, interp)  # type: ignore[arg-type]
    return trs, fov


def _node_transform(node: Any, index: int, channels: tuple[Channel, ...]) -> NodeTransform:
    what = f"node {node.name or index!r}"
    if node.matrix is not None and list(node.matrix) != list(np.eye(4).reshape(-1)):
        if channels:
            raise PathProblem(f"{what}: has a matrix and is animated")
        m = checked_values(node.matrix, 16, 1, what + " matrix")[0]
        return NodeTransform(matrix=m.reshape(4, 4).T)  # glTF matrices are column-major
    rest = {}
    for key, width in (("translation", 3), ("rotation", 4), ("scale", 3)):
        val = getattr(node, key)
        if val is not None:
            rest[key] = checked_values(val, width, 1, f"{what} {key}")[0]
    return NodeTransform(channels=channels, **rest)


def read_gltf_path(data: bytes, base: Path, node: str | None, read: Any) -> CameraPath:
    """The camera path of a glTF file's camera node (module docstring).

    Parameters
    ----------
    data : bytes
        The .glb or .gltf file.
    base : Path
        The folder its external buffers are relative to.
    node : str or None
        The camera node's name (None: the file's only camera node).
    read : callable
        ``read(path, what) -> bytes`` of an external buffer (checked by the caller).

    Raises
    ------
    PathProblem
        The file, the node, a key or its data cannot be used (one message).
    """
    gltf = _document(data)
    index = _camera_node(gltf, node)
    cam_index = int(gltf.nodes[index].camera)
    cameras = gltf.cameras or []
    if not 0 <= cam_index < len(cameras):
        raise PathProblem(f"node {gltf.nodes[index].name!r}: camera {cam_index} does not exist")
    cam = cameras[cam_index]
    if cam.type != "perspective" or cam.perspective is None:
        raise PathProblem(f"camera {cam.name or cam_index!r} is not a perspective camera")
    buffers = _Buffers(gltf, base, read)
    trs, fov = _channels(gltf, buffers, cam_index)
    chain = []
    for i in _chain_indices(gltf, index):
        mine = tuple(c for (n, _), c in sorted(trs.items()) if n == i)
        chain.append(_node_transform(gltf.nodes[i], i, mine))
    if fov is None:
        yfov = float(cam.perspective.yfov)
        if not 0.0 < yfov < np.pi:
            raise PathProblem(f"camera {cam.name or cam_index!r}: yfov {yfov!r} outside (0, pi)")
        fov = ScalarKeys(np.zeros(1), np.array([np.degrees(yfov)]))
    aspect = cam.perspective.aspectRatio
    name = gltf.nodes[index].name or f"#{index}"
    return CameraPath(
        chain=Chain(tuple(chain)),
        world_from_source=Z_UP_TO_Y_UP.T.copy(),
        camera_from_node=CV_TO_GL.copy(),
        fov=fov,
        source=f"node {name!r}",
        aspect=float(aspect) if aspect else None,
    )
