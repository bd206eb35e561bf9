"""Rendered frames at low resolution: camera convention, lighting, motion, visibility."""

from __future__ import annotations

import numpy as np
import pytest

from shotkit.geometry import se3
from shotkit.geometry.pinhole import PinholeCamera, project, to_camera
from shotkit.geometry.rotations import look_at
from shotkit.render import Renderer
from shotkit.scene.motion import Waypoints
from shotkit.scene.regions import Region
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    Light,
    Material,
    MeshShape,
    PlaneShape,
    SceneObject,
    SphereShape,
    World,
)

pytestmark = pytest.mark.render

RED = Material((0.9, 0.2, 0.2, 1.0))
SUN = Light(
    "directional",
    look_at([1.0, -2.0, 4.0], [0.0, 0.0, 0.0]) @ np.diag([1.0, -1, -1, 1]),
    intensity=3.0,
)


def _centroid_px(mask: np.ndarray) -> np.ndarray:
    """Centroid (u, v) of a mask in pixel coordinates (pixel centres at i + 0.5)."""
    rows, cols = np.nonzero(mask)
    assert rows.size > 0, "empty mask"
    return np.array([cols.mean() + 0.5, rows.mean() + 0.5])


def _expected_px(camera: PinholeCamera, T_wc: np.ndarray, P_w: np.ndarray) -> np.ndarray:
    return camera.to_pixels(project(to_camera(se3.inv(T_wc), P_w)))


# An off-centre principal point and non-square pixels pin every intrinsic's sign.
CAM = PinholeCamera(fx=220.0, fy=180.0, cx=70.0, cy=66.0, width=160, height=120)


@pytest.mark.parametrize(
    "P_w",
    [
        [0.0, 0.0, 0.0],
        [0.35, 0.1, 0.0],  # right of and below the optical axis in the image
        [-0.3, -0.25, 0.2],
        [0.1, 0.3, -0.3],
    ],
)
def test_projected_point_lands_on_the_rendered_pixel(make_pose, P_w):
    P_w = np.array(P_w)
    world = World({"ball": SceneObject("ball", SphereShape(0.03), make_pose(P_w))}, (SUN,))
    # a tilted, rolled camera 2 m away; world z is not the image's up
    T_wc = look_at([0.4, -1.8, 0.9], [0.05, 0.0, 0.0], [0.3, 0.2, 1.0])
    with Renderer(world, CAM) as r:
        mask = r.mask("ball", T_wc)
    got = _centroid_px(mask)
    want = _expected_px(CAM, T_wc, P_w)
    assert np.all(np.abs(got - want) < 0.5), (got, want)


def test_depth_is_the_camera_z(make_pose):
    world = World(
        {"wall": SceneObject("wall", PlaneShape(np.array([4.0, 4.0])), make_pose((0, 0, 0)))}
    )
    T_wc = look_at([0.0, 0.0, 2.5], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    with Renderer(world, CAM) as r:
        d = r.render_depth(T_wc)
    assert d.dtype == np.float32 and d.shape == (120, 160)
    np.testing.assert_allclose(d[30:90, 40:120], 2.5, rtol=1e-4)  # fronto-parallel plane


def test_lit_box_is_not_black(make_pose):
    world = World(
        {"box": SceneObject("box", BoxShape(np.array([1.0, 1.0, 1.0])), make_pose((0, 0, 0)), RED)},
        (SUN,),
        ambient=(0.1, 0.1, 0.1),
    )
    cam = PinholeCamera.from_fov(60.0, 64, 48)
    T_wc = look_at([1.0, -1.5, 1.0], [0.0, 0.0, 0.0])
    with Renderer(world, cam) as r:
        rgb = r.render(T_wc)
        depth = r.render_depth(T_wc)
        box = r.mask("box", T_wc)
    assert rgb.shape == (48, 64, 3) and rgb.dtype == np.uint8
    assert np.isfinite(depth).all()
    assert 0.1 < box.mean() < 0.9
    lit = rgb[box].astype(float)
    assert lit[:, 0].mean() > 60  # red and visibly lit
    assert lit[:, 0].mean() > 1.5 * lit[:, 2].mean()  # (pyrender writes sRGB)
    # at least two faces with different shading (a light, not flat colour)
    assert np.ptp(lit[:, 0]) > 10


def test_every_shape_and_light_renders(make_pose):
    tri = MeshShape(
        "tri", np.array([[-0.3, 0, 0], [0.3, 0, 0], [0, 0, 0.5]]), np.array([[0, 1, 2]])
    )
    objs = {
        "box": SceneObject("box", BoxShape(np.array([0.4, 0.4, 0.4])), make_pose((-1.0, 0, 0.2))),
        "ball": SceneObject("ball", SphereShape(0.25), make_pose((0.0, 0, 0.25))),
        "cyl": SceneObject("cyl", CylinderShape(0.2, 0.6), make_pose((1.0, 0, 0.3))),
        "floor": SceneObject("floor", PlaneShape(np.array([5.0, 5.0])), make_pose((0, 0, 0))),
        "tri": SceneObject("tri", tri, make_pose((0.0, -0.8, 0.01))),
        "ghost": SceneObject("ghost", SphereShape(0.3), make_pose((0, -1.5, 0.5)), visible=False),
    }
    lights = (
        SUN,
        Light("point", make_pose((0.0, -1.0, 2.0)), intensity=5.0),
        Light(
            "spot",
            look_at([0.0, -2.0, 3.0], [0.0, 0.0, 0.0]) @ np.diag([1.0, -1, -1, 1]),
            intensity=20.0,
        ),
    )
    cam = PinholeCamera.from_fov(50.0, 96, 72)
    T_wc = look_at([0.0, -4.0, 2.0], [0.0, 0.0, 0.2])
    with Renderer(World(objs, lights), cam) as r:
        labels = r.render_labels(T_wc)
        assert "ghost" not in r.names
        for name in ("box", "ball", "cyl", "floor", "tri"):
            assert np.count_nonzero(labels == r.label(name)) > 20, name
        # the plane is visible (and lit by ambient only) from below
        below = look_at([0.0, -3.0, -1.5], [0.0, 0.0, 0.0])
        assert np.count_nonzero(r.mask("floor", below)) > 100
        assert r.render(below).any()


def test_moving_object_appears_where_expected(make_pose):
    motion = Waypoints(np.array([0.0, 2.0]), np.array([[-0.5, 0.0, 0.0], [0.5, 0.0, 0.0]]))
    world = World(
        {"ball": SceneObject("ball", SphereShape(0.05), make_pose((0, 0, 0)), RED, motion=motion)},
        (SUN,),
    )
    T_wc = look_at([0.0, -2.0, 0.0], [0.0, 0.0, 0.0])
    with Renderer(world, CAM) as r:
        for t in (0.0, 0.5, 1.0, 2.0):
            got = _centroid_px(r.mask("ball", T_wc, t))
            want = _expected_px(CAM, T_wc, world.pose("ball", t)[:3, 3])
            assert np.all(np.abs(got - want) < 0.5), (t, got, want)


def test_visible_fraction_of_half_hidden_target(make_pose):
    # target: a 1 m square at z = 0; occluder: a slab over x > 0 at z = 0.5; the camera
    # 3 m above the target centre looks straight down, so the slab's edge (x = 0)
    # projects on the optical axis and hides exactly half of the target.
    world = World(
        {
            "target": SceneObject(
                "target", BoxShape(np.array([1.0, 1.0, 0.02])), make_pose((0, 0, 0)), RED
            ),
            "slab": SceneObject(
                "slab", BoxShape(np.array([1.0, 3.0, 0.05])), make_pose((0.5, 0, 0.5))
            ),
        },
        (SUN,),
    )
    cam = PinholeCamera.from_fov(40.0, 96, 96)
    T_wc = look_at([0.0, 0.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    with Renderer(world, cam) as r:
        vis = r.visibility("target", T_wc)
        assert vis.total_px > 500
        assert vis.fraction == pytest.approx(0.5, abs=0.03)
        alone = r.mask("target", T_wc, alone=True)
        seen = r.mask("target", T_wc)
        assert np.all(alone >= seen)  # visible pixels are target pixels
        # out of view: nothing to see, fraction 0
        away = look_at([0.0, 0.0, 3.0], [10.0, 0.0, 3.0])
        assert r.visibility("target", away).total_px == 0
        assert r.visible_fraction("target", away) == 0.0


def _half_hidden(make_pose, anchors=None):
    """The half-hidden target (below): a 1 m square at z = 0, a slab over x > 0."""
    return World(
        {
            "target": SceneObject(
                "target",
                BoxShape(np.array([1.0, 1.0, 0.02])),
                make_pose((0, 0, 0)),
                RED,
                anchors={k: np.asarray(v, dtype=float) for k, v in (anchors or {}).items()},
            ),
            "slab": SceneObject(
                "slab", BoxShape(np.array([1.0, 3.0, 0.05])), make_pose((0.5, 0, 0.5))
            ),
        },
        (SUN,),
    )


def test_an_anchor_s_region_is_measured_where_it_projects(make_pose):
    # the target is half hidden; the gate of a task that frames one point of it asks
    # about that point: hidden under the slab, seen beside it, half of a disc on the edge
    anchors = {
        "under": (0.25, 0.1, 0.011),
        "beside": (-0.25, -0.1, 0.011),
        "edge": (0.0, 0.0, 0.011),
        "off": (0.0, 0.8, 0.011),  # beyond the square: not on the target's surface
        "away": (6.0, 0.0, 0.0),  # out of the frame
    }
    world = _half_hidden(make_pose, anchors)
    cam = PinholeCamera.from_fov(40.0, 96, 96)
    T_wc = look_at([0.0, 0.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    with Renderer(world, cam) as r:
        whole = r.visibility("target", T_wc).fraction
        got = r.visible_fractions(
            [
                "target",
                Region("target", "under"),
                Region("target", "beside"),
                Region("target", "edge", 0.2),
                Region("target", "off"),
                Region("target", "away", 0.3),
            ],
            T_wc,
        )
        assert got["target"] == whole == pytest.approx(0.5, abs=0.03)
        assert got["target.under"] == 0.0 and got["target.beside"] == 1.0
        assert got["target.edge"] == pytest.approx(0.5, abs=0.08)  # a disc cut in half
        assert got["target.off"] == whole  # off the surface: the whole object
        assert got["target.away"] == 0.0
        # the disc: pixels within radius f / Z of the anchor's projection
        rows, cols = r.region_pixels(Region("target", "edge", 0.2), T_wc)
        u, v = _expected_px(cam, T_wc, world.anchor("target", "edge", 0.0))
        rho = 0.2 * cam.fx / (3.0 - 0.011)
        assert np.all(np.hypot(cols + 0.5 - u, rows + 0.5 - v) <= rho + 1e-9)
        assert rows.size == pytest.approx(np.pi * rho**2, rel=0.1)
        # a zoom projects through its own intrinsics
        r.set_fov(20.0)
        (row,), (col,) = r.region_pixels(Region("target", "beside"), T_wc)
        u, v = _expected_px(cam.with_vfov(20.0), T_wc, world.anchor("target", "beside", 0.0))
        assert (col, row) == (int(np.floor(u)), int(np.floor(v)))
        # behind the camera: no pixel
        assert r.region_pixels(Region("target", "beside"), _turned(T_wc)) is None


def _turned(T_wc: np.ndarray) -> np.ndarray:
    """``T_wc`` turned to look the other way (the scene behind it)."""
    return T_wc @ np.diag([1.0, -1.0, -1.0, 1.0])


@pytest.mark.parametrize("hidden", [False, True])
def test_an_anchor_s_region_counts_the_parts_attached_to_its_object(make_pose, hidden):
    # a character made of parts: a body with a head attached; the task frames body.head,
    # which is the head sphere's centre (off the body's own surface)
    objects = {
        "body": SceneObject(
            "body",
            BoxShape(np.array([0.4, 0.4, 1.0])),
            make_pose((0, 0, 0)),
            RED,
            anchors={"head": np.array([0.0, 0.0, 0.7])},
        ),
        "face": SceneObject("face", SphereShape(0.15), make_pose((0, 0, 0.7)), attached_to="body"),
    }
    if hidden:  # a panel in front of the head alone
        objects["panel"] = SceneObject(
            "panel", BoxShape(np.array([0.6, 0.02, 0.34])), make_pose((0, -1.0, 0.72))
        )
    world = World(objects, (SUN,))
    assert world.parts_of("body") == ("body", "face") and world.parts_of("face") == ("face",)
    cam = PinholeCamera.from_fov(40.0, 96, 96)
    T_wc = look_at([0.0, -3.0, 0.5], [0.0, 0.0, 0.5])
    with Renderer(world, cam) as r:
        got = r.visible_fractions(["body", Region("body", "head", 0.1)], T_wc)
        assert got["body"] > 0.9  # the body is seen either way
        assert got["body.head"] == (0.0 if hidden else 1.0)
