"""simulate(plan) -> Trajectory, and the Trajectory's save/load."""

from shotkit.sim.simulate import simulate
from shotkit.sim.trajectory import ObjectTrack, Trajectory

__all__ = ["ObjectTrack", "Trajectory", "simulate"]
