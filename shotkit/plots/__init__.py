"""Plots of a Trajectory (matplotlib, Agg, no pyplot); they read nothing but the Trajectory.

Each plot has a ``*_figure`` function that returns the ``Figure`` (for tests and
notebooks) and a function that writes it as a deterministic PNG and returns the path.
``shotkit.plots.lighting`` (Figure 10 of a lighting shot) also renders views, so it is
not imported here.
"""

from shotkit.plots._base import DPI, save_figure
from shotkit.plots.birdseye import (
    birdseye,
    birdseye_figure,
    birdseye_overlay,
    birdseye_overlay_figure,
)
from shotkit.plots.image import image_paths, image_paths_figure
from shotkit.plots.outputs import plot_all
from shotkit.plots.timeseries import (
    feature_errors,
    feature_errors_figure,
    series,
    series_figure,
    velocities,
    velocities_figure,
)

__all__ = [
    "DPI",
    "birdseye",
    "birdseye_figure",
    "birdseye_overlay",
    "birdseye_overlay_figure",
    "feature_errors",
    "feature_errors_figure",
    "image_paths",
    "image_paths_figure",
    "plot_all",
    "save_figure",
    "series",
    "series_figure",
    "velocities",
    "velocities_figure",
]
