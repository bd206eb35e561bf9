"""Scene files: objects (shape, pose, material, motion, anchors), lights, ambient."""

from __future__ import annotations

import math
from itertools import pairwise
from typing import Annotated, Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import (
    MIN_LENGTH,
    MIN_TIME_STEP,
    RGB,
    Color,
    Direction,
    Float,
    Interp,
    Length,
    Name,
    NonNegative,
    PoseSpec,
    Positive,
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


class PlaneSpec(Strict):
    kind: Literal["plane"]
    size: tuple[Length, Length] = Field(description="x, y extent (m); normal +z")


class MeshSpec(Strict):
    kind: Literal["mesh"]
    path: str = Field(description="OBJ, STL, glTF or GLB, relative to the scene file")
    scale: Positive = Field(1.0, description="uniform factor on the file's vertices")


ShapeSpec = Annotated[
    BoxSpec | SphereShapeSpec | CylinderShapeSpec | PlaneSpec | MeshSpec,
    Field(discriminator="kind"),
]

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
        " spline through them",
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

# ----------------------------------------------------------------------------- objects


class MaterialSpec(Strict):
    color: Color = (0.8, 0.8, 0.8)
    metallic: Unit = Field(0.0, description="PBR metalness: 0 dielectric, 1 metal")
    roughness: Unit = Field(0.6, description="PBR roughness: 0 mirror-smooth, 1 fully matte")


class ObjectSpec(Strict):
    """A named object of the scene."""

    name: Name = Field(description="unique in the scene; shots refer to it (and its anchors)")
    shape: ShapeSpec = Field(description="box, sphere, cylinder, plane or mesh (by kind)")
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


class SceneSpec(Strict):
    """A scene file."""

    objects: list[ObjectSpec] = Field(min_length=1, description="one or more, names unique")
    lights: list[LightSpec] = Field(
        default_factory=list,
        description="point, directional and spot lights (none: the ambient light only)",
    )
    ambient: RGB = Field(
        (0.15, 0.15, 0.15), description="ambient light of the renders, RGB each in [0, 1]"
    )
