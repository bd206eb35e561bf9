"""Group framing: the bounding box of several targets' images, ``s = (xc, yc, size)``.

Each target is a sphere (centre ``P_i`` in the camera frame, radius ``r_i``; a point has
``r_i = 0``). Its image's extent along x is exact: ``X/Z`` over the sphere is extreme
on the two tangents from the centre of projection to the disc of radius ``r`` about
``(X, Z)``, so::

    x_lo, x_hi = (X Z -+ r q) / (Z^2 - r^2),     q = sqrt(X^2 + Z^2 - r^2)

(and the same with ``Y`` for y). The group's box is ``[min x_lo, max x_hi] x [min y_lo,
max y_hi]`` (normalized coordinates); ``xc, yc`` is its centre and ``size`` the larger
of its width and height as fractions of the frame (``w fx / W``, ``h fy / H``: the
framing size of Cinemachine's group framing).

A hard min/max would switch the interaction row from one target to another (or from
the width to the height) in one step, and the camera would zigzag when two tie. So the
extremes are smooth: ``min_i a_i ~ -tau log sum exp(-a_i / tau)`` (``tau`` = TAU, in
normalized units: at most ``tau ln n`` from the true one), and the larger of width and
height ``smax(w, h) = (w + h)/2 + sqrt(((w - h)/2)^2 + delta^2) - delta`` (exact when
they are equal, within ``delta`` = DELTA of the larger otherwise). The rows are the
matching blends of the targets' rows: ``d x_hi = (dx_hi/dX) dX + (dx_hi/dZ) dZ`` with
``dP/dt = [-I, [P]x] v``, weighted by the soft-max weights.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from shotkit.features.point import camera_points
from shotkit.features.sources import FeatureBuild, points_source
from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.primitives import PointSet
from shotkit.geometry.types import Array, FeatureVec, Interaction, Pose
from shotkit.shotfile.common import AnchorRef
from shotkit.shotfile.features import GroupTargetSpec

if TYPE_CHECKING:
    from shotkit.scene.world import World
    from shotkit.shotfile.features import GroupFeatureSpec


def extents(P: Array, r: Array) -> tuple[Array, Array, Array, Array]:
    """Image extents ``x_lo, x_hi, y_lo, y_hi`` (n,) of spheres (centres P (n, 3), camera
    frame, radii r (n,)); every sphere must be in front (``Z > r``)."""
    X, Y, Z = P[:, 0], P[:, 1], P[:, 2]
    d = Z * Z - r * r
    qx = np.sqrt(np.maximum(X * X + d, 0.0))
    qy = np.sqrt(np.maximum(Y * Y + d, 0.0))
    return (X * Z - r * qx) / d, (X * Z + r * qx) / d, (Y * Z - r * qy) / d, (Y * Z + r * qy) / d


def extent_rows(P: Array, r: Array) -> tuple[Array, Array, Array, Array]:
    """Rows (n, 6) of ``d x_lo / dt`` ... ``d y_hi / dt`` along a camera twist."""
    X, Y, Z = P[:, 0], P[:, 1], P[:, 2]
    n = P.shape[0]
    # dP/dt = J v, J = [-I, [P]x] per target (n, 3, 6)
    J = np.zeros((n, 3, 6))
    J[:, 0, 0] = J[:, 1, 1] = J[:, 2, 2] = -1.0
    J[:, 0, 4], J[:, 0, 5] = -Z, Y
    J[:, 1, 3], J[:, 1, 5] = Z, -X
    J[:, 2, 3], J[:, 2, 4] = -Y, X
    d = Z * Z - r * r
    out = []
    for A, ia in ((X, 0), (Y, 1)):
        q = np.sqrt(np.maximum(A * A + d, 1e-300))
        for sgn in (-1.0, 1.0):
            num = A * Z + sgn * r * q
            # d(num/d)/dA and /dZ
            dA = (Z + sgn * r * A / q) / d
            dZ = (A + sgn * r * Z / q) / d - num * 2.0 * Z / (d * d)
            out.append(dA[:, None] * J[:, ia, :] + dZ[:, None] * J[:, 2, :])
    return out[0], out[1], out[2], out[3]


#: Temperature (normalized image units) of the smooth extremes over the targets.
TAU = 0.005
#: Fraction of the distance range, at either end, over which ``dolly_then_zoom`` hands
#: the framing size over from the dolly to the zoom.
BLEND = 0.25
#: Width (fraction of the frame) of the smooth maximum of the box's width and height.
DELTA = 0.02


def _soft_max(a: Array, sign: float) -> tuple[float, Array]:
    """Smooth ``max`` (sign 1) or ``min`` (sign -1) of ``a`` (n,) and its weights (n,)."""
    z = sign * a / TAU
    m = float(z.max())
    w = np.exp(z - m)
    tot = float(w.sum())
    return sign * TAU * (m + float(np.log(tot))), w / tot


def _smax(w: float, h: float) -> tuple[float, float, float]:
    """``smax(w, h)`` and its derivatives along w and h (module docstring)."""
    half = 0.5 * (w - h)
    root = float(np.sqrt(half * half + DELTA * DELTA))
    return 0.5 * (w + h) + root - DELTA, 0.5 + 0.5 * half / root, 0.5 - 0.5 * half / root


@dataclass(frozen=True)
class GroupFeature:
    """The bounding box of the images of a group of spheres: ``(xc, yc, size)``.

    Attributes
    ----------
    radii : (n,)
        Sphere radii (m), 0 for points.
    sx, sy : float
        ``fx / W`` and ``fy / H`` of the output camera: normalized units to fractions.
    """

    kind: ClassVar[str] = "group"
    radii: Array = field(default_factory=lambda: np.zeros(1))
    sx: float = 1.0
    sy: float = 1.0

    @property
    def dim(self) -> int:
        return 3

    @property
    def labels(self) -> tuple[str, ...]:
        return ("xc", "yc", "size")

    @property
    def zoom_powers(self) -> tuple[int, ...]:
        """Zoom exponents (docs/zoom.md): the box's centre and size scale with the focal
        length."""
        return (1, 1, 1)

    def _box(self, P: Array) -> list[tuple[float, Array]]:
        """Smooth ``x_min, x_max, y_min, y_max`` with their weights over the targets."""
        xl, xh, yl, yh = extents(P, self.radii)
        return [_soft_max(xl, -1.0), _soft_max(xh, 1.0), _soft_max(yl, -1.0), _soft_max(yh, 1.0)]

    def measure(self, T_cw: Pose, prim: PointSet) -> FeatureVec:
        P = camera_points(T_cw, prim)
        (x0, _), (x1, _), (y0, _), (y1, _) = self._box(P)
        size, _, _ = _smax((x1 - x0) * self.sx, (y1 - y0) * self.sy)
        return np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1), size])

    def depth(self, T_cw: Pose, prim: PointSet) -> Array:
        """The target centres (n, 3) in the camera frame (m)."""
        return camera_points(T_cw, prim).copy()

    def interaction(self, s: FeatureVec, depth: Array) -> Interaction:
        """Rows (3, 6) of ``(xc, yc, size)`` from the extreme targets (module docstring)."""
        P = np.asarray(depth, dtype=np.float64).reshape(-1, 3)
        (x0, w0), (x1, w1), (y0, w2), (y1, w3) = self._box(P)
        rl, rh, ql, qh = extent_rows(P, self.radii)
        d_x0, d_x1, d_y0, d_y1 = w0 @ rl, w1 @ rh, w2 @ ql, w3 @ qh
        _, dw, dh = _smax((x1 - x0) * self.sx, (y1 - y0) * self.sy)
        L = np.empty((3, 6))
        L[0] = 0.5 * (d_x0 + d_x1)
        L[1] = 0.5 * (d_y0 + d_y1)
        L[2] = dw * self.sx * (d_x1 - d_x0) + dh * self.sy * (d_y1 - d_y0)
        return L

    def error(self, s: FeatureVec, s_star: FeatureVec) -> FeatureVec:
        return s - s_star

    def in_front(self, T_cw: Pose, prim: PointSet) -> bool:
        """Every sphere wholly in front of the camera."""
        P = camera_points(T_cw, prim)
        return bool(np.all(P[:, 2] - self.radii > 1e-6))

    def image_points(self, s: FeatureVec) -> Array:
        """The box centre (1, 2)."""
        return np.asarray(s[:2], dtype=np.float64).reshape(1, 2)


@dataclass(frozen=True)
class GroupLimits:
    """Hard rows of group framing (solver qp): every target's image inside the frame
    with a margin, and the camera's distance to the group's centroid in a range.

    Attributes
    ----------
    feature : GroupFeature
    camera : PinholeCamera
    margin : float
        Fraction of the frame kept clear at each edge.
    distance : (min, max) or None
        Range (m) of the distance from the camera centre to the group's centroid.
    speed : float
        Fastest approach to an edge at ``reach`` (frames/s); distances: m/s at 0.5 m.
    reach : float
        Fraction of the frame from an edge limit where its row starts.
    policy : str
        How the size is met (``policy_rows``).
    preview : float
        Seconds ahead (s) whose target images are kept inside the frame too (0: only
        now). Each of ``preview_times`` adds the edge rows of the targets where they will
        be then, asking that the camera, going on at its velocity, frame them then (to
        first order): it makes room before a group spreads, at its limits, instead of
        after (``rows``).
    """

    feature: GroupFeature
    camera: PinholeCamera
    margin: float = 0.02
    distance: tuple[float, float] | None = None
    speed: float = 0.5
    reach: float = 0.05
    policy: str = "dolly"
    preview: float = 0.0

    def preview_times(self) -> tuple[float, ...]:
        """The look-ahead times (s) of the preview rows: half the preview and all of it."""
        if self.preview <= 0.0:
            return ()
        return (0.5 * self.preview, self.preview)

    def policy_rows(self, L: Interaction, T_cw: Pose, prim: PointSet) -> Interaction:
        """The interaction matrix (3, 7) with the zoom the policy allows on the size row.

        ``dolly``: the size row loses its zoom column; ``zoom``: its twist columns (the
        size is met by the zoom alone); ``dolly_then_zoom``: the zoom column is weighed
        by ``alpha`` (0 in the middle of the distance range, rising smoothly to 1 over the
        last ``BLEND`` of the range at either end), so the camera moves until the distance
        rows stop it and the zoom then takes over.
        """
        if L.shape[1] < 7:
            return L
        L = L.copy()
        L[:2, 6] = 0.0  # the box's centre by turning: a zoom scales about the frame centre
        if self.policy == "dolly":
            L[2, 6] = 0.0
        elif self.policy == "zoom":
            L[2, :6] = 0.0
        elif self.distance is not None:
            lo, hi = self.distance
            C = -T_cw[:3, :3].T @ T_cw[:3, 3]
            d = float(np.linalg.norm(C - prim.P.mean(axis=0)))
            w = BLEND * (hi - lo)
            far = min(max((d - (hi - w)) / w, 0.0), 1.0)
            near = min(max(((lo + w) - d) / w, 0.0), 1.0)
            x = max(far, near)
            L[2, 6] *= x * x * (3.0 - 2.0 * x)
        return L

    def rows(
        self,
        T_cw: Pose,
        prim: PointSet,
        drift: Array | None,
        log_zoom: float | None = None,
        ahead: Sequence[tuple[float, PointSet]] = (),
    ) -> tuple[Array, Array]:
        """``G v <= upper``: rows (m, 6) and bounds (m,); (m, 7) with a zoom.

        ``drift`` (n, 3): the targets' own velocities in the camera frame (the camera
        still), or None for still targets. ``log_zoom``: ``ln z`` of the zoom (None: a
        fixed lens); image positions then scale by ``z`` and move with the zoom rate
        ``d ln z/dt`` as ``x d ln z/dt``. ``ahead``: ``(tau, prim)``, the targets ``tau``
        seconds from now (``preview_times``). Their edge rows ask that the camera, going
        on at ``v``, frame them then: ``gap + tau d gap/dt >= 0`` to first order, with the
        camera's part of ``d gap/dt`` only (their motion up to then is in ``prim``). A
        target then behind the camera has no row.
        """
        radii = self.feature.radii
        G, up = self._edge_rows(camera_points(T_cw, prim), radii, drift, log_zoom, None)
        for tau, prim_f in ahead:
            P_f = camera_points(T_cw, prim_f)
            front = P_f[:, 2] - radii > 1e-3
            if front.any():
                G_f, up_f = self._edge_rows(P_f[front], radii[front], None, log_zoom, tau)
                G += G_f
                up += up_f
        if self.distance is not None:
            C = -T_cw[:3, :3].T @ T_cw[:3, 3]  # camera centre (world)
            R_wc = T_cw[:3, :3].T
            cw = prim.P.mean(axis=0)
            r = C - cw
            dist = float(np.linalg.norm(r))
            u = (r / dist) @ R_wc  # d dist/dt = u . v_lin (still group)
            row = np.r_[u, np.zeros(3 if log_zoom is None else 4)]
            cv = 0.0
            if drift is not None:
                cv = -float((r / dist) @ (R_wc @ drift.mean(axis=0)))  # world velocity of cw
            lo, hi = self.distance
            G.append(np.vstack([row, -row]))
            up.append(np.array([2.0 * (hi - dist) - cv, 2.0 * (dist - lo) + cv]))
        return np.vstack(G), np.concatenate(up)

    def _edge_rows(
        self,
        P: Array,
        radii: Array,
        drift: Array | None,
        log_zoom: float | None,
        tau: float | None,
    ) -> tuple[list[Array], list[Array]]:
        """Rows and bounds (one block per edge) keeping the spheres (centres ``P`` (n, 3),
        camera frame, ``radii`` (n,)) inside the frame's margin, ``gap`` the distance to
        each edge: ``d gap/dt >= -gap / tau`` (s), or with ``tau`` None the approach of
        ``speed`` at ``reach`` (``-speed gap / reach``)."""
        cam = self.camera
        xl, xh, yl, yh = extents(P, radii)
        rl, rh, ql, qh = extent_rows(P, radii)
        if log_zoom is not None:
            z = float(np.exp(log_zoom))
            xl, xh, yl, yh = z * xl, z * xh, z * yl, z * yh
            rl, rh, ql, qh = (
                np.hstack([z * J, v[:, None]]) for J, v in ((rl, xl), (rh, xh), (ql, yl), (qh, yh))
            )
        # the limits [margin, 1 - margin] of the frame, in normalized coordinates
        m = self.margin
        (lo_x, lo_y), (hi_x, hi_y) = cam.fraction_to_normalized(np.array([[m, m], [1 - m, 1 - m]]))
        if tau is None:
            reach_x, reach_y = self.reach * cam.width / cam.fx, self.reach * cam.height / cam.fy
            spd_x, spd_y = self.speed * cam.width / cam.fx, self.speed * cam.height / cam.fy
        else:
            reach_x = reach_y = tau
            spd_x = spd_y = 1.0
        G: list[Array] = []
        up: list[Array] = []
        # a target moving with the camera still: dP/dt = drift, the extent moves as the
        # twist rows' position part with v = -drift (dP/dt = -v for a translation)
        for val, J, lim, sign, reach, spd in (
            (xl, rl, lo_x, -1.0, reach_x, spd_x),
            (xh, rh, hi_x, 1.0, reach_x, spd_x),
            (yl, ql, lo_y, -1.0, reach_y, spd_y),
            (yh, qh, hi_y, 1.0, reach_y, spd_y),
        ):
            gap = sign * (lim - val)  # >= 0 inside
            c = np.zeros(val.shape) if drift is None else -(J[:, :3] * drift).sum(1)
            # d gap/dt = -sign (J v + c) >= -spd gap / reach
            G.append(sign * J)
            up.append(spd * gap / reach - sign * c)
        return G, up


def target_sphere(target: AnchorRef | GroupTargetSpec, world: World) -> tuple[AnchorRef, float]:
    """Centre reference and radius (m) of a group target: ``{at, radius}`` as given, an
    anchor as a point, an object as its bounding sphere about its origin."""
    if isinstance(target, GroupTargetSpec):
        return target.at, float(target.radius)
    if target.anchor is not None:
        return target, 0.0
    b = world.obj(target.object).shape.bounds()
    half = float(b.half[0]) if b.sphere else float(np.linalg.norm(b.half))
    return target, float(np.linalg.norm(b.centre)) + half


def build(entry: GroupFeatureSpec, world: World, *, camera: PinholeCamera) -> FeatureBuild:
    """A ``group`` entry: the bounding box of its targets' images."""
    refs, radii = [], []
    for tgt in entry.targets:
        ref, r = target_sphere(tgt, world)
        refs.append(ref)
        radii.append(r)
    feat = GroupFeature(
        np.array(radii, dtype=np.float64), camera.fx / camera.width, camera.fy / camera.height
    )
    return FeatureBuild(feat, points_source(world, refs))


__all__ = ["GroupFeature", "GroupLimits", "build", "extent_rows", "extents", "target_sphere"]
