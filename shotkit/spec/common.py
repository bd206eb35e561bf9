"""Pieces shared by shot and scene files: vectors, poses, object references."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

Vec3 = tuple[float, float, float]
Vec2 = tuple[float, float]
Color = Annotated[
    tuple[float, float, float] | tuple[float, float, float, float],
    Field(description="RGB or RGBA, each in [0, 1]"),
]
Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Ref = Annotated[
    str,
    Field(
        pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*(\.[A-Za-z_][A-Za-z0-9_\-]*)?$",
        description="'object' (its origin) or 'object.anchor'",
    ),
]
Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")]


class Strict(BaseModel):
    """Base of every file model: unknown fields are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class PoseSpec(Strict):
    """A pose: a position and at most one way to give the orientation.

    Orientation: ``look_at`` (a point to look at, with ``up``), ``quaternion``
    (x, y, z, w), ``theta_u`` (rotation vector) or ``euler`` (angles with ``euler_seq``,
    scipy's convention: lower case extrinsic). Angles are in degrees unless
    ``degrees: false``. None given: the identity rotation (for a camera: looking along
    world +z, which is rarely what you want).
    """

    position: Vec3 = Field(description="metres, world frame")
    look_at: Vec3 | None = Field(None, description="point the camera (or object z axis) looks at")
    up: Vec3 = Field((0.0, 0.0, 1.0), description="world direction shown as 'up' with look_at")
    quaternion: tuple[float, float, float, float] | None = Field(None, description="x, y, z, w")
    theta_u: Vec3 | None = Field(None, description="rotation vector theta * u")
    euler: Vec3 | None = None
    euler_seq: str = Field("xyz", pattern=r"^([xyz]{3}|[XYZ]{3})$")
    degrees: bool = True

    @model_validator(mode="after")
    def _one_orientation(self) -> PoseSpec:
        given = [
            n for n in ("look_at", "quaternion", "theta_u", "euler") if getattr(self, n) is not None
        ]
        if len(given) > 1:
            raise ValueError(f"give one orientation, not {' and '.join(given)}")
        if self.quaternion is not None and sum(q * q for q in self.quaternion) == 0.0:
            raise ValueError("quaternion has zero norm")
        if self.look_at is not None:
            d = [a - b for a, b in zip(self.look_at, self.position, strict=True)]
            if d == [0.0, 0.0, 0.0]:
                raise ValueError("look_at is the position itself")
            u = self.up
            cross = (
                d[1] * u[2] - d[2] * u[1],
                d[2] * u[0] - d[0] * u[2],
                d[0] * u[1] - d[1] * u[0],
            )
            nd = sum(x * x for x in d) ** 0.5
            nu = sum(x * x for x in u) ** 0.5
            if nu == 0.0:
                raise ValueError("up has zero length")
            if sum(c * c for c in cross) ** 0.5 < 1e-9 * nd * nu:
                raise ValueError(
                    "the viewing direction (look_at - position) is parallel to 'up':"
                    " give another 'up' (the world direction shown at the top of the image)"
                )
        return self


Interp = Literal["linear", "smooth"]
