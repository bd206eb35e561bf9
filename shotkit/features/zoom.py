"""Features under a zoom: the focal length as a seventh control axis.

With the zoom factor ``z = f / f0`` (``f0`` the start's focal length) every image
measurement of a feature scales as ``s(z) = z**p s(1)``, ``p`` the feature's
``zoom_powers`` (1 for an image position or length, 2 for a second-order moment, 0 for an
angle or a depth). Normalized coordinates stay those of the start's camera, so pixels
and frame fractions of a desired value mean the same at any zoom. With the control
variable ``zeta = d(ln z)/dt`` the interaction matrix gains a seventh column::

    L_z(s, z) = [ diag(z**p) L(s / z**p), p * s ]          (k, 7)

Derivations and the per-kind exponents: ``docs/zoom.md``.
"""

from __future__ import annotations

import numpy as np

from shotkit.features.base import Feature
from shotkit.geometry.types import Array, FeatureVec, Interaction


def zoom_powers(feature: Feature) -> Array:
    """The exponents ``p`` (k,) of ``feature`` (float64).

    Raises
    ------
    TypeError
        The feature does not say how it scales with the focal length.
    """
    p = getattr(feature, "zoom_powers", None)
    if p is None:
        raise TypeError(f"the {feature.kind} feature has no zoom_powers: it cannot be zoomed")
    return np.asarray(p, dtype=np.float64)


def zoom_scale(powers: Array, log_zoom: float) -> Array:
    """``z**p`` (k,) for ``ln z = log_zoom``."""
    return np.exp(powers * log_zoom)


def zoomed_interaction(L1: Interaction, s: FeatureVec, scale: Array, powers: Array) -> Array:
    """Interaction matrix (k, 7) of zoomed features ``s`` (k,).

    Parameters
    ----------
    L1 : (k, 6)
        The feature's interaction matrix at the unzoomed features ``s / scale``.
    s : (k,)
        Zoomed features ``z**p s(1)``.
    scale : (k,)
        ``z**p``.
    powers : (k,)
        ``p``.

    Returns
    -------
    (k, 7)
        ``ds/dt = L @ (v, w, zeta)``, ``zeta = d(ln z)/dt`` (1/s).
    """
    return np.hstack([scale[:, None] * L1, (powers * s)[:, None]])
