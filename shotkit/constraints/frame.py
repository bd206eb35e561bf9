"""Keep in frame: scene points stay inside a rectangle of the image.

With ``u = (fx x + cx) / W`` and ``w = (fy y + cy) / H`` a point's position in fractions
of the frame (``x, y`` normalized coordinates, ``(0, 0)`` the top-left corner) and the
rectangle ``[left, top, right, bottom]``, the distances to the edges are
``d = (u - left, w - top, right - u, bottom - w)``. Their rates along a camera twist
``v`` are ``d_dot = J v + c`` with ``J`` the rows of the point's interaction matrix
scaled by ``fx / W`` or ``fy / H`` (signed) and ``c`` the point's own image motion (the
camera still).

Cost (both solvers): a barrier ``margin`` inside each edge,
``h = 1/2 sum_edges max(0, margin - d)^2``, gradient ``-sum (margin - d) J``.

Velocity damper (solver ``qp``): for every edge nearer than ``margin`` the hard row
``d_dot >= -speed d / margin``: the point may approach the edge at most exponentially and
never crosses it while the rows are feasible.

Metric ``frame_margin``: the smallest of the distances (fractions of the frame; negative
outside the rectangle) over the targets in front of the camera.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

from shotkit.constraints.common import check_refs, ref_point, ref_velocity
from shotkit.constraints.silhouette import Z_NEAR
from shotkit.features.point import point_interaction
from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import World
from shotkit.shotfile.constraints import KeepInFrameSpec
from shotkit.tasks.qp import FRAMING, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext


class KeepInFrame:
    """Secondary cost (and qp rows) keeping scene points inside a frame rectangle.

    Parameters
    ----------
    world : World
    targets : sequence of str
        Points: ``object`` (its origin) or ``object.anchor``.
    inside : (left, top, right, bottom)
        The rectangle in fractions of the frame, ``(0, 0)`` top-left.
    margin : float
        Fraction of the frame inside an edge where the barrier and the damper start.
    speed : float
        Fastest approach to an edge allowed at ``margin`` (frames per second, qp).
    name : str
    """

    def __init__(
        self,
        world: World,
        targets: Sequence[str],
        inside: tuple[float, float, float, float] = (0.05, 0.05, 0.95, 0.95),
        *,
        margin: float = 0.1,
        speed: float = 0.5,
        name: str = "keep_in_frame",
    ) -> None:
        if not targets:
            raise ValueError("keep_in_frame needs at least one target")
        check_refs(world, targets, name)
        left, top, right, bottom = (float(a) for a in inside)
        if not (right > left and bottom > top):
            raise ValueError("keep_in_frame: inside is an empty rectangle")
        if not (margin > 0.0 and speed > 0.0):
            raise ValueError("keep_in_frame: margin and speed must be positive")
        self.targets = tuple(targets)
        self.inside = (left, top, right, bottom)
        self.margin = float(margin)
        self.speed = float(speed)
        self.name = name

    def _edges(self, ctx: StepContext) -> list[tuple[Array, Array, Array]]:
        """Per target in front of the camera: distances (4,), rates J (4, 6), drifts (4,)."""
        cam = ctx.camera
        sx, sy = cam.fx / cam.width, cam.fy / cam.height
        left, top, right, bottom = self.inside
        R_cw = ctx.T_wc[:3, :3].T
        out = []
        for ref in self.targets:
            P = R_cw @ (ref_point(ctx.world, ref, ctx.t) - ctx.T_wc[:3, 3])
            Z = float(P[2])
            if Z <= Z_NEAR:
                continue
            x, y = float(P[0]) / Z, float(P[1]) / Z
            u, w = (cam.fx * x + cam.cx) / cam.width, (cam.fy * y + cam.cy) / cam.height
            L = point_interaction(np.array([x]), np.array([y]), np.array([Z]))
            V = R_cw @ ref_velocity(ctx.world, ref, ctx.t)
            dx, dy = (V[0] - x * V[2]) / Z, (V[1] - y * V[2]) / Z
            d = np.array([u - left, w - top, right - u, bottom - w])
            J = np.stack([sx * L[0], sy * L[1], -sx * L[0], -sy * L[1]])
            c = np.array([sx * dx, sy * dy, -sx * dx, -sy * dy])
            out.append((d, J, c))
        return out

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value, gradient (6,) camera frame, metric ``frame_margin`` (fractions)."""
        h = 0.0
        g = np.zeros(6)
        least = math.inf
        for d, J, _ in self._edges(ctx):
            least = min(least, float(d.min()))
            gap = np.maximum(self.margin - d, 0.0)
            if gap.any():
                h += 0.5 * float(gap @ gap)
                g -= gap @ J
        metrics = {"frame_margin": least} if math.isfinite(least) else {}
        return CostEval(h, g, metrics)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The dampers of the edges within ``margin``: rows ``G v <= upper`` (m, 6)."""
        rows: list[Array] = []
        upper: list[Array] = []
        for d, J, c in self._edges(ctx):
            near = d < self.margin
            if near.any():
                rows.append(-J[near])
                upper.append(self.speed * d[near] / self.margin + c[near])
        if not rows:
            return Inequalities(np.zeros((0, 6)), np.zeros(0))
        return Inequalities(np.vstack(rows), np.concatenate(upper), FRAMING)


def build(
    spec: KeepInFrameSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> KeepInFrame:
    """The cost described by ``spec`` (its ``weight`` is left to the caller)."""
    return KeepInFrame(
        world,
        [str(r) for r in spec.targets],
        spec.inside,
        margin=spec.margin,
        speed=spec.speed,
        name=name or spec.name or spec.kind,
    )
