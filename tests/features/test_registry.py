"""Every feature class honours the protocol's shapes, and every feature kind a shot file
may name builds through its model's builder."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import shotkit.features as F
from shotkit.features import Feature
from shotkit.geometry import se3
from shotkit.shotfile.features import FEATURES
from shotkit.shotfile.registry import resolve

CLASSES = {
    "centroid": F.CentroidFeature,
    "circle": F.CircleFeature,
    "cylinder": F.CylinderFeature,
    "depth": F.DepthFeature,
    "group": F.GroupFeature,
    "line": F.LineFeature,
    "point": F.PointFeature,
    "segment": F.SegmentFeature,
    "sphere": F.SphereFeature,
}
KINDS = sorted(CLASSES)

# (feature, primitive maker, number of image points)
CASES = {
    "point": (lambda c: c(), lambda fd, r: fd.camera_points(r, 1), 1),
    "segment": (lambda c: c("polar"), lambda fd, r: fd.camera_points(r, 2), 2),
    "line": (lambda c: c(), lambda fd, r: fd.camera_line(r), 1),
    "sphere": (lambda c: c("moments"), lambda fd, r: fd.camera_sphere(r), 1),
    "circle": (lambda c: c(), lambda fd, r: fd.camera_circle(r), 1),
    "cylinder": (lambda c: c(), lambda fd, r: fd.camera_cylinder(r), 2),
    "depth": (lambda c: c(z_star=2.0), lambda fd, r: fd.camera_points(r, 1), 0),
    "centroid": (lambda c: c(), lambda fd, r: fd.camera_points(r, 5), 1),
    "group": (
        lambda c: c(np.array([0.1, 0.0, 0.05]), 1.0, 1.3),
        lambda fd, r: fd.camera_points(r, 3),
        1,
    ),
}


def test_every_class_is_exported_and_every_file_kind_has_a_builder():
    assert {c.kind for c in CLASSES.values()} == set(KINDS)
    assert all(getattr(F, c.__name__) is c for c in CLASSES.values())
    for model in FEATURES:  # the one registry of feature kinds: the file models'
        assert callable(resolve(model)), model


@pytest.mark.parametrize("kind", KINDS)
def test_protocol_shapes(fd, kind):
    make, prim_maker, m = CASES[kind]
    cls = CLASSES[kind]
    f = make(cls)
    assert f.kind == kind
    assert isinstance(f, Feature)
    assert len(f.labels) == f.dim
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.foo = 1  # type: ignore[attr-defined]
    rng = np.random.default_rng(42)
    T_wc = fd.random_pose(rng)
    prim = fd.to_world(T_wc, prim_maker(fd, rng))
    T_cw = se3.inv(T_wc)
    assert f.in_front(T_cw, prim)
    s = f.measure(T_cw, prim)
    assert s.shape == (f.dim,) and s.dtype == np.float64
    L = f.interaction(s, f.depth(T_cw, prim))
    assert L.shape == (f.dim, 6)
    np.testing.assert_array_equal(f.error(s, s), np.zeros(f.dim))
    assert f.image_points(s).shape == (m, 2)
