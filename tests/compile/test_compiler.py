"""compile_shot: what the shot file says becomes the right Plan."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from shotkit.compile.compiler import compile_shot, pose_of
from shotkit.errors import SpecError
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, quat_from_matrix
from shotkit.scene.world import MeshShape
from shotkit.shotfile.common import PoseSpec
from shotkit.shotfile.load import load_shot

SCENE = """
objects:
  - name: board
    shape: {kind: box, size: [0.6, 0.02, 0.6]}
    pose: {position: [0.0, 0.0, 1.0]}
    anchors:
      tl: [-0.2, -0.011, 0.2]
      tr: [0.2, -0.011, 0.2]
      br: [0.2, -0.011, -0.2]
      bl: [-0.2, -0.011, -0.2]
  - name: walker
    shape: {kind: cylinder, radius: 0.2, height: 1.7}
    pose: {position: [2.0, 1.0, 0.85]}
    motion: {kind: circle, centre: [0.0, 1.0, 0.0], speed: 0.5}
    anchors: {head: [0.0, 0.0, 0.75]}
lights:
  - {kind: point, position: [1, -2, 3]}
"""


def write_shot(tmp_path: Path, body: str, scene: str = SCENE) -> Path:
    (tmp_path / "scene.yaml").write_text(textwrap.dedent(scene), encoding="utf-8")
    shot = tmp_path / "shot.yaml"
    shot.write_text(textwrap.dedent(body), encoding="utf-8")
    return shot


CAMERA = """
camera:
  fov: 60
  resolution: [640, 480]
  position: [0.3, -2.0, 1.2]
  look_at: [0.0, 0.0, 1.0]
timing: {duration: 1.0, dt: 0.01, fps: 25}
"""


def test_pose_forms_agree() -> None:
    T = look_at(np.array([1.0, -2.0, 1.5]), np.array([0.0, 0.0, 1.0]))
    q = quat_from_matrix(T[:3, :3])
    tu = se3.so3_log(T[:3, :3])
    pos = tuple(T[:3, 3])
    by_quat = pose_of(PoseSpec(position=pos, quaternion=tuple(q)))
    by_tu_rad = pose_of(PoseSpec(position=pos, theta_u=tuple(tu), degrees=False))
    by_tu_deg = pose_of(PoseSpec(position=pos, theta_u=tuple(np.degrees(tu))))
    for other in (by_quat, by_tu_rad, by_tu_deg):
        np.testing.assert_allclose(other, T, atol=1e-12)


def test_euler_degrees_extrinsic_xyz() -> None:
    T = pose_of(PoseSpec(position=(0, 0, 0), euler=(0.0, 0.0, 90.0)))
    # a yaw of 90 degrees maps x onto y
    np.testing.assert_allclose(T[:3, :3] @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-12)


def test_desired_forms_are_equivalent(tmp_path: Path) -> None:
    """Normalized, pixel and frame-fraction desired positions give the same s*."""
    f = 0.5 * 480 / math.tan(math.radians(30))  # focal length (px) of a 60-degree fov
    u, v = 320 + 0.25 * f, 240 - 0.1 * f  # pixel position of normalized (0.25, -0.1)
    plans = []
    for desired in (
        "normalized: [[0.0, 0.0], [0.25, -0.1]]",
        f"pixels: [[320, 240], [{u!r}, {v!r}]]",
        f"fraction: [[0.5, 0.5], [{u / 640!r}, {v / 480!r}]]",
    ):
        shot = write_shot(
            tmp_path,
            f"""
            scene: scene.yaml
            {textwrap.indent(textwrap.dedent(CAMERA), "            ").strip()}
            task:
              - kind: points
                points: [board.tl, board.tr]
                desired: {{{desired}}}
            """,
        )
        plans.append(compile_shot(load_shot(shot)))
    s0 = plans[0].tasks[0].s_star
    np.testing.assert_allclose(s0, [0.0, 0.0, 0.25, -0.1], atol=1e-12)
    for p in plans[1:]:
        np.testing.assert_allclose(p.tasks[0].s_star, s0, atol=1e-8)


def test_from_camera_desired_and_depth(tmp_path: Path) -> None:
    shot = write_shot(
        tmp_path,
        """
        scene: scene.yaml
        camera: {fov: 60, position: [0.3, -2.0, 1.2], look_at: [0.0, 0.0, 1.0]}
        timing: {duration: 1.0}
        task:
          - kind: points
            points: [board.tl, board.tr, board.br, board.bl]
            desired: {from_camera: {position: [0.0, -1.0, 1.0], look_at: [0.0, 0.0, 1.0]}}
        control: {interaction: desired}
        """,
    )
    plan = compile_shot(load_shot(shot))
    task = plan.tasks[0]
    z = 1.0 - 0.011
    np.testing.assert_allclose(
        task.s_star, np.array([-0.2, -0.2, 0.2, -0.2, 0.2, 0.2, -0.2, 0.2]) / z
    )
    np.testing.assert_allclose(task.depth_star, [z] * 4)


def test_circle_motion_radius_and_phase(tmp_path: Path) -> None:
    shot = write_shot(
        tmp_path,
        """
        scene: scene.yaml
        camera: {fov: 60, position: [0.0, -4.0, 1.7], look_at: [2.0, 1.0, 1.6]}
        timing: {duration: 1.0}
        task:
          - {kind: point, point: walker.head, desired: {fraction: [[0.5, 0.4]]}}
        control: {rig: tripod, max_angular: 30}
        """,
    )
    plan = compile_shot(load_shot(shot))
    walker = plan.world.obj("walker")
    np.testing.assert_allclose(walker.pose(0.0)[:3, 3], [2.0, 1.0, 0.85], atol=1e-12)
    # 0.5 m/s on a radius-2 circle: a quarter turn takes 2 pi seconds, counter-clockwise
    np.testing.assert_allclose(walker.pose(2 * math.pi)[:3, 3], [0.0, 3.0, 0.85], atol=1e-12)
    assert plan.control.free_axes == (False, False, False, True, True, True)
    assert plan.control.max_angular == pytest.approx(math.radians(30))


def test_adaptive_gain_and_locks(tmp_path: Path) -> None:
    shot = write_shot(
        tmp_path,
        """
        scene: scene.yaml
        camera: {fov: 60, position: [0.3, -2.0, 1.2], look_at: [0.0, 0.0, 1.0]}
        timing: {duration: 1.0}
        task:
          - {kind: centroid, points: [board.tl, board.br], desired: {fraction: [[0.5, 0.5]]}}
        control:
          gain: {l0: 4.0, linf: 0.5, slope: 20.0}
          lock: [vz, wz]
        """,
    )
    plan = compile_shot(load_shot(shot))
    g = plan.control.gain
    assert g(0.0) == pytest.approx(4.0)
    assert g(1e6) == pytest.approx(0.5)
    assert plan.control.free_axes == (True, True, False, True, True, False)


def test_mesh_scene_is_loaded(tmp_path: Path) -> None:
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.creation.box(extents=(1.0, 2.0, 0.5))
    mesh.export(tmp_path / "crate.obj")
    scene = """
    objects:
      - name: crate
        shape: {kind: mesh, path: crate.obj, scale: 2.0}
        pose: {position: [0.0, 0.0, 0.5]}
        anchors: {top: [0.0, 0.0, 0.5]}
    """
    shot = write_shot(
        tmp_path,
        """
        scene: scene.yaml
        camera: {fov: 60, position: [0.0, -5.0, 2.0], look_at: [0.0, 0.0, 0.5]}
        timing: {duration: 1.0}
        task:
          - {kind: point, point: crate.top, desired: {fraction: [[0.5, 0.5]]}}
        """,
        scene,
    )
    plan = compile_shot(load_shot(shot))
    shape = plan.world.obj("crate").shape
    assert isinstance(shape, MeshShape)
    np.testing.assert_allclose(shape.vertices.max(0) - shape.vertices.min(0), [2.0, 4.0, 1.0])


def test_problems_are_located_and_all_reported(tmp_path: Path) -> None:
    shot = write_shot(
        tmp_path,
        """
        scene: scene.yaml
        camera: {fov: 60, position: [0.3, -2.0, 1.2], look_at: [0.0, 0.0, 1.0]}
        timing: {duration: 1.0}
        task:
          - kind: points
            points: [board.tl, board.tr]
            desired: {fraction: [[0.5, 0.5]]}
          - kind: point
            point: board.tl
            desired: {from_camera: {position: [0.0, 2.0, 1.0], look_at: [0.0, 3.0, 1.0]}}
        """,
    )
    with pytest.raises(SpecError) as err:
        compile_shot(load_shot(shot))
    lines = err.value.lines()
    assert len(lines) == 2
    assert lines[0].startswith(f"{shot}:8:") and "expected 2 image position(s), got 1" in lines[0]
    assert lines[1].startswith(f"{shot}:11:") and "(seen from this reference camera)" in lines[1]


def test_problems_in_three_sections_are_reported_in_one_pass(tmp_path):
    """The move, a task entry and a secondary entry: each wrong, all told at once, in file
    order (the secondary entries used to be checked only once the tasks were right)."""
    import shutil

    from shotkit.api import compile_shot, load_shot
    from shotkit.errors import SpecError

    root = Path(__file__).resolve().parents[2]
    shutil.copy(root / "scenes" / "two_characters.yaml", tmp_path / "scene.yaml")
    shot = tmp_path / "three.yaml"
    shot.write_text(
        "\n".join(
            [
                "scene: scene.yaml",
                "camera: {fov: 45, position: [0.8, -1.6, 1.6], look_at: [-1.0, 0.0, 1.6]}",
                "timing: {duration: 1.0}",
                "move:",
                "  kind: internal_view",
                "  subject: alice.head",
                "  other: alice.shoulder",
                "  side: right",
                "task:",
                "  - kind: depth",
                "    point: bob.head",
                "    desired: {values: [1.0, 2.0]}",
                "secondary:",
                "  - {kind: keep_side, line: [bob.head, bob.shoulder], side: left}",
                "",
            ]
        ),
        encoding="utf-8",
    )
    with pytest.raises(SpecError) as info:
        compile_shot(load_shot(shot))
    lines = info.value.lines()
    assert len(lines) == 3, lines
    assert lines[0].startswith(f"{shot}:5:")  # the move
    assert lines[1].startswith(f"{shot}:12:") and "task[0].desired" in lines[1]
    assert lines[2].startswith(f"{shot}:14:") and "secondary[0]" in lines[2]


def test_expect_hold_must_name_a_task_with_a_dead_zone(tmp_path):
    """``expect.hold.task``: an unknown task, or one without a dead zone, is located at
    the key; a task with one compiles, and its plan carries the shot's profile."""
    from shotkit.api import compile_shot, load_shot
    from shotkit.errors import SpecError

    (tmp_path / "scene.yaml").write_text(
        "objects:\n  - {name: walker, shape: {kind: sphere, radius: 0.1},"
        " pose: {position: [0, 0, 1.0]}}\n",
        encoding="utf-8",
    )

    def shot(zone: str, task: str) -> Path:
        p = tmp_path / "hold.yaml"
        p.write_text(
            "\n".join(
                [
                    "scene: scene.yaml",
                    "camera: {fov: 60, position: [0, -4, 1.0], look_at: [0, 0, 1.0]}",
                    "timing: {duration: 0.2}",
                    "task:",
                    "  - kind: point",
                    "    name: subject",
                    "    point: walker",
                    "    desired: {fraction: [[0.5, 0.5]]}",
                    f"    {zone}",
                    "expect:",
                    f"  hold: {{task: {task}}}",
                    "",
                ]
            ),
            encoding="utf-8",
        )
        return p

    for zone, task, words in (
        ("zone: {dead: [0.1, 0.1]}", "nobody", "no task named 'nobody' (the tasks: subject)"),
        ("# no zone", "subject", "task 'subject' has no dead zone"),
    ):
        with pytest.raises(SpecError) as info:
            compile_shot(load_shot(shot(zone, task)))
        (line,) = info.value.lines()
        assert line.startswith(f"{tmp_path / 'hold.yaml'}:11:") and words in line, line
    plan = compile_shot(load_shot(shot("zone: {dead: [0.1, 0.1]}", "subject")))
    assert plan.profile == "cinematic"
