"""``camera_path:``: a camera made elsewhere (a glTF node, a USD camera, a CSV or JSON of
poses), measured instead of simulated.

The file is read by ``shotkit.footage`` when the shot is compiled (``api.compile_shot``);
this model only says which file, which camera in it and how its clock maps onto the
shot's. The formats are in ``docs/guide/measure.md``.
"""

from __future__ import annotations

from pathlib import PurePath
from typing import Literal

from pydantic import Field, model_validator

from shotkit.shotfile.common import Coord, Strict

__all__ = ["PATH_FORMATS", "CameraPathSpec", "PathFormat"]

PathFormat = Literal["gltf", "usd", "csv", "json"]
#: File suffixes (lower case) of each format, the first the one a format is told by.
PATH_FORMATS: dict[str, tuple[str, ...]] = {
    "gltf": (".glb", ".gltf"),
    "usd": (".usd", ".usda", ".usdc"),
    "csv": (".csv",),
    "json": (".json",),
}


class CameraPathSpec(Strict):
    """The camera path a shot measures (used instead of ``task``/``move``)."""

    file: str = Field(
        min_length=1,
        description="the camera file, relative to the shot file: .glb/.gltf, .usd/.usda/.usdc,"
        " .csv or .json",
    )
    format: PathFormat | None = Field(
        None, description="gltf, usd, csv or json (default: told by the file's suffix)"
    )
    node: str | None = Field(
        None,
        min_length=1,
        description="glTF: the name of the camera node (default: the file's only one)",
    )
    prim: str | None = Field(
        None,
        min_length=1,
        description="USD: the path of the UsdGeom.Camera prim (default: the stage's only one)",
    )
    time_offset: Coord = Field(
        0.0,
        description="seconds added to the file's key times to put them on the shot's clock"
        " (a key at file time 0 is at shot time time_offset)",
    )

    @model_validator(mode="after")
    def _known(self) -> CameraPathSpec:
        fmt = self.resolved_format()
        if fmt is None:
            told = ", ".join(s for ss in PATH_FORMATS.values() for s in ss)
            raise ValueError(
                f"cannot tell the format of {self.file!r} from its suffix ({told}): give format"
            )
        if self.node is not None and fmt != "gltf":
            raise ValueError(f"node is for a glTF camera, not a {fmt} file")
        if self.prim is not None and fmt != "usd":
            raise ValueError(f"prim is for a USD camera, not a {fmt} file")
        return self

    def resolved_format(self) -> PathFormat | None:
        """``format``, else the one the file's suffix tells (None: neither says)."""
        if self.format is not None:
            return self.format
        suffix = PurePath(self.file).suffix.lower()
        for fmt, suffixes in PATH_FORMATS.items():
            if suffix in suffixes:
                return fmt  # type: ignore[return-value]
        return None
