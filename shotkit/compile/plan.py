"""The compiled shot: everything the simulation needs, nothing it must look up.

A Plan is pure data (numpy arrays, frozen dataclasses); it can be built by hand in
tests, by ``compile_shot`` from a validated shot file, or by the benchmarks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

import numpy as np

from shotkit.camera.lens import Lens
from shotkit.camera.shake import Shake
from shotkit.features.base import Feature
from shotkit.geometry.camerapath import CameraPath
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array, FeatureVec, Pose
from shotkit.scene.world import Source, World
from shotkit.shotfile.profiles import ControlKey
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.qp import InequalitySource
from shotkit.tasks.ramp import DesiredRamp
from shotkit.tasks.secondary import WeightedCost
from shotkit.tasks.zones import Zones


@dataclass(frozen=True)
class FeatureTask:
    """One block of rows of the primary task.

    Attributes
    ----------
    name : str
        Label of the block (``target``, ``tower.line``...), used in trajectory columns.
    feature : Feature
        The visual feature (measure / interaction / error).
    source : Source
        Where its primitive is in the scene.
    s_star : (k,)
        Desired feature values.
    depth_star : array or None
        3-D information at the desired features, for the ``desired``/``mean``
        interaction modes (None when only ``current`` is possible).
    rows : tuple[int, ...] or None
        Row selection within the feature (None: all rows).
    zones : Zones or None
        Screen-space zones of the (selected) rows (``shotkit.tasks.zones``).
    limits : object or None
        The task's own hard rows for the ``qp`` solver, with a method
        ``rows(T_cw, prim, drift) -> (G, upper)`` (group framing: every target in frame).
    ramp : DesiredRamp or None
        Time-varying desired features (a beat's change, ``shotkit.tasks.ramp``): ``s*(t)``
        goes from ``ramp.s_from`` to ``ramp.s_to`` (which is ``s_star``) and its rate is
        fed forward; None: ``s_star`` holds for the whole run.
    kind : str or None
        The ``kind`` the shot file wrote (``points`` for a feature of kind ``point``);
        None: the feature's own.
    """

    name: str
    feature: Feature
    source: Source
    s_star: FeatureVec
    depth_star: Array | None = None
    rows: tuple[int, ...] | None = None
    zones: Zones | None = None
    limits: Any = None
    ramp: DesiredRamp | None = None
    kind: str | None = None

    @property
    def dim(self) -> int:
        return self.feature.dim if self.rows is None else len(self.rows)

    def desired_at(self, t: float) -> tuple[FeatureVec, Array | None]:
        """``(s*(t), ds*/dt)`` of the whole feature (k,) at time ``t`` (s): ``s_star``
        and None without a ramp (or outside it, where the rate is None)."""
        if self.ramp is None:
            return self.s_star, None
        return self.ramp.at(t)


@dataclass(frozen=True)
class BeatRegion:
    """A region of the world a beat's subject enters or leaves: an axis-aligned box or a
    sphere (world frame, m).

    Attributes
    ----------
    kind : {"box", "sphere"}
    center : (3,)
        Its centre (m).
    half : (3,)
        A box's half extents (m); a sphere's radius in every entry.
    """

    kind: Literal["box", "sphere"]
    center: Array
    half: Array

    def contains(self, p: Array) -> bool:
        """Whether the point ``p`` (3,) (world, m) is inside (the boundary counts)."""
        d = np.asarray(p, dtype=np.float64) - self.center
        if self.kind == "sphere":
            return float(d @ d) <= float(self.half[0]) ** 2
        return bool(np.all(np.abs(d) <= self.half))


#: What starts a beat: a time, a subject entering or leaving a region, or becoming
#: visible or hidden.
TriggerKind = Literal["at", "enters", "leaves", "visible", "hidden"]


@dataclass(frozen=True)
class BeatTrigger:
    """When a beat fires.

    Attributes
    ----------
    kind : {"at", "enters", "leaves", "visible", "hidden"}
        ``at``: the first step at or after ``time``. The others are edges, tested at
        every step once the beats before have fired: the first step at which the
        subject is inside ``region`` (``enters``), outside it (``leaves``), visible or
        hidden, when it was not at the step before (a condition already true when the
        beat's turn comes waits for it to turn false and true again).
    time : float
        ``at``'s time (s).
    subject : str or None
        The object (events).
    anchor : str or None
        Its anchor whose position counts (None: the object's origin).
    region : BeatRegion or None
        ``enters`` / ``leaves``'s region.
    """

    kind: TriggerKind
    time: float = 0.0
    subject: str | None = None
    anchor: str | None = None
    region: BeatRegion | None = None


@dataclass(frozen=True)
class Beat:
    """A change of a shot's task at a time or an event (issue 26; docs/beats.md).

    Attributes
    ----------
    name : str
        For messages and the trajectory's ``beat`` metric's legend.
    trigger : BeatTrigger
    over : float or None
        The ramp's duration (s): the desired features move from where they are to the
        new values over it (``shotkit.tasks.ramp``); None: timed when the beat fires to
        the camera's estimated move (``tasks.ramp.ramp_time``).
    desired : tuple of (str, (k,))
        New desired features (the whole feature vector) of tasks in force, by name.
    tasks : tuple of FeatureTask or None
        A new task stack (each ``s_star`` its final desired), whose desired features
        ramp from what they measure at the beat; None: the stack in force is kept.
    levels : tuple of tuple of int
        The new stack's priority levels (``Plan.levels``; empty: one level).
    """

    name: str
    trigger: BeatTrigger
    over: float | None
    desired: tuple[tuple[str, FeatureVec], ...] = ()
    tasks: tuple[FeatureTask, ...] | None = None
    levels: tuple[tuple[int, ...], ...] = ()


@dataclass(frozen=True)
class StopSettings:
    """When the simulation ends.

    Attributes
    ----------
    duration : float
        Longest simulated time (s).
    error_below : float or None
        Stop early once ``||e|| < error_below`` (None: always run the whole duration).
    converged_below : float
        ``||e||`` under which the shot counts as converged in the summary; a run that
        ``error_below`` stopped also counts as converged (the task met its stop test).
        Converged says the task was reached, not that the camera moved well: the
        motion figures (``summary.json``'s ``motion``) say that.
    """

    duration: float
    error_below: float | None = None
    converged_below: float = 1e-3


@dataclass(frozen=True)
class Plan:
    """A compiled shot.

    Attributes
    ----------
    name : str
    camera : PinholeCamera
    T_wc0 : Pose (4, 4)
        Initial camera pose in the world.
    dt : float
        Control step (s).
    fps : float
        Output frame rate (frames per second).
    world : World
    tasks : tuple[FeatureTask, ...]
        The primary task, stacked in this order.
    control : ControlSettings
    secondary : tuple[WeightedCost, ...]
    rows : tuple[InequalitySource, ...]
        Row sources that are not costs (no gradient, no cost column): the ``qp`` solver
        gets their ``inequalities(ctx)`` at every step, and their ``metrics(ctx)`` (if
        any) become per-step metrics under their ``name``. The compiler builds them from
        the control settings (``control.horizon``) and from ``rows_only`` entries.
    stop : StopSettings
    metadata : dict
        Free-form facts carried to the summary (source file, scene file...).
    levels : tuple of tuple of int
        Priority levels of the primary task for the ``qp`` solver: indices into
        ``tasks``, highest priority first, each task on exactly one level. Empty: all
        tasks on one level (the ``projection`` solver always stacks them all).
    lens : Lens or None
        The physical lens the camera was given (``camera`` is its pinhole model);
        recorded in the outputs, never read by the loop.
    shake : Shake or None
        Handheld shake of the rendered camera only: the loop never reads it.
    control_keys : tuple of ControlKey
        The shot's resolved ``control`` keys in file units, with where each came from
        (profile, move or shot): what ``shotkit compile`` prints; the loop reads
        ``control``.
    foreground : tuple of str
        Task objects framed at the frame's edge by design, partly out of it (an
        ``external_view``'s over-the-shoulder ``other``): the cinematic default gate does
        not hold them to being in sight (README, "Default gates"); the loop never reads it.
    beats : tuple of Beat
        Changes of the task at times or events, in the order they fire (each waits for
        the one before); empty: the task holds for the whole shot.
    camera_path : CameraPath or None
        A camera made elsewhere (``camera_path:``, read by ``shotkit.footage``): the shot
        is this path sampled at the control steps, not simulated (``api.simulate``);
        None: simulated.
    """

    name: str
    camera: PinholeCamera
    T_wc0: Pose
    dt: float
    world: World
    tasks: tuple[FeatureTask, ...]
    control: ControlSettings
    stop: StopSettings
    fps: float = 25.0
    secondary: tuple[WeightedCost, ...] = ()
    rows: tuple[InequalitySource, ...] = ()
    metadata: dict[str, str] = field(default_factory=dict)
    levels: tuple[tuple[int, ...], ...] = ()
    lens: Lens | None = None
    shake: Shake | None = None
    control_keys: tuple[ControlKey, ...] = ()
    foreground: tuple[str, ...] = ()
    beats: tuple[Beat, ...] = ()
    camera_path: CameraPath | None = None

    @property
    def profile(self) -> str:
        """The control profile the shot resolved (``cinematic`` when not recorded)."""
        keys = {k.key: k.value for k in self.control_keys}
        return str(keys.get("profile", "cinematic"))

    @property
    def dim(self) -> int:
        return sum(t.dim for t in self.tasks)

    @cached_property
    def has_zones(self) -> bool:
        """Some task has screen-space zones (its errors are shaped)."""
        return any(t.zones is not None for t in self.tasks)

    @property
    def n_steps(self) -> int:
        """Number of control steps to cover the duration."""
        return int(np.ceil(self.stop.duration / self.dt - 1e-9))

    def labels(self) -> list[str]:
        """One label per primary-task row: ``<task>.<row>``."""
        out: list[str] = []
        for task in self.tasks:
            names = task.feature.labels
            rows = range(len(names)) if task.rows is None else task.rows
            out.extend(f"{task.name}.{names[r]}" for r in rows)
        return out

    def level_rows(self) -> list[np.ndarray]:
        """Rows of the stacked primary task (``e``, ``L``) on each priority level.

        Returns
        -------
        list of (k_j,) int arrays
            One per level of ``levels`` (one holding every row when ``levels`` is
            empty), highest priority first.

        Raises
        ------
        ValueError
            ``levels`` does not put every task on exactly one level.
        """
        if not self.levels:
            return [np.arange(self.dim)]
        flat = sorted(i for lv in self.levels for i in lv)
        if flat != list(range(len(self.tasks))) or any(not lv for lv in self.levels):
            raise ValueError("levels must put every task on exactly one non-empty level")
        starts = np.cumsum([0] + [t.dim for t in self.tasks])
        return [
            np.concatenate([np.arange(starts[i], starts[i + 1]) for i in lv]) for lv in self.levels
        ]
