"""simulate(plan) -> Trajectory, and the Trajectory's save/load."""

from shotkit.sim.simulate import simulate
from shotkit.trajectory import ObjectTrack, Trajectory

__all__ = ["ObjectTrack", "Trajectory", "simulate"]
