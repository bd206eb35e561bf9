"""A motion that fails mid-shot, importable by spawned workers (see test_frames)."""

from __future__ import annotations

import numpy as np


class FailingMotion:
    """Raises ``ValueError("motion exploded")`` for t > 0.2."""

    def position(self, t: float) -> np.ndarray:
        if t > 0.2:
            raise ValueError("motion exploded")
        return np.zeros(3)

    def velocity(self, t: float) -> np.ndarray:
        return np.zeros(3)
