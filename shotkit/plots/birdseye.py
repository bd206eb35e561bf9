"""Bird's-eye views: the camera path over the scene seen from above (world x right, y up).

The camera centre is ``T_wc[:, :3, 3]`` and its viewing direction ``T_wc[:, :3, 2]``
(camera z forward); the arrows show that unit direction projected on the ground plane,
so a camera looking straight down has a short arrow. Objects are drawn from their
``ObjectTrack``: the footprint at t = 0 filled with the object's colour, and for a
moving object its path as a dashed line ending with an arrow head. The view of one run
(``birdseye_figure``) colours the camera's path, its arrows and every moving object's
path by time (one colour bar, ``TIME_CMAP``), so that an out-and-back move or two
walkers crossing read in order; it names the moving objects at their start (and the
others, when there are few).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.cm import ScalarMappable
from matplotlib.collections import LineCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import FancyArrowPatch, Patch, Polygon

from shotkit.geometry.types import Array, Index
from shotkit.plots._base import (
    DPI,
    SIZE_MAP,
    finite_rows,
    new_figure,
    palette,
    style,
    write_figure,
)
from shotkit.trajectory import ObjectTrack, Trajectory

if TYPE_CHECKING:  # matplotlib.typing exists from matplotlib 3.8
    from matplotlib.typing import ColorType

_ARROW_FRACTION = 0.07  # arrow length as a fraction of the scene's larger extent
_PAD_FRACTION = 0.06
_MIN_SPAN = 1.0  # m, extent of a scene that is a single point
_MAX_OBJECT_LEGEND = 10
_MAX_LABELS = 10  # static objects are named on the map up to this many
TIME_CMAP = "viridis"  # the single-run view colours the camera and the walkers by time


# --------------------------------------------------------------------------- helpers
def _rgba(color: Sequence[float]) -> tuple[float, float, float, float]:
    c = np.clip(np.asarray(color, dtype=np.float64).ravel(), 0.0, 1.0)
    if c.size == 3:
        c = np.append(c, 1.0)
    if c.size != 4:
        return (0.5, 0.5, 0.5, 1.0)
    return (float(c[0]), float(c[1]), float(c[2]), float(c[3]))


def _edge(color: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    r, g, b, _ = color
    return (0.6 * r, 0.6 * g, 0.6 * b, 1.0)


def _xy(a: Array) -> Array:
    """The (x, y) columns of an (n, >=2) array, finite rows only; (0, 2) if none."""
    a = np.asarray(a, dtype=np.float64)
    if a.size == 0 or a.ndim != 2 or a.shape[1] < 2:
        return np.zeros((0, 2))
    return finite_rows(a[:, :2])


def _scene_points(traj: Trajectory, objects: bool = True) -> list[Array]:
    pts = [_xy(traj.positions)]
    if objects:
        for obj in traj.objects.values():
            if obj.ground:  # a floor is a backdrop: the view fits what stands on it
                continue
            pts.append(_xy(obj.footprint))
            pts.append(_xy(obj.path))
        pts.append(_xy(traj.lights))
    return pts


def _bounds(points: Sequence[Array]) -> tuple[Array, Array]:
    """Lower and upper (x, y) corners of a set of point arrays (a unit box if empty)."""
    allp = np.vstack([p for p in points if p.size] or [np.zeros((1, 2))])
    lo, hi = allp.min(0), allp.max(0)
    return lo, hi


def _arrow_length(lo: Array, hi: Array) -> float:
    span = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    return _ARROW_FRACTION * (span if span > 1e-9 else _MIN_SPAN)


def _arrow_indices(n: int, n_arrows: int) -> Index:
    if n == 0 or n_arrows <= 0:
        return np.zeros(0, dtype=np.int64)
    return np.unique(np.round(np.linspace(0, n - 1, min(n_arrows, n))).astype(np.int64))


def _view_arrows(traj: Trajectory, n_arrows: int, length: float) -> tuple[Array, Array, Array]:
    """Bases (k, 2), vectors (k, 2) and times (k,) s of the viewing-direction arrows."""
    idx = _arrow_indices(traj.n, n_arrows)
    if idx.size == 0:
        return np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0)
    T = np.asarray(traj.T_wc, dtype=np.float64)[idx]
    base = T[:, :2, 3]
    d = T[:, :2, 2] * length
    ok = np.all(np.isfinite(base), 1) & np.all(np.isfinite(d), 1)
    return base[ok], d[ok], np.asarray(traj.t, dtype=np.float64)[idx][ok]


def _set_limits(
    ax: Axes, points: Sequence[Array], limits: tuple[float, float, float, float] | None
) -> None:
    """Autoscale to cover ``points`` (arrow tips included) with a margin, equal aspect.

    The limits stay automatic (data limits are widened instead of fixed) so that the
    equal aspect ratio can extend them to fill the axes box. ``limits`` (xmin, xmax,
    ymin, ymax) replaces the points (to zoom in on a large scene).
    """
    if limits is not None:
        x0, x1, y0, y1 = (float(v) for v in limits)
        ax.set_autoscale_on(False)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        return
    lo, hi = _bounds(points)
    span = hi - lo
    if float(span.max()) <= 1e-9:  # a single point: a box of _MIN_SPAN around it
        lo, hi = lo - 0.5 * _MIN_SPAN, hi + 0.5 * _MIN_SPAN
    ax.update_datalim(np.array([lo, hi]))
    ax.margins(_PAD_FRACTION)
    ax.autoscale_view()
    ax.set_aspect("equal", adjustable="datalim")


def _end_arrow(ax: Axes, path: Array, color: ColorType, min_len: float) -> None:
    """An arrow head at the end of a path, pointing along its last stretch."""
    if path.shape[0] < 2:
        return
    end = path[-1]
    dist = np.linalg.norm(path - end, axis=1)
    far = np.nonzero(dist >= min_len)[0]
    if far.size:
        start = path[far[-1]]
    elif dist.max() > 1e-12:
        start = path[int(np.argmax(dist))]
    else:
        return
    ax.add_patch(
        FancyArrowPatch(
            tuple(start),
            tuple(end),
            arrowstyle="-|>",
            mutation_scale=16,
            color=color,
            lw=0.0,
            shrinkA=0.0,
            shrinkB=0.0,
            zorder=4,
        )
    )


def _time_line(
    ax: Axes, xy: Array, t: Array, norm: Normalize, lw: float, ls: str = "-", zorder: int = 5
) -> bool:
    """The polyline ``xy`` (n, 2) coloured by its times ``t`` (n,); whether drawn."""
    ok = np.all(np.isfinite(xy), 1) & np.isfinite(t)
    xy, t = xy[ok], t[ok]
    if xy.shape[0] < 2:
        return False
    lc = LineCollection(
        list(np.stack([xy[:-1], xy[1:]], 1)), cmap=TIME_CMAP, norm=norm, linewidths=lw,
        linestyles=ls, zorder=zorder, capstyle="round",
    )  # fmt: skip
    lc.set_array(0.5 * (t[:-1] + t[1:]))
    ax.add_collection(lc, autolim=False)  # the limits are set from the points
    return True


def _time_colour(norm: Normalize, t: float) -> tuple[float, float, float, float]:
    """The colour of time ``t`` (s) on the scale ``norm``."""
    r, g, b, a = colormaps[TIME_CMAP](float(norm(t)))
    return (float(r), float(g), float(b), float(a))


def _label(ax: Axes, xy: Array, text: str) -> None:
    """``text`` beside the point ``xy`` (2,), readable over anything."""
    ax.annotate(
        text, tuple(xy), xytext=(5, 5), textcoords="offset points", fontsize=8, zorder=8,
        bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.7},
    )  # fmt: skip


def _draw_object(
    ax: Axes,
    name: str,
    obj: ObjectTrack,
    arrow_len: float,
    time: tuple[Array, Normalize] | None = None,
) -> Patch | None:
    """The footprint, and the path of a moving object: dashed in its colour, or by
    ``time`` (the run's times and their colour scale) when its path has one row each;
    the legend handle (None for a floor)."""
    color = _rgba(obj.color)
    fill = (*color[:3], 0.55 * color[3])
    fp = _xy(obj.footprint)
    handle: Patch | None = None
    if obj.ground:
        fill = (*color[:3], 0.18 * color[3])
        # add_artist, not add_patch: a backdrop must not widen the autoscaled view
        ax.add_artist(Polygon(fp, closed=True, fc=fill, ec="none", zorder=0))
        return None
    if fp.shape[0] >= 3:
        ax.add_patch(Polygon(fp, closed=True, fc=fill, ec=_edge(color), lw=1.0, zorder=1))
        handle = Patch(fc=fill, ec=_edge(color), label=name)
    elif fp.shape[0] >= 1:  # a degenerate outline (plane seen edge-on): a thick segment
        ax.plot(fp[:, 0], fp[:, 1], color=_edge(color), lw=3.0, solid_capstyle="butt", zorder=1)
        handle = Patch(fc=fill, ec=_edge(color), label=name)
    if obj.moving:
        path = _xy(obj.path)
        raw = np.asarray(obj.path, dtype=np.float64)
        if time is not None and raw.ndim == 2 and raw.shape[0] == time[0].shape[0]:
            t, norm = time
            if _time_line(ax, raw[:, :2], t, norm, 1.4, zorder=3):
                _end_arrow(ax, path, _time_colour(norm, float(t[-1])), 0.5 * arrow_len)
                c0 = _time_colour(norm, float(t[0]))
                ax.plot(*path[0], marker="o", ms=5, mfc=c0, mec="k", mew=0.8, ls="none", zorder=4)
        elif path.shape[0] >= 2:
            ax.plot(path[:, 0], path[:, 1], ls="--", lw=1.4, color=_edge(color), zorder=3)
            _end_arrow(ax, path, _edge(color), 0.5 * arrow_len)
        if handle is not None:
            handle = Patch(fc=fill, ec=_edge(color), ls="--", label=f"{name} (moving, t=0)")
    return handle


def _draw_scene(
    ax: Axes, traj: Trajectory, arrow_len: float, time: tuple[Array, Normalize] | None = None
) -> tuple[list[Patch], bool]:
    """Objects and lights; returns object legend handles and whether lights were drawn.

    With ``time`` the moving objects' paths are coloured by it and named at their
    start, and the standing objects named at their footprint when there are at most
    ``_MAX_LABELS``.
    """
    handles = []
    standing = [n for n, o in traj.objects.items() if not o.moving and not o.ground]
    labels: list[tuple[Array, list[str]]] = []  # names that start within a mark's size
    for name, obj in traj.objects.items():
        h = _draw_object(ax, name, obj, arrow_len, time)
        if h is not None:
            handles.append(h)
        where = _xy(obj.path)[:1] if obj.moving else _xy(obj.footprint).mean(0, keepdims=True)
        if obj.moving or (name in standing and len(standing) <= _MAX_LABELS):
            if time is not None and where.shape[0] and np.all(np.isfinite(where)):
                near = [lb for lb in labels if np.linalg.norm(lb[0] - where[0]) < 0.5 * arrow_len]
                if near:
                    near[0][1].append(name)
                else:
                    labels.append((where[0], [name]))
    for xy, names in labels:
        _label(ax, xy, ", ".join(names))
    lights = _xy(traj.lights)
    if lights.shape[0]:
        ax.scatter(
            lights[:, 0],
            lights[:, 1],
            marker="*",
            s=220,
            c="gold",
            edgecolors="0.25",
            linewidths=0.8,
            zorder=6,
        )
    return handles, bool(lights.shape[0])


def _draw_camera(
    ax: Axes,
    traj: Trajectory,
    color: ColorType,
    n_arrows: int,
    arrow_len: float,
    time: Normalize | None = None,
) -> None:
    """The camera's path, its viewing arrows and its start and end marks: in ``color``,
    or coloured by the run's times on the scale ``time``."""
    p = np.asarray(traj.positions, dtype=np.float64)
    if p.shape[0] == 0:
        return
    timed = time is not None and _time_line(ax, p[:, :2], np.asarray(traj.t), time, 2.6)
    if not timed:
        ax.plot(
            p[:, 0], p[:, 1], color=color, lw=1.8, zorder=5, marker="o" if p.shape[0] < 2 else None
        )
    base, d, t_arrows = _view_arrows(traj, n_arrows, arrow_len)
    if base.shape[0]:
        arrows = [base[:, 0], base[:, 1], d[:, 0], d[:, 1]]
        if timed:  # each arrow in the colour of its time
            arrows.append(t_arrows)
        ax.quiver(
            *arrows,
            angles="xy",
            scale_units="xy",
            scale=1.0,
            **({"cmap": TIME_CMAP, "norm": time} if timed else {"color": color}),
            width=0.0045,
            headwidth=3.8,
            headlength=4.5,
            headaxislength=4.0,
            zorder=5,
            alpha=0.85,
        )
    finite = np.all(np.isfinite(p[:, :2]), 1)
    ok, t = p[finite, :2], np.asarray(traj.t, dtype=np.float64)[finite]
    if ok.shape[0]:
        first, last = ok[0], ok[-1]
        c0 = c1 = color
        if timed and time is not None:
            c0, c1 = _time_colour(time, float(t[0])), _time_colour(time, float(t[-1]))
        ax.plot(*first, marker="o", ms=9, mfc=c0, mec="black", mew=1.2, ls="none", zorder=7)
        if ok.shape[0] > 1:  # a single pose is only a start
            ax.plot(*last, marker="s", ms=8, mfc="white", mec=c1, mew=2.0, ls="none", zorder=7)


def _generic_handles(lights: bool, arrows: bool, color: ColorType = "0.3") -> list[Line2D]:
    hs = [
        Line2D([], [], marker="o", ms=8, mfc=color, mec="black", ls="none", label="start"),
        Line2D([], [], marker="s", ms=7, mfc="white", mec=color, mew=2.0, ls="none", label="end"),
    ]
    if arrows:
        arrow = Line2D([], [], marker=r"$\rightarrow$", ms=12, color=color, ls="none")
        arrow.set_label("viewing direction")
        hs.append(arrow)
    if lights:
        hs.append(Line2D([], [], marker="*", ms=13, mfc="gold", mec="0.25", ls="none"))
        hs[-1].set_label("light")
    return hs


def _finish(ax: Axes, title: str, handles: Sequence[object]) -> None:
    ax.set_title(title)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if handles:
        ax.legend(
            handles=list(handles),
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            borderaxespad=0.0,
            ncol=1 + len(handles) // 20,
        )


def _object_handles(handles: list[Patch]) -> list[Patch]:
    if len(handles) <= _MAX_OBJECT_LEGEND:
        return handles
    rest = len(handles) - _MAX_OBJECT_LEGEND + 1
    return [*handles[: _MAX_OBJECT_LEGEND - 1], Patch(fc="0.8", ec="0.5", label=f"+{rest} more")]


# --------------------------------------------------------------------------- public
def birdseye_figure(
    traj: Trajectory,
    *,
    n_arrows: int = 14,
    arrow_length: float | None = None,
    size: tuple[float, float] = SIZE_MAP,
    dpi: int = DPI,
    limits: tuple[float, float, float, float] | None = None,
) -> Figure:
    """The bird's-eye view of one trajectory, as a Figure (not saved).

    Parameters
    ----------
    traj : Trajectory
    n_arrows : int
        How many viewing-direction arrows, at regular step intervals (first and last
        steps included).
    arrow_length : float, optional
        Arrow length in metres for a horizontal viewing direction; default 7 % of the
        scene's larger extent.
    size, dpi
        Figure size (inches) and resolution.
    limits : (xmin, xmax, ymin, ymax), optional
        Fixed view (m); by default the view covers the camera path, its arrows, every
        footprint and object path, and the lights.
    """
    with style():
        fig = new_figure(size, dpi)
        ax = fig.add_subplot()
        pts = _scene_points(traj)
        L = arrow_length if arrow_length is not None else _arrow_length(*_bounds(pts))
        t = np.asarray(traj.t, dtype=np.float64)
        span = (float(t[0]), float(t[-1])) if t.size > 1 and np.all(np.isfinite(t)) else None
        norm = None if span is None or span[1] <= span[0] else Normalize(*span)
        obj_handles, lights = _draw_scene(ax, traj, L, None if norm is None else (t, norm))
        _draw_camera(ax, traj, "C0", n_arrows, L, norm)
        base, d, _ = _view_arrows(traj, n_arrows, L)
        _set_limits(ax, [*pts, base + d], limits)
        if norm is not None:
            bar = fig.colorbar(
                ScalarMappable(norm, TIME_CMAP), ax=ax, orientation="horizontal",
                fraction=0.04, pad=0.1, aspect=40,
            )  # fmt: skip
            bar.set_label("t (s): the camera's path (thick) and the moving objects' (thin)")
        mark = "C0" if norm is None else "0.3"  # by time: the colour bar says the colours
        cam = Line2D([], [], color=mark, lw=1.8 if norm is None else 2.6, label="camera path")
        handles = [
            cam,
            *_generic_handles(lights, base.shape[0] > 0, mark),
            *_object_handles(obj_handles),
        ]
        status = "converged" if traj.converged else "not converged"
        steps = f"{traj.n} step" + ("" if traj.n == 1 else "s")
        _finish(ax, f"{traj.name}: bird's-eye view ({steps}, {status})", handles)
    return fig


def birdseye(traj: Trajectory, path: str | Path, **kw: object) -> Path:
    """Write the bird's-eye view of ``traj`` to ``path`` (PNG); see ``birdseye_figure``."""
    return write_figure(birdseye_figure, traj, path, **kw)


def birdseye_overlay_figure(
    trajs: Mapping[str, Trajectory],
    *,
    title: str | None = None,
    n_arrows: int = 10,
    arrow_length: float | None = None,
    size: tuple[float, float] = SIZE_MAP,
    dpi: int = DPI,
    limits: tuple[float, float, float, float] | None = None,
) -> Figure:
    """Several camera paths over one scene (objects and lights of the first trajectory).

    Like Figure 5 of Marchand & Courty (2000): camera strategies compared, with the
    target's and the moving objects' paths. One colour per entry of ``trajs`` (its key
    is the legend label); other parameters as in ``birdseye_figure``.
    """
    if not trajs:
        raise ValueError("birdseye_overlay needs at least one trajectory")
    items = list(trajs.items())
    scene = items[0][1]
    with style():
        fig = new_figure(size, dpi)
        ax = fig.add_subplot()
        pts = _scene_points(scene)
        for _, tr in items[1:]:
            pts.extend(_scene_points(tr, objects=False))
        L = arrow_length if arrow_length is not None else _arrow_length(*_bounds(pts))
        obj_handles, lights = _draw_scene(ax, scene, L)
        colors = palette(len(items))
        handles: list[object] = []
        tips = []
        any_arrows = False
        for (label, tr), c in zip(items, colors, strict=True):
            _draw_camera(ax, tr, c, n_arrows, L)
            base, d, _ = _view_arrows(tr, n_arrows, L)
            any_arrows |= base.shape[0] > 0
            tips.append(base + d)
            handles.append(Line2D([], [], color=c, lw=1.8, label=label))
        _set_limits(ax, [*pts, *tips], limits)
        handles += [*_generic_handles(lights, any_arrows), *_object_handles(obj_handles)]
        _finish(ax, title if title is not None else f"{scene.name}: camera paths compared", handles)
    return fig


def birdseye_overlay(trajs: Mapping[str, Trajectory], path: str | Path, **kw: object) -> Path:
    """Write several camera paths over one scene to ``path``; see ``birdseye_overlay_figure``."""
    return write_figure(birdseye_overlay_figure, trajs, path, **kw)
