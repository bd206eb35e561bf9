"""ShapeSet: many objects at once agree with each shape's own closest point, moving or not."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from shotkit.constraints.closest import ShapeQuery, ShapeSet
from shotkit.geometry import se3
from shotkit.geometry.rotations import pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import (
    BoxShape,
    CylinderShape,
    MeshShape,
    PlaneShape,
    SceneObject,
    SphereShape,
    World,
)


def _pose(rng):
    return pose_from(se3.so3_exp(rng.normal(size=3)), rng.normal(size=3))


SHAPES = [
    SphereShape(0.7),
    BoxShape(np.array([1.2, 0.5, 0.3])),
    CylinderShape(0.4, 1.5),
    PlaneShape(np.array([2.0, 0.8])),
]


def _mesh_shape(tm):
    return MeshShape("mem", np.asarray(tm.vertices, dtype=np.float64), np.asarray(tm.faces))


def test_shape_set_matches_single_queries_and_moves(rng):
    objs = {}
    for i in range(12):
        shape = SHAPES[i % len(SHAPES)]
        T = _pose(rng)
        motion = LinePath(T[:3, 3], rng.normal(size=3), 0.5) if i % 3 == 0 else None
        objs[f"o{i}"] = SceneObject(f"o{i}", shape, T, motion=motion)
    tm = trimesh.creation.icosphere(subdivisions=2, radius=0.5)
    objs["mesh"] = SceneObject("mesh", _mesh_shape(tm), _pose(rng))
    world = World(objs)
    names = list(objs)[::-1]
    ss = ShapeSet(world, names)
    for t in (0.0, 1.3):
        q = rng.normal(size=3)
        res, exact = ss.closest(q, t, world)
        assert exact.all()
        for k, n in enumerate(names):
            one = world.obj(n).shape.closest_point(world.pose(n, t), q)
            assert res.distance[k] == pytest.approx(one.distance[0], abs=1e-12)
            np.testing.assert_allclose(res.point[k], one.point[0], atol=1e-12)
    # culling: a far mesh gets a lower bound only, never below the true distance
    q = world.pose("mesh", 0.0)[:3, 3] + np.array([50.0, 0.0, 0.0])
    res, exact = ss.closest(q, 0.0, world, cull=1.0)
    k = names.index("mesh")
    true = world.obj("mesh").shape.closest_point(world.pose("mesh", 0.0), q).distance[0]
    if not exact[k]:
        assert res.distance[k] <= true + 1e-12
        assert res.distance[k] > res.distance[exact].min()


def test_shape_set_inside_points_match_single_queries(rng):
    """Query points inside every kind of solid: the shared kernel agrees with each kind."""
    objs = {}
    for i, shape in enumerate(SHAPES * 3):
        objs[f"o{i}"] = SceneObject(f"o{i}", shape, _pose(rng))
    world = World(objs)
    ss = ShapeSet(world, list(objs))
    inside = 0
    for n in objs:
        T = world.pose(n, 0.0)
        for _ in range(5):
            q = T[:3, :3] @ rng.uniform(-0.12, 0.12, size=3) + T[:3, 3]
            res, _ = ss.closest(q, 0.0)
            k = list(objs).index(n)
            one = world.obj(n).shape.closest_point(T, q)
            assert res.distance[k] == pytest.approx(one.distance[0], abs=1e-12)
            np.testing.assert_allclose(res.point[k], one.point[0], atol=1e-12)
            np.testing.assert_allclose(res.normal[k], one.normal[0], atol=1e-9)
            inside += one.distance[0] < 0
    assert inside >= 30


def test_shape_query_gives_the_bits_of_closest(rng):
    """ShapeQuery (the obstacle cost's one query per step) computes every figure with the
    operations of ShapeSet.closest / primitive_distances: the same bits, any subset."""
    objs = {}
    for i in range(16):
        shape = SHAPES[i % len(SHAPES)]
        T = _pose(rng)
        motion = LinePath(T[:3, 3], rng.normal(size=3), 0.5) if i % 3 == 0 else None
        objs[f"o{i}"] = SceneObject(f"o{i}", shape, T, motion=motion)
    tm = trimesh.creation.icosphere(subdivisions=2, radius=0.5)
    objs["mesh"] = SceneObject("mesh", _mesh_shape(tm), _pose(rng))
    world = World(objs)
    names = list(objs)[::-1]
    ss = ShapeSet(world, names)
    for t in (0.0, 0.7, 1.3):
        for q in (rng.normal(size=3), world.pose("o1", t)[:3, 3]):  # outside, and inside
            sq = ShapeQuery(ss, q, t, world)
            d, n_loc, _, _ = ss.primitive_distances(q, t, world, want_base=False)
            assert sq.dist.tobytes() == d.tobytes()
            assert sq.normal_local.tobytes() == n_loc.tobytes()
            res, exact = ss.closest(q, t, world)
            assert exact.all()
            every = np.arange(len(names))
            assert sq.points(every).tobytes() == res.point.tobytes()
            j = ss.mesh_of[names.index("mesh")]
            assert sq.mesh(j) is sq.mesh(j)  # computed once
            assert sq.mesh(j).distance[0] == res.distance[names.index("mesh")]
            for _ in range(5):
                sub = rng.permutation(len(names))[: rng.integers(1, len(names))]
                assert sq.points(sub).tobytes() == res.point[sub].tobytes()


def test_the_normals_of_some_rows_are_those_rows_of_every_normal(rng):
    """Without cylinders and with every query outside, a ShapeQuery computes normals only
    for the rows asked for (the obstacle cost needs those within its influence): the
    same bits as the rows of ``rounded_box_local``'s normals, for any subset; a query
    inside a box goes the general way and still answers."""
    from shotkit.scene.distance import rounded_box_local

    objs = {}
    for i in range(24):
        shape = SHAPES[i % 3] if i % 2 else BoxShape(rng.uniform(0.1, 1.0, 3))
        if isinstance(shape, CylinderShape):
            shape = SphereShape(0.3)
        T = _pose(rng)
        motion = LinePath(T[:3, 3], rng.normal(size=3), 0.5) if i % 4 == 0 else None
        objs[f"o{i}"] = SceneObject(f"o{i}", shape, T, motion=motion)
    world = World(objs)
    ss = ShapeSet(world, list(objs))
    assert ss._radial is None
    lazy = 0
    for t in (0.0, 0.9):
        for q in (rng.normal(scale=6.0, size=3), world.pose("o2", t)[:3, 3]):
            sq = ShapeQuery(ss, q, t, world)
            ql, _ = ss.local_queries(q, t, world)
            d, n_loc, _ = rounded_box_local(ql, ss.half, ss.radius, None, want_base=False)
            lazy += sq._normals is None
            for _ in range(5):
                at = np.sort(rng.choice(d.size, int(rng.integers(0, d.size)), replace=False))
                assert sq.normals(at).tobytes() == n_loc[at].tobytes()
            assert sq.dist.tobytes() == d.tobytes()
            assert sq.normal_local.tobytes() == n_loc.tobytes()
            assert sq.normals(np.arange(d.size)).tobytes() == n_loc.tobytes()
    assert lazy == 2  # the outside queries took the lazy way, the inside ones did not
