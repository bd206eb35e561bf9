"""The checks of a shot's ``expect:`` (or of the defaults), on a measured run.

Every shot is held to its profile's default gates
(:func:`default_gates`): a ``paper`` shot to :data:`~shotkit.shotfile.expect.DEFAULTS`,
a ``cinematic`` one to the motion limits it is given, a level horizon, its task targets
in sight, its clearance and distance band (README, "Default gates"). An ``expect:`` key
replaces the default gate of the same name (``motion`` and ``visibility`` key by key:
``motion.acc_linear``, one target's ``visibility``) and the other defaults still apply;
``expect: {defaults: false}`` keeps only what the file writes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.compile.plan import Plan
from shotkit.geometry.types import Array, Index
from shotkit.scene.regions import Region, unique
from shotkit.shotfile.common import Loc
from shotkit.shotfile.expect import (
    DEFAULTS,
    ExpectSpec,
    HorizonExpect,
    MotionExpect,
    VisibilityExpect,
)
from shotkit.sim.motion import (
    JERK_SETTLE,
    jerk_after,
    motion_metrics,
    roll_error,
    roll_metrics,
    world_velocities,
)
from shotkit.trajectory import Trajectory

#: The gates' figures a cinematic run is held to.
FIRST_STEP = 0.05  # m/s
HORIZON = 1.0  # deg
VISIBLE = 0.95  # visible fraction under which a frame is poor ...
POOR_SHARE = 0.05  # ... and the largest share of poor frames
#: The per-step metric ``simulate`` records for a task with a dead zone: 1 while every
#: zoned row of the task is inside it, else 0.
ZONE_INSIDE = "zone_inside:{}"


@dataclass(frozen=True)
class CheckResult:
    """One check of one shot.

    Attributes
    ----------
    name : str
        What is checked, e.g. ``visibility.visitor.min``.
    figure : float or None
        What was measured (None when it could not be).
    threshold : str
        The condition, e.g. ``>= 0.95``.
    passed : bool
    message : str
        One line: the figure against the threshold, or why it could not be measured.
    loc : tuple
        Where the condition is written in the shot file (``()``: a default).
    worst_time : float or None
        Time (s) of the worst step of a per-step check (for the worst frame).
    """

    name: str
    figure: float | None
    threshold: str
    passed: bool
    message: str
    loc: Loc = ()
    worst_time: float | None = None

    def as_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "figure": self.figure,
            "threshold": self.threshold,
            "passed": self.passed,
            "message": self.message,
            "worst_time": self.worst_time,
        }


def _fmt(x: float) -> str:
    return f"{x:.6g}"


#: Relative slack of the acceleration and jerk checks: the solver holds its rows to a
#: feasibility tolerance (``tasks.qp.PRIMAL_TOL``, 1e-9 m/s or rad/s a step), and a camera
#: held at its 180 deg/s^2 bound measured 180.0000034 ("180 > 180" failed the shot).
MOTION_RTOL = 1e-6


def _at_most(
    name: str,
    figure: float | None,
    limit: float,
    loc: Loc,
    what: str,
    rtol: float = 0.0,
    **kw: Any,
) -> CheckResult:
    if figure is None or not math.isfinite(figure):
        return CheckResult(name, None, f"<= {_fmt(limit)}", False, f"{what}: not measured", loc)
    ok = figure <= limit + rtol * abs(limit)
    rel = "<=" if ok else ">"
    return CheckResult(
        name,
        figure,
        f"<= {_fmt(limit)}",
        ok,
        f"{what} {_fmt(figure)} {rel} {_fmt(limit)}",
        loc,
        **kw,
    )


def _at_least(
    name: str, figure: float | None, limit: float, loc: Loc, what: str, **kw: Any
) -> CheckResult:
    if figure is None or not math.isfinite(figure):
        return CheckResult(name, None, f">= {_fmt(limit)}", False, f"{what}: not measured", loc)
    ok = figure >= limit
    rel = ">=" if ok else "<"
    return CheckResult(
        name,
        figure,
        f">= {_fmt(limit)}",
        ok,
        f"{what} {_fmt(figure)} {rel} {_fmt(limit)}",
        loc,
        **kw,
    )


def first_seen(frames: Array, below: float) -> int | None:
    """The index of the first frame at least ``below`` visible (None: none is).

    Parameters
    ----------
    frames : array (n,)
        A target's visible fraction (0-1) per measured frame, in time order.
    below : float
        The visible fraction (0-1) from which the target counts as in sight.
    """
    seen = np.flatnonzero(np.asarray(frames) >= below)
    return int(seen[0]) if seen.size else None


def counted_frames(frames: Array, below: float) -> Index | None:
    """The frames a ``since: seen`` visibility gate counts (None: never in sight).

    A reveal is not a loss: the frames before the first one at least ``below`` visible
    are left out from the least visible of them on (the reveal's start, its first
    occurrence); those before it, where the target was getting more hidden, count.

    Parameters
    ----------
    frames : array (n,)
        A target's visible fraction (0-1) per measured frame, in time order.
    below : float
        The visible fraction (0-1) from which the target counts as in sight.

    Returns
    -------
    array of int or None
        Indices into ``frames``: every frame but the reveal's, those from the least
        visible frame before the first one in sight (its first occurrence) up to that
        one; None when no frame is at least ``below`` visible.
    """
    f = np.asarray(frames, dtype=float)
    k0 = first_seen(f, below)
    if k0 is None:
        return None
    k = int(np.argmin(f[:k0])) if k0 > 0 else 0
    return np.concatenate([np.arange(k), np.arange(k0, f.size)])


def visibility_targets(expect: ExpectSpec | None, plan: Plan | None = None) -> list[Region]:
    """What the checks need measured (rendered segmentation): the ``expect`` block's
    targets, and with ``plan`` given, the default gates'; each once, by name."""
    spec = expect if plan is None else gates(expect, plan)[0]
    if spec is None or not spec.visibility:
        return []
    return list(unique(_region(v) for v in spec.visibility))


def _region(v: VisibilityExpect) -> Region:
    return Region(v.target.object, v.target.anchor, v.radius or 0.0)


@dataclass(frozen=True)
class DefaultGates:
    """The gates a shot is held to where its ``expect:`` says nothing.

    Attributes
    ----------
    expect : ExpectSpec
        The gates that are ``expect:`` keys.
    band : float or None
        The control's distance band (share of the set distance): every
        ``distance_error`` metric (signed ``(r - d) / d`` per step) within its source's
        band, this one when its source is not found; the gate also applies without it
        when a cost or row source has a band.
    """

    expect: ExpectSpec
    band: float | None = None


def _task_regions(plan: Plan) -> list[Region]:
    """What the primary tasks frame, once each, rendered objects only: a group's members
    each by the sphere about its anchor (the group's radius); an object one point of a
    task names, by that anchor (its pixel); an object framed by several points, another
    primitive or its origin, whole."""
    from shotkit.features.group import GroupFeature
    from shotkit.geometry.primitives import PointSet

    found_all: list[Region] = []
    add = found_all.append
    for task in plan.tasks:
        radii = task.feature.radii if isinstance(task.feature, GroupFeature) else None
        points: dict[str, list[tuple[str | None, float]]] = {}
        k = 0  # the point's index in the task's point set (a group's radii)
        for name, prim in task.source.parts:
            if not isinstance(prim, PointSet):
                points.setdefault(name, []).append((None, 0.0))
                continue
            anchors = plan.world.objects[name].anchors
            for p in prim.P:
                anchor = next((a for a, q in anchors.items() if np.array_equal(q, p)), None)
                points.setdefault(name, []).append(
                    (anchor, 0.0 if radii is None else float(radii[k]))
                )
                k += 1
        for name, found in points.items():
            if radii is not None:  # a group: every member's sphere
                for anchor, r in found:
                    add(Region(name) if anchor is None else Region(name, anchor, r))
            elif len(found) == 1 and found[0][0] is not None:
                add(Region(name, found[0][0]))
            else:
                add(Region(name))
    objects = plan.world.objects
    return [r for r in unique(found_all) if r.object in objects and objects[r.object].visible]


def _safety(plan: Plan) -> float:
    """The largest ``safety`` (m) of the shot's obstacle costs, 0 with none."""
    from shotkit.constraints.obstacles import ObstacleAvoidance

    found = [
        float(wc.cost.safety) for wc in plan.secondary if isinstance(wc.cost, ObstacleAvoidance)
    ]
    return max(found, default=0.0)


def default_gates(plan: Plan) -> DefaultGates:
    """The gates of ``plan``'s profile, from its resolved settings (README, "Default gates").

    ``paper``: :data:`~shotkit.shotfile.expect.DEFAULTS` (converged, clearance >= 0).
    ``cinematic``: the acceleration and jerk limits the control is given (jerk after
    :data:`~shotkit.sim.motion.JERK_SETTLE` s; each limit only when set, exactly: the rows
    are built inside it), chatter 0, zigzag 0, first step <= :data:`FIRST_STEP` m/s; the
    horizon within :data:`HORIZON` deg of its target unless ``horizon: free``; every task
    target (:func:`_task_regions`: the one anchor a task frames of an object, a group
    member's sphere, else the whole object) at least :data:`VISIBLE` visible in all but
    :data:`POOR_SHARE` of the frames,
    its reveal left out (``since: seen``, :func:`counted_frames`: a subject hidden at the
    start is not lost before it is revealed; one never in sight fails), but for the
    plan's ``foreground`` (an external view's over-the-shoulder character, framed at the
    edge by design);
    clearance >= the largest obstacle ``safety``; the distance band when the control sets
    one; converged only when no task object moves (a moving target is followed, not
    reached).
    """
    if plan.profile != "cinematic":
        return DefaultGates(ExpectSpec.model_validate(DEFAULTS))
    c = plan.control

    def limit(x: float | None, deg: bool = False) -> float | None:
        if x is None:
            return None
        return math.degrees(x) if deg else x

    motion = MotionExpect(
        acc_linear=limit(c.max_linear_accel),
        acc_angular=limit(c.max_angular_accel, deg=True),
        jerk_linear=limit(c.max_linear_jerk),
        jerk_angular=limit(c.max_angular_jerk, deg=True),
        chatter=0.0,
        zigzag=0.0,
        first_step=FIRST_STEP,
        jerk_after=JERK_SETTLE,
    )
    moving = any(plan.world.is_moving(o) for t in plan.tasks for o in t.source.objects)
    visibility = [
        VisibilityExpect.model_validate(
            {
                "target": reg.name,
                **({"radius": reg.radius} if reg.radius > 0 else {}),
                "below": VISIBLE,
                "share_below": POOR_SHARE,
                "since": "seen",
            }
        )
        for reg in _task_regions(plan)
        if reg.object not in plan.foreground
    ]
    spec = ExpectSpec(
        converged=None if moving else True,
        visibility=visibility or None,
        clearance=_safety(plan),
        motion=motion,
        horizon=None if c.horizon is None else HorizonExpect(max=HORIZON, after=0.0),
    )
    return DefaultGates(spec, c.distance_band)


#: The ``expect:`` keys that are gates (not ``golden`` nor ``defaults``).
_GATE_KEYS = tuple(k for k in ExpectSpec.model_fields if k not in ("golden", "defaults"))


def gates(
    expect: ExpectSpec | None, plan: Plan
) -> tuple[ExpectSpec | None, frozenset[str], float | None]:
    """What a run of ``plan`` is held to: ``expect`` merged over the default gates.

    Returns
    -------
    spec : ExpectSpec or None
        The merged gates (None: no expect and, default gates off, today's defaults).
    default : frozenset of str
        The gates of ``spec`` that are defaults, not written in the file: ``converged``,
        ``motion.acc_linear``, ``visibility.<object>``... (their checks are located at
        ``()`` and left out when they have no figure).
    band : float or None
        The control's distance band (the band gate, ``distance_band`` in ``default``,
        reads each source's own).
    """
    if expect is not None and not expect.defaults:
        return expect, frozenset(), None
    d = default_gates(plan)
    if expect is None:
        spec = d.expect
        own: set[str] = set()
    else:
        own = {k for k in expect.model_fields_set if k in _GATE_KEYS}
        spec = expect
    dflt = d.expect
    update: dict[str, Any] = {}
    default: set[str] = set()
    for key in _GATE_KEYS:
        value = getattr(dflt, key)
        if value is None:
            continue
        if key == "motion":
            mine = expect.motion if expect is not None else None
            written = set() if mine is None else mine.model_fields_set
            keep = {
                k: getattr(value, k)
                for k in MotionExpect.model_fields
                if k != "jerk_after" and k not in written and getattr(value, k) is not None
            }
            merged = (mine or MotionExpect(jerk_after=value.jerk_after)).model_copy(update=keep)
            update["motion"] = merged
            default |= {f"motion.{k}" for k in keep}
        elif key == "visibility":
            if key in own and expect is not None and expect.visibility is None:
                continue  # ``visibility: null``: no visibility gate
            mine_v = list(expect.visibility or []) if expect is not None else []
            # a file's gate on an object replaces the defaults on it and its anchors
            whole = {v.name for v in mine_v if v.target.anchor is None}
            seen = {v.name for v in mine_v}
            extra = [v for v in value if v.name not in seen and v.target.object not in whole]
            update["visibility"] = mine_v + extra
            default |= {f"visibility.{v.name}" for v in extra}
        elif key not in own:
            update[key] = value
            default.add(key)
    band = d.band if "distance" not in own else None
    if "distance" not in own and (band is not None or _band_sources(plan)):
        default.add("distance_band")
    return spec.model_copy(update=update), frozenset(default), band


def _image_rows(plan: Plan) -> tuple[Index, Array]:
    """Indices of the stacked rows that are image positions and their pixel scales."""
    idx, scale = [], []
    cam = plan.camera
    for k, label in enumerate(plan.labels()):
        row = label.rsplit(".", 1)[-1]
        if row[:1] == "x":
            idx.append(k)
            scale.append(cam.fx)
        elif row[:1] == "y":
            idx.append(k)
            scale.append(cam.fy)
    return np.array(idx, dtype=np.int64), np.array(scale, dtype=np.float64)


def _side_distance(plan: Plan, traj: Trajectory, a: Any, b: Any) -> Array:
    """Signed horizontal distance (m) of the camera to the vertical plane through the
    line a -> b, positive on its left seen from a."""
    out = np.empty(traj.n)
    for k, t in enumerate(traj.t):
        pa, pb = _point(plan, a, t), _point(plan, b, t)
        d = (pb - pa)[:2]
        n = float(np.hypot(*d))
        c = traj.T_wc[k, :2, 3] - pa[:2]
        out[k] = (d[0] * c[1] - d[1] * c[0]) / n if n > 0 else 0.0
    return out


def _point(plan: Plan, ref: Any, t: float) -> Array:
    if ref.anchor is None:
        return plan.world.pose(ref.object, t)[:3, 3]
    return plan.world.anchor(ref.object, ref.anchor, t)


def _gate_of(name: str) -> str:
    """The gate (:func:`gates`' names) a check named ``name`` belongs to."""
    parts = name.split(".")
    if parts[0] == "visibility" and len(parts) > 2:  # visibility.<target>.<figure>
        return name.rsplit(".", 1)[0]
    if parts[0] in ("motion", "visibility") and len(parts) > 1:
        return f"{parts[0]}.{parts[1]}"
    return parts[0]


def evaluate(
    expect: ExpectSpec | None, plan: Plan, traj: Trajectory, summary: dict[str, Any]
) -> list[CheckResult]:
    """The checks of ``expect`` (None: the defaults) on a measured run.

    ``expect`` merged over the default gates
    (:func:`gates`); a default gate without a figure (visibility not measured, no
    clearance metric) is left out, not failed.

    Parameters
    ----------
    expect : ExpectSpec or None
    plan : Plan
    traj : Trajectory
        The measured trajectory (visibility and clearance among its metrics).
    summary : dict
        The run's ``summary.json``.

    Returns
    -------
    list of CheckResult
        The file's keys first, then the default gates.
    """
    spec, default, band = gates(expect, plan)
    if spec is None:
        return _legacy_defaults(traj)
    checks = _checks(spec, plan, traj, summary)
    if band is not None or "distance_band" in default:
        checks += _band_checks(plan, traj, band)
    out: list[CheckResult] = []
    late: list[CheckResult] = []
    for c in checks:
        if _gate_of(c.name) not in default:
            out.append(c)
        elif c.figure is not None:
            late.append(
                CheckResult(c.name, c.figure, c.threshold, c.passed, c.message, (), c.worst_time)
            )
    return out + late


def _legacy_defaults(traj: Trajectory) -> list[CheckResult]:
    """Today's :data:`~shotkit.shotfile.expect.DEFAULTS` of a shot without ``expect:``."""
    ok = bool(traj.converged)
    out = [
        CheckResult(
            "converged", float(ok), "true", ok, "converged" if ok else "did not converge", ()
        )
    ]
    c = traj.metrics.get("clearance")
    if c is not None and np.isfinite(c).any():
        out.append(_at_least("clearance", float(np.nanmin(c)), 0.0, (), "least clearance (m)"))
    return out


def _checks(
    expect: ExpectSpec, plan: Plan, traj: Trajectory, summary: dict[str, Any]
) -> list[CheckResult]:
    """The checks of every key of ``expect``, located in the file's ``expect:``."""
    out: list[CheckResult] = []
    base: Loc = ("expect",)
    if expect.converged is not None:
        ok = bool(traj.converged) == expect.converged
        word = "converged" if traj.converged else "did not converge"
        out.append(
            CheckResult(
                "converged",
                float(traj.converged),
                str(expect.converged).lower(),
                ok,
                word
                + ("" if ok else f" (expected {'to' if expect.converged else 'not to'} converge)"),
                (*base, "converged"),
            )
        )
    if expect.final_error is not None:
        out.append(
            _at_most(
                "final_error",
                float(summary.get("final_error", math.nan)),
                expect.final_error,
                (*base, "final_error"),
                "final error",
            )
        )
    for i, v in enumerate(expect.visibility or []):
        name = v.name
        f = traj.metrics.get(f"visibility:{name}")
        loc = (*base, "visibility", i)
        frames = f[np.isfinite(f)] if f is not None else np.zeros(0)
        times = traj.t[np.isfinite(f)] if f is not None else np.zeros(0)
        if v.since == "seen" and frames.size:
            keep = counted_frames(frames, v.below)
            if keep is None:  # never in sight: every frame is poor
                out.append(
                    CheckResult(
                        f"visibility.{name}.share_below"
                        if v.share_below is not None
                        else f"visibility.{name}.min",
                        float(frames.max()),
                        f">= {_fmt(v.below)} on some frame",
                        False,
                        f"{name} never {_fmt(v.below)} visible (at most {_fmt(frames.max())})",
                        (*loc, "since"),
                        worst_time=float(times[int(np.argmin(frames))]),
                    )
                )
                continue
            frames, times = frames[keep], times[keep]
        if v.min is not None:
            if frames.size == 0:
                out.append(
                    CheckResult(
                        f"visibility.{name}.min",
                        None,
                        f">= {_fmt(v.min)}",
                        False,
                        f"visibility of {name}: not measured",
                        (*loc, "min"),
                    )
                )
            else:
                k = int(np.argmin(frames))
                out.append(
                    _at_least(
                        f"visibility.{name}.min",
                        float(frames[k]),
                        v.min,
                        (*loc, "min"),
                        f"least visible fraction of {name}",
                        worst_time=float(times[k]),
                    )
                )
        if v.share_below is not None:
            share = float(np.mean(frames < v.below)) if frames.size else None
            worst = float(times[int(np.argmin(frames))]) if frames.size else None
            out.append(
                _at_most(
                    f"visibility.{name}.share_below",
                    share,
                    v.share_below,
                    (*loc, "share_below"),
                    f"share of frames with {name} under {_fmt(v.below)} visible",
                    worst_time=worst,
                )
            )
    if expect.clearance is not None:
        c = traj.metrics.get("clearance")
        fig = float(np.nanmin(c)) if c is not None and np.isfinite(c).any() else None
        worst = float(traj.t[int(np.nanargmin(c))]) if fig is not None and c is not None else None
        out.append(
            _at_least(
                "clearance",
                fig,
                expect.clearance,
                (*base, "clearance"),
                "least clearance (m)",
                worst_time=worst,
            )
        )
    if expect.framing is not None:
        fr = expect.framing
        idx, scale = _image_rows(plan)
        after = traj.t >= fr.after
        loc = (*base, "framing")
        if idx.size == 0 or not after.any():
            out.append(
                CheckResult(
                    "framing",
                    None,
                    "",
                    False,
                    "framing: the task has no image rows after the settle time",
                    loc,
                )
            )
        else:
            px = np.abs(traj.e[:, idx]) * scale  # (n, m) pixels
            worst_step = np.flatnonzero(after)[int(np.argmax(px[after].max(axis=1)))]
            worst = float(px[after].max())
            if fr.px is not None:
                out.append(
                    _at_most(
                        "framing.px",
                        worst,
                        fr.px,
                        (*loc, "px"),
                        f"largest image error after {_fmt(fr.after)} s (px)",
                        worst_time=float(traj.t[worst_step]),
                    )
                )
            else:
                assert fr.fraction is not None
                frac = worst / plan.camera.width
                out.append(
                    _at_most(
                        "framing.fraction",
                        frac,
                        fr.fraction,
                        (*loc, "fraction"),
                        f"largest image error after {_fmt(fr.after)} s (frame widths)",
                        worst_time=float(traj.t[worst_step]),
                    )
                )
    if expect.motion is not None:
        mo = summary.get("motion") or {}
        loc = (*base, "motion")
        spec = expect.motion
        per_step: dict[str, Array] | None = None
        for key in ("acc_linear", "acc_angular", "jerk_linear", "jerk_angular"):
            limit = getattr(spec, key)
            if limit is None:
                continue
            units = mo.get("units", {}).get(key, "")
            what = f"largest {key.replace('_', ' ')}"
            if key.startswith("jerk"):
                jerk = traj.metrics.get(key)
                if jerk is None:
                    per_step = motion_metrics(traj) if per_step is None else per_step
                    jerk = per_step[key]
                fig = jerk_after(jerk, traj.t, spec.jerk_after)
                if spec.jerk_after > 0:
                    what += f" after {_fmt(spec.jerk_after)} s"
            else:
                fig = (mo.get(key) or {}).get("max")
            out.append(
                _at_most(f"motion.{key}", fig, limit, (*loc, key), f"{what} ({units})", MOTION_RTOL)
            )
        if spec.chatter is not None:
            fig = (mo.get("chatter") or {}).get("per_s")
            out.append(
                _at_most(
                    "motion.chatter", fig, spec.chatter, (*loc, "chatter"), "chatter (reversals/s)"
                )
            )
        if spec.zigzag is not None:
            z = mo.get("zigzag") or {}
            fig = float(z["linear"] + z["angular"]) if z else None
            out.append(
                _at_most("motion.zigzag", fig, spec.zigzag, (*loc, "zigzag"), "zigzag (steps)")
            )
        if spec.speed is not None:
            lin, _ = world_velocities(traj)
            sp = np.linalg.norm(lin, axis=1) if lin.size else np.zeros(1)
            out.append(
                _at_most(
                    "motion.speed",
                    float(sp.max()),
                    spec.speed,
                    (*loc, "speed"),
                    "largest camera speed (m/s)",
                    worst_time=float(traj.t[int(np.argmax(sp))]),
                )
            )
        if spec.first_step is not None:
            fig = (mo.get("first_step_speed") or {}).get("linear")
            out.append(
                _at_most(
                    "motion.first_step",
                    fig,
                    spec.first_step,
                    (*loc, "first_step"),
                    "first-step speed (m/s)",
                )
            )
    for i, d in enumerate(expect.distance or []):
        after = traj.t >= d.after
        loc = (*base, "distance", i)
        pts = np.array([_point(plan, d.target, t) for t in traj.t])
        dist = np.linalg.norm(traj.T_wc[:, :3, 3] - pts, axis=1)[after]
        times = traj.t[after]
        name = f"distance.{d.target}"
        lo, hi = d.range
        if dist.size == 0:
            out.append(
                CheckResult(
                    name,
                    None,
                    f"in [{_fmt(lo)}, {_fmt(hi)}]",
                    False,
                    f"distance to {d.target}: no step after the settle time",
                    loc,
                )
            )
            continue
        k_lo, k_hi = int(np.argmin(dist)), int(np.argmax(dist))
        ok = bool(dist[k_lo] >= lo and dist[k_hi] <= hi)
        bad = k_lo if dist[k_lo] < lo else k_hi
        out.append(
            CheckResult(
                name,
                float(dist[bad] if not ok else dist[k_hi]),
                f"in [{_fmt(lo)}, {_fmt(hi)}]",
                ok,
                f"distance to {d.target} {_fmt(float(dist[k_lo]))}-{_fmt(float(dist[k_hi]))} m"
                + ("" if ok else f", outside [{_fmt(lo)}, {_fmt(hi)}]"),
                (*loc, "range"),
                float(times[bad]),
            )
        )
    if expect.horizon is not None:
        out.append(_horizon_check(expect.horizon, plan, traj, (*base, "horizon")))
    if expect.hold is not None:
        out.extend(_hold_checks(expect.hold, traj, (*base, "hold")))
    if expect.side is not None:
        a, b = expect.side.line
        sd = _side_distance(plan, traj, a, b)
        signed = sd if expect.side.side == "left" else -sd
        k = int(np.argmin(signed))
        out.append(
            _at_least(
                "side",
                float(signed[k]),
                0.0,
                (*base, "side"),
                f"least distance (m) on the {expect.side.side} of {a}-{b}",
                worst_time=float(traj.t[k]),
            )
        )
    return out


def _horizon_check(h: HorizonExpect, plan: Plan, traj: Trajectory, loc: Loc) -> CheckResult:
    """``|wrap(roll - target)| <= max`` (deg) from ``after`` on, once the roll first came
    within ``max`` (the target: ``control.horizon``, 0 when free)."""
    target = 0.0 if plan.control.horizon is None else math.degrees(plan.control.horizon)
    err = roll_error(roll_metrics(traj), target)
    cond = f"<= {_fmt(h.max)}"
    after = np.flatnonzero(traj.t >= h.after - 1e-9)
    if after.size == 0:
        return CheckResult(
            "horizon", None, cond, False, "horizon: no step after the settle time", loc
        )
    inside = after[err[after] <= h.max]
    if inside.size == 0:
        k = int(after[np.argmin(err[after])])
        return CheckResult(
            "horizon",
            float(err[k]),
            cond,
            False,
            f"the roll never came within {_fmt(h.max)} deg of {_fmt(target)} deg"
            f" (closest {_fmt(float(err[k]))} deg)",
            loc,
            float(traj.t[k]),
        )
    steps = np.arange(int(inside[0]), traj.n)
    k = int(steps[np.argmax(err[steps])])
    return _at_most(
        "horizon",
        float(err[k]),
        h.max,
        loc,
        f"largest roll off {_fmt(target)} deg once level (deg)",
        worst_time=float(traj.t[k]),
    )


def held_steps(inside: Array, dt: float, after: float) -> Index:
    """Steps (bool (n,)) at which ``inside`` (n,) has been true for at least ``after`` s
    (``round(after / dt)`` steps before, and this one)."""
    flag = np.asarray(inside, dtype=np.float64) > 0.5
    need = round(after / dt)
    run = np.zeros(flag.shape[0], dtype=np.int64)
    count = 0
    for k, f in enumerate(flag):
        count = count + 1 if f else 0
        run[k] = count
    return run > need


def _hold_checks(h: Any, traj: Trajectory, loc: Loc) -> list[CheckResult]:
    """The camera's speed (m/s) and turn rate (deg/s) over the steps its subject has been
    inside the task's dead zone for ``after`` s (``zone_inside:<task>``)."""
    inside = traj.metrics.get(ZONE_INSIDE.format(h.task))
    names = ("hold.speed", "hold.angular")
    if inside is None:
        why = f"hold: task {h.task!r} has no dead zone (zone.dead) to hold in"
        return [CheckResult(n, None, "", False, why, (*loc, "task")) for n in names]
    held = held_steps(inside, traj.dt, h.after)[:-1]  # the last step has no motion
    lin, ang = world_velocities(traj)
    out = []
    for name, v, limit, key, what in (
        (names[0], np.linalg.norm(lin, axis=1), h.speed, "speed", "camera speed (m/s)"),
        (
            names[1],
            np.degrees(np.linalg.norm(ang, axis=1)),
            h.angular,
            "angular",
            "turn rate (deg/s)",
        ),
    ):
        if not held.any():
            out.append(
                CheckResult(
                    name,
                    0.0,
                    f"<= {_fmt(limit)}",
                    True,
                    f"{h.task} was never inside its dead zone for {_fmt(h.after)} s: nothing held",
                    (*loc, key),
                )
            )
            continue
        idx = np.flatnonzero(held)
        k = int(idx[np.argmax(v[idx])])
        out.append(
            _at_most(
                name,
                float(v[k]),
                limit,
                (*loc, key),
                f"largest {what} while {h.task} is held",
                worst_time=float(traj.t[k]),
            )
        )
    return out


def _band_sources(plan: Plan) -> dict[str, tuple[float, bool]]:
    """The distance bands of the plan's costs and row sources, by name: ``(band,
    near_only)`` (a share of the set distance; ``near_only``: only the floor)."""
    out: dict[str, tuple[float, bool]] = {}
    for source in (*(wc.cost for wc in plan.secondary), *plan.rows):
        band = getattr(source, "band", None)
        if band is not None and getattr(source, "distance", None) is not None:  # not a roll's
            name = str(getattr(source, "name", type(source).__name__))
            out[name] = (float(band), bool(getattr(source, "near_only", False)))
    return out


def _band_checks(plan: Plan, traj: Trajectory, band: float | None) -> list[CheckResult]:
    """Every ``distance_error`` metric (signed ``(r - d) / d``) within its source's band
    (``near_only``: only ``>= -band``), or ``band`` (the control's) when the source is not
    found, from the first step inside the band on; none without a band."""
    sources = _band_sources(plan)
    out = []
    for key in sorted(traj.metrics):
        if key != "distance_error" and not key.endswith(".distance_error"):
            continue
        owner = key.removesuffix(".distance_error") if key != "distance_error" else None
        if owner is None and len(sources) == 1:
            b, near = next(iter(sources.values()))
        elif owner is not None and owner in sources:
            b, near = sources[owner]
        elif band is not None:
            b, near = band, False
        else:
            continue
        err = np.asarray(traj.metrics[key], dtype=np.float64)
        a = np.maximum(-err, 0.0) if near else np.abs(err)
        if not np.isfinite(a).any():
            continue
        # a start outside the band is brought into it (at the comfort limits): the band
        # holds from the first step inside it on, as the horizon from its first level step
        inside = np.flatnonzero(a <= b)
        if inside.size == 0:
            k = int(np.nanargmin(a))
            out.append(
                CheckResult(
                    f"distance_band.{key}",
                    float(a[k]),
                    f"<= {_fmt(b)}",
                    False,
                    f"{key} never came within the band of {_fmt(b)} (closest {_fmt(float(a[k]))})",
                    (),
                    float(traj.t[k]),
                )
            )
            continue
        a = np.where(np.arange(a.size) >= inside[0], a, 0.0)
        k = int(np.nanargmax(a))
        what = "closest approach" if near else "largest distance error"
        out.append(
            _at_most(
                f"distance_band.{key}",
                float(a[k]),
                b,
                (),
                f"{what} {key} (share of the set distance)",
                worst_time=float(traj.t[k]),
            )
        )
    return out


#: Units of the gates' figures in ``render``'s warning line, by gate.
_UNITS = {
    "motion.acc_linear": " m/s^2",
    "motion.acc_angular": " deg/s^2",
    "motion.jerk_linear": " m/s^3",
    "motion.jerk_angular": " deg/s^3",
    "motion.chatter": "/s",
    "motion.zigzag": " steps",
    "motion.first_step": " m/s",
    "motion.speed": " m/s",
    "horizon": " deg",
    "clearance": " m",
    "hold": "",
}


def gate_label(c: CheckResult) -> str:
    """``jerk_linear (41.2 > 20 m/s^3)``: a failed check in a few words (``render``)."""
    name = c.name.removeprefix("motion.")
    if c.figure is None:
        return f"{name} (not measured)"
    if c.threshold in ("true", "false"):
        return f"{name} ({'no' if c.threshold == 'true' else 'yes'})"
    op, _, limit = c.threshold.partition(" ")
    rel = {"<=": ">", ">=": "<"}.get(op)
    units = _UNITS.get(_gate_of(c.name), _UNITS.get(c.name.split(".")[0], ""))
    try:
        bound = float(limit)
    except ValueError:
        rel = None
    if rel is None:  # a range (distance), or no threshold
        return f"{name} ({c.figure:.3g}{units}, not {c.threshold})".replace(", not )", ")")
    return f"{name} ({c.figure:.3g} {rel} {bound:.3g}{units})"


def gate_warning(
    expect: ExpectSpec | None, plan: Plan, traj: Trajectory, summary: dict[str, Any]
) -> str | None:
    """``fails gates jerk_linear (41.2 > 20 m/s^3), horizon (3.1 > 1 deg)``: the gates of a
    run (:func:`evaluate`) it fails among those it has a figure for; None when it fails
    none."""
    failed = [
        c for c in evaluate(expect, plan, traj, summary) if not c.passed and c.figure is not None
    ]
    if not failed:
        return None
    return "fails gates " + ", ".join(gate_label(c) for c in failed)
