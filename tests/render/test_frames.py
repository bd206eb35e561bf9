"""render_frames: image sequence (PNG, or any FrameWriter), progress, determinism across
workers, errors."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from shotkit.errors import RenderError, UsageError
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.rotations import look_at
from shotkit.parallel.local import choose_start_method
from shotkit.render import FrameLook, FrameWork
from shotkit.render import render_frames as render_with
from shotkit.scene.motion import Waypoints
from shotkit.scene.world import BoxShape, Light, Material, SceneObject, SphereShape, World
from shotkit.sinks.frames import PngWriter

CAM = PinholeCamera.from_fov(60.0, 320, 240)


def render_frames(traj, world, camera, out, fps, writer=None, size=None, **work):
    """``shotkit.render.render_frames`` writing PNG files (the frames sink's writer), at
    ``size``; ``work``: ``FrameWork``'s fields."""
    return render_with(
        traj,
        world,
        camera,
        out,
        fps,
        writer=writer or PngWriter(),
        look=FrameLook(size=size),
        work=FrameWork(**work),
    )


class NpyWriter:
    """A FrameWriter of another format: the raw array (tests that the format is pluggable)."""

    suffix = ".npy"

    def __call__(self, path: Path, rgb: np.ndarray) -> None:
        np.save(path, rgb)


def _world(make_pose, motion=None) -> World:
    moving = Waypoints(np.array([0.0, 1.0]), np.array([[-0.6, -0.4, 0.2], [0.6, -0.4, 0.2]]))
    return World(
        {
            "box": SceneObject(
                "box",
                BoxShape(np.array([0.6, 0.6, 0.6])),
                make_pose((0, 0, 0.3)),
                Material((0.8, 0.3, 0.2, 1.0)),
            ),
            "ball": SceneObject(
                "ball",
                SphereShape(0.15),
                make_pose((0, 0, 0)),
                Material((0.2, 0.7, 0.3, 1.0)),
                motion=motion or moving,
            ),
        },
        (Light("point", make_pose((1.0, -2.0, 3.0)), intensity=15.0),),
        ambient=(0.15, 0.15, 0.15),
    )


def _orbit(make_trajectory, n: int = 11, dt: float = 0.1):
    """Camera circling the origin at 2.5 m (yaw about world z through the target)."""
    T0 = look_at([0.0, -2.5, 1.0], [0.0, 0.0, 0.3])
    # constant twist: rotate about the camera's own axis that is world z, moving sideways
    z_c = T0[:3, :3].T @ np.array([0.0, 0.0, 1.0])
    w = 0.4 * z_c
    c = T0[:3, :3].T @ (np.array([0.0, 0.0, 0.3]) - T0[:3, 3])  # target in camera frame
    v = -np.cross(w, c)  # velocity of the camera centre for a rotation about the target
    return make_trajectory(T0, np.tile(np.concatenate([v, w]), (n, 1)), dt)


pytestmark = pytest.mark.render


def test_frames_are_written_with_progress(tmp_path, make_pose, make_trajectory):
    traj = _orbit(make_trajectory)  # t = 0 .. 1 s
    calls = []
    paths = render_frames(
        traj,
        _world(make_pose),
        CAM,
        tmp_path / "frames",
        fps=10,
        size=(64, 48),
        progress=lambda d, n: calls.append((d, n)),
    )
    assert [p.name for p in paths] == [f"frame_{k:05d}.png" for k in range(11)]
    assert calls == [(k, 11) for k in range(1, 12)]
    im = Image.open(paths[0])
    assert im.size == (64, 48) and im.mode == "RGB"
    a = np.asarray(im)
    assert a.std() > 5  # not a blank frame
    # stale frames of an older, longer run are removed
    (tmp_path / "frames" / "frame_00099.png").write_bytes(b"")
    render_frames(traj, _world(make_pose), CAM, tmp_path / "frames", fps=5, size=(64, 48))
    assert len(list((tmp_path / "frames").glob("frame_*.png"))) == 6


def test_parallel_frames_are_byte_identical(tmp_path, make_pose, make_trajectory):
    traj = _orbit(make_trajectory)
    world = _world(make_pose)
    one = render_frames(traj, world, CAM, tmp_path / "w1", fps=10, size=(64, 48), workers=1)
    calls = []
    two = render_frames(
        traj,
        world,
        CAM,
        tmp_path / "w2",
        fps=10,
        size=(64, 48),
        workers=2,
        progress=lambda d, n: calls.append(d),
    )
    assert sorted(calls) == list(range(1, 12))
    assert [p.name for p in one] == [p.name for p in two]
    for a, b in zip(one, two, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    # and the frames differ from one another (the camera moves)
    assert one[0].read_bytes() != one[-1].read_bytes()


def test_worker_errors_become_render_errors(tmp_path, make_pose, make_trajectory, monkeypatch):
    # spawned workers unpickle the motion by module name: make it a top-level module
    monkeypatch.syspath_prepend(str(Path(__file__).parent))
    from failing_motion import FailingMotion

    traj = _orbit(make_trajectory)
    world = _world(make_pose, motion=FailingMotion())
    with pytest.raises(ValueError, match="motion exploded"):
        render_frames(traj, world, CAM, tmp_path / "a", fps=10, size=(32, 24))
    # in a worker: the chunk and the frame are named, the exit code stays rendering's
    with pytest.raises(
        RenderError,
        match=r"^shot \S+ frames \d+-\d+: frame \d+: ValueError: motion exploded"
        r" \(failing_motion\.py:\d+\)$",
    ):
        render_frames(traj, world, CAM, tmp_path / "b", fps=10, size=(32, 24), workers=2)
    bad = World(world.objects, (Light("laser", np.eye(4)),))
    with pytest.raises(RenderError, match=r"^shot \S+ frames \d+-\d+: unknown light kind 'laser'"):
        render_frames(traj, bad, CAM, tmp_path / "c", fps=10, size=(32, 24), workers=2)


def test_a_full_disk_in_a_chunk_stays_an_oserror(monkeypatch):
    """A chunk's ENOSPC is not a rendering failure (exit 4): it goes up as the OSError
    it is, which the output folder reports as with one process (exit 2). No OpenGL."""
    import errno

    import shotkit.render.frames as frames

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", "out/frames/frame_00001.png")

    monkeypatch.setattr(frames, "_render_chunk", full)
    chunk = frames._Frames(None, CAM, np.zeros((2, 4, 4)), np.zeros(2), PngWriter(), (0, 0, 0))
    args = ("shot s frames 0-1", chunk, [0, 1], Path("out"))
    with pytest.raises(OSError) as caught:
        frames.render_chunk_task(*args)
    assert caught.value.errno == errno.ENOSPC and not isinstance(caught.value, RenderError)
    monkeypatch.setattr(frames, "_render_chunk", lambda *a, **k: 1 / 0)
    with pytest.raises(RenderError, match="ZeroDivisionError"):
        frames.render_chunk_task(*args)


@pytest.mark.parametrize(
    "kw", [{"fps": 0}, {"fps": 10, "workers": 0}, {"fps": 10, "size": (0, 10)}]
)
def test_bad_options(tmp_path, make_pose, make_trajectory, kw):
    with pytest.raises(UsageError):
        render_frames(_orbit(make_trajectory), _world(make_pose), CAM, tmp_path, **kw)


def test_no_fork_after_a_context():
    # the session probe has made a context in this process
    assert choose_start_method() == "spawn"


_FRESH = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    sys.path[:0] = [{here!r}]
    from conftest import integrated_trajectory, pose
    from test_frames import _orbit, _world, CAM, render_frames
    from shotkit import glplatform as gl
    from shotkit.parallel.local import choose_start_method
    assert choose_start_method() == "fork", choose_start_method()
    traj = _orbit(lambda *a: integrated_trajectory(*a))
    render_frames(traj, _world(pose), CAM, Path({out!r}), fps=10, size=(64, 48), workers=2)
    assert not gl.context_created(), "the parent of workers made a GL context"
    print("ok")
    """
)


def test_forked_workers_in_a_fresh_process(tmp_path, make_pose, make_trajectory):
    """A process without a GL context forks its workers; same bytes as in-process."""
    code = _FRESH.format(here=str(Path(__file__).parent), out=str(tmp_path / "fork"))
    env = dict(os.environ)
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300
    )
    assert res.returncode == 0 and res.stdout.strip().endswith("ok"), res.stderr[-2000:]
    ref = render_frames(
        _orbit(make_trajectory), _world(make_pose), CAM, tmp_path / "ref", fps=10, size=(64, 48)
    )
    for p in ref:
        assert (tmp_path / "fork" / p.name).read_bytes() == p.read_bytes(), p.name


def test_a_frame_writer_chooses_the_format(tmp_path, make_pose, make_trajectory):
    """The writer decides the files: suffix and bytes; the pixels are the PNG frames'."""
    traj, world = _orbit(make_trajectory), _world(make_pose)
    png = render_frames(traj, world, CAM, tmp_path / "png", fps=5, size=(64, 48))
    npy = render_frames(
        traj, world, CAM, tmp_path / "npy", fps=5, size=(64, 48), writer=NpyWriter()
    )
    assert [p.name for p in npy] == [p.name.replace(".png", ".npy") for p in png]
    for a, b in zip(png, npy, strict=True):
        with Image.open(a) as im:
            assert np.array_equal(np.asarray(im.convert("RGB")), np.load(b))


def test_the_depth_of_field_blurs_what_is_off_focus(tmp_path, make_pose, make_trajectory):
    """A style with depth_of_field and each frame's focus: focused on the box (about
    2.5 m), the frame differs from the sharp one but keeps the box's middle; focused
    nearer, the box itself blurs. Two workers give the same bytes."""
    from shotkit.render import FrameFocus
    from shotkit.render.style import FrameStyle

    traj = _orbit(make_trajectory, n=3)  # frames at 0, 0.1, 0.2 s at 10 fps
    world = _world(make_pose)

    def frames(focus_m: float | None, out: str, workers: int = 1) -> list[np.ndarray]:
        style = FrameStyle(depth_of_field=focus_m is not None)
        focus = None
        if focus_m is not None:
            focus = FrameFocus(np.full(3, focus_m), np.full(3, 50.0), 1.4)
        look = FrameLook(style=style, focus=focus)
        paths = render_with(
            traj, world, CAM, tmp_path / out, 10, writer=PngWriter(), look=look,
            work=FrameWork(workers=workers),
        )  # fmt: skip
        return [np.asarray(Image.open(p).convert("RGB")) for p in paths]

    sharp, near, far = frames(None, "sharp"), frames(2.4, "near"), frames(0.8, "far")
    middle = (slice(110, 130), slice(150, 170))  # the box's face, in focus at 2.4 m
    assert not np.array_equal(near[0], sharp[0])
    np.testing.assert_array_equal(near[0][middle], sharp[0][middle])
    # the box 2.5 m away, focused at 0.8 m: a circle of 6.7 px softens its edges
    # (the energy of the horizontal differences drops; their sum would not)
    edges = (np.diff(sharp[0].astype(float), axis=1) ** 2).sum()
    assert (np.diff(far[0].astype(float), axis=1) ** 2).sum() < 0.7 * edges
    two = frames(2.4, "two", workers=2)
    assert all(a.tobytes() == b.tobytes() for a, b in zip(near, two, strict=True))
