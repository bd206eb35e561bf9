"""OpenGL platform choice and the no-context error (no context needed here)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest


@pytest.mark.slow
def test_clear_error_without_any_context(tmp_path):
    """EGL made to fail (bad device index): OSMesa fallback, or a clear RenderError."""
    code = textwrap.dedent(
        """
        import numpy as np
        from shotkit.errors import RenderError
        from shotkit.geometry.pinhole import PinholeCamera
        from shotkit.render import Renderer
        from shotkit.scene.world import World
        try:
            with Renderer(World({}), PinholeCamera.from_fov(60.0, 16, 12)) as r:
                r.render(np.eye(4))
        except RenderError as exc:
            print("RenderError:", exc)
        else:
            import os
            print("rendered with", os.environ["PYOPENGL_PLATFORM"])
        """
    )
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    env["EGL_DEVICE_ID"] = "99"
    res = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300
    )
    assert res.returncode == 0, res.stderr[-2000:]
    out = res.stdout.strip()
    if out.startswith("RenderError:"):
        assert "no OpenGL context (EGL:" in out and "libegl-mesa0" in out and "OSMesa" in out
    else:
        assert out == "rendered with osmesa"
