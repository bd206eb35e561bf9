"""glTF/GLB scenes: a scene's ``gltf:`` file read into objects, anchors and node motions.

The rules (``docs/gltf.md`` tells them to users):

- glTF is y up, right-handed, metres; shotkit's world is z up. A glTF world point
  ``(x, y, z)`` is shotkit's ``(x, -z, y)`` (``geometry.interchange.world_from_yup``: the
  axis change Blender's exporter applies, undone).
- A node with a mesh (triangles) becomes an object named after the node. Its frame:
  the node's world rotation (scale and shear taken out: the rotation of its polar
  decomposition), its origin the centre of the mesh's bounding box in that frame; for a
  capsule the axes are permuted (a proper rotation) so that z is the longest side.
  The mesh (scaled into metres) renders in frames; the constraints see the box, the
  capsule, the mesh or a declared proxy.
- A node without a mesh (an empty) becomes an anchor of its nearest object ancestor,
  at the node's origin, when its place in that object is fixed (not animated). Any other
  empty (no object above it, or moving in it) becomes an invisible marker object (a
  sphere of ``marker_radius``, no obstacle, no occluder). A mesh node is also an anchor
  of its nearest object ancestor (its origin) when fixed in it.
- Names: a node's name with every character outside ``[A-Za-z0-9_-]`` replaced by
  ``_`` (and ``_`` put first when it starts with a digit or ``-``); an unnamed node is
  ``node_<index>``. Two nodes with the same name are an error, as is a glTF name equal
  to an ``objects:`` entry's.
- Animation: translation, rotation and scale channels, ``LINEAR`` and ``STEP``
  (``CUBICSPLINE`` is refused); ``weights`` (morph targets) are ignored. An object
  follows the path of its origin through the whole hierarchy (a parent's animation moves
  its children) and turns with the node's rotation (``scene.orientation.NodeTurn``); its
  size must stay that of t = 0, unless its override says ``animation: path`` (the origin
  follows, the orientation is kept) or ``static``.

The file is read with the standard library (``json``, ``struct``) and numpy: pygltflib's
document model costs ~0.25 ms a node (2.5 s for 10,000 nodes), this reader is linear in
the nodes and accessors with a few microseconds each.

The file is untrusted: every JSON item is type-checked where it is read (a problem is
``/json/pointer: what is wrong``), sizes are checked against the bytes present before
anything is allocated, the nesting, the nodes and the animated chains are bounded
(``MAX_JSON_DEPTH``, ``MAX_NODES``, ``MAX_ANIMATED_LINKS``), the hierarchy is walked
iteratively in linear time, and buffer files are read only from inside the file's folder.
"""

from __future__ import annotations

import base64
import contextlib
import fnmatch
import json
import math
import os
import re
import stat
import struct
import urllib.parse
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from pydantic import ValidationError

from shotkit.geometry.animation import Chain, Channel, NodeTransform
from shotkit.geometry.interchange import Z_UP_TO_Y_UP
from shotkit.geometry.so3 import quat_from_matrix
from shotkit.limits import Limits
from shotkit.shotfile.common import MAX_LENGTH, Loc, PoseSpec
from shotkit.shotfile.scene import (
    BoxSpec,
    CapsuleShapeSpec,
    GltfNodeSpec,
    GltfSpec,
    MaterialSpec,
    MeshSpec,
    ObjectSpec,
    SphereShapeSpec,
)
from shotkit.shotfile.yamlio import path_exists, path_is_file

__all__ = ["GltfProblem", "GltfScene", "PointTrack", "object_name", "read_gltf"]

#: glTF's y-up world to shotkit's z-up one (and back).
_ZY = Z_UP_TO_Y_UP
_YZ = np.ascontiguousarray(Z_UP_TO_Y_UP.T)
#: Smallest side (m) of a box made from a mesh's bounds (a flat mesh is 1 mm thick).
MIN_SIDE = 1e-3
#: Relative change of an object's world rotation and scale under which it "only translates".
CONSTANT_TOL = 1e-9

_COMPONENTS = {5120: "i1", 5121: "u1", 5122: "i2", 5123: "u2", 5125: "u4", 5126: "f4"}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_BAD_CHAR = re.compile(r"[^A-Za-z0-9_\-]")
#: Extensions a file may *require* that change nothing shotkit reads.
_HARMLESS = {"KHR_materials_unlit", "KHR_texture_transform", "KHR_lights_punctual"}


class PointTrack(NamedTuple):
    """The animated path of a point: ``base @ chain.matrices(t) @ [point, 1]``
    (``shotkit.scene.motion.NodePath`` at run time)."""

    chain: Chain
    point: np.ndarray
    base: np.ndarray
    #: With a turning object (``animation: full`` of a node that rotates): ``A`` (3, 3)
    #: with ``R_wo(t) = polar((base @ chain.matrices(t))[:3, :3]) @ A``; None: the
    #: object keeps its orientation.
    axes: np.ndarray | None = None


@dataclass
class GltfScene:
    """What a glTF file adds to a scene: objects (validated models), their meshes
    (object frame) and the tracks of the animated ones, by object name."""

    objects: list[ObjectSpec] = field(default_factory=list)
    meshes: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    tracks: dict[str, PointTrack] = field(default_factory=dict)
    #: The files it was read from: the glTF file, its external buffers and images.
    files: list[Path] = field(default_factory=list)


class GltfProblem(NamedTuple):
    """A problem of the file or of an override: where in the scene file, and what."""

    loc: Loc
    message: str


class _Bad(Exception):
    """The file cannot be read (one problem, located at ``gltf.path``): the message is
    ``/json/pointer: what is wrong``, in the file's terms."""


#: Deepest nesting of the JSON (objects and lists) read: glTF needs 4, the rest is for
#: ``extras`` and ``extensions``. Deeper is refused before parsing.
MAX_JSON_DEPTH = 64
#: Most nodes a file may have (the hierarchy is walked in linear time, any depth).
MAX_NODES = 100_000
#: Most node transforms in the animated nodes' paths together (each animated object or
#: marker, and each check that an anchor is fixed, costs its depth in the hierarchy, at
#: load time and at every step of a shot).
MAX_ANIMATED_LINKS = 100_000
#: Most node transforms evaluated by the load's checks of the animated nodes (each check
#: evaluates a chain at its key times and between them: depth x times).
MAX_ANIMATED_EVALS = 20_000_000
#: Most key times of one animation sampler.
MAX_KEYS = 1_000_000
#: Latest key time (s), and earliest (-MAX_KEY_TIME).
MAX_KEY_TIME = 1e6
_CHUNK = 4096
#: The accessors decoded (as 8-byte numbers) take at most this many times
#: ``Limits.max_mesh_bytes``: a file's own bytes decode to at most 8 times their size.
DECODED_FACTOR = 8
#: Bytes a vertex, and a triangle, of the nodes' meshes count against
#: ``Limits.max_mesh_bytes`` (their size as float32 / uint32): a mesh on 10,000 nodes
#: is 10,000 meshes in the scene.
MESH_ITEM_BYTES = 12
#: Largest norm of a node's rotation read (glTF's are unit quaternions; normalizing one
#: of norm 1e155 squares it past the largest float).
MAX_QUATERNION_NORM = 1e6
#: Longest integer literal read as an integer (longer ones are read as floats, which no
#: index or count can be).
_MAX_INT_DIGITS = 20
_STRING = re.compile(rb'"[^"\\]*(?:\\.?[^"\\]*)*(?:"|\Z)', re.S)
_BRACKETS = np.zeros(256, dtype=np.int8)
_BRACKETS[[ord("["), ord("{")]] = 1
_BRACKETS[[ord("]"), ord("}")]] = -1


def _clip(text: str, n: int = 40) -> str:
    return text if len(text) <= n else f"{text[:20]}... ({len(text)} characters)"


def _n(i: int) -> str:
    """An integer as a message shows it (a 300-digit one shortened)."""
    return _clip(str(i))


def _show(v: object) -> str:
    """A JSON value as a message shows it: short, in JSON's terms."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, dict):
        return "an object"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, str):
        return _clip(json.dumps(v))
    if isinstance(v, float):
        return _clip(f"{v:.6g}")
    return _clip(repr(v))


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _as_dict(v: object, ptr: str, what: str = "an object") -> dict[str, Any]:
    if not isinstance(v, dict):
        raise _Bad(f"{ptr}: expected {what}, got {_show(v)}")
    return v


def _get_list(d: dict[str, Any], key: str, ptr: str, what: str = "a list") -> list[Any]:
    v = d.get(key, [])
    if not isinstance(v, list):
        raise _Bad(f"{ptr}/{key}: expected {what}, got {_show(v)}")
    return v


def _get_dict(d: dict[str, Any], key: str, ptr: str) -> dict[str, Any]:
    return _as_dict(d.get(key, {}), f"{ptr}/{key}")


def _integral(v: object) -> int | None:
    """``v`` as an integer when it is one (an integral float too), else None."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    if isinstance(v, float) and not (math.isfinite(v) and v.is_integer()):
        return None
    return int(v)


def _int(v: object, ptr: str, lo: int = 0, hi: int | None = None) -> int:
    """An integer (an integral float too) in ``[lo, hi]``."""
    i = _integral(v)
    if i is None:
        raise _Bad(f"{ptr}: expected an integer, got {_show(v)}")
    if i < lo or (hi is not None and i > hi):
        bound = f"at least {lo}" if hi is None else f"from {lo} to {hi}"
        raise _Bad(f"{ptr}: {_show(v)} is out of range (expected {bound})")
    return i


def _index(v: object, ptr: str, n: int, what: str) -> int:
    """An index into a list of ``n`` ``what``s."""
    i = _integral(v)
    if i is None:
        raise _Bad(f"{ptr}: expected {what} index, got {_show(v)}")
    if not 0 <= i < n:
        raise _Bad(f"{ptr}: no {what} {_show(v)} (the file has {n})")
    return i


def _number(v: object, ptr: str) -> float:
    if not _is_number(v):
        raise _Bad(f"{ptr}: expected a number, got {_show(v)}")
    x = float(v)  # type: ignore[arg-type]
    if not math.isfinite(x):
        raise _Bad(f"{ptr}: not finite ({_show(x)})")
    return x


def _numbers(v: object, ptr: str, sizes: tuple[int, ...]) -> list[float]:
    """A list of finite numbers, of one of the ``sizes``."""
    if not isinstance(v, list) or len(v) not in sizes:
        n = " or ".join(str(k) for k in sizes)
        raise _Bad(f"{ptr}: expected a list of {n} numbers, got {_show(v)}")
    for k, x in enumerate(v):
        if not _is_number(x):
            raise _Bad(f"{ptr}/{k}: expected a number, got {_show(x)}")
    if not all(math.isfinite(x) for x in v):
        bad = next(x for x in v if not math.isfinite(x))
        raise _Bad(f"{ptr}: not finite ({_show(float(bad))})")
    return v


def _items(doc: dict[str, Any], kind: str) -> list[Any]:
    return _get_list(doc, kind, "", f"a list of {kind}")


def _item(doc: dict[str, Any], kind: str, ref: object, ptr: str, what: str) -> tuple[int, dict]:
    """The ``kind`` item the reference ``ref`` (at ``ptr``) names: its index and object."""
    items = _items(doc, kind)
    i = _index(ref, ptr, len(items), what)
    return i, _as_dict(items[i], f"/{kind}/{i}")


def object_name(raw: object, index: int) -> str:
    """The shotkit name of glTF node ``index`` named ``raw`` (see the module's rules)."""
    if not isinstance(raw, str) or not raw:
        return f"node_{index}"
    name = _BAD_CHAR.sub("_", raw)
    return name if re.match(r"[A-Za-z_]", name) else "_" + name


# ----------------------------------------------------------------------------- the file


def _json_depth(text: bytes) -> int:
    """The deepest nesting of objects and lists in JSON ``text`` (its strings left out),
    in linear time and without recursion."""
    bare = _STRING.sub(b'""', text)
    steps = _BRACKETS[np.frombuffer(bare, dtype=np.uint8)]
    steps = steps[np.flatnonzero(steps)].astype(np.int32)
    return int(np.cumsum(steps).max()) if steps.size else 0


def _parse_int(text: str) -> int | float:
    return int(text) if len(text) <= _MAX_INT_DIGITS else float(text)


def _read_document(path: Path) -> tuple[dict[str, Any], bytes | None]:
    data = path.read_bytes()
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise _Bad("the GLB header is cut short")
        version, length = struct.unpack_from("<II", data, 4)
        if version != 2:
            raise _Bad(f"GLB version {version}: only glTF 2.0 is read")
        if length > len(data):
            raise _Bad(f"the GLB says {length} bytes but the file has {len(data)}: cut short")
        chunks: list[tuple[bytes, bytes]] = []
        i = 12
        while i + 8 <= length:
            size, kind = struct.unpack_from("<I4s", data, i)
            if i + 8 + size > length:
                raise _Bad("a GLB chunk runs past the end of the file")
            chunks.append((kind, data[i + 8 : i + 8 + size]))
            i += 8 + size
        if not chunks or chunks[0][0] != b"JSON":
            raise _Bad("the GLB has no JSON chunk first")
        text = chunks[0][1]
        blob = next((c for k, c in chunks[1:] if k == b"BIN\x00"), None)
    else:
        text, blob = data, None
    depth = _json_depth(text)
    if depth > MAX_JSON_DEPTH:
        raise _Bad(f"its JSON nests {depth} deep, deeper than the limit of {MAX_JSON_DEPTH}")
    try:
        doc = json.loads(text.decode("utf-8"), parse_int=_parse_int)
    except UnicodeDecodeError as exc:
        raise _Bad(f"not a glTF file (its JSON is not UTF-8: byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise _Bad(
            f"not a glTF file (its JSON does not parse: {exc.msg} at line {exc.lineno}"
            f" column {exc.colno})"
        ) from None
    except (ValueError, RecursionError):
        raise _Bad("not a glTF file (its JSON does not parse)") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("asset"), dict):
        raise _Bad("not a glTF file (no 'asset')")
    version = doc["asset"].get("version", "")
    if not isinstance(version, str) or not version.startswith("2."):
        raise _Bad(f"/asset/version: glTF version {_show(version)}: only 2.0 is read")
    required = _get_list(doc, "extensionsRequired", "", "a list of extension names")
    for k, e in enumerate(required):
        if not isinstance(e, str):
            raise _Bad(f"/extensionsRequired/{k}: expected an extension name, got {_show(e)}")
    unknown = sorted(set(required) - _HARMLESS)
    if unknown:
        names = _clip(", ".join(unknown), 200)
        raise _Bad(f"the file requires extensions shotkit does not read: {names}")
    return doc, blob


def _file_kind(mode: int) -> str:
    for test, what in (
        (stat.S_ISDIR, "a folder"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return what
    return "not a regular file"


class _Buffers:
    """Accessor data as float64/int64 arrays, each accessor decoded once. Every size is
    checked against the bytes present before anything is allocated; buffer files are
    read only from inside the glTF file's folder, and count against the size limit."""

    def __init__(
        self, doc: dict[str, Any], blob: bytes | None, folder: Path, limit: int, used: int
    ) -> None:
        self.doc, self.blob, self.folder = doc, blob, folder
        self.limit = limit  # Limits.max_mesh_bytes
        self.budget = limit - used  # bytes the buffer files may still take
        self.decoded = 0  # bytes of the accessors decoded
        self._buffers: dict[int, bytes] = {}
        self._accessors: dict[int, np.ndarray] = {}

    def buffer(self, ref: object, ptr: str) -> bytes:
        i, spec = _item(self.doc, "buffers", ref, ptr, "buffer")
        if i in self._buffers:
            return self._buffers[i]
        at = f"/buffers/{i}"
        length = _int(spec.get("byteLength", 0), f"{at}/byteLength")
        uri = spec.get("uri")
        if uri is None:
            if self.blob is None:
                raise _Bad(f"{at}: no uri and the file has no binary chunk")
            data = self.blob
        elif not isinstance(uri, str):
            raise _Bad(f"{at}/uri: expected a string, got {_show(uri)}")
        elif uri.startswith("data:"):
            _, comma, payload = uri.partition(",")
            if not comma:
                raise _Bad(f"{at}/uri: a data: URI without its ','")
            try:
                data = base64.b64decode(payload)
            except ValueError:  # binascii.Error, or a character outside ASCII
                raise _Bad(f"{at}/uri: its base64 data does not decode") from None
        else:
            data = self._file(uri, f"{at}/uri")
        if len(data) < length:
            raise _Bad(f"{at}: {len(data)} bytes, shorter than its byteLength {_n(length)}")
        self._buffers[i] = data
        return data

    def _file(self, uri: str, ptr: str) -> bytes:
        shown = _show(uri)
        if (
            "\x00" in uri
            or uri.startswith(("/", "\\"))
            or re.match(r"[A-Za-z][A-Za-z0-9+.\-]*:", uri)
        ):
            raise _Bad(
                f"{ptr}: {shown} is an absolute path or a URL: a buffer is read only from"
                " a relative path inside the glTF file's folder (or a data: URI)"
            )
        try:
            target = (self.folder / uri).resolve()
        except (OSError, RuntimeError, ValueError):
            raise _Bad(f"{ptr}: {shown} cannot be resolved (a symlink loop?)") from None
        if not target.is_relative_to(self.folder):
            raise _Bad(f"{ptr}: {shown} is outside the glTF file's folder: not read")
        try:
            st = os.stat(target)
        except FileNotFoundError:
            raise _Bad(f"{ptr}: buffer file not found: {shown}") from None
        except OSError:
            raise _Bad(f"{ptr}: buffer file {shown} cannot be read") from None
        if not stat.S_ISREG(st.st_mode):
            raise _Bad(f"{ptr}: {shown} is {_file_kind(st.st_mode)}, not a buffer file")
        self._charge(st.st_size, ptr, shown)
        try:
            fd = os.open(target, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        except OSError:
            raise _Bad(f"{ptr}: buffer file {shown} cannot be read") from None
        with os.fdopen(fd, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):  # swapped since the stat
                raise _Bad(f"{ptr}: {shown} is not a regular file")
            data = f.read(st.st_size + 1)  # no more than was charged
        if len(data) != st.st_size:
            raise _Bad(f"{ptr}: buffer file {shown} changed while it was read")
        return data

    def _charge(self, size: int, ptr: str, shown: str) -> None:
        self.budget -= size
        if self.budget < 0:
            raise _Bad(
                f"{ptr}: {shown} takes the glTF file and its buffers over the limit of"
                f" {self.limit / 2**20:.3g} MiB (--max-mesh-mb)"
            )

    def _decode(self, numbers: int, at: str) -> None:
        """Count ``numbers`` decoded (as 8-byte numbers) against a multiple of the limit:
        several accessors may view the same bytes, their arrays would add up without it."""
        self.decoded += numbers * 8
        if self.decoded > DECODED_FACTOR * self.limit:
            raise _Bad(
                f"{at}: the accessors decoded so far take {self.decoded / 2**20:.3g} MiB,"
                f" over {DECODED_FACTOR} times the limit of {self.limit / 2**20:.3g} MiB"
                " (--max-mesh-mb; accessors viewing the same bytes count each time)"
            )

    def accessor(
        self, ref: object, ptr: str, kinds: tuple[str, ...] = (), most: int | None = None
    ) -> np.ndarray:
        """The accessor the reference ``ref`` (at ``ptr``) names, as an array (count,
        width) (float64 for floats, else int64); ``kinds``: the types it may have;
        ``most``: the largest count it may have."""
        i, acc = _item(self.doc, "accessors", ref, ptr, "accessor")
        at = f"/accessors/{i}"
        layout = _layout(acc, i, at, ptr, kinds, most)
        if i in self._accessors:
            return self._accessors[i]
        if "bufferView" not in acc:
            out = self._zeros(layout, at)
        else:
            out = self._viewed(acc, layout, i, at)
        if out.dtype == np.float64 and not np.all(np.isfinite(out)):
            raise _Bad(f"{at}: holds numbers that are not finite")
        self._accessors[i] = out
        return out

    def _zeros(self, layout: _Layout, at: str) -> np.ndarray:
        """The zeros (count, width) of an accessor without a bufferView (glTF's rule),
        charged as the bytes a buffer of them would take."""
        count, width, item = layout.count, layout.width, layout.item
        if count * item > self.limit:
            raise _Bad(
                f"{at}: {_n(count)} elements without a bufferView: {count * item / 2**20:.3g}"
                f" MiB, over the limit of {self.limit / 2**20:.3g} MiB (--max-mesh-mb)"
            )
        self._decode(count * width, at)
        return np.zeros((count, width))

    def _viewed(self, acc: dict[str, Any], layout: _Layout, i: int, at: str) -> np.ndarray:
        """The elements (count, width) of accessor ``i`` (``acc``, at ``at``) read from
        its buffer view, bounds and stride checked first: float64 for floats (and
        normalized integers, in [-1, 1]), else int64."""
        count, width, ctype = layout.count, layout.width, layout.ctype
        dtype, item, normalized = layout.dtype, layout.item, layout.normalized
        v, view = _item(
            self.doc, "bufferViews", acc["bufferView"], f"{at}/bufferView", "buffer view"
        )
        vt = f"/bufferViews/{v}"
        data = self.buffer(view.get("buffer", 0), f"{vt}/buffer")
        offset = _int(view.get("byteOffset", 0), f"{vt}/byteOffset")
        if "byteLength" not in view:
            raise _Bad(f"{vt}: no byteLength")
        length = _int(view["byteLength"], f"{vt}/byteLength")
        if offset + length > len(data):
            raise _Bad(
                f"{vt}: bytes {_n(offset)} to {_n(offset + length)} of a buffer of {len(data)}:"
                " runs past its end"
            )
        stride = _int(view.get("byteStride", 0), f"{vt}/byteStride", 0, 252)
        if stride and stride < item:
            raise _Bad(
                f"{vt}/byteStride: {stride} bytes, less than one element of accessor"
                f" {i} ({item} bytes)"
            )
        stride = stride or item
        start = offset + _int(acc.get("byteOffset", 0), f"{at}/byteOffset")
        end = start + stride * (count - 1) + item if count else start
        if end > offset + length:
            raise _Bad(
                f"{at}: {_n(count)} elements need {_n(end - offset)} bytes of buffer view {v},"
                f" which has {_n(length)}: runs past its end"
            )
        self._decode(count * width, at)
        raw = np.ndarray(
            (count, width),
            dtype=dtype,
            buffer=data,
            offset=start,
            strides=(stride, dtype.itemsize),
        )
        out = raw.astype(np.float64 if ctype == 5126 else np.int64)
        if normalized and ctype != 5126:
            out = _denormalize(out.astype(np.float64), ctype)
        return out


@dataclass(frozen=True)
class _Layout:
    """How an accessor's elements are read.

    Attributes
    ----------
    count : int
        Its elements.
    width : int
        Numbers an element (1 for SCALAR, 3 for VEC3, 16 for MAT4...).
    ctype : int
        glTF's component type (5120 to 5126).
    dtype : numpy.dtype
        The little-endian type of a number.
    item : int
        Bytes of one element.
    normalized : bool
        Integers read as fractions of their range.
    """

    count: int
    width: int
    ctype: int
    dtype: np.dtype
    item: int
    normalized: bool


def _layout(
    acc: dict[str, Any], i: int, at: str, ptr: str, kinds: tuple[str, ...], most: int | None
) -> _Layout:
    """An accessor checked, in the order its messages are told; how its elements are read.

    Parameters
    ----------
    acc : dict
        The accessor's JSON object.
    i : int
        Its index in ``/accessors``.
    at : str
        Its JSON pointer (``/accessors/<i>``).
    ptr : str
        The JSON pointer of the reference to it.
    kinds : tuple of str
        The types it may have (SCALAR, VEC3...; empty: any).
    most : int or None
        The largest count it may have (None: no bound).
    """
    kind = acc.get("type")
    if not isinstance(kind, str) or kind not in _WIDTH:
        raise _Bad(f"{at}/type: expected an accessor type (SCALAR, VEC3...), got {_show(kind)}")
    if kinds and kind not in kinds:
        raise _Bad(f"{ptr}: accessor {i} is a {kind}, expected {' or '.join(kinds)}")
    if "sparse" in acc:
        raise _Bad(f"{at}: a sparse accessor: not read")
    ctype = acc.get("componentType")
    if not isinstance(ctype, int) or isinstance(ctype, bool) or ctype not in _COMPONENTS:
        raise _Bad(
            f"{at}/componentType: expected a component type (5120 to 5126), got {_show(ctype)}"
        )
    if "count" not in acc:
        raise _Bad(f"{at}: no count")
    count, width = _int(acc["count"], f"{at}/count"), _WIDTH[kind]
    if most is not None and count > most:
        raise _Bad(f"{ptr}: accessor {i} has {_n(count)} elements, over the limit of {most}")
    dtype = np.dtype(_COMPONENTS[ctype]).newbyteorder("<")
    item = dtype.itemsize * width
    normalized = acc.get("normalized", False)
    if not isinstance(normalized, bool):
        raise _Bad(f"{at}/normalized: expected true or false, got {_show(normalized)}")
    return _Layout(count, width, ctype, dtype, item, normalized)


def _denormalize(v: np.ndarray, ctype: int) -> np.ndarray:
    scale = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0, 5125: 4294967295.0}[ctype]
    return np.maximum(v / scale, -1.0)


def _mesh(
    doc: dict[str, Any], buf: _Buffers, ref: object, ptr: str
) -> tuple[np.ndarray, np.ndarray, int | None]:
    """Vertices (n, 3) and triangles (m, 3) of the mesh ``ref`` (all its triangle
    primitives, glTF's node frame), and the material of its first one."""
    m, mesh = _item(doc, "meshes", ref, ptr, "mesh")
    at = f"/meshes/{m}"
    verts, faces, material = [], [], None
    n = 0
    for p, prim in enumerate(_get_list(mesh, "primitives", at, "a list of primitives")):
        pt = f"{at}/primitives/{p}"
        prim = _as_dict(prim, pt)
        mode = _int(prim.get("mode", 4), f"{pt}/mode", 0, 6)
        attributes = _get_dict(prim, "attributes", pt)
        if mode not in (4, 5, 6) or "POSITION" not in attributes:
            continue  # points and lines have no surface
        V = buf.accessor(attributes["POSITION"], f"{pt}/attributes/POSITION", ("VEC3",))
        if "indices" in prim:
            idx = buf.accessor(prim["indices"], f"{pt}/indices", ("SCALAR",)).reshape(-1)
            if idx.dtype != np.int64:
                raise _Bad(f"{pt}/indices: the accessor holds floats, not vertex indices")
        else:
            idx = np.arange(V.shape[0])
        if idx.size and (idx.min() < 0 or idx.max() >= V.shape[0]):
            raise _Bad(
                f"{pt}/indices: index {int(idx.max())} is out of range ({V.shape[0]} vertices)"
            )
        if idx.size < 3:
            F = np.zeros((0, 3), dtype=np.int64)
        elif mode == 4:
            F = idx[: idx.size - idx.size % 3].reshape(-1, 3)
        elif mode == 5:  # strip: every other triangle flipped to keep the winding
            k = np.arange(max(idx.size - 2, 0))
            F = np.stack([idx[k], idx[k + 1 + k % 2], idx[k + 2 - k % 2]], 1)
        else:  # fan
            k = np.arange(1, max(idx.size - 1, 1))
            F = np.stack([np.full(k.size, idx[0]), idx[k], idx[k + 1]], 1)
        if material is None and "material" in prim:
            material = _index(
                prim["material"], f"{pt}/material", len(_items(doc, "materials")), "material"
            )
        verts.append(V)
        faces.append(F + n)
        n += V.shape[0]
    if not verts:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64), None
    return np.vstack(verts), np.vstack(faces).astype(np.int64), material


def _material(doc: dict[str, Any], i: int | None) -> MaterialSpec:
    if i is None:
        return MaterialSpec()
    _, mat = _item(doc, "materials", i, f"/materials/{i}", "material")
    at = f"/materials/{i}/pbrMetallicRoughness"
    pbr = _get_dict(mat, "pbrMetallicRoughness", f"/materials/{i}")
    factor = _numbers(pbr.get("baseColorFactor", [1, 1, 1, 1]), f"{at}/baseColorFactor", (3, 4))
    color = [min(max(float(c), 0.0), 1.0) for c in factor]
    metallic = _number(pbr.get("metallicFactor", 1.0), f"{at}/metallicFactor")
    roughness = _number(pbr.get("roughnessFactor", 1.0), f"{at}/roughnessFactor")
    return MaterialSpec(
        color=tuple(color[:3]) if len(color) < 4 or color[3] >= 1.0 else tuple(color),
        metallic=min(max(metallic, 0.0), 1.0),
        roughness=min(max(roughness, 0.0), 1.0),
    )


def _transform(node: dict[str, Any], at: str, channels: tuple[Channel, ...]) -> NodeTransform:
    if "matrix" in node:
        m = _numbers(node["matrix"], f"{at}/matrix", (16,))
        M = np.asarray(m, dtype=np.float64).reshape(4, 4).T  # column-major
        if channels:
            raise _Bad(f"{at}: a node with a 'matrix' is animated (glTF forbids it)")
        return NodeTransform(matrix=M)
    t = (
        None
        if "translation" not in node
        else _numbers(node["translation"], f"{at}/translation", (3,))
    )
    q = None if "rotation" not in node else _numbers(node["rotation"], f"{at}/rotation", (4,))
    s = None if "scale" not in node else _numbers(node["scale"], f"{at}/scale", (3,))
    if q is not None:
        norm = math.hypot(*q)  # no overflow, where numpy's norm squares
        if not norm > 1e-12:
            raise _Bad(f"{at}/rotation: a zero quaternion")
        if norm > MAX_QUATERNION_NORM:
            raise _Bad(f"{at}/rotation: its norm is {norm:.3g}: not a unit quaternion")
    return NodeTransform(
        translation=None if t is None else np.asarray(t, float),
        rotation=None if q is None else np.asarray(q, dtype=np.float64),
        scale=None if s is None else np.asarray(s, dtype=np.float64),
        channels=channels,
    )


def _channels(
    doc: dict[str, Any], buf: _Buffers, wanted: list[str] | None, n_nodes: int
) -> tuple[dict[int, tuple[Channel, ...]], list[str]]:
    """Channels by node index of the animations played; the names of the wanted ones
    that are not in the file."""
    out: dict[int, list[Channel]] = {}
    seen: dict[tuple[int, str], str] = {}
    names = []
    for a, anim in enumerate(_items(doc, "animations")):
        at = f"/animations/{a}"
        anim = _as_dict(anim, at)
        name = anim.get("name") or f"animation_{a}"
        if not isinstance(name, str):
            raise _Bad(f"{at}/name: expected a string, got {_show(name)}")
        names.append(name)
        if wanted is not None and name not in wanted:
            continue
        shown = _show(name)
        samplers = _get_list(anim, "samplers", at, "a list of samplers")
        for c, ch in enumerate(_get_list(anim, "channels", at, "a list of channels")):
            ct = f"{at}/channels/{c}"
            ch = _as_dict(ch, ct)
            target = _get_dict(ch, "target", ct)
            path, node = target.get("path"), target.get("node")
            if path == "weights" or node is None:
                continue  # morph weights deform meshes: shapes are rigid
            if path not in ("translation", "rotation", "scale"):
                raise _Bad(f"{ct}/target/path: unknown path {_show(path)}")
            node = _index(node, f"{ct}/target/node", n_nodes, "node")
            s = _index(ch.get("sampler"), f"{ct}/sampler", len(samplers), "sampler")
            st = f"{at}/samplers/{s}"
            sampler = _as_dict(samplers[s], st)
            interp = sampler.get("interpolation", "LINEAR")
            if interp not in ("LINEAR", "STEP"):
                if interp != "CUBICSPLINE":
                    raise _Bad(f"{st}/interpolation: unknown interpolation {_show(interp)}")
                raise _Bad(
                    f"animation {shown} channel {c} (node {node}, {path}): {interp}"
                    " interpolation is not supported (LINEAR and STEP are: re-export"
                    " with linear interpolation, Blender's default when sampling)"
                )
            if (node, path) in seen:
                raise _Bad(
                    f"node {node}'s {path} is animated by both {_show(seen[node, path])} and"
                    f" {shown}: choose with gltf.animations"
                )
            seen[node, path] = name
            if "input" not in sampler or "output" not in sampler:
                raise _Bad(f"{st}: needs an input and an output accessor")
            times = buf.accessor(sampler["input"], f"{st}/input", ("SCALAR",), MAX_KEYS)
            times = times.reshape(-1)
            if times.size and not float(np.abs(times).max()) <= MAX_KEY_TIME:
                raise _Bad(
                    f"{st}/input: a key time of {float(np.abs(times).max()):.3g} s, beyond"
                    f" {MAX_KEY_TIME:.0e} s"
                )
            width = 4 if path == "rotation" else 3
            kind = "VEC4" if path == "rotation" else "VEC3"
            values = buf.accessor(sampler["output"], f"{st}/output", (kind,), MAX_KEYS)
            if values.shape != (times.size, width):
                raise _Bad(
                    f"animation {shown} channel {c}: {values.shape[0]} values for"
                    f" {times.size} key times"
                )
            try:
                out.setdefault(node, []).append(Channel(path, times, values, interp))
            except ValueError as exc:
                raise _Bad(f"animation {shown} channel {c}: {exc}") from None
    missing = [] if wanted is None else [w for w in wanted if w not in names]
    return {k: tuple(v) for k, v in out.items()}, missing


# ----------------------------------------------------------------------------- overrides


def _overrides(
    spec: GltfSpec, names: dict[int, tuple[str, str]]
) -> tuple[dict[int, GltfNodeSpec], dict[int, str], set[int], list[GltfProblem]]:
    """Per node index: the merged override, the key that named it, and the ignored
    nodes (before taking subtrees); problems of keys and patterns that match nothing."""
    by_name: dict[str, int] = {}
    for i, (raw, name) in names.items():
        by_name.setdefault(name, i)
        by_name.setdefault(raw, i)
    problems: list[GltfProblem] = []
    ignored: set[int] = set()
    for j, pat in enumerate(spec.ignore):
        hit = {i for i, (raw, nm) in names.items() if _match(pat, raw) or _match(pat, nm)}
        if not hit:
            problems.append(GltfProblem(("gltf", "ignore", j), f"no node matches {pat!r}"))
        ignored |= hit
    merged: dict[int, dict[str, Any]] = {}
    keys: dict[int, str] = {}
    patterns = [(k, v) for k, v in spec.nodes.items() if _is_pattern(k)]
    exact = [(k, v) for k, v in spec.nodes.items() if not _is_pattern(k)]
    for key, ov in patterns:
        found = [i for i, (raw, nm) in names.items() if _match(key, raw) or _match(key, nm)]
        if not found:
            problems.append(GltfProblem(("gltf", "nodes", key), f"no node matches {key!r}"))
        for i in found:
            merged.setdefault(i, {}).update(ov.model_dump(exclude_none=True))
            keys[i] = key
    for key, ov in exact:
        if key not in by_name:
            problems.append(
                GltfProblem(("gltf", "nodes", key), f"unknown node {key!r} in {spec.path}")
            )
            continue
        i = by_name[key]
        merged.setdefault(i, {}).update(ov.model_dump(exclude_none=True))
        keys[i] = key
    return {i: GltfNodeSpec.model_validate(d) for i, d in merged.items()}, keys, ignored, problems


def _is_pattern(key: str) -> bool:
    return any(c in key for c in "*?[")


def _match(pattern: str, name: str) -> bool:
    return fnmatch.fnmatchcase(name, pattern)


# ----------------------------------------------------------------------------- objects


def _polar(L: np.ndarray) -> tuple[np.ndarray, bool]:
    """The rotation (3, 3) of the polar decomposition of ``L`` (3, 3); True when ``L``
    mirrors (its det < 0: the rotation of ``L diag(1, 1, -1)``)."""
    U, _, Vt = np.linalg.svd(L)
    R = U @ Vt
    if np.linalg.det(R) < 0.0:
        U[:, -1] *= -1.0
        R = U @ Vt
        return R, True
    return R, False


def _capsule_frame(V: np.ndarray) -> np.ndarray:
    """A permutation rotation P (3, 3) putting the longest side of ``V``'s box on z."""
    ext = np.ptp(V, axis=0) if V.size else np.zeros(3)
    k = int(np.argmax(ext))
    return np.eye(3)[:, [(k + 1) % 3, (k + 2) % 3, k]]


def _capsule_around(V: np.ndarray) -> tuple[float, float]:
    """Radius and tip-to-tip height of the least capsule about the z axis through the
    origin of the box centre that contains the points ``V`` (n, 3)."""
    rho = np.hypot(V[:, 0], V[:, 1])
    r = max(float(rho.max()), 0.5 * MIN_SIDE)
    h = float(np.max(np.abs(V[:, 2]) - np.sqrt(np.maximum(r * r - rho * rho, 0.0))))
    return r, 2.0 * (max(h, 0.0) + r)


def read_gltf(spec: GltfSpec, base: Path, limits: Limits) -> tuple[GltfScene, list[GltfProblem]]:
    """Read ``spec.path`` (relative to ``base``) into objects; every problem found.

    File problems come alone (located at ``gltf.path``); problems of overrides and
    nodes come together.
    """
    path = (base / spec.path).resolve()
    at_path: Loc = ("gltf", "path")
    if path_exists(path) and not path_is_file(path):
        return GltfScene(), [GltfProblem(at_path, f"not a regular file: {spec.path}")]
    if not path_is_file(path):
        return GltfScene(), [GltfProblem(at_path, f"glTF file not found: {spec.path}")]
    size = path.stat().st_size
    if size > limits.max_mesh_bytes:
        return GltfScene(), [
            GltfProblem(
                at_path,
                f"{spec.path} is {size / 2**20:.3g} MiB, over the limit of"
                f" {limits.max_mesh_bytes / 2**20:.3g} MiB (--max-mesh-mb)",
            )
        ]
    try:
        # absurd numbers overflow quietly here: every result is checked finite and in range
        with np.errstate(over="ignore", invalid="ignore"):
            return _read(spec, path, limits, size)
    except _Bad as exc:
        return GltfScene(), [GltfProblem(at_path, f"cannot read {spec.path}: {exc}")]
    except OSError:
        return GltfScene(), [GltfProblem(at_path, f"cannot read {spec.path}: a read failed")]
    except (KeyError, TypeError, ValueError, IndexError, ArithmeticError, struct.error):
        # a check missing above: said without a library's words (the fuzz test looks for it)
        return GltfScene(), [GltfProblem(at_path, f"cannot read {spec.path}: {UNEXPECTED}")]


#: The message of a file the checks above let through that still fails (a bug).
UNEXPECTED = "malformed in a way shotkit does not check (please report it)"


@dataclass
class _Node:
    index: int
    name: str
    parent: _Node | None
    local: NodeTransform
    W0: np.ndarray  # world matrix (y up) at t = 0
    animated: bool = False  # it or an ancestor is animated
    owner: _Node | None = None  # nearest object ancestor (itself when an object)
    moves_in_owner: bool = False  # animated between its owner (excluded) and itself
    T_wo: np.ndarray | None = None  # shotkit frame of the object it is (z up)
    probe: np.ndarray | None = None  # probe times of its chain
    _chain: Chain | None = None

    @property
    def chain(self) -> Chain:
        """The local transforms from the root down to this node (made when first needed,
        by walking up the parents: a node holds its parent, not a copy of its chain)."""
        if self._chain is None:
            locals_: list[NodeTransform] = []
            n: _Node | None = self
            while n is not None:
                locals_.append(n.local)
                n = n.parent
            self._chain = Chain(tuple(reversed(locals_)))
        return self._chain


class _Links:
    """The node transforms of the animated nodes' chains, counted (``MAX_ANIMATED_LINKS``),
    and their evaluations at the load's checks (``MAX_ANIMATED_EVALS``), made in chunks of
    ``_CHUNK`` times (the memory of one evaluation is bounded)."""

    def __init__(self) -> None:
        self.count = 0
        self.evals = 0

    def matrices(self, chain: Chain, ts: np.ndarray) -> Iterator[tuple[int, np.ndarray]]:
        """``chain.matrices`` at ``ts``, chunk by chunk: (index of the first time, matrices)."""
        self.evals += len(chain.nodes) * ts.size
        if self.evals > MAX_ANIMATED_EVALS:
            raise _Bad(
                f"checking the animated nodes' paths needs more than {MAX_ANIMATED_EVALS}"
                " node transforms at their key times (deep chains of long animations):"
                " the limit"
            )
        for start in range(0, ts.size, _CHUNK):
            yield start, chain.matrices(ts[start : start + _CHUNK])

    def chain(self, me: _Node) -> Chain:
        if me._chain is None:
            self.count += len(me.chain.nodes)
            if self.count > MAX_ANIMATED_LINKS:
                raise _Bad(
                    f"the animated nodes' paths need more than {MAX_ANIMATED_LINKS} node"
                    " transforms (many animated nodes deep in the hierarchy): the limit"
                )
        return me.chain


def _hierarchy(doc: dict[str, Any], nodes: list[Any]) -> tuple[list[int], list[list[int]]]:
    """The roots walked and every node's children, checked: indices, one parent a
    node, no cycle. Linear in the nodes, no recursion."""
    n = len(nodes)
    parent = [-1] * n
    children: list[list[int]] = []
    for i, node in enumerate(nodes):
        at = f"/nodes/{i}"
        kids = _get_list(node, "children", at, "a list of node indices")
        mine: list[int] = []
        for k, c in enumerate(kids):
            c = _index(c, f"{at}/children/{k}", n, "node")
            if c == i:
                raise _Bad(f"{at}/children/{k}: node {i} is its own child (a cycle)")
            if parent[c] == i:
                raise _Bad(f"{at}/children/{k}: node {c} is listed twice")
            if parent[c] != -1:
                raise _Bad(
                    f"{at}/children/{k}: node {c} has two parents, nodes {parent[c]} and {i}"
                    " (a node has one parent)"
                )
            parent[c] = i
            mine.append(c)
        children.append(mine)
    # every node under a parentless one is reached; the others hang in cycles
    reached = [False] * n
    stack = [i for i in range(n) if parent[i] == -1]
    for i in stack:
        reached[i] = True
    while stack:
        for c in children[stack.pop()]:
            reached[c] = True
            stack.append(c)
    if not all(reached):
        i = reached.index(False)
        order: dict[int, int] = {}
        while i not in order:  # up the parents until one repeats: that is the cycle
            order[i] = len(order)
            i = parent[i]
        cycle = [j for j, k in sorted(order.items(), key=lambda x: x[1]) if k >= order[i]]
        cycle.reverse()  # parent to child, from the lowest index
        k = cycle.index(min(cycle))
        cycle = cycle[k:] + cycle[:k]
        shown = [f"{j} ({_clip(repr(_node_name(nodes[j])))})" for j in cycle[:6]]
        more = f" -> ... ({len(cycle)} nodes)" if len(cycle) > 6 else ""
        raise _Bad(
            f"/nodes: nodes {' -> '.join(shown)}{more} -> {cycle[0]} form a cycle (a node"
            " cannot be its own ancestor)"
        )
    scenes = _items(doc, "scenes")
    if not scenes:
        return [i for i in range(n) if parent[i] == -1], children
    s, scene = _item(doc, "scenes", doc.get("scene", 0), "/scene", "scene")
    roots: list[int] = []
    listed: set[int] = set()
    for k, r in enumerate(_get_list(scene, "nodes", f"/scenes/{s}", "a list of node indices")):
        r = _index(r, f"/scenes/{s}/nodes/{k}", n, "node")
        if r in listed:
            raise _Bad(f"/scenes/{s}/nodes/{k}: node {r} is listed twice")
        listed.add(r)
        roots.append(r)
    return roots, children


def _node_name(node: dict[str, Any]) -> str:
    raw = node.get("name", "")
    return raw if isinstance(raw, str) else ""


@dataclass
class _Walk:
    """One walk down a file's node hierarchy: what it reads and what it has found.

    Attributes
    ----------
    spec : GltfSpec
        The scene's ``gltf:`` entry (shapes, overrides, the marker radius).
    doc : dict
        The file's JSON document.
    buf : _Buffers
        Its buffers and decoded accessors.
    limits : Limits
        ``max_mesh_bytes`` bounds the nodes' meshes, every instance counted.
    names : dict of int to (str, str)
        Per node index: its name in the file and its object name.
    overrides : dict of int to GltfNodeSpec
        The merged override of each node that has one.
    keys : dict of int to str
        The ``gltf.nodes`` key that named each overridden node.
    out : GltfScene
        The objects, meshes and tracks found so far.
    problems : list of GltfProblem
        The problems found so far, in the order found.
    links : _Links
        The animated chains' node transforms and evaluations, counted.
    instanced : int
        Bytes the nodes' meshes take so far (``MESH_ITEM_BYTES`` an item).
    anchors : dict of str to dict of str to (3,) float
        Per object name: its anchors (object frame, m), by node name.
    seen_names : dict of str to int
        The node index of each object name given so far (the first one).
    """

    spec: GltfSpec
    doc: dict[str, Any]
    buf: _Buffers
    limits: Limits
    names: dict[int, tuple[str, str]]
    overrides: dict[int, GltfNodeSpec]
    keys: dict[int, str]
    out: GltfScene
    problems: list[GltfProblem]
    links: _Links = field(default_factory=_Links)
    instanced: int = 0
    anchors: dict[str, dict[str, tuple[float, float, float]]] = field(default_factory=dict)
    seen_names: dict[str, int] = field(default_factory=dict)

    def where(self, i: int) -> Loc:
        """Where a problem of node ``i`` is told: its override's key, else ``gltf.path``."""
        return ("gltf", "nodes", self.keys[i]) if i in self.keys else ("gltf", "path")


def _read(
    spec: GltfSpec, path: Path, limits: Limits, size: int
) -> tuple[GltfScene, list[GltfProblem]]:
    """Read the glTF file at ``path`` (``size`` bytes; ``read_gltf`` checked it): its
    nodes walked from the scene's roots into objects and anchors; the problems of its
    animations, overrides and nodes. A problem of the file itself raises ``_Bad``."""
    doc, blob = _read_document(path)
    buf = _Buffers(doc, blob, path.parent, limits.max_mesh_bytes, size)
    nodes = _nodes(doc)
    roots, children = _hierarchy(doc, nodes)
    channels, missing = _channels(doc, buf, spec.animations, len(nodes))
    problems = [
        GltfProblem(("gltf", "animations"), f"no animation named {m!r} in {spec.path}")
        for m in missing
    ]
    names = {i: (_node_name(n), object_name(n.get("name"), i)) for i, n in enumerate(nodes)}
    overrides, keys, ignored, more = _overrides(spec, names)
    problems += more
    out = GltfScene(files=[path, *_external_files(doc, path.parent)])
    walk = _Walk(spec, doc, buf, limits, names, overrides, keys, out, problems)
    visited: set[int] = set()
    stack: list[tuple[int, _Node | None]] = [(r, None) for r in reversed(roots)]
    while stack:
        i, parent = stack.pop()
        at = f"/nodes/{i}"
        if i in visited:
            raise _Bad(f"{at}: node {i} is both a root of the scene and a child of a node in it")
        visited.add(i)
        if i in ignored:
            continue
        me = _visit(walk, nodes[i], i, parent, channels.get(i, ()))
        for c in reversed(children[i]):
            stack.append((c, me))
    if len(out.objects) > 0 and walk.anchors:
        anchors = walk.anchors
        out.objects = [
            o.model_copy(update={"anchors": anchors[o.name]}) if o.name in anchors else o
            for o in out.objects
        ]
    return out, problems


def _nodes(doc: dict[str, Any]) -> list[dict[str, Any]]:
    """The document's nodes, checked: a list of objects, at most ``MAX_NODES``."""
    nodes = _get_list(doc, "nodes", "", "a list of nodes")
    if len(nodes) > MAX_NODES:
        raise _Bad(f"/nodes: {len(nodes)} nodes, over the limit of {MAX_NODES}")
    for i, node in enumerate(nodes):
        _as_dict(node, f"/nodes/{i}")
    return nodes


def _visit(
    walk: _Walk,
    node: dict[str, Any],
    i: int,
    parent: _Node | None,
    channels: tuple[Channel, ...],
) -> _Node:
    """Node ``i`` into the walk: an object, a marker or an anchor of its owner (module
    docstring).

    Parameters
    ----------
    walk : _Walk
        The walk (its problems get a name given twice).
    node : dict
        The node's JSON object.
    i : int
        Its index in ``/nodes``.
    parent : _Node or None
        The node it hangs under (None: a root of the scene).
    channels : tuple of Channel
        The animation channels of the node (empty: not animated).

    Returns
    -------
    _Node
        The node, its world transform at t = 0 (y up) and its owner set for its children.
    """
    at = f"/nodes/{i}"
    raw, name = walk.names[i]
    shown = _clip(repr(raw))
    local = _transform(node, at, channels)
    W0 = (parent.W0 if parent else np.eye(4)) @ local.at(np.zeros(1))[0]
    if not np.all(np.isfinite(W0)):
        raise _Bad(f"{at}: its world transform overflows (not finite): absurd numbers")
    me = _Node(i, name, parent, local, W0)
    me.animated = local.animated or bool(parent and parent.animated)
    if name in walk.seen_names:
        j = walk.seen_names[name]
        walk.problems.append(
            GltfProblem(
                walk.where(i),
                f"nodes {j} ({_clip(repr(walk.names[j][0]))}) and {i} ({shown}) both give the"
                f" object name {_clip(repr(name))}: rename one in the file (object names"
                " are unique)",
            )
        )
    walk.seen_names.setdefault(name, i)
    ov = walk.overrides.get(i, GltfNodeSpec())
    me.owner = parent.owner if parent else None
    me.moves_in_owner = local.animated or bool(
        parent and parent is not parent.owner and parent.moves_in_owner
    )
    try:
        is_object = _place(walk, me, node, ov)
    except np.linalg.LinAlgError:
        raise _Bad(f"{at} ({shown}): its transform is singular (a zero scale?)") from None
    except ValidationError as exc:
        raise _Bad(f"{at} ({shown}): {_first_error(exc)}") from None
    if is_object:
        me.owner = me
        me.moves_in_owner = False
    return me


def _place(walk: _Walk, me: _Node, node: dict[str, Any], ov: GltfNodeSpec) -> bool:
    """Make ``me`` an object (a mesh with triangles, or a marker) or an anchor of its
    owner, or both (a mesh fixed in its owner); True when it is an object."""
    at = f"/nodes/{me.index}"
    is_object = False
    if "mesh" in node:
        V, F, mat = _mesh(walk.doc, walk.buf, node["mesh"], f"{at}/mesh")
        _count_mesh(walk, V, F, at)
        if F.shape[0]:
            is_object = True
            _add_mesh_object(walk, me, ov, V, F, mat)
    links = walk.links
    if not is_object:
        if me.owner is not None and not me.moves_in_owner:
            _anchor(walk.anchors, me.owner, me)
        elif me.owner is not None and _fixed_in(me, me.owner, links):
            _anchor(walk.anchors, me.owner, me)
        else:
            is_object = True
            _add_marker(walk.out, me, ov, walk.spec, links)
    elif me.owner is not None and (not me.moves_in_owner or _fixed_in(me, me.owner, links)):
        _anchor(walk.anchors, me.owner, me)
    return is_object


def _count_mesh(walk: _Walk, V: np.ndarray, F: np.ndarray, at: str) -> None:
    """Count a node's mesh (vertices ``V`` (n, 3), triangles ``F`` (m, 3)) against
    ``max_mesh_bytes``: every instance of a mesh is a mesh of its own in the scene."""
    walk.instanced += MESH_ITEM_BYTES * (V.shape[0] + F.shape[0])
    if walk.instanced > walk.limits.max_mesh_bytes:
        raise _Bad(
            f"{at}/mesh: the nodes' meshes so far (each instance counted, at"
            f" {MESH_ITEM_BYTES} bytes a vertex and a triangle) take"
            f" {walk.instanced / 2**20:.3g} MiB, over the limit of"
            f" {walk.limits.max_mesh_bytes / 2**20:.3g} MiB (--max-mesh-mb)"
        )


def _first_error(exc: ValidationError) -> str:
    """A pydantic error as one short line: the field and what is wrong, no links."""
    e = exc.errors(include_url=False)[0]
    where = ".".join(str(k) for k in e.get("loc", ()))
    return _clip(f"the object it gives is out of range ({where}: {e.get('msg', '')})", 160)


def _check_length(x: float, what: str) -> None:
    if not abs(x) <= MAX_LENGTH:
        raise _Bad(f"{what} {x:.3g} m: beyond shotkit's bound of {MAX_LENGTH:.0e} m")


def referenced_files(path: Path) -> list[Path]:
    """The buffer and image files a .gltf/.glb file names (for a mesh file read by
    trimesh, which reads them too); none when it cannot be read."""
    try:
        doc, _ = _read_document(path)
    except (_Bad, OSError, ValueError, struct.error):
        return []
    return _external_files(doc, path.parent)


def _external_files(doc: dict[str, Any], folder: Path) -> list[Path]:
    """The files a glTF document names: its buffers' and images' uris (not ``data:``),
    as written and percent-decoded (an output folder never replaces one of them)."""
    out: list[Path] = []
    for kind in ("buffers", "images"):
        items = doc.get(kind)
        for item in items if isinstance(items, list) else []:
            uri = item.get("uri") if isinstance(item, dict) else None
            if not isinstance(uri, str) or not uri or uri.startswith("data:") or "://" in uri:
                continue
            for u in dict.fromkeys((uri, urllib.parse.unquote(uri))):
                with contextlib.suppress(OSError, ValueError, RuntimeError):  # a link loop
                    out.append((folder / u).resolve())
    return out


def _world_z(W: np.ndarray) -> np.ndarray:
    """A y-up world matrix (..., 4, 4) as shotkit's z-up one, same local frame."""
    return _YZ @ W


def _add_mesh_object(
    walk: _Walk, me: _Node, ov: GltfNodeSpec, V: np.ndarray, F: np.ndarray, mat: int | None
) -> None:
    """Add the object of mesh node ``me``: its frame (the node's rotation, the box's
    centre; a capsule's longest side on z), its shape, its motion and its mesh.

    Parameters
    ----------
    walk : _Walk
        The walk it is added to (``out``; its problems, counted links).
    me : _Node
        The node (its ``T_wo`` is set here).
    ov : GltfNodeSpec
        The node's override (an empty one without).
    V : (n, 3) float
        The mesh's vertices (glTF's node frame, y up).
    F : (m, 3) int
        Its triangles.
    mat : int or None
        The glTF material of its first primitive.
    """
    out, spec, doc, problems, links = walk.out, walk.spec, walk.doc, walk.problems, walk.links
    loc = walk.where(me.index)
    # the node's frame and its mesh with the same axis change: an unturned node has an
    # unturned object (``world_from_yup``), the world points are the same
    Wz = _YZ @ me.W0 @ _ZY
    V = V @ _YZ[:3, :3].T
    L, t = Wz[:3, :3], Wz[:3, 3]
    R, mirrored = _polar(L)
    shape = ov.shape or spec.shape
    P = _capsule_frame((V @ L.T) @ R) if shape == "capsule" else np.eye(3)
    R_obj = R @ P
    Vo = (V @ L.T) @ R_obj  # object axes, origin at the node's
    lo, hi = Vo.min(0), Vo.max(0)
    c = 0.5 * (lo + hi)
    Vo = Vo - c
    if mirrored:
        F = F[:, ::-1]
    origin = t + R_obj @ c
    at = f"/nodes/{me.index}"
    _check_length(float(np.abs(Vo).max()), f"{at}: its mesh reaches out")
    _check_length(float(np.abs(origin).max()), f"{at}: its mesh's centre is at")
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R_obj, origin
    me.T_wo = T
    extent = np.maximum(hi - lo, MIN_SIDE)
    if shape == "box":
        shape_spec: Any = BoxSpec(kind="box", size=tuple(float(e) for e in extent))
    elif shape == "capsule":
        r, h = _capsule_around(Vo)
        shape_spec = CapsuleShapeSpec(kind="capsule", radius=r, height=h)
    elif shape == "mesh":
        shape_spec = MeshSpec(kind="mesh", path=f"{spec.path}#{me.name}")
    else:
        shape_spec = shape
    _motion(out, me, ov, origin, problems, loc, links)
    out.meshes[me.name] = (Vo, F)
    out.objects.append(
        ObjectSpec(
            name=me.name,
            shape=shape_spec,
            pose=_pose(T),
            material=ov.material or _material(doc, mat),
            visible=True if ov.visible is None else ov.visible,
            obstacle=True if ov.obstacle is None else ov.obstacle,
            occluder=True if ov.occluder is None else ov.occluder,
        )
    )


def _add_marker(out: GltfScene, me: _Node, ov: GltfNodeSpec, spec: GltfSpec, links: _Links) -> None:
    Wz = _YZ @ me.W0 @ _ZY
    _check_length(float(np.abs(Wz[:3, 3]).max()), f"/nodes/{me.index}: it is at")
    T = np.eye(4)
    T[:3, :3], _ = _polar(Wz[:3, :3])
    T[:3, 3] = Wz[:3, 3]
    me.T_wo = T
    if me.animated and ov.animation != "static":
        track = PointTrack(links.chain(me), np.zeros(3), _YZ)
        out.tracks[me.name] = _checked_track(links, me, track)
    out.objects.append(
        ObjectSpec(
            name=me.name,
            shape=ov.shape
            if ov.shape is not None and not isinstance(ov.shape, str)
            else SphereShapeSpec(kind="sphere", radius=spec.marker_radius),
            pose=_pose(T),
            material=ov.material or MaterialSpec(),
            visible=False if ov.visible is None else ov.visible,
            obstacle=False if ov.obstacle is None else ov.obstacle,
            occluder=False if ov.occluder is None else ov.occluder,
        )
    )


def _motion(
    out: GltfScene,
    me: _Node,
    ov: GltfNodeSpec,
    origin: np.ndarray,
    problems: list[GltfProblem],
    loc: Loc,
    links: _Links,
) -> None:
    """The track of an animated object's origin, and with ``animation: full`` of its
    rotation (checked: its scale and shear stay those of t = 0)."""
    if not me.animated or ov.animation == "static":
        return
    chain = links.chain(me)
    axes = None
    if ov.animation != "path":
        ts = chain.probe_times()
        L0 = _world_z(me.W0)[:3, :3]
        S0 = L0.T @ L0  # the stretch: unchanged by a rotation
        change, k, turned = 0.0, 0, False  # the largest change and the first time it is reached
        for start, M in links.matrices(chain, ts):
            L = _world_z(M)[:, :3, :3]
            d = np.abs(np.swapaxes(L, 1, 2) @ L - S0).reshape(M.shape[0], -1).max(1)
            turned = turned or bool(
                np.abs(L - L0).max() > CONSTANT_TOL * max(1.0, np.abs(L0).max())
            )
            if float(d.max()) > change:
                change, k = float(d.max()), start + int(np.argmax(d))
        if change > CONSTANT_TOL * max(1.0, float(np.abs(S0).max())):
            name = _clip(me.name)
            problems.append(
                GltfProblem(
                    loc,
                    f"node {name!r}: its animation scales it (at t = {ts[k]:.6g} s) but"
                    " scene objects keep their size: set"
                    f" gltf.nodes.{name}.animation: path (its centre follows the"
                    " animation, its orientation stays that of t = 0) or static",
                )
            )
            return
        if turned:
            assert me.T_wo is not None
            # R_wo(t) = polar(base M(t))[:3, :3] @ axes: the object's axes in the node's
            axes = _polar(L0)[0].T @ me.T_wo[:3, :3]
    # the object's origin in the node's glTF frame, carried by the chain
    point = np.linalg.solve(me.W0, np.append(_ZY[:3, :3] @ origin, 1.0))[:3]
    out.tracks[me.name] = _checked_track(links, me, PointTrack(chain, point, _YZ, axes))


def _checked_track(links: _Links, me: _Node, track: PointTrack) -> PointTrack:
    """``track``, its point's path checked in range at its key times and between them
    (translations interpolate linearly, rotations keep lengths: enough to bound it)."""
    for _, M in links.matrices(track.chain, track.chain.probe_times()):
        W = track.base @ M
        p = W[:, :3, :3] @ track.point + W[:, :3, 3]
        _check_length(float(np.abs(p).max()), f"/nodes/{me.index}: its animation takes it to")
    return track


def _fixed_in(me: _Node, owner: _Node, links: _Links) -> bool:
    """True when ``me``'s origin keeps its place in ``owner``'s frame over time (checked
    at the key times of both chains and between them)."""
    mine, theirs = links.chain(me), links.chain(owner)
    ts = np.unique(np.concatenate([mine.probe_times(), theirs.probe_times()]))
    first: np.ndarray | None = None
    moved = size = 0.0
    for (_, A), (_, B) in zip(links.matrices(mine, ts), links.matrices(theirs, ts), strict=True):
        rel = np.linalg.solve(_world_z(B), _world_z(A)[:, :, 3:4])[:, :3, 0]
        first = rel[0] if first is None else first
        moved = max(moved, float(np.abs(rel - first).max()))
        size = max(size, float(np.abs(rel).max()))
    return bool(moved <= 1e-9 * max(1.0, size))


def _anchor(
    anchors: dict[str, dict[str, tuple[float, float, float]]], owner: _Node, me: _Node
) -> None:
    assert owner.T_wo is not None
    p = _world_z(me.W0)[:3, 3]
    local = owner.T_wo[:3, :3].T @ (p - owner.T_wo[:3, 3])
    _check_length(float(np.abs(local).max()), f"/nodes/{me.index}: it is at")
    anchors.setdefault(owner.name, {})[me.name] = (
        float(local[0]),
        float(local[1]),
        float(local[2]),
    )


def _pose(T: np.ndarray) -> Any:

    q = quat_from_matrix(T[:3, :3])
    return PoseSpec(
        position=(float(T[0, 3]), float(T[1, 3]), float(T[2, 3])),
        quaternion=(float(q[0]), float(q[1]), float(q[2]), float(q[3])),
    )
