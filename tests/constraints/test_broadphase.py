"""The broad phase (a k-d tree over the static objects, from ``INDEX_FROM`` of them on)
changes how many objects the reactive constraints look at, never what they give.

Each cost is built twice on the same scene of some 400 objects (rotated boxes, spheres,
cylinders, moving ones): once with the tree forced on (``INDEX_FROM = 0``) and once with
it off; along camera paths through the clutter both give the same values, gradients,
metrics, inequality rows, predictions and states, bit for bit.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from shotkit.constraints import closest, silhouette, sweep
from shotkit.constraints.obstacles import ObstacleAvoidance
from shotkit.constraints.occlusion import OcclusionAvoidance
from shotkit.constraints.risk import Prediction, PredictiveOcclusionAvoidance
from shotkit.geometry import se3
from shotkit.geometry.rotations import look_at, pose_from
from shotkit.scene.motion import LinePath
from shotkit.scene.world import BoxShape, CylinderShape, SceneObject, SphereShape, World

HERO0 = np.array([-6.0, 0.0, 1.0])
HERO_V = np.array([1.0, 0.0, 0.0])


def _layout(rng, n: int = 400) -> World:
    objs = {
        "hero": SceneObject(
            "hero",
            SphereShape(0.3),
            pose_from(np.eye(3), HERO0),
            motion=LinePath(HERO0, HERO_V, 1.0),
        )
    }
    k = 0
    while k < n:
        p = np.r_[rng.uniform(-15.0, 15.0, 2), rng.uniform(0.2, 2.5)]
        if abs(p[1]) < 0.8:  # the hero's path
            continue
        kind = k % 5
        if kind == 0:
            shape = SphereShape(float(rng.uniform(0.1, 0.5)))
        elif kind == 1:
            shape = CylinderShape(float(rng.uniform(0.1, 0.4)), float(rng.uniform(0.5, 2.0)))
        else:
            shape = BoxShape(rng.uniform(0.2, 0.9, 3))
        R = se3.so3_exp(rng.normal(size=3)) if k % 3 else np.eye(3)
        motion = None
        if k % 11 == 0:
            d = np.r_[rng.normal(size=2), 0.0]
            motion = LinePath(p, d / np.linalg.norm(d), float(rng.uniform(0.2, 1.0)))
        objs[f"o{k:03d}"] = SceneObject(f"o{k:03d}", shape, pose_from(R, p), motion=motion)
        k += 1
    return World(objs)


def _both(monkeypatch, make):
    """``make()`` with the tree forced on, then with it off."""
    for mod in (closest, silhouette, sweep):
        monkeypatch.setattr(mod, "INDEX_FROM", 0)
    on = make()
    for mod in (closest, silhouette, sweep):
        monkeypatch.setattr(mod, "INDEX_FROM", 10**9)
    off = make()
    return on, off


def _path(rng, steps: int = 80):
    """Camera poses and twists following the hero through the clutter: 2 to 12 m off its
    side, some from 8 m up (nothing within reach), some with the hero off-centre."""
    for k in range(steps):
        t = 0.1 * k
        hero = HERO0 + t * HERO_V
        side = rng.choice([-1.0, 1.0]) * rng.uniform(2.0, 12.0)
        up = 8.0 if k % 7 == 3 else rng.uniform(0.0, 1.0)
        eye = hero + np.array([rng.normal(scale=0.3), side, up])
        aim = hero + (rng.normal(scale=0.25 * abs(side), size=3) if k % 4 == 1 else 0.0)
        yield t, look_at(eye, aim), (None if k == 0 else rng.normal(scale=0.5, size=6))


def _culled(images, T_wc, P_c) -> set[int]:
    """The occluders that pass the bounding-sphere cull of ``contacts``, by brute force."""
    R_cw = T_wc[:3, :3].T
    b = (images._c + images._bc - T_wc[:3, 3]) @ R_cw.T
    br = images._br
    nb = np.linalg.norm(b, axis=1)
    ang = np.arccos(np.clip(b @ P_c / (np.linalg.norm(P_c) * np.maximum(nb, 1e-300)), -1, 1))
    ang_r = np.arcsin(np.minimum(br / np.maximum(nb, 1e-300), 1.0))
    keep = (b[:, 2] + br > silhouette.Z_NEAR) & (b[:, 2] - br < P_c[2])
    keep &= (nb <= br) | (ang - ang_r < images.d_c)
    return set(np.flatnonzero(keep).tolist())


def _same_eval(a, b) -> None:
    assert a.value == b.value
    assert a.gradient.tobytes() == b.gradient.tobytes()
    assert list(a.metrics.items()) == list(b.metrics.items())


def _same_rows(a, b) -> None:
    assert a.G.tobytes() == b.G.tobytes() and a.upper.tobytes() == b.upper.tobytes()


def test_obstacles_with_the_tree_give_the_same_figures(rng, cx, monkeypatch):
    world = _layout(rng)
    on, off = _both(monkeypatch, lambda: ObstacleAvoidance(world, exclude=["hero"], influence=1.5))
    assert on.shapes.candidate_rows(np.zeros(3), 1.5) is not None
    assert off.shapes.candidate_rows(np.zeros(3), 1.5) is None
    near = far = 0
    for t, T_wc, v in _path(rng):
        c = cx.ctx(T_wc, world, t, v)
        _same_eval(on.evaluate(c), off.evaluate(cx.ctx(T_wc, world, t, v)))
        q_on, q_off = on.inequalities(c), off.inequalities(cx.ctx(T_wc, world, t, v))
        _same_rows(q_on, q_off)
        near += q_on.G.shape[0]
        far += q_on.G.shape[0] == 0
        # the query computed far fewer rows than there are obstacles
        assert on.query(c).rows.size < len(on.obstacles) / 4
    assert near > 0  # some obstacles were within reach: the rows were compared
    assert far > 0  # and at some poses none was: the clearance came from the nearest


def test_occlusion_with_the_tree_gives_the_same_figures(rng, cx, monkeypatch):
    world = _layout(rng)
    on, off = _both(
        monkeypatch,
        lambda: OcclusionAvoidance(world, ["hero"], damper=(0.02, 0.1, 1.0)),
    )
    assert on.images.indexed and not off.images.indexed
    rows = 0
    sizes: list[int] = []
    for t, T_wc, v in _path(rng):
        P_c = T_wc[:3, :3].T @ (world.pose("hero", t)[:3, 3] - T_wc[:3, 3])
        cand = on.images._cone_rows(T_wc, P_c)
        if cand is not None:  # the tree's candidates hold every occluder the cull keeps
            assert _culled(on.images, T_wc, P_c) <= set(cand.tolist())
            sizes.append(cand.size)
        _same_eval(on.evaluate(cx.ctx(T_wc, world, t, v)), off.evaluate(cx.ctx(T_wc, world, t, v)))
        q_on = on.inequalities(cx.ctx(T_wc, world, t, v))
        _same_rows(q_on, off.inequalities(cx.ctx(T_wc, world, t, v)))
        rows += q_on.G.shape[0]
    assert rows > 0
    # the cone of a 20-degree image reach, up to 12 m deep, in this dense field: the tree
    # returns about a third of the occluders (the bound's cone is wider than the cull's)
    assert len(sizes) > 40 and float(np.median(sizes)) < 0.4 * len(on.occluders)


@pytest.mark.parametrize("release", [0.0, 0.5])
def test_prediction_with_the_tree_gives_the_same_figures(rng, cx, monkeypatch, release):
    world = _layout(rng)
    on, off = _both(
        monkeypatch,
        lambda: PredictiveOcclusionAvoidance(
            world, ["hero"], prediction=Prediction(2.0), release=release
        ),
    )
    assert on.risk.indexed and not off.risk.indexed
    s_on = s_off = None
    predicted = 0
    for t, T_wc, v in _path(rng):
        a = on.evaluate(replace(cx.ctx(T_wc, world, t, v), state=s_on))
        b = off.evaluate(replace(cx.ctx(T_wc, world, t, v), state=s_off))
        _same_eval(a, b)
        s_on, s_off = a.state, b.state
        r_on = on.risk.predict(T_wc, v, t)
        r_off = off.risk.predict(T_wc, v, t)
        assert r_on.t_occlusion.tobytes() == r_off.t_occlusion.tobytes()
        assert r_on.t_collision.tobytes() == r_off.t_collision.tobytes()
        predicted += int(np.isfinite(r_on.t_occlusion).any())
    assert predicted > 0


# ----------------------------------------------------------------------------- at the border


def _unit_perp(rng, u: np.ndarray) -> np.ndarray:
    w = np.cross(u, rng.normal(size=3))
    return w / np.linalg.norm(w)


def test_the_cone_bound_holds_occluders_at_the_border_of_the_cull(rng):
    """Spheres placed just inside the cull of ``contacts`` (their angle to the target's
    ray a hair under ``d_c + asin(r / |b|)``, depths up to ``Z_P + r``): the tree's
    candidates hold every one that the cull keeps."""
    d_c = 0.35
    for trial in range(6):
        eye = rng.uniform(-2.0, 2.0, 3)
        target = eye + rng.uniform(3.0, 12.0) * _unit_perp(rng, rng.normal(size=3))
        off = rng.normal(scale=0.3 * trial, size=3)  # the target off-centre in the image
        T_wc = look_at(eye, target + off)
        u = (target - eye) / np.linalg.norm(target - eye)
        objs = {}
        r = float(rng.uniform(0.05, 1.0))  # one radius: the tree's reach is no wider
        for k in range(300):
            nb = float(rng.uniform(1.01 * r, 1.3 * np.linalg.norm(target - eye) + r))
            ang = d_c + np.arcsin(r / nb) - 1e-6 * rng.uniform()
            w = _unit_perp(rng, u)
            c = eye + nb * (np.cos(ang) * u + np.sin(ang) * w)
            objs[f"s{k}"] = SceneObject(f"s{k}", SphereShape(r), pose_from(np.eye(3), c))
        world = World(objs)
        images = silhouette.OccluderImages(
            world, list(objs), d_c=d_c, behind=False, margin=0.05, index_from=0
        )
        P_c = T_wc[:3, :3].T @ (target - T_wc[:3, 3])
        kept = _culled(images, T_wc, P_c)
        cand = images._cone_rows(T_wc, P_c)
        if cand is None:  # no bound for this view: contacts looks at every occluder
            continue
        assert len(kept) > 20  # the construction put many on the border
        assert kept <= set(cand.tolist())


def test_the_prediction_culls_keep_objects_at_their_border(rng, monkeypatch):
    """Static spheres just inside the first cull of the prediction (within ``(H/2 +
    dtau) v_los + r`` of the mid-horizon line of sight) and of the collision cull: the
    candidates with the tree are those without it."""
    H, samples = 2.0, 40
    dtau = H / samples
    seen: dict[str, list] = {"on": [], "off": []}
    for _ in range(5):
        C0 = rng.uniform(-1.0, 1.0, 3)
        T0 = C0 + rng.uniform(3.0, 8.0) * _unit_perp(rng, rng.normal(size=3))
        Vt = rng.normal(scale=0.6, size=3)
        v_cam = rng.normal(scale=0.6, size=6)
        T_wc = look_at(C0, T0)
        Vc = T_wc[:3, :3] @ v_cam[:3]
        v_los = max(np.linalg.norm(Vc), np.linalg.norm(Vt))
        Cm, Tm = C0 + 0.5 * H * Vc, T0 + 0.5 * H * Vt
        hero = LinePath(T0, Vt / np.linalg.norm(Vt), float(np.linalg.norm(Vt)))
        objs = {
            "hero": SceneObject("hero", SphereShape(0.2), pose_from(np.eye(3), T0), motion=hero)
        }
        r = float(rng.uniform(0.05, 0.8))  # one radius: the tree's reach is no wider
        for k in range(150):
            axis = (Tm - Cm) / np.linalg.norm(Tm - Cm)
            side = _unit_perp(rng, axis)
            reach = (0.5 * H + dtau) * v_los + r - 1e-9
            if k % 3 == 0:  # at the border of the occlusion cull, beside the line of sight
                c = Cm + rng.uniform() * (Tm - Cm) + reach * side
            elif k % 3 == 1:  # ... and beyond its ends
                c = (Cm - reach * axis) if k % 2 else (Tm + reach * axis)
            else:  # at the border of the collision cull
                c = C0 + (0.1 + H * np.linalg.norm(Vc) + r - 1e-9) * _unit_perp(rng, side)
            objs[f"s{k}"] = SceneObject(f"s{k}", SphereShape(r), pose_from(np.eye(3), c))
        world = World(objs)
        for mode, least in (("on", 0), ("off", 10**9)):
            risk = sweep.OcclusionRisk(
                world, ["hero"], horizon=H, samples=samples, index_from=least
            )
            assert risk.indexed == (mode == "on")
            calls: list = []
            real_cull, real_contact = risk._cull_pieces, risk._first_contact

            def cull(cand, *a, _c=calls, _f=real_cull):
                _c.append(("occ", np.sort(cand).tolist()))
                return _f(cand, *a)

            def contact(idx, *a, _c=calls, _f=real_contact):
                _c.append(("col", np.sort(idx).tolist()))
                return _f(idx, *a)

            monkeypatch.setattr(risk, "_cull_pieces", cull)
            monkeypatch.setattr(risk, "_first_contact", contact)
            risk.predict(T_wc, v_cam, 0.0)
            seen[mode].append(calls)
    assert seen["on"] == seen["off"]
    assert sum(len(c[1]) for calls in seen["on"] for c in calls) > 100
