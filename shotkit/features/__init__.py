"""Visual features, one module each, registered by ``kind`` (see ``base.Feature``)."""

from shotkit.features import point  # noqa: F401  (registers "point")
from shotkit.features.base import Feature, feature_class, known_kinds

__all__ = ["Feature", "feature_class", "known_kinds"]
