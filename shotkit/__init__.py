"""shotkit: declarative shot scripting for virtual cameras by image-based visual servoing."""

__version__ = "0.2.0"  # the one place the version is written (pyproject reads it)
