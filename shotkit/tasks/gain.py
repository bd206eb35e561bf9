"""Control gains: constant, or adaptive ``lambda(x) = a exp(-b x) + c``.

The adaptive gain is parameterized like ViSP's ``vpAdaptiveGain``: ``l0`` the gain at
``x = 0``, ``linf`` the gain as ``x -> inf``, ``l0_slope`` the slope ``-dlambda/dx`` at
zero. Then ``a = l0 - linf``, ``b = l0_slope / a``, ``c = linf``. shotkit evaluates it on
``x = ||L^+ e||_inf``, as ViSP does, so results compare one to one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ConstantGain:
    """``lambda(x) = value`` (1/s)."""

    value: float

    def __call__(self, x: float) -> float:
        return self.value


@dataclass(frozen=True)
class AdaptiveGain:
    """``lambda(x) = (l0 - linf) exp(-(l0_slope / (l0 - linf)) x) + linf``."""

    l0: float
    linf: float
    l0_slope: float

    def __post_init__(self) -> None:
        if self.l0 <= self.linf:
            raise ValueError("adaptive gain needs l0 > linf")
        if self.l0_slope <= 0.0:
            raise ValueError("adaptive gain needs a positive slope at zero")

    def __call__(self, x: float) -> float:
        a = self.l0 - self.linf
        return a * math.exp(-(self.l0_slope / a) * x) + self.linf


Gain = ConstantGain | AdaptiveGain
