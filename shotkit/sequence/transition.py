"""Servoed transitions: the outgoing camera continued into the incoming shot's task.

A transition of ``d`` seconds centred on the boundary ``B`` of entries ``i - 1`` and
``i`` starts at ``t0 = B - d/2``: the outgoing shot's run is simulated to ``t0``
(``simulate_run(until=t0)``, the same steps as its own run), and its end state -- the
pose, the twists of the two steps before, the shaped law's state -- starts the incoming
shot's plan, with one beat at ``t0`` that puts the incoming task stack in force and
ramps its desired features from what they measure from the outgoing camera to their
own desired values over ``d`` (``docs/beats.md``: a quintic in image space, its rate fed
forward). The incoming shot's constraints (clearance, the 180-degree line, its rigs)
and the profile's speed, acceleration and jerk bounds hold all through: the camera is
the incoming shot's from ``t0`` on, and the edit shows this run from ``t0`` to the end
of entry ``i``. It is written like a shot, into ``transitions/<entry>/``. Two lenses
of one frame size blend: the field of view goes from the outgoing camera's to the
incoming one's along the same quintic over the transition (the features are in
normalized image coordinates, which the field of view does not change; rows on frame
fractions see the incoming camera's frame). Zooming shots cannot be joined, nor a
shot on a rig (its camera is held to the rig from its first instant) be entered.

Measured for each transition (``sequence.json``'s ``transitions``):

- ``framing``: the largest distance (pixels) of the image points from their straight
  image-space interpolation between the start and the end of the transition, and the
  largest task error against the ramp;
- ``clearance``: the least clearance (m) of the servoed camera over ``[t0, t0 + d]``,
  and of a naive pose blend over the same time (the camera centre linearly, its
  rotation by slerp, from the outgoing camera at ``t0`` to the incoming shot's own at
  ``t0 + d``), which is what an interpolating blend would show.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from shotkit.compile.plan import Beat, BeatTrigger, Plan
from shotkit.constraints.clearance import clearance
from shotkit.measure import measure
from shotkit.outdir import output_folder, write_marker
from shotkit.render.sampling import sample_poses
from shotkit.rigs.crane import Crane
from shotkit.rigs.dolly import Dolly
from shotkit.sequence.choose import Pick, Shown
from shotkit.shotfile.load_sequence import LoadedSequence
from shotkit.sim.simulate import SimState, simulate_run
from shotkit.sinks import RenderJob, write_outputs
from shotkit.sinks.output_plan import OutputFlags, measure_options, resolve_outputs
from shotkit.trajectory import Trajectory

if TYPE_CHECKING:
    from shotkit.sequence.run import SequenceShot

__all__ = [
    "TRANSITIONS_DIR",
    "continued",
    "naive_blend",
    "transition_figures",
    "transition_problems",
    "transition_runs",
]

#: The folder of the transitions' runs inside a sequence's folder.
TRANSITIONS_DIR = "transitions"


def _check_pair(seq: LoadedSequence, i: int, out: Plan, into: Plan) -> list[str]:
    """Why entry ``i``'s transition cannot be servoed (empty: it can)."""
    at = seq.src.problem(("shots", i, "join", "transition"), "")
    problems = []
    if abs(out.dt - into.dt) > 1e-12:
        problems.append(f"{at}the two shots have control steps {out.dt:g} s and {into.dt:g} s")
    a, b = out.camera, into.camera
    if (a.width, a.height) != (b.width, b.height):
        problems.append(
            f"{at}the two shots have frames of {a.width}x{a.height} and {b.width}x{b.height}"
            " pixels: a transition needs one frame size"
        )
    if out.control.zoom is not None or into.control.zoom is not None:
        problems.append(f"{at}a transition from or into a zooming shot is not supported")
    rigs = [type(c).__name__.lower() for c in _rigs(into)]
    if rigs:
        problems.append(
            f"{at}the incoming shot is on a rig ({', '.join(rigs)}), which holds the camera"
            " from its first instant: a transition cannot bring a camera onto it; cut to it"
        )
    if out.control.free_axes != into.control.free_axes:
        problems.append(f"{at}the two shots lock different camera axes")
    return problems


def _rigs(plan: Plan) -> list[object]:
    """The rigs (dolly, crane) among ``plan``'s costs and row sources."""
    sources = [w.cost for w in plan.secondary] + list(plan.rows)
    return [c for c in sources if isinstance(c, Crane | Dolly)]


def continued(out: Plan, into: Plan, t0: float, duration: float) -> Trajectory:
    """The camera of ``out`` at ``t0`` continued into ``into``'s task (module doc).

    The incoming plan's own beats after ``t0`` fire as in its own run; those before are
    over.
    """
    end = simulate_run(out, until=t0).end
    beat = Beat("transition", BeatTrigger("at", t0), duration, tasks=into.tasks, levels=into.levels)
    later = tuple(b for b in into.beats if b.trigger.kind != "at" or b.trigger.time > t0)
    plan = replace(into, beats=(beat, *later))
    start = SimState(
        end.step,
        end.T_wc,
        end.v_prev,
        end.v_prev2,
        end.desired_prev,
        end.desired_prev2,
        end.u_prev,
        end.u_prev2,
        end.log_z,
    )
    return _lens_blend(simulate_run(plan, start=start).trajectory, out, into, duration)


def _lens_blend(run: Trajectory, out: Plan, into: Plan, duration: float) -> Trajectory:
    """``run`` with its field of view going from the outgoing camera's to the incoming
    one's along the quintic over the transition (``Trajectory.fov``, which the frames,
    the visibility and the exports follow); ``run`` itself when the two are one."""
    a, b = np.degrees(out.camera.vfov), np.degrees(into.camera.vfov)
    if a == b:
        return run
    u = np.clip((run.t - run.t[0]) / duration, 0.0, 1.0)
    p = u**3 * (10.0 + u * (-15.0 + 6.0 * u))
    return replace(run, fov=a + (b - a) * p)


def naive_blend(traj_out: Trajectory, traj_in: Trajectory, times: np.ndarray) -> np.ndarray:
    """Camera poses (n, 4, 4) of a pose blend over ``times`` (increasing, s): the centre
    linear and the rotation slerped from ``traj_out``'s pose at ``times[0]`` to
    ``traj_in``'s at ``times[-1]``."""
    ends = np.array([times[0], times[-1]])
    a = sample_poses(traj_out.t, traj_out.T_wc, traj_out.v, ends[:1])[0]
    b = sample_poses(traj_in.t, traj_in.T_wc, traj_in.v, ends[1:])[0]
    u = (times - times[0]) / (times[-1] - times[0])
    out = np.tile(np.eye(4), (times.size, 1, 1))
    out[:, :3, 3] = (1.0 - u)[:, None] * a[:3, 3] + u[:, None] * b[:3, 3]
    from scipy.spatial.transform import (  # start-up: scipy.spatial costs ~0.4 s (validate)
        Rotation,
        Slerp,
    )

    slerp = Slerp([0.0, 1.0], Rotation.from_matrix(np.stack([a[:3, :3], b[:3, :3]])))
    out[:, :3, :3] = slerp(u).as_matrix()
    return out


def _window(traj: Trajectory, t0: float, t1: float) -> np.ndarray:
    return (traj.t >= t0 - 1e-9) & (traj.t <= t1 + 1e-9)


def transition_figures(
    run: Trajectory, traj_out: Trajectory, traj_in: Trajectory, plan: Plan, d: float
) -> dict[str, Any]:
    """The measures of one transition (module doc)."""
    t0 = float(run.t[0])
    w = _window(run, t0, t0 + d)
    pts = run.image_points[w]  # (n, m, 2) normalized
    u = (run.t[w] - run.t[w][0]) / max(run.t[w][-1] - run.t[w][0], 1e-12)
    line = (1.0 - u)[:, None, None] * pts[0] + u[:, None, None] * pts[-1]
    fx = float(run.intrinsics[0])
    off_line = np.linalg.norm(pts - line, axis=2) * fx if pts.size else np.zeros((1, 1))
    task_objects = [o for task in plan.tasks for o in task.source.objects]
    times = run.t[w]
    servo = clearance(run.positions[w], times, plan.world, task_objects)
    blend = naive_blend(traj_out, traj_in, times)
    naive = clearance(blend[:, :3, 3], times, plan.world, task_objects)
    return {
        "start": t0,
        "duration": d,
        "framing": {
            "off_linear_px": float(np.max(off_line)),
            "ramp_error": float(np.max(np.linalg.norm(run.e[w], axis=1))) if run.e.size else 0.0,
        },
        "clearance": {
            "servoed": None if np.all(np.isnan(servo)) else float(np.nanmin(servo)),
            "naive_blend": None if np.all(np.isnan(naive)) else float(np.nanmin(naive)),
            "naive_blend_at": None
            if np.all(np.isnan(naive))
            else float(times[np.nanargmin(naive)]),
        },
    }


def _write_run(
    traj: Trajectory, shot: SequenceShot, folder: Path, size: tuple[int, int] | None
) -> None:
    """The continued run written like a shot's (frames, trajectory, plots, summary)."""
    plan = shot.plan
    flags = OutputFlags(size=size, frames=True, frames_every=1)
    outputs = resolve_outputs(shot.loaded.spec, flags, plan)
    measured = measure(traj, plan, measure_options(outputs))
    with output_folder(folder, plan.name) as tmp:
        done = write_outputs(RenderJob.of(measured, plan, outputs, str(shot.loaded.path)), tmp)
        write_marker(tmp, plan.name, done.written)


def transition_runs(
    seq: LoadedSequence,
    picks: Sequence[Pick],
    shots: Mapping[str, SequenceShot],
    trajs: Mapping[str, Trajectory],
    folder: Path | None,
    size: tuple[int, int] | None = None,
) -> tuple[list[Shown], list[dict[str, Any]]]:
    """What the edit shows per entry, the transitions' runs written into
    ``folder / transitions / <entry>`` (None: simulated only, not written: ``check``);
    and each transition's measures.

    Transitions between shots that cannot join are refused before, by
    :func:`transition_problems`.
    """
    shown = [Shown(p.shot, trajs[p.shot]) for p in picks]
    figures = []
    for i in range(1, len(picks)):
        d = picks[i].entry.spec.transition
        if not d:
            continue
        out, into = shots[shown[i - 1].shot], shots[picks[i].shot]
        t0 = float(picks[i].entry.spec.at[0]) - d / 2.0
        run = continued(out.plan, into.plan, t0, d)
        if folder is not None:
            where = folder / TRANSITIONS_DIR / picks[i].entry.name
            _write_run(run, into, where, size)
            run = Trajectory.load(where / "trajectory.npz")  # measured: visibility, clearance
        shown[i] = Shown(picks[i].shot, run, transition=True)
        fig = transition_figures(run, shown[i - 1].trajectory, trajs[picks[i].shot], into.plan, d)
        figures.append({"entry": picks[i].entry.name, "from": shown[i - 1].shot, **fig})
    return shown, figures


def transition_problems(seq: LoadedSequence, shots: Mapping[str, SequenceShot]) -> list[str]:
    """Why a transition of ``seq`` cannot be servoed, for every pair of candidates it
    may join (empty: every one can); checked before anything runs."""
    problems: list[str] = []
    for i in range(1, len(seq.entries)):
        if not seq.entries[i].spec.transition:
            continue
        for a in seq.entries[i - 1].shots:
            for b in seq.entries[i].shots:
                for p in _check_pair(seq, i, shots[a.name].plan, shots[b.name].plan):
                    if p not in problems:
                        problems.append(p)
    return problems
