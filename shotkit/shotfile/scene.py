"""Scene files: objects (shape, pose, material, motion, anchors), a glTF file, lights, ambient."""

from __future__ import annotations

import math
from itertools import pairwise
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, PrivateAttr, model_validator

from shotkit.shotfile.common import (
    MIN_LENGTH,
    MIN_TIME_STEP,
    RGB,
    Angle,
    Bounded,
    Color,
    Direction,
    Float,
    Interp,
    Length,
    Name,
    NonNegative,
    PoseSpec,
    Positive,
    Ref,
    Strict,
    Unit,
    Vec3,
)

# ----------------------------------------------------------------------------- shapes


class BoxSpec(Strict):
    kind: Literal["box"]
    size: tuple[Length, Length, Length] = Field(description="full side lengths x, y, z (m)")


class SphereShapeSpec(Strict):
    kind: Literal["sphere"]
    radius: Length = Field(description="m, centred on the object's origin")


class CylinderShapeSpec(Strict):
    kind: Literal["cylinder"]
    radius: Length = Field(description="m, about the object's z axis")
    height: Length = Field(description="along the object's z axis, centred on its origin")


class CapsuleShapeSpec(Strict):
    kind: Literal["capsule"]
    radius: Length = Field(description="m, about the object's z axis")
    height: Length = Field(
        description="tip to tip along the object's z axis (m), centred on its origin; at"
        " least 2 radius"
    )

    @model_validator(mode="after")
    def _tall_enough(self) -> CapsuleShapeSpec:
        if self.height < 2.0 * self.radius:
            raise ValueError(
                f"a capsule's height ({self.height:g} m) is at least twice its radius"
                f" ({self.radius:g} m)"
            )
        return self


class PlaneSpec(Strict):
    kind: Literal["plane"]
    size: tuple[Length, Length] = Field(description="x, y extent (m); normal +z")


class MeshSpec(Strict):
    kind: Literal["mesh"]
    path: str = Field(description="OBJ, STL, glTF or GLB, relative to the scene file")
    scale: Positive = Field(1.0, description="uniform factor on the file's vertices")


ShapeSpec = Annotated[
    BoxSpec | SphereShapeSpec | CylinderShapeSpec | CapsuleShapeSpec | PlaneSpec | MeshSpec,
    Field(discriminator="kind"),
]
ProxySpec = Annotated[
    BoxSpec | SphereShapeSpec | CylinderShapeSpec | CapsuleShapeSpec | PlaneSpec,
    Field(discriminator="kind"),
]
"""A shape that stands for a glTF node's mesh in the constraints (no mesh file)."""

# ----------------------------------------------------------------------------- motions


class WaypointSpec(Strict):
    t: NonNegative = Field(description="time (s)")
    position: Vec3 = Field(description="position of the object's origin (m, world frame)")


class WaypointsMotion(Strict):
    """Timed waypoints; the object rests at the first before and at the last after."""

    kind: Literal["waypoints"]
    points: list[WaypointSpec] = Field(
        min_length=2, description="two or more {t, position}, times strictly increasing"
    )
    interp: Interp = Field(
        "linear",
        description="linear: constant speed between waypoints; smooth: a natural cubic"
        " spline through them; a position repeated is a hold (smooth: left and reached at"
        " rest)",
    )

    @model_validator(mode="after")
    def _increasing(self) -> WaypointsMotion:
        ts = [p.t for p in self.points]
        if any(b <= a for a, b in pairwise(ts)):
            raise ValueError("waypoint times must be strictly increasing")
        if any(b - a < MIN_TIME_STEP for a, b in pairwise(ts)):
            raise ValueError(f"waypoint times must be at least {MIN_TIME_STEP:g} s apart")
        return self


class LineMotion(Strict):
    """From the object's position along ``direction`` at ``speed``."""

    kind: Literal["line"]
    direction: Direction = Field(description="world direction of travel (its length is ignored)")
    speed: NonNegative = Field(description="m/s")
    start: NonNegative = Field(0.0, description="time the motion starts (s)")
    duration: Positive | None = Field(None, description="how long it moves (s); none: for ever")


class CircleMotion(Strict):
    """Horizontal circle around ``centre`` through the object's position."""

    kind: Literal["circle"]
    centre: Vec3 = Field(
        description="world point (m) on the circle's vertical axis (its z is ignored: the"
        " circle lies at the object's height, radius its horizontal distance to it)"
    )
    speed: NonNegative = Field(description="m/s along the circle")
    clockwise: bool = Field(
        False, description="turn clockwise seen from above (default counter-clockwise)"
    )
    start: NonNegative = Field(0.0, description="time the motion starts (s)")


MotionSpec = Annotated[WaypointsMotion | LineMotion | CircleMotion, Field(discriminator="kind")]

# ----------------------------------------------------------------------------- turns


class TurnKeySpec(Strict):
    """One key of a keyed turn: a time and a rotation (yaw, pitch, roll or a quaternion)."""

    t: NonNegative = Field(description="time (s)")
    yaw: Angle = Field(0.0, description="degrees about world z, counter-clockwise seen from above")
    pitch: Angle = Field(0.0, description="degrees about the yawed y axis (positive: nose down)")
    roll: Angle = Field(0.0, description="degrees about the pitched x axis (the facing)")
    quaternion: tuple[Bounded, Bounded, Bounded, Bounded] | None = Field(
        None, description="x, y, z, w instead of yaw, pitch and roll"
    )

    @model_validator(mode="after")
    def _one_rotation(self) -> TurnKeySpec:
        if self.quaternion is not None:
            if any(n in self.model_fields_set for n in ("yaw", "pitch", "roll")):
                raise ValueError("give yaw/pitch/roll or a quaternion, not both")
            if max(abs(q) for q in self.quaternion) < 1e-9:
                raise ValueError("quaternion has (almost) zero norm")
        return self


class KeyedTurnSpec(Strict):
    """Keyed rotations of the object, turned from its pose's orientation:
    ``R_wo(t) = R_key(t) R_pose`` with ``R_key = Rz(yaw) Ry(pitch) Rx(roll)``. Before the
    first key and after the last the rotation holds."""

    kind: Literal["keys"]
    keys: list[TurnKeySpec] = Field(
        min_length=2,
        description="two or more {t, yaw, pitch, roll} or {t, quaternion}, times"
        " strictly increasing",
    )
    interp: Literal["slerp", "smooth"] = Field(
        "slerp",
        description="slerp: constant angular velocity between keys, along the shorter arc;"
        " smooth: a natural cubic spline on yaw, pitch and roll as written (0 then 270"
        " turns 270 degrees left; a quaternion key is taken at the nearer turn; a key"
        " repeated is a hold, left and reached at rest), continuous angular velocity and"
        " acceleration",
    )

    @model_validator(mode="after")
    def _increasing(self) -> KeyedTurnSpec:
        ts = [k.t for k in self.keys]
        if any(b <= a for a, b in pairwise(ts)):
            raise ValueError("turn key times must be strictly increasing")
        if any(b - a < MIN_TIME_STEP for a, b in pairwise(ts)):
            raise ValueError(f"turn key times must be at least {MIN_TIME_STEP:g} s apart")
        return self


class FaceTravelSpec(Strict):
    """Face the direction of the object's own motion, horizontally (heading about world
    z): the heading turns towards the travel direction at most ``max_rate`` (a
    waypoint's corner becomes a turn over angle / max_rate seconds); while the object is
    slower than ``min_speed`` (standing) it keeps its last heading. At t = 0 the heading
    is the pose's."""

    kind: Literal["face_travel"]
    max_rate: Positive = Field(180.0, description="largest turn rate (degrees/s)")
    min_speed: Positive = Field(
        0.05, description="m/s below which the object stands and keeps its heading"
    )


class LookAtTurnSpec(Strict):
    """Turn to face another object (or one of its anchors) or a point, horizontally
    (heading about world z), from ``start`` on, at most ``max_rate``; before ``start``
    the pose's heading; within 1 um of the target the heading stays."""

    kind: Literal["look_at"]
    target: Ref | None = Field(None, description="'object' (its origin) or 'object.anchor'")
    point: Vec3 | None = Field(None, description="a fixed world point (m) instead of a target")
    start: NonNegative = Field(0.0, description="time (s) the object starts turning to it")
    max_rate: Positive = Field(180.0, description="largest turn rate (degrees/s)")

    @model_validator(mode="after")
    def _one_target(self) -> LookAtTurnSpec:
        if (self.target is None) == (self.point is None):
            raise ValueError("give a target or a point (one of them)")
        return self


TurnSpec = Annotated[KeyedTurnSpec | FaceTravelSpec | LookAtTurnSpec, Field(discriminator="kind")]

# ----------------------------------------------------------------------------- objects


class MaterialSpec(Strict):
    color: Color = (0.8, 0.8, 0.8)
    metallic: Unit = Field(0.0, description="PBR metalness: 0 dielectric, 1 metal")
    roughness: Unit = Field(0.6, description="PBR roughness: 0 mirror-smooth, 1 fully matte")


class ObjectSpec(Strict):
    """A named object of the scene."""

    name: Name = Field(description="unique in the scene; shots refer to it (and its anchors)")
    shape: ShapeSpec = Field(description="box, sphere, cylinder, capsule, plane or mesh (by kind)")
    pose: PoseSpec = Field(description="object frame in the world (look_at aims the object's z)")
    material: MaterialSpec = Field(MaterialSpec(), description="how it is rendered")
    motion: MotionSpec | None = Field(
        None, description="translation over time (waypoints, line, circle); none: static"
    )
    anchors: dict[Name, Vec3] = Field(
        default_factory=dict, description="named points in the object's frame (m)"
    )
    visible: bool = Field(True, description="false: geometry for tasks only, not rendered")
    attached_to: Name | None = Field(
        None, description="move with this object: pose and motion are relative to its frame"
    )
    obstacle: bool = Field(
        True, description="false: left out of the default obstacles (avoid_obstacles, clearance)"
    )
    occluder: bool = Field(
        True,
        description="false: left out of the default occluders (avoid_occlusions,"
        " predict_occlusions)",
    )
    turn: TurnSpec | None = Field(
        None,
        description="rotation over time (keys, face_travel, look_at), applied on the world"
        " side of the pose's orientation; the facing is the object's +x; none: the pose's",
    )

    @model_validator(mode="after")
    def _turn_fits(self) -> ObjectSpec:
        turn = self.turn
        if turn is None or turn.kind == "keys":
            return self
        if self.attached_to is not None:
            raise ValueError(f"a {turn.kind} turn is for an object that is not attached_to one")
        if turn.kind == "face_travel" and self.motion is None:
            raise ValueError("a face_travel turn needs a motion to face")
        return self


# ----------------------------------------------------------------------------- lights


class PointLightSpec(Strict):
    kind: Literal["point"]
    position: Vec3 = Field(description="m, world frame")
    color: RGB = Field((1.0, 1.0, 1.0), description="RGB, each in [0, 1]")
    intensity: Positive = Field(10.0, description="candela")


class DirectionalLightSpec(Strict):
    kind: Literal["directional"]
    direction: Direction = Field(description="direction the light travels (world)")
    color: RGB = Field((1.0, 1.0, 1.0), description="RGB, each in [0, 1]")
    intensity: Positive = Field(3.0, description="lux")


class SpotLightSpec(Strict):
    kind: Literal["spot"]
    position: Vec3 = Field(description="m, world frame")
    look_at: Vec3 = Field(description="world point (m) the spot's axis aims at")
    color: RGB = Field((1.0, 1.0, 1.0), description="RGB, each in [0, 1]")
    intensity: Positive = Field(10.0, description="candela")
    inner_cone: Annotated[Float, Field(ge=0, lt=90)] = Field(
        0.0, description="half-angle (degrees) of the fully lit inner cone"
    )
    outer_cone: Annotated[Float, Field(gt=0, le=90)] = Field(
        45.0, description="half-angle (degrees) where the light has faded to nothing"
    )

    @model_validator(mode="after")
    def _aimed(self) -> SpotLightSpec:
        d = math.dist(self.position, self.look_at)
        if not d >= MIN_LENGTH:
            raise ValueError(f"look_at is {d:.3g} m from the position: the spot has no direction")
        return self


LightSpec = Annotated[
    PointLightSpec | DirectionalLightSpec | SpotLightSpec, Field(discriminator="kind")
]


# ----------------------------------------------------------------------------- glTF

GltfShape = Literal["box", "capsule", "mesh"]
GltfAnimation = Literal["full", "path", "static"]


class GltfNodeSpec(Strict):
    """Overrides for the glTF nodes a key names (a node name, or a pattern with * ? [])."""

    shape: GltfShape | ProxySpec | None = Field(
        None,
        description="box or capsule: bounds of the node's mesh; mesh: its triangles; or a"
        " proxy shape {kind: box|sphere|cylinder|capsule|plane, ...} centred on the bounds"
        " (none: gltf.shape)",
    )
    obstacle: bool | None = Field(
        None, description="false: left out of the default obstacles (none: true)"
    )
    occluder: bool | None = Field(
        None, description="false: left out of the default occluders (none: true)"
    )
    visible: bool | None = Field(None, description="false: not rendered (none: true)")
    material: MaterialSpec | None = Field(
        None, description="replaces the glTF material (none: its base colour factors)"
    )
    animation: GltfAnimation | None = Field(
        None,
        description="full: follow the node's animation, its path and its rotation (it must"
        " not scale the object); path: its bounds centre follows the animated path, its"
        " orientation and size stay those at t = 0; static: the pose at t = 0 (none: full)",
    )


class GltfSpec(Strict):
    """A glTF 2.0 file (.glb or .gltf) whose nodes become the scene's objects."""

    path: str = Field(description=".glb or .gltf file, relative to the scene file")
    shape: GltfShape = Field(
        "box",
        description="shape of every mesh node for the constraints: box or capsule around"
        " its mesh, or mesh (the triangles themselves)",
    )
    ignore: list[str] = Field(
        default_factory=list,
        description="node names or patterns (* ? []): these nodes and everything under them"
        " are left out",
    )
    nodes: dict[str, GltfNodeSpec] = Field(
        default_factory=dict,
        description="overrides by node name or pattern; patterns apply in file order, exact"
        " names last",
    )
    animations: list[str] | None = Field(
        None,
        description="names of the glTF animations to play, all from t = 0 (none: all of"
        " them; []: none)",
    )
    marker_radius: Length = Field(
        0.05,
        description="radius (m) of the invisible sphere of an empty that becomes an object",
    )


class SceneSpec(Strict):
    """A scene file."""

    objects: list[ObjectSpec] = Field(
        default_factory=list,
        description="names unique (with the glTF file's); one or more when there is no gltf",
    )
    gltf: GltfSpec | None = Field(
        None, description="a glTF/GLB file whose nodes become objects and anchors"
    )
    lights: list[LightSpec] = Field(
        default_factory=list,
        description="point, directional and spot lights (none: the ambient light only)",
    )
    ambient: RGB = Field(
        (0.15, 0.15, 0.15), description="ambient light of the renders, RGB each in [0, 1]"
    )

    #: The node tracks of a read glTF file, by object name (``shotfile.gltf.PointTrack``),
    #: set by the load phase on the scene it returns, whose ``objects`` then include the
    #: file's.
    _tracks: dict[str, Any] = PrivateAttr(default_factory=dict)
    #: set by the load phase: every file it read for the scene (meshes, the glTF file
    #: and its buffers and images), resolved.
    _files: list[Path] = PrivateAttr(default_factory=list)

    @property
    def tracks(self) -> dict[str, Any]:
        """The animated glTF objects' tracks, by name (empty before loading)."""
        return self._tracks

    @property
    def files(self) -> list[Path]:
        """The files the load phase read for this scene (empty before loading):
        meshes, the glTF file and its buffers and images."""
        return self._files

    @model_validator(mode="after")
    def _some_objects(self) -> SceneSpec:
        if not self.objects and self.gltf is None:
            raise ValueError("a scene needs objects or a gltf file")
        return self
