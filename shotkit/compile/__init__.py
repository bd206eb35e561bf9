"""ShotSpec + SceneSpec -> Plan."""

from shotkit.compile.plan import FeatureTask, Plan, StopSettings

__all__ = ["FeatureTask", "Plan", "StopSettings"]
