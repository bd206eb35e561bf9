"""Confine: keep the camera centre inside a convex region (a box, or a convex polygon on
the ground between two heights).

The region is a set of half-spaces ``n_i . C <= b_i`` (unit outward normals ``n_i``,
world frame) with gaps ``g_i = b_i - n_i . C``. The centre moves as ``dC/dt = R_wc
v_lin``, so ``g_i_dot = -n_i . R_wc v_lin``.

Cost (both solvers): ``h = 1/2 sum max(0, margin - g_i)^2``, gradient
``(R_wc^T sum (margin - g_i) n_i, 0)``.

Velocity damper (solver ``qp``): every face is a hard row ``g_i_dot >= -speed g_i /
reach`` at every step (far faces' rows do not bind): the camera approaches a face at
most exponentially and never leaves the region. The rows are there from the start, not
only within ``reach``, so the allowed approach speed falls continuously as the camera
nears a face and the acceleration bound can follow it (a row that appeared at ``reach``
would ask a fast camera to brake at once).

Under a braking curve (``ctx.brake``) each face's row is the viable speed of its gap
(:mod:`shotkit.tasks.braking`), the faces sharing the braking budget: in a corner the
camera brakes toward up to three faces at once and their decelerations (along the
normals) add up (the corner of test_confine's box at 3.50 m/s^2 and 34.7 m/s^3 under
3 and 20 when each braked at the whole budget), so each face counts on ``A / sqrt(k)``
and ``J / sqrt(k)``, ``k = min(3, m)`` (three orthogonal faces then ask at most ``A``
and ``J`` in all). The share is the same at every step: a share that fell as faces
came into reach would lower a face's curve under a camera already on it (the jerk gave
way). The approach acceleration each row counts on is clipped at the whole bound
(``A / BRAKING_SHARE``), not at the face's share: a camera pulled along a diagonal
accelerates toward a face at more than its share (2.67 m/s^2 against 1.3).

Metric ``confine_margin``: the smallest gap (m, negative outside).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from shotkit.geometry.types import Array, Pose
from shotkit.scene.world import World
from shotkit.shotfile.constraints import ConfineSpec
from shotkit.tasks.braking import centre_rows, damper_upper, viable_speed
from shotkit.tasks.qp import BRAKING_SHARE, DAMPER, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext


def box_planes(lo: Sequence[float], hi: Sequence[float]) -> tuple[Array, Array]:
    """Half-spaces ``(N (6, 3), b (6,))`` of the box ``[lo, hi]``."""
    N = np.vstack([np.eye(3), -np.eye(3)])
    b = np.concatenate([np.asarray(hi, dtype=np.float64), -np.asarray(lo, dtype=np.float64)])
    return N, b


def polygon_planes(
    points: Sequence[Sequence[float]], low: float | None = None, high: float | None = None
) -> tuple[Array, Array]:
    """Half-spaces ``(N (m, 3), b (m,))`` of a convex polygon (x, y) between two heights.

    Raises
    ------
    ValueError
        The polygon is not convex, or degenerate.
    """
    P = np.asarray(points, dtype=np.float64)
    n = P.shape[0]
    E = np.roll(P, -1, axis=0) - P
    cross = E[:, 0] * np.roll(E, -1, axis=0)[:, 1] - E[:, 1] * np.roll(E, -1, axis=0)[:, 0]
    if np.any(np.linalg.norm(E, axis=1) < 1e-9):
        raise ValueError("the polygon repeats a point")
    if not (np.all(cross > 1e-12) or np.all(cross < -1e-12)):
        raise ValueError("the polygon must be convex, its points in order (no three in line)")
    ccw = bool(cross[0] > 0)
    # outward normal of edge i: the edge turned clockwise (counter-clockwise polygon)
    out = np.stack([E[:, 1], -E[:, 0]], axis=1) if ccw else np.stack([-E[:, 1], E[:, 0]], axis=1)
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    N = np.zeros((n, 3))
    N[:, :2] = out
    b = (out * P).sum(1)
    rows, rhs = [N], [b]
    if high is not None:
        rows.append(np.array([[0.0, 0.0, 1.0]]))
        rhs.append(np.array([float(high)]))
    if low is not None:
        rows.append(np.array([[0.0, 0.0, -1.0]]))
        rhs.append(np.array([-float(low)]))
    return np.vstack(rows), np.concatenate(rhs)


class Confine:
    """Secondary cost (and qp rows) keeping the camera centre inside ``n_i . C <= b_i``.

    Parameters
    ----------
    N : (m, 3)
        Unit outward normals (world).
    b : (m,)
        Offsets (m).
    margin : float
        Distance (m) inside a face where the barrier starts.
    reach, speed : float
        Damper reach (m) and approach speed at the reach (m/s), solver qp.
    name : str
    """

    def __init__(
        self,
        N: Array,
        b: Array,
        *,
        margin: float = 0.2,
        reach: float = 0.5,
        speed: float = 0.5,
        name: str = "confine",
    ) -> None:
        if not (reach > 0.0 and speed > 0.0 and margin >= 0.0):
            raise ValueError("confine: reach and speed must be positive, margin >= 0")
        self.N = np.asarray(N, dtype=np.float64)
        self.b = np.asarray(b, dtype=np.float64)
        self.margin, self.reach, self.speed = float(margin), float(reach), float(speed)
        self.name = name

    def gaps(self, C: Array) -> Array:
        """``b - N C`` (m,): distances (m) of the centre ``C`` (3,) to the faces."""
        return self.b - self.N @ C

    def evaluate(self, ctx: StepContext) -> CostEval:
        """Value (m^2), gradient (6,) camera frame, metric ``confine_margin`` (m)."""
        g = self.gaps(ctx.T_wc[:3, 3])
        gap = np.maximum(self.margin - g, 0.0)
        grad = np.zeros(6)
        h = 0.0
        if gap.any():
            h = 0.5 * float(gap @ gap)
            grad[:3] = ctx.T_wc[:3, :3].T @ (gap @ self.N)
        return CostEval(h, grad, {"confine_margin": float(g.min())})

    def braking_shares(self, g: Array) -> Array:
        """The share (m,) of the braking budget each face counts on: ``1 / sqrt(k)``,
        ``k = min(3, m)`` the faces that meet at a vertex (module docstring), the same at
        every step. ``g`` (m,): the gaps (m)."""
        k = min(3, int(g.size))
        return np.full(g.size, 1.0 / np.sqrt(max(k, 1)))

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The dampers of every face: rows ``G v <= upper`` (m, 6); under a braking
        curve (``ctx.brake``) ``v_brake`` of the gap (:mod:`shotkit.tasks.braking`)."""
        g = self.gaps(ctx.T_wc[:3, 3])
        G = np.zeros((g.size, 6))
        G[:, :3] = self.N @ ctx.T_wc[:3, :3]
        b = ctx.brake
        margin = 0.0
        if b is not None:
            G[:, :3], margin = centre_rows(G[:, :3], ctx.v_prev, b)
        if b is not None:
            share = self.braking_shares(g)
            if b.dt is None or ctx.v_prev is None or np.isinf(b.jerk):
                upper = np.array(
                    [
                        damper_upper(
                            G[i : i + 1],
                            g[i : i + 1],
                            0.0,
                            b._replace(accel=b.accel * share[i], jerk=b.jerk * share[i]),
                            ctx.v_prev,
                        )[0]
                        for i in range(g.size)
                    ]
                )
            else:
                # each face brakes at its share, its approach accelerating at the whole
                u_prev = G @ np.asarray(ctx.v_prev, dtype=np.float64)[:6]
                upper = np.array(
                    [
                        viable_speed(
                            g[i : i + 1],
                            u_prev[i : i + 1],
                            b.accel * share[i],
                            b.jerk * share[i],
                            b.dt,
                            clip=b.accel / BRAKING_SHARE,
                        )[0]
                        for i in range(g.size)
                    ]
                )
            return Inequalities(G, upper - margin, DAMPER)
        return Inequalities(G, self.speed * g / self.reach, DAMPER)


def build(
    spec: ConfineSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> Confine:
    """The confiner of ``spec``.

    Raises
    ------
    ValueError
        The polygon is not convex, or the camera starts outside the region.
    """
    if spec.box is not None:
        N, b = box_planes(*spec.box)
    else:
        assert spec.polygon is not None
        N, b = polygon_planes(spec.polygon, spec.low, spec.high)
    cost = Confine(
        N, b, margin=spec.margin, reach=spec.reach, speed=spec.speed,
        name=name or spec.name or spec.kind,
    )  # fmt: skip
    if start is not None and cost.gaps(start[:3, 3]).min() < 0.0:
        raise ValueError(
            f"the camera starts outside the region (by {-cost.gaps(start[:3, 3]).min():.3g} m)"
        )
    return cost
