"""shotkit: declarative shot scripting for virtual cameras by image-based visual servoing.

The public names load on first use (``import shotkit`` itself stays light)::

    import shotkit
    plan = shotkit.compile_shot(shotkit.load_shot("shots/positioning.yaml"))
    traj = shotkit.simulate(plan)
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.2.0"  # the one place the version is written (pyproject reads it)

#: Public name -> the module that defines it.
_PUBLIC = {
    "load_shot": "shotkit.api",
    "load_shot_text": "shotkit.api",
    "load_shot_data": "shotkit.api",
    "compile_shot": "shotkit.api",
    "simulate": "shotkit.api",
    "simulate_with_sensor": "shotkit.api",
    "run_shot": "shotkit.api",
    "describe": "shotkit.api",
    "validate_files": "shotkit.api",
    "RunOptions": "shotkit.api",
    "Limits": "shotkit.limits",
    "FEATURES": "shotkit.shotfile.features",
    "SECONDARY": "shotkit.shotfile.secondary",
    "MOVES": "shotkit.shotfile.camera_moves",
    "CHECKS": "shotkit.shotfile.expect",
    "export_shot": "shotkit.api",
    "Trajectory": "shotkit.trajectory",
    "ShotkitError": "shotkit.errors",
    "SpecError": "shotkit.errors",
    "SolveError": "shotkit.errors",
    "RenderError": "shotkit.errors",
    "OutputError": "shotkit.errors",
    "UsageError": "shotkit.errors",
}

__all__ = ["__version__", *sorted(_PUBLIC)]


def __getattr__(name: str) -> Any:
    if name in _PUBLIC:
        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'shotkit' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))
