"""The process's OpenGL platform, and whether it has made a context.

What a worker engine must know before it starts processes (a process that made an
OpenGL context must not fork), kept below both the renderer (``render/gl.py``, which
makes the contexts) and the engines (``parallel/``). Nothing here imports OpenGL.

PyOpenGL chooses its platform once, at its first import, from ``PYOPENGL_PLATFORM``:
:func:`ensure_platform` sets the default ``egl`` (headless) unless the user set it, and
records that it did (``render/gl.py`` may then fall back to OSMesa; a platform the user
chose is never second-guessed).
"""

from __future__ import annotations

import os

__all__ = [
    "PLATFORM_ENV",
    "context_created",
    "ensure_platform",
    "mark_context_created",
    "platform_defaulted",
]

PLATFORM_ENV = "PYOPENGL_PLATFORM"


class _State:
    """Process-wide facts about OpenGL (module private, never configuration)."""

    defaulted = False  # PYOPENGL_PLATFORM was set by ensure_platform, not by the user
    context_created = False  # a GL context has been made in this process


def ensure_platform() -> str:
    """Set the default ``PYOPENGL_PLATFORM=egl`` unless set; return the platform name.

    Must run before OpenGL is first imported in the process.
    """
    plat = os.environ.get(PLATFORM_ENV)
    if plat:
        return plat
    os.environ[PLATFORM_ENV] = "egl"
    _State.defaulted = True
    return "egl"


def platform_defaulted() -> bool:
    """True when :func:`ensure_platform` chose the platform (the user did not)."""
    return _State.defaulted


def context_created() -> bool:
    """True once this process has made an OpenGL context (it must not fork after)."""
    return _State.context_created


def mark_context_created() -> None:
    """Record that this process has made an OpenGL context (``render/gl.py``)."""
    _State.context_created = True
