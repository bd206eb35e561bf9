"""Reactive stalls and lost sight (``shotkit.sim.stall``), on constructed trajectories."""

from __future__ import annotations

import numpy as np

from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, CylinderShape, SceneObject, World
from shotkit.sim.stall import lost_sight, reactive_stalls, sight_blocked, spans_below


def pose(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def test_a_constructed_stall_is_reported() -> None:
    """The camera moves and the error falls for 2 s, then it stands 1.5 s with the error
    flat (wedged), then moves on: one stall, 2.0-3.5 s. A pause with the error still
    falling, a pause under the 0.5 s, and a pause at convergence are no stalls."""
    dt = 0.02
    t = np.arange(0.0, 6.0 + dt / 2, dt)
    e = np.where(t < 2.0, 1.0 - 0.2 * t, 0.6)
    e = np.where(t > 3.5, 0.6 - 0.1 * (t - 3.5), e)
    speed = np.where((t >= 2.0) & (t <= 3.5), 0.01, 0.5)
    spans = reactive_stalls(t, e, speed, converged_below=1e-3)
    assert len(spans) == 1
    (a, b) = spans[0]
    assert abs(a - 2.0) < 1e-9 and abs(b - 3.5) < 1e-9
    # standing while the error falls (the target comes to the camera): no stall
    falling = 1.0 - 0.1 * t
    assert reactive_stalls(t, falling, speed, converged_below=1e-3) == []
    # a short pause (0.3 s)
    short = np.where((t >= 2.0) & (t <= 2.3), 0.01, 0.5)
    assert reactive_stalls(t, e, short, converged_below=1e-3) == []
    # converged: the error under 10 x converged_below
    assert reactive_stalls(t, np.full_like(t, 5e-3), np.zeros_like(t), 1e-3) == []


def test_spans_below_skips_unmeasured_samples() -> None:
    v = np.array([1.0, 0.9, 0.8, np.nan, 0.5, 1.0, 0.2])
    assert spans_below(np.arange(7.0), v, 0.95) == [(1, 2), (4, 4), (6, 6)]


def test_lost_sight_while_a_clear_position_existed() -> None:
    """A walker goes along +x behind a short wall (x in [1, 3]) seen from a camera that
    stays on the wall's side: the geometric estimate loses her while she is behind it,
    and a clear position existed then (the other side is open). Inside a closed pen the
    report says no clear position."""
    walker = SceneObject(
        "walker",
        CylinderShape(0.2, 1.5),
        pose(-1.0, 0.0, 0.75),
        motion=LinePath(np.array([-1.0, 0.0, 0.75]), np.array([1.0, 0.0, 0.0]), 1.0, 0.0, 6.0),
    )
    wall = SceneObject("wall", BoxShape(np.array([2.0, 0.2, 2.5])), pose(2.0, -1.0, 1.25))
    w = World({"walker": walker, "wall": wall})
    dt = 0.1
    t = np.arange(0.0, 6.0 + dt / 2, dt)
    cams = np.stack([w.path("walker", t)[:, 0], np.full(t.size, -3.0), np.full(t.size, 1.6)], 1)
    blocked = sight_blocked(w, "walker", ["wall"], cams, t)
    hidden = t[blocked > 0.05]
    assert hidden.min() > 0.5 and hidden.max() < 5.5  # behind the wall only (x in 1..3)
    assert blocked.max() == 1.0
    (span,) = lost_sight(w, "walker", t, 1.0 - blocked, cams, (["wall"], ()), source="geometric")
    assert span["target"] == "walker" and span["source"] == "geometric"
    assert span["min_visibility"] == 0.0
    assert span["from"] < 2.0 < 4.0 < span["to"]
    assert span["clear_position"] is True

    # a closed pen 2 m wide that she carries along (walls attached to her, taller than
    # the camera): no clear position on the rings 2.25-3.75 m from her
    def wall_at(name: str, x: float, y: float, size: tuple[float, float]) -> SceneObject:
        shape = BoxShape(np.array([size[0], size[1], 3.0]))
        return SceneObject(name, shape, pose(x, y, 0.75), attached_to="walker")

    pen = {
        "s": wall_at("s", 0.0, -1.0, (2.2, 0.2)),
        "n": wall_at("n", 0.0, 1.0, (2.2, 0.2)),
        "w": wall_at("w", -1.0, 0.0, (0.2, 2.2)),
        "e": wall_at("e", 1.0, 0.0, (0.2, 2.2)),
    }
    w2 = World({"walker": walker, **pen})
    b2 = sight_blocked(w2, "walker", list(pen), cams, t)
    spans = lost_sight(w2, "walker", t, 1.0 - b2, cams, (list(pen), ()))
    assert spans and not any(s["clear_position"] for s in spans)


def test_the_cli_warns_of_reactive_stalls_and_of_sight_lost_with_a_clear_position() -> None:
    from shotkit.cli.render import stall_warnings

    lost = {"target": "walker", "from": 7.72, "to": 9.36, "min_visibility": 0.0}
    data = {
        "stall": {
            "stalled": False,
            "guides": {},
            "reactive": [[2.0, 3.5]],
            "lost_sight": [
                {**lost, "clear_position": True, "source": "frames"},
                {**lost, "clear_position": False, "source": "geometric"},  # unavoidable
            ],
        }
    }
    stood, hidden = stall_warnings(data)
    assert "2.00-3.50 s" in stood
    assert "walker" in hidden and "7.72-9.36 s" in hidden and "frames" in hidden
    assert stall_warnings({"stall": {"stalled": False, "guides": {}}}) == []


def test_the_geometric_estimate_counts_only_the_framed_part() -> None:
    """A low table hides a standing person's legs from a camera 3 m away: the whole-body
    estimate says a third hidden; a close-up that frames her head and chest alone says
    none; a camera looking away from her counts her as hidden."""
    from shotkit.geometry.pinhole import PinholeCamera

    person = SceneObject("p", CylinderShape(0.2, 1.5), pose(0.0, 0.0, 0.75))
    table = SceneObject("table", BoxShape(np.array([0.6, 1.2, 0.5])), pose(-1.0, 0.0, 0.25))
    w = World({"p": person, "table": table})
    cam = np.array([[-3.0, 0.0, 1.3]])
    t = np.zeros(1)
    whole = sight_blocked(w, "p", ["table"], cam, t)
    assert abs(whole[0] - 1.0 / 3.0) < 1e-9  # the bottom layer of the 3 x 3 x 3 lattice
    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # look +x
    T[:3, 3] = cam[0]
    close_up = PinholeCamera.from_fov(12.0, 640, 480)  # about 0.63 m tall at 3 m
    framed = sight_blocked(w, "p", ["table"], cam, t, (T[None], close_up))
    assert framed[0] == 0.0
    away = T.copy()
    away[:3, :3] = T[:3, :3] @ np.diag([-1.0, 1.0, -1.0])  # turned round (about y)
    assert sight_blocked(w, "p", ["table"], cam, t, (away[None], close_up))[0] == 1.0
