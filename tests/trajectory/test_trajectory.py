"""Trajectory save/load: lossless round trip and byte-identical files."""

from __future__ import annotations

import dataclasses
import zipfile
from dataclasses import fields

import numpy as np
import pytest

from shotkit.geometry.rotations import look_at
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, Light, SceneObject, World
from shotkit.sim import ObjectTrack, Trajectory, simulate
from shotkit.tasks.control import ControlSettings
from shotkit.tasks.gain import ConstantGain
from shotkit.tasks.secondary import MoveToward, WeightedCost


def _assert_same_array(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert isinstance(b, np.ndarray), what
    assert a.dtype == b.dtype, what
    assert a.shape == b.shape, what
    assert a.tobytes() == b.tobytes(), what


def assert_same_trajectory(a: Trajectory, b: Trajectory) -> None:
    for f in fields(Trajectory):
        va, vb = getattr(a, f.name), getattr(b, f.name)
        if isinstance(va, np.ndarray):
            _assert_same_array(va, vb, f.name)
        elif f.name in ("costs", "metrics"):
            assert sorted(va) == sorted(vb), f.name
            for k in va:
                _assert_same_array(va[k], vb[k], f"{f.name}/{k}")
        elif f.name == "objects":
            assert sorted(va) == sorted(vb)
            for k in va:
                oa, ob = va[k], vb[k]
                assert isinstance(ob, ObjectTrack)
                _assert_same_array(oa.footprint, ob.footprint, f"objects/{k}/footprint")
                _assert_same_array(oa.path, ob.path, f"objects/{k}/path")
                assert oa.moving is ob.moving
                assert tuple(oa.color) == tuple(ob.color)
        else:
            assert va == vb, f.name
            assert type(va) is type(vb), f.name


@pytest.fixture
def rich_trajectory(make_positioning_plan) -> Trajectory:
    """Costs, a moving object and a static one, a light, and a metrics column."""
    motion = LinePath(np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.05)
    plan = make_positioning_plan(
        look_at([0.2, -0.3, 1.3], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        points=np.array([[-0.1, 0.0, 0.0], [0.1, 0.05, 0.0]]),
        motion=motion,
        duration=0.6,
        control=ControlSettings(ConstantGain(1.0), feedforward=1.0),
        secondary=(WeightedCost(MoveToward(np.array([0.3, 0.3, 1.0])), 0.5),),
        name="round-trip é",
    )
    objects = dict(plan.world.objects)
    objects["wall"] = SceneObject("wall", BoxShape(np.array([2.0, 0.1, 1.0])), np.eye(4))
    world = World(objects, lights=(Light("point", look_at([1.0, 1.0, 2.0], [0.0, 0.0, 0.0])),))
    traj = simulate(dataclasses.replace(plan, world=world))
    clearance = np.linspace(1.0, 0.5, traj.n)
    return dataclasses.replace(traj, metrics={"clearance": clearance})


def test_round_trip_equal(tmp_path, rich_trajectory):
    traj = rich_trajectory
    assert traj.costs and traj.metrics and len(traj.objects) == 2 and traj.lights.shape == (1, 3)
    path = tmp_path / "traj.npz"
    traj.save(path)
    back = Trajectory.load(path)
    assert_same_trajectory(traj, back)
    assert back.dt == 0.01
    assert back.name == "round-trip é"
    assert back.objects["target"].moving and not back.objects["wall"].moving
    assert back.rank.dtype == np.int64


def test_round_trip_plain_positioning(tmp_path, make_positioning_plan):
    traj = simulate(make_positioning_plan(duration=1.0))
    traj.save(tmp_path / "a.npz")
    back = Trajectory.load(tmp_path / "a.npz")
    assert_same_trajectory(traj, back)
    assert back.costs == {} and back.metrics == {}
    assert back.lights.shape == (0, 3)


def test_same_trajectory_same_bytes(tmp_path, rich_trajectory):
    a, b = tmp_path / "a.npz", tmp_path / "b.npz"
    rich_trajectory.save(a)
    rich_trajectory.save(b)
    assert a.read_bytes() == b.read_bytes()
    # load + save again does not change a byte
    c = tmp_path / "c.npz"
    Trajectory.load(a).save(c)
    assert c.read_bytes() == a.read_bytes()


def test_two_runs_same_bytes(tmp_path, make_positioning_plan):
    plan = make_positioning_plan(duration=1.0)
    simulate(plan).save(tmp_path / "a.npz")
    simulate(plan).save(tmp_path / "b.npz")
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()


def test_load_rejects_other_zips(tmp_path):
    p = tmp_path / "other.npz"
    with zipfile.ZipFile(p, "w") as zf:
        zf.writestr("meta.json", '{"format": "something-else"}')
    with pytest.raises(ValueError, match="not a shotkit trajectory"):
        Trajectory.load(p)


def test_derived_properties(make_positioning_plan):
    traj = simulate(make_positioning_plan(duration=0.2))
    np.testing.assert_allclose(traj.error_norm, np.linalg.norm(traj.e, axis=1), rtol=1e-15)
    np.testing.assert_array_equal(traj.positions, traj.T_wc[:, :3, 3])
    assert traj.n == 21


def test_object_tracks_keep_their_order_and_ground_flag(tmp_path) -> None:
    """Plots draw floors as a backdrop and list objects in scene order: both must survive
    a save/load (meta.json is written with sorted keys)."""
    from shotkit.trajectory import ObjectTrack, Trajectory

    n = 3
    objects = {
        "zeta": ObjectTrack(np.zeros((4, 2)), np.zeros((1, 3)), False),
        "floor": ObjectTrack(np.ones((4, 2)), np.zeros((1, 3)), False, ground=True),
        "alpha": ObjectTrack(np.zeros((4, 2)), np.ones((n, 3)), True, (1.0, 0.0, 0.0, 1.0)),
    }
    traj = Trajectory(
        name="t", dt=0.1, t=np.arange(n) * 0.1, T_wc=np.tile(np.eye(4), (n, 1, 1)),
        s=np.zeros((n, 2)), s_star=np.zeros((n, 2)), e=np.zeros((n, 2)), v=np.zeros((n, 6)),
        lam=np.ones(n), rank=np.full(n, 2), cond=np.ones(n), labels=("x", "y"), costs={},
        metrics={}, image_points=np.zeros((n, 1, 2)), image_points_star=np.zeros((n, 1, 2)),
        image_labels=("p",), intrinsics=np.array([1.0, 1.0, 0.0, 0.0, 2.0, 2.0]),
        objects=objects,
    )  # fmt: skip
    traj.save(tmp_path / "t.npz")
    back = Trajectory.load(tmp_path / "t.npz")
    assert list(back.objects) == ["zeta", "floor", "alpha"]
    assert [o.ground for o in back.objects.values()] == [False, True, False]
    assert back.objects["alpha"].color == (1.0, 0.0, 0.0, 1.0) and back.objects["alpha"].moving


def test_non_finite_values_round_trip_and_never_reach_the_files(rich_trajectory, tmp_path):
    """NaN (no value at a step) and inf (a singular task's cond) are stored as 0 plus a
    code beside the array in the npz, and as empty fields in the CSV."""
    import csv
    import io
    import json

    from shotkit.sim.writers import summary, write_csv, write_summary

    cond = rich_trajectory.cond.copy()
    cond[3] = np.inf
    sparse = np.full(rich_trajectory.n, np.nan)
    sparse[::4] = 0.5
    sparse[5] = -np.inf
    traj = dataclasses.replace(
        rich_trajectory, cond=cond, metrics={**rich_trajectory.metrics, "sparse": sparse}
    )
    traj.save(tmp_path / "t.npz")
    back = Trajectory.load(tmp_path / "t.npz")
    assert_same_trajectory(traj, back)
    with zipfile.ZipFile(tmp_path / "t.npz") as zf:
        for name in zf.namelist():
            if name.endswith(".npy"):
                a = np.lib.format.read_array(io.BytesIO(zf.read(name)))
                assert a.dtype.kind != "f" or np.all(np.isfinite(a)), name
        assert "cond.nonfinite.npy" in zf.namelist()
    write_csv(traj, tmp_path / "t.csv")
    rows = list(csv.DictReader((tmp_path / "t.csv").open(encoding="utf-8")))
    assert rows[3]["cond"] == "" and rows[2]["cond"] != ""
    assert rows[0]["metric:sparse"] == "0.5" and rows[1]["metric:sparse"] == ""
    assert rows[5]["metric:sparse"] == ""
    write_summary(summary(traj), tmp_path / "s.json")
    data = json.loads((tmp_path / "s.json").read_text(), parse_constant=pytest.fail)
    assert data["cond_max"] is None
    with pytest.raises(ValueError):
        write_summary({"bad": float("nan")}, tmp_path / "bad.json")
