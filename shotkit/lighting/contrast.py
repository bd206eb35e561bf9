"""Maximize the shading contrast of a target (Marchand & Courty, eq. 16-18).

The cost over the region ``Omega`` (the target's visible pixels eroded by ``erode``,
default 2: the silhouette's step to the background is not the target's contrast, the
rim's colours are blended with what lies behind, and a smooth object's shading varies
as the square root of the distance to its limb, whose squared gradient is not even
integrable), ``G = ||grad I||^2 = I_x^2 + I_y^2`` in normalized coordinates::

    h = -E,    E = sum_Omega G dA = (1 / (fx fy)) sum_Omega G

``E`` is the gradient energy of the image over the region, ``dA = 1/(fx fy)`` a pixel's
area in normalized coordinates. With square pixels it equals the paper's plain sum of
``||grad I||^2`` in pixel units, and it is independent of the resolution and of the
target's apparent size (the energy of a pattern does not change when the pattern is
scaled: getting closer does not pay by itself). A mean over the pixels instead would
pay ``1/size^2``: it would push the camera away. Negative sign: the control law
descends ``h``; the metric ``contrast`` is ``E``.

``I`` is the linear intensity with the target's rim (``rim`` pixels) replaced by its
nearest inner value and continued outside the target the same way (no step at the
border), then smoothed by a Gaussian of ``sigma`` pixels (8-bit quantization would
otherwise dominate squared derivatives); ``I_x = fx dI/du`` by central differences.

Gradient, with brightness constancy as for the intensity (``intensity.py``):
``dI/dt = -(I_x u1 + I_y u2)`` at a fixed pixel, ``u = (u1, u2) = (Lx v, Ly v)`` the
motion field. Differentiating in space (the field varies over the image)::

    dI_x/dt = -(I_xx u1 + I_xy u2) - (I_x du1/dx + I_y du2/dx)
    dI_y/dt = -(I_xy u1 + I_yy u2) - (I_x du1/dy + I_y du2/dy)
    dG/dt   = 2 (I_x dI_x/dt + I_y dI_y/dt)
            = -grad G . u  -  2 [I_x^2 du1/dx + I_x I_y (du1/dy + du2/dx) + I_y^2 du2/dy]

(``grad G = 2 H grad I``, ``H`` the Hessian: the second derivatives enter through
``grad G``). The first term *advects* ``G`` with the image; the second is the
*stretching* of the image by a non-uniform motion field, which changes gradients even
where the pattern only moves. With ``rho = 1/Z`` and ``rho_x = fx drho/du``::

    du1/dx           = [-rho_x, 0, rho + x rho_x, y, -2x, 0] . v        (D11)
    du2/dy           = [0, -rho_y, rho + y rho_y, 2y, -x, 0] . v        (D22)
    du1/dy + du2/dx  = [-rho_y, -rho_x, x rho_y + y rho_x, x, -y, 0] . v (D12)

(a roll ``wz`` moves the image but never stretches it). As for the intensity, the
advection and the region's motion combine into one finite-volume sum of ``G W``::

    dE/dt = -dA [ sum_faces (K_x Lx + K_y Ly) + 2 sum_Omega (I_x^2 D11 + I_x I_y D12
                  + I_y^2 D22) ] . v,     K = G W,       g = -dE/dv    (h = -E)

The border of the eroded region is defined by the silhouette (so many pixels inside
it): it moves with the silhouette, and its faces take the silhouette's motion
(``_image.kinematics``). The paper's ``dI_x/dt = I_xx x' + I_xy y'`` keeps the
advection only, with the sign of a fixed image sampled at moving points; without the
stretching, the derivative along the optical axis is wrong even in sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from shotkit.geometry.types import Array
from shotkit.lighting import _image
from shotkit.lighting.intensity import LightingCost
from shotkit.render.sensor import Observation
from shotkit.shotfile.lighting import DEFAULT_ERODE, DEFAULT_SIGMA
from shotkit.tasks.secondary import StepContext

_STRUCT = np.ones((3, 3), dtype=bool)


def contrast_gradient(
    obs: Observation,
    mask: np.ndarray,
    erode: int = DEFAULT_ERODE,
    sigma: float = DEFAULT_SIGMA,
    rim: int = 1,
) -> tuple[float, Array, int]:
    """``(E, g, n)``: the gradient energy over the region, the gradient ``g`` (6,) of
    ``h = -E`` (module docstring) and the region's pixel count (0: empty region)."""
    reg = _image.region(mask, obs.camera, erode)
    if reg.n == 0:
        return math.nan, np.zeros(6), 0
    W = reg.inside
    M = reg.crop(np.asarray(mask, dtype=bool))
    src = ndimage.binary_erosion(M, structure=_STRUCT, iterations=rim) if rim > 0 else M
    I = _image.nearest_fill(reg.crop(obs.gray), src if src.any() else W)
    if sigma > 0:
        I = ndimage.gaussian_filter(I, sigma, mode="nearest")
    Iu, Iv = _image.central(I)
    Ix, Iy = reg.fx * Iu, reg.fy * Iv
    G = Ix * Ix + Iy * Iy
    area = 1.0 / (reg.fx * reg.fy)  # a pixel's area in normalized coordinates
    energy = float(G[W].sum()) * area
    K = np.where(W, G, 0.0)
    depth = reg.crop(obs.depth)
    kin = _image.kinematics(depth, reg, M)
    advect = _image.face_flow_gradient(K, reg, kin)
    # stretching, over the region; rho's derivatives from the whole target
    rf = _image.target_rho(depth, M)
    ru, rv = _image.central(rf)
    rx, ry = (reg.fx * ru)[W], (reg.fy * rv)[W]
    r = rf[W]
    x = np.broadcast_to(reg.x, W.shape)[W]
    y = np.broadcast_to(reg.y, W.shape)[W]
    a, b, c = (Ix * Ix)[W], (Ix * Iy)[W], (Iy * Iy)[W]
    stretch = np.array(
        [
            float(np.sum(-a * rx - b * ry)),
            float(np.sum(-b * rx - c * ry)),
            float(np.sum(a * (r + x * rx) + b * (x * ry + y * rx) + c * (r + y * ry))),
            float(np.sum(a * y + b * x + 2.0 * c * y)),
            float(np.sum(-2.0 * a * x - b * y - c * x)),
            0.0,
        ]
    )
    g = (advect + 2.0 * stretch) * area
    return energy, g, reg.n


@dataclass(frozen=True)
class MaximizeContrast(LightingCost):
    """Secondary cost: move where the target shows the most shading contrast.

    Attributes
    ----------
    target, name, resolution, erode
        As :class:`~shotkit.lighting.intensity.LightingCost`'s (``erode``: see the
        module docstring).
    sigma : float
        Gaussian pre-smoothing, pixels (0: none).

    Metrics: ``contrast`` (``E = -h``, NaN when fewer than ``MIN_PIXELS`` pixels).
    """

    name: str = "maximize_contrast"
    erode: int = DEFAULT_ERODE
    sigma: float = DEFAULT_SIGMA

    def measure(self, obs: Observation, mask: np.ndarray) -> tuple[float, Array, int]:
        return contrast_gradient(obs, mask, self.erode, self.sigma)

    def metrics(self, value: float, n: int, ctx: StepContext) -> dict[str, float]:
        return {"contrast": value}
