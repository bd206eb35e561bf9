"""What a measured visible fraction is of: a whole object, or the part of it that a task
frames (an anchor's pixel, or the disc of a sphere about the anchor).

A task that frames ``walker.head`` asks for the head to be seen, not the whole body:
an over-the-shoulder shot hides most of the far character by design, and a follow
through clutter may lose the walker's legs behind a crate while her head stays in
sight. ``Region`` names that part so the measured visibility (``shotkit.render``)
and the gates that read it (``shotkit.check``) agree on it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from shotkit.geometry.types import Vec3
from shotkit.scene.world import World

__all__ = ["Region", "unique"]


@dataclass(frozen=True)
class Region:
    """A part of a scene object whose visible fraction is measured.

    Attributes
    ----------
    object : str
        The object.
    anchor : str or None
        None: the whole object (its visible pixels over its pixels when rendered alone).
        An anchor: the object's pixels within the anchor's disc (below) that are seen,
        over its pixels there when rendered alone.
    radius : float
        Radius (m) of the sphere about the anchor whose image, the disc of radius
        ``radius f / Z`` pixels, is measured; 0: the one pixel the anchor projects to.
        Unused without an anchor.
    """

    object: str
    anchor: str | None = None
    radius: float = 0.0

    @property
    def name(self) -> str:
        """How the files name it: ``object`` or ``object.anchor`` (the metric is
        ``visibility:<name>``)."""
        return self.object if self.anchor is None else f"{self.object}.{self.anchor}"

    def centre(self, world: World, t: float) -> Vec3:
        """The anchor's world position (3,) at time ``t`` (m); the object's origin
        without an anchor."""
        if self.anchor is None:
            return world.pose(self.object, t)[:3, 3]
        return world.anchor(self.object, self.anchor, t)

    @classmethod
    def of(cls, target: str | Region) -> Region:
        """``target`` as a Region: a plain string is a whole object."""
        return target if isinstance(target, Region) else cls(target)


def unique(targets: Iterable[str | Region]) -> tuple[Region, ...]:
    """``targets`` as Regions, each name once (its first occurrence), in order."""
    out: dict[str, Region] = {}
    for target in targets:
        reg = Region.of(target)
        out.setdefault(reg.name, reg)
    return tuple(out.values())
