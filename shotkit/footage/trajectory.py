"""The Trajectory of a camera path: the path sampled at the shot's control steps.

Row ``i`` is at ``t[i] = i dt`` for ``i = 0 .. n_steps`` (the steps a simulation of the
same shot records); its pose is the path's there (``CameraPath.poses``), its twist the
one that carries it to the next row's pose over the step (``step_twists``: the frames
sampled between steps, ``render.sampling``, follow the path's screw motion), its field
of view the path's when it changes. A measured camera has no task: ``s``, ``e`` and the
image points have no columns, ``lam``, ``rank`` and ``cond`` are 0, and it counts as
converged (no error). Every measure (``shotkit.measure``, ``sim.motion``) and check then
reads it as it reads a simulated one.
"""

from __future__ import annotations

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry.camerapath import step_twists
from shotkit.sim.simulate import object_tracks
from shotkit.trajectory import Trajectory

__all__ = ["path_trajectory"]


def path_trajectory(plan: Plan) -> Trajectory:
    """The Trajectory of ``plan.camera_path`` (module docstring).

    Raises
    ------
    ValueError
        The plan has no camera path.
    """
    path = plan.camera_path
    if path is None:
        raise ValueError(f"{plan.name}: the plan has no camera path")
    n = plan.n_steps + 1
    t = np.arange(n, dtype=np.float64) * plan.dt
    T_wc = path.poses(t)
    fov = path.vfov(t)
    cam = plan.camera
    world = plan.world
    return Trajectory(
        name=plan.name,
        dt=plan.dt,
        t=t,
        T_wc=T_wc,
        s=np.zeros((n, 0)),
        s_star=np.zeros((n, 0)),
        e=np.zeros((n, 0)),
        v=step_twists(t, T_wc),
        lam=np.zeros(n),
        rank=np.zeros(n, dtype=np.int64),
        cond=np.zeros(n),
        labels=(),
        costs={},
        metrics={},
        image_points=np.zeros((n, 0, 2)),
        image_points_star=np.zeros((n, 0, 2)),
        image_labels=(),
        intrinsics=np.array(
            [cam.fx, cam.fy, cam.cx, cam.cy, cam.width, cam.height], dtype=np.float64
        ),
        objects=object_tracks(plan, t),
        lights=np.array([lt.position for lt in world.lights if lt.kind != "directional"]).reshape(
            -1, 3
        ),
        converged=True,
        fov=fov,
    )
