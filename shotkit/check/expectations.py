"""The checks of a shot's ``expect:`` (or of the defaults), on a measured run.

Every shot is held to its profile's default gates
(:func:`default_gates`): a ``paper`` shot to :data:`~shotkit.shotfile.expect.DEFAULTS`,
a ``cinematic`` one to the motion limits it is given, a level horizon, its task targets
in sight, its clearance and distance band (README, "Default gates"). An ``expect:`` key
replaces the default gate of the same name (``motion`` and ``visibility`` key by key:
``motion.acc_linear``, one target's ``visibility``) and the other defaults still apply;
``expect: {defaults: false}`` keeps only what the file writes.

Each key is evaluated by its check (``shotkit.shotfile.expect.CHECKS``: the built-ins in
``check/checks/<key>.py``, and the plug-ins'), in the registry's order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from shotkit.check.checks.common import CheckResult, at_least, at_most, fmt, when
from shotkit.check.checks.hold import ZONE_INSIDE, held_steps
from shotkit.check.checks.motion import MOTION_RTOL
from shotkit.check.checks.visibility import counted_frames, first_seen
from shotkit.compile.plan import Plan
from shotkit.constraints.obstacles import ObstacleAvoidance
from shotkit.features.group import GroupFeature
from shotkit.geometry.primitives import PointSet
from shotkit.scene.regions import Region, unique
from shotkit.shotfile.expect import (
    CHECKS,
    DEFAULTS,
    ExpectSpec,
    HorizonExpect,
    MotionExpect,
    VisibilityExpect,
)
from shotkit.sim.motion import JERK_SETTLE
from shotkit.trajectory import Trajectory

__all__ = [
    "FIRST_STEP",
    "HORIZON",
    "MOTION_RTOL",
    "POOR_SHARE",
    "VISIBLE",
    "ZONE_INSIDE",
    "CheckResult",
    "DefaultGates",
    "counted_frames",
    "default_gates",
    "evaluate",
    "first_seen",
    "gate_label",
    "gate_warning",
    "gates",
    "held_steps",
    "visibility_targets",
]

#: The gates' figures a cinematic run is held to.
FIRST_STEP = 0.05  # m/s
HORIZON = 1.0  # deg
VISIBLE = 0.95  # visible fraction under which a frame is poor ...
POOR_SHARE = 0.05  # ... and the largest share of poor frames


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
    reached). A measured camera (``plan.camera_path``) has no task and did not start from
    rest: neither converged nor the first step is a default gate.
    """
    if plan.profile != "cinematic":
        return DefaultGates(ExpectSpec.model_validate(DEFAULTS))
    c = plan.control

    def limit(x: float | None, deg: bool = False) -> float | None:
        if x is None:
            return None
        return math.degrees(x) if deg else x

    measured = plan.camera_path is not None  # a camera made elsewhere: no start from rest
    motion = MotionExpect(
        acc_linear=limit(c.max_linear_accel),
        acc_angular=limit(c.max_angular_accel, deg=True),
        jerk_linear=limit(c.max_linear_jerk),
        jerk_angular=limit(c.max_angular_jerk, deg=True),
        chatter=0.0,
        zigzag=0.0,
        first_step=None if measured else FIRST_STEP,
        jerk_after=JERK_SETTLE,
    )
    moving = measured or any(plan.world.is_moving(o) for t in plan.tasks for o in t.source.objects)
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
    spec = ExpectSpec.model_validate(
        {
            "converged": None if moving else True,
            "visibility": visibility or None,
            "clearance": _safety(plan),
            "motion": motion,
            "horizon": None if c.horizon is None else HorizonExpect(max=HORIZON, after=0.0),
        }
    )
    return DefaultGates(spec, c.distance_band)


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
    keys = tuple(check.key for check in CHECKS)  # the gates: every key but golden, defaults
    if expect is None:
        spec = d.expect
        own: set[str] = set()
    else:
        own = {k for k in expect.model_fields_set if k in keys}
        spec = expect
    dflt = d.expect
    update: dict[str, Any] = {}
    default: set[str] = set()
    for key in keys:
        value = getattr(dflt, key, None)  # the default gates have built-in keys only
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
        out.append(at_least("clearance", float(np.nanmin(c)), 0.0, (), "least clearance (m)"))
    return out


def _checks(
    expect: ExpectSpec, plan: Plan, traj: Trajectory, summary: dict[str, Any]
) -> list[CheckResult]:
    """The checks of every key of ``expect`` (:data:`~shotkit.shotfile.expect.CHECKS`, in
    its order), located in the file's ``expect:``."""
    out: list[CheckResult] = []
    for check in CHECKS:
        value = getattr(expect, check.key, None)  # None: not written (or not a key of this model)
        if value is not None:
            out += check.function()(value, plan, traj, summary, ("expect", check.key))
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
                    f"<= {fmt(b)}",
                    False,
                    f"{key} never came within the band of {fmt(b)} (closest"
                    f" {fmt(float(a[k]))}{when(float(traj.t[k]))})",
                    (),
                    float(traj.t[k]),
                )
            )
            continue
        a = np.where(np.arange(a.size) >= inside[0], a, 0.0)
        k = int(np.nanargmax(a))
        what = "closest approach" if near else "largest distance error"
        out.append(
            at_most(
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
    at = when(c.worst_time)
    if rel is None:  # a range (distance), or no threshold
        return f"{name} ({c.figure:.3g}{units}, not {c.threshold}{at})".replace(", not )", ")")
    return f"{name} ({c.figure:.3g} {rel} {bound:.3g}{units}{at})"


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
