"""Crane: the camera centre at the end of an arm pivoting about a base point.

With ``r = C - B`` (``C`` the camera centre, ``B`` the base), the arm length
``L = ||r||``, its yaw ``psi = atan2(r_y, r_x)`` and pitch ``theta = atan2(r_z, rho)``
(``rho = ||(r_x, r_y)||``), and ``dC/dt = R_wc v_lin``:

- a fixed arm is one equality row ``r^ . dC/dt = k (L0 - L)``; a telescoping one two
  inequality rows ``k (L_min - L) <= r^ . dC/dt <= k (L_max - L)``;
- yaw and pitch ranges are velocity dampers, present at every step:
  ``d psi/dt = (r_x dy - r_y dx) / rho^2``,
  ``d theta/dt = (rho dz - r_z d rho) / L^2``, ``d rho = (r_x dx + r_y dy) / rho``, and
  each limit keeps ``d(angle - limit)/dt >= -speed (angle - limit) / REACH`` (so the arm
  may approach a limit at ``speed`` rad/s when ``REACH`` = 10 degrees away from it);
  under a braking curve (``StepContext.brake``) they are the braking dampers of
  :func:`shotkit.tasks.braking.damper_upper` on the arc (m) left to each limit (the
  lever ``rho`` for the yaw, ``L`` for the pitch).

Metrics: ``crane_arm`` (m), ``crane_yaw`` and ``crane_pitch`` (degrees).
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from shotkit.geometry.types import Array, Pose, Vec3
from shotkit.rigs.common import equality_rows, world_linear_rows
from shotkit.scene.world import World
from shotkit.shotfile.rigs import CraneSpec
from shotkit.tasks.braking import damper_upper
from shotkit.tasks.qp import RIG, Inequalities
from shotkit.tasks.secondary import CostEval, StepContext

#: Angle (rad) from a yaw or pitch limit at which the approach speed is ``speed``.
REACH = math.radians(10.0)


def _wrap(a: float) -> float:
    """``a`` (rad) wrapped to (-pi, pi]."""
    return a - 2.0 * math.pi * math.floor((a + math.pi) / (2.0 * math.pi))


class Crane:
    """The crane rig (qp rows; its cost is 0).

    Parameters
    ----------
    base : (3,)
        Pivot (m, world).
    arm : (shortest, longest)
        Arm length range (m); equal for a fixed arm.
    yaw, pitch : (min, max) or None
        Ranges (rad).
    gain : float
        Pull back onto the arm length (1/s).
    speed : float
        Approach speed (rad/s) of a yaw or pitch limit at ``REACH`` from it.
    name : str
    """

    def __init__(
        self,
        base: Vec3,
        arm: tuple[float, float],
        yaw: tuple[float, float] | None = None,
        pitch: tuple[float, float] | None = None,
        *,
        gain: float = 5.0,
        speed: float = 0.5,
        name: str = "crane",
    ) -> None:
        self.base = np.asarray(base, dtype=np.float64)
        self.arm = (float(arm[0]), float(arm[1]))
        if not 0.0 < self.arm[0] <= self.arm[1]:
            raise ValueError("crane: arm lengths must be positive, shortest first")
        self.yaw, self.pitch = yaw, pitch
        self.gain, self.speed = float(gain), float(speed)
        self.name = name

    def angles(self, C: Vec3) -> tuple[float, float, float]:
        """Arm length (m), yaw and pitch (rad) of the camera centre ``C`` (3,)."""
        r = C - self.base
        rho = math.hypot(float(r[0]), float(r[1]))
        return float(np.linalg.norm(r)), math.atan2(r[1], r[0]), math.atan2(r[2], rho)

    def evaluate(self, ctx: StepContext) -> CostEval:
        L, yaw, pitch = self.angles(ctx.T_wc[:3, 3])
        metrics = {
            "crane_arm": L,
            "crane_yaw": math.degrees(yaw),
            "crane_pitch": math.degrees(pitch),
        }
        return CostEval(0.0, np.zeros(6), metrics)

    def inequalities(self, ctx: StepContext) -> Inequalities:
        """The arm's rows (see the module docstring)."""
        C, R = ctx.T_wc[:3, 3], ctx.T_wc[:3, :3]
        r = C - self.base
        L, yaw, pitch = self.angles(C)
        u = r / L
        lo, hi = self.arm
        parts: list[Inequalities] = []
        radial = world_linear_rows(R, u[None, :])
        if hi - lo < 1e-12:
            parts.append(equality_rows(radial, np.array([self.gain * (lo - L)])))
        else:
            parts.append(
                Inequalities(
                    np.vstack([radial, -radial]),
                    np.array([self.gain * (hi - L), -self.gain * (lo - L)]),
                    RIG,
                )
            )
        rho2 = float(r[0] ** 2 + r[1] ** 2)
        rows: list[Array] = []
        upper: list[float] = []
        lever: list[float] = []
        if self.yaw is not None and rho2 > 1e-12:
            d_yaw = np.array([-r[1], r[0], 0.0]) / rho2  # d psi / dC
            mid = 0.5 * (self.yaw[0] + self.yaw[1])
            rel, half = _wrap(yaw - mid), 0.5 * (self.yaw[1] - self.yaw[0])
            for sign, gap in ((1.0, half - rel), (-1.0, half + rel)):
                # d gap/dt = -sign d psi/dt >= -speed gap / REACH
                rows.append(sign * d_yaw)
                upper.append(self.speed * gap / REACH)
                lever.append(math.sqrt(rho2))
        if self.pitch is not None and rho2 > 1e-12:
            rho = math.sqrt(rho2)
            d_rho = np.array([r[0], r[1], 0.0]) / rho
            d_pitch = (rho * np.array([0.0, 0.0, 1.0]) - r[2] * d_rho) / (L * L)
            for sign, gap in ((1.0, self.pitch[1] - pitch), (-1.0, pitch - self.pitch[0])):
                rows.append(sign * d_pitch)
                upper.append(self.speed * gap / REACH)
                lever.append(L)
        if rows and ctx.brake is not None:
            # Under a braking curve (safety_first with an acceleration bound): the limits
            # are dampers on the arc (m) the camera centre has left to each limit, its
            # speed along the arc (m/s) braked within the acceleration and jerk bounds
            # (the rate damper asked for the deceleration at once: the comfort gave way).
            arm = np.array(lever)
            G = world_linear_rows(R, np.array(rows) * arm[:, None])
            x = np.array(upper) * REACH / self.speed * arm
            parts.append(Inequalities(G, damper_upper(G, x, 0.0, ctx.brake, ctx.v_prev), RIG))
        elif rows:
            parts.append(Inequalities(world_linear_rows(R, np.array(rows)), np.array(upper), RIG))
        return Inequalities(
            np.vstack([p.G for p in parts]), np.concatenate([p.upper for p in parts]), RIG
        )


def build(
    spec: CraneSpec,
    world: World,
    *,
    task_objects: Iterable[str] = (),
    name: str | None = None,
    start: Pose | None = None,
) -> Crane:
    """The crane of ``spec``.

    Raises
    ------
    ValueError
        The camera does not start at the arm's length or within its yaw and pitch.
    """
    arm = spec.arm if isinstance(spec.arm, tuple) else (spec.arm, spec.arm)
    rad = None if spec.yaw is None else (math.radians(spec.yaw[0]), math.radians(spec.yaw[1]))
    pit = None if spec.pitch is None else (math.radians(spec.pitch[0]), math.radians(spec.pitch[1]))
    rig = Crane(
        np.asarray(spec.base, dtype=np.float64), arm, rad, pit,
        gain=spec.gain, speed=spec.speed, name=name or spec.name or spec.kind,
    )  # fmt: skip
    if start is not None:
        L, yaw, pitch = rig.angles(start[:3, 3])
        if L < arm[0] - 1e-3 or L > arm[1] + 1e-3:
            raise ValueError(
                f"the camera starts {L:.3g} m from the crane's base; the arm is"
                + (f" {arm[0]:g} m" if arm[0] == arm[1] else f" {arm[0]:g} to {arm[1]:g} m")
            )
        if rad is not None:
            mid, half = 0.5 * (rad[0] + rad[1]), 0.5 * (rad[1] - rad[0])
            if abs(_wrap(yaw - mid)) > half + 1e-9:
                raise ValueError(
                    f"the camera starts at yaw {math.degrees(yaw):.3g} deg, outside yaw"
                )
        if pit is not None and not pit[0] - 1e-9 <= pitch <= pit[1] + 1e-9:
            raise ValueError(
                f"the camera starts at pitch {math.degrees(pitch):.3g} deg, outside pitch"
            )
    return rig
