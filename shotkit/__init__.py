"""shotkit: declarative shot scripting for virtual cameras by image-based visual servoing."""

__version__ = "0.1.0"
