"""What a ``task`` entry's builder returns, and the primitives its references name.

A feature kind's builder (named by its file model's ``builder``) is called as
``build(entry, world) -> FeatureBuild``: the feature, and the :class:`Source` of the
primitive it reads. The compiler then turns the entry's ``desired`` into ``s*``, unless
the build brings its own ``desired`` (a depth feature is made from its desired depth).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.features.base import Feature
from shotkit.geometry.primitives import PointSet, Primitive
from shotkit.geometry.types import Array
from shotkit.scene.world import Source, World
from shotkit.shotfile.common import AnchorRef

#: ``desired(prim)`` -> ``(feature, s*, depth*)``, raising ``EntryProblem``.
Desired = Callable[[Primitive], tuple[Feature, Array, Array | None]]


@dataclass(frozen=True)
class FeatureBuild:
    """A feature entry made run-time.

    Attributes
    ----------
    feature : Feature
        (Typed ``Any``: each feature narrows the primitive its methods take, which
        the ``Feature`` protocol cannot say.)
    source : Source
        Where its primitive lives (object frames).
    desired : callable or None
        The kind's own handling of ``desired``, given the primitive at t = 0 (world
        frame); None: the compiler's (image positions, ``from_camera``, ``values``).
    """

    feature: Any
    source: Source
    desired: Desired | None = None


def point_of(world: World, ref: AnchorRef) -> tuple[str, Array]:
    """The object of a reference and the point (3,) in its frame (m)."""
    obj = world.obj(ref.object)
    return ref.object, (obj.anchors[ref.anchor] if ref.anchor else np.zeros(3))


def points_source(world: World, refs: Sequence[AnchorRef]) -> Source:
    """A point set: one part if every point is on one object, else one part per point."""
    parts = [point_of(world, r) for r in refs]
    names = {n for n, _ in parts}
    if len(names) == 1:
        return Source(((parts[0][0], PointSet(np.array([p for _, p in parts]))),))
    return Source(tuple((n, PointSet(p[None, :])) for n, p in parts))
