"""The scene as the simulation sees it: objects with shapes, poses, motions, anchors.

Shapes (:mod:`shotkit.scene.shapes`, re-exported here) are described in their object's
frame, centred on its origin (a cylinder's axis and a plane's normal along the object's
z). ``World`` answers "where is this object, or
this anchor, at time t" and "how fast does it move" (its spatial twist in the world).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from shotkit.geometry.primitives import PointSet, Primitive
from shotkit.geometry.se3 import adjoint, transform_points
from shotkit.geometry.types import Array, Pose, Twist, Vec3
from shotkit.scene.motion import Motion
from shotkit.scene.orientation import Orientation, heading_of
from shotkit.scene.shapes import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    Shape,
    SphereShape,
)

__all__ = [
    "BoxShape",
    "CylinderShape",
    "Light",
    "Material",
    "MeshShape",
    "PlaneShape",
    "SceneObject",
    "Shape",
    "Source",
    "SphereShape",
    "World",
    "facing_at",
    "facing_rate",
]


@dataclass(frozen=True)
class Material:
    """Base colour RGBA in [0, 1], metallic and roughness factors (glTF PBR)."""

    color: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    metallic: float = 0.0
    roughness: float = 0.6


@dataclass(frozen=True)
class SceneObject:
    """A named object: shape, initial pose ``T_wo`` (4, 4), optional motion, anchors.

    ``anchors`` maps a name to a point (3,) in the object's frame. An object
    ``attached_to`` another one moves with it: its ``T_wo``, motion and turn are then
    relative to the parent's frame (``World.pose`` composes them). ``turn`` turns it:
    its rotation is ``turn.rotation(t) @ T_wo[:3, :3]`` (``scene.orientation``).
    ``obstacle`` and ``occluder`` false leave it out of the constraints' default
    selections.
    """

    name: str
    shape: Shape
    T_wo: Pose
    material: Material = field(default_factory=Material)
    motion: Motion | None = None
    anchors: dict[str, Array] = field(default_factory=dict)
    visible: bool = True
    attached_to: str | None = None
    obstacle: bool = True
    occluder: bool = True
    turn: Orientation | None = None

    def pose(self, t: float) -> Pose:
        """``T_wo(t)``: the motion replaces the position, the turn turns the orientation
        (without a turn the orientation stays)."""
        if self.turn is not None:
            T = self.T_wo.copy()
            T[:3, :3] = self.turn.rotation(t) @ self.T_wo[:3, :3]
            if self.motion is not None:
                T[:3, 3] = self.motion.position(t)
            return T
        if self.motion is None:
            return self.T_wo
        T = self.T_wo.copy()
        T[:3, 3] = self.motion.position(t)
        return T

    def poses_at(self, ts: Array) -> Array:
        """``pose`` (n, 4, 4) at times ``ts`` (n,), computed at once."""
        ts = np.asarray(ts, dtype=np.float64).reshape(-1)
        T = np.broadcast_to(self.T_wo, (ts.size, 4, 4)).copy()
        if self.motion is not None:
            T[:, :3, 3] = self.motion.positions_at(ts)
        if self.turn is not None:
            T[:, :3, :3] = self.turn.rotations_at(ts) @ self.T_wo[:3, :3]
        return T

    def twist(self, t: float) -> Twist:
        """Spatial twist (6,) of the object in the world (its parent's frame when
        attached): ``(v, w)`` with ``w`` the turn's angular velocity and ``v = dp/dt - w x
        p`` (``p`` its origin), so a point ``x`` moves at ``v + w x x``; ``(dp/dt, 0)``
        without a turn."""
        xi = np.zeros(6)
        if self.motion is not None:
            xi[:3] = self.motion.velocity(t)
        if self.turn is not None:
            w = self.turn.angular_velocity(t)
            p = self.T_wo[:3, 3] if self.motion is None else self.motion.position(t)
            xi[:3] -= np.cross(w, p)
            xi[3:] = w
        return xi


#: Horizontal length (m, of a unit axis) under which an object's +x axis defines no facing.
_MIN_FACING = 1e-6


def facing_at(obj: SceneObject, t: float) -> Vec3:
    """Where the object faces at time ``t``: a unit horizontal vector (3,), world frame.

    An object's facing is its local +x axis, ``R_wo(t) @ (1, 0, 0)``, projected on the
    horizontal plane (world z up) and normalized. This is the one place a facing is
    looked up (the ``vantage`` cost, its checks and its metrics all call it): an object
    that turns changes its ``pose(t)``'s rotation and every user follows.

    Parameters
    ----------
    obj : SceneObject
        A top-level object (its ``T_wo`` is world-from-object).
    t : float
        Time (s).

    Returns
    -------
    Vec3 (3,)
        ``(cos psi, sin psi, 0)``, ``psi`` the heading from world +x toward +y.

    Raises
    ------
    ValueError
        The object's +x axis is vertical: it faces no horizontal direction.
    """
    x = obj.pose(t)[:3, 0]
    r = float(np.hypot(x[0], x[1]))
    if r < _MIN_FACING:
        raise ValueError(f"{obj.name}: its +x axis is vertical, it faces no horizontal direction")
    return np.array([x[0] / r, x[1] / r, 0.0])


def facing_rate(obj: SceneObject, t: float) -> float:
    """How fast the object's facing turns at time ``t``: ``d psi / dt`` (rad/s), positive
    counter-clockwise seen from above.

    The projection of the object's world angular velocity (the rotation part of
    :meth:`SceneObject.twist`, 0 for an object that only translates) that turns its
    facing: with ``x = R_wo e_x`` and ``dx/dt = w x x``, ``d psi/dt = (x_h' x dx_h/dt)_z /
    |x_h|^2``, ``x_h`` the horizontal part of ``x``. :func:`facing_at`'s companion: the
    vantage cost's feed-forward of a turning subject reads it.
    """
    x = obj.pose(t)[:3, 0]
    w = obj.twist(t)[3:]
    dx = np.cross(w, x)
    r2 = float(x[0] * x[0] + x[1] * x[1])
    if r2 < _MIN_FACING * _MIN_FACING:
        return 0.0
    return float(x[0] * dx[1] - x[1] * dx[0]) / r2


@dataclass(frozen=True)
class Light:
    """A light: ``kind`` in {point, directional, spot}; pose ``T_wl`` (4, 4).

    Directional and spot lights shine along the light frame's -z (OpenGL lights).
    Intensity in candela (point, spot) or lux (directional), as pyrender.
    """

    kind: str
    T_wl: Pose
    color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    inner_cone: float = 0.0
    outer_cone: float = np.pi / 4.0

    @property
    def position(self) -> Vec3:
        return self.T_wl[:3, 3]


@dataclass(frozen=True)
class World:
    """Objects by name, lights and ambient light."""

    objects: dict[str, SceneObject]
    lights: tuple[Light, ...] = ()
    ambient: tuple[float, float, float] = (0.1, 0.1, 0.1)

    def obj(self, name: str) -> SceneObject:
        return self.objects[name]

    def parts_of(self, name: str) -> tuple[str, ...]:
        """``name`` and every object attached to it, at any depth (a character's head
        on its body), in scene order after ``name``."""
        out = [name]
        for other, obj in self.objects.items():
            parent = obj.attached_to
            while parent is not None and parent != name:
                parent = self.objects[parent].attached_to
            if parent == name and other != name:
                out.append(other)
        return tuple(out)

    def pose(self, name: str, t: float) -> Pose:
        """``T_wo(t)`` (4, 4) of object ``name``, through its parents if attached."""
        obj = self.objects[name]
        T = obj.pose(t)
        return T if obj.attached_to is None else self.pose(obj.attached_to, t) @ T

    def twist(self, name: str, t: float) -> Twist:
        """Spatial twist (6,) of object ``name`` in the world.

        For ``T = P(t) M(t)`` (parent, then own motion): ``xi = xi_P + Ad(P) xi_M``.
        """
        obj = self.objects[name]
        xi = obj.twist(t)
        if obj.attached_to is None:
            return xi
        return self.twist(obj.attached_to, t) + adjoint(self.pose(obj.attached_to, t)) @ xi

    def rotation(self, name: str, t: float) -> Array:
        """``R_wo(t)`` (3, 3) of object ``name`` (through its parents)."""
        return self.pose(name, t)[:3, :3]

    def facing(self, name: str, t: float) -> Vec3:
        """The object's facing (3,), its local +x in the world: ``R_wo(t) @ (1, 0, 0)``."""
        return self.pose(name, t)[:3, 0].copy()

    def heading(self, name: str, t: float) -> float:
        """Heading (rad) of the facing in the world xy plane: ``atan2(f_y, f_x)``."""
        return heading_of(self.pose(name, t)[:3, :3])

    def angular_velocity(self, name: str, t: float) -> Vec3:
        """World angular velocity (3,) rad/s of object ``name``: ``twist(name, t)[3:]``."""
        return self.twist(name, t)[3:].copy()

    def point_velocity(self, name: str, point: Vec3, t: float) -> Vec3:
        """World velocity (3,) m/s of the world point ``point`` (3,) carried by object
        ``name`` at ``t``: ``v + w x point`` of its spatial twist."""
        xi = self.twist(name, t)
        return xi[:3] + np.cross(xi[3:], point)

    def velocity(self, name: str, t: float) -> Vec3:
        """World velocity (3,) m/s of object ``name``'s origin."""
        xi = self.twist(name, t)
        if not xi[3:].any():
            return xi[:3].copy()
        return xi[:3] + np.cross(xi[3:], self.pose(name, t)[:3, 3])

    def anchor_velocity(self, name: str, anchor: str, t: float) -> Vec3:
        """World velocity (3,) m/s of ``anchor`` of object ``name``."""
        return self.point_velocity(name, self.anchor(name, anchor, t), t)

    def turns(self, name: str) -> bool:
        """Whether object ``name`` or one of its parents has a turn."""
        obj = self.objects[name]
        return obj.turn is not None or (obj.attached_to is not None and self.turns(obj.attached_to))

    def poses(self, name: str, ts: Array) -> Array:
        """``pose(name, t)`` (n, 4, 4) at times ``ts`` (n,), computed at once."""
        obj = self.objects[name]
        own = obj.poses_at(ts)
        if obj.attached_to is None:
            return own
        return np.asarray(self.poses(obj.attached_to, ts) @ own)

    def anchor(self, name: str, anchor: str, t: float) -> Vec3:
        """World position (3,) of ``anchor`` of object ``name`` at time ``t``."""
        return transform_points(self.pose(name, t), self.objects[name].anchors[anchor])

    def path(self, name: str, ts: Array) -> Array:
        """World positions (n, 3) of object ``name``'s origin at times ``ts`` (n,).

        Equal to ``pose(name, t)[:3, 3]`` at each time, computed at once: without a
        turn in the chain every frame's rotation is constant in time (with one, through
        :meth:`poses`).
        """
        obj = self.objects[name]
        ts = np.asarray(ts, dtype=np.float64)
        if obj.attached_to is not None and self.turns(obj.attached_to):
            return np.asarray(self.poses(name, ts)[:, :3, 3])
        own = (
            np.broadcast_to(obj.T_wo[:3, 3], (ts.shape[0], 3)).copy()
            if obj.motion is None
            else obj.motion.positions_at(ts)
        )
        if obj.attached_to is None:
            return own
        R_parent = self.pose(obj.attached_to, 0.0)[:3, :3]
        return self.path(obj.attached_to, ts) + own @ R_parent.T

    def is_moving(self, name: str) -> bool:
        obj = self.objects[name]
        return (
            obj.motion is not None
            or obj.turn is not None
            or (obj.attached_to is not None and self.is_moving(obj.attached_to))
        )


@dataclass(frozen=True)
class Source:
    """Where a feature's primitive comes from.

    ``parts`` is one ``(object, primitive_in_object_frame)`` pair for a primitive on a
    single object; a point set may gather points of several objects, one pair per point
    (each a PointSet of one point).
    """

    parts: tuple[tuple[str, Primitive], ...]

    @cached_property
    def objects(self) -> tuple[str, ...]:
        """The objects of the parts, each once, in order (computed once: the loop asks at
        every step)."""
        return tuple(dict.fromkeys(o for o, _ in self.parts))

    def at(self, world: World, t: float) -> Primitive:
        """The primitive in the world frame at time ``t``."""
        if len(self.parts) == 1:
            name, prim = self.parts[0]
            return prim.transformed(world.pose(name, t))
        pts = [prim.transformed(world.pose(name, t)).P for name, prim in self.parts]  # type: ignore[union-attr]
        return PointSet(np.vstack(pts))
