"""Pure ndarray geometry: SE(3), rotations, the pinhole camera."""
