"""Image maths shared by the lighting costs: the target region, its motion, derivatives.

Everything works on a crop of the image around the target (its bounding box plus a
margin), so the cost of a step grows with the target's size, not the image's.

Motion field. A surface point seen at normalized ``(x, y)`` with inverse depth
``rho = 1/Z`` moves in the image, under the camera twist ``v``, as
``(dx/dt, dy/dt) = (Lx v, Ly v)`` with the point interaction rows (DESIGN section 4)::

    Lx = [-rho, 0, x rho, x y, -(1 + x^2),  y]
    Ly = [0, -rho, y rho, 1 + y^2,  -x y, -x]

Finite volumes. With brightness constancy an image quantity ``F`` that is carried by
the surface, summed over a region that moves with the same motion field, changes as
``d/dt sum F = -sum_faces u_f (F_right - F_left)``: each pixel is a cell, ``u_f`` the
motion across one of its faces, evaluated at the face's centre with the face's inverse
depth (``face_flow_gradient``). Central differences at the pixel centres would do
inside the region, but not on its border: there the motion field has a square-root
singularity near a smooth object's limb, and only face values telescope correctly
(against an analytic Lambertian sphere at 160 x 120 the face form is within 3 % of the
exact derivative where central differences lose 15-30 %; tests/lighting).

Silhouette depth. The region's border moves with the *nearer* of the two surfaces it
separates: the target's own contour against a farther background, or an occluder's
contour in front of the target. The pixels of the one-pixel band outside the region
therefore get ``rho = max(rho_contour, rho_buffer)``: ``rho_buffer`` is the depth buffer
there (0 for the background) and ``rho_contour`` the target's inverse depth continued to
its silhouette. A smooth object's occluding contour (a limb) has the depth of a point
where the viewing ray grazes the surface, and near it the depth varies as the square
root of the distance to the contour; from the rim (about 1/2 pixel from the contour)
and the next inner pixel (about 3/2), ``rho_contour = rho1 - k (rho2 - rho1)`` with
``k = sqrt(1/2) / (sqrt(3/2) - sqrt(1/2)) = 1.366`` (``LIMB_EXTRAPOLATION``). A crease
(a box's edge) would want ``k = 1/2``; the lighting costs target smooth objects. Rim
pixels without a depth sample (multisampled colour, single-sample depth: the sample
may miss the target) take their nearest sampled target pixel's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from shotkit.geometry.pinhole import PinholeCamera
from shotkit.geometry.types import Array

#: Pixels kept around the region's bounding box (stencils and smoothing need a few).
_MARGIN = 5
_STRUCT = np.ones((3, 3), dtype=bool)
_BOX = np.ones((3, 3))
#: ``k`` of the square-root extrapolation of inverse depth to a limb (module docstring).
LIMB_EXTRAPOLATION = float(np.sqrt(0.5) / (np.sqrt(1.5) - np.sqrt(0.5)))
_SHIFTS = ((0, 1), (0, -1), (1, 0), (-1, 0))


@dataclass(frozen=True)
class Region:
    """The pixels a cost sums over, on a crop of the image.

    Attributes
    ----------
    rows, cols : slice
        The crop, in image pixels.
    inside : (h, w) bool
        The region.
    n : int
        Number of pixels of the region.
    x : (1, w), y : (h, 1)
        Normalized coordinates of the crop's pixel centres.
    fx, fy : float
        Focal lengths (pixels): ``d/dx = fx d/du`` for an image derivative.
    """

    rows: slice
    cols: slice
    inside: np.ndarray
    n: int
    x: Array
    y: Array
    fx: float
    fy: float

    def crop(self, a: np.ndarray) -> np.ndarray:
        return a[self.rows, self.cols]


def _shift(a: np.ndarray, dr: int, dc: int, fill: float | bool = 0) -> np.ndarray:
    """``out[i, j] = a[i + dr, j + dc]`` (``fill`` where that falls outside)."""
    out = np.full_like(a, fill)
    h, w = a.shape
    rs = slice(max(-dr, 0), h - max(dr, 0))
    cs = slice(max(-dc, 0), w - max(dc, 0))
    rd = slice(max(dr, 0), h - max(-dr, 0))
    cd = slice(max(dc, 0), w - max(-dc, 0))
    out[rs, cs] = a[rd, cd]
    return out


def region(mask: np.ndarray, camera: PinholeCamera, erode: int = 0) -> Region:
    """The region of ``mask`` (H, W), eroded ``erode`` times by a 3 x 3 square.

    An empty region has ``n = 0`` and an empty crop.
    """
    m = np.asarray(mask, dtype=bool)
    if erode > 0 and m.any():
        m = ndimage.binary_erosion(m, structure=_STRUCT, iterations=erode)
    rr = np.flatnonzero(m.any(axis=1))
    cc = np.flatnonzero(m.any(axis=0))
    if rr.size == 0:
        empty = np.zeros((0, 0), bool)
        return Region(slice(0, 0), slice(0, 0), empty, 0, np.zeros((1, 0)),
                      np.zeros((0, 1)), camera.fx, camera.fy)  # fmt: skip
    H, W = m.shape
    pad = _MARGIN + max(erode, 0)  # the crop keeps the whole target mask near the region
    r0, r1 = max(int(rr[0]) - pad, 0), min(int(rr[-1]) + pad + 1, H)
    c0, c1 = max(int(cc[0]) - pad, 0), min(int(cc[-1]) + pad + 1, W)
    inside = np.ascontiguousarray(m[r0:r1, c0:c1])
    x = ((np.arange(c0, c1) + 0.5 - camera.cx) / camera.fx)[None, :]
    y = ((np.arange(r0, r1) + 0.5 - camera.cy) / camera.fy)[:, None]
    return Region(
        slice(r0, r1), slice(c0, c1), inside, int(inside.sum()), x, y, camera.fx, camera.fy
    )


def nearest_fill(a: Array, valid: np.ndarray) -> Array:
    """``a`` with every pixel outside ``valid`` set to its nearest ``valid`` pixel's value."""
    if valid.all() or not valid.any():
        return a
    idx = ndimage.distance_transform_edt(~valid, return_distances=False, return_indices=True)
    return a[idx[0], idx[1]]


def _silhouette_rho(depth: Array, mask: np.ndarray) -> tuple[Array, Array, np.ndarray]:
    """``(rho_in, rho_band, band)`` of a mask: inverse depth on the mask (missing samples
    from the nearest sampled mask pixel), on its one-pixel outer band the silhouette's
    ``max(rho_contour, rho_buffer)`` (module docstring)."""
    have = mask & (depth > 0)
    rho_buf = np.where(depth > 0, 1.0 / np.where(depth > 0, depth, 1.0), 0.0)
    rho_in = nearest_fill(rho_buf, have) if have.any() else np.ones_like(depth)
    rho_in = np.where(mask, rho_in, 0.0)
    fmask = mask.astype(np.float64)
    band = ~mask & (ndimage.correlate(fmask, _BOX, mode="constant") > 0)
    est = np.zeros_like(rho_in)
    cnt = np.zeros_like(rho_in)
    for dr, dc in _SHIFTS:  # band pixel b, rim p1 = b + d, inner p2 = b + 2d
        ok = band & _shift(mask, dr, dc, False) & _shift(mask, 2 * dr, 2 * dc, False)
        r1 = _shift(rho_in, dr, dc)
        r2 = _shift(rho_in, 2 * dr, 2 * dc)
        est += np.where(ok, r1 - LIMB_EXTRAPOLATION * (r2 - r1), 0.0)
        cnt += ok
    # band pixels touching the mask only diagonally, or a one-pixel-thin mask:
    # the mean of their mask neighbours
    mean_nb = ndimage.correlate(rho_in, _BOX, mode="constant") / np.maximum(
        ndimage.correlate(fmask, _BOX, mode="constant"), 1.0
    )
    contour = np.maximum(np.where(cnt > 0, est / np.maximum(cnt, 1.0), mean_nb), 0.0)
    return rho_in, np.where(band, np.maximum(contour, rho_buf), 0.0), band


@dataclass(frozen=True)
class Kinematics:
    """How the region's pixels and border move: inverse depth and border positions.

    Attributes
    ----------
    rho : (h, w)
        ``1/Z`` on the region and on its one-pixel outer band (0 elsewhere).
    bx, by : (h, w) or None
        For an eroded region, the normalized coordinates of the silhouette point each
        band pixel follows (None: the band is the silhouette itself).
    """

    rho: Array
    bx: Array | None = None
    by: Array | None = None


def target_rho(depth: Array, mask: np.ndarray) -> Array:
    """Inverse depth on the target's mask and, on its outer band, the silhouette's (for
    derivatives of ``rho`` that reach the rim); 0 elsewhere."""
    rho_in, rho_sil, sil = _silhouette_rho(depth, np.asarray(mask, dtype=bool))
    return np.where(mask, rho_in, np.where(sil, rho_sil, 0.0))


def kinematics(depth: Array, reg: Region, target: np.ndarray | None = None) -> Kinematics:
    """The region's :class:`Kinematics`.

    ``target`` is the crop of the target's visible mask the region was eroded from
    (None: the region itself). The band of the target is its silhouette, with the
    silhouette's inverse depth (module docstring). The band of an eroded region lies on
    the target but is defined by the silhouette (a fixed number of pixels inside it), so
    it moves with the silhouette, not with the surface points under it: each band pixel
    takes the inverse depth and the position of its nearest silhouette pixel.
    """
    mask = reg.inside if target is None else np.asarray(target, dtype=bool)
    rho_in, rho_sil, sil = _silhouette_rho(depth, mask)
    inside = reg.inside
    band = ~inside & (ndimage.correlate(inside.astype(np.float64), _BOX, mode="constant") > 0)
    if mask is reg.inside or not (band & mask).any() or not sil.any():
        return Kinematics(np.where(inside, rho_in, np.where(band, rho_sil, 0.0)))
    idx = ndimage.distance_transform_edt(~sil, return_distances=False, return_indices=True)
    ii, jj = idx[0], idx[1]
    rho = np.where(inside, rho_in, np.where(band, rho_sil[ii, jj], 0.0))
    X = np.broadcast_to(reg.x, inside.shape)
    Y = np.broadcast_to(reg.y, inside.shape)
    return Kinematics(rho, X[ii, jj], Y[ii, jj])


def central(a: Array) -> tuple[Array, Array]:
    """Central differences ``(da/du, da/dv)`` in pixel units (column, row); 0 on the border."""
    du = np.zeros_like(a)
    dv = np.zeros_like(a)
    du[:, 1:-1] = 0.5 * (a[:, 2:] - a[:, :-2])
    dv[1:-1, :] = 0.5 * (a[2:, :] - a[:-2, :])
    return du, dv


def flow_gradient(Fx: Array, Fy: Array, x: Array, y: Array, rho: Array) -> Array:
    """``sum (Fx Lx + Fy Ly)`` (6,) over the crop (point interaction rows at each pixel)."""
    return np.array(
        [
            -float(np.sum(Fx * rho)),
            -float(np.sum(Fy * rho)),
            float(np.sum((Fx * x + Fy * y) * rho)),
            float(np.sum(Fx * (x * y) + Fy * (1.0 + y * y))),
            float(np.sum(-Fx * (1.0 + x * x) - Fy * (x * y))),
            float(np.sum(Fx * y - Fy * x)),
        ]
    )


def face_flow_gradient(F: Array, reg: Region, kin: Kinematics) -> Array:
    """Finite-volume ``sum_faces (fx dF_f) Lx(f) + (fy dF_h) Ly(h)`` (6,).

    ``dF`` is the forward difference of ``F`` across each pixel face (vertical faces
    between columns, horizontal faces between rows), ``L`` the interaction rows of the
    face: inside the region at the face's centre with the mean inverse depth of its two
    pixels; on the region's border with the band pixel's inverse depth, at the face's
    centre, or at the band pixel's silhouette point for an eroded region (``kin``).
    """
    inside, rho = reg.inside, kin.rho
    h, w = inside.shape
    X = np.broadcast_to(reg.x, (h, w))
    Y = np.broadcast_to(reg.y, (h, w))
    out = np.zeros(6)
    for axis in (1, 0):  # vertical faces (between columns), then horizontal faces
        lo = (slice(None), slice(0, w - 1)) if axis == 1 else (slice(0, h - 1), slice(None))
        hi = (slice(None), slice(1, w)) if axis == 1 else (slice(1, h), slice(None))
        il, ir = inside[lo], inside[hi]
        both, left = il & ir, il & ~ir
        dF = F[hi] - F[lo]
        r = np.where(both, 0.5 * (rho[lo] + rho[hi]), np.where(left, rho[hi], rho[lo]))
        xf = 0.5 * (X[lo] + X[hi])
        yf = 0.5 * (Y[lo] + Y[hi])
        if kin.bx is not None and kin.by is not None:
            border = il ^ ir
            xf = np.where(border, np.where(left, kin.bx[hi], kin.bx[lo]), xf)
            yf = np.where(border, np.where(left, kin.by[hi], kin.by[lo]), yf)
        if axis == 1:
            out += flow_gradient(reg.fx * dF, np.zeros_like(dF), xf, yf, r)
        else:
            out += flow_gradient(np.zeros_like(dF), reg.fy * dF, xf, yf, r)
    return out
