"""Pieces shared by the reactive constraints: object selection, target points, smoothstep.

Default selection
-----------------
Obstacles and occluders default to "every object of the scene except the targets and the
ground" (:func:`~shotkit.scene.ground.is_ground`: static floor planes and static objects
lying flat on z = 0, which neither block nor hide anything in the sense of these costs).

Objects attached to a parent are placed through ``World.pose`` (composed with the
parent's pose); motions translate, so an object without a turn (``scene.orientation``)
keeps its initial world rotation.

Objects with ``obstacle: false`` (``occluder: false``) are left out of the default
obstacles (occluders): decoration the camera may pass through (see through).

Objects with ``visible: false`` (geometry for tasks only) are left out too: they are never
rendered, so they hide nothing, and they stand for abstract helpers rather than bodies.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Literal

import numpy as np

from shotkit.geometry.types import Array, Vec3
from shotkit.geometry.types import Index as Index  # re-exported for the constraints
from shotkit.scene.ground import GROUND_HEIGHT as GROUND_HEIGHT  # re-exported
from shotkit.scene.ground import is_ground as is_ground  # re-exported
from shotkit.scene.motion import LinePath
from shotkit.scene.world import World
from shotkit.shotfile.common import AnchorRef

#: A group's target spheres, one per member: ``(object, point (3,) in the object's
#: frame (m), radius (m))``.
TargetSphere = tuple[str, Array, float]


def target_spheres(targets: Iterable[tuple[str, Array, float]]) -> tuple[TargetSphere, ...]:
    """``targets`` as :data:`TargetSphere` s, points as float arrays (copies)."""
    return tuple((o, np.asarray(p, dtype=np.float64), float(r)) for o, p, r in targets)


class GroupRows:
    """Rows over a framed group: its target spheres and its members (the base of
    ``member_sight.MemberSight`` and ``over_heads.OverHeads``, built from the same
    targets).

    Parameters
    ----------
    targets : sequence of TargetSphere
        The group's target spheres (:data:`TargetSphere`).
    name : str
        The rows' name (metrics, reports).

    Attributes
    ----------
    name : str
    targets : tuple of TargetSphere
        ``targets`` as :func:`target_spheres` gives them.
    members : tuple of str
        The targets' objects, each once, in the targets' order.
    """

    def __init__(self, targets: Sequence[TargetSphere], name: str) -> None:
        self.name = name
        self.targets = target_spheres(targets)
        self.members = tuple(dict.fromkeys(o for o, _, _ in self.targets))


def split_ref(ref: str | AnchorRef) -> tuple[str, str | None]:
    """``'object'`` -> ``('object', None)``; ``'object.anchor'`` -> ``('object', 'anchor')``."""
    r = ref if isinstance(ref, AnchorRef) else AnchorRef.parse(ref)
    return r.object, r.anchor


def ref_point(world: World, ref: str, t: float) -> Vec3:
    """World position (3,) of a reference: an object's origin or one of its anchors."""
    obj, anchor = split_ref(ref)
    if anchor is None:
        return world.pose(obj, t)[:3, 3].copy()
    return world.anchor(obj, anchor, t)


def point_of(world: World, obj: str, anchor: str | None, t: float) -> Vec3:
    """:func:`ref_point` of a reference already split (:func:`split_ref`), without the
    copy: the array may be the world's own (read only)."""
    if anchor is None:
        return world.pose(obj, t)[:3, 3]
    return world.anchor(obj, anchor, t)


def ref_velocity(world: World, ref: str, t: float) -> Vec3:
    """World velocity (3,) of a reference point: the object's ``dp/dt`` when nothing in
    its chain turns, else ``v + w x p`` of its twist at the point."""
    obj, anchor = split_ref(ref)
    if world.turns(obj):
        return world.point_velocity(obj, point_of(world, obj, anchor, t), t)
    return world.twist(obj, t)[:3].copy()


def check_refs(world: World, refs: Iterable[str], what: str) -> None:
    """Raise ``ValueError`` naming the first reference that is not in ``world``."""
    for ref in refs:
        obj, anchor = split_ref(ref)
        if obj not in world.objects:
            known = ", ".join(sorted(world.objects))
            raise ValueError(f"{what}: unknown object {obj!r} (known: {known})")
        if anchor is not None and anchor not in world.objects[obj].anchors:
            known = ", ".join(sorted(world.objects[obj].anchors)) or "none"
            raise ValueError(f"{what}: object {obj!r} has no anchor {anchor!r} (anchors: {known})")


def select_objects(
    world: World,
    names: Sequence[str] | None,
    exclude: Iterable[str] = (),
    what: str = "objects",
    *,
    role: Literal["obstacle", "occluder"] | None = None,
) -> tuple[str, ...]:
    """The object names a constraint acts on.

    Parameters
    ----------
    world : World
    names : sequence of str or None
        Explicit object names (kept as given, checked against the world); None for the
        default: every visible object that is not ground and not in ``exclude``.
    exclude : iterable of str
        Object names (or ``object.anchor`` references) to leave out of the default.
    what : str
        Label for error messages.
    role : "obstacle", "occluder" or None
        The default leaves out the objects whose flag of that name is false (a scene
        object's ``obstacle: false`` or ``occluder: false``).

    Raises
    ------
    ValueError
        An explicit name is not an object of the world.
    """
    if names is not None:
        check_refs(world, names, what)
        return tuple(dict.fromkeys(names))
    skip = {split_ref(e)[0] for e in exclude}
    return tuple(
        n
        for n, o in world.objects.items()
        if n not in skip
        and o.visible
        and (role is None or getattr(o, role))
        and not is_ground(world, n)
    )


def smoothstep(x: Array | float) -> Array:
    """``3x^2 - 2x^3`` on [0, 1], clamped outside: C^1, 0 -> 0, 1 -> 1."""
    x = np.minimum(np.maximum(np.asarray(x, dtype=np.float64), 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def smoothstep_slope(x: Array | float) -> Array:
    """Derivative of :func:`smoothstep`: ``6x(1-x)`` on [0, 1], 0 outside."""
    x = np.asarray(x, dtype=np.float64)
    inside = (x > 0.0) & (x < 1.0)
    return np.where(inside, 6.0 * x * (1.0 - x), 0.0)


class MotionBatch:
    """Positions and velocities of several objects' origins at once (world, m and m/s).

    Free objects on straight-line motions (:class:`~shotkit.scene.motion.LinePath`, the
    common case) are evaluated together in a handful of array operations; the others
    (other motions, objects attached to a parent) one by one through ``World``.

    Parameters
    ----------
    world : World
    names : sequence of str
        The objects, in the order of the returned rows.
    """

    def __init__(self, world: World, names: Sequence[str]) -> None:

        self.world = world
        self.names = tuple(names)
        objs = [world.obj(n) for n in self.names]
        n = len(objs)
        self._line = np.array(
            [isinstance(o.motion, LinePath) and o.attached_to is None for o in objs], dtype=bool
        ).reshape(n)
        lines = [o.motion for o, ok in zip(objs, self._line, strict=True) if ok]
        self._start = np.array([m.start for m in lines], dtype=np.float64).reshape(-1, 3)  # type: ignore[union-attr]
        self._vel = np.array(
            [m.speed * np.asarray(m.direction) for m in lines],  # type: ignore[union-attr]
            dtype=np.float64,
        ).reshape(-1, 3)
        self._t0 = np.array([m.t_start for m in lines], dtype=np.float64)  # type: ignore[union-attr]
        self._dur = np.array(
            [np.inf if m.duration is None else m.duration for m in lines],  # type: ignore[union-attr]
            dtype=np.float64,
        )
        self._others = [k for k in range(n) if not self._line[k]]
        self._all_line = not self._others and n > 0
        self._any_line = bool(self._start.shape[0])
        self._end = self._t0 + self._dur
        # the usual case, all lines starting at t = 0 and never stopping: at t > 0 the
        # clamped elapsed time is t itself, and every velocity is the line's own
        self._from_zero = self._all_line and bool(
            np.all(self._t0 == 0.0) and np.all(np.isinf(self._dur))
        )
        self._on_from = float(self._t0.max()) if self._all_line else math.inf
        self._on_until = float(self._end.min()) if self._all_line else -math.inf
        self._steady_vel = self._vel.copy() if self._all_line else self._vel[:0]
        self._steady_vel.flags.writeable = False

    def __len__(self) -> int:
        return len(self.names)

    def positions(self, t: float) -> Array:
        """Object origins (n, 3) at time ``t``."""
        if self._from_zero and t > 0.0:  # tau = min(max(t - 0, 0), inf) = t
            return self._start + t * self._vel
        if self._all_line:  # the common case: no masked assignment
            tau = np.minimum(np.maximum(t - self._t0, 0.0), self._dur)
            return self._start + tau[:, None] * self._vel
        out = np.empty((len(self.names), 3))
        if self._any_line:
            tau = np.minimum(np.maximum(t - self._t0, 0.0), self._dur)
            out[self._line] = self._start + tau[:, None] * self._vel
        for k in self._others:
            out[k] = self.world.pose(self.names[k], t)[:3, 3]
        return out

    def steady(self, t: float) -> bool:
        """True when every object is on its line at ``t``: :meth:`velocities` is then the
        same (read-only) array at every such time."""
        return self._on_from <= t <= self._on_until

    def velocities(self, t: float) -> Array:
        """Velocities (n, 3) of the object origins at time ``t`` (read only when
        :meth:`steady`)."""
        if self._on_from <= t <= self._on_until:  # every line on: where(True, vel, 0) = vel
            return self._steady_vel
        if self._all_line:
            on = (t >= self._t0) & (t <= self._end)
            return np.where(on[:, None], self._vel, 0.0)
        out = np.empty((len(self.names), 3))
        if self._any_line:
            on = (t >= self._t0) & (t <= self._end)
            out[self._line] = np.where(on[:, None], self._vel, 0.0)
        for k in self._others:
            xi = self.world.twist(self.names[k], t)
            p = self.world.pose(self.names[k], t)[:3, 3]
            out[k] = xi[:3] + np.cross(xi[3:], p)
        return out
