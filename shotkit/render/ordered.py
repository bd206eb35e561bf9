"""A pyrender scene whose nodes iterate in the order they were added.

pyrender keeps a scene's mesh and light nodes in sets of nodes hashed by identity, so the
order meshes are drawn in (when two are as far from the camera) and the order lights are
summed in by the shader change with the memory addresses of a process: the same shot
rendered twice gave frames one level apart in a few pixels. :class:`OrderedScene` answers
the same queries in insertion order, which makes every frame a function of the shot.

Imported only after :func:`shotkit.glplatform.ensure_platform` (it imports pyrender).
"""

from __future__ import annotations

from typing import Any

import pyrender


class OrderedScene(pyrender.Scene):
    """``pyrender.Scene`` whose node collections are lists in insertion order."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._order: dict[Any, int] = {}
        super().__init__(*args, **kwargs)

    def add_node(self, node: Any, parent_node: Any = None) -> None:
        self._order.setdefault(node, len(self._order))
        super().add_node(node, parent_node)

    def _ordered(self, nodes: Any) -> list[Any]:
        return sorted(nodes, key=self._order.__getitem__)

    @property
    def mesh_nodes(self) -> list[Any]:
        return self._ordered(self._mesh_nodes)

    @property
    def point_light_nodes(self) -> list[Any]:
        return self._ordered(self._point_light_nodes)

    @property
    def spot_light_nodes(self) -> list[Any]:
        return self._ordered(self._spot_light_nodes)

    @property
    def directional_light_nodes(self) -> list[Any]:
        return self._ordered(self._directional_light_nodes)

    @property
    def light_nodes(self) -> list[Any]:
        return self._ordered(
            self._point_light_nodes | self._spot_light_nodes | self._directional_light_nodes
        )

    @property
    def camera_nodes(self) -> list[Any]:
        return self._ordered(self._camera_nodes)
